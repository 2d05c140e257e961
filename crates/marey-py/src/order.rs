//! The one public joint order of the Python face: the file's (glTF node index, BVH joint order,
//! the order given to `skeleton_from_parents`), the order the command line's `#N` uses too. The
//! engine keeps its runtime (depth-first) order inside; the bindings convert at the seam, with
//! runtime joint `i` being file joint `raw[i]` (`Skeleton::raw_order`, a permutation). Batch code
//! reads file rows at `frame * J + raw[i]` ([`permutation`]) and writes file row `k` from runtime
//! joint `src[k]` ([`sources`]), in row order, gathering from a frame's values while they are
//! in cache: nothing beside the work; small arrays go through [`to_file_order`].
//!
//! For joint names marey-io's rule applies (`marey_io::scene::find_joint`): `#N` is node N, a
//! name that several nodes share picks the one skin joint among them, else it is refused with
//! its candidates.

use marey::f64::anim::Skeleton;
use pyo3::exceptions::{PyIndexError, PyKeyError, PyValueError};
use pyo3::prelude::*;

use marey_io::scene::FindJointError;

/// Runtime-ordered values in file order (`out[raw[i]] = runtime[i]`).
pub(crate) fn to_file_order<T: Clone>(sk: &Skeleton, runtime: &[T]) -> Vec<T> {
    let raw = sk.raw_order();
    let mut out = runtime.to_vec();
    for (v, &k) in runtime.iter().zip(raw) {
        out[k] = v.clone();
    }
    out
}

/// The file index of runtime joint `j`, as Python's int64.
pub(crate) fn file_index(sk: &Skeleton, j: usize) -> i64 {
    sk.raw_index(j) as i64
}

/// The runtime joint of file joint `joint`, or an `IndexError` naming `what`.
pub(crate) fn runtime_index(sk: &Skeleton, joint: usize, what: &str) -> PyResult<usize> {
    sk.from_raw_index(joint).ok_or_else(|| {
        PyIndexError::new_err(format!(
            "`{what}`: joint index {joint} out of range for {} joints",
            sk.num_joints()
        ))
    })
}

/// A failed joint look-up as Python's exception: `IndexError` for `#N` out of range,
/// `KeyError` for a name no node has, `ValueError` for an ambiguous one; the message is the
/// command line's, after the file when there is one.
pub(crate) fn find_err(file: Option<&str>, e: &FindJointError) -> PyErr {
    let msg = match file {
        Some(f) => format!("{f}: {e}"),
        None => e.to_string(),
    };
    match e {
        FindJointError::OutOfRange { .. } => PyIndexError::new_err(msg),
        FindJointError::NotFound { .. } => PyKeyError::new_err(msg),
        FindJointError::Ambiguous { .. } => PyValueError::new_err(msg),
    }
}

/// The skeleton's raw order (runtime joint `i` is file joint `raw[i]`), or `None` where it is
/// the identity (a BVH file, or any file that lists its nodes depth-first): the batch loops
/// then index their rows directly, without the per-joint lookup. For reading file-ordered rows.
pub(crate) fn permutation(sk: &Skeleton) -> Option<&[usize]> {
    let raw = sk.raw_order();
    (!raw.iter().enumerate().all(|(i, &r)| i == r)).then_some(raw)
}

/// The inverse: file row `k` holds runtime joint `src[k]`; `None` for the identity. For
/// writing file-ordered rows one after the other (in order, so that streamed stores fill whole
/// cache lines), gathering from a frame's runtime-ordered values, which are in cache.
pub(crate) fn sources(sk: &Skeleton) -> Option<Vec<usize>> {
    let raw = permutation(sk)?;
    let mut src = vec![0; raw.len()];
    for (i, &k) in raw.iter().enumerate() {
        src[k] = i;
    }
    Some(src)
}
