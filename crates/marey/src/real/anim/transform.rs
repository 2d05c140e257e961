//! [`Transform`]: one joint's local translation, rotation and scale, the element of every pose.

use super::super::prelude::*;

/// A joint's transform relative to its parent: scale first, then rotation, then translation, the
/// matrix `T * R * S` (glTF's node TRS). A *local pose* is a `[Transform]` with one element per
/// joint, in the skeleton's runtime order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Unit quaternion `(x, y, z, w)`.
    pub rotation: Quat,
    /// Translation, in the units of the source file (glTF: metres).
    pub translation: Vec3,
    /// Scale factor along each local axis (1 = unscaled; may be zero or negative).
    pub scale: Vec3,
}

impl Transform {
    /// No translation, no rotation, unit scale.
    pub const IDENTITY: Transform = Transform {
        rotation: Quat::IDENTITY,
        translation: Vec3::ZERO,
        scale: Vec3::ONE,
    };

    /// The transform `T * R * S` from its three parts.
    #[must_use]
    pub fn from_trs(translation: Vec3, rotation: Quat, scale: Vec3) -> Transform {
        Transform {
            rotation,
            translation,
            scale,
        }
    }

    /// The 4 x 4 matrix `T * R * S` (column vectors, glam's column-major storage).
    #[inline(always)]
    #[must_use]
    pub fn to_mat4(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.rotation.is_finite() && self.translation.is_finite() && self.scale.is_finite()
    }
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}
