//! [`SkinnedMesh::skin`]: one frame's deformation, its checks, and the dispatch to each method.

use super::super::prelude::*;
use super::{Method, Palette, SkinnedMesh};

impl SkinnedMesh {
    /// Deforms the mesh with `palette` (its method and matrices) after applying the morph targets
    /// with `morph_weights` (empty: all zero), into `positions`, `normals` and `tangents`. Each
    /// output is either empty (not computed) or has one item per vertex; normals and tangents can
    /// only be asked of a mesh that has them. Normals and tangents come out unit length (zero
    /// where the deformation flattens them); tangents keep their handedness `w`.
    ///
    /// # Errors
    /// [`Error::Length`] if the palette's size differs from [`num_joints`](Self::num_joints),
    /// `morph_weights` is neither empty nor one per target, or an output has the wrong length;
    /// [`Error::InvalidArgument`] for normals or tangents the mesh lacks, or for
    /// [`Method::CenterOfRotation`] on a mesh without centres; [`Error::NonFinite`] for a
    /// non-finite morph weight.
    pub fn skin(
        &self,
        palette: &Palette,
        morph_weights: &[Real],
        positions: &mut [Vec3],
        normals: &mut [Vec3],
        tangents: &mut [Vec4],
    ) -> Result<()> {
        check_len("palette", palette.num_joints(), self.num_joints, false)?;
        self.check_method(palette.method)?;
        self.check_outputs(morph_weights, positions, normals, tangents, 1)?;
        self.skin_unchecked(palette, morph_weights, positions, normals, tangents);
        Ok(())
    }

    /// [`skin`](Self::skin) after its checks.
    pub(super) fn skin_unchecked(
        &self,
        palette: &Palette,
        morph_weights: &[Real],
        positions: &mut [Vec3],
        normals: &mut [Vec3],
        tangents: &mut [Vec4],
    ) {
        match palette.method {
            Method::CenterOfRotation => {
                super::cor::skin_centred(self, palette, morph_weights, positions, normals, tangents)
            }
            Method::Linear => {
                super::lbs::skin_linear(self, palette, morph_weights, positions, normals, tangents)
            }
            Method::DualQuat => super::dqs::skin_dual_quat(
                self,
                palette,
                morph_weights,
                positions,
                normals,
                tangents,
            ),
        }
    }

    /// Centre-of-rotation skinning needs the centres.
    pub(super) fn check_method(&self, method: Method) -> Result<()> {
        if method == Method::CenterOfRotation && self.centers.is_empty() {
            return Err(Error::InvalidArgument {
                what: "method",
                message: "CenterOfRotation needs the centres: build the mesh with \
                          with_centers_of_rotation (or with_centers) first"
                    .into(),
            });
        }
        Ok(())
    }

    /// Checks a call's palette, weights and outputs (`frames` of them).
    pub(super) fn check_outputs(
        &self,
        morph_weights: &[Real],
        positions: &[Vec3],
        normals: &[Vec3],
        tangents: &[Vec4],
        frames: usize,
    ) -> Result<()> {
        if !morph_weights.is_empty() {
            check_len(
                "morph_weights",
                morph_weights.len(),
                self.morphs.len() * frames,
                false,
            )?;
            check_finite("morph_weights", morph_weights)?;
        }
        let n = self.num_vertices() * frames;
        check_len("positions", positions.len(), n, false)?;
        for (what, len, has) in [
            ("normals", normals.len(), !self.normals.is_empty()),
            ("tangents", tangents.len(), !self.tangents.is_empty()),
        ] {
            if len != 0 {
                if !has {
                    return Err(Error::InvalidArgument {
                        what,
                        message: format!("the mesh has no {what} to deform"),
                    });
                }
                check_len(what, len, n, false)?;
            }
        }
        Ok(())
    }
}
