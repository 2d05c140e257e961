//! [`solve`]: one chain, one target, any iterative [`Solver`]; and the attempt loop (restarts,
//! best pose, IK/FK blend) that every iterative solver shares.

use super::super::anim::{Skeleton, Transform};
use super::super::prelude::*;
use super::bench::SplitMix64;
use super::{ccd, fabrik, jacobian, Chain, IkOptions, IkResult, Solver, Target, Workspace};

/// Solves one chain for one target: writes the new local rotation of every chain joint (root
/// first) to `out`. `pose` is the local pose of the whole skeleton (the chain's rotations in it
/// are the starting point), `root` the model matrix above the skeleton's roots
/// (`Mat4::IDENTITY` for none); the target is in that model space. Chain lengths, tolerances and
/// errors are measured in model space.
///
/// # Errors
/// [`Error::Length`] for `pose` (one per skeleton joint) or `out` (one per chain joint);
/// [`Error::InvalidArgument`] for a chain of another skeleton or bad options;
/// [`Error::NonFinite`] / [`Error::Degenerate`] for a bad target or pose.
#[allow(clippy::too_many_arguments)]
pub fn solve(
    skeleton: &Skeleton,
    chain: &Chain,
    pose: &[Transform],
    root: Mat4,
    target: &Target,
    options: &IkOptions,
    workspace: &mut Workspace,
    out: &mut [Quat],
) -> Result<IkResult> {
    options.check()?;
    check_len("out", out.len(), chain.len(), false)?;
    check_finite("root", &root.to_cols_array())?;
    workspace.load(skeleton, &[(chain, target.normalized(), 1.0)], pose, root)?;
    let iterations = attempts(workspace, options, options.solver);
    blend(workspace, pose, options.weight);
    for (o, t) in out.iter_mut().zip(&workspace.local) {
        *o = t.rotation;
    }
    Ok(result(workspace, options, iterations))
}

/// Runs `solver` from the loaded start pose, then from up to `options.restarts` pseudo-random
/// poses within the limits while the target is not reached; leaves the best pose loaded (and
/// its model matrices computed). Returns the iterations used.
pub(crate) fn attempts(ws: &mut Workspace, options: &IkOptions, solver: Solver) -> usize {
    let (tol, rot_tol) = (options.tolerance, options.rotation_tolerance);
    let mut total = 0;
    let mut best = Real::INFINITY;
    let mut rng = SplitMix64::new(0x1c0ffee);
    for attempt in 0..=options.restarts {
        if attempt > 0 {
            for k in 0..ws.len() {
                let u = [rng.unit(), rng.unit(), rng.unit()];
                let d = ws.limits[k].sample(u);
                let r = ws.reference[k] * d;
                ws.set(k, r);
            }
            ws.fk();
        }
        total += match solver {
            Solver::Ccd => ccd::run(ws, options),
            Solver::Fabrik => fabrik::run(ws, options),
            _ => jacobian::run(ws, options, solver),
        };
        ws.fk();
        let cost = ws.cost();
        if cost < best || attempt == 0 {
            best = cost;
            ws.best.clear();
            ws.best.extend(ws.local.iter().map(|t| t.rotation));
            ws.best_angle.clear();
            let angles = core::mem::take(&mut ws.angle);
            ws.best_angle.extend_from_slice(&angles);
            ws.angle = angles;
        }
        if ws.converged(tol, rot_tol) {
            break;
        }
    }
    for (t, &r) in ws.local.iter_mut().zip(&ws.best) {
        t.rotation = r;
    }
    let angles = core::mem::take(&mut ws.best_angle);
    ws.angle.clear();
    ws.angle.extend_from_slice(&angles);
    ws.best_angle = angles;
    ws.fk();
    total
}

/// IK/FK blend: slerps each solved rotation from the input pose's by `weight`, projected onto
/// the limits again; recomputes the model matrices.
pub(crate) fn blend(ws: &mut Workspace, pose: &[Transform], weight: Real) {
    if weight >= 1.0 {
        return;
    }
    for k in 0..ws.len() {
        let from = pose[ws.joints[k]].rotation.normalize();
        let mut to = ws.local[k].rotation;
        if from.dot(to) < 0.0 {
            to = -to;
        }
        let r = from.slerp(to, weight);
        ws.set(k, r);
    }
    ws.fk();
}

/// The result for the loaded pose.
pub(crate) fn result(ws: &Workspace, options: &IkOptions, iterations: usize) -> IkResult {
    let (mut error, mut rotation_error) = (0.0, 0.0);
    for e in 0..ws.effectors.len() {
        let (pe, re) = ws.errors(e);
        error = Real::max(error, pe);
        rotation_error = Real::max(rotation_error, re);
    }
    IkResult {
        reached: ws.converged(options.tolerance, options.rotation_tolerance),
        error,
        rotation_error,
        iterations,
    }
}
