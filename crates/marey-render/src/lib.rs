//! # marey-render
//!
//! A software renderer for [marey] scenes, with no GPU and no window: the frames of a clip as
//! RGB images ([`Image`]), written as PNG or as one looping animated GIF. It draws
//!
//! - **meshes**, skinned by linear blend, dual quaternion or centre-of-rotation skinning with
//!   morph targets applied ([`marey_io::Surface::deform_times`]), filled by a z-buffered
//!   triangle rasteriser with Lambert shading (Gouraud, from the vertex normals; two-sided) and
//!   an ambient term ([`AMBIENT`]); every mesh colour keeps away from the background, so no
//!   drawn pixel comes out in the background's colour;
//! - **bones** as sticks shaded as cylinders, from each drawn joint to its parent, and **joints**
//!   as filled discs (radius at least 4 pixels) centred on their projected world positions, both
//!   on top of the mesh;
//! - **trails**: the path of chosen joints over the whole clip, as Marey drew them, a line with
//!   the joint marked on it at regular instants (every tenth of a second);
//! - a **ground grid** on the lowest height the scene reaches over the clip, at a round step.
//!
//! Edges are anti-aliased by supersampling, 2 x 2 samples per pixel on an ordered grid, averaged.
//! The output is deterministic: the same scene, times and [`Options`] give the same pixels (and
//! the same PNG and GIF bytes) on every run and any number of threads.
//!
//! ```no_run
//! use marey_render::{Options, Renderer};
//! let scene = marey_io::load("Fox.glb")?;
//! let walk = scene.clip_index("Walk");
//! let options = Options::default_for(&scene);
//! let times: Vec<f64> = (0..30).map(|i| f64::from(i) / 30.0).collect();
//! let renderer = Renderer::new(&scene, walk, &times, &options)?;
//! std::fs::write("walk.png", renderer.frame(0.5)?.to_png()?)?;
//! std::fs::write("walk.gif", marey_render::gif(&renderer.frames(&times)?, &times)?)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Conventions
//!
//! - World units are the file's own; +Y is up (glTF's and BVH's convention).
//! - The camera is three.js's `PerspectiveCamera(fov, width / height)` at `eye` after
//!   `lookAt(target)` with up +Y, `fov` the vertical field of view in degrees (default 45); see
//!   [`camera`] for the matrices. The presets (`front`, `side`, `top`, `orbit`) frame the bounds
//!   of what is drawn over the whole clip.
//! - Images are rows from the top; pixel `(x, y)` covers `[x, x + 1) x [y, y + 1)` in the
//!   projection's pixel coordinates, its centre at `(x + 0.5, y + 0.5)`.
//! - Frames of several times render in parallel (rayon), one frame per task.

#![deny(missing_docs)]

pub mod camera;
mod draw;
pub mod image;
mod raster;

pub use camera::{Bounds, Camera, CameraSpec, DEFAULT_FOV};
pub use draw::{
    drawn_joints, joint_color, Options, Renderer, Show, AMBIENT, BACKGROUND, BONE_COLOR,
    JOINT_COLOR, JOINT_COLOR_ALT, MESH_COLOR, TRAIL_COLORS,
};
pub use image::{gif, Image};
pub use raster::SS;

/// A renderer's error: one line saying what was found and what was expected (the caller adds
/// the file's name).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error(String);

impl Error {
    /// An error with this message.
    #[must_use]
    pub fn new(message: impl Into<String>) -> Error {
        Error(message.into())
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

/// One frame of `scene` at `time` of clip `clip` (`None`: the rest pose).
///
/// # Errors
/// As [`Renderer::new`] and [`Renderer::frame`].
pub fn render_frame(
    scene: &marey_io::Scene,
    clip: Option<usize>,
    time: f64,
    options: &Options,
) -> Result<Image, Error> {
    Renderer::new(scene, clip, &[time], options)?.frame(time)
}

/// The frames of `scene` at each of `times` of clip `clip`, rendered in parallel.
///
/// # Errors
/// As [`Renderer::new`] and [`Renderer::frame`].
pub fn render_frames(
    scene: &marey_io::Scene,
    clip: Option<usize>,
    times: &[f64],
    options: &Options,
) -> Result<Vec<Image>, Error> {
    Renderer::new(scene, clip, times, options)?.frames(times)
}

/// The frames of `scene` at each of `times` of clip `clip` as one looping animated GIF (each
/// frame shown until the next one's time): what `marey demo` writes as `demo.gif`.
///
/// # Errors
/// As [`render_frames`] and [`gif()`].
pub fn gif_bytes(
    scene: &marey_io::Scene,
    clip: Option<usize>,
    times: &[f64],
    options: &Options,
) -> Result<Vec<u8>, Error> {
    gif(&render_frames(scene, clip, times, options)?, times)
}
