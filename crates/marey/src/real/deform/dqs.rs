//! Dual quaternion skinning (Kavan, Collins, Žára, O'Sullivan 2007/2008): each joint's rigid
//! transform as a [`DualQuat`], blended linearly, normalised: `q = Σ sᵢ wᵢ q̂ᵢ / |Σ sᵢ wᵢ r̂ᵢ|`,
//! with `sᵢ = ±1` chosen so that every `r̂ᵢ` lies in the hemisphere of the vertex's first (largest)
//! influence (antipodality: `q` and `-q` are one transform, but blend differently).
//!
//! **Scale and shear**: two-phase skinning (Kavan et al. 2008). Each skinning matrix is split
//! as `Mᵢ = [Rᵢ | tᵢ] [Sᵢ | 0]`: `Rᵢ` the closest rotation to its 3 x 3 part `Aᵢ` (by the robust
//! extraction of Müller, Bender, Chentanez and Macklin, MIG 2016, which returns a rotation also
//! for singular or mirroring matrices), `Sᵢ = Rᵢᵀ Aᵢ` exactly, the stretch (scale and shear, in
//! bind space). A vertex first moves by the linearly blended stretch `S = Σ wᵢ Sᵢ`, then by the
//! blended dual quaternion of the rigid parts: `v' = q (S v)`, normals `q (cof(S) n)`, tangents `q (S t)`. When every `Sᵢ` is the
//! identity (rigid skeletons, the usual case) the palette skips the first phase.

use super::super::prelude::*;
use super::kernel::{normal, position, run, Kernel};
use super::lanes::{
    cross_lanes, lanes, load_lanes, normalize_lanes, rotate_lanes, signed_weights, store_lanes,
};
use super::lbs::cross;
use super::{DualQuat, Palette, SkinnedMesh};

/// The blended, normalised rigid part (rotation and translation), and the blended stretch.
pub(super) struct Blend {
    r: Quat,
    t: Vec3,
    s: [Vec4; 3],
}

struct Dual<'a, const S: bool> {
    dqs: &'a [DualQuat],
    stretch: &'a [[Vec4; 3]],
}

impl<const S: bool> Kernel for Dual<'_, S> {
    type Blend = Blend;
    #[inline(always)]
    fn blend(&self, _: usize, joints: &[u16], weights: &[Real]) -> Blend {
        let first = self.dqs[joints[0] as usize].real;
        let (mut r, mut d) = (
            Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
            Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
        );
        let mut s = [Vec4::ZERO; 3];
        for (&j, &w) in joints.iter().zip(weights) {
            let q = &self.dqs[j as usize];
            let w = w.copysign(first.dot(q.real));
            r += q.real * w;
            d += q.dual * w;
            if S {
                let m = &self.stretch[j as usize];
                let w = w.abs();
                s[0] += m[0] * w;
                s[1] += m[1] * w;
                s[2] += m[2] * w;
            }
        }
        let inv = 1.0 / r.length();
        let (r, d) = (r * inv, d * inv);
        let (rv, dv) = (Vec3::new(r.x, r.y, r.z), Vec3::new(d.x, d.y, d.z));
        Blend {
            r,
            t: (dv * r.w - rv * d.w + rv.cross(dv)) * 2.0,
            s,
        }
    }
    #[inline(always)]
    fn point(&self, b: &Blend, _: usize, p: Vec3) -> Vec3 {
        let p = if S { stretch(&b.s, p) } else { p };
        b.r * p + b.t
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

#[inline(always)]
fn stretch(s: &[Vec4; 3], p: Vec3) -> Vec3 {
    (s[0] * p.x + s[1] * p.y + s[2] * p.z).truncate()
}

/// Dual quaternion skinning of `mesh` (inputs checked by the caller).
pub(super) fn skin_dual_quat(
    mesh: &SkinnedMesh,
    palette: &Palette,
    morph_weights: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    tangents: &mut [Vec4],
) {
    let (dqs, stretch) = (&palette.dqs[..], &palette.stretch[..]);
    if palette.has_stretch {
        let k = Dual::<true> { dqs, stretch };
        run(&k, 0, mesh, morph_weights, positions, normals, tangents);
        return;
    }
    let mut done = 0;
    if mesh.influences.width == 4 && tangents.is_empty() {
        let morph = morph_weights.iter().any(|&w| w != 0.0);
        done = match (morph, normals.is_empty()) {
            (false, true) => fast::<false, false>(dqs, mesh, morph_weights, positions, normals),
            (false, false) => fast::<false, true>(dqs, mesh, morph_weights, positions, normals),
            (true, true) => fast::<true, false>(dqs, mesh, morph_weights, positions, normals),
            (true, false) => fast::<true, true>(dqs, mesh, morph_weights, positions, normals),
        };
    }
    let k = Dual::<false> { dqs, stretch };
    run(&k, done, mesh, morph_weights, positions, normals, tangents);
}

/// The rigid fast path for 4 influences, positions and (when `N`) normals, four vertices at a
/// time: each vertex blends its joints' dual quaternions (SIMD across the 4 components), one
/// transpose per part puts four vertices in the lanes, then normalisation, translation and
/// rotation run once for four. Returns the number of vertices done (a multiple of 4).
#[inline(always)]
fn four<const M: bool, const N: bool>(
    dqs: &[DualQuat],
    mesh: &SkinnedMesh,
    mw: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
) -> usize {
    let chunks = mesh.positions.len() / 4;
    let inf = &mesh.influences;
    let (joints, weights) = (&inf.joints[..16 * chunks], &inf.weights[..16 * chunks]);
    for c in 0..chunks {
        let mut r = [Vec4::ZERO; 4];
        let mut d = [Vec4::ZERO; 4];
        for i in 0..4 {
            let (j, w) = (
                &joints[16 * c + 4 * i..][..4],
                &weights[16 * c + 4 * i..][..4],
            );
            let q = [0, 1, 2, 3].map(|k| &dqs[j[k] as usize]);
            let real = q.map(|q| Vec4::from(q.real));
            let s = signed_weights(real, w);
            r[i] = (real[0] * s.x + real[1] * s.y) + (real[2] * s.z + real[3] * s.w);
            d[i] = (Vec4::from(q[0].dual) * s.x + Vec4::from(q[1].dual) * s.y)
                + (Vec4::from(q[2].dual) * s.z + Vec4::from(q[3].dual) * s.w);
        }
        let rl = Mat4::from_cols(r[0], r[1], r[2], r[3]).transpose();
        let dl = Mat4::from_cols(d[0], d[1], d[2], d[3]).transpose();
        let (rx, ry, rz, rw) = (rl.x_axis, rl.y_axis, rl.z_axis, rl.w_axis);
        // No normalisation: with s = 2 / |r|², t = s (w du - dw u + u × du) and the rotation
        // takes s too.
        let s = Vec4::splat(2.0) / (rx * rx + ry * ry + rz * rz + rw * rw);
        let (u, w) = ([rx, ry, rz], rw);
        let (du, dw) = ([dl.x_axis, dl.y_axis, dl.z_axis], dl.w_axis);
        let ud = cross_lanes(u, du);
        let t = [0, 1, 2].map(|i| (du[i] * w - u[i] * dw + ud[i]) * s);
        let v = 4 * c;
        let p = if M {
            lanes([0, 1, 2, 3].map(|i| position(mesh, M, mw, v + i)))
        } else {
            load_lanes(&mesh.positions[v..])
        };
        let p = rotate_lanes(u, w, s, p);
        store_lanes(
            p[0] + t[0],
            p[1] + t[1],
            p[2] + t[2],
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
/// `std`): the same code, VEX-encoded (three-operand, fewer register copies).
#[inline(never)]
fn fast<const M: bool, const N: bool>(
    palette: &[DualQuat],
    mesh: &SkinnedMesh,
    mw: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
) -> usize {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2,fma")]
        unsafe fn avx2<const M: bool, const N: bool>(
            palette: &[DualQuat],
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
