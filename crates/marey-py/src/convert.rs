//! numpy <-> slice conversion and the mapping of `marey::Error` to Python exceptions.

use numpy::{PyReadonlyArray2, PyReadwriteArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;

/// Maps a `marey::Error` to the Python exception scipy would raise: `ValueError` for bad values
/// and shapes, `TypeError` for wrong kinds of argument, `OSError` for files.
pub fn to_py_err(e: marey::Error) -> PyErr {
    use marey::Error as E;
    match e {
        E::NonFinite { .. }
        | E::Degenerate { .. }
        | E::Length { .. }
        | E::TooFewKeys { .. }
        | E::NotIncreasing { .. }
        | E::UnknownSequence { .. }
        | E::InvalidArgument { .. } => PyValueError::new_err(e.to_string()),
        #[allow(unreachable_patterns)]
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// `result.py()?` turns a `marey::Result` into a `PyResult`.
pub trait IntoPy<T> {
    /// Converts the error with [`to_py_err`].
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for marey::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py_err)
    }
}

#[allow(dead_code)]
pub fn os_error(msg: String) -> PyErr {
    PyOSError::new_err(msg)
}

/// Views a C-contiguous `(N, K)` float64 array as `N` rows of `K`.
pub fn rows<'a, const K: usize>(
    a: &'a PyReadonlyArray2<'_, f64>,
    what: &str,
) -> PyResult<&'a [[f64; K]]> {
    let shape = a.shape();
    if shape[1] != K {
        return Err(PyValueError::new_err(format!(
            "Expected `{what}` to have shape (..., {K}), got {shape:?}."
        )));
    }
    let flat = a
        .as_slice()
        .map_err(|_| PyTypeError::new_err(format!("`{what}` must be C-contiguous")))?;
    Ok(flat.as_chunks::<K>().0)
}

/// Views a C-contiguous writable `(N, K)` float64 array as `N` rows of `K`.
pub fn rows_mut<'a, const K: usize>(
    a: &'a mut PyReadwriteArray2<'_, f64>,
    what: &str,
) -> PyResult<&'a mut [[f64; K]]> {
    let shape = a.shape().to_vec();
    if shape[1] != K {
        return Err(PyValueError::new_err(format!(
            "Expected `{what}` to have shape (..., {K}), got {shape:?}."
        )));
    }
    let flat = a
        .as_slice_mut()
        .map_err(|_| PyTypeError::new_err(format!("`{what}` must be C-contiguous")))?;
    Ok(flat.as_chunks_mut::<K>().0)
}
