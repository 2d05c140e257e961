//! Arc-length reparametrisation: play a vector curve at constant speed.
//!
//! [`ArcLength::new`] tabulates the arc length `s(t) = ∫ |c'(τ)| dτ` of a curve over its domain:
//! each piece between breakpoints (the keys, where the curve may be only C0 or C1) is
//! integrated by adaptive 5-point Gauss-Legendre quadrature, halving an interval until the two
//! halves agree with the whole to within the interval's share of the tolerance. The table stores
//! the accepted intervals' end times and cumulative lengths.
//!
//! **Tolerance.** With `tol` the absolute tolerance in arc-length units (value units), the
//! length reported for any time, [`ArcLength::arc_length_at`], and the length reached at the
//! time reported for any length, [`ArcLength::time_at`], are within `tol` of exact (as far as
//! the precision allows: at least a few ulps of the total length). The reparametrised curve
//! [`ArcLengthCurve`] therefore moves at unit speed: over any stretch `Δs` it travels
//! `Δs ± 2 tol`.
//!
//! ```
//! use marey::f64::curve::{ArcLength, Curve, HermiteCurve};
//! use marey::f64::Vec2;
//! let c = HermiteCurve::natural(&[0.0, 1.0, 2.5], &[Vec2::ZERO, Vec2::new(1.0, 1.0), Vec2::new(3.0, 0.0)]).unwrap();
//! let table = ArcLength::new(&c, c.keys().times(), 1e-10).unwrap();
//! let unit = table.reparametrise(&c);
//! let s = 0.7 * table.length();
//! assert!((table.arc_length_at(&c, unit.time_at(s)) - s).abs() < 1e-9);
//! assert!((unit.velocity(s).length() - 1.0).abs() < 1e-12);
//! ```

use super::super::super::prelude::*;
use super::{Curve, CurveValue, Interval, Sample};
use core::marker::PhantomData;

#[allow(clippy::excessive_precision)] // exact in f64, rounded in f32
const GL_X: [Real; 5] = [
    -0.906_179_845_938_663_992_797_626_878_299,
    -0.538_469_310_105_683_091_036_314_420_700,
    0.0,
    0.538_469_310_105_683_091_036_314_420_700,
    0.906_179_845_938_663_992_797_626_878_299,
];
#[allow(clippy::excessive_precision)]
const GL_W: [Real; 5] = [
    0.236_926_885_056_189_087_514_264_040_720,
    0.478_628_670_499_366_468_041_291_514_836,
    0.568_888_888_888_888_888_888_888_888_889,
    0.478_628_670_499_366_468_041_291_514_836,
    0.236_926_885_056_189_087_514_264_040_720,
];

/// 5-point Gauss-Legendre estimate of the length of `curve` over `[a, b]`.
fn gauss<V: CurveValue, C: Curve<V>>(curve: &C, a: Real, b: Real) -> Real {
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    let mut sum = 0.0;
    for (x, w) in GL_X.iter().zip(GL_W) {
        sum += w * curve.velocity(m + h * x).norm();
    }
    sum * h
}

/// An arc-length table of a curve; see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcLength {
    /// Ends of the accepted intervals, from the domain start to its end.
    times: Vec<Real>,
    /// Cumulative arc length at each of `times` (0 at the start).
    lengths: Vec<Real>,
    tol: Real,
}

impl ArcLength {
    /// Tabulates the arc length of `curve` over its domain to the absolute tolerance `tol`.
    ///
    /// `breaks` are times where the curve may not be smooth (its keys); those outside the domain
    /// are ignored, the rest are sorted.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] if `tol` is not positive and finite; [`Error::NonFinite`] for a
    /// non-finite break.
    pub fn new<V: CurveValue, C: Curve<V>>(curve: &C, breaks: &[Real], tol: Real) -> Result<Self> {
        if !(tol > 0.0 && tol.is_finite()) {
            return Err(Error::InvalidArgument {
                what: "tol",
                message: format!("expected a positive finite tolerance, got {tol}"),
            });
        }
        check_finite("breaks", breaks)?;
        let d = curve.domain();
        let mut pts: Vec<Real> = breaks
            .iter()
            .copied()
            .filter(|&t| t > d.start && t < d.end)
            .collect();
        pts.push(d.start);
        pts.push(d.end);
        pts.sort_by(|a, b| a.total_cmp(b));
        pts.dedup();
        let mut table = Self {
            times: vec![d.start],
            lengths: vec![0.0],
            tol,
        };
        let span = d.length();
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b <= a {
                continue;
            }
            let share = if span > 0.0 {
                tol * (b - a) / span
            } else {
                tol
            };
            let whole = gauss(curve, a, b);
            table.refine(curve, a, b, whole, share, 0);
        }
        Ok(table)
    }

    fn refine<V: CurveValue, C: Curve<V>>(
        &mut self,
        curve: &C,
        a: Real,
        b: Real,
        whole: Real,
        tol: Real,
        depth: u32,
    ) {
        let m = 0.5 * (a + b);
        let (l, r) = (gauss(curve, a, m), gauss(curve, m, b));
        let err = (l + r - whole).abs();
        // Below a few ulps of the length the estimate is rounding noise: accept.
        let floor = 16.0 * Real::EPSILON * (l + r + *self.lengths.last().unwrap_or(&0.0));
        if err <= tol.max(floor) || depth >= 40 || !(m > a && m < b) {
            let s0 = *self.lengths.last().unwrap_or(&0.0);
            self.times.push(m);
            self.lengths.push(s0 + l);
            self.times.push(b);
            self.lengths.push(s0 + l + r);
        } else {
            self.refine(curve, a, m, l, 0.5 * tol, depth + 1);
            self.refine(curve, m, b, r, 0.5 * tol, depth + 1);
        }
    }

    /// The total arc length over the domain.
    #[must_use]
    pub fn length(&self) -> Real {
        *self.lengths.last().unwrap_or(&0.0)
    }

    /// The tolerance the table was built for.
    #[must_use]
    pub fn tolerance(&self) -> Real {
        self.tol
    }

    /// The number of table intervals.
    #[must_use]
    pub fn intervals(&self) -> usize {
        self.times.len() - 1
    }

    /// The arc length from the domain start to time `t` (clamped to the domain). `curve` must be
    /// the curve the table was built from.
    #[must_use]
    pub fn arc_length_at<V: CurveValue, C: Curve<V>>(&self, curve: &C, t: Real) -> Real {
        let n = self.times.len();
        let t = t.max(self.times[0]).min(self.times[n - 1]);
        if n < 2 {
            return 0.0;
        }
        let j = self.times[1..n - 1].partition_point(|&x| x <= t);
        self.lengths[j] + gauss(curve, self.times[j], t)
    }

    /// The time at which the arc length from the domain start reaches `s` (clamped to
    /// `[0, length]`). `curve` must be the curve the table was built from.
    #[must_use]
    pub fn time_at<V: CurveValue, C: Curve<V>>(&self, curve: &C, s: Real) -> Real {
        let n = self.times.len();
        if n < 2 || self.length().is_nan() || self.length() <= 0.0 {
            return self.times[0];
        }
        let s = s.max(0.0).min(self.length());
        let j = self.lengths[1..n - 1].partition_point(|&x| x <= s);
        let (t0, t1) = (self.times[j], self.times[j + 1]);
        let (s0, s1) = (self.lengths[j], self.lengths[j + 1]);
        let target = s - s0;
        if s1 <= s0 {
            return t0;
        }
        let (mut lo, mut hi) = (t0, t1);
        let mut t = t0 + (t1 - t0) * (target / (s1 - s0));
        let stop = (0.1 * self.tol).max(4.0 * Real::EPSILON * self.length());
        for _ in 0..60 {
            let f = gauss(curve, t0, t) - target;
            if f.abs() <= stop {
                break;
            }
            if f > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let speed = curve.velocity(t).norm();
            let mut next = if speed > 0.0 {
                t - f / speed
            } else {
                Real::NAN
            };
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            t = next;
            if hi - lo <= 4.0 * Real::EPSILON * t.abs().max(1.0) {
                break;
            }
        }
        t
    }

    /// The curve reparametrised by arc length; see [`ArcLengthCurve`].
    #[must_use]
    pub fn reparametrise<V: CurveValue, C: Curve<V>>(&self, curve: C) -> ArcLengthCurve<'_, V, C> {
        ArcLengthCurve {
            table: self,
            curve,
            _v: PhantomData,
        }
    }
}

/// A curve played by arc length `s ∈ [0, length]` instead of time: unit speed, its velocity is
/// the unit tangent and its acceleration the curvature vector,
/// `r'' = c''/|c'|² - c' (c'·c'')/|c'|⁴` (with `c` the original curve at `t(s)`). Outside
/// `[0, length]` it holds the end values (zero derivatives). Where the original curve stops
/// (`c' = 0`) the direction is undefined and the derivatives are reported as zero.
#[derive(Debug, Clone)]
pub struct ArcLengthCurve<'a, V, C> {
    table: &'a ArcLength,
    curve: C,
    _v: PhantomData<V>,
}

impl<V: CurveValue, C: Curve<V>> ArcLengthCurve<'_, V, C> {
    /// The original curve's time at arc length `s`.
    #[must_use]
    pub fn time_at(&self, s: Real) -> Real {
        self.table.time_at(&self.curve, s)
    }
}

impl<V: CurveValue, C: Curve<V>> Curve<V> for ArcLengthCurve<'_, V, C> {
    fn domain(&self) -> Interval {
        Interval::new(0.0, self.table.length())
    }
    fn sample(&self, s: Real) -> Sample<V> {
        let t = self.table.time_at(&self.curve, s);
        let c = self.curve.sample(t);
        if !(s >= 0.0 && s <= self.table.length()) {
            return Sample::constant(c.value);
        }
        let sp2 = c.velocity.dot(c.velocity);
        if sp2.is_nan() || sp2 <= 0.0 {
            return Sample::constant(c.value);
        }
        let sp = sp2.sqrt();
        let along = c.velocity.dot(c.acceleration);
        Sample {
            value: c.value,
            velocity: c.velocity / sp,
            acceleration: c.acceleration / sp2 - c.velocity * (along / (sp2 * sp2)),
        }
    }
}
