//! [`Workspace`]: the scratch memory of the iterative solvers, and the chain (or tree) state they
//! update: the joints' local transforms, their model matrices, limits and effectors.

use super::super::anim::{Skeleton, Transform};
use super::super::prelude::*;
use super::{Chain, JointLimit, Target};

/// "No parent inside the solved joints": the joint hangs from [`Workspace`]'s base matrix.
pub(crate) const OUTSIDE: usize = usize::MAX;

/// One effector of the state: a joint (state index), the target and its weight.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Effector {
    pub joint: usize,
    pub target: Target,
    pub weight: Real,
    /// Sum of the bone lengths from the state's root to this effector (model units), ≥ tiny.
    pub length: Real,
}

/// Scratch memory reused across solves, so that solving allocates nothing once it has grown to
/// the largest chain solved. Create one per thread with [`Workspace::default`] and pass it to
/// every solve.
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    pub(crate) joints: Vec<usize>,
    pub(crate) parent: Vec<usize>,
    pub(crate) base: Mat4,
    pub(crate) local: Vec<Transform>,
    pub(crate) world: Vec<Mat4>,
    pub(crate) reference: Vec<Quat>,
    pub(crate) limits: Vec<JointLimit>,
    pub(crate) effectors: Vec<Effector>,
    /// Per effector, per joint: whether the joint moves the effector (row-major, effector rows).
    pub(crate) moves: Vec<bool>,
    pub(crate) initial: Vec<Quat>,
    pub(crate) best: Vec<Quat>,
    pub(crate) points: Vec<Vec3>,
    pub(crate) points_from_fk: Vec<Vec3>,
    pub(crate) fk_points: Vec<Vec3>,
    pub(crate) scratch: super::jacobian::Scratch,
    pub(crate) rotations: Vec<Quat>,
    pub(crate) before: Vec<Quat>,
    pub(crate) accepted: Vec<Quat>,
    /// Per joint: the hinge angle when the joint is a hinge (its rotation is then
    /// `reference * R(axis, angle)`), unused otherwise.
    pub(crate) angle: Vec<Real>,
    pub(crate) best_angle: Vec<Real>,
    pub(crate) before_angle: Vec<Real>,
    pub(crate) accepted_angle: Vec<Real>,
    ancestors: Vec<usize>,
}

/// The rotation part of an affine matrix whose linear part is a rotation times a positive uniform
/// scale (columns normalised; exact in that case, an approximation otherwise).
#[inline]
pub(crate) fn rotation_of(m: &Mat3) -> Quat {
    let x = m.x_axis.normalize_or_zero();
    let y = m.y_axis.normalize_or_zero();
    let z = m.z_axis.normalize_or_zero();
    let q = Quat::from_mat3(&Mat3::from_cols(x, y, z));
    if q.is_finite() && q.length_squared() > 0.0 {
        q.normalize()
    } else {
        Quat::IDENTITY
    }
}

impl Workspace {
    /// Model matrix of the parent of skeleton joint `j` under `pose`, `root` above the roots.
    fn parent_model(
        &mut self,
        skeleton: &Skeleton,
        j: usize,
        pose: &[Transform],
        root: Mat4,
    ) -> Mat4 {
        self.ancestors.clear();
        let mut a = skeleton.parent(j);
        while let Some(p) = a {
            self.ancestors.push(p);
            a = skeleton.parent(p);
        }
        let mut m = root;
        for &p in self.ancestors.iter().rev() {
            m *= pose[p].to_mat4();
        }
        m
    }

    /// Loads the state for several chains sharing one root joint (one chain: a single path).
    /// Joints are the union of the chains, in runtime order; a joint in several chains takes its
    /// limit and reference from the first.
    pub(crate) fn load(
        &mut self,
        skeleton: &Skeleton,
        chains: &[(&Chain, Target, Real)],
        pose: &[Transform],
        root: Mat4,
    ) -> Result<()> {
        check_len("pose", pose.len(), skeleton.num_joints(), false)?;
        let Some(first) = chains.first() else {
            return Err(Error::InvalidArgument {
                what: "effectors",
                message: "expected at least one effector".into(),
            });
        };
        let root_joint = first.0.root();
        self.joints.clear();
        for (i, (chain, target, weight)) in chains.iter().enumerate() {
            chain.check_skeleton(skeleton)?;
            if chain.root() != root_joint {
                return Err(Error::InvalidArgument {
                    what: "effectors",
                    message: format!(
                        "effector {i}'s chain starts at joint {}, effector 0's at joint {root_joint}: \
                         jointly solved chains must share their root",
                        chain.root()
                    ),
                });
            }
            target.check()?;
            check_weight(i, *weight)?;
            self.joints.extend_from_slice(chain.joints());
        }
        if chains.len() > 1 {
            // A single chain is already in runtime order (parents first) without repeats.
            self.joints.sort_unstable();
            self.joints.dedup();
        }
        let n = self.joints.len();
        for &j in &self.joints {
            let t = &pose[j];
            if !t.is_finite() {
                let v = t
                    .rotation
                    .to_array()
                    .into_iter()
                    .chain(t.translation.to_array())
                    .chain(t.scale.to_array());
                return Err(Error::NonFinite {
                    what: "pose",
                    index: j,
                    value: v.map(wide).find(|x| !x.is_finite()).unwrap_or(f64::NAN),
                });
            }
            if t.rotation.length_squared() < 1e-12 {
                return Err(Error::Degenerate {
                    what: "pose rotation",
                    index: j,
                    detail: "zero norm".into(),
                });
            }
        }
        self.base = self.parent_model(skeleton, root_joint, pose, root);
        if !self.base.is_finite() {
            return Err(Error::InvalidArgument {
                what: "pose",
                message: format!("the model matrix above chain root {root_joint} is not finite"),
            });
        }
        self.parent.clear();
        self.local.clear();
        self.reference.clear();
        self.limits.clear();
        for k in 0..n {
            let j = self.joints[k];
            let p = if chains.len() == 1 {
                if k == 0 {
                    OUTSIDE
                } else {
                    k - 1
                }
            } else {
                skeleton
                    .parent(j)
                    .and_then(|p| self.joints[..k].binary_search(&p).ok())
                    .unwrap_or(OUTSIDE)
            };
            self.parent.push(p);
            let mut t = pose[j];
            t.rotation = t.rotation.normalize();
            self.local.push(t);
            let (chain, i) = if chains.len() == 1 {
                (&first.0, k)
            } else {
                chains
                    .iter()
                    .find_map(|(c, _, _)| c.joints().iter().position(|&x| x == j).map(|i| (c, i)))
                    .unwrap_or((&first.0, 0))
            };
            self.reference.push(chain.references()[i]);
            self.limits.push(chain.limits()[i]);
        }
        self.world.clear();
        self.world.resize(n, Mat4::IDENTITY);
        self.fk();
        self.effectors.clear();
        self.moves.clear();
        self.moves.resize(n * chains.len(), false);
        for (e, (chain, target, weight)) in chains.iter().enumerate() {
            let joint = if chains.len() == 1 {
                n - 1
            } else {
                self.joints.binary_search(&chain.tip()).unwrap_or(0)
            };
            let mut length = 0.0;
            let mut k = joint;
            while k != OUTSIDE {
                self.moves[e * n + k] = true;
                let p = self.parent[k];
                if p != OUTSIDE {
                    length += (self.world[k].w_axis - self.world[p].w_axis)
                        .truncate()
                        .length();
                }
                k = p;
            }
            length += self.world[joint].transform_vector3(target.offset).length();
            self.effectors.push(Effector {
                joint,
                target: *target,
                weight: *weight,
                length: length.max(Real::EPSILON.sqrt()),
            });
        }
        // Start from the pose projected onto the limits.
        self.angle.clear();
        self.angle.resize(n, 0.0);
        for k in 0..n {
            let r = self.local[k].rotation;
            self.set(k, r);
        }
        self.fk();
        self.initial.clear();
        self.initial.extend(self.local.iter().map(|t| t.rotation));
        Ok(())
    }

    /// The number of solved joints.
    #[inline]
    pub(crate) fn len(&self) -> usize {
        self.joints.len()
    }

    /// Sets the local rotation of joint `k` to `r` projected onto its limit (and its hinge angle).
    #[inline]
    pub(crate) fn set(&mut self, k: usize, r: Quat) {
        let r = self.project(k, r);
        self.local[k].rotation = r;
        if let JointLimit::Hinge { axis, .. } = self.limits[k] {
            self.angle[k] = super::limits::twist_angle(self.reference[k].conjugate() * r, axis);
        }
    }

    /// Sets hinge joint `k` to the angle `a` (already within its range).
    #[inline]
    pub(crate) fn set_hinge(&mut self, k: usize, a: Real) {
        if let JointLimit::Hinge { axis, .. } = self.limits[k] {
            self.angle[k] = a;
            self.local[k].rotation = self.reference[k] * Quat::from_axis_angle(axis, a);
        }
    }

    /// Local rotation `r` of state joint `k` projected onto its limit.
    #[inline]
    pub(crate) fn project(&self, k: usize, r: Quat) -> Quat {
        let reference = self.reference[k];
        (reference * self.limits[k].project(reference.conjugate() * r)).normalize()
    }

    /// Model matrices of all state joints from their local transforms.
    #[inline]
    pub(crate) fn fk(&mut self) {
        for k in 0..self.joints.len() {
            let p = self.parent[k];
            let parent = if p == OUTSIDE {
                self.base
            } else {
                self.world[p]
            };
            self.world[k] = parent * self.local[k].to_mat4();
        }
    }

    /// The model matrix the rotation of joint `k` acts in: its parent's, translated to the joint.
    #[inline]
    pub(crate) fn pre_rotation(&self, k: usize) -> Mat3 {
        let p = self.parent[k];
        let m = if p == OUTSIDE {
            &self.base
        } else {
            &self.world[p]
        };
        Mat3::from_mat4(*m)
    }

    /// The model-space position and rotation of effector `e` under the current model matrices.
    #[inline]
    pub(crate) fn effector_pose(&self, e: usize) -> (Vec3, Quat) {
        let eff = &self.effectors[e];
        let m = &self.world[eff.joint];
        (
            m.transform_point3(eff.target.offset),
            rotation_of(&Mat3::from_mat4(*m)),
        )
    }

    /// The model-space position of effector `e`.
    #[inline]
    pub(crate) fn effector_point(&self, e: usize) -> Vec3 {
        let eff = &self.effectors[e];
        self.world[eff.joint].transform_point3(eff.target.offset)
    }

    /// Position error (model units) and rotation error (radians) of effector `e`; 0 for a
    /// component the target leaves free.
    #[inline]
    pub(crate) fn errors(&self, e: usize) -> (Real, Real) {
        let t = &self.effectors[e].target;
        let pe = t
            .position
            .map_or(0.0, |g| (g - self.effector_point(e)).length());
        let re = t.rotation.map_or(0.0, |g| {
            let m = &self.world[self.effectors[e].joint];
            super::limits::angle_between(g, rotation_of(&Mat3::from_mat4(*m)))
        });
        (pe, re)
    }

    /// The weighted scalar objective the restarts compare: Σ weight (pos/length + rot).
    pub(crate) fn cost(&self) -> Real {
        (0..self.effectors.len())
            .map(|e| {
                let (pe, re) = self.errors(e);
                let eff = &self.effectors[e];
                eff.weight.max(1e-3)
                    * (eff.target.position_weight * pe / eff.length
                        + eff.target.rotation_weight * re)
            })
            .sum()
    }

    /// Whether every effector meets the tolerances.
    pub(crate) fn converged(&self, tolerance: Real, rotation_tolerance: Real) -> bool {
        (0..self.effectors.len()).all(|e| {
            let eff = &self.effectors[e];
            let (pe, re) = self.errors(e);
            let t = &eff.target;
            eff.weight == 0.0
                || ((t.position_weight == 0.0 || pe <= tolerance * eff.length)
                    && (t.rotation_weight == 0.0 || re <= rotation_tolerance))
        })
    }
}

/// Effector `i`'s weight must be finite and at least 0.
pub(super) fn check_weight(i: usize, weight: Real) -> Result<()> {
    check_finite("weight", &[weight])?;
    if weight < 0.0 {
        return Err(Error::InvalidArgument {
            what: "weight",
            message: format!("effector {i}: expected a weight >= 0, got {weight}"),
        });
    }
    Ok(())
}
