//! `marey render`: frames of a clip drawn by the software renderer (`marey_render`), to one
//! `.png`, a looping animated `.gif` or a folder of numbered PNGs (`frame_0000.png`, ...).
//!
//! Times: `--time T` (one frame, clamped into the clip with a note) or `--fps F [--from A]
//! [--to B]` (frames at `A + i / F` before `B`, then `B` itself; `A` and `B` default to the
//! clip's start and end and are clamped into it). Every frame is rendered before anything is
//! written, and every file is written atomically, so a failure leaves no partial output.

use std::path::{Path, PathBuf};

use anyhow::Result;
use marey_render::{CameraSpec, Options, Renderer, Show};

use crate::{count, io_error, load, pick_clip, seconds, user_error};

/// The arguments of `marey render`.
#[derive(clap::Args)]
pub struct RenderArgs {
    /// A .bvh, .gltf or .glb file.
    file: PathBuf,
    /// The clip, by name or index (default: the first clip; the rest pose without clips).
    #[arg(long, value_name = "NAME|INDEX")]
    clip: Option<String>,
    #[command(flatten)]
    frames: crate::FrameArgs,
    /// Output: a .png (one frame), a .gif (animated, looping) or a folder of numbered PNGs
    /// (frame_0000.png, ...), written atomically.
    #[arg(long, value_name = "PATH")]
    out: PathBuf,
    /// Skinning method: linear blend, dual quaternion, centres of rotation.
    #[arg(long, value_name = "lbs|dqs|cor", default_value = "lbs")]
    skin: String,
    /// What to draw, comma-separated: mesh, skeleton, joints, grid, trails=J1,J2,... (default:
    /// mesh,grid with a mesh, else skeleton,joints,grid).
    #[arg(long, value_name = "LIST")]
    show: Option<String>,
    /// Image size in pixels.
    #[arg(long, value_name = "WxH", default_value = "640x480")]
    size: String,
    /// Background colour, hexadecimal (default f0f0ec).
    #[arg(long, value_name = "RRGGBB")]
    background: Option<String>,
    /// front, side, top or orbit (framing the whole clip), or eye=X,Y,Z,target=X,Y,Z[,fov=DEG]
    /// (three.js's PerspectiveCamera with lookAt, up +Y, fov vertical, default 45).
    #[arg(
        long,
        value_name = "CAMERA",
        default_value = "front",
        allow_hyphen_values = true
    )]
    camera: String,
}

/// Where the frames go.
enum Output {
    Png(PathBuf),
    Gif(PathBuf),
    Folder(PathBuf),
}

/// `WxH`, each from 1 to 16384.
fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad =
        || format!("--size {s}: expected WIDTHxHEIGHT, each from 1 to 16384 pixels (640x480)");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(1..=16384).contains(&w) || !(1..=16384).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

/// `RRGGBB` (or `#RRGGBB`), hexadecimal.
fn parse_color(s: &str) -> Result<[u8; 3], String> {
    let hex = s.strip_prefix('#').unwrap_or(s);
    let bad = || format!("--background {s}: expected six hexadecimal digits RRGGBB (f0f0ec)");
    if hex.len() != 6 || !hex.chars().all(|c| c.is_ascii_hexdigit()) {
        return Err(bad());
    }
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
    Ok([byte(0)?, byte(2)?, byte(4)?])
}

/// The output kind, refusing what cannot be written before any work is done.
fn output(path: &Path) -> Result<Output> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let out = match ext.as_deref() {
        _ if path.is_dir() => return Ok(Output::Folder(path.to_path_buf())),
        Some("png") => Output::Png(path.to_path_buf()),
        Some("gif") => Output::Gif(path.to_path_buf()),
        None => Output::Folder(path.to_path_buf()),
        Some(other) => {
            return Err(user_error(
                path,
                format!("unknown output extension .{other}: expected .png, .gif or a folder"),
            ))
        }
    };
    if !parent.is_dir() {
        return Err(user_error(
            path,
            format!("the output folder {} does not exist", parent.display()),
        ));
    }
    Ok(out)
}

/// Runs `marey render`.
pub fn run(a: &RenderArgs) -> Result<()> {
    let path = a.file.as_path();
    let (width, height) = parse_size(&a.size).map_err(|e| user_error(path, e))?;
    let background = match a.background.as_deref() {
        Some(b) => parse_color(b).map_err(|e| user_error(path, e))?,
        None => marey_render::BACKGROUND,
    };
    let camera = CameraSpec::parse(&a.camera).map_err(|e| user_error(path, e))?;
    let skin = marey_io::method_from_name(&a.skin)
        .map_err(|e| user_error(path, format!("--skin: {e}")))?;
    let out = output(&a.out)?;
    let scene = load(path)?;
    let show = match a.show.as_deref() {
        Some(s) => Show::parse(&scene, s).map_err(|e| user_error(path, e))?,
        None => Show::default_for(&scene),
    };
    let clip = pick_clip(&scene, path, a.clip.as_deref())?;
    let times = a.frames.times(&scene, path, clip, 100_000.0)?;
    if let Output::Png(p) = &out {
        if times.len() > 1 {
            return Err(user_error(
                p,
                format!(
                    "a .png holds one frame, and --fps gives {}: write a .gif or a folder",
                    count(times.len(), "frame")
                ),
            ));
        }
    }
    let options = Options {
        width,
        height,
        background,
        show,
        skin,
        camera,
    };
    let renderer =
        Renderer::new(&scene, clip, &times, &options).map_err(|e| user_error(path, e))?;
    let bar = crate::frame_progress(times.len(), "render", times.len() > 1);
    let frames = renderer
        .frames_with_progress(&times, &|| bar.inc(1))
        .map_err(|e| user_error(path, e))?;
    bar.finish_and_clear();
    let duration = times.last().unwrap_or(&0.0) - times.first().unwrap_or(&0.0);
    let written = match &out {
        Output::Png(p) => {
            let bytes = frames[0].to_png().map_err(|e| user_error(p, e))?;
            marey_io::write_atomic(p, &bytes).map_err(io_error)?;
            p.clone()
        }
        Output::Gif(p) => {
            let bytes = marey_render::gif(&frames, &times).map_err(|e| user_error(p, e))?;
            marey_io::write_atomic(p, &bytes).map_err(io_error)?;
            p.clone()
        }
        Output::Folder(dir) => {
            // Encoded first, so that no file is written when one frame cannot be.
            let files: Vec<Vec<u8>> = frames
                .iter()
                .map(|f| f.to_png().map_err(|e| user_error(dir, e)))
                .collect::<Result<_>>()?;
            if !dir.is_dir() {
                std::fs::create_dir(dir)
                    .map_err(|e| user_error(dir, format!("creating the output folder: {e}")))?;
            }
            for (i, bytes) in files.iter().enumerate() {
                marey_io::write_atomic(&dir.join(format!("frame_{i:04}.png")), bytes)
                    .map_err(io_error)?;
            }
            dir.clone()
        }
    };
    eprintln!(
        "marey: wrote {}: {}, {width}x{height}, {} s",
        written.display(),
        count(frames.len(), "frame"),
        seconds(duration)
    );
    Ok(())
}
