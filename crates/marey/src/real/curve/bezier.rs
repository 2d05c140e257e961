//! Bezier curves with 2-D (time, value) handles, like Blender's F-curves.
//!
//! Each key `k` has a time `t_k`, a value `v_k`, a left handle and a right handle, each a point
//! `(time, value)` of the graph with a [`HandleKind`]. The segment from key `k` to key `k + 1` is
//! the cubic Bezier curve of the graph with control points `(t_k, v_k)`, key `k`'s right handle,
//! key `k + 1`'s left handle and `(t_{k+1}, v_{k+1})`: both its time `x(u)` and its value `y(u)`
//! are cubics in the Bezier parameter `u ∈ [0, 1]`. Evaluating at time `t` solves `x(u) = t`.
//!
//! # Single-valued in time, always convergent
//!
//! Handles must point the right way in time (a left handle before its key, a right handle after;
//! checked once, in [`BezierCurve::new`]). Then, as Blender does, the two handles of a segment are
//! scaled towards their keys when their time offsets `a`, `b` add up to more than the interval
//! `L`, by `L / (a + b)`, which keeps each handle's direction (so its slope, and C1 at aligned
//! keys). With `a, b > 0` and `a + b <= L`, `x'(u) = 3 [(1-u)² a + 2u(1-u)(L-a-b) + u² b] > 0`: `x`
//! is strictly increasing, so the curve is single-valued in time, and `x(u) = t` has exactly one
//! root, found by Newton's method kept inside a shrinking bracket (bisection whenever a Newton
//! step would leave it), which converges for every input to a few ulps in at most ~60 steps.
//! Velocity and acceleration follow by the chain rule: `dy/dt = y'/x'`,
//! `d²y/dt² = (y'' x' - y' x'') / x'³`.
//!
//! # Handle kinds
//!
//! With `h_a = t_k - t_{k-1}`, `h_b = t_{k+1} - t_k`, `δ_a = (v_k - v_{k-1}) / h_a`,
//! `δ_b = (v_{k+1} - v_k) / h_b`:
//!
//! - **Free**: the handle as given.
//! - **Aligned**: keeps its own time offset but takes the slope of the key's other handle (after
//!   that one is resolved), so the two are collinear and the curve is C1 at the key. Blender keeps
//!   the handle's length in graph space instead; here its time offset, which keeps units apart.
//!   If both handles of a key are aligned, the left one follows the right.
//! - **Vector**: points at the neighbouring key, a third of the way there:
//!   `(t_k + h_b/3, v_k + (v_{k+1} - v_k)/3)` on the right (mirrored at the ends).
//! - **Auto**: the slope `m = (δ_a + δ_b) / 2` (the mean of the neighbouring secant slopes, as
//!   Blender's F-curve auto handles), handles at a third of each interval,
//!   `(t_k ∓ h/3, v_k ∓ m h/3)`. At the first and last key, `m` is the one secant slope.
//!   Blender places its auto handles at `2 h / 5.1228 ≈ 0.39 h` instead of `h / 3`; a third
//!   makes `x(u)` exactly linear, so an all-auto curve is the cubic Hermite curve with slopes `m`.
//! - **AutoClamped**: as auto, but flat (`m = 0`) at an extremum (both neighbours on the same
//!   side of the key's value, or level with it) and at the first and last key, and elsewhere
//!   limited to `|m| <= 3 min(|δ_a|, |δ_b|)`, which keeps both handles between the neighbouring
//!   values (Blender's rule); the segment then never overshoots its keys. For vector values, each
//!   component is clamped on its own.
//!
//! For vector values the handles' times are shared by the components; only values differ.
//!
//! ```
//! use marey::f64::curve::{BezierCurve, BezierKey, Curve, HandleKind};
//! let keys = [
//!     BezierKey::new(0.0, 0.0),
//!     BezierKey::new(1.0, 2.0),
//!     BezierKey::new(3.0, 1.0).with_kinds(HandleKind::Vector, HandleKind::Vector),
//! ];
//! let c = BezierCurve::new(&keys).unwrap();
//! assert_eq!(c.value(1.0), 2.0);
//! assert_eq!(c.velocity(1.0), 0.0); // auto-clamped (the default) is flat at an extremum
//! ```

use super::super::super::prelude::*;
use super::{Curve, CurveValue, Extrapolate, Extrapolation, Interval, Keys, Sample};

/// How a Bezier key's handle is placed; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HandleKind {
    /// As given.
    Free,
    /// Collinear with the key's other handle, keeping its own time offset.
    Aligned,
    /// A third of the way to the neighbouring key.
    Vector,
    /// Mean of the neighbouring slopes.
    Auto,
    /// Auto, flat at extrema and ends, limited so as not to overshoot. The default.
    #[default]
    AutoClamped,
}

impl HandleKind {
    /// Parses `"free"`, `"aligned"`, `"vector"`, `"auto"`, `"auto_clamped"`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] naming `what` and the key `index` for anything else.
    pub fn from_name(what: &'static str, index: usize, name: &str) -> Result<Self> {
        match name {
            "free" => Ok(Self::Free),
            "aligned" | "align" => Ok(Self::Aligned),
            "vector" => Ok(Self::Vector),
            "auto" => Ok(Self::Auto),
            "auto_clamped" | "auto-clamped" | "autoclamped" => Ok(Self::AutoClamped),
            _ => Err(Error::InvalidArgument {
                what,
                message: format!(
                    "expected 'free', 'aligned', 'vector', 'auto' or 'auto_clamped' at index \
                     {index}, got {name:?}"
                ),
            }),
        }
    }

    fn is_computed(self) -> bool {
        matches!(self, Self::Vector | Self::Auto | Self::AutoClamped)
    }
}

/// One key of a [`BezierCurve`]: the key point and its two handles (points of the graph).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BezierKey<V> {
    /// Key time, seconds.
    pub time: Real,
    /// Key value.
    pub value: V,
    /// Left handle time (before `time`; used by free and aligned handles).
    pub left_time: Real,
    /// Left handle value.
    pub left_value: V,
    /// Right handle time (after `time`; used by free and aligned handles).
    pub right_time: Real,
    /// Right handle value.
    pub right_value: V,
    /// How the left handle is placed.
    pub left_kind: HandleKind,
    /// How the right handle is placed.
    pub right_kind: HandleKind,
}

impl<V: CurveValue> BezierKey<V> {
    /// A key with auto-clamped handles (their positions are computed).
    #[must_use]
    pub fn new(time: Real, value: V) -> Self {
        Self {
            time,
            value,
            left_time: time,
            left_value: value,
            right_time: time,
            right_value: value,
            left_kind: HandleKind::AutoClamped,
            right_kind: HandleKind::AutoClamped,
        }
    }

    /// The same key with free handles at the given (time, value) points.
    #[must_use]
    pub fn with_handles(mut self, left: (Real, V), right: (Real, V)) -> Self {
        (self.left_time, self.left_value) = left;
        (self.right_time, self.right_value) = right;
        self.left_kind = HandleKind::Free;
        self.right_kind = HandleKind::Free;
        self
    }

    /// The same key with the given handle kinds.
    #[must_use]
    pub fn with_kinds(mut self, left: HandleKind, right: HandleKind) -> Self {
        self.left_kind = left;
        self.right_kind = right;
        self
    }
}

/// One segment's control polygon as power coefficients in `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece<V> {
    x: [Real; 4],
    y: [V; 4],
}

/// A Blender-style F-curve: cubic Bezier segments between keys with (time, value) handles.
/// C0 everywhere, C1 at keys whose handles are collinear (aligned, auto, auto-clamped, or free
/// handles placed so). See the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierCurve<V> {
    keys: Keys,
    values: Vec<V>,
    left: Vec<(Real, V)>,
    right: Vec<(Real, V)>,
    pieces: Vec<Piece<V>>,
    extrapolation: Extrapolation,
}

fn power<T: CurveValue>(p: [T; 4]) -> [T; 4] {
    [
        p[0],
        (p[1] - p[0]) * 3.0,
        (p[0] - p[1] * 2.0 + p[2]) * 3.0,
        p[3] - p[0] + (p[1] - p[2]) * 3.0,
    ]
}

impl<V: CurveValue> BezierCurve<V> {
    /// Resolves the handle kinds, clamps overlapping handles and builds the curve.
    ///
    /// # Errors
    ///
    /// [`Error::TooFewKeys`], [`Error::NotIncreasing`] and [`Error::NonFinite`] for the key times
    /// (as `"times"`); [`Error::NonFinite`] naming the key of a non-finite value or handle;
    /// [`Error::InvalidArgument`] naming the key whose free or aligned handle does not point the
    /// right way in time (a left handle at or after its key, a right handle at or before it).
    pub fn new(keys: &[BezierKey<V>]) -> Result<Self> {
        let times: Vec<Real> = keys.iter().map(|k| k.time).collect();
        let kt = Keys::new("times", &times, 2)?;
        let n = keys.len();
        for (index, k) in keys.iter().enumerate() {
            let mut nums = [k.left_time, k.right_time]
                .into_iter()
                .chain((0..V::DIM).flat_map(|i| {
                    [
                        k.value.component(i),
                        k.left_value.component(i),
                        k.right_value.component(i),
                    ]
                }));
            if let Some(x) = nums.find(|x| !x.is_finite()) {
                return Err(Error::NonFinite {
                    what: "handles",
                    index,
                    value: wide(x),
                });
            }
        }
        let values: Vec<V> = keys.iter().map(|k| k.value).collect();
        let mut left = Vec::with_capacity(n);
        let mut right = Vec::with_capacity(n);
        for k in 0..n {
            let (l, r) = resolve(keys, &times, &values, k)?;
            left.push(l);
            right.push(r);
        }
        // Scale overlapping handle pairs towards their keys (keeps slopes).
        for i in 0..n - 1 {
            let len = times[i + 1] - times[i];
            let a = right[i].0 - times[i];
            let b = times[i + 1] - left[i + 1].0;
            if a + b > len {
                let f = len / (a + b);
                right[i] = (times[i] + a * f, values[i] + (right[i].1 - values[i]) * f);
                left[i + 1] = (
                    times[i + 1] - b * f,
                    values[i + 1] + (left[i + 1].1 - values[i + 1]) * f,
                );
            }
        }
        let pieces = (0..n - 1)
            .map(|i| Piece {
                x: power([times[i], right[i].0, left[i + 1].0, times[i + 1]]),
                y: power([values[i], right[i].1, left[i + 1].1, values[i + 1]]),
            })
            .collect();
        Ok(Self {
            keys: kt,
            values,
            left,
            right,
            pieces,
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

    /// The left handles (time, value) as used: kinds resolved, overlaps clamped.
    #[must_use]
    pub fn left_handles(&self) -> &[(Real, V)] {
        &self.left
    }

    /// The right handles (time, value) as used: kinds resolved, overlaps clamped.
    #[must_use]
    pub fn right_handles(&self) -> &[(Real, V)] {
        &self.right
    }

    /// The Bezier parameter `u` at which segment `i` reaches time `t` (`t` within the segment).
    #[must_use]
    pub fn solve_parameter(&self, i: usize, t: Real) -> Real {
        let ts = self.keys.times();
        let x = &self.pieces[i].x;
        let (t0, t1) = (ts[i], ts[i + 1]);
        if t <= t0 {
            return 0.0;
        }
        if t >= t1 {
            return 1.0;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut u = (t - t0) / (t1 - t0);
        for _ in 0..100 {
            let f = x[0] + (x[1] + (x[2] + x[3] * u) * u) * u - t;
            if f == 0.0 {
                return u;
            }
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let d = x[1] + (2.0 * x[2] + 3.0 * x[3] * u) * u;
            let mut next = u - f / d;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            let step = (next - u).abs();
            u = next;
            if step <= 2.0 * Real::EPSILON || hi - lo <= 2.0 * Real::EPSILON {
                break;
            }
        }
        u
    }

    #[inline]
    fn segment_sample(&self, i: usize, t: Real) -> Sample<V> {
        let u = self.solve_parameter(i, t);
        let Piece { x, y } = &self.pieces[i];
        let dx = x[1] + (2.0 * x[2] + 3.0 * x[3] * u) * u;
        let ddx = 2.0 * x[2] + 6.0 * x[3] * u;
        let value = y[0] + (y[1] + (y[2] + y[3] * u) * u) * u;
        let dy = y[1] + (y[2] * 2.0 + y[3] * (3.0 * u)) * u;
        let ddy = y[2] * 2.0 + y[3] * (6.0 * u);
        let inv = 1.0 / dx;
        let velocity = dy * inv;
        Sample {
            value,
            velocity,
            acceleration: (ddy - velocity * ddx) * (inv * inv),
        }
    }
}

/// The (time, value) of key `k`'s left and right handles after resolving their kinds.
fn resolve<V: CurveValue>(
    keys: &[BezierKey<V>],
    ts: &[Real],
    vs: &[V],
    k: usize,
) -> Result<((Real, V), (Real, V))> {
    let n = ts.len();
    let key = &keys[k];
    let (t, v) = (ts[k], vs[k]);
    // Interval lengths and secant slopes on each side; at an end, the other side mirrored.
    let (ha, da) = if k > 0 {
        (t - ts[k - 1], (v - vs[k - 1]) / (t - ts[k - 1]))
    } else {
        (ts[1] - t, (vs[1] - v) / (ts[1] - t))
    };
    let (hb, db) = if k + 1 < n {
        (ts[k + 1] - t, (vs[k + 1] - v) / (ts[k + 1] - t))
    } else {
        (ha, da)
    };
    let interior = k > 0 && k + 1 < n;
    let auto = (da + db) * 0.5;
    let clamped = if interior {
        V::from_fn(|c| {
            let (sa, sb) = (da.component(c), db.component(c));
            // Extremum (or level with a neighbour): flat.
            if sa * sb <= 0.0 {
                0.0
            } else {
                let m = auto.component(c);
                m.signum() * m.abs().min(3.0 * sa.abs()).min(3.0 * sb.abs())
            }
        })
    } else {
        V::ZERO
    };
    let computed_left = |kind: HandleKind| match kind {
        HandleKind::Vector => (t - ha / 3.0, v - da * (ha / 3.0)),
        HandleKind::Auto => (t - ha / 3.0, v - auto * (ha / 3.0)),
        _ => (t - ha / 3.0, v - clamped * (ha / 3.0)),
    };
    let computed_right = |kind: HandleKind| match kind {
        HandleKind::Vector => (t + hb / 3.0, v + db * (hb / 3.0)),
        HandleKind::Auto => (t + hb / 3.0, v + auto * (hb / 3.0)),
        _ => (t + hb / 3.0, v + clamped * (hb / 3.0)),
    };
    let bad = |side: &str, time: Real| Error::InvalidArgument {
        what: "handles",
        message: format!(
            "the {side} handle of key {k} (time {t}) must be {} the key, got time {time}",
            if side == "left" { "before" } else { "after" }
        ),
    };
    let given_left = || {
        if key.left_time < t {
            Ok((key.left_time, key.left_value))
        } else {
            Err(bad("left", key.left_time))
        }
    };
    let given_right = || {
        if key.right_time > t {
            Ok((key.right_time, key.right_value))
        } else {
            Err(bad("right", key.right_time))
        }
    };
    let (lk, rk) = (key.left_kind, key.right_kind);
    let right = if rk.is_computed() {
        computed_right(rk)
    } else if rk == HandleKind::Aligned && lk != HandleKind::Aligned {
        // Follows the left handle's slope, keeping its own time offset.
        let l = if lk.is_computed() {
            computed_left(lk)
        } else {
            given_left()?
        };
        let off = given_right()?.0 - t;
        let slope = (v - l.1) / (t - l.0);
        (t + off, v + slope * off)
    } else {
        given_right()?
    };
    let left = if lk.is_computed() {
        computed_left(lk)
    } else if lk == HandleKind::Aligned {
        let off = t - given_left()?.0;
        let slope = (right.1 - v) / (right.0 - t);
        (t - off, v - slope * off)
    } else {
        given_left()?
    };
    Ok((left, right))
}

impl<V: CurveValue> BezierCurve<V> {
    /// The first and last key values (the curve interpolates them).
    #[inline]
    fn ends(&self) -> (V, V) {
        (self.values[0], self.values[self.values.len() - 1])
    }
}

impl<V: CurveValue> Curve<V> for BezierCurve<V> {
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
