//! glTF 2.0 in and out.
//!
//! # Reading
//!
//! [`load_gltf`] reads `.gltf` (with data URIs or external buffers) and `.glb` files. The JSON
//! model and its index validation come from the `gltf` crate; buffers, accessors and everything
//! after are marey-io's, with every offset checked (no input panics):
//!
//! - every node becomes a joint of one [`Skeleton`](marey::f64::anim::Skeleton) (raw index = glTF
//!   node index), joints or not, in every scene or none; nodes given by `matrix` are decomposed
//!   into translation, rotation and scale (a warning when the matrix has shear);
//! - every skin becomes a [`Skin`](marey::f64::anim::Skin) with its inverse bind matrices;
//! - every animation becomes a [`Clip`](marey::f64::anim::Clip) (its name, or `"animation_N"` as three.js names unnamed ones), node
//!   animation with or without skins, T/R/S and morph weights, STEP/LINEAR/CUBICSPLINE;
//! - accessors of every component type are decoded, normalized integers as the spec says
//!   (`max(c / 127, -1)`, `c / 255`, `max(c / 32767, -1)`, `c / 65535`), sparse accessors applied;
//! - images are never opened, so a missing image never blocks an import; a buffer is only
//!   loaded when an accessor needs it;
//! - **non-unit rotation keys** (SimpleSkin's have norm 1.000232) are normalised, as scipy does
//!   (three.js uses them unnormalised; skinned vertices then differ by about 6e-5), and reported
//!   in [`Scene::warnings`](crate::Scene::warnings) when their norm is off by more than
//!   [`UNIT_TOLERANCE`](marey::f64::anim::UNIT_TOLERANCE);
//! - channels that cannot be used (no keys, weights on a node without morph targets, an
//!   extension's target path) are skipped with a warning.
//!
//! Errors name the file and the JSON pointer (`/animations/0/samplers/2/input`).
//!
//! # Writing
//!
//! [`save_gltf`] writes a skeleton, its clips and skins as `.glb` (one binary chunk) or `.gltf`
//! (JSON plus a `.bin` beside it, or everything in a data URI), atomically, in a form the Khronos
//! glTF-Validator accepts without errors. A scene read from glTF keeps its [`GltfDocument`], and
//! [`crate::save`] writes that back with only the animations replaced, so that meshes,
//! materials, textures, skins and extras survive a conversion; [`save_deformed`] writes the
//! same document's meshes posed (one frame or a sequence).

mod accessor;
mod document;
mod mesh;
mod read;
mod write;

use std::path::Path;

use crate::error::Result;
use crate::scene::Scene;

pub(crate) use document::{deformed, rebuild, Rebuilt};
pub use document::{GltfDocument, PosedPrimitive};
pub(crate) use write::write_document;
pub use write::{save_gltf, to_glb, GltfWriteOptions};

/// Reads a glTF 2.0 file (`.gltf` or `.glb`, told apart by content) into a [`Scene`].
///
/// # Errors
/// [`Error::Io`](crate::Error::Io) if it cannot be read; [`Error::Gltf`](crate::Error::Gltf) with
/// a JSON pointer for a malformed document (bad JSON, out-of-range index, accessor past its
/// buffer, wrong accessor type for an animation path, too few or non-increasing key times, ...);
/// [`Error::Engine`](crate::Error::Engine) when the engine's builders refuse the data (a node
/// with two parents, a cycle, a joint listed twice in a skin).
pub fn load_gltf(path: impl AsRef<Path>) -> Result<Scene> {
    read::load(path.as_ref())
}

/// As [`load_gltf`], from the file's bytes; `path` locates external buffers and names the file
/// in messages.
///
/// # Errors
/// As [`load_gltf`].
pub fn load_gltf_bytes(bytes: &[u8], path: impl AsRef<Path>) -> Result<Scene> {
    read::load_bytes(bytes, path.as_ref())
}

/// Writes the drawn meshes of `scene` posed, one frame or several, to `path` (`.glb` or
/// `.gltf`), from the glTF document the scene was read from, so that every attribute (UVs,
/// colours), the indices, materials and textures are kept (see [`PosedPrimitive`]: one mesh per
/// drawing node and frame, in world space; several frames play as a STEP animation of the
/// frames' visibility). Returns the warnings (what was left out: skins, morph targets, tangents).
///
/// # Errors
/// [`Error::Unsupported`](crate::Error::Unsupported) when the scene has no glTF document, for a
/// primitive posed with another vertex count, non-finite vertices, or frame times that are not
/// increasing in single precision; I/O errors.
pub fn save_deformed(
    path: impl AsRef<Path>,
    scene: &Scene,
    frames: &[(f64, Vec<PosedPrimitive<'_>>)],
    options: &GltfWriteOptions,
) -> Result<Vec<String>> {
    let path = path.as_ref();
    let Some(doc) = &scene.document else {
        return Err(crate::Error::unsupported(
            path,
            "posed meshes are written from the glTF file they were read from; this scene has none",
        ));
    };
    let (json, bin, warnings) = deformed(doc, frames, path)?;
    write_document(path, json, bin, options)?;
    Ok(warnings)
}
