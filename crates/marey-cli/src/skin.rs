//! `marey skin`: every drawn mesh primitive of a glTF file deformed at one clip time, in world
//! space as a renderer draws it (skinned primitives by their skin, the node's own transform
//! ignored; others by their node's world matrix; morph targets applied first).
//!
//! JSON (stable): `{"meshes": [{"node": I, "primitive": K, "positions": [[x, y, z], ...],
//! "normals": [[x, y, z], ...]}]}`, one item per node and primitive in node order, `normals`
//! empty for a primitive without normals. `--out` writes Wavefront OBJ (one `o node_I_primitive_K`
//! object each, `v`, `vn`, 1-based `f`), ASCII PLY (every primitive merged; normals when all
//! have them), or `.glb`/`.gltf`: the file's own document with each drawing node's mesh posed,
//! keeping every attribute (UVs, colours), the indices, materials and textures
//! ([`marey_io::save_deformed`]), atomically. `--fps F [--from A] [--to B]` poses many frames:
//! one glTF file whose frames play in turn, or one `.obj`/`.ply` per frame (`x_0000.obj`, ...).

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use anyhow::Result;
use marey::f64::Vec3;

use crate::{check_extension, count, load, pick_clip, user_error, written_line, Format};

/// One deformed primitive.
pub struct Posed {
    /// The node drawing it.
    pub node: usize,
    /// The primitive's index in its mesh.
    pub primitive: usize,
    /// World-space positions.
    pub positions: Vec<Vec3>,
    /// World-space unit normals (empty without normals).
    pub normals: Vec<Vec3>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

/// Every drawn primitive of `scene` at each of `times` of `clip` (rest pose for `None`) with
/// `method`: one list per time.
pub fn pose_surfaces(
    scene: &marey_io::Scene,
    path: &Path,
    clip: Option<usize>,
    times: &[f64],
    method: marey::f64::deform::Method,
) -> Result<Vec<Vec<Posed>>> {
    let surfaces = scene.surfaces().map_err(|e| user_error(path, e))?;
    let clip = clip.map(|c| &scene.clips[c]);
    let mut frames: Vec<Vec<Posed>> = times.iter().map(|_| Vec::new()).collect();
    for s in &surfaces {
        let v = s.mesh.num_vertices();
        let nv = if s.mesh.normals().is_empty() { 0 } else { v };
        let mut positions = vec![Vec3::ZERO; v * times.len()];
        let mut normals = vec![Vec3::ZERO; nv * times.len()];
        s.deform_times(
            &scene.skeleton,
            clip,
            times,
            method,
            &mut positions,
            &mut normals,
        )
        .map_err(|e| {
            user_error(
                path,
                format!("deforming node {} primitive {}: {e}", s.node, s.primitive),
            )
        })?;
        for (f, frame) in frames.iter_mut().enumerate() {
            frame.push(Posed {
                node: s.node,
                primitive: s.primitive,
                positions: positions[f * v..(f + 1) * v].to_vec(),
                normals: normals[f * nv..(f + 1) * nv].to_vec(),
                triangles: s.mesh.triangles().to_vec(),
            });
        }
    }
    Ok(frames)
}

fn rows(v: &[Vec3]) -> Result<String> {
    let rows: Vec<[f64; 3]> = v.iter().map(|p| p.to_array()).collect();
    Ok(serde_json::to_string(&rows)?)
}

/// The JSON document.
fn json(posed: &[Posed]) -> Result<String> {
    let mut s = String::from("{\"meshes\": [");
    for (i, p) in posed.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        write!(
            s,
            "{{\"node\": {}, \"primitive\": {}, \"positions\": {}, \"normals\": {}}}",
            p.node,
            p.primitive,
            rows(&p.positions)?,
            rows(&p.normals)?
        )?;
    }
    s.push_str("]}\n");
    Ok(s)
}

/// Wavefront OBJ: one object per primitive.
fn obj(posed: &[Posed], source: &Path, clip: &str, time: f64) -> String {
    let mut s = format!(
        "# marey skin {} clip {clip:?} at {time} s: world-space vertices\n",
        source.display()
    );
    let (mut base_v, mut base_n) = (1usize, 1usize);
    for p in posed {
        let _ = writeln!(s, "o node_{}_primitive_{}", p.node, p.primitive);
        for v in &p.positions {
            let _ = writeln!(s, "v {} {} {}", v.x, v.y, v.z);
        }
        for n in &p.normals {
            let _ = writeln!(s, "vn {} {} {}", n.x, n.y, n.z);
        }
        for t in &p.triangles {
            let [a, b, c] = t.map(|i| i as usize + base_v);
            if p.normals.is_empty() {
                let _ = writeln!(s, "f {a} {b} {c}");
            } else {
                let [na, nb, nc] = t.map(|i| i as usize + base_n);
                let _ = writeln!(s, "f {a}//{na} {b}//{nb} {c}//{nc}");
            }
        }
        base_v += p.positions.len();
        base_n += p.normals.len();
    }
    s
}

/// ASCII PLY of every primitive merged.
fn ply(posed: &[Posed], source: &Path) -> String {
    let nv: usize = posed.iter().map(|p| p.positions.len()).sum();
    let nf: usize = posed.iter().map(|p| p.triangles.len()).sum();
    let normals = posed.iter().all(|p| p.normals.len() == p.positions.len());
    let mut s = format!(
        "ply\nformat ascii 1.0\ncomment marey skin {}\nelement vertex {nv}\n\
         property double x\nproperty double y\nproperty double z\n",
        source.display()
    );
    if normals {
        s.push_str("property double nx\nproperty double ny\nproperty double nz\n");
    }
    let _ = write!(
        s,
        "element face {nf}\nproperty list uchar uint vertex_indices\nend_header\n"
    );
    for p in posed {
        for (i, v) in p.positions.iter().enumerate() {
            if normals {
                let n = p.normals[i];
                let _ = writeln!(s, "{} {} {} {} {} {}", v.x, v.y, v.z, n.x, n.y, n.z);
            } else {
                let _ = writeln!(s, "{} {} {}", v.x, v.y, v.z);
            }
        }
    }
    let mut base = 0usize;
    for p in posed {
        for t in &p.triangles {
            let [a, b, c] = t.map(|i| i as usize + base);
            let _ = writeln!(s, "3 {a} {b} {c}");
        }
        base += p.positions.len();
    }
    s
}

/// An aligned table: one row per vertex.
fn table(posed: &[Posed], out: &mut impl Write) -> Result<()> {
    writeln!(
        out,
        "{:>5} {:>4} {:>7} {:>14} {:>14} {:>14} {:>9} {:>9} {:>9}",
        "node", "prim", "vertex", "x", "y", "z", "nx", "ny", "nz"
    )?;
    for p in posed {
        for (i, v) in p.positions.iter().enumerate() {
            write!(
                out,
                "{:>5} {:>4} {:>7} {:>14.6} {:>14.6} {:>14.6}",
                p.node, p.primitive, i, v.x, v.y, v.z
            )?;
            match p.normals.get(i) {
                Some(n) => writeln!(out, " {:>9.5} {:>9.5} {:>9.5}", n.x, n.y, n.z)?,
                None => writeln!(out)?,
            }
        }
    }
    Ok(())
}

/// `dest` for frame `f` of `n`: `dest` itself for one frame, else `<stem>_<f>.<ext>` beside
/// it, `f` with as many digits as the last frame's (at least four).
fn frame_path(dest: &Path, f: usize, n: usize) -> std::path::PathBuf {
    if n == 1 {
        return dest.to_path_buf();
    }
    let width = (n - 1).to_string().len().max(4);
    let stem = dest.file_stem().unwrap_or_default().to_string_lossy();
    let ext = dest.extension().unwrap_or_default().to_string_lossy();
    dest.with_file_name(format!("{stem}_{f:0width$}.{ext}"))
}

/// Runs `marey skin`.
pub fn run(
    path: &Path,
    clip: Option<&str>,
    frames: &crate::FrameArgs,
    method: &str,
    format: Option<Format>,
    dest: Option<&Path>,
    out: &mut impl Write,
) -> Result<()> {
    let method = marey_io::method_from_name(method).map_err(|m| user_error(path, m))?;
    let ext = match dest {
        Some(d) => Some(check_extension(d, &["obj", "ply", "glb", "gltf"])?),
        None => None,
    };
    let scene = load(path)?;
    if scene.meshes.is_empty() {
        return Err(user_error(path, "the file has no meshes to deform"));
    }
    let clip = pick_clip(&scene, path, clip)?;
    let times = frames.times(&scene, path, clip, 1e7)?;
    let posed = pose_surfaces(&scene, path, clip, &times, method)?;
    if let (Some(d), Some(ext)) = (dest, ext) {
        if marey_io::same_file(path, d) {
            return Err(user_error(d, "is the input file: refusing to overwrite it"));
        }
        let name = clip.map_or("(rest pose)".to_string(), |c| {
            scene.clips[c].name().to_string()
        });
        match ext.as_str() {
            "obj" | "ply" => {
                for (f, (frame, &t)) in posed.iter().zip(&times).enumerate() {
                    let bytes = if ext == "obj" {
                        obj(frame, path, &name, t).into_bytes()
                    } else {
                        ply(frame, path).into_bytes()
                    };
                    marey_io::write_atomic(&frame_path(d, f, times.len()), &bytes)
                        .map_err(crate::io_error)?;
                }
            }
            _ => {
                let frames: Vec<(f64, Vec<marey_io::PosedPrimitive<'_>>)> = posed
                    .iter()
                    .zip(&times)
                    .map(|(frame, &t)| {
                        let prims = frame
                            .iter()
                            .map(|p| marey_io::PosedPrimitive {
                                node: p.node,
                                primitive: p.primitive,
                                positions: &p.positions,
                                normals: &p.normals,
                            })
                            .collect();
                        (t, prims)
                    })
                    .collect();
                let w = marey_io::save_deformed(d, &scene, &frames, &Default::default())
                    .map_err(crate::io_error)?;
                for w in w {
                    eprintln!("marey: note: {}", w.replace('\n', " "));
                }
            }
        }
    }
    match (format, dest) {
        (Some(Format::Json), _) if times.len() == 1 => {
            out.write_all(json(&posed[0])?.as_bytes())?;
        }
        (Some(Format::Json), _) => {
            out.write_all(b"{\"frames\": [")?;
            for (f, (frame, t)) in posed.iter().zip(&times).enumerate() {
                let meshes = json(frame)?;
                let body = meshes.trim_end().trim_start_matches('{');
                let sep = if f > 0 { ", " } else { "" };
                write!(out, "{sep}{{\"time\": {t}, {body}")?;
            }
            out.write_all(b"]}\n")?;
        }
        (Some(Format::Table), _) | (None, None) => {
            for (frame, t) in posed.iter().zip(&times) {
                if times.len() > 1 {
                    writeln!(out, "# time {t} s")?;
                }
                table(frame, out)?;
            }
        }
        (None, Some(_)) => {}
    }
    if let Some(d) = dest {
        let v: usize = posed[0].iter().map(|p| p.positions.len()).sum();
        let f: usize = posed[0].iter().map(|p| p.triangles.len()).sum();
        let span = times.last().unwrap_or(&0.0) - times.first().unwrap_or(&0.0);
        eprintln!(
            "{}; {}, {}, {}",
            written_line(d, scene.skeleton.num_joints(), times.len(), span),
            count(posed[0].len(), "primitive"),
            count(v, "vertex"),
            count(f, "triangle")
        );
    }
    Ok(())
}
