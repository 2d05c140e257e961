//! Editable clips: [`RawClip`] holds sparse tracks addressed by raw joint index, as a glTF
//! animation's channels are; [`Clip::from_raw`](super::Clip::from_raw) validates it (the rules
//! are in [`clip`](super::clip)).

use super::super::prelude::*;

/// How a track interpolates between its keys, with glTF 2.0's semantics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// The value of the last key at or before the time (constant until the next key).
    Step,
    /// Linear between keys; for rotations glTF's slerp (the short arc, by the sign of the dot).
    #[default]
    Linear,
    /// Cubic Hermite with the in- and out-tangents stored beside each value, scaled by the key
    /// interval; rotations are normalised after interpolation.
    CubicSpline,
}

impl Interpolation {
    /// Values stored per key: 3 for [`CubicSpline`](Self::CubicSpline), 1 otherwise.
    #[must_use]
    pub fn values_per_key(self) -> usize {
        match self {
            Interpolation::CubicSpline => 3,
            _ => 1,
        }
    }

    /// The fewest keys a track needs: 2 for [`CubicSpline`](Self::CubicSpline), 1 otherwise.
    #[must_use]
    pub fn min_keys(self) -> usize {
        match self {
            Interpolation::CubicSpline => 2,
            _ => 1,
        }
    }
}

/// One editable animation channel: key times (seconds) and values for one joint's translation,
/// rotation or scale. For [`Interpolation::CubicSpline`] `values` holds three items per key,
/// `[in-tangent, value, out-tangent]`, as glTF stores them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawTrack<T> {
    /// The raw joint index (index in [`RawSkeleton::joints`](super::RawSkeleton::joints), e.g.
    /// the glTF node index) the track animates.
    pub joint: usize,
    /// How to interpolate.
    pub interpolation: Interpolation,
    /// Key times in seconds, strictly increasing.
    pub times: Vec<Real>,
    /// Key values (1 or 3 per key, see the type's doc).
    pub values: Vec<T>,
}

/// An editable morph-target weights channel: `count` weights per key (`3 * count` for
/// CUBICSPLINE: `count` in-tangents, `count` values, `count` out-tangents, glTF's layout).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawMorphTrack {
    /// The node the weights belong to (a raw index, e.g. the glTF node with the mesh); not mapped.
    pub node: usize,
    /// How to interpolate.
    pub interpolation: Interpolation,
    /// Key times in seconds, strictly increasing.
    pub times: Vec<Real>,
    /// Weights per key (the number of morph targets), at least 1.
    pub count: usize,
    /// The weights, key after key, `count` (or `3 * count`) per key.
    pub values: Vec<Real>,
}

/// An editable clip: a name and sparse tracks. Each joint has at most one track per channel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawClip {
    /// The clip's name (may be empty).
    pub name: String,
    /// Translation tracks.
    pub translations: Vec<RawTrack<Vec3>>,
    /// Rotation tracks (quaternions `(x, y, z, w)`).
    pub rotations: Vec<RawTrack<Quat>>,
    /// Scale tracks.
    pub scales: Vec<RawTrack<Vec3>>,
    /// Morph-target weight tracks.
    pub weights: Vec<RawMorphTrack>,
}
