//! `marey sample`: local TRS and world matrix of every node at one clip time.
//!
//! JSON (stable; scripts and tests rely on it): `{"clip": NAME, "time": T, "nodes": [{"index":
//! I, "name": N, "parent": P, "local": {"translation": [x,y,z], "rotation": [x,y,z,w], "scale":
//! [x,y,z]}, "world": [16 numbers, column-major]}]}`, nodes in node-index order (glTF node
//! index; BVH joint order, End Sites included), `parent` -1 for a root, `clip` null for a file
//! without clips (the rest pose is listed).

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use anyhow::Result;
use marey::f64::anim::{local_to_model, Transform};
use marey::f64::Mat4;

use crate::{
    check_time, clip_time, display_name, load, pick_clip, pick_joint, seconds, user_error, Format,
};

/// Local poses and world matrices (runtime order) of `scene` at `time` in clip `clip` (the rest
/// pose for `None`).
pub fn pose_at(
    scene: &marey_io::Scene,
    path: &Path,
    clip: Option<usize>,
    time: f64,
) -> Result<(Vec<Transform>, Vec<Mat4>)> {
    let sk = &scene.skeleton;
    let n = sk.num_joints();
    let mut local = sk.rest_pose().to_vec();
    if let Some(c) = clip {
        let clip = &scene.clips[c];
        clip.sample(time, sk.rest_pose(), &mut local)
            .map_err(|e| user_error(path, format!("sampling clip {:?}: {e}", clip.name())))?;
    }
    let mut world = vec![Mat4::IDENTITY; n];
    local_to_model(sk, &local, Mat4::IDENTITY, &mut world)
        .map_err(|e| user_error(path, format!("forward kinematics: {e}")))?;
    Ok((local, world))
}

/// A JSON array of numbers (non-finite ones as `null`).
fn numbers(values: &[f64]) -> Result<String> {
    Ok(serde_json::to_string(values)?.replace(',', ", "))
}

/// A solved or sampled pose of a loaded file, as [`pose_json`] and [`pose_table`] print it.
#[derive(Clone, Copy)]
pub struct PoseView<'a> {
    /// The file's scene (its skeleton's nodes are listed).
    pub scene: &'a marey_io::Scene,
    /// The file, named in errors.
    pub path: &'a Path,
    /// Local poses, runtime order.
    pub local: &'a [Transform],
    /// World matrices, runtime order.
    pub world: &'a [Mat4],
}

impl PoseView<'_> {
    fn runtime(&self, raw: usize) -> Result<usize> {
        self.scene
            .skeleton
            .from_raw_index(raw)
            .ok_or_else(|| user_error(self.path, format!("node {raw} is not in the skeleton")))
    }
}

/// The JSON object of `marey sample` (the format in the module docs, one line with its newline)
/// for the nodes `raws` (raw indices, in the order listed). `extra` are more top-level members,
/// `(key, JSON value)`, written between `"time"` and `"nodes"` (`marey ik` adds `"reached"`,
/// `"error"`, `"iterations"` this way).
pub fn pose_json(
    view: PoseView<'_>,
    clip_name: Option<&str>,
    time: f64,
    raws: &[usize],
    extra: &[(&str, String)],
) -> Result<String> {
    let sk = &view.scene.skeleton;
    // Written by hand so that the keys keep the documented order.
    let mut s = String::with_capacity(256 * raws.len() + 64);
    s.push_str("{\"clip\": ");
    s.push_str(&serde_json::to_string(&clip_name)?);
    s.push_str(", \"time\": ");
    s.push_str(&serde_json::to_string(&time)?);
    for (key, value) in extra {
        write!(s, ", {}: {value}", serde_json::to_string(key)?)?;
    }
    s.push_str(", \"nodes\": [");
    for (i, &raw) in raws.iter().enumerate() {
        let j = view.runtime(raw)?;
        let p = &view.local[j];
        let parent = sk.parent(j).map_or(-1, |p| sk.raw_index(p) as i64);
        if i > 0 {
            s.push_str(", ");
        }
        write!(
            s,
            "{{\"index\": {raw}, \"name\": {}, \"parent\": {parent}, \"local\": \
             {{\"translation\": {}, \"rotation\": {}, \"scale\": {}}}, \"world\": {}}}",
            serde_json::to_string(sk.name(j).unwrap_or(""))?,
            numbers(&p.translation.to_array())?,
            numbers(&p.rotation.to_array())?,
            numbers(&p.scale.to_array())?,
            numbers(&view.world[j].to_cols_array())?,
        )?;
    }
    s.push_str("]}\n");
    Ok(s)
}

/// The table of `marey sample` (a header row, then one row per node of `raws`).
pub fn pose_table(view: PoseView<'_>, raws: &[usize], out: &mut impl Write) -> Result<()> {
    let sk = &view.scene.skeleton;
    let head = format!(
        "{:>5} {:<24} {:>6}  {:<32} {:<42} {:<32} {:<32}",
        "index",
        "name",
        "parent",
        "local translation",
        "local rotation (x, y, z, w)",
        "local scale",
        "world position"
    );
    writeln!(out, "{}", head.trim_end())?;
    let v3 = |v: [f64; 3]| format!("{:.6} {:.6} {:.6}", v[0], v[1], v[2]);
    for &raw in raws {
        let j = view.runtime(raw)?;
        let p = &view.local[j];
        let parent = sk
            .parent(j)
            .map_or("-".to_string(), |p| sk.raw_index(p).to_string());
        let q = p.rotation.to_array();
        let w = view.world[j].w_axis;
        let line = format!(
            "{:>5} {:<24} {:>6}  {:<32} {:<42} {:<32} {:<32}",
            raw,
            display_name(view.scene, j),
            parent,
            v3(p.translation.to_array()),
            format!("{:.6} {:.6} {:.6} {:.6}", q[0], q[1], q[2], q[3]),
            v3(p.scale.to_array()),
            v3([w.x, w.y, w.z]),
        );
        writeln!(out, "{}", line.trim_end())?;
    }
    Ok(())
}

/// Runs `marey sample`.
pub fn run(
    path: &Path,
    clip: Option<&str>,
    time: Option<f64>,
    format: Format,
    joints: &[String],
    out: &mut impl Write,
) -> Result<()> {
    if let Some(t) = time {
        check_time(path, t)?;
    }
    let scene = load(path)?;
    let clip = pick_clip(&scene, path, clip)?;
    let time = clip_time(&scene, path, clip, time)?;
    let sk = &scene.skeleton;
    let n = sk.num_joints();
    // Nodes to list, as raw (file) indices, in file order unless chosen.
    let raws: Vec<usize> = if joints.is_empty() {
        (0..n).collect()
    } else {
        joints
            .iter()
            .map(|j| pick_joint(&scene, path, j).map(|r| sk.raw_index(r)))
            .collect::<Result<_>>()?
    };
    let (local, world) = pose_at(&scene, path, clip, time)?;
    let clip_name = clip.map(|c| scene.clips[c].name().to_string());
    let view = PoseView {
        scene: &scene,
        path,
        local: &local,
        world: &world,
    };
    match format {
        Format::Json => {
            let s = pose_json(view, clip_name.as_deref(), time, &raws, &[])?;
            out.write_all(s.as_bytes())?;
        }
        Format::Table => {
            writeln!(
                out,
                "{}: clip {}, t = {} s",
                path.display(),
                clip_name.map_or("(none: rest pose)".to_string(), |c| format!("{c:?}")),
                seconds(time)
            )?;
            pose_table(view, &raws, out)?;
        }
    }
    Ok(())
}
