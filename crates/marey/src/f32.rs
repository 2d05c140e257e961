//! marey in `f32`: every engine item, with [`Real`] = `f32`.
//!
//! The code is shared with `marey::f64`: it lives once in `src/real/`.

/// The scalar type of this module.
pub type Real = f32;
pub use glam::{Mat3, Mat4, Quat, Vec2, Vec3, Vec4};

/// A `Vec3` for arithmetic in SIMD registers where the precision has one (glam's 16-byte
/// `Vec3A` in `f32`; `f64`'s `DVec3` is already what its code gets): the sampler's lerps.
pub(crate) type Vec3Simd = glam::Vec3A;

/// Mathematical constants in [`Real`].
pub(crate) use core::f32::consts;

#[path = "real/mod.rs"]
mod real;
pub use real::*;
