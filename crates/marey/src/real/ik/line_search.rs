//! The line search of the first-order solvers (CCD, FABRIK, Jacobian transpose): their steps
//! shrink slowly near a solution of a chain with few degrees of freedom (3 hinges for 3
//! coordinates zigzag for hundreds of sweeps), so after each iteration the step it took is
//! repeated 1, 2, 4, ... 64 more times (each trial projected onto the limits) while the cost
//! falls, and the best trial is kept. On the 3-link benchmark chain this takes CCD from 84% to
//! 100% of targets reached, in a tenth of the sweeps.

use super::super::prelude::*;
use super::{JointLimit, Workspace};

impl Workspace {
    /// Remembers the current rotations as the start of an iteration (for [`Workspace::extrapolate`]).
    pub(crate) fn mark(&mut self) {
        self.before.clear();
        self.before.extend(self.local.iter().map(|t| t.rotation));
        self.before_angle.clear();
        self.before_angle.extend_from_slice(&self.angle);
    }

    /// Goes back to the rotations of the last [`mark`](Self::mark); recomputes the model matrices.
    pub(crate) fn restore_mark(&mut self) {
        for (t, &r) in self.local.iter_mut().zip(&self.before) {
            t.rotation = r;
        }
        self.angle.clear();
        self.angle.extend_from_slice(&self.before_angle);
        self.fk();
    }

    /// Line search along the last iteration's step, for the first-order solvers (CCD, FABRIK,
    /// Jacobian transpose), whose steps shrink slowly near a solution of a chain with few
    /// degrees of freedom: tries the rotations moved on by 1, 2, 4, ... 64 more times the step taken
    /// since [`mark`](Self::mark) (each projected onto its limit), doubling while the cost falls,
    /// and keeps the best, if it lowers
    /// `cost` (the cost after the step). Leaves the model matrices up to date; returns the cost.
    pub(crate) fn extrapolate(&mut self, cost: Real) -> Real {
        self.accepted.clear();
        self.accepted.extend(self.local.iter().map(|t| t.rotation));
        self.accepted_angle.clear();
        self.accepted_angle.extend_from_slice(&self.angle);
        let (mut best, mut best_factor, mut last) = (cost, 0.0, 0.0);
        for factor in [1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0] {
            self.step_along(factor);
            last = factor;
            let c = self.cost();
            if c < best {
                best = c;
                best_factor = factor;
            } else {
                break;
            }
        }
        if last != best_factor {
            self.step_along(best_factor);
        }
        best
    }

    /// Sets the rotations to those accepted moved on by `factor` times the step from `before`
    /// (0: the accepted ones), projected onto the limits; recomputes the model matrices.
    fn step_along(&mut self, factor: Real) {
        for k in 0..self.len() {
            let r1 = self.accepted[k];
            if factor == 0.0 {
                self.local[k].rotation = r1;
                self.angle[k] = self.accepted_angle[k];
            } else if let JointLimit::Hinge { min, max, .. } = self.limits[k] {
                let a1 = self.accepted_angle[k];
                let step = super::limits::wrap_angle(a1 - self.before_angle[k]);
                let a = super::limits::clamp_circular(a1 + factor * step, min, max);
                self.set_hinge(k, a);
            } else {
                let mut d = r1 * self.before[k].conjugate();
                if d.w < 0.0 {
                    d = -d;
                }
                let r = Quat::from_scaled_axis(d.to_scaled_axis() * factor) * r1;
                self.local[k].rotation = self.project(k, r.normalize());
            }
        }
        self.fk();
    }
}
