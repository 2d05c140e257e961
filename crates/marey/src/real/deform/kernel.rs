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

/// Four vectors as three lane vectors `(x₀..x₃), (y₀..y₃), (z₀..z₃)` (one 4 x 4 transpose).
#[inline(always)]
pub(super) fn lanes(v: [Vec3; 4]) -> [Vec4; 3] {
    let t = Mat4::from_cols(
        v[0].extend(0.0),
        v[1].extend(0.0),
        v[2].extend(0.0),
        v[3].extend(0.0),
    )
    .transpose();
    [t.x_axis, t.y_axis, t.z_axis]
}

/// The inverse of [`lanes`], into `out[..4]`.
#[inline(always)]
pub(super) fn unlanes(x: Vec4, y: Vec4, z: Vec4, out: &mut [Vec3]) {
    let t = Mat4::from_cols(x, y, z, Vec4::ZERO).transpose();
    out[0] = t.x_axis.truncate();
    out[1] = t.y_axis.truncate();
    out[2] = t.z_axis.truncate();
    out[3] = t.w_axis.truncate();
}

/// `(x, y, z)` lanes scaled to unit length; lanes of length 0 stay 0 (branch-free: the squared
/// length is clamped to the smallest normal number, so a zero vector is scaled by a finite
/// factor).
#[inline(always)]
pub(super) fn normalize_lanes(x: Vec4, y: Vec4, z: Vec4) -> [Vec4; 3] {
    let l2 = (x * x + y * y + z * z).max(Vec4::splat(Real::MIN_POSITIVE));
    let s = Vec4::ONE / l2.sqrt();
    [x * s, y * s, z * s]
}

/// Unit length, or zero for a zero vector, without a branch (as [`normalize_lanes`]).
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
