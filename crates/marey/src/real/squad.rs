//! Shoemake's squad (spherical quadrangle interpolation) over uneven key times.
//!
//! Between keys `q_i` and `q_{i+1}`, with `h = (t - t_i) / Δ_i`,
//!
//! ```text
//! squad(h) = slerp(slerp(q_i, q_{i+1}, h), slerp(a_i, b_{i+1}, h), 2h(1 - h))
//! ```
//!
//! where `a_i` (leaving key `i`) and `b_{i+1}` (arriving at key `i + 1`) are inner control
//! points. The outer `slerp(q_i, q_{i+1}, h)` takes the short way; the inner one (from `a_i` to
//! `b_{i+1}`) and the blend between the two curves go the way their quaternions point, without
//! flipping to the short arc (Shoemake's "slerp without inversion"): the two curves can be more
//! than 180° apart mid-interval, and a short-arc blend would jump there. Write `Log` for the rotation vector of a quaternion and `L_i = Log(q_i⁻¹ q_{i+1})` (the
//! short way). At `h = 0` the body-frame velocity of `squad` per unit of `h` is
//! `L_i + 2 Log(q_i⁻¹ a_i)`, at `h = 1` it is `L_i - 2 Log(q_{i+1}⁻¹ b_{i+1})`. Picking one
//! angular rate `ω_i` (rad/s, body frame of `q_i`) at each key and solving for the control points
//! makes the curve C1 in time:
//!
//! ```text
//! a_i = q_i Exp((ω_i Δ_i     - L_i    ) / 2)
//! b_i = q_i Exp((L_{i-1} - ω_i Δ_{i-1}) / 2)
//! ω_i = (Δ_i L_{i-1}/Δ_{i-1} + Δ_{i-1} L_i/Δ_i) / (Δ_{i-1} + Δ_i)    (interior keys)
//! ω_0 = L_0/Δ_0,  ω_{n-1} = L_{n-2}/Δ_{n-2}                            (end keys: a_0 = q_0, b_{n-1} = q_{n-1})
//! ```
//!
//! `ω_i` is the slope at the middle of the parabola through the three keys (in the rotation
//! vectors of `q_i`'s frame, where `Log(q_i⁻¹ q_{i-1}) = -L_{i-1}`). With equal intervals it is
//! `(L_{i-1} + L_i) / 2`, and then `a_i = b_i = q_i Exp(-(Log(q_i⁻¹ q_{i+1}) + Log(q_i⁻¹ q_{i-1}))/4)`,
//! Shoemake's control point. With uneven intervals `a_i ≠ b_i`: one shared point cannot give
//! both sides the same rate in seconds.
//!
//! Where a key's rate would put a control point more than 90° from its key (a large turn in a
//! short interval beside a long one), the rate is shortened, the same on both sides, just enough:
//! beyond 180° `Log` would wrap and the curve would jump.
//!
//! The value is continuous and the angular velocity continuous at keys (C1); the acceleration
//! jumps there (use [`RotationSpline`](super::spline::RotationSpline) for C2).

use super::interp::{
    axis_angle_of, body_turn, clamp_time, unit_keys, Cursor, Extrapolate, Frame, KeyTimes, Path,
};
use super::prelude::*;
use super::spline::{a_matrix, jr_apply};

/// One interval: the outer slerp `P(h) = start Exp(h lp)` and the inner `Q(h) = a Exp(h lq)`.
#[derive(Clone, Copy, Debug)]
struct SquadSegment {
    t0: Real,
    inv_dt: Real,
    start: Quat,
    lp: Vec3,
    a: Quat,
    lq: Vec3,
}

/// Shoemake's squad through keys at uneven times; see the [module documentation](self).
///
/// ```
/// use marey::f64::interp::Extrapolate;
/// use marey::f64::squad::Squad;
/// use marey::f64::Quat;
/// let q: Vec<[f64; 4]> = [0.0, 0.5, 1.5].iter().map(|&a| Quat::from_rotation_z(a).to_array()).collect();
/// let s = Squad::new(&[0.0, 1.0, 3.0], &q).unwrap();
/// let mut out = [[0.0; 4]; 1];
/// s.eval(&[1.0], &mut out, Extrapolate::Error).unwrap();
/// assert!((Quat::from_array(out[0]) - Quat::from_rotation_z(0.5)).length() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct Squad {
    keys: KeyTimes,
    segs: Vec<SquadSegment>,
}

fn exp_v(v: Vec3) -> Quat {
    Quat::from_scaled_axis(v)
}

/// The largest angle between a key and its control point (rad).
const MAX_OFFSET: Real = consts::FRAC_PI_2;

/// The largest `s` in `[0, 1]` with `|(s u - c) / 2| <= MAX_OFFSET`, given `|c| <= π`.
fn largest_scale(u: Vec3, c: Vec3) -> Real {
    let r = 2.0 * MAX_OFFSET;
    if (u - c).length() <= r {
        return 1.0;
    }
    // |s u - c|² = r² at the larger root of s²|u|² - 2 s u·c + |c|² - r² = 0.
    let (uu, uc) = (u.length_squared(), u.dot(c));
    let disc = (uc * uc - uu * (c.length_squared() - r * r)).max(0.0);
    ((uc + disc.sqrt()) / uu).clamp(0.0, 1.0)
}

impl Squad {
    /// Builds the control points. `quats` are `(x, y, z, w)`, normalised here.
    ///
    /// # Errors
    ///
    /// Too few keys (< 2), non-finite or non-increasing times, a length mismatch, a non-finite or
    /// zero quaternion: each names the index and value.
    pub fn new(times: &[Real], quats: &[[Real; 4]]) -> Result<Self> {
        let keys = KeyTimes::new(times, 2)?;
        check_len("rotations", quats.len(), times.len(), false)?;
        let mut q = unit_keys(quats)?;
        let n = q.len();
        // Make consecutive keys take the short way, so that q_{i+1} = q_i Exp(L_i) exactly in sign.
        let mut l = Vec::with_capacity(n - 1);
        for i in 0..n - 1 {
            let (axis, angle, end) = body_turn(q[i], q[i + 1], Path::Shortest);
            q[i + 1] = end;
            l.push(axis * angle);
        }
        let dt: Vec<Real> = times.windows(2).map(|w| w[1] - w[0]).collect();
        let rate = |i: usize| -> Vec3 {
            if i == 0 {
                l[0] / dt[0]
            } else if i == n - 1 {
                l[n - 2] / dt[n - 2]
            } else {
                (l[i - 1] * (dt[i] / dt[i - 1]) + l[i] * (dt[i - 1] / dt[i])) / (dt[i - 1] + dt[i])
            }
        };
        // Shorten a key's rate (both sides alike, so C1 stays) where a control point would be
        // more than MAX_OFFSET from its key: beyond π, Log would wrap and break the curve.
        let rates: Vec<Vec3> = (0..n)
            .map(|i| {
                let w = rate(i);
                let mut s: Real = 1.0;
                if i + 1 < n {
                    s = s.min(largest_scale(w * dt[i], l[i]));
                }
                if i > 0 {
                    s = s.min(largest_scale(w * dt[i - 1], l[i - 1]));
                }
                w * s
            })
            .collect();
        let segs = (0..n - 1)
            .map(|i| {
                let a = q[i] * exp_v((rates[i] * dt[i] - l[i]) * 0.5);
                let b = q[i + 1] * exp_v((l[i] - rates[i + 1] * dt[i]) * 0.5);
                SquadSegment {
                    t0: times[i],
                    inv_dt: 1.0 / dt[i],
                    start: q[i],
                    lp: l[i],
                    a,
                    // From a to b itself, not the short way to ±b: Q(1) must be b, on the
                    // side of P(1) = q_{i+1}, for the inner slerp below to end where it should.
                    lq: {
                        let (axis, angle) = axis_angle_of(a.conjugate() * b);
                        axis * angle
                    },
                }
            })
            .collect();
        Ok(Self { keys, segs })
    }

    /// The key times.
    #[must_use]
    pub fn times(&self) -> &[Real] {
        self.keys.as_slice()
    }

    /// Rotation and body-frame angular velocity (rad/s) at `t` in interval `seg`.
    #[inline]
    fn value_and_rate(seg: &SquadSegment, t: Real, want_rate: bool) -> (Quat, Vec3) {
        let h = (t - seg.t0) * seg.inv_dt;
        let p = seg.start * exp_v(seg.lp * h);
        let qq = seg.a * exp_v(seg.lq * h);
        // The inner slerp goes the way D = P⁻¹ Q points, without flipping to the short arc
        // (Shoemake's "slerp no invert"): P and Q move continuously in h, and once they are
        // more than 180° apart a short-arc slerp would jump to the other side.
        let d = p.conjugate() * qq;
        let (axis, angle) = axis_angle_of(d);
        let y = axis * angle;
        let g = 2.0 * h * (1.0 - h);
        let e = exp_v(y * g);
        let r = p * e;
        if !want_rate {
            return (r, Vec3::ZERO);
        }
        // d/dh of p Exp(g Y): body rate = Eᵀ lp + J_r(gY) (g' Y + g Y'), with Y' = A(Y) ω_D and
        // ω_D = lq - Dᵀ lp the body rate of D = P⁻¹ Q (the sign of D does not change Y').
        let dg = 2.0 - 4.0 * h;
        let wd = seg.lq - d.conjugate() * seg.lp;
        let dy = a_matrix(y) * wd;
        let w = e.conjugate() * seg.lp + jr_apply(y * g, y * dg + dy * g);
        (r, w * seg.inv_dt)
    }

    /// Rotations at many times (`(x, y, z, w)` rows).
    ///
    /// # Errors
    ///
    /// `out.len() != t.len()`, a non-finite time, or one outside the keys under
    /// [`Extrapolate::Error`].
    pub fn eval(&self, t: &[Real], out: &mut [[Real; 4]], mode: Extrapolate) -> Result<()> {
        check_len("out", out.len(), t.len(), false)?;
        self.keys.check_samples(t, mode)?;
        let (lo, hi) = self.keys.domain();
        let mut cur = Cursor::default();
        for (o, &t) in out.iter_mut().zip(t) {
            let t = clamp_time(t, lo, hi, mode);
            let seg = &self.segs[cur.seek::<false>(self.keys.as_slice(), t)];
            *o = Self::value_and_rate(seg, t, false).0.to_array();
        }
        Ok(())
    }

    /// Angular velocities (rad/s) at many times in `frame`; zero outside the keys under
    /// [`Extrapolate::Clamp`].
    ///
    /// # Errors
    ///
    /// As [`Squad::eval`].
    pub fn eval_angular_velocity(
        &self,
        t: &[Real],
        out: &mut [[Real; 3]],
        frame: Frame,
        mode: Extrapolate,
    ) -> Result<()> {
        check_len("out", out.len(), t.len(), false)?;
        self.keys.check_samples(t, mode)?;
        let (lo, hi) = self.keys.domain();
        let mut cur = Cursor::default();
        for (o, &t) in out.iter_mut().zip(t) {
            let seg = &self.segs[cur.seek::<false>(self.keys.as_slice(), t)];
            let (r, w) = Self::value_and_rate(seg, t, true);
            let w = if frame == Frame::World { r * w } else { w };
            let inside = mode != Extrapolate::Clamp || (t >= lo && t <= hi);
            *o = if inside { w.to_array() } else { [0.0; 3] };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log_short(d: Quat) -> Vec3 {
        let (axis, angle, _) = body_turn(Quat::IDENTITY, d, Path::Shortest);
        axis * angle
    }

    fn f64_only() -> bool {
        Real::EPSILON < 1e-10
    }

    fn dist(a: Quat, b: Quat) -> Real {
        2.0 * (a - b).length().min((a + b).length())
    }

    fn keys() -> (Vec<Real>, Vec<[Real; 4]>) {
        let t = vec![0.0, 0.3, 1.6, 1.9, 4.0, 4.5];
        let q = [
            Quat::from_rotation_x(0.3),
            Quat::from_rotation_y(1.7) * Quat::from_rotation_x(-1.0),
            Quat::from_rotation_z(2.6),
            Quat::from_rotation_z(2.6) * Quat::from_rotation_x(0.4),
            Quat::from_xyzw(0.5, -0.5, 0.5, -0.5), // w < 0: the sign must not matter
            Quat::from_rotation_y(-2.0),
        ];
        (t, q.iter().map(|q| q.to_array()).collect())
    }

    fn sample(s: &Squad, t: Real) -> (Quat, Vec3) {
        let mut o = [[0.0; 4]; 1];
        let mut w = [[0.0; 3]; 1];
        s.eval(&[t], &mut o, Extrapolate::Extrapolate).unwrap();
        s.eval_angular_velocity(&[t], &mut w, Frame::Body, Extrapolate::Extrapolate)
            .unwrap();
        (Quat::from_array(o[0]), Vec3::from_array(w[0]))
    }

    #[test]
    fn interpolates_keys() {
        let (t, q) = keys();
        let s = Squad::new(&t, &q).unwrap();
        let tol = if f64_only() { 1e-12 } else { 1e-5 };
        for i in 0..t.len() {
            let (r, _) = sample(&s, t[i]);
            assert!(dist(r, Quat::from_array(q[i]).normalize()) < tol, "key {i}");
        }
    }

    #[test]
    fn rate_is_the_derivative_and_c1_at_keys() {
        if !f64_only() {
            return;
        }
        let (t, q) = keys();
        let s = Squad::new(&t, &q).unwrap();
        let h = 1e-6;
        for k in 0..60 {
            let x = 4.5 * (k as Real + 0.41) / 60.0;
            let (a, _) = sample(&s, x - h);
            let (b, _) = sample(&s, x + h);
            let b = if a.dot(b) < 0.0 { -b } else { b };
            let num = (a.conjugate() * b).to_scaled_axis() / (2.0 * h);
            let (_, w) = sample(&s, x);
            assert!(
                (num - w).length() < 1e-6 * (1.0 + w.length()),
                "{x}: {num} {w}"
            );
        }
        // C1: the one-sided rates at every interior key agree; the two pieces are distinct
        // (the rate's derivative differs), so this is not trivially true.
        for &k in &t[1..t.len() - 1] {
            let (l, wl) = sample(&s, k - 1e-9);
            let (r, wr) = sample(&s, k + 1e-9);
            assert!(dist(l, r) < 1e-8);
            assert!(
                (wl - wr).length() < 1e-6 * (1.0 + wl.length()),
                "at {k}: {wl} {wr}"
            );
        }
    }

    /// Large turns between keys (162°, and 180° to the last key) put the outer and inner curves
    /// more than 180° apart mid-interval: the curve must not jump there.
    #[test]
    fn no_jump_when_the_inner_curves_are_far_apart() {
        let t = [0.0, 0.5, 1.0];
        for last in [[0.0, 0.0, 0.98, 0.2], [0.0, 0.0, 1.0, 0.0]] {
            let q = [[0.0, 0.0, 0.0, 1.0], [0.6, 0.0, 0.0, 0.8], last];
            let s = Squad::new(&t, &q).unwrap();
            let n = 2000;
            let mut prev = sample(&s, 0.0).0;
            for k in 1..=n {
                let (r, w) = sample(&s, k as Real / n as Real);
                // Neighbouring samples a 2000th apart: a step no larger than the rate allows.
                let step = dist(prev, r);
                assert!(
                    step < 2.0 * (w.length() + 1.0) / n as Real,
                    "last {last:?}: jump of {step} rad at {}",
                    k as Real / n as Real
                );
                prev = r;
            }
        }
    }

    #[test]
    fn uniform_times_give_shoemake_control_points() {
        let (_, q) = keys();
        let t: Vec<Real> = (0..q.len()).map(|i| i as Real).collect();
        let s = Squad::new(&t, &q).unwrap();
        let qs = unit_keys(&q).unwrap();
        let tol = if f64_only() { 1e-12 } else { 1e-5 };
        for i in 1..q.len() - 1 {
            let qi = qs[i];
            let l = |j: usize| log_short(qi.conjugate() * qs[j]);
            let shoemake = qi * exp_v((l(i + 1) + l(i - 1)) * -0.25);
            assert!(dist(s.segs[i].a, shoemake) < tol, "a_{i}");
        }
        // The world frame is the body frame rotated by the value.
        let mut wb = [[0.0; 3]; 1];
        let mut ww = [[0.0; 3]; 1];
        s.eval_angular_velocity(&[2.3], &mut wb, Frame::Body, Extrapolate::Error)
            .unwrap();
        s.eval_angular_velocity(&[2.3], &mut ww, Frame::World, Extrapolate::Error)
            .unwrap();
        let (r, _) = sample(&s, 2.3);
        assert!((r * Vec3::from_array(wb[0]) - Vec3::from_array(ww[0])).length() < tol);
    }

    #[test]
    fn invalid_input() {
        let (t, q) = keys();
        assert!(matches!(
            Squad::new(&t[..1], &q[..1]),
            Err(Error::TooFewKeys { found: 1, .. })
        ));
        let mut t2 = t.clone();
        t2[4] = 1.0;
        assert!(matches!(
            Squad::new(&t2, &q),
            Err(Error::NotIncreasing { index: 4, .. })
        ));
        let mut q2 = q.clone();
        q2[2] = [0.0; 4];
        assert!(matches!(
            Squad::new(&t, &q2),
            Err(Error::Degenerate { index: 2, .. })
        ));
        let s = Squad::new(&t, &q).unwrap();
        let mut o = [[0.0; 4]; 1];
        assert!(s.eval(&[5.0], &mut o, Extrapolate::Error).is_err());
        s.eval(&[5.0], &mut o, Extrapolate::Clamp).unwrap();
        let last = Quat::from_array(q[5]).normalize();
        assert!(dist(Quat::from_array(o[0]), last) < 1e-5);
    }
}
