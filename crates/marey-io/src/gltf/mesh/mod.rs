//! glTF meshes: attributes, triangles, every set of joint influences and morph targets, each
//! accessor's type, component type, count and values checked against the spec (§3.7.2).
//! Joint influences are in [`influences`], triangles in [`triangles`].

mod influences;
mod triangles;

pub(crate) use influences::check_joints;
use influences::normalise;

use std::collections::BTreeMap;
use std::path::Path;

use gltf::json;
use json::accessor::{ComponentType, Type};
use json::mesh::Semantic;
use json::validation::Checked;

use super::accessor::{self, Buffers};
use crate::error::{Error, Result};
use crate::mesh::{Mesh, MorphTarget, Primitive};

/// Accessor formats: component types with whether they must be `normalized`.
type Formats = &'static [(ComponentType, bool)];

const FLOAT: Formats = &[(ComponentType::F32, false)];
const WEIGHTS: Formats = &[
    (ComponentType::F32, false),
    (ComponentType::U8, true),
    (ComponentType::U16, true),
];
const JOINTS: Formats = &[(ComponentType::U8, false), (ComponentType::U16, false)];
// Not glTF 2.0, but unambiguous (Magnum's tests use it): accepted with a warning.
const JOINTS_U32: Formats = &[
    (ComponentType::U8, false),
    (ComponentType::U16, false),
    (ComponentType::U32, false),
];
const INDICES: Formats = &[
    (ComponentType::U8, false),
    (ComponentType::U16, false),
    (ComponentType::U32, false),
];
// KHR_mesh_quantization's additions.
const Q_POSITION: Formats = &[
    (ComponentType::F32, false),
    (ComponentType::I8, false),
    (ComponentType::I8, true),
    (ComponentType::U8, false),
    (ComponentType::U8, true),
    (ComponentType::I16, false),
    (ComponentType::I16, true),
    (ComponentType::U16, false),
    (ComponentType::U16, true),
];
const Q_DIRECTION: Formats = &[
    (ComponentType::F32, false),
    (ComponentType::I8, true),
    (ComponentType::I16, true),
];
const Q_DELTA: Formats = &[
    (ComponentType::F32, false),
    (ComponentType::I8, false),
    (ComponentType::I8, true),
    (ComponentType::I16, false),
    (ComponentType::I16, true),
];

fn ct_name(c: ComponentType) -> &'static str {
    match c {
        ComponentType::I8 => "BYTE",
        ComponentType::U8 => "UNSIGNED_BYTE",
        ComponentType::I16 => "SHORT",
        ComponentType::U16 => "UNSIGNED_SHORT",
        ComponentType::U32 => "UNSIGNED_INT",
        ComponentType::F32 => "FLOAT",
    }
}

/// Reads the meshes' data.
struct Reader<'r, 'a> {
    path: &'a Path,
    root: &'a json::Root,
    buffers: &'r mut Buffers<'a>,
    quantized: bool,
    warnings: &'r mut Vec<String>,
}

impl Reader<'_, '_> {
    fn read_format(&self, acc: usize) -> Option<ComponentType> {
        match self.root.accessors.get(acc)?.component_type {
            Checked::Valid(c) => Some(c.0),
            Checked::Invalid => None,
        }
    }

    fn err(&self, ptr: &str, msg: impl Into<String>) -> Error {
        Error::gltf(self.path, ptr, msg)
    }

    /// Accessor `acc` (referred to at `ptr`) as `count` elements of type `want` in one of
    /// `formats`, every value finite.
    fn read(
        &mut self,
        acc: usize,
        ptr: &str,
        want: Type,
        formats: Formats,
        count: Option<usize>,
    ) -> Result<Vec<f64>> {
        let normalized = self.root.accessors.get(acc).is_some_and(|a| a.normalized);
        let (d, t, ct) = accessor::read(self.buffers, acc, ptr)?;
        let ok = formats
            .iter()
            .any(|&(c, n)| c == ct && (n == normalized || c == ComponentType::F32));
        if t != want || !ok {
            let allowed: Vec<String> = formats
                .iter()
                .map(|&(c, n)| format!("{}{}", ct_name(c), if n { " normalized" } else { "" }))
                .collect();
            return Err(self.err(
                ptr,
                format!(
                    "accessor {acc} is {} of {}{}: expected {} of {}",
                    accessor::type_name(t),
                    ct_name(ct),
                    if normalized { " normalized" } else { "" },
                    accessor::type_name(want),
                    allowed.join(", ")
                ),
            ));
        }
        let n = accessor::components(want);
        let found = d.values.len() / n;
        if let Some(c) = count.filter(|&c| c != found) {
            return Err(self.err(
                ptr,
                format!("accessor {acc} has {found} elements: expected {c}, one per vertex"),
            ));
        }
        if let Some(k) = d.values.iter().position(|v| !v.is_finite()) {
            return Err(self.err(
                ptr,
                format!(
                    "accessor {acc}: element {} has the value {}",
                    k / n,
                    d.values[k]
                ),
            ));
        }
        Ok(d.values)
    }

    fn primitive(&mut self, p: &json::mesh::Primitive, pptr: &str) -> Result<Primitive> {
        let aptr = format!("{pptr}/attributes");
        let root = self.root;
        let count_of = |a: &json::Index<json::Accessor>| {
            root.accessors
                .get(a.value())
                .map_or(0, |a| a.count.0 as usize)
        };
        let mut joints = BTreeMap::new();
        let mut weights = BTreeMap::new();
        let (mut position, mut normal, mut tangent) = (None, None, None);
        for (sem, acc) in &p.attributes {
            match sem {
                Checked::Valid(Semantic::Positions) => position = Some(*acc),
                Checked::Valid(Semantic::Normals) => normal = Some(*acc),
                Checked::Valid(Semantic::Tangents) => tangent = Some(*acc),
                Checked::Valid(Semantic::Joints(n)) => drop(joints.insert(*n, *acc)),
                Checked::Valid(Semantic::Weights(n)) => drop(weights.insert(*n, *acc)),
                _ => {}
            }
        }
        let vc = position
            .as_ref()
            .or_else(|| p.attributes.values().next())
            .map_or(0, count_of);
        if u32::try_from(vc).is_err() {
            return Err(self.err(&aptr, format!("{vc} vertices: at most 2^32 - 1 supported")));
        }
        let mut prim = Primitive {
            vertex_count: vc,
            ..Primitive::default()
        };
        let (pos_f, dir_f) = if self.quantized {
            (Q_POSITION, Q_DIRECTION)
        } else {
            (FLOAT, FLOAT)
        };
        if let Some(a) = position {
            let v = self.read(
                a.value(),
                &format!("{aptr}/POSITION"),
                Type::Vec3,
                pos_f,
                Some(vc),
            )?;
            prim.positions = v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        }
        if let Some(a) = normal {
            let v = self.read(
                a.value(),
                &format!("{aptr}/NORMAL"),
                Type::Vec3,
                dir_f,
                Some(vc),
            )?;
            prim.normals = v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        }
        if let Some(a) = tangent {
            let v = self.read(
                a.value(),
                &format!("{aptr}/TANGENT"),
                Type::Vec4,
                dir_f,
                Some(vc),
            )?;
            prim.tangents = v
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect();
        }
        self.influences(&mut prim, &joints, &weights, &aptr)?;
        self.triangles(&mut prim, p, pptr)?;
        if let Some(targets) = &p.targets {
            let qd = if self.quantized { Q_DELTA } else { FLOAT };
            let qn = if self.quantized { Q_DIRECTION } else { FLOAT };
            for (ti, t) in targets.iter().enumerate() {
                let tptr = format!("{pptr}/targets/{ti}");
                let mut target = MorphTarget::default();
                let vec3 = |r: &mut Self, a: Option<json::Index<json::Accessor>>, name, f| {
                    a.map_or(Ok(Vec::new()), |a| {
                        r.read(
                            a.value(),
                            &format!("{tptr}/{name}"),
                            Type::Vec3,
                            f,
                            Some(vc),
                        )
                        .map(|v| v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
                    })
                };
                target.positions = vec3(self, t.positions, "POSITION", qd)?;
                target.normals = vec3(self, t.normals, "NORMAL", qn)?;
                target.tangents = vec3(self, t.tangents, "TANGENT", qn)?;
                prim.targets.push(target);
            }
        }
        prim.morph_targets = prim.targets.len();
        Ok(prim)
    }
}

/// Reads every mesh of the document.
pub(crate) fn read_meshes<'a>(
    path: &'a Path,
    root: &'a json::Root,
    buffers: &mut Buffers<'a>,
    file: &str,
    warnings: &mut Vec<String>,
) -> Result<Vec<Mesh>> {
    let quantized = root
        .extensions_used
        .iter()
        .any(|e| e == "KHR_mesh_quantization");
    let mut local = Vec::new();
    let mut r = Reader {
        path,
        root,
        buffers,
        quantized,
        warnings: &mut local,
    };
    let mut meshes = Vec::with_capacity(root.meshes.len());
    for (mi, m) in root.meshes.iter().enumerate() {
        let mptr = format!("/meshes/{mi}");
        let mut mesh = Mesh {
            name: m.name.clone().unwrap_or_default(),
            weights: m.weights.iter().flatten().map(|&w| f64::from(w)).collect(),
            ..Mesh::default()
        };
        for (pi, p) in m.primitives.iter().enumerate() {
            let pptr = format!("{mptr}/primitives/{pi}");
            let mut prim = r.primitive(p, &pptr)?;
            warnings.append(r.warnings);
            normalise(&mut prim, &pptr, file, warnings);
            if !prim.topology.is_triangles() {
                warnings.push(format!(
                    "{file}: {pptr}/mode: {}: no triangles (its vertices are still deformed)",
                    prim.topology.name()
                ));
            }
            mesh.primitives.push(prim);
        }
        let nt = mesh.num_targets();
        if let Some(pi) = mesh.primitives.iter().position(|p| p.morph_targets != nt) {
            return Err(r.err(
                &format!("{mptr}/primitives/{pi}/targets"),
                format!(
                    "{} morph targets where primitive 0 has {nt}: every primitive must have the same number",
                    mesh.primitives[pi].morph_targets
                ),
            ));
        }
        if !mesh.weights.is_empty() && mesh.weights.len() != nt {
            return Err(r.err(
                &format!("{mptr}/weights"),
                format!("{} weights for {nt} morph targets", mesh.weights.len()),
            ));
        }
        if let Some(k) = mesh.weights.iter().position(|w| !w.is_finite()) {
            return Err(r.err(
                &format!("{mptr}/weights/{k}"),
                format!("{}", mesh.weights[k]),
            ));
        }
        target_names(m, &mut mesh, &mptr, file, warnings);
        meshes.push(mesh);
    }
    Ok(meshes)
}

/// `mesh.extras.targetNames`, when it is one string per target.
fn target_names(
    m: &json::Mesh,
    mesh: &mut Mesh,
    mptr: &str,
    file: &str,
    warnings: &mut Vec<String>,
) {
    let Some(raw) = &m.extras else { return };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(raw.get()) else {
        return;
    };
    let Some(names) = v.get("targetNames") else {
        return;
    };
    let names: Option<Vec<String>> = names
        .as_array()
        .and_then(|a| a.iter().map(|n| n.as_str().map(str::to_owned)).collect());
    match names {
        Some(names) if names.len() == mesh.num_targets() => {
            for p in &mut mesh.primitives {
                for (t, n) in p.targets.iter_mut().zip(&names) {
                    t.name.clone_from(n);
                }
            }
            mesh.target_names = names;
        }
        _ => warnings.push(format!(
            "{file}: {mptr}/extras/targetNames: not one string per morph target ({}); ignored",
            mesh.num_targets()
        )),
    }
}
