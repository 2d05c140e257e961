// This file and everything under `src/real/` is compiled twice, as `marey::f32` and `marey::f64`
// (see `src/f32.rs` and `src/f64.rs`). Write code against `Real`, `Vec3`, `Quat`, ... from the
// prelude, never against a concrete float type; float literals take their type from context.

/// The names every shared module uses.
#[allow(unused_imports)]
pub(crate) mod prelude {
    pub(crate) use super::super::{consts, Mat3, Mat4, Quat, Real, Vec2, Vec3, Vec4};
    pub(crate) use super::wide;
    pub(crate) use crate::error::{check_finite, check_finite_rows, check_len, Error, Result};
}

/// A value as `f64`, the precision [`Error`](crate::Error) and the anim warnings store numbers in
/// (generic, so that it is no "useless conversion" in the f64 build). The one definition: every
/// module takes it from the prelude.
pub(crate) fn wide<T: Into<f64>>(x: T) -> f64 {
    x.into()
}

pub mod align;
pub mod anim;
pub mod axis_angle;
pub mod batch;
pub mod complex;
pub mod curve;
pub mod deform;
pub mod euler;
pub mod fastmath;
pub mod ik;
pub mod interp;
pub mod matrix;
pub mod mean;
pub mod quat;
pub mod spline;
pub mod squad;
