//! Aligning vectors: the shortest arc between two directions, and the weighted Kabsch (Wahba)
//! problem with scipy's `align_vectors` semantics.
//!
//! [`align_vectors`] finds the rotation `C` minimising `Σ wᵢ |aᵢ - C bᵢ|²` (it rotates the `b`
//! frame onto the `a` frame). With several finite weights it solves Kabsch's problem through the
//! symmetric 4x4 eigenproblem of `B = Σ wᵢ aᵢ bᵢᵀ` (the quaternion of `C` is its top eigenvector,
//! the same optimum as scipy's SVD `U diag(1, 1, ±1) Vᵀ`). One infinite weight marks a *primary*
//! pair aligned exactly (the shortest arc), the others then fix the remaining rotation about that
//! direction; a single pair is aligned the same way.
//!
//! ```
//! use marey::f64::align::shortest_arc;
//! use marey::f64::Vec3;
//! let q = shortest_arc(Vec3::X, -Vec3::X).unwrap(); // antiparallel: 180° about some axis ⟂ x
//! assert!((q * Vec3::X).abs_diff_eq(-Vec3::X, 1e-15));
//! ```

use super::axis_angle::quat_from_rotvec;
use super::matrix::{best_rotation_rows, det_rows, quat_from_rows_assume_valid, quat_to_rows};
use super::prelude::*;
use super::quat::{mul_arr, rotate_arr};

/// The rotation with the smallest angle taking the direction of `from` to that of `to` (any
/// non-zero lengths). Antiparallel vectors give a 180° turn about an axis perpendicular to
/// `from` (scipy's choice: built from the smallest component of `from`).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite component, [`Error::Degenerate`] for a zero vector.
pub fn shortest_arc(from: Vec3, to: Vec3) -> Result<Quat> {
    check_finite("from", &from.to_array())?;
    check_finite("to", &to.to_array())?;
    for (what, v) in [("from", from), ("to", to)] {
        if v.length() == 0.0 {
            return Err(Error::Degenerate {
                what,
                index: 0,
                detail: "zero length".into(),
            });
        }
    }
    let u = from.normalize();
    let v = to.normalize();
    let c = u.cross(v);
    let s = c.length();
    let theta = s.atan2(u.dot(v));
    let axis = if s > 0.0 { c / s } else { perpendicular(u) };
    let (sn, cs) = (0.5 * theta).sin_cos();
    Ok(Quat::from_xyzw(sn * axis.x, sn * axis.y, sn * axis.z, cs))
}

/// A unit vector perpendicular to the unit `u`, scipy's choice: with `i` the index of the
/// smallest `|u_i|`, the cross product `e_i × u`, normalised.
fn perpendicular(u: Vec3) -> Vec3 {
    let a = u.abs();
    let i = if a.x <= a.y && a.x <= a.z {
        0
    } else if a.y <= a.z {
        1
    } else {
        2
    };
    let u = u.to_array();
    let mut r = [0.0; 3];
    r[(i + 2) % 3] = u[(i + 1) % 3];
    r[(i + 1) % 3] = -u[(i + 2) % 3];
    Vec3::from_array(r).normalize()
}

/// The result of [`align_vectors`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct AlignResult {
    /// The rotation `C` as a unit quaternion `(x, y, z, w)`, with the sign scipy's `from_matrix`
    /// gives it.
    pub quat: [Real; 4],
    /// Root of the weighted sum of squared distances `sqrt(Σ wᵢ |aᵢ - C bᵢ|²)` (infinitely
    /// weighted pairs count 0), as scipy's `rssd`.
    pub rssd: Real,
    /// scipy's sensitivity matrix (row-major 3x3): the covariance of the rotation-vector error
    /// of `C` for unit measurement noise, `mean(w) / ζ · (κ I + B Bᵀ)`. NaN where scipy refuses
    /// to compute it (an infinite weight or a single pair).
    pub sensitivity: [Real; 9],
}

/// The rotation best aligning vectors `b` onto `a` (weighted least squares), as scipy's
/// `Rotation.align_vectors(a, b, weights)`; see the module docs.
///
/// # Errors
/// [`Error::TooFewKeys`] for no vectors; [`Error::Length`] when `b` or `weights` differ in length
/// from `a`; [`Error::NonFinite`] for non-finite vectors or a NaN/-∞ weight;
/// [`Error::InvalidArgument`] for a negative weight or more than one infinite weight;
/// [`Error::Degenerate`] for a zero-length primary vector.
pub fn align_vectors(
    a: &[[Real; 3]],
    b: &[[Real; 3]],
    weights: Option<&[Real]>,
) -> Result<AlignResult> {
    let n = a.len();
    if n == 0 {
        return Err(Error::TooFewKeys {
            what: "a",
            needed: 1,
            found: 0,
        });
    }
    check_len("b", b.len(), n, false)?;
    check_finite_rows("a", a)?;
    check_finite_rows("b", b)?;
    let ones;
    let w: &[Real] = match weights {
        Some(w) => {
            check_len("weights", w.len(), n, false)?;
            if let Some(i) = w
                .iter()
                .position(|x| x.is_nan() || *x == Real::NEG_INFINITY)
            {
                return Err(Error::NonFinite {
                    what: "weights",
                    index: i,
                    value: wide(w[i]),
                });
            }
            if let Some(i) = w.iter().position(|&x| x < 0.0) {
                return Err(Error::InvalidArgument {
                    what: "weights",
                    message: format!(
                        "may not contain negative values, found {} at index {i}",
                        w[i]
                    ),
                });
            }
            w
        }
        None => {
            ones = vec![1.0; n];
            &ones
        }
    };
    let infinite: Vec<usize> = (0..n).filter(|&i| w[i] == Real::INFINITY).collect();
    if infinite.len() > 1 {
        return Err(Error::InvalidArgument {
            what: "weights",
            message: format!(
                "only one infinite weight is allowed, found {}",
                infinite.len()
            ),
        });
    }
    if n == 1 || infinite.len() == 1 {
        let p = if n == 1 { 0 } else { infinite[0] };
        return align_primary(a, b, w, p);
    }
    Ok(kabsch(a, b, w))
}

fn dot3(a: [Real; 3], b: [Real; 3]) -> Real {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross3(a: [Real; 3], b: [Real; 3]) -> [Real; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Weighted Kabsch through the symmetric 4x4 eigenproblem.
fn kabsch(a: &[[Real; 3]], b: &[[Real; 3]], w: &[Real]) -> AlignResult {
    let mut bm = [0.0 as Real; 9];
    let mut ss = 0.0;
    for ((ai, bi), &wi) in a.iter().zip(b).zip(w) {
        for r in 0..3 {
            for c in 0..3 {
                bm[3 * r + c] += wi * ai[r] * bi[c];
            }
        }
        ss += wi * (dot3(*ai, *ai) + dot3(*bi, *bi));
    }
    // The optimum does not depend on the scale of B; normalise for the solver.
    let fro2: Real = bm.iter().map(|v| v * v).sum();
    let fro = fro2.sqrt();
    let scaled = if fro > 0.0 { bm.map(|v| v / fro) } else { bm };
    let (q, _) = best_rotation_rows(&scaled);
    let c = quat_to_rows(q);
    let quat = quat_from_rows_assume_valid(&c);
    // Σ sᵢ (singular values with Kabsch's sign fix) = tr(Cᵀ B).
    let e1: Real = (0..9).map(|k| c[k] * bm[k]).sum();
    let rssd = (ss - 2.0 * e1).max(0.0).sqrt();
    // κ = Σ sᵢ sⱼ = (e1² - |B|²) / 2 and s0 s1 s2 = det B; ζ = (s0+s1)(s1+s2)(s2+s0) = e1 κ - det B.
    let kappa = 0.5 * (e1 * e1 - fro2);
    let zeta = e1 * kappa - det_rows(&bm);
    let mean_w = w.iter().sum::<Real>() / w.len() as Real;
    let f = mean_w / zeta;
    let mut sens = [0.0; 9];
    for r in 0..3 {
        for col in 0..3 {
            let bbt: Real = (0..3).map(|k| bm[3 * r + k] * bm[3 * col + k]).sum();
            sens[3 * r + col] = f * (if r == col { kappa } else { 0.0 } + bbt);
        }
    }
    AlignResult {
        quat,
        rssd,
        sensitivity: sens,
    }
}

/// scipy's primary-vector path: align `a[p]`, `b[p]` exactly, then the rest about `a[p]`.
fn align_primary(a: &[[Real; 3]], b: &[[Real; 3]], w: &[Real], p: usize) -> Result<AlignResult> {
    let na = dot3(a[p], a[p]).sqrt();
    let nb = dot3(b[p], b[p]).sqrt();
    if na == 0.0 || nb == 0.0 {
        return Err(Error::Degenerate {
            what: if na == 0.0 { "a" } else { "b" },
            index: p,
            detail: "cannot align zero length primary vectors".into(),
        });
    }
    let ap = a[p].map(|v| v / na);
    let bp = b[p].map(|v| v / nb);
    let mut cross = cross3(bp, ap);
    let cross_norm = dot3(cross, cross).sqrt();
    let mut theta = cross_norm.atan2(dot3(ap, bp));
    let tolerance = 1e-3;
    let mut q_flip = [0.0, 0.0, 0.0, 1.0];
    if consts::PI - theta < tolerance {
        // Near π the series for θ / sin θ diverges: turn by π first, then back by π - θ.
        let r = if cross_norm == 0.0 {
            perpendicular(Vec3::from_array(ap)).to_array()
        } else {
            cross
        };
        let rn = dot3(r, r).sqrt();
        q_flip = quat_from_rotvec(r.map(|v| v / rn * consts::PI));
        theta = consts::PI - theta;
        cross = cross.map(|v| -v);
    }
    let r = if theta.abs() < tolerance {
        let t2 = theta * theta;
        cross.map(|v| v * (1.0 + t2 / 6.0 + t2 * t2 * 7.0 / 360.0))
    } else {
        let k = theta / theta.sin();
        cross.map(|v| v * k)
    };
    let q_pri = mul_arr(quat_from_rotvec(r), q_flip);
    let n = a.len();
    let q_opt = if n == 1 {
        q_pri
    } else {
        let (mut sin_sum, mut cos_sum) = (0.0, 0.0);
        for i in (0..n).filter(|&i| i != p) {
            let c = rotate_arr(q_pri, b[i], false);
            let sin_t = dot3(cross3(c, a[i]), ap);
            let cos_t = dot3(c, a[i]) - dot3(c, ap) * dot3(a[i], ap);
            sin_sum += w[i] * sin_t;
            cos_sum += w[i] * cos_t;
        }
        let phi = sin_sum.atan2(cos_sum);
        mul_arr(quat_from_rotvec(ap.map(|v| v * phi)), q_pri)
    };
    // rssd with the infinite (primary) weight counted as 0; a single finite-weighted pair keeps
    // its weight.
    let mut ssd = 0.0;
    for i in 0..n {
        let wi = if i == p && (n > 1 || w[i] == Real::INFINITY) {
            0.0
        } else {
            w[i]
        };
        let e = rotate_arr(q_opt, b[i], false);
        let d = [a[i][0] - e[0], a[i][1] - e[1], a[i][2] - e[2]];
        ssd += wi * dot3(d, d);
    }
    Ok(AlignResult {
        quat: q_opt,
        rssd: ssd.sqrt(),
        sensitivity: [Real::NAN; 9],
    })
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

    #[test]
    fn shortest_arc_general_parallel_antiparallel() {
        let from = Vec3::new(1.0, 2.0, -0.5);
        let to = Vec3::new(-3.0, 0.2, 1.0);
        let q = shortest_arc(from, to).unwrap();
        assert!((q * from.normalize()).abs_diff_eq(to.normalize(), tol()));
        // The axis is perpendicular to both: the smallest angle.
        let axis = Vec3::new(q.x, q.y, q.z);
        assert!(axis.dot(from).abs() < tol() && axis.dot(to).abs() < tol());
        assert!(shortest_arc(from, from * 3.0)
            .unwrap()
            .abs_diff_eq(Quat::IDENTITY, tol()));
        for v in [Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(1.0, -2.0, 0.3)] {
            let q = shortest_arc(v, -v).unwrap();
            assert!((q * v).abs_diff_eq(-v, 10.0 * tol()), "{v}");
            assert!(q.w.abs() < tol());
        }
        assert!(matches!(
            shortest_arc(Vec3::ZERO, Vec3::X),
            Err(Error::Degenerate { what: "from", .. })
        ));
        assert!(matches!(
            shortest_arc(Vec3::X, Vec3::new(Real::NAN, 0.0, 0.0)),
            Err(Error::NonFinite { .. })
        ));
    }

    fn sample_vectors() -> Vec<[Real; 3]> {
        vec![
            [1.0, 0.0, 0.0],
            [0.0, 2.0, 0.5],
            [-0.3, 0.4, 1.0],
            [0.7, -0.7, 0.2],
            [0.1, 0.2, -0.9],
        ]
    }

    #[test]
    fn kabsch_recovers_a_known_rotation() {
        let r = Quat::from_axis_angle(Vec3::new(0.3, -0.4, 0.866).normalize(), 2.2);
        let b = sample_vectors();
        let a: Vec<[Real; 3]> = b
            .iter()
            .map(|v| (r * Vec3::from_array(*v)).to_array())
            .collect();
        let res = align_vectors(&a, &b, None).unwrap();
        assert!(Quat::from_array(res.quat).dot(r).abs() > 1.0 - tol());
        assert!(res.rssd < 1e3 * tol().sqrt());
        let w = [1.0, 2.0, 0.5, 3.0, 1.0];
        let res = align_vectors(&a, &b, Some(&w)).unwrap();
        assert!(Quat::from_array(res.quat).dot(r).abs() > 1.0 - tol());
        // Sensitivity is symmetric positive definite.
        let s = res.sensitivity;
        assert!((s[1] - s[3]).abs() < tol() && s[0] > 0.0 && s[4] > 0.0 && s[8] > 0.0);
    }

    #[test]
    fn kabsch_rssd_and_improper_case() {
        // A reflected set: the best proper rotation leaves a residual.
        let b = sample_vectors();
        let a: Vec<[Real; 3]> = b.iter().map(|v| [v[0], v[1], -v[2]]).collect();
        let res = align_vectors(&a, &b, None).unwrap();
        let q = Quat::from_array(res.quat);
        let ssd: Real = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (Vec3::from_array(*x) - q * Vec3::from_array(*y)).length_squared())
            .sum();
        assert!((res.rssd - ssd.sqrt()).abs() < 1e3 * tol());
    }

    #[test]
    fn primary_vector_and_single_pair() {
        let r = Quat::from_axis_angle(Vec3::new(1.0, 1.0, 0.0).normalize(), 0.9);
        let b = sample_vectors();
        let mut a: Vec<[Real; 3]> = b
            .iter()
            .map(|v| (r * Vec3::from_array(*v)).to_array())
            .collect();
        a[2] = [a[2][0] + 0.01, a[2][1], a[2][2]];
        let w = [1.0, Real::INFINITY, 1.0, 1.0, 1.0];
        let res = align_vectors(&a, &b, Some(&w)).unwrap();
        let q = Quat::from_array(res.quat);
        // The primary pair is aligned exactly.
        let pa = Vec3::from_array(a[1]).normalize();
        assert!((q * Vec3::from_array(b[1]).normalize()).abs_diff_eq(pa, 10.0 * tol()));
        assert!(res.sensitivity[0].is_nan());
        // One pair: the shortest arc, rssd from the length mismatch.
        let res = align_vectors(&[[0.0, 0.0, 2.0]], &[[1.0, 0.0, 0.0]], None).unwrap();
        let q = Quat::from_array(res.quat);
        assert!((q * Vec3::X).abs_diff_eq(Vec3::Z, tol()));
        assert!((res.rssd - 1.0).abs() < tol());
        assert!(q.abs_diff_eq(shortest_arc(Vec3::X, Vec3::Z).unwrap(), tol()));
        // Antiparallel single pair.
        let res = align_vectors(&[[-1.0, 0.0, 0.0]], &[[1.0, 0.0, 0.0]], None).unwrap();
        assert!((Quat::from_array(res.quat) * Vec3::X).abs_diff_eq(-Vec3::X, tol()));
    }

    #[test]
    fn align_errors() {
        let v = sample_vectors();
        assert!(matches!(
            align_vectors(&[], &[], None),
            Err(Error::TooFewKeys { .. })
        ));
        assert!(matches!(
            align_vectors(&v, &v[..2], None),
            Err(Error::Length { .. })
        ));
        let w2 = [Real::INFINITY, Real::INFINITY, 1.0, 1.0, 1.0];
        assert!(matches!(
            align_vectors(&v, &v, Some(&w2)),
            Err(Error::InvalidArgument { .. })
        ));
        let wn = [1.0, -1.0, 1.0, 1.0, 1.0];
        assert!(matches!(
            align_vectors(&v, &v, Some(&wn)),
            Err(Error::InvalidArgument { .. })
        ));
        assert!(matches!(
            align_vectors(&[[0.0; 3]], &[[1.0, 0.0, 0.0]], None),
            Err(Error::Degenerate { .. })
        ));
    }
}
