//! Rotation matrices: to and from quaternions, the nearest rotation to any 3x3 matrix.
//!
//! Matrices act on column vectors, `v' = M v`. glam's [`Mat3`] stores columns; the `*_rows`
//! functions work on row-major `[Real; 9]` (`m[3 * row + col]`, numpy's C layout) for the batch
//! kernels.
//!
//! - [`from_matrix_assume_valid`] / [`quat_from_rows_assume_valid`]: Shepperd's method as
//!   Markley refined it (2008): of the four ways to read a quaternion out of a rotation matrix it
//!   takes the one built on the largest of `trace, m00, m11, m22`, so it never divides by a small
//!   number; then normalises. For a proper rotation matrix (or one within rounding of it).
//! - [`nearest_rotation`]: for *any* 3x3 matrix with positive determinant (scaled, skewed, noisy),
//!   the rotation `R` maximising `tr(Rᵀ M)`, i.e. the orthogonal factor of the polar decomposition
//!   `M = R S`, which is `U Vᵀ` from the SVD `M = U Σ Vᵀ`. It is computed as Bar-Itzhack's (Horn's)
//!   method: the quaternion is the eigenvector of the largest eigenvalue of a symmetric 4x4 matrix
//!   built from `M`, found by the cyclic Jacobi method (accurate to rounding; no SVD needed).
//!
//! ```
//! use marey::f64::{Mat3, Quat, Vec3};
//! use marey::f64::matrix::nearest_rotation;
//! let r = Quat::from_axis_angle(Vec3::new(1.0, 2.0, 2.0) / 3.0, 0.7);
//! let m = Mat3::from_quat(r) * 2.5; // a scaled rotation
//! let q = nearest_rotation(m).unwrap();
//! assert!(q.dot(r).abs() > 1.0 - 1e-14);
//! ```

use super::prelude::*;
use super::quat::canonical_arr;

/// Row-major `[Real; 9]` of a glam matrix.
#[inline]
#[must_use]
pub fn mat3_to_rows(m: Mat3) -> [Real; 9] {
    m.transpose().to_cols_array()
}

/// glam matrix of a row-major `[Real; 9]`.
#[inline]
#[must_use]
pub fn mat3_from_rows(r: &[Real; 9]) -> Mat3 {
    Mat3::from_cols_array(r).transpose()
}

/// The rotation matrix of a unit quaternion `(x, y, z, w)`, row-major (scipy's `as_matrix`
/// formula; for a non-unit `q` the result is `|q|²` times a rotation).
#[inline(always)]
#[must_use]
pub fn quat_to_rows(q: [Real; 4]) -> [Real; 9] {
    let [x, y, z, w] = q;
    let (x2, y2, z2, w2) = (x * x, y * y, z * z, w * w);
    let (xy, zw, xz, yw, yz, xw) = (x * y, z * w, x * z, y * w, y * z, x * w);
    [
        x2 - y2 - z2 + w2,
        2.0 * (xy - zw),
        2.0 * (xz + yw),
        2.0 * (xy + zw),
        -x2 + y2 - z2 + w2,
        2.0 * (yz - xw),
        2.0 * (xz - yw),
        2.0 * (yz + xw),
        -x2 - y2 + z2 + w2,
    ]
}

/// The 3x3 rotation matrix of a unit quaternion (glam's column storage).
#[must_use]
pub fn to_mat3(q: Quat) -> Mat3 {
    mat3_from_rows(&quat_to_rows(q.to_array()))
}

/// The 4x4 homogeneous matrix of a unit quaternion (rotation, no translation).
#[must_use]
pub fn to_mat4(q: Quat) -> Mat4 {
    Mat4::from_mat3(to_mat3(q))
}

/// Shepperd/Markley on a row-major matrix: the quaternion of a rotation matrix, normalised.
///
/// The same arithmetic as scipy's `from_matrix` once the matrix is known orthogonal: pick the
/// largest of `m00, m11, m22, trace` (first one on ties) and read the quaternion from it. Branch
/// free (the four candidates are computed and selected), so batch loops vectorise.
#[inline(always)]
#[must_use]
pub fn quat_from_rows_assume_valid(m: &[Real; 9]) -> [Real; 4] {
    let (m00, m01, m02) = (m[0], m[1], m[2]);
    let (m10, m11, m12) = (m[3], m[4], m[5]);
    let (m20, m21, m22) = (m[6], m[7], m[8]);
    let tr = m00 + m11 + m22;
    let c0 = [1.0 - tr + 2.0 * m00, m10 + m01, m20 + m02, m21 - m12];
    let c1 = [m10 + m01, 1.0 - tr + 2.0 * m11, m21 + m12, m02 - m20];
    let c2 = [m20 + m02, m21 + m12, 1.0 - tr + 2.0 * m22, m10 - m01];
    let c3 = [m21 - m12, m02 - m20, m10 - m01, 1.0 + tr];
    // argmax of (m00, m11, m22, tr), first on ties, as numpy's argmax.
    let pick1 = m11 > m00;
    let best01 = if pick1 { m11 } else { m00 };
    let pick2 = m22 > best01;
    let best012 = if pick2 { m22 } else { best01 };
    let pick3 = tr > best012;
    let mut q = [0.0; 4];
    for n in 0..4 {
        let a = if pick1 { c1[n] } else { c0[n] };
        let b = if pick2 { c2[n] } else { a };
        q[n] = if pick3 { c3[n] } else { b };
    }
    let inv = 1.0 / (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    [q[0] * inv, q[1] * inv, q[2] * inv, q[3] * inv]
}

/// The quaternion of a rotation matrix, trusting that it is one (fast; see the module docs).
/// For a matrix that may be scaled, skewed or noisy use [`nearest_rotation`].
#[must_use]
pub fn from_matrix_assume_valid(m: Mat3) -> Quat {
    Quat::from_array(quat_from_rows_assume_valid(&mat3_to_rows(m)))
}

/// Determinant of a row-major 3x3.
#[inline(always)]
#[must_use]
pub fn det_rows(m: &[Real; 9]) -> Real {
    m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6])
        + m[2] * (m[3] * m[7] - m[4] * m[6])
}

/// Tolerances of [`is_orthogonal_rows`]: scipy's `np.isclose(M Mᵀ, I, atol=1e-12)` (whose default
/// `rtol = 1e-5` applies to the diagonal) in f64; loosened to f32's rounding in f32.
const ORTHO_ATOL: Real = if Real::EPSILON < 1e-10 { 1e-12 } else { 1e-6 };
const ORTHO_RTOL: Real = 1e-5;

/// scipy's test of whether a matrix needs orthogonalising: every entry of `M Mᵀ` within
/// `atol + rtol |I_ij|` of the identity's (`atol = 1e-12`, `rtol = 1e-5`, as `np.isclose`).
#[inline(always)]
#[must_use]
pub fn is_orthogonal_rows(m: &[Real; 9]) -> bool {
    let r = |i: usize| [m[3 * i], m[3 * i + 1], m[3 * i + 2]];
    let dot = |a: [Real; 3], b: [Real; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (r0, r1, r2) = (r(0), r(1), r(2));
    let diag = ORTHO_ATOL + ORTHO_RTOL;
    let ok_d = ((dot(r0, r0) - 1.0).abs() <= diag)
        & ((dot(r1, r1) - 1.0).abs() <= diag)
        & ((dot(r2, r2) - 1.0).abs() <= diag);
    let ok_o = (dot(r0, r1).abs() <= ORTHO_ATOL)
        & (dot(r0, r2).abs() <= ORTHO_ATOL)
        & (dot(r1, r2).abs() <= ORTHO_ATOL);
    ok_d & ok_o
}

/// Eigen-decomposition of a symmetric 4x4 matrix by the cyclic Jacobi method.
///
/// Returns the eigenvalues in ascending order and the matching unit eigenvectors as the columns
/// of `v` (`v[row][col]`), like `numpy.linalg.eigh`. Only the upper triangle is read... in fact
/// the whole matrix is used and assumed symmetric. Accurate to a few ulp of the matrix norm;
/// never panics (non-finite input gives non-finite output).
#[must_use]
#[allow(clippy::needless_range_loop)]
pub fn symmetric_eigen4(a: [[Real; 4]; 4]) -> ([Real; 4], [[Real; 4]; 4]) {
    let mut a = a;
    let mut v = [[0.0; 4]; 4];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..60 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for i in 0..4 {
            diag += a[i][i] * a[i][i];
            for j in (i + 1)..4 {
                off += a[i][j] * a[i][j];
            }
        }
        if !off.is_finite() || off <= Real::EPSILON * Real::EPSILON * 1e-4 * diag {
            break;
        }
        for p in 0..3 {
            for q in (p + 1)..4 {
                let apq = a[p][q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                // t = tan of the rotation angle, the smaller root, written to avoid overflow.
                let t = if theta.abs() > 1e150_f64 as Real {
                    0.5 / theta
                } else {
                    theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                // A <- Jᵀ A J with J the rotation in the (p, q) plane.
                for k in 0..4 {
                    let akp = a[k][p];
                    let akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..4 {
                    let apk = a[p][k];
                    let aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                a[p][q] = 0.0;
                a[q][p] = 0.0;
                for row in v.iter_mut() {
                    let vp = row[p];
                    let vq = row[q];
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    // Sort ascending (insertion sort on 4 items), carrying the eigenvector columns.
    let mut w = [a[0][0], a[1][1], a[2][2], a[3][3]];
    for i in 1..4 {
        let mut j = i;
        while j > 0 && w[j - 1] > w[j] {
            w.swap(j - 1, j);
            for row in v.iter_mut() {
                row.swap(j - 1, j);
            }
            j -= 1;
        }
    }
    (w, v)
}

/// The unit quaternion `(x, y, z, w)` of the rotation `R` maximising `tr(Rᵀ M)` over all
/// rotations, for a row-major `M` (Bar-Itzhack's symmetric 4x4 eigenproblem; any `M`, no
/// determinant check). For `det M > 0` this is the polar factor `U Vᵀ`; for `det M <= 0` it is
/// still the best proper rotation, the Kabsch solution. Also returns the gap between the two
/// largest eigenvalues, `2 (s₂ + s₃)` in terms of the sign-corrected singular values: when it is
/// (near) 0 the optimum is not unique.
#[must_use]
pub fn best_rotation_rows(m: &[Real; 9]) -> ([Real; 4], Real) {
    let (xx, xy, xz) = (m[0], m[1], m[2]);
    let (yx, yy, yz) = (m[3], m[4], m[5]);
    let (zx, zy, zz) = (m[6], m[7], m[8]);
    // Order (w, x, y, z).
    let k = [
        [xx + yy + zz, zy - yz, xz - zx, yx - xy],
        [zy - yz, xx - yy - zz, xy + yx, zx + xz],
        [xz - zx, xy + yx, -xx + yy - zz, yz + zy],
        [yx - xy, zx + xz, yz + zy, -xx - yy + zz],
    ];
    let (w, v) = symmetric_eigen4(k);
    let q = [v[1][3], v[2][3], v[3][3], v[0][3]];
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    ([q[0] / n, q[1] / n, q[2] / n, q[3] / n], w[3] - w[2])
}

/// The nearest rotation to any 3x3 matrix with positive determinant: the orthogonal factor of its
/// polar decomposition (`U Vᵀ` of the SVD `M = U Σ Vᵀ`), which minimises the Frobenius distance
/// `|M - R|`. The quaternion is in canonical form (`w >= 0`, see
/// [`super::quat::QuatExt::canonical`]), so it varies continuously with `M` away from 180°
/// rotations. (The batch [`super::batch::quats_from_matrices`] instead gives scipy's sign.)
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite entry (index = row-major entry index);
/// [`Error::Degenerate`] when `det M <= 0` (a reflection or a singular matrix has no nearest
/// rotation in this sense; scipy raises there too), or when two singular values are zero to
/// rounding (the nearest rotation is not unique; scipy returns an arbitrary one).
pub fn nearest_rotation(m: Mat3) -> Result<Quat> {
    let rows = mat3_to_rows(m);
    nearest_rotation_rows(&rows, 0).map(|q| Quat::from_array(canonical_arr(q)))
}

/// [`nearest_rotation`] on a row-major matrix, with the sign scipy's `from_matrix` gives
/// (Shepperd's on `U Vᵀ`); `index` is reported in errors.
pub(crate) fn nearest_rotation_rows(m: &[Real; 9], index: usize) -> Result<[Real; 4]> {
    if let Some(v) = m.iter().find(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            what: "matrix",
            index,
            value: wide(*v),
        });
    }
    let det = det_rows(m);
    if det.is_nan() || det <= 0.0 {
        return Err(Error::Degenerate {
            what: "matrix",
            index,
            detail: format!(
                "non-positive determinant {det} (left-handed or null coordinate frame)"
            ),
        });
    }
    // Scaling does not change the polar factor; bring the norm near 1 so the eigen solver's
    // absolute tolerance is a relative one.
    let norm = m.iter().map(|v| v * v).sum::<Real>().sqrt();
    let scaled = m.map(|v| v / norm);
    let (q, gap) = best_rotation_rows(&scaled);
    // |scaled| = 1; a gap at rounding level means rank <= 1 (two singular values ~0): every
    // rotation about the remaining direction is as near, so there is no answer to give.
    if gap.is_nan() || gap <= 64.0 * Real::EPSILON {
        return Err(Error::Degenerate {
            what: "matrix",
            index,
            detail: "rank 1 or less: the nearest rotation is not unique".into(),
        });
    }
    // Re-read through the matrix so the sign is Shepperd's, as scipy's from_matrix(U Vᵀ).
    Ok(quat_from_rows_assume_valid(&quat_to_rows(q)))
}

/// The nearest rotation matrix to `m` (re-orthonormalisation by polar decomposition), e.g. after
/// blending rotation matrices, which leaves the rotation group.
///
/// # Errors
/// As [`nearest_rotation`].
pub fn orthonormalize(m: Mat3) -> Result<Mat3> {
    nearest_rotation(m).map(to_mat3)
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

    fn rot(axis: Vec3, angle: Real) -> Quat {
        Quat::from_axis_angle(axis.normalize(), angle)
    }

    #[test]
    fn shepperd_all_four_branches() {
        // Each rotation makes a different one of (trace, m00, m11, m22) the largest.
        for q in [
            rot(Vec3::X, 0.3),
            rot(Vec3::X, 3.0),
            rot(Vec3::Y, 3.0),
            rot(Vec3::Z, 3.0),
            rot(Vec3::new(1.0, 1.0, 1.0), consts::PI),
        ] {
            let back = from_matrix_assume_valid(Mat3::from_quat(q));
            assert!(back.dot(q).abs() > 1.0 - tol(), "{q:?} {back:?}");
            assert!(to_mat3(q).abs_diff_eq(Mat3::from_quat(q), tol()));
        }
        let m4 = to_mat4(rot(Vec3::Y, 0.5));
        assert!(m4.w_axis == Vec4::W && m4.x_axis.w == 0.0);
    }

    #[test]
    fn jacobi_eigen_matches_definition() {
        let a = [
            [4.0, 1.0, -2.0, 0.5],
            [1.0, 3.0, 0.0, 1.0],
            [-2.0, 0.0, 1.0, 0.3],
            [0.5, 1.0, 0.3, -1.0],
        ];
        let (w, v) = symmetric_eigen4(a);
        assert!(w[0] <= w[1] && w[1] <= w[2] && w[2] <= w[3]);
        for k in 0..4 {
            for i in 0..4 {
                let av: Real = (0..4).map(|j| a[i][j] * v[j][k]).sum();
                assert!((av - w[k] * v[i][k]).abs() < 10.0 * tol(), "{k} {i}");
            }
        }
    }

    #[test]
    fn nearest_of_rotation_is_itself_and_of_scaled_is_the_rotation() {
        let q = rot(Vec3::new(0.2, -0.5, 0.9), 2.4);
        let m = Mat3::from_quat(q);
        assert!(nearest_rotation(m).unwrap().dot(q).abs() > 1.0 - tol());
        for s in [1e-6, 0.5, 3.0, 1e8] {
            assert!(
                nearest_rotation(m * s).unwrap().dot(q).abs() > 1.0 - tol(),
                "scale {s}"
            );
        }
        // Anisotropic scaling on the right of R (M = R S with S symmetric positive) -> R.
        let s = Mat3::from_cols(
            Vec3::new(2.0, 0.3, 0.1),
            Vec3::new(0.3, 1.0, -0.2),
            Vec3::new(0.1, -0.2, 0.5),
        );
        assert!(nearest_rotation(m * s).unwrap().dot(q).abs() > 1.0 - 10.0 * tol());
    }

    #[test]
    fn nearest_errors() {
        assert!(matches!(
            nearest_rotation(Mat3::ZERO),
            Err(Error::Degenerate { .. })
        ));
        assert!(matches!(
            nearest_rotation(Mat3::from_diagonal(Vec3::new(1.0, 1.0, -1.0))),
            Err(Error::Degenerate { .. })
        ));
        let mut r = mat3_to_rows(Mat3::IDENTITY);
        r[4] = Real::NAN;
        assert!(matches!(
            nearest_rotation_rows(&r, 7),
            Err(Error::NonFinite { index: 7, .. })
        ));
    }

    #[test]
    fn orthogonality_test_is_scipys() {
        let m = mat3_to_rows(Mat3::from_quat(rot(Vec3::new(1.0, 2.0, 3.0), 1.0)));
        assert!(is_orthogonal_rows(&m));
        if Real::EPSILON < 1e-10 {
            // Scaling by 1 + 1e-7 is within np.isclose's rtol on the diagonal.
            assert!(is_orthogonal_rows(&m.map(|v| v * (1.0 + 1e-7))));
            assert!(!is_orthogonal_rows(&m.map(|v| v * 1.001)));
        }
        let mut skew = m;
        skew[1] += if Real::EPSILON < 1e-10 { 1e-6 } else { 1e-3 };
        assert!(!is_orthogonal_rows(&skew));
        assert!(orthonormalize(mat3_from_rows(&skew)).unwrap().determinant() > 0.999);
    }
}
