//! marey in `f64`: every engine item, with [`Real`] = `f64`.
//!
//! The code is shared with `marey::f32`: it lives once in `src/real/`.

/// The scalar type of this module.
pub type Real = f64;
pub use glam::{
    DMat3 as Mat3, DMat4 as Mat4, DQuat as Quat, DVec2 as Vec2, DVec3 as Vec3, DVec4 as Vec4,
};

/// A `Vec3` for arithmetic in SIMD registers where the precision has one (glam's 16-byte
/// `Vec3A` in `f32`; `f64`'s `DVec3` is already what its code gets): the sampler's lerps.
pub(crate) type Vec3Simd = glam::DVec3;

/// Mathematical constants in [`Real`].
pub(crate) use core::f64::consts;

#[path = "real/mod.rs"]
mod real;
pub use real::*;
