//! [`solve_multi`]: several effectors on one skeleton (two feet and two hands sharing a spine).
//!
//! The Jacobian solvers solve them **jointly**: one system whose rows are every effector's
//! targets, scaled by the effector's weight, over the union of the chains' joints (a joint shared
//! by several chains is one set of unknowns, with the limit and reference of the first chain
//! that lists it). The chains must then share their root joint. CCD and FABRIK solve the chains
//! **one after the other, in the order given**, each from the pose the previous left (so a later
//! chain wins on shared joints); their roots may differ.

use super::super::anim::{Skeleton, Transform};
use super::super::prelude::*;
use super::solve::{attempts, blend, result};
use super::state::check_weight;
use super::{solve, Chain, IkOptions, IkResult, Target, Workspace};

/// One effector: a chain (root joint to the effector's tip joint), its target and its weight.
#[derive(Clone, Copy, Debug)]
pub struct Effector<'a> {
    /// The chain whose tip is the effector.
    pub chain: &'a Chain,
    /// What the tip should reach.
    pub target: Target,
    /// Relative importance (≥ 0) in the joint solve of the Jacobian solvers; 0 ignores the
    /// effector. CCD and FABRIK solve every effector with a weight above 0 fully.
    pub weight: Real,
}

/// Solves several effectors at once: writes the whole solved pose to `out` (a copy of `pose`
/// with the chains' rotations replaced), each effector's result to `results` (one per effector)
/// and returns the combined result (`reached` if all are, the largest errors, the iterations in
/// all).
///
/// # Errors
/// [`Error::Length`] for `out` (one per joint) or `results` (one per effector);
/// [`Error::InvalidArgument`] `"effectors"` for none, or for Jacobian solvers whose chains do not
/// share their root; [`Error::NonFinite`] or [`Error::InvalidArgument`] `"weight"` for a weight
/// that is not a number ≥ 0 (with every solver; `out` is then untouched); the errors of
/// [`solve()`].
#[allow(clippy::too_many_arguments)]
pub fn solve_multi(
    skeleton: &Skeleton,
    effectors: &[Effector<'_>],
    pose: &[Transform],
    root: Mat4,
    options: &IkOptions,
    workspace: &mut Workspace,
    out: &mut [Transform],
    results: &mut [IkResult],
) -> Result<IkResult> {
    options.check()?;
    check_len("pose", pose.len(), skeleton.num_joints(), false)?;
    check_len("out", out.len(), skeleton.num_joints(), false)?;
    check_len("results", results.len(), effectors.len(), false)?;
    check_finite("root", &root.to_cols_array())?;
    if effectors.is_empty() {
        return Err(Error::InvalidArgument {
            what: "effectors",
            message: "expected at least one effector".into(),
        });
    }
    // Every solver, before anything is written (CCD and FABRIK would skip a bad weight).
    for (i, e) in effectors.iter().enumerate() {
        check_weight(i, e.weight)?;
    }
    out.copy_from_slice(pose);
    let ws = workspace;
    let mut iterations = 0;
    if options.solver.is_jacobian() {
        // A few items per call (one per effector), not per iteration.
        let list: Vec<(&Chain, Target, Real)> = effectors
            .iter()
            .map(|e| (e.chain, e.target.normalized(), e.weight))
            .collect();
        ws.load(skeleton, &list, pose, root)?;
        iterations = attempts(ws, options, options.solver);
        blend(ws, pose, options.weight);
        for (k, &j) in ws.joints.iter().enumerate() {
            out[j].rotation = ws.local[k].rotation;
        }
    } else {
        let mut rotations = core::mem::take(&mut ws.rotations);
        for e in effectors.iter().filter(|e| e.weight > 0.0) {
            rotations.clear();
            rotations.resize(e.chain.len(), Quat::IDENTITY);
            let r = solve(
                skeleton,
                e.chain,
                out,
                root,
                &e.target,
                options,
                ws,
                &mut rotations,
            );
            match r {
                Ok(r) => {
                    iterations += r.iterations;
                    e.chain.apply(&rotations, out)?;
                }
                Err(err) => {
                    ws.rotations = rotations;
                    return Err(err);
                }
            }
        }
        ws.rotations = rotations;
    }
    // Each effector's result on the final pose.
    let mut all = IkResult {
        reached: true,
        iterations,
        ..IkResult::default()
    };
    for (e, r) in effectors.iter().zip(results.iter_mut()) {
        ws.load(
            skeleton,
            &[(e.chain, e.target.normalized(), 1.0)],
            out,
            root,
        )?;
        *r = result(ws, options, 0);
        if e.weight > 0.0 {
            all.reached &= r.reached;
            all.error = all.error.max(r.error);
            all.rotation_error = all.rotation_error.max(r.rotation_error);
        }
    }
    Ok(all)
}
