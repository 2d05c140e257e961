//! Linear blend skinning: `v' = M v` with `M = Σ wᵢ Mᵢ`.
//!
//! Normals move with the adjugate (cofactor matrix) of `M`'s 3 x 3 part `A`, `cof(A) = det(A)
//! A⁻ᵀ`, which is the inverse transpose up to a positive factor for `det A > 0` and, unlike it,
//! exists for singular `A` (ozz-animation does the same); tangents, being surface directions, move
//! with `A` itself.

use super::super::prelude::*;
use super::kernel::{normal, position, run, Kernel};
use super::lanes::{lanes, load_lanes, normalize_lanes, store_lanes};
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
    let mut done = 0;
    if mesh.influences.width == 4 && tangents.is_empty() {
        let morph = morph_weights.iter().any(|&w| w != 0.0);
        done = match (morph, normals.is_empty()) {
            (false, true) => {
                fast::<false, false>(&palette.rows, mesh, morph_weights, positions, normals)
            }
            (false, false) => {
                fast::<false, true>(&palette.rows, mesh, morph_weights, positions, normals)
            }
            (true, true) => {
                fast::<true, false>(&palette.rows, mesh, morph_weights, positions, normals)
            }
            (true, false) => {
                fast::<true, true>(&palette.rows, mesh, morph_weights, positions, normals)
            }
        };
    }
    let k = Linear(&palette.matrices);
    run(&k, done, mesh, morph_weights, positions, normals, tangents);
}

/// The fast path for 4 influences, positions and (when `N`) normals: four vertices at a time.
/// Each vertex blends the rows `(aᵢ₀, aᵢ₁, aᵢ₂, tᵢ)` of its joints' affine parts (SIMD across a
/// row); one transpose per row then puts the four vertices in the lanes of each entry, so that
/// the transform, the cofactors and the normalisation run once for four vertices. Returns the
/// number of vertices done (a multiple of 4).
#[inline(always)]
fn four<const M: bool, const N: bool>(
    rows: &[[Vec4; 3]],
    mesh: &SkinnedMesh,
    mw: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
) -> usize {
    let chunks = mesh.positions.len() / 4;
    let (joints, weights) = (
        &mesh.influences.joints[..16 * chunks],
        &mesh.influences.weights[..16 * chunks],
    );
    for c in 0..chunks {
        let mut r = [[Vec4::ZERO; 3]; 4];
        for (i, r) in r.iter_mut().enumerate() {
            let (j, w) = (
                &joints[16 * c + 4 * i..][..4],
                &weights[16 * c + 4 * i..][..4],
            );
            let (m0, m1, m2, m3) = (
                &rows[j[0] as usize],
                &rows[j[1] as usize],
                &rows[j[2] as usize],
                &rows[j[3] as usize],
            );
            for k in 0..3 {
                r[k] = (m0[k] * w[0] + m1[k] * w[1]) + (m2[k] * w[2] + m3[k] * w[3]);
            }
        }
        // a[row]: columns = the lanes of (a_row0, a_row1, a_row2, t_row).
        let a = [0, 1, 2].map(|k| Mat4::from_cols(r[0][k], r[1][k], r[2][k], r[3][k]).transpose());
        let v = 4 * c;
        let [px, py, pz] = if M {
            lanes([0, 1, 2, 3].map(|i| position(mesh, M, mw, v + i)))
        } else {
            load_lanes(&mesh.positions[v..])
        };
        let row = |m: &Mat4| m.x_axis * px + m.y_axis * py + m.z_axis * pz + m.w_axis;
        store_lanes(row(&a[0]), row(&a[1]), row(&a[2]), &mut positions[v..v + 4]);
        if N {
            let [nx, ny, nz] = if M {
                lanes([0, 1, 2, 3].map(|i| normal(mesh, M, mw, v + i)))
            } else {
                load_lanes(&mesh.normals[v..])
            };
            let (a00, a01, a02) = (a[0].x_axis, a[0].y_axis, a[0].z_axis);
            let (a10, a11, a12) = (a[1].x_axis, a[1].y_axis, a[1].z_axis);
            let (a20, a21, a22) = (a[2].x_axis, a[2].y_axis, a[2].z_axis);
            // n' = cof(A) n, cof(A)ᵢⱼ = (-1)^(i+j) minor(i, j).
            let x = (a11 * a22 - a12 * a21) * nx
                + (a12 * a20 - a10 * a22) * ny
                + (a10 * a21 - a11 * a20) * nz;
            let y = (a02 * a21 - a01 * a22) * nx
                + (a00 * a22 - a02 * a20) * ny
                + (a01 * a20 - a00 * a21) * nz;
            let z = (a01 * a12 - a02 * a11) * nx
                + (a02 * a10 - a00 * a12) * ny
                + (a00 * a11 - a01 * a10) * nz;
            let [x, y, z] = normalize_lanes(x, y, z);
            store_lanes(x, y, z, &mut normals[v..v + 4]);
        }
    }
    4 * chunks
}

/// [`four`] in an AVX2 + FMA build where the CPU has them (checked at run time, cached by
/// `std`): the same code, VEX-encoded (three-operand, fewer register copies).
#[inline(never)]
fn fast<const M: bool, const N: bool>(
    palette: &[[Vec4; 3]],
    mesh: &SkinnedMesh,
    mw: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
) -> usize {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2,fma")]
        unsafe fn avx2<const M: bool, const N: bool>(
            palette: &[[Vec4; 3]],
            mesh: &SkinnedMesh,
            mw: &[Real],
            positions: &mut [Vec3],
            normals: &mut [Vec3],
        ) -> usize {
            four::<M, N>(palette, mesh, mw, positions, normals)
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU supports AVX2 and FMA, checked just above.
            return unsafe { avx2::<M, N>(palette, mesh, mw, positions, normals) };
        }
    }
    four::<M, N>(palette, mesh, mw, positions, normals)
}
