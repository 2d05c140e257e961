//! glTF 2.0's spherical linear interpolation (Appendix C of the specification), split into the
//! per-segment constants the clip builder computes once and the per-sample evaluation.
//!
//! For unit keys `v0`, `v1` with `d = v0 · v1`: `a = acos(|d|)`, `sign = d / |d|`, and
//! `slerp(s) = sin(a (1 - s)) / sin(a) v0 + sign sin(a s) / sin(a) v1`; linear with the sign where
//! `a` is (nearly) zero. Here `a` comes from half-chords, `2 atan2(|v1 s - v0|, |v1 s + v0|)`,
//! accurate also where `acos` is not (close keys), and `sin(a (1 - s)) / sin a` is expanded as
//! `cos(a s) - cot(a) sin(a s)`, so a sample costs one sine-cosine pair on `[0, π/2]`.

use super::super::prelude::*;

/// glTF's slerp constants for the segment `q0 -> q1` (unit): `[a, cot a, s / sin a]`.
///
/// With the half-chords `u = |s q1 - q0|` and `v = |s q1 + q0|` (`u = 2 sin(a/2)`,
/// `v = 2 cos(a/2)`): `a = 2 atan2(u, v)`, and `sin a = 2uv / (u² + v²)`,
/// `cos a = (v² - u²) / (u² + v²)` need no further trigonometry.
pub(super) fn slerp_constants(q0: Quat, q1: Quat) -> [Real; 3] {
    let d = q0.dot(q1);
    let s: Real = if d < 0.0 { -1.0 } else { 1.0 };
    let (u, v) = ((q1 * s - q0).length(), (q1 * s + q0).length());
    let a = 2.0 * u.atan2(v);
    if a < Real::EPSILON {
        // Linear interpolation (the spec's limit): flagged by a = 0, then `[0, 0, s]`.
        [0.0, 0.0, s]
    } else {
        let (uv2, r2) = (2.0 * u * v, u * u + v * v);
        [a, (v * v - u * u) / uv2, s * r2 / uv2]
    }
}

/// glTF's slerp of `v0 -> v1` at fraction `s`, from the segment's [`slerp_constants`].
#[inline(always)]
pub(super) fn slerp(v0: Quat, v1: Quat, [a, cot_a, sign_over_sin_a]: [Real; 3], s: Real) -> Quat {
    let (c0, c1) = if a == 0.0 {
        (1.0 - s, sign_over_sin_a * s)
    } else {
        let (sin_as, cos_as) = sin_cos_quadrant(a * s);
        (cos_as - cot_a * sin_as, sign_over_sin_a * sin_as)
    };
    v0 * c0 + v1 * c1
}

/// Taylor coefficients of `sin y / y - 1` and `cos y - 1` in powers of `y²`.
const S: [Real; 7] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
];
const C: [Real; 8] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];
/// Terms needed for the precision (a constant, so the other branch folds away).
const TERMS: (usize, usize) = if Real::EPSILON < 1e-10 {
    (7, 8)
} else {
    (4, 4)
};

/// `(sin x, cos x)` for `x` in `[0, π/2]` (the slerp angles), without calls or branches: Taylor
/// polynomials in `y = x - π/4` (`|y| <= π/4`), then `sin x = (sin y + cos y) / √2`,
/// `cos x = (cos y - sin y) / √2`. Truncation error below 3e-8 with the f32 degrees (9 and 8) and
/// below 1e-16 with the f64 degrees (15 and 16): under an ulp of the results' scale.
#[inline(always)]
fn sin_cos_quadrant(x: Real) -> (Real, Real) {
    let y = x - consts::FRAC_PI_4;
    let y2 = y * y;
    let mut ps: Real = 0.0;
    for &k in S[..TERMS.0].iter().rev() {
        ps = ps * y2 + k;
    }
    let mut pc: Real = 0.0;
    for &k in C[..TERMS.1].iter().rev() {
        pc = pc * y2 + k;
    }
    let sin_y = y + y * y2 * ps;
    let cos_y = 1.0 + y2 * pc;
    (
        (sin_y + cos_y) * consts::FRAC_1_SQRT_2,
        (cos_y - sin_y) * consts::FRAC_1_SQRT_2,
    )
}

/// [`sin_cos_quadrant`] on four angles at once, with the same operations in the same order
/// lane by lane (so bit for bit the same results).
#[inline(always)]
fn sin_cos_quadrant4(x: Vec4) -> (Vec4, Vec4) {
    let y = x - Vec4::splat(consts::FRAC_PI_4);
    let y2 = y * y;
    let mut ps = Vec4::ZERO;
    for &k in S[..TERMS.0].iter().rev() {
        ps = ps * y2 + Vec4::splat(k);
    }
    let mut pc = Vec4::ZERO;
    for &k in C[..TERMS.1].iter().rev() {
        pc = pc * y2 + Vec4::splat(k);
    }
    let sin_y = y + y * y2 * ps;
    let cos_y = Vec4::ONE + y2 * pc;
    let r = Vec4::splat(consts::FRAC_1_SQRT_2);
    ((sin_y + cos_y) * r, (cos_y - sin_y) * r)
}

/// The weights `(c0, c1)` of [`slerp`] (`slerp = v0 c0 + v1 c1`) for four segments at the same
/// fraction `s`, from their constants in lanes: `[a, cot a, s / sin a]` as three vectors.
/// Bit for bit the weights [`slerp`] uses for each lane.
#[inline(always)]
pub(super) fn slerp_weights4([a, cot_a, sign_over_sin_a]: [Vec4; 3], s: Real) -> (Vec4, Vec4) {
    let s = Vec4::splat(s);
    let (sin_as, cos_as) = sin_cos_quadrant4(a * s);
    let linear = a.cmpeq(Vec4::ZERO);
    let c0 = Vec4::select(linear, Vec4::ONE - s, cos_as - cot_a * sin_as);
    let c1 = sign_over_sin_a * Vec4::select(linear, s, sin_as);
    (c0, c1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights4_match_slerp_bit_for_bit() {
        let q = |a: Real, b: Real| Quat::from_rotation_x(a) * Quat::from_rotation_z(b);
        let pairs = [
            (q(0.1, 0.2), q(0.3, -0.4)),
            (q(0.1, 0.2), -q(2.0, 1.0)),
            (q(0.5, 0.5), q(0.5, 0.5)),
            (Quat::IDENTITY, q(3.0, 0.1)),
        ];
        let k: Vec<[Real; 3]> = pairs.iter().map(|&(a, b)| slerp_constants(a, b)).collect();
        let lanes = [0, 1, 2].map(|i| Vec4::new(k[0][i], k[1][i], k[2][i], k[3][i]));
        for i in 0..=64 {
            let s = i as Real / 64.0;
            let (c0, c1) = slerp_weights4(lanes, s);
            for (l, &(a, b)) in pairs.iter().enumerate() {
                assert_eq!(
                    a * c0[l] + b * c1[l],
                    slerp(a, b, k[l], s),
                    "lane {l}, s = {s}"
                );
            }
        }
    }

    #[test]
    fn constants_match_trigonometry() {
        let tol: Real = if Real::EPSILON < 1e-10 { 1e-14 } else { 2e-6 };
        for i in 1..200 {
            let b = i as Real * 0.031;
            let q0 = Quat::from_rotation_y(0.3);
            let q1 = q0 * Quat::from_rotation_x(b);
            let [a, cot, inv] = slerp_constants(q0, q1);
            let angle = (q0.dot(q1).abs().min(1.0)).acos();
            assert!(
                (a - angle).abs() < tol.max(4.0 * Real::EPSILON / a),
                "{b}: {a} {angle}"
            );
            assert!(
                (cot - 1.0 / a.tan()).abs() < tol * (1.0 + cot.abs()) / a,
                "{b}: {cot}"
            );
            let sign = q0.dot(q1).signum();
            assert!(
                (inv - sign / a.sin()).abs() < tol * inv.abs() / a,
                "{b}: {inv}"
            );
        }
    }

    #[test]
    fn sin_cos_quadrant_matches_std() {
        let tol = if Real::EPSILON < 1e-10 { 4e-16 } else { 3e-7 };
        for i in 0..=10_000 {
            let x = consts::FRAC_PI_2 * i as Real / 10_000.0;
            let (s, c) = sin_cos_quadrant(x);
            assert!(
                (s - x.sin()).abs() < tol && (c - x.cos()).abs() < tol,
                "x = {x}: {s} {c}"
            );
        }
    }
}
