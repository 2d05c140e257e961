//! Euler angles: the 24 sequences, conversion to and from quaternions, gimbal lock, continuity.
//!
//! A sequence is three axes from `x`, `y`, `z`, no axis twice in a row, written as scipy writes
//! it. Upper case is **intrinsic** (each rotation about an axis of the frame the previous ones
//! moved): `"XYZ"` with angles `(a, b, c)` is `R = Rx(a) Ry(b) Rz(c)`. Lower case is **extrinsic**
//! (about the fixed axes, in the order written): `"xyz"` is `R = Rz(c) Ry(b) Rx(a)`. In quaternions
//! the same products hold: intrinsic `q = qa qb qc`, extrinsic `q = qc qb qa`.
//!
//! The six *Tait-Bryan* sequences (`xyz`, `xzy`, `yxz`, `yzx`, `zxy`, `zyx`) use three different
//! axes; the six *proper Euler* sequences (`xyx`, `xzx`, `yxy`, `yzy`, `zxz`, `zyz`) repeat the
//! first axis last.
//!
//! [`quat_to_euler`] returns the same angles as scipy 1.17's `Rotation.as_euler` (its
//! quaternion-based algorithm, Bernardes & Viollet 2022): the first and third angles in
//! `[-π, π]`, the second in `[-π/2, π/2]` (Tait-Bryan) or `[0, π]` (proper Euler). At gimbal lock
//! (second angle within 1e-7 of its singular values) the rotation fixes only a sum or a difference
//! of the first and third angles; like scipy, the third angle is then set to 0, and the returned
//! flag says so (instead of scipy's warning).
//!
//! ```
//! use marey::f64::euler::{quat_from_euler, quat_to_euler, EulerSequence};
//! let seq = EulerSequence::parse("ZYX").unwrap();
//! let q = quat_from_euler(seq, [0.3, -0.2, 0.1]);
//! let (angles, gimbal) = quat_to_euler(seq, q);
//! assert!(!gimbal);
//! assert!((angles[0] - 0.3).abs() < 1e-14 && (angles[2] - 0.1).abs() < 1e-14);
//! ```

use super::prelude::*;

/// One of the 24 Euler sequences (12 axis orders, each intrinsic or extrinsic).
///
/// Parse it from scipy's spelling with [`EulerSequence::parse`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct EulerSequence {
    axes: [u8; 3],
    intrinsic: bool,
}

impl EulerSequence {
    /// Parses scipy's spelling: `"xyz"` ... `"zyz"` (extrinsic) or `"XYZ"` ... `"ZYZ"` (intrinsic).
    ///
    /// # Errors
    /// [`Error::UnknownSequence`] for anything else: not 3 characters, a character outside
    /// `xyzXYZ`, mixed case, or the same axis twice in a row.
    pub fn parse(seq: &str) -> Result<Self> {
        let bad = || Error::UnknownSequence {
            found: seq.to_string(),
        };
        let bytes = seq.as_bytes();
        if bytes.len() != 3 {
            return Err(bad());
        }
        let upper = bytes.iter().all(|b| matches!(b, b'X' | b'Y' | b'Z'));
        let lower = bytes.iter().all(|b| matches!(b, b'x' | b'y' | b'z'));
        if !(upper || lower) {
            return Err(bad());
        }
        let mut axes = [0u8; 3];
        for (a, b) in axes.iter_mut().zip(bytes) {
            *a = b.to_ascii_lowercase() - b'x';
        }
        if axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(bad());
        }
        Ok(Self {
            axes,
            intrinsic: upper,
        })
    }

    /// Builds a sequence from axis indices (0 = x, 1 = y, 2 = z) in the order written.
    ///
    /// # Errors
    /// [`Error::UnknownSequence`] if an index is above 2 or an axis repeats consecutively.
    pub fn from_axes(axes: [usize; 3], intrinsic: bool) -> Result<Self> {
        let letters: String = axes
            .iter()
            .map(|&a| {
                let c = if a < 3 { (b'x' + a as u8) as char } else { '?' };
                if intrinsic {
                    c.to_ascii_uppercase()
                } else {
                    c
                }
            })
            .collect();
        Self::parse(&letters)
    }

    /// All 24 sequences: the 12 extrinsic ones, then the 12 intrinsic ones.
    #[must_use]
    pub fn all() -> [Self; 24] {
        const ORDERS: [[u8; 3]; 12] = [
            [0, 1, 2],
            [0, 2, 1],
            [1, 0, 2],
            [1, 2, 0],
            [2, 0, 1],
            [2, 1, 0],
            [0, 1, 0],
            [0, 2, 0],
            [1, 0, 1],
            [1, 2, 1],
            [2, 0, 2],
            [2, 1, 2],
        ];
        let mut out = [Self {
            axes: [0, 1, 2],
            intrinsic: false,
        }; 24];
        for (n, o) in out.iter_mut().enumerate() {
            *o = Self {
                axes: ORDERS[n % 12],
                intrinsic: n >= 12,
            };
        }
        out
    }

    /// True for upper-case (intrinsic, rotating-frame) sequences.
    #[must_use]
    pub fn is_intrinsic(self) -> bool {
        self.intrinsic
    }

    /// True for proper Euler sequences, whose first and last axes are the same.
    #[must_use]
    pub fn is_proper(self) -> bool {
        self.axes[0] == self.axes[2]
    }

    /// The axes in the order written: 0 = x, 1 = y, 2 = z.
    #[must_use]
    pub fn axes(self) -> [usize; 3] {
        [
            self.axes[0] as usize,
            self.axes[1] as usize,
            self.axes[2] as usize,
        ]
    }

    /// The sequence as scipy spells it, e.g. `"XYZ"`.
    #[must_use]
    pub fn name(self) -> String {
        self.axes
            .iter()
            .map(|&a| {
                let c = (b'x' + a) as char;
                if self.intrinsic {
                    c.to_ascii_uppercase()
                } else {
                    c
                }
            })
            .collect()
    }

    /// Index of this sequence in [`EulerSequence::all`] (0..24); used to pick a specialised kernel.
    #[must_use]
    pub fn index(self) -> usize {
        let order = match self.axes {
            [0, 1, 2] => 0,
            [0, 2, 1] => 1,
            [1, 0, 2] => 2,
            [1, 2, 0] => 3,
            [2, 0, 1] => 4,
            [2, 1, 0] => 5,
            [0, 1, 0] => 6,
            [0, 2, 0] => 7,
            [1, 0, 1] => 8,
            [1, 2, 1] => 9,
            [2, 0, 2] => 10,
            _ => 11,
        };
        order + if self.intrinsic { 12 } else { 0 }
    }
}

impl core::fmt::Display for EulerSequence {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.name())
    }
}

impl core::str::FromStr for EulerSequence {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::parse(s)
    }
}

/// +1 when `b` follows `a` cyclically (x→y→z→x), else -1: `e_a e_b = ε(a, b) e_c` for quaternion
/// units, and `(v × e_a)_b = ε(a, b) v_c`, with `c` the third axis.
#[inline(always)]
pub(crate) fn eps(a: usize, b: usize) -> Real {
    if (a + 1) % 3 == b {
        1.0
    } else {
        -1.0
    }
}

/// `q * (c + s e_a)`: right product with an elementary rotation about axis `a`.
#[inline(always)]
pub(crate) fn mul_elem_right(q: [Real; 4], a: usize, c: Real, s: Real) -> [Real; 4] {
    let b = (a + 1) % 3;
    let d = (a + 2) % 3;
    let mut r = [0.0; 4];
    r[3] = c * q[3] - s * q[a];
    r[a] = c * q[a] + s * q[3];
    r[b] = c * q[b] + s * q[d];
    r[d] = c * q[d] - s * q[b];
    r
}

/// `(c + s e_a) * q`: left product with an elementary rotation about axis `a`.
#[inline(always)]
pub(crate) fn mul_elem_left(q: [Real; 4], a: usize, c: Real, s: Real) -> [Real; 4] {
    let b = (a + 1) % 3;
    let d = (a + 2) % 3;
    let mut r = [0.0; 4];
    r[3] = c * q[3] - s * q[a];
    r[a] = c * q[a] + s * q[3];
    r[b] = c * q[b] - s * q[d];
    r[d] = c * q[d] + s * q[b];
    r
}

/// The quaternion of `axes` (in the order written) with the half-angle sines and cosines
/// `(s, c)` given; shared by the scalar and batch paths, which differ only in how they get
/// `sin_cos`.
#[inline(always)]
pub(crate) fn euler_quat_from_half_sc(
    axes: [usize; 3],
    intrinsic: bool,
    sc: [(Real, Real); 3],
) -> [Real; 4] {
    let [(s0, c0), (s1, c1), (s2, c2)] = sc;
    let (e0, e1, e2) = (axes[0], axes[1], axes[2]);
    let m = 3 - e0 - e1;
    let mut t = [0.0; 4];
    t[3] = c0 * c1;
    t[e0] = s0 * c1;
    t[e1] = c0 * s1;
    if intrinsic {
        // q0 q1 (q2): e_e0 e_e1 = ε(e0, e1) e_m.
        t[m] = eps(e0, e1) * s0 * s1;
        mul_elem_right(t, e2, c2, s2)
    } else {
        // (q2) q1 q0: e_e1 e_e0 = ε(e1, e0) e_m.
        t[m] = eps(e1, e0) * s0 * s1;
        mul_elem_left(t, e2, c2, s2)
    }
}

/// The unit quaternion `(x, y, z, w)` of the Euler angles `angles` (radians) in `seq`.
///
/// Intrinsic `"ABC"`: `q = qA(a) qB(b) qC(c)`; extrinsic `"abc"`: `q = qc(c) qb(b) qa(a)`. The same
/// quaternion as scipy's `from_euler` (not sign-canonicalised).
#[must_use]
pub fn quat_from_euler(seq: EulerSequence, angles: [Real; 3]) -> [Real; 4] {
    let sc = angles.map(|a| (0.5 * a).sin_cos());
    euler_quat_from_half_sc(seq.axes(), seq.intrinsic, sc)
}

/// [`quat_from_euler`] as a glam [`Quat`].
#[must_use]
pub fn from_euler(seq: EulerSequence, a: Real, b: Real, c: Real) -> Quat {
    Quat::from_array(quat_from_euler(seq, [a, b, c]))
}

/// The gimbal-lock threshold on the second angle: scipy's 1e-7 in f64, a few ulp of π in f32.
pub(crate) const GIMBAL_EPS: Real = if Real::EPSILON < 1e-10 { 1e-7 } else { 1e-6 };

/// The permuted components `(a, b, c, d)` of scipy's algorithm and its constants for `seq`:
/// `(i, j, k, symmetric, sign)` with `i, j, k` the extrinsic-order axes.
#[inline(always)]
pub(crate) fn euler_plan(axes: [usize; 3], intrinsic: bool) -> (usize, usize, usize, bool, Real) {
    let (i, j, mut k) = if intrinsic {
        (axes[2], axes[1], axes[0])
    } else {
        (axes[0], axes[1], axes[2])
    };
    let symmetric = i == k;
    if symmetric {
        k = 3 - i - j;
    }
    // Parity of the permutation (i, j, k): +1 even, -1 odd.
    let sign = ((i as i32 - j as i32) * (j as i32 - k as i32) * (k as i32 - i as i32) / 2) as Real;
    (i, j, k, symmetric, sign)
}

/// Wraps an angle from `(-3π, 3π)` into `[-π, π]` as scipy's Cython backend does (one step of
/// `±2π`; `±π` stay as they are).
#[inline(always)]
pub(crate) fn wrap_pi(x: Real) -> Real {
    let up = x + 2.0 * consts::PI;
    let down = x - 2.0 * consts::PI;
    let r = if x > consts::PI { down } else { x };
    if x < -consts::PI {
        up
    } else {
        r
    }
}

/// The core of [`quat_to_euler`], written once and generic over the `atan2` used, so the batch
/// kernels can pass the vectorisable one.
#[inline(always)]
pub(crate) fn euler_from_quat_with(
    axes: [usize; 3],
    intrinsic: bool,
    q: [Real; 4],
    atan2: impl Fn(Real, Real) -> Real,
    exact: bool,
) -> ([Real; 3], bool) {
    let (i, j, k, symmetric, sign) = euler_plan(axes, intrinsic);
    let (a, b, c, d) = if symmetric {
        (q[3], q[i], q[j], q[k] * sign)
    } else {
        (
            q[3] - q[j],
            q[i] + q[k] * sign,
            q[j] + q[3],
            q[k] * sign - q[i],
        )
    };
    let second = if exact {
        // scipy's own expression, for bit-for-bit agreement at the decision thresholds.
        2.0 * atan2(c.hypot(d), a.hypot(b))
    } else {
        // 2 atan2(√r, √p) = atan2(2√(pr), p - r): one square root, no hypot, same accuracy.
        let p = a * a + b * b;
        let r = c * c + d * d;
        atan2(2.0 * (p * r).sqrt(), p - r)
    };
    let case1 = second.abs() <= GIMBAL_EPS;
    let case2 = (second - consts::PI).abs() <= GIMBAL_EPS;
    let lock = case1 | case2;
    let half_sum = atan2(b, a);
    let half_diff = atan2(d, c);
    let lock_first = if case1 {
        2.0 * half_sum
    } else {
        2.0 * half_diff * if intrinsic { 1.0 } else { -1.0 }
    };
    // Regular case: extrinsic (first, third) = (hs - hd, hs + hd); intrinsic reverses them.
    let (reg0, reg2) = if intrinsic {
        (half_sum + half_diff, half_sum - half_diff)
    } else {
        (half_sum - half_diff, half_sum + half_diff)
    };
    let mut out0 = if lock { lock_first } else { reg0 };
    let mut out2 = if lock { 0.0 } else { reg2 };
    let mut out1 = second;
    if !symmetric {
        // The "third" angle of scipy's algorithm is out[2] extrinsic, out[0] intrinsic.
        if intrinsic {
            out0 *= sign;
        } else {
            out2 *= sign;
        }
        out1 -= consts::FRAC_PI_2;
    }
    ([wrap_pi(out0), wrap_pi(out1), wrap_pi(out2)], lock)
}

/// The Euler angles (radians) of the quaternion `q = (x, y, z, w)` in `seq`, and whether `q` is
/// at gimbal lock.
///
/// The same angles as scipy 1.17's `as_euler` for a unit `q` (ranges and gimbal-lock choice in
/// the module docs); `q` need not be unit, only non-zero. At gimbal lock the third angle is 0 and
/// the first carries the whole rotation about the locked axis.
#[must_use]
pub fn quat_to_euler(seq: EulerSequence, q: [Real; 4]) -> ([Real; 3], bool) {
    euler_from_quat_with(seq.axes(), seq.intrinsic, q, Real::atan2, true)
}

/// Whether a result of the fast batch path may differ from scipy's by more than rounding: an
/// angle within 1e-12 of ±π (where a last-bit difference flips the wrap to the other end) or the
/// second angle within 1e-12 of a gimbal-lock threshold. Such rows are recomputed exactly.
#[inline(always)]
pub(crate) fn euler_near_edge(seq_proper: bool, e: [Real; 3]) -> bool {
    let edge = consts::PI - 1e-12;
    let wrap = (e[0].abs() >= edge) | (e[1].abs() >= edge) | (e[2].abs() >= edge);
    // The second angle before the Tait-Bryan offset: in [0, π].
    let second = if seq_proper {
        e[1]
    } else {
        e[1] + consts::FRAC_PI_2
    };
    let t0 = (second.abs() - GIMBAL_EPS).abs() <= 1e-12;
    let t1 = ((second - consts::PI).abs() - GIMBAL_EPS).abs() <= 1e-12;
    wrap | t0 | t1
}

/// [`quat_to_euler`] on a glam [`Quat`].
#[must_use]
pub fn to_euler(seq: EulerSequence, q: Quat) -> ([Real; 3], bool) {
    quat_to_euler(seq, q.to_array())
}

/// The second set of Euler angles of the same rotation: `(a + π, π - b, c + π)` for Tait-Bryan
/// sequences, `(a + π, -b, c + π)` for proper Euler ones (not wrapped).
#[must_use]
pub fn euler_alternative(seq: EulerSequence, angles: [Real; 3]) -> [Real; 3] {
    let [a, b, c] = angles;
    let b2 = if seq.is_proper() { -b } else { consts::PI - b };
    [a + consts::PI, b2, c + consts::PI]
}

/// `x + 2πn` closest to `target`.
#[inline]
fn unwrap_to(x: Real, target: Real) -> Real {
    let tau = 2.0 * consts::PI;
    x + tau * ((target - x) / tau).round()
}

/// Whether `angles` is at gimbal lock in `seq` (second angle within [`GIMBAL_EPS`]·10 of a
/// singular value), and if so `+1` when the rotation depends on `first + third`, `-1` when on
/// `first - third`.
fn gimbal_coupling(seq: EulerSequence, angles: [Real; 3]) -> Option<Real> {
    let b = angles[1];
    let tol = 10.0 * GIMBAL_EPS;
    let locked = if seq.is_proper() {
        b.sin().abs() <= tol
    } else {
        b.cos().abs() <= tol
    };
    if !locked {
        return None;
    }
    // Find the coupling by trying both directions: the one that leaves the rotation unchanged.
    let q0 = quat_from_euler(seq, angles);
    let t = 0.5;
    let qp = quat_from_euler(seq, [angles[0] + t, b, angles[2] - t]);
    let dot = q0.iter().zip(&qp).map(|(x, y)| x * y).sum::<Real>().abs();
    Some(if dot > 0.99 { 1.0 } else { -1.0 })
}

/// Makes a sequence of Euler triples continuous, in place: each triple after the first becomes
/// the equivalent triple (the same rotation) closest to the previous one.
///
/// The candidates are the triple and [`euler_alternative`], each angle shifted by the multiple
/// of 2π nearest the previous sample's; the closer (Euclidean distance) wins. At gimbal lock,
/// where only `first ± third` is fixed, the third angle is kept equal to the previous sample's
/// and the first takes the rest, so locked samples do not jump either. Angles leave `[-π, π]` as
/// needed: the point is that they unwind.
pub fn euler_make_continuous(seq: EulerSequence, angles: &mut [[Real; 3]]) {
    for n in 1..angles.len() {
        let prev = angles[n - 1];
        let cur = angles[n];
        if !cur.iter().all(|v| v.is_finite()) || !prev.iter().all(|v| v.is_finite()) {
            continue;
        }
        let candidates = [cur, euler_alternative(seq, cur)];
        let mut best = cur;
        let mut best_d = Real::INFINITY;
        for cand in candidates {
            let u = [
                unwrap_to(cand[0], prev[0]),
                unwrap_to(cand[1], prev[1]),
                unwrap_to(cand[2], prev[2]),
            ];
            let d = (u[0] - prev[0]).powi(2) + (u[1] - prev[1]).powi(2) + (u[2] - prev[2]).powi(2);
            if d < best_d {
                best_d = d;
                best = u;
            }
        }
        if let Some(sigma) = gimbal_coupling(seq, best) {
            // Keep first + σ third fixed while moving third to the previous sample's value.
            let shift = best[2] - prev[2];
            best[0] += sigma * shift;
            best[2] = prev[2];
            best[0] = unwrap_to(best[0], prev[0]);
        }
        angles[n] = best;
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::needless_range_loop)]
    use super::*;

    fn tol() -> Real {
        if Real::EPSILON < 1e-10 {
            1e-12
        } else {
            2e-5
        }
    }

    fn same_rotation(p: [Real; 4], q: [Real; 4], tol: Real) -> bool {
        let d: Real = p.iter().zip(&q).map(|(a, b)| a * b).sum();
        (d.abs() - 1.0).abs() <= tol
    }

    #[test]
    fn parse_accepts_the_24_and_rejects_the_rest() {
        for s in EulerSequence::all() {
            let name = s.name();
            assert_eq!(EulerSequence::parse(&name).unwrap(), s);
            assert_eq!(EulerSequence::all()[s.index()], s);
        }
        for bad in ["", "xy", "xyzx", "xXy", "xxy", "XYY", "abc", "XyZ", "xy1"] {
            assert!(
                matches!(
                    EulerSequence::parse(bad),
                    Err(Error::UnknownSequence { .. })
                ),
                "{bad}"
            );
        }
        let s = EulerSequence::parse("ZXZ").unwrap();
        assert!(s.is_intrinsic() && s.is_proper());
        assert_eq!(s.axes(), [2, 0, 2]);
        assert!(!EulerSequence::parse("xyz").unwrap().is_intrinsic());
        assert_eq!(
            EulerSequence::from_axes([0, 1, 2], true).unwrap().name(),
            "XYZ"
        );
        assert!(EulerSequence::from_axes([0, 3, 2], true).is_err());
    }

    #[test]
    fn from_euler_is_the_product_of_elementary_rotations() {
        let angles = [0.4, -1.1, 2.3];
        for seq in EulerSequence::all() {
            let ax = seq.axes();
            let basis = [Vec3::X, Vec3::Y, Vec3::Z];
            let q: Vec<Quat> = (0..3)
                .map(|n| Quat::from_axis_angle(basis[ax[n]], angles[n]))
                .collect();
            let expected = if seq.is_intrinsic() {
                q[0] * q[1] * q[2]
            } else {
                q[2] * q[1] * q[0]
            };
            let got = quat_from_euler(seq, angles);
            for n in 0..4 {
                assert!(
                    (got[n] - expected.to_array()[n]).abs() < tol(),
                    "{seq} {got:?} {expected:?}"
                );
            }
        }
    }

    #[test]
    fn intrinsic_xyz_is_rx_ry_rz_as_matrices() {
        let seq = EulerSequence::parse("XYZ").unwrap();
        let (a, b, c) = (0.3, 0.5, -0.7);
        let m = Mat3::from_rotation_x(a) * Mat3::from_rotation_y(b) * Mat3::from_rotation_z(c);
        let q = from_euler(seq, a, b, c);
        assert!(Mat3::from_quat(q).abs_diff_eq(m, tol()));
        let seq = EulerSequence::parse("xyz").unwrap();
        let m = Mat3::from_rotation_z(c) * Mat3::from_rotation_y(b) * Mat3::from_rotation_x(a);
        assert!(Mat3::from_quat(from_euler(seq, a, b, c)).abs_diff_eq(m, tol()));
    }

    #[test]
    fn round_trip_all_sequences_in_range() {
        for seq in EulerSequence::all() {
            for &(a, b, c) in &[
                (0.1 as Real, 0.2 as Real, 0.3 as Real),
                (-2.9, 1.2, 3.0),
                (1.0, -1.4, -2.0),
                (3.1, 0.7, -3.1),
            ] {
                let b = if seq.is_proper() { b.abs() + 0.1 } else { b };
                let q = quat_from_euler(seq, [a, b, c]);
                let (e, lock) = quat_to_euler(seq, q);
                assert!(!lock);
                for (x, y) in e.iter().zip([a, b, c]) {
                    assert!(
                        (x - y).abs() < 10.0 * tol(),
                        "{seq} {e:?} vs {:?}",
                        (a, b, c)
                    );
                }
            }
        }
    }

    #[test]
    fn gimbal_lock_sets_third_angle_to_zero_and_keeps_the_rotation() {
        for seq in EulerSequence::all() {
            for &b in &[0.0, consts::PI, consts::FRAC_PI_2, -consts::FRAC_PI_2] {
                let singular = if seq.is_proper() {
                    b >= 0.0 && (b == 0.0 || b == consts::PI)
                } else {
                    b.abs() == consts::FRAC_PI_2
                };
                if !singular {
                    continue;
                }
                let q = quat_from_euler(seq, [0.7, b, -0.4]);
                let (e, lock) = quat_to_euler(seq, q);
                assert!(lock, "{seq} b={b}");
                assert_eq!(e[2], 0.0);
                assert!(
                    same_rotation(quat_from_euler(seq, e), q, 10.0 * tol()),
                    "{seq} {e:?}"
                );
            }
        }
    }

    #[test]
    fn alternative_is_the_same_rotation() {
        for seq in EulerSequence::all() {
            let e = [0.3, 0.9, -1.7];
            let q = quat_from_euler(seq, e);
            assert!(same_rotation(
                quat_from_euler(seq, euler_alternative(seq, e)),
                q,
                tol()
            ));
        }
    }

    #[test]
    fn continuity_removes_two_pi_jumps_and_keeps_rotations() {
        for seq in EulerSequence::all() {
            let n = 200;
            let truth: Vec<[Real; 3]> = (0..n)
                .map(|i| {
                    let t = i as Real / n as Real;
                    [6.0 * t - 3.0 + 2.5, 0.9 * (3.0 * t).sin() + 1.0, 8.0 * t]
                })
                .collect();
            let mut angles: Vec<[Real; 3]> = truth
                .iter()
                .map(|e| quat_to_euler(seq, quat_from_euler(seq, *e)).0)
                .collect();
            let before = angles.clone();
            euler_make_continuous(seq, &mut angles);
            for w in angles.windows(2) {
                for k in 0..3 {
                    assert!((w[1][k] - w[0][k]).abs() < 0.5, "{seq} jump {:?}", w);
                }
            }
            for (a, b) in angles.iter().zip(&before) {
                assert!(same_rotation(
                    quat_from_euler(seq, *a),
                    quat_from_euler(seq, *b),
                    10.0 * tol()
                ));
            }
        }
    }

    #[test]
    fn continuity_through_gimbal_lock_keeps_third_angle() {
        let seq = EulerSequence::parse("ZYX").unwrap();
        let mut angles = vec![[0.5, 1.5, 0.3], [0.0; 3]];
        let q = quat_from_euler(seq, [0.52, consts::FRAC_PI_2, 0.31]);
        angles[1] = quat_to_euler(seq, q).0;
        euler_make_continuous(seq, &mut angles);
        assert!((angles[1][2] - 0.3).abs() < 1e-6, "{:?}", angles[1]);
        assert!(same_rotation(
            quat_from_euler(seq, angles[1]),
            q,
            10.0 * tol()
        ));
    }
}
