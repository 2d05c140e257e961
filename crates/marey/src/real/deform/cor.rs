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
use super::kernel::{run, Kernel};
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
    } else {
        let k = Centred::<false> {
            matrices,
            dqs,
            stretch,
            centers,
        };
        run(&k, 0, mesh, morph_weights, positions, normals, tangents);
    }
}
