//! glTF to glTF keeps what marey does not change: meshes, materials, textures, images, skins,
//! extras, extensions; only the animations (and changed rest poses) are rewritten. Compared on
//! the documents themselves, every accessor and image resolved to its bytes, so that renumbered
//! indices and repacked buffers compare equal when the data is the same.

mod common;
mod raw_gltf;

use std::path::Path;

use common::{b64, validate, validator};
use marey_io::SaveOptions;
use serde_json::{json, Value};

/// The document's JSON and every buffer's bytes, by the tests' own reader.
fn read_doc(path: &Path) -> (Value, Vec<Vec<u8>>) {
    let r = raw_gltf::raw(path);
    (r.doc, r.buffers)
}

fn uri_bytes(doc: &Path, uri: &str) -> Vec<u8> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let body = rest.split_once(',').unwrap().1;
        return raw_gltf::b64_decode(body);
    }
    std::fs::read(doc.parent().unwrap().join(uri)).unwrap()
}

fn view_bytes(doc: &Value, buffers: &[Vec<u8>], v: usize) -> Vec<u8> {
    let view = &doc["bufferViews"][v];
    let b = &buffers[view["buffer"].as_u64().unwrap() as usize];
    let start = view["byteOffset"].as_u64().unwrap_or(0) as usize;
    b[start..start + view["byteLength"].as_u64().unwrap() as usize].to_vec()
}

/// An accessor as what it holds: its description and its elements' bytes (strides removed).
fn resolve_accessor(doc: &Value, buffers: &[Vec<u8>], i: usize) -> Value {
    let a = &doc["accessors"][i];
    let comps = match a["type"].as_str().unwrap() {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" | "MAT2" => 4,
        "MAT3" => 9,
        _ => 16,
    };
    let size = match a["componentType"].as_u64().unwrap() {
        5120 | 5121 => 1,
        5122 | 5123 => 2,
        _ => 4,
    };
    let count = a["count"].as_u64().unwrap() as usize;
    let elem = comps * size;
    let mut data = Vec::new();
    if let Some(v) = a["bufferView"].as_u64() {
        let bytes = view_bytes(doc, buffers, v as usize);
        let stride = doc["bufferViews"][v as usize]["byteStride"]
            .as_u64()
            .map_or(elem, |s| s as usize);
        let off = a["byteOffset"].as_u64().unwrap_or(0) as usize;
        for k in 0..count {
            data.extend_from_slice(&bytes[off + k * stride..off + k * stride + elem]);
        }
    }
    let mut out = a.clone();
    for k in ["bufferView", "byteOffset"] {
        out.as_object_mut().unwrap().remove(k);
    }
    out["data"] = json!(data);
    out
}

/// The parts of a document marey must keep, accessors and images replaced by their contents.
fn kept_parts(path: &Path) -> Value {
    let (doc, buffers) = read_doc(path);
    let mut doc2 = doc.clone();
    let acc = |i: &Value| resolve_accessor(&doc, &buffers, i.as_u64().unwrap() as usize);
    for mesh in doc2["meshes"].as_array_mut().into_iter().flatten() {
        for p in mesh["primitives"].as_array_mut().unwrap() {
            for (_, v) in p["attributes"].as_object_mut().unwrap() {
                *v = acc(v);
            }
            if p.get("indices").is_some() {
                p["indices"] = acc(&p["indices"]);
            }
            for t in p
                .get_mut("targets")
                .and_then(Value::as_array_mut)
                .into_iter()
                .flatten()
            {
                for (_, v) in t.as_object_mut().unwrap() {
                    *v = acc(v);
                }
            }
        }
    }
    for s in doc2["skins"].as_array_mut().into_iter().flatten() {
        if s.get("inverseBindMatrices").is_some() {
            s["inverseBindMatrices"] = acc(&s["inverseBindMatrices"]);
        }
    }
    for im in doc2["images"].as_array_mut().into_iter().flatten() {
        let bytes = match (im["bufferView"].as_u64(), im["uri"].as_str()) {
            (Some(v), _) => view_bytes(&doc, &buffers, v as usize),
            (None, Some(uri)) => uri_bytes(path, uri),
            _ => Vec::new(),
        };
        // The type a data URI or a file name implies, when the image does not say.
        let implied = match im["uri"].as_str() {
            Some(u) if u.starts_with("data:") => u[5..].split([';', ',']).next().unwrap().into(),
            Some(u) if u.ends_with(".png") => "image/png".to_string(),
            Some(_) => "image/jpeg".to_string(),
            None => String::new(),
        };
        let o = im.as_object_mut().unwrap();
        o.remove("bufferView");
        o.remove("uri");
        o.insert("bytes".into(), json!(bytes));
        o.entry("mimeType").or_insert(json!(implied));
    }
    let mut out = serde_json::Map::new();
    for k in [
        "nodes",
        "meshes",
        "materials",
        "textures",
        "samplers",
        "images",
        "skins",
        "cameras",
        "scenes",
        "scene",
        "extensionsUsed",
        "extensionsRequired",
        "extensions",
        "extras",
    ] {
        if let Some(v) = doc2.get(k) {
            out.insert(k.into(), v.clone());
        }
    }
    Value::Object(out)
}

/// The kept parts of two documents are equal; on failure, the first member that differs.
fn same_parts(out: &Path, src: &Path) {
    let (a, b) = (kept_parts(out), kept_parts(src));
    for (k, v) in b.as_object().unwrap() {
        assert!(
            a.get(k) == Some(v),
            "{}: {k} differs from {}",
            out.display(),
            src.display()
        );
    }
    assert_eq!(a.as_object().unwrap().len(), b.as_object().unwrap().len());
}

/// The same clips, to single precision (keys are stored as f32, rotations renormalised).
fn same_clips(a: &[marey::f64::anim::Clip], b: &[marey::f64::anim::Clip], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.name(), y.name(), "{what}");
        assert_eq!(x.duration(), y.duration(), "{what}");
        assert_eq!(x.morph_tracks().len(), y.morph_tracks().len(), "{what}");
        for (m, n) in x.morph_tracks().iter().zip(y.morph_tracks()) {
            assert_eq!(
                (m.node, m.times(), m.count()),
                (n.node, n.times(), n.count())
            );
            assert_eq!(m.values(), n.values(), "{what}");
        }
        for j in 0..x.num_joints() {
            let close = |p: &[f64], q: &[f64]| p.iter().zip(q).all(|(u, v)| (u - v).abs() < 1e-6);
            match (x.rotation(j), y.rotation(j)) {
                (Some(p), Some(q)) => {
                    assert_eq!(p.times(), q.times(), "{what}");
                    for (u, v) in p.values().iter().zip(q.values()) {
                        assert!(close(&u.to_array(), &v.to_array()), "{what}: {u} {v}");
                    }
                }
                (None, None) => {}
                _ => panic!("{what}: joint {j} rotation track"),
            }
            for (p, q) in [
                (x.translation(j), y.translation(j)),
                (x.scale(j), y.scale(j)),
            ] {
                match (p, q) {
                    (Some(p), Some(q)) => {
                        assert_eq!(p.times(), q.times(), "{what}");
                        for (u, v) in p.values().iter().zip(q.values()) {
                            assert!(close(&u.to_array(), &v.to_array()), "{what}: {u} {v}");
                        }
                    }
                    (None, None) => {}
                    _ => panic!("{what}: joint {j} track"),
                }
            }
        }
    }
}

fn issues(script: &Path, file: &Path) -> (u64, u64) {
    let v = validate(script, file);
    (
        v["numWarnings"].as_u64().unwrap(),
        v["numInfos"].as_u64().unwrap(),
    )
}

/// Fox.glb to .glb, .gltf and embedded .gltf: the mesh, its material, texture, image, skin and
/// every node come back byte for byte; the clips read back equal; the validator finds nothing.
#[test]
fn fox_keeps_mesh_skin_material_and_texture() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let src = data.join("khronos-sample-models/via-bevy/Fox.glb");
    let dir = common::scratch("keep-fox");
    let scene = marey_io::load(&src).unwrap();
    let want = kept_parts(&src);
    assert_eq!(want["meshes"].as_array().unwrap().len(), 1);
    for (name, embed) in [
        ("fox.glb", false),
        ("fox.gltf", false),
        ("fox-e.gltf", true),
    ] {
        let out = dir.join(name);
        let mut options = SaveOptions::default();
        options.gltf.embed = embed;
        let w = marey_io::save(&out, &scene, &options).unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert!(kept_parts(&out) == want, "{name}: kept parts differ");
        let back = marey_io::load(&out).unwrap();
        assert!(back.meshes == scene.meshes, "{name}: meshes differ");
        assert_eq!(back.mesh_instances, scene.mesh_instances);
        assert_eq!(back.skins.len(), 1);
        same_clips(&back.clips, &scene.clips, name);
        if let Some(v) = validator() {
            assert_eq!(issues(&v, &out), (0, 0), "{name}");
        }
    }
}

/// Morph targets and their weight animations survive a round trip (they used to be dropped with
/// a warning), and so do files with external buffers and several meshes.
#[test]
fn morph_targets_and_weights_are_kept() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = common::scratch("keep-morph");
    for (i, rel) in [
        "khronos-sample-models/via-raylib/AnimatedMorphCube.glb",
        "khronos-sample-models/via-bevy/MorphStressTest.gltf",
        "khronos-sample-models/via-ozz-animation/cesium_man.gltf",
        "other-gltf/raylib/robot.glb",
    ]
    .iter()
    .enumerate()
    {
        let src = data.join(rel);
        let scene = marey_io::load(&src).unwrap();
        for ext in ["glb", "gltf"] {
            let out = dir.join(format!("{i}.{ext}"));
            let w = marey_io::save(&out, &scene, &SaveOptions::default()).unwrap();
            assert!(w.is_empty(), "{rel}: {w:?}");
            same_parts(&out, &src);
            let back = marey_io::load(&out).unwrap();
            same_clips(&back.clips, &scene.clips, rel);
            assert!(back.meshes == scene.meshes, "{rel} -> {ext}: meshes differ");
        }
    }
    let cube = marey_io::load(data.join("khronos-sample-models/via-raylib/AnimatedMorphCube.glb"))
        .unwrap();
    assert!(cube.clips.iter().any(|c| !c.morph_tracks().is_empty()));
}

/// A small document with what a converter loses most easily: extras everywhere, an extension
/// marey does not know, a camera, a material, a node that is neither joint nor mesh.
fn hand_made(dir: &Path) -> std::path::PathBuf {
    let mut bin = Vec::new();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&v.to_le_bytes());
    }
    for t in [0.0f32, 1.0] {
        bin.extend_from_slice(&t.to_le_bytes());
    }
    for v in [0.0f32, 0.0, 0.0, 0.0, 2.0, 0.0] {
        bin.extend_from_slice(&v.to_le_bytes());
    }
    let doc = json!({
        "asset": {"version": "2.0", "copyright": "marey tests", "extras": {"a": 1}},
        "extensionsUsed": ["EXT_marey_test"],
        "extensions": {"EXT_marey_test": {"kept": true}},
        "extras": {"top": [1, 2, 3]},
        "scene": 0,
        "scenes": [{"name": "s", "nodes": [0, 2], "extras": {"s": "x"}}],
        "nodes": [
            {"name": "tri", "mesh": 0, "children": [1], "extras": {"n": 0}},
            {"name": "child", "translation": [0.0, 1.0, 0.0]},
            {"name": "cam", "camera": 0, "extensions": {"EXT_marey_test": {"on": "node"}}}
        ],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
        "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}, "extras": {"m": 1}}],
        "meshes": [{"name": "m", "primitives": [{"attributes": {"POSITION": 0}, "material": 0, "extras": {"p": 1}}], "extras": {"mesh": true}}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
            {"bufferView": 2, "componentType": 5126, "count": 2, "type": "VEC3"}
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36, "target": 34962},
            {"buffer": 0, "byteOffset": 36, "byteLength": 8},
            {"buffer": 0, "byteOffset": 44, "byteLength": 24}
        ],
        "buffers": [{"byteLength": bin.len(), "uri": format!("data:application/octet-stream;base64,{}", b64(&bin))}],
        "animations": [{"name": "up", "samplers": [{"input": 1, "output": 2}], "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]}]
    });
    let p = dir.join("hand.gltf");
    std::fs::write(&p, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
    p
}

#[test]
fn extras_extensions_cameras_and_materials_are_kept() {
    let dir = common::scratch("keep-hand");
    let src = hand_made(&dir);
    let scene = marey_io::load(&src).unwrap();
    for ext in ["glb", "gltf"] {
        let out = dir.join(format!("out.{ext}"));
        marey_io::save(&out, &scene, &SaveOptions::default()).unwrap();
        same_parts(&out, &src);
        let (doc, _) = read_doc(&out);
        assert_eq!(doc["asset"]["copyright"], "marey tests");
        assert_eq!(doc["asset"]["extras"], json!({"a": 1}));
        let back = marey_io::load(&out).unwrap();
        same_clips(&back.clips, &scene.clips, "hand.gltf");
    }
}

/// The raw skeleton (file order) a runtime skeleton was built from.
fn raw_of(sk: &marey::f64::anim::Skeleton) -> marey::f64::anim::RawSkeleton {
    let mut raw = marey::f64::anim::RawSkeleton::default();
    for r in 0..sk.num_joints() {
        let j = sk.from_raw_index(r).unwrap();
        let rest = sk.rest_pose()[j];
        raw.joints.push(
            marey::f64::anim::RawJoint::new(sk.name(j).unwrap_or(""))
                .with_translation(rest.translation)
                .with_rotation(rest.rotation)
                .with_scale(rest.scale)
                .with_children(sk.children(j).map(|c| sk.raw_index(c)).collect()),
        );
    }
    raw
}

/// A changed rest pose is written into the node (the rest of the node kept); a skeleton that is
/// no longer the file's (a joint renamed) gives a fresh document and says what was not kept.
#[test]
fn changed_skeletons() {
    let dir = common::scratch("keep-changed");
    let src = hand_made(&dir);
    let scene = marey_io::load(&src).unwrap();

    let mut raw = raw_of(&scene.skeleton);
    raw.joints[1] = raw.joints[1]
        .clone()
        .with_translation(marey::f64::Vec3::new(0.0, 5.0, 0.0));
    let (sk, _) = marey::f64::anim::Skeleton::from_raw(&raw).unwrap();
    let moved = marey_io::Scene {
        skeleton: sk,
        ..scene.clone()
    };
    let out = dir.join("moved.gltf");
    assert!(marey_io::save(&out, &moved, &SaveOptions::default())
        .unwrap()
        .is_empty());
    let (doc, _) = read_doc(&out);
    assert_eq!(doc["nodes"][1]["translation"], json!([0.0, 5.0, 0.0]));
    assert_eq!(doc["nodes"][0]["extras"], json!({"n": 0}));
    assert_eq!(doc["materials"][0]["name"], "red");

    raw.joints[2].name = "renamed".into();
    let (sk, _) = marey::f64::anim::Skeleton::from_raw(&raw).unwrap();
    let renamed = marey_io::Scene {
        skeleton: sk,
        ..scene.clone()
    };
    let out = dir.join("renamed.gltf");
    let w = marey_io::save(&out, &renamed, &SaveOptions::default()).unwrap();
    assert!(
        w.iter()
            .any(|w| w.contains("node 2 is named \"cam\" in the file")
                && w.contains("not written")),
        "{w:?}"
    );
    let (doc, _) = read_doc(&out);
    assert!(doc.get("materials").is_none());
    assert_eq!(doc["nodes"][2]["name"], "renamed");
}

/// Saving onto the file the scene was read from is refused (and leaves it untouched) unless
/// asked for; when asked, it is replaced in one piece.
#[test]
fn never_overwrites_the_source_unasked() {
    let dir = common::scratch("keep-overwrite");
    let src = hand_made(&dir);
    let before = std::fs::read(&src).unwrap();
    let scene = marey_io::load(&src).unwrap();
    let e = marey_io::save(&src, &scene, &SaveOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("hand.gltf") && msg.contains("refusing to overwrite"),
        "{msg}"
    );
    // The same file by another spelling.
    let other = dir.join(".").join("hand.gltf");
    assert!(marey_io::save(&other, &scene, &SaveOptions::default()).is_err());
    assert_eq!(std::fs::read(&src).unwrap(), before);
    let options = SaveOptions {
        overwrite_source: true,
        ..SaveOptions::default()
    };
    marey_io::save(&src, &scene, &options).unwrap();
    let back = marey_io::load(&src).unwrap();
    same_clips(&back.clips, &scene.clips, "hand.gltf");
    assert_eq!(kept_parts(&src)["materials"][0]["name"], "red");
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left over: {name}");
    }
}

/// BVH output says what it cannot hold.
#[test]
fn bvh_output_names_what_it_drops() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = common::scratch("keep-bvh");
    let scene = marey_io::load(data.join("khronos-sample-models/via-bevy/Fox.glb")).unwrap();
    let w = marey_io::save(dir.join("fox.bvh"), &scene, &SaveOptions::default()).unwrap();
    assert!(
        w.iter()
            .any(|w| w.contains("1 mesh and 1 skin not written")),
        "{w:?}"
    );
}

/// Posed meshes written from the source document: CesiumMan's UVs, indices, material and
/// texture come back byte for byte, positions and normals are the posed ones (to f32), and with
/// several frames the STEP animation shows exactly the frame of each time.
#[test]
fn posed_meshes_keep_attributes_and_material() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let src = data.join("khronos-sample-models/via-ozz-animation/cesium_man.gltf");
    let dir = common::scratch("keep-posed");
    let scene = marey_io::load(&src).unwrap();
    let surfaces = scene.surfaces().unwrap();
    assert_eq!(surfaces.len(), 1);
    let s = &surfaces[0];
    let v = s.mesh.num_vertices();
    let times = [0.0, 0.4, 0.8];
    let mut pos = vec![marey::f64::Vec3::ZERO; v * times.len()];
    let mut nrm = pos.clone();
    let method = marey_io::method_from_name("lbs").unwrap();
    s.deform_times(
        &scene.skeleton,
        Some(&scene.clips[0]),
        &times,
        method,
        &mut pos,
        &mut nrm,
    )
    .unwrap();
    let source = kept_parts(&src);
    let src_prim = &source["meshes"][0]["primitives"][0];
    for n in [1, 3] {
        let frames: Vec<(f64, Vec<marey_io::PosedPrimitive<'_>>)> = (0..n)
            .map(|f| {
                let f = if n == 1 { 2 } else { f };
                let prim = marey_io::PosedPrimitive {
                    node: s.node,
                    primitive: s.primitive,
                    positions: &pos[f * v..(f + 1) * v],
                    normals: &nrm[f * v..(f + 1) * v],
                };
                (times[f], vec![prim])
            })
            .collect();
        for ext in ["glb", "gltf"] {
            let out = dir.join(format!("posed{n}.{ext}"));
            let w = marey_io::save_deformed(&out, &scene, &frames, &Default::default()).unwrap();
            assert!(w.iter().any(|w| w.contains("JOINTS_0, WEIGHTS_0")), "{w:?}");
            let got = kept_parts(&out);
            for k in ["materials", "textures", "images", "samplers"] {
                assert!(got[k] == source[k], "{k} differs");
            }
            assert_eq!(got["meshes"].as_array().unwrap().len(), n);
            let back = marey_io::load(&out).unwrap();
            for (m, (_, prims)) in frames.iter().enumerate() {
                let p = &got["meshes"][m]["primitives"][0];
                assert!(p["attributes"]["TEXCOORD_0"] == src_prim["attributes"]["TEXCOORD_0"]);
                assert!(p["indices"] == src_prim["indices"]);
                assert_eq!(p["material"], src_prim["material"]);
                assert!(p["attributes"].get("JOINTS_0").is_none());
                let bp = &back.meshes[m].primitives[0];
                for (a, b) in bp.positions.iter().zip(prims[0].positions) {
                    assert_eq!(*a, b.to_array().map(|x| f64::from(x as f32)));
                }
                for (a, b) in bp.normals.iter().zip(prims[0].normals) {
                    assert_eq!(*a, b.to_array().map(|x| f64::from(x as f32)));
                }
            }
            if n > 1 {
                // At each frame's time exactly its group node is shown.
                let clip = &back.clips[0];
                let rest = back.skeleton.rest_pose();
                for (f, &t) in times.iter().enumerate() {
                    // Key times are stored in single precision.
                    let mut pose = rest.to_vec();
                    clip.sample(f64::from(t as f32), rest, &mut pose).unwrap();
                    let shown: Vec<usize> = (0..back.skeleton.num_joints())
                        .filter(|&j| back.skeleton.children(j).next().is_some())
                        .filter(|&j| pose[j].scale == marey::f64::Vec3::ONE)
                        .collect();
                    let group = (0..back.skeleton.num_joints())
                        .find(|&j| {
                            let name = back.skeleton.name(j).unwrap_or("");
                            name.starts_with(&format!("frame {f} "))
                        })
                        .unwrap();
                    assert_eq!(shown, [group], "t = {t}");
                }
            }
            if let Some(script) = validator() {
                assert_eq!(issues(&script, &out), (0, 0), "{n} frames, .{ext}");
            }
        }
    }
}
