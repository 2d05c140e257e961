//! [`AimIk`]: turns one joint so that a forward axis points at a target (look-at), as
//! ozz-animation's `IKAimJob`.
//!
//! In the joint's space (`t` the target, `a` the unit forward axis, `o` the offset of the aiming
//! point, e.g. the eyes from the head joint): the ray from `o` along `a` passes through `t` after
//! a rotation `R` when `R` maps `v = o⊥ + u a` onto `t`, with `o⊥ = o - (o·a) a` and
//! `u = √(|t|² - |o⊥|²)`. The shortest arc from `v` to `t` does it; then a turn about `t`'s axis
//! (which keeps the ray on the target) brings the up axis into the half-plane of the pole, then
//! `twist` turns about the same axis, and `weight` slerps the correction from the identity.
//! When the target lies inside the offset's circle (`|t| < |o⊥|`) no ray reaches it: the joint
//! turns as far as it can (`u = 0`) and `reached` is false.

use super::super::anim::{Skeleton, Transform};
use super::super::prelude::*;
use super::ccd::{arc, plane_angle};
use super::limits::unit_axis;
use super::{Chain, Target, Workspace};

/// The aim job: plain fields, as ozz's `IKAimJob`. `forward`, `up` and `offset` are in the
/// joint's frame; `target` and `pole` in model space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AimIk {
    /// The point to aim at.
    pub target: Vec3,
    /// The joint's forward axis (non-zero; normalised). `Vec3::X` by default.
    pub forward: Vec3,
    /// The joint's up axis, turned toward the pole (normalised; zero disables). `Vec3::Y` by
    /// default.
    pub up: Vec3,
    /// The direction the up axis should point to, around the aiming axis. `Vec3::Y` by default.
    pub pole: Vec3,
    /// Rotation (radians) about the joint-to-target axis, after the pole.
    pub twist: Real,
    /// Where the aiming ray starts, in the joint's frame (zero: the joint's origin).
    pub offset: Vec3,
    /// Weight of the correction in `[0, 1]` (clamped); 1 by default.
    pub weight: Real,
}

/// The correction [`AimIk`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AimResult {
    /// Rotation to post-multiply to the joint's local rotation.
    pub correction: Quat,
    /// Whether the forward ray passes through the target (false when the target is inside the
    /// offset, at the joint, or when `weight < 1` or a limit stopped the joint).
    pub reached: bool,
    /// The angle (radians) left between the forward ray (from `offset` along `forward`, in
    /// model space, after the correction) and the direction from the ray's start to the
    /// target; 0 when the target is at the ray's start. For [`AimIk::solve`], the ray of the
    /// joint with its new local rotation; for [`AimIk::run`], of the joint's frame turned by
    /// the correction (`joint * correction`).
    pub error: Real,
}

impl Default for AimIk {
    fn default() -> Self {
        AimIk {
            target: Vec3::X,
            forward: Vec3::X,
            up: Vec3::Y,
            pole: Vec3::Y,
            twist: 0.0,
            offset: Vec3::ZERO,
            weight: 1.0,
        }
    }
}

impl AimIk {
    /// The job for this target, with the defaults.
    #[must_use]
    pub fn new(target: Vec3) -> AimIk {
        AimIk {
            target,
            ..AimIk::default()
        }
    }

    fn check(&self) -> Result<Vec3> {
        for (what, v) in [
            ("target", self.target),
            ("forward", self.forward),
            ("up", self.up),
            ("pole", self.pole),
            ("offset", self.offset),
        ] {
            check_finite(what, &v.to_array())?;
        }
        check_finite("twist", &[self.twist])?;
        check_finite("weight", &[self.weight])?;
        unit_axis("forward", self.forward)
    }

    /// Runs on the joint's model matrix.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite field or matrix; [`Error::Degenerate`] `"forward"`
    /// for a zero forward axis.
    pub fn run(&self, joint: &Mat4) -> Result<AimResult> {
        let forward = self.check()?;
        check_finite("joint", &joint.to_cols_array())?;
        let (correction, reached) = self.run_unchecked(joint, forward);
        Ok(AimResult {
            correction,
            reached,
            error: self.error(&(*joint * Mat4::from_quat(correction))),
        })
    }

    /// The correction, and whether the ray reaches the target.
    fn run_unchecked(&self, joint: &Mat4, a: Vec3) -> (Quat, bool) {
        let none = (Quat::IDENTITY, false);
        let det = joint.determinant();
        if det.abs() < 1e-12 || !det.is_finite() {
            return none;
        }
        let inv = joint.inverse();
        let t = inv.transform_point3(self.target);
        let lt = t.length();
        let tiny = 1e-9 * (lt + self.offset.length()) + Real::MIN_POSITIVE;
        if lt <= tiny {
            return none;
        }
        let o_perp = self.offset - a * a.dot(self.offset);
        let inside = lt * lt - o_perp.length_squared();
        let u = inside.max(0.0).sqrt();
        let v = o_perp + a * u;
        let mut q = arc(v, t, tiny).unwrap_or(Quat::IDENTITY);
        let axis = t / lt;
        let up = q * self.up.normalize_or_zero();
        let pole = inv.transform_vector3(self.pole);
        if let Some(angle) = plane_angle(axis, up, pole, tiny) {
            q = Quat::from_axis_angle(axis, angle) * q;
        }
        if self.twist != 0.0 {
            q = Quat::from_axis_angle(axis, self.twist) * q;
        }
        let weight = self.weight.clamp(0.0, 1.0);
        if weight < 1.0 {
            q = Quat::IDENTITY.slerp(q, weight);
        }
        (q.normalize(), inside >= 0.0 && weight >= 1.0)
    }

    /// [`AimResult::error`] for the joint's model matrix `joint`.
    fn error(&self, joint: &Mat4) -> Real {
        let from = joint.transform_point3(self.offset);
        let ray = joint.transform_vector3(self.forward);
        let to = self.target - from;
        if ray.length_squared() == 0.0 || to.length_squared() == 0.0 {
            0.0
        } else {
            // atan2 of sine and cosine: exact near 0, where acos of the cosine loses half the
            // digits.
            ray.cross(to).length().atan2(ray.dot(to))
        }
    }

    /// Aims the single joint of `chain` (a chain of one joint, whose limit is honoured): writes
    /// its new local rotation to `out[0]`. `pose` and `root` as in [`solve`](super::solve()).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] `"chain"` unless the chain has 1 joint; [`Error::Length`] for
    /// `pose` or `out`; the errors of [`run`](Self::run).
    pub fn solve(
        &self,
        skeleton: &Skeleton,
        chain: &Chain,
        pose: &[Transform],
        root: Mat4,
        workspace: &mut Workspace,
        out: &mut [Quat],
    ) -> Result<AimResult> {
        let forward = self.check()?;
        if chain.len() != 1 {
            return Err(Error::InvalidArgument {
                what: "chain",
                message: format!(
                    "the aim solver turns 1 joint, got a chain of {}",
                    chain.len()
                ),
            });
        }
        check_len("out", out.len(), 1, false)?;
        check_finite("root", &root.to_cols_array())?;
        let ws = workspace;
        ws.load(
            skeleton,
            &[(chain, Target::position(self.target), 1.0)],
            pose,
            root,
        )?;
        let (correction, mut reached) = self.run_unchecked(&ws.world[0], forward);
        let wanted = (ws.local[0].rotation * correction).normalize();
        let r = ws.project(0, wanted);
        if super::limits::angle_between(r, wanted) > 1e-6 {
            reached = false;
        }
        out[0] = r;
        let joint = Transform {
            rotation: r,
            ..ws.local[0]
        };
        Ok(AimResult {
            correction,
            reached,
            error: self.error(&(ws.base * joint.to_mat4())),
        })
    }
}
