//! Cubic Hermite curves: keys with values and tangents, the tangents scaled by the interval
//! length exactly as glTF 2.0's `CUBICSPLINE` interpolation defines it.
//!
//! On the segment `[t_k, t_{k+1}]`, with `td = t_{k+1} - t_k` and `s = (t - t_k) / td`:
//!
//! ```text
//! p(t) = (2s³ - 3s² + 1) v_k + td (s³ - 2s² + s) b_k + (-2s³ + 3s²) v_{k+1} + td (s³ - s²) a_{k+1}
//! ```
//!
//! where `v_k` is the value of key `k`, `b_k` its *out*-tangent (leaving the key) and `a_{k+1}`
//! the *in*-tangent of the next key (arriving at it). Tangents are time derivatives (value units
//! per second): `p'(t_k) = b_k` from the right and `p'(t_{k+1}) = a_{k+1}` from the left, so the
//! curve is C1 at every key whose in- and out-tangents are equal, and C0 elsewhere. The lecture's
//! three-key example (keys `p, q, r` at `a < b < c`) is this formula with the shared key's
//! tangent `w` on both sides: `(b - a) w` ending the first piece and `(c - b) w` starting the
//! second.
//!
//! This is the lecture's `G·M·T(u)` with `G = [v_k, v_{k+1}, td b_k, td a_{k+1}]` and the
//! Hermite [`BasisMatrix`](super::BasisMatrix).

use super::super::super::prelude::*;
use super::{check_values, Curve, CurveValue, Extrapolate, Extrapolation, Interval, Keys, Sample};

/// A piecewise cubic Hermite curve with explicit in- and out-tangents per key.
///
/// Also the result of every automatic-tangent constructor: [`HermiteCurve::catmull_rom`],
/// [`HermiteCurve::cardinal`], [`HermiteCurve::kochanek_bartels`], [`HermiteCurve::natural`].
///
/// ```
/// use marey::f64::curve::{Curve, HermiteCurve};
/// // glTF CUBICSPLINE data: (in-tangent, value, out-tangent) per key.
/// let c = HermiteCurve::from_gltf(&[0.0, 2.0], &[0.0, 0.0, 1.0, 1.0, 2.0, 0.0]).unwrap();
/// assert_eq!(c.velocity(0.0), 1.0);
/// assert_eq!(c.velocity(2.0), 1.0);
/// assert_eq!(c.value(1.0), 1.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct HermiteCurve<V> {
    keys: Keys,
    values: Vec<V>,
    in_tangents: Vec<V>,
    out_tangents: Vec<V>,
    /// Per segment: the polynomial in `s`, `c0 + c1 s + c2 s² + c3 s³`.
    coeffs: Vec<[V; 4]>,
    extrapolation: Extrapolation,
}

impl<V: CurveValue> HermiteCurve<V> {
    /// Keys at `times` (strictly increasing, at least two) with `values`, `in_tangents` (the
    /// glTF `a_k`, arriving) and `out_tangents` (the glTF `b_k`, leaving), one of each per key,
    /// tangents in value units per second.
    ///
    /// # Errors
    ///
    /// The errors of [`Keys::new`], [`Error::Length`] if a length differs from the number of
    /// times, and [`Error::NonFinite`] naming the argument and key of a non-finite number.
    pub fn new(
        times: &[Real],
        values: &[V],
        in_tangents: &[V],
        out_tangents: &[V],
    ) -> Result<Self> {
        let keys = Keys::new("times", times, 2)?;
        check_values("values", values, times.len())?;
        check_values("in_tangents", in_tangents, times.len())?;
        check_values("out_tangents", out_tangents, times.len())?;
        Ok(Self::from_parts(
            keys,
            values.to_vec(),
            in_tangents.to_vec(),
            out_tangents.to_vec(),
        ))
    }

    /// Keys with one tangent (slope) per key, used on both sides: a C1 curve.
    ///
    /// # Errors
    ///
    /// As [`HermiteCurve::new`].
    pub fn from_slopes(times: &[Real], values: &[V], slopes: &[V]) -> Result<Self> {
        Self::new(times, values, slopes, slopes)
    }

    /// Keys from a glTF `CUBICSPLINE` output accessor: `3 K` values laid out as
    /// `(a_0, v_0, b_0, a_1, v_1, b_1, ...)` (in-tangent, value, out-tangent per key).
    ///
    /// # Errors
    ///
    /// [`Error::Length`] if `data.len() != 3 * times.len()`; otherwise as [`HermiteCurve::new`].
    pub fn from_gltf(times: &[Real], data: &[V]) -> Result<Self> {
        check_len("data", data.len(), 3 * times.len(), false)?;
        let a: Vec<V> = data.iter().step_by(3).copied().collect();
        let v: Vec<V> = data.iter().skip(1).step_by(3).copied().collect();
        let b: Vec<V> = data.iter().skip(2).step_by(3).copied().collect();
        Self::new(times, &v, &a, &b)
    }

    /// Builds from checked parts (equal lengths, at least two keys, all finite).
    pub(crate) fn from_parts(
        keys: Keys,
        values: Vec<V>,
        in_tangents: Vec<V>,
        out_tangents: Vec<V>,
    ) -> Self {
        let ts = keys.times();
        let coeffs = (0..ts.len() - 1)
            .map(|i| {
                let td = ts[i + 1] - ts[i];
                let (v0, v1) = (values[i], values[i + 1]);
                let (m0, m1) = (out_tangents[i] * td, in_tangents[i + 1] * td);
                let d = v1 - v0;
                [v0, m0, d * 3.0 - m0 * 2.0 - m1, m0 + m1 - d * 2.0]
            })
            .collect();
        Self {
            keys,
            values,
            in_tangents,
            out_tangents,
            coeffs,
            extrapolation: Extrapolation::default(),
        }
    }

    /// The same curve, extrapolated as `before` and `after` say.
    #[must_use]
    pub fn with_extrapolation(mut self, before: Extrapolate, after: Extrapolate) -> Self {
        self.extrapolation = Extrapolation { before, after };
        self
    }

    /// The extrapolation modes.
    #[must_use]
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// The key times.
    #[must_use]
    pub fn keys(&self) -> &Keys {
        &self.keys
    }

    /// The key values.
    #[must_use]
    pub fn values(&self) -> &[V] {
        &self.values
    }

    /// The in-tangents `a_k` (arriving at each key), value units per second.
    #[must_use]
    pub fn in_tangents(&self) -> &[V] {
        &self.in_tangents
    }

    /// The out-tangents `b_k` (leaving each key), value units per second.
    #[must_use]
    pub fn out_tangents(&self) -> &[V] {
        &self.out_tangents
    }

    #[inline]
    fn segment_sample(&self, i: usize, t: Real) -> Sample<V> {
        let ts = self.keys.times();
        let inv = 1.0 / (ts[i + 1] - ts[i]);
        let s = (t - ts[i]) * inv;
        let [c0, c1, c2, c3] = self.coeffs[i];
        Sample {
            value: c0 + (c1 + (c2 + c3 * s) * s) * s,
            velocity: (c1 + (c2 * 2.0 + c3 * (3.0 * s)) * s) * inv,
            acceleration: (c2 * 2.0 + c3 * (6.0 * s)) * (inv * inv),
        }
    }

    #[inline]
    fn many<const ORDER: usize>(&self, times: &[Real], out: &mut [V]) {
        let d = self.domain();
        let mut cur = self.keys.cursor();
        for (o, &t) in out.iter_mut().zip(times) {
            *o = if d.contains(t) {
                self.segment_derivative(cur.seek(&self.keys, t), t, ORDER)
            } else {
                self.sample(t).derivative(ORDER)
            };
        }
    }

    #[inline]
    fn segment_derivative(&self, i: usize, t: Real, order: usize) -> V {
        let ts = self.keys.times();
        let inv = 1.0 / (ts[i + 1] - ts[i]);
        let s = (t - ts[i]) * inv;
        let [c0, c1, c2, c3] = self.coeffs[i];
        match order {
            0 => c0 + (c1 + (c2 + c3 * s) * s) * s,
            1 => (c1 + (c2 * 2.0 + c3 * (3.0 * s)) * s) * inv,
            _ => (c2 * 2.0 + c3 * (6.0 * s)) * (inv * inv),
        }
    }
}

impl<V: CurveValue> HermiteCurve<V> {
    /// The first and last key values (the curve interpolates them).
    #[inline]
    fn ends(&self) -> (V, V) {
        (self.values[0], self.values[self.values.len() - 1])
    }
}

impl<V: CurveValue> Curve<V> for HermiteCurve<V> {
    fn domain(&self) -> Interval {
        self.keys.domain()
    }
    fn sample(&self, t: Real) -> Sample<V> {
        self.extrapolation
            .apply_with_ends(self.domain(), self.ends(), t, |u| {
                self.segment_sample(self.keys.segment(u), u)
            })
    }
    fn value(&self, t: Real) -> V {
        if self.domain().contains(t) {
            self.segment_derivative(self.keys.segment(t), t, 0)
        } else {
            self.sample(t).value
        }
    }
    fn derivative_many(&self, times: &[Real], order: usize, out: &mut [V]) {
        // One loop per order, so that the order is a constant inside it.
        match order {
            0 => self.many::<0>(times, out),
            1 => self.many::<1>(times, out),
            _ => self.many::<2>(times, out),
        }
    }
}
