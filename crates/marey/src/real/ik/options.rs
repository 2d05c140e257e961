//! The inputs and outputs of the iterative solvers: [`Target`], [`Solver`], [`IkOptions`],
//! [`IkResult`].

use super::super::prelude::*;

/// What the effector should reach, in model space (the space of the `root` matrix passed to the
/// solvers). The effector is the point `offset` in the tip joint's frame (its origin by default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The position the effector should reach; `None` leaves it free.
    pub position: Option<Vec3>,
    /// The model-space rotation the tip joint should take; `None` leaves it free.
    pub rotation: Option<Quat>,
    /// Weight of the position error (≥ 0; 1 by default).
    pub position_weight: Real,
    /// Weight of the rotation error (≥ 0; 1 by default). The solvers compare a rotation error of
    /// 1 radian with a position error of one chain length.
    pub rotation_weight: Real,
    /// The effector point in the tip joint's frame.
    pub offset: Vec3,
}

impl Target {
    /// A position target for the tip joint's origin.
    #[must_use]
    pub fn position(position: Vec3) -> Target {
        Target {
            position: Some(position),
            rotation: None,
            position_weight: 1.0,
            rotation_weight: 1.0,
            offset: Vec3::ZERO,
        }
    }

    /// An orientation target for the tip joint.
    #[must_use]
    pub fn rotation(rotation: Quat) -> Target {
        Target {
            rotation: Some(rotation),
            position: None,
            ..Target::position(Vec3::ZERO)
        }
    }

    /// Position and orientation targets.
    #[must_use]
    pub fn pose(position: Vec3, rotation: Quat) -> Target {
        Target {
            rotation: Some(rotation),
            ..Target::position(position)
        }
    }

    /// The same target with these weights.
    #[must_use]
    pub fn with_weights(mut self, position_weight: Real, rotation_weight: Real) -> Target {
        self.position_weight = position_weight;
        self.rotation_weight = rotation_weight;
        self
    }

    /// The same target for the point `offset` of the tip joint's frame.
    #[must_use]
    pub fn with_offset(mut self, offset: Vec3) -> Target {
        self.offset = offset;
        self
    }

    /// Checks that every number is finite, the rotation non-zero and the weights ≥ 0.
    pub(crate) fn check(&self) -> Result<()> {
        if let Some(p) = self.position {
            check_finite("target position", &p.to_array())?;
        }
        if let Some(q) = self.rotation {
            check_finite("target rotation", &q.to_array())?;
            if q.length_squared() < 1e-12 {
                return Err(Error::Degenerate {
                    what: "target rotation",
                    index: 0,
                    detail: "zero norm".into(),
                });
            }
        }
        check_finite("target offset", &self.offset.to_array())?;
        check_finite(
            "target weights",
            &[self.position_weight, self.rotation_weight],
        )?;
        if self.position_weight < 0.0 || self.rotation_weight < 0.0 {
            return Err(Error::InvalidArgument {
                what: "target weights",
                message: format!(
                    "expected weights >= 0, got position {} and rotation {}",
                    self.position_weight, self.rotation_weight
                ),
            });
        }
        Ok(())
    }

    /// The target with its rotation normalised.
    pub(crate) fn normalized(mut self) -> Target {
        self.rotation = self.rotation.map(Quat::normalize);
        self
    }
}

/// The iterative solvers of [`solve`](super::solve()) and [`solve_multi`](super::solve_multi()).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Solver {
    /// Cyclic coordinate descent: each joint in turn, tip to root, turns to bring the effector
    /// toward the target (a hinge turns about its axis only: the best angle in its plane).
    Ccd,
    /// FABRIK (Aristidou and Lasenby 2011): positions moved backward and forward along the
    /// chain, each bone's rotation constrained to its joint's limit as it is placed.
    Fabrik,
    /// Jacobian transpose: `Δθ = α Jᵀ e` with the step `α` that minimises the linearised error.
    JacobianTranspose,
    /// Jacobian pseudo-inverse `Δθ = J⁺ e` (from the eigen-decomposition of `J Jᵀ`, i.e. the
    /// SVD of `J`), steps clamped.
    PseudoInverse,
    /// Damped least squares `Δθ = Jᵀ (J Jᵀ + λ² I)⁻¹ e`, with `λ` adapted at every step
    /// (Levenberg-Marquardt: smaller after a step that lowers the error, larger otherwise).
    #[default]
    Dls,
    /// Selectively damped least squares (Buss and Kim 2005): each singular direction's step
    /// clamped by how far it moves the effectors.
    Sdls,
}

impl Solver {
    /// Every solver.
    pub const ALL: [Solver; 6] = [
        Solver::Ccd,
        Solver::Fabrik,
        Solver::JacobianTranspose,
        Solver::PseudoInverse,
        Solver::Dls,
        Solver::Sdls,
    ];

    /// The solver's name: `"ccd"`, `"fabrik"`, `"jacobian-transpose"`, `"jacobian-pinv"`,
    /// `"jacobian-dls"`, `"jacobian-sdls"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Solver::Ccd => "ccd",
            Solver::Fabrik => "fabrik",
            Solver::JacobianTranspose => "jacobian-transpose",
            Solver::PseudoInverse => "jacobian-pinv",
            Solver::Dls => "jacobian-dls",
            Solver::Sdls => "jacobian-sdls",
        }
    }

    /// One line on the method, for help texts.
    #[must_use]
    pub fn summary(self) -> &'static str {
        match self {
            Solver::Ccd => "Cyclic coordinate descent",
            Solver::Fabrik => "FABRIK (forward and backward reaching)",
            Solver::JacobianTranspose => "Jacobian transpose",
            Solver::PseudoInverse => "Jacobian pseudo-inverse",
            Solver::Dls => "Jacobian damped least squares",
            Solver::Sdls => "Selectively damped least squares",
        }
    }

    /// The solver of a [`name`](Self::name).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] `"solver"` for any other string (the message lists the names).
    pub fn parse(name: &str) -> Result<Solver> {
        Solver::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| Error::InvalidArgument {
                what: "solver",
                message: format!(
                    "expected one of {}, got {name:?}",
                    Solver::ALL.map(Solver::name).join(", ")
                ),
            })
    }

    /// Whether the solver is one of the Jacobian family (solves several effectors jointly).
    #[must_use]
    pub fn is_jacobian(self) -> bool {
        !matches!(self, Solver::Ccd | Solver::Fabrik)
    }
}

/// Options of the iterative solvers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Which solver.
    pub solver: Solver,
    /// The most iterations per attempt (a CCD or FABRIK sweep, a Jacobian step); 400 by default.
    pub max_iterations: usize,
    /// Position tolerance as a fraction of the chain's length (the sum of its bone lengths and the
    /// effector offset): reached when the error is at most `tolerance × length`. 1e-4 by default.
    pub tolerance: Real,
    /// Rotation tolerance in radians; 1e-4 by default.
    pub rotation_tolerance: Real,
    /// Initial damping `λ` of [`Solver::Dls`] as a fraction of the chain's length; 0.05 by default.
    pub damping: Real,
    /// IK/FK blend: 0 keeps the input pose, 1 (the default) is the solved pose; in between the
    /// rotations are slerped (and projected onto the limits again).
    pub weight: Real,
    /// When an attempt ends without reaching the target, start again up to this many times from
    /// deterministic pseudo-random poses within the limits, keeping the best result; 8 by default.
    pub restarts: usize,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            solver: Solver::default(),
            max_iterations: 400,
            tolerance: 1e-4,
            rotation_tolerance: 1e-4,
            damping: 0.05,
            weight: 1.0,
            restarts: 8,
        }
    }
}

impl IkOptions {
    /// Checks the numbers: tolerances > 0, damping ≥ 0, weight in `[0, 1]`, all finite.
    pub(crate) fn check(&self) -> Result<()> {
        check_finite(
            "options",
            &[
                self.tolerance,
                self.rotation_tolerance,
                self.damping,
                self.weight,
            ],
        )?;
        let bad =
            |what: &'static str, message: String| Err(Error::InvalidArgument { what, message });
        if self.tolerance <= 0.0 {
            return bad("tolerance", format!("expected > 0, got {}", self.tolerance));
        }
        if self.rotation_tolerance <= 0.0 {
            return bad(
                "rotation_tolerance",
                format!("expected > 0, got {}", self.rotation_tolerance),
            );
        }
        if self.damping < 0.0 {
            return bad("damping", format!("expected >= 0, got {}", self.damping));
        }
        if !(0.0..=1.0).contains(&self.weight) {
            return bad(
                "weight",
                format!("expected 0 <= weight <= 1, got {}", self.weight),
            );
        }
        Ok(())
    }
}

/// What a solve achieved.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IkResult {
    /// Whether the returned pose meets the tolerances (every effector, for several).
    pub reached: bool,
    /// The distance from the effector to the target position in the returned pose, model units
    /// (the largest over effectors; 0 without a position target).
    pub error: Real,
    /// The angle from the tip's rotation to the target rotation in the returned pose, radians
    /// (the largest over effectors; 0 without a rotation target).
    pub rotation_error: Real,
    /// Iterations used, summed over attempts (and over chains for sequential multi-effector
    /// solves).
    pub iterations: usize,
}
