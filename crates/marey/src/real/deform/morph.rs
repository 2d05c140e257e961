//! Morph targets alone: `x = x₀ + Σₖ wₖ Δxₖ` for positions, normals and tangent directions
//! (glTF 2.0 §3.7.2.2), without skinning. [`SkinnedMesh::skin`] applies the same sum to every
//! vertex before skinning it, in the same pass.

use super::super::prelude::*;
use super::kernel::{run, Kernel};
use super::SkinnedMesh;

/// No joint transform: the vertex loop's morph stage alone.
struct Rest;

impl Kernel for Rest {
    type Blend = ();
    #[inline(always)]
    fn blend(&self, _: usize, _: &[u16], _: &[Real]) {}
    #[inline(always)]
    fn point(&self, _: &(), _: usize, p: Vec3) -> Vec3 {
        p
    }
    #[inline(always)]
    fn normal(&self, _: &(), n: Vec3) -> Vec3 {
        n
    }
    #[inline(always)]
    fn tangent(&self, _: &(), t: Vec3) -> Vec3 {
        t
    }
}

impl SkinnedMesh {
    /// The morphed rest mesh: positions `p₀ + Σₖ wₖ Δpₖ`, and likewise normals and tangent
    /// directions, normalised (tangents keep their handedness `w`), into caller-owned outputs
    /// (each empty or one per vertex, as for [`skin`](Self::skin)). For meshes with morph
    /// targets but no skin.
    ///
    /// # Errors
    /// [`Error::Length`] if `morph_weights` is neither empty nor one per target or an output
    /// has the wrong length; [`Error::InvalidArgument`] for normals or tangents the mesh lacks;
    /// [`Error::NonFinite`] for a non-finite weight.
    pub fn morph(
        &self,
        morph_weights: &[Real],
        positions: &mut [Vec3],
        normals: &mut [Vec3],
        tangents: &mut [Vec4],
    ) -> Result<()> {
        self.check_outputs(morph_weights, positions, normals, tangents, 1)?;
        run(&Rest, 0, self, morph_weights, positions, normals, tangents);
        Ok(())
    }
}
