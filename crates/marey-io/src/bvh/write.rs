//! Writing BVH: the text of a [`Bvh`], and a [`Bvh`] made from local poses with the channel
//! layout of the caller's choice.

use std::fmt::Write as _;
use std::path::Path;

use marey::f64::euler::{euler_make_continuous, to_euler, EulerSequence};
use marey::f64::{Quat, Vec3};

use super::{Bvh, BvhJoint, Channel, PositionMode};
use crate::error::{Error, Result};

/// Which joints get position channels when a [`Bvh`] is made from poses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PositionChannels {
    /// Roots, plus every joint whose local translation differs from its rest translation (OFFSET)
    /// on some frame by more than 1e-9 (so no motion is lost). The default.
    #[default]
    Animated,
    /// Roots only; other joints' translations are taken to be their OFFSETs (any translation
    /// animation on them is dropped).
    Roots,
    /// Every joint except End Sites (as the Bandai-Namco files do).
    All,
}

/// The channel layout of a BVH file to write.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BvhLayout {
    /// The rotation channel order as an intrinsic Euler sequence of three different axes, e.g.
    /// `"ZXY"` (written `Zrotation Xrotation Yrotation`). `None`: the source file's order for each
    /// joint when reordering a [`Bvh`] (`"ZXY"` where it has none), `"ZXY"` for new files.
    pub rotation_order: Option<String>,
    /// Which joints get `Xposition Yposition Zposition` (written before the rotations).
    pub positions: PositionChannels,
}

/// The per-joint description `Bvh::from_poses` needs.
#[derive(Clone, Debug, PartialEq)]
pub struct BvhJointSpec {
    /// Joint name (End Sites' names are not written: BVH names them after the parent).
    pub name: String,
    /// Parent index (smaller than the joint's own index), `None` for a root.
    pub parent: Option<usize>,
    /// Rest translation (the OFFSET written), file units.
    pub offset: Vec3,
    /// Write this joint as an `End Site` (only honoured for leaves).
    pub end_site: bool,
}

fn parse_order(order: &str, path: &Path) -> Result<[usize; 3]> {
    let seq = EulerSequence::parse(order)
        .map_err(|e| Error::unsupported(path, format!("rotation order {order:?}: {e}")))?;
    if !seq.is_intrinsic() || seq.is_proper() {
        return Err(Error::unsupported(
            path,
            format!(
                "rotation order {order:?}: expected three different upper-case axes such as \
                 \"ZXY\" (BVH channels are intrinsic rotations)"
            ),
        ));
    }
    Ok(seq.axes())
}

impl Bvh {
    /// The file's text, channels exactly as stored (the source's channel order), values in their
    /// shortest exact decimal form, so that reading it back gives the same [`Bvh`] bit for bit.
    ///
    /// # Errors
    /// [`Error::Unsupported`] if the joints are not in depth-first order (a parent listed after
    /// its child, or a subtree interrupted), a name is empty or contains a line break, the channel
    /// bookkeeping is inconsistent, or a value is not finite.
    pub fn to_text(&self) -> Result<String> {
        let path = Path::new("<bvh>");
        let nj = self.joints.len();
        if nj == 0 {
            return Err(Error::unsupported(
                path,
                "a BVH file needs at least one joint",
            ));
        }
        let mut count = 0;
        for (j, joint) in self.joints.iter().enumerate() {
            if joint.first_channel != count && !joint.channels.is_empty() {
                return Err(Error::unsupported(
                    path,
                    format!(
                        "joint {j}: first_channel {} but {count} channels precede it",
                        joint.first_channel
                    ),
                ));
            }
            count += joint.channels.len();
            if joint.name.is_empty() && !joint.end_site
                || joint.name.contains(['\n', '\r', '{', '}'])
            {
                return Err(Error::unsupported(
                    path,
                    format!("joint {j}: name {:?} cannot be written in BVH", joint.name),
                ));
            }
        }
        if count != self.channel_count || self.motion.len() != self.frame_count * count {
            return Err(Error::unsupported(
                path,
                format!(
                    "{} motion values for {} frames of {} channels (joints declare {count})",
                    self.motion.len(),
                    self.frame_count,
                    self.channel_count
                ),
            ));
        }
        if let Some(i) = self.motion.iter().position(|v| !v.is_finite()) {
            return Err(Error::unsupported(
                path,
                format!("motion value {i} is {}", self.motion[i]),
            ));
        }
        if !(self.frame_time > 0.0 && self.frame_time.is_finite()) {
            return Err(Error::unsupported(
                path,
                format!("frame time {}", self.frame_time),
            ));
        }
        let has_child = {
            let mut h = vec![false; nj];
            for j in &self.joints {
                if let Some(p) = j.parent {
                    if p < nj {
                        h[p] = true;
                    }
                }
            }
            h
        };

        let mut s = String::with_capacity(64 * nj + self.motion.len() * 12);
        s.push_str("HIERARCHY\n");
        let mut stack: Vec<usize> = Vec::new();
        for (j, joint) in self.joints.iter().enumerate() {
            // Close the subtrees that `j` is not part of.
            while let Some(&top) = stack.last() {
                if Some(top) == joint.parent {
                    break;
                }
                stack.pop();
                let _ = writeln!(s, "{}}}", "\t".repeat(stack.len()));
            }
            if joint.parent != stack.last().copied() {
                return Err(Error::unsupported(
                    path,
                    format!(
                        "joint {j} ({:?}) is not in depth-first order after its parent",
                        joint.name
                    ),
                ));
            }
            let ind = "\t".repeat(stack.len());
            let as_end = joint.end_site
                && joint.channels.is_empty()
                && !has_child[j]
                && joint.parent.is_some();
            if as_end {
                let _ = writeln!(s, "{ind}End Site");
            } else if joint.parent.is_none() {
                let _ = writeln!(s, "{ind}ROOT {}", joint.name);
            } else {
                let _ = writeln!(s, "{ind}JOINT {}", joint.name);
            }
            let _ = writeln!(s, "{ind}{{");
            let o = joint.offset;
            let _ = writeln!(s, "{ind}\tOFFSET {} {} {}", o[0], o[1], o[2]);
            if !as_end {
                let _ = write!(s, "{ind}\tCHANNELS {}", joint.channels.len());
                for c in &joint.channels {
                    s.push(' ');
                    s.push_str(c.name());
                }
                s.push('\n');
            }
            stack.push(j);
        }
        while stack.pop().is_some() {
            let _ = writeln!(s, "{}}}", "\t".repeat(stack.len()));
        }
        let _ = writeln!(
            s,
            "MOTION\nFrames: {}\nFrame Time: {}",
            self.frame_count, self.frame_time
        );
        if count > 0 {
            for row in self.motion.chunks_exact(count) {
                for (i, v) in row.iter().enumerate() {
                    if i > 0 {
                        s.push(' ');
                    }
                    let _ = write!(s, "{v}");
                }
                s.push('\n');
            }
        }
        Ok(s)
    }

    /// Writes [`Bvh::to_text`] to `path` atomically (a temporary file in the same directory,
    /// then a rename): the destination is either untouched or complete.
    ///
    /// # Errors
    /// As [`Bvh::to_text`] (with `path`), and [`Error::Io`].
    pub fn write(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let text = self.to_text().map_err(|e| match e {
            Error::Unsupported { message, .. } => Error::unsupported(path, message),
            other => other,
        })?;
        crate::atomic::write_atomic(path, text.as_bytes())
    }

    /// The same motion with another channel layout (for example every rotation as `"XYZ"`),
    /// position channels read by `mode` and written in the [`PositionMode::Replace`] sense.
    ///
    /// # Errors
    /// As [`Bvh::from_poses`].
    pub fn reordered(&self, layout: &BvhLayout, mode: PositionMode) -> Result<Bvh> {
        let (t, r) = self.local_poses(mode);
        let specs: Vec<BvhJointSpec> = self
            .joints
            .iter()
            .map(|j| BvhJointSpec {
                name: j.name.clone(),
                parent: j.parent,
                offset: Vec3::from(j.offset),
                end_site: j.end_site,
            })
            .collect();
        let source_orders: Vec<Option<[usize; 3]>> = self
            .joints
            .iter()
            .map(|j| {
                let axes: Vec<usize> = j
                    .channels
                    .iter()
                    .filter(|c| c.is_rotation())
                    .map(|c| c.axis())
                    .collect();
                (axes.len() == 3 && axes[0] != axes[1] && axes[1] != axes[2] && axes[0] != axes[2])
                    .then(|| [axes[0], axes[1], axes[2]])
            })
            .collect();
        build(
            &specs,
            self.frame_time,
            self.frame_count,
            &t,
            &r,
            layout,
            Some(&source_orders),
        )
    }

    /// A [`Bvh`] from local poses: `translations` and `rotations` are frame-major
    /// (`[frame * joints.len() + joint]`), unit quaternions `(x, y, z, w)`. Rotations become Euler
    /// angles in degrees in `layout`'s order, made continuous from frame to frame; position
    /// channels hold the local translation (the [`PositionMode::Replace`] reading). Joints are
    /// re-ordered depth-first if needed (children follow their parent's subtree), so the result's
    /// joint `k` may be input joint `order[k]` where `order` is a depth-first walk.
    ///
    /// # Errors
    /// [`Error::Unsupported`] for an invalid rotation order, a parent index not smaller than its
    /// child's, lengths that do not match, non-finite values or a frame time that is not
    /// positive.
    pub fn from_poses(
        joints: &[BvhJointSpec],
        frame_time: f64,
        translations: &[Vec3],
        rotations: &[Quat],
        layout: &BvhLayout,
    ) -> Result<Bvh> {
        let nj = joints.len();
        let frames = rotations.len().checked_div(nj).unwrap_or(0);
        build(
            joints,
            frame_time,
            frames,
            translations,
            rotations,
            layout,
            None,
        )
    }
}

fn build(
    specs: &[BvhJointSpec],
    frame_time: f64,
    frames: usize,
    t: &[Vec3],
    r: &[Quat],
    layout: &BvhLayout,
    source_orders: Option<&[Option<[usize; 3]>]>,
) -> Result<Bvh> {
    let path = Path::new("<bvh>");
    let nj = specs.len();
    if nj == 0 {
        return Err(Error::unsupported(
            path,
            "a BVH file needs at least one joint",
        ));
    }
    if t.len() != frames * nj || r.len() != frames * nj {
        return Err(Error::unsupported(
            path,
            format!(
                "{} translations and {} rotations for {nj} joints: expected the same multiple of {nj}",
                t.len(),
                r.len()
            ),
        ));
    }
    if !(frame_time > 0.0 && frame_time.is_finite()) {
        return Err(Error::unsupported(
            path,
            format!("frame time {frame_time}: expected > 0"),
        ));
    }
    for (j, s) in specs.iter().enumerate() {
        if let Some(p) = s.parent {
            if p >= j {
                return Err(Error::unsupported(
                    path,
                    format!("joint {j}: parent {p} must come before it"),
                ));
            }
        }
        if !s.offset.is_finite() {
            return Err(Error::unsupported(
                path,
                format!("joint {j}: offset {}", s.offset),
            ));
        }
    }
    if let Some(i) = t.iter().position(|v| !v.is_finite()) {
        return Err(Error::unsupported(
            path,
            format!("translation {i} is {}", t[i]),
        ));
    }
    if let Some(i) = r
        .iter()
        .position(|q| !q.is_finite() || q.length_squared() < 1e-24)
    {
        return Err(Error::unsupported(
            path,
            format!("rotation {i} is {}", r[i]),
        ));
    }
    let default_order = match &layout.rotation_order {
        Some(o) => Some(parse_order(o, path)?),
        None => None,
    };

    // Depth-first order (stable: children in index order).
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); nj];
    let mut has_child = vec![false; nj];
    for (j, s) in specs.iter().enumerate() {
        if let Some(p) = s.parent {
            children[p].push(j);
            has_child[p] = true;
        }
    }
    let mut order = Vec::with_capacity(nj);
    let mut stack: Vec<usize> = (0..nj)
        .filter(|&j| specs[j].parent.is_none())
        .rev()
        .collect();
    while let Some(j) = stack.pop() {
        order.push(j);
        stack.extend(children[j].iter().rev());
    }
    let mut new_index = vec![0usize; nj];
    for (k, &j) in order.iter().enumerate() {
        new_index[j] = k;
    }

    let mut joints = Vec::with_capacity(nj);
    let mut seqs: Vec<Option<EulerSequence>> = Vec::with_capacity(nj);
    let mut count = 0;
    for &j in &order {
        let s = &specs[j];
        let end = s.end_site && !has_child[j] && s.parent.is_some();
        let mut channels = Vec::new();
        let mut seq = None;
        if !end {
            let positions = match layout.positions {
                PositionChannels::All => true,
                PositionChannels::Roots => s.parent.is_none(),
                PositionChannels::Animated => {
                    s.parent.is_none()
                        || (0..frames)
                            .any(|f| (t[f * nj + j] - s.offset).abs().max_element() > 1e-9)
                }
            };
            if positions {
                channels.extend((0..3).map(Channel::position));
            }
            let axes = default_order
                .or_else(|| source_orders.and_then(|o| o[j]))
                .unwrap_or([2, 0, 1]);
            channels.extend(axes.iter().map(|&a| Channel::rotation(a)));
            seq = Some(
                EulerSequence::from_axes(axes, true)
                    .map_err(|e| Error::unsupported(path, format!("rotation order: {e}")))?,
            );
        }
        joints.push(BvhJoint {
            name: if end {
                format!("{}_end", specs[s.parent.unwrap_or(0)].name)
            } else {
                s.name.clone()
            },
            parent: s.parent.map(|p| new_index[p]),
            offset: s.offset.to_array(),
            first_channel: count,
            channels,
            end_site: end,
        });
        count += joints.last().map_or(0, |j: &BvhJoint| j.channels.len());
        seqs.push(seq);
    }

    let mut motion = vec![0.0; frames * count];
    let mut angles = vec![[0.0; 3]; frames];
    for (k, &j) in order.iter().enumerate() {
        let joint = &joints[k];
        let mut c = joint.first_channel;
        if joint.channels.len() == 6 {
            for f in 0..frames {
                let v = t[f * nj + j];
                motion[f * count + c..f * count + c + 3].copy_from_slice(&v.to_array());
            }
            c += 3;
        }
        if let Some(seq) = seqs[k] {
            for (f, a) in angles.iter_mut().enumerate() {
                *a = to_euler(seq, r[f * nj + j].normalize()).0;
            }
            euler_make_continuous(seq, &mut angles);
            for (f, a) in angles.iter().enumerate() {
                for i in 0..3 {
                    motion[f * count + c + i] = a[i].to_degrees();
                }
            }
        }
    }
    Ok(Bvh {
        joints,
        frame_time,
        frame_count: frames,
        channel_count: count,
        motion,
        warnings: Vec::new(),
    })
}
