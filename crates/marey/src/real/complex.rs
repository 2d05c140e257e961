//! 2-D rotations as unit complex numbers, as the lecture introduces them before quaternions.
//!
//! The rotation by `θ` is `z = cos θ + i sin θ`; rotating the point `p = x + i y` is the product
//! `z p`, composing is the product `z₁ z₂` (commutative in 2-D), and the inverse is the
//! conjugate. Its matrix is `[[cos θ, -sin θ], [sin θ, cos θ]]`.
//!
//! ```
//! use marey::f64::complex::Rot2;
//! use marey::f64::Vec2;
//! let r = Rot2::from_angle(std::f64::consts::FRAC_PI_2);
//! assert!((r * Vec2::X).abs_diff_eq(Vec2::Y, 1e-15));
//! assert!((r.compose(r).angle() - std::f64::consts::PI).abs() < 1e-15);
//! ```

use super::prelude::*;

/// A 2-D rotation stored as the unit complex number `re + i im = cos θ + i sin θ`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Rot2 {
    /// `cos θ`.
    pub re: Real,
    /// `sin θ`.
    pub im: Real,
}

impl Default for Rot2 {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Rot2 {
    /// The identity rotation, `1 + 0i`.
    pub const IDENTITY: Self = Self { re: 1.0, im: 0.0 };

    /// The rotation by `angle` radians, counter-clockwise.
    #[must_use]
    pub fn from_angle(angle: Real) -> Self {
        let (im, re) = angle.sin_cos();
        Self { re, im }
    }

    /// The rotation in the direction of the complex number `re + i im` (normalised).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite part, [`Error::Degenerate`] for zero.
    pub fn from_complex(re: Real, im: Real) -> Result<Self> {
        check_finite("complex", &[re, im])?;
        let n = re.hypot(im);
        if n == 0.0 {
            return Err(Error::Degenerate {
                what: "complex",
                index: 0,
                detail: "zero norm".into(),
            });
        }
        Ok(Self {
            re: re / n,
            im: im / n,
        })
    }

    /// The angle in `(-π, π]` radians.
    #[must_use]
    pub fn angle(self) -> Real {
        self.im.atan2(self.re)
    }

    /// `self * other`: rotate by `other`, then by `self` (the same either way in 2-D).
    #[must_use]
    pub fn compose(self, other: Self) -> Self {
        Self {
            re: self.re * other.re - self.im * other.im,
            im: self.re * other.im + self.im * other.re,
        }
    }

    /// The inverse rotation, the conjugate `re - i im`.
    #[must_use]
    pub fn inverse(self) -> Self {
        Self {
            re: self.re,
            im: -self.im,
        }
    }

    /// Rotates a point: the complex product `z (x + i y)`.
    #[must_use]
    pub fn rotate(self, v: Vec2) -> Vec2 {
        Vec2::new(self.re * v.x - self.im * v.y, self.im * v.x + self.re * v.y)
    }

    /// The 2x2 matrix `[[cos θ, -sin θ], [sin θ, cos θ]]`, row-major.
    #[must_use]
    pub fn to_rows(self) -> [[Real; 2]; 2] {
        [[self.re, -self.im], [self.im, self.re]]
    }

    /// Re-normalises to unit length (after many compositions rounding drifts).
    #[must_use]
    pub fn normalize(self) -> Self {
        let n = self.re.hypot(self.im);
        Self {
            re: self.re / n,
            im: self.im / n,
        }
    }

    /// Normalised linear interpolation from `self` (`t = 0`) to `end` (`t = 1`): the chord,
    /// re-projected onto the circle. Fast; the angle does not advance at a constant rate. When the
    /// two are exactly opposite the chord passes through 0 at `t = 1/2`; the result is then
    /// `self` rotated by 90° (the short ways round are equal).
    #[must_use]
    pub fn nlerp(self, end: Self, t: Real) -> Self {
        let re = self.re + (end.re - self.re) * t;
        let im = self.im + (end.im - self.im) * t;
        let n = re.hypot(im);
        if n <= Real::EPSILON {
            return self.compose(Self { re: 0.0, im: 1.0 });
        }
        Self {
            re: re / n,
            im: im / n,
        }
    }

    /// Spherical (here: circular) interpolation: the rotation by `t` times the shortest angle
    /// from `self` to `end`, `self (self⁻¹ end)^t`; constant angular velocity.
    #[must_use]
    pub fn slerp(self, end: Self, t: Real) -> Self {
        let d = self.inverse().compose(end).angle();
        self.compose(Self::from_angle(d * t))
    }
}

impl core::ops::Mul for Rot2 {
    type Output = Rot2;
    fn mul(self, rhs: Rot2) -> Rot2 {
        self.compose(rhs)
    }
}

impl core::ops::Mul<Vec2> for Rot2 {
    type Output = Vec2;
    fn mul(self, rhs: Vec2) -> Vec2 {
        self.rotate(rhs)
    }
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

    #[test]
    fn algebra() {
        let a = Rot2::from_angle(0.7);
        let b = Rot2::from_angle(-2.0);
        assert!(((a * b).angle() - (0.7 - 2.0)).abs() < tol());
        assert!(((a * a.inverse()).angle()).abs() < tol());
        let v = Vec2::new(1.0, 2.0);
        assert!(((a * b) * v).abs_diff_eq(a * (b * v), tol()));
        let m = a.to_rows();
        let mv = Vec2::new(m[0][0] * v.x + m[0][1] * v.y, m[1][0] * v.x + m[1][1] * v.y);
        assert!(mv.abs_diff_eq(a * v, tol()));
        assert!(Rot2::from_complex(0.0, 0.0).is_err());
        assert!((Rot2::from_complex(0.0, 3.0).unwrap().angle() - consts::FRAC_PI_2).abs() < tol());
        assert_eq!(Rot2::default(), Rot2::IDENTITY);
    }

    #[test]
    fn interpolation() {
        let a = Rot2::from_angle(0.2);
        let b = Rot2::from_angle(1.4);
        for k in 0..=10 {
            let t = k as Real / 10.0;
            assert!((a.slerp(b, t).angle() - (0.2 + 1.2 * t)).abs() < tol());
            let n = a.nlerp(b, t);
            assert!((n.re.hypot(n.im) - 1.0).abs() < tol());
        }
        // Across ±π, the short way.
        let a = Rot2::from_angle(3.0);
        let b = Rot2::from_angle(-3.0);
        let mid = a.slerp(b, 0.5);
        assert!((mid.angle().abs() - consts::PI).abs() < tol());
        assert!((a.nlerp(b, 0.5).angle().abs() - consts::PI).abs() < tol());
        // nlerp's angle is not linear in t.
        let a = Rot2::IDENTITY;
        let b = Rot2::from_angle(2.5);
        assert!((a.nlerp(b, 0.25).angle() - 0.625).abs() > 1e-3);
    }
}
