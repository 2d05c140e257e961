//! Skeletons in two tiers: the editable [`RawSkeleton`] that importers fill, and the flat,
//! validated runtime [`Skeleton`] that sampling, blending and forward kinematics read.
//!
//! ```
//! use marey::f64::anim::{RawJoint, RawSkeleton, Skeleton, NO_PARENT};
//! use marey::f64::Vec3;
//! // Raw order as a file might give it: the root last.
//! let mut raw = RawSkeleton::default();
//! raw.joints.push(RawJoint::new("hand").with_translation(Vec3::X));
//! raw.joints.push(RawJoint::new("arm").with_children(vec![0]));
//! raw.joints.push(RawJoint::new("root").with_children(vec![1]));
//! let (skeleton, warnings) = Skeleton::from_raw(&raw).unwrap();
//! assert!(warnings.is_empty());
//! assert_eq!(skeleton.names(), ["root", "arm", "hand"]);
//! assert_eq!(skeleton.parents(), [NO_PARENT, 0, 1]);
//! assert_eq!(skeleton.find("hand"), Some(2));
//! assert_eq!(skeleton.raw_index(2), 0); // runtime 2 is raw joint 0
//! assert_eq!(skeleton.from_raw_index(0), Some(2));
//! ```

use super::super::prelude::*;
use super::clip::normalized;
use super::{Transform, Warning, UNIT_TOLERANCE};

/// The parent index of a root joint in [`Skeleton::parents`].
pub const NO_PARENT: i16 = -1;

/// The most joints a [`Skeleton`] holds: parent indices are `i16`, as in ozz-animation.
pub const MAX_JOINTS: usize = i16::MAX as usize;

/// One joint of a [`RawSkeleton`]: a name, the raw indices of its children, and its rest pose
/// relative to its parent (`T * R * S`, glTF's node TRS).
#[derive(Clone, Debug, PartialEq)]
pub struct RawJoint {
    /// The joint's name (need not be unique, may be empty).
    pub name: String,
    /// Indices into [`RawSkeleton::joints`] of this joint's children, in the order the
    /// depth-first runtime order visits them.
    pub children: Vec<usize>,
    /// Rest translation relative to the parent.
    pub translation: Vec3,
    /// Rest rotation relative to the parent, a quaternion `(x, y, z, w)` (normalised by the builder).
    pub rotation: Quat,
    /// Rest scale relative to the parent.
    pub scale: Vec3,
}

impl RawJoint {
    /// A joint with this name, no children and the identity rest pose.
    #[must_use]
    pub fn new(name: impl Into<String>) -> RawJoint {
        RawJoint {
            name: name.into(),
            children: Vec::new(),
            translation: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            scale: Vec3::ONE,
        }
    }

    /// The same joint with these children (raw indices).
    #[must_use]
    pub fn with_children(mut self, children: Vec<usize>) -> RawJoint {
        self.children = children;
        self
    }

    /// The same joint with this rest translation.
    #[must_use]
    pub fn with_translation(mut self, translation: Vec3) -> RawJoint {
        self.translation = translation;
        self
    }

    /// The same joint with this rest rotation.
    #[must_use]
    pub fn with_rotation(mut self, rotation: Quat) -> RawJoint {
        self.rotation = rotation;
        self
    }

    /// The same joint with this rest scale.
    #[must_use]
    pub fn with_scale(mut self, scale: Vec3) -> RawJoint {
        self.scale = scale;
        self
    }
}

/// An editable skeleton: joints in any order (the source's order: glTF node indices, BVH joint
/// order), linked by [`RawJoint::children`]. Every joint that is nobody's child is a root; there
/// may be several.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawSkeleton {
    /// The joints, in raw (source) order.
    pub joints: Vec<RawJoint>,
}

impl RawSkeleton {
    /// The parent of every raw joint (`None` for roots), after checking the rules of
    /// [`validate`](Self::validate).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn parents(&self) -> Result<Vec<Option<usize>>> {
        let n = self.joints.len();
        if n > MAX_JOINTS {
            return Err(Error::Length {
                what: "joints",
                expected: format!("at most {MAX_JOINTS}"),
                found: n,
            });
        }
        let mut parent = vec![None; n];
        for (j, joint) in self.joints.iter().enumerate() {
            for (what, v) in [
                ("rest translation", joint.translation),
                ("rest scale", joint.scale),
            ] {
                check_finite(what, &v.to_array()).map_err(|e| at_joint(e, j))?;
            }
            check_finite("rest rotation", &joint.rotation.to_array())
                .map_err(|e| at_joint(e, j))?;
            if joint.rotation.length_squared() == 0.0 {
                return Err(Error::Degenerate {
                    what: "rest rotation",
                    index: j,
                    detail: "zero norm".into(),
                });
            }
            for &c in &joint.children {
                let message = if c >= n {
                    format!("joint {j} lists child {c}, but the skeleton has {n} joints")
                } else if c == j {
                    format!("joint {j} lists itself as its child (a cycle)")
                } else if parent[c] == Some(j) {
                    format!("joint {j} lists child {c} twice (two parents)")
                } else if let Some(p) = parent[c] {
                    format!("joint {c} has two parents, {p} and {j}")
                } else {
                    parent[c] = Some(j);
                    continue;
                };
                return Err(Error::InvalidArgument {
                    what: "children",
                    message,
                });
            }
        }
        // With at most one parent each, a joint not reached from a root lies on a cycle.
        let mut reached = vec![false; n];
        let mut stack: Vec<usize> = (0..n).filter(|&j| parent[j].is_none()).collect();
        while let Some(j) = stack.pop() {
            reached[j] = true;
            stack.extend_from_slice(&self.joints[j].children);
        }
        if let Some(j) = reached.iter().position(|r| !r) {
            return Err(Error::InvalidArgument {
                what: "children",
                message: format!("joint {j} lies on a cycle of parents (no root above it)"),
            });
        }
        Ok(parent)
    }

    /// Checks the rules the builder needs:
    ///
    /// 1. at most [`MAX_JOINTS`] joints;
    /// 2. rest translation, rotation and scale finite, rest rotation non-zero;
    /// 3. every child index in range and not the joint itself;
    /// 4. no joint listed as a child twice (two parents, or the same parent twice);
    /// 5. no cycles: every joint reached from a root (a joint that is nobody's child).
    ///
    /// Names are free (empty or repeated names are allowed).
    ///
    /// # Errors
    /// [`Error::Length`] (rule 1), [`Error::NonFinite`] / [`Error::Degenerate`] naming the raw
    /// joint index (rule 2), [`Error::InvalidArgument`] `"children"` (rules 3 to 5).
    pub fn validate(&self) -> Result<()> {
        self.parents().map(|_| ())
    }
}

fn at_joint(e: Error, joint: usize) -> Error {
    match e {
        Error::NonFinite { what, value, .. } => Error::NonFinite {
            what,
            index: joint,
            value,
        },
        other => other,
    }
}

/// The runtime skeleton: joints flat, in depth-first order (roots in raw order, children in their
/// listed order), so every parent precedes its children and the subtree of joint `i` is the
/// contiguous range `i..subtree_end(i)`. Immutable; built once by [`Skeleton::from_raw`].
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    parents: Vec<i16>,
    names: Vec<String>,
    rest: Vec<Transform>,
    to_raw: Vec<usize>,
    from_raw: Vec<usize>,
    subtree_end: Vec<usize>,
    /// The joints ordered by depth (roots first, then their children, ...; depth-first order
    /// within a depth): the order forward kinematics computes them in, so that consecutive
    /// joints do not wait on each other (see `fk.rs`).
    by_depth: Vec<u16>,
}

impl Skeleton {
    /// Builds the runtime skeleton from a raw one. Rest rotations are normalised; those whose norm
    /// was off by more than [`UNIT_TOLERANCE`] are reported as [`Warning`]s.
    ///
    /// # Errors
    /// Any broken rule of [`RawSkeleton::validate`].
    pub fn from_raw(raw: &RawSkeleton) -> Result<(Skeleton, Vec<Warning>)> {
        let parent = raw.parents()?;
        let n = raw.joints.len();
        let mut to_raw = Vec::with_capacity(n);
        let mut from_raw = vec![usize::MAX; n];
        let mut stack: Vec<usize> = (0..n).rev().filter(|&j| parent[j].is_none()).collect();
        while let Some(j) = stack.pop() {
            from_raw[j] = to_raw.len();
            to_raw.push(j);
            stack.extend(raw.joints[j].children.iter().rev());
        }
        let mut warnings = Vec::new();
        let mut skeleton = Skeleton {
            parents: Vec::with_capacity(n),
            names: Vec::with_capacity(n),
            rest: Vec::with_capacity(n),
            subtree_end: (1..=n).collect(),
            by_depth: Vec::new(),
            to_raw,
            from_raw,
        };
        for &j in &skeleton.to_raw {
            let joint = &raw.joints[j];
            let p = parent[j].map_or(NO_PARENT, |p| skeleton.from_raw[p] as i16);
            skeleton.parents.push(p);
            skeleton.names.push(joint.name.clone());
            let norm = joint.rotation.length();
            if (norm - 1.0).abs() > UNIT_TOLERANCE {
                warnings.push(Warning::NonUnitQuat {
                    what: "rest rotation",
                    joint: j,
                    key: 0,
                    norm: wide(norm),
                });
            }
            skeleton.rest.push(Transform {
                rotation: normalized(joint.rotation, norm),
                translation: joint.translation,
                scale: joint.scale,
            });
        }
        for i in (0..n).rev() {
            if let Some(p) = skeleton.parent(i) {
                skeleton.subtree_end[p] = skeleton.subtree_end[p].max(skeleton.subtree_end[i]);
            }
        }
        let mut depth = vec![0usize; n];
        for i in 0..n {
            if let Some(p) = skeleton.parent(i) {
                depth[i] = depth[p] + 1;
            }
        }
        // `raw.parents()` limits skeletons to i16 indices, so every index fits in u16.
        skeleton.by_depth = (0..n as u16).collect();
        skeleton.by_depth.sort_by_key(|&i| depth[i as usize]);
        Ok((skeleton, warnings))
    }

    /// The number of joints.
    #[must_use]
    pub fn num_joints(&self) -> usize {
        self.parents.len()
    }

    /// The parent of every joint (runtime indices), [`NO_PARENT`] for roots; `parents[i] < i`.
    #[must_use]
    pub fn parents(&self) -> &[i16] {
        &self.parents
    }

    /// The parent of joint `i`, `None` for a root or an index out of range.
    #[must_use]
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.parents.get(i).and_then(|&p| usize::try_from(p).ok())
    }

    /// The children of joint `i` in order (empty for a leaf or an index out of range).
    pub fn children(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let end = self.subtree_end.get(i).copied().unwrap_or(0);
        (i + 1..end).filter(move |&c| self.parents[c] as usize == i)
    }

    /// One past the last joint of the subtree rooted at `i`: the subtree is `i..subtree_end(i)`.
    ///
    /// # Panics
    /// If `i >= num_joints()`.
    #[must_use]
    pub fn subtree_end(&self, i: usize) -> usize {
        self.subtree_end[i]
    }

    /// The joints ordered by depth, each after its parent (the order of
    /// [`local_to_model`](super::local_to_model)'s work).
    #[must_use]
    pub fn by_depth(&self) -> &[u16] {
        &self.by_depth
    }

    /// The joint names, in runtime order.
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The name of joint `i`, `None` out of range.
    #[must_use]
    pub fn name(&self, i: usize) -> Option<&str> {
        self.names.get(i).map(String::as_str)
    }

    /// The runtime index of the first joint (in runtime order) with this name.
    #[must_use]
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The rest pose (local transforms), one per joint in runtime order; rotations are unit.
    #[must_use]
    pub fn rest_pose(&self) -> &[Transform] {
        &self.rest
    }

    /// The raw index (in [`RawSkeleton::joints`]) of runtime joint `i`.
    ///
    /// # Panics
    /// If `i >= num_joints()`.
    #[must_use]
    pub fn raw_index(&self, i: usize) -> usize {
        self.to_raw[i]
    }

    /// The runtime index of raw joint `raw`, `None` out of range.
    #[must_use]
    pub fn from_raw_index(&self, raw: usize) -> Option<usize> {
        self.from_raw.get(raw).copied()
    }

    /// The raw index of every runtime joint (runtime order to raw order).
    #[must_use]
    pub fn raw_order(&self) -> &[usize] {
        &self.to_raw
    }
}
