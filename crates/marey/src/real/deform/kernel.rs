//! The vertex loop every skinning method shares: morph targets, the fixed-width fast path, and
//! which outputs are wanted, resolved once per call so that the per-vertex code has no branches
//! but the morph test.

use super::super::prelude::*;
use super::SkinnedMesh;

/// One skinning method's per-vertex work: blend the influences into `Blend`, then move a point,
/// a normal and a tangent direction with it.
pub(super) trait Kernel: Sync {
    /// The per-vertex blended transform.
    type Blend;
    /// Blends `joints` with `weights` (same length, decreasing weights, zero-padded).
    fn blend(&self, v: usize, joints: &[u16], weights: &[Real]) -> Self::Blend;
    /// A point.
    fn point(&self, b: &Self::Blend, v: usize, p: Vec3) -> Vec3;
    /// A normal (not yet normalised).
    fn normal(&self, b: &Self::Blend, n: Vec3) -> Vec3;
    /// A tangent direction (not yet normalised).
    fn tangent(&self, b: &Self::Blend, t: Vec3) -> Vec3;
}

/// Runs `k` over the vertices of `mesh` from `start` on (inputs checked by the caller).
pub(super) fn run<K: Kernel>(
    k: &K,
    start: usize,
    mesh: &SkinnedMesh,
    morph_weights: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    tangents: &mut [Vec4],
) {
    let morph = morph_weights.iter().any(|&w| w != 0.0);
    let four = mesh.influences.width == 4;
    match (four, !normals.is_empty(), !tangents.is_empty()) {
        (true, false, false) => vertices::<K, 4, false, false>(
            k,
            start,
            mesh,
            morph,
            morph_weights,
            positions,
            normals,
            tangents,
        ),
        (true, true, false) => vertices::<K, 4, true, false>(
            k,
            start,
            mesh,
            morph,
            morph_weights,
            positions,
            normals,
            tangents,
        ),
        (true, false, true) => vertices::<K, 4, false, true>(
            k,
            start,
            mesh,
            morph,
            morph_weights,
            positions,
            normals,
            tangents,
        ),
        (true, true, true) => vertices::<K, 4, true, true>(
            k,
            start,
            mesh,
            morph,
            morph_weights,
            positions,
            normals,
            tangents,
        ),
        (false, false, false) => vertices::<K, 0, false, false>(
            k,
            start,
            mesh,
            morph,
            morph_weights,
            positions,
            normals,
            tangents,
        ),
        (false, true, false) => vertices::<K, 0, true, false>(
            k,
            start,
            mesh,
            morph,
            morph_weights,
            positions,
            normals,
            tangents,
        ),
        (false, false, true) => vertices::<K, 0, false, true>(
            k,
            start,
            mesh,
            morph,
            morph_weights,
            positions,
            normals,
            tangents,
        ),
        (false, true, true) => vertices::<K, 0, true, true>(
            k,
            start,
            mesh,
            morph,
            morph_weights,
            positions,
            normals,
            tangents,
        ),
    }
}

/// `W` = 4: the fixed-width fast path; 0: `mesh.influences.width`, stopping at the first zero
/// weight.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn vertices<K: Kernel, const W: usize, const N: bool, const T: bool>(
    k: &K,
    start: usize,
    mesh: &SkinnedMesh,
    morph: bool,
    morph_weights: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    tangents: &mut [Vec4],
) {
    let inf = &mesh.influences;
    let width = if W == 0 { inf.width } else { W };
    let n = mesh.positions.len();
    let (joints, weights) = (&inf.joints[..n * width], &inf.weights[..n * width]);
    let (base_p, positions) = (&mesh.positions[..n], &mut positions[..n]);
    for v in start..n {
        let (j, w) = (
            &joints[v * width..][..width],
            &weights[v * width..][..width],
        );
        let used = if W == 0 {
            w.iter().position(|&w| w == 0.0).unwrap_or(width)
        } else {
            W
        };
        let b = k.blend(v, &j[..used], &w[..used]);
        let p = if morph {
            morphed_position(mesh, morph_weights, v)
        } else {
            base_p[v]
        };
        positions[v] = k.point(&b, v, p);
        if N {
            let nrm = if morph {
                morphed_normal(mesh, morph_weights, v)
            } else {
                mesh.normals[v]
            };
            normals[v] = normalize(k.normal(&b, nrm));
        }
        if T {
            let t = mesh.tangents[v];
            let d = if morph {
                morphed_tangent(mesh, morph_weights, v)
            } else {
                t.truncate()
            };
            tangents[v] = normalize(k.tangent(&b, d)).extend(t.w);
        }
    }
}

/// Vertex `v`'s position, morphed when `morph`.
#[inline(always)]
pub(super) fn position(mesh: &SkinnedMesh, morph: bool, weights: &[Real], v: usize) -> Vec3 {
    if morph {
        morphed_position(mesh, weights, v)
    } else {
        mesh.positions[v]
    }
}

/// Vertex `v`'s normal, morphed when `morph`.
#[inline(always)]
pub(super) fn normal(mesh: &SkinnedMesh, morph: bool, weights: &[Real], v: usize) -> Vec3 {
    if morph {
        morphed_normal(mesh, weights, v)
    } else {
        mesh.normals[v]
    }
}

/// Unit length, or zero for a zero vector, without a branch (as `lanes::normalize_lanes`).
#[inline(always)]
pub(super) fn normalize(v: Vec3) -> Vec3 {
    v * (1.0 / v.length_squared().max(Real::MIN_POSITIVE).sqrt())
}

#[inline]
fn morphed_position(mesh: &SkinnedMesh, weights: &[Real], v: usize) -> Vec3 {
    let mut p = mesh.positions[v];
    for (t, &w) in mesh.morphs.iter().zip(weights) {
        if w != 0.0 && !t.positions.is_empty() {
            p += t.positions[v] * w;
        }
    }
    p
}

#[inline]
fn morphed_normal(mesh: &SkinnedMesh, weights: &[Real], v: usize) -> Vec3 {
    let mut p = mesh.normals[v];
    for (t, &w) in mesh.morphs.iter().zip(weights) {
        if w != 0.0 && !t.normals.is_empty() {
            p += t.normals[v] * w;
        }
    }
    p
}

#[inline]
fn morphed_tangent(mesh: &SkinnedMesh, weights: &[Real], v: usize) -> Vec3 {
    let mut p = mesh.tangents[v].truncate();
    for (t, &w) in mesh.morphs.iter().zip(weights) {
        if w != 0.0 && !t.tangents.is_empty() {
            p += t.tangents[v] * w;
        }
    }
    p
}
