//! BVH (Biovision Hierarchy) motion capture files, read and written by hand.
//!
//! # What is read
//!
//! ```text
//! HIERARCHY
//! ROOT Hips                      <- the rest of the line is the name (spaces, colons allowed)
//! {
//!   OFFSET 0 103.511 0           <- rest translation relative to the parent, file units
//!   CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
//!   JOINT Spine { ... }          <- any depth, any number of children
//!   End Site { OFFSET 0 5 0 }    <- kept as a joint named "<parent>_end", no channels
//! }
//! ROOT Other { ... }             <- several roots are allowed
//! MOTION
//! Frames: 2752                   <- padding, tabs and `Frames:2752` all accepted
//! Frame Time: 0.008333           <- seconds per frame, > 0
//! 9.37 17.8 -17.6 ...            <- one frame per line, one value per channel, in joint order
//! ```
//!
//! Keywords are case-insensitive; CRLF, tabs, a UTF-8 byte-order mark, E-notation and blank
//! lines are accepted. Any number of channels (0 to 1024) is accepted on any joint, in any order.
//! Errors ([`crate::Error::Syntax`]) give the file, the line, what was found and
//! what was expected; NaN and infinities are errors; nothing panics.
//!
//! # What the channels mean
//!
//! Rotation channels are angles in **degrees**, applied as **intrinsic** rotations in the order
//! listed: `CHANNELS 3 Zrotation Xrotation Yrotation` with values `(a, b, c)` is the local rotation
//! `R = Rz(a) Rx(b) Ry(c)` (marey's Euler sequence `"ZXY"`), `v_parent = T R v_local`.
//!
//! Position channels: the file formats' users disagree (see [`PositionMode`]). marey's default,
//! [`PositionMode::Replace`], takes a position channel as the joint's local translation *instead
//! of* the OFFSET component on that axis (bvh-toolbox, bvhio; the only reading that gives the
//! Bandai-Namco files their intended bone lengths, since their position channels repeat the
//! OFFSETs). [`PositionMode::Add`] adds the channel to the OFFSET (three.js's BVHLoader).
//!
//! # Joint order
//!
//! Joints are kept in file order (depth-first, parents before children), End Sites included;
//! that order is the runtime order of the skeleton made from the file.

mod float;
mod read;
mod write;

use std::path::Path;

use marey::f64::{Quat, Vec3};

use crate::error::{Error, Result};

pub use write::{BvhJointSpec, BvhLayout, PositionChannels};

/// One BVH channel: a translation along, or a rotation about, a local axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Translation along x, in the file's units.
    Xposition,
    /// Translation along y.
    Yposition,
    /// Translation along z.
    Zposition,
    /// Rotation about x, degrees.
    Xrotation,
    /// Rotation about y, degrees.
    Yrotation,
    /// Rotation about z, degrees.
    Zrotation,
}

impl Channel {
    /// The channel's name as BVH writes it (`"Xposition"`, ...).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// The channel named `name` (case-insensitive), if any.
    #[must_use]
    pub fn from_name(name: &[u8]) -> Option<Channel> {
        const ALL: [Channel; 6] = [
            Channel::Xposition,
            Channel::Yposition,
            Channel::Zposition,
            Channel::Xrotation,
            Channel::Yrotation,
            Channel::Zrotation,
        ];
        ALL.into_iter()
            .find(|c| c.name().as_bytes().eq_ignore_ascii_case(name))
    }

    /// The axis: 0 = x, 1 = y, 2 = z.
    #[must_use]
    pub fn axis(self) -> usize {
        match self {
            Channel::Xposition | Channel::Xrotation => 0,
            Channel::Yposition | Channel::Yrotation => 1,
            Channel::Zposition | Channel::Zrotation => 2,
        }
    }

    /// Whether this is a rotation channel.
    #[must_use]
    pub fn is_rotation(self) -> bool {
        matches!(
            self,
            Channel::Xrotation | Channel::Yrotation | Channel::Zrotation
        )
    }

    /// The position channel along `axis` (0, 1, 2).
    #[must_use]
    pub fn position(axis: usize) -> Channel {
        [Channel::Xposition, Channel::Yposition, Channel::Zposition][axis % 3]
    }

    /// The rotation channel about `axis` (0, 1, 2).
    #[must_use]
    pub fn rotation(axis: usize) -> Channel {
        [Channel::Xrotation, Channel::Yrotation, Channel::Zrotation][axis % 3]
    }
}

/// How a position channel combines with the joint's OFFSET (the tools disagree; see the module
/// documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PositionMode {
    /// The channel value *is* the local translation on its axis; the OFFSET on that axis is the
    /// rest value only. bvh-toolbox and bvhio read files this way. marey's default.
    #[default]
    Replace,
    /// The local translation on that axis is OFFSET + channel value (three.js's BVHLoader).
    Add,
}

/// One joint (or End Site) of a BVH hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct BvhJoint {
    /// The name as written after `ROOT`/`JOINT`; End Sites are named `"<parent>_end"`.
    pub name: String,
    /// Index of the parent joint in [`Bvh::joints`] (always smaller), `None` for a root.
    pub parent: Option<usize>,
    /// The OFFSET: rest translation relative to the parent, in the file's units.
    pub offset: [f64; 3],
    /// The channels, in the order their values appear in each frame.
    pub channels: Vec<Channel>,
    /// Index of this joint's first value within a frame row of [`Bvh::motion`].
    pub first_channel: usize,
    /// Whether this joint came from an `End Site` block.
    pub end_site: bool,
}

/// A whole BVH file: the hierarchy and the motion, as written (degrees, file units).
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    /// Joints in file order (depth-first, every parent before its children), End Sites included.
    pub joints: Vec<BvhJoint>,
    /// Seconds per frame (`Frame Time:`), > 0.
    pub frame_time: f64,
    /// Number of frames.
    pub frame_count: usize,
    /// Number of values per frame (the sum of every joint's channel count).
    pub channel_count: usize,
    /// `frame_count * channel_count` values, frame-major, finite, exactly as written.
    pub motion: Vec<f64>,
    /// Things accepted but worth telling the user (text after the last frame, ...).
    pub warnings: Vec<String>,
}

impl Bvh {
    /// Reads and parses the BVH file at `path`.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read, [`Error::Syntax`] (with its line) if it is not
    /// valid BVH: truncated, a wrong number of values on a frame line, a non-numeric, NaN or
    /// infinite value, an unknown channel name, a missing OFFSET.
    pub fn read(path: impl AsRef<Path>) -> Result<Bvh> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, "reading", e))?;
        Bvh::parse(&bytes, path)
    }

    /// Parses BVH text; `path` is only used in error messages.
    ///
    /// # Errors
    /// As [`Bvh::read`].
    pub fn parse(bytes: &[u8], path: &Path) -> Result<Bvh> {
        read::parse(bytes, path)
    }

    /// The values of frame `frame` (one per channel), or `None` past the last frame.
    #[must_use]
    pub fn frame(&self, frame: usize) -> Option<&[f64]> {
        let c = self.channel_count;
        let start = frame.checked_mul(c)?;
        self.motion.get(start..start.checked_add(c)?)
    }

    /// The frame rate, `1 / frame_time`.
    #[must_use]
    pub fn fps(&self) -> f64 {
        1.0 / self.frame_time
    }

    /// Duration in seconds from the first to the last frame: `(frame_count - 1) * frame_time`.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.frame_count.saturating_sub(1) as f64 * self.frame_time
    }

    /// The rest translation of every joint (its OFFSET), as vectors.
    #[must_use]
    pub fn offsets(&self) -> Vec<Vec3> {
        self.joints.iter().map(|j| Vec3::from(j.offset)).collect()
    }

    /// Local translations and rotations of every joint on every frame, frame-major
    /// (`[frame * joints + joint]`), with position channels read by `mode`. (For a hand-made,
    /// inconsistent `Bvh` only the frames present in `motion` are returned.)
    ///
    /// Rotations are unit quaternions `(x, y, z, w)` composed from the rotation channels in their
    /// listed order (intrinsic, degrees). Joints without channels keep their OFFSET and the
    /// identity rotation.
    #[must_use]
    pub fn local_poses(&self, mode: PositionMode) -> (Vec<Vec3>, Vec<Quat>) {
        let nj = self.joints.len();
        let n = self.pose_frames() * nj;
        let (mut t, mut r) = (vec![Vec3::ZERO; n], vec![Quat::IDENTITY; n]);
        self.for_each_local_pose(mode, |f, j, tj, rj| {
            t[f * nj + j] = tj;
            r[f * nj + j] = rj;
        });
        (t, r)
    }

    /// The number of frames [`local_poses`](Bvh::local_poses) gives: `frame_count`, or fewer
    /// when `motion` holds fewer.
    pub(crate) fn pose_frames(&self) -> usize {
        // Fields are public: a hand-made Bvh may be inconsistent. Frames past the motion data
        // are left out rather than read out of bounds.
        self.motion
            .len()
            .checked_div(self.channel_count)
            .map_or(self.frame_count, |n| n.min(self.frame_count))
    }

    /// Calls `f(frame, joint, translation, rotation)` for every joint of every frame of
    /// [`local_poses`](Bvh::local_poses), without storing them (importers put each value straight
    /// into its track). Each joint's frames come in increasing order.
    ///
    /// The frames go in blocks of a few thousand values: first the sines and cosines of the
    /// whole block (one vectorisable pass), then joint after joint over the block's frames, so
    /// that the branches on a joint's channel kinds go the same way frame after frame.
    pub(crate) fn for_each_local_pose(
        &self,
        mode: PositionMode,
        mut f: impl FnMut(usize, usize, Vec3, Quat),
    ) {
        let nc = self.channel_count;
        let frames = self.pose_frames();
        // Channels past a frame row (a hand-made Bvh) are not read.
        let ok: Vec<bool> = self
            .joints
            .iter()
            .map(|j| j.first_channel + j.channels.len() <= nc)
            .collect();
        let block = (4096 / nc.max(1)).clamp(1, frames.max(1));
        let mut sin = vec![0.0; block * nc];
        let mut cos = vec![0.0; block * nc];
        for first in (0..frames).step_by(block) {
            let count = block.min(frames - first);
            let rows = &self.motion[first * nc..(first + count) * nc];
            half_angle_sin_cos(rows, &mut sin, &mut cos);
            for (j, joint) in self.joints.iter().enumerate() {
                for b in 0..count {
                    let at = b * nc..(b + 1) * nc;
                    let (tj, rj) = if ok[j] {
                        let (row, s, c) = (&rows[at.clone()], &sin[at.clone()], &cos[at]);
                        joint_local(joint, row, s, c, mode)
                    } else {
                        (Vec3::from(joint.offset), Quat::IDENTITY)
                    };
                    f(first + b, j, tj, rj);
                }
            }
        }
    }

    /// Local translation and rotation of `joint` at `frame`, read by `mode` (see
    /// [`Bvh::local_poses`]); `None` if either index is out of range.
    #[must_use]
    pub fn joint_pose(
        &self,
        frame: usize,
        joint: usize,
        mode: PositionMode,
    ) -> Option<(Vec3, Quat)> {
        let row = self.frame(frame)?;
        let j = self.joints.get(joint)?;
        if j.first_channel + j.channels.len() > row.len() {
            return None;
        }
        let (mut sin, mut cos) = (vec![0.0; row.len()], vec![0.0; row.len()]);
        half_angle_sin_cos(row, &mut sin, &mut cos);
        Some(joint_local(j, row, &sin, &cos, mode))
    }
}

/// The sines and cosines of half of each value of `row` taken as degrees, into the first
/// `row.len()` items of `sin` and `cos` (every value, position channels too, so that the loop is
/// one straight vectorisable pass): `fastmath::sin_cos`, with its range check made once for the
/// slice instead of once per value (the results are the same). Runs in the engine's AVX2 build
/// where the CPU has it (`marey::simd::dispatch`: 4 values per instruction instead of 2, the same
/// bits).
fn half_angle_sin_cos(row: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    marey::simd::dispatch(
        #[inline(always)]
        || half_angle_sin_cos_loop(row, sin, cos),
    );
}

#[inline(always)]
fn half_angle_sin_cos_loop(row: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    use marey::f64::fastmath::{sin_cos, sin_cos_fast, SIN_COS_FAST_LIMIT};
    let k = 0.5 * std::f64::consts::PI / 180.0;
    let values = row.iter().zip(sin.iter_mut().zip(cos.iter_mut()));
    if row.iter().all(|&v| (v * k).abs() <= SIN_COS_FAST_LIMIT) {
        for (&v, (s, c)) in values {
            (*s, *c) = sin_cos_fast(v * k);
        }
    } else {
        for (&v, (s, c)) in values {
            (*s, *c) = sin_cos(v * k);
        }
    }
}

#[inline]
fn joint_local(
    joint: &BvhJoint,
    row: &[f64],
    sin: &[f64],
    cos: &[f64],
    mode: PositionMode,
) -> (Vec3, Quat) {
    let mut t = joint.offset;
    let mut q = Quat::IDENTITY;
    let base = joint.first_channel;
    for (c, ch) in joint.channels.iter().enumerate() {
        let i = base + c;
        let (s, co) = (sin[i], cos[i]);
        // q * (axis rotation), written out: the axis quaternion has one non-zero vector part.
        let (x, y, z, w) = (q.x, q.y, q.z, q.w);
        match ch {
            Channel::Xrotation => {
                q = Quat::from_xyzw(
                    x * co + w * s,
                    y * co + z * s,
                    z * co - y * s,
                    w * co - x * s,
                )
            }
            Channel::Yrotation => {
                q = Quat::from_xyzw(
                    x * co - z * s,
                    y * co + w * s,
                    z * co + x * s,
                    w * co - y * s,
                )
            }
            Channel::Zrotation => {
                q = Quat::from_xyzw(
                    x * co + y * s,
                    y * co - x * s,
                    z * co + w * s,
                    w * co - z * s,
                )
            }
            _ => {
                let axis = ch.axis();
                match mode {
                    PositionMode::Replace => t[axis] = row[i],
                    PositionMode::Add => t[axis] += row[i],
                }
            }
        }
    }
    (Vec3::from(t), q)
}
