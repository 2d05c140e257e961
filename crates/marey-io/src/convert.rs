//! Between formats: BVH to [`Scene`], scene to BVH, resampling, and whole-file conversion.

use std::path::Path;

use marey::f64::anim::{
    Clip, Interpolation, RawClip, RawJoint, RawSkeleton, RawTrack, Skeleton, Transform,
};
use marey::f64::{Quat, Vec3};

use crate::bvh::{Bvh, BvhJointSpec, BvhLayout, PositionMode};
use crate::error::{Error, Result};
use crate::gltf::GltfWriteOptions;
use crate::scene::{Scene, SceneRoots, Source};

/// A [`Scene`] from a parsed BVH file: a skeleton of every joint (End Sites included, raw index =
/// file order, rest translation = OFFSET, rest rotation identity) and one clip named `name` with
/// a LINEAR track per channel group: rotations for joints with rotation channels, translations
/// for joints with position channels (read by `mode`). Key `f` is at `f * frame_time` seconds.
///
/// # Errors
/// [`Error::Engine`] if the engine refuses the data (it should not for a parsed file).
pub fn scene_from_bvh(bvh: &Bvh, name: &str, mode: PositionMode, path: &Path) -> Result<Scene> {
    let nj = bvh.joints.len();
    let mut raw = RawSkeleton::default();
    for j in &bvh.joints {
        raw.joints
            .push(RawJoint::new(j.name.clone()).with_translation(Vec3::from(j.offset)));
    }
    for (i, j) in bvh.joints.iter().enumerate() {
        if let Some(p) = j.parent {
            raw.joints[p].children.push(i);
        }
    }
    let (skeleton, _) =
        Skeleton::from_raw(&raw).map_err(|e| Error::engine(path, "the BVH hierarchy", e))?;
    let frames = if nj == 0 { 0 } else { bvh.pose_frames() };
    let times: Vec<f64> = (0..frames).map(|f| f as f64 * bvh.frame_time).collect();
    let mut clip = RawClip {
        name: name.to_string(),
        ..RawClip::default()
    };
    if frames > 0 {
        // Each joint's tracks (index in clip.rotations / clip.translations), filled frame by
        // frame straight from the motion rows.
        fn track<T>(times: &[f64], joint: usize) -> RawTrack<T> {
            RawTrack {
                joint,
                interpolation: Interpolation::Linear,
                times: times.to_vec(),
                values: Vec::with_capacity(times.len()),
            }
        }
        let mut slots = Vec::with_capacity(nj);
        for (j, joint) in bvh.joints.iter().enumerate() {
            let rotation = joint.channels.iter().any(|c| c.is_rotation()).then(|| {
                clip.rotations.push(track(&times, j));
                clip.rotations.len() - 1
            });
            let translation = joint.channels.iter().any(|c| !c.is_rotation()).then(|| {
                clip.translations.push(track(&times, j));
                clip.translations.len() - 1
            });
            slots.push((rotation, translation));
        }
        bvh.for_each_local_pose(mode, |_, j, t, r| {
            let (rotation, translation) = slots[j];
            if let Some(i) = rotation {
                clip.rotations[i].values.push(r);
            }
            if let Some(i) = translation {
                clip.translations[i].values.push(t);
            }
        });
    }
    let (clip, cw) = Clip::from_raw_owned(clip, &skeleton)
        .map_err(|e| Error::engine(path, "the BVH motion", e))?;
    let file = path.display();
    let mut warnings = bvh.warnings.clone();
    warnings.extend(cw.into_iter().map(|w| format!("{file}: {w}")));
    let roots = (0..nj)
        .filter(|&j| bvh.joints[j].parent.is_none())
        .collect();
    Ok(Scene {
        skeleton,
        clips: vec![clip],
        skins: Vec::new(),
        meshes: Vec::new(),
        mesh_instances: Vec::new(),
        scenes: vec![SceneRoots {
            name: String::new(),
            nodes: roots,
        }],
        default_scene: 0,
        warnings,
        source: Source::Bvh {
            frame_time: bvh.frame_time,
        },
        document: None,
    })
}

/// Reads a BVH file into a [`Scene`] (see [`scene_from_bvh`]); the clip is named after the file
/// stem.
///
/// # Errors
/// As [`Bvh::read`].
pub fn load_bvh(path: impl AsRef<Path>, mode: PositionMode) -> Result<Scene> {
    let path = path.as_ref();
    let bvh = Bvh::read(path)?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    scene_from_bvh(&bvh, &name, mode, path)
}

/// The frame time to sample `clip` at when none is given: the scene's own for BVH; else, when
/// the clip's longest track has evenly spaced keys (a baked clip), their mean spacing (snapped to
/// a whole frame rate when within 1e-6 of one); else the smallest key interval rounded to a whole
/// frame rate in 1..=240 fps; else 1/30 s.
#[must_use]
pub fn natural_frame_time(scene: &Scene, clip: &Clip) -> f64 {
    if let Source::Bvh { frame_time } = scene.source {
        return frame_time;
    }
    let mut best = f64::INFINITY;
    let mut longest: &[f64] = &[];
    for j in 0..clip.num_joints() {
        let mut look = |times: &'_ [f64]| {
            for w in times.windows(2) {
                best = best.min(w[1] - w[0]);
            }
        };
        let tracks = [
            clip.translation(j).map(|t| t.times()),
            clip.rotation(j).map(|t| t.times()),
            clip.scale(j).map(|t| t.times()),
        ];
        for t in tracks.into_iter().flatten() {
            look(t);
            if t.len() > longest.len() {
                longest = t;
            }
        }
    }
    if longest.len() >= 3 {
        let mean = (longest[longest.len() - 1] - longest[0]) / (longest.len() - 1) as f64;
        let even = longest
            .windows(2)
            .all(|w| ((w[1] - w[0]) - mean).abs() < 1e-3 * mean);
        if even && mean > 0.0 {
            let fps = (1.0 / mean).round();
            return if fps >= 1.0 && ((1.0 / mean) - fps).abs() < 1e-6 * fps {
                1.0 / fps
            } else {
                mean
            };
        }
    }
    if best.is_finite() && best > 0.0 {
        1.0 / (1.0 / best).round().clamp(1.0, 240.0)
    } else {
        1.0 / 30.0
    }
}

/// The frame times of a clip of `duration` seconds sampled every `frame_time` seconds: the
/// engine's [`frame_times`](marey::f64::anim::frame_times) from 0 to `duration` at
/// `1 / frame_time` frames per second (`i / fps`, then the clip's end as the last frame, no two
/// equal in single precision), with the arguments checked.
///
/// # Errors
/// [`Error::Unsupported`] naming `path` for a frame time that is not positive and finite, a
/// duration that is negative or not finite, or more than ten million frames.
pub fn frame_times(duration: f64, frame_time: f64, path: &Path) -> Result<Vec<f64>> {
    if !(frame_time > 0.0 && frame_time.is_finite()) {
        return Err(Error::unsupported(
            path,
            format!("frame time {frame_time}: expected > 0"),
        ));
    }
    if !(duration >= 0.0 && duration.is_finite()) {
        return Err(Error::unsupported(
            path,
            format!("clip duration {duration}: expected a finite time >= 0"),
        ));
    }
    let frames = duration / frame_time;
    if frames > 1e7 {
        return Err(Error::unsupported(
            path,
            format!("{} frames is too many", frames.ceil() + 1.0),
        ));
    }
    Ok(marey::f64::anim::frame_times(
        0.0,
        duration,
        1.0 / frame_time,
    ))
}

/// `clip` sampled at [`frame_times`] (every `frame_time` seconds, and its end): poses frame-major
/// (`[frame * joints + joint]`, runtime joint order).
///
/// # Errors
/// [`Error::Unsupported`] for a frame time that is not positive; engine errors.
pub fn sample_frames(
    skeleton: &Skeleton,
    clip: &Clip,
    frame_time: f64,
    path: &Path,
) -> Result<(Vec<f64>, Vec<Transform>)> {
    let times = frame_times(clip.duration(), frame_time, path)?;
    let mut poses = vec![Transform::IDENTITY; times.len() * skeleton.num_joints()];
    clip.sample_many(&times, skeleton.rest_pose(), &mut poses)
        .map_err(|e| Error::engine(path, format!("sampling clip {:?}", clip.name()), e))?;
    Ok((times, poses))
}

/// `clip` resampled as LINEAR keys every `frame_time` seconds (every joint that the clip animates
/// keeps a track on the channels it animates).
///
/// # Errors
/// As [`sample_frames`].
pub fn resample(skeleton: &Skeleton, clip: &Clip, frame_time: f64, path: &Path) -> Result<Clip> {
    let (times, poses) = sample_frames(skeleton, clip, frame_time, path)?;
    let n = skeleton.num_joints();
    let mut raw = RawClip {
        name: clip.name().to_string(),
        ..RawClip::default()
    };
    for j in 0..n.min(clip.num_joints()) {
        let rawj = skeleton.raw_index(j);
        let at = |f: usize| poses[f * n + j];
        if clip.translation(j).is_some() {
            raw.translations.push(RawTrack {
                joint: rawj,
                interpolation: Interpolation::Linear,
                times: times.clone(),
                values: (0..times.len()).map(|f| at(f).translation).collect(),
            });
        }
        if clip.rotation(j).is_some() {
            raw.rotations.push(RawTrack {
                joint: rawj,
                interpolation: Interpolation::Linear,
                times: times.clone(),
                values: (0..times.len()).map(|f| at(f).rotation).collect(),
            });
        }
        if clip.scale(j).is_some() {
            raw.scales.push(RawTrack {
                joint: rawj,
                interpolation: Interpolation::Linear,
                times: times.clone(),
                values: (0..times.len()).map(|f| at(f).scale).collect(),
            });
        }
    }
    Clip::from_raw_owned(raw, skeleton)
        .map(|(c, _)| c)
        .map_err(|e| Error::engine(path, "the resampled clip", e))
}

/// A [`Bvh`] of clip `clip` of `scene`, sampled every `frame_time` seconds (default
/// [`natural_frame_time`]), channels as `layout` says (default: position channels on roots and on
/// joints whose translation moves, rotations `"ZXY"`). Joints are the skeleton's in runtime
/// (depth-first) order; leaves named `*_end` that nothing animates and whose rest rotation is the
/// identity become End Sites again. Scale is not representable in BVH: a warning (in the returned
/// list) when some joint's scale differs from 1.
///
/// # Errors
/// [`Error::Unsupported`] for a clip index out of range or a bad layout; sampling errors.
pub fn bvh_from_scene(
    scene: &Scene,
    clip: usize,
    frame_time: Option<f64>,
    layout: &BvhLayout,
    path: &Path,
) -> Result<(Bvh, Vec<String>)> {
    let sk = &scene.skeleton;
    let n = sk.num_joints();
    let mut warnings = Vec::new();
    let (times, poses) = match scene.clips.get(clip) {
        Some(c) => {
            let dt = frame_time.unwrap_or_else(|| natural_frame_time(scene, c));
            sample_frames(sk, c, dt, path)?
        }
        None if scene.clips.is_empty() && clip == 0 => (vec![0.0], sk.rest_pose().to_vec()),
        None => {
            return Err(Error::unsupported(
                path,
                format!("clip {clip} requested, the scene has {}", scene.clips.len()),
            ))
        }
    };
    let dt = match (frame_time, scene.clips.get(clip)) {
        (Some(d), _) => d,
        (None, Some(c)) => natural_frame_time(scene, c),
        (None, None) => 1.0 / 30.0,
    };
    if poses
        .iter()
        .any(|p| (p.scale - Vec3::ONE).abs().max_element() > 1e-6)
    {
        warnings.push(format!(
            "{}: some joints are scaled; BVH cannot store scale, it is dropped",
            path.display()
        ));
    }
    let specs: Vec<BvhJointSpec> = (0..n)
        .map(|j| {
            let name = sk.name(j).unwrap_or("").to_string();
            let rest = sk.rest_pose()[j];
            let animated = scene.clips.get(clip).is_some_and(|c| {
                c.translation(j).is_some() || c.rotation(j).is_some() || c.scale(j).is_some()
            });
            let end_site = sk.children(j).next().is_none()
                && name.ends_with("_end")
                && !animated
                && rest.rotation.abs_diff_eq(Quat::IDENTITY, 1e-12);
            BvhJointSpec {
                name: if name.is_empty() {
                    format!("joint{}", sk.raw_index(j))
                } else {
                    name
                },
                parent: sk.parent(j),
                offset: rest.translation,
                end_site,
            }
        })
        .collect();
    let t: Vec<Vec3> = poses.iter().map(|p| p.translation).collect();
    let r: Vec<Quat> = poses.iter().map(|p| p.rotation).collect();
    let _ = times;
    let bvh = Bvh::from_poses(&specs, dt, &t, &r, layout).map_err(|e| match e {
        Error::Unsupported { message, .. } => Error::unsupported(path, message),
        other => other,
    })?;
    Ok((bvh, warnings))
}

/// Options of [`save`] and [`convert`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SaveOptions {
    /// Which clip to write to BVH (which holds one), by index; default 0.
    pub clip: usize,
    /// Resample at this frame time (seconds); for BVH the default is [`natural_frame_time`], for
    /// glTF the clips are written with their own keys.
    pub frame_time: Option<f64>,
    /// BVH channel layout.
    pub bvh_layout: BvhLayout,
    /// glTF options.
    pub gltf: GltfWriteOptions,
    /// Allow writing over the file the scene was read from (refused by default, so that a typo
    /// never destroys the input; the write is atomic either way).
    pub overwrite_source: bool,
}

/// Whether `a` and `b` name the same file (the same path once resolved; `b` may not exist yet).
#[must_use]
pub fn same_file(a: &Path, b: &Path) -> bool {
    let resolve = |p: &Path| {
        p.canonicalize().ok().or_else(|| {
            let dir = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            Some(dir.canonicalize().ok()?.join(p.file_name()?))
        })
    };
    match (resolve(a), resolve(b)) {
        (Some(x), Some(y)) => x == y,
        _ => false,
    }
}

/// Writes `scene` to `path`, the format chosen by the extension (`.bvh`, `.gltf`, `.glb`), every
/// file atomically. Returns the warnings (what the format could not hold).
///
/// A scene read from glTF is written back to glTF from its [`Scene::document`]: meshes,
/// materials, textures, skins, cameras, extras and extensions are kept as they were, the
/// animations are the scene's clips, and rest poses are the skeleton's (see
/// [`GltfDocument`](crate::gltf::GltfDocument)). When the skeleton is no longer the file's (other
/// nodes or skin joints), a fresh document of the skeleton, clips and skins is written, with a
/// warning. BVH output warns about the meshes and skins it cannot hold.
///
/// # Errors
/// [`Error::Unsupported`] for another extension, what the format cannot hold, or a destination
/// that is the file the scene was read from (unless [`SaveOptions::overwrite_source`]); I/O
/// errors.
pub fn save(path: impl AsRef<Path>, scene: &Scene, options: &SaveOptions) -> Result<Vec<String>> {
    let path = path.as_ref();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if let Some(doc) = &scene.document {
        if !options.overwrite_source && same_file(doc.path(), path) {
            return Err(Error::unsupported(
                path,
                "is the file the scene was read from: refusing to overwrite it (write \
                 elsewhere, or ask for it: --force, overwrite=True)",
            ));
        }
    }
    match ext.as_deref() {
        Some("bvh") => {
            let (bvh, mut w) = bvh_from_scene(
                scene,
                options.clip,
                options.frame_time,
                &options.bvh_layout,
                path,
            )?;
            let plural =
                |n: usize, one: &str| format!("{n} {one}{}", if n == 1 { "" } else { "s" });
            if !scene.meshes.is_empty() || !scene.skins.is_empty() {
                w.push(format!(
                    "{}: BVH holds a skeleton and one clip only: {} and {} not written",
                    path.display(),
                    plural(scene.meshes.len(), "mesh"),
                    plural(scene.skins.len(), "skin")
                ));
            }
            bvh.write(path)?;
            Ok(w)
        }
        Some("gltf") | Some("glb") => {
            let clips = match options.frame_time {
                Some(dt) => scene
                    .clips
                    .iter()
                    .map(|c| resample(&scene.skeleton, c, dt, path))
                    .collect::<Result<Vec<_>>>()?,
                None => scene.clips.clone(),
            };
            let mut warnings = Vec::new();
            if let Some(doc) = &scene.document {
                match crate::gltf::rebuild(doc, &scene.skeleton, &clips, &scene.skins)? {
                    crate::gltf::Rebuilt::Document(json, bin, w) => {
                        crate::gltf::write_document(path, json, bin, &options.gltf)?;
                        return Ok(w);
                    }
                    crate::gltf::Rebuilt::NotTheFile(why) => warnings.push(format!(
                        "{}: the skeleton is not {}'s any more ({why}): its meshes, materials \
                         and extras are not written",
                        path.display(),
                        doc.path().display()
                    )),
                }
            }
            if scene.document.is_none() && !scene.meshes.is_empty() {
                // A scene built in code (marey_io::demo::walker) has meshes but no document to
                // write them from.
                warnings.push(format!(
                    "{}: {} not written: glTF meshes are written from the file they were read \
                     from, and this scene has none",
                    path.display(),
                    if scene.meshes.len() == 1 {
                        "1 mesh".to_string()
                    } else {
                        format!("{} meshes", scene.meshes.len())
                    }
                ));
            }
            warnings.extend(crate::gltf::save_gltf(
                path,
                &scene.skeleton,
                &clips,
                &scene.skins,
                &options.gltf,
            )?);
            Ok(warnings)
        }
        _ => Err(Error::unsupported(
            path,
            "expected a .bvh, .gltf or .glb file name",
        )),
    }
}

/// Reads `input` and writes it to `output` (any of `.bvh`, `.gltf`, `.glb` each way); returns the
/// warnings of both steps.
///
/// # Errors
/// As [`crate::load`] and [`save`].
pub fn convert(
    input: impl AsRef<Path>,
    output: impl AsRef<Path>,
    options: &SaveOptions,
) -> Result<Vec<String>> {
    let scene = crate::load(input)?;
    let mut w = scene.warnings.clone();
    w.extend(save(output, &scene, options)?);
    Ok(w)
}
