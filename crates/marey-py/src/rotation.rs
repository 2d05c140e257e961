//! Bindings: the rotation batch kernels behind `marey.Rotation` (`python/marey/_rotation.py`).
//!
//! Each function takes C-contiguous float64 `(N, K)` arrays (the Python layer guarantees the
//! layout and shapes the batch), writes into caller-preallocated outputs, and releases the GIL
//! around the kernel. Quaternions are `(x, y, z, w)`, matrices row-major `(N, 9)`, angles radians.
//! Errors of the engine (non-finite or zero input, with the row index; lengths) become
//! `ValueError`.

use marey::f64::euler::EulerSequence;
use marey::f64::{align, batch, mean};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray1, PyReadwriteArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::{rows, rows_mut, IntoPy};

fn sequence(seq: &str) -> PyResult<EulerSequence> {
    EulerSequence::parse(seq).py()
}

fn slice1<'a>(a: &'a PyReadonlyArray1<'_, f64>, what: &str) -> PyResult<&'a [f64]> {
    a.as_slice()
        .map_err(|_| PyTypeError::new_err(format!("`{what}` must be C-contiguous")))
}

/// Splits `n` rows into `groups` equal runs; the run length, or a `ValueError`.
fn run_length(n: usize, groups: usize, what: &str) -> PyResult<usize> {
    if groups == 0 || !n.is_multiple_of(groups) {
        return Err(PyValueError::new_err(format!(
            "expected the {n} rows of `{what}` to split into {groups} equal sequences"
        )));
    }
    Ok(n / groups)
}

/// Normalises each quaternion row of `q` in place.
#[pyfunction]
fn normalize_quats(py: Python<'_>, mut q: PyReadwriteArray2<'_, f64>) -> PyResult<()> {
    let q = rows_mut::<4>(&mut q, "quat")?;
    py.detach(|| batch::normalize_quats(q)).py()
}

/// Replaces each quaternion row of `q` by scipy's canonical form (w >= 0, ties by x, y, z).
#[pyfunction]
fn canonicalize_quats(py: Python<'_>, mut q: PyReadwriteArray2<'_, f64>) -> PyResult<()> {
    let q = rows_mut::<4>(&mut q, "quat")?;
    py.detach(|| batch::canonicalize_quats(q));
    Ok(())
}

/// Flips quaternion signs so that consecutive rows have a non-negative dot product, within
/// each of `sequences` equal consecutive runs of rows.
#[pyfunction]
fn make_hemisphere_continuous(
    py: Python<'_>,
    mut q: PyReadwriteArray2<'_, f64>,
    sequences: usize,
) -> PyResult<()> {
    let q = rows_mut::<4>(&mut q, "quat")?;
    if q.is_empty() {
        return Ok(());
    }
    let len = run_length(q.len(), sequences, "quat")?;
    py.detach(|| {
        q.chunks_exact_mut(len)
            .for_each(batch::make_hemisphere_continuous)
    });
    Ok(())
}

/// Quaternions from Euler angles (radians) of the 3-axis sequence `seq`.
#[pyfunction]
fn quats_from_euler(
    py: Python<'_>,
    seq: &str,
    angles: PyReadonlyArray2<'_, f64>,
    mut out: PyReadwriteArray2<'_, f64>,
) -> PyResult<()> {
    let seq = sequence(seq)?;
    let angles = rows::<3>(&angles, "angles")?;
    let out = rows_mut::<4>(&mut out, "out")?;
    py.detach(|| batch::quats_from_euler(seq, angles, out)).py()
}

/// Euler angles (radians, scipy's conventions) of quaternions; `gimbal[i]` is set to whether
/// row i is at gimbal lock.
#[pyfunction]
#[pyo3(signature = (seq, q, out, gimbal=None))]
fn quats_to_euler(
    py: Python<'_>,
    seq: &str,
    q: PyReadonlyArray2<'_, f64>,
    mut out: PyReadwriteArray2<'_, f64>,
    gimbal: Option<PyReadwriteArray1<'_, bool>>,
) -> PyResult<()> {
    let seq = sequence(seq)?;
    let q = rows::<4>(&q, "quat")?;
    let out = rows_mut::<3>(&mut out, "out")?;
    match gimbal {
        None => py.detach(|| batch::quats_to_euler(seq, q, out, None)).py(),
        Some(mut g) => {
            let g = g
                .as_slice_mut()
                .map_err(|_| PyTypeError::new_err("`gimbal` must be C-contiguous"))?;
            py.detach(|| batch::quats_to_euler(seq, q, out, Some(g)))
                .py()
        }
    }
}

/// Makes Euler angle rows continuous (no 2-pi jumps; second solution where closer) within each
/// of `sequences` equal consecutive runs of rows, in place.
#[pyfunction]
fn euler_make_continuous(
    py: Python<'_>,
    seq: &str,
    mut angles: PyReadwriteArray2<'_, f64>,
    sequences: usize,
) -> PyResult<()> {
    let seq = sequence(seq)?;
    let angles = rows_mut::<3>(&mut angles, "angles")?;
    if angles.is_empty() {
        return Ok(());
    }
    let len = run_length(angles.len(), sequences, "angles")?;
    py.detach(|| {
        angles
            .chunks_exact_mut(len)
            .for_each(|run| marey::f64::euler::euler_make_continuous(seq, run))
    });
    Ok(())
}

/// Quaternions from row-major 3x3 matrices `(N, 9)`; the nearest rotation unless
/// `assume_valid`.
#[pyfunction]
fn quats_from_matrices(
    py: Python<'_>,
    m: PyReadonlyArray2<'_, f64>,
    mut out: PyReadwriteArray2<'_, f64>,
    assume_valid: bool,
) -> PyResult<()> {
    let m = rows::<9>(&m, "matrix")?;
    let out = rows_mut::<4>(&mut out, "out")?;
    py.detach(|| batch::quats_from_matrices(m, out, assume_valid))
        .py()
}

macro_rules! convert_fn {
    ($(#[$doc:meta])* $name:ident, $kin:literal, $what:literal, $kout:literal) => {
        $(#[$doc])*
        #[pyfunction]
        fn $name(
            py: Python<'_>,
            x: PyReadonlyArray2<'_, f64>,
            mut out: PyReadwriteArray2<'_, f64>,
        ) -> PyResult<()> {
            let x = rows::<$kin>(&x, $what)?;
            let out = rows_mut::<$kout>(&mut out, "out")?;
            py.detach(|| batch::$name(x, out)).py()
        }
    };
}

convert_fn!(
    /// Row-major rotation matrices `(N, 9)` of unit quaternions.
    quats_to_matrices, 4, "quat", 9
);
convert_fn!(
    /// Quaternions of rotation vectors (axis times angle in radians).
    quats_from_rotvecs, 3, "rotvec", 4
);
convert_fn!(
    /// Rotation vectors (angle in [0, pi]) of unit quaternions.
    quats_to_rotvecs, 4, "quat", 3
);
convert_fn!(
    /// Quaternions of modified Rodrigues parameters.
    quats_from_mrps, 3, "mrp", 4
);
convert_fn!(
    /// Modified Rodrigues parameters (norm <= 1) of unit quaternions.
    quats_to_mrps, 4, "quat", 3
);

/// `out = a * b` row by row (apply `b` first); a length-1 input broadcasts.
#[pyfunction]
fn compose_quats(
    py: Python<'_>,
    a: PyReadonlyArray2<'_, f64>,
    b: PyReadonlyArray2<'_, f64>,
    mut out: PyReadwriteArray2<'_, f64>,
) -> PyResult<()> {
    let a = rows::<4>(&a, "quat")?;
    let b = rows::<4>(&b, "quat")?;
    let out = rows_mut::<4>(&mut out, "out")?;
    py.detach(|| batch::compose_quats(a, b, out)).py()
}

/// Rotates vectors by unit quaternions (by their inverses if `inverse`); a length-1 input
/// broadcasts.
#[pyfunction]
fn rotate_vectors(
    py: Python<'_>,
    q: PyReadonlyArray2<'_, f64>,
    v: PyReadonlyArray2<'_, f64>,
    mut out: PyReadwriteArray2<'_, f64>,
    inverse: bool,
) -> PyResult<()> {
    let q = rows::<4>(&q, "quat")?;
    let v = rows::<3>(&v, "vectors")?;
    let out = rows_mut::<3>(&mut out, "out")?;
    py.detach(|| batch::rotate_vectors(q, v, out, inverse)).py()
}

/// Rotation angles in [0, pi] of unit quaternions.
#[pyfunction]
fn magnitudes(
    py: Python<'_>,
    q: PyReadonlyArray2<'_, f64>,
    mut out: PyReadwriteArray1<'_, f64>,
) -> PyResult<()> {
    let q = rows::<4>(&q, "quat")?;
    let out = out
        .as_slice_mut()
        .map_err(|_| PyTypeError::new_err("`out` must be C-contiguous"))?;
    py.detach(|| batch::magnitudes(q, out)).py()
}

/// Unit quaternions raised to the real power `n` (angle scaled by `n`), as scipy's `__pow__`.
#[pyfunction]
fn pow_quats(
    py: Python<'_>,
    q: PyReadonlyArray2<'_, f64>,
    n: f64,
    mut out: PyReadwriteArray2<'_, f64>,
) -> PyResult<()> {
    let q = rows::<4>(&q, "quat")?;
    let out = rows_mut::<4>(&mut out, "out")?;
    py.detach(|| batch::pow_quats(q, n, out)).py()
}

/// Weighted chordal L2 means: the `N` rows of `q` (and of `weights`) form `out.len()` equal
/// consecutive groups, each averaged into one row of `out`.
#[pyfunction]
#[pyo3(signature = (q, weights, out))]
fn mean_quats(
    py: Python<'_>,
    q: PyReadonlyArray2<'_, f64>,
    weights: Option<PyReadonlyArray1<'_, f64>>,
    mut out: PyReadwriteArray2<'_, f64>,
) -> PyResult<()> {
    let q = rows::<4>(&q, "quat")?;
    let w = match &weights {
        Some(w) => Some(slice1(w, "weights")?),
        None => None,
    };
    let out = rows_mut::<4>(&mut out, "out")?;
    if out.is_empty() {
        return Ok(());
    }
    if let Some(w) = w {
        if w.len() != q.len() {
            return Err(PyValueError::new_err(format!(
                "Expected `weights` to have {} values, got {}.",
                q.len(),
                w.len()
            )));
        }
    }
    let len = run_length(q.len(), out.len(), "quat")?;
    py.detach(|| {
        for (g, o) in out.iter_mut().enumerate() {
            let span = g * len..(g + 1) * len;
            *o = mean::mean_quats(&q[span.clone()], w.map(|w| &w[span]))?;
        }
        Ok(())
    })
    .py()
}

/// `align_vectors`' result: the quaternion `(4,)`, the rssd, the row-major sensitivity `(9,)`.
type Aligned<'py> = (Bound<'py, PyArray1<f64>>, f64, Bound<'py, PyArray1<f64>>);

/// The rotation best aligning vectors `b` to `a` (Kabsch; scipy's semantics, infinite weight =
/// primary pair): `(quat (4,), rssd, sensitivity (9,) row-major)`.
#[pyfunction]
#[pyo3(signature = (a, b, weights))]
fn align_vectors<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Aligned<'py>> {
    let a = rows::<3>(&a, "a")?;
    let b = rows::<3>(&b, "b")?;
    let w = match &weights {
        Some(w) => Some(slice1(w, "weights")?),
        None => None,
    };
    let res = py.detach(|| align::align_vectors(a, b, w)).py()?;
    Ok((
        PyArray1::from_slice(py, &res.quat),
        res.rssd,
        PyArray1::from_slice(py, &res.sensitivity),
    ))
}

/// Adds the rotation kernels to `marey._marey`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(normalize_quats, m)?)?;
    m.add_function(wrap_pyfunction!(canonicalize_quats, m)?)?;
    m.add_function(wrap_pyfunction!(make_hemisphere_continuous, m)?)?;
    m.add_function(wrap_pyfunction!(quats_from_euler, m)?)?;
    m.add_function(wrap_pyfunction!(quats_to_euler, m)?)?;
    m.add_function(wrap_pyfunction!(euler_make_continuous, m)?)?;
    m.add_function(wrap_pyfunction!(quats_from_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(quats_to_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(quats_from_rotvecs, m)?)?;
    m.add_function(wrap_pyfunction!(quats_to_rotvecs, m)?)?;
    m.add_function(wrap_pyfunction!(quats_from_mrps, m)?)?;
    m.add_function(wrap_pyfunction!(quats_to_mrps, m)?)?;
    m.add_function(wrap_pyfunction!(compose_quats, m)?)?;
    m.add_function(wrap_pyfunction!(rotate_vectors, m)?)?;
    m.add_function(wrap_pyfunction!(magnitudes, m)?)?;
    m.add_function(wrap_pyfunction!(pow_quats, m)?)?;
    m.add_function(wrap_pyfunction!(mean_quats, m)?)?;
    m.add_function(wrap_pyfunction!(align_vectors, m)?)?;
    Ok(())
}
