//! Quaternion algebra beyond glam: exponential, logarithm, power, canonical form, checked
//! construction.
//!
//! glam's [`Quat`] already gives the product (`p * q`), conjugate, inverse, dot, norm, normalize,
//! lerp/slerp and rotation of vectors. [`QuatExt`] adds what it lacks.
//!
//! ## Conventions
//!
//! - Storage `(x, y, z, w)`; `q = w + x i + y j + z k`. The unit quaternion
//!   `(sin(θ/2) n, cos(θ/2))` rotates by `θ` radians about the unit axis `n` (right-hand rule).
//! - **Composition**: `p * q` is the rotation "first `q`, then `p`", the quaternion counterpart
//!   of the matrix product: `M(p * q) = M(p) M(q)` (column vectors).
//! - **Rotating a vector** is glam's `q * v` (`Quat * Vec3`), which equals `q v q⁻¹` = `M(q) v`
//!   for a unit `q` (glam assumes unit quaternions there).
//! - `q` and `-q` are the same rotation (the double cover). [`QuatExt::canonical`] picks scipy's
//!   representative: `w > 0`, or, when `w = 0`, the first non-zero of `x, y, z` positive.
//!
//! ```
//! use marey::f64::{Quat, Vec3, Mat3};
//! use marey::f64::quat::QuatExt;
//! let p = Quat::from_rotation_z(0.5);
//! let q = Quat::from_rotation_x(1.0);
//! // p * q applies q first, exactly like M(p) M(q).
//! let m = Mat3::from_quat(p) * Mat3::from_quat(q);
//! assert!(Mat3::from_quat(p * q).abs_diff_eq(m, 1e-14));
//! // q^0.5 twice is q.
//! let h = q.pow(0.5);
//! assert!((h * h).abs_diff_eq(q, 1e-14));
//! ```

use super::prelude::*;

/// Series-safe `sin(x) / x`.
#[inline]
pub(crate) fn sinc(x: Real) -> Real {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 - x2 / 6.0 + x2 * x2 / 120.0
    } else {
        x.sin() / x
    }
}

/// The exponential of the pure quaternion `(v, 0)`: `(sin|v| v/|v|, cos|v|)`, a unit quaternion.
///
/// `exp_pure(θ/2 n)` is the rotation by `θ` about `n`; stable at and near `v = 0`.
#[must_use]
pub fn exp_pure(v: Vec3) -> Quat {
    let a = v.length();
    let s = sinc(a);
    Quat::from_xyzw(s * v.x, s * v.y, s * v.z, a.cos())
}

/// The logarithm of a unit quaternion as the pure quaternion's vector part: `θ/2 n` for the
/// rotation by `θ` about `n`, with `θ/2` in `[0, π]` as `q` is given (`-q` gives the other
/// branch; use [`QuatExt::canonical`] first for `θ` in `[0, π]`). Stable near the identity
/// and near `w = -1` (for `-1` itself, `(π, 0, 0)`); for a non-unit `q` this is the vector part of [`QuatExt::ln`].
#[must_use]
pub fn log_pure(q: Quat) -> Vec3 {
    let v = Vec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s == 0.0 {
        // ±1: the identity's log is 0; -1 is a 2π rotation about any axis, take x.
        return if q.w < 0.0 {
            Vec3::new(consts::PI, 0.0, 0.0)
        } else {
            Vec3::ZERO
        };
    }
    // atan2 keeps full relative accuracy for tiny s, so half / s stays exact near the identity.
    let scale = s.atan2(q.w) / s;
    v * scale
}

/// Extension methods on glam's [`Quat`] (bring into scope with `use marey::f64::quat::QuatExt`).
#[allow(clippy::wrong_self_convention)]
pub trait QuatExt: Sized {
    /// The quaternion exponential `exp(q) = e^w (cos|v|, sin|v| v/|v|)` for any quaternion.
    #[must_use]
    fn exp(self) -> Self;
    /// The quaternion logarithm `ln(q) = (ln|q|, v/|v| atan2(|v|, w))` of a non-zero quaternion;
    /// for a unit quaternion the scalar part is 0 and the vector part is [`log_pure`]`(q)`.
    #[must_use]
    fn ln(self) -> Self;
    /// `q^t = exp(t ln q)` for a unit quaternion: the rotation about the same axis by `t` times
    /// the angle. The power of `q` as given: `q` with `w < 0` takes the long way (use
    /// [`QuatExt::canonical`] first for the short one). Exact for `t = 0, 1` and stable near the
    /// identity and near 180°.
    #[must_use]
    fn pow(self, t: Real) -> Self;
    /// scipy's canonical representative of `±q`: `w > 0`, ties (`w = 0`) broken by the first
    /// non-zero of `x`, `y`, `z` being positive.
    #[must_use]
    fn canonical(self) -> Self;
    /// The rotation angle in `[0, π]` (radians) of a unit quaternion, `q` and `-q` alike.
    #[must_use]
    fn magnitude(self) -> Real;
    /// Whether the rotation angle is at most `max_angle` radians (glam's own `is_near_identity`
    /// uses a fixed threshold of about 0.0028 rad).
    #[must_use]
    fn is_near_identity_within(self, max_angle: Real) -> bool;
    /// The unit quaternion in the direction of `self`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if a component is not finite (`index` = component index),
    /// [`Error::Degenerate`] if the norm is zero.
    fn normalize_checked(self) -> Result<Self>;
    /// Builds a unit quaternion from `(x, y, z, w)`, normalising it.
    ///
    /// # Errors
    /// As [`QuatExt::normalize_checked`].
    fn from_xyzw_checked(x: Real, y: Real, z: Real, w: Real) -> Result<Self>;
}

impl QuatExt for Quat {
    fn exp(self) -> Self {
        let e = self.w.exp();
        let p = exp_pure(Vec3::new(self.x, self.y, self.z));
        Quat::from_xyzw(e * p.x, e * p.y, e * p.z, e * p.w)
    }

    fn ln(self) -> Self {
        let n = self.length();
        let v = Vec3::new(self.x, self.y, self.z);
        let s = v.length();
        let scale = if s == 0.0 { 0.0 } else { s.atan2(self.w) / s };
        let scale = if s == 0.0 && self.w < 0.0 { 0.0 } else { scale };
        Quat::from_xyzw(scale * v.x, scale * v.y, scale * v.z, n.ln())
    }

    fn pow(self, t: Real) -> Self {
        if t == 0.0 {
            return Quat::IDENTITY;
        }
        if t == 1.0 {
            return self;
        }
        let v = Vec3::new(self.x, self.y, self.z);
        let s = v.length();
        let half = s.atan2(self.w);
        if s == 0.0 {
            // ±identity: (-1)^t is the rotation by 2π t about an undefined axis; take x.
            return if self.w >= 0.0 {
                Quat::IDENTITY
            } else {
                let (sn, c) = (half * t).sin_cos();
                Quat::from_xyzw(sn, 0.0, 0.0, c)
            };
        }
        let (sn, c) = (half * t).sin_cos();
        let k = sn / s;
        Quat::from_xyzw(k * v.x, k * v.y, k * v.z, c)
    }

    fn canonical(self) -> Self {
        let flip = self.w < 0.0
            || (self.w == 0.0
                && (self.x < 0.0
                    || (self.x == 0.0 && (self.y < 0.0 || (self.y == 0.0 && self.z < 0.0)))));
        if flip {
            -self
        } else {
            self
        }
    }

    fn magnitude(self) -> Real {
        2.0 * Vec3::new(self.x, self.y, self.z)
            .length()
            .atan2(self.w.abs())
    }

    fn is_near_identity_within(self, max_angle: Real) -> bool {
        self.magnitude() <= max_angle
    }

    fn normalize_checked(self) -> Result<Self> {
        let a = self.to_array();
        check_finite("quat", &a)?;
        let n = self.length();
        if n == 0.0 || !n.is_finite() {
            return Err(Error::Degenerate {
                what: "quat",
                index: 0,
                detail: "zero norm".into(),
            });
        }
        Ok(self / n)
    }

    fn from_xyzw_checked(x: Real, y: Real, z: Real, w: Real) -> Result<Self> {
        Quat::from_xyzw(x, y, z, w).normalize_checked()
    }
}

/// `p * q` on `(x, y, z, w)` arrays (scipy's `compose_quat`), for batch kernels.
#[inline(always)]
#[must_use]
pub fn mul_arr(p: [Real; 4], q: [Real; 4]) -> [Real; 4] {
    let [px, py, pz, pw] = p;
    let [qx, qy, qz, qw] = q;
    [
        pw * qx + qw * px + (py * qz - pz * qy),
        pw * qy + qw * py + (pz * qx - px * qz),
        pw * qz + qw * pz + (px * qy - py * qx),
        pw * qw - px * qx - py * qy - pz * qz,
    ]
}

/// Rotates `v` by the unit quaternion `q` (`(x, y, z, w)` array): `v + 2w (u × v) + 2 u × (u × v)`
/// with `u = (x, y, z)`; `inverse` rotates by `q⁻¹`.
#[inline(always)]
#[must_use]
pub fn rotate_arr(q: [Real; 4], v: [Real; 3], inverse: bool) -> [Real; 3] {
    let [x, y, z, w0] = q;
    let w = if inverse { -w0 } else { w0 };
    // t = 2 u × v
    let tx = 2.0 * (y * v[2] - z * v[1]);
    let ty = 2.0 * (z * v[0] - x * v[2]);
    let tz = 2.0 * (x * v[1] - y * v[0]);
    [
        v[0] + w * tx + (y * tz - z * ty),
        v[1] + w * ty + (z * tx - x * tz),
        v[2] + w * tz + (x * ty - y * tx),
    ]
}

/// scipy's canonical form on an array: negate when `w < 0`, or `w = 0` and the first non-zero of
/// `x, y, z` is negative.
#[inline(always)]
#[must_use]
pub fn canonical_arr(q: [Real; 4]) -> [Real; 4] {
    let [x, y, z, w] = q;
    let flip = (w < 0.0)
        | ((w == 0.0) & ((x < 0.0) | ((x == 0.0) & ((y < 0.0) | ((y == 0.0) & (z < 0.0))))));
    let s = if flip { -1.0 } else { 1.0 };
    [s * x, s * y, s * z, s * w]
}

#[cfg(test)]
mod tests {
    #![allow(clippy::needless_range_loop)]
    use super::*;

    fn tol() -> Real {
        if Real::EPSILON < 1e-10 {
            1e-12
        } else {
            1e-5
        }
    }

    /// The lecture's quiz: identity, 180° about z, 90° about y, -90° about x.
    #[test]
    fn lecture_quiz_quaternions() {
        let h = (0.5 as Real).sqrt();
        let cases = [
            (Quat::from_axis_angle(Vec3::Z, 0.0), [0.0, 0.0, 0.0, 1.0]),
            (
                Quat::from_axis_angle(Vec3::Z, consts::PI),
                [0.0, 0.0, 1.0, 0.0],
            ),
            (
                Quat::from_axis_angle(Vec3::Y, consts::FRAC_PI_2),
                [0.0, h, 0.0, h],
            ),
            (
                Quat::from_axis_angle(Vec3::X, -consts::FRAC_PI_2),
                [-h, 0.0, 0.0, h],
            ),
        ];
        for (q, expected) in cases {
            for (a, b) in q.to_array().iter().zip(expected) {
                assert!((a - b).abs() < tol(), "{q:?}");
            }
        }
        // 180° about z maps x to -x; 90° about y maps z to x; -90° about x maps y to -z.
        assert!((cases[1].0 * Vec3::X).abs_diff_eq(-Vec3::X, tol()));
        assert!((cases[2].0 * Vec3::Z).abs_diff_eq(Vec3::X, tol()));
        assert!((cases[3].0 * Vec3::Y).abs_diff_eq(-Vec3::Z, tol()));
    }

    #[test]
    fn composition_order_is_the_matrix_product() {
        let p = Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.8);
        let q = Quat::from_axis_angle(Vec3::new(-1.0, 0.5, 2.0).normalize(), 2.1);
        let m = Mat3::from_quat(p) * Mat3::from_quat(q);
        assert!(Mat3::from_quat(p * q).abs_diff_eq(m, tol()));
        let r = mul_arr(p.to_array(), q.to_array());
        assert!(Quat::from_array(r).abs_diff_eq(p * q, tol()));
        let v = Vec3::new(0.3, -1.0, 2.0);
        assert!((p * (q * v)).abs_diff_eq((p * q) * v, tol()));
        let rv = rotate_arr(q.to_array(), v.to_array(), false);
        assert!(Vec3::from_array(rv).abs_diff_eq(q * v, tol()));
        let back = rotate_arr(q.to_array(), rv, true);
        assert!(Vec3::from_array(back).abs_diff_eq(v, tol()));
    }

    #[test]
    fn exp_log_pow() {
        let q = Quat::from_axis_angle(Vec3::new(0.0, 0.6, 0.8), 1.2);
        let l = log_pure(q);
        assert!(l.abs_diff_eq(Vec3::new(0.0, 0.6, 0.8) * 0.6, tol()));
        assert!(exp_pure(l).abs_diff_eq(q, tol()));
        assert!(q.ln().exp().abs_diff_eq(q, tol()));
        let g = Quat::from_xyzw(0.3, -0.2, 0.5, 1.5);
        assert!(g.ln().exp().abs_diff_eq(g, 10.0 * tol()));
        assert!(q
            .pow(0.5)
            .abs_diff_eq(Quat::from_axis_angle(Vec3::new(0.0, 0.6, 0.8), 0.6), tol()));
        assert!(q.pow(-1.0).abs_diff_eq(q.inverse(), tol()));
        assert!(q.pow(3.0).abs_diff_eq(q * q * q, tol()));
        assert_eq!(q.pow(0.0), Quat::IDENTITY);
        // Near identity.
        let tiny = Quat::from_axis_angle(Vec3::X, 1e-9);
        assert!((tiny.pow(2.0).x - (1e-9 as Real).sin()).abs() < tol());
        // Near 180°: w = 0 exactly and just below.
        let half = Quat::from_xyzw(0.0, 0.0, 1.0, 0.0);
        assert!(half
            .pow(0.5)
            .abs_diff_eq(Quat::from_axis_angle(Vec3::Z, consts::FRAC_PI_2), tol()));
        let near = Quat::from_axis_angle(Vec3::Z, consts::PI - 1e-7);
        assert!(near.pow(0.5).abs_diff_eq(
            Quat::from_axis_angle(Vec3::Z, (consts::PI - 1e-7) / 2.0),
            tol()
        ));
        assert!(log_pure(Quat::IDENTITY).length() == 0.0);
    }

    #[test]
    fn canonical_and_magnitude() {
        let q = Quat::from_xyzw(0.1, 0.2, 0.3, -0.9).normalize();
        assert!(q.canonical().w > 0.0);
        assert_eq!(
            Quat::from_xyzw(0.0, -1.0, 0.0, 0.0).canonical(),
            Quat::from_xyzw(0.0, 1.0, 0.0, 0.0)
        );
        assert_eq!(
            Quat::from_xyzw(-0.6, 0.8, 0.0, 0.0).canonical(),
            Quat::from_xyzw(0.6, -0.8, 0.0, 0.0)
        );
        assert_eq!(canonical_arr([0.0, 0.0, -1.0, 0.0]), [0.0, 0.0, 1.0, 0.0]);
        assert!((q.magnitude() - (-q).magnitude()).abs() < tol());
        assert!((Quat::from_rotation_y(2.5).magnitude() - 2.5).abs() < tol());
        assert!(Quat::from_rotation_y(1e-3).is_near_identity_within(2e-3));
        assert!(!Quat::from_rotation_y(1e-2).is_near_identity_within(2e-3));
    }

    #[test]
    fn checked_construction() {
        assert!(Quat::from_xyzw_checked(0.0, 0.0, 0.0, 2.0)
            .unwrap()
            .abs_diff_eq(Quat::IDENTITY, tol()));
        assert!(matches!(
            Quat::from_xyzw_checked(0.0, 0.0, 0.0, 0.0),
            Err(Error::Degenerate { .. })
        ));
        assert!(matches!(
            Quat::from_xyzw_checked(0.0, Real::NAN, 0.0, 1.0),
            Err(Error::NonFinite { index: 1, .. })
        ));
    }
}
