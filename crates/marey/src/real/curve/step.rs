//! Step curves: hold each key's value until the next key.

use super::super::super::prelude::*;
use super::{check_values, Curve, CurveValue, Extrapolate, Extrapolation, Interval, Keys, Sample};

/// A piecewise-constant curve: `value(t) = v_i` for `t_i <= t < t_{i+1}`, and the last value
/// from the last key on. Velocity and acceleration are zero (the jumps at keys are not
/// differentiated). C0 is not promised: the curve jumps at every key where the value changes.
///
/// ```
/// use marey::f64::curve::{Curve, StepCurve};
/// let c = StepCurve::new(&[0.0, 1.0, 2.0], &[5.0, 7.0, 9.0]).unwrap();
/// assert_eq!([c.value(0.5), c.value(1.0), c.value(1.99), c.value(2.0)], [5.0, 7.0, 7.0, 9.0]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StepCurve<V> {
    keys: Keys,
    values: Vec<V>,
    extrapolation: Extrapolation,
}

impl<V: CurveValue> StepCurve<V> {
    /// Keys at `times` (strictly increasing, at least one) with `values` (one per time).
    ///
    /// # Errors
    ///
    /// The errors of [`Keys::new`], [`Error::Length`] if the lengths differ, and
    /// [`Error::NonFinite`] naming the key of a non-finite value.
    pub fn new(times: &[Real], values: &[V]) -> Result<Self> {
        let keys = Keys::new("times", times, 1)?;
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
    fn inside(&self, t: Real) -> V {
        let i = self.keys.times().partition_point(|&x| x <= t).max(1) - 1;
        self.values[i]
    }
}

impl<V: CurveValue> StepCurve<V> {
    /// The first and last key values (the curve interpolates them).
    #[inline]
    fn ends(&self) -> (V, V) {
        (self.values[0], self.values[self.values.len() - 1])
    }
}

impl<V: CurveValue> Curve<V> for StepCurve<V> {
    fn domain(&self) -> Interval {
        self.keys.domain()
    }
    fn sample(&self, t: Real) -> Sample<V> {
        self.extrapolation
            .apply_with_ends(self.domain(), self.ends(), t, |u| {
                Sample::constant(self.inside(u))
            })
    }
}
