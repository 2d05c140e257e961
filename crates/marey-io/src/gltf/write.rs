//! glTF 2.0 export: nodes from a skeleton, animations from clips, skins, as `.glb` or `.gltf`.

use std::path::{Path, PathBuf};

use marey::f64::anim::{Clip, Interpolation, Skeleton, Skin, Track};
use marey::f64::{Quat, Vec3};
use serde_json::{json, Map, Value};

use crate::error::{Error, Result};

/// Options of [`save_gltf`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GltfWriteOptions {
    /// For `.gltf`: put the binary data in a base64 data URI inside the JSON instead of a `.bin`
    /// file beside it. Ignored for `.glb`.
    pub embed: bool,
}

/// The document being built: JSON arrays and the one binary buffer (buffer 0).
pub(super) struct Builder {
    pub(super) bin: Vec<u8>,
    pub(super) views: Vec<Value>,
    pub(super) accessors: Vec<Value>,
}

impl Builder {
    /// Appends `bytes` as one buffer view (no target) starting at an offset congruent to `align`
    /// modulo 4 (a copied view keeps its old offset's alignment); returns the view's index.
    pub(super) fn view(&mut self, bytes: &[u8], align: usize) -> usize {
        while self.bin.len() % 4 != align % 4 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.views.push(json!({
            "buffer": 0,
            "byteOffset": offset,
            "byteLength": bytes.len(),
        }));
        self.views.len() - 1
    }

    /// Appends `values` (f32) as one buffer view and one FLOAT accessor of `ty`; min/max when
    /// asked (animation inputs must have them).
    pub(super) fn accessor(
        &mut self,
        values: &[f32],
        ty: &str,
        comps: usize,
        minmax: bool,
    ) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.view(&bytes, 0);
        let mut a = Map::new();
        a.insert("bufferView".into(), json!(self.views.len() - 1));
        a.insert("componentType".into(), json!(5126));
        a.insert("count".into(), json!(values.len() / comps));
        a.insert("type".into(), json!(ty));
        if minmax && !values.is_empty() {
            let mut lo = vec![f32::INFINITY; comps];
            let mut hi = vec![f32::NEG_INFINITY; comps];
            for e in values.chunks_exact(comps) {
                for c in 0..comps {
                    lo[c] = lo[c].min(e[c]);
                    hi[c] = hi[c].max(e[c]);
                }
            }
            let f = |v: Vec<f32>| Value::from(v.into_iter().map(f64::from).collect::<Vec<f64>>());
            a.insert("min".into(), f(lo));
            a.insert("max".into(), f(hi));
        }
        self.accessors.push(Value::Object(a));
        self.accessors.len() - 1
    }
}

fn interp_name(i: Interpolation) -> &'static str {
    match i {
        Interpolation::Step => "STEP",
        Interpolation::Linear => "LINEAR",
        Interpolation::CubicSpline => "CUBICSPLINE",
    }
}

/// Times as f32, checked to stay strictly increasing and non-negative after rounding.
fn times_f32(times: &[f64], what: &str) -> std::result::Result<Vec<f32>, String> {
    let t: Vec<f32> = times.iter().map(|&x| x as f32).collect();
    if let Some(k) = t
        .iter()
        .position(|x| x.is_sign_negative() && *x != 0.0 || !x.is_finite())
    {
        return Err(format!(
            "{what}: key time {} is negative or not finite (glTF needs times >= 0)",
            times[k]
        ));
    }
    if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(format!(
            "{what}: key times {} and {} are equal in single precision",
            times[k],
            times[k + 1]
        ));
    }
    Ok(t)
}

/// The JSON document and binary buffer of a skeleton, its clips and skins. Node `i` of the file is
/// raw joint `i` of `skeleton` (so a skeleton read from glTF keeps its node indices). Returns the
/// warnings (morph weight tracks are not written: there are no meshes for them).
fn build(
    skeleton: &Skeleton,
    clips: &[Clip],
    skins: &[Skin],
    generator: &str,
) -> Result<(Value, Vec<u8>, Vec<String>)> {
    let path = Path::new("<gltf>");
    let n = skeleton.num_joints();
    let mut b = Builder {
        bin: Vec::new(),
        views: Vec::new(),
        accessors: Vec::new(),
    };
    let mut warnings = Vec::new();

    let mut nodes = Vec::with_capacity(n);
    for raw in 0..n {
        let j = skeleton.from_raw_index(raw).ok_or_else(|| {
            Error::unsupported(
                path,
                format!("raw joint {raw} is missing from the skeleton"),
            )
        })?;
        let rest = skeleton.rest_pose()[j];
        let mut node = Map::new();
        if let Some(name) = skeleton.name(j).filter(|s| !s.is_empty()) {
            node.insert("name".into(), json!(name));
        }
        let children: Vec<usize> = skeleton
            .children(j)
            .map(|c| skeleton.raw_index(c))
            .collect();
        if !children.is_empty() {
            node.insert("children".into(), json!(children));
        }
        if !rest.is_finite() {
            return Err(Error::unsupported(
                path,
                format!("joint {raw}: rest pose is not finite"),
            ));
        }
        let f =
            |v: &[f64]| Value::from(v.iter().map(|&x| f64::from(x as f32)).collect::<Vec<f64>>());
        if rest.translation != Vec3::ZERO {
            node.insert("translation".into(), f(&rest.translation.to_array()));
        }
        let r = rest.rotation.normalize();
        if r != Quat::IDENTITY {
            node.insert("rotation".into(), f(&unit_f32(r).map(f64::from)));
        }
        if rest.scale != Vec3::ONE {
            node.insert("scale".into(), f(&rest.scale.to_array()));
        }
        nodes.push(Value::Object(node));
    }
    let roots: Vec<usize> = (0..n)
        .filter(|&j| skeleton.parent(j).is_none())
        .map(|j| skeleton.raw_index(j))
        .collect();

    let animations = animations(&mut b, skeleton, clips, false, &mut warnings)?;

    let mut skins_json = Vec::new();
    for (si, s) in skins.iter().enumerate() {
        if s.joints().is_empty() {
            warnings.push(format!("skin {si}: no joints; not written"));
            continue;
        }
        if let Some(&bad) = s.joints().iter().find(|&&j| j >= n) {
            return Err(Error::unsupported(
                path,
                format!("skin {si}: joint {bad} is not in the skeleton"),
            ));
        }
        let mats: Vec<f32> = s
            .inverse_bind_matrices()
            .iter()
            .flat_map(|m| m.to_cols_array().map(|x| x as f32))
            .collect();
        let ibm = b.accessor(&mats, "MAT4", 16, false);
        let mut o = Map::new();
        if !s.name().is_empty() {
            o.insert("name".into(), json!(s.name()));
        }
        o.insert("inverseBindMatrices".into(), json!(ibm));
        o.insert(
            "joints".into(),
            json!(s
                .joints()
                .iter()
                .map(|&j| skeleton.raw_index(j))
                .collect::<Vec<_>>()),
        );
        skins_json.push(Value::Object(o));
    }

    let mut doc = Map::new();
    doc.insert(
        "asset".into(),
        json!({"version": "2.0", "generator": generator}),
    );
    doc.insert("scene".into(), json!(0));
    doc.insert(
        "scenes".into(),
        if roots.is_empty() {
            json!([{}])
        } else {
            json!([{ "nodes": roots }])
        },
    );
    if !nodes.is_empty() {
        doc.insert("nodes".into(), Value::from(nodes));
    }
    if !animations.is_empty() {
        doc.insert("animations".into(), Value::from(animations));
    }
    if !skins_json.is_empty() {
        doc.insert("skins".into(), Value::from(skins_json));
    }
    if !b.accessors.is_empty() {
        doc.insert("accessors".into(), Value::from(b.accessors));
        doc.insert("bufferViews".into(), Value::from(b.views));
        doc.insert("buffers".into(), json!([{ "byteLength": b.bin.len() }]));
    }
    Ok((Value::Object(doc), b.bin, warnings))
}

/// The `animations` array of `clips`, their keys appended to `b`: node `i` is raw joint `i` of
/// `skeleton`. Morph weight tracks are written when `with_morph` (the document has the meshes
/// they drive), else reported in `warnings`; clips without tracks are reported and left out.
pub(super) fn animations(
    b: &mut Builder,
    skeleton: &Skeleton,
    clips: &[Clip],
    with_morph: bool,
    warnings: &mut Vec<String>,
) -> Result<Vec<Value>> {
    let path = Path::new("<gltf>");
    let n = skeleton.num_joints();
    let mut animations = Vec::new();
    for (ci, clip) in clips.iter().enumerate() {
        let mut samplers = Vec::new();
        let mut channels = Vec::new();
        let what = format!("clip {ci} ({:?})", clip.name());
        // Channels with the same key times share one input accessor, as exporters write them
        // (Fox: one per clip instead of 21).
        let mut inputs: std::collections::HashMap<Vec<u32>, usize> = Default::default();
        let mut add = |b: &mut Builder,
                       times: &[f64],
                       values: Vec<f32>,
                       ty: &str,
                       comps: usize,
                       ip: Interpolation,
                       node: usize,
                       target: &str|
         -> Result<()> {
            let t = times_f32(times, &what).map_err(|m| Error::unsupported(path, m))?;
            let bits: Vec<u32> = t.iter().map(|x| x.to_bits()).collect();
            let input = *inputs
                .entry(bits)
                .or_insert_with(|| b.accessor(&t, "SCALAR", 1, true));
            let output = b.accessor(&values, ty, comps, false);
            samplers
                .push(json!({"input": input, "output": output, "interpolation": interp_name(ip)}));
            channels.push(
                json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": target}}),
            );
            Ok(())
        };
        for j in 0..clip.num_joints().min(n) {
            let node = skeleton.raw_index(j);
            if let Some(tr) = clip.translation(j) {
                add(
                    b,
                    tr.times(),
                    vec3s(tr),
                    "VEC3",
                    3,
                    tr.interpolation(),
                    node,
                    "translation",
                )?;
            }
            if let Some(tr) = clip.rotation(j) {
                let per = tr.interpolation().values_per_key();
                let vals: Vec<f32> = tr
                    .values()
                    .iter()
                    .enumerate()
                    .flat_map(|(k, q)| {
                        // Key values are unit (re-normalised after rounding to f32, so the
                        // validator's unit check holds); CUBICSPLINE tangents are written as is.
                        if per == 1 || k % 3 == 1 {
                            unit_f32(*q)
                        } else {
                            q.to_array().map(|x| x as f32)
                        }
                    })
                    .collect();
                add(
                    b,
                    tr.times(),
                    vals,
                    "VEC4",
                    4,
                    tr.interpolation(),
                    node,
                    "rotation",
                )?;
            }
            if let Some(tr) = clip.scale(j) {
                add(
                    b,
                    tr.times(),
                    vec3s(tr),
                    "VEC3",
                    3,
                    tr.interpolation(),
                    node,
                    "scale",
                )?;
            }
        }
        if with_morph {
            for m in clip.morph_tracks() {
                let values: Vec<f32> = m.values().iter().map(|&x| x as f32).collect();
                add(
                    b,
                    m.times(),
                    values,
                    "SCALAR",
                    1,
                    m.interpolation(),
                    m.node,
                    "weights",
                )?;
            }
        } else if !clip.morph_tracks().is_empty() {
            warnings.push(format!(
                "{what}: {} morph weight tracks not written (the nodes have no meshes here)",
                clip.morph_tracks().len()
            ));
        }
        if channels.is_empty() {
            warnings.push(format!(
                "{what}: no tracks; not written (glTF animations need a channel)"
            ));
            continue;
        }
        let mut a = Map::new();
        if !clip.name().is_empty() {
            a.insert("name".into(), json!(clip.name()));
        }
        a.insert("samplers".into(), Value::from(samplers));
        a.insert("channels".into(), Value::from(channels));
        animations.push(Value::Object(a));
    }
    Ok(animations)
}

fn vec3s(tr: &Track<Vec3>) -> Vec<f32> {
    tr.values()
        .iter()
        .flat_map(|v| v.to_array().map(|x| x as f32))
        .collect()
}

/// The quaternion rounded to f32 and normalised there (so that its f32 norm is 1 to rounding).
fn unit_f32(q: Quat) -> [f32; 4] {
    let q = q.normalize();
    let a = q.to_array().map(|x| x as f32);
    let n = a.iter().map(|x| x * x).sum::<f32>().sqrt();
    a.map(|x| x / n)
}

/// A `.glb` file's bytes: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros).
///
/// # Errors
/// As [`save_gltf`].
pub fn to_glb(
    skeleton: &Skeleton,
    clips: &[Clip],
    skins: &[Skin],
) -> Result<(Vec<u8>, Vec<String>)> {
    let (doc, bin, warnings) = build(skeleton, clips, skins, "marey-io")?;
    let out = container(&doc, bin);
    Ok((out, warnings))
}

/// The GLB container of a document and its binary buffer.
pub(crate) fn container(doc: &Value, bin: Vec<u8>) -> Vec<u8> {
    let mut js = serde_json::to_vec(doc).unwrap_or_default();
    while js.len() & 3 != 0 {
        js.push(b' ');
    }
    let mut binp = bin;
    let has_bin = !binp.is_empty();
    while binp.len() & 3 != 0 {
        binp.push(0);
    }
    let total = 12 + 8 + js.len() + if has_bin { 8 + binp.len() } else { 0 };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(js.len() as u32).to_le_bytes());
    out.extend_from_slice(&0x4E4F_534Au32.to_le_bytes());
    out.extend_from_slice(&js);
    if has_bin {
        out.extend_from_slice(&(binp.len() as u32).to_le_bytes());
        out.extend_from_slice(&0x004E_4942u32.to_le_bytes());
        out.extend_from_slice(&binp);
    }
    out
}

/// Writes `skeleton` (as nodes: node `i` = raw joint `i`), `clips` (as animations) and `skins`
/// to `path`: `.glb` gives one binary file, `.gltf` a JSON file plus `<stem>.bin` beside it (or
/// a data URI with [`GltfWriteOptions::embed`]). Every file is written atomically (the `.bin`
/// before the `.gltf`). Values are stored as f32, as glTF requires; rotation keys are unit in
/// f32. Returns warnings for what could not be written (morph weight tracks, empty clips).
///
/// # Errors
/// [`Error::Unsupported`] for another extension, key times that are negative or collapse in
/// single precision, non-finite rest poses; [`Error::Io`] when writing fails.
pub fn save_gltf(
    path: impl AsRef<Path>,
    skeleton: &Skeleton,
    clips: &[Clip],
    skins: &[Skin],
    options: &GltfWriteOptions,
) -> Result<Vec<String>> {
    let path = path.as_ref();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let relabel = |e: Error| match e {
        Error::Unsupported { message, .. } => Error::unsupported(path, message),
        other => other,
    };
    if !matches!(ext.as_deref(), Some("glb" | "gltf")) {
        return Err(Error::unsupported(
            path,
            "expected a .gltf or .glb file name",
        ));
    }
    let (doc, bin, w) = build(skeleton, clips, skins, "marey-io").map_err(relabel)?;
    write_document(path, doc, bin, options)?;
    Ok(w)
}

/// Writes a document and its one binary buffer to `path`: `.glb` as one file, `.gltf` with the
/// buffer in `<stem>.bin` beside it (or a data URI with [`GltfWriteOptions::embed`]), each file
/// atomically, the `.bin` first.
///
/// # Errors
/// [`Error::Unsupported`] for another extension; [`Error::Io`] when writing fails.
pub(crate) fn write_document(
    path: &Path,
    mut doc: Value,
    bin: Vec<u8>,
    options: &GltfWriteOptions,
) -> Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("glb") => crate::atomic::write_atomic(path, &container(&doc, bin)),
        Some("gltf") => {
            let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
            if !bin.is_empty() {
                let uri = if options.embed {
                    format!(
                        "data:application/octet-stream;base64,{}",
                        crate::base64::encode(&bin)
                    )
                } else {
                    let stem = path
                        .file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_else(|| "buffer".into());
                    let name = format!("{stem}.bin");
                    files.push((path.with_file_name(&name), bin));
                    percent_encode(&name)
                };
                doc["buffers"][0]["uri"] = json!(uri);
            }
            let text = serde_json::to_vec_pretty(&doc).unwrap_or_default();
            files.push((path.to_path_buf(), text));
            crate::atomic::write_all_atomic(&files)
        }
        _ => Err(Error::unsupported(
            path,
            "expected a .gltf or .glb file name",
        )),
    }
}

fn percent_encode(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}
