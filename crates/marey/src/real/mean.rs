//! The mean of rotations, weighted (Markley et al. 2007, as scipy's `Rotation.mean`).
//!
//! The mean is the unit quaternion `q` maximising `Σ wᵢ (qᵢ · q)²`, which is the eigenvector of
//! the largest eigenvalue of `K = Σ wᵢ qᵢ qᵢᵀ` (4x4, symmetric). It minimises the weighted sum of
//! squared chordal distances between rotation matrices, treats `qᵢ` and `-qᵢ` alike, and needs no
//! hemisphere alignment of the inputs.
//!
//! ```
//! use marey::f64::mean::mean_quats;
//! let a = [0.0, 0.0, (0.1f64).sin(), (0.1f64).cos()];
//! let b = [0.0, 0.0, (-0.1f64).sin(), (-0.1f64).cos()];
//! let m = mean_quats(&[a, b], None).unwrap();
//! assert!((m[3] - 1.0).abs() < 1e-15);
//! ```

use super::matrix::symmetric_eigen4;
use super::prelude::*;
use super::quat::canonical_arr;

/// The weighted mean rotation of unit quaternions `(x, y, z, w)`, as scipy's `mean`.
///
/// `weights` (default all 1) must be non-negative and as many as `q`. The eigenvector's sign is
/// undefined mathematically (and arbitrary in scipy, from LAPACK); marey returns the canonical
/// one: `w >= 0` (ties as [`super::quat::QuatExt::canonical`]). If the largest eigenvalue is
/// repeated (e.g. two rotations 180° apart), the mean is not unique and one of the maximisers is
/// returned.
///
/// # Errors
/// [`Error::TooFewKeys`] for no rotations; [`Error::Length`] for a weights length mismatch;
/// [`Error::NonFinite`] (`"quat"` or `"weights"`); [`Error::InvalidArgument`] for a negative
/// weight.
pub fn mean_quats(q: &[[Real; 4]], weights: Option<&[Real]>) -> Result<[Real; 4]> {
    if q.is_empty() {
        return Err(Error::TooFewKeys {
            what: "quat",
            needed: 1,
            found: 0,
        });
    }
    check_finite_rows("quat", q)?;
    if let Some(w) = weights {
        check_len("weights", w.len(), q.len(), false)?;
        check_finite("weights", w)?;
        if let Some(i) = w.iter().position(|&x| x < 0.0) {
            return Err(Error::InvalidArgument {
                what: "weights",
                message: format!("must be non-negative, found {} at index {i}", w[i]),
            });
        }
    }
    // Upper triangle of K, accumulated in independent sums.
    let mut k = [0.0 as Real; 10];
    let mut add = |r: &[Real; 4], w: Real| {
        let wr = r.map(|v| v * w);
        k[0] += wr[0] * r[0];
        k[1] += wr[0] * r[1];
        k[2] += wr[0] * r[2];
        k[3] += wr[0] * r[3];
        k[4] += wr[1] * r[1];
        k[5] += wr[1] * r[2];
        k[6] += wr[1] * r[3];
        k[7] += wr[2] * r[2];
        k[8] += wr[2] * r[3];
        k[9] += wr[3] * r[3];
    };
    match weights {
        None => q.iter().for_each(|r| add(r, 1.0)),
        Some(w) => q.iter().zip(w).for_each(|(r, &w)| add(r, w)),
    }
    // Scale to unit size so the solver's tolerance is relative (the eigenvectors do not change).
    let scale = k.iter().fold(0.0 as Real, |m, v| m.max(v.abs()));
    let s = if scale > 0.0 && scale.is_finite() {
        1.0 / scale
    } else {
        1.0
    };
    let k = k.map(|v| v * s);
    let m = [
        [k[0], k[1], k[2], k[3]],
        [k[1], k[4], k[5], k[6]],
        [k[2], k[5], k[7], k[8]],
        [k[3], k[6], k[8], k[9]],
    ];
    let (_, v) = symmetric_eigen4(m);
    let e = [v[0][3], v[1][3], v[2][3], v[3][3]];
    let n = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]).sqrt();
    Ok(canonical_arr(e.map(|x| x / n)))
}

/// [`mean_quats`] on glam quaternions.
///
/// # Errors
/// As [`mean_quats`].
pub fn mean(q: &[Quat], weights: Option<&[Real]>) -> Result<Quat> {
    let rows: Vec<[Real; 4]> = q.iter().map(|q| q.to_array()).collect();
    mean_quats(&rows, weights).map(Quat::from_array)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::needless_range_loop)]
    use super::*;

    fn tol() -> Real {
        if Real::EPSILON < 1e-10 {
            1e-12
        } else {
            1e-5
        }
    }

    #[test]
    fn mean_of_identical_is_that_rotation_either_sign() {
        let q = Quat::from_axis_angle(Vec3::new(0.6, 0.0, 0.8), 2.0).to_array();
        let neg = q.map(|v| -v);
        let m = mean_quats(&[q, neg, q], None).unwrap();
        for k in 0..4 {
            assert!((m[k] - q[k]).abs() < tol());
        }
    }

    #[test]
    fn symmetric_pair_about_an_axis_and_weights() {
        let r = |a: Real| Quat::from_rotation_y(a).to_array();
        let m = mean_quats(&[r(0.4), r(-0.4)], None).unwrap();
        assert!((m[3] - 1.0).abs() < tol());
        // Weighted: the chordal mean of two rotations about one axis lies on that axis, closer
        // to the heavier one.
        let m = mean_quats(&[r(0.0), r(1.0)], Some(&[3.0, 1.0])).unwrap();
        let angle = 2.0 * m[1].atan2(m[3]);
        assert!(angle > 0.0 && angle < 0.5, "{angle}");
        // Zero weight ignores a rotation.
        let m = mean_quats(&[r(0.3), r(2.0)], Some(&[1.0, 0.0])).unwrap();
        for k in 0..4 {
            assert!((m[k] - r(0.3)[k]).abs() < tol());
        }
    }

    #[test]
    fn mean_errors() {
        assert!(matches!(
            mean_quats(&[], None),
            Err(Error::TooFewKeys { .. })
        ));
        let q = [[0.0, 0.0, 0.0, 1.0]; 2];
        assert!(matches!(
            mean_quats(&q, Some(&[1.0])),
            Err(Error::Length { .. })
        ));
        assert!(matches!(
            mean_quats(&q, Some(&[1.0, -1.0])),
            Err(Error::InvalidArgument { .. })
        ));
        assert!(matches!(
            mean_quats(&q, Some(&[1.0, Real::NAN])),
            Err(Error::NonFinite { index: 1, .. })
        ));
        assert!(mean(&[Quat::IDENTITY], None)
            .unwrap()
            .abs_diff_eq(Quat::IDENTITY, tol()));
    }
}
