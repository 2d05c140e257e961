//! Automatic tangents for [`HermiteCurve`]: Catmull-Rom (uniform, centripetal, chordal),
//! cardinal, Kochanek-Bartels, and the natural C2 cubic spline.
//!
//! All work over uneven key times `t_k`, with `Δ_k = v_{k+1} - v_k` and `h_k = t_{k+1} - t_k`,
//! and give tangents in value units per second (the glTF convention of [`HermiteCurve`]).
//!
//! **Kochanek-Bartels** (tension `T`, continuity `C`, bias `B`, per key). The classic tangents
//! for unit-spaced keys, `(1-T)/2 [(1+B)(1±C) Δ_{k-1} + (1-B)(1∓C) Δ_k]`, are scaled for uneven
//! intervals as Kochanek and Bartels (1984) scale them (by `2 h_{k-1} / (h_{k-1} + h_k)` for the
//! arriving and `2 h_k / (h_{k-1} + h_k)` for the leaving side, in per-segment units), which in
//! time units is one common factor:
//!
//! ```text
//! a_k (in)  = (1-T) [(1+B)(1+C) Δ_{k-1} + (1-B)(1-C) Δ_k] / (t_{k+1} - t_{k-1})
//! b_k (out) = (1-T) [(1+B)(1-C) Δ_{k-1} + (1-B)(1+C) Δ_k] / (t_{k+1} - t_{k-1})
//! ```
//!
//! `C = 0` makes `a_k = b_k` (C1). **Cardinal** is `B = C = 0`:
//! `(1-T)(v_{k+1} - v_{k-1}) / (t_{k+1} - t_{k-1})`, and **uniform Catmull-Rom** is also `T = 0`.
//!
//! **Centripetal and chordal Catmull-Rom** use the Barry-Goldman pyramid's α-parametrisation
//! (α = 1/2, 1): knot spacings `d_k = |Δ_k|^α`, and the pyramid's tangent at key `k`,
//! `m_k = Δ_{k-1}/d_{k-1} - (Δ_{k-1} + Δ_k)/(d_{k-1} + d_k) + Δ_k/d_k` (per unit of the knot
//! parameter; a term with `d = 0` counts as 0), is converted to time with the mean rate of the
//! knot parameter around the key: `v'_k = m_k (d_{k-1} + d_k) / (t_{k+1} - t_{k-1})`. The curve is
//! C1 in time, and it is exactly the Barry-Goldman curve when the key times are proportional to
//! the knot parameter. For α = 0 this is uniform Catmull-Rom.
//!
//! At the first and last keys, every kind uses `(1-T)` times the one-sided slope `Δ/h` (the
//! tangent a mirrored phantom key would give).
//!
//! The **natural cubic spline** solves the tridiagonal system for the slopes that make the
//! curve C2 with zero second derivative at both ends, the same curve as
//! `scipy.interpolate.CubicSpline(bc_type='natural')`.

use super::super::super::prelude::*;
use super::{check_values, CurveValue, HermiteCurve, Keys};

/// The knot parametrisation of a Catmull-Rom curve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CatmullRomKind {
    /// α = 0: the textbook matrix form for evenly spaced keys.
    #[default]
    Uniform,
    /// α = 1/2: no cusps or self-intersections within a segment (for the Barry-Goldman curve).
    Centripetal,
    /// α = 1: knot spacing equal to the chord length.
    Chordal,
    /// Any α in `[0, 1]`.
    Alpha(Real),
}

impl CatmullRomKind {
    /// The exponent α of the knot spacing `|Δ|^α`.
    #[must_use]
    pub fn alpha(self) -> Real {
        match self {
            Self::Uniform => 0.0,
            Self::Centripetal => 0.5,
            Self::Chordal => 1.0,
            Self::Alpha(a) => a,
        }
    }

    /// Parses `"uniform"`, `"centripetal"` or `"chordal"`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for anything else.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "uniform" => Ok(Self::Uniform),
            "centripetal" => Ok(Self::Centripetal),
            "chordal" => Ok(Self::Chordal),
            _ => Err(Error::InvalidArgument {
                what: "kind",
                message: format!("expected 'uniform', 'centripetal' or 'chordal', got {name:?}"),
            }),
        }
    }
}

/// Kochanek-Bartels parameters of one key: tension, continuity, bias (each usually in
/// `[-1, 1]`; zero for all three is Catmull-Rom).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tcb {
    /// Tension `T`: 1 gives zero tangents, negative values rounder curves.
    pub tension: Real,
    /// Continuity `C`: 0 is C1; non-zero values make the in- and out-tangents differ (corners).
    pub continuity: Real,
    /// Bias `B`: positive values weight the arriving chord, negative the leaving one.
    pub bias: Real,
}

impl Tcb {
    /// `Tcb { tension, continuity, bias }`.
    #[must_use]
    pub fn new(tension: Real, continuity: Real, bias: Real) -> Self {
        Self {
            tension,
            continuity,
            bias,
        }
    }
}

/// One-sided end slopes `(1 - T) Δ / h` at the first and last key.
fn end_slopes<V: CurveValue>(ts: &[Real], vs: &[V], t_first: Real, t_last: Real) -> (V, V) {
    let n = ts.len();
    let first = (vs[1] - vs[0]) * ((1.0 - t_first) / (ts[1] - ts[0]));
    let last = (vs[n - 1] - vs[n - 2]) * ((1.0 - t_last) / (ts[n - 1] - ts[n - 2]));
    (first, last)
}

impl<V: CurveValue> HermiteCurve<V> {
    /// A Catmull-Rom curve through the keys, with the tangents of the module docs.
    ///
    /// # Errors
    ///
    /// The errors of [`Keys::new`] (at least two keys), [`Error::Length`] and
    /// [`Error::NonFinite`] for `values`; [`Error::InvalidArgument`] if α is outside `[0, 1]`.
    pub fn catmull_rom(times: &[Real], values: &[V], kind: CatmullRomKind) -> Result<Self> {
        let alpha = kind.alpha();
        if !(0.0..=1.0).contains(&alpha) {
            return Err(Error::InvalidArgument {
                what: "alpha",
                message: format!("expected a value in [0, 1], got {alpha}"),
            });
        }
        let keys = Keys::new("times", times, 2)?;
        check_values("values", values, times.len())?;
        let n = times.len();
        let (first, last) = end_slopes(times, values, 0.0, 0.0);
        let mut m = vec![first; n];
        m[n - 1] = last;
        for k in 1..n - 1 {
            let (da, db) = (values[k] - values[k - 1], values[k + 1] - values[k]);
            let span = times[k + 1] - times[k - 1];
            m[k] = if alpha == 0.0 {
                (values[k + 1] - values[k - 1]) / span
            } else {
                let (ka, kb) = (da.norm().powf(alpha), db.norm().powf(alpha));
                let q = |x: V, d: Real| if d > 0.0 { x / d } else { V::ZERO };
                (q(da, ka) - q(da + db, ka + kb) + q(db, kb)) * ((ka + kb) / span)
            };
        }
        Ok(Self::from_parts(keys, values.to_vec(), m.clone(), m))
    }

    /// A cardinal spline: Catmull-Rom tangents scaled by `1 - tension`.
    ///
    /// # Errors
    ///
    /// As [`HermiteCurve::kochanek_bartels`].
    pub fn cardinal(times: &[Real], values: &[V], tension: Real) -> Result<Self> {
        Self::kochanek_bartels(times, values, &[Tcb::new(tension, 0.0, 0.0)])
    }

    /// A Kochanek-Bartels (TCB) spline, with `tcb` given once for all keys or once per key.
    ///
    /// # Errors
    ///
    /// The errors of [`Keys::new`] (at least two keys); [`Error::Length`] and
    /// [`Error::NonFinite`] for `values` or `tcb` (the index is the key's).
    pub fn kochanek_bartels(times: &[Real], values: &[V], tcb: &[Tcb]) -> Result<Self> {
        let keys = Keys::new("times", times, 2)?;
        check_values("values", values, times.len())?;
        let n = times.len();
        check_len("tcb", tcb.len(), n, true)?;
        for (index, p) in tcb.iter().enumerate() {
            for x in [p.tension, p.continuity, p.bias] {
                if !x.is_finite() {
                    return Err(Error::NonFinite {
                        what: "tcb",
                        index,
                        value: wide(x),
                    });
                }
            }
        }
        let at = |k: usize| if tcb.len() == 1 { tcb[0] } else { tcb[k] };
        let (first, last) = end_slopes(times, values, at(0).tension, at(n - 1).tension);
        let mut a = vec![first; n];
        let mut b = vec![first; n];
        a[n - 1] = last;
        b[n - 1] = last;
        for k in 1..n - 1 {
            let Tcb {
                tension: t,
                continuity: c,
                bias: bi,
            } = at(k);
            let (da, db) = (values[k] - values[k - 1], values[k + 1] - values[k]);
            let f = (1.0 - t) / (times[k + 1] - times[k - 1]);
            a[k] = (da * ((1.0 + bi) * (1.0 + c)) + db * ((1.0 - bi) * (1.0 - c))) * f;
            b[k] = (da * ((1.0 + bi) * (1.0 - c)) + db * ((1.0 - bi) * (1.0 + c))) * f;
        }
        Ok(Self::from_parts(keys, values.to_vec(), a, b))
    }

    /// The natural cubic spline through the keys: C2, zero second derivative at both ends.
    ///
    /// # Errors
    ///
    /// The errors of [`Keys::new`] (at least two keys), [`Error::Length`] and
    /// [`Error::NonFinite`] for `values`.
    pub fn natural(times: &[Real], values: &[V]) -> Result<Self> {
        let keys = Keys::new("times", times, 2)?;
        check_values("values", values, times.len())?;
        let m = natural_slopes(times, values);
        Ok(Self::from_parts(keys, values.to_vec(), m.clone(), m))
    }
}

/// Slopes of the natural cubic spline (Thomas algorithm on the diagonally dominant system).
fn natural_slopes<V: CurveValue>(ts: &[Real], vs: &[V]) -> Vec<V> {
    let n = ts.len();
    let h: Vec<Real> = ts.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<V> = (0..n - 1).map(|i| (vs[i + 1] - vs[i]) / h[i]).collect();
    // Row i: lower[i] m_{i-1} + diag[i] m_i + upper[i] m_{i+1} = rhs[i].
    let mut diag = vec![0.0; n];
    let mut upper = vec![0.0; n];
    let mut lower = vec![0.0; n];
    let mut rhs = vec![V::ZERO; n];
    diag[0] = 2.0;
    upper[0] = 1.0;
    rhs[0] = delta[0] * 3.0;
    for i in 1..n - 1 {
        lower[i] = h[i];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        upper[i] = h[i - 1];
        rhs[i] = (delta[i - 1] * h[i] + delta[i] * h[i - 1]) * 3.0;
    }
    lower[n - 1] = 1.0;
    diag[n - 1] = 2.0;
    rhs[n - 1] = delta[n - 2] * 3.0;
    // Forward elimination.
    for i in 1..n {
        let w = lower[i] / diag[i - 1];
        diag[i] -= w * upper[i - 1];
        let r = rhs[i - 1] * w;
        rhs[i] = rhs[i] - r;
    }
    // Back substitution.
    let mut m = vec![V::ZERO; n];
    m[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        m[i] = (rhs[i] - m[i + 1] * upper[i]) / diag[i];
    }
    m
}
