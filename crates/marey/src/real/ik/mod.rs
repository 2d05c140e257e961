//! Inverse kinematics: joint rotations that bring an effector to a target.
//!
//! Every solver works on a runtime [`Skeleton`](super::anim::Skeleton) and a local pose
//! (`&[Transform]`, as sampling gives it), and returns new local rotations for the joints of a
//! [`Chain`] (root joint down to tip joint), written into a caller-owned `&mut [Quat]`, one per
//! chain joint, root first. Apply them with [`Chain::apply`]. Nothing panics: bad input is an
//! [`Error`](crate::Error); an unreachable target gives the closest pose found and `reached = false`; straight
//! chains, targets on the chain's axis or at its root and zero-length bones give finite results.
//! Solving is deterministic: the same input gives the same output bit for bit.
//!
//! ## Solvers
//!
//! - [`TwoBoneIk`]: analytic, for a chain of three joints (hip, knee, ankle), as ozz-animation's
//!   `IKTwoBoneJob`: target, pole vector, mid-joint axis, twist, soften, weight.
//! - [`AimIk`]: turns one joint so that a forward axis points at a target (look-at), with an up
//!   axis, pole, offset and weight, as ozz's `IKAimJob`.
//! - [`solve()`] with a [`Solver`]: the iterative solvers on chains of any length, for position,
//!   orientation or both ([`Target`]): cyclic coordinate descent ([`Solver::Ccd`]), FABRIK
//!   (Aristidou and Lasenby 2011, [`Solver::Fabrik`]) and the Jacobian family (transpose,
//!   pseudo-inverse, damped least squares with adaptive damping, selectively damped least
//!   squares).
//! - [`solve_multi`]: several effectors on one tree. The Jacobian solvers solve them jointly, with
//!   per-effector weights; CCD and FABRIK solve the chains one after the other in the order given.
//! - [`bake()`]: a solver applied on every frame of a clip (foot planting, reaching for a moving
//!   target), blended with the clip by a weight, giving a new clip.
//!
//! ## Joint limits
//!
//! One model ([`JointLimit`]: hinge, swing-twist cone, Euler ranges) set per chain joint with
//! [`Chain::with_limits`]. Every solver projects every joint onto its limit after every update,
//! and the start pose too, so no returned rotation lies outside (check with
//! [`Chain::violation`]).
//!
//! ```
//! use marey::f64::anim::*;
//! use marey::f64::ik::*;
//! use marey::f64::{Mat4, Quat, Vec3};
//! // root -> a -> b -> tip, unit links along +y, hinges about z.
//! let mut raw = RawSkeleton::default();
//! for i in 0..4 {
//!     let j = RawJoint::new(format!("j{i}")).with_translation(if i > 0 { Vec3::Y } else { Vec3::ZERO });
//!     raw.joints.push(if i < 3 { j.with_children(vec![i + 1]) } else { j });
//! }
//! let (skeleton, _) = Skeleton::from_raw(&raw).unwrap();
//! let hinge = JointLimit::hinge(Vec3::Z, -2.0, 2.0);
//! let chain = Chain::new(&skeleton, 0, 3).unwrap().with_limits(&[hinge]).unwrap();
//! let target = Target::position(Vec3::new(1.5, 1.5, 0.0));
//! let mut ws = Workspace::default();
//! let mut out = [Quat::IDENTITY; 4];
//! let options = IkOptions { solver: Solver::Dls, ..IkOptions::default() };
//! let result = solve(&skeleton, &chain, skeleton.rest_pose(), Mat4::IDENTITY, &target,
//!                    &options, &mut ws, &mut out).unwrap();
//! assert!(result.reached && result.error < 1e-4);
//! assert_eq!(chain.violation(&out).unwrap(), 0.0);
//! ```

pub mod aim;
pub mod bake;
pub mod bench;
pub mod ccd;
pub mod chain;
pub mod fabrik;
pub mod jacobian;
pub mod limits;
pub mod linalg;
pub mod line_search;
pub mod multi;
pub mod options;
pub mod solve;
pub mod state;
pub mod two_bone;

pub use aim::{AimIk, AimResult};
pub use bake::{bake, BakeGoal, BakeOptions, Baked};
pub use bench::{bench_axis, bench_chain, bench_targets, SplitMix64};
pub use chain::Chain;
pub use limits::{angle_between, JointLimit};
pub use multi::{solve_multi, Effector};
pub use options::{IkOptions, IkResult, Solver, Target};
pub use solve::solve;
pub use state::Workspace;
pub use two_bone::{TwoBoneIk, TwoBoneResult};
