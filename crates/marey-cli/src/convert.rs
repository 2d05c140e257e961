//! `marey convert`: between BVH, `.gltf` and `.glb`, resampling on request.

use std::path::Path;

use anyhow::Result;

use crate::{check_extension, count, frame_time, io_error, load, pick_clip, user_error};

/// Runs `marey convert`: reads `input`, writes `output` (format by extension, atomically),
/// resampled every `1 / fps` seconds when asked; warnings go to stderr. Writing over the input
/// is refused unless `force`.
pub fn run(
    input: &Path,
    output: &Path,
    fps: Option<f64>,
    clip: Option<&str>,
    force: bool,
) -> Result<()> {
    let ext = check_extension(output, &["bvh", "gltf", "glb"])?;
    if !force && marey_io::same_file(input, output) {
        return Err(user_error(
            output,
            "is the input file: refusing to overwrite it (add --force to replace it)",
        ));
    }
    let frame_time = frame_time(input, fps)?;
    let scene = load(input)?;
    let clip = pick_clip(&scene, input, clip)?.unwrap_or(0);
    let options = marey_io::SaveOptions {
        clip,
        frame_time,
        overwrite_source: force,
        ..Default::default()
    };
    let mut warnings = scene.warnings.clone();
    warnings.extend(marey_io::save(output, &scene, &options).map_err(io_error)?);
    for w in &warnings {
        eprintln!("marey: warning: {}", w.replace('\n', " "));
    }
    if ext == "bvh" {
        crate::report_scene_written(output, &scene, Some(clip), fps);
    } else {
        // glTF holds every clip, and the file's meshes and skins.
        let mut line = format!(
            "marey: wrote {}: {}, {}",
            output.display(),
            count(scene.skeleton.num_joints(), "joint"),
            count(scene.clips.len(), "clip")
        );
        if !scene.meshes.is_empty() {
            line += &format!(
                ", {}, {}",
                count(scene.meshes.len(), "mesh"),
                count(scene.skins.len(), "skin")
            );
        }
        if let Some(f) = fps {
            line += &format!(", resampled at {f} fps");
        }
        eprintln!("{line}");
    }
    Ok(())
}
