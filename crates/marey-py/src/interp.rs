//! Bindings: the rotation interpolators behind `marey.Slerp`, `marey.RotationSpline`,
//! `marey.Squad` and the two-rotation functions (`python/marey/_interp.py`).
//!
//! Times are C-contiguous float64 `(N,)` arrays, quaternions `(N, 4)` `(x, y, z, w)`, angular
//! velocities `(N, 3)` rad/s; outputs are preallocated by the Python layer. The GIL is released
//! around every evaluation. Engine errors (bad keys, times out of range, with index and value)
//! become `ValueError`.

use marey::f64::interp::{self, Extrapolate, Frame, Path};
use marey::f64::spline::RotationSpline;
use marey::f64::squad::Squad;
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{rows, rows_mut, IntoPy};

fn slice<'a>(a: &'a PyReadonlyArray1<'_, f64>, what: &str) -> PyResult<&'a [f64]> {
    a.as_slice()
        .map_err(|_| PyValueError::new_err(format!("`{what}` must be a C-contiguous 1-D array")))
}

fn mode(extrapolate: &str) -> PyResult<Extrapolate> {
    match extrapolate {
        "error" => Ok(Extrapolate::Error),
        "clamp" => Ok(Extrapolate::Clamp),
        "extrapolate" => Ok(Extrapolate::Extrapolate),
        _ => Err(PyValueError::new_err(format!(
            "`extrapolate` must be 'error', 'clamp' or 'extrapolate', got {extrapolate:?}"
        ))),
    }
}

fn frame(frame: &str) -> PyResult<Frame> {
    match frame {
        "world" => Ok(Frame::World),
        "body" => Ok(Frame::Body),
        _ => Err(PyValueError::new_err(format!(
            "`frame` must be 'world' or 'body', got {frame:?}"
        ))),
    }
}

/// Keyed slerp (scipy's `Slerp`), the engine object.
#[pyclass(module = "marey._marey", frozen)]
struct SlerpCore {
    inner: interp::Slerp,
}

#[pymethods]
impl SlerpCore {
    #[new]
    fn new(
        times: PyReadonlyArray1<'_, f64>,
        quats: PyReadonlyArray2<'_, f64>,
        long: bool,
    ) -> PyResult<Self> {
        let path = if long { Path::Long } else { Path::Shortest };
        let inner =
            interp::Slerp::with_path(slice(&times, "times")?, rows::<4>(&quats, "quat")?, path)
                .py()?;
        Ok(Self { inner })
    }

    /// Rotations at `times` into `out` (N, 4).
    fn eval(
        &self,
        py: Python<'_>,
        times: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray2<'_, f64>,
        extrapolate: &str,
    ) -> PyResult<()> {
        let (t, o, m) = (
            slice(&times, "times")?,
            rows_mut::<4>(&mut out, "out")?,
            mode(extrapolate)?,
        );
        py.detach(|| self.inner.eval(t, o, m)).py()
    }

    /// Angular velocities (rad/s) at `times` into `out` (N, 3).
    fn eval_angular_velocity(
        &self,
        py: Python<'_>,
        times: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray2<'_, f64>,
        frame_: &str,
        extrapolate: &str,
    ) -> PyResult<()> {
        let (t, o) = (slice(&times, "times")?, rows_mut::<3>(&mut out, "out")?);
        let (f, m) = (frame(frame_)?, mode(extrapolate)?);
        py.detach(|| self.inner.eval_angular_velocity(t, o, f, m))
            .py()
    }
}

/// scipy's `RotationSpline`, the engine object.
#[pyclass(module = "marey._marey", frozen)]
struct RotationSplineCore {
    inner: RotationSpline,
}

#[pymethods]
impl RotationSplineCore {
    #[new]
    fn new(times: PyReadonlyArray1<'_, f64>, quats: PyReadonlyArray2<'_, f64>) -> PyResult<Self> {
        let (t, q) = (slice(&times, "times")?, rows::<4>(&quats, "quat")?);
        let inner = RotationSpline::new(t, q).py()?;
        Ok(Self { inner })
    }

    /// Rotations at `times` into `out` (N, 4).
    fn eval(
        &self,
        py: Python<'_>,
        times: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray2<'_, f64>,
        extrapolate: &str,
    ) -> PyResult<()> {
        let (t, o, m) = (
            slice(&times, "times")?,
            rows_mut::<4>(&mut out, "out")?,
            mode(extrapolate)?,
        );
        py.detach(|| self.inner.eval(t, o, m)).py()
    }

    /// Angular rate (`order` 1, rad/s) or acceleration (`order` 2, rad/s²) into `out` (N, 3).
    fn eval_derivative(
        &self,
        py: Python<'_>,
        times: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray2<'_, f64>,
        order: u8,
        frame_: &str,
        extrapolate: &str,
    ) -> PyResult<()> {
        let (t, o) = (slice(&times, "times")?, rows_mut::<3>(&mut out, "out")?);
        let (f, m) = (frame(frame_)?, mode(extrapolate)?);
        match order {
            1 => py.detach(|| self.inner.eval_rate(t, o, f, m)).py(),
            2 => py.detach(|| self.inner.eval_acceleration(t, o, f, m)).py(),
            _ => Err(PyValueError::new_err("`order` must be 1 or 2.")),
        }
    }

    /// Number of solves the angular-rate iteration took.
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations()
    }
}

/// Shoemake's squad over uneven times, the engine object.
#[pyclass(module = "marey._marey", frozen)]
struct SquadCore {
    inner: Squad,
}

#[pymethods]
impl SquadCore {
    #[new]
    fn new(times: PyReadonlyArray1<'_, f64>, quats: PyReadonlyArray2<'_, f64>) -> PyResult<Self> {
        let (t, q) = (slice(&times, "times")?, rows::<4>(&quats, "quat")?);
        let inner = Squad::new(t, q).py()?;
        Ok(Self { inner })
    }

    /// Rotations at `times` into `out` (N, 4).
    fn eval(
        &self,
        py: Python<'_>,
        times: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray2<'_, f64>,
        extrapolate: &str,
    ) -> PyResult<()> {
        let (t, o, m) = (
            slice(&times, "times")?,
            rows_mut::<4>(&mut out, "out")?,
            mode(extrapolate)?,
        );
        py.detach(|| self.inner.eval(t, o, m)).py()
    }

    /// Angular velocities (rad/s) at `times` into `out` (N, 3).
    fn eval_angular_velocity(
        &self,
        py: Python<'_>,
        times: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray2<'_, f64>,
        frame_: &str,
        extrapolate: &str,
    ) -> PyResult<()> {
        let (t, o) = (slice(&times, "times")?, rows_mut::<3>(&mut out, "out")?);
        let (f, m) = (frame(frame_)?, mode(extrapolate)?);
        py.detach(|| self.inner.eval_angular_velocity(t, o, f, m))
            .py()
    }
}

/// Interpolates between two rotations by `method` ('lerp', 'nlerp', 'slerp', 'slerp_world',
/// 'matrix', 'euler:<seq>') at the parameters `a`, into `out` (N, 4) and, when given, the
/// world-frame angular velocity per unit parameter into `omega` (N, 3).
#[pyfunction]
#[pyo3(signature = (method, q0, q1, a, out, omega=None, long=false))]
#[allow(clippy::too_many_arguments)]
fn interpolate_pair(
    py: Python<'_>,
    method: &str,
    q0: PyReadonlyArray1<'_, f64>,
    q1: PyReadonlyArray1<'_, f64>,
    a: PyReadonlyArray1<'_, f64>,
    mut out: PyReadwriteArray2<'_, f64>,
    omega: Option<PyReadwriteArray2<'_, f64>>,
    long: bool,
) -> PyResult<()> {
    let method = interp::Method::parse(method).py()?;
    let quat = |x: &PyReadonlyArray1<'_, f64>, what: &str| -> PyResult<[f64; 4]> {
        let s = slice(x, what)?;
        <[f64; 4]>::try_from(s).map_err(|_| {
            PyValueError::new_err(format!(
                "Expected `{what}` to have shape (4,), got ({},).",
                s.len()
            ))
        })
    };
    let (q0, q1) = (quat(&q0, "q0")?, quat(&q1, "q1")?);
    let a = slice(&a, "t")?;
    let out = rows_mut::<4>(&mut out, "out")?;
    let path = if long { Path::Long } else { Path::Shortest };
    match omega {
        None => py
            .detach(|| interp::interpolate_pair(method, path, q0, q1, a, out, None))
            .py(),
        Some(mut w) => {
            let w = rows_mut::<3>(&mut w, "omega")?;
            py.detach(|| interp::interpolate_pair(method, path, q0, q1, a, out, Some(w)))
                .py()
        }
    }
}

/// Adds the interpolation classes and functions to `marey._marey`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<SlerpCore>()?;
    m.add_class::<RotationSplineCore>()?;
    m.add_class::<SquadCore>()?;
    m.add_function(wrap_pyfunction!(interpolate_pair, m)?)?;
    Ok(())
}
