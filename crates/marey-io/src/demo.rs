//! [`walker`]: a character built in code, a [`Scene`] like any loaded file, so that every
//! command and Python can use it without a file.
//!
//! - **Skeleton**: 21 joints (hips at the root; spine, chest, neck, head; shoulder, upper arm,
//!   forearm and hand per side; thigh, shin, foot and toe per side) and one more root node,
//!   `body`, that draws the mesh. The rest pose stands at the origin, facing +z, y up, in metres,
//!   with every rest rotation the identity, arms hanging.
//! - **Mesh**: one capsule per bone (rings of [`SEGMENTS`] vertices: three on each cap, three
//!   along the bone, and a pole at each end), with normals and counter-clockwise triangles, bound
//!   in the rest pose. Each vertex belongs to its bone and blends smoothly into the bone at
//!   either end over [`BLEND`] of the capsule's radius on each side of the joint (half and half
//!   at the joint itself); weights sum to 1.
//! - **Skin**: the 21 joints, inverse bind matrices the inverses of their rest world matrices.
//! - **Clips**: [`WALK_KEYS`], two walk cycles of [`CYCLE`] seconds keyed by hand as CUBICSPLINE
//!   (Hermite) tracks, eight keys a cycle with Catmull-Rom tangents: the hips move forward at
//!   [`SPEED`] with a bob and a sway, the pelvis twists against the chest, legs and arms swing in
//!   opposition, knees bend in swing. Then [`WALK`]: the same clip with each foot planted by the
//!   two-bone IK during each stance phase (left foot from phase 0 to [`STANCE`] of each cycle,
//!   the right half a cycle later) with [`marey::f64::ik::bake()`] at [`FRAME_RATE`], so the
//!   planted ankle stays exactly where it touched the ground ([`ANKLE_HEIGHT`] above it); the
//!   IK's weight ramps in and out over [`FADE`] on either side, so the foot does not jump.
//!
//! Everything is computed, nothing read: the same call gives the same bits.
//!
//! ```
//! let scene = marey_io::demo::walker()?;
//! assert_eq!(scene.skins[0].joints().len(), 21);
//! let walk = scene.clip(marey_io::demo::WALK).expect("the planted walk");
//! assert_eq!(walk.duration(), 2.0);
//! # Ok::<(), marey_io::Error>(())
//! ```

use marey::f64::anim::{
    local_to_model, Clip, Interpolation, RawClip, RawJoint, RawSkeleton, RawSkin, RawTrack,
    Skeleton, Skin,
};
use marey::f64::ik::{bake, BakeGoal, BakeOptions, Chain, TwoBoneIk};
use marey::f64::{Mat4, Quat, Vec3};

use crate::error::{Error, Result};
use crate::mesh::{Influences, Mesh, Primitive, Topology};
use crate::scene::{MeshInstance, Scene, SceneRoots, Source};

/// The name of the planted walk (clip 0).
pub const WALK: &str = "walk";
/// The name of the keyed walk before planting (clip 1): CUBICSPLINE tracks only.
pub const WALK_KEYS: &str = "walk keys";
/// Seconds per walk cycle (two steps).
pub const CYCLE: f64 = 1.0;
/// Walk cycles in the clips.
pub const CYCLES: usize = 2;
/// Forward speed of the hips, metres per second (+z).
pub const SPEED: f64 = 0.95;
/// The fraction of a cycle each foot is on the ground, from its heel strike.
pub const STANCE: f64 = 0.6;
/// Height of the ankle joint above the ground, metres, in the rest pose and where planted.
pub const ANKLE_HEIGHT: f64 = 0.06;
/// Seconds over which each plant's IK weight ramps up before heel strike and down after toe-off.
pub const FADE: f64 = 0.1;
/// Frames per second of the planted clip.
pub const FRAME_RATE: f64 = 30.0;
/// Vertices around each capsule ring.
pub const SEGMENTS: usize = 12;
/// Half-width of the weight blend across a joint, as a fraction of the capsule's radius.
pub const BLEND: f64 = 1.0;

/// Keys per cycle.
const KEYS: i64 = 8;

/// One joint: name, parent (raw index), offset from the parent (metres).
struct JointSpec {
    name: &'static str,
    parent: Option<usize>,
    offset: [f64; 3],
}

const fn j(name: &'static str, parent: Option<usize>, offset: [f64; 3]) -> JointSpec {
    JointSpec {
        name,
        parent,
        offset,
    }
}

/// The skeleton, raw index = position. Hips at 0.97 m: the ankles at [`ANKLE_HEIGHT`].
const JOINTS: [JointSpec; 21] = [
    j("hips", None, [0.0, 0.97, 0.0]),
    j("spine", Some(0), [0.0, 0.12, 0.0]),
    j("chest", Some(1), [0.0, 0.2, 0.0]),
    j("neck", Some(2), [0.0, 0.22, 0.0]),
    j("head", Some(3), [0.0, 0.1, 0.0]),
    j("shoulder_l", Some(2), [0.06, 0.18, 0.0]),
    j("upper_arm_l", Some(5), [0.13, 0.0, 0.0]),
    j("forearm_l", Some(6), [0.0, -0.28, 0.0]),
    j("hand_l", Some(7), [0.0, -0.25, 0.0]),
    j("shoulder_r", Some(2), [-0.06, 0.18, 0.0]),
    j("upper_arm_r", Some(9), [-0.13, 0.0, 0.0]),
    j("forearm_r", Some(10), [0.0, -0.28, 0.0]),
    j("hand_r", Some(11), [0.0, -0.25, 0.0]),
    j("thigh_l", Some(0), [0.1, -0.05, 0.0]),
    j("shin_l", Some(13), [0.0, -0.44, 0.0]),
    j("foot_l", Some(14), [0.0, -0.42, 0.0]),
    j("toe_l", Some(15), [0.0, -0.03, 0.13]),
    j("thigh_r", Some(0), [-0.1, -0.05, 0.0]),
    j("shin_r", Some(17), [0.0, -0.44, 0.0]),
    j("foot_r", Some(18), [0.0, -0.42, 0.0]),
    j("toe_r", Some(19), [0.0, -0.03, 0.13]),
];

/// One capsule: the joint it belongs to (raw index), where it ends (a child joint, which it
/// blends into, or a free end given as an offset in the joint's frame) and its radius (metres).
struct BoneSpec {
    joint: usize,
    end: End,
    radius: f64,
}

enum End {
    Joint(usize),
    Free([f64; 3]),
}

const fn b(joint: usize, end: End, radius: f64) -> BoneSpec {
    BoneSpec { joint, end, radius }
}

const BONES: [BoneSpec; 21] = [
    b(0, End::Joint(1), 0.13),
    b(1, End::Joint(2), 0.12),
    b(2, End::Joint(3), 0.14),
    b(3, End::Joint(4), 0.05),
    b(4, End::Free([0.0, 0.16, 0.02]), 0.1),
    b(5, End::Joint(6), 0.055),
    b(6, End::Joint(7), 0.05),
    b(7, End::Joint(8), 0.042),
    b(8, End::Free([0.0, -0.08, 0.0]), 0.035),
    b(9, End::Joint(10), 0.055),
    b(10, End::Joint(11), 0.05),
    b(11, End::Joint(12), 0.042),
    b(12, End::Free([0.0, -0.08, 0.0]), 0.035),
    b(13, End::Joint(14), 0.075),
    b(14, End::Joint(15), 0.055),
    b(15, End::Joint(16), 0.035),
    b(16, End::Free([0.0, 0.0, 0.05]), 0.025),
    b(17, End::Joint(18), 0.075),
    b(18, End::Joint(19), 0.055),
    b(19, End::Joint(20), 0.035),
    b(20, End::Free([0.0, 0.0, 0.05]), 0.025),
];

/// The raw index of the mesh node `body` (after the joints).
const BODY: usize = JOINTS.len();

/// The left leg's keys over one cycle, degrees, from the left heel strike: the thigh's pitch
/// (+ swings the leg back), the knee's bend (+ bends it), and the ankle's pitch (+ points the
/// toe down) added to what keeps the foot level.
const THIGH: [f64; 8] = [-22.0, -14.0, -6.0, 0.0, 4.0, 8.0, -4.0, -20.0];
const KNEE: [f64; 8] = [5.0, 12.0, 8.0, 5.0, 10.0, 35.0, 60.0, 35.0];
const ANKLE: [f64; 8] = [0.0, 0.0, 0.0, 0.0, 0.0, 15.0, 0.0, -5.0];

/// The seconds between keys.
fn key_step() -> f64 {
    CYCLE / KEYS as f64
}

/// The phase (fraction of a cycle) of key `k`.
fn phase(k: i64) -> f64 {
    k.rem_euclid(KEYS) as f64 / KEYS as f64
}

/// The entry of a one-cycle table for key `k`, shifted by `shift` keys (the right side runs
/// half a cycle after the left).
fn table(t: &[f64; 8], k: i64, shift: i64) -> f64 {
    t[(k + shift).rem_euclid(KEYS) as usize]
}

/// A Hermite track of `keys + 1` keys over the clip, values `f(k)` for key `k` and Catmull-Rom
/// slopes `(f(k + 1) - f(k - 1)) / 2Δ` (the neighbours past the ends follow the cycle).
fn hermite<T: Copy>(
    joint: usize,
    f: impl Fn(i64) -> f64,
    value: impl Fn(f64) -> T,
    slope: impl Fn(f64, f64) -> T,
) -> RawTrack<T> {
    let dt = key_step();
    let n = KEYS * CYCLES as i64;
    let mut times = Vec::new();
    let mut values = Vec::new();
    for k in 0..=n {
        let (v, d) = (f(k), (f(k + 1) - f(k - 1)) / (2.0 * dt));
        times.push(k as f64 * dt);
        values.extend([slope(v, d), value(v), slope(v, d)]);
    }
    RawTrack {
        joint,
        interpolation: Interpolation::CubicSpline,
        times,
        values,
    }
}

/// A rotation track about `axis` by `f(k)` degrees: the quaternion and its time derivative.
fn turn(joint: usize, axis: Vec3, f: impl Fn(i64) -> f64) -> RawTrack<Quat> {
    hermite(
        joint,
        |k| f(k).to_radians(),
        |a| Quat::from_axis_angle(axis, a),
        // d/dt (sin(a/2) n, cos(a/2)) = a'/2 (cos(a/2) n, -sin(a/2)).
        |a, da| {
            let (s, c) = (0.5 * a).sin_cos();
            let v = axis * (0.5 * da * c);
            Quat::from_xyzw(v.x, v.y, v.z, -0.5 * da * s)
        },
    )
}

/// The keyed walk (module docs).
fn keyed_walk() -> RawClip {
    use std::f64::consts::TAU;
    let dt = key_step();
    let cos = |k: i64, shift: f64| (TAU * (phase(k) - shift)).cos();
    // x sways over the stance foot, y is highest at mid-stance, z moves on at SPEED.
    let (mut times, mut values) = (Vec::new(), Vec::new());
    for k in 0..=KEYS * CYCLES as i64 {
        let p = |k: i64| {
            Vec3::new(
                0.015 * cos(k, 0.25),
                0.915 + 0.01 * (2.0 * TAU * (phase(k) - 0.25)).cos(),
                SPEED * dt * k as f64,
            )
        };
        let d = (p(k + 1) - p(k - 1)) / (2.0 * dt);
        times.push(k as f64 * dt);
        values.extend([d, p(k), d]);
    }
    let hips = RawTrack {
        joint: 0,
        interpolation: Interpolation::CubicSpline,
        times,
        values,
    };
    let leg = |shift: i64, thigh: usize| {
        let t = move |k: i64| table(&THIGH, k, shift);
        let n = move |k: i64| table(&KNEE, k, shift);
        let a = move |k: i64| table(&ANKLE, k, shift) - t(k) - n(k);
        [
            turn(thigh, Vec3::X, t),
            turn(thigh + 1, Vec3::X, n),
            turn(thigh + 2, Vec3::X, a),
        ]
    };
    let mut rotations = vec![
        turn(0, Vec3::Y, move |k| -6.0 * cos(k, 0.0)),
        turn(2, Vec3::Y, move |k| 10.0 * cos(k, 0.0)),
        turn(6, Vec3::X, move |k| 18.0 * cos(k, 0.0)),
        turn(7, Vec3::X, move |k| -20.0 + 10.0 * cos(k, 0.0)),
        turn(10, Vec3::X, move |k| -18.0 * cos(k, 0.0)),
        turn(11, Vec3::X, move |k| -20.0 - 10.0 * cos(k, 0.0)),
    ];
    rotations.extend(leg(0, 13));
    rotations.extend(leg(KEYS / 2, 17));
    RawClip {
        name: WALK_KEYS.to_string(),
        translations: vec![hips],
        rotations,
        scales: Vec::new(),
        weights: Vec::new(),
    }
}

/// The stance phases of the foot whose heel strikes at phase `offset` of each cycle, clipped to
/// the clip: `(start, end)` in seconds.
fn stances(offset: f64) -> Vec<(f64, f64)> {
    let end = CYCLE * CYCLES as f64;
    (-1..=CYCLES as i64)
        .map(|c| {
            let s = (c as f64 + offset) * CYCLE;
            (s.max(0.0), (s + STANCE * CYCLE).min(end))
        })
        .filter(|(s, e)| e > s)
        .collect()
}

/// Every stance phase of both feet: `(foot's raw index, thigh's raw index, start, end)`.
#[must_use]
pub fn stance_phases() -> Vec<(usize, usize, f64, f64)> {
    let mut all: Vec<(usize, usize, f64, f64)> = Vec::new();
    for (foot, thigh, offset) in [(15, 13, 0.0), (19, 17, 0.5)] {
        all.extend(
            stances(offset)
                .into_iter()
                .map(|(s, e)| (foot, thigh, s, e)),
        );
    }
    all
}

fn engine(context: &str) -> impl Fn(marey::Error) -> Error + '_ {
    move |source| Error::Engine {
        path: "demo".into(),
        context: context.to_string(),
        source,
    }
}

/// The keyed clip with the feet planted (module docs).
fn planted(skeleton: &Skeleton, keyed: &Clip) -> Result<Clip> {
    let mut clip = keyed.clone();
    let rest = skeleton.rest_pose();
    let mut pose = rest.to_vec();
    let mut models = vec![Mat4::IDENTITY; skeleton.num_joints()];
    let rt = |raw: usize| skeleton.from_raw_index(raw).expect("a demo joint");
    for (foot, thigh, start, end) in stance_phases() {
        let (foot, thigh) = (rt(foot), rt(thigh));
        // Plant where the keyed clip puts the ankle at heel strike, on the ground.
        clip.sample(start, rest, &mut pose)
            .map_err(engine("planting the feet"))?;
        local_to_model(skeleton, &pose, Mat4::IDENTITY, &mut models)
            .map_err(engine("planting the feet"))?;
        let at = models[foot].w_axis.truncate();
        let goal = BakeGoal::Plant {
            start,
            end,
            position: Some(Vec3::new(at.x, ANKLE_HEIGHT, at.z)),
        };
        let options = BakeOptions {
            frame_rate: FRAME_RATE,
            fade: FADE,
            two_bone: Some(TwoBoneIk {
                // The knee points forward and bends about its -x axis.
                pole: Vec3::Z,
                mid_axis: -Vec3::X,
                ..TwoBoneIk::new(Vec3::ZERO)
            }),
            ..BakeOptions::default()
        };
        let chain = Chain::new(skeleton, thigh, foot).map_err(engine("planting the feet"))?;
        let baked =
            bake(skeleton, &clip, &chain, &goal, &options).map_err(engine("planting the feet"))?;
        let mut raw = baked.clip;
        raw.name = WALK.to_string();
        clip = Clip::from_raw_owned(raw, skeleton)
            .map_err(engine("planting the feet"))?
            .0;
    }
    Ok(clip)
}

/// The capsules around the rest pose: positions, normals, triangles and influences (module
/// docs), joints as raw indices (the skin lists the joints in raw order).
fn body(models: &[Mat4], skeleton: &Skeleton) -> Primitive {
    let world = |raw: usize| models[skeleton.from_raw_index(raw).expect("a demo joint")];
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut triangles = Vec::new();
    let mut joints = Vec::new();
    let mut weights = Vec::new();
    for bone in &BONES {
        let m = world(bone.joint);
        let a = m.w_axis.truncate();
        let e = match bone.end {
            End::Joint(c) => world(c).w_axis.truncate(),
            End::Free(o) => m.transform_point3(Vec3::from(o)),
        };
        let r = bone.radius;
        let len = (e - a).length();
        let axis = (e - a) / len;
        let side = if axis.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
        let u = axis.cross(side).normalize();
        let v = axis.cross(u);
        // Rings as (distance along the axis from the joint, radius, normal's axial part).
        let mut rings: Vec<(f64, f64, f64)> = Vec::new();
        for deg in [30.0_f64, 60.0, 90.0] {
            let (s, c) = deg.to_radians().sin_cos();
            rings.push((-r * c, r * s, -c));
        }
        for f in [0.25, 0.5, 0.75] {
            rings.push((f * len, r, 0.0));
        }
        for deg in [90.0_f64, 60.0, 30.0] {
            let (s, c) = deg.to_radians().sin_cos();
            rings.push((len + r * c, r * s, c));
        }
        let parent = JOINTS[bone.joint].parent;
        let child = match bone.end {
            End::Joint(c) => Some(c),
            End::Free(_) => None,
        };
        let influence = |d: f64| -> ([u32; 4], [f64; 4]) {
            // The weight of the neighbour across a joint at signed distance x into this bone.
            let across = |x: f64| {
                let w = BLEND * r;
                let s = ((x + w) / (2.0 * w)).clamp(0.0, 1.0);
                1.0 - s * s * (3.0 - 2.0 * s)
            };
            let wp = parent.map_or(0.0, |_| across(d));
            let wc = child.map_or(0.0, |_| across(len - d));
            let ws = (1.0 - wp - wc).max(0.0);
            let sum = ws + wp + wc;
            (
                [
                    bone.joint as u32,
                    parent.unwrap_or(bone.joint) as u32,
                    child.unwrap_or(bone.joint) as u32,
                    bone.joint as u32,
                ],
                [ws / sum, wp / sum, wc / sum, 0.0],
            )
        };
        let first = positions.len() as u32;
        let mut push = |p: Vec3, n: Vec3, d: f64| {
            positions.push(p.to_array());
            normals.push(n.normalize().to_array());
            let (jj, ww) = influence(d);
            joints.push(jj);
            weights.push(ww);
        };
        push(a - axis * r, -axis, -r);
        for &(d, rad, na) in &rings {
            for s in 0..SEGMENTS {
                let t = std::f64::consts::TAU * s as f64 / SEGMENTS as f64;
                let radial = u * t.cos() + v * t.sin();
                let nr = (1.0 - na * na).sqrt();
                push(a + axis * d + radial * rad, radial * nr + axis * na, d);
            }
        }
        push(e + axis * r, axis, len + r);
        let ring = |i: usize, s: usize| first + 1 + (i * SEGMENTS + s % SEGMENTS) as u32;
        let last = first + 1 + (rings.len() * SEGMENTS) as u32;
        for s in 0..SEGMENTS {
            // Counter-clockwise seen from outside: u, v, axis is right-handed.
            triangles.push([first, ring(0, s + 1), ring(0, s)]);
            for i in 0..rings.len() - 1 {
                triangles.push([ring(i, s), ring(i, s + 1), ring(i + 1, s + 1)]);
                triangles.push([ring(i, s), ring(i + 1, s + 1), ring(i + 1, s)]);
            }
            let top = rings.len() - 1;
            triangles.push([last, ring(top, s), ring(top, s + 1)]);
        }
    }
    let influences = Influences {
        per_vertex: 4,
        joints: joints.iter().flatten().copied().collect(),
        weights: weights.iter().flatten().copied().collect(),
    };
    Primitive {
        vertex_count: positions.len(),
        positions,
        normals,
        tangents: Vec::new(),
        topology: Topology::Triangles,
        triangles,
        joints,
        weights,
        influences,
        morph_targets: 0,
        targets: Vec::new(),
    }
}

/// The walking character (module docs): clip 0 [`WALK`] (planted), clip 1 [`WALK_KEYS`]
/// (keyed), skin 0 over the 21 joints, mesh 0 drawn by node `body`.
///
/// # Errors
/// None in practice: an [`Error::Engine`] would mean the engine rejected what this module
/// builds, a bug.
pub fn walker() -> Result<Scene> {
    let mut raw = RawSkeleton {
        joints: JOINTS
            .iter()
            .map(|s| RawJoint::new(s.name).with_translation(Vec3::from(s.offset)))
            .collect(),
    };
    for (i, s) in JOINTS.iter().enumerate() {
        if let Some(p) = s.parent {
            raw.joints[p].children.push(i);
        }
    }
    raw.joints.push(RawJoint::new("body"));
    let (skeleton, _) = Skeleton::from_raw(&raw).map_err(engine("the skeleton"))?;
    let mut models = vec![Mat4::IDENTITY; skeleton.num_joints()];
    local_to_model(&skeleton, skeleton.rest_pose(), Mat4::IDENTITY, &mut models)
        .map_err(engine("the rest pose"))?;
    let skin_joints: Vec<usize> = (0..JOINTS.len()).collect();
    let inverse_bind_matrices = skin_joints
        .iter()
        .map(|&r| models[skeleton.from_raw_index(r).expect("a demo joint")].inverse())
        .collect();
    let skin = Skin::from_raw(
        &RawSkin {
            name: "walker".to_string(),
            joints: skin_joints,
            inverse_bind_matrices,
        },
        &skeleton,
    )
    .map_err(engine("the skin"))?;
    let keyed = Clip::from_raw_owned(keyed_walk(), &skeleton)
        .map_err(engine("the keyed walk"))?
        .0;
    let walk = planted(&skeleton, &keyed)?;
    let mesh = Mesh {
        name: "walker".to_string(),
        primitives: vec![body(&models, &skeleton)],
        weights: Vec::new(),
        target_names: Vec::new(),
    };
    Ok(Scene {
        skeleton,
        clips: vec![walk, keyed],
        skins: vec![skin],
        meshes: vec![mesh],
        mesh_instances: vec![MeshInstance {
            node: BODY,
            mesh: 0,
            skin: Some(0),
        }],
        scenes: vec![SceneRoots {
            name: "walker".to_string(),
            nodes: vec![0, BODY],
        }],
        default_scene: 0,
        warnings: Vec::new(),
        source: Source::Gltf,
        document: None,
    })
}
