//! [`RawMesh`] (what an importer fills) and [`SkinnedMesh`] (validated, ready to skin).

use super::super::prelude::*;
use super::{InfluenceReport, Influences};

/// A morph target: per-vertex displacements added to the base mesh with the target's weight
/// (glTF 2.0 §3.7.2.2). Each list is empty (the target does not move that attribute) or has one
/// item per vertex. Tangent displacements are `xyz` only: handedness is not morphed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphTarget {
    /// Position displacements.
    pub positions: Vec<Vec3>,
    /// Normal displacements.
    pub normals: Vec<Vec3>,
    /// Tangent displacements (`xyz`).
    pub tangents: Vec<Vec3>,
}

/// An editable skinned mesh, as an importer reads it (one glTF primitive). Every per-vertex list
/// other than `positions` may be empty.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawMesh {
    /// Rest positions in the skin's bind space.
    pub positions: Vec<Vec3>,
    /// Rest normals (empty, or one per vertex).
    pub normals: Vec<Vec3>,
    /// Rest tangents, `xyz` and handedness `w` = ±1 (empty, or one per vertex).
    pub tangents: Vec<Vec4>,
    /// Triangle list, 3 vertex indices per triangle (may be empty; used by centre-of-rotation
    /// skinning's precomputation).
    pub indices: Vec<u32>,
    /// Influences per vertex, `N`: the glTF `JOINTS_n` / `WEIGHTS_n` sets concatenated give
    /// `4 * sets`.
    pub influences_per_vertex: usize,
    /// Joint indices into the skin's joints (the palette), `N` per vertex.
    pub joints: Vec<u32>,
    /// Weights, `N` per vertex; normalised by [`SkinnedMesh::from_raw`]. A mesh with no
    /// influences at all (`N = 0`, `joints` and `weights` empty) is bound to palette joint 0,
    /// e.g. a morphed but unskinned mesh, deformed by [`SkinnedMesh::morph`] or with a palette
    /// of the node's matrix.
    pub weights: Vec<Real>,
    /// Morph targets, applied before skinning.
    pub morph_targets: Vec<MorphTarget>,
}

/// A validated skinned mesh: rest geometry, [`Influences`] and morph targets. Skin it with
/// [`SkinnedMesh::skin`] or [`skin_frames`](super::skin_frames).
#[derive(Clone, Debug, PartialEq)]
pub struct SkinnedMesh {
    pub(super) positions: Vec<Vec3>,
    pub(super) normals: Vec<Vec3>,
    pub(super) tangents: Vec<Vec4>,
    pub(super) triangles: Vec<[u32; 3]>,
    pub(super) influences: Influences,
    pub(super) morphs: Vec<MorphTarget>,
    pub(super) num_joints: usize,
    /// Centres of rotation, one per vertex, or empty.
    pub(super) centers: Vec<Vec3>,
}

fn check_vec3(what: &'static str, v: &[Vec3]) -> Result<()> {
    let rows: &[[Real; 3]] = &v.iter().map(|v| v.to_array()).collect::<Vec<_>>();
    check_finite_rows(what, rows)
}

impl SkinnedMesh {
    /// Validates `raw` for a skin of `num_joints` joints (the palette size).
    ///
    /// # Errors
    /// [`Error::TooFewKeys`] for a mesh without vertices; [`Error::Length`] if `normals`,
    /// `tangents`, a morph target's list, or the influences do not match the vertex count, or
    /// `indices` is not a multiple of 3; [`Error::NonFinite`] for a non-finite coordinate (index =
    /// the vertex); [`Error::InvalidArgument`] for a triangle index `>=` the vertex count; and the
    /// errors of [`Influences::from_fixed`].
    pub fn from_raw(raw: &RawMesh, num_joints: usize) -> Result<(SkinnedMesh, InfluenceReport)> {
        let n = raw.positions.len();
        if n == 0 {
            return Err(Error::TooFewKeys {
                what: "positions",
                needed: 1,
                found: 0,
            });
        }
        check_vec3("positions", &raw.positions)?;
        if !raw.normals.is_empty() {
            check_len("normals", raw.normals.len(), n, false)?;
            check_vec3("normals", &raw.normals)?;
        }
        if !raw.tangents.is_empty() {
            check_len("tangents", raw.tangents.len(), n, false)?;
            let rows: Vec<[Real; 4]> = raw.tangents.iter().map(|t| t.to_array()).collect();
            check_finite_rows("tangents", &rows)?;
        }
        if !raw.indices.len().is_multiple_of(3) {
            return Err(Error::Length {
                what: "indices",
                expected: "a multiple of 3".into(),
                found: raw.indices.len(),
            });
        }
        if let Some(i) = raw.indices.iter().position(|&i| i as usize >= n) {
            return Err(Error::InvalidArgument {
                what: "indices",
                message: format!(
                    "index {i} is {}, but the mesh has {n} vertices",
                    raw.indices[i]
                ),
            });
        }
        for t in &raw.morph_targets {
            for (what, list) in [
                ("morph_targets.positions", &t.positions),
                ("morph_targets.normals", &t.normals),
                ("morph_targets.tangents", &t.tangents),
            ] {
                if !list.is_empty() {
                    check_len(what, list.len(), n, false)?;
                    check_vec3(what, list)?;
                }
            }
        }
        let unskinned =
            raw.influences_per_vertex == 0 && raw.joints.is_empty() && raw.weights.is_empty();
        let (zeros, ones);
        let (width, joints, weights) = if unskinned {
            // Every vertex on palette joint 0.
            (zeros, ones) = (vec![0; n], vec![1.0; n]);
            (1, &zeros[..], &ones[..])
        } else {
            (raw.influences_per_vertex, &raw.joints[..], &raw.weights[..])
        };
        if width == 0 || weights.len() != n * width {
            return Err(Error::Length {
                what: "weights",
                expected: format!(
                    "{} ({n} vertices x influences_per_vertex {width})",
                    n * width
                ),
                found: weights.len(),
            });
        }
        let (influences, report) = Influences::from_fixed(width, joints, weights, num_joints)?;
        let triangles = raw
            .indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        Ok((
            SkinnedMesh {
                positions: raw.positions.clone(),
                normals: raw.normals.clone(),
                tangents: raw.tangents.clone(),
                triangles,
                influences,
                morphs: raw.morph_targets.clone(),
                num_joints,
                centers: Vec::new(),
            },
            report,
        ))
    }

    /// The number of vertices.
    #[must_use]
    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }

    /// The palette size the mesh was built for.
    #[must_use]
    pub fn num_joints(&self) -> usize {
        self.num_joints
    }

    /// The number of morph targets.
    #[must_use]
    pub fn num_morph_targets(&self) -> usize {
        self.morphs.len()
    }

    /// Rest positions.
    #[must_use]
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Rest normals (empty if the mesh has none).
    #[must_use]
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// Rest tangents (empty if the mesh has none).
    #[must_use]
    pub fn tangents(&self) -> &[Vec4] {
        &self.tangents
    }

    /// Triangles (empty if the mesh had no indices).
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The validated influences.
    #[must_use]
    pub fn influences(&self) -> &Influences {
        &self.influences
    }

    /// The morph targets.
    #[must_use]
    pub fn morph_targets(&self) -> &[MorphTarget] {
        &self.morphs
    }
}
