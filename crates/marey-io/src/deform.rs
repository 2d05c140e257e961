//! A scene's meshes, ready for the engine's deformation (`marey::f64::deform`): one
//! [`Surface`] per drawn primitive (node x primitive), placed in world space the way glTF says a
//! renderer draws it.
//!
//! - A **skinned** primitive (its node has a skin and the primitive has joint influences) is
//!   deformed by the skinning matrices `world[joint] * inverse_bind`, which give world space
//!   directly: the node's own transform is ignored (glTF 2.0 §3.7.3.3; see
//!   [`Scene::mesh_transform`]).
//! - Any other primitive is **rigid**: one influence per vertex on a one-matrix palette, the
//!   node's world matrix, so morph targets, normals and tangents go through the same kernels.
//! - Morph weights at a clip time come from the clip's weights track for the node, else the
//!   mesh's default `weights`, else zeros. (A node's own `weights` override is not read.)
//!
//! ```no_run
//! use marey::f64::deform::Method;
//! let scene = marey_io::load("Fox.glb")?;
//! let walk = scene.clip("Walk");
//! for s in scene.surfaces()? {
//!     // Two frames, world space: frame f is positions[f * V..][..V].
//!     let mut positions = vec![marey::f64::Vec3::ZERO; 2 * s.mesh.num_vertices()];
//!     s.deform_times(&scene.skeleton, walk, &[0.5, 1.0], Method::DualQuat, &mut positions, &mut [])?;
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use marey::f64::anim::{local_to_model, Clip, Skeleton, Skin, Transform};
use marey::f64::deform::{skin_frames, CorOptions, Method, MorphTarget, RawMesh, SkinnedMesh};
use marey::f64::{Mat4, Vec3, Vec4};
use marey::{Error as EngineError, Result as EngineResult};

use crate::error::{Error, Result};
use crate::scene::Scene;

/// How a [`Surface`]'s vertices reach world space.
#[derive(Clone, Debug, PartialEq)]
pub enum Placement {
    /// Skinned by this skin (a copy of `Scene::skins[index]`).
    Skinned {
        /// Index into [`Scene::skins`].
        index: usize,
        /// The skin.
        skin: Skin,
    },
    /// Moved rigidly by the world matrix of this runtime joint (the mesh's node).
    Rigid {
        /// The node's runtime joint index.
        joint: usize,
    },
}

/// One drawn primitive: a node's mesh primitive with its engine mesh and placement.
#[derive(Clone, Debug)]
pub struct Surface {
    /// The node that draws it (raw glTF node index).
    pub node: usize,
    /// Index into [`Scene::meshes`].
    pub mesh_index: usize,
    /// The primitive's index in its mesh.
    pub primitive: usize,
    /// Skinned or rigid.
    pub placement: Placement,
    /// The engine's validated mesh (bind-space positions, normals, tangents, influences, morph
    /// targets).
    pub mesh: SkinnedMesh,
    /// Morph weights when no clip animates the node: the mesh's `weights`, or zeros.
    pub default_weights: Vec<f64>,
    /// `mesh` with its centres of rotation, computed on first use of
    /// [`Method::CenterOfRotation`] ([`CorOptions::default`]).
    centered: std::sync::OnceLock<SkinnedMesh>,
}

impl Scene {
    /// Every drawn primitive of the file, in node order then primitive order; primitives without
    /// vertices are left out.
    ///
    /// # Errors
    /// [`Error::Engine`] (naming `/meshes/M/primitives/P`) if the engine refuses a primitive's
    /// data (which a loaded scene's never is, its checks being the same).
    pub fn surfaces(&self) -> Result<Vec<Surface>> {
        let mut out = Vec::new();
        let path = std::path::Path::new("");
        for inst in &self.mesh_instances {
            let Some(mesh) = self.meshes.get(inst.mesh) else {
                continue;
            };
            for (pi, p) in mesh.primitives.iter().enumerate() {
                if p.vertex_count == 0 {
                    continue;
                }
                let skin = self.primitive_skin(inst, pi).map(|i| (i, &self.skins[i]));
                let (placement, width, joints, weights) = match skin {
                    Some((index, skin)) => (
                        Placement::Skinned {
                            index,
                            skin: skin.clone(),
                        },
                        p.influences.per_vertex,
                        p.influences.joints.clone(),
                        p.influences.weights.clone(),
                    ),
                    _ => {
                        let Some(joint) = self.skeleton.from_raw_index(inst.node) else {
                            continue;
                        };
                        let n = p.vertex_count;
                        (Placement::Rigid { joint }, 1, vec![0; n], vec![1.0; n])
                    }
                };
                let v3 = |v: &[[f64; 3]]| v.iter().map(|&a| Vec3::from(a)).collect::<Vec<_>>();
                let raw = RawMesh {
                    positions: v3(&p.positions),
                    normals: v3(&p.normals),
                    tangents: p.tangents.iter().map(|&t| Vec4::from(t)).collect(),
                    indices: p.triangles.iter().flatten().copied().collect(),
                    influences_per_vertex: width,
                    joints,
                    weights,
                    morph_targets: p
                        .targets
                        .iter()
                        .map(|t| MorphTarget {
                            positions: v3(&t.positions),
                            normals: v3(&t.normals),
                            tangents: v3(&t.tangents),
                        })
                        .collect(),
                };
                let palette = match &placement {
                    Placement::Skinned { skin, .. } => skin.joints().len(),
                    Placement::Rigid { .. } => 1,
                };
                let (engine_mesh, _) = SkinnedMesh::from_raw(&raw, palette).map_err(|e| {
                    Error::engine(path, format!("/meshes/{}/primitives/{pi}", inst.mesh), e)
                })?;
                out.push(Surface {
                    node: inst.node,
                    mesh_index: inst.mesh,
                    primitive: pi,
                    placement,
                    mesh: engine_mesh,
                    default_weights: mesh.default_weights(),
                    centered: std::sync::OnceLock::new(),
                });
            }
        }
        Ok(out)
    }
}

impl Surface {
    /// The engine mesh and method that deform the surface with `method`: the mesh with its
    /// centres of rotation for [`Method::CenterOfRotation`] (computed once, on first use, with
    /// [`CorOptions::default`]); a rigid surface is the same under every method and uses
    /// [`Method::Linear`] for it.
    ///
    /// # Errors
    /// The engine's errors computing the centres.
    pub fn mesh_for(&self, method: Method) -> EngineResult<(&SkinnedMesh, Method)> {
        if method != Method::CenterOfRotation {
            return Ok((&self.mesh, method));
        }
        if !self.is_skinned() {
            return Ok((&self.mesh, Method::Linear));
        }
        if let Some(m) = self.centered.get() {
            return Ok((m, method));
        }
        let m = self
            .mesh
            .clone()
            .with_centers_of_rotation(&CorOptions::default())?;
        Ok((self.centered.get_or_init(|| m), method))
    }

    /// The palette size: the skin's joint count, or 1 for a rigid surface.
    #[must_use]
    pub fn palette_size(&self) -> usize {
        self.mesh.num_joints()
    }

    /// Whether the surface is skinned.
    #[must_use]
    pub fn is_skinned(&self) -> bool {
        matches!(self.placement, Placement::Skinned { .. })
    }

    /// One frame's palette from the world matrices `models` of every runtime joint: the skinning
    /// matrices, or the node's world matrix for a rigid surface.
    ///
    /// # Errors
    /// [`marey::Error::Length`] if `out` is not [`palette_size`](Self::palette_size) long or
    /// `models` lacks a joint.
    pub fn matrices(&self, models: &[Mat4], out: &mut [Mat4]) -> EngineResult<()> {
        match &self.placement {
            Placement::Skinned { skin, .. } => skin.skinning_matrices(models, out),
            Placement::Rigid { joint } => {
                let len = (out.len(), models.len());
                match (out, models.get(*joint)) {
                    ([o], Some(m)) => {
                        *o = *m;
                        Ok(())
                    }
                    _ => Err(EngineError::Length {
                        what: if len.0 == 1 { "models" } else { "out" },
                        expected: if len.0 == 1 {
                            format!("more than {joint}")
                        } else {
                            "1".into()
                        },
                        found: if len.0 == 1 { len.1 } else { len.0 },
                    }),
                }
            }
        }
    }

    /// The morph weights at `time` of `clip` (its weights track for this node), else the
    /// default weights, into `out` (one per morph target).
    ///
    /// # Errors
    /// [`marey::Error::Length`] if `out` is not one per target; [`marey::Error::NonFinite`] for a
    /// non-finite time when the clip animates the weights.
    pub fn morph_weights(
        &self,
        clip: Option<&Clip>,
        time: f64,
        out: &mut [f64],
    ) -> EngineResult<()> {
        let k = self.mesh.num_morph_targets();
        if out.len() != k {
            return Err(EngineError::Length {
                what: "morph_weights",
                expected: format!("{k} (one per morph target)"),
                found: out.len(),
            });
        }
        let track = clip.and_then(|c| {
            c.morph_tracks()
                .iter()
                .find(|t| t.node == self.node && t.count() == k)
        });
        match track {
            Some(t) => t.sample(time, out),
            None => {
                out.copy_from_slice(&self.default_weights);
                Ok(())
            }
        }
    }

    /// Deforms the surface at each of `times` in `clip` (`None`: the rest pose, default
    /// weights): frame `f` into `positions[f * V..][..V]` and the same rows of `normals` (empty:
    /// not computed; only for a mesh with normals), world space. Frames are skinned in parallel.
    ///
    /// # Errors
    /// [`marey::Error::NonFinite`] for a non-finite time; the errors of
    /// [`skin_frames`] (output lengths, normals the mesh lacks).
    pub fn deform_times(
        &self,
        skeleton: &Skeleton,
        clip: Option<&Clip>,
        times: &[f64],
        method: Method,
        positions: &mut [Vec3],
        normals: &mut [Vec3],
    ) -> EngineResult<()> {
        let n = skeleton.num_joints();
        let mut pose = skeleton.rest_pose().to_vec();
        let mut models = vec![Mat4::IDENTITY; n];
        let j = self.palette_size();
        let k = self.mesh.num_morph_targets();
        let mut mats = vec![Mat4::IDENTITY; times.len() * j];
        let mut weights = vec![0.0; times.len() * k];
        for (f, &t) in times.iter().enumerate() {
            if let Some(c) = clip {
                c.sample(t, skeleton.rest_pose(), &mut pose)?;
            } else if !t.is_finite() {
                return Err(EngineError::NonFinite {
                    what: "times",
                    index: f,
                    value: t,
                });
            }
            if clip.is_some() || f == 0 {
                local_to_model(skeleton, &pose, Mat4::IDENTITY, &mut models)?;
                self.matrices(&models, &mut mats[f * j..][..j])?;
            } else {
                // Without a clip every frame is the rest pose: the first frame's palette.
                mats.copy_within(..j, f * j);
            }
            self.morph_weights(clip, t, &mut weights[f * k..][..k])?;
        }
        let (mesh, method) = self.mesh_for(method)?;
        skin_frames(mesh, method, &mats, &weights, positions, normals, &mut [])
    }

    /// As [`deform_times`](Self::deform_times) for given local poses: `poses` holds `F` frames of
    /// one [`Transform`] per runtime joint, `morph_weights` is empty (the default weights) or `F`
    /// rows of one weight per target.
    ///
    /// # Errors
    /// [`marey::Error::Length`] if `poses` is not whole frames or `morph_weights` not `F` rows;
    /// the errors of [`local_to_model`] and [`skin_frames`].
    pub fn deform_poses(
        &self,
        skeleton: &Skeleton,
        poses: &[Transform],
        morph_weights: &[f64],
        method: Method,
        positions: &mut [Vec3],
        normals: &mut [Vec3],
    ) -> EngineResult<()> {
        let n = skeleton.num_joints();
        if n == 0 || !poses.len().is_multiple_of(n) {
            return Err(EngineError::Length {
                what: "poses",
                expected: format!("a multiple of the joint count {n}"),
                found: poses.len(),
            });
        }
        let frames = poses.len() / n;
        let j = self.palette_size();
        let k = self.mesh.num_morph_targets();
        let mut models = vec![Mat4::IDENTITY; n];
        let mut mats = vec![Mat4::IDENTITY; frames * j];
        for (f, pose) in poses.chunks_exact(n).enumerate() {
            local_to_model(skeleton, pose, Mat4::IDENTITY, &mut models)?;
            self.matrices(&models, &mut mats[f * j..][..j])?;
        }
        let weights = if morph_weights.is_empty() {
            self.default_weights.repeat(frames)
        } else {
            if morph_weights.len() != frames * k {
                return Err(EngineError::Length {
                    what: "morph_weights",
                    expected: format!("{} ({frames} frames x {k} targets)", frames * k),
                    found: morph_weights.len(),
                });
            }
            morph_weights.to_vec()
        };
        let (mesh, method) = self.mesh_for(method)?;
        skin_frames(mesh, method, &mats, &weights, positions, normals, &mut [])
    }
}

/// The skinning methods by the names the command line and Python take (`"lbs"`, `"dqs"`,
/// `"cor"`), in that order.
pub const METHOD_NAMES: [&str; 3] = ["lbs", "dqs", "cor"];

/// The [`Method`] named `name` (one of [`METHOD_NAMES`], any case), or a message saying what
/// is possible.
///
/// # Errors
/// A one-line message for an unknown name, or for a method this build of the engine lacks.
pub fn method_from_name(name: &str) -> std::result::Result<Method, String> {
    match name.to_ascii_lowercase().as_str() {
        "lbs" | "linear" => Ok(Method::Linear),
        "dqs" | "dualquat" => Ok(Method::DualQuat),
        "cor" | "centerofrotation" => Ok(Method::CenterOfRotation),
        _ => Err(format!(
            "unknown method {name:?}: expected one of {}",
            METHOD_NAMES.join(", ")
        )),
    }
}
