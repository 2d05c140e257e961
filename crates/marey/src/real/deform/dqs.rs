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
use super::kernel::{run, Kernel};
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
        run(
            &Dual::<true> { dqs, stretch },
            mesh,
            morph_weights,
            positions,
            normals,
            tangents,
        );
    } else {
        run(
            &Dual::<false> { dqs, stretch },
            mesh,
            morph_weights,
            positions,
            normals,
            tangents,
        );
    }
}
