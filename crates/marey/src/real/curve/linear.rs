//! Linear curves: straight segments between keys (C0).

use super::super::super::prelude::*;
use super::{check_values, Curve, CurveValue, Extrapolate, Extrapolation, Interval, Keys, Sample};

/// Piecewise-linear interpolation: `value(t) = v_i + s (v_{i+1} - v_i)` on `[t_i, t_{i+1}]`,
/// velocity `(v_{i+1} - v_i) / (t_{i+1} - t_i)`, acceleration zero. C0 at keys (the velocity
/// jumps), like `numpy.interp`.
///
/// ```
/// use marey::f64::curve::{Curve, LinearCurve};
/// let c = LinearCurve::new(&[0.0, 1.0, 3.0], &[0.0, 2.0, 3.0]).unwrap();
/// assert_eq!(c.value(2.0), 2.5);
/// assert_eq!(c.velocity(2.0), 0.5);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LinearCurve<V> {
    keys: Keys,
    values: Vec<V>,
    extrapolation: Extrapolation,
}

impl<V: CurveValue> LinearCurve<V> {
    /// Keys at `times` (strictly increasing, at least two) with `values` (one per time).
    ///
    /// # Errors
    ///
    /// The errors of [`Keys::new`], [`Error::Length`] if the lengths differ, and
    /// [`Error::NonFinite`] naming the key of a non-finite value.
    pub fn new(times: &[Real], values: &[V]) -> Result<Self> {
        let keys = Keys::new("times", times, 2)?;
        check_values("values", values, times.len())?;
        Ok(Self {
            keys,
            values: values.to_vec(),
            extrapolation: Extrapolation::default(),
        })
    }

    /// The same curve, extrapolated as `before` and `after` say.
    #[must_use]
    pub fn with_extrapolation(mut self, before: Extrapolate, after: Extrapolate) -> Self {
        self.extrapolation = Extrapolation { before, after };
        self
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

    #[inline]
    fn segment_sample(&self, i: usize, t: Real) -> Sample<V> {
        let ts = self.keys.times();
        let (t0, t1) = (ts[i], ts[i + 1]);
        let (v0, v1) = (self.values[i], self.values[i + 1]);
        let h = t1 - t0;
        let slope = (v1 - v0) / h;
        let s = (t - t0) / h;
        Sample {
            value: v0 + (v1 - v0) * s,
            velocity: slope,
            acceleration: V::ZERO,
        }
    }
}

impl<V: CurveValue> LinearCurve<V> {
    /// The first and last key values (the curve interpolates them).
    #[inline]
    fn ends(&self) -> (V, V) {
        (self.values[0], self.values[self.values.len() - 1])
    }
}

impl<V: CurveValue> Curve<V> for LinearCurve<V> {
    fn domain(&self) -> Interval {
        self.keys.domain()
    }
    fn sample(&self, t: Real) -> Sample<V> {
        self.extrapolation
            .apply_with_ends(self.domain(), self.ends(), t, |u| {
                self.segment_sample(self.keys.segment(u), u)
            })
    }
    fn derivative_many(&self, times: &[Real], order: usize, out: &mut [V]) {
        let d = self.domain();
        let mut cur = self.keys.cursor();
        for (o, &t) in out.iter_mut().zip(times) {
            let s = if d.contains(t) {
                self.segment_sample(cur.seek(&self.keys, t), t)
            } else {
                self.sample(t)
            };
            *o = s.derivative(order);
        }
    }
}
