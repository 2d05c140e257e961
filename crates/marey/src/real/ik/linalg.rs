//! The small dense linear algebra the Jacobian solvers need, on row-major `m × m` slices
//! (`m` = 3 per position or rotation target, so at most a few dozen): a Cholesky solve and a
//! cyclic Jacobi eigen-decomposition (which gives the SVD of `J` from `J Jᵀ`). No allocation.

use super::super::prelude::*;

/// Solves `A x = b` in place for a symmetric positive-definite `m × m` matrix `a` (overwritten by
/// its Cholesky factor) and right-hand side `b` (overwritten by `x`). Returns false, leaving `b`
/// unusable, when `a` is not positive definite to working precision.
pub(crate) fn cholesky_solve(a: &mut [Real], m: usize, b: &mut [Real]) -> bool {
    for j in 0..m {
        let mut d = a[j * m + j];
        for k in 0..j {
            d -= a[j * m + k] * a[j * m + k];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j * m + j] = d;
        for i in j + 1..m {
            let mut s = a[i * m + j];
            for k in 0..j {
                s -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = s / d;
        }
    }
    // L y = b, then Lᵀ x = y.
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * m + k] * b[k];
        }
        b[i] = s / a[i * m + i];
    }
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s -= a[k * m + i] * b[k];
        }
        b[i] = s / a[i * m + i];
    }
    true
}

/// Eigen-decomposition of the symmetric `m × m` matrix `a` by cyclic Jacobi rotations: on return
/// the diagonal of `a` holds the eigenvalues and the columns of `v` (row-major `m × m`) the unit
/// eigenvectors, `A = V diag(λ) Vᵀ`. Sweeps until the off-diagonal is below rounding (at most 30).
pub(crate) fn jacobi_eigen(a: &mut [Real], m: usize, v: &mut [Real]) {
    for i in 0..m {
        for j in 0..m {
            v[i * m + j] = if i == j { 1.0 } else { 0.0 };
        }
    }
    for _ in 0..30 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for i in 0..m {
            diag += a[i * m + i] * a[i * m + i];
            for j in i + 1..m {
                off += a[i * m + j] * a[i * m + j];
            }
        }
        if off <= diag * Real::EPSILON * Real::EPSILON || off == 0.0 {
            return;
        }
        for p in 0..m {
            for q in p + 1..m {
                let apq = a[p * m + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[q * m + q] - a[p * m + p]) / (2.0 * apq);
                let t = if theta == 0.0 {
                    1.0
                } else {
                    theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..m {
                    let (akp, akq) = (a[k * m + p], a[k * m + q]);
                    a[k * m + p] = c * akp - s * akq;
                    a[k * m + q] = s * akp + c * akq;
                }
                for k in 0..m {
                    let (apk, aqk) = (a[p * m + k], a[q * m + k]);
                    a[p * m + k] = c * apk - s * aqk;
                    a[q * m + k] = s * apk + c * aqk;
                }
                for k in 0..m {
                    let (vkp, vkq) = (v[k * m + p], v[k * m + q]);
                    v[k * m + p] = c * vkp - s * vkq;
                    v[k * m + q] = s * vkp + c * vkq;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_and_jacobi_agree_with_a_known_system() {
        // A = B Bᵀ + I for a fixed B: SPD.
        let b: [Real; 9] = [1.0, 2.0, 0.5, -1.0, 0.0, 3.0, 2.0, 1.0, 1.0];
        let mut a: [Real; 9] = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                a[i * 3 + j] = (0..3).map(|k| b[i * 3 + k] * b[j * 3 + k]).sum::<Real>()
                    + if i == j { 1.0 } else { 0.0 };
            }
        }
        let x: [Real; 3] = [0.3, -1.2, 2.0];
        let mut rhs: [Real; 3] = [0.0; 3];
        for i in 0..3 {
            rhs[i] = (0..3).map(|k| a[i * 3 + k] * x[k]).sum();
        }
        let mut f = a;
        assert!(cholesky_solve(&mut f, 3, &mut rhs));
        for i in 0..3 {
            assert!((rhs[i] - x[i]).abs() < 1e-4, "{rhs:?}");
        }
        let mut d = a;
        let mut v: [Real; 9] = [0.0; 9];
        jacobi_eigen(&mut d, 3, &mut v);
        for i in 0..3 {
            for j in 0..3 {
                let r: Real = (0..3)
                    .map(|k| v[i * 3 + k] * d[k * 3 + k] * v[j * 3 + k])
                    .sum();
                assert!((r - a[i * 3 + j]).abs() < 1e-3 * (1.0 + a[i * 3 + j].abs()));
            }
        }
    }
}
