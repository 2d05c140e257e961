//! [`JointLimit`]: the one joint-limit model every solver honours.
//!
//! A limit constrains a joint's rotation *relative to its reference rotation* (by default the
//! skeleton's rest rotation, see [`Chain`](super::Chain)): with `r` the joint's local rotation and
//! `ref` its reference, the limited quantity is the deviation `d = ref⁻¹ r`, so that `r = ref d`.
//! Axes are given in the frame the deviation acts in (the joint's own frame at its reference
//! rotation): a hinge about the local x axis of a joint is `axis = Vec3::X` whatever its rest
//! rotation is.
//!
//! [`JointLimit::project`] maps any deviation to one inside the limit (itself when already
//! inside); every solver applies it after every update, so no returned pose lies outside.

use super::super::euler::{from_euler, to_euler, EulerSequence};
use super::super::prelude::*;

/// The rotations a joint may take, relative to its reference rotation (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointLimit {
    /// Any rotation (a ball joint).
    Free,
    /// One degree of freedom: a rotation by an angle in `[min, max]` (radians, within `[-π, π]`)
    /// about the unit `axis`.
    Hinge {
        /// Unit rotation axis.
        axis: Vec3,
        /// Smallest angle (radians, ≥ -π).
        min: Real,
        /// Largest angle (radians, ≤ π, ≥ `min`).
        max: Real,
    },
    /// A swing-twist cone: `d = swing * twist` with `twist` a rotation about the unit `axis` (the
    /// bone axis) by an angle in `[twist_min, twist_max]` and `swing` a rotation about an axis
    /// perpendicular to `axis` by at most `swing` radians (the half-angle of the cone the bone may
    /// point in).
    SwingTwist {
        /// Unit twist (bone) axis.
        axis: Vec3,
        /// Half-angle of the swing cone, in `[0, π]`.
        swing: Real,
        /// Smallest twist angle (radians, ≥ -π).
        twist_min: Real,
        /// Largest twist angle (radians, ≤ π, ≥ `twist_min`).
        twist_max: Real,
    },
    /// Per-axis ranges on the Euler angles of `d` in `sequence` (as
    /// [`to_euler`](super::super::euler::to_euler) returns them: the first and third angle in
    /// `[-π, π]`, the second in `[-π/2, π/2]` for Tait-Bryan sequences and `[0, π]` for proper
    /// ones). Ranges must lie within those intervals.
    Euler {
        /// The Euler sequence.
        sequence: EulerSequence,
        /// Smallest angle of each of the three axes.
        min: [Real; 3],
        /// Largest angle of each of the three axes.
        max: [Real; 3],
    },
}

/// Wraps an angle to `(-π, π]`.
#[inline]
pub(crate) fn wrap_angle(a: Real) -> Real {
    if a <= consts::PI && a > -consts::PI {
        return a;
    }
    let two_pi = 2.0 * consts::PI;
    let mut a = a % two_pi;
    if a > consts::PI {
        a -= two_pi;
    } else if a <= -consts::PI {
        a += two_pi;
    }
    a
}

/// The angle of `[min, max]` closest to `a` on the circle (`a` itself when inside).
#[inline]
pub(crate) fn clamp_circular(a: Real, min: Real, max: Real) -> Real {
    let a = wrap_angle(a);
    if a >= min && a <= max {
        return a;
    }
    let to_min = wrap_angle(a - min).abs();
    let to_max = wrap_angle(a - max).abs();
    if to_min <= to_max {
        min
    } else {
        max
    }
}

/// The signed angle of the twist of `q` about the unit `axis` (its rotation about `axis` in a
/// swing-twist decomposition), in `(-π, π]`.
#[inline]
pub(crate) fn twist_angle(q: Quat, axis: Vec3) -> Real {
    let s = q.xyz().dot(axis);
    if s == 0.0 && q.w == 0.0 {
        return 0.0;
    }
    wrap_angle(2.0 * s.atan2(q.w))
}

fn check_range(what: &'static str, min: Real, max: Real, lo: Real, hi: Real) -> Result<()> {
    check_finite(what, &[min, max])?;
    // A little slack so that ±π written in either precision is accepted.
    let slack = 1e-6;
    if min > max || min < lo - slack || max > hi + slack {
        return Err(Error::InvalidArgument {
            what,
            message: format!("expected {lo} <= min <= max <= {hi}, got min {min}, max {max}"),
        });
    }
    Ok(())
}

/// `axis` made unit; an error for a non-finite or (near) zero one.
pub(crate) fn unit_axis(what: &'static str, axis: Vec3) -> Result<Vec3> {
    check_finite(what, &axis.to_array())?;
    let n = axis.length();
    if n < 1e-6 {
        return Err(Error::Degenerate {
            what,
            index: 0,
            detail: format!("axis {axis} has (near) zero length"),
        });
    }
    Ok(axis / n)
}

impl JointLimit {
    /// A hinge about `axis` with angles in `[min, max]`.
    #[must_use]
    pub fn hinge(axis: Vec3, min: Real, max: Real) -> JointLimit {
        JointLimit::Hinge { axis, min, max }
    }

    /// Checks the limit and returns it with its axis normalised.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite number, [`Error::Degenerate`] `"axis"` for a zero
    /// axis, [`Error::InvalidArgument`] for a range outside the ones the variant documents or
    /// with `min > max`.
    pub fn validated(self) -> Result<JointLimit> {
        let pi = consts::PI;
        Ok(match self {
            JointLimit::Free => self,
            JointLimit::Hinge { axis, min, max } => {
                check_range("hinge range", min, max, -pi, pi)?;
                JointLimit::Hinge {
                    axis: unit_axis("axis", axis)?,
                    min: min.max(-pi),
                    max: max.min(pi),
                }
            }
            JointLimit::SwingTwist {
                axis,
                swing,
                twist_min,
                twist_max,
            } => {
                check_range("swing", 0.0, swing, 0.0, pi)?;
                check_range("twist range", twist_min, twist_max, -pi, pi)?;
                JointLimit::SwingTwist {
                    axis: unit_axis("axis", axis)?,
                    swing: swing.min(pi),
                    twist_min: twist_min.max(-pi),
                    twist_max: twist_max.min(pi),
                }
            }
            JointLimit::Euler { sequence, min, max } => {
                let (lo, hi) = if sequence.is_proper() {
                    (0.0, pi)
                } else {
                    (-consts::FRAC_PI_2, consts::FRAC_PI_2)
                };
                check_range("euler range", min[0], max[0], -pi, pi)?;
                check_range("euler range", min[1], max[1], lo, hi)?;
                check_range("euler range", min[2], max[2], -pi, pi)?;
                self
            }
        })
    }

    /// Degrees of freedom: 1 for a hinge, 3 otherwise.
    #[must_use]
    pub fn dof(&self) -> usize {
        match self {
            JointLimit::Hinge { .. } => 1,
            _ => 3,
        }
    }

    /// The deviation inside the limit closest to `d` (a unit quaternion); `d` itself when inside.
    /// Hinge: the twist of `d` about the axis, its angle clamped to the range (to the nearer end
    /// on the circle). Swing-twist: swing and twist clamped separately. Euler: each angle clamped.
    #[must_use]
    pub fn project(&self, d: Quat) -> Quat {
        match *self {
            JointLimit::Free => d,
            JointLimit::Hinge { axis, min, max } => {
                Quat::from_axis_angle(axis, clamp_circular(twist_angle(d, axis), min, max))
            }
            JointLimit::SwingTwist {
                axis,
                swing,
                twist_min,
                twist_max,
            } => {
                let t = twist_angle(d, axis);
                let twist = Quat::from_axis_angle(axis, t);
                let mut sw = d * twist.conjugate();
                if sw.w < 0.0 {
                    sw = -sw;
                }
                let angle = 2.0 * sw.w.clamp(-1.0, 1.0).acos();
                if angle > swing {
                    let v = sw.xyz();
                    let n = v.length();
                    sw = if n > 0.0 {
                        Quat::from_axis_angle(v / n, swing)
                    } else {
                        Quat::IDENTITY
                    };
                }
                sw * Quat::from_axis_angle(axis, clamp_circular(t, twist_min, twist_max))
            }
            JointLimit::Euler { sequence, min, max } => {
                let (a, _) = to_euler(sequence, d);
                let c0 = clamp_circular(a[0], min[0], max[0]);
                let c1 = a[1].clamp(min[1], max[1]);
                let c2 = clamp_circular(a[2], min[2], max[2]);
                if c0 == a[0] && c1 == a[1] && c2 == a[2] {
                    d
                } else {
                    from_euler(sequence, c0, c1, c2)
                }
            }
        }
    }

    /// The angle (radians) between `d` and its projection onto the limit: 0 inside.
    #[must_use]
    pub fn violation(&self, d: Quat) -> Real {
        angle_between(d, self.project(d))
    }

    /// A deviation inside the limit from three numbers in `[0, 1]`, spread over the whole
    /// allowed set (used to make random poses within limits).
    #[must_use]
    pub fn sample(&self, u: [Real; 3]) -> Quat {
        let lerp = |lo: Real, hi: Real, t: Real| lo + (hi - lo) * t;
        let pi = consts::PI;
        match *self {
            JointLimit::Free => from_euler(
                EulerSequence::parse("ZYX").unwrap_or_else(|_| unreachable_sequence()),
                lerp(-pi, pi, u[0]),
                lerp(-consts::FRAC_PI_2, consts::FRAC_PI_2, u[1]),
                lerp(-pi, pi, u[2]),
            ),
            JointLimit::Hinge { axis, min, max } => {
                Quat::from_axis_angle(axis, lerp(min, max, u[0]))
            }
            JointLimit::SwingTwist {
                axis,
                swing,
                twist_min,
                twist_max,
            } => {
                let (b1, b2) = axis.any_orthonormal_pair();
                let phi = lerp(-pi, pi, u[0]);
                let swing_axis = b1 * phi.cos() + b2 * phi.sin();
                Quat::from_axis_angle(swing_axis, swing * u[1])
                    * Quat::from_axis_angle(axis, lerp(twist_min, twist_max, u[2]))
            }
            JointLimit::Euler { sequence, min, max } => from_euler(
                sequence,
                lerp(min[0], max[0], u[0]),
                lerp(min[1], max[1], u[1]),
                lerp(min[2], max[2], u[2]),
            ),
        }
    }
}

fn unreachable_sequence() -> EulerSequence {
    // "ZYX" always parses; this keeps the code free of panics all the same.
    EulerSequence::all()[0]
}

/// The angle of the rotation taking `a` to `b` (unit quaternions), in `[0, π]`.
#[inline]
#[must_use]
pub fn angle_between(a: Quat, b: Quat) -> Real {
    // |a - b| = 2 sin(θ / 4) for unit quaternions on the same hemisphere: accurate near 0, where
    // 2 acos(a · b) is not.
    let sign = if a.dot(b) < 0.0 { -1.0 } else { 1.0 };
    let diff = (a - b * sign).length();
    4.0 * (0.5 * diff).min(1.0).asin()
}
