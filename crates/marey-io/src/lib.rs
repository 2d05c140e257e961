//! # marey-io
//!
//! Animation files in and out for [marey]: BVH motion capture (a hand-written reader and
//! writer, [`bvh`]) and glTF 2.0 (via the `gltf` crate's document model, [`gltf`]), both
//! imported into one [`Scene`] of engine types (`marey::f64::anim`: a skeleton over every node,
//! clips by name and index, skins) with the warnings found, and glTF meshes ([`mesh`]: positions,
//! normals, tangents, triangles, every joint-influence set, morph targets) ready for the engine's
//! skinning as [`Surface`]s ([`deform`]). [`demo::walker`] builds a walking character in code, a
//! [`Scene`] like any loaded one.
//!
//! ```no_run
//! let scene = marey_io::load("Fox.glb")?;
//! let walk = scene.clip("Walk").expect("a clip named Walk");
//! println!("{} joints, {:.2} s", scene.skeleton.num_joints(), walk.duration());
//! marey_io::save("fox.bvh", &scene, &marey_io::SaveOptions { clip: 1, ..Default::default() })?;
//! # Ok::<(), marey_io::Error>(())
//! ```
//!
//! All computation is in `f64` (`marey::f64`). Every error is an [`Error`] naming the file, the
//! line or JSON pointer, what was found and what was expected; no input makes marey-io panic.
//! Every write is atomic: a temporary file in the destination's directory, renamed when complete.
//!
//! ## The two rules chosen where tools disagree
//!
//! - **BVH position channels** replace the OFFSET on their axis by default
//!   ([`PositionMode::Replace`], as bvh-toolbox and bvhio); [`PositionMode::Add`] gives
//!   three.js's OFFSET + channel. See [`bvh`].
//! - **Non-unit keyframe quaternions** in glTF are normalised on import (as scipy does; three.js
//!   uses them as stored) and reported in [`Scene::warnings`].

#![deny(missing_docs)]

mod atomic;
mod base64;
pub mod bvh;
pub mod convert;
pub mod deform;
pub mod demo;
pub mod error;
pub mod gltf;
pub mod mesh;
pub mod scene;

use std::path::Path;

pub use atomic::write_atomic;
pub use bvh::{Bvh, BvhJoint, BvhJointSpec, BvhLayout, Channel, PositionChannels, PositionMode};
pub use convert::{
    bvh_from_scene, convert, frame_times, load_bvh, resample, same_file, save, scene_from_bvh,
    SaveOptions,
};
pub use deform::{method_from_name, Placement, Surface, METHOD_NAMES};
pub use error::{Error, Result};
pub use gltf::{
    load_gltf, load_gltf_bytes, save_deformed, save_gltf, GltfDocument, GltfWriteOptions,
    PosedPrimitive,
};
pub use mesh::{Influences, Mesh, MorphTarget, Primitive, Topology, WEIGHT_SUM_TOLERANCE};
pub use scene::{MeshInstance, Scene, SceneRoots, Source};

/// Reads any supported file into a [`Scene`]: `.bvh` by extension (position channels read with
/// [`PositionMode::Replace`]), anything else as glTF (`.gltf` or `.glb`, told apart by content).
///
/// # Errors
/// As [`load_bvh`] and [`load_gltf`].
pub fn load(path: impl AsRef<Path>) -> Result<Scene> {
    let path = path.as_ref();
    let is_bvh = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("bvh"));
    if is_bvh {
        load_bvh(path, PositionMode::Replace)
    } else {
        load_gltf(path)
    }
}
