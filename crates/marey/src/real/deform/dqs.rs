//! Dual quaternion skinning (Kavan, Collins, Žára, O'Sullivan 2007/2008): each joint's rigid
//! transform as a [`DualQuat`], blended linearly, normalised: `q = Σ sᵢ wᵢ q̂ᵢ / |Σ sᵢ wᵢ r̂ᵢ|`,
//! with `sᵢ = ±1` chosen so that every `r̂ᵢ` lies in the hemisphere of the vertex's first (largest)
//! influence (antipodality: `q` and `-q` are one transform, but blend differently).
//!
//! **Scale and shear**: two-phase skinning (Kavan et al. 2008 §4.2). Each skinning matrix is
//! split as `Mᵢ = [Rᵢ | tᵢ] [Sᵢ | 0]` (see [`polar`](super::polar)): `Rᵢ` the closest rotation,
//! `Sᵢ = Rᵢᵀ Aᵢ` the stretch (scale and shear, in bind space). A vertex first moves by the
//! linearly blended stretch `S = Σ wᵢ Sᵢ`, then by the blended dual quaternion of the rigid
//! parts: `v' = q (S v)`, normals `q (cof(S) n)`, tangents `q (S t)`. When every `Sᵢ` is the
//! identity (rigid skeletons, the usual case) the palette skips the first phase.

use super::super::prelude::*;
use super::kernel::{lanes, normal, normalize_lanes, position, run, unlanes, Kernel};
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
            (false, true) => four::<false, false>(dqs, mesh, morph_weights, positions, normals),
            (false, false) => four::<false, true>(dqs, mesh, morph_weights, positions, normals),
            (true, true) => four::<true, false>(dqs, mesh, morph_weights, positions, normals),
            (true, false) => four::<true, true>(dqs, mesh, morph_weights, positions, normals),
        };
    }
    let k = Dual::<false> { dqs, stretch };
    run(&k, done, mesh, morph_weights, positions, normals, tangents);
}

/// `u × v` on lanes.
#[inline(always)]
fn cross_lanes(u: [Vec4; 3], v: [Vec4; 3]) -> [Vec4; 3] {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

/// `r v r*` on lanes, `r = (u, w)` a unit quaternion: `v + w t + u × t` with `t = 2 u × v`.
#[inline(always)]
fn rotate_lanes(u: [Vec4; 3], w: Vec4, v: [Vec4; 3]) -> [Vec4; 3] {
    let t = cross_lanes(u, v).map(|x| x * 2.0);
    let c = cross_lanes(u, t);
    [0, 1, 2].map(|i| v[i] + w * t[i] + c[i])
}

/// The rigid fast path for 4 influences, positions and (when `N`) normals, four vertices at a
/// time: each vertex blends its joints' dual quaternions (SIMD across the 4 components), one
/// transpose per part puts four vertices in the lanes, then normalisation, translation and
/// rotation run once for four. Returns the number of vertices done (a multiple of 4).
#[inline(never)]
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
            let r0 = Vec4::from(q[0].real);
            let s = [1, 2, 3].map(|k| w[k].copysign(r0.dot(Vec4::from(q[k].real))));
            r[i] = (r0 * w[0] + Vec4::from(q[1].real) * s[0])
                + (Vec4::from(q[2].real) * s[1] + Vec4::from(q[3].real) * s[2]);
            d[i] = (Vec4::from(q[0].dual) * w[0] + Vec4::from(q[1].dual) * s[0])
                + (Vec4::from(q[2].dual) * s[1] + Vec4::from(q[3].dual) * s[2]);
        }
        let rl = Mat4::from_cols(r[0], r[1], r[2], r[3]).transpose();
        let dl = Mat4::from_cols(d[0], d[1], d[2], d[3]).transpose();
        let (rx, ry, rz, rw) = (rl.x_axis, rl.y_axis, rl.z_axis, rl.w_axis);
        let inv = Vec4::ONE / (rx * rx + ry * ry + rz * rz + rw * rw).sqrt();
        let (u, w) = ([rx * inv, ry * inv, rz * inv], rw * inv);
        let (du, dw) = (
            [dl.x_axis * inv, dl.y_axis * inv, dl.z_axis * inv],
            dl.w_axis * inv,
        );
        // t = 2 (w du - dw u + u × du)
        let ud = cross_lanes(u, du);
        let t = [0, 1, 2].map(|i| (du[i] * w - u[i] * dw + ud[i]) * 2.0);
        let v = 4 * c;
        let p = lanes([0, 1, 2, 3].map(|i| position(mesh, M, mw, v + i)));
        let p = rotate_lanes(u, w, p);
        unlanes(
            p[0] + t[0],
            p[1] + t[1],
            p[2] + t[2],
            &mut positions[v..v + 4],
        );
        if N {
            let n = lanes([0, 1, 2, 3].map(|i| normal(mesh, M, mw, v + i)));
            let [x, y, z] = rotate_lanes(u, w, n);
            let [x, y, z] = normalize_lanes(x, y, z);
            unlanes(x, y, z, &mut normals[v..v + 4]);
        }
    }
    4 * chunks
}
