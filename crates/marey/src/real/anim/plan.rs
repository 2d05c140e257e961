//! The runtime sampling layout of a [`Clip`], built once with it: what
//! [`Clip::sample`](super::Clip::sample) and its siblings run per frame.
//!
//! - **Constant tracks** (one key, or every key bit for bit the same, and for CUBICSPLINE zero
//!   tangents) are hoisted out: their value is written, nothing is interpolated.
//! - **Shared key times**: tracks whose key times are the same (bit for bit; glTF exporters and
//!   every BVH file give all or most channels the same times) form a *group*. The key segment,
//!   the fraction in it and whether the time is exactly a key are found once per group and
//!   frame, not once per track: one search (forward playback: one comparison) and one division
//!   per group.
//! - **LINEAR rotations four at a time**: a group's LINEAR rotation tracks are packed in lanes
//!   of four, with their keys and their slerp constants interleaved per key, so that the weights
//!   of four slerps come from one vectorised sine-cosine ([`slerp_weights4`]).
//! - Channels without a track are copied from the rest pose, channel by channel.
//!
//! Results are bit for bit those of evaluating each [`Track`] on its own with the formulas of
//! [`sample`](super::sample).

use super::super::super::Vec3Simd;
use super::super::prelude::*;
use super::slerp::{slerp_constants, slerp_weights4};
use super::{Interpolation, Track};
use std::collections::HashMap;
use std::hash::{Hash, Hasher};

/// Which part of a [`Transform`](super::Transform) a track drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Channel {
    Translation,
    Rotation,
    Scale,
}

/// Four LINEAR rotation tracks with the same key times, interleaved per key.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Lanes {
    /// The runtime joints of the lanes; only the first `len` are real (the others repeat lane 0
    /// and are computed but not written).
    pub joints: [u32; 4],
    pub len: usize,
    /// Per key, the four lanes' values.
    pub values: Vec<[Quat; 4]>,
    /// Per segment (key `k` to `k + 1`), the lanes' slerp constants `[a, cot a, sign / sin a]`.
    pub consts: Vec<[Vec4; 3]>,
}

/// LINEAR `Vec3` tracks (translations, or scales) with the same key times, key-major:
/// `values[k * joints.len() + i]` is key `k` of the track of `joints[i]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Linear3 {
    pub joints: Vec<u32>,
    /// In SIMD registers' layout (`Vec3A` in `f32`): one multiply per term, lane-wise, so the
    /// same bits as `Vec3`'s arithmetic.
    pub values: Vec<Vec3Simd>,
}

/// A [`Vec3Simd`] as a `Vec3` (generic, as the conversion is the identity in `f64`).
#[inline(always)]
fn to_vec3<T: Into<Vec3>>(v: T) -> Vec3 {
    v.into()
}

impl Linear3 {
    /// The tracks, interleaved (all of them have the same number of keys).
    fn new(tracks: &[(u32, &Track<Vec3>)]) -> Linear3 {
        let keys = tracks.first().map_or(0, |(_, t)| t.values.len());
        Linear3 {
            joints: tracks.iter().map(|&(j, _)| j).collect(),
            values: (0..keys)
                .flat_map(|k| tracks.iter().map(move |(_, t)| Vec3Simd::from(t.values[k])))
                .collect(),
        }
    }

    /// `out[joints[i]]` (through `set`) at segment `k` and fraction `s` (or exactly at key `k`).
    #[inline(always)]
    pub(super) fn eval(&self, k: usize, exact: bool, s: Real, mut set: impl FnMut(usize, Vec3)) {
        let n = self.joints.len();
        if n == 0 {
            return;
        }
        let v0 = &self.values[k * n..(k + 1) * n];
        if exact {
            for (&j, &v) in self.joints.iter().zip(v0) {
                set(j as usize, to_vec3(v));
            }
            return;
        }
        let v1 = &self.values[(k + 1) * n..(k + 2) * n];
        for ((&j, &a), &b) in self.joints.iter().zip(v0).zip(v1) {
            set(j as usize, to_vec3(a * (1.0 - s) + b * s));
        }
    }
}

/// Tracks that share key times.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Group {
    pub times: Vec<Real>,
    /// The group's LINEAR rotation tracks.
    pub lanes: Vec<Lanes>,
    /// The group's LINEAR translation and scale tracks.
    pub translations: Linear3,
    pub scales: Linear3,
    /// The group's STEP and CUBICSPLINE tracks, evaluated one by one: (runtime joint, channel).
    pub others: Vec<(u32, Channel)>,
}

/// See the module documentation.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Plan {
    pub groups: Vec<Group>,
    /// Joints with at least two channels from the rest pose: copied whole from it, first (three
    /// wide stores, where copying their channels one by one would take four or five), and then
    /// their animated channel written over.
    pub rest_joints: Vec<u32>,
    /// The other joints' channels without a track, which take the rest pose's.
    pub rest_translations: Vec<u32>,
    pub rest_rotations: Vec<u32>,
    pub rest_scales: Vec<u32>,
    /// Constant tracks.
    pub const_translations: Vec<(u32, Vec3)>,
    pub const_rotations: Vec<(u32, Quat)>,
    pub const_scales: Vec<(u32, Vec3)>,
}

/// FNV-1a over whole words: a fast hash for key times (collisions only cost a comparison).
struct Fnv(u64);

impl Hasher for Fnv {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u32(&mut self, x: u32) {
        self.write_u64(u64::from(x));
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0 ^ x).wrapping_mul(0x0100_0000_01b3);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

/// Whether every sample of the track is its first key's value.
/// `zero` is the type's zero (CUBICSPLINE tangents must be zero too).
pub(super) fn is_constant<T: Copy + PartialEq>(track: &Track<T>, zero: T) -> bool {
    let first = track.key_value(0);
    let same = (0..track.times.len()).all(|k| track.key_value(k) == first);
    let flat = track.interpolation != Interpolation::CubicSpline
        || track
            .values
            .iter()
            .enumerate()
            .all(|(i, &v)| i % 3 == 1 || v == zero);
    same && flat
}

impl Plan {
    /// The layout of a clip's tracks (one optional track per joint and channel).
    pub(super) fn new(
        translations: &[Option<Track<Vec3>>],
        rotations: &[Option<Track<Quat>>],
        scales: &[Option<Track<Vec3>>],
    ) -> Plan {
        let mut plan = Plan::default();
        // Groups by a hash of their times' bits, confirmed by comparing the times.
        let mut by_hash: HashMap<u64, Vec<usize>> = HashMap::new();
        let mut group_of = |plan: &mut Plan, times: &[Real]| -> usize {
            let mut h = Fnv(0xcbf2_9ce4_8422_2325);
            times.len().hash(&mut h);
            for t in times {
                t.to_bits().hash(&mut h);
            }
            let same = by_hash.entry(h.finish()).or_default();
            if let Some(&g) = same.iter().find(|&&g| plan.groups[g].times == times) {
                return g;
            }
            plan.groups.push(Group {
                times: times.to_vec(),
                lanes: Vec::new(),
                translations: Linear3::default(),
                scales: Linear3::default(),
                others: Vec::new(),
            });
            same.push(plan.groups.len() - 1);
            plan.groups.len() - 1
        };
        let mut linear: Vec<Vec<u32>> = Vec::new();
        let mut lin_t: Vec<Vec<(u32, &Track<Vec3>)>> = Vec::new();
        let mut lin_s: Vec<Vec<(u32, &Track<Vec3>)>> = Vec::new();
        for j in 0..rotations.len() {
            let ju = j as u32;
            for (channel, track) in [
                (Channel::Translation, translations[j].as_ref()),
                (Channel::Scale, scales[j].as_ref()),
            ] {
                match track {
                    None if channel == Channel::Translation => plan.rest_translations.push(ju),
                    None => plan.rest_scales.push(ju),
                    Some(tr) => match (tr.constant.then(|| tr.key_value(0)), channel) {
                        (Some(v), Channel::Translation) => plan.const_translations.push((ju, v)),
                        (Some(v), _) => plan.const_scales.push((ju, v)),
                        (None, _) => {
                            let g = group_of(&mut plan, &tr.times);
                            let group = &mut plan.groups[g];
                            match (tr.interpolation, channel) {
                                (Interpolation::Linear, Channel::Translation) => {
                                    lin_t.resize(g + 1, Vec::new());
                                    lin_t[g].push((ju, tr));
                                }
                                (Interpolation::Linear, _) => {
                                    lin_s.resize(g + 1, Vec::new());
                                    lin_s[g].push((ju, tr));
                                }
                                _ => group.others.push((ju, channel)),
                            }
                        }
                    },
                }
            }
            match rotations[j].as_ref() {
                None => plan.rest_rotations.push(ju),
                Some(tr) => match tr.constant.then(|| tr.key_value(0)) {
                    Some(v) => plan.const_rotations.push((ju, v)),
                    None => {
                        let g = group_of(&mut plan, &tr.times);
                        if tr.interpolation == Interpolation::Linear {
                            linear.resize(plan.groups.len(), Vec::new());
                            linear[g].push(ju);
                        } else {
                            plan.groups[g].others.push((ju, Channel::Rotation));
                        }
                    }
                },
            }
        }
        linear.resize(plan.groups.len(), Vec::new());
        lin_t.resize(plan.groups.len(), Vec::new());
        lin_s.resize(plan.groups.len(), Vec::new());
        for (group, (t, s)) in plan.groups.iter_mut().zip(lin_t.iter().zip(&lin_s)) {
            group.translations = Linear3::new(t);
            group.scales = Linear3::new(s);
        }
        for (group, joints) in plan.groups.iter_mut().zip(&linear) {
            let keys = group.times.len();
            for chunk in joints.chunks(4) {
                let lane = |i: usize| chunk[i.min(chunk.len() - 1)];
                let track = |i: usize| rotations[lane(i) as usize].as_ref().expect("a track");
                let tracks = [0, 1, 2, 3].map(track);
                group.lanes.push(Lanes {
                    joints: [0, 1, 2, 3].map(lane),
                    len: chunk.len(),
                    values: (0..keys).map(|k| tracks.map(|t| t.values[k])).collect(),
                    consts: (0..keys - 1)
                        .map(|k| {
                            let c = tracks.map(|t| slerp_constants(t.values[k], t.values[k + 1]));
                            [0, 1, 2].map(|i| Vec4::from_array(c.map(|c| c[i])))
                        })
                        .collect(),
                });
            }
        }
        let mut from_rest = vec![0u8; rotations.len()];
        for list in [
            &plan.rest_translations,
            &plan.rest_rotations,
            &plan.rest_scales,
        ] {
            for &j in list {
                from_rest[j as usize] += 1;
            }
        }
        let whole = |j: &u32| from_rest[*j as usize] >= 2;
        plan.rest_joints = (0..rotations.len() as u32).filter(whole).collect();
        for list in [
            &mut plan.rest_translations,
            &mut plan.rest_rotations,
            &mut plan.rest_scales,
        ] {
            list.retain(|j| !whole(j));
        }
        plan
    }
}

impl Lanes {
    /// Writes the lanes' rotations at key `k` (exactly at it when `exact`, else at fraction `s`
    /// of segment `k`).
    #[inline(always)]
    pub(super) fn eval(&self, k: usize, exact: bool, s: Real, out: &mut [super::Transform]) {
        let v0 = &self.values[k];
        if exact {
            for (l, &j) in self.joints[..self.len].iter().enumerate() {
                out[j as usize].rotation = v0[l];
            }
            return;
        }
        let v1 = &self.values[k + 1];
        let (c0, c1) = slerp_weights4(self.consts[k], s);
        let (c0, c1) = (c0.to_array(), c1.to_array());
        for (l, &j) in self.joints[..self.len].iter().enumerate() {
            out[j as usize].rotation = v0[l] * c0[l] + v1[l] * c1[l];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Clip, Interpolation, RawClip, RawJoint, RawSkeleton, RawTrack, Skeleton};
    use super::super::{SamplingCursor, Transform};
    use super::*;

    /// Nine joints; tracks with two sets of key times, six LINEAR rotations on the first (a full
    /// and a partial lane of four), constant tracks of each kind, STEP and CUBICSPLINE tracks,
    /// and channels without a track.
    fn clip() -> (Skeleton, Clip) {
        let mut raw = RawSkeleton::default();
        for i in 0..9 {
            let children = if i + 1 < 9 { vec![i + 1] } else { vec![] };
            raw.joints
                .push(RawJoint::new(format!("j{i}")).with_children(children));
        }
        let (sk, _) = Skeleton::from_raw(&raw).unwrap();
        let ta: Vec<Real> = (0..7).map(|k| k as Real * 0.25).collect();
        let tb: Vec<Real> = vec![0.1, 0.4, 1.3];
        let q = |a: Real| Quat::from_rotation_x(a) * Quat::from_rotation_y(0.3 * a);
        let rot = |joint, interpolation, times: &Vec<Real>, values| RawTrack {
            joint,
            interpolation,
            times: times.clone(),
            values,
        };
        let lin = Interpolation::Linear;
        let mut c = RawClip::default();
        for j in 0..6 {
            // Joint 2's keys flip sign (the short arc), joint 5's are all the same (constant).
            let v = (0..7)
                .map(|k| match j {
                    2 if k % 2 == 1 => -q(0.4 * k as Real),
                    5 => q(1.0),
                    _ => q(0.3 * (j + k) as Real),
                })
                .collect();
            c.rotations.push(rot(j, lin, &ta, v));
        }
        c.rotations.push(rot(
            6,
            Interpolation::Step,
            &tb,
            vec![q(0.1), q(0.2), q(0.3)],
        ));
        let mut cubic = vec![];
        for k in 0..3 {
            cubic.extend([q(0.1 * k as Real) * 0.2, q(0.5 * k as Real), q(0.0) * 0.1]);
        }
        c.rotations
            .push(rot(7, Interpolation::CubicSpline, &tb, cubic));
        let v3 = |k: usize| Vec3::new(k as Real, 1.0 - k as Real, 0.5);
        c.translations.push(RawTrack {
            joint: 0,
            interpolation: lin,
            times: ta.clone(),
            values: (0..7).map(v3).collect(),
        });
        c.translations.push(RawTrack {
            joint: 3,
            interpolation: lin,
            times: tb.clone(),
            values: vec![Vec3::X; 3],
        });
        c.scales.push(RawTrack {
            joint: 4,
            interpolation: Interpolation::CubicSpline,
            times: tb.clone(),
            values: (0..9)
                .map(|i| if i % 3 == 1 { v3(i) } else { Vec3::Y })
                .collect(),
        });
        c.scales.push(RawTrack {
            joint: 8,
            interpolation: Interpolation::Step,
            times: vec![0.5],
            values: vec![Vec3::splat(2.0)],
        });
        let (clip, _) = Clip::from_raw(&c, &sk).unwrap();
        (sk, clip)
    }

    #[test]
    fn layout() {
        let (_, clip) = clip();
        let p = &clip.plan;
        assert_eq!(p.groups.len(), 2);
        assert_eq!(p.groups[0].lanes.len(), 2);
        assert_eq!(p.groups[0].lanes[1].len, 1);
        assert_eq!(
            p.const_rotations,
            [(5, clip.rotation(5).unwrap().values[0])]
        );
        assert_eq!(p.const_translations, [(3, Vec3::X)]);
        assert_eq!(p.const_scales, [(8, Vec3::splat(2.0))]);
        // Joints 1, 2, 5, 6, 7 and 8 have one track: two channels from rest, copied whole.
        assert_eq!(p.rest_joints, [1, 2, 5, 6, 7, 8]);
        let rest = p.rest_translations.len() + p.rest_rotations.len() + p.rest_scales.len();
        assert_eq!(rest + 2 * p.rest_joints.len(), 9 * 3 - 12);
        assert_eq!(p.groups[0].translations.joints, [0]);
        assert_eq!(p.groups[1].others.len(), 3);
    }

    /// The plan's pose is bit for bit each track sampled on its own (scalar slerp, own search),
    /// or the rest value, at key times, between keys, outside the range, forward and back.
    #[test]
    fn matches_tracks_one_by_one() {
        let (sk, clip) = clip();
        let rest: Vec<Transform> = (0..9)
            .map(|i| Transform::from_trs(Vec3::splat(i as Real), Quat::IDENTITY, Vec3::ONE))
            .collect();
        let mut cursor = SamplingCursor::new(&clip);
        let (mut a, mut b) = (vec![Transform::IDENTITY; 9], vec![Transform::IDENTITY; 9]);
        let mut times: Vec<Real> = (-5..100).map(|f| f as Real / 60.0).collect();
        times.extend([0.25, 0.5, 1.3, 0.1, 0.4, 0.0, 7.0, 0.3]);
        for &t in &times {
            clip.sample(t, &rest, &mut a).unwrap();
            for j in 0..sk.num_joints() {
                let r = rest[j];
                let expect = Transform {
                    translation: clip.translation(j).map_or(r.translation, |tr| tr.sample(t)),
                    rotation: clip.rotation(j).map_or(r.rotation, |tr| tr.sample(t)),
                    scale: clip.scale(j).map_or(r.scale, |tr| tr.sample(t)),
                };
                assert_eq!(a[j], expect, "t = {t}, joint {j}");
            }
            clip.sample_forward(t, &mut cursor, &rest, &mut b).unwrap();
            assert_eq!(a, b, "t = {t}");
        }
    }
}
