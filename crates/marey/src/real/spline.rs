//! A C2 rotation spline over uneven key times: scipy's `RotationSpline`, reproduced.
//!
//! ## The construction (Kozlov, "Smooth attitude interpolation", the reference scipy cites)
//!
//! Between keys `i` and `i + 1` the rotation is `R(t) = R_i exp(φ_i(s))`, `s = t - t_i`, where
//! the rotation vector `φ_i` is a cubic in `s` with
//!
//! - `φ_i(0) = 0` and `φ_i(Δ_i) = Φ_i = log(R_i⁻¹ R_{i+1})` (the short way, at most π), so the
//!   curve passes through the keys;
//! - `φ_i'(0) = ω_i` (at `φ = 0` the rotation-vector rate is the angular rate) and
//!   `φ_i'(Δ_i) = A(Φ_i) ω_{i+1}`, where `ω_i` is the body-frame angular rate at key `i` and
//!   `A(φ) = J_r(φ)⁻¹ = I + [φ]×/2 + k(θ) [φ]×²`, `k = (1 - (θ/2) cot(θ/2)) / θ²`, maps an
//!   angular rate to the rotation-vector rate; `J_r(φ) = I - (1 - cos θ)/θ² [φ]× + (θ - sin θ)/θ³
//!   [φ]×²` maps back. So the angular rate is continuous at keys.
//!
//! The end rates are the mean rates of the end intervals, `ω_0 = Φ_0/Δ_0`,
//! `ω_{n-1} = Φ_{n-2}/Δ_{n-2}`. Continuity of the angular acceleration at each interior key `j`
//! gives one block row of a block-tridiagonal system in the unknown rates `ω_1 .. ω_{n-2}`:
//!
//! ```text
//! 2 J_r(Φ_{j-1})/Δ_{j-1} ω_{j-1} + 4 (1/Δ_{j-1} + 1/Δ_j) ω_j + 2 A(Φ_j)/Δ_j ω_{j+1}
//!     = 6 (Φ_{j-1}/Δ_{j-1}² + Φ_j/Δ_j²) - β(Φ_{j-1}, A(Φ_{j-1}) ω_j)
//! ```
//!
//! (known end rates moved to the right), where `β(φ, φ')` is the part of the angular
//! acceleration quadratic in `φ'`. `β` depends on the unknowns, so, as scipy, the system is
//! solved by fixed-point iteration from `ω_j = Φ_{j-1}/Δ_{j-1}`: at most 10 solves, stopping when
//! every component changes by less than `1e-9 (1 + |ω|)`. The block matrix does not change
//! between iterations; it is factored once (block LU without pivoting, stable since it is block
//! diagonally dominant: `‖J_r‖, ‖A‖ <= π/2` for `θ <= π`) and each iteration is a forward and a
//! back substitution. Unlike scipy, an iteration that has not settled is an error (see
//! [`ACCEPT`]).
//!
//! ## Evaluation
//!
//! Order 0 is the rotation, order 1 the angular rate `J_r(φ) φ'` and order 2 the angular
//! acceleration `J_r(φ) φ'' + β(φ, φ')`, both in the **body frame** as scipy returns them
//! ([`Frame::Body`]); the world-frame vectors are `R(t)` times those. Outside the keys the end
//! pieces' polynomials continue ([`Extrapolate::Extrapolate`], scipy's behaviour), or the end keys
//! hold ([`Extrapolate::Clamp`]), or it is an error.
//!
//! ```
//! use marey::f64::interp::{Extrapolate, Frame};
//! use marey::f64::spline::RotationSpline;
//! use marey::f64::Quat;
//! let q: Vec<[f64; 4]> = [0.0, 0.5, 1.5]
//!     .iter()
//!     .map(|&a| Quat::from_rotation_z(a).to_array())
//!     .collect();
//! let s = RotationSpline::new(&[0.0, 1.0, 3.0], &q).unwrap();
//! let mut w = [[0.0; 3]; 1];
//! s.eval_rate(&[1.0], &mut w, Frame::Body, Extrapolate::Error).unwrap();
//! // About one fixed axis, every rate is about that axis.
//! assert!(w[0][0].abs() < 1e-12 && w[0][1].abs() < 1e-12 && w[0][2] > 0.0);
//! ```

use super::fastmath;
use super::interp::{
    body_turn, clamp_time, sin_cos_slice, unit_keys, Cursor, Extrapolate, Frame, KeyTimes, Path,
    CHUNK,
};
use super::prelude::*;

/// scipy's iteration limit for the angular-rate solve.
pub const MAX_ITER: usize = 10;
/// The relative tolerance for the angular-rate solve: scipy's `1e-9` in `f64`, `1e-5` in `f32`
/// (where `1e-9` is below rounding).
pub const TOL: Real = if Real::EPSILON < 1e-10 { 1e-9 } else { 1e-5 };
/// The largest relative change of the last solve that is still accepted when [`MAX_ITER`] solves
/// did not reach [`TOL`]. scipy accepts any last iterate. With large turns between keys its
/// iteration converges slowly (the last change is then 1e-6 to 1e-3: the result is C1 exactly
/// and C2 to about that relative accuracy) or diverges (changes near 1 and growing, rates
/// overflowing): marey returns scipy's result in the first case and an error in the second.
pub const ACCEPT: Real = 1e-2;

/// Settings of the angular-rate iteration; [`Solver::default`] is scipy's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solver {
    /// At most this many solves ([`MAX_ITER`]).
    pub max_iter: usize,
    /// Stop when every component changes by less than `tol (1 + |ω|)` ([`TOL`]).
    pub tol: Real,
    /// After `max_iter` solves, accept the last iterate if its relative change is below this
    /// ([`ACCEPT`]); else `Err`. Set it to `tol` to accept only converged results.
    pub accept: Real,
}

impl Default for Solver {
    fn default() -> Self {
        Self {
            max_iter: MAX_ITER,
            tol: TOL,
            accept: ACCEPT,
        }
    }
}

/// One interval: `φ(s) = ((c3 s + c2) s + c1) s` for `s = t - t0`.
#[derive(Clone, Copy, Debug)]
struct SplineSegment {
    t0: Real,
    key: Quat,
    c1: Vec3,
    c2: Vec3,
    c3: Vec3,
}

/// scipy's `RotationSpline`: rotation vectors cubic in time between keys, continuous angular rate
/// and acceleration. See the [module documentation](self) for the construction.
#[derive(Clone, Debug)]
pub struct RotationSpline {
    keys: KeyTimes,
    segs: Vec<SplineSegment>,
    rates: Vec<Vec3>,
    iterations: usize,
}

/// Horner-free even series `Σ c_k x^k` in `x = θ²`.
#[inline(always)]
fn series(x: Real, c: &[Real]) -> Real {
    c.iter().rev().fold(0.0, |acc, &ck| acc * x + ck)
}

/// Below this angle the closed forms of the coefficients lose digits to cancellation
/// (`(−2θ + 3 sin θ − θ cos θ)/θ⁵` by `≈ 60 ε/θ⁴`); the series (six terms) is exact to rounding.
const SERIES_BELOW: Real = 0.25;

/// `(1 - cos θ)/θ²` and `(θ - sin θ)/θ³`, the coefficients of `J_r`.
#[inline(always)]
fn jr_coeffs(theta: Real) -> (Real, Real) {
    let x = theta * theta;
    if theta < SERIES_BELOW {
        (
            series(
                x,
                &[
                    1.0 / 2.0,
                    -1.0 / 24.0,
                    1.0 / 720.0,
                    -1.0 / 40320.0,
                    1.0 / 3628800.0,
                ],
            ),
            series(
                x,
                &[
                    1.0 / 6.0,
                    -1.0 / 120.0,
                    1.0 / 5040.0,
                    -1.0 / 362880.0,
                    1.0 / 39916800.0,
                ],
            ),
        )
    } else {
        let (s, c) = fastmath::sin_cos(theta);
        ((1.0 - c) / x, (theta - s) / (x * theta))
    }
}

/// `J_r(φ) v = v - k1 φ×v + k2 φ×(φ×v)`: rotation-vector rate to body angular rate.
#[inline(always)]
pub(crate) fn jr_apply(phi: Vec3, v: Vec3) -> Vec3 {
    let (k1, k2) = jr_coeffs(phi.length());
    let c = phi.cross(v);
    v - c * k1 + phi.cross(c) * k2
}

/// `J_r(φ)` as a matrix.
fn jr_matrix(phi: Vec3) -> Mat3 {
    let (k1, k2) = jr_coeffs(phi.length());
    let s = skew(phi);
    Mat3::IDENTITY - s * k1 + s * s * k2
}

/// `A(φ) = J_r(φ)⁻¹ = I + [φ]×/2 + k [φ]×²`, `k = (1 - (θ/2) cot(θ/2))/θ²`.
pub(crate) fn a_matrix(phi: Vec3) -> Mat3 {
    let theta = phi.length();
    let k = if theta < SERIES_BELOW {
        series(
            theta * theta,
            &[
                1.0 / 12.0,
                1.0 / 720.0,
                1.0 / 30240.0,
                1.0 / 1209600.0,
                1.0 / 47900160.0,
            ],
        )
    } else {
        (1.0 - 0.5 * theta / (0.5 * theta).tan()) / (theta * theta)
    };
    let s = skew(phi);
    Mat3::IDENTITY + s * 0.5 + s * s * k
}

fn skew(v: Vec3) -> Mat3 {
    Mat3::from_cols(
        Vec3::new(0.0, v.z, -v.y),
        Vec3::new(-v.z, 0.0, v.x),
        Vec3::new(v.y, -v.x, 0.0),
    )
}

/// `β(φ, φ')`, the part of the angular acceleration quadratic in `φ'`:
/// `(φ·φ') (k1 φ×φ' + k2 φ×(φ×φ')) + k3 φ'×(φ×φ')`.
#[inline(always)]
fn beta(phi: Vec3, dphi: Vec3) -> Vec3 {
    let theta = phi.length();
    let x = theta * theta;
    let (k1, k2, k3) = if theta < SERIES_BELOW {
        (
            series(
                x,
                &[
                    1.0 / 12.0,
                    -1.0 / 180.0,
                    1.0 / 6720.0,
                    -1.0 / 453600.0,
                    1.0 / 47900160.0,
                ],
            ),
            series(
                x,
                &[
                    -1.0 / 60.0,
                    1.0 / 1260.0,
                    -1.0 / 60480.0,
                    1.0 / 4989600.0,
                    -1.0 / 622702080.0,
                ],
            ),
            series(
                x,
                &[
                    1.0 / 6.0,
                    -1.0 / 120.0,
                    1.0 / 5040.0,
                    -1.0 / 362880.0,
                    1.0 / 39916800.0,
                ],
            ),
        )
    } else {
        let (s, c) = fastmath::sin_cos(theta);
        (
            (2.0 * (1.0 - c) - theta * s) / (x * x),
            (3.0 * s - 2.0 * theta - theta * c) / (x * x * theta),
            (theta - s) / (x * theta),
        )
    };
    let dp = phi.dot(dphi);
    let cp = phi.cross(dphi);
    (cp * k1 + phi.cross(cp) * k2) * dp + dphi.cross(cp) * k3
}

/// `(sin(θ/2)/θ) φ, cos(θ/2)`: the quaternion of the rotation vector `φ`.
#[inline(always)]
fn exp_rotvec(phi: Vec3) -> Quat {
    let theta = phi.length();
    let (s, c) = fastmath::sin_cos(0.5 * theta);
    let k = if theta > 0.0 { s / theta } else { 0.5 };
    Quat::from_xyzw(phi.x * k, phi.y * k, phi.z * k, c)
}

impl RotationSpline {
    /// Builds the spline with scipy's solver settings ([`Solver::default`]). `quats` are
    /// `(x, y, z, w)`, normalised here.
    ///
    /// # Errors
    ///
    /// Too few keys (< 2), non-finite or non-increasing times, a length mismatch, a non-finite or
    /// zero quaternion (each naming index and value); the angular-rate iteration not converging
    /// (`InvalidArgument`, with the largest change left; see [`ACCEPT`]).
    pub fn new(times: &[Real], quats: &[[Real; 4]]) -> Result<Self> {
        Self::with_solver(times, quats, Solver::default())
    }

    /// Builds the spline with the given iteration settings.
    ///
    /// # Errors
    ///
    /// As [`RotationSpline::new`]; `max_iter == 0`, `tol` or `accept` not positive is
    /// `InvalidArgument`.
    pub fn with_solver(times: &[Real], quats: &[[Real; 4]], solver: Solver) -> Result<Self> {
        let Solver {
            max_iter,
            tol,
            accept,
        } = solver;
        if max_iter == 0 || tol.is_nan() || tol <= 0.0 || accept.is_nan() || accept <= 0.0 {
            return Err(Error::InvalidArgument {
                what: "solver",
                message: format!(
                    "need max_iter >= 1, tol > 0 and accept > 0, got {max_iter}, {tol} and {accept}"
                ),
            });
        }
        let keys = KeyTimes::new(times, 2)?;
        check_len("rotations", quats.len(), times.len(), false)?;
        let q = unit_keys(quats)?;
        let n = q.len();
        let dt: Vec<Real> = times.windows(2).map(|w| w[1] - w[0]).collect();
        let phi: Vec<Vec3> = q
            .windows(2)
            .map(|w| {
                let (axis, angle, _) = body_turn(w[0], w[1], Path::Shortest);
                axis * angle
            })
            .collect();
        // rates[i]: angular rate at key i. Ends: the end intervals' mean rates; interior keys
        // start (as scipy) from the mean rate of the interval that ends there.
        let mut rates: Vec<Vec3> = (0..n)
            .map(|i| phi[i.max(1) - 1] / dt[i.max(1) - 1])
            .collect();
        let mut iterations = 0;
        if n > 2 {
            iterations = solve_rates(&dt, &phi, &mut rates, max_iter, tol, accept)?;
        }
        let segs = (0..n - 1)
            .map(|i| {
                let h = dt[i];
                let w0 = rates[i];
                let d1 = a_matrix(phi[i]) * rates[i + 1];
                SplineSegment {
                    t0: times[i],
                    key: q[i],
                    c1: w0,
                    c2: (phi[i] * 3.0 - w0 * (2.0 * h) - d1 * h) / (h * h),
                    c3: (phi[i] * -2.0 + w0 * h + d1 * h) / (h * h * h),
                }
            })
            .collect();
        Ok(Self {
            keys,
            segs,
            rates,
            iterations,
        })
    }

    /// The key times.
    #[must_use]
    pub fn times(&self) -> &[Real] {
        self.keys.as_slice()
    }

    /// The body-frame angular rate at each key (rad/s), as solved.
    #[must_use]
    pub fn key_rates(&self) -> &[Vec3] {
        &self.rates
    }

    /// How many solves the angular-rate iteration took (0 for two keys).
    #[must_use]
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Segment and local time for one (already checked) sample; the clamp has been applied.
    #[inline(always)]
    fn locate(&self, cur: &mut Cursor, t: Real) -> (&SplineSegment, Real) {
        let i = cur.seek::<false>(self.keys.as_slice(), t);
        let s = &self.segs[i];
        (s, t - s.t0)
    }

    /// Rotations at many times (`(x, y, z, w)` rows), nothing allocated; sorted times walk a
    /// cursor, unsorted ones binary-search.
    ///
    /// # Errors
    ///
    /// `out.len() != t.len()`, a non-finite time, or a time outside the keys under
    /// [`Extrapolate::Error`].
    pub fn eval(&self, t: &[Real], out: &mut [[Real; 4]], mode: Extrapolate) -> Result<()> {
        check_len("out", out.len(), t.len(), false)?;
        self.keys.check_samples(t, mode)?;
        let (lo, hi) = self.keys.domain();
        let mut cur = Cursor::default();
        // Per chunk: locate and evaluate the cubic; sine and cosine in a loop of their own (it
        // vectorises); compose.
        let mut idx = [0u32; CHUNK];
        let mut phi = [Vec3::ZERO; CHUNK];
        let mut theta = [0.0; CHUNK];
        let mut half = [0.0; CHUNK];
        let mut sn = [0.0; CHUNK];
        let mut cs = [0.0; CHUNK];
        for (tc, oc) in t.chunks(CHUNK).zip(out.chunks_mut(CHUNK)) {
            let n = tc.len();
            for k in 0..n {
                let x = clamp_time(tc[k], lo, hi, mode);
                let i = cur.seek::<false>(self.keys.as_slice(), x);
                let seg = &self.segs[i];
                let s = x - seg.t0;
                let p = ((seg.c3 * s + seg.c2) * s + seg.c1) * s;
                idx[k] = i as u32;
                phi[k] = p;
                theta[k] = p.length();
                half[k] = 0.5 * theta[k];
            }
            sin_cos_slice(&half[..n], &mut sn[..n], &mut cs[..n]);
            for k in 0..n {
                let key = self.segs[idx[k] as usize].key;
                let f = if theta[k] > 0.0 {
                    sn[k] / theta[k]
                } else {
                    0.5
                };
                let p = phi[k] * f;
                oc[k] = (key * Quat::from_xyzw(p.x, p.y, p.z, cs[k])).to_array();
            }
        }
        Ok(())
    }

    /// Angular rates (rad/s) at many times, in `frame` (scipy's `spline(t, 1)` is
    /// [`Frame::Body`]). Zero outside the keys under [`Extrapolate::Clamp`].
    ///
    /// # Errors
    ///
    /// As [`RotationSpline::eval`].
    pub fn eval_rate(
        &self,
        t: &[Real],
        out: &mut [[Real; 3]],
        frame: Frame,
        mode: Extrapolate,
    ) -> Result<()> {
        self.eval_derivative(t, out, frame, mode, 1)
    }

    /// Angular accelerations (rad/s²) at many times, in `frame` (scipy's `spline(t, 2)` is
    /// [`Frame::Body`]; the world-frame acceleration is `R(t)` times the body one). Zero outside
    /// the keys under [`Extrapolate::Clamp`].
    ///
    /// # Errors
    ///
    /// As [`RotationSpline::eval`].
    pub fn eval_acceleration(
        &self,
        t: &[Real],
        out: &mut [[Real; 3]],
        frame: Frame,
        mode: Extrapolate,
    ) -> Result<()> {
        self.eval_derivative(t, out, frame, mode, 2)
    }

    fn eval_derivative(
        &self,
        t: &[Real],
        out: &mut [[Real; 3]],
        frame: Frame,
        mode: Extrapolate,
        order: u8,
    ) -> Result<()> {
        check_len("out", out.len(), t.len(), false)?;
        self.keys.check_samples(t, mode)?;
        let (lo, hi) = self.keys.domain();
        let mut cur = Cursor::default();
        for (o, &t) in out.iter_mut().zip(t) {
            let (seg, s) = self.locate(&mut cur, t);
            let phi = ((seg.c3 * s + seg.c2) * s + seg.c1) * s;
            let dphi = (seg.c3 * (3.0 * s) + seg.c2 * 2.0) * s + seg.c1;
            let v = if order == 1 {
                jr_apply(phi, dphi)
            } else {
                let ddphi = seg.c3 * (6.0 * s) + seg.c2 * 2.0;
                jr_apply(phi, ddphi) + beta(phi, dphi)
            };
            let v = match frame {
                Frame::Body => v,
                Frame::World => (seg.key * exp_rotvec(phi)) * v,
            };
            let inside = mode != Extrapolate::Clamp || (t >= lo && t <= hi);
            *o = if inside { v.to_array() } else { [0.0; 3] };
        }
        Ok(())
    }
}

/// The fixed-point iteration for the interior key rates (see the module documentation).
/// `rates` holds the end rates and the initial guesses; returns the number of solves.
fn solve_rates(
    dt: &[Real],
    phi: &[Vec3],
    rates: &mut [Vec3],
    max_iter: usize,
    tol: Real,
    accept: Real,
) -> Result<usize> {
    let n = rates.len();
    let m = n - 2; // unknowns: rates[1..=m]
    let a: Vec<Mat3> = phi.iter().map(|&p| a_matrix(p)).collect();
    let jr: Vec<Mat3> = phi.iter().map(|&p| jr_matrix(p)).collect();
    // Block row r (key r + 1): lower[r] ω_r + diag[r] ω_{r+1} + upper[r] ω_{r+2} = rhs[r].
    let lower = |r: usize| jr[r] * (2.0 / dt[r]);
    let upper = |r: usize| a[r + 1] * (2.0 / dt[r + 1]);
    let diag = |r: usize| 4.0 * (1.0 / dt[r] + 1.0 / dt[r + 1]);

    // Block LU once: dinv[r] = (diag_r - lower_r c[r-1])⁻¹, c[r] = dinv[r] upper_r.
    let mut dinv = Vec::with_capacity(m);
    let mut c = Vec::with_capacity(m);
    for r in 0..m {
        let mut d = Mat3::from_diagonal(Vec3::splat(diag(r)));
        if r > 0 {
            d -= lower(r) * c[r - 1];
        }
        let det = d.determinant();
        if !(det.is_finite() && det.abs() > 0.0) {
            return Err(Error::Degenerate {
                what: "rotations",
                index: r + 1,
                detail: format!("singular angular-rate system (pivot determinant {det})"),
            });
        }
        let di = d.inverse();
        c.push(if r + 1 < m { di * upper(r) } else { Mat3::ZERO });
        dinv.push(di);
    }

    let mut rhs0: Vec<Vec3> = (0..m)
        .map(|r| (phi[r] / (dt[r] * dt[r]) + phi[r + 1] / (dt[r + 1] * dt[r + 1])) * 6.0)
        .collect();
    rhs0[0] -= jr[0] * rates[0] * (2.0 / dt[0]);
    rhs0[m - 1] -= a[n - 2] * rates[n - 1] * (2.0 / dt[n - 2]);

    let mut y = vec![Vec3::ZERO; m];
    let mut worst = Real::INFINITY;
    for iteration in 1..=max_iter {
        // Forward substitution with the quadratic term of the current rates.
        for r in 0..m {
            let b = rhs0[r] - beta(phi[r], a[r] * rates[r + 1]);
            let b = if r > 0 { b - lower(r) * y[r - 1] } else { b };
            y[r] = dinv[r] * b;
        }
        // Back substitution, updating the rates and measuring the change.
        let mut converged = true;
        worst = 0.0;
        let mut next = Vec3::ZERO;
        for r in (0..m).rev() {
            let w = if r + 1 < m { y[r] - c[r] * next } else { y[r] };
            let delta = (w - rates[r + 1]).abs();
            let limit = (Vec3::ONE + w.abs()) * tol;
            converged &= delta.cmplt(limit).all();
            worst = worst.max((delta / (Vec3::ONE + w.abs())).max_element());
            rates[r + 1] = w;
            next = w;
        }
        if !worst.is_finite() {
            break;
        }
        if converged {
            return Ok(iteration);
        }
    }
    if worst <= accept {
        return Ok(max_iter);
    }
    Err(Error::InvalidArgument {
        what: "rotations",
        message: format!(
            "the angular-rate iteration of the rotation spline did not converge in {max_iter} \
             iterations (largest relative change {worst:e}, tolerance {tol:e}, accepted \
             {accept:e})"
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f64_only() -> bool {
        Real::EPSILON < 1e-10
    }

    fn keys(n: usize, seed: u64) -> (Vec<Real>, Vec<[Real; 4]>) {
        // A small deterministic generator: uneven times, large random turns.
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) as Real
        };
        let mut t = vec![0.0];
        for _ in 1..n {
            let last = *t.last().unwrap();
            t.push(last + 0.2 + 1.5 * next());
        }
        let q = (0..n)
            .map(|_| {
                let v = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5);
                Quat::from_scaled_axis(v * 2.0).to_array()
            })
            .collect();
        (t, q)
    }

    fn rot(s: &RotationSpline, t: Real) -> Quat {
        let mut o = [[0.0; 4]; 1];
        s.eval(&[t], &mut o, Extrapolate::Extrapolate).unwrap();
        Quat::from_array(o[0])
    }

    fn deriv(s: &RotationSpline, t: Real, order: u8, frame: Frame) -> Vec3 {
        let mut o = [[0.0; 3]; 1];
        s.eval_derivative(&[t], &mut o, frame, Extrapolate::Extrapolate, order)
            .unwrap();
        Vec3::from_array(o[0])
    }

    #[test]
    fn passes_through_keys() {
        let (t, q) = keys(7, 1);
        let s = RotationSpline::new(&t, &q).unwrap();
        let tol = if f64_only() { 1e-12 } else { 1e-5 };
        for i in 0..t.len() {
            let a = rot(&s, t[i]);
            let b = Quat::from_array(q[i]).normalize();
            assert!((a - b).length().min((a + b).length()) < tol, "key {i}");
        }
    }

    #[test]
    fn rates_are_derivatives_and_c2_at_keys() {
        if !f64_only() {
            return; // finite differences need f64
        }
        let (t, q) = keys(8, 2);
        let s = RotationSpline::new(&t, &q).unwrap();
        assert!(s.iterations() >= 1 && s.iterations() <= MAX_ITER);
        // The rate is the derivative of the rotation (body frame), the acceleration that of the
        // rate, away from the keys.
        let h = 1e-5;
        for k in 0..40 {
            let x = t[0] + (t[7] - t[0]) * (k as Real + 0.37) / 40.0;
            let (a, b) = (rot(&s, x - h), rot(&s, x + h));
            let b = if a.dot(b) < 0.0 { -b } else { b };
            let num = (a.conjugate() * b).to_scaled_axis() / (2.0 * h);
            let w = deriv(&s, x, 1, Frame::Body);
            assert!(
                (num - w).length() < 1e-7 * (1.0 + w.length()),
                "{x}: {num} {w}"
            );
            let num_w = (b * a.conjugate()).to_scaled_axis() / (2.0 * h);
            assert!((num_w - deriv(&s, x, 1, Frame::World)).length() < 1e-7 * (1.0 + w.length()));
            let acc =
                (deriv(&s, x + h, 1, Frame::Body) - deriv(&s, x - h, 1, Frame::Body)) / (2.0 * h);
            let al = deriv(&s, x, 2, Frame::Body);
            assert!(
                (acc - al).length() < 1e-6 * (1.0 + al.length()),
                "{x}: {acc} {al}"
            );
            let acc_w =
                (deriv(&s, x + h, 1, Frame::World) - deriv(&s, x - h, 1, Frame::World)) / (2.0 * h);
            assert!((acc_w - deriv(&s, x, 2, Frame::World)).length() < 1e-6 * (1.0 + al.length()));
        }
        // C2: the rate and acceleration on either side of every interior key agree (C1 of the
        // value and rate is shown by the first loop, here both one-sided limits are compared).
        for &k in &t[1..7] {
            for order in [1, 2] {
                let l = deriv(&s, k - 1e-9, order, Frame::Body);
                let r = deriv(&s, k + 1e-9, order, Frame::Body);
                assert!(
                    (l - r).length() < 1e-6 * (1.0 + l.length()),
                    "order {order} at {k}"
                );
            }
            let l = rot(&s, k - 1e-9);
            let r = rot(&s, k + 1e-9);
            assert!((l - r).length().min((l + r).length()) < 1e-8);
        }
    }

    #[test]
    fn single_axis_is_the_scalar_cubic_spline() {
        // About one fixed axis φ is a scalar C2 cubic spline of the angles, with end slopes
        // equal to the end intervals' mean rates; check its defining equations.
        let t = [0.0, 1.0, 1.5, 4.0];
        let ang: [Real; 4] = [0.0, 0.8, 0.3, 2.0];
        let q: Vec<[Real; 4]> = ang
            .iter()
            .map(|&a| Quat::from_rotation_y(a).to_array())
            .collect();
        let s = RotationSpline::new(&t, &q).unwrap();
        let w: Vec<Real> = s.key_rates().iter().map(|v| v.y).collect();
        let tol = if f64_only() { 1e-8 } else { 1e-3 };
        assert!((w[0] - 0.8).abs() < tol && (w[3] - 1.7 / 2.5).abs() < tol);
        for j in 1..3 {
            let (h0, h1) = (t[j] - t[j - 1], t[j + 1] - t[j]);
            let (d0, d1) = (ang[j] - ang[j - 1], ang[j + 1] - ang[j]);
            let lhs =
                2.0 * w[j - 1] / h0 + 4.0 * (1.0 / h0 + 1.0 / h1) * w[j] + 2.0 * w[j + 1] / h1;
            assert!((lhs - 6.0 * (d0 / (h0 * h0) + d1 / (h1 * h1))).abs() < 10.0 * tol);
        }
    }

    #[test]
    fn two_keys_is_slerp() {
        let q = [
            Quat::from_rotation_x(0.4).to_array(),
            Quat::from_rotation_y(2.0).to_array(),
        ];
        let s = RotationSpline::new(&[1.0, 3.0], &q).unwrap();
        let sl = super::super::interp::Slerp::new(&[1.0, 3.0], &q).unwrap();
        let tol = if f64_only() { 1e-12 } else { 1e-5 };
        for x in [1.0, 1.3, 2.0, 2.9, 3.0] {
            let a = rot(&s, x);
            let b = sl.sample(x, Extrapolate::Error).unwrap();
            assert!((a - b).length().min((a + b).length()) < tol);
        }
    }

    #[test]
    fn extrapolation_modes() {
        let (t, q) = keys(4, 3);
        let s = RotationSpline::new(&t, &q).unwrap();
        let mut o = [[0.0; 4]; 1];
        assert!(s.eval(&[t[3] + 1.0], &mut o, Extrapolate::Error).is_err());
        s.eval(&[t[0] - 1.0], &mut o, Extrapolate::Clamp).unwrap();
        let k0 = Quat::from_array(q[0]).normalize();
        assert!((Quat::from_array(o[0]) - k0).length() < 1e-5);
        let mut w = [[1.0; 3]; 1];
        s.eval_rate(&[t[3] + 1.0], &mut w, Frame::Body, Extrapolate::Clamp)
            .unwrap();
        assert_eq!(w[0], [0.0; 3]);
        s.eval_rate(
            &[t[3] + 0.01],
            &mut w,
            Frame::Body,
            Extrapolate::Extrapolate,
        )
        .unwrap();
        assert!(Vec3::from_array(w[0]).length() > 0.0);
    }

    #[test]
    fn non_convergence_is_an_error() {
        let (t, q) = keys(6, 4);
        let strict = Solver {
            max_iter: 1,
            tol: 1e-30,
            accept: 1e-30,
        };
        let e = RotationSpline::with_solver(&t, &q, strict).unwrap_err();
        assert!(
            e.to_string().contains("did not converge in 1 iterations"),
            "{e}"
        );
        let lax = Solver {
            max_iter: 1,
            tol: 1e-30,
            accept: 1e30,
        };
        assert_eq!(
            RotationSpline::with_solver(&t, &q, lax)
                .unwrap()
                .iterations(),
            1
        );
        let zero = Solver {
            max_iter: 0,
            ..Solver::default()
        };
        assert!(RotationSpline::with_solver(&t, &q, zero).is_err());
        // Large turns between keys close in time: the iteration diverges (scipy returns garbage).
        let t = [0.0, 0.1, 0.2, 2.0, 2.1, 2.2];
        let q: Vec<[Real; 4]> = [0.0, 3.0, 0.5, 2.5, -0.3, 2.9]
            .iter()
            .enumerate()
            .map(|(i, &a)| {
                let axis = [Vec3::X, Vec3::Y, Vec3::Z][i % 3];
                Quat::from_axis_angle(axis, a).to_array()
            })
            .collect();
        let e = RotationSpline::new(&t, &q).unwrap_err();
        assert!(e.to_string().contains("did not converge"), "{e}");
    }

    #[test]
    fn invalid_input() {
        let (t, q) = keys(4, 5);
        {
            let e = RotationSpline::new(&t[..1], &q[..1]).unwrap_err();
            assert_eq!(
                e,
                Error::TooFewKeys {
                    what: "times",
                    needed: 2,
                    found: 1
                }
            );
        }
        {
            let mut t = t.clone();
            t[2] = t[1];
            let e = RotationSpline::new(&t, &q).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::NotIncreasing {
                        what: "times",
                        index: 2,
                        ..
                    }
                ),
                "{e}"
            );
        }
        {
            let mut t = t.clone();
            t[1] = Real::NAN;
            let e = RotationSpline::new(&t, &q).unwrap_err();
            assert!(matches!(
                e,
                Error::NonFinite {
                    what: "times",
                    index: 1,
                    ..
                }
            ));
        }
        {
            let mut q = q.clone();
            q[3] = [0.0; 4];
            let e = RotationSpline::new(&t, &q).unwrap_err();
            assert!(matches!(
                e,
                Error::Degenerate {
                    what: "rotations",
                    index: 3,
                    ..
                }
            ));
        }
        {
            let e = RotationSpline::new(&t, &q[..3]).unwrap_err();
            assert!(matches!(
                e,
                Error::Length {
                    what: "rotations",
                    found: 3,
                    ..
                }
            ));
        }
        {
            let s = RotationSpline::new(&t, &q).unwrap();
            let mut o = [[0.0; 4]; 2];
            let e = s
                .eval(&[0.5, Real::INFINITY], &mut o, Extrapolate::Extrapolate)
                .unwrap_err();
            assert!(matches!(
                e,
                Error::NonFinite {
                    what: "times",
                    index: 1,
                    ..
                }
            ));
            assert!(s.eval(&[0.5], &mut o, Extrapolate::Extrapolate).is_err());
        }
    }
}
