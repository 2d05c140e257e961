//! [`Palette`]: one frame's skinning matrices, converted once for the chosen [`Method`].

use super::super::prelude::*;
use super::polar::{is_identity, split};
use super::DualQuat;

/// How skinning blends the joints' transforms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Method {
    /// Linear blend skinning: `v' = (Σ wᵢ Mᵢ) v`. Fast, exact for rigid parts; collapses volume
    /// under twists (the "candy wrapper") and large bends.
    Linear,
    /// Dual quaternion skinning (Kavan et al. 2007/2008), scale and shear by the two-phase
    /// method (see [`dqs`](super::dqs)): no candy-wrapper collapse, some bulging at bent joints.
    DualQuat,
    /// Optimised centres of rotation (Le and Hodgins 2016, see [`cor`](super::cor)): rotations
    /// blended as quaternions about each vertex's precomputed centre, which moves by linear
    /// blending. Needs [`SkinnedMesh::with_centers_of_rotation`](super::SkinnedMesh::with_centers_of_rotation).
    CenterOfRotation,
}

/// One frame's skinning palette for a [`Method`]: built once per frame from the skinning matrices
/// ([`Skin::skinning_matrices`](super::super::anim::Skin::skinning_matrices)), read by every
/// vertex. [`Palette::new`] allocates; [`Palette::update`] reuses the storage.
#[derive(Clone, Debug, PartialEq)]
pub struct Palette {
    pub(super) method: Method,
    pub(super) matrices: Vec<Mat4>,
    /// The rows `(aᵢ₀, aᵢ₁, aᵢ₂, tᵢ)` of each matrix's affine part (the fast paths' layout).
    pub(super) rows: Vec<[Vec4; 3]>,
    /// The rigid parts `[Rᵢ | tᵢ]` (all methods but `Linear`).
    pub(super) dqs: Vec<DualQuat>,
    /// The stretches `Sᵢ = Rᵢᵀ Aᵢ`, columns with `w = 0` (all methods but `Linear`).
    pub(super) stretch: Vec<[Vec4; 3]>,
    /// Whether some `Sᵢ` is not the identity.
    pub(super) has_stretch: bool,
}

impl Palette {
    /// A palette of `num_joints` identities.
    #[must_use]
    pub fn new(method: Method, num_joints: usize) -> Palette {
        let split = if method == Method::Linear {
            0
        } else {
            num_joints
        };
        Palette {
            method,
            matrices: vec![Mat4::IDENTITY; num_joints],
            rows: vec![[Vec4::X, Vec4::Y, Vec4::Z]; num_joints],
            dqs: vec![DualQuat::IDENTITY; split],
            stretch: vec![[Vec4::X, Vec4::Y, Vec4::Z]; split],
            has_stretch: false,
        }
    }

    /// A palette from skinning matrices.
    ///
    /// # Errors
    /// As [`Palette::update`].
    pub fn from_matrices(method: Method, matrices: &[Mat4]) -> Result<Palette> {
        let mut p = Palette::new(method, matrices.len());
        p.update(matrices)?;
        Ok(p)
    }

    /// Replaces the palette's matrices (one per joint, as many as the palette was built for).
    ///
    /// # Errors
    /// [`Error::Length`] if `matrices.len() != num_joints()`; [`Error::NonFinite`] for a
    /// non-finite entry (index = the joint).
    pub fn update(&mut self, matrices: &[Mat4]) -> Result<()> {
        check_len("matrices", matrices.len(), self.matrices.len(), false)?;
        check_matrices(matrices)?;
        self.convert(matrices);
        Ok(())
    }

    /// [`update`](Self::update) after its checks.
    pub(super) fn convert(&mut self, matrices: &[Mat4]) {
        self.matrices.copy_from_slice(matrices);
        for (r, m) in self.rows.iter_mut().zip(matrices) {
            *r = [m.row(0), m.row(1), m.row(2)];
        }
        if self.method == Method::Linear {
            return;
        }
        self.has_stretch = false;
        for ((m, dq), st) in matrices.iter().zip(&mut self.dqs).zip(&mut self.stretch) {
            let (r, s) = split(Mat3::from_mat4(*m));
            *dq = DualQuat::from_rotation_translation(r, m.w_axis.truncate());
            *st = [
                s.x_axis.extend(0.0),
                s.y_axis.extend(0.0),
                s.z_axis.extend(0.0),
            ];
            self.has_stretch |= !is_identity(&s);
        }
    }

    /// The rigid part of each joint's skinning matrix (empty for [`Method::Linear`]).
    #[must_use]
    pub fn rigid_parts(&self) -> &[DualQuat] {
        &self.dqs
    }

    /// Whether some skinning matrix has scale or shear (its stretch is not the identity), so
    /// that dual quaternion and centre-of-rotation skinning run their first phase (always false
    /// for [`Method::Linear`]).
    #[must_use]
    pub fn has_stretch(&self) -> bool {
        self.has_stretch
    }

    /// The method the palette was built for.
    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    /// The number of joints.
    #[must_use]
    pub fn num_joints(&self) -> usize {
        self.matrices.len()
    }

    /// The skinning matrices last given to [`Palette::update`].
    #[must_use]
    pub fn matrices(&self) -> &[Mat4] {
        &self.matrices
    }
}

/// Every entry of every matrix finite (index = the matrix).
pub(super) fn check_matrices(matrices: &[Mat4]) -> Result<()> {
    for (index, m) in matrices.iter().enumerate() {
        if let Some(&v) = m.to_cols_array().iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                what: "matrices",
                index,
                value: wide(v),
            });
        }
    }
    Ok(())
}
