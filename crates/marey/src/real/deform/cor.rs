//! Skinning with optimised centres of rotation (Le and Hodgins 2016, §3): the rotation is the
//! normalised blend of the joints' unit quaternions `q = Σ sᵢ wᵢ qᵢ / |·|` (signs `sᵢ` aligned
//! to the largest influence, as for dual quaternions), and the translation is whatever puts the
//! vertex's precomputed centre `c` where linear blending puts it:
//!
//! ```text
//! v' = R(q) (v - c) + M c,    M = Σ wᵢ Mᵢ
//! ```
//!
//! so the surface around `c` turns rigidly (no candy wrapper, no volume loss), while `c` itself
//! follows linear blending (no dual-quaternion bulge at bent joints, since `c` lies inside the
//! limb near the vertex's own cross-section, not at the joint). Normals and tangents turn by
//! `R(q)`. **Scale** as for [`dqs`](super::dqs), two-phase: with stretches `Sᵢ` (the matrices
//! split as `[Rᵢ | tᵢ] Sᵢ`), `v' = R(q) S (v - c) + M c`, `S = Σ wᵢ Sᵢ`; normals `R(q) cof(S) n`,
//! tangents `R(q) S t`. With no stretch this is the paper's formula; with one joint it is `Mᵢ v`.

use super::super::prelude::*;
use super::kernel::{normal, position, run, Kernel};
use super::lanes::{lanes, load_lanes, normalize_lanes, rotate_lanes, signed_weights, store_lanes};
use super::lbs::{blend_columns, cross, Columns};
use super::{DualQuat, Palette, SkinnedMesh};

/// The blended rotation, the translation `M c - R S c`, and the blended stretch.
pub(super) struct Blend {
    r: Quat,
    t: Vec3,
    s: [Vec4; 3],
}

struct Centred<'a, const S: bool> {
    matrices: &'a [Mat4],
    dqs: &'a [DualQuat],
    stretch: &'a [[Vec4; 3]],
    centers: &'a [Vec3],
}

#[inline(always)]
fn stretch(s: &[Vec4; 3], p: Vec3) -> Vec3 {
    (s[0] * p.x + s[1] * p.y + s[2] * p.z).truncate()
}

impl<const S: bool> Kernel for Centred<'_, S> {
    type Blend = Blend;
    #[inline(always)]
    fn blend(&self, v: usize, joints: &[u16], weights: &[Real]) -> Blend {
        let first = self.dqs[joints[0] as usize].real;
        let mut r = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
        let mut s = [Vec4::ZERO; 3];
        for (&j, &w) in joints.iter().zip(weights) {
            let q = self.dqs[j as usize].real;
            r += q * w.copysign(first.dot(q));
            if S {
                let m = &self.stretch[j as usize];
                s[0] += m[0] * w;
                s[1] += m[1] * w;
                s[2] += m[2] * w;
            }
        }
        let r = r * (1.0 / r.length());
        let m: Columns = blend_columns(self.matrices, joints, weights);
        let c = self.centers[v];
        let sc = if S { stretch(&s, c) } else { c };
        Blend {
            r,
            t: m.point(c) - r * sc,
            s,
        }
    }
    #[inline(always)]
    fn point(&self, b: &Blend, _: usize, p: Vec3) -> Vec3 {
        b.r * if S { stretch(&b.s, p) } else { p } + b.t
    }
    #[inline(always)]
    fn normal(&self, b: &Blend, n: Vec3) -> Vec3 {
        let n = if S {
            let s = &b.s;
            (cross(s[1], s[2]) * n.x + cross(s[2], s[0]) * n.y + cross(s[0], s[1]) * n.z).truncate()
        } else {
            n
        };
        b.r * n
    }
    #[inline(always)]
    fn tangent(&self, b: &Blend, t: Vec3) -> Vec3 {
        b.r * if S { stretch(&b.s, t) } else { t }
    }
}

/// Centre-of-rotation skinning of `mesh` (inputs checked by the caller, centres present).
pub(super) fn skin_centred(
    mesh: &SkinnedMesh,
    palette: &Palette,
    morph_weights: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    tangents: &mut [Vec4],
) {
    let (matrices, dqs, stretch, centers) = (
        &palette.matrices[..],
        &palette.dqs[..],
        &palette.stretch[..],
        &mesh.centers[..],
    );
    if palette.has_stretch {
        let k = Centred::<true> {
            matrices,
            dqs,
            stretch,
            centers,
        };
        run(&k, 0, mesh, morph_weights, positions, normals, tangents);
        return;
    }
    let mut done = 0;
    if mesh.influences.width == 4 && tangents.is_empty() {
        let morph = morph_weights.iter().any(|&w| w != 0.0);
        let pal = (&palette.rows[..], dqs);
        done = match (morph, normals.is_empty()) {
            (false, true) => fast::<false, false>(pal, mesh, morph_weights, positions, normals),
            (false, false) => fast::<false, true>(pal, mesh, morph_weights, positions, normals),
            (true, true) => fast::<true, false>(pal, mesh, morph_weights, positions, normals),
            (true, false) => fast::<true, true>(pal, mesh, morph_weights, positions, normals),
        };
    }
    let k = Centred::<false> {
        matrices,
        dqs,
        stretch,
        centers,
    };
    run(&k, done, mesh, morph_weights, positions, normals, tangents);
}

/// The palette the fast path reads: matrix rows and rigid parts.
type Rows<'a> = (&'a [[Vec4; 3]], &'a [DualQuat]);

/// The rigid fast path for 4 influences, positions and (when `N`) normals, four vertices at a
/// time: each vertex blends its joints' matrix rows (for `M c`) and rotations (SIMD across a
/// row or quaternion); transposes put four vertices in the lanes for the rest. Returns the
/// number of vertices done (a multiple of 4).
#[inline(always)]
fn four<const M: bool, const N: bool>(
    (rows, dqs): Rows<'_>,
    mesh: &SkinnedMesh,
    mw: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
) -> usize {
    let chunks = mesh.positions.len() / 4;
    let inf = &mesh.influences;
    let (joints, weights) = (&inf.joints[..16 * chunks], &inf.weights[..16 * chunks]);
    for c in 0..chunks {
        let mut r = [[Vec4::ZERO; 3]; 4];
        let mut q = [Vec4::ZERO; 4];
        for i in 0..4 {
            let (j, w) = (
                &joints[16 * c + 4 * i..][..4],
                &weights[16 * c + 4 * i..][..4],
            );
            let j = [0, 1, 2, 3].map(|k| j[k] as usize);
            let m = j.map(|j| &rows[j]);
            for k in 0..3 {
                r[i][k] = (m[0][k] * w[0] + m[1][k] * w[1]) + (m[2][k] * w[2] + m[3][k] * w[3]);
            }
            let real = j.map(|j| Vec4::from(dqs[j].real));
            let s = signed_weights(real, w);
            q[i] = (real[0] * s.x + real[1] * s.y) + (real[2] * s.z + real[3] * s.w);
        }
        let a = [0, 1, 2].map(|k| Mat4::from_cols(r[0][k], r[1][k], r[2][k], r[3][k]).transpose());
        let ql = Mat4::from_cols(q[0], q[1], q[2], q[3]).transpose();
        let (qx, qy, qz, qw) = (ql.x_axis, ql.y_axis, ql.z_axis, ql.w_axis);
        let s = Vec4::splat(2.0) / (qx * qx + qy * qy + qz * qz + qw * qw);
        let (u, w) = ([qx, qy, qz], qw);
        let v = 4 * c;
        let cl = load_lanes(&mesh.centers[v..]);
        let lc = a.map(|m| m.x_axis * cl[0] + m.y_axis * cl[1] + m.z_axis * cl[2] + m.w_axis);
        let p = if M {
            lanes([0, 1, 2, 3].map(|i| position(mesh, M, mw, v + i)))
        } else {
            load_lanes(&mesh.positions[v..])
        };
        let p = rotate_lanes(u, w, s, [0, 1, 2].map(|i| p[i] - cl[i]));
        store_lanes(
            p[0] + lc[0],
            p[1] + lc[1],
            p[2] + lc[2],
            &mut positions[v..v + 4],
        );
        if N {
            let n = if M {
                lanes([0, 1, 2, 3].map(|i| normal(mesh, M, mw, v + i)))
            } else {
                load_lanes(&mesh.normals[v..])
            };
            // A rotation keeps lengths: normalise the input, off the critical path.
            let n = normalize_lanes(n[0], n[1], n[2]);
            let [x, y, z] = rotate_lanes(u, w, s, n);
            store_lanes(x, y, z, &mut normals[v..v + 4]);
        }
    }
    4 * chunks
}

/// [`four`] in an AVX2 + FMA build where the CPU has them (checked at run time, cached by
/// `std`): the same code, VEX-encoded.
#[inline(never)]
fn fast<const M: bool, const N: bool>(
    palette: Rows<'_>,
    mesh: &SkinnedMesh,
    mw: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
) -> usize {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2,fma")]
        unsafe fn avx2<const M: bool, const N: bool>(
            palette: Rows<'_>,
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
