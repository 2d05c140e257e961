//! Interpolation between two rotations, and keyed [`Slerp`] over many keys.
//!
//! The lecture compares five ways to go from a rotation `q0` to a rotation `q1` as a parameter
//! `a` runs over `[0, 1]`:
//!
//! | function                 | what it interpolates             | a rotation? | angular velocity |
//! |--------------------------|----------------------------------|-------------|------------------|
//! | [`lerp`]                 | the four quaternion components   | no (norm < 1) | not constant   |
//! | [`nlerp`]                | the same, then normalised        | yes         | not constant     |
//! | [`slerp`]                | the arc of the great circle      | yes         | **constant**     |
//! | [`matrix_blend`]         | the nine matrix entries, then the nearest rotation | yes | not constant |
//! | [`euler_lerp`]           | the three Euler angles           | yes         | not constant     |
//!
//! Slerp is Shoemake's (1985) `slerp(q0, q1, a) = q0 (q0⁻¹ q1)^a = (q1 q0⁻¹)^a q0`: both forms
//! are here ([`slerp`] and [`slerp_world`]) and agree. It turns about one fixed axis at a constant
//! rate. Because `q` and `-q` are one rotation, two rotations are joined by two arcs: the short
//! one (at most 180°, [`Path::Shortest`], the default everywhere) and the long one (at least
//! 180°, [`Path::Long`]).
//!
//! ## Angular velocity
//!
//! Every method has an `*_angular_velocity` companion that returns `ω(a)`, the angular velocity
//! **in the world (fixed) frame**, in radians **per unit of the parameter `a`**: the vector `ω`
//! with `dR/da = [ω]× R`. Divide by the duration of the interval for rad/s. The body-frame
//! velocity (`dR/da = R [ω_b]×`) is `ω_b = q⁻¹ ω q`. Keyed interpolators ([`Slerp`],
//! [`Squad`](super::squad::Squad), [`RotationSpline`](super::spline::RotationSpline)) return
//! rad/s in the [`Frame`] asked for.
//!
//! ## Input
//!
//! The two-rotation functions take **unit** quaternions (`(x, y, z, w)`) and do not check them:
//! they are the building blocks of hot loops. The keyed [`Slerp`] checks and normalises its keys
//! once, in its constructor.
//!
//! ```
//! use marey::f64::interp::{slerp, slerp_world, Path};
//! use marey::f64::{Quat, Vec3};
//! let q0 = Quat::from_axis_angle(Vec3::Z, 0.0);
//! let q1 = Quat::from_axis_angle(Vec3::Z, 1.0);
//! let half = slerp(q0, q1, 0.5, Path::Shortest);
//! assert!((half - Quat::from_axis_angle(Vec3::Z, 0.5)).length() < 1e-15);
//! assert!((half - slerp_world(q0, q1, 0.5, Path::Shortest)).length() < 1e-15);
//! ```

use super::euler::{from_euler, to_euler, EulerSequence};
use super::fastmath::{self, sin_cos_fast, SIN_COS_FAST_LIMIT};
use super::matrix::nearest_rotation;
use super::prelude::*;

/// Which of the two arcs between two rotations to follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Path {
    /// The short arc: a turn of at most 180° (π rad). The default; what scipy's `Slerp` does.
    #[default]
    Shortest,
    /// The long arc: a turn of at least 180°, the complement to a full turn (2π) of the short one.
    /// Between two equal rotations it is a full turn about the x axis (any axis would do).
    Long,
}

/// The frame an angular velocity is expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Frame {
    /// The fixed (world, space) frame: `dR/dt = [ω]× R`.
    #[default]
    World,
    /// The moving (body, local) frame of the interpolated rotation: `dR/dt = R [ω]×`. scipy's
    /// `RotationSpline(t, 1)` returns this one.
    Body,
}

/// What a keyed interpolator does with a sample time outside `[t_first, t_last]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Extrapolate {
    /// Refuse: `Err(Error::InvalidArgument)` naming the first such sample (scipy's `Slerp`).
    #[default]
    Error,
    /// Hold the first (last) key's value; the angular velocity outside is zero.
    Clamp,
    /// Continue the first (last) interval's motion: for slerp, keep turning at the same rate;
    /// for the spline, evaluate the end pieces' polynomials (scipy's `RotationSpline`).
    Extrapolate,
}

// ----------------------------------------------------------------------------------------------
// Two-rotation interpolation.

/// Componentwise linear interpolation `(1 - a) q0 + a q1`, **not** normalised.
///
/// Shown for the lecture's point: the result is not a unit quaternion (its norm dips below 1
/// between two different rotations), so it is not a rotation until normalised ([`nlerp`]).
/// No hemisphere correction is made: the components are blended as given.
#[must_use]
pub fn lerp(q0: Quat, q1: Quat, a: Real) -> Quat {
    q0 * (1.0 - a) + q1 * a
}

/// `q1`, or `-q1`, whichever is on the side of `q0` that `path` asks for (the same rotation).
#[must_use]
fn align_sign(q0: Quat, q1: Quat, path: Path) -> Quat {
    let d = q0.dot(q1);
    let flip = match path {
        Path::Shortest => d < 0.0,
        Path::Long => d > 0.0,
    };
    if flip {
        -q1
    } else {
        q1
    }
}

/// Normalised linear interpolation: [`lerp`] of `q0` and `±q1` (the sign `path` picks), divided
/// by its norm.
///
/// Cheap and a rotation, but its angular velocity is not constant (it is fastest mid-way).
///
/// # Errors
///
/// `Err(Error::Degenerate)` where the blend is the zero quaternion (only on [`Path::Long`] between
/// two equal rotations at `a = 1/2`).
pub fn nlerp(q0: Quat, q1: Quat, a: Real, path: Path) -> Result<Quat> {
    let p = lerp(q0, align_sign(q0, q1, path), a);
    let n = p.length();
    if n > Real::MIN_POSITIVE.sqrt() {
        Ok(p * (1.0 / n))
    } else {
        Err(Error::Degenerate {
            what: "nlerp",
            index: 0,
            detail: "zero blend".into(),
        })
    }
}

/// World-frame angular velocity of [`nlerp`] (and of the rotation [`lerp`] represents), in rad
/// per unit of `a`: with `p(a) = (1 - a) q0 + a q1'`, `ω = 2 vec(p' p*) / |p|²`.
///
/// Zero where the blend is the zero quaternion.
#[must_use]
pub fn nlerp_angular_velocity(q0: Quat, q1: Quat, a: Real, path: Path) -> Vec3 {
    let q1 = align_sign(q0, q1, path);
    let p = lerp(q0, q1, a);
    let dp = q1 - q0;
    let n2 = p.length_squared();
    if n2 > Real::MIN_POSITIVE {
        (dp * p.conjugate()).xyz() * (2.0 / n2)
    } else {
        Vec3::ZERO
    }
}

/// scipy's canonical sign (`w > 0`, ties broken by the first non-zero of x, y, z) or its
/// opposite, whichever `path` asks for. Returns the quaternion and whether it was negated.
#[inline]
fn path_sign(d: Quat, path: Path) -> (Quat, bool) {
    let neg = d.w < 0.0
        || (d.w == 0.0 && (d.x < 0.0 || (d.x == 0.0 && (d.y < 0.0 || (d.y == 0.0 && d.z < 0.0)))));
    let flip = match path {
        Path::Shortest => neg,
        Path::Long => !neg,
    };
    (if flip { -d } else { d }, flip)
}

/// Unit axis and angle of a unit quaternion `d` taken as given (no sign change): the angle is
/// `2 atan2(|v|, w)` in `[0, 2π]`; for `v = 0` the axis is x. No division by a small number: the
/// axis is `v / |v|`, exact to rounding however small `v` is.
#[inline]
pub(crate) fn axis_angle_of(d: Quat) -> (Vec3, Real) {
    let v = d.xyz();
    let s = v.length();
    let angle = 2.0 * s.atan2(d.w);
    let axis = if s > 0.0 { v * (1.0 / s) } else { Vec3::X };
    (axis, angle)
}

/// The turn from `q0` to `q1` along `path`, in the body frame of `q0`: `q1 ≅ q0 * exp(angle·axis)`.
/// Returns `(axis, angle, end)` where `end = ±q1` is the sign of `q1` that the arc reaches
/// (`end = q0 * (sin(angle/2) axis, cos(angle/2))` up to rounding). The angle is in `[0, π]` for
/// [`Path::Shortest`] (following scipy's canonical sign at exactly 180°) and `[π, 2π]` for
/// [`Path::Long`].
#[inline]
pub(crate) fn body_turn(q0: Quat, q1: Quat, path: Path) -> (Vec3, Real, Quat) {
    let (d, flip) = path_sign(q0.conjugate() * q1, path);
    let (axis, angle) = axis_angle_of(d);
    (axis, angle, if flip { -q1 } else { q1 })
}

/// `(sin(θ/2) axis, cos(θ/2))`, the exponential of the rotation vector `θ·axis`.
#[inline]
fn exp_axis(axis: Vec3, theta: Real) -> Quat {
    let (s, c) = fastmath::sin_cos(0.5 * theta);
    Quat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c)
}

/// Spherical linear interpolation in the lecture's first form, `q0 (q0⁻¹ q1)^a`.
///
/// Turns about one axis fixed in the body of `q0` at the constant rate [`slerp_angular_velocity`].
/// `a = 0` gives `q0` exactly and `a = 1` gives `±q1` exactly (the second half of the arc is
/// evaluated from the `q1` end). Any real `a` is accepted: outside `[0, 1]` the turn continues.
/// Stable for every pair: near 0° the axis is `v/|v|` (never divided by a vanishing sine), and
/// near 180° the angle comes from `atan2`.
#[must_use]
pub fn slerp(q0: Quat, q1: Quat, a: Real, path: Path) -> Quat {
    let (axis, angle, end) = body_turn(q0, q1, path);
    if a <= 0.5 {
        q0 * exp_axis(axis, a * angle)
    } else {
        end * exp_axis(axis, (a - 1.0) * angle)
    }
}

/// Spherical linear interpolation in the lecture's second form, `(q1 q0⁻¹)^a q0`: the turn about
/// an axis fixed in the world. Equal to [`slerp`] (the axis `R(q0) n` in the world is the body
/// axis `n` of `q0`); `a = 0` and `a = 1` are exact as there.
#[must_use]
pub fn slerp_world(q0: Quat, q1: Quat, a: Real, path: Path) -> Quat {
    let (d, flip) = path_sign(q1 * q0.conjugate(), path);
    let (axis, angle) = axis_angle_of(d);
    if a <= 0.5 {
        exp_axis(axis, a * angle) * q0
    } else {
        let end = if flip { -q1 } else { q1 };
        exp_axis(axis, (a - 1.0) * angle) * end
    }
}

/// World-frame angular velocity of [`slerp`], in rad per unit of `a`: the constant vector
/// `angle · R(q0) axis` (independent of `a`).
#[must_use]
pub fn slerp_angular_velocity(q0: Quat, q1: Quat, path: Path) -> Vec3 {
    let (axis, angle, _) = body_turn(q0, q1, path);
    q0 * (axis * angle)
}

/// The quaternion power `q^t = exp(t log q)` of a unit quaternion, taken as given (not made
/// canonical first, so `(-q)^t` is the long way round): `(sin(tθ/2) n, cos(tθ/2))` with
/// `θ = 2 atan2(|v|, w)`.
#[must_use]
pub fn quat_pow(q: Quat, t: Real) -> Quat {
    let (axis, angle) = axis_angle_of(q);
    exp_axis(axis, t * angle)
}

/// Blends the rotation matrices, `M(a) = (1 - a) R(q0) + a R(q1)`, then takes the nearest
/// rotation (the orthogonal factor of the polar decomposition, [`nearest_rotation`]).
///
/// The lecture's point: the blend of two rotation matrices is not a rotation, and re-orthonormalising
/// it costs an eigen-decomposition; the result is a rotation but not at constant velocity.
///
/// # Errors
///
/// `Err(Error::Degenerate)` where `det M(a) <= 0`: the blend of two rotations 180° apart at
/// `a = 1/2` is singular.
///
/// [`nearest_rotation`]: super::matrix::nearest_rotation
pub fn matrix_blend(q0: Quat, q1: Quat, a: Real) -> Result<Quat> {
    let m = Mat3::from_quat(q0) * (1.0 - a) + Mat3::from_quat(q1) * a;
    // Rotations 180° apart blend at a = 1/2 into a rank-1 matrix (det 0 up to rounding), whose
    // nearest rotation is not unique.
    let det = m.determinant();
    if det > 16.0 * Real::EPSILON {
        return nearest_rotation(m);
    }
    Err(Error::Degenerate {
        what: "matrix blend",
        index: 0,
        detail: format!("determinant {det}: the blend of rotations 180° apart is singular"),
    })
}

/// World-frame angular velocity of [`matrix_blend`], rad per unit of `a`, exactly: with
/// `M = R S` (polar decomposition, `S` symmetric positive definite) and `M' = R(q1) - R(q0)`, the
/// body rate `w` solves `(tr(S) I - S) w = vee(Rᵀ M' - M'ᵀ R)` (the skew part of `Rᵀ M' = \[w\]× S
/// + S'`); the world rate is `R w`.
///
/// # Errors
///
/// As [`matrix_blend`].
pub fn matrix_blend_angular_velocity(q0: Quat, q1: Quat, a: Real) -> Result<Vec3> {
    let (m0, m1) = (Mat3::from_quat(q0), Mat3::from_quat(q1));
    let r = nearest_rotation(m0 * (1.0 - a) + m1 * a)?;
    let rm = Mat3::from_quat(r);
    let s = rm.transpose() * (m0 * (1.0 - a) + m1 * a);
    let s = (s + s.transpose()) * 0.5;
    let k = rm.transpose() * (m1 - m0);
    let k = k - k.transpose();
    let rhs = Vec3::new(k.y_axis.z, k.z_axis.x, k.x_axis.y);
    let tr = s.x_axis.x + s.y_axis.y + s.z_axis.z;
    let lhs = Mat3::from_diagonal(Vec3::splat(tr)) - s;
    Ok(r * (lhs.inverse() * rhs))
}

/// The unit vector of axis 0, 1, 2 (x, y, z).
fn basis(axis: usize) -> Vec3 {
    Vec3::AXES[axis]
}

/// Interpolates Euler angles linearly, `e(a) = (1 - a) e0 + a e1` (radians, in `seq`), and
/// returns the rotation of `e(a)`.
///
/// The lecture's point: it is a rotation, but neither the shortest path nor at constant velocity,
/// and it depends on the sequence and on which of the equivalent triples the keys hold.
#[must_use]
pub fn euler_lerp(seq: EulerSequence, e0: [Real; 3], e1: [Real; 3], a: Real) -> Quat {
    let e: [Real; 3] = core::array::from_fn(|k| e0[k] + (e1[k] - e0[k]) * a);
    from_euler(seq, e[0], e[1], e[2])
}

/// World-frame angular velocity of [`euler_lerp`], rad per unit of `a`. For the matrix product
/// `R = R_A(α) R_B(β) R_C(γ)` (the axes in product order: as written for an intrinsic sequence,
/// reversed for an extrinsic one) it is `α' e_A + β' R_A e_B + γ' R_A R_B e_C`.
#[must_use]
pub fn euler_lerp_angular_velocity(
    seq: EulerSequence,
    e0: [Real; 3],
    e1: [Real; 3],
    a: Real,
) -> Vec3 {
    let e: [Real; 3] = core::array::from_fn(|k| e0[k] + (e1[k] - e0[k]) * a);
    let rate: [Real; 3] = core::array::from_fn(|k| e1[k] - e0[k]);
    let ax = seq.axes();
    // Product order: (axis, angle, rate) from left to right.
    let order: [usize; 3] = if seq.is_intrinsic() {
        [0, 1, 2]
    } else {
        [2, 1, 0]
    };
    let mut frame = Quat::IDENTITY;
    let mut w = Vec3::ZERO;
    for &k in &order {
        let axis = basis(ax[k]);
        w += frame * axis * rate[k];
        frame *= Quat::from_axis_angle(axis, e[k]);
    }
    w
}

/// A two-rotation interpolation method, for [`interpolate_pair`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// [`lerp`] (components, not normalised; the angular velocity is that of [`nlerp`]).
    Lerp,
    /// [`nlerp`].
    Nlerp,
    /// [`slerp`], `q0 (q0⁻¹ q1)^a`.
    Slerp,
    /// [`slerp_world`], `(q1 q0⁻¹)^a q0`.
    SlerpWorld,
    /// [`matrix_blend`].
    MatrixBlend,
    /// [`euler_lerp`] of the keys' Euler angles in this sequence (scipy's `as_euler` ranges).
    EulerLerp(EulerSequence),
}

impl Method {
    /// Parses `"lerp"`, `"nlerp"`, `"slerp"`, `"slerp_world"`, `"matrix"` or `"euler:<seq>"`
    /// (e.g. `"euler:XYZ"`).
    ///
    /// # Errors
    ///
    /// `InvalidArgument` for another name, `UnknownSequence` for a bad sequence.
    pub fn parse(name: &str) -> Result<Self> {
        Ok(match name {
            "lerp" => Method::Lerp,
            "nlerp" => Method::Nlerp,
            "slerp" => Method::Slerp,
            "slerp_world" => Method::SlerpWorld,
            "matrix" => Method::MatrixBlend,
            _ => match name.strip_prefix("euler:") {
                Some(seq) => Method::EulerLerp(EulerSequence::parse(seq)?),
                None => {
                    return Err(Error::InvalidArgument {
                        what: "method",
                        message: format!(
                            "expected 'lerp', 'nlerp', 'slerp', 'slerp_world', 'matrix' or \
                             'euler:<seq>', got {name:?}"
                        ),
                    })
                }
            },
        })
    }
}

/// Interpolates from `q0` to `q1` (`(x, y, z, w)`, normalised here) by `method` at each parameter
/// `a[k]`, into `out[k]`; with `omega`, also the world-frame angular velocity per unit of `a`.
/// `path` applies to the quaternion methods (lerp, nlerp, slerp).
///
/// # Errors
///
/// Non-finite or zero `q0`/`q1`, non-finite `a` (with index), length mismatches; a degenerate
/// blend (nlerp on the long way between equal rotations, matrix blend of rotations 180° apart).
pub fn interpolate_pair(
    method: Method,
    path: Path,
    q0: [Real; 4],
    q1: [Real; 4],
    a: &[Real],
    out: &mut [[Real; 4]],
    mut omega: Option<&mut [[Real; 3]]>,
) -> Result<()> {
    let q = unit_keys(&[q0, q1])?;
    let (q0, q1) = (q[0], q[1]);
    check_finite("t", a)?;
    check_len("out", out.len(), a.len(), false)?;
    if let Some(w) = omega.as_deref() {
        check_len("omega", w.len(), a.len(), false)?;
    }
    let euler = match method {
        Method::EulerLerp(seq) => Some((seq, to_euler(seq, q0).0, to_euler(seq, q1).0)),
        _ => None,
    };
    for (k, &x) in a.iter().enumerate() {
        let index_err = |e: Error| match e {
            Error::Degenerate { what, detail, .. } => Error::Degenerate {
                what,
                index: k,
                detail,
            },
            e => e,
        };
        let (r, w) = match method {
            Method::Lerp => (
                lerp(q0, align_sign(q0, q1, path), x),
                nlerp_angular_velocity(q0, q1, x, path),
            ),
            Method::Nlerp => (
                nlerp(q0, q1, x, path).map_err(index_err)?,
                nlerp_angular_velocity(q0, q1, x, path),
            ),
            Method::Slerp => (slerp(q0, q1, x, path), slerp_angular_velocity(q0, q1, path)),
            Method::SlerpWorld => (
                slerp_world(q0, q1, x, path),
                slerp_angular_velocity(q0, q1, path),
            ),
            Method::MatrixBlend => {
                let r = matrix_blend(q0, q1, x).map_err(index_err)?;
                let w = if omega.is_some() {
                    matrix_blend_angular_velocity(q0, q1, x).map_err(index_err)?
                } else {
                    Vec3::ZERO
                };
                (r, w)
            }
            Method::EulerLerp(_) => {
                let (seq, e0, e1) = euler.expect("set above");
                (
                    euler_lerp(seq, e0, e1, x),
                    euler_lerp_angular_velocity(seq, e0, e1, x),
                )
            }
        };
        out[k] = r.to_array();
        if let Some(wo) = omega.as_deref_mut() {
            wo[k] = w.to_array();
        }
    }
    Ok(())
}

// ----------------------------------------------------------------------------------------------
// Keyed slerp.

/// Key times, checked once: finite, at least `needed` of them, strictly increasing.
///
/// Shared by [`Slerp`], [`Squad`](super::squad::Squad) and
/// [`RotationSpline`](super::spline::RotationSpline). Interval `i` is `[t_i, t_{i+1})`; the last
/// key belongs to the last interval.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyTimes {
    times: Vec<Real>,
}

impl KeyTimes {
    /// Checks and copies `times`.
    ///
    /// # Errors
    ///
    /// `TooFewKeys` (fewer than `needed`), `NonFinite` (index and value), `NotIncreasing` (the
    /// first key not greater than the one before, with both values).
    pub fn new(times: &[Real], needed: usize) -> Result<Self> {
        if times.len() < needed {
            return Err(Error::TooFewKeys {
                what: "times",
                needed,
                found: times.len(),
            });
        }
        check_finite("times", times)?;
        for i in 1..times.len() {
            // All finite (checked above), so `<=` is "not greater".
            if times[i] <= times[i - 1] {
                return Err(Error::NotIncreasing {
                    what: "times",
                    index: i,
                    previous: wide(times[i - 1]),
                    value: wide(times[i]),
                });
            }
        }
        Ok(Self {
            times: times.to_vec(),
        })
    }

    /// The key times.
    #[must_use]
    pub fn as_slice(&self) -> &[Real] {
        &self.times
    }

    /// `(first, last)` key time.
    #[must_use]
    pub fn domain(&self) -> (Real, Real) {
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// The interval holding `t`: the largest `i` with `t_i <= t`, clamped to `0..=n-2`. Binary
    /// search.
    #[must_use]
    pub fn interval(&self, t: Real) -> usize {
        let n = self.times.len();
        let i = self.times[1..n - 1].partition_point(|&k| k <= t);
        i.min(n - 2)
    }

    /// The interval reaching `t` from the left: the largest `i` with `t_i < t`, clamped to
    /// `0..=n-2` (scipy's `Slerp` convention). Binary search.
    #[must_use]
    pub fn interval_left(&self, t: Real) -> usize {
        let n = self.times.len();
        self.times[1..n - 1].partition_point(|&k| k < t).min(n - 2)
    }

    /// Checks the sample times against the domain for `mode`: non-finite samples are always an
    /// error (`NonFinite`), out-of-range ones only under [`Extrapolate::Error`].
    pub(crate) fn check_samples(&self, t: &[Real], mode: Extrapolate) -> Result<()> {
        let (lo, hi) = self.domain();
        // One pass without early exit (vectorises); the error path then finds the index.
        let mut bad = false;
        for &x in t {
            bad |= !x.is_finite() | (mode == Extrapolate::Error && !(x >= lo && x <= hi));
        }
        if !bad {
            return Ok(());
        }
        check_finite("times", t)?;
        let index = t.iter().position(|&x| !(x >= lo && x <= hi)).unwrap_or(0);
        Err(Error::InvalidArgument {
            what: "times",
            message: format!(
                "interpolation times must be within the range [{lo}, {hi}], both inclusive; \
                 sample {index} is {}",
                t[index]
            ),
        })
    }
}

/// Finds intervals for a stream of sample times: walks forward from the previous interval
/// (sorted samples cost O(1) each), falls back to binary search for a jump backwards or a long
/// jump forwards (unsorted samples cost O(log n)).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Cursor {
    i: usize,
}

impl Cursor {
    /// The interval of `t` among `times` (at least two), clamped to `0..=times.len()-2`: the
    /// largest `i` with `times[i] <= t` (intervals `[t_i, t_{i+1})`, scipy's `PPoly`), or with
    /// `LEFT` the largest `i` with `times[i] < t` (intervals `(t_i, t_{i+1}]`, scipy's `Slerp`,
    /// which reaches a key from the interval that ends there).
    #[inline(always)]
    pub(crate) fn seek<const LEFT: bool>(&mut self, times: &[Real], t: Real) -> usize {
        let before = |k: Real| if LEFT { k < t } else { k <= t };
        let last = times.len() - 2;
        let mut i = self.i;
        if i == 0 || before(times[i]) {
            let mut steps = 0;
            while i < last && before(times[i + 1]) {
                i += 1;
                steps += 1;
                if steps == 8 {
                    i += times[i + 1..last + 1].partition_point(|&k| before(k));
                    break;
                }
            }
        } else {
            i = times[1..=last].partition_point(|&k| before(k));
        }
        self.i = i;
        i
    }
}

/// Applies an [`Extrapolate`] mode to one sample time (`Error` was checked before).
#[inline]
pub(crate) fn clamp_time(t: Real, lo: Real, hi: Real, mode: Extrapolate) -> Real {
    if mode == Extrapolate::Clamp {
        t.max(lo).min(hi)
    } else {
        t
    }
}

/// Samples per chunk of the batch kernels (their scratch arrays live on the stack).
pub(crate) const CHUNK: usize = 128;

/// `(sin, cos)` of every element, with the vectorisable [`sin_cos_fast`] when the whole slice is
/// within its range (always, for interpolation inside the keys), else [`fastmath::sin_cos`].
///
/// [`sin_cos_fast`]: super::fastmath::sin_cos_fast
/// [`fastmath::sin_cos`]: super::fastmath::sin_cos
#[inline]
pub(crate) fn sin_cos_slice(x: &[Real], s: &mut [Real], c: &mut [Real]) {
    let (s, c) = (&mut s[..x.len()], &mut c[..x.len()]);
    let fast = x
        .iter()
        .fold(true, |ok, v| ok & (v.abs() <= SIN_COS_FAST_LIMIT));
    if fast {
        for k in 0..x.len() {
            (s[k], c[k]) = sin_cos_fast(x[k]);
        }
    } else {
        for k in 0..x.len() {
            (s[k], c[k]) = fastmath::sin_cos(x[k]);
        }
    }
}

/// One interval of a keyed slerp, everything the evaluation needs in one cache line pair.
#[derive(Clone, Copy, Debug)]
struct SlerpSegment {
    /// Key `i`.
    start: Quat,
    /// Key `i + 1`, with the sign the arc reaches.
    end: Quat,
    /// Body-frame unit axis.
    axis: Vec3,
    /// Turn angle, rad.
    angle: Real,
    /// `t_i`.
    t0: Real,
    /// `1 / (t_{i+1} - t_i)`.
    inv_dt: Real,
}

/// Slerp over keys at uneven times, scipy's `Slerp(times, rotations)`.
///
/// Between keys `i` and `i + 1` the rotation turns at a constant rate about one axis, along the
/// arc [`Path`] picks (the short one by default, as scipy: it interpolates
/// `(r_i⁻¹ r_{i+1}).as_rotvec()`, which is at most π). The value is continuous at keys, the
/// angular velocity jumps there. As scipy, a sample at key `i > 0` is evaluated at the end of
/// interval `i - 1`, so the quaternion signs of the result are scipy's.
///
/// ```
/// use marey::f64::interp::{Extrapolate, Slerp};
/// let keys = [[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 1.0, 0.0]]; // identity, then 180° about z
/// let s = Slerp::new(&[0.0, 2.0], &keys).unwrap();
/// let mut out = [[0.0; 4]; 1];
/// s.eval(&[1.0], &mut out, Extrapolate::Error).unwrap();
/// let h = std::f64::consts::FRAC_1_SQRT_2;
/// assert!((out[0][2] - h).abs() < 1e-15 && (out[0][3] - h).abs() < 1e-15); // 90° about z
/// ```
#[derive(Clone, Debug)]
pub struct Slerp {
    keys: KeyTimes,
    segs: Vec<SlerpSegment>,
}

/// Checks and normalises key quaternions: finite, non-zero.
pub(crate) fn unit_keys(quats: &[[Real; 4]]) -> Result<Vec<Quat>> {
    check_finite_rows("rotations", quats)?;
    quats
        .iter()
        .enumerate()
        .map(|(index, q)| {
            let q = Quat::from_array(*q);
            let n = q.length();
            if n > 0.0 && (1.0 / n).is_finite() {
                Ok(q * (1.0 / n))
            } else {
                Err(Error::Degenerate {
                    what: "rotations",
                    index,
                    detail: "zero norm".into(),
                })
            }
        })
        .collect()
}

impl Slerp {
    /// Slerp along the short arc of every interval (scipy's `Slerp`).
    ///
    /// `quats` are `(x, y, z, w)`, normalised here.
    ///
    /// # Errors
    ///
    /// Too few keys (< 2), non-finite or non-increasing times, a length mismatch between `times`
    /// and `quats`, a non-finite or zero quaternion: each names the index and value.
    pub fn new(times: &[Real], quats: &[[Real; 4]]) -> Result<Self> {
        Self::with_path(times, quats, Path::Shortest)
    }

    /// Slerp along the arc `path` picks in every interval.
    ///
    /// # Errors
    ///
    /// As [`Slerp::new`].
    pub fn with_path(times: &[Real], quats: &[[Real; 4]], path: Path) -> Result<Self> {
        let keys = KeyTimes::new(times, 2)?;
        check_len("rotations", quats.len(), times.len(), false)?;
        let q = unit_keys(quats)?;
        let segs = (0..q.len() - 1)
            .map(|i| {
                let (axis, angle, end) = body_turn(q[i], q[i + 1], path);
                SlerpSegment {
                    start: q[i],
                    end,
                    axis,
                    angle,
                    t0: times[i],
                    inv_dt: 1.0 / (times[i + 1] - times[i]),
                }
            })
            .collect();
        Ok(Self { keys, segs })
    }

    /// The key times.
    #[must_use]
    pub fn times(&self) -> &[Real] {
        self.keys.as_slice()
    }

    /// Body-frame rotation vector (axis × angle, rad) of interval `i`: `r_{i+1} = r_i exp(v)`.
    #[must_use]
    pub fn rotvec(&self, i: usize) -> Vec3 {
        self.segs[i].axis * self.segs[i].angle
    }

    #[inline(always)]
    fn value_at(&self, i: usize, t: Real) -> Quat {
        let s = &self.segs[i];
        let a = (t - s.t0) * s.inv_dt;
        // Evaluate the second half from the end key: exact at both keys, |half angle| <= π/4.
        let hi = a > 0.5;
        let (base, u) = if hi { (s.end, a - 1.0) } else { (s.start, a) };
        let (sn, c) = fastmath::sin_cos(0.5 * u * s.angle);
        base * Quat::from_xyzw(s.axis.x * sn, s.axis.y * sn, s.axis.z * sn, c)
    }

    /// The rotation at time `t` (unit quaternion, `(x, y, z, w)`).
    ///
    /// # Errors
    ///
    /// `t` non-finite, or outside the keys under [`Extrapolate::Error`].
    pub fn sample(&self, t: Real, mode: Extrapolate) -> Result<Quat> {
        self.keys.check_samples(&[t], mode)?;
        let (lo, hi) = self.keys.domain();
        let t = clamp_time(t, lo, hi, mode);
        Ok(self.value_at(self.keys.interval_left(t), t))
    }

    /// Evaluates the rotations at many times into `out` (`(x, y, z, w)` rows). Sorted times take
    /// a forward-walking cursor, unsorted ones a binary search each; nothing is allocated.
    ///
    /// # Errors
    ///
    /// `out.len() != t.len()`; a non-finite time; a time outside the keys under
    /// [`Extrapolate::Error`] (the first one, with its index and value).
    pub fn eval(&self, t: &[Real], out: &mut [[Real; 4]], mode: Extrapolate) -> Result<()> {
        check_len("out", out.len(), t.len(), false)?;
        self.keys.check_samples(t, mode)?;
        let times = self.keys.as_slice();
        let (lo, hi) = self.keys.domain();
        let mut cur = Cursor::default();
        // Three passes per chunk so that the trigonometry (the bulk of the work) runs in a loop
        // of its own, which vectorises: locate, sine and cosine, compose.
        let mut idx = [0u32; CHUNK];
        let mut upper = [false; CHUNK];
        let mut half = [0.0; CHUNK];
        let mut sn = [0.0; CHUNK];
        let mut cs = [0.0; CHUNK];
        for (tc, oc) in t.chunks(CHUNK).zip(out.chunks_mut(CHUNK)) {
            let n = tc.len();
            for k in 0..n {
                let x = clamp_time(tc[k], lo, hi, mode);
                let i = cur.seek::<true>(times, x);
                let s = &self.segs[i];
                let a = (x - s.t0) * s.inv_dt;
                // The second half from the end key: exact at both keys, |half angle| <= π/4.
                let up = a > 0.5;
                idx[k] = i as u32;
                upper[k] = up;
                half[k] = 0.5 * (if up { a - 1.0 } else { a }) * s.angle;
            }
            sin_cos_slice(&half[..n], &mut sn[..n], &mut cs[..n]);
            for k in 0..n {
                let s = &self.segs[idx[k] as usize];
                let base = if upper[k] { s.end } else { s.start };
                let d =
                    Quat::from_xyzw(s.axis.x * sn[k], s.axis.y * sn[k], s.axis.z * sn[k], cs[k]);
                oc[k] = (base * d).to_array();
            }
        }
        Ok(())
    }

    /// Angular velocity (rad/s) at many times, in `frame`. Constant within each interval; at a
    /// key the interval that ends there is used (the first key: the first interval), as for the
    /// value. Zero outside the keys under [`Extrapolate::Clamp`].
    ///
    /// # Errors
    ///
    /// As [`Slerp::eval`].
    pub fn eval_angular_velocity(
        &self,
        t: &[Real],
        out: &mut [[Real; 3]],
        frame: Frame,
        mode: Extrapolate,
    ) -> Result<()> {
        check_len("out", out.len(), t.len(), false)?;
        self.keys.check_samples(t, mode)?;
        let times = self.keys.as_slice();
        let (lo, hi) = self.keys.domain();
        let mut cur = Cursor::default();
        for (o, &t) in out.iter_mut().zip(t) {
            let i = cur.seek::<true>(times, t);
            let s = &self.segs[i];
            let body = s.axis * (s.angle * s.inv_dt);
            let w = match frame {
                Frame::Body => body,
                Frame::World => self.value_at(i, t) * body,
            };
            let inside = mode != Extrapolate::Clamp || (t >= lo && t <= hi);
            *o = if inside { w.to_array() } else { [0.0; 3] };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn tol() -> Real {
        if Real::EPSILON < 1e-10 {
            1e-12
        } else {
            2e-5
        }
    }

    /// Distance between two rotations, rad (sign-blind).
    /// (≈ the angle for small distances; well conditioned, unlike `acos(|a·b|)`).
    fn dist(a: Quat, b: Quat) -> Real {
        2.0 * (a - b).length().min((a + b).length())
    }

    fn quat_strategy() -> impl Strategy<Value = Quat> {
        (
            -1.0..(1.0 as Real),
            -1.0..(1.0 as Real),
            -1.0..(1.0 as Real),
            -1.0..(1.0 as Real),
        )
            .prop_filter("non-zero", |(x, y, z, w): &(Real, Real, Real, Real)| {
                x * x + y * y + z * z + w * w > 0.01
            })
            .prop_map(|(x, y, z, w)| Quat::from_xyzw(x, y, z, w).normalize())
    }

    /// World angular velocity by central differences of a path, rad per unit parameter.
    fn numeric_omega(f: impl Fn(Real) -> Quat, a: Real) -> Vec3 {
        let h = if Real::EPSILON < 1e-10 { 1e-5 } else { 1e-2 };
        let (q0, q1) = (f(a - h), f(a + h));
        let q1 = if q0.dot(q1) < 0.0 { -q1 } else { q1 };
        let (axis, angle) = axis_angle_of(q1 * q0.conjugate());
        axis * (angle / (2.0 * h))
    }

    #[test]
    fn lerp_is_not_a_rotation() {
        let q0 = Quat::IDENTITY;
        let q1 = Quat::from_rotation_z(2.0);
        let m = lerp(q0, q1, 0.5);
        assert!(
            (m.length() - (1.0 as Real)).abs() > 0.1,
            "norm {}",
            m.length()
        );
        assert!((nlerp(q0, q1, 0.5, Path::Shortest).unwrap().length() - 1.0).abs() < tol());
    }

    #[test]
    fn nlerp_degenerate_is_error() {
        let q = Quat::from_rotation_x(0.3);
        assert!(nlerp(q, q, 0.5, Path::Long).is_err());
        assert!(nlerp(q, -q, 0.5, Path::Shortest).is_ok());
    }

    #[test]
    fn slerp_quarter_turn() {
        let q1 = Quat::from_rotation_y(consts::FRAC_PI_2);
        let q = slerp(Quat::IDENTITY, q1, 0.5, Path::Shortest);
        assert!(dist(q, Quat::from_rotation_y(consts::FRAC_PI_4)) < tol());
        let q = slerp(Quat::IDENTITY, q1, 0.5, Path::Long);
        assert!(dist(q, Quat::from_rotation_y(consts::FRAC_PI_4 - consts::PI)) < tol());
    }

    #[test]
    fn near_zero_and_near_pi_are_stable() {
        let q0 = Quat::from_rotation_x(0.7);
        for eps in [0.0, 1e-300, 1e-200, 1e-30, 1e-12, 1e-8, 1e-4] {
            let eps = eps as Real;
            let q1 = q0 * Quat::from_rotation_z(eps);
            for a in [0.0, 0.25, 0.5, 0.75, 1.0] {
                let q = slerp(q0, q1, a, Path::Shortest);
                assert!(
                    q.is_finite() && (q.length() - 1.0).abs() < tol(),
                    "{eps} {a}"
                );
                assert!(dist(q, q0 * Quat::from_rotation_z(a * eps)) < tol());
            }
            // 180° minus eps: the short way turns by π - eps about +z (below rounding, 180° is
            // ambiguous: either way is the short one).
            if eps < 100.0 * Real::EPSILON {
                continue;
            }
            let q1 = q0 * Quat::from_rotation_z(consts::PI - eps);
            let q = slerp(q0, q1, 0.5, Path::Shortest);
            assert!(dist(q, q0 * Quat::from_rotation_z(0.5 * (consts::PI - eps))) < tol());
            let w = slerp_angular_velocity(q0, q1, Path::Shortest);
            assert!((w - q0 * Vec3::Z * (consts::PI - eps)).length() < tol());
        }
        // Identical keys: constant along the short way, a full turn along the long way.
        let q = slerp(q0, q0, 0.5, Path::Shortest);
        assert_eq!(q, q0);
        let w = slerp_angular_velocity(q0, q0, Path::Long);
        assert!((w.length() - 2.0 * consts::PI).abs() < tol());
    }

    #[test]
    fn exactly_antipodal_follows_scipy_sign() {
        // d = q0⁻¹ q1 = (0, 0, -1, 0): w = 0, so scipy's canonical form negates it to +z.
        let q1 = Quat::from_xyzw(0.0, 0.0, -1.0, 0.0);
        let w = slerp_angular_velocity(Quat::IDENTITY, q1, Path::Shortest);
        assert!((w - Vec3::Z * consts::PI).length() < tol());
    }

    proptest! {
        #[test]
        fn endpoints_exact(q0 in quat_strategy(), q1 in quat_strategy()) {
            for path in [Path::Shortest, Path::Long] {
                prop_assert_eq!(slerp(q0, q1, 0.0, path), q0);
                let e = slerp(q0, q1, 1.0, path);
                prop_assert!(e == q1 || e == -q1);
                prop_assert_eq!(slerp_world(q0, q1, 0.0, path), q0);
                let e = slerp_world(q0, q1, 1.0, path);
                prop_assert!(e == q1 || e == -q1);
            }
        }

        #[test]
        fn both_forms_agree(q0 in quat_strategy(), q1 in quat_strategy(), a in -0.5..(1.5 as Real)) {
            for path in [Path::Shortest, Path::Long] {
                let d = dist(slerp(q0, q1, a, path), slerp_world(q0, q1, a, path));
                prop_assert!(d < 10.0 * tol(), "{d}");
            }
        }

        #[test]
        fn slerp_matches_power_form(q0 in quat_strategy(), q1 in quat_strategy(), a in 0.0..(1.0 as Real)) {
            let q1c = if q0.dot(q1) < 0.0 { -q1 } else { q1 };
            let p = q0 * quat_pow(q0.conjugate() * q1c, a);
            prop_assert!(dist(p, slerp(q0, q1, a, Path::Shortest)) < 10.0 * tol());
        }

        #[test]
        fn constant_angular_velocity(q0 in quat_strategy(), q1 in quat_strategy(),
                                     a in 0.05..(0.95 as Real)) {
            for path in [Path::Shortest, Path::Long] {
                let w = slerp_angular_velocity(q0, q1, path);
                let wn = numeric_omega(|x| slerp(q0, q1, x, path), a);
                let tol_fd = if Real::EPSILON < 1e-10 { 1e-6 } else { 5e-2 };
                prop_assert!((w - wn).length() < tol_fd * (1.0 + w.length()), "{w} {wn}");
            }
        }

        #[test]
        fn long_way_is_the_complement(q0 in quat_strategy(), q1 in quat_strategy()) {
            let ws = slerp_angular_velocity(q0, q1, Path::Shortest);
            let wl = slerp_angular_velocity(q0, q1, Path::Long);
            prop_assert!(ws.length() <= consts::PI + tol() && wl.length() >= consts::PI - tol());
            // Together they make one full turn: |ws| + |wl| = 2π, in opposite senses.
            prop_assert!((ws.length() + wl.length() - consts::TAU).abs() < 10.0 * tol());
            if ws.length() > 1e-3 {
                prop_assert!(ws.dot(wl) < 0.0);
            }
        }

        #[test]
        fn nlerp_angular_velocity_matches_numeric(q0 in quat_strategy(), q1 in quat_strategy(),
                                                  a in 0.05..(0.95 as Real)) {
            prop_assume!(q0.dot(q1).abs() > 0.05);
            let w = nlerp_angular_velocity(q0, q1, a, Path::Shortest);
            let wn = numeric_omega(|x| nlerp(q0, q1, x, Path::Shortest).unwrap(), a);
            let tol_fd = if Real::EPSILON < 1e-10 { 1e-5 } else { 5e-2 };
            prop_assert!((w - wn).length() < tol_fd * (1.0 + w.length()), "{w} {wn}");
        }
    }

    #[test]
    fn nlerp_velocity_is_not_constant() {
        let q1 = Quat::from_rotation_z(2.5);
        let w0 = nlerp_angular_velocity(Quat::IDENTITY, q1, 0.0, Path::Shortest).length();
        let wm = nlerp_angular_velocity(Quat::IDENTITY, q1, 0.5, Path::Shortest).length();
        assert!(wm > 1.5 * w0, "{w0} {wm}");
    }

    #[test]
    fn matrix_blend_and_euler_lerp_are_rotations_at_nonconstant_speed() {
        let q0 = Quat::from_rotation_x(0.2);
        let q1 = Quat::from_rotation_y(2.4) * Quat::from_rotation_z(0.9);
        let seq = EulerSequence::parse("XYZ").unwrap();
        let (e0, e1) = (to_euler(seq, q0).0, to_euler(seq, q1).0);
        let tol_fd = if Real::EPSILON < 1e-10 { 1e-6 } else { 5e-2 };
        let mut speeds = [[0.0; 5]; 3];
        for (k, a) in [0.05, 0.25, 0.5, 0.75, 0.95].into_iter().enumerate() {
            let a = a as Real;
            // Each is a rotation, hits its ends, and its analytic velocity is the derivative.
            let m = matrix_blend(q0, q1, a).unwrap();
            assert!((m.length() - 1.0).abs() < tol());
            let wm = matrix_blend_angular_velocity(q0, q1, a).unwrap();
            let wn = numeric_omega(|x| matrix_blend(q0, q1, x).unwrap(), a);
            assert!(
                (wm - wn).length() < tol_fd * (1.0 + wm.length()),
                "{wm} {wn}"
            );
            let we = euler_lerp_angular_velocity(seq, e0, e1, a);
            let wn = numeric_omega(|x| euler_lerp(seq, e0, e1, x), a);
            assert!(
                (we - wn).length() < tol_fd * (1.0 + we.length()),
                "{we} {wn}"
            );
            let ws = slerp_angular_velocity(q0, q1, Path::Shortest);
            speeds[0][k] = ws.length();
            speeds[1][k] = wm.length();
            speeds[2][k] = we.length();
        }
        assert!(dist(euler_lerp(seq, e0, e1, 0.0), q0) < tol());
        assert!(dist(euler_lerp(seq, e0, e1, 1.0), q1) < 10.0 * tol());
        assert!(dist(matrix_blend(q0, q1, 1.0).unwrap(), q1) < 10.0 * tol());
        let spread = |s: &[Real; 5]| {
            s.iter().cloned().fold(0.0, Real::max) - s.iter().cloned().fold(Real::MAX, Real::min)
        };
        assert!(spread(&speeds[0]) < 10.0 * tol(), "slerp: constant speed");
        assert!(spread(&speeds[1]) > 0.1, "matrix blend: {:?}", speeds[1]);
        assert!(spread(&speeds[2]) > 0.1, "euler lerp: {:?}", speeds[2]);
        // Extrinsic sequences too.
        let seq = EulerSequence::parse("zxz").unwrap();
        let (e0, e1) = (to_euler(seq, q0).0, to_euler(seq, q1).0);
        let we = euler_lerp_angular_velocity(seq, e0, e1, 0.3);
        let wn = numeric_omega(|x| euler_lerp(seq, e0, e1, x), 0.3);
        assert!(
            (we - wn).length() < tol_fd * (1.0 + we.length()),
            "{we} {wn}"
        );
    }

    #[test]
    fn matrix_blend_of_opposite_rotations_is_an_error() {
        let q1 = Quat::from_rotation_z(consts::PI);
        assert!(matches!(
            matrix_blend(Quat::IDENTITY, q1, 0.5),
            Err(Error::Degenerate { .. })
        ));
    }

    #[test]
    fn interpolate_pair_runs_every_method() {
        let q0 = Quat::from_rotation_x(0.2).to_array();
        let q1 = (Quat::from_rotation_y(1.4) * -1.0).to_array();
        let a = [0.0, 0.3, 1.0];
        for name in [
            "lerp",
            "nlerp",
            "slerp",
            "slerp_world",
            "matrix",
            "euler:XYZ",
            "euler:zyx",
        ] {
            let m = Method::parse(name).unwrap();
            let mut out = [[0.0; 4]; 3];
            let mut w = [[0.0; 3]; 3];
            interpolate_pair(m, Path::Shortest, q0, q1, &a, &mut out, Some(&mut w)).unwrap();
            assert!(
                dist(Quat::from_array(out[0]), Quat::from_array(q0)) < 10.0 * tol(),
                "{name}"
            );
            assert!(
                dist(Quat::from_array(out[2]), Quat::from_array(q1)) < 10.0 * tol(),
                "{name}"
            );
            let w1 = Vec3::from_array(w[1]);
            assert!(w1.length() > 1.0 && w1.length() < 2.0, "{name}: {w1}");
        }
        assert!(Method::parse("bogus").is_err());
        assert!(matches!(
            Method::parse("euler:XYX!"),
            Err(Error::UnknownSequence { .. })
        ));
        let mut out = [[0.0; 4]; 1];
        let e = interpolate_pair(
            Method::Slerp,
            Path::Long,
            q0,
            [0.0; 4],
            &[0.5],
            &mut out,
            None,
        );
        assert!(matches!(e, Err(Error::Degenerate { index: 1, .. })));
        let e = interpolate_pair(
            Method::Slerp,
            Path::Long,
            q0,
            q1,
            &[Real::NAN],
            &mut out,
            None,
        );
        assert!(matches!(
            e,
            Err(Error::NonFinite {
                what: "t",
                index: 0,
                ..
            })
        ));
    }

    fn keys() -> (Vec<Real>, Vec<[Real; 4]>) {
        let t = vec![0.0, 0.4, 1.5, 1.6, 3.0];
        let q = [
            Quat::from_rotation_x(0.3),
            Quat::from_rotation_y(2.0) * Quat::from_rotation_x(1.0),
            Quat::from_rotation_z(-2.9),
            Quat::from_rotation_z(-2.9) * Quat::from_rotation_x(3.1), // nearly antipodal step
            Quat::from_xyzw(0.5, -0.5, 0.5, 0.5),
        ];
        (t, q.iter().map(|q| q.to_array()).collect())
    }

    #[test]
    fn keyed_slerp_matches_pairwise_and_hits_keys() {
        let (t, q) = keys();
        let s = Slerp::new(&t, &q).unwrap();
        let samples: Vec<Real> = (0..=300).map(|k| 3.0 * k as Real / 300.0).collect();
        let mut out = vec![[0.0; 4]; samples.len()];
        s.eval(&samples, &mut out, Extrapolate::Error).unwrap();
        // Same through the binary-search path (reversed order).
        let rev: Vec<Real> = samples.iter().rev().copied().collect();
        let mut out_r = vec![[0.0; 4]; samples.len()];
        s.eval(&rev, &mut out_r, Extrapolate::Error).unwrap();
        for (k, &x) in samples.iter().enumerate() {
            let i = (1..t.len()).find(|&i| x <= t[i]).unwrap() - 1;
            let a = (x - t[i]) / (t[i + 1] - t[i]);
            let qi = Quat::from_array(q[i]);
            let e = slerp(qi, Quat::from_array(q[i + 1]), a, Path::Shortest);
            assert!(dist(Quat::from_array(out[k]), e) < 10.0 * tol(), "{k}");
            assert_eq!(out[k], out_r[samples.len() - 1 - k]);
        }
        let mut o = vec![[0.0; 4]; t.len()];
        s.eval(&t, &mut o, Extrapolate::Error).unwrap();
        let unit = unit_keys(&q).unwrap();
        for i in 0..t.len() {
            let qi = unit[i];
            let oi = Quat::from_array(o[i]);
            assert!(oi == qi || oi == -qi, "key {i}");
        }
    }

    #[test]
    fn keyed_slerp_extrapolation_modes() {
        let (t, q) = keys();
        let s = Slerp::new(&t, &q).unwrap();
        let mut o = [[0.0; 4]; 2];
        let e = s.eval(&[1.0, 3.5], &mut o, Extrapolate::Error).unwrap_err();
        assert!(e.to_string().contains("sample 1 is 3.5"), "{e}");
        s.eval(&[-1.0, 3.5], &mut o, Extrapolate::Clamp).unwrap();
        assert_eq!(o[0], unit_keys(&q).unwrap()[0].to_array());
        assert!(dist(Quat::from_array(o[1]), Quat::from_array(q[4])) < tol());
        s.eval(&[-0.4], &mut o[..1], Extrapolate::Extrapolate)
            .unwrap();
        let e = slerp(
            Quat::from_array(q[0]),
            Quat::from_array(q[1]),
            -1.0,
            Path::Shortest,
        );
        assert!(dist(Quat::from_array(o[0]), e) < 10.0 * tol());
        let mut w = [[0.0; 3]; 1];
        s.eval_angular_velocity(&[5.0], &mut w, Frame::World, Extrapolate::Clamp)
            .unwrap();
        assert_eq!(w[0], [0.0; 3]);
        assert!(s
            .eval(&[Real::NAN], &mut o[..1], Extrapolate::Clamp)
            .is_err());
        assert!(s.eval(&[0.0], &mut o, Extrapolate::Clamp).is_err());
    }

    #[test]
    fn keyed_slerp_angular_velocity() {
        let (t, q) = keys();
        let s = Slerp::new(&t, &q).unwrap();
        let x = [0.7, 1.55, 2.2];
        let mut w = [[0.0; 3]; 3];
        let mut wb = [[0.0; 3]; 3];
        s.eval_angular_velocity(&x, &mut w, Frame::World, Extrapolate::Error)
            .unwrap();
        s.eval_angular_velocity(&x, &mut wb, Frame::Body, Extrapolate::Error)
            .unwrap();
        for k in 0..3 {
            let f = |y: Real| s.sample(y, Extrapolate::Error).unwrap();
            let wn = numeric_omega(f, x[k]);
            let tol_fd = if Real::EPSILON < 1e-10 { 1e-6 } else { 5e-2 };
            let wk = Vec3::from_array(w[k]);
            assert!(
                (wk - wn).length() < tol_fd * (1.0 + wn.length()),
                "{k}: {wk} {wn}"
            );
            let qk = f(x[k]);
            assert!((qk.conjugate() * wk - Vec3::from_array(wb[k])).length() < 10.0 * tol());
        }
    }

    #[test]
    fn invalid_keys() {
        let (t, q) = keys();
        {
            let e = Slerp::new(&t[..1], &q[..1]).unwrap_err();
            assert_eq!(
                e,
                Error::TooFewKeys {
                    what: "times",
                    needed: 2,
                    found: 1
                }
            );
        }
        {
            let mut t = t.clone();
            t[2] = 0.4;
            let e = Slerp::new(&t, &q).unwrap_err();
            assert!(matches!(e, Error::NotIncreasing { index: 2, .. }));
        }
        {
            let mut t = t.clone();
            t[3] = Real::INFINITY;
            let e = Slerp::new(&t, &q).unwrap_err();
            assert!(matches!(
                e,
                Error::NonFinite {
                    what: "times",
                    index: 3,
                    ..
                }
            ));
        }
        {
            let mut q = q.clone();
            q[4] = [0.0; 4];
            let e = Slerp::new(&t, &q).unwrap_err();
            assert!(matches!(
                e,
                Error::Degenerate {
                    what: "rotations",
                    index: 4,
                    ..
                }
            ));
        }
        {
            let mut q = q.clone();
            q[1][2] = Real::NAN;
            let e = Slerp::new(&t, &q).unwrap_err();
            assert!(matches!(
                e,
                Error::NonFinite {
                    what: "rotations",
                    index: 1,
                    ..
                }
            ));
        }
        {
            let e = Slerp::new(&t, &q[..4]).unwrap_err();
            assert!(matches!(
                e,
                Error::Length {
                    what: "rotations",
                    found: 4,
                    ..
                }
            ));
        }
    }
}
