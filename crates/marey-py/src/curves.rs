//! Bindings: animation curves (`marey::f64::curve`).
//!
//! One opaque class, `CurveCore`, holds any keyframe curve over values of 1 to 4 components;
//! its static constructors take C-contiguous float64 arrays (`times` (K,), `values` (K, D)) and
//! its `evaluate` fills a preallocated `(N, D)` output with the GIL released. `ArcLengthCore`
//! holds a curve with its arc-length table. The Python classes in `python/marey/_curves.py` do the
//! shapes, dtypes and broadcasting.

use marey::f64::curve::{
    evaluate_into, ArcLength, BezierCurve, BezierKey, CatmullRomKind, Curve, CurveValue,
    Extrapolate, Extrapolation, HandleKind, HermiteCurve, Interval, LinearCurve, Sample, StepCurve,
    Tcb,
};
use marey::f64::{Vec2, Vec3, Vec4};
use numpy::PyUntypedArrayMethods;
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray1, PyReadwriteArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::IntoPy;

/// A 1-D float64 numpy array.
type Arr<'py> = Bound<'py, PyArray1<f64>>;

/// Any keyframe curve over one value type.
#[derive(Clone)]
enum Kind<V> {
    Step(StepCurve<V>),
    Linear(LinearCurve<V>),
    Hermite(HermiteCurve<V>),
    Bezier(BezierCurve<V>),
}

macro_rules! each_kind {
    ($k:expr, $c:ident => $body:expr) => {
        match $k {
            Kind::Step($c) => $body,
            Kind::Linear($c) => $body,
            Kind::Hermite($c) => $body,
            Kind::Bezier($c) => $body,
        }
    };
}

impl<V: CurveValue> Curve<V> for Kind<V> {
    fn domain(&self) -> Interval {
        each_kind!(self, c => c.domain())
    }
    fn sample(&self, t: f64) -> Sample<V> {
        each_kind!(self, c => c.sample(t))
    }
    fn value(&self, t: f64) -> V {
        each_kind!(self, c => c.value(t))
    }
    fn derivative(&self, t: f64, order: usize) -> V {
        each_kind!(self, c => c.derivative(t, order))
    }
    fn derivative_many(&self, times: &[f64], order: usize, out: &mut [V]) {
        each_kind!(self, c => c.derivative_many(times, order, out))
    }
}

/// A curve over 1, 2, 3 or 4 components.
#[derive(Clone)]
enum Any {
    D1(Kind<f64>),
    D2(Kind<Vec2>),
    D3(Kind<Vec3>),
    D4(Kind<Vec4>),
}

macro_rules! each_dim {
    ($a:expr, $c:ident => $body:expr) => {
        match $a {
            Any::D1($c) => $body,
            Any::D2($c) => $body,
            Any::D3($c) => $body,
            Any::D4($c) => $body,
        }
    };
}

/// What to build, with flat float64 data (`D` numbers per value).
enum Spec<'a> {
    Step,
    Linear,
    Natural,
    Hermite {
        a: &'a [f64],
        b: &'a [f64],
    },
    CatmullRom(CatmullRomKind),
    Kb(Vec<Tcb>),
    Bezier {
        lt: &'a [f64],
        lv: &'a [f64],
        rt: &'a [f64],
        rv: &'a [f64],
        lk: Vec<HandleKind>,
        rk: Vec<HandleKind>,
    },
}

fn unflat<V: CurveValue>(flat: &[f64]) -> Vec<V> {
    flat.chunks_exact(V::DIM).map(V::from_slice).collect()
}

fn make<V: CurveValue>(
    spec: &Spec<'_>,
    times: &[f64],
    values: &[f64],
    ext: Extrapolation,
) -> marey::Result<Kind<V>> {
    let vs: Vec<V> = unflat(values);
    let Extrapolation { before, after } = ext;
    Ok(match spec {
        Spec::Step => Kind::Step(StepCurve::new(times, &vs)?.with_extrapolation(before, after)),
        Spec::Linear => {
            Kind::Linear(LinearCurve::new(times, &vs)?.with_extrapolation(before, after))
        }
        Spec::Natural => {
            Kind::Hermite(HermiteCurve::natural(times, &vs)?.with_extrapolation(before, after))
        }
        Spec::Hermite { a, b } => Kind::Hermite(
            HermiteCurve::new(times, &vs, &unflat::<V>(a), &unflat::<V>(b))?
                .with_extrapolation(before, after),
        ),
        Spec::CatmullRom(kind) => Kind::Hermite(
            HermiteCurve::catmull_rom(times, &vs, *kind)?.with_extrapolation(before, after),
        ),
        Spec::Kb(tcb) => Kind::Hermite(
            HermiteCurve::kochanek_bartels(times, &vs, tcb)?.with_extrapolation(before, after),
        ),
        Spec::Bezier {
            lt,
            lv,
            rt,
            rv,
            lk,
            rk,
        } => {
            let (lv, rv) = (unflat::<V>(lv), unflat::<V>(rv));
            // Lengths were checked by `CurveCore::bezier`.
            let keys: Vec<BezierKey<V>> = (0..times.len())
                .map(|k| BezierKey {
                    time: times[k],
                    value: vs[k],
                    left_time: lt[k],
                    left_value: lv[k],
                    right_time: rt[k],
                    right_value: rv[k],
                    left_kind: lk[k],
                    right_kind: rk[k],
                })
                .collect();
            Kind::Bezier(BezierCurve::new(&keys)?.with_extrapolation(before, after))
        }
    })
}

/// Views a C-contiguous (N, K) float64 array as a flat slice, checking the column count.
fn flat2<'a>(
    a: &'a PyReadonlyArray2<'_, f64>,
    what: &str,
    cols: Option<usize>,
) -> PyResult<(&'a [f64], usize, usize)> {
    let shape = a.shape();
    if let Some(c) = cols {
        if shape[1] != c {
            return Err(PyValueError::new_err(format!(
                "Expected `{what}` to have shape (..., {c}), got ({}, {}).",
                shape[0], shape[1]
            )));
        }
    }
    let flat = a
        .as_slice()
        .map_err(|_| PyTypeError::new_err(format!("`{what}` must be C-contiguous")))?;
    Ok((flat, shape[0], shape[1]))
}

fn flat1<'a>(a: &'a PyReadonlyArray1<'_, f64>, what: &str) -> PyResult<&'a [f64]> {
    a.as_slice()
        .map_err(|_| PyTypeError::new_err(format!("`{what}` must be C-contiguous")))
}

fn extrapolation(before: &str, after: &str) -> PyResult<Extrapolation> {
    Ok(Extrapolation {
        before: Extrapolate::from_name("extrapolate", before).py()?,
        after: Extrapolate::from_name("extrapolate", after).py()?,
    })
}

fn build(
    spec: Spec<'_>,
    times: &PyReadonlyArray1<'_, f64>,
    values: &PyReadonlyArray2<'_, f64>,
    before: &str,
    after: &str,
) -> PyResult<CurveCore> {
    let ext = extrapolation(before, after)?;
    let ts = flat1(times, "times")?;
    let (vs, _, d) = flat2(values, "values", None)?;
    let inner = match d {
        1 => Any::D1(make::<f64>(&spec, ts, vs, ext).py()?),
        2 => Any::D2(make::<Vec2>(&spec, ts, vs, ext).py()?),
        3 => Any::D3(make::<Vec3>(&spec, ts, vs, ext).py()?),
        4 => Any::D4(make::<Vec4>(&spec, ts, vs, ext).py()?),
        _ => {
            return Err(PyValueError::new_err(format!(
                "Expected `values` to have shape (K,) or (K, D) with D in 1..4, got (K, {d})."
            )))
        }
    };
    Ok(CurveCore { inner, dim: d })
}

/// A keyframe curve (any kind, 1 to 4 components), built by the static constructors.
#[pyclass(module = "marey._marey", frozen)]
pub struct CurveCore {
    inner: Any,
    dim: usize,
}

#[pymethods]
impl CurveCore {
    /// Step curve.
    #[staticmethod]
    fn step(
        times: PyReadonlyArray1<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        before: &str,
        after: &str,
    ) -> PyResult<Self> {
        build(Spec::Step, &times, &values, before, after)
    }

    /// Linear curve.
    #[staticmethod]
    fn linear(
        times: PyReadonlyArray1<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        before: &str,
        after: &str,
    ) -> PyResult<Self> {
        build(Spec::Linear, &times, &values, before, after)
    }

    /// Natural cubic spline.
    #[staticmethod]
    fn natural(
        times: PyReadonlyArray1<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        before: &str,
        after: &str,
    ) -> PyResult<Self> {
        build(Spec::Natural, &times, &values, before, after)
    }

    /// Cubic Hermite curve with explicit in- and out-tangents (glTF scaling).
    #[staticmethod]
    fn hermite(
        times: PyReadonlyArray1<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        in_tangents: PyReadonlyArray2<'_, f64>,
        out_tangents: PyReadonlyArray2<'_, f64>,
        before: &str,
        after: &str,
    ) -> PyResult<Self> {
        let d = values.shape()[1];
        let (a, ..) = flat2(&in_tangents, "in_tangents", Some(d))?;
        let (b, ..) = flat2(&out_tangents, "out_tangents", Some(d))?;
        build(Spec::Hermite { a, b }, &times, &values, before, after)
    }

    /// Catmull-Rom curve; `kind` is "uniform", "centripetal" or "chordal".
    #[staticmethod]
    fn catmull_rom(
        times: PyReadonlyArray1<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        kind: &str,
        before: &str,
        after: &str,
    ) -> PyResult<Self> {
        let kind = CatmullRomKind::from_name(kind).py()?;
        build(Spec::CatmullRom(kind), &times, &values, before, after)
    }

    /// Kochanek-Bartels curve; `tcb` is (1, 3) or (K, 3): tension, continuity, bias.
    #[staticmethod]
    fn kochanek_bartels(
        times: PyReadonlyArray1<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        tcb: PyReadonlyArray2<'_, f64>,
        before: &str,
        after: &str,
    ) -> PyResult<Self> {
        let (p, ..) = flat2(&tcb, "tcb", Some(3))?;
        let tcb: Vec<Tcb> = p
            .chunks_exact(3)
            .map(|r| Tcb::new(r[0], r[1], r[2]))
            .collect();
        build(Spec::Kb(tcb), &times, &values, before, after)
    }

    /// Bezier (F-curve) with handles (time, value) and kinds per key and side.
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    fn bezier(
        times: PyReadonlyArray1<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        left_times: PyReadonlyArray1<'_, f64>,
        left_values: PyReadonlyArray2<'_, f64>,
        right_times: PyReadonlyArray1<'_, f64>,
        right_values: PyReadonlyArray2<'_, f64>,
        left_kinds: Vec<String>,
        right_kinds: Vec<String>,
        before: &str,
        after: &str,
    ) -> PyResult<Self> {
        let (k, d) = (values.shape()[0], values.shape()[1]);
        let lt = flat1(&left_times, "left_times")?;
        let rt = flat1(&right_times, "right_times")?;
        let (lv, lrows, _) = flat2(&left_values, "left_values", Some(d))?;
        let (rv, rrows, _) = flat2(&right_values, "right_values", Some(d))?;
        let nt = times.shape()[0];
        for (what, n) in [
            ("times", nt),
            ("left_times", lt.len()),
            ("right_times", rt.len()),
            ("left_values", lrows),
            ("right_values", rrows),
            ("left_kinds", left_kinds.len()),
            ("right_kinds", right_kinds.len()),
        ] {
            if n != k {
                return Err(PyValueError::new_err(format!(
                    "Expected `{what}` to have length {k}, got {n}."
                )));
            }
        }
        let parse = |what: &'static str, names: &[String]| -> PyResult<Vec<HandleKind>> {
            names
                .iter()
                .enumerate()
                .map(|(i, s)| HandleKind::from_name(what, i, s).py())
                .collect()
        };
        let lk = parse("left_kind", &left_kinds)?;
        let rk = parse("right_kind", &right_kinds)?;
        build(
            Spec::Bezier {
                lt,
                lv,
                rt,
                rv,
                lk,
                rk,
            },
            &times,
            &values,
            before,
            after,
        )
    }

    /// The number of components D.
    #[getter]
    fn dim(&self) -> usize {
        self.dim
    }

    /// (first key time, last key time).
    #[getter]
    fn domain(&self) -> (f64, f64) {
        let d = each_dim!(&self.inner, c => c.domain());
        (d.start, d.end)
    }

    /// Writes derivative `nu` (0, 1, 2) at each of `t` (N,) into `out` (N, D); GIL released.
    fn evaluate(
        &self,
        py: Python<'_>,
        t: PyReadonlyArray1<'_, f64>,
        nu: usize,
        mut out: PyReadwriteArray2<'_, f64>,
    ) -> PyResult<()> {
        let ts = flat1(&t, "t")?;
        let shape = out.shape().to_vec();
        if shape[1] != self.dim || shape[0] != ts.len() {
            return Err(PyValueError::new_err(format!(
                "Expected `out` to have shape ({}, {}), got ({}, {}).",
                ts.len(),
                self.dim,
                shape[0],
                shape[1]
            )));
        }
        let o = out
            .as_slice_mut()
            .map_err(|_| PyTypeError::new_err("`out` must be C-contiguous"))?;
        let inner = &self.inner;
        py.detach(|| each_dim!(inner, c => evaluate_into(c, ts, nu, o)))
            .py()
    }

    /// In- and out-tangents (K*D flat each) of Hermite-family curves.
    fn tangents<'py>(&self, py: Python<'py>) -> PyResult<(Arr<'py>, Arr<'py>)> {
        fn flat<V: CurveValue>(vs: &[V]) -> Vec<f64> {
            let mut out = vec![0.0; vs.len() * V::DIM];
            for (v, o) in vs.iter().zip(out.chunks_exact_mut(V::DIM)) {
                v.write_to(o);
            }
            out
        }
        let pair = each_dim!(&self.inner, c => match c {
            Kind::Hermite(h) => Some((flat(h.in_tangents()), flat(h.out_tangents()))),
            _ => None,
        });
        let (a, b) = pair.ok_or_else(|| PyTypeError::new_err("this curve kind has no tangents"))?;
        Ok((PyArray1::from_vec(py, a), PyArray1::from_vec(py, b)))
    }

    /// Resolved Bezier handles: (left_times, left_values flat, right_times, right_values flat).
    fn handles<'py>(&self, py: Python<'py>) -> PyResult<(Arr<'py>, Arr<'py>, Arr<'py>, Arr<'py>)> {
        fn split<V: CurveValue>(hs: &[(f64, V)]) -> (Vec<f64>, Vec<f64>) {
            let mut vals = vec![0.0; hs.len() * V::DIM];
            for ((_, v), o) in hs.iter().zip(vals.chunks_exact_mut(V::DIM)) {
                v.write_to(o);
            }
            (hs.iter().map(|h| h.0).collect(), vals)
        }
        let got = each_dim!(&self.inner, c => match c {
            Kind::Bezier(b) => Some((split(b.left_handles()), split(b.right_handles()))),
            _ => None,
        });
        let ((lt, lv), (rt, rv)) =
            got.ok_or_else(|| PyTypeError::new_err("only Bezier curves have handles"))?;
        Ok((
            PyArray1::from_vec(py, lt),
            PyArray1::from_vec(py, lv),
            PyArray1::from_vec(py, rt),
            PyArray1::from_vec(py, rv),
        ))
    }

    /// The arc-length table of this curve to absolute tolerance `tol`, breaking at `breaks`.
    fn arc_length(
        &self,
        py: Python<'_>,
        breaks: PyReadonlyArray1<'_, f64>,
        tol: f64,
    ) -> PyResult<ArcLengthCore> {
        let br = flat1(&breaks, "breaks")?;
        let inner = &self.inner;
        let table = py
            .detach(|| each_dim!(inner, c => ArcLength::new(c, br, tol)))
            .py()?;
        Ok(ArcLengthCore {
            curve: self.inner.clone(),
            dim: self.dim,
            table,
        })
    }
}

/// A curve with its arc-length table.
#[pyclass(module = "marey._marey", frozen)]
pub struct ArcLengthCore {
    curve: Any,
    dim: usize,
    table: ArcLength,
}

#[pymethods]
impl ArcLengthCore {
    /// The total arc length.
    #[getter]
    fn length(&self) -> f64 {
        self.table.length()
    }

    /// The number of components D.
    #[getter]
    fn dim(&self) -> usize {
        self.dim
    }

    /// The number of table intervals.
    #[getter]
    fn intervals(&self) -> usize {
        self.table.intervals()
    }

    /// Writes derivative `nu` of the unit-speed curve at each arc length `s` into `out` (N, D).
    fn evaluate(
        &self,
        py: Python<'_>,
        s: PyReadonlyArray1<'_, f64>,
        nu: usize,
        mut out: PyReadwriteArray2<'_, f64>,
    ) -> PyResult<()> {
        let ss = flat1(&s, "s")?;
        let shape = out.shape().to_vec();
        if shape[1] != self.dim || shape[0] != ss.len() {
            return Err(PyValueError::new_err(format!(
                "Expected `out` to have shape ({}, {}), got ({}, {}).",
                ss.len(),
                self.dim,
                shape[0],
                shape[1]
            )));
        }
        let o = out
            .as_slice_mut()
            .map_err(|_| PyTypeError::new_err("`out` must be C-contiguous"))?;
        let (curve, table) = (&self.curve, &self.table);
        py.detach(|| each_dim!(curve, c => evaluate_into(&table.reparametrise(c), ss, nu, o)))
            .py()
    }

    /// Writes the curve time at each arc length `s` into `out`.
    fn time_at(
        &self,
        py: Python<'_>,
        s: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray1<'_, f64>,
    ) -> PyResult<()> {
        let ss = flat1(&s, "s")?;
        let o = out
            .as_slice_mut()
            .map_err(|_| PyTypeError::new_err("`out` must be C-contiguous"))?;
        if o.len() != ss.len() {
            return Err(PyValueError::new_err("`out` must have the length of `s`"));
        }
        let (curve, table) = (&self.curve, &self.table);
        py.detach(|| {
            for (o, &x) in o.iter_mut().zip(ss) {
                *o = each_dim!(curve, c => table.time_at(c, x));
            }
        });
        Ok(())
    }

    /// Writes the arc length from the start at each time `t` into `out`.
    fn arc_length_at(
        &self,
        py: Python<'_>,
        t: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray1<'_, f64>,
    ) -> PyResult<()> {
        let ts = flat1(&t, "t")?;
        let o = out
            .as_slice_mut()
            .map_err(|_| PyTypeError::new_err("`out` must be C-contiguous"))?;
        if o.len() != ts.len() {
            return Err(PyValueError::new_err("`out` must have the length of `t`"));
        }
        let (curve, table) = (&self.curve, &self.table);
        py.detach(|| {
            for (o, &x) in o.iter_mut().zip(ts) {
                *o = each_dim!(curve, c => table.arc_length_at(c, x));
            }
        });
        Ok(())
    }
}

/// The 4x4 basis matrix `M` (rows: geometry entries, columns: powers of u) of `name`.
#[pyfunction]
fn basis_matrix(name: &str) -> PyResult<[[f64; 4]; 4]> {
    Ok(marey::f64::curve::BasisMatrix::from_name(name)
        .py()?
        .matrix())
}

/// `C = M_from · M_to⁻¹` (exact inverses): geometry `G_to = G_from · C`.
#[pyfunction]
fn basis_conversion(from_: &str, to: &str) -> PyResult<[[f64; 4]; 4]> {
    use marey::f64::curve::BasisMatrix;
    let (a, b) = (
        BasisMatrix::from_name(from_).py()?,
        BasisMatrix::from_name(to).py()?,
    );
    Ok(a.conversion_to(&b))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CurveCore>()?;
    m.add_class::<ArcLengthCore>()?;
    m.add_function(wrap_pyfunction!(basis_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(basis_conversion, m)?)?;
    Ok(())
}
