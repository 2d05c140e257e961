//! Cyclic coordinate descent: each joint in turn, from the tip toward the root, takes the
//! rotation within its limit that best brings the effector to the target.
//!
//! A hinge turns about its axis only, by the angle that brings the effector's projection onto
//! the hinge's plane onto the target's (the best a 1-DOF joint can do), clamped on the circle to
//! its range; a 3-DOF joint takes the shortest-arc rotation and is projected onto its limit.
//! Orientation targets contribute the rotation from the tip's orientation to the target's
//! (its twist about the hinge axis, for a hinge), blended with the position step by the weights.
//! One iteration is one sweep over the chain, with one forward-kinematics pass: within a sweep
//! only the effector moves (rigidly with each turned joint), so a sweep costs O(n).

use super::super::prelude::*;
use super::limits::{clamp_circular, twist_angle, wrap_angle};
use super::state::{rotation_of, OUTSIDE};
use super::{IkOptions, JointLimit, Workspace};

/// Signed angle about unit `w` taking `a` to `b`, after projecting both onto the plane normal to
/// `w`; `None` when either projection is (near) zero.
#[inline]
pub(crate) fn plane_angle(w: Vec3, a: Vec3, b: Vec3, tiny: Real) -> Option<Real> {
    let ap = a - w * w.dot(a);
    let bp = b - w * w.dot(b);
    if ap.length_squared() <= tiny * tiny || bp.length_squared() <= tiny * tiny {
        return None;
    }
    Some(w.dot(ap.cross(bp)).atan2(ap.dot(bp)))
}

/// Shortest-arc rotation from `a` to `b` (not unit), `None` when either is (near) zero.
#[inline]
pub(crate) fn arc(a: Vec3, b: Vec3, tiny: Real) -> Option<Quat> {
    let (la, lb) = (a.length(), b.length());
    if la <= tiny || lb <= tiny {
        return None;
    }
    Some(Quat::from_rotation_arc(a / la, b / lb))
}

/// What one joint should do: bring the point `p` to `g` (weight `wp`) and/or turn the rotation
/// `q` to `g` (weight `wr`), all in model space.
#[derive(Clone, Copy)]
pub(crate) struct Goal {
    pub position: Option<(Vec3, Vec3)>,
    pub rotation: Option<(Quat, Quat)>,
    pub wp: Real,
    pub wr: Real,
    pub tiny: Real,
    /// For a hinge: the model-space angle about its axis to turn by, overriding `position` (FABRIK
    /// computes it from several points).
    pub hinge_angle: Option<Real>,
    /// For a 3-DOF joint: the model-space rotation to turn by, overriding `position` (FABRIK
    /// fits it to several points).
    pub ball_turn: Option<Quat>,
}

/// Turns state joint `k` toward `goal` within its limit; returns the model-space rotation the
/// step applied (about the joint's position) so that the caller can move what hangs below.
pub(crate) fn turn_joint(ws: &mut Workspace, k: usize, goal: &Goal) -> Quat {
    let pre = ws.pre_rotation(k);
    let pk = ws.world[k].w_axis.truncate();
    let r = ws.local[k].rotation;
    let reference = ws.reference[k];
    let (wp, wr) = (goal.wp, goal.wr);
    match ws.limits[k] {
        JointLimit::Hinge { axis, min, max } => {
            let sign = if pre.determinant() < 0.0 { -1.0 } else { 1.0 };
            let w = (pre * (reference * axis)).normalize_or_zero();
            let pos = goal.hinge_angle.or_else(|| {
                goal.position
                    .and_then(|(p, g)| plane_angle(w, p - pk, g - pk, goal.tiny))
            });
            let rot = goal
                .rotation
                .map(|(q, g)| twist_angle(g * q.conjugate(), w));
            let step = match (pos, rot) {
                (Some(a), Some(b)) => (wp * a + wr * b) / (wp + wr),
                (Some(a), None) => a,
                (None, Some(b)) => b,
                (None, None) => return Quat::IDENTITY,
            };
            let current = ws.angle[k];
            let new = clamp_circular(current + sign * step, min, max);
            ws.set_hinge(k, new);
            Quat::from_axis_angle(w, sign * wrap_angle(new - current))
        }
        _ => {
            let pos = goal.ball_turn.or_else(|| {
                goal.position
                    .and_then(|(p, g)| arc(p - pk, g - pk, goal.tiny))
            });
            let rot = goal.rotation.map(|(q, g)| {
                let d = g * q.conjugate();
                if d.w < 0.0 {
                    -d
                } else {
                    d
                }
            });
            let world = match (pos, rot) {
                (Some(a), Some(b)) => a.slerp(b, wr / (wp + wr)),
                (Some(a), None) => a,
                (None, Some(b)) => b,
                (None, None) => return Quat::IDENTITY,
            };
            let frame = rotation_of(&pre);
            let local = frame.conjugate() * world * frame;
            let new = ws.project(k, local * r);
            ws.local[k].rotation = new;
            (frame * (new * r.conjugate()) * frame.conjugate()).normalize()
        }
    }
}

/// One sweep for effector `e`: turns the joints from the effector's joint up to the state root.
/// The model matrices are stale afterwards (call `fk`).
pub(crate) fn sweep(ws: &mut Workspace, e: usize) {
    let eff = ws.effectors[e];
    let t = eff.target;
    let mut p = ws.effector_point(e);
    let mut q = if t.rotation.is_some() {
        ws.effector_pose(e).1
    } else {
        Quat::IDENTITY
    };
    let wp = if t.position.is_some() {
        t.position_weight
    } else {
        0.0
    };
    let wr = if t.rotation.is_some() {
        t.rotation_weight
    } else {
        0.0
    };
    if wp + wr == 0.0 {
        return;
    }
    let mut k = eff.joint;
    while k != OUTSIDE {
        let goal = Goal {
            position: t.position.filter(|_| wp > 0.0).map(|g| (p, g)),
            rotation: t.rotation.filter(|_| wr > 0.0).map(|g| (q, g)),
            wp,
            wr,
            tiny: eff.length * 1e-9,
            hinge_angle: None,
            ball_turn: None,
        };
        let pk = ws.world[k].w_axis.truncate();
        let turn = turn_joint(ws, k, &goal);
        p = pk + turn * (p - pk);
        q = (turn * q).normalize();
        k = ws.parent[k];
    }
}

/// CCD until converged, stalled or out of iterations; returns the sweeps done.
pub(crate) fn run(ws: &mut Workspace, options: &IkOptions) -> usize {
    let mut stall = Stall::default();
    for it in 0..options.max_iterations {
        if ws.converged(options.tolerance, options.rotation_tolerance) || stall.check(ws.cost()) {
            return it;
        }
        ws.mark();
        for e in 0..ws.effectors.len() {
            sweep(ws, e);
            ws.fk();
        }
        let cost = ws.cost();
        ws.extrapolate(cost);
    }
    options.max_iterations
}

/// Stops an attempt whose cost has stopped falling (a local minimum, e.g. against a limit):
/// less than 0.1% lower after each of 4 consecutive iterations.
#[derive(Default)]
pub(crate) struct Stall {
    previous: Option<Real>,
    count: usize,
}

impl Stall {
    pub(crate) fn check(&mut self, cost: Real) -> bool {
        if let Some(prev) = self.previous {
            if cost > prev * 0.999 {
                self.count += 1;
            } else {
                self.count = 0;
            }
        }
        self.previous = Some(cost);
        self.count >= 4
    }
}
