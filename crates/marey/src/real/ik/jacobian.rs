//! The Jacobian solvers: transpose, pseudo-inverse, damped least squares with adaptive damping,
//! and selectively damped least squares (Buss and Kim 2005), on one chain or on a tree with
//! several effectors solved jointly.
//!
//! **Unknowns**: one angle per hinge (about its axis: the hinge's single degree of freedom), three
//! per other joint (a rotation vector in the frame the joint's rotation acts in). **Rows**: three
//! per position target, `wₑ w_p (g - p)`, and three per rotation target, `wₑ w_r L (rotvec of
//! g q⁻¹)`, `wₑ` the effector's weight and `L` its chain's length (so a radian weighs as one
//! chain length). Column `j` of `J` for a rotation about the world axis `ω` at `pₖ` is
//! `ω × (p - pₖ)` for a position row and `L ω` for a rotation row, zero for effectors the joint
//! does not move. After every step each joint is projected onto its limit.

use super::super::prelude::*;
use super::ccd::Stall;
use super::limits::clamp_circular;
use super::linalg::{cholesky_solve, jacobi_eigen};
use super::state::rotation_of;
use super::{IkOptions, JointLimit, Solver, Workspace};

/// One unknown: a joint and an axis (the hinge axis, or a unit axis of the joint's frame).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Column {
    joint: usize,
    axis: u8,
}

/// Scratch memory of the Jacobian solvers.
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch {
    cols: Vec<Column>,
    /// Row blocks: (effector, is rotation, scale).
    blocks: Vec<(usize, bool, Real)>,
    jac: Vec<Real>,
    res: Vec<Real>,
    a: Vec<Real>,
    v: Vec<Real>,
    tmp: Vec<Real>,
    delta: Vec<Real>,
    /// Pseudo-inverse and SDLS: `v_i = Jᵀ u_i / σ_i` of the singular value at hand, and (SDLS)
    /// `ρ_k = Σ_blocks |J_block,k|`, how far a unit turn of unknown `k` moves the effectors.
    vk: Vec<Real>,
    rho: Vec<Real>,
    /// The world axis of every column under the current pose (shared by the row blocks).
    axes: Vec<Vec3>,
}

fn setup(ws: &mut Workspace) {
    let s = &mut ws.scratch;
    s.cols.clear();
    for k in 0..ws.joints.len() {
        let dof = ws.limits[k].dof();
        for axis in 0..dof {
            s.cols.push(Column {
                joint: k,
                axis: axis as u8,
            });
        }
    }
    s.blocks.clear();
    for (e, eff) in ws.effectors.iter().enumerate() {
        let t = &eff.target;
        if eff.weight > 0.0 && t.position.is_some() && t.position_weight > 0.0 {
            s.blocks.push((e, false, eff.weight * t.position_weight));
        }
        if eff.weight > 0.0 && t.rotation.is_some() && t.rotation_weight > 0.0 {
            s.blocks
                .push((e, true, eff.weight * t.rotation_weight * eff.length));
        }
    }
    let (m, n) = (3 * s.blocks.len(), s.cols.len());
    s.jac.resize(m * n, 0.0);
    s.res.resize(m, 0.0);
    s.a.resize(m * m, 0.0);
    s.v.resize(m * m, 0.0);
    s.tmp.resize(m.max(n), 0.0);
    s.delta.resize(n, 0.0);
    s.vk.resize(n, 0.0);
    s.rho.resize(n, 0.0);
    s.axes.resize(n, Vec3::ZERO);
}

/// The world axis of column `c` under the current model matrices (the sense of a hinge flips
/// under a mirroring parent).
#[inline]
fn world_axis(ws: &Workspace, c: Column) -> Vec3 {
    let pre = ws.pre_rotation(c.joint);
    match ws.limits[c.joint] {
        JointLimit::Hinge { axis, .. } => {
            let w = (pre * (ws.reference[c.joint] * axis)).normalize_or_zero();
            if pre.determinant() < 0.0 {
                -w
            } else {
                w
            }
        }
        _ => rotation_of(&pre) * Vec3::AXES[c.axis as usize],
    }
}

/// Fills the weighted residual; returns its squared norm.
fn residual(ws: &mut Workspace) -> Real {
    let mut sum = 0.0;
    for b in 0..ws.scratch.blocks.len() {
        let (e, rot, scale) = ws.scratch.blocks[b];
        let t = ws.effectors[e].target;
        let r = if rot {
            let (_, q) = ws.effector_pose(e);
            let mut d = t.rotation.unwrap_or(Quat::IDENTITY) * q.conjugate();
            if d.w < 0.0 {
                d = -d;
            }
            d.to_scaled_axis() * scale
        } else {
            let p = ws.effector_point(e);
            (t.position.unwrap_or(p) - p) * scale
        };
        ws.scratch.res[3 * b..3 * b + 3].copy_from_slice(&r.to_array());
        sum += r.length_squared();
    }
    sum
}

/// Fills the Jacobian (row-major, `m × n`).
fn jacobian(ws: &mut Workspace) {
    let n = ws.scratch.cols.len();
    let nj = ws.joints.len();
    // Each column's axis once, whatever the number of row blocks.
    for j in 0..n {
        let w = world_axis(ws, ws.scratch.cols[j]);
        ws.scratch.axes[j] = w;
    }
    for b in 0..ws.scratch.blocks.len() {
        let (e, rot, scale) = ws.scratch.blocks[b];
        let p = ws.effector_point(e);
        for j in 0..n {
            let c = ws.scratch.cols[j];
            let col = if ws.moves[e * nj + c.joint] {
                let w = ws.scratch.axes[j];
                if rot {
                    w * scale
                } else {
                    w.cross(p - ws.world[c.joint].w_axis.truncate()) * scale
                }
            } else {
                Vec3::ZERO
            };
            for r in 0..3 {
                ws.scratch.jac[(3 * b + r) * n + j] = col[r];
            }
        }
    }
}

/// `a = J Jᵀ` (m × m).
fn jjt(s: &mut Scratch, m: usize, n: usize) {
    for i in 0..m {
        for j in i..m {
            let v: Real = (0..n).map(|k| s.jac[i * n + k] * s.jac[j * n + k]).sum();
            s.a[i * m + j] = v;
            s.a[j * m + i] = v;
        }
    }
}

/// `delta = Jᵀ x` for `x` in `tmp[..m]`.
fn jt_times_tmp(s: &mut Scratch, m: usize, n: usize) {
    for k in 0..n {
        s.delta[k] = (0..m).map(|i| s.jac[i * n + k] * s.tmp[i]).sum();
    }
}

/// Scales `delta` so that no component exceeds `max` radians.
fn clamp_step(delta: &mut [Real], max: Real) {
    let big = delta.iter().fold(0.0, |a: Real, d| a.max(d.abs()));
    if big > max {
        let s = max / big;
        delta.iter_mut().for_each(|d| *d *= s);
    }
}

/// Applies `delta` to the joints, projecting each onto its limit; recomputes the model matrices.
fn apply(ws: &mut Workspace) {
    let n = ws.scratch.cols.len();
    let mut j = 0;
    while j < n {
        let k = ws.scratch.cols[j].joint;
        if let JointLimit::Hinge { min, max, .. } = ws.limits[k] {
            let new = clamp_circular(ws.angle[k] + ws.scratch.delta[j], min, max);
            ws.set_hinge(k, new);
            j += 1;
        } else {
            let d = &ws.scratch.delta[j..j + 3];
            let v = Vec3::new(d[0], d[1], d[2]);
            j += 3;
            let r = ws.local[k].rotation;
            ws.local[k].rotation = ws.project(k, Quat::from_scaled_axis(v) * r);
        }
    }
    ws.fk();
}

/// Computes the step of `solver` into `delta` from `jac` and `res` (with damping `lambda` for DLS).
fn step(ws: &mut Workspace, solver: Solver, lambda: Real) {
    let s = &mut ws.scratch;
    let (m, n) = (s.res.len(), s.cols.len());
    match solver {
        Solver::JacobianTranspose => {
            // Δ = α Jᵀ e, α = (e · J Jᵀ e) / |J Jᵀ e|²: the best step along Jᵀ e, linearised.
            s.tmp[..m].copy_from_slice(&s.res);
            jt_times_tmp(s, m, n);
            let mut num = 0.0;
            let mut den = 0.0;
            for i in 0..m {
                let jd: Real = (0..n).map(|k| s.jac[i * n + k] * s.delta[k]).sum();
                num += s.res[i] * jd;
                den += jd * jd;
            }
            let alpha = if den > 0.0 { num / den } else { 0.0 };
            s.delta.iter_mut().for_each(|d| *d *= alpha);
            clamp_step(&mut s.delta, 0.5);
        }
        Solver::Dls => {
            jjt(s, m, n);
            for i in 0..m {
                s.a[i * m + i] += lambda * lambda;
            }
            s.tmp[..m].copy_from_slice(&s.res);
            if !cholesky_solve(&mut s.a, m, &mut s.tmp[..m]) {
                s.tmp[..m].iter_mut().for_each(|x| *x = 0.0);
            }
            jt_times_tmp(s, m, n);
            clamp_step(&mut s.delta, 1.0);
        }
        Solver::PseudoInverse | Solver::Sdls => {
            jjt(s, m, n);
            jacobi_eigen(&mut s.a, m, &mut s.v);
            let top = (0..m).fold(0.0, |a: Real, i| a.max(s.a[i * m + i]));
            let floor = top * 1e-10;
            s.delta.iter_mut().for_each(|d| *d = 0.0);
            let gamma_max = consts::FRAC_PI_4;
            if solver == Solver::Sdls {
                for k in 0..n {
                    s.rho[k] = (0..m / 3)
                        .map(|b| {
                            Vec3::new(
                                s.jac[(3 * b) * n + k],
                                s.jac[(3 * b + 1) * n + k],
                                s.jac[(3 * b + 2) * n + k],
                            )
                            .length()
                        })
                        .sum();
                }
            }
            for i in 0..m {
                let l = s.a[i * m + i];
                if l <= floor || l <= 0.0 {
                    continue;
                }
                let sigma = l.sqrt();
                // u_i = column i of v; α = u_iᵀ e; v_i = Jᵀ u_i / σ.
                let alpha: Real = (0..m).map(|r| s.v[r * m + i] * s.res[r]).sum();
                for r in 0..m {
                    s.tmp[r] = s.v[r * m + i];
                }
                // v_i scaled: Jᵀ u_i / σ, into the tail of `saved`-free space: reuse `res`-sized
                // computation per unknown.
                let mut phi_max: Real = 0.0;
                let mut m_i = 0.0;
                let mut n_i = 0.0;
                if solver == Solver::Sdls {
                    for b in 0..m / 3 {
                        n_i += Vec3::new(s.tmp[3 * b], s.tmp[3 * b + 1], s.tmp[3 * b + 2]).length();
                    }
                }
                for k in 0..n {
                    let vk: Real =
                        (0..m).map(|r| s.jac[r * n + k] * s.tmp[r]).sum::<Real>() / sigma;
                    s.vk[k] = vk;
                    let step = alpha / sigma * vk;
                    phi_max = phi_max.max(step.abs());
                    if solver == Solver::Sdls {
                        m_i += vk.abs() * s.rho[k];
                    }
                }
                let limit = if solver == Solver::Sdls {
                    let m_i = m_i / sigma;
                    let gamma = if m_i > 0.0 { (n_i / m_i).min(1.0) } else { 1.0 };
                    gamma * gamma_max
                } else {
                    Real::INFINITY
                };
                let scale = if phi_max > limit {
                    limit / phi_max
                } else {
                    1.0
                };
                for k in 0..n {
                    s.delta[k] += scale * alpha / sigma * s.vk[k];
                }
            }
            clamp_step(
                &mut s.delta,
                if solver == Solver::Sdls {
                    gamma_max
                } else {
                    0.5
                },
            );
        }
        Solver::Ccd | Solver::Fabrik => s.delta.iter_mut().for_each(|d| *d = 0.0),
    }
}

/// Runs a Jacobian solver until converged, stalled or out of iterations; returns the steps.
pub(crate) fn run(ws: &mut Workspace, options: &IkOptions, solver: Solver) -> usize {
    setup(ws);
    let scale = ws.effectors.iter().fold(0.0, |a: Real, e| a.max(e.length));
    let mut lambda = options.damping * scale;
    let (lambda_min, lambda_max) = (1e-9 * scale, 1e3 * scale);
    let mut cost = residual(ws);
    let mut stall = Stall::default();
    for it in 0..options.max_iterations {
        if ws.converged(options.tolerance, options.rotation_tolerance) {
            return it;
        }
        jacobian(ws);
        step(ws, solver, lambda);
        if solver == Solver::Dls {
            // Levenberg-Marquardt: keep a step that lowers the error and trust the linear model
            // more; undo one that does not and damp harder.
            ws.mark();
            apply(ws);
            let new = residual(ws);
            if new < cost {
                cost = new;
                lambda = (lambda * 0.3).max(lambda_min);
            } else {
                ws.restore_mark();
                residual(ws);
                lambda *= 4.0;
                if lambda > lambda_max {
                    return it + 1;
                }
            }
        } else if solver == Solver::JacobianTranspose {
            ws.mark();
            apply(ws);
            let c = ws.cost();
            ws.extrapolate(c);
            cost = residual(ws);
            if stall.check(cost) {
                return it + 1;
            }
        } else {
            apply(ws);
            cost = residual(ws);
            if stall.check(cost) {
                return it + 1;
            }
        }
    }
    options.max_iterations
}
