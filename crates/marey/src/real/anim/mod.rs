//! Skeletons, clips, sampling, forward kinematics and blending: the runtime of character
//! animation, shaped after ozz-animation.
//!
//! ## Two tiers
//!
//! Importers (glTF, BVH) fill editable, tree-shaped **raw** data in the source's own order:
//! [`RawSkeleton`] (joints with names, children and rest transforms), [`RawClip`] (sparse tracks
//! addressed by raw joint index), [`RawSkin`]. Builders validate it once and turn it into flat,
//! immutable **runtime** data: [`Skeleton`] (depth-first, every parent before its children,
//! `parents: [i16]` with [`NO_PARENT`]), [`Clip`] (one optional track per joint and channel),
//! [`Skin`]. Builders return the repairs they made as [`Warning`]s (non-unit quaternions, which
//! are normalised) instead of printing them. [`Skeleton::raw_index`] and
//! [`Skeleton::from_raw_index`] map between the two orders (e.g. glTF node index to runtime
//! joint).
//!
//! ## Jobs
//!
//! Runtime functions own nothing: they read borrowed data, write caller-owned slices
//! (`&mut [Transform]`, `&mut [Mat4]`), check lengths first and allocate nothing.
//!
//! - [`Clip::sample`] / [`Clip::sample_forward`] (with a [`SamplingCursor`]) / [`Clip::sample_many`]:
//!   clip time to local pose, with glTF 2.0's exact interpolation rules (the formulas are in
//!   [`sample`]); [`Playback`] maps a running clock to clip time with
//!   speed and [`Looping`].
//! - [`blend()`], [`add`], [`additive_delta`], [`cross_fade`]: local poses to a local pose.
//! - [`local_to_model`], [`local_to_model_from`], [`local_to_model_batch`], [`model_positions`]:
//!   local poses to model-space matrices and positions.
//! - [`Skin::skinning_matrices`]: model matrices to skinning matrices.
//!
//! ## A walk through
//!
//! ```
//! use marey::f64::anim::*;
//! use marey::f64::{Mat4, Quat, Vec3};
//! // root -> arm (1 along x) -> hand (1 along x)
//! let mut raw = RawSkeleton::default();
//! raw.joints.push(RawJoint::new("root").with_children(vec![1]));
//! raw.joints.push(RawJoint::new("arm").with_translation(Vec3::X).with_children(vec![2]));
//! raw.joints.push(RawJoint::new("hand").with_translation(Vec3::X));
//! let (skeleton, _) = Skeleton::from_raw(&raw).unwrap();
//!
//! // The arm turns 90° about z over one second.
//! let mut clip = RawClip { name: "wave".into(), ..RawClip::default() };
//! clip.rotations.push(RawTrack {
//!     joint: 1,
//!     interpolation: Interpolation::Linear,
//!     times: vec![0.0, 1.0],
//!     values: vec![Quat::IDENTITY, Quat::from_rotation_z(std::f64::consts::FRAC_PI_2)],
//! });
//! let (clip, _) = Clip::from_raw(&clip, &skeleton).unwrap();
//!
//! let play = Playback { speed: 1.0, looping: Looping::Repeat };
//! let mut cursor = SamplingCursor::new(&clip);
//! let mut pose = vec![Transform::IDENTITY; skeleton.num_joints()];
//! let mut models = vec![Mat4::IDENTITY; skeleton.num_joints()];
//! let mut positions = vec![Vec3::ZERO; skeleton.num_joints()];
//! for frame in 0..=30 {
//!     let t = play.clip_time(frame as f64 / 30.0, clip.duration());
//!     clip.sample_forward(t, &mut cursor, skeleton.rest_pose(), &mut pose).unwrap();
//!     local_to_model(&skeleton, &pose, Mat4::IDENTITY, &mut models).unwrap();
//!     model_positions(&models, &mut positions).unwrap();
//! }
//! // At t = 1 s wraps to 0 (Repeat): the hand is back at (2, 0, 0).
//! assert!((positions[2] - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-12);
//! ```

use super::prelude::*;

pub mod blend;
pub mod clip;
pub mod fk;
pub mod frames;
mod plan;
pub mod playback;
pub mod raw_clip;
pub mod sample;
pub mod skeleton;
pub mod skin;
pub mod slerp;
pub mod transform;
pub mod warning;

pub use blend::{add, additive_delta, blend, cross_fade, Layer};
pub use clip::{Clip, MorphTrack, Track};
pub use fk::{
    local_to_model, local_to_model_batch, local_to_model_from, local_to_model_with, model_positions,
};
pub use frames::frame_times;
pub use playback::{Looping, Playback};
pub use raw_clip::{Interpolation, RawClip, RawMorphTrack, RawTrack};
pub use sample::SamplingCursor;
pub use skeleton::{RawJoint, RawSkeleton, Skeleton, MAX_JOINTS, NO_PARENT};
pub use skin::{RawSkin, Skin};
pub use transform::Transform;
pub use warning::Warning;

/// Builders normalise every rotation they are given; those whose norm differs from 1 by more than
/// this are also reported as [`Warning::NonUnitQuat`] (smaller errors are rounding in the source
/// file, e.g. quaternions stored as f32 or with 6 decimals).
pub const UNIT_TOLERANCE: Real = 1e-4;
