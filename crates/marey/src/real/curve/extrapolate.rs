//! Extrapolation: what a curve does before its first key and after its last.
//!
//! Each end is chosen independently. With the domain `[a, b]`, `L = b - a` and a time `t`
//! outside it:
//!
//! | mode | value | velocity | acceleration |
//! |---|---|---|---|
//! | `Clamp` | `c(a)` or `c(b)` | 0 | 0 |
//! | `Linear` | `c(e) + (t - e) c'(e)`, `e` the nearer end | `c'(e)` | 0 |
//! | `Repeat` | `c(a + u)`, `u = (t - a) mod L` | `c'(a + u)` | `c''(a + u)` |
//! | `RepeatOffset` | `c(a + u) + n (c(b) - c(a))`, `n = floor((t - a) / L)` | `c'(a + u)` | `c''(a + u)` |
//! | `PingPong` | `c(a + u)` for even `n`, `c(b - u)` for odd | `±c'` (negated when odd) | `c''` |
//!
//! `c'(a)` is the curve's right derivative at `a`, `c'(b)` its left derivative at `b`: the slope
//! of the end tangent. A curve whose domain has zero length is constant under every mode.

use super::super::super::prelude::*;
use super::{Curve, CurveValue, Interval, Sample};

/// How to continue a curve beyond one end of its domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Extrapolate {
    /// Hold the end value; velocity and acceleration are zero. The default.
    #[default]
    Clamp,
    /// Continue along the end tangent at the end velocity; acceleration is zero.
    Linear,
    /// Repeat the curve periodically.
    Repeat,
    /// Repeat the curve, adding the end-to-start difference `c(b) - c(a)` once per cycle, so
    /// that a walk cycle keeps moving forward.
    RepeatOffset,
    /// Play the curve forwards, then backwards, and so on.
    PingPong,
}

impl Extrapolate {
    /// Parses `"clamp"` (or `"constant"`), `"linear"`, `"repeat"` (or `"cycle"`),
    /// `"repeat_offset"` (or `"cycle_offset"`), `"ping_pong"` (or `"mirror"`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] naming `what` and the string for anything else.
    pub fn from_name(what: &'static str, name: &str) -> Result<Self> {
        Ok(match name {
            "clamp" | "constant" => Self::Clamp,
            "linear" => Self::Linear,
            "repeat" | "cycle" | "periodic" => Self::Repeat,
            "repeat_offset" | "cycle_offset" => Self::RepeatOffset,
            "ping_pong" | "mirror" => Self::PingPong,
            _ => {
                return Err(Error::InvalidArgument {
                    what,
                    message: format!(
                        "expected one of 'clamp', 'linear', 'repeat', 'repeat_offset', \
                         'ping_pong', got {name:?}"
                    ),
                })
            }
        })
    }

    /// The canonical name, as [`Extrapolate::from_name`] accepts it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Clamp => "clamp",
            Self::Linear => "linear",
            Self::Repeat => "repeat",
            Self::RepeatOffset => "repeat_offset",
            Self::PingPong => "ping_pong",
        }
    }
}

/// The extrapolation modes before the first key and after the last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Extrapolation {
    /// For times before the domain.
    pub before: Extrapolate,
    /// For times after the domain.
    pub after: Extrapolate,
}

impl Extrapolation {
    /// The same mode at both ends.
    #[must_use]
    pub fn both(mode: Extrapolate) -> Self {
        Self {
            before: mode,
            after: mode,
        }
    }

    /// The sample at `t` of the curve that equals `inside` on `domain` and extrapolates outside.
    ///
    /// `inside` is only called with times in `domain`.
    #[inline]
    pub fn apply<V: CurveValue>(
        &self,
        domain: Interval,
        t: Real,
        inside: impl Fn(Real) -> Sample<V>,
    ) -> Sample<V> {
        let ends = || (inside(domain.start).value, inside(domain.end).value);
        self.apply_impl(domain, t, &inside, ends)
    }

    /// As [`Extrapolation::apply`], for a curve whose values at the domain's start and end are
    /// known (`ends`; keyframe curves pass their first and last key values), which saves two
    /// evaluations per sample with [`Extrapolate::RepeatOffset`].
    #[inline]
    pub fn apply_with_ends<V: CurveValue>(
        &self,
        domain: Interval,
        ends: (V, V),
        t: Real,
        inside: impl Fn(Real) -> Sample<V>,
    ) -> Sample<V> {
        self.apply_impl(domain, t, &inside, || ends)
    }

    #[inline]
    fn apply_impl<V: CurveValue>(
        &self,
        domain: Interval,
        t: Real,
        inside: &impl Fn(Real) -> Sample<V>,
        ends: impl Fn() -> (V, V),
    ) -> Sample<V> {
        let (a, b) = (domain.start, domain.end);
        if t >= a && t <= b {
            return inside(t);
        }
        let len = b - a;
        if len.is_nan() || len <= 0.0 || !t.is_finite() {
            return Sample::constant(inside(domain.clamp(t)).value);
        }
        let before = t < a;
        let mode = if before { self.before } else { self.after };
        let e = if before { a } else { b };
        match mode {
            Extrapolate::Clamp => Sample::constant(inside(e).value),
            Extrapolate::Linear => {
                let s = inside(e);
                Sample {
                    value: s.value + s.velocity * (t - e),
                    velocity: s.velocity,
                    acceleration: V::ZERO,
                }
            }
            Extrapolate::Repeat | Extrapolate::RepeatOffset | Extrapolate::PingPong => {
                let n = ((t - a) / len).floor();
                // Rounding can put u a hair outside [0, len]; the clamp keeps `inside` in range.
                let u = (t - a - n * len).max(0.0).min(len);
                match mode {
                    Extrapolate::Repeat => inside(a + u),
                    Extrapolate::RepeatOffset => {
                        let mut s = inside(a + u);
                        let (va, vb) = ends();
                        let offset = vb - va;
                        s.value += offset * n;
                        s
                    }
                    _ => {
                        if n.rem_euclid(2.0) == 0.0 {
                            inside(a + u)
                        } else {
                            let s = inside(b - u);
                            Sample {
                                velocity: -s.velocity,
                                ..s
                            }
                        }
                    }
                }
            }
        }
    }
}

/// A curve with its own extrapolation replaced; see [`super::CurveExt::extrapolated`].
#[derive(Debug, Clone)]
pub struct Extrapolated<C> {
    /// The wrapped curve, used inside its domain.
    pub inner: C,
    /// The modes used outside.
    pub extrapolation: Extrapolation,
}

impl<C> Extrapolated<C> {
    /// Wraps `inner`.
    #[must_use]
    pub fn new(inner: C, extrapolation: Extrapolation) -> Self {
        Self {
            inner,
            extrapolation,
        }
    }
}

impl<V: CurveValue, C: Curve<V>> Curve<V> for Extrapolated<C> {
    fn domain(&self) -> Interval {
        self.inner.domain()
    }
    fn sample(&self, t: Real) -> Sample<V> {
        let d = self.inner.domain();
        self.extrapolation.apply(d, t, |u| self.inner.sample(u))
    }
}
