//! The glTF document a [`Scene`](crate::Scene) was read from, and writing it back with new
//! animations: everything marey does not change (meshes, materials, textures, images, cameras,
//! skins, extras, extensions, the scenes) is copied as it was read.
//!
//! What changes on the way out:
//! - `animations` are written afresh from the scene's clips (morph weight tracks included);
//! - a node's rest transform is rewritten only when the skeleton's differs from the file's;
//! - every buffer is repacked into one (the `.glb`'s BIN chunk, or one `.bin` / data URI for a
//!   `.gltf`), each buffer view keeping its alignment; images stored as files beside the source
//!   or as data URIs are embedded as buffer views, so the output does not depend on where it is
//!   written (an image that cannot be read keeps its `uri`, with a warning);
//! - the accessors and buffer views that only the old animations used are dropped (when the
//!   document uses no extension that could refer to them), so the validator finds no unused data.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use marey::f64::anim::{Clip, Skeleton, Skin, Transform};
use marey::f64::{Mat4, Quat, Vec3};
use serde_json::{json, Map, Value};

use super::accessor::buffer_bytes;
use super::write::{animations, Builder};
use crate::error::{Error, Result};

/// A glTF file as read: its JSON and its GLB binary chunk, kept so that a save can write back
/// what marey does not change. Cheap to share (scenes hold it in an `Arc`).
#[derive(Clone, PartialEq, Eq)]
pub struct GltfDocument {
    path: PathBuf,
    json: Vec<u8>,
    bin: Option<Vec<u8>>,
}

impl std::fmt::Debug for GltfDocument {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GltfDocument")
            .field("path", &self.path)
            .field("json_bytes", &self.json.len())
            .field("bin_bytes", &self.bin.as_ref().map(Vec::len))
            .finish()
    }
}

/// Extensions that refer to no accessor or buffer view (or only where this module looks:
/// `EXT_mesh_gpu_instancing`); with any other, nothing is dropped or renumbered.
const SAFE_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
    "KHR_texture_basisu",
    "KHR_xmp_json_ld",
    "EXT_texture_webp",
    "EXT_texture_avif",
    "EXT_mesh_gpu_instancing",
];

impl GltfDocument {
    pub(crate) fn new(path: &Path, json: &[u8], bin: Option<&[u8]>) -> Self {
        GltfDocument {
            path: path.to_path_buf(),
            json: json.to_vec(),
            bin: bin.map(<[u8]>::to_vec),
        }
    }

    /// The file it was read from (relative URIs resolve against its folder).
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The items of array `key` of `v`, if it has one (without adding a `null` member, as indexing
/// a `Value` mutably would).
fn items_mut<'a>(v: &'a mut Value, key: &str) -> impl Iterator<Item = &'a mut Value> {
    v.get_mut(key)
        .and_then(Value::as_array_mut)
        .into_iter()
        .flatten()
}

/// `value` as an index.
fn index(v: &Value) -> Option<usize> {
    v.as_u64().and_then(|i| usize::try_from(i).ok())
}

fn floats<const N: usize>(v: Option<&Value>, default: [f64; N]) -> [f64; N] {
    let mut out = default;
    if let Some(a) = v.and_then(Value::as_array) {
        for (o, x) in out.iter_mut().zip(a) {
            *o = x.as_f64().unwrap_or(f64::NAN);
        }
    }
    out
}

/// Whether the skeleton's rest transform is the node's (to single precision).
fn same_rest(node: &Map<String, Value>, rest: &Transform) -> bool {
    let close = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-6 * x.abs().max(y.abs()).max(1.0))
    };
    if let Some(m) = node.get("matrix") {
        let m: [f64; 16] = floats(Some(m), [f64::NAN; 16]);
        let r = Mat4::from_scale_rotation_translation(rest.scale, rest.rotation, rest.translation);
        return close(&m, &r.to_cols_array());
    }
    let t = floats(node.get("translation"), [0.0; 3]);
    let s = floats(node.get("scale"), [1.0; 3]);
    let q = Quat::from_array(floats(node.get("rotation"), [0.0, 0.0, 0.0, 1.0]));
    let q = if q.is_finite() && q.length() > 0.0 {
        q.normalize()
    } else {
        q
    };
    let r = rest.rotation.normalize();
    let sign = if q.dot(r) < 0.0 { -1.0 } else { 1.0 };
    close(&t, &rest.translation.to_array())
        && close(&s, &rest.scale.to_array())
        && close(&(q * sign).to_array(), &r.to_array())
}

/// Writes `rest` as the node's `translation`, `rotation`, `scale` (single precision, defaults
/// left out), replacing a `matrix`.
fn set_rest(node: &mut Map<String, Value>, rest: &Transform) {
    for k in ["matrix", "translation", "rotation", "scale"] {
        node.remove(k);
    }
    let f = |v: &[f64]| Value::from(v.iter().map(|&x| f64::from(x as f32)).collect::<Vec<_>>());
    if rest.translation != Vec3::ZERO {
        node.insert("translation".into(), f(&rest.translation.to_array()));
    }
    let r = rest.rotation.normalize();
    if r != Quat::IDENTITY {
        node.insert("rotation".into(), f(&r.to_array()));
    }
    if rest.scale != Vec3::ONE {
        node.insert("scale".into(), f(&rest.scale.to_array()));
    }
}

/// Why `root` is not the document of this skeleton and these skins, if it is not (no skins at
/// all is taken as the file's).
fn mismatch(root: &Value, skeleton: &Skeleton, skins: &[Skin]) -> Option<String> {
    let nodes = root["nodes"].as_array().map_or(&[][..], Vec::as_slice);
    if nodes.len() != skeleton.num_joints() {
        return Some(format!(
            "the skeleton has {} joints, the file {} nodes",
            skeleton.num_joints(),
            nodes.len()
        ));
    }
    let mut parent = vec![None; nodes.len()];
    for (i, n) in nodes.iter().enumerate() {
        for c in n["children"].as_array().into_iter().flatten() {
            if let Some(c) = index(c).filter(|&c| c < parent.len()) {
                parent[c] = Some(i);
            }
        }
    }
    for (raw, n) in nodes.iter().enumerate() {
        let j = skeleton.from_raw_index(raw)?;
        let name = n["name"].as_str().unwrap_or("");
        if skeleton.name(j).unwrap_or("") != name {
            return Some(format!("node {raw} is named {name:?} in the file"));
        }
        if skeleton.parent(j).map(|p| skeleton.raw_index(p)) != parent[raw] {
            return Some(format!("node {raw} has another parent in the file"));
        }
    }
    let file_skins = root["skins"].as_array().map_or(&[][..], Vec::as_slice);
    if skins.is_empty() {
        // No skins given (a clip saved with its skeleton alone): the file's are kept.
        return None;
    }
    if file_skins.len() != skins.len() {
        return Some(format!(
            "{} skins, the file has {}",
            skins.len(),
            file_skins.len()
        ));
    }
    for (si, (s, f)) in skins.iter().zip(file_skins).enumerate() {
        let ours: Vec<usize> = s.joints().iter().map(|&j| skeleton.raw_index(j)).collect();
        let theirs: Vec<usize> = f["joints"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(index)
            .collect();
        if ours != theirs {
            return Some(format!("skin {si} has other joints than in the file"));
        }
    }
    None
}

/// Every accessor index the document refers to (the places [`for_each_accessor_ref`] visits).
fn accessors_in_use(root: &Value) -> BTreeSet<usize> {
    let mut used = BTreeSet::new();
    let mut copy = root.clone();
    for_each_accessor_ref(&mut copy, &mut |v| used.extend(index(v)));
    used
}

/// Every accessor reference of the document: meshes (attributes, indices, morph targets), skins,
/// animation samplers and GPU instancing.
fn for_each_accessor_ref(root: &mut Value, f: &mut dyn FnMut(&mut Value)) {
    let map = |m: &mut Value, f: &mut dyn FnMut(&mut Value)| {
        for v in m.as_object_mut().into_iter().flat_map(|o| o.values_mut()) {
            f(v);
        }
    };
    for mesh in items_mut(root, "meshes") {
        for p in items_mut(mesh, "primitives") {
            if let Some(a) = p.get_mut("attributes") {
                map(a, f);
            }
            if let Some(i) = p.get_mut("indices") {
                f(i);
            }
            for t in items_mut(p, "targets") {
                map(t, f);
            }
        }
    }
    for s in items_mut(root, "skins") {
        if let Some(i) = s.get_mut("inverseBindMatrices") {
            f(i);
        }
    }
    for a in items_mut(root, "animations") {
        for s in items_mut(a, "samplers") {
            for k in ["input", "output"] {
                if let Some(i) = s.get_mut(k) {
                    f(i);
                }
            }
        }
    }
    for n in items_mut(root, "nodes") {
        if let Some(inst) = n.pointer_mut("/extensions/EXT_mesh_gpu_instancing/attributes") {
            map(inst, f);
        }
    }
}

/// The image's MIME type from its file name, for the types glTF and its extensions allow.
fn mime_of(uri: &str) -> Option<&'static str> {
    let ext = uri.rsplit('.').next()?.to_ascii_lowercase();
    Some(match ext.as_str() {
        "png" => "image/png",
        "jpg" | "jpeg" => "image/jpeg",
        "webp" => "image/webp",
        "ktx2" => "image/ktx2",
        "avif" => "image/avif",
        _ => return None,
    })
}

/// A document being rewritten: its JSON, and every buffer view's bytes in one buffer (`b`,
/// whose `accessors` and `views` are the document's, same indices) to which new data is
/// appended.
struct Open {
    root: Value,
    b: Builder,
    warnings: Vec<String>,
}

/// Parses `doc` and moves its buffer views into one buffer (each keeping its alignment), and
/// its images stored as files or data URIs into buffer views.
fn open(doc: &GltfDocument) -> Result<Open> {
    let src = doc.path.as_path();
    let mut root: Value = serde_json::from_slice(&doc.json)
        .map_err(|e| Error::gltf(src, "", format!("not valid JSON: {e}")))?;
    if !root.is_object() {
        return Err(Error::gltf(src, "", "the document is not a JSON object"));
    }
    let mut warnings = Vec::new();
    let file = src.display();
    let buffers = root["buffers"].as_array().cloned().unwrap_or_default();
    let mut loaded: Vec<Option<Vec<u8>>> = vec![None; buffers.len()];
    let mut b = Builder {
        bin: Vec::new(),
        views: Vec::new(),
        accessors: root["accessors"].as_array().cloned().unwrap_or_default(),
    };
    let views = root["bufferViews"].as_array().cloned().unwrap_or_default();
    for (vi, v) in views.iter().enumerate() {
        let ptr = format!("/bufferViews/{vi}");
        let bad = |m: String| Error::gltf(src, ptr.clone(), m);
        let bi = index(&v["buffer"])
            .filter(|&i| i < buffers.len())
            .ok_or_else(|| bad("no valid `buffer`".into()))?;
        if loaded[bi].is_none() {
            let buf = &buffers[bi];
            loaded[bi] = Some(buffer_bytes(
                src,
                bi,
                buf["uri"].as_str(),
                buf["byteLength"].as_u64().unwrap_or(0),
                doc.bin.as_deref(),
            )?);
        }
        let data = loaded[bi].as_deref().unwrap_or(&[]);
        let start = v["byteOffset"].as_u64().unwrap_or(0) as usize;
        let len = v["byteLength"].as_u64().unwrap_or(0) as usize;
        let bytes = start
            .checked_add(len)
            .and_then(|end| data.get(start..end))
            .ok_or_else(|| {
                bad(format!(
                    "byteOffset {start} + byteLength {len} exceeds its buffer's {} bytes",
                    data.len()
                ))
            })?;
        let new = b.view(bytes, start);
        let mut out = v.clone();
        out["buffer"] = json!(0);
        out["byteOffset"] = b.views[new]["byteOffset"].clone();
        b.views[new] = out;
    }

    let dir = src.parent().unwrap_or(Path::new("."));
    for (ii, im) in items_mut(&mut root, "images").enumerate() {
        let Some(uri) = im["uri"].as_str().map(str::to_string) else {
            continue;
        };
        let (bytes, mime) = if let Some(rest) = uri.strip_prefix("data:") {
            let (head, body) = rest.split_once(',').unwrap_or((rest, ""));
            let bytes = if head.ends_with(";base64") {
                crate::base64::decode(body.as_bytes())
                    .map_err(|k| format!("invalid base64 at character {} of the data", k + 1))
            } else {
                Ok(crate::base64::percent_decode(body).into_bytes())
            };
            let mime = head.trim_end_matches(";base64");
            (bytes, Some(mime.to_string()))
        } else {
            let rel = crate::base64::percent_decode(&uri);
            let file = dir.join(&rel);
            let bytes =
                std::fs::read(&file).map_err(|e| format!("cannot read {} ({e})", file.display()));
            (bytes, mime_of(&rel).map(str::to_string))
        };
        let mime = im["mimeType"].as_str().map(str::to_string).or(mime);
        match (bytes, mime) {
            (Ok(bytes), Some(mime)) if !mime.is_empty() => {
                let v = b.view(&bytes, 0);
                let o = im.as_object_mut().expect("images are objects");
                o.remove("uri");
                o.insert("bufferView".into(), json!(v));
                o.insert("mimeType".into(), json!(mime));
            }
            (Err(e), _) => {
                warnings.push(format!("{file}: /images/{ii}: {e}; its uri is kept as is"))
            }
            (Ok(_), _) => warnings.push(format!(
                "{file}: /images/{ii}: unknown image type of {uri:?}; its uri is kept as is"
            )),
        }
    }
    Ok(Open { root, b, warnings })
}

/// Takes the old animations out of the document, with a warning for each channel marey does
/// not read (an extension's target), which goes with them.
fn drop_animations(o: &mut Open, src: &Path) {
    for (ai, a) in o.root["animations"]
        .as_array()
        .into_iter()
        .flatten()
        .enumerate()
    {
        for (ci, c) in a["channels"].as_array().into_iter().flatten().enumerate() {
            let p = c["target"]["path"].as_str().unwrap_or("");
            if !matches!(p, "translation" | "rotation" | "scale" | "weights") {
                o.warnings.push(format!(
                    "{}: /animations/{ai}/channels/{ci}: target path {p:?} is not kept \
                     (animations are rewritten from the clips)",
                    src.display()
                ));
            }
        }
    }
    if let Some(m) = o.root.as_object_mut() {
        m.remove("animations");
    }
}

/// Finishes an [`Open`] document: drops the accessors nothing refers to any more and the buffer
/// views only they used (unless an extension marey does not know could refer to them), renumbers
/// the references, and packs the remaining views into the one buffer.
fn close(o: Open) -> (Value, Vec<u8>, Vec<String>) {
    let Open {
        mut root,
        b,
        warnings,
    } = o;
    let safe = root["extensionsUsed"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
        .all(|e| e.starts_with("KHR_materials_") || SAFE_EXTENSIONS.contains(&e));
    let n_acc = b.accessors.len();
    let keep_acc: Vec<bool> = if safe {
        let used = accessors_in_use(&root);
        (0..n_acc).map(|i| used.contains(&i)).collect()
    } else {
        vec![true; n_acc]
    };
    let acc_views = |a: &Value| {
        [
            index(&a["bufferView"]),
            index(&a["sparse"]["indices"]["bufferView"]),
            index(&a["sparse"]["values"]["bufferView"]),
        ]
        .into_iter()
        .flatten()
    };
    let mut keep_view = vec![!safe; b.views.len()];
    for (a, _) in b.accessors.iter().zip(&keep_acc).filter(|(_, &k)| k) {
        for v in acc_views(a) {
            if let Some(k) = keep_view.get_mut(v) {
                *k = true;
            }
        }
    }
    for im in root["images"].as_array().into_iter().flatten() {
        if let Some(k) = index(&im["bufferView"]).and_then(|v| keep_view.get_mut(v)) {
            *k = true;
        }
    }
    let renumber = |keep: &[bool]| -> Vec<Option<usize>> {
        let mut next = 0;
        keep.iter()
            .map(|&k| {
                k.then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect()
    };
    let acc_map = renumber(&keep_acc);
    let view_map = renumber(&keep_view);
    let remap = |map: &[Option<usize>], v: &mut Value| {
        if let Some(new) = index(v).and_then(|i| map.get(i).copied().flatten()) {
            *v = json!(new);
        }
    };

    let mut out = Builder {
        bin: Vec::new(),
        views: Vec::new(),
        accessors: Vec::new(),
    };
    for (vi, v) in b.views.iter().enumerate() {
        if !keep_view[vi] {
            continue;
        }
        let start = v["byteOffset"].as_u64().unwrap_or(0) as usize;
        let len = v["byteLength"].as_u64().unwrap_or(0) as usize;
        let new = out.view(&b.bin[start..start + len], start);
        let mut v = v.clone();
        v["byteOffset"] = out.views[new]["byteOffset"].clone();
        out.views[new] = v;
    }
    for (ai, mut a) in b.accessors.into_iter().enumerate() {
        if !keep_acc[ai] {
            continue;
        }
        for ptr in [
            "/bufferView",
            "/sparse/indices/bufferView",
            "/sparse/values/bufferView",
        ] {
            if let Some(slot) = a.pointer_mut(ptr) {
                remap(&view_map, slot);
            }
        }
        out.accessors.push(a);
    }
    for im in items_mut(&mut root, "images") {
        if let Some(v) = im.get_mut("bufferView") {
            remap(&view_map, v);
        }
    }
    for_each_accessor_ref(&mut root, &mut |v| remap(&acc_map, v));

    let o = root.as_object_mut().expect("checked on opening");
    for (k, v) in [("accessors", out.accessors), ("bufferViews", out.views)] {
        o.remove(k);
        if !v.is_empty() {
            o.insert(k.into(), Value::from(v));
        }
    }
    o.remove("buffers");
    if !out.bin.is_empty() {
        o.insert("buffers".into(), json!([{ "byteLength": out.bin.len() }]));
    }
    (root, out.bin, warnings)
}

/// What [`rebuild`] made.
pub(crate) enum Rebuilt {
    /// The document, its one binary buffer, and the warnings.
    Document(Value, Vec<u8>, Vec<String>),
    /// The skeleton or skins are not the document's, for this reason.
    NotTheFile(String),
}

/// The document of `doc` with the animations replaced by `clips` and the rest poses by
/// `skeleton`'s, and its one binary buffer (see the module documentation);
/// [`Rebuilt::NotTheFile`] with the reason when `skeleton` or `skins` are not the document's (a
/// different hierarchy, names or skin joints): the caller then writes a fresh document.
pub(crate) fn rebuild(
    doc: &GltfDocument,
    skeleton: &Skeleton,
    clips: &[Clip],
    skins: &[Skin],
) -> Result<Rebuilt> {
    let src = doc.path.as_path();
    let mut o = open(doc)?;
    if let Some(why) = mismatch(&o.root, skeleton, skins) {
        return Ok(Rebuilt::NotTheFile(why));
    }
    drop_animations(&mut o, src);
    for (raw, n) in items_mut(&mut o.root, "nodes").enumerate() {
        let Some(j) = skeleton.from_raw_index(raw) else {
            continue;
        };
        let rest = skeleton.rest_pose()[j];
        if let Some(node) = n.as_object_mut() {
            if !same_rest(node, &rest) {
                if !rest.is_finite() {
                    return Err(Error::unsupported(
                        src,
                        format!("joint {raw}: rest pose is not finite"),
                    ));
                }
                set_rest(node, &rest);
            }
        }
    }
    let anims = animations(&mut o.b, skeleton, clips, true, &mut o.warnings)?;
    if !anims.is_empty() {
        o.root["animations"] = Value::from(anims);
    }
    let (root, bin, warnings) = close(o);
    Ok(Rebuilt::Document(root, bin, warnings))
}

/// One drawn primitive of a frame, posed: world-space positions and unit normals (empty when
/// the primitive has none), as [`Surface::deform_times`](crate::Surface::deform_times) gives
/// them.
#[derive(Clone, Copy, Debug)]
pub struct PosedPrimitive<'a> {
    /// The node that draws it (glTF node index).
    pub node: usize,
    /// The primitive's index in the node's mesh.
    pub primitive: usize,
    /// World-space positions, one per vertex of the primitive.
    pub positions: &'a [Vec3],
    /// World-space unit normals, one per vertex, or empty.
    pub normals: &'a [Vec3],
}

/// The document of `doc` with its drawn primitives replaced by posed ones: for each frame
/// (time, primitives), one mesh per drawing node whose primitives keep every attribute, the
/// indices, material, mode and extras of the source's, with `POSITION` and `NORMAL` the posed
/// ones; skins, joint influences, morph targets (applied) and tangents (not deformed) are left
/// out. The nodes are flat, in world space. With several frames, each frame's nodes hang under
/// a group node made visible (scale 1, else 0) by a STEP animation during its frame: vertex
/// animation without morph targets, which every glTF viewer plays.
/// Errors name `dest`, the file being written.
pub(crate) fn deformed(
    doc: &GltfDocument,
    frames: &[(f64, Vec<PosedPrimitive<'_>>)],
    dest: &Path,
) -> Result<(Value, Vec<u8>, Vec<String>)> {
    let src = doc.path.as_path();
    let mut o = open(doc)?;
    let nodes = o.root["nodes"].as_array().cloned().unwrap_or_default();
    let meshes = o.root["meshes"].as_array().cloned().unwrap_or_default();
    let mut out_nodes: Vec<Value> = Vec::new();
    let mut out_meshes: Vec<Value> = Vec::new();
    let mut roots = Vec::new();
    let mut dropped = BTreeSet::new();
    let f32s = |v: &[Vec3]| -> Vec<f32> {
        v.iter()
            .flat_map(|p| p.to_array().map(|x| x as f32))
            .collect()
    };
    for (f, (time, posed)) in frames.iter().enumerate() {
        let mut children = Vec::new();
        let mut k = 0;
        while k < posed.len() {
            let node = posed[k].node;
            let end = k + posed[k..].iter().take_while(|p| p.node == node).count();
            let bad = |m: String| Error::unsupported(dest, format!("frame {f}, node {node}: {m}"));
            let sn = nodes.get(node).ok_or_else(|| bad("no such node".into()))?;
            let sm = index(&sn["mesh"])
                .and_then(|m| meshes.get(m))
                .ok_or_else(|| bad("draws no mesh".into()))?;
            let mut prims = Vec::new();
            for p in &posed[k..end] {
                let mut sp = sm["primitives"]
                    .get(p.primitive)
                    .cloned()
                    .ok_or_else(|| bad(format!("no primitive {}", p.primitive)))?;
                let count = index(&sp["attributes"]["POSITION"])
                    .and_then(|a| o.b.accessors.get(a))
                    .and_then(|a| a["count"].as_u64());
                if count != Some(p.positions.len() as u64)
                    || !(p.normals.is_empty() || p.normals.len() == p.positions.len())
                {
                    return Err(bad(format!(
                        "primitive {}: {} posed positions and {} normals, expected {} of each \
                         (or no normals)",
                        p.primitive,
                        p.positions.len(),
                        p.normals.len(),
                        count.unwrap_or(0)
                    )));
                }
                if p.positions.iter().chain(p.normals).any(|v| !v.is_finite()) {
                    return Err(bad(format!(
                        "primitive {}: a posed vertex is not finite",
                        p.primitive
                    )));
                }
                let attrs = sp["attributes"].as_object_mut().expect("has POSITION");
                attrs.retain(|name, _| {
                    let gone = name == "TANGENT"
                        || name.starts_with("JOINTS_")
                        || name.starts_with("WEIGHTS_");
                    if gone {
                        dropped.insert(name.clone());
                    }
                    !gone && name != "POSITION" && name != "NORMAL"
                });
                let pos = o.b.accessor(&f32s(p.positions), "VEC3", 3, true);
                o.b.views.last_mut().expect("just added")["target"] = json!(34962);
                attrs.insert("POSITION".into(), json!(pos));
                if !p.normals.is_empty() {
                    let n = o.b.accessor(&f32s(p.normals), "VEC3", 3, false);
                    o.b.views.last_mut().expect("just added")["target"] = json!(34962);
                    attrs.insert("NORMAL".into(), json!(n));
                }
                if let Some(m) = sp.as_object_mut() {
                    if m.remove("targets").is_some() {
                        dropped.insert("morph targets".to_string());
                    }
                }
                prims.push(sp);
            }
            let mut mesh = serde_json::Map::new();
            let mut n = serde_json::Map::new();
            for (from, to) in [(sm, &mut mesh), (sn, &mut n)] {
                for key in ["name", "extras"] {
                    if let Some(v) = from.get(key) {
                        to.insert(key.into(), v.clone());
                    }
                }
            }
            mesh.insert("primitives".into(), Value::from(prims));
            out_meshes.push(Value::Object(mesh));
            n.insert("mesh".into(), json!(out_meshes.len() - 1));
            out_nodes.push(Value::Object(n));
            children.push(out_nodes.len() - 1);
            k = end;
        }
        if frames.len() == 1 {
            roots = children;
        } else {
            out_nodes.push(json!({"name": format!("frame {f} ({time} s)"), "children": children}));
            roots.push(out_nodes.len() - 1);
        }
    }
    let mut anims = Vec::new();
    if frames.len() > 1 {
        let times: Vec<f64> = frames.iter().map(|(t, _)| *t).collect();
        let (mut samplers, mut channels) = (Vec::new(), Vec::new());
        for (f, &group) in roots.iter().enumerate() {
            // Keys where the frame appears and where it goes: hidden before (from the first
            // frame's time), shown during, hidden from the next frame on.
            let mut keys: Vec<(f64, f32)> = Vec::new();
            if f > 0 {
                keys.push((times[0], 0.0));
            }
            keys.push((times[f], 1.0));
            if f + 1 < times.len() {
                keys.push((times[f + 1], 0.0));
            }
            let t: Vec<f32> = keys.iter().map(|k| k.0 as f32).collect();
            if t.windows(2).any(|w| w[1] <= w[0]) {
                return Err(Error::unsupported(
                    dest,
                    format!("frame times {times:?} are not increasing in single precision"),
                ));
            }
            let v: Vec<f32> = keys.iter().flat_map(|k| [k.1; 3]).collect();
            let input = o.b.accessor(&t, "SCALAR", 1, true);
            let output = o.b.accessor(&v, "VEC3", 3, false);
            samplers.push(json!({"input": input, "output": output, "interpolation": "STEP"}));
            channels.push(json!({"sampler": f, "target": {"node": group, "path": "scale"}}));
        }
        anims.push(json!({"name": "frames", "samplers": samplers, "channels": channels}));
    }
    let root = o.root.as_object_mut().expect("checked on opening");
    for k in [
        "animations",
        "skins",
        "cameras",
        "nodes",
        "meshes",
        "scenes",
        "scene",
    ] {
        root.remove(k);
    }
    root.insert("nodes".into(), Value::from(out_nodes));
    root.insert("meshes".into(), Value::from(out_meshes));
    root.insert("scenes".into(), json!([{ "nodes": roots }]));
    root.insert("scene".into(), json!(0));
    if !anims.is_empty() {
        root.insert("animations".into(), Value::from(anims));
    }
    if !dropped.is_empty() {
        let list: Vec<String> = dropped.into_iter().collect();
        o.warnings.push(format!(
            "{}: the posed meshes leave out {} (applied, or not deformed by marey)",
            src.display(),
            list.join(", ")
        ));
    }
    Ok(close(o))
}
