//! FABRIK, forward and backward reaching inverse kinematics (Aristidou and Lasenby 2011), with
//! joint limits.
//!
//! Each iteration: the **forward** pass puts the effector on the target and walks to the root,
//! placing each joint at its bone's length from the one below, on the line toward where it was;
//! the **backward** pass fixes the root and walks to the tip, and this is where the constraint
//! extension of the paper acts: each joint takes the rotation *within its limit* that points its
//! bone at the position the forward pass chose for the next joint (a hinge: the best angle about
//! its axis, i.e. the paper's projection onto the hinge's plane; a cone or Euler box: the shortest
//! arc projected onto the limit), and the next joint is placed by forward kinematics from it. So
//! after every iteration the positions are those of a pose within the limits.
//!
//! A rotation target is met by the tip joint alone, after the positions (FABRIK moves points, not
//! frames). Chains only: several effectors are solved one chain after the other.

use super::super::prelude::*;
use super::ccd::{turn_joint, Goal, Stall};
use super::linalg::jacobi_eigen;
use super::{IkOptions, Workspace};

/// The effector point of the chain under the current model matrices, and whether it is distinct
/// from the tip joint's origin (a non-zero offset adds a last, virtual bone).
fn effector_point(ws: &Workspace) -> (Vec3, bool) {
    let eff = &ws.effectors[0];
    let m = &ws.world[eff.joint];
    (
        m.transform_point3(eff.target.offset),
        eff.target.offset != Vec3::ZERO,
    )
}

/// One FABRIK iteration on the single chain loaded in `ws` (joints `0..n`, each the parent of
/// the next). Leaves the model matrices up to date (the rotation step refreshes the tip's).
fn iterate(ws: &mut Workspace) {
    let n = ws.len();
    let eff = ws.effectors[0];
    let tiny = eff.length * 1e-9;
    let (end, virtual_bone) = effector_point(ws);
    // Points: joint origins, then the effector when offset.
    let m = if virtual_bone { n + 1 } else { n };
    ws.points.clear();
    ws.points
        .extend((0..n).map(|k| ws.world[k].w_axis.truncate()));
    if virtual_bone {
        ws.points.push(end);
    }
    ws.points_from_fk.clear();
    ws.points_from_fk.extend_from_slice(&ws.points);
    if let Some(g) = eff
        .target
        .position
        .filter(|_| eff.target.position_weight > 0.0)
    {
        // Forward: from the target back to the root (the root's new point is not used).
        let mut next = g;
        for i in (0..m - 1).rev() {
            let len = (ws.points[i + 1] - ws.points[i]).length();
            let dir = (ws.points[i] - next).normalize_or_zero();
            ws.points[i + 1] = next;
            next += dir * len;
        }
        // Backward with the limits: each joint turns toward the points the forward pass chose.
        // A 3-DOF joint aims its bone at the next point; a hinge takes the angle about its axis
        // that best fits all the points below it (a closed-form least-squares fit in the plane
        // normal to the axis), which keeps a chain of hinges from locking on its first bones.
        // `fk` holds the points' current positions, moved rigidly with every turn.
        ws.fk_points.clear();
        ws.fk_points.extend_from_slice(&ws.points_from_fk[..m]);
        for k in 0..m - 1 {
            refresh(ws, k);
            let pk = ws.world[k].w_axis.truncate();
            let hinge_angle = match ws.limits[k] {
                super::JointLimit::Hinge { axis, .. } => {
                    let w = (ws.pre_rotation(k) * (ws.reference[k] * axis)).normalize_or_zero();
                    let (mut sin, mut cos) = (0.0, 0.0);
                    for j in k + 1..m {
                        let a = ws.fk_points[j] - pk;
                        let b = ws.points[j] - pk;
                        let (ap, bp) = (a - w * w.dot(a), b - w * w.dot(b));
                        sin += w.dot(ap.cross(bp));
                        cos += ap.dot(bp);
                    }
                    (sin != 0.0 || cos != 0.0).then(|| sin.atan2(cos))
                }
                _ => None,
            };
            // A 3-DOF joint with two or more points below: the rotation that best maps them onto
            // their targets (Horn's quaternion fit), so that it also twists the plane of a hinge
            // below it toward the target.
            let ball_turn = if hinge_angle.is_none() && m - k > 2 {
                fit_rotation(&ws.fk_points[k + 1..m], &ws.points[k + 1..m], pk)
            } else {
                None
            };
            let goal = Goal {
                position: Some((ws.fk_points[k + 1], ws.points[k + 1])),
                rotation: None,
                wp: 1.0,
                wr: 0.0,
                tiny,
                hinge_angle,
                ball_turn,
            };
            let turn = turn_joint(ws, k, &goal);
            for j in k + 1..m {
                ws.fk_points[j] = pk + turn * (ws.fk_points[j] - pk);
            }
        }
    }
    ws.fk();
    if let Some(g) = eff
        .target
        .rotation
        .filter(|_| eff.target.rotation_weight > 0.0)
    {
        let k = n - 1;
        let (_, q) = ws.effector_pose(0);
        let goal = Goal {
            position: None,
            rotation: Some((q, g)),
            wp: 0.0,
            wr: 1.0,
            tiny,
            hinge_angle: None,
            ball_turn: None,
        };
        turn_joint(ws, k, &goal);
        refresh(ws, k);
    }
}

/// The rotation `q` maximising `Σ (b_j - c) · q (a_j - c)` (Horn 1987: the eigenvector of the
/// largest eigenvalue of a symmetric 4 × 4 matrix), `None` when the fit is degenerate.
fn fit_rotation(a: &[Vec3], b: &[Vec3], c: Vec3) -> Option<Quat> {
    let mut s = [[0.0 as Real; 3]; 3];
    for (p, q) in a.iter().zip(b) {
        let (p, q) = ((*p - c).to_array(), (*q - c).to_array());
        for i in 0..3 {
            for j in 0..3 {
                s[i][j] += p[i] * q[j];
            }
        }
    }
    let [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]] = s;
    let mut n = [
        xx + yy + zz,
        yz - zy,
        zx - xz,
        xy - yx,
        yz - zy,
        xx - yy - zz,
        xy + yx,
        zx + xz,
        zx - xz,
        xy + yx,
        -xx + yy - zz,
        yz + zy,
        xy - yx,
        zx + xz,
        yz + zy,
        -xx - yy + zz,
    ];
    let mut v = [0.0 as Real; 16];
    jacobi_eigen(&mut n, 4, &mut v);
    let mut best = 0;
    for i in 1..4 {
        if n[i * 4 + i] > n[best * 4 + best] {
            best = i;
        }
    }
    let q = Quat::from_xyzw(v[4 + best], v[8 + best], v[12 + best], v[best]);
    (q.is_finite() && q.length_squared() > 0.5).then(|| q.normalize())
}

/// Recomputes the model matrix of chain joint `k` from its parent's.
#[inline]
fn refresh(ws: &mut Workspace, k: usize) {
    let parent = if k == 0 { ws.base } else { ws.world[k - 1] };
    ws.world[k] = parent * ws.local[k].to_mat4();
}

/// FABRIK until converged, stalled or out of iterations; returns the iterations done.
pub(crate) fn run(ws: &mut Workspace, options: &IkOptions) -> usize {
    let mut stall = Stall::default();
    for it in 0..options.max_iterations {
        if ws.converged(options.tolerance, options.rotation_tolerance) || stall.check(ws.cost()) {
            return it;
        }
        ws.mark();
        iterate(ws);
        let cost = ws.cost();
        ws.extrapolate(cost);
    }
    options.max_iterations
}
