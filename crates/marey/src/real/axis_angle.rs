//! Axis-angle, Rodrigues' formula, rotation vectors and modified Rodrigues parameters.
//!
//! - **Axis-angle** `(n, θ)`: the rotation by `θ` radians about the unit axis `n`, right-hand
//!   rule; its quaternion is `(sin(θ/2) n, cos(θ/2))`.
//! - **Rodrigues' formula** (the lecture's): `R = I + sin θ K + (1 - cos θ) K²`, with `K` the
//!   cross-product matrix of `n` (`K v = n × v`). [`rodrigues_matrix`] computes it directly.
//! - **Rotation vector** `θ n` (scipy's `rotvec`), with `θ` in `[0, π]` on output.
//! - **MRPs** `p = tan(θ/4) n` (scipy's `mrp`): on output the set with `|p| <= 1` (`θ <= π`).
//!
//! The conversions are scipy's: Taylor series below 1e-3 rad keep `sin(θ/2)/θ` and its inverse
//! exact near the identity; near π everything stays well conditioned (no division by a small
//! number).
//!
//! ```
//! use marey::f64::axis_angle::{quat_from_rotvec, quat_to_rotvec};
//! let q = quat_from_rotvec([0.0, 0.0, std::f64::consts::PI]);
//! assert!((q[2] - 1.0).abs() < 1e-15 && q[3].abs() < 1e-15);
//! let v = quat_to_rotvec(q);
//! assert!((v[2] - std::f64::consts::PI).abs() < 1e-15);
//! ```

use super::prelude::*;
use super::quat::canonical_arr;

/// The quaternion of the rotation by `angle` radians about `axis` (any non-zero length; it is
/// normalised).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite input (index 0..3 for the axis, 3 for the angle);
/// [`Error::Degenerate`] for a zero axis.
pub fn from_axis_angle(axis: Vec3, angle: Real) -> Result<Quat> {
    check_finite("axis", &axis.to_array())?;
    if !angle.is_finite() {
        return Err(Error::NonFinite {
            what: "angle",
            index: 0,
            value: wide(angle),
        });
    }
    let n = axis.length();
    if n == 0.0 || !n.is_finite() {
        return Err(Error::Degenerate {
            what: "axis",
            index: 0,
            detail: "zero length".into(),
        });
    }
    Ok(Quat::from_axis_angle(axis / n, angle))
}

/// The unit axis and angle in `[0, π]` of a unit quaternion (`q` and `-q` give the same). For the
/// identity (no defined axis) the axis is `+x` and the angle 0.
#[must_use]
pub fn to_axis_angle(q: Quat) -> (Vec3, Real) {
    let q = Quat::from_array(canonical_arr(q.to_array()));
    let v = Vec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s == 0.0 {
        return (Vec3::X, 0.0);
    }
    (v / s, 2.0 * s.atan2(q.w))
}

/// Rodrigues' rotation formula: the matrix `I + sin θ K + (1 - cos θ) K²` of the rotation by
/// `angle` about the unit `axis` (`K` is the cross-product matrix of `axis`).
#[must_use]
pub fn rodrigues_matrix(axis: Vec3, angle: Real) -> Mat3 {
    let (s, c) = angle.sin_cos();
    let k = Mat3::from_cols(
        Vec3::new(0.0, axis.z, -axis.y),
        Vec3::new(-axis.z, 0.0, axis.x),
        Vec3::new(axis.y, -axis.x, 0.0),
    );
    Mat3::IDENTITY + k * s + (k * k) * (1.0 - c)
}

/// Rodrigues' formula applied to a vector: `v cos θ + (n × v) sin θ + n (n·v)(1 - cos θ)`.
#[must_use]
pub fn rodrigues_rotate(axis: Vec3, angle: Real, v: Vec3) -> Vec3 {
    let (s, c) = angle.sin_cos();
    v * c + axis.cross(v) * s + axis * (axis.dot(v) * (1.0 - c))
}

/// The quaternion `(x, y, z, w)` of the rotation vector `v = θ n` (radians), as scipy's
/// `from_rotvec`.
#[inline(always)]
#[must_use]
pub fn quat_from_rotvec(v: [Real; 3]) -> [Real; 4] {
    let angle = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let (s, c) = (0.5 * angle).sin_cos();
    quat_from_rotvec_sc(v, angle, s, c)
}

/// [`quat_from_rotvec`] given `angle = |v|` and `(sin, cos)(angle/2)`; shared with the batch
/// kernels, which get the sine and cosine from the vectorisable `fastmath`.
#[inline(always)]
pub(crate) fn quat_from_rotvec_sc(v: [Real; 3], angle: Real, s: Real, c: Real) -> [Real; 4] {
    let a2 = angle * angle;
    let small = angle <= 1e-3;
    let series = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0;
    let div = if small { 1.0 } else { angle };
    let scale = if small { series } else { s / div };
    [scale * v[0], scale * v[1], scale * v[2], c]
}

/// The rotation vector `θ n` (radians, `θ` in `[0, π]`) of a unit quaternion, as scipy's
/// `as_rotvec` (canonical form first, so `q` and `-q` agree).
#[inline(always)]
#[must_use]
pub fn quat_to_rotvec(q: [Real; 4]) -> [Real; 3] {
    quat_to_rotvec_with(q, Real::atan2, Real::sin)
}

/// [`quat_to_rotvec`] with the `atan2` and `sin` to use.
#[inline(always)]
pub(crate) fn quat_to_rotvec_with(
    q: [Real; 4],
    atan2: impl Fn(Real, Real) -> Real,
    sin: impl Fn(Real) -> Real,
) -> [Real; 3] {
    let q = canonical_arr(q);
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    let angle = 2.0 * atan2(n, q[3]);
    let a2 = angle * angle;
    let small = angle <= 1e-3;
    let series = 2.0 + a2 / 12.0 + 7.0 * a2 * a2 / 2880.0;
    let div = if small { 1.0 } else { sin(0.5 * angle) };
    let scale = if small { series } else { angle / div };
    [scale * q[0], scale * q[1], scale * q[2]]
}

/// [`quat_from_rotvec`] on glam types.
#[must_use]
pub fn from_rotvec(v: Vec3) -> Quat {
    Quat::from_array(quat_from_rotvec(v.to_array()))
}

/// [`quat_to_rotvec`] on glam types.
#[must_use]
pub fn to_rotvec(q: Quat) -> Vec3 {
    Vec3::from_array(quat_to_rotvec(q.to_array()))
}

/// The quaternion of modified Rodrigues parameters `p = tan(θ/4) n`, as scipy's `from_mrp`:
/// `(2p, 1 - |p|²) / (1 + |p|²)`.
#[inline(always)]
#[must_use]
pub fn quat_from_mrp(p: [Real; 3]) -> [Real; 4] {
    let n1 = 1.0 + p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    let inv = 1.0 / n1;
    [
        2.0 * p[0] * inv,
        2.0 * p[1] * inv,
        2.0 * p[2] * inv,
        (2.0 - n1) * inv,
    ]
}

/// The modified Rodrigues parameters of a unit quaternion, as scipy's `as_mrp`: the set with
/// `|p| <= 1` (sign of `q` chosen so `w >= 0`), `p = v / (1 + |w|)`.
#[inline(always)]
#[must_use]
pub fn quat_to_mrp(q: [Real; 4]) -> [Real; 3] {
    let sign = if q[3] < 0.0 { -1.0 } else { 1.0 };
    let k = sign / (1.0 + sign * q[3]);
    [k * q[0], k * q[1], k * q[2]]
}

#[cfg(test)]
mod tests {
    #![allow(clippy::needless_range_loop)]
    use super::*;

    fn tol() -> Real {
        if Real::EPSILON < 1e-10 {
            1e-12
        } else {
            2e-5
        }
    }

    #[test]
    fn rodrigues_matches_the_quaternion_route() {
        for &(axis, angle) in &[
            (Vec3::new(1.0, 2.0, 3.0), 0.7),
            (Vec3::new(0.0, 0.0, 1.0), consts::PI),
            (Vec3::new(-1.0, 0.5, 0.2), -2.0),
            (Vec3::new(0.3, 0.3, -0.9), 1e-9),
        ] {
            let n = axis.normalize();
            let r = rodrigues_matrix(n, angle);
            let q = from_axis_angle(axis, angle).unwrap();
            assert!(r.abs_diff_eq(Mat3::from_quat(q), tol()), "{axis} {angle}");
            let v = Vec3::new(0.4, -2.0, 1.0);
            assert!(rodrigues_rotate(n, angle, v).abs_diff_eq(q * v, 10.0 * tol()));
        }
    }

    #[test]
    fn axis_angle_round_trip_and_errors() {
        let q = from_axis_angle(Vec3::new(0.0, 3.0, 4.0), 2.0).unwrap();
        let (n, a) = to_axis_angle(q);
        assert!(n.abs_diff_eq(Vec3::new(0.0, 0.6, 0.8), tol()) && (a - 2.0).abs() < tol());
        let (n, a) = to_axis_angle(-q);
        assert!(n.abs_diff_eq(Vec3::new(0.0, 0.6, 0.8), tol()) && (a - 2.0).abs() < tol());
        assert_eq!(to_axis_angle(Quat::IDENTITY), (Vec3::X, 0.0));
        assert!(matches!(
            from_axis_angle(Vec3::ZERO, 1.0),
            Err(Error::Degenerate { .. })
        ));
        assert!(matches!(
            from_axis_angle(Vec3::X, Real::INFINITY),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            from_axis_angle(Vec3::new(0.0, Real::NAN, 1.0), 1.0),
            Err(Error::NonFinite { index: 1, .. })
        ));
    }

    #[test]
    fn rotvec_round_trip_small_large_and_pi() {
        for v in [
            [0.0, 0.0, 0.0],
            [1e-8, -2e-8, 3e-9],
            [1e-3, 0.0, 0.0],
            [0.3, -1.2, 2.0],
            [0.0, consts::PI, 0.0],
            [consts::PI - 1e-9, 0.0, 0.0],
        ] {
            let q = quat_from_rotvec(v);
            let n: Real = q.iter().map(|x| x * x).sum();
            assert!((n - 1.0).abs() < tol());
            let back = quat_to_rotvec(q);
            let d: Real = quat_from_rotvec(back)
                .iter()
                .zip(&q)
                .map(|(a, b)| a * b)
                .sum();
            assert!((d.abs() - 1.0).abs() < tol(), "{v:?} {back:?}");
            // Away from π (where ±π n are the same rotation) the vector itself comes back.
            if v.iter().map(|x| x * x).sum::<Real>() < 9.0 {
                for k in 0..3 {
                    assert!(
                        (back[k] - v[k]).abs() < tol() * (1.0 + v[k].abs()),
                        "{v:?} {back:?}"
                    );
                }
            }
            let g = Quat::from_scaled_axis(Vec3::from_array(v));
            assert!(Quat::from_array(q).abs_diff_eq(g, tol()));
        }
        // More than π wraps to the short way round.
        let v = quat_to_rotvec(quat_from_rotvec([0.0, 0.0, 4.0]));
        assert!((v[2] - (4.0 - 2.0 * consts::PI)).abs() < tol());
        assert!(to_rotvec(from_rotvec(Vec3::new(0.1, 0.2, 0.3)))
            .abs_diff_eq(Vec3::new(0.1, 0.2, 0.3), tol()));
    }

    #[test]
    fn mrp_round_trip_and_short_set() {
        let q = quat_from_rotvec([0.5, -0.4, 1.0]);
        let p = quat_to_mrp(q);
        let back = quat_from_mrp(p);
        for k in 0..4 {
            assert!((back[k] - q[k]).abs() < tol());
        }
        let neg = quat_to_mrp(q.map(|x| -x));
        assert_eq!(p.map(|x| (x * 1e9).round()), neg.map(|x| (x * 1e9).round()));
        // |p| = tan(θ/4).
        let theta: Real = (0.25 + 0.16 + 1.0 as Real).sqrt();
        let np = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!((np - (theta / 4.0).tan()).abs() < tol());
        // 180°: |p| = 1.
        let p = quat_to_mrp([0.0, 1.0, 0.0, 0.0]);
        assert_eq!(p, [0.0, 1.0, 0.0]);
    }
}
