//! marey in `f32`: every engine item, with [`Real`] = `f32`.
//!
//! The code is shared with `marey::f64`: it lives once in `src/real/`.

/// The scalar type of this module.
pub type Real = f32;
pub use glam::{Mat3, Mat4, Quat, Vec2, Vec3, Vec4};

/// Mathematical constants in [`Real`].
pub(crate) use core::f32::consts;

#[path = "real/mod.rs"]
mod real;
pub use real::*;
