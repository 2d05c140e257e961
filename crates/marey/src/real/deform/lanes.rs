//! Four vertices at a time: vectors to and from lane vectors (one component of four vertices
//! per `Vec4`), and the lane arithmetic the 4-influence fast paths share.

use super::super::prelude::*;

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
