//! Clips in two tiers: the editable [`RawClip`] (sparse tracks addressed by raw joint index, as a
//! glTF animation's channels are) and the validated runtime [`Clip`] (one optional track per
//! runtime joint and channel, ready for [`sample`](super::sample)).
//!
//! Key rules (glTF 2.0 §3.11): times finite and strictly increasing; `LINEAR` and `STEP` tracks
//! have one value per key (at least 1 key), `CUBICSPLINE` tracks three per key (in-tangent,
//! value, out-tangent) and at least 2 keys; values finite; rotation values non-zero. Rotation
//! values (not tangents) are normalised by the builder (those unit to rounding, within `8 ε`, are
//! kept bit for bit), and any whose norm was off by more than [`UNIT_TOLERANCE`] is reported as a
//! [`Warning`]. Times may be negative or start after 0 (glTF
//! asks for `t0 >= 0`; nothing here needs it).

use super::super::prelude::*;
use super::plan::{is_constant, Plan};
use super::{Interpolation, RawClip, RawTrack, Skeleton, Warning, UNIT_TOLERANCE};

/// A validated track of one channel of one joint. Read-only; see the module doc for its rules.
#[derive(Clone, Debug, PartialEq)]
pub struct Track<T> {
    pub(super) interpolation: Interpolation,
    pub(super) times: Vec<Real>,
    pub(super) values: Vec<T>,
    /// Whether every sample is the first key's value (see [`plan`](super::plan)).
    pub(super) constant: bool,
}

impl<T: Copy> Track<T> {
    /// How the track interpolates.
    #[must_use]
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
    /// Key times in seconds.
    #[must_use]
    pub fn times(&self) -> &[Real] {
        &self.times
    }
    /// Values as stored (3 per key for CUBICSPLINE: in-tangent, value, out-tangent).
    #[must_use]
    pub fn values(&self) -> &[T] {
        &self.values
    }
    /// The value of key `k` (the middle item of a CUBICSPLINE triplet).
    ///
    /// # Panics
    /// If `k` is out of range.
    #[must_use]
    pub fn key_value(&self, k: usize) -> T {
        self.values
            [k * self.interpolation.values_per_key() + (self.interpolation.values_per_key() / 2)]
    }
}

/// A validated morph-target weights track.
#[derive(Clone, Debug, PartialEq)]
pub struct MorphTrack {
    /// The raw node index the weights belong to.
    pub node: usize,
    pub(super) interpolation: Interpolation,
    pub(super) times: Vec<Real>,
    pub(super) count: usize,
    pub(super) values: Vec<Real>,
}

impl MorphTrack {
    /// How the track interpolates.
    #[must_use]
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
    /// Key times in seconds.
    #[must_use]
    pub fn times(&self) -> &[Real] {
        &self.times
    }
    /// Weights per key.
    #[must_use]
    pub fn count(&self) -> usize {
        self.count
    }
    /// The weights as stored.
    #[must_use]
    pub fn values(&self) -> &[Real] {
        &self.values
    }
}

/// The runtime clip for one [`Skeleton`]: per runtime joint an optional translation, rotation and
/// scale track (a joint without one keeps its rest value when sampled), plus morph tracks.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    pub(super) name: String,
    pub(super) duration: Real,
    pub(super) start: Real,
    pub(super) translations: Vec<Option<Track<Vec3>>>,
    pub(super) rotations: Vec<Option<Track<Quat>>>,
    pub(super) scales: Vec<Option<Track<Vec3>>>,
    pub(super) weights: Vec<MorphTrack>,
    /// The sampling layout, derived from the tracks.
    pub(super) plan: Plan,
}

fn check_times(
    what: &'static str,
    times: &[Real],
    interp: Interpolation,
    n_values: usize,
    per: usize,
) -> Result<()> {
    check_finite(what, times)?;
    if times.len() < interp.min_keys() {
        return Err(Error::TooFewKeys {
            what,
            needed: interp.min_keys(),
            found: times.len(),
        });
    }
    if let Some(i) = (1..times.len()).find(|&i| times[i] <= times[i - 1]) {
        return Err(Error::NotIncreasing {
            what,
            index: i,
            previous: wide(times[i - 1]),
            value: wide(times[i]),
        });
    }
    let expected = times.len() * interp.values_per_key() * per;
    if n_values != expected {
        return Err(Error::Length {
            what: "values",
            expected: format!("{expected} ({} keys, {:?})", times.len(), interp),
            found: n_values,
        });
    }
    Ok(())
}

fn joint_of(
    skeleton: &Skeleton,
    raw: usize,
    seen: &mut [bool],
    what: &'static str,
) -> Result<usize> {
    let j = skeleton
        .from_raw_index(raw)
        .ok_or_else(|| Error::InvalidArgument {
            what,
            message: format!(
                "track targets joint {raw}, but the skeleton has {} joints",
                skeleton.num_joints()
            ),
        })?;
    if std::mem::replace(&mut seen[j], true) {
        return Err(Error::InvalidArgument {
            what,
            message: format!("joint {raw} has two tracks"),
        });
    }
    Ok(j)
}

fn build_vec3(
    raw: Vec<RawTrack<Vec3>>,
    skeleton: &Skeleton,
    what: &'static str,
) -> Result<Vec<Option<Track<Vec3>>>> {
    let mut out = vec![None; skeleton.num_joints()];
    let mut seen = vec![false; skeleton.num_joints()];
    for tr in raw {
        let j = joint_of(skeleton, tr.joint, &mut seen, what)?;
        check_times("times", &tr.times, tr.interpolation, tr.values.len(), 1)?;
        for (k, v) in tr.values.iter().enumerate() {
            check_finite(what, &v.to_array()).map_err(|e| with_index(e, k))?;
        }
        let mut track = Track {
            interpolation: tr.interpolation,
            times: tr.times,
            values: tr.values,
            constant: false,
        };
        track.constant = is_constant(&track, Vec3::ZERO);
        out[j] = Some(track);
    }
    Ok(out)
}

fn with_index(e: Error, index: usize) -> Error {
    match e {
        Error::NonFinite { what, value, .. } => Error::NonFinite { what, index, value },
        other => other,
    }
}

/// `q / norm`, except that a quaternion already unit to rounding (within `8 ε`) is kept bit for
/// bit, so that sampling at a key's time returns the file's value as is.
pub(super) fn normalized(q: Quat, norm: Real) -> Quat {
    if (norm - 1.0).abs() <= 8.0 * Real::EPSILON {
        q
    } else {
        q / norm
    }
}

fn build_rotations(
    raw: Vec<RawTrack<Quat>>,
    skeleton: &Skeleton,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<Option<Track<Quat>>>> {
    let mut out = vec![None; skeleton.num_joints()];
    let mut seen = vec![false; skeleton.num_joints()];
    for tr in raw {
        let j = joint_of(skeleton, tr.joint, &mut seen, "rotations")?;
        check_times("times", &tr.times, tr.interpolation, tr.values.len(), 1)?;
        let per = tr.interpolation.values_per_key();
        let mut values = tr.values;
        for (k, v) in values.iter_mut().enumerate() {
            check_finite("rotations", &v.to_array()).map_err(|e| with_index(e, k))?;
            if per == 3 && k % 3 != 1 {
                continue; // tangents are not rotations
            }
            let norm = v.length();
            if norm == 0.0 {
                return Err(Error::Degenerate {
                    what: "rotations",
                    index: k,
                    detail: format!("zero quaternion in the track of joint {}", tr.joint),
                });
            }
            if (norm - 1.0).abs() > UNIT_TOLERANCE {
                warnings.push(Warning::NonUnitQuat {
                    what: "rotation key",
                    joint: tr.joint,
                    key: k,
                    norm: wide(norm),
                });
            }
            *v = normalized(*v, norm);
        }
        let mut track = Track {
            interpolation: tr.interpolation,
            times: tr.times,
            values,
            constant: false,
        };
        track.constant = is_constant(&track, Quat::from_xyzw(0.0, 0.0, 0.0, 0.0));
        out[j] = Some(track);
    }
    Ok(out)
}

impl Clip {
    /// Builds the runtime clip of `raw` for `skeleton` (whose raw joint indices the tracks use).
    /// Returns the warnings: rotation keys that were not unit (normalised).
    ///
    /// The duration is the last key time of all tracks (0 for a clip without keys); the clip's
    /// time runs over `[0, duration]` and tracks clamp outside their own key range.
    ///
    /// # Errors
    /// A track for a joint the skeleton lacks or a second track for the same joint and channel
    /// ([`Error::InvalidArgument`]); times non-finite ([`Error::NonFinite`]), too few
    /// ([`Error::TooFewKeys`]) or not strictly increasing ([`Error::NotIncreasing`]); a value count
    /// other than keys (or 3 x keys for CUBICSPLINE, times `count` for morph weights)
    /// ([`Error::Length`]); non-finite values; zero rotation values ([`Error::Degenerate`]).
    pub fn from_raw(raw: &RawClip, skeleton: &Skeleton) -> Result<(Clip, Vec<Warning>)> {
        Clip::from_raw_owned(raw.clone(), skeleton)
    }

    /// As [`from_raw`](Clip::from_raw), taking the raw clip by value: its key arrays move into
    /// the clip instead of being copied (importers build a raw clip only to convert it).
    ///
    /// # Errors
    /// As [`from_raw`](Clip::from_raw).
    pub fn from_raw_owned(raw: RawClip, skeleton: &Skeleton) -> Result<(Clip, Vec<Warning>)> {
        let RawClip {
            name,
            translations,
            rotations,
            scales,
            weights: raw_weights,
        } = raw;
        let mut warnings = Vec::new();
        let translations = build_vec3(translations, skeleton, "translations")?;
        let rotations = build_rotations(rotations, skeleton, &mut warnings)?;
        let scales = build_vec3(scales, skeleton, "scales")?;
        let mut weights = Vec::with_capacity(raw_weights.len());
        for m in raw_weights {
            if m.count == 0 {
                return Err(Error::InvalidArgument {
                    what: "count",
                    message: format!("morph track of node {} has 0 weights per key", m.node),
                });
            }
            check_times("times", &m.times, m.interpolation, m.values.len(), m.count)?;
            check_finite("weights", &m.values)?;
            weights.push(MorphTrack {
                node: m.node,
                interpolation: m.interpolation,
                times: m.times,
                count: m.count,
                values: m.values,
            });
        }
        let all_times = (translations
            .iter()
            .chain(&scales)
            .flatten()
            .map(|t| &t.times))
        .chain(rotations.iter().flatten().map(|t| &t.times))
        .chain(weights.iter().map(|t| &t.times));
        let (mut start, mut duration) = (Real::INFINITY, 0.0);
        for times in all_times {
            start = start.min(times[0]);
            duration = Real::max(duration, times[times.len() - 1]);
        }
        let plan = Plan::new(&translations, &rotations, &scales);
        let clip = Clip {
            plan,
            name,
            duration,
            start: if start.is_finite() { start } else { 0.0 },
            translations,
            rotations,
            scales,
            weights,
        };
        Ok((clip, warnings))
    }

    /// The clip's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The last key time of all tracks, in seconds (0 without keys).
    #[must_use]
    pub fn duration(&self) -> Real {
        self.duration
    }

    /// The first key time of all tracks, in seconds (0 without keys).
    #[must_use]
    pub fn start(&self) -> Real {
        self.start
    }

    /// The number of joints of the skeleton the clip was built for.
    #[must_use]
    pub fn num_joints(&self) -> usize {
        self.rotations.len()
    }

    /// The translation track of runtime joint `j`, if any.
    #[must_use]
    pub fn translation(&self, j: usize) -> Option<&Track<Vec3>> {
        self.translations.get(j).and_then(Option::as_ref)
    }

    /// The rotation track of runtime joint `j`, if any.
    #[must_use]
    pub fn rotation(&self, j: usize) -> Option<&Track<Quat>> {
        self.rotations.get(j).and_then(Option::as_ref)
    }

    /// The scale track of runtime joint `j`, if any.
    #[must_use]
    pub fn scale(&self, j: usize) -> Option<&Track<Vec3>> {
        self.scales.get(j).and_then(Option::as_ref)
    }

    /// The morph-target weight tracks.
    #[must_use]
    pub fn morph_tracks(&self) -> &[MorphTrack] {
        &self.weights
    }
}
