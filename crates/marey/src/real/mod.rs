// This file and everything under `src/real/` is compiled twice, as `marey::f32` and `marey::f64`
// (see `src/f32.rs` and `src/f64.rs`). Write code against `Real`, `Vec3`, `Quat`, ... from the
// prelude, never against a concrete float type; float literals take their type from context.

/// The names every shared module uses.
#[allow(unused_imports)]
pub(crate) mod prelude {
    pub(crate) use super::super::{consts, Mat3, Mat4, Quat, Real, Vec2, Vec3, Vec4};
    pub(crate) use crate::error::{check_finite, check_finite_rows, check_len, Error, Result};
}

pub mod align;
pub mod anim;
pub mod axis_angle;
pub mod batch;
pub mod complex;
pub mod curve;
pub mod euler;
pub mod fastmath;
pub mod ik;
pub mod interp;
pub mod matrix;
pub mod mean;
pub mod quat;
pub mod spline;
pub mod squad;
