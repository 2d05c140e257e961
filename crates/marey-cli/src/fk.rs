//! `marey fk`: world positions of every joint on every frame of a clip.
//!
//! Frames are at `i / fps` seconds from 0 while before the clip's end, then the end itself (a
//! frame within a thousandth of a frame of the end gives way to it), `fps` as given or the
//! clip's natural rate (BVH's frame time; a baked clip's key spacing). Times print as the
//! shortest decimal that reads back as the same number ([`crate::seconds`]). Joints are every
//! node of the file in node-index order.
//!
//! - `.npy`: NPY 1.0, `'<f8'`, shape `(frames, joints, 3)`, C order; beside it `FILE.npy.json`
//!   (`walk.npy` → `walk.npy.json`): `{"positions": "walk.npy", "shape": [F, J, 3], "clip",
//!   "names": [J], "parents": [J], "times": [F]}`, so that the array carries its joints.
//! - `.npz` (as `numpy.savez` writes it, stored): `positions` `(frames, joints, 3)` `'<f8'`,
//!   `names` `(joints,)` `'<U'`, `parents` `(joints,)` `'<i8'` (-1 for a root), `times`
//!   `(frames,)` `'<f8'`; `numpy.load` reads it without `allow_pickle`.
//! - `.csv`: a header `frame,time,<name>.x,<name>.y,<name>.z,...` (`#N` for unnamed nodes), then
//!   one row per frame.
//! - `.json`: `{"clip", "frame_time", "times": [F], "joints": [{"index", "name", "parent"}],
//!   "positions": [F][J][3]}`.
//!
//! Every output is written atomically (temporary file in the same directory, then renamed).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use marey::f64::anim::{local_to_model_batch, Transform};
use marey::f64::Mat4;
use serde_json::json;

use crate::npz;
use crate::{
    check_extension, display_name, frame_time, io_error, load, pick_clip, report_written, seconds,
    user_error, written_line,
};

/// Frames per progress step.
const CHUNK: usize = 256;

/// Work (joint-frames) above which a progress bar is shown (when stderr is a terminal).
const LONG_WORK: usize = 200_000;

/// World positions, frame-major, joints in raw order: `out[(f * J + raw) * 3 + axis]`.
pub struct Positions {
    /// Frame times, seconds.
    pub times: Vec<f64>,
    /// Frames per second (the spacing of `times` but the last).
    pub rate: f64,
    /// Number of joints.
    pub joints: usize,
    /// The positions.
    pub values: Vec<f64>,
}

/// World positions of every joint of `scene` over clip `clip` (rest pose, one frame, for `None`).
pub fn positions(
    scene: &marey_io::Scene,
    path: &Path,
    clip: Option<usize>,
    fps: Option<f64>,
) -> Result<Positions> {
    let sk = &scene.skeleton;
    let nj = sk.num_joints();
    let (times, rate) = match clip {
        None => (vec![0.0], 0.0),
        Some(c) => {
            let clip = &scene.clips[c];
            let rate =
                fps.unwrap_or_else(|| 1.0 / marey_io::convert::natural_frame_time(scene, clip));
            let frames = clip.duration() * rate + 2.0;
            if !(frames.is_finite() && frames <= 10_000_000.0) {
                return Err(user_error(
                    path,
                    format!(
                        "{frames:.0} frames at {} fps over {} s is too many",
                        rate,
                        seconds(clip.duration())
                    ),
                ));
            }
            let times = marey_io::frame_times(clip.duration(), 1.0 / rate, path)
                .map_err(crate::io_error)?;
            (times, rate)
        }
    };
    let nf = times.len();
    let bar = crate::frame_progress(nf, "fk", nf * nj >= LONG_WORK);
    let mut values = vec![0.0; nf * nj * 3];
    let mut local = vec![Transform::IDENTITY; CHUNK.min(nf) * nj];
    let mut world = vec![Mat4::IDENTITY; CHUNK.min(nf) * nj];
    let to_raw: Vec<usize> = (0..nj).map(|j| sk.raw_index(j)).collect();
    for (ci, chunk) in times.chunks(CHUNK).enumerate() {
        let k = chunk.len() * nj;
        let (local, world) = (&mut local[..k], &mut world[..k]);
        match clip {
            Some(c) => {
                let clip = &scene.clips[c];
                clip.sample_many(chunk, sk.rest_pose(), local)
                    .map_err(|e| {
                        user_error(path, format!("sampling clip {:?}: {e}", clip.name()))
                    })?;
            }
            None => local.copy_from_slice(sk.rest_pose()),
        }
        local_to_model_batch(sk, local, &[Mat4::IDENTITY], world)
            .map_err(|e| user_error(path, format!("forward kinematics: {e}")))?;
        let f0 = ci * CHUNK;
        for (i, m) in world.iter().enumerate() {
            let (f, j) = (f0 + i / nj, i % nj);
            let o = (f * nj + to_raw[j]) * 3;
            values[o..o + 3].copy_from_slice(&[m.w_axis.x, m.w_axis.y, m.w_axis.z]);
        }
        bar.inc(chunk.len() as u64);
    }
    bar.finish_and_clear();
    Ok(Positions {
        times,
        rate,
        joints: nj,
        values,
    })
}

/// A CSV field, quoted when it holds a comma, quote or line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Runs `marey fk`.
pub fn run(path: &Path, clip: Option<&str>, fps: Option<f64>, dest: &Path) -> Result<()> {
    let ext = check_extension(dest, &["npy", "npz", "csv", "json"])?;
    frame_time(path, fps)?;
    let scene = load(path)?;
    let clip = pick_clip(&scene, path, clip)?;
    let p = positions(&scene, path, clip, fps)?;
    let sk = &scene.skeleton;
    let nj = p.joints;
    let nf = p.times.len();
    // Runtime joint of each raw index.
    let by_raw: Vec<usize> = (0..nj)
        .map(|r| {
            sk.from_raw_index(r)
                .ok_or_else(|| user_error(path, format!("node {r} is not in the skeleton")))
        })
        .collect::<Result<_>>()?;
    let names: Vec<&str> = by_raw.iter().map(|&j| sk.name(j).unwrap_or("")).collect();
    let parents: Vec<i64> = by_raw
        .iter()
        .map(|&j| sk.parent(j).map_or(-1, |q| sk.raw_index(q) as i64))
        .collect();
    let positions = || npz::npy("<f8", &[nf, nj, 3], &npz::f64s(&p.values));
    let mut sidecar = None;
    let bytes = match ext.as_str() {
        "npy" => {
            let doc = json!({
                "positions": dest.file_name().map(|n| n.to_string_lossy()),
                "shape": [nf, nj, 3],
                "clip": clip.map(|c| scene.clips[c].name()),
                "names": names,
                "parents": parents,
                "times": p.times,
            });
            let mut b = serde_json::to_vec(&doc)?;
            b.push(b'\n');
            sidecar = Some((sidecar_path(dest), b));
            positions()
        }
        "npz" => {
            let (names_type, names_data) = npz::strings(&names);
            let entries = [
                ("positions", positions()),
                ("names", npz::npy(&names_type, &[nj], &names_data)),
                ("parents", npz::npy("<i8", &[nj], &npz::i64s(&parents))),
                ("times", npz::npy("<f8", &[nf], &npz::f64s(&p.times))),
            ];
            npz::npz(&entries).ok_or_else(|| {
                user_error(
                    dest,
                    "over 4 GiB, more than an .npz without ZIP64 holds: write .npy",
                )
            })?
        }
        "csv" => {
            let mut s = String::from("frame,time");
            for &j in &by_raw {
                let name = display_name(&scene, j);
                for axis in ["x", "y", "z"] {
                    write!(s, ",{}", csv_field(&format!("{name}.{axis}")))?;
                }
            }
            s.push('\n');
            for (f, t) in p.times.iter().enumerate() {
                write!(s, "{f},{}", seconds(*t))?;
                for v in &p.values[f * nj * 3..(f + 1) * nj * 3] {
                    write!(s, ",{v}")?;
                }
                s.push('\n');
            }
            s.into_bytes()
        }
        _ => {
            let joints: Vec<_> = (0..nj)
                .map(|raw| json!({"index": raw, "name": names[raw], "parent": parents[raw]}))
                .collect();
            let positions: Vec<Vec<[f64; 3]>> = (0..nf)
                .map(|f| {
                    (0..nj)
                        .map(|r| {
                            let o = (f * nj + r) * 3;
                            [p.values[o], p.values[o + 1], p.values[o + 2]]
                        })
                        .collect()
                })
                .collect();
            let frame_time = if nf > 1 { 1.0 / p.rate } else { 0.0 };
            let doc = json!({
                "clip": clip.map(|c| scene.clips[c].name()),
                "frame_time": frame_time,
                "times": p.times,
                "joints": joints,
                "positions": positions,
            });
            let mut b = serde_json::to_vec(&doc)?;
            b.push(b'\n');
            b
        }
    };
    marey_io::write_atomic(dest, &bytes).map_err(io_error)?;
    let duration = p.times.last().map_or(0.0, |t| t - p.times[0]);
    match sidecar {
        Some((side, b)) => {
            marey_io::write_atomic(&side, &b).map_err(io_error)?;
            eprintln!(
                "{} (joint names, parents and times in {})",
                written_line(dest, nj, nf, duration),
                side.display()
            );
        }
        None => report_written(dest, nj, nf, duration),
    }
    Ok(())
}

/// The JSON file written beside an `.npy` output: the same path with `.json` appended
/// (`walk.npy` → `walk.npy.json`).
#[must_use]
pub fn sidecar_path(npy: &Path) -> std::path::PathBuf {
    let mut name = npy.as_os_str().to_owned();
    name.push(".json");
    name.into()
}
