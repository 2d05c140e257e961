//! # marey
//!
//! A character-animation kinematics engine: rotations in every representation, animation curves,
//! and (in later modules) hierarchies, inverse kinematics and skinning.
//!
//! Every algorithm is written once, in `src/real/`, and compiled twice: [`f64`](mod@f64) for analysis and
//! exact comparison with references, [`f32`](mod@f32) for real-time use. The two modules have the same
//! items; `marey::f64::Quat` is `glam::DQuat`, `marey::f32::Quat` is `glam::Quat`.
//!
//! ## Conventions
//!
//! Stated once, used everywhere:
//!
//! - **Vectors are columns**; a matrix acts on the left: `v' = M v`. glam types store matrices
//!   column-major. Batch functions over plain arrays (`[Real; 9]`) store them **row-major**,
//!   `m[3 * row + col]`, the layout of a C-contiguous numpy `(..., 3, 3)` array.
//! - **Quaternions are `(x, y, z, w)`**, scalar last, as glam, glTF and scipy store them. The unit
//!   quaternion `q = (sin(θ/2) n, cos(θ/2))` rotates by the angle `θ` about the unit axis `n`
//!   (right-hand rule), `v' = q v q⁻¹`. `q` and `-q` are the same rotation.
//! - **Composition**: `p * q` applies `q` first, then `p`, exactly like the matrix product
//!   `M(p) M(q)`.
//! - **Angles are radians**; the coordinate system is right-handed.
//! - **Euler sequences** are written as scipy writes them: three axes from `x`, `y`, `z`, no axis
//!   twice in a row. Upper case (`"XYZ"`) is **intrinsic**: rotate about X, then about the *new*
//!   Y, then the newest Z, which is the matrix `R = Rx(a) Ry(b) Rz(c)`. Lower case (`"xyz"`) is
//!   **extrinsic**: rotate about the fixed x, then fixed y, then fixed z, `R = Rz(c) Ry(b) Rx(a)`.
//!   The six Tait-Bryan sequences use three different axes, the six proper Euler sequences repeat
//!   the first axis last; each is intrinsic or extrinsic, 24 in all.
//! - **Time** is in seconds; curves and splines accept any strictly increasing key times.
//!
//! ## Errors
//!
//! Nothing in marey panics on bad data: non-finite numbers, zero quaternions, wrong lengths,
//! unknown sequences and non-increasing times are [`Error`]s that name the argument, the index of
//! the offending item, the value found and the value expected.

#![deny(missing_docs)]
// `src/real/` is included once per precision (see f32.rs, f64.rs): that is the design.
#![allow(clippy::duplicate_mod)]

pub mod error;
pub mod f32;
pub mod f64;
#[doc(hidden)]
pub mod simd;

pub use error::{Error, Result};
