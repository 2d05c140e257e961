//! The split of a skinning matrix into a rigid part and a stretch, `M = [R | t] [S | 0]`, that
//! dual quaternion and centre-of-rotation skinning use to handle scale.
//!
//! `R` is the rotation closest to `M`'s 3 x 3 part `A` (its polar factor when `det A > 0`),
//! found by the iteration of Müller, Bender, Chentanez and Macklin, "A Robust Method to Extract
//! the Rotational Part of Deformations" (MIG 2016), which always returns a rotation, also for
//! singular or mirroring `A`; then `S = Rᵀ A`, so that `R S = A` exactly whatever `R` is.

use super::super::prelude::*;

/// `(R, S)` with `R S = A`, `R` a unit quaternion.
pub(super) fn split(a: Mat3) -> (Quat, Mat3) {
    let n = Mat3::from_cols(
        a.x_axis.normalize_or_zero(),
        a.y_axis.normalize_or_zero(),
        a.z_axis.normalize_or_zero(),
    );
    let mut q = Quat::from_mat3(&n).normalize();
    if !q.is_finite() {
        q = Quat::IDENTITY;
    }
    for _ in 0..40 {
        let r = Mat3::from_quat(q);
        let torque = r.x_axis.cross(a.x_axis) + r.y_axis.cross(a.y_axis) + r.z_axis.cross(a.z_axis);
        let align = r.x_axis.dot(a.x_axis) + r.y_axis.dot(a.y_axis) + r.z_axis.dot(a.z_axis);
        let omega = torque / (align.abs() + Real::MIN_POSITIVE.sqrt());
        let angle = omega.length();
        if angle <= 4.0 * Real::EPSILON {
            break;
        }
        q = (Quat::from_axis_angle(omega / angle, angle) * q).normalize();
    }
    (q, Mat3::from_quat(q).transpose() * a)
}

/// Whether `s` is the identity to rounding.
pub(super) fn is_identity(s: &Mat3) -> bool {
    let d = *s - Mat3::IDENTITY;
    d.to_cols_array()
        .iter()
        .all(|x| x.abs() <= 64.0 * Real::EPSILON)
}
