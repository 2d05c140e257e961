//! Surface deformation: linear blend, dual quaternion and centre-of-rotation skinning, and morph
//! targets, over the skinning matrices of [`Skin::skinning_matrices`](super::anim::Skin::skinning_matrices).
//!
//! ## Two tiers
//!
//! An importer fills a [`RawMesh`]: rest positions, optional normals, tangents (`xyz` and the
//! handedness `w`, glTF's `TANGENT`), triangle indices, any number of influences per vertex (a
//! fixed width `N`, the concatenation of glTF's `JOINTS_n` / `WEIGHTS_n` sets), and morph
//! targets. [`SkinnedMesh::from_raw`] validates it once against the palette size (the skin's joint
//! count), normalises the weights (reporting those that did not sum to one in an
//! [`InfluenceReport`]), sorts each vertex's influences by decreasing weight and stores them in
//! [`Influences`]: `u16` joint indices and `Real` weights, `width` per vertex, 4 when no vertex has
//! more than four non-zero weights (the fast path), zero-padded.
//!
//! ## Jobs
//!
//! Per frame, [`Palette::update`] turns the skinning matrices into what the chosen [`Method`]
//! needs (matrices; dual quaternions; rotations), then [`SkinnedMesh::skin`] writes positions,
//! normals and tangents into caller-owned slices, applying morph targets first (glTF 2.0 §3.7.2.2:
//! morphing happens in the mesh's bind space, before skinning). [`skin_frames`] does many frames
//! at once, in parallel across frames (feature `parallel`).
//!
//! | [`Method`] | positions | normals | tangents |
//! |---|---|---|---|
//! | `Linear` | `M v`, `M = Σ wᵢ Mᵢ` | adjugate of `M`'s 3 x 3 part, normalised | `M`'s 3 x 3 part, normalised, `w` kept |
//! | `CenterOfRotation` | `R(q) S (v - c) + M c`: `q` the blended rotations, `c` the vertex's centre | `R(q) cof(S) n` | `R(q) S t` |
//! | `DualQuat` | `q (S v)`: `q` the blended rigid parts, `S` the blended stretch | `q (cof(S) n)` | `q (S t)` |
//!
//! ```
//! use marey::f64::deform::*;
//! use marey::f64::{Mat4, Vec3};
//! // Two vertices, two joints; the second vertex is shared half and half.
//! let raw = RawMesh {
//!     positions: vec![Vec3::X, Vec3::Y],
//!     influences_per_vertex: 2,
//!     joints: vec![0, 1, 0, 1],
//!     weights: vec![1.0, 0.0, 0.5, 0.5],
//!     ..RawMesh::default()
//! };
//! let (mesh, report) = SkinnedMesh::from_raw(&raw, 2).unwrap();
//! assert_eq!(report.renormalised, 0);
//! let matrices = [Mat4::IDENTITY, Mat4::from_translation(Vec3::Z)];
//! let palette = Palette::from_matrices(Method::Linear, &matrices).unwrap();
//! let mut out = vec![Vec3::ZERO; 2];
//! mesh.skin(&palette, &[], &mut out, &mut [], &mut []).unwrap();
//! assert_eq!(out, vec![Vec3::X, Vec3::new(0.0, 1.0, 0.5)]);
//! ```

pub mod batch;
pub mod centers;
pub mod cor;
pub mod dqs;
pub mod dual_quat;
pub mod influences;
mod job;
mod kernel;
mod lanes;
mod lbs;
pub mod mesh;
pub mod morph;
pub mod palette;
mod polar;

pub use batch::skin_frames;
pub use centers::CorOptions;
pub use dual_quat::DualQuat;
pub use influences::{InfluenceReport, Influences, WEIGHT_TOLERANCE};
pub use mesh::{MorphTarget, RawMesh, SkinnedMesh};
pub use palette::{Method, Palette};
