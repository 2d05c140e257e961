//! glTF meshes: attributes, triangles, every set of joint influences and morph targets, each
//! accessor's type, component type, count and values checked against the spec (§3.7.2).

use std::collections::BTreeMap;
use std::path::Path;

use gltf::json;
use json::accessor::{ComponentType, Type};
use json::mesh::{Mode, Semantic};
use json::validation::Checked;
use marey::f64::anim::Skin;

use super::accessor::{self, Buffers};
use crate::error::{Error, Result};
use crate::mesh::{Influences, Mesh, MorphTarget, Primitive, Topology, WEIGHT_SUM_TOLERANCE};
use crate::scene::MeshInstance;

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
        let n = components(want);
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

    /// Every `JOINTS_n`/`WEIGHTS_n` set into `prim.influences`, weights normalised; `JOINTS_0`
    /// and `WEIGHTS_0` as stored into `prim.joints` and `prim.weights`.
    fn influences(
        &mut self,
        prim: &mut Primitive,
        joints: &BTreeMap<u32, json::Index<json::Accessor>>,
        weights: &BTreeMap<u32, json::Index<json::Accessor>>,
        aptr: &str,
    ) -> Result<()> {
        let vc = prim.vertex_count;
        for (set, other, (name, missing)) in [
            (joints, weights, ("JOINTS", "WEIGHTS")),
            (weights, joints, ("WEIGHTS", "JOINTS")),
        ] {
            for (k, &n) in set.keys().enumerate() {
                if n as usize != k {
                    return Err(self.err(
                        &format!("{aptr}/{name}_{n}"),
                        format!("{name}_{n} without {name}_{k}: sets must be numbered from 0 without gaps"),
                    ));
                }
                if !other.contains_key(&n) {
                    return Err(self.err(
                        &format!("{aptr}/{name}_{n}"),
                        format!("{name}_{n} without {missing}_{n}"),
                    ));
                }
            }
        }
        let sets = joints.len();
        if sets == 0 {
            return Ok(());
        }
        let k = 4 * sets;
        let mut inf = Influences {
            per_vertex: k,
            joints: vec![0; vc * k],
            weights: vec![0.0; vc * k],
        };
        for s in 0..sets as u32 {
            let jptr = format!("{aptr}/JOINTS_{s}");
            let wptr = format!("{aptr}/WEIGHTS_{s}");
            let ja = joints[&s].value();
            let j = self.read(ja, &jptr, Type::Vec4, JOINTS_U32, Some(vc))?;
            if self
                .read_format(ja)
                .is_some_and(|c| !JOINTS.iter().any(|f| f.0 == c))
            {
                self.warnings.push(format!(
                    "{}: {jptr}: UNSIGNED_INT joint indices (glTF 2.0 allows UNSIGNED_BYTE and \
                     UNSIGNED_SHORT); accepted",
                    self.path.display()
                ));
            }
            let w = self.read(weights[&s].value(), &wptr, Type::Vec4, WEIGHTS, Some(vc))?;
            if let Some(i) = w.iter().position(|&x| x < 0.0) {
                return Err(self.err(
                    &wptr,
                    format!(
                        "vertex {} has the weight {}: weights must not be negative",
                        i / 4,
                        w[i]
                    ),
                ));
            }
            let s = s as usize;
            for v in 0..vc {
                for c in 0..4 {
                    inf.joints[v * k + 4 * s + c] = j[4 * v + c] as u32;
                    inf.weights[v * k + 4 * s + c] = w[4 * v + c];
                }
            }
            if s == 0 {
                prim.joints = j
                    .chunks_exact(4)
                    .map(|c| [c[0] as u32, c[1] as u32, c[2] as u32, c[3] as u32])
                    .collect();
                prim.weights = w
                    .chunks_exact(4)
                    .map(|c| [c[0], c[1], c[2], c[3]])
                    .collect();
            }
        }
        prim.influences = inf;
        Ok(())
    }

    /// `prim.triangles` from the `indices` accessor (or `0, 1, 2, ...`) and the mode.
    fn triangles(
        &mut self,
        prim: &mut Primitive,
        p: &json::mesh::Primitive,
        pptr: &str,
    ) -> Result<()> {
        let Checked::Valid(mode) = p.mode else {
            return Err(self.err(&format!("{pptr}/mode"), "unknown mode: expected 0 to 6"));
        };
        prim.topology = match mode {
            Mode::Triangles => Topology::Triangles,
            Mode::TriangleStrip => Topology::TriangleStrip,
            Mode::TriangleFan => Topology::TriangleFan,
            Mode::Points => Topology::Points,
            Mode::Lines => Topology::Lines,
            Mode::LineLoop => Topology::LineLoop,
            Mode::LineStrip => Topology::LineStrip,
        };
        let vc = prim.vertex_count;
        let iptr = format!("{pptr}/indices");
        let idx: Vec<u32> = match p.indices {
            Some(a) => {
                let v = self.read(a.value(), &iptr, Type::Scalar, INDICES, None)?;
                if let Some(k) = v.iter().position(|&i| i >= vc as f64) {
                    return Err(self.err(
                        &iptr,
                        format!(
                            "index {k} is {}: expected below the vertex count {vc}",
                            v[k]
                        ),
                    ));
                }
                v.into_iter().map(|i| i as u32).collect()
            }
            None => (0..vc as u32).collect(),
        };
        if !prim.topology.is_triangles() {
            return Ok(());
        }
        let n = idx.len();
        let what = if p.indices.is_some() {
            "indices"
        } else {
            "vertices"
        };
        let bad = match prim.topology {
            Topology::Triangles => !n.is_multiple_of(3),
            _ => n != 0 && n < 3,
        };
        if bad {
            let ptr = if p.indices.is_some() {
                iptr
            } else {
                format!("{pptr}/attributes")
            };
            return Err(self.err(
                &ptr,
                format!(
                    "{n} {what} for mode {}: expected {}",
                    prim.topology.name(),
                    if prim.topology == Topology::Triangles {
                        "a multiple of 3"
                    } else {
                        "0 or at least 3"
                    }
                ),
            ));
        }
        let nt = n.saturating_sub(2);
        prim.triangles = match prim.topology {
            Topology::Triangles => idx.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            // §3.7.2.1: p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}.
            Topology::TriangleStrip => (0..nt)
                .map(|i| [idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]])
                .collect(),
            // p_i = {v_{i+1}, v_{i+2}, v_0}.
            _ => (0..nt).map(|i| [idx[i + 1], idx[i + 2], idx[0]]).collect(),
        };
        Ok(())
    }
}

fn components(t: Type) -> usize {
    match t {
        Type::Scalar => 1,
        Type::Vec2 => 2,
        Type::Vec3 => 3,
        Type::Vec4 | Type::Mat2 => 4,
        Type::Mat3 => 9,
        Type::Mat4 => 16,
    }
}

/// Normalises each vertex's weights to sum 1 (a vertex summing to 0 gets weight 1 on its first
/// joint), reporting the vertices whose stored sum was off.
fn normalise(prim: &mut Primitive, ptr: &str, file: &str, warnings: &mut Vec<String>) {
    let k = prim.influences.per_vertex;
    if k == 0 {
        return;
    }
    let (mut off, mut zero, mut worst) = (0usize, 0usize, (1.0f64, 0usize));
    for (v, w) in prim.influences.weights.chunks_exact_mut(k).enumerate() {
        let sum: f64 = w.iter().sum();
        if (sum - 1.0).abs() > WEIGHT_SUM_TOLERANCE {
            off += 1;
            if (sum - 1.0).abs() > (worst.0 - 1.0).abs() {
                worst = (sum, v);
            }
        }
        if sum > 0.0 {
            w.iter_mut().for_each(|x| *x /= sum);
        } else {
            zero += 1;
            w[0] = 1.0;
        }
    }
    if off > 0 {
        let zeros = if zero > 0 {
            format!("; {zero} of them sum to 0 and are bound to their first joint")
        } else {
            String::new()
        };
        warnings.push(format!(
            "{file}: {ptr}: {off} of {} vertices have weights that do not sum to 1 (worst: vertex {} \
             sums to {:.6}){zeros}; normalised",
            prim.vertex_count, worst.1, worst.0
        ));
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

/// Checks the joint indices of skinned primitives against the skins they are drawn with: an
/// index with a non-zero weight past the skin's joints is an error; one with zero weight is
/// replaced by 0 (reported).
pub(crate) fn check_joints(
    path: &Path,
    meshes: &mut [Mesh],
    instances: &[MeshInstance],
    skins: &[Skin],
    file: &str,
    warnings: &mut Vec<String>,
) -> Result<()> {
    for inst in instances {
        let (Some(si), Some(mesh)) = (inst.skin, meshes.get_mut(inst.mesh)) else {
            continue;
        };
        let Some(skin) = skins.get(si) else { continue };
        let nj = skin.joints().len();
        for (pi, p) in mesh.primitives.iter_mut().enumerate() {
            let k = p.influences.per_vertex;
            let mut fixed = 0;
            let inf = &mut p.influences;
            for (i, (j, &w)) in inf.joints.iter_mut().zip(&inf.weights).enumerate() {
                if (*j as usize) < nj {
                    continue;
                }
                if w != 0.0 {
                    return Err(Error::gltf(
                        path,
                        format!("/meshes/{}/primitives/{pi}/attributes/JOINTS_{}", inst.mesh, i % k / 4),
                        format!(
                            "vertex {} uses joint {j} with weight {w}, but skin {si} (of node {}) has {nj} joints",
                            i / k,
                            inst.node
                        ),
                    ));
                }
                *j = 0;
                fixed += 1;
            }
            if fixed > 0 {
                for (j, x) in p
                    .joints
                    .iter_mut()
                    .flatten()
                    .zip(p.weights.iter().flatten())
                {
                    if *j as usize >= nj && *x == 0.0 {
                        *j = 0;
                    }
                }
                warnings.push(format!(
                    "{file}: /meshes/{}/primitives/{pi}: {fixed} zero-weight influences name joints past \
                     skin {si}'s {nj}; set to joint 0",
                    inst.mesh
                ));
            }
        }
    }
    Ok(())
}
