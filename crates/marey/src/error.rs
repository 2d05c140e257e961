//! The one error type of the engine.
//!
//! Every fallible function returns [`Result`]. Each variant names *what* was wrong (the argument or
//! item, by a short static name such as `"quat"` or `"times"`), *where* (the index of the offending
//! item in a batch, when there is one), what was found and what was expected. Values are stored as
//! `f64` whatever precision the computation ran in, so that one error type serves `marey::f32` and
//! `marey::f64`.

use core::fmt;

/// `Result<T, marey::Error>`.
pub type Result<T> = core::result::Result<T, Error>;

/// Everything that can go wrong in marey's engine.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A number that must be finite was NaN or infinite.
    NonFinite {
        /// The argument, e.g. `"angles"`.
        what: &'static str,
        /// Index of the offending item (the flat index of a batch, 0 for a single value).
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A quaternion, vector or matrix that must be non-degenerate has (near) zero norm, or a
    /// matrix whose determinant must be positive is not.
    Degenerate {
        /// The argument, e.g. `"quat"`.
        what: &'static str,
        /// Index of the offending item.
        index: usize,
        /// What was wrong, e.g. `"zero norm"` or `"non-positive determinant -1"`.
        detail: String,
    },
    /// Two lengths or shapes that must agree do not.
    Length {
        /// The argument, e.g. `"out"`.
        what: &'static str,
        /// What was expected, in words, e.g. `"1 or 5"`.
        expected: String,
        /// The length found.
        found: usize,
    },
    /// Fewer keys (or items) than the operation needs.
    TooFewKeys {
        /// The argument, e.g. `"times"`.
        what: &'static str,
        /// The minimum number needed.
        needed: usize,
        /// The number given.
        found: usize,
    },
    /// Key times (or knots) must strictly increase, and do not at `index`.
    NotIncreasing {
        /// The argument, e.g. `"times"`.
        what: &'static str,
        /// Index of the first key that is not greater than its predecessor.
        index: usize,
        /// The predecessor's value.
        previous: f64,
        /// The offending value.
        value: f64,
    },
    /// An Euler sequence string that is not one of the 24 accepted forms.
    UnknownSequence {
        /// The string given.
        found: String,
    },
    /// Any other argument outside its accepted range.
    InvalidArgument {
        /// The argument.
        what: &'static str,
        /// What was expected and what came.
        message: String,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite { what, index, value } => {
                write!(f, "`{what}` must be finite, found {value} at index {index}")
            }
            Error::Degenerate { what, index, detail } => {
                write!(f, "`{what}` at index {index} is degenerate: {detail}")
            }
            Error::Length { what, expected, found } => {
                write!(f, "expected `{what}` to have length {expected}, got {found}")
            }
            Error::TooFewKeys { what, needed, found } => {
                write!(f, "`{what}` needs at least {needed} keys, got {found}")
            }
            Error::NotIncreasing { what, index, previous, value } => write!(
                f,
                "`{what}` must be strictly increasing, but item {index} is {value} after {previous}"
            ),
            Error::UnknownSequence { found } => write!(
                f,
                "expected an Euler sequence of 3 axes from 'x', 'y', 'z', all upper case \
                 (intrinsic) or all lower case (extrinsic), with no axis twice in a row; got {found:?}"
            ),
            Error::InvalidArgument { what, message } => write!(f, "invalid `{what}`: {message}"),
        }
    }
}

impl std::error::Error for Error {}

/// Checks that every value is finite; reports the first that is not, with its flat index.
pub(crate) fn check_finite<T: Copy + Into<f64>>(what: &'static str, values: &[T]) -> Result<()> {
    match values.iter().position(|v| !(*v).into().is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            what,
            index,
            value: values[index].into(),
        }),
    }
}

/// Checks that `found` equals `expected` or, where `broadcast` is true, 1.
pub(crate) fn check_len(
    what: &'static str,
    found: usize,
    expected: usize,
    broadcast: bool,
) -> Result<()> {
    if found == expected || (broadcast && found == 1) {
        Ok(())
    } else if broadcast {
        Err(Error::Length {
            what,
            expected: format!("1 or {expected}"),
            found,
        })
    } else {
        Err(Error::Length {
            what,
            expected: expected.to_string(),
            found,
        })
    }
}

/// Checks that every component of every row is finite; reports the first bad row's index.
pub(crate) fn check_finite_rows<T: Copy + Into<f64>, const N: usize>(
    what: &'static str,
    rows: &[[T; N]],
) -> Result<()> {
    for (index, row) in rows.iter().enumerate() {
        if let Some(v) = row.iter().find(|v| !(**v).into().is_finite()) {
            return Err(Error::NonFinite {
                what,
                index,
                value: (*v).into(),
            });
        }
    }
    Ok(())
}
