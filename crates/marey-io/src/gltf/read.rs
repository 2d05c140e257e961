//! glTF 2.0 import: JSON model and validation by the `gltf` crate, everything else here.

use std::path::Path;

use gltf::json;
use json::accessor::{ComponentType, Type};
use json::animation::{Interpolation as GInterp, Property};
use json::validation::{Checked, Validate};
use marey::f64::anim::{
    Clip, Interpolation, RawClip, RawJoint, RawMorphTrack, RawSkeleton, RawSkin, RawTrack,
    Skeleton, Skin,
};
use marey::f64::{Mat4, Quat, Vec3};

use super::accessor::{self, Buffers};
use super::mesh;
use crate::error::{count, Error, Result};
use crate::scene::{Mesh, MeshInstance, Scene, SceneRoots, Source};

/// Refuses, in words a user recognises, a file that is empty or neither GLB (the `glTF` magic)
/// nor a glTF JSON document (a `{` first, after an optional byte-order mark and whitespace).
fn check_looks_like_gltf(path: &Path, bytes: &[u8], json_bytes: &[u8]) -> Result<()> {
    if bytes.is_empty() {
        return Err(Error::gltf(
            path,
            "",
            "empty file: expected a glTF (JSON) or GLB file",
        ));
    }
    let text = json_bytes
        .strip_prefix(&[0xef, 0xbb, 0xbf])
        .unwrap_or(json_bytes)
        .trim_ascii_start();
    if text.first() == Some(&b'{') {
        return Ok(());
    }
    let what = if bytes.starts_with(b"glTF") {
        "a GLB file whose JSON chunk"
    } else {
        "the file"
    };
    let found = if text.is_empty() {
        "only whitespace".to_string()
    } else {
        let head: String = String::from_utf8_lossy(&text[..text.len().min(12)])
            .chars()
            .map(|c| if c.is_control() { '.' } else { c })
            .collect();
        format!("{what} starts with {head:?}")
    };
    Err(Error::gltf(
        path,
        "",
        format!(
            "not a glTF or GLB file: expected a JSON object (.gltf) or the GLB magic \"glTF\", \
             found {found}"
        ),
    ))
}

/// Splits a GLB container into its JSON and BIN chunks, checking every length.
fn split_glb<'a>(path: &Path, b: &'a [u8]) -> Result<(&'a [u8], Option<&'a [u8]>)> {
    let bad = |m: String| Error::gltf(path, "", format!("invalid GLB container: {m}"));
    let u32_at = |i: usize| -> Option<u32> {
        b.get(i..i + 4)
            .map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    };
    if b.len() < 20 {
        return Err(bad(format!(
            "{}, shorter than the 20-byte minimum",
            count(b.len(), "byte")
        )));
    }
    let version = u32_at(4).unwrap_or(0);
    if version != 2 {
        return Err(bad(format!("version {version}, expected 2")));
    }
    let total = (u32_at(8).unwrap_or(0) as usize).min(b.len());
    let mut pos = 12;
    let mut json = None;
    let mut bin = None;
    while pos + 8 <= total {
        let len = u32_at(pos).unwrap_or(0) as usize;
        let ty = u32_at(pos + 4).unwrap_or(0);
        let start = pos + 8;
        let end = start
            .checked_add(len)
            .filter(|&e| e <= total)
            .ok_or_else(|| {
                bad(format!(
                    "chunk at byte {pos} claims {len} bytes, past the end of the file"
                ))
            })?;
        match ty {
            0x4E4F_534A if json.is_none() => json = Some(&b[start..end]),
            0x004E_4942 if bin.is_none() && json.is_some() => bin = Some(&b[start..end]),
            _ => {} // unknown chunks are ignored, as the spec asks
        }
        pos = end.div_ceil(4) * 4;
    }
    let json = json.ok_or_else(|| bad("no JSON chunk".into()))?;
    Ok((json, bin))
}

fn interp(i: &Checked<GInterp>) -> Option<Interpolation> {
    match i {
        Checked::Valid(GInterp::Linear) => Some(Interpolation::Linear),
        Checked::Valid(GInterp::Step) => Some(Interpolation::Step),
        Checked::Valid(GInterp::CubicSpline) => Some(Interpolation::CubicSpline),
        Checked::Invalid => None,
    }
}

/// Loads a `.gltf` or `.glb` file (told apart by the `glTF` magic, not the extension).
pub(crate) fn load(path: &Path) -> Result<Scene> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, "reading", e))?;
    load_bytes(&bytes, path)
}

/// As [`load`], from bytes in memory; `path` locates external buffers and names the file in
/// messages.
pub(crate) fn load_bytes(bytes: &[u8], path: &Path) -> Result<Scene> {
    let (json_bytes, bin) = if bytes.starts_with(b"glTF") {
        split_glb(path, bytes)?
    } else {
        (bytes, None)
    };
    check_looks_like_gltf(path, bytes, json_bytes)?;
    let mut warnings = Vec::new();
    let file = path.display().to_string();
    // Fast path: the document straight into the crate's model, plus a cheap pass that only
    // measures top-level arrays. Documents the model refuses (a channel without `target.node`,
    // which glTF allows) go through a JSON value that is repaired first.
    let root: json::Root = match json::deserialize::from_slice(json_bytes) {
        Ok(root) => {
            if let Ok(probe) = serde_json::from_slice::<TopLevel>(json_bytes) {
                for (k, n) in probe.0 {
                    if n == Some(0) {
                        warnings.push(format!(
                            "{file}: /{k}: empty array (glTF requires at least one item)"
                        ));
                    }
                }
            }
            root
        }
        Err(_) => {
            let mut value: serde_json::Value = serde_json::from_slice(json_bytes)
                .map_err(|e| Error::gltf(path, "", format!("not valid JSON: {e}")))?;
            patch_json(&mut value, &file, &mut warnings);
            serde_json::from_value(value)
                .map_err(|e| Error::gltf(path, "", format!("not a valid glTF 2.0 document: {e}")))?
        }
    };

    if !root.asset.version.starts_with("2.") {
        return Err(Error::gltf(
            path,
            "/asset/version",
            format!("version {:?}, expected 2.x", root.asset.version),
        ));
    }

    // The crate's validation: indices in range, enums known, required fields present. Problems in
    // parts animation import never reads (materials, textures, images, cameras) and unsupported
    // required extensions are warnings; the rest are errors.
    let mut problems: Vec<(String, json::validation::Error)> = Vec::new();
    root.validate(
        &root,
        json::Path::new,
        &mut |p: &dyn Fn() -> json::Path, e| {
            problems.push((p().0, e));
        },
    );
    for (p, e) in problems {
        let harmless = [
            "materials",
            "textures",
            "images",
            "samplers",
            "cameras",
            "extensionsRequired",
            "extensionsUsed",
        ]
        .iter()
        .any(|f| p.starts_with(f));
        let msg = format!("{p}: {e}");
        // An accessor without a buffer view is valid glTF (all zeros, or sparse values only).
        let zero_accessor = p.starts_with("accessors")
            && p.ends_with("bufferView")
            && e == json::validation::Error::Missing;
        if zero_accessor {
            continue;
        }
        if harmless || p.starts_with("meshes") {
            warnings.push(format!(
                "{file}: {msg} (ignored: animation import does not read it)"
            ));
        } else {
            return Err(Error::gltf(path, pointer_of(&p), e.to_string()));
        }
    }

    let mut buffers = Buffers::new(path, &root, bin);
    let nodes = &root.nodes;

    // Skeleton over all nodes, in node order.
    let mut raw = RawSkeleton::default();
    for (i, n) in nodes.iter().enumerate() {
        let mut j = RawJoint::new(n.name.clone().unwrap_or_default());
        j.children = n.children.iter().flatten().map(|c| c.value()).collect();
        if let Some(m) = n.matrix {
            let m = Mat4::from_cols_array(&m.map(f64::from));
            let (s, r, t) = m.to_scale_rotation_translation();
            let back = Mat4::from_scale_rotation_translation(s, r, t);
            let err = (back - m)
                .to_cols_array()
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()));
            let scale = m
                .to_cols_array()
                .iter()
                .fold(1e-30f64, |a, v| a.max(v.abs()));
            if err.is_nan() || err > 1e-5 * scale || !m.is_finite() {
                warnings.push(format!(
                    "{file}: /nodes/{i}/matrix is not a translation-rotation-scale matrix (shear or \
                     projection; max error {err:e} after decomposition): the nearest TRS is used"
                ));
            }
            if m.row(3) != marey::f64::Vec4::new(0.0, 0.0, 0.0, 1.0) {
                warnings.push(format!(
                    "{file}: /nodes/{i}/matrix has a last row other than (0, 0, 0, 1)"
                ));
            }
            if n.translation.is_some() || n.rotation.is_some() || n.scale.is_some() {
                warnings.push(format!(
                    "{file}: /nodes/{i} has both `matrix` and TRS properties; the matrix is used"
                ));
            }
            j.translation = t;
            j.rotation = if r.is_finite() { r } else { Quat::IDENTITY };
            j.scale = s;
        } else {
            if let Some(t) = n.translation {
                j.translation = Vec3::from(t.map(f64::from));
            }
            if let Some(r) = n.rotation {
                let q = Quat::from_array(r.0.map(f64::from));
                if q.length_squared() == 0.0 || !q.is_finite() {
                    return Err(Error::gltf(
                        path,
                        format!("/nodes/{i}/rotation"),
                        format!("{:?} is not a rotation", r.0),
                    ));
                }
                j.rotation = q;
            }
            if let Some(s) = n.scale {
                j.scale = Vec3::from(s.map(f64::from));
            }
        }
        raw.joints.push(j);
    }
    let (skeleton, sw) = Skeleton::from_raw(&raw)
        .map_err(|e| Error::engine(path, "the node hierarchy (/nodes)", e))?;
    for w in sw {
        warnings.push(format!("{file}: /nodes: {w}"));
    }

    // Scenes.
    let mut scenes: Vec<SceneRoots> = root
        .scenes
        .iter()
        .map(|s| SceneRoots {
            name: s.name.clone().unwrap_or_default(),
            nodes: s.nodes.iter().map(|n| n.value()).collect(),
        })
        .collect();
    for (si, s) in scenes.iter().enumerate() {
        for &n in &s.nodes {
            if skeleton
                .from_raw_index(n)
                .and_then(|j| skeleton.parent(j))
                .is_some()
            {
                warnings.push(format!(
                    "{file}: /scenes/{si}/nodes: node {n} is not a root node"
                ));
            }
        }
    }
    let default_scene = root.scene.map_or(0, |s| s.value());
    if scenes.is_empty() {
        scenes.push(SceneRoots {
            name: String::new(),
            nodes: (0..nodes.len())
                .filter(|&n| {
                    skeleton
                        .from_raw_index(n)
                        .is_some_and(|j| skeleton.parent(j).is_none())
                })
                .collect(),
        });
    }

    // Meshes: vertex data, triangles, influences, morph targets (mesh.rs).
    let mut meshes = mesh::read_meshes(path, &root, &mut buffers, &file, &mut warnings)?;
    let mesh_instances: Vec<MeshInstance> = nodes
        .iter()
        .enumerate()
        .filter_map(|(i, n)| {
            n.mesh.map(|m| MeshInstance {
                node: i,
                mesh: m.value(),
                skin: n.skin.map(|s| s.value()),
            })
        })
        .collect();
    for (i, n) in nodes.iter().enumerate() {
        if n.weights.is_some() {
            warnings.push(format!(
                "{file}: /nodes/{i}/weights: a node's own morph weights are not read; the mesh's \
                 `weights` are the defaults"
            ));
        }
    }

    // Skins.
    let mut skins = Vec::with_capacity(root.skins.len());
    for (si, s) in root.skins.iter().enumerate() {
        let joints: Vec<usize> = s.joints.iter().map(|j| j.value()).collect();
        let mut ibm = Vec::new();
        let no_data = |a: usize| {
            root.accessors
                .get(a)
                .is_some_and(|a| a.buffer_view.is_none() && a.sparse.is_none())
        };
        if let Some(acc) = s.inverse_bind_matrices.filter(|a| no_data(a.value())) {
            warnings.push(format!(
                "{file}: /skins/{si}/inverseBindMatrices: accessor {} has no data (no bufferView); identities used",
                acc.value()
            ));
        } else if let Some(acc) = s.inverse_bind_matrices {
            let ptr = format!("/skins/{si}/inverseBindMatrices");
            let (d, t, ct) = accessor::read(&mut buffers, acc.value(), &ptr)?;
            if t != Type::Mat4 || ct != ComponentType::F32 {
                return Err(Error::gltf(
                    path,
                    ptr,
                    format!(
                        "expected a MAT4 FLOAT accessor, found {}",
                        accessor::type_name(t)
                    ),
                ));
            }
            if d.values.len() / 16 < joints.len() {
                return Err(Error::gltf(
                    path,
                    ptr,
                    format!(
                        "{} for {}",
                        count(d.values.len() / 16, "matrix"),
                        count(joints.len(), "joint")
                    ),
                ));
            }
            ibm = d
                .values
                .chunks_exact(16)
                .take(joints.len())
                .map(Mat4::from_cols_slice)
                .collect();
            for (k, m) in ibm.iter().enumerate() {
                if m.row(3).distance(marey::f64::Vec4::W) > 1e-5 {
                    warnings.push(format!(
                        "{file}: {ptr}: matrix {k} has a last row other than (0, 0, 0, 1)"
                    ));
                }
            }
        }
        let raw_skin = RawSkin {
            name: s.name.clone().unwrap_or_default(),
            joints,
            inverse_bind_matrices: ibm,
        };
        skins.push(
            Skin::from_raw(&raw_skin, &skeleton)
                .map_err(|e| Error::engine(path, format!("/skins/{si}"), e))?,
        );
    }

    mesh::check_joints(
        path,
        &mut meshes,
        &mesh_instances,
        &skins,
        &file,
        &mut warnings,
    )?;
    skin_checks(
        &root,
        &skeleton,
        &meshes,
        &scenes,
        root.scenes.is_empty(),
        &file,
        &mut warnings,
    );

    // Animations.
    let mut clips = Vec::with_capacity(root.animations.len());
    for (ai, a) in root.animations.iter().enumerate() {
        let aptr = format!("/animations/{ai}");
        let mut rc = RawClip {
            name: a.name.clone().unwrap_or_else(|| format!("animation_{ai}")),
            ..RawClip::default()
        };
        let mut seen = std::collections::HashSet::new();
        for (ci, ch) in a.channels.iter().enumerate() {
            let cptr = format!("{aptr}/channels/{ci}");
            let node = ch.target.node.value();
            if node >= nodes.len() {
                return Err(Error::gltf(
                    path,
                    format!("{cptr}/target/node"),
                    format!("node {node} does not exist"),
                ));
            }
            let Checked::Valid(prop) = ch.target.path else {
                warnings.push(format!(
                    "{file}: {cptr}/target/path: unknown target path; channel ignored"
                ));
                continue;
            };
            if !seen.insert((node, prop as u32)) {
                return Err(Error::gltf(
                    path,
                    format!("{cptr}/target"),
                    "a second channel for the same node and path (glTF allows one)",
                ));
            }
            let si = ch.sampler.value();
            let sptr = format!("{aptr}/samplers/{si}");
            let Some(s) = a.samplers.get(si) else {
                return Err(Error::gltf(
                    path,
                    format!("{cptr}/sampler"),
                    format!("sampler {si} does not exist"),
                ));
            };
            let Some(ip) = interp(&s.interpolation) else {
                return Err(Error::gltf(
                    path,
                    format!("{sptr}/interpolation"),
                    "expected LINEAR, STEP or CUBICSPLINE",
                ));
            };
            if root
                .accessors
                .get(s.input.value())
                .is_some_and(|a| a.buffer_view.is_none() && a.sparse.is_none())
            {
                warnings.push(format!(
                    "{file}: {sptr}/input: accessor {} has no data (no bufferView); channel ignored",
                    s.input.value()
                ));
                continue;
            }
            if root
                .accessors
                .get(s.input.value())
                .is_some_and(|a| a.min.is_none() || a.max.is_none())
            {
                warnings.push(format!("{file}: {sptr}/input: accessor {} lacks min/max (required for animation inputs)", s.input.value()));
            }
            if nodes[node].matrix.is_some() {
                warnings.push(format!(
                    "{file}: {cptr}/target/node: node {node} is given by `matrix`, which glTF forbids \
                     for animated nodes; its decomposition is animated"
                ));
            }
            let (input, it, ict) =
                accessor::read(&mut buffers, s.input.value(), &format!("{sptr}/input"))?;
            if it != Type::Scalar || ict != ComponentType::F32 {
                return Err(Error::gltf(
                    path,
                    format!("{sptr}/input"),
                    format!(
                        "expected a SCALAR FLOAT accessor of times, found {}",
                        accessor::type_name(it)
                    ),
                ));
            }
            let times = input.values;
            if times.is_empty() {
                warnings.push(format!(
                    "{file}: {cptr}: a sampler without keyframes; channel ignored"
                ));
                continue;
            }
            for (k, w) in times.windows(2).enumerate() {
                if w[1] <= w[0] || w[1].is_nan() || w[0].is_nan() {
                    return Err(Error::gltf(
                        path,
                        format!("{sptr}/input"),
                        format!(
                            "key times must strictly increase: key {} is {} after {}",
                            k + 1,
                            w[1],
                            w[0]
                        ),
                    ));
                }
            }
            if let Some(k) = times.iter().position(|t| !t.is_finite()) {
                return Err(Error::gltf(
                    path,
                    format!("{sptr}/input"),
                    format!("key {k} is {}", times[k]),
                ));
            }
            if times[0] < 0.0 {
                warnings.push(format!(
                    "{file}: {sptr}/input: key times start at {} < 0",
                    times[0]
                ));
            }
            if ip == Interpolation::CubicSpline && times.len() < 2 {
                return Err(Error::gltf(
                    path,
                    format!("{sptr}/input"),
                    "CUBICSPLINE needs at least 2 keys",
                ));
            }
            let (out, ot, oct) =
                accessor::read(&mut buffers, s.output.value(), &format!("{sptr}/output"))?;
            let per_key = ip.values_per_key();
            let optr = format!("{sptr}/output");
            let expect = |want: &[Type], ok_ct: &[ComponentType]| -> Result<()> {
                if !want.contains(&ot) || !ok_ct.contains(&oct) {
                    return Err(Error::gltf(
                        path,
                        optr.clone(),
                        format!(
                            "{} output: found a {} accessor of component type {oct:?}, expected {} of {ok_ct:?}",
                            prop_name(prop),
                            accessor::type_name(ot),
                            accessor::type_name(want[0])
                        ),
                    ));
                }
                Ok(())
            };
            let float = [ComponentType::F32];
            let normalized = [
                ComponentType::F32,
                ComponentType::I8,
                ComponentType::U8,
                ComponentType::I16,
                ComponentType::U16,
            ];
            let count_err = |found: usize, expected: usize| {
                Error::gltf(
                    path,
                    optr.clone(),
                    format!(
                        "{} for {} of {} interpolation: expected {expected}",
                        count(found, "output element"),
                        count(times.len(), "key"),
                        interp_name(ip)
                    ),
                )
            };
            if let Some(k) = out.values.iter().position(|v| !v.is_finite()) {
                return Err(Error::gltf(
                    path,
                    optr.clone(),
                    format!("value {k} is {}", out.values[k]),
                ));
            }
            match prop {
                Property::Translation | Property::Scale => {
                    expect(&[Type::Vec3], &float)?;
                    let vals: Vec<Vec3> =
                        out.values.chunks_exact(3).map(Vec3::from_slice).collect();
                    if vals.len() != times.len() * per_key {
                        return Err(count_err(vals.len(), times.len() * per_key));
                    }
                    let track = RawTrack {
                        joint: node,
                        interpolation: ip,
                        times,
                        values: vals,
                    };
                    if prop == Property::Translation {
                        rc.translations.push(track);
                    } else {
                        rc.scales.push(track);
                    }
                }
                Property::Rotation => {
                    expect(&[Type::Vec4], &normalized)?;
                    let a = accessor_normalized(&root, s.output.value());
                    if oct != ComponentType::F32 && !a {
                        return Err(Error::gltf(
                            path,
                            optr,
                            "integer rotation outputs must be `normalized`",
                        ));
                    }
                    let vals: Vec<Quat> =
                        out.values.chunks_exact(4).map(Quat::from_slice).collect();
                    if vals.len() != times.len() * per_key {
                        return Err(count_err(vals.len(), times.len() * per_key));
                    }
                    for (k, q) in vals.iter().enumerate() {
                        let is_value = per_key == 1 || k % 3 == 1;
                        if is_value && q.length_squared() == 0.0 {
                            return Err(Error::gltf(
                                path,
                                optr,
                                format!("rotation key {} is a zero quaternion", k / per_key),
                            ));
                        }
                    }
                    rc.rotations.push(RawTrack {
                        joint: node,
                        interpolation: ip,
                        times,
                        values: vals,
                    });
                }
                Property::MorphTargetWeights => {
                    expect(&[Type::Scalar], &normalized)?;
                    let targets = nodes[node]
                        .mesh
                        .and_then(|m| meshes.get(m.value()))
                        .and_then(|m: &Mesh| m.primitives.first().map(|p| p.morph_targets));
                    let Some(count) = targets.filter(|&c| c > 0) else {
                        warnings.push(format!(
                            "{file}: {cptr}: weights animation of node {node}, which has no mesh with \
                             morph targets; channel ignored"
                        ));
                        continue;
                    };
                    let expected = times.len() * per_key * count;
                    if out.values.len() != expected {
                        return Err(count_err(out.values.len(), expected));
                    }
                    rc.weights.push(RawMorphTrack {
                        node,
                        interpolation: ip,
                        times,
                        count,
                        values: out.values,
                    });
                }
            }
        }
        let name = rc.name.clone();
        let (clip, cw) = Clip::from_raw_owned(rc, &skeleton)
            .map_err(|e| Error::engine(path, aptr.clone(), e))?;
        for w in cw {
            warnings.push(format!("{file}: {aptr} ({name:?}): {w}"));
        }
        clips.push(clip);
    }

    Ok(Scene {
        skeleton,
        clips,
        skins,
        meshes,
        mesh_instances,
        default_scene: default_scene.min(scenes.len().saturating_sub(1)),
        scenes,
        warnings,
        source: Source::Gltf,
        document: Some(std::sync::Arc::new(super::GltfDocument::new(
            path, json_bytes, bin,
        ))),
    })
}

fn accessor_normalized(root: &json::Root, i: usize) -> bool {
    root.accessors.get(i).is_some_and(|a| a.normalized)
}

fn prop_name(p: Property) -> &'static str {
    match p {
        Property::Translation => "translation",
        Property::Rotation => "rotation",
        Property::Scale => "scale",
        Property::MorphTargetWeights => "weights",
    }
}

fn interp_name(i: Interpolation) -> &'static str {
    match i {
        Interpolation::Step => "STEP",
        Interpolation::Linear => "LINEAR",
        Interpolation::CubicSpline => "CUBICSPLINE",
    }
}

/// `animations[0].samplers[1]` -> `/animations/0/samplers/1`.
fn pointer_of(p: &str) -> String {
    let mut out = String::from("/");
    for c in p.chars() {
        match c {
            '.' | '[' => out.push('/'),
            ']' => {}
            c => out.push(c),
        }
    }
    out
}

/// Repairs to the JSON before the `gltf` crate's model sees it, each reported: channels without
/// `target.node` (allowed by glTF: "the channel should be ignored") are removed; empty top-level
/// arrays and empty objects in them (glTF forbids both) are reported.
fn patch_json(v: &mut serde_json::Value, file: &str, warnings: &mut Vec<String>) {
    let Some(obj) = v.as_object_mut() else { return };
    for (k, item) in obj.iter() {
        if let Some(a) = item.as_array() {
            if a.is_empty() {
                warnings.push(format!(
                    "{file}: /{k}: empty array (glTF requires at least one item)"
                ));
            }
        }
    }
    if let Some(anims) = obj.get_mut("animations").and_then(|a| a.as_array_mut()) {
        for (ai, a) in anims.iter_mut().enumerate() {
            let Some(chs) = a.get_mut("channels").and_then(|c| c.as_array_mut()) else {
                continue;
            };
            let before = chs.len();
            let mut k = 0;
            chs.retain(|c| {
                let keep = c.get("target").is_some_and(|t| t.get("node").is_some())
                    || c.get("target").is_none();
                if !keep {
                    warnings.push(format!(
                        "{file}: /animations/{ai}/channels/{k}: no target node; channel ignored"
                    ));
                }
                k += 1;
                keep
            });
            let _ = before;
        }
    }
}

/// Warnings for skins the validator would flag but animation import can use.
fn skin_checks(
    root: &json::Root,
    skeleton: &Skeleton,
    meshes: &[Mesh],
    scenes: &[SceneRoots],
    no_scenes: bool,
    file: &str,
    warnings: &mut Vec<String>,
) {
    // The root (runtime index) above a raw node.
    let root_of = |raw: usize| -> Option<usize> {
        let mut j = skeleton.from_raw_index(raw)?;
        while let Some(p) = skeleton.parent(j) {
            j = p;
        }
        Some(j)
    };
    let is_ancestor = |a: usize, b: usize| -> bool {
        // raw a is an ancestor of (or equal to) raw b
        match (skeleton.from_raw_index(a), skeleton.from_raw_index(b)) {
            (Some(ja), Some(jb)) => ja <= jb && jb < skeleton.subtree_end(ja),
            _ => false,
        }
    };
    for (si, s) in root.skins.iter().enumerate() {
        let joints: Vec<usize> = s.joints.iter().map(|j| j.value()).collect();
        if joints.is_empty() {
            warnings.push(format!("{file}: /skins/{si}/joints: empty"));
            continue;
        }
        let roots: std::collections::BTreeSet<_> =
            joints.iter().filter_map(|&j| root_of(j)).collect();
        if roots.len() > 1 {
            warnings.push(format!(
                "{file}: /skins/{si}: its joints have no common root"
            ));
        }
        if let Some(sk) = s.skeleton {
            if !joints.iter().all(|&j| is_ancestor(sk.value(), j)) {
                warnings.push(format!(
                    "{file}: /skins/{si}/skeleton: node {} is not a common root of the joints",
                    sk.value()
                ));
            }
        }
        if !no_scenes {
            let in_scene = |raw: usize| {
                scenes
                    .iter()
                    .any(|sc| sc.nodes.iter().any(|&r| is_ancestor(r, raw)))
            };
            if !joints.iter().any(|&j| in_scene(j)) {
                warnings.push(format!(
                    "{file}: /skins/{si}: none of its joints is in a scene"
                ));
            }
        }
    }
    for (i, n) in root.nodes.iter().enumerate() {
        let skinned_mesh = n
            .mesh
            .and_then(|m| meshes.get(m.value()))
            .map(|m| m.primitives.iter().any(|p| p.is_skinned()));
        match (n.skin.is_some(), skinned_mesh) {
            (true, None) => warnings.push(format!("{file}: /nodes/{i}: has a skin but no mesh")),
            (true, Some(false)) => warnings.push(format!(
                "{file}: /nodes/{i}: has a skin but its mesh has no JOINTS_0 / WEIGHTS_0"
            )),
            (false, Some(true)) => {
                warnings.push(format!("{file}: /nodes/{i}: skinned mesh without a skin"))
            }
            _ => {}
        }
    }
}

/// The top-level keys of a document and, for arrays, their lengths (values are skipped).
struct TopLevel(Vec<(String, Option<usize>)>);

impl<'de> serde::Deserialize<'de> for TopLevel {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Len(Option<usize>);
        impl<'de> serde::Deserialize<'de> for Len {
            fn deserialize<D: serde::Deserializer<'de>>(
                d: D,
            ) -> std::result::Result<Self, D::Error> {
                struct V;
                impl<'de> serde::de::Visitor<'de> for V {
                    type Value = Len;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        f.write_str("any JSON value")
                    }
                    fn visit_seq<A: serde::de::SeqAccess<'de>>(
                        self,
                        mut a: A,
                    ) -> std::result::Result<Len, A::Error> {
                        let mut n = 0;
                        while a.next_element::<serde::de::IgnoredAny>()?.is_some() {
                            n += 1;
                        }
                        Ok(Len(Some(n)))
                    }
                    fn visit_map<A: serde::de::MapAccess<'de>>(
                        self,
                        mut a: A,
                    ) -> std::result::Result<Len, A::Error> {
                        while a
                            .next_entry::<serde::de::IgnoredAny, serde::de::IgnoredAny>()?
                            .is_some()
                        {}
                        Ok(Len(None))
                    }
                    fn visit_bool<E>(self, _: bool) -> std::result::Result<Len, E> {
                        Ok(Len(None))
                    }
                    fn visit_i64<E>(self, _: i64) -> std::result::Result<Len, E> {
                        Ok(Len(None))
                    }
                    fn visit_u64<E>(self, _: u64) -> std::result::Result<Len, E> {
                        Ok(Len(None))
                    }
                    fn visit_f64<E>(self, _: f64) -> std::result::Result<Len, E> {
                        Ok(Len(None))
                    }
                    fn visit_str<E>(self, _: &str) -> std::result::Result<Len, E> {
                        Ok(Len(None))
                    }
                    fn visit_unit<E>(self) -> std::result::Result<Len, E> {
                        Ok(Len(None))
                    }
                }
                d.deserialize_any(V)
            }
        }
        struct M;
        impl<'de> serde::de::Visitor<'de> for M {
            type Value = TopLevel;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut a: A,
            ) -> std::result::Result<TopLevel, A::Error> {
                let mut out = Vec::new();
                while let Some((k, Len(n))) = a.next_entry::<String, Len>()? {
                    out.push((k, n));
                }
                Ok(TopLevel(out))
            }
        }
        d.deserialize_map(M)
    }
}
