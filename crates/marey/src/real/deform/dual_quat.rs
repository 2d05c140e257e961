//! [`DualQuat`]: unit dual quaternions, the rigid transforms that dual quaternion skinning blends.
//!
//! A dual quaternion is `q = r + ε d` with `ε² = 0`. A rigid transform "rotate by the unit
//! quaternion `r`, then translate by `t`" is `r + ε (½ t r)`, `t` read as the pure quaternion
//! `(t, 0)`; it acts on a point by `p ↦ r p r* + t`. Products compose transforms like matrices
//! (`a * b` applies `b` first), and `q` and `-q` are the same transform, as with quaternions
//! (Kavan, Collins, Žára, O'Sullivan, "Geometric skinning with approximate dual quaternion
//! blending", ACM TOG 2008).

use super::super::prelude::*;
use core::ops::{Add, Mul, Neg};

/// A dual quaternion `real + ε dual` (both `(x, y, z, w)` as glam stores them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualQuat {
    /// The real part: the rotation, for a unit dual quaternion.
    pub real: Quat,
    /// The dual part: `½ t real` for a unit dual quaternion translating by `t`.
    pub dual: Quat,
}

/// `(x, y, z, w) = (v, 0)`.
#[inline(always)]
fn pure(v: Vec3) -> Quat {
    Quat::from_xyzw(v.x, v.y, v.z, 0.0)
}

impl DualQuat {
    /// No rotation, no translation.
    pub const IDENTITY: DualQuat = DualQuat {
        real: Quat::IDENTITY,
        dual: Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
    };

    /// The rigid transform "rotate by the unit quaternion `rotation`, then translate by
    /// `translation`".
    #[inline]
    #[must_use]
    pub fn from_rotation_translation(rotation: Quat, translation: Vec3) -> DualQuat {
        DualQuat {
            real: rotation,
            dual: (pure(translation) * rotation) * 0.5,
        }
    }

    /// A pure translation.
    #[must_use]
    pub fn from_translation(translation: Vec3) -> DualQuat {
        DualQuat::from_rotation_translation(Quat::IDENTITY, translation)
    }

    /// The rigid part of a matrix whose 3 x 3 part is a rotation (any scale is lost:
    /// `Quat::from_mat4` reads the rotation from the normalised axes).
    #[must_use]
    pub fn from_mat4(m: &Mat4) -> DualQuat {
        DualQuat::from_rotation_translation(Quat::from_mat4(m).normalize(), m.w_axis.truncate())
    }

    /// The rotation of a unit dual quaternion.
    #[must_use]
    pub fn rotation(&self) -> Quat {
        self.real
    }

    /// The translation `2 d r*` of a unit dual quaternion (vector part; divided by `|r|²`, so it
    /// is also right for a non-normalised one).
    #[inline(always)]
    #[must_use]
    pub fn translation(&self) -> Vec3 {
        let (r, d) = (self.real, self.dual);
        let (rv, dv) = (Vec3::new(r.x, r.y, r.z), Vec3::new(d.x, d.y, d.z));
        (dv * r.w - rv * d.w + rv.cross(dv)) * (2.0 / r.length_squared())
    }

    /// The 4 x 4 matrix of the rigid transform.
    #[must_use]
    pub fn to_mat4(&self) -> Mat4 {
        Mat4::from_rotation_translation(self.real.normalize(), self.translation())
    }

    /// The quaternion conjugate of both parts: the inverse of a unit dual quaternion.
    #[must_use]
    pub fn conjugate(&self) -> DualQuat {
        DualQuat {
            real: self.real.conjugate(),
            dual: self.dual.conjugate(),
        }
    }

    /// `|real|`, the norm a blend normalises by.
    #[must_use]
    pub fn norm(&self) -> Real {
        self.real.length()
    }

    /// Divides both parts by `|real|` (Kavan's DLB normalisation); a zero real part gives
    /// non-finite values.
    #[must_use]
    pub fn normalize(&self) -> DualQuat {
        let s = 1.0 / self.real.length();
        DualQuat {
            real: self.real * s,
            dual: self.dual * s,
        }
    }

    /// The 8-dimensional dot product.
    #[must_use]
    pub fn dot(&self, other: &DualQuat) -> Real {
        self.real.dot(other.real) + self.dual.dot(other.dual)
    }

    /// Applies the transform to a point: `r p r* + t` for a unit dual quaternion.
    #[inline(always)]
    #[must_use]
    pub fn transform_point3(&self, p: Vec3) -> Vec3 {
        self.real * p + self.translation()
    }

    /// Applies the rotation to a direction.
    #[must_use]
    pub fn transform_vector3(&self, v: Vec3) -> Vec3 {
        self.real * v
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.real.is_finite() && self.dual.is_finite()
    }
}

impl Mul for DualQuat {
    type Output = DualQuat;
    /// `(r₁ + ε d₁)(r₂ + ε d₂) = r₁ r₂ + ε (r₁ d₂ + d₁ r₂)`: applies `rhs` first.
    fn mul(self, rhs: DualQuat) -> DualQuat {
        DualQuat {
            real: self.real * rhs.real,
            dual: self.real * rhs.dual + self.dual * rhs.real,
        }
    }
}

impl Add for DualQuat {
    type Output = DualQuat;
    fn add(self, rhs: DualQuat) -> DualQuat {
        DualQuat {
            real: self.real + rhs.real,
            dual: self.dual + rhs.dual,
        }
    }
}

impl Mul<Real> for DualQuat {
    type Output = DualQuat;
    fn mul(self, s: Real) -> DualQuat {
        DualQuat {
            real: self.real * s,
            dual: self.dual * s,
        }
    }
}

impl Neg for DualQuat {
    type Output = DualQuat;
    fn neg(self) -> DualQuat {
        DualQuat {
            real: -self.real,
            dual: -self.dual,
        }
    }
}

impl Default for DualQuat {
    fn default() -> Self {
        DualQuat::IDENTITY
    }
}
