//! [`Warning`]: something a builder repaired in the data it was given, reported instead of printed.

use core::fmt;

/// Something a builder accepted and repaired, returned to the caller (never printed) so that
/// importers can show it to the user.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// A quaternion whose norm differed from 1 by more than [`UNIT_TOLERANCE`](super::UNIT_TOLERANCE);
    /// it was normalised.
    NonUnitQuat {
        /// What it was: `"rest rotation"` or `"rotation key"`.
        what: &'static str,
        /// The raw joint index (the index in [`RawSkeleton::joints`](super::RawSkeleton::joints),
        /// e.g. the glTF node index).
        joint: usize,
        /// The key index within its track (the 3 values of a CUBICSPLINE key are `3k`, `3k+1`,
        /// `3k+2`: in-tangent, value, out-tangent; only values are normalised and reported); 0 for
        /// a rest rotation.
        key: usize,
        /// The norm found.
        norm: f64,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::NonUnitQuat {
                what,
                joint,
                key,
                norm,
            } => write!(
                f,
                "{what} of joint {joint}, key {key}, has norm {norm} (expected 1); normalised"
            ),
        }
    }
}
