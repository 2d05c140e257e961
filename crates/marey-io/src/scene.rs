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

    /// Which runtime joints some skin uses (`mask[j]` for runtime joint `j`).
    #[must_use]
    pub fn skin_joint_mask(&self) -> Vec<bool> {
        skin_joint_mask(&self.skeleton, &self.skins)
    }

    /// The runtime joint of a node given by name or as `#N` (raw node index N), by the rule of
    /// [`find_joint`]: a name that several nodes have picks the skin joint among them when
    /// exactly one is.
    ///
    /// # Errors
    /// As [`find_joint`].
    pub fn find_joint(&self, name_or_index: &str) -> Result<usize, FindJointError> {
        find_joint(&self.skeleton, &self.skin_joint_mask(), name_or_index)
    }

    /// Every non-empty name that more than one node has, with those nodes (raw indices,
    /// ascending), in the order of their first node.
    #[must_use]
    pub fn repeated_names(&self) -> Vec<(String, Vec<usize>)> {
        let sk = &self.skeleton;
        let mut by_name: Vec<(String, Vec<usize>)> = Vec::new();
        for raw in 0..sk.num_joints() {
            let Some(name) = sk.from_raw_index(raw).and_then(|j| sk.name(j)) else {
                continue;
            };
            if name.is_empty() {
                continue;
            }
            match by_name.iter_mut().find(|(n, _)| n == name) {
                Some((_, nodes)) => nodes.push(raw),
                None => by_name.push((name.to_string(), vec![raw])),
            }
        }
        by_name.retain(|(_, nodes)| nodes.len() > 1);
        by_name
    }
}

/// Which runtime joints of `skeleton` some of `skins` uses (`mask[j]` for runtime joint `j`).
#[must_use]
pub fn skin_joint_mask(skeleton: &Skeleton, skins: &[Skin]) -> Vec<bool> {
    let mut mask = vec![false; skeleton.num_joints()];
    for &j in skins.iter().flat_map(Skin::joints) {
        if let Some(m) = mask.get_mut(j) {
            *m = true;
        }
    }
    mask
}

/// Why [`find_joint`] names no single node. Its text is one line, without the file (the caller
/// knows it): what was asked and what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FindJointError {
    /// `#N` with N not below the number of nodes.
    OutOfRange {
        /// What was asked (`#N`).
        query: String,
        /// The number of nodes.
        nodes: usize,
    },
    /// No node has this name.
    NotFound {
        /// The name asked for.
        name: String,
        /// The number of nodes.
        nodes: usize,
    },
    /// Several nodes have this name and not exactly one of them is a skin joint.
    Ambiguous {
        /// The name asked for.
        name: String,
        /// The nodes with that name (raw indices, ascending).
        candidates: Vec<usize>,
    },
}

impl std::fmt::Display for FindJointError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FindJointError::OutOfRange { query: name, nodes }
            | FindJointError::NotFound { name, nodes } => {
                write!(f, "no node {name:?}: give a name or #N with N < {nodes}")
            }
            FindJointError::Ambiguous { name, candidates } => {
                let mut list: Vec<String> = candidates.iter().map(|c| format!("#{c}")).collect();
                let last = list.pop().unwrap_or_default();
                write!(
                    f,
                    "ambiguous name {name:?}, candidates {} and {last}: give one as #N",
                    list.join(", ")
                )
            }
        }
    }
}

impl std::error::Error for FindJointError {}

/// The runtime joint of a node of `skeleton` given by name or as `#N` (raw node index N).
/// `skin_joints[j]` says whether runtime joint `j` is a skin joint ([`skin_joint_mask`]).
///
/// The rule, the one the command line and Python follow:
/// 1. `#N` (digits after `#`) is raw node N;
/// 2. a name that one node has is that node;
/// 3. a name that several nodes have (a glTF file may give a joint and the mesh node it moves
///    the same name, as robot.glb does) is the skin joint among them, when exactly one is.
///
/// # Errors
/// [`FindJointError::OutOfRange`] for `#N` past the last node, [`FindJointError::NotFound`]
/// for a name no node has, [`FindJointError::Ambiguous`] when rule 3 finds none or several.
pub fn find_joint(
    skeleton: &Skeleton,
    skin_joints: &[bool],
    name_or_index: &str,
) -> Result<usize, FindJointError> {
    let nodes = skeleton.num_joints();
    if let Some(n) = name_or_index.strip_prefix('#') {
        if !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) {
            return n
                .parse::<usize>()
                .ok()
                .and_then(|raw| skeleton.from_raw_index(raw))
                .ok_or_else(|| FindJointError::OutOfRange {
                    query: name_or_index.to_string(),
                    nodes,
                });
        }
    }
    let mut candidates: Vec<usize> = (0..nodes)
        .filter(|&j| skeleton.name(j) == Some(name_or_index))
        .collect();
    match candidates.len() {
        0 => Err(FindJointError::NotFound {
            name: name_or_index.to_string(),
            nodes,
        }),
        1 => Ok(candidates[0]),
        _ => {
            let mut joints = candidates
                .iter()
                .filter(|&&j| skin_joints.get(j).copied().unwrap_or(false));
            if let (Some(&j), None) = (joints.next(), joints.next()) {
                return Ok(j);
            }
            for c in &mut candidates {
                *c = skeleton.raw_index(*c);
            }
            candidates.sort_unstable();
            Err(FindJointError::Ambiguous {
                name: name_or_index.to_string(),
                candidates,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use marey::f64::anim::{RawJoint, RawSkeleton};

    /// Raw (file) order, with the depth-first runtime order it gives:
    ///
    /// ```text
    ///   #2 root            runtime 0
    ///   ├── #1 arm  (joint) runtime 1
    ///   └── #0 arm  (mesh)  runtime 2
    ///   #3 x               runtime 3
    ///   #4 x               runtime 4
    /// ```
    fn skeleton() -> Skeleton {
        let raw = RawSkeleton {
            joints: vec![
                RawJoint::new("arm"),
                RawJoint::new("arm"),
                RawJoint::new("root").with_children(vec![1, 0]),
                RawJoint::new("x"),
                RawJoint::new("x"),
            ],
        };
        Skeleton::from_raw(&raw).unwrap().0
    }

    #[test]
    fn find_joint_prefers_the_one_skin_joint_else_names_every_candidate() {
        let sk = skeleton();
        let rt = |raw: usize| sk.from_raw_index(raw).unwrap();
        let mut mask = vec![false; 5];
        mask[rt(1)] = true;
        let find = |q: &str, mask: &[bool]| find_joint(&sk, mask, q);

        assert_eq!(find("#0", &mask), Ok(rt(0)), "#N is the node, joint or not");
        assert_eq!(find("root", &mask), Ok(rt(2)), "a unique name");
        assert_eq!(find("arm", &mask), Ok(rt(1)), "the one skin joint wins");

        // Both "arm" nodes joints: no rule picks one.
        let both: Vec<bool> = (0..5).map(|j| j == rt(0) || j == rt(1)).collect();
        let e = find("arm", &both).unwrap_err();
        assert_eq!(
            e,
            FindJointError::Ambiguous {
                name: "arm".into(),
                candidates: vec![0, 1]
            }
        );
        assert_eq!(
            e.to_string(),
            "ambiguous name \"arm\", candidates #0 and #1: give one as #N"
        );
        // Neither "x" a joint; candidates in file order.
        let e = find("x", &mask).unwrap_err();
        assert_eq!(
            e.to_string(),
            "ambiguous name \"x\", candidates #3 and #4: give one as #N"
        );

        let e = find("nope", &mask).unwrap_err();
        assert_eq!(
            e.to_string(),
            "no node \"nope\": give a name or #N with N < 5"
        );
        let e = find("#5", &mask).unwrap_err();
        assert!(matches!(e, FindJointError::OutOfRange { nodes: 5, .. }));
        assert_eq!(
            e.to_string(),
            "no node \"#5\": give a name or #N with N < 5"
        );
        let e = find("#99999999999999999999999", &mask).unwrap_err();
        assert!(matches!(e, FindJointError::OutOfRange { .. }), "{e}");
        // `#` without digits is a name.
        assert!(matches!(
            find("#", &mask),
            Err(FindJointError::NotFound { .. })
        ));
    }

    #[test]
    fn three_candidates_are_listed_with_commas() {
        let raw = RawSkeleton {
            joints: vec![RawJoint::new("a"), RawJoint::new("a"), RawJoint::new("a")],
        };
        let sk = Skeleton::from_raw(&raw).unwrap().0;
        let e = find_joint(&sk, &[false; 3], "a").unwrap_err();
        assert_eq!(
            e.to_string(),
            "ambiguous name \"a\", candidates #0, #1 and #2: give one as #N"
        );
    }
}
