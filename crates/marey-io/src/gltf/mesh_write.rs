//! Static meshes to `.glb`: deformed (posed) vertices baked into plain triangle meshes, one node
//! and one mesh per item, no transforms, skins or animations; the form the Khronos validator
//! asks for (POSITION with min/max, unit NORMAL, UNSIGNED_INT indices, targets set).

use marey::f64::Vec3;
use serde_json::{json, Value};

use super::write::container;
use crate::error::{Error, Result};

/// One static mesh: positions (and normals, empty or one per vertex) in the space the file
/// will show them in, and its triangles.
#[derive(Clone, Copy, Debug)]
pub struct StaticMesh<'a> {
    /// The node's and mesh's name.
    pub name: &'a str,
    /// Vertex positions.
    pub positions: &'a [Vec3],
    /// Unit normals, or empty.
    pub normals: &'a [Vec3],
    /// Triangles (vertex indices below `positions.len()`).
    pub triangles: &'a [[u32; 3]],
}

fn f32s(v: &[Vec3]) -> Vec<f32> {
    v.iter()
        .flat_map(|p| p.to_array().map(|x| x as f32))
        .collect()
}

/// The bytes of a `.glb` file holding `meshes` (stored in single precision, as glTF does).
///
/// # Errors
/// [`Error::Unsupported`] (naming `name`, the file this is for) for a mesh without vertices,
/// normals of another count, a triangle index past the vertices, or a non-finite coordinate.
pub fn static_meshes_to_glb(meshes: &[StaticMesh<'_>], name: &std::path::Path) -> Result<Vec<u8>> {
    let mut bin: Vec<u8> = Vec::new();
    let (mut views, mut accessors, mut nodes, mut gmeshes) = (vec![], vec![], vec![], vec![]);
    let mut push = |bin: &mut Vec<u8>, bytes: &[u8], target: u32, acc: Value| -> usize {
        let offset = bin.len();
        bin.extend_from_slice(bytes);
        while bin.len() & 3 != 0 {
            bin.push(0);
        }
        views.push(
            json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len(), "target": target}),
        );
        let mut acc = acc;
        acc["bufferView"] = json!(views.len() - 1);
        accessors.push(acc);
        accessors.len() - 1
    };
    for (i, m) in meshes.iter().enumerate() {
        let bad = |what: String| Error::unsupported(name, format!("mesh {i} ({}): {what}", m.name));
        let n = m.positions.len();
        if n == 0 {
            return Err(bad("no vertices".into()));
        }
        if !m.normals.is_empty() && m.normals.len() != n {
            return Err(bad(format!("{} normals for {n} vertices", m.normals.len())));
        }
        if m.positions.iter().chain(m.normals).any(|p| !p.is_finite()) {
            return Err(bad("a non-finite coordinate".into()));
        }
        if let Some(t) = m.triangles.iter().flatten().find(|&&t| t as usize >= n) {
            return Err(bad(format!("triangle index {t} past the {n} vertices")));
        }
        let p = f32s(m.positions);
        let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
        for c in p.chunks_exact(3) {
            for k in 0..3 {
                lo[k] = lo[k].min(c[k]);
                hi[k] = hi[k].max(c[k]);
            }
        }
        let bytes: Vec<u8> = p.iter().flat_map(|x| x.to_le_bytes()).collect();
        let pos = push(
            &mut bin,
            &bytes,
            34962,
            json!({"componentType": 5126, "count": n, "type": "VEC3", "min": lo, "max": hi}),
        );
        let mut attributes = json!({"POSITION": pos});
        if !m.normals.is_empty() {
            let nb: Vec<u8> = f32s(m.normals)
                .iter()
                .flat_map(|x| x.to_le_bytes())
                .collect();
            attributes["NORMAL"] = json!(push(
                &mut bin,
                &nb,
                34962,
                json!({"componentType": 5126, "count": n, "type": "VEC3"})
            ));
        }
        let mut prim = json!({"attributes": attributes, "mode": 4});
        if !m.triangles.is_empty() {
            let ib: Vec<u8> = m
                .triangles
                .iter()
                .flatten()
                .flat_map(|x| x.to_le_bytes())
                .collect();
            prim["indices"] = json!(push(
                &mut bin,
                &ib,
                34963,
                json!({"componentType": 5125, "count": 3 * m.triangles.len(), "type": "SCALAR"})
            ));
        }
        gmeshes.push(json!({"name": m.name, "primitives": [prim]}));
        nodes.push(json!({"name": m.name, "mesh": i}));
    }
    let mut doc = json!({
        "asset": {"version": "2.0", "generator": "marey-io"},
        "scene": 0,
        "scenes": [{"nodes": (0..meshes.len()).collect::<Vec<_>>()}],
        "nodes": nodes,
        "meshes": gmeshes,
    });
    if !bin.is_empty() {
        doc["buffers"] = json!([{"byteLength": bin.len()}]);
        doc["bufferViews"] = json!(views);
        doc["accessors"] = json!(accessors);
    }
    Ok(container(&doc, bin))
}
