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

/// Four consecutive vectors as three lane vectors, read as three 4-float rows
/// `(x₀ y₀ z₀ x₁) (y₁ z₁ x₂ y₂) (z₂ x₃ y₃ z₃)` and shuffled.
#[inline(always)]
pub(super) fn load_lanes(v: &[Vec3]) -> [Vec4; 3] {
    let v = &v[..4];
    let a = Vec4::new(v[0].x, v[0].y, v[0].z, v[1].x);
    let b = Vec4::new(v[1].y, v[1].z, v[2].x, v[2].y);
    let c = Vec4::new(v[2].z, v[3].x, v[3].y, v[3].z);
    [
        Vec4::new(a.x, a.w, b.z, c.y),
        Vec4::new(a.y, b.x, b.w, c.z),
        Vec4::new(a.z, b.y, c.x, c.w),
    ]
}

/// The inverse of [`load_lanes`]: three lane vectors into four consecutive vectors.
#[inline(always)]
pub(super) fn store_lanes(x: Vec4, y: Vec4, z: Vec4, out: &mut [Vec3]) {
    let out = &mut out[..4];
    out[0] = Vec3::new(x.x, y.x, z.x);
    out[1] = Vec3::new(x.y, y.y, z.y);
    out[2] = Vec3::new(x.z, y.z, z.z);
    out[3] = Vec3::new(x.w, y.w, z.w);
}

/// `u × v` on lanes.
#[inline(always)]
pub(super) fn cross_lanes(u: [Vec4; 3], v: [Vec4; 3]) -> [Vec4; 3] {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

/// `q v q⁻¹` on lanes for a quaternion `q = (u, w)` of any non-zero norm, given
/// `s = 2 / |q|²`: `v + s (w c + u × c)` with `c = u × v`. Normalising `q` would cost a square
/// root and a division on the critical path; `s` costs one division.
#[inline(always)]
pub(super) fn rotate_lanes(u: [Vec4; 3], w: Vec4, s: Vec4, v: [Vec4; 3]) -> [Vec4; 3] {
    let c = cross_lanes(u, v);
    let e = cross_lanes(u, c);
    [0, 1, 2].map(|i| v[i] + s * (w * c[i] + e[i]))
}

/// The 4 weights `w` with the signs of `q₀ · qₖ`: blending quaternions in the hemisphere of the
/// first (largest) influence. One transpose gives the four dot products at once.
#[inline(always)]
pub(super) fn signed_weights(q: [Vec4; 4], w: &[Real]) -> Vec4 {
    let dots = Mat4::from_cols(q[0], q[1], q[2], q[3]).transpose() * q[0];
    Vec4::new(w[0], w[1], w[2], w[3]).copysign(dots)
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
