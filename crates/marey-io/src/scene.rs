//! [`Scene`]: what an imported file holds, in marey's engine types.

use marey::f64::anim::{Clip, Skeleton, Skin};
use marey::f64::Mat4;

pub use crate::mesh::{Influences, Mesh, MorphTarget, Primitive, Topology};

/// Where a [`Scene`] came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// A glTF 2.0 file (`.gltf` or `.glb`).
    Gltf,
    /// A BVH file, with its frame time in seconds.
    Bvh {
        /// Seconds per frame.
        frame_time: f64,
    },
}

/// One glTF scene: a name and its root nodes (raw node indices).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneRoots {
    /// The scene's name (may be empty).
    pub name: String,
    /// Root nodes, as glTF node indices.
    pub nodes: Vec<usize>,
}

/// A node that draws a mesh, maybe skinned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshInstance {
    /// The node (raw glTF node index).
    pub node: usize,
    /// Index into [`Scene::meshes`].
    pub mesh: usize,
    /// Index into [`Scene::skins`], if the node is skinned.
    pub skin: Option<usize>,
}

/// An imported file in engine types.
///
/// - `skeleton` holds **every node** of a glTF file (joints or not) or every joint of a BVH file
///   (End Sites included). Its raw order is the file's order (glTF node index, BVH joint order);
///   [`Skeleton::from_raw_index`] and [`Skeleton::raw_index`] map to and from the runtime
///   (depth-first) order.
/// - `clips` in file order (glTF animation index; a BVH file gives one clip named after the file).
/// - `skins` in file order, over the same skeleton.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The skeleton over all nodes.
    pub skeleton: Skeleton,
    /// The clips, by file index.
    pub clips: Vec<Clip>,
    /// The skins, by file index.
    pub skins: Vec<Skin>,
    /// The meshes, by file index (empty for BVH).
    pub meshes: Vec<Mesh>,
    /// Nodes that draw meshes.
    pub mesh_instances: Vec<MeshInstance>,
    /// The file's scenes (glTF); when the file has none, one unnamed scene with every root node.
    /// BVH: one scene with the roots.
    pub scenes: Vec<SceneRoots>,
    /// The index in `scenes` of the default scene (glTF `scene`, else 0).
    pub default_scene: usize,
    /// Everything accepted but repaired or ignored, each naming the file and where.
    pub warnings: Vec<String>,
    /// The format it came from.
    pub source: Source,
    /// The glTF document as read (its JSON and binary data), when the scene came from a glTF
    /// file: [`save`](crate::save) to glTF writes it back with only the animations (and any
    /// changed rest poses) replaced, so meshes, materials, textures, skins and extras are kept.
    pub document: Option<std::sync::Arc<crate::gltf::GltfDocument>>,
}

impl Scene {
    /// The first clip with this name.
    #[must_use]
    pub fn clip(&self, name: &str) -> Option<&Clip> {
        self.clips.iter().find(|c| c.name() == name)
    }

    /// The index of the first clip with this name.
    #[must_use]
    pub fn clip_index(&self, name: &str) -> Option<usize> {
        self.clips.iter().position(|c| c.name() == name)
    }

    /// A clip by name or by index written as a number (`"2"`): names win when both match.
    #[must_use]
    pub fn find_clip(&self, name_or_index: &str) -> Option<usize> {
        self.clip_index(name_or_index).or_else(|| {
            name_or_index
                .parse::<usize>()
                .ok()
                .filter(|&i| i < self.clips.len())
        })
    }

    /// The skin (index into [`Scene::skins`]) that deforms primitive `primitive` of `instance`:
    /// the node's skin when the primitive has joint influences (`JOINTS_0`/`WEIGHTS_0`), else
    /// none, and the primitive is moved rigidly by its node (a skinned node whose mesh has no
    /// influences is reported by the loader). The one rule [`Scene::mesh_transform`] and
    /// [`Scene::surfaces`] follow.
    #[must_use]
    pub fn primitive_skin(&self, instance: &MeshInstance, primitive: usize) -> Option<usize> {
        let p = self.meshes.get(instance.mesh)?.primitives.get(primitive)?;
        instance
            .skin
            .filter(|&s| s < self.skins.len() && p.is_skinned())
    }

    /// The matrix that takes the vertices of primitive `primitive` of `instance` (after
    /// skinning, for a skinned one) to world space, given the world matrices `models` of every
    /// runtime joint (as [`local_to_model`](marey::f64::anim::local_to_model) gives them, in
    /// runtime order).
    ///
    /// This is where the glTF rule lives that **a skinned mesh ignores its node's transform**
    /// (glTF 2.0 §3.7.3.3: "only the joint transforms are applied to the skinned mesh; the
    /// transform of the skinned mesh node MUST be ignored"): for a primitive that
    /// [`Scene::primitive_skin`] skins it is the identity, since skinning matrices
    /// `models[joint] * inverse_bind` already give world space; otherwise it is the node's world
    /// matrix. `None` when `models` lacks the node.
    #[must_use]
    pub fn mesh_transform(
        &self,
        instance: &MeshInstance,
        primitive: usize,
        models: &[Mat4],
    ) -> Option<Mat4> {
        if self.primitive_skin(instance, primitive).is_some() {
            return Some(Mat4::IDENTITY);
        }
        let j = self.skeleton.from_raw_index(instance.node)?;
        models.get(j).copied()
    }

    /// The runtime joint of a node given by name or as `#N` (raw node index N).
    #[must_use]
    pub fn find_joint(&self, name_or_index: &str) -> Option<usize> {
        if let Some(n) = name_or_index.strip_prefix('#') {
            if let Ok(raw) = n.parse::<usize>() {
                return self.skeleton.from_raw_index(raw);
            }
        }
        self.skeleton.find(name_or_index)
    }
}
