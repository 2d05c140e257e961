//! [`skin_frames`]: one mesh, many frames, in parallel across frames.

use super::super::prelude::*;
use super::{Method, Palette, SkinnedMesh};

/// Skins `mesh` for `F` frames at once: `matrices` holds `F` palettes of
/// [`num_joints`](SkinnedMesh::num_joints) skinning matrices, `morph_weights` is empty or `F` rows
/// of one weight per morph target, and frame `f` is written to `positions[f * V..][..V]` (and the
/// same rows of `normals` and `tangents`, each empty or `F * V` long), `V` the vertex count. The
/// result is that of [`SkinnedMesh::skin`] frame by frame; with the `parallel` feature, frames
/// are spread over rayon's threads, each converting its frames' palettes in its own storage.
///
/// # Errors
/// [`Error::Length`] if `matrices` is not a whole number of palettes, or `morph_weights` or an
/// output does not match the frame count; [`Error::NonFinite`] for a non-finite matrix entry
/// (index = the flat matrix index) or morph weight; the other errors of [`SkinnedMesh::skin`].
pub fn skin_frames(
    mesh: &SkinnedMesh,
    method: Method,
    matrices: &[Mat4],
    morph_weights: &[Real],
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    tangents: &mut [Vec4],
) -> Result<()> {
    let j = mesh.num_joints();
    if j == 0 || !matrices.len().is_multiple_of(j) {
        return Err(Error::Length {
            what: "matrices",
            expected: format!("a multiple of the palette size {j}"),
            found: matrices.len(),
        });
    }
    let frames = matrices.len() / j;
    mesh.check_method(method)?;
    mesh.check_outputs(morph_weights, positions, normals, tangents, frames)?;
    super::palette::check_matrices(matrices)?;
    let v = mesh.num_vertices();
    let k = mesh.num_morph_targets();
    let frame =
        |palette: &mut Palette, f: usize, p: &mut [Vec3], n: &mut [Vec3], t: &mut [Vec4]| {
            palette.convert(&matrices[f * j..][..j]);
            let w = if morph_weights.is_empty() {
                &[][..]
            } else {
                &morph_weights[f * k..][..k]
            };
            mesh.skin_unchecked(palette, w, p, n, t);
        };
    // Empty outputs stay empty for every frame.
    let (nv, tv) = (
        if normals.is_empty() { 0 } else { v },
        if tangents.is_empty() { 0 } else { v },
    );
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        positions
            .par_chunks_mut(v)
            .zip(split_mut(normals, nv, frames).into_par_iter())
            .zip(split_mut(tangents, tv, frames).into_par_iter())
            .enumerate()
            .for_each_init(
                || Palette::new(method, j),
                |pal, (f, ((p, n), t))| frame(pal, f, p, n, t),
            );
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut pal = Palette::new(method, j);
        for (f, ((p, n), t)) in positions
            .chunks_mut(v)
            .zip(split_mut(normals, nv, frames))
            .zip(split_mut(tangents, tv, frames))
            .enumerate()
        {
            frame(&mut pal, f, p, n, t);
        }
    }
    Ok(())
}

/// `frames` rows of `len` items (all empty when `len` is 0).
fn split_mut<T>(s: &mut [T], len: usize, frames: usize) -> Vec<&mut [T]> {
    if len == 0 {
        (0..frames).map(|_| <&mut [T]>::default()).collect()
    } else {
        s.chunks_mut(len).collect()
    }
}
