//! [`Palette`]: one frame's skinning matrices, converted once for the chosen [`Method`].

use super::super::prelude::*;

/// How skinning blends the joints' transforms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Method {
    /// Linear blend skinning: `v' = (Σ wᵢ Mᵢ) v`. Fast, exact for rigid parts; collapses volume
    /// under twists (the "candy wrapper") and large bends.
    Linear,
}

/// One frame's skinning palette for a [`Method`]: built once per frame from the skinning matrices
/// ([`Skin::skinning_matrices`](super::super::anim::Skin::skinning_matrices)), read by every
/// vertex. [`Palette::new`] allocates; [`Palette::update`] reuses the storage.
#[derive(Clone, Debug, PartialEq)]
pub struct Palette {
    pub(super) method: Method,
    pub(super) matrices: Vec<Mat4>,
}

impl Palette {
    /// A palette of `num_joints` identities.
    #[must_use]
    pub fn new(method: Method, num_joints: usize) -> Palette {
        Palette {
            method,
            matrices: vec![Mat4::IDENTITY; num_joints],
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
                value: super::wide(v),
            });
        }
    }
    Ok(())
}
