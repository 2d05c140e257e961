//! `marey skin`: every drawn mesh primitive of a glTF file deformed at one clip time, in world
//! space as a renderer draws it (skinned primitives by their skin, the node's own transform
//! ignored; others by their node's world matrix; morph targets applied first).
//!
//! JSON (stable): `{"meshes": [{"node": I, "primitive": K, "positions": [[x, y, z], ...],
//! "normals": [[x, y, z], ...]}]}`, one item per node and primitive in node order, `normals`
//! empty for a primitive without normals. `--out` writes Wavefront OBJ (one `o node_I_primitive_K`
//! object each, `v`, `vn`, 1-based `f`), ASCII PLY (every primitive merged; normals when all
//! have them) or `.glb` (one static mesh per primitive, single precision), atomically.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use anyhow::Result;
use marey::f64::Vec3;

use crate::{
    check_extension, check_time, clip_time, count, load, pick_clip, user_error, written_line,
    Format,
};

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

/// Every drawn primitive of `scene` at `time` of `clip` (rest pose for `None`) with `method`.
pub fn pose_surfaces(
    scene: &marey_io::Scene,
    path: &Path,
    clip: Option<usize>,
    time: f64,
    method: marey::f64::deform::Method,
) -> Result<Vec<Posed>> {
    let surfaces = scene.surfaces().map_err(|e| user_error(path, e))?;
    let clip = clip.map(|c| &scene.clips[c]);
    let mut out = Vec::with_capacity(surfaces.len());
    for s in &surfaces {
        let v = s.mesh.num_vertices();
        let mut positions = vec![Vec3::ZERO; v];
        let mut normals = vec![Vec3::ZERO; if s.mesh.normals().is_empty() { 0 } else { v }];
        s.deform_times(
            &scene.skeleton,
            clip,
            &[time],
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
        out.push(Posed {
            node: s.node,
            primitive: s.primitive,
            positions,
            normals,
            triangles: s.mesh.triangles().to_vec(),
        });
    }
    Ok(out)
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

/// Runs `marey skin`.
pub fn run(
    path: &Path,
    clip: Option<&str>,
    time: Option<f64>,
    method: &str,
    format: Option<Format>,
    dest: Option<&Path>,
    out: &mut impl Write,
) -> Result<()> {
    if let Some(t) = time {
        check_time(path, t)?;
    }
    let method = marey_io::method_from_name(method).map_err(|m| user_error(path, m))?;
    let ext = match dest {
        Some(d) => Some(check_extension(d, &["obj", "ply", "glb"])?),
        None => None,
    };
    let scene = load(path)?;
    if scene.meshes.is_empty() {
        return Err(user_error(path, "the file has no meshes to deform"));
    }
    let clip = pick_clip(&scene, path, clip)?;
    let time = clip_time(&scene, path, clip, time)?;
    let posed = pose_surfaces(&scene, path, clip, time, method)?;
    if let (Some(d), Some(ext)) = (dest, ext) {
        let name = clip.map_or("(rest pose)".to_string(), |c| {
            scene.clips[c].name().to_string()
        });
        let bytes = match ext.as_str() {
            "obj" => obj(&posed, path, &name, time).into_bytes(),
            "ply" => ply(&posed, path).into_bytes(),
            _ => {
                let names: Vec<String> = posed
                    .iter()
                    .map(|p| format!("node_{}_primitive_{}", p.node, p.primitive))
                    .collect();
                let meshes: Vec<marey_io::StaticMesh<'_>> = posed
                    .iter()
                    .zip(&names)
                    .map(|(p, name)| marey_io::StaticMesh {
                        name,
                        positions: &p.positions,
                        normals: &p.normals,
                        triangles: &p.triangles,
                    })
                    .collect();
                marey_io::static_meshes_to_glb(&meshes, d).map_err(crate::io_error)?
            }
        };
        marey_io::write_atomic(d, &bytes).map_err(crate::io_error)?;
    }
    match (format, dest) {
        (Some(Format::Json), _) => out.write_all(json(&posed)?.as_bytes())?,
        (Some(Format::Table), _) | (None, None) => table(&posed, out)?,
        (None, Some(_)) => {}
    }
    if let Some(d) = dest {
        let v: usize = posed.iter().map(|p| p.positions.len()).sum();
        let f: usize = posed.iter().map(|p| p.triangles.len()).sum();
        eprintln!(
            "{}; {}, {}, {}",
            written_line(d, scene.skeleton.num_joints(), 1, 0.0),
            count(posed.len(), "primitive"),
            count(v, "vertex"),
            count(f, "triangle")
        );
    }
    Ok(())
}
