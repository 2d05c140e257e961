//! Linear blend skinning: `v' = M v` with `M = Σ wᵢ Mᵢ`.
//!
//! Normals move with the adjugate (cofactor matrix) of `M`'s 3 x 3 part `A`, `cof(A) = det(A)
//! A⁻ᵀ`, which is the inverse transpose up to a positive factor for `det A > 0` and, unlike it,
//! exists for singular `A` (ozz-animation does the same); tangents, being surface directions, move
//! with `A` itself.

use super::super::prelude::*;
use super::kernel::{run, Kernel};
use super::{Palette, SkinnedMesh};
use glam::Vec4Swizzles;

/// The columns of a blended matrix.
pub(super) struct Columns([Vec4; 4]);

/// `(a × b)` of the `xyz` parts of two columns (`w` is 0 for the 3 x 3 columns).
#[inline(always)]
pub(super) fn cross(a: Vec4, b: Vec4) -> Vec4 {
    a.yzxw() * b.zxyw() - a.zxyw() * b.yzxw()
}

/// Blends whole matrices, column by column (four SIMD lanes per column in f32).
#[inline(always)]
pub(super) fn blend_columns(matrices: &[Mat4], joints: &[u16], weights: &[Real]) -> Columns {
    let mut c = [Vec4::ZERO; 4];
    for (&j, &w) in joints.iter().zip(weights) {
        let m = &matrices[j as usize];
        c[0] += m.x_axis * w;
        c[1] += m.y_axis * w;
        c[2] += m.z_axis * w;
        c[3] += m.w_axis * w;
    }
    Columns(c)
}

impl Columns {
    #[inline(always)]
    pub(super) fn point(&self, p: Vec3) -> Vec3 {
        let c = &self.0;
        (c[0] * p.x + c[1] * p.y + c[2] * p.z + c[3]).truncate()
    }
    #[inline(always)]
    pub(super) fn direction(&self, d: Vec3) -> Vec3 {
        let c = &self.0;
        (c[0] * d.x + c[1] * d.y + c[2] * d.z).truncate()
    }
    /// `cof(A) n`: the columns of the cofactor matrix are `c1 × c2`, `c2 × c0`, `c0 × c1`.
    #[inline(always)]
    pub(super) fn normal(&self, n: Vec3) -> Vec3 {
        let c = &self.0;
        (cross(c[1], c[2]) * n.x + cross(c[2], c[0]) * n.y + cross(c[0], c[1]) * n.z).truncate()
    }
}

struct Linear<'a>(&'a [Mat4]);

impl Kernel for Linear<'_> {
    type Blend = Columns;
    #[inline(always)]
    fn blend(&self, _: usize, joints: &[u16], weights: &[Real]) -> Columns {
        blend_columns(self.0, joints, weights)
    }
    #[inline(always)]
    fn point(&self, b: &Columns, _: usize, p: Vec3) -> Vec3 {
        b.point(p)
    }
    #[inline(always)]
    fn normal(&self, b: &Columns, n: Vec3) -> Vec3 {
        b.normal(n)
    }
    #[inline(always)]
    fn tangent(&self, b: &Columns, t: Vec3) -> Vec3 {
        b.direction(t)
    }
}

/// Linear blend skinning of `mesh` (inputs checked by the caller).
pub(super) fn skin_linear(
    mesh: &SkinnedMesh,
    palette: &Palette,
    morph_weights: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    tangents: &mut [Vec4],
) {
    run(
        &Linear(&palette.matrices),
        mesh,
        morph_weights,
        positions,
        normals,
        tangents,
    );
}
