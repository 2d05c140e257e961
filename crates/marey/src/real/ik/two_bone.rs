//! [`TwoBoneIk`]: the analytic solver for a chain of three joints (start, mid, end: hip, knee,
//! ankle), as ozz-animation's `IKTwoBoneJob`.
//!
//! Written out, in the start joint's space (so that scaled and mirrored parents work):
//!
//! 1. **Soften**: with `L = l₁ + l₂` and `dₐ = soften · L`, a target distance `d > dₐ` becomes
//!    `dₐ + (L - dₐ)(1 - e^{-(d - dₐ)/(L - dₐ)})`, which approaches `L` smoothly instead of
//!    snapping the knee straight.
//! 2. **Bend** the mid joint about `mid_axis` by the angle `φ` that makes the start-to-end
//!    distance `d`: with `u = start - mid`, `v = end - mid` split along the axis `n`
//!    (`u = uₙ n + u⊥`), `|u - R(φ) v|² = |u|² + |v|² - 2 uₙ vₙ - 2 |u⊥||v⊥| cos(α + φ)`, `α` the
//!    angle from `u⊥` to `v⊥` about `n`; the bend always ends with `α + φ` in `[0, π]`, the knee
//!    bending positively about `mid_axis`.
//! 3. **Aim** the start joint by the shortest arc from the new end to the target.
//! 4. **Pole**: turn about the start-to-target axis until the mid joint lies in the half-plane of
//!    the pole vector (skipped when the pole or the mid joint is on that axis), then **twist** by
//!    `twist` about the same axis.
//! 5. **Weight** slerps both corrections from the identity.
//!
//! The corrections are rotations in each joint's own frame: the new local rotation of a joint is
//! `rotation * correction` ([`TwoBoneIk::solve`] applies them).

use super::super::anim::{Skeleton, Transform};
use super::super::prelude::*;
use super::ccd::arc;
use super::limits::unit_axis;
use super::{Chain, Target, Workspace};

/// The analytic two-bone job: plain fields, as ozz's `IKTwoBoneJob`. All vectors in model space
/// except `mid_axis`, which is in the mid joint's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBoneIk {
    /// Where the end joint should go.
    pub target: Vec3,
    /// The direction the mid joint (knee, elbow) should point to, seen from the start-to-target
    /// axis. `Vec3::Y` by default.
    pub pole: Vec3,
    /// The axis the mid joint bends about, in its own frame (non-zero; normalised). `Vec3::Z` by
    /// default. As in ozz, the knee always ends bent positively about it, seen from the start
    /// side: for a chain bent the right way, `cross(start - mid, end - mid)` (in the mid joint's
    /// frame) is the axis; its opposite flips the knee.
    pub mid_axis: Vec3,
    /// Rotation (radians) of the whole chain about the start-to-target axis, after the pole.
    pub twist: Real,
    /// Soften ratio in `[0, 1]` (clamped): 1 (default) does not soften; below 1 the chain
    /// stretches smoothly toward full extension beyond `soften` of its length.
    pub soften: Real,
    /// Weight of the corrections in `[0, 1]` (clamped); 1 by default.
    pub weight: Real,
}

/// The corrections [`TwoBoneIk`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBoneResult {
    /// Rotation to post-multiply to the start joint's local rotation.
    pub start_correction: Quat,
    /// Rotation to post-multiply to the mid joint's local rotation.
    pub mid_correction: Quat,
    /// Whether the corrected end joint is within [`TwoBoneIk::REACH_TOLERANCE`] of the chain's
    /// length from the target.
    pub reached: bool,
    /// Distance from the corrected end joint to the target (model units).
    pub error: Real,
}

impl Default for TwoBoneIk {
    fn default() -> Self {
        TwoBoneIk {
            target: Vec3::ZERO,
            pole: Vec3::Y,
            mid_axis: Vec3::Z,
            twist: 0.0,
            soften: 1.0,
            weight: 1.0,
        }
    }
}

/// The rotation about the unit `axis` by the angle whose cosine and sine are `c` and `s` (unit
/// length): half-angle formulas, no trigonometry.
#[inline]
fn axis_rotation(axis: Vec3, c: Real, s: Real) -> Quat {
    let ch = (0.5 * (1.0 + c)).max(0.0).sqrt();
    let sh = (0.5 * (1.0 - c)).max(0.0).sqrt();
    let sh = if s < 0.0 { -sh } else { sh };
    Quat::from_xyzw(axis.x * sh, axis.y * sh, axis.z * sh, ch)
}

fn safe_axis_angle(axis: Vec3, angle: Real) -> Quat {
    if angle == 0.0 {
        Quat::IDENTITY
    } else {
        Quat::from_axis_angle(axis, angle)
    }
}

impl TwoBoneIk {
    /// `reached` when the error is at most this fraction of the chain's length.
    pub const REACH_TOLERANCE: Real = 1e-4;

    /// The job for this target, with the defaults.
    #[must_use]
    pub fn new(target: Vec3) -> TwoBoneIk {
        TwoBoneIk {
            target,
            ..TwoBoneIk::default()
        }
    }

    fn check(&self) -> Result<Vec3> {
        check_finite("target", &self.target.to_array())?;
        check_finite("pole", &self.pole.to_array())?;
        check_finite("mid_axis", &self.mid_axis.to_array())?;
        check_finite("twist", &[self.twist])?;
        check_finite("soften", &[self.soften])?;
        check_finite("weight", &[self.weight])?;
        unit_axis("mid_axis", self.mid_axis)
    }

    /// Runs on the model matrices of the three joints (the end need not be the mid joint's
    /// child, nor the mid the start's, as in ozz).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite field or matrix; [`Error::Degenerate`] `"mid_axis"`
    /// for a zero axis.
    pub fn run(&self, start: &Mat4, mid: &Mat4, end: &Mat4) -> Result<TwoBoneResult> {
        let mid_axis = self.check()?;
        for (what, m) in [("start", start), ("mid", mid), ("end", end)] {
            check_finite(what, &m.to_cols_array())?;
        }
        Ok(self.run_unchecked(start, mid, end, mid_axis))
    }

    #[inline]
    fn run_unchecked(&self, start: &Mat4, mid: &Mat4, end: &Mat4, mid_axis: Vec3) -> TwoBoneResult {
        let end_pos = end.w_axis.truncate();
        let identity = TwoBoneResult {
            start_correction: Quat::IDENTITY,
            mid_correction: Quat::IDENTITY,
            reached: false,
            error: (end_pos - self.target).length(),
        };
        let det = start.determinant();
        let mid_det = Mat3::from_mat4(*mid).determinant();
        if det.abs() < 1e-12 || !det.is_finite() || mid_det.abs() < 1e-12 {
            return identity;
        }
        let inv = start.inverse();
        let m = inv.transform_point3(mid.w_axis.truncate());
        let e = inv.transform_point3(end_pos);
        let t = inv.transform_point3(self.target);
        // The mid axis in start space; a mirroring map between the two frames flips the sense.
        let n = inv.transform_vector3(mid.transform_vector3(mid_axis));
        let sense = if (mid_det < 0.0) != (det < 0.0) {
            -1.0
        } else {
            1.0
        };
        let n = n.normalize_or_zero();
        let (u, v) = (-m, e - m);
        let (l1, l2) = (u.length(), v.length());
        let length = l1 + l2;
        let tiny = length * 1e-7 + Real::MIN_POSITIVE;
        // 1. Soften.
        let mut d = t.length();
        let soften = self.soften.clamp(0.0, 1.0);
        let da = soften * length;
        let ds = length - da;
        if d > da && ds > tiny {
            d = da + ds * (1.0 - (-(d - da) / ds).exp());
        }
        // 2. Bend.
        let (un, vn) = (n.dot(u), n.dot(v));
        let (up, vp) = (u - n * un, v - n * vn);
        let (lup, lvp) = (up.length(), vp.length());
        // cos and sin of φ = β - α from those of β (law of cosines) and α (the current angle),
        // without trigonometry.
        let (cphi, sphi) = if lup > tiny && lvp > tiny && n != Vec3::ZERO {
            let c =
                ((l1 * l1 + l2 * l2 - d * d - 2.0 * un * vn) / (2.0 * lup * lvp)).clamp(-1.0, 1.0);
            let sb = (1.0 - c * c).max(0.0).sqrt();
            let k = 1.0 / (lup * lvp);
            let (ca, sa) = (up.dot(vp) * k, n.dot(up.cross(vp)) * k);
            (c * ca + sb * sa, sb * ca - c * sa)
        } else {
            (1.0, 0.0)
        };
        let weight = self.weight.clamp(0.0, 1.0);
        let bend = axis_rotation(n, cphi, sphi);
        let e1 = m + bend * v;
        // 3. Aim.
        let lt = t.length();
        let aim = arc(e1, t, tiny).unwrap_or(Quat::IDENTITY);
        // 4. Pole and twist about the start-to-target axis.
        let mut start_q = aim;
        if lt > tiny {
            let a = t / lt;
            let m1 = aim * m;
            let pole = inv.transform_vector3(self.pole);
            let mp = m1 - a * a.dot(m1);
            let pp = pole - a * a.dot(pole);
            let (lmp, lpp) = (mp.length(), pp.length());
            if lmp > tiny && lpp > tiny {
                let k = 1.0 / (lmp * lpp);
                let turn = axis_rotation(a, mp.dot(pp) * k, a.dot(mp.cross(pp)) * k);
                start_q = turn * start_q;
            }
            start_q = safe_axis_angle(a, self.twist) * start_q;
        }
        // 5. Weight.
        let (start_w, bend_w, mid_q) = if weight < 1.0 {
            let phi = sphi.atan2(cphi) * weight;
            (
                Quat::IDENTITY.slerp(start_q, weight),
                safe_axis_angle(n, phi),
                safe_axis_angle(mid_axis, sense * phi),
            )
        } else {
            (start_q, bend, axis_rotation(mid_axis, cphi, sense * sphi))
        };
        let final_end = start_w * (m + bend_w * v);
        let error = (start.transform_point3(final_end) - self.target).length();
        let model_length = (mid.w_axis - start.w_axis).truncate().length()
            + (end.w_axis - mid.w_axis).truncate().length();
        TwoBoneResult {
            start_correction: start_w,
            mid_correction: mid_q,
            reached: error <= Self::REACH_TOLERANCE * model_length,
            error,
        }
    }

    /// Solves a chain of exactly three joints of a skeleton: writes the new local rotations of
    /// the start, mid and end joints to `out` (the end's unchanged), each projected onto its
    /// joint's limit (so with limits the target may be missed: `reached` and `error` are those
    /// of the returned pose). `pose` and `root` as in [`solve`](super::solve()).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] `"chain"` unless the chain has 3 joints; [`Error::Length`] for
    /// `pose` or `out` (3 items); the errors of [`run`](Self::run).
    pub fn solve(
        &self,
        skeleton: &Skeleton,
        chain: &Chain,
        pose: &[Transform],
        root: Mat4,
        workspace: &mut Workspace,
        out: &mut [Quat],
    ) -> Result<TwoBoneResult> {
        let mid_axis = self.check()?;
        if chain.len() != 3 {
            return Err(Error::InvalidArgument {
                what: "chain",
                message: format!("the two-bone solver needs 3 joints, got {}", chain.len()),
            });
        }
        check_len("out", out.len(), 3, false)?;
        check_finite("root", &root.to_cols_array())?;
        let ws = workspace;
        ws.load(
            skeleton,
            &[(chain, Target::position(self.target), 1.0)],
            pose,
            root,
        )?;
        let mut result = self.run_unchecked(&ws.world[0], &ws.world[1], &ws.world[2], mid_axis);
        for (k, c) in [result.start_correction, result.mid_correction]
            .into_iter()
            .enumerate()
        {
            let r = (ws.local[k].rotation * c).normalize();
            ws.set(k, r);
        }
        ws.fk();
        for (o, t) in out.iter_mut().zip(&ws.local) {
            *o = t.rotation;
        }
        result.error = (ws.world[2].w_axis.truncate() - self.target).length();
        result.reached = result.error <= Self::REACH_TOLERANCE * ws.effectors[0].length;
        Ok(result)
    }
}
