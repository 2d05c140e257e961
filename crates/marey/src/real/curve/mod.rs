//! Animation curves: keyframed values over time, with their first and second derivatives.
//!
//! Marey's motion curves plot a value against time. This module interpolates keys `(t_k, v_k)`
//! (strictly increasing times, values that are scalars or 2-, 3- or 4-vectors) by a continuous
//! function, and gives for every time its value, velocity (first derivative, value units per
//! second) and acceleration (second derivative), all analytic.
//!
//! # The pieces
//!
//! - [`Curve`]: the small trait every curve implements: a [`domain`](Curve::domain) and a
//!   [`sample`](Curve::sample) at any time, plus [`value`](Curve::value),
//!   [`velocity`](Curve::velocity) and [`acceleration`](Curve::acceleration). Adaptors live on
//!   [`CurveExt`] ([`reversed`](CurveExt::reversed), [`extrapolated`](CurveExt::extrapolated)),
//!   the way `Iterator` adaptors do.
//! - [`CurveValue`]: what a curve may carry: [`Real`], [`Vec2`], [`Vec3`], [`Vec4`].
//! - [`Keys`]: the one keyframe core (times checked once, in the constructor) with its
//!   [`Segment`] lookup and a forward-playback [`Cursor`].
//! - Keyframe curves: [`StepCurve`], [`LinearCurve`], [`HermiteCurve`] (explicit tangents, glTF
//!   `CUBICSPLINE` scaling, and automatic tangents: Catmull-Rom, cardinal, Kochanek-Bartels,
//!   natural C2 spline), [`BezierCurve`] (Blender-style F-curve keys with handles).
//! - [`BasisMatrix`]: the `G·M·T(u)` form of Hermite, Bezier, Catmull-Rom and B-spline cubics,
//!   with exact conversions between them.
//! - [`Extrapolate`]: what happens before the first key and after the last (clamp, linear,
//!   repeat, repeat with offset, ping-pong), chosen independently at each end.
//! - [`ArcLength`]: a table that reparametrises a vector curve by arc length (constant speed).
//!
//! # Example
//!
//! ```
//! use marey::f64::curve::{Curve, HermiteCurve, Extrapolate};
//! use marey::f64::Vec2;
//!
//! // Three keys at uneven times; Catmull-Rom tangents.
//! let times = [0.0, 1.0, 3.0];
//! let values = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 2.0), Vec2::new(4.0, 0.0)];
//! let c = HermiteCurve::catmull_rom(&times, &values, marey::f64::curve::CatmullRomKind::Uniform)
//!     .unwrap()
//!     .with_extrapolation(Extrapolate::Clamp, Extrapolate::Linear);
//! assert_eq!(c.value(1.0), Vec2::new(1.0, 2.0));
//! // The tangent at the middle key is (p2 - p0) / (t2 - t0).
//! assert!((c.velocity(1.0) - Vec2::new(4.0 / 3.0, 0.0)).length() < 1e-12);
//! // Linear extrapolation after the last key continues with the end velocity.
//! let v = c.velocity(3.0);
//! assert!((c.value(4.0) - (values[2] + v)).length() < 1e-12);
//! ```
//!
//! # Conventions
//!
//! - Time is in seconds. Within a segment `[t_k, t_{k+1}]`, `s = (t - t_k) / (t_{k+1} - t_k)` is
//!   the local parameter in `[0, 1]`.
//! - At a key, derivatives are those of the segment that starts there (the right limit), except
//!   at the last key, which belongs to the last segment (the left limit), as in
//!   `scipy.interpolate.PPoly`.
//! - Outside the domain every keyframe curve extrapolates as its [`Extrapolation`] says; the
//!   default is [`Extrapolate::Clamp`] at both ends (hold the end value, zero derivatives).

use super::super::prelude::*;
use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

mod arclength;
mod basis;
mod bezier;
mod extrapolate;
mod hermite;
mod keys;
mod linear;
mod step;
mod tangents;

pub use arclength::{ArcLength, ArcLengthCurve};
pub use basis::BasisMatrix;
pub use bezier::{BezierCurve, BezierKey, HandleKind};
pub use extrapolate::{Extrapolate, Extrapolated, Extrapolation};
pub use hermite::HermiteCurve;
pub use keys::{Cursor, Keys, Segment};
pub use linear::LinearCurve;
pub use step::StepCurve;
pub use tangents::{CatmullRomKind, Tcb};

/// A value a curve can carry: [`Real`], [`Vec2`], [`Vec3`] or [`Vec4`].
///
/// Only the vector-space operations are needed (sum, difference, scaling by a [`Real`]), plus a
/// dot product for lengths (arc length, centripetal parametrisation) and component access for
/// the batch functions and per-component rules (auto-clamped Bezier handles).
pub trait CurveValue:
    Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Real, Output = Self>
    + Div<Real, Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + Send
    + Sync
    + 'static
{
    /// The number of components: 1, 2, 3 or 4.
    const DIM: usize;
    /// The zero value.
    const ZERO: Self;
    /// The dot product (the product, for scalars).
    #[must_use]
    fn dot(self, other: Self) -> Real;
    /// The Euclidean length (the absolute value, for scalars).
    #[must_use]
    fn norm(self) -> Real {
        self.dot(self).sqrt()
    }
    /// Component `i` (`i < DIM`; other indices give 0).
    #[must_use]
    fn component(self, i: usize) -> Real;
    /// Builds a value from its components, `f(0)`, ..., `f(DIM - 1)`.
    #[must_use]
    fn from_fn(f: impl FnMut(usize) -> Real) -> Self;
    /// Applies `f` to each component.
    #[must_use]
    fn map(self, mut f: impl FnMut(Real) -> Real) -> Self {
        Self::from_fn(|i| f(self.component(i)))
    }
    /// Reads the value from `DIM` consecutive numbers (`s.len() >= DIM`).
    #[must_use]
    fn from_slice(s: &[Real]) -> Self {
        Self::from_fn(|i| s[i])
    }
    /// Writes the value to `DIM` consecutive numbers (`out.len() >= DIM`).
    fn write_to(self, out: &mut [Real]) {
        for (i, o) in out.iter_mut().take(Self::DIM).enumerate() {
            *o = self.component(i);
        }
    }
}

impl CurveValue for Real {
    const DIM: usize = 1;
    const ZERO: Self = 0.0;
    fn dot(self, other: Self) -> Real {
        self * other
    }
    fn norm(self) -> Real {
        self.abs()
    }
    fn component(self, i: usize) -> Real {
        if i == 0 {
            self
        } else {
            0.0
        }
    }
    fn from_fn(mut f: impl FnMut(usize) -> Real) -> Self {
        f(0)
    }
}

macro_rules! impl_curve_value {
    ($t:ty, $n:expr) => {
        impl CurveValue for $t {
            const DIM: usize = $n;
            const ZERO: Self = <$t>::ZERO;
            fn dot(self, other: Self) -> Real {
                <$t>::dot(self, other)
            }
            fn component(self, i: usize) -> Real {
                if i < $n {
                    self[i]
                } else {
                    0.0
                }
            }
            fn from_fn(mut f: impl FnMut(usize) -> Real) -> Self {
                let mut a = [0.0; $n];
                for (i, x) in a.iter_mut().enumerate() {
                    *x = f(i);
                }
                <$t>::from_array(a)
            }
            fn write_to(self, out: &mut [Real]) {
                out[..$n].copy_from_slice(&self.to_array());
            }
        }
    };
}
impl_curve_value!(Vec2, 2);
impl_curve_value!(Vec3, 3);
impl_curve_value!(Vec4, 4);

/// A closed time interval `[start, end]`, in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The first time.
    pub start: Real,
    /// The last time (`>= start`).
    pub end: Real,
}

impl Interval {
    /// `[start, end]`.
    #[must_use]
    pub fn new(start: Real, end: Real) -> Self {
        Self { start, end }
    }
    /// `end - start`.
    #[must_use]
    pub fn length(self) -> Real {
        self.end - self.start
    }
    /// Whether `start <= t <= end`.
    #[must_use]
    pub fn contains(self, t: Real) -> bool {
        self.start <= t && t <= self.end
    }
    /// `t` clamped into the interval.
    #[must_use]
    pub fn clamp(self, t: Real) -> Real {
        t.max(self.start).min(self.end)
    }
}

/// A curve's value and its first two time derivatives at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<V> {
    /// The value.
    pub value: V,
    /// The first derivative, value units per second.
    pub velocity: V,
    /// The second derivative, value units per second squared.
    pub acceleration: V,
}

impl<V: CurveValue> Sample<V> {
    /// The constant `value`: zero velocity and acceleration.
    #[must_use]
    pub fn constant(value: V) -> Self {
        Self {
            value,
            velocity: V::ZERO,
            acceleration: V::ZERO,
        }
    }
    /// Derivative number `order` (0: value, 1: velocity, 2: acceleration; higher: zero).
    #[must_use]
    pub fn derivative(&self, order: usize) -> V {
        match order {
            0 => self.value,
            1 => self.velocity,
            2 => self.acceleration,
            _ => V::ZERO,
        }
    }
}

/// A function of time with a value, velocity and acceleration at every time.
///
/// Implementors give [`domain`](Curve::domain), the interval over which the curve is defined by
/// its data, and [`sample`](Curve::sample), which is defined for *every* finite time: outside the
/// domain a curve extrapolates (keyframe curves as their [`Extrapolation`] says).
pub trait Curve<V: CurveValue> {
    /// The interval covered by the curve's data (for keyframe curves: first to last key time).
    #[must_use]
    fn domain(&self) -> Interval;

    /// The value, velocity and acceleration at time `t`.
    #[must_use]
    fn sample(&self, t: Real) -> Sample<V>;

    /// The value at time `t`.
    #[must_use]
    fn value(&self, t: Real) -> V {
        self.sample(t).value
    }

    /// The first derivative at time `t` (value units per second).
    #[must_use]
    fn velocity(&self, t: Real) -> V {
        self.sample(t).velocity
    }

    /// The second derivative at time `t` (value units per second squared).
    #[must_use]
    fn acceleration(&self, t: Real) -> V {
        self.sample(t).acceleration
    }

    /// Derivative number `order` at `t` (0: value, 1: velocity, 2: acceleration, higher: 0).
    #[must_use]
    fn derivative(&self, t: Real, order: usize) -> V {
        match order {
            0 => self.value(t),
            _ => self.sample(t).derivative(order),
        }
    }

    /// Derivative number `order` at each of `times`, written to `out` (one value per time).
    ///
    /// Keyframe curves override this to walk their keys with a [`Cursor`], which makes sorted
    /// times (playback) cost O(1) per sample.
    fn derivative_many(&self, times: &[Real], order: usize, out: &mut [V]) {
        for (o, &t) in out.iter_mut().zip(times) {
            *o = self.derivative(t, order);
        }
    }
}

impl<V: CurveValue, C: Curve<V> + ?Sized> Curve<V> for &C {
    fn domain(&self) -> Interval {
        (**self).domain()
    }
    fn sample(&self, t: Real) -> Sample<V> {
        (**self).sample(t)
    }
    fn value(&self, t: Real) -> V {
        (**self).value(t)
    }
    fn derivative(&self, t: Real, order: usize) -> V {
        (**self).derivative(t, order)
    }
    fn derivative_many(&self, times: &[Real], order: usize, out: &mut [V]) {
        (**self).derivative_many(times, order, out)
    }
}

/// Adaptors on any [`Curve`], provided for every curve (like `Iterator`'s adaptors).
pub trait CurveExt<V: CurveValue>: Curve<V> + Sized {
    /// The curve played backwards over the same domain: `value(t) = self.value(a + b - t)`;
    /// the velocity changes sign, the acceleration does not.
    #[must_use]
    fn reversed(self) -> Reversed<Self> {
        Reversed(self)
    }

    /// The curve inside its domain, extrapolated before and after it as `before` and `after`
    /// say (whatever the inner curve itself does outside).
    #[must_use]
    fn extrapolated(self, before: Extrapolate, after: Extrapolate) -> Extrapolated<Self> {
        Extrapolated::new(self, Extrapolation { before, after })
    }
}

impl<V: CurveValue, C: Curve<V>> CurveExt<V> for C {}

/// A curve played backwards; see [`CurveExt::reversed`].
#[derive(Debug, Clone)]
pub struct Reversed<C>(pub C);

impl<V: CurveValue, C: Curve<V>> Curve<V> for Reversed<C> {
    fn domain(&self) -> Interval {
        self.0.domain()
    }
    fn sample(&self, t: Real) -> Sample<V> {
        let d = self.0.domain();
        let s = self.0.sample(d.start + d.end - t);
        Sample {
            value: s.value,
            velocity: -s.velocity,
            acceleration: s.acceleration,
        }
    }
}

/// Evaluates derivative `order` (0, 1 or 2) of `curve` at each of `times` into the flat array
/// `out`, `V::DIM` numbers per time (row-major, the layout of a C-contiguous numpy `(N, D)`).
///
/// With the `parallel` feature, long inputs are split across threads.
///
/// # Errors
///
/// [`Error::NonFinite`] if a time is not finite; [`Error::Length`] if `out` does not hold
/// `times.len() * V::DIM` numbers; [`Error::InvalidArgument`] if `order > 2`.
pub fn evaluate_into<V: CurveValue, C: Curve<V> + Sync>(
    curve: &C,
    times: &[Real],
    order: usize,
    out: &mut [Real],
) -> Result<()> {
    check_finite("t", times)?;
    check_len("out", out.len(), times.len() * V::DIM, false)?;
    if order > 2 {
        return Err(Error::InvalidArgument {
            what: "nu",
            message: format!("expected a derivative order of 0, 1 or 2, got {order}"),
        });
    }
    let run = |times: &[Real], out: &mut [Real]| {
        const CHUNK: usize = 256;
        let mut buf = [V::ZERO; CHUNK];
        for (tc, oc) in times.chunks(CHUNK).zip(out.chunks_mut(CHUNK * V::DIM)) {
            let b = &mut buf[..tc.len()];
            curve.derivative_many(tc, order, b);
            for (v, o) in b.iter().zip(oc.chunks_exact_mut(V::DIM)) {
                v.write_to(o);
            }
        }
    };
    #[cfg(feature = "parallel")]
    {
        const PAR: usize = 1 << 15;
        if times.len() >= 2 * PAR {
            use rayon::prelude::*;
            times
                .par_chunks(PAR)
                .zip(out.par_chunks_mut(PAR * V::DIM))
                .for_each(|(t, o)| run(t, o));
            return Ok(());
        }
    }
    run(times, out);
    Ok(())
}

/// Checks that `values` has one item per key and that every component is finite; errors name
/// the key index and the value.
pub(crate) fn check_values<V: CurveValue>(
    what: &'static str,
    values: &[V],
    keys: usize,
) -> Result<()> {
    check_len(what, values.len(), keys, false)?;
    for (index, v) in values.iter().enumerate() {
        for i in 0..V::DIM {
            let x = v.component(i);
            if !x.is_finite() {
                return Err(Error::NonFinite {
                    what,
                    index,
                    value: wide(x),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
