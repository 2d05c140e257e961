//! Sampling a [`Clip`] into a local pose, with exactly glTF 2.0's interpolation rules
//! (§3.11 and Appendix C of the specification):
//!
//! - at a key's time the key's value is returned **as is** (bit for bit);
//! - before the first key the first value, after the last key the last value (clamping);
//! - `STEP`: the value of the last key at or before the time;
//! - `LINEAR` translations, scales and weights: `(1 - s) v_k + s v_{k+1}` with
//!   `s = (t - t_k) / (t_{k+1} - t_k)`;
//! - `LINEAR` rotations: `a = acos(|d|)`, `d = v_k · v_{k+1}`, `sign = d / |d|`, then
//!   `sin(a (1 - s)) / sin(a) v_k + sign sin(a s) / sin(a) v_{k+1}`, the short arc whatever the
//!   keys' signs; linear (with the sign) where `a` is below [`Real::EPSILON`]. The constants of
//!   each segment are computed when the clip is built for [`Clip::sample`], per call for
//!   [`Track::sample`] (see [`slerp`](super::slerp) for how);
//! - `CUBICSPLINE`: Hermite,
//!   `p = (2s³ - 3s² + 1) v_k + Δ (s³ - 2s² + s) b_k + (-2s³ + 3s²) v_{k+1} + Δ (s³ - s²) a_{k+1}`
//!   with `Δ = t_{k+1} - t_k`, `b_k` the out-tangent of key `k` and `a_{k+1}` the in-tangent of
//!   key `k + 1`; rotations are normalised afterwards (no sign alignment, as in the spec).
//!
//! The clip is sampled through a layout built with it (constant tracks hoisted, tracks that share
//! key times located once per frame, LINEAR rotations four at a time: see `plan.rs`), with the
//! same results as the formulas above track by track. [`Clip::sample`] finds keys by binary search
//! (random access), once per set of shared key times. [`Clip::sample_forward`] keeps the last key
//! in a [`SamplingCursor`] and steps from there, which costs O(1) when time moves forward by less
//! than a few keys per call (playback); a jump backwards or far forward falls back to binary
//! search, so any sequence of times gives the same results.
//!
//! ```
//! use marey::f64::anim::*;
//! use marey::f64::{Quat, Vec3};
//! let mut raw = RawSkeleton::default();
//! raw.joints.push(RawJoint::new("root"));
//! let (skeleton, _) = Skeleton::from_raw(&raw).unwrap();
//! let mut clip = RawClip::default();
//! clip.translations.push(RawTrack {
//!     joint: 0,
//!     interpolation: Interpolation::Linear,
//!     times: vec![0.0, 2.0],
//!     values: vec![Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0)],
//! });
//! let (clip, warnings) = Clip::from_raw(&clip, &skeleton).unwrap();
//! assert!(warnings.is_empty());
//! let mut pose = vec![Transform::IDENTITY; 1];
//! clip.sample(0.5, skeleton.rest_pose(), &mut pose).unwrap();
//! assert_eq!(pose[0].translation, Vec3::new(0.5, 0.0, 0.0));
//! let mut cursor = SamplingCursor::new(&clip);
//! clip.sample_forward(3.0, &mut cursor, skeleton.rest_pose(), &mut pose).unwrap();
//! assert_eq!(pose[0].translation, Vec3::new(2.0, 0.0, 0.0)); // clamped
//! ```

use super::super::prelude::*;
use super::plan::Channel;
use super::slerp::{slerp, slerp_constants};
use super::{Clip, Interpolation, MorphTrack, Track, Transform};
use core::ops::{Add, Mul};

/// The key index `k` of the segment holding `t` (`times[k] <= t < times[k + 1]`), and whether
/// `t` is exactly key `k` (also when clamped to the first or last key). `hint` is the previous
/// `k`; `u32::MAX` asks for a binary search.
#[inline(always)]
fn locate(times: &[Real], t: Real, hint: &mut u32) -> (usize, bool) {
    // Forward playback: usually still in the same segment.
    let h = *hint as usize;
    if h < times.len() - 1 && times[h] <= t && t < times[h + 1] {
        return (h, t == times[h]);
    }
    let last = times.len() - 1;
    // NaN (which the public callers reject) lands here too, so nothing below can underflow.
    if t <= times[0] || t.is_nan() {
        *hint = 0;
        return (0, true);
    }
    if t >= times[last] {
        *hint = last as u32;
        return (last, true);
    }
    // Now times[0] < t < times[last], so last >= 1.
    let mut k = (*hint as usize).min(last - 1);
    if times[k] > t {
        k = times[..k].partition_point(|&x| x <= t) - 1;
    } else {
        let mut steps = 0;
        while times[k + 1] <= t {
            k += 1;
            steps += 1;
            if steps == 4 {
                k += times[k..].partition_point(|&x| x <= t) - 1;
                break;
            }
        }
    }
    *hint = k as u32;
    (k, t == times[k])
}

/// The fraction `s` in `[0, 1)` of `t` in segment `k`, and the segment's duration.
#[inline(always)]
fn fraction(times: &[Real], k: usize, t: Real) -> (Real, Real) {
    let dt = times[k + 1] - times[k];
    ((t - times[k]) / dt, dt)
}

#[inline(always)]
fn hermite<T: Copy + Add<Output = T> + Mul<Real, Output = T>>(
    v: &[T],
    k: usize,
    s: Real,
    dt: Real,
) -> T {
    let s2 = s * s;
    let s3 = s2 * s;
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = (s3 - 2.0 * s2 + s) * dt;
    let h01 = 3.0 * s2 - 2.0 * s3;
    let h11 = (s3 - s2) * dt;
    v[3 * k + 1] * h00 + v[3 * k + 2] * h10 + v[3 * k + 4] * h01 + v[3 * k + 3] * h11
}

/// Where a time falls in a track's keys: segment `k`, whether exactly at key `k`, and (when
/// not) the fraction `s` in the segment and the segment's duration `dt`.
#[derive(Clone, Copy, Debug)]
pub(super) struct At {
    k: usize,
    exact: bool,
    s: Real,
    dt: Real,
}

/// [`At`] for time `t` in key times `times`, the search starting from `hint` (see [`locate`]).
#[inline(always)]
pub(super) fn at(times: &[Real], t: Real, hint: &mut u32) -> At {
    let (k, exact) = locate(times, t, hint);
    let (s, dt) = if exact {
        (0.0, 0.0)
    } else {
        fraction(times, k, t)
    };
    At { k, exact, s, dt }
}

impl Track<Vec3> {
    /// The value at a located time (not for constant tracks, which the plan hoists).
    #[inline(always)]
    pub(super) fn eval_at(&self, At { k, exact, s, dt }: At) -> Vec3 {
        if exact {
            return self.key_value(k);
        }
        match self.interpolation {
            Interpolation::Step => self.values[k],
            Interpolation::Linear => self.values[k] * (1.0 - s) + self.values[k + 1] * s,
            Interpolation::CubicSpline => hermite(&self.values, k, s, dt),
        }
    }

    /// The track's value at time `t` (seconds), found by binary search (a NaN time gives
    /// the first key).
    #[must_use]
    pub fn sample(&self, t: Real) -> Vec3 {
        if self.constant {
            return self.key_value(0);
        }
        self.eval_at(at(&self.times, t, &mut { u32::MAX }))
    }
}

impl Track<Quat> {
    /// The value at a located time (not for constant tracks, which the plan hoists).
    #[inline(always)]
    pub(super) fn eval_at(&self, At { k, exact, s, dt }: At) -> Quat {
        if exact {
            return self.key_value(k);
        }
        match self.interpolation {
            Interpolation::Step => self.values[k],
            Interpolation::Linear => {
                let (v0, v1) = (self.values[k], self.values[k + 1]);
                slerp(v0, v1, slerp_constants(v0, v1), s)
            }
            Interpolation::CubicSpline => hermite(&self.values, k, s, dt).normalize(),
        }
    }

    /// The track's value at time `t` (seconds), found by binary search (a unit quaternion, or
    /// NaN where a CUBICSPLINE track passes through zero); a NaN time gives the first key.
    #[must_use]
    pub fn sample(&self, t: Real) -> Quat {
        if self.constant {
            return self.key_value(0);
        }
        self.eval_at(at(&self.times, t, &mut { u32::MAX }))
    }
}

impl MorphTrack {
    /// The `count` weights at time `t` (seconds), into `out`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `t`; [`Error::Length`] if `out.len() != count()`.
    pub fn sample(&self, t: Real, out: &mut [Real]) -> Result<()> {
        check_finite("time", &[t])?;
        check_len("out", out.len(), self.count, false)?;
        let n = self.count;
        let At { k, exact, s, dt } = at(&self.times, t, &mut { u32::MAX });
        for (i, o) in out.iter_mut().enumerate() {
            *o = match self.interpolation {
                Interpolation::CubicSpline => {
                    let at = |key: usize, part: usize| self.values[(3 * key + part) * n + i];
                    if exact {
                        at(k, 1)
                    } else {
                        let v = [at(k, 0), at(k, 1), at(k, 2), at(k + 1, 0), at(k + 1, 1)];
                        hermite(&v, 0, s, dt)
                    }
                }
                _ if exact => self.values[k * n + i],
                Interpolation::Step => self.values[k * n + i],
                Interpolation::Linear => {
                    self.values[k * n + i] * (1.0 - s) + self.values[(k + 1) * n + i] * s
                }
            };
        }
        Ok(())
    }
}

/// The last key index of every group of tracks that share key times (see the clip's sampling
/// layout), for [`Clip::sample_forward`]. One cursor per playing instance; it may be reused with
/// any clip of the same joint count (it holds room for one group per track; a stale index only
/// costs a search).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SamplingCursor {
    keys: Vec<u32>,
}

impl SamplingCursor {
    /// A cursor for `clip`, at its start.
    #[must_use]
    pub fn new(clip: &Clip) -> SamplingCursor {
        SamplingCursor {
            keys: vec![0; 3 * clip.num_joints()],
        }
    }

    /// Back to the start (nothing breaks without it: a jump back triggers a search).
    pub fn reset(&mut self) {
        self.keys.fill(0);
    }
}

impl Clip {
    fn check(&self, time: Real, rest: &[Transform], out: &[Transform]) -> Result<()> {
        check_finite("time", &[time])?;
        check_len("rest", rest.len(), self.num_joints(), false)?;
        check_len("out", out.len(), self.num_joints(), false)
    }

    /// Samples through the [`Plan`](super::plan::Plan): `keys` holds one key hint per group
    /// (forward playback), or is empty for a binary search per group.
    #[inline(always)]
    fn sample_unchecked<const FORWARD: bool>(
        &self,
        t: Real,
        keys: &mut [u32],
        rest: &[Transform],
        out: &mut [Transform],
    ) {
        let plan = &self.plan;
        for &j in &plan.rest_joints {
            out[j as usize] = rest[j as usize];
        }
        for &j in &plan.rest_translations {
            out[j as usize].translation = rest[j as usize].translation;
        }
        for &j in &plan.rest_rotations {
            out[j as usize].rotation = rest[j as usize].rotation;
        }
        for &j in &plan.rest_scales {
            out[j as usize].scale = rest[j as usize].scale;
        }
        for &(j, v) in &plan.const_translations {
            out[j as usize].translation = v;
        }
        for &(j, v) in &plan.const_rotations {
            out[j as usize].rotation = v;
        }
        for &(j, v) in &plan.const_scales {
            out[j as usize].scale = v;
        }
        for (g, group) in plan.groups.iter().enumerate() {
            let mut search = u32::MAX;
            let hint = if FORWARD { &mut keys[g] } else { &mut search };
            let at = at(&group.times, t, hint);
            for lanes in &group.lanes {
                lanes.eval(at.k, at.exact, at.s, out);
            }
            let (k, exact, s) = (at.k, at.exact, at.s);
            group
                .translations
                .eval(k, exact, s, |j, v| out[j].translation = v);
            group.scales.eval(k, exact, s, |j, v| out[j].scale = v);
            for &(j, channel) in &group.others {
                let j = j as usize;
                match channel {
                    Channel::Translation => {
                        if let Some(tr) = &self.translations[j] {
                            out[j].translation = tr.eval_at(at);
                        }
                    }
                    Channel::Rotation => {
                        if let Some(tr) = &self.rotations[j] {
                            out[j].rotation = tr.eval_at(at);
                        }
                    }
                    Channel::Scale => {
                        if let Some(tr) = &self.scales[j] {
                            out[j].scale = tr.eval_at(at);
                        }
                    }
                }
            }
        }
    }

    /// The local pose at clip time `time` (seconds), found by binary search: one [`Transform`]
    /// per joint into `out`; joints or channels without a track take their value from `rest`
    /// (normally [`Skeleton::rest_pose`](super::Skeleton::rest_pose)).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `time`; [`Error::Length`] unless `rest` and `out`
    /// have [`num_joints`](Clip::num_joints) items.
    pub fn sample(&self, time: Real, rest: &[Transform], out: &mut [Transform]) -> Result<()> {
        self.check(time, rest, out)?;
        crate::simd::dispatch(
            #[inline(always)]
            || self.sample_unchecked::<false>(time, &mut [], rest, out),
        );
        Ok(())
    }

    /// As [`sample`](Clip::sample), starting each track's key search from the key `cursor`
    /// remembers (forward playback), and updating it. Same results as `sample`.
    ///
    /// # Errors
    /// As [`sample`](Clip::sample), and [`Error::Length`] for a cursor made for another joint
    /// count.
    pub fn sample_forward(
        &self,
        time: Real,
        cursor: &mut SamplingCursor,
        rest: &[Transform],
        out: &mut [Transform],
    ) -> Result<()> {
        self.check(time, rest, out)?;
        check_len("cursor", cursor.keys.len(), 3 * self.num_joints(), false)?;
        crate::simd::dispatch(
            #[inline(always)]
            || self.sample_unchecked::<true>(time, &mut cursor.keys, rest, out),
        );
        Ok(())
    }

    /// The local poses at many clip times: frame `f` (time `times[f]`) into
    /// `out[f * J..(f + 1) * J]`, `J` = [`num_joints`](Clip::num_joints). In parallel over frames
    /// with the `parallel` feature; the same values as [`sample`](Clip::sample) frame by frame.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming the first non-finite time; [`Error::Length`] unless `rest` has
    /// `J` items and `out` has `times.len() * J`.
    pub fn sample_many(
        &self,
        times: &[Real],
        rest: &[Transform],
        out: &mut [Transform],
    ) -> Result<()> {
        let j = self.num_joints();
        check_finite("times", times)?;
        check_len("rest", rest.len(), j, false)?;
        check_len("out", out.len(), times.len() * j, false)?;
        if j == 0 {
            return Ok(());
        }
        let frame = |(t, pose): (&Real, &mut [Transform])| {
            crate::simd::dispatch(
                #[inline(always)]
                || self.sample_unchecked::<false>(*t, &mut [], rest, pose),
            );
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            times.par_iter().zip(out.par_chunks_mut(j)).for_each(frame);
        }
        #[cfg(not(feature = "parallel"))]
        times.iter().zip(out.chunks_mut(j)).for_each(frame);
        Ok(())
    }
}
