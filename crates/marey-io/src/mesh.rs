//! Meshes as a file holds them: vertex attributes decoded to `f64`, triangles, every set of joint
//! influences, morph targets.
//!
//! What [`load_gltf`](crate::load_gltf) guarantees about a [`Primitive`] (anything else is an
//! [`Error::Gltf`](crate::Error::Gltf) naming the JSON pointer):
//!
//! - every non-empty attribute has [`Primitive::vertex_count`] items, all finite;
//! - [`Primitive::triangles`] index vertices below `vertex_count`;
//! - [`Primitive::influences`] holds every `JOINTS_n`/`WEIGHTS_n` set, weights non-negative and
//!   **normalised to sum 1** over all sets (a vertex whose weights sum to 0 gets weight 1 on its
//!   first joint, as three.js does); vertices whose stored sum was off are counted in one
//!   warning per primitive ([`WEIGHT_SUM_TOLERANCE`]);
//! - each joint with a non-zero weight is below the joint count of every skin the mesh is drawn
//!   with; each morph target's arrays are empty or `vertex_count` long, and every primitive of a
//!   mesh has the same number of targets, [`Mesh::weights`] one per target or empty.
//!
//! The skinned mesh node's own transform is **not** part of any of this: glTF 2.0 (§3.7.3.3,
//! "Skins") says a skinned mesh is placed by its joints alone, and the node's transform is
//! ignored. [`Scene::primitive_skin`](crate::Scene::primitive_skin) tells which rule applies to a
//! primitive; [`Scene::mesh_transform`](crate::Scene::mesh_transform) states it in code.

/// How a primitive's vertices were assembled in the file (`mode`, glTF §3.7.2.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Topology {
    /// `TRIANGLES` (4, the default).
    #[default]
    Triangles,
    /// `TRIANGLE_STRIP` (5): converted to [`Primitive::triangles`].
    TriangleStrip,
    /// `TRIANGLE_FAN` (6): converted to [`Primitive::triangles`].
    TriangleFan,
    /// `POINTS` (0): no triangles.
    Points,
    /// `LINES` (1): no triangles.
    Lines,
    /// `LINE_LOOP` (2): no triangles.
    LineLoop,
    /// `LINE_STRIP` (3): no triangles.
    LineStrip,
}

impl Topology {
    /// Whether the primitive is drawn as triangles (and so has [`Primitive::triangles`]).
    #[must_use]
    pub fn is_triangles(self) -> bool {
        matches!(
            self,
            Topology::Triangles | Topology::TriangleStrip | Topology::TriangleFan
        )
    }

    /// glTF's name for the mode (`"TRIANGLES"`, ...).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Topology::Triangles => "TRIANGLES",
            Topology::TriangleStrip => "TRIANGLE_STRIP",
            Topology::TriangleFan => "TRIANGLE_FAN",
            Topology::Points => "POINTS",
            Topology::Lines => "LINES",
            Topology::LineLoop => "LINE_LOOP",
            Topology::LineStrip => "LINE_STRIP",
        }
    }
}

/// Vertices whose stored weights sum further than this from 1 are reported (after being
/// normalised, as every vertex is). It admits the rounding of weights stored as `UNSIGNED_BYTE`
/// (4 x 0.5 / 255 = 0.0078) but not CesiumMan's 210 or the older RiggedFigure's 31 vertices.
pub const WEIGHT_SUM_TOLERANCE: f64 = 1e-2;

/// Every joint influence of each vertex: all `JOINTS_n`/`WEIGHTS_n` sets side by side, so that
/// vertex `v` has joints `joints[v * per_vertex..][..per_vertex]` with the weights at the same
/// places. Set `n` occupies slots `4n..4n + 4`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Influences {
    /// Influences per vertex: 4 times the number of sets (0 when the primitive has none).
    pub per_vertex: usize,
    /// Indices into the skin's joint list (`Skin::joints`), `vertex_count * per_vertex` of them.
    pub joints: Vec<u32>,
    /// Weights, non-negative, summing to 1 per vertex; `vertex_count * per_vertex`.
    pub weights: Vec<f64>,
}

impl Influences {
    /// The number of `JOINTS_n`/`WEIGHTS_n` sets.
    #[must_use]
    pub fn sets(&self) -> usize {
        self.per_vertex / 4
    }

    /// Vertex `v`'s joints and weights (empty slices past the end).
    #[must_use]
    pub fn vertex(&self, v: usize) -> (&[u32], &[f64]) {
        let k = self.per_vertex;
        let r = v.saturating_mul(k)..v.saturating_mul(k).saturating_add(k);
        (
            self.joints.get(r.clone()).unwrap_or(&[]),
            self.weights.get(r).unwrap_or(&[]),
        )
    }
}

/// One morph target of a primitive: displacements added to the base attributes, each scaled by
/// the target's weight (glTF §3.7.2.2). An absent attribute is an empty array (no displacement).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphTarget {
    /// The target's name, from `mesh.extras.targetNames` (the common convention), else empty.
    pub name: String,
    /// `POSITION` displacements, model units.
    pub positions: Vec<[f64; 3]>,
    /// `NORMAL` displacements.
    pub normals: Vec<[f64; 3]>,
    /// `TANGENT` displacements (xyz; the handedness `w` is not morphed).
    pub tangents: Vec<[f64; 3]>,
}

/// One primitive of a mesh, decoded to `f64`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Primitive {
    /// Number of vertices (the attributes' common count).
    pub vertex_count: usize,
    /// `POSITION`, model units; empty if absent.
    pub positions: Vec<[f64; 3]>,
    /// `NORMAL`, as stored (unit length in a valid file); empty if absent.
    pub normals: Vec<[f64; 3]>,
    /// `TANGENT`: xyz and the bitangent's sign `w` (+1 or -1); empty if absent.
    pub tangents: Vec<[f64; 4]>,
    /// The file's `mode`.
    pub topology: Topology,
    /// Triangles as vertex indices, counter-clockwise front faces: from the `indices` accessor,
    /// or `0, 1, 2, ...` without one; strips and fans converted as §3.7.2.1 gives them. Empty
    /// for points and lines.
    pub triangles: Vec<[u32; 3]>,
    /// `JOINTS_0` as stored: indices into the skin's joint list; empty if absent. Every set is
    /// in [`Primitive::influences`].
    pub joints: Vec<[u32; 4]>,
    /// `WEIGHTS_0` as stored (normalized integers decoded per the spec), **not** renormalised;
    /// the normalised weights of every set are in [`Primitive::influences`].
    pub weights: Vec<[f64; 4]>,
    /// Every `JOINTS_n`/`WEIGHTS_n` set, weights normalised.
    pub influences: Influences,
    /// Number of morph targets (`targets.len()`).
    pub morph_targets: usize,
    /// The morph targets, in file order.
    pub targets: Vec<MorphTarget>,
}

impl Primitive {
    /// Whether the primitive has joint influences (it can be skinned).
    #[must_use]
    pub fn is_skinned(&self) -> bool {
        self.influences.per_vertex > 0
    }
}

/// A glTF mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// The mesh's name (may be empty).
    pub name: String,
    /// Its primitives.
    pub primitives: Vec<Primitive>,
    /// Default morph weights (`mesh.weights`), one per target; empty if absent (all zero).
    pub weights: Vec<f64>,
    /// Target names from `mesh.extras.targetNames`, one per target; empty if absent.
    pub target_names: Vec<String>,
}

impl Mesh {
    /// The number of morph targets (the same in every primitive).
    #[must_use]
    pub fn num_targets(&self) -> usize {
        self.primitives.first().map_or(0, |p| p.morph_targets)
    }

    /// The default weights, one per target (`mesh.weights`, or zeros).
    #[must_use]
    pub fn default_weights(&self) -> Vec<f64> {
        let n = self.num_targets();
        if self.weights.len() == n {
            self.weights.clone()
        } else {
            vec![0.0; n]
        }
    }
}
