//! [`Chain`]: the joints from a root joint down to a tip joint, with a [`JointLimit`] and a
//! reference rotation for each.

use super::super::anim::{Skeleton, Transform};
use super::super::prelude::*;
use super::JointLimit;

/// A chain of joints of one [`Skeleton`]: `root`, its descendants on the way down, and `tip`, in
/// that order (runtime indices; each joint is the parent of the next). Every joint carries a
/// [`JointLimit`] ([`JointLimit::Free`] unless set) that applies to its deviation from its
/// reference rotation (the skeleton's rest rotation unless set), see [`limits`](super::limits).
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    joints: Vec<usize>,
    reference: Vec<Quat>,
    limits: Vec<JointLimit>,
}

fn invalid(what: &'static str, message: String) -> Error {
    Error::InvalidArgument { what, message }
}

impl Chain {
    /// The chain from `root` down to `tip` (runtime joint indices; `root == tip` gives a chain of
    /// one joint), free joints, references from the rest pose.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] `"root"` / `"tip"` for an index out of range, `"tip"` when `tip`
    /// does not descend from `root`.
    pub fn new(skeleton: &Skeleton, root: usize, tip: usize) -> Result<Chain> {
        let n = skeleton.num_joints();
        for (what, j) in [("root", root), ("tip", tip)] {
            if j >= n {
                return Err(invalid(
                    what,
                    format!("joint {j} out of range for {n} joints"),
                ));
            }
        }
        let mut joints = vec![tip];
        let mut j = tip;
        while j != root {
            match skeleton.parent(j) {
                Some(p) => {
                    joints.push(p);
                    j = p;
                }
                None => {
                    return Err(invalid(
                        "tip",
                        format!("joint {tip} does not descend from root joint {root}"),
                    ))
                }
            }
        }
        joints.reverse();
        let rest = skeleton.rest_pose();
        Ok(Chain {
            reference: joints.iter().map(|&j| rest[j].rotation).collect(),
            limits: vec![JointLimit::Free; joints.len()],
            joints,
        })
    }

    /// The same chain with these limits, one per joint (root first), each checked by
    /// [`JointLimit::validated`].
    ///
    /// # Errors
    /// [`Error::Length`] `"limits"` unless there is one per joint; the first error of
    /// [`JointLimit::validated`].
    pub fn with_limits(mut self, limits: &[JointLimit]) -> Result<Chain> {
        check_len("limits", limits.len(), self.joints.len(), true)?;
        for i in 0..self.joints.len() {
            self.limits[i] = limits[if limits.len() == 1 { 0 } else { i }].validated()?;
        }
        Ok(self)
    }

    /// The same chain with the limit of its joint number `i` (0 = root) replaced.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] `"index"` out of range; errors of [`JointLimit::validated`].
    pub fn with_limit(mut self, i: usize, limit: JointLimit) -> Result<Chain> {
        if i >= self.joints.len() {
            return Err(invalid(
                "index",
                format!(
                    "joint {i} out of range for a chain of {}",
                    self.joints.len()
                ),
            ));
        }
        self.limits[i] = limit.validated()?;
        Ok(self)
    }

    /// The same chain with these reference rotations (one per joint), normalised.
    ///
    /// # Errors
    /// [`Error::Length`], [`Error::NonFinite`] or [`Error::Degenerate`] `"reference"`.
    pub fn with_references(mut self, reference: &[Quat]) -> Result<Chain> {
        check_len("reference", reference.len(), self.joints.len(), false)?;
        for (i, q) in reference.iter().enumerate() {
            check_finite("reference", &q.to_array()).map_err(|_| Error::NonFinite {
                what: "reference",
                index: i,
                value: f64::NAN,
            })?;
            if q.length_squared() < 1e-12 {
                return Err(Error::Degenerate {
                    what: "reference",
                    index: i,
                    detail: "zero norm".into(),
                });
            }
            self.reference[i] = q.normalize();
        }
        Ok(self)
    }

    /// The runtime joint indices, root first.
    #[must_use]
    pub fn joints(&self) -> &[usize] {
        &self.joints
    }

    /// The number of joints (at least 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// Always false: a chain has at least one joint.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// The root joint.
    #[must_use]
    pub fn root(&self) -> usize {
        self.joints[0]
    }

    /// The tip joint.
    #[must_use]
    pub fn tip(&self) -> usize {
        self.joints[self.joints.len() - 1]
    }

    /// The limit of each joint, root first.
    #[must_use]
    pub fn limits(&self) -> &[JointLimit] {
        &self.limits
    }

    /// The reference rotation of each joint, root first.
    #[must_use]
    pub fn references(&self) -> &[Quat] {
        &self.reference
    }

    /// The local rotation of chain joint `i` projected onto its limit.
    #[must_use]
    pub fn project(&self, i: usize, r: Quat) -> Quat {
        let reference = self.reference[i];
        reference * self.limits[i].project(reference.conjugate() * r)
    }

    /// The largest angle (radians) by which one of `rotations` (one local rotation per chain
    /// joint) lies outside its joint's limit: 0 when all are within.
    ///
    /// # Errors
    /// [`Error::Length`] `"rotations"`.
    pub fn violation(&self, rotations: &[Quat]) -> Result<Real> {
        check_len("rotations", rotations.len(), self.joints.len(), false)?;
        Ok((0..self.len())
            .map(|i| {
                let d = self.reference[i].conjugate() * rotations[i].normalize();
                self.limits[i].violation(d)
            })
            .fold(0.0, Real::max))
    }

    /// Writes `rotations` (one per chain joint) into the pose.
    ///
    /// # Errors
    /// [`Error::Length`] `"rotations"`; [`Error::InvalidArgument`] `"pose"` if a chain joint is
    /// out of the pose's range.
    pub fn apply(&self, rotations: &[Quat], pose: &mut [Transform]) -> Result<()> {
        check_len("rotations", rotations.len(), self.joints.len(), false)?;
        self.check_pose(pose.len())?;
        for (&j, &r) in self.joints.iter().zip(rotations) {
            pose[j].rotation = r;
        }
        Ok(())
    }

    /// Reads the chain joints' local rotations from a pose.
    ///
    /// # Errors
    /// As [`apply`](Self::apply).
    pub fn rotations(&self, pose: &[Transform], out: &mut [Quat]) -> Result<()> {
        check_len("out", out.len(), self.joints.len(), false)?;
        self.check_pose(pose.len())?;
        for (o, &j) in out.iter_mut().zip(&self.joints) {
            *o = pose[j].rotation;
        }
        Ok(())
    }

    fn check_pose(&self, n: usize) -> Result<()> {
        match self.joints.iter().find(|&&j| j >= n) {
            Some(j) => Err(invalid(
                "pose",
                format!("chain joint {j} out of range for a pose of {n} joints"),
            )),
            None => Ok(()),
        }
    }

    /// Checks that the chain belongs to `skeleton` (joints in range, each the parent of the next).
    pub(crate) fn check_skeleton(&self, skeleton: &Skeleton) -> Result<()> {
        self.check_pose(skeleton.num_joints())?;
        for w in self.joints.windows(2) {
            if skeleton.parent(w[1]) != Some(w[0]) {
                return Err(invalid(
                    "chain",
                    format!(
                        "joint {} is not the parent of joint {} in this skeleton",
                        w[0], w[1]
                    ),
                ));
            }
        }
        Ok(())
    }
}
