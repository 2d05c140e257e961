//! [`bake`]: inverse kinematics over a clip. The clip is sampled at a frame rate; on every frame
//! a solver corrects one chain toward a [`BakeGoal`] (keep the tip planted where it was, or
//! follow a moving target), blended with the clip's pose by a weight; the frames become a new
//! [`RawClip`] (linear tracks, addressed by raw joint index as importers give them) that
//! [`Clip::from_raw`] accepts and exporters save.
//!
//! Every joint the clip animates, and every chain joint, gets a translation, rotation and scale
//! track with one key per frame; morph-weight tracks are copied unchanged.

use super::super::anim::{
    frame_times, Clip, Interpolation, RawClip, RawMorphTrack, RawTrack, Skeleton,
};
use super::super::prelude::*;
use super::{solve, Chain, IkOptions, IkResult, Target, TwoBoneIk, Workspace};

/// What the chain's tip should do over the clip (model space).
#[derive(Clone, Debug, PartialEq)]
pub enum BakeGoal {
    /// Foot planting: from clip time `start` to `end` (seconds) keep the tip at `position`, or,
    /// for `None`, where the clip puts it at `start`.
    Plant {
        /// First time planted (seconds, clip time).
        start: Real,
        /// Last time planted (≥ `start`).
        end: Real,
        /// Where to keep the tip; `None`: its position in the clip at `start`.
        position: Option<Vec3>,
    },
    /// Reach for a moving target keyed at `times` (strictly increasing, seconds): linear between
    /// keys, held before the first and after the last.
    Follow {
        /// Key times.
        times: Vec<Real>,
        /// The target at each key time.
        targets: Vec<Vec3>,
    },
}

/// How to bake.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BakeOptions {
    /// Output frames per second (> 0); 30 by default. Frames run from the clip's first key time
    /// to its last, both included.
    pub frame_rate: Real,
    /// IK/FK blend in `[0, 1]`: 1 (default) is the solved pose, 0 the clip's.
    pub weight: Real,
    /// For [`BakeGoal::Plant`]: seconds over which the weight ramps up before `start` and down
    /// after `end` (0 by default: a hard switch).
    pub fade: Real,
    /// `Some`: the analytic two-bone solver (the chain must have 3 joints) with this job's pole,
    /// mid axis, twist and soften (its target and weight are set per frame). `None` (default):
    /// the iterative solver of `options`.
    pub two_bone: Option<TwoBoneIk>,
    /// The iterative solver and its options (its `weight` is set per frame).
    pub options: IkOptions,
    /// Model matrix above the skeleton's roots; the identity by default.
    pub root: Mat4,
}

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions {
            frame_rate: 30.0,
            weight: 1.0,
            fade: 0.0,
            two_bone: None,
            options: IkOptions::default(),
            root: Mat4::IDENTITY,
        }
    }
}

/// The baked clip and what each frame achieved.
#[derive(Clone, Debug, PartialEq)]
pub struct Baked {
    /// The new clip.
    pub clip: RawClip,
    /// The frame times (seconds).
    pub times: Vec<Real>,
    /// Per frame: the solve's result, `None` where the goal was inactive (weight 0).
    pub results: Vec<Option<IkResult>>,
}

fn invalid(what: &'static str, message: String) -> Error {
    Error::InvalidArgument { what, message }
}

fn check(goal: &BakeGoal, o: &BakeOptions) -> Result<()> {
    check_finite("frame_rate", &[o.frame_rate, o.weight, o.fade])?;
    check_finite("root", &o.root.to_cols_array())?;
    if o.frame_rate <= 0.0 {
        return Err(invalid(
            "frame_rate",
            format!("expected > 0, got {}", o.frame_rate),
        ));
    }
    if !(0.0..=1.0).contains(&o.weight) {
        return Err(invalid(
            "weight",
            format!("expected 0 <= weight <= 1, got {}", o.weight),
        ));
    }
    if o.fade < 0.0 {
        return Err(invalid("fade", format!("expected >= 0, got {}", o.fade)));
    }
    match goal {
        BakeGoal::Plant {
            start,
            end,
            position,
        } => {
            check_finite("plant range", &[*start, *end])?;
            if end < start {
                return Err(invalid(
                    "plant range",
                    format!("end {end} before start {start}"),
                ));
            }
            if let Some(p) = position {
                check_finite("plant position", &p.to_array())?;
            }
        }
        BakeGoal::Follow { times, targets } => {
            check_len("targets", targets.len(), times.len(), false)?;
            if times.is_empty() {
                return Err(Error::TooFewKeys {
                    what: "times",
                    needed: 1,
                    found: 0,
                });
            }
            check_finite("times", times)?;
            for (i, t) in targets.iter().enumerate() {
                check_finite("targets", &t.to_array()).map_err(|_| Error::NonFinite {
                    what: "targets",
                    index: i,
                    value: f64::NAN,
                })?;
            }
            if let Some(i) = (1..times.len()).find(|&i| times[i] <= times[i - 1]) {
                return Err(Error::NotIncreasing {
                    what: "times",
                    index: i,
                    previous: wide(times[i - 1]),
                    value: wide(times[i]),
                });
            }
        }
    }
    Ok(())
}

/// The goal's target and weight factor at time `t` (`plant` is the resolved plant position).
fn goal_at(goal: &BakeGoal, plant: Vec3, fade: Real, t: Real) -> (Vec3, Real) {
    match goal {
        BakeGoal::Plant { start, end, .. } => {
            let w = if t >= *start && t <= *end {
                1.0
            } else if fade > 0.0 && t < *start && t > start - fade {
                1.0 - (start - t) / fade
            } else if fade > 0.0 && t > *end && t < end + fade {
                1.0 - (t - end) / fade
            } else {
                0.0
            };
            // Smoothstep, so the blend starts and ends with zero velocity.
            (plant, w * w * (3.0 - 2.0 * w))
        }
        BakeGoal::Follow { times, targets } => {
            let n = times.len();
            let p = if t <= times[0] {
                targets[0]
            } else if t >= times[n - 1] {
                targets[n - 1]
            } else {
                let i = times.partition_point(|&x| x <= t).max(1);
                let s = (t - times[i - 1]) / (times[i] - times[i - 1]);
                targets[i - 1].lerp(targets[i], s)
            };
            (p, 1.0)
        }
    }
}

/// Applies a solver to `chain` on every frame of `clip` (see the module docs).
///
/// # Errors
/// [`Error::InvalidArgument`] for a clip of another skeleton, bad options or goal (frame rate
/// ≤ 0, weight outside `[0, 1]`, `end < start`), a two-bone bake on a chain not of 3 joints;
/// [`Error::NotIncreasing`] / [`Error::TooFewKeys`] / [`Error::Length`] for a bad target track;
/// the errors of the solvers.
pub fn bake(
    skeleton: &Skeleton,
    clip: &Clip,
    chain: &Chain,
    goal: &BakeGoal,
    options: &BakeOptions,
) -> Result<Baked> {
    check(goal, options)?;
    options.options.check()?;
    let n = skeleton.num_joints();
    if clip.num_joints() != n {
        return Err(invalid(
            "clip",
            format!(
                "clip built for {} joints, skeleton has {n}",
                clip.num_joints()
            ),
        ));
    }
    chain.check_skeleton(skeleton)?;
    if options.two_bone.is_some() && chain.len() != 3 {
        return Err(invalid(
            "chain",
            format!("the two-bone solver needs 3 joints, got {}", chain.len()),
        ));
    }
    let (t0, t1) = (clip.start(), clip.duration().max(clip.start()));
    let times = frame_times(t0, t1, options.frame_rate);
    let frames = times.len();
    let rest = skeleton.rest_pose();
    let mut pose = rest.to_vec();
    let mut ws = Workspace::default();
    let mut models = vec![Mat4::IDENTITY; n];
    let plant = match goal {
        BakeGoal::Plant {
            position: Some(p), ..
        } => *p,
        BakeGoal::Plant { start, .. } => {
            clip.sample(start.clamp(t0, t1), rest, &mut pose)?;
            super::super::anim::local_to_model(skeleton, &pose, options.root, &mut models)?;
            models[chain.tip()].w_axis.truncate()
        }
        BakeGoal::Follow { .. } => Vec3::ZERO,
    };
    let animated: Vec<usize> = (0..n)
        .filter(|&j| {
            clip.translation(j).is_some()
                || clip.rotation(j).is_some()
                || clip.scale(j).is_some()
                || chain.joints().contains(&j)
        })
        .collect();
    fn track<T>(skeleton: &Skeleton, j: usize, times: &[Real]) -> RawTrack<T> {
        RawTrack {
            joint: skeleton.raw_index(j),
            interpolation: Interpolation::Linear,
            times: times.to_vec(),
            values: Vec::with_capacity(times.len()),
        }
    }
    let mut tr: Vec<RawTrack<Vec3>> = animated
        .iter()
        .map(|&j| track(skeleton, j, &times))
        .collect();
    let mut rot: Vec<RawTrack<Quat>> = animated
        .iter()
        .map(|&j| track(skeleton, j, &times))
        .collect();
    let mut sc: Vec<RawTrack<Vec3>> = animated
        .iter()
        .map(|&j| track(skeleton, j, &times))
        .collect();
    let mut results = Vec::with_capacity(frames);
    let mut solved = vec![Quat::IDENTITY; chain.len()];
    for &t in &times {
        clip.sample(t, rest, &mut pose)?;
        let (target, factor) = goal_at(goal, plant, options.fade, t);
        let weight = options.weight * factor;
        let result = if weight > 0.0 {
            Some(if let Some(job) = options.two_bone {
                let job = TwoBoneIk {
                    target,
                    weight,
                    ..job
                };
                let r = job.solve(skeleton, chain, &pose, options.root, &mut ws, &mut solved)?;
                IkResult {
                    reached: r.reached,
                    error: r.error,
                    rotation_error: 0.0,
                    iterations: 1,
                }
            } else {
                let o = IkOptions {
                    weight,
                    ..options.options
                };
                solve(
                    skeleton,
                    chain,
                    &pose,
                    options.root,
                    &Target::position(target),
                    &o,
                    &mut ws,
                    &mut solved,
                )?
            })
        } else {
            None
        };
        if result.is_some() {
            chain.apply(&solved, &mut pose)?;
        }
        results.push(result);
        for (i, &j) in animated.iter().enumerate() {
            tr[i].values.push(pose[j].translation);
            rot[i].values.push(pose[j].rotation);
            sc[i].values.push(pose[j].scale);
        }
    }
    let weights = clip
        .morph_tracks()
        .iter()
        .map(|m| RawMorphTrack {
            node: m.node,
            interpolation: m.interpolation(),
            times: m.times().to_vec(),
            count: m.count(),
            values: m.values().to_vec(),
        })
        .collect();
    Ok(Baked {
        clip: RawClip {
            name: format!("{} (ik)", clip.name()),
            translations: tr,
            rotations: rot,
            scales: sc,
            weights,
        },
        times,
        results,
    })
}
