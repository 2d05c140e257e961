//! What is plotted, computed by the engine: a joint's curves over a clip ([`joint_chart`]), the
//! interpolation methods compared ([`compare_chart`]) and Euler angles through gimbal lock
//! ([`gimbal_chart`]).
//!
//! ## Joint curves
//!
//! Times are `i / fps` from 0 to the clip's duration (the duration last), merged with every key
//! time of the plotted joints' tracks that lies in the clip, so that keys sit on the line. At each
//! time the pose is [`Clip::sample`] over the skeleton's rest pose; world values come from
//! [`local_to_model`].
//!
//! - `position`: the local translation (or, in world space, the world matrix's translation).
//! - `scale`: the local scale (or the world matrix's scale).
//! - `rotation`: the local rotation quaternion `(x, y, z, w)` as the sampler gives it (or the
//!   rotation of the world matrix).
//! - `euler`: that rotation's Euler angles in a sequence ([`quat_to_euler`]), made continuous
//!   along the samples by [`euler_make_continuous`] (radians).
//! - `velocity`: the central difference `(p(t + h) - p(t - h)) / 2h` of the position with
//!   `h = `[`DIFF_STEP`], one-sided (`t, t + h` or `t - h, t`) at the clip's ends.
//! - `angular-velocity`: the same difference of the rotation, `ω = Log(q(t + h) q(t - h)⁻¹) /
//!   2h` (the short way), in the parent's frame (local) or the world frame (world), rad/s.
//!
//! Keys (local space: position, rotation, scale, euler) are marked at the key times of the
//! joint's translation, rotation or scale track. For a CUBICSPLINE track the stored tangents `a_k`
//! (in) and `b_k` (out), in units per second, are drawn as the cubic's Bézier handles: from
//! `(t_k, v_k)` to `(t_k + Δ/3, v_k + b_k Δ/3)` with `Δ` the next key interval, and to
//! `(t_k - Δ'/3, v_k - a_k Δ'/3)` with `Δ'` the previous one (for rotations these are the
//! tangents of the quaternion Hermite before it is normalised).

use marey::f64::anim::{local_to_model, Clip, Interpolation, Skeleton, Track, Transform};
use marey::f64::euler::{euler_make_continuous, from_euler, quat_to_euler, EulerSequence};
use marey::f64::interp::{interpolate_pair, Extrapolate, Frame, Method, Path};
use marey::f64::squad::Squad;
use marey::f64::{Mat4, Quat, Vec3};
use marey::Error;

use crate::chart::{Chart, Line, Mark, Panel};

/// The time step of the finite differences, seconds.
pub const DIFF_STEP: f64 = 1e-4;

/// What is plotted for a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum What {
    /// Translation, in the file's units.
    Position,
    /// Rotation quaternion `(x, y, z, w)`.
    Rotation,
    /// Scale factors (local space; the world matrix's scale in world space).
    Scale,
    /// Continuous Euler angles in this sequence, radians.
    Euler(EulerSequence),
    /// Velocity of the translation, file units per second.
    Velocity,
    /// Angular velocity, rad/s.
    AngularVelocity,
}

impl What {
    /// Parses `position`, `rotation`, `scale`, `euler`, `velocity` or `angular-velocity` (`euler` in
    /// `seq`); `None` for another name.
    #[must_use]
    pub fn parse(name: &str, seq: EulerSequence) -> Option<What> {
        Some(match name {
            "position" => What::Position,
            "rotation" => What::Rotation,
            "scale" => What::Scale,
            "euler" => What::Euler(seq),
            "velocity" => What::Velocity,
            "angular-velocity" => What::AngularVelocity,
            _ => return None,
        })
    }

    fn components(self) -> Vec<String> {
        let names: &[&str] = match self {
            What::Rotation => &["x", "y", "z", "w"],
            What::Euler(seq) => return (0..3).map(|i| euler_component(seq, i)).collect(),
            _ => &["x", "y", "z"],
        };
        names.iter().map(|s| (*s).to_string()).collect()
    }

    fn y_label(self) -> &'static str {
        match self {
            What::Position => "position (file units)",
            What::Rotation => "rotation quaternion",
            What::Scale => "scale factor",
            What::Euler(_) => "Euler angle (rad)",
            What::Velocity => "velocity (file units/s)",
            What::AngularVelocity => "angular velocity (rad/s)",
        }
    }

    fn title(self) -> &'static str {
        match self {
            What::Position => "position",
            What::Rotation => "rotation",
            What::Scale => "scale",
            What::Euler(_) => "Euler angles",
            What::Velocity => "velocity",
            What::AngularVelocity => "angular velocity",
        }
    }
}

/// The name of Euler angle `i` (0, 1, 2) of `seq`: its axis and place, `z1`, `x2`, `z3` for
/// `ZXZ`.
#[must_use]
pub fn euler_component(seq: EulerSequence, i: usize) -> String {
    format!("{}{}", ["x", "y", "z"][seq.axes()[i]], i + 1)
}

/// Local values (the joint's own transform) or world values (its world matrix).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Space {
    /// The joint's local transform, in its parent's frame; keys and tangents are drawn.
    #[default]
    Local,
    /// The joint's world (model-space) transform.
    World,
}

/// The translation, rotation and scale of one joint at one time, in one space.
fn joint_pose(
    skeleton: &Skeleton,
    clip: &Clip,
    joint: usize,
    t: f64,
    space: Space,
    local: &mut [Transform],
    world: &mut [Mat4],
) -> Result<(Vec3, Quat, Vec3), Error> {
    clip.sample(t, skeleton.rest_pose(), local)?;
    let l = &local[joint];
    match space {
        Space::Local => Ok((l.translation, l.rotation, l.scale)),
        Space::World => {
            local_to_model(skeleton, local, Mat4::IDENTITY, world)?;
            let (s, r, p) = world[joint].to_scale_rotation_translation();
            Ok((p, r, s))
        }
    }
}

/// The times a clip is plotted at: `i / fps` from 0 to its duration, the duration, and every
/// key time of `joints`' translation, rotation and scale tracks in `[0, duration]`, sorted, without
/// repeats; a regular time within 1 µs of a key time is replaced by the key time.
#[must_use]
pub fn sample_times(clip: &Clip, joints: &[usize], fps: f64) -> Vec<f64> {
    let end = clip.duration().max(0.0);
    let n = (end * fps + 1e-3).floor() as usize;
    let mut times: Vec<f64> = (0..=n)
        .map(|i| i as f64 / fps)
        .filter(|&t| t == 0.0 || (end - t) * fps > 1e-3)
        .collect();
    times.push(end);
    let mut keys: Vec<f64> = Vec::new();
    for &j in joints {
        let k = clip
            .translation(j)
            .map(Track::times)
            .into_iter()
            .chain(clip.rotation(j).map(Track::times))
            .chain(clip.scale(j).map(Track::times))
            .flatten();
        keys.extend(k.copied().filter(|&t| (0.0..=end).contains(&t)));
    }
    keys.sort_by(f64::total_cmp);
    keys.dedup();
    // A regular time within a microsecond of a key (glTF key times are float32: 1/24 s is
    // 0.0416666679) gives way to the key, so that no two samples are a rounding error apart.
    let near_key = |t: f64| {
        let i = keys.partition_point(|&k| k < t);
        [i.wrapping_sub(1), i]
            .iter()
            .any(|&i| keys.get(i).is_some_and(|&k| (k - t).abs() <= 1e-6))
    };
    times.retain(|&t| !near_key(t));
    times.extend(keys);
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

/// The name a joint is shown by: its name, or `#N` (raw node index) when it has none.
#[must_use]
pub fn joint_name(skeleton: &Skeleton, j: usize) -> String {
    match skeleton.name(j) {
        Some(n) if !n.is_empty() => n.to_string(),
        _ => format!("#{}", skeleton.raw_index(j)),
    }
}

/// The chart of `what` for `joints` (runtime indices) over `clip`, sampled at
/// [`sample_times`]`(clip, joints, fps)`: one line per joint and component, named
/// `"<joint> <component>"`, keys and CUBICSPLINE tangents marked (see the module docs).
///
/// # Errors
/// A joint out of range ([`Error::InvalidArgument`]), `fps` not positive and finite, or an
/// error of the sampler.
pub fn joint_chart(
    skeleton: &Skeleton,
    clip: &Clip,
    joints: &[usize],
    what: What,
    space: Space,
    fps: f64,
) -> Result<Chart, Error> {
    let n = skeleton.num_joints();
    if let Some(&j) = joints.iter().find(|&&j| j >= n) {
        return Err(Error::InvalidArgument {
            what: "joint",
            message: format!("joint {j} is out of range: the skeleton has {n}"),
        });
    }
    if !(fps.is_finite() && fps > 0.0) {
        return Err(Error::InvalidArgument {
            what: "fps",
            message: format!("expected a positive number of samples per second, got {fps}"),
        });
    }
    let xs = sample_times(clip, joints, fps);
    let end = clip.duration().max(0.0);
    let mut local = skeleton.rest_pose().to_vec();
    let mut world = vec![Mat4::IDENTITY; n];
    let mut lines = Vec::new();
    for &j in joints {
        let mut pose = |t: f64| joint_pose(skeleton, clip, j, t, space, &mut local, &mut world);
        let rows: Vec<Vec<f64>> = match what {
            What::Position => xs
                .iter()
                .map(|&t| Ok(pose(t)?.0.to_array().to_vec()))
                .collect::<Result<_, Error>>()?,
            What::Rotation => xs
                .iter()
                .map(|&t| Ok(pose(t)?.1.to_array().to_vec()))
                .collect::<Result<_, Error>>()?,
            What::Scale => xs
                .iter()
                .map(|&t| Ok(pose(t)?.2.to_array().to_vec()))
                .collect::<Result<_, Error>>()?,
            What::Euler(seq) => {
                let mut e: Vec<[f64; 3]> = xs
                    .iter()
                    .map(|&t| Ok(quat_to_euler(seq, pose(t)?.1.to_array()).0))
                    .collect::<Result<_, Error>>()?;
                euler_make_continuous(seq, &mut e);
                e.iter().map(|r| r.to_vec()).collect()
            }
            What::Velocity | What::AngularVelocity => xs
                .iter()
                .map(|&t| {
                    let (ta, tb) = ((t - DIFF_STEP).max(0.0), (t + DIFF_STEP).min(end));
                    let (a, b) = (pose(ta)?, pose(tb)?);
                    let dt = tb - ta;
                    if dt <= 0.0 {
                        return Ok(vec![0.0; 3]);
                    }
                    let v = if what == What::Velocity {
                        (b.0 - a.0) / dt
                    } else {
                        let mut d = b.1 * a.1.conjugate();
                        if d.w < 0.0 {
                            d = -d;
                        }
                        d.to_scaled_axis() / dt
                    };
                    Ok(v.to_array().to_vec())
                })
                .collect::<Result<_, Error>>()?,
        };
        let name = joint_name(skeleton, j);
        let keyed = space == Space::Local;
        for (c, comp) in what.components().into_iter().enumerate() {
            let ys: Vec<f64> = rows.iter().map(|r| r[c]).collect();
            let (keys, tangents) = match what {
                _ if !keyed => (Vec::new(), Vec::new()),
                What::Position => clip
                    .translation(j)
                    .map(|tr| keys_and_tangents(tr, &xs, &ys, |v| v.to_array()[c]))
                    .unwrap_or_default(),
                What::Scale => clip
                    .scale(j)
                    .map(|tr| keys_and_tangents(tr, &xs, &ys, |v| v.to_array()[c]))
                    .unwrap_or_default(),
                What::Rotation => clip
                    .rotation(j)
                    .map(|tr| keys_and_tangents(tr, &xs, &ys, |v| v.to_array()[c]))
                    .unwrap_or_default(),
                What::Euler(_) => clip
                    .rotation(j)
                    .map(|tr| (key_indices(tr.times(), &xs), Vec::new()))
                    .unwrap_or_default(),
                _ => (Vec::new(), Vec::new()),
            };
            lines.push(Line {
                name: format!("{name} {comp}"),
                ys,
                keys,
                tangents,
            });
        }
    }
    let names: Vec<String> = joints.iter().map(|&j| joint_name(skeleton, j)).collect();
    let space_name = match space {
        Space::Local => "local",
        Space::World => "world",
    };
    Ok(Chart {
        title: format!(
            "{} {} of {} ({})",
            space_name,
            what.title(),
            names.join(", "),
            clip.name()
        ),
        x_label: "time (s)".to_string(),
        x_name: "time".to_string(),
        xs,
        panels: vec![Panel {
            y_label: what.y_label().to_string(),
            lines,
        }],
        marks: Vec::new(),
    })
}

/// Indices into `xs` of the key times (those in the plotted range).
fn key_indices(times: &[f64], xs: &[f64]) -> Vec<usize> {
    times
        .iter()
        .filter_map(|t| xs.binary_search_by(|x| x.total_cmp(t)).ok())
        .collect()
}

/// Key markers of a track and, for CUBICSPLINE, its tangent handles (module docs).
fn keys_and_tangents<T: Copy>(
    track: &Track<T>,
    xs: &[f64],
    ys: &[f64],
    component: impl Fn(T) -> f64,
) -> (Vec<usize>, Vec<[(f64, f64); 2]>) {
    let times = track.times();
    let keys = key_indices(times, xs);
    let mut tangents = Vec::new();
    if track.interpolation() == Interpolation::CubicSpline {
        let v = track.values();
        let (lo, hi) = (xs[0], xs[xs.len() - 1]);
        for (k, &t) in times.iter().enumerate() {
            if !(lo..=hi).contains(&t) {
                continue;
            }
            let Ok(i) = xs.binary_search_by(|x| x.total_cmp(&t)) else {
                continue;
            };
            let value = ys[i];
            if k > 0 {
                let d = (t - times[k - 1]) / 3.0;
                let a = component(v[3 * k]);
                tangents.push([(t - d, value - a * d), (t, value)]);
            }
            if k + 1 < times.len() {
                let d = (times[k + 1] - t) / 3.0;
                let b = component(v[3 * k + 2]);
                tangents.push([(t, value), (t + d, value + b * d)]);
            }
        }
    }
    (keys, tangents)
}

/// An interpolation method of [`compare_chart`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compare {
    /// Component-wise lerp, not normalised (its rotation is nlerp's; its norm dips).
    Lerp,
    /// Normalised lerp.
    Nlerp,
    /// Spherical linear interpolation, key to key.
    Slerp,
    /// Shoemake's squad through all keys ([`Squad`]).
    Squad,
}

impl Compare {
    /// Parses `lerp`, `nlerp`, `slerp` or `squad`; `None` for another name.
    #[must_use]
    pub fn parse(name: &str) -> Option<Compare> {
        Some(match name {
            "lerp" => Compare::Lerp,
            "nlerp" => Compare::Nlerp,
            "slerp" => Compare::Slerp,
            "squad" => Compare::Squad,
            _ => return None,
        })
    }

    /// The method's name as parsed.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Compare::Lerp => "lerp",
            Compare::Nlerp => "nlerp",
            Compare::Slerp => "slerp",
            Compare::Squad => "squad",
        }
    }
}

/// The rotation angle (rad, in `[0, π]`) of the rotation `r` (normalised here) away from `q0`.
fn angle_from(q0: Quat, r: Quat) -> f64 {
    let d = q0.conjugate() * r.normalize();
    2.0 * d.xyz().length().atan2(d.w.abs())
}

/// The chart that compares `methods` over `u` in `[0, 1]` (`samples + 1` values `i / samples`)
/// through `keys` (`(x, y, z, w)`, at least 2, at `u = k / (n - 1)`): three panels, the angle
/// of the interpolated rotation away from the first key (rad), its angular speed `|ω|` per unit
/// of `u` (rad), and the quaternion's norm. Lines are named `"<method> angle"`, `"<method>
/// speed"`, `"<method> norm"`.
///
/// lerp, nlerp and slerp run key to key ([`interpolate_pair`], the short way); squad runs through
/// all keys at once.
///
/// # Errors
/// Fewer than 2 keys, a non-finite or zero key, `samples` 0, or an engine error (nlerp between
/// opposite rotations).
pub fn compare_chart(
    methods: &[Compare],
    keys: &[[f64; 4]],
    samples: usize,
) -> Result<Chart, Error> {
    if keys.len() < 2 || samples == 0 {
        return Err(Error::InvalidArgument {
            what: "keys",
            message: format!(
                "expected at least 2 rotations and 1 sample, got {} and {samples}",
                keys.len()
            ),
        });
    }
    let segs = keys.len() - 1;
    let us: Vec<f64> = (0..=samples).map(|i| i as f64 / samples as f64).collect();
    let key_u: Vec<f64> = (0..keys.len()).map(|k| k as f64 / segs as f64).collect();
    let squad = Squad::new(&key_u, keys)?;
    let q0 = Quat::from_array(keys[0]).normalize();
    let key_idx: Vec<usize> = key_u
        .iter()
        .filter_map(|u| us.binary_search_by(|x| x.total_cmp(u)).ok())
        .collect();
    let mut panels = vec![
        Panel {
            y_label: "angle from the first key (rad)".to_string(),
            lines: Vec::new(),
        },
        Panel {
            y_label: "angular speed (rad per unit u)".to_string(),
            lines: Vec::new(),
        },
        Panel {
            y_label: "quaternion norm".to_string(),
            lines: Vec::new(),
        },
    ];
    for &m in methods {
        let mut rot = vec![[0.0; 4]; us.len()];
        let mut omega = vec![[0.0; 3]; us.len()];
        if m == Compare::Squad {
            squad.eval(&us, &mut rot, Extrapolate::Clamp)?;
            squad.eval_angular_velocity(&us, &mut omega, Frame::World, Extrapolate::Clamp)?;
        } else {
            let method = match m {
                Compare::Lerp => Method::Lerp,
                Compare::Nlerp => Method::Nlerp,
                _ => Method::Slerp,
            };
            for (i, &u) in us.iter().enumerate() {
                // The segment of u (the last key belongs to the last segment).
                let s = ((u * segs as f64).floor() as usize).min(segs - 1);
                let a = u * segs as f64 - s as f64;
                let (mut r, mut w) = ([[0.0; 4]], [[0.0; 3]]);
                interpolate_pair(
                    method,
                    Path::Shortest,
                    keys[s],
                    keys[s + 1],
                    &[a],
                    &mut r,
                    Some(&mut w),
                )?;
                rot[i] = r[0];
                // Per unit of u: each segment spans 1/segs of it.
                omega[i] = (Vec3::from_array(w[0]) * segs as f64).to_array();
            }
        }
        let name = m.name();
        let quats: Vec<Quat> = rot.iter().map(|r| Quat::from_array(*r)).collect();
        let series = [
            (
                "angle",
                quats.iter().map(|&r| angle_from(q0, r)).collect::<Vec<_>>(),
            ),
            (
                "speed",
                omega
                    .iter()
                    .map(|w| Vec3::from_array(*w).length())
                    .collect(),
            ),
            ("norm", quats.iter().map(|r| r.length()).collect()),
        ];
        for (panel, (what, ys)) in panels.iter_mut().zip(series) {
            panel.lines.push(Line {
                name: format!("{name} {what}"),
                ys,
                keys: if what == "angle" {
                    key_idx.clone()
                } else {
                    Vec::new()
                },
                tangents: Vec::new(),
            });
        }
    }
    let names: Vec<&str> = methods.iter().map(|m| m.name()).collect();
    Ok(Chart {
        title: format!("{} through {} rotations", names.join(" vs "), keys.len()),
        x_label: "u".to_string(),
        x_name: "u".to_string(),
        xs: us,
        panels,
        marks: Vec::new(),
    })
}

/// The middle angle's sweep of [`gimbal_chart`], degrees: 60° either side of a lock (90° for
/// Tait-Bryan sequences, 180° for proper Euler ones), starting inside [`quat_to_euler`]'s range
/// so that the continuous angles follow the sweep.
#[must_use]
pub fn gimbal_sweep(seq: EulerSequence) -> (f64, f64) {
    if seq.is_proper() {
        (120.0, 240.0)
    } else {
        (30.0, 150.0)
    }
}

/// Euler angles through gimbal lock: the rotation `R(s) = from_euler(seq, a, b, c)` with the
/// middle angle `b` swept over [`gimbal_sweep`] (`samples + 1` values) and `a = 20° + 40° s`,
/// `c = -10° + 60° s` (`s` from 0 to 1) turning too. The first panel is what
/// [`quat_to_euler`] reads back from `R(s)` (scipy's ranges: past the lock the middle angle
/// folds back and the others jump by 180°); the second is the same made continuous by
/// [`euler_make_continuous`]. Degrees, x the swept middle angle; marks where `quat_to_euler`
/// reports gimbal lock. Lines named by [`euler_component`] (`"x1"`, `"y2"`,
/// `"z3"` for `XYZ`) and `"x1 continuous"`, ...
///
/// # Errors
/// `samples` 0.
pub fn gimbal_chart(seq: EulerSequence, samples: usize) -> Result<Chart, Error> {
    if samples == 0 {
        return Err(Error::InvalidArgument {
            what: "samples",
            message: "expected at least 1 sample, got 0".to_string(),
        });
    }
    let (b0, b1) = gimbal_sweep(seq);
    let ss: Vec<f64> = (0..=samples).map(|i| i as f64 / samples as f64).collect();
    let xs: Vec<f64> = ss.iter().map(|&s| b0 + (b1 - b0) * s).collect();
    let mut raw = Vec::with_capacity(ss.len());
    let mut marks = Vec::new();
    for (&s, &b) in ss.iter().zip(&xs) {
        let q = from_euler(
            seq,
            (20.0 + 40.0 * s).to_radians(),
            b.to_radians(),
            (-10.0 + 60.0 * s).to_radians(),
        );
        let (e, lock) = quat_to_euler(seq, q.to_array());
        if lock {
            marks.push(Mark {
                x: b,
                label: "gimbal lock".to_string(),
            });
        }
        raw.push(e);
    }
    let mut cont = raw.clone();
    euler_make_continuous(seq, &mut cont);
    let comp = |i: usize| euler_component(seq, i);
    let lines = |rows: &[[f64; 3]], suffix: &str| -> Vec<Line> {
        (0..3)
            .map(|i| Line {
                name: format!("{}{suffix}", comp(i)),
                ys: rows.iter().map(|r| r[i].to_degrees()).collect(),
                keys: Vec::new(),
                tangents: Vec::new(),
            })
            .collect()
    };
    Ok(Chart {
        title: format!("{} Euler angles through gimbal lock", seq.name()),
        x_label: "middle angle swept (deg)".to_string(),
        x_name: "sweep".to_string(),
        xs,
        panels: vec![
            Panel {
                y_label: "quat_to_euler (deg)".to_string(),
                lines: lines(&raw, ""),
            },
            Panel {
                y_label: "continuous (deg)".to_string(),
                lines: lines(&cont, " continuous"),
            },
        ],
        marks,
    })
}
