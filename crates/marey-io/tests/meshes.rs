//! Meshes from glTF: positions, normals, tangents, triangles, every joint-influence set, morph
//! targets and inverse bind matrices, compared with a second decoder written here (tightly
//! packed or strided accessors read straight from the bytes) on the real files of
//! ../shared/data (skipped when missing), and hand-made documents for what the files lack
//! (strips, fans, eight influences) and for every malformed input.
mod common;
mod raw_gltf;

use raw_gltf::{b64_decode, raw};

use std::path::Path;

use serde_json::{json, Value};

fn rows3(v: &[[f64; 3]]) -> Vec<Vec<f64>> {
    v.iter().map(|r| r.to_vec()).collect()
}

const FILES: [&str; 8] = [
    "khronos-sample-models/via-bevy/Fox.glb",
    "khronos-sample-models/via-ozz-animation/cesium_man.gltf",
    "khronos-sample-models/via-raylib/rigged_figure.glb",
    "khronos-sample-models/via-raylib/RiggedFigure.glb",
    "khronos-sample-models/via-bevy/SimpleSkin.gltf",
    "khronos-sample-models/via-raylib/AnimatedMorphCube.glb",
    "khronos-sample-models/SimpleMorph/SimpleMorph.gltf",
    "khronos-sample-models/via-bevy/MorphStressTest.gltf",
];

fn load(path: &Path) -> marey_io::Scene {
    marey_io::load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// Every attribute, index, morph delta and inverse bind matrix equals the second decoding;
/// positions lie within the accessors' min/max.
#[test]
fn attributes_equal_an_independent_decoding() {
    let Some(data) = common::data_dir() else {
        return;
    };
    for f in FILES {
        let path = data.join(f);
        let s = load(&path);
        let r = raw(&path);
        let mut compared = 0;
        for (mi, m) in r.doc["meshes"].as_array().unwrap().iter().enumerate() {
            for (pi, p) in m["primitives"].as_array().unwrap().iter().enumerate() {
                let got = &s.meshes[mi].primitives[pi];
                let attr = |name: &str| p["attributes"][name].as_u64().map(|a| a as usize);
                let mut check = |what: &str, acc: Option<usize>, got: Vec<Vec<f64>>| {
                    let Some(want) = acc.and_then(|a| r.accessor(a)) else {
                        return;
                    };
                    assert_eq!(got, want, "{f} mesh {mi} primitive {pi} {what}");
                    compared += 1;
                };
                check("POSITION", attr("POSITION"), rows3(&got.positions));
                check("NORMAL", attr("NORMAL"), rows3(&got.normals));
                let tangents = got.tangents.iter().map(|t| t.to_vec()).collect();
                check("TANGENT", attr("TANGENT"), tangents);
                let joints = got
                    .joints
                    .iter()
                    .map(|j| j.iter().map(|&x| f64::from(x)).collect())
                    .collect();
                check("JOINTS_0", attr("JOINTS_0"), joints);
                let weights = got.weights.iter().map(|w| w.to_vec()).collect();
                check("WEIGHTS_0", attr("WEIGHTS_0"), weights);
                let tris: Vec<Vec<f64>> = got
                    .triangles
                    .iter()
                    .flatten()
                    .map(|&i| vec![f64::from(i)])
                    .collect();
                match p["indices"].as_u64() {
                    Some(a) => check("indices", Some(a as usize), tris),
                    None => {
                        let n = got.vertex_count;
                        assert_eq!(tris, (0..n).map(|i| vec![i as f64]).collect::<Vec<_>>());
                    }
                }
                for (ti, t) in p["targets"].as_array().into_iter().flatten().enumerate() {
                    let tg = &got.targets[ti];
                    let a = |k: &str| t[k].as_u64().map(|a| a as usize);
                    check("target POSITION", a("POSITION"), rows3(&tg.positions));
                    check("target NORMAL", a("NORMAL"), rows3(&tg.normals));
                    check("target TANGENT", a("TANGENT"), rows3(&tg.tangents));
                }
                // POSITION's min/max (required by the spec) bound the decoded positions.
                let acc = &r.doc["accessors"][attr("POSITION").unwrap()];
                for c in 0..3 {
                    let lo = acc["min"][c].as_f64().unwrap();
                    let hi = acc["max"][c].as_f64().unwrap();
                    let tol = 1e-6 * (hi - lo).abs().max(1.0);
                    let (a, b) = got
                        .positions
                        .iter()
                        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[c]), b.max(p[c])));
                    assert!(
                        (a - lo).abs() <= tol && (b - hi).abs() <= tol,
                        "{f} {a} {b} vs {lo} {hi}"
                    );
                }
            }
        }
        for (si, sk) in r.doc["skins"].as_array().into_iter().flatten().enumerate() {
            if let Some(a) = sk["inverseBindMatrices"].as_u64() {
                let got = s.skins[si]
                    .inverse_bind_matrices()
                    .iter()
                    .map(|m| m.to_cols_array().to_vec())
                    .collect();
                assert_eq!(Some(got), r.accessor(a as usize), "{f} skin {si}");
                compared += 1;
            }
        }
        println!("{f}: {compared} arrays equal");
        assert!(compared >= 2, "{f}: only {compared} arrays compared");
    }
}

/// The weights of every vertex sum to 1; those that did not (CesiumMan's 210, the older
/// RiggedFigure's 31) are the stored weights scaled, and counted in one warning.
#[test]
fn weights_are_normalised_and_reported() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let cases = [
        (
            "khronos-sample-models/via-ozz-animation/cesium_man.gltf",
            210,
            3273,
        ),
        ("khronos-sample-models/via-raylib/RiggedFigure.glb", 31, 370),
        ("khronos-sample-models/via-raylib/rigged_figure.glb", 0, 370),
        ("khronos-sample-models/via-bevy/Fox.glb", 0, 1728),
    ];
    for (f, off, n) in cases {
        let s = load(&data.join(f));
        let p = &s.meshes[0].primitives[0];
        assert_eq!(p.vertex_count, n);
        assert_eq!(p.influences.per_vertex, 4);
        let mut stored_off = 0;
        for v in 0..n {
            let (j, w) = p.influences.vertex(v);
            assert_eq!(j, p.joints[v], "{f} vertex {v}");
            let sum: f64 = p.weights[v].iter().sum();
            if (sum - 1.0).abs() > marey_io::WEIGHT_SUM_TOLERANCE {
                stored_off += 1;
            }
            assert!(
                (w.iter().sum::<f64>() - 1.0).abs() < 1e-12,
                "{f} vertex {v}"
            );
            for (a, b) in w.iter().zip(p.weights[v]) {
                assert!((a - b / sum).abs() < 1e-15);
            }
        }
        assert_eq!(stored_off, off, "{f}");
        let reported: Vec<&String> = s
            .warnings
            .iter()
            .filter(|w| w.contains("do not sum to 1"))
            .collect();
        if off == 0 {
            assert!(reported.is_empty(), "{f}: {reported:?}");
        } else {
            assert_eq!(reported.len(), 1, "{f}");
            let w = reported[0];
            assert!(w.contains(&format!("{off} of {n} vertices")), "{w}");
            assert!(
                w.contains("/meshes/0/primitives/0") && w.contains(f.rsplit('/').next().unwrap()),
                "{w}"
            );
            assert!(w.contains("worst: vertex"), "{w}");
        }
    }
}

#[test]
fn morph_targets_names_and_default_weights() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let s = load(&data.join("khronos-sample-models/via-bevy/MorphStressTest.gltf"));
    let m = &s.meshes[0];
    assert_eq!(m.primitives.len(), 2);
    assert_eq!(m.num_targets(), 8);
    let names: Vec<String> = (1..=8).map(|k| format!("Key {k}")).collect();
    assert_eq!(m.target_names, names);
    for p in &m.primitives {
        assert_eq!(p.targets.len(), 8);
        for (t, n) in p.targets.iter().zip(&names) {
            assert_eq!(&t.name, n);
            assert_eq!(t.positions.len(), p.vertex_count);
            assert_eq!(t.normals.len(), p.vertex_count);
            assert!(t.tangents.is_empty());
        }
    }
    assert_eq!(m.weights, vec![0.0; 8]);

    let s = load(&data.join("khronos-sample-models/via-raylib/AnimatedMorphCube.glb"));
    let p = &s.meshes[0].primitives[0];
    assert_eq!(
        (p.vertex_count, p.triangles.len(), p.morph_targets),
        (24, 12, 2)
    );
    assert!(p
        .targets
        .iter()
        .all(|t| t.tangents.len() == 24 && t.normals.len() == 24));
    assert!(p.tangents.iter().all(|t| t[3].abs() == 1.0));
    assert_eq!(s.meshes[0].default_weights(), [0.0, 0.0]);
    assert!(s.meshes[0].target_names.is_empty());

    let s = load(&data.join("khronos-sample-models/SimpleMorph/SimpleMorph.gltf"));
    assert_eq!(s.meshes[0].weights, [0.5, 0.5]);
    assert_eq!(s.meshes[0].primitives[0].targets.len(), 2);
}

/// Magnum's test file has three sets (JOINTS_2 as UNSIGNED_INT, which glTF does not allow:
/// accepted with a warning), so twelve influences per vertex.
#[test]
fn three_influence_sets_from_magnum() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let path = data.join("peer-tests/magnum-gltfimporter/mesh-skin-attributes.gltf");
    let s = load(&path);
    let r = raw(&path);
    let p = &s.meshes[0].primitives[0];
    assert_eq!(p.influences.per_vertex, 12);
    assert_eq!(p.influences.sets(), 3);
    assert!(s
        .warnings
        .iter()
        .any(|w| w.contains("JOINTS_2") && w.contains("UNSIGNED_INT")));
    for v in 0..p.vertex_count {
        let (j, w) = p.influences.vertex(v);
        let mut stored = Vec::new();
        for set in 0..3 {
            let ja = r.doc["meshes"][0]["primitives"][0]["attributes"][format!("JOINTS_{set}")]
                .as_u64()
                .unwrap();
            let wa = r.doc["meshes"][0]["primitives"][0]["attributes"][format!("WEIGHTS_{set}")]
                .as_u64()
                .unwrap();
            let jr = &r.accessor(ja as usize).unwrap()[v];
            let wr = &r.accessor(wa as usize).unwrap()[v];
            for c in 0..4 {
                assert_eq!(f64::from(j[4 * set + c]), jr[c]);
                stored.push(wr[c]);
            }
        }
        let sum: f64 = stored.iter().sum();
        for (a, b) in w.iter().zip(&stored) {
            assert!((a - b / sum).abs() < 1e-15, "vertex {v}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Hand-made documents.

/// Binary data with one buffer view per array; accessors by index.
#[derive(Default)]
struct Doc {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Doc {
    fn add(&mut self, bytes: Vec<u8>, ct: u32, ty: &str, count: usize, normalized: bool) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views
            .push(json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()}));
        self.bin.extend_from_slice(&bytes);
        let mut a = json!({"bufferView": self.views.len() - 1, "componentType": ct, "type": ty, "count": count});
        if normalized {
            a["normalized"] = json!(true);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }
    fn f32s(&mut self, v: &[f32], ty: &str, n: usize) -> usize {
        let b = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.add(b, 5126, ty, v.len() / n, false)
    }
    fn u8s(&mut self, v: &[u8], ty: &str, n: usize, normalized: bool) -> usize {
        self.add(v.to_vec(), 5121, ty, v.len() / n, normalized)
    }
    fn u16s(&mut self, v: &[u16], ty: &str, n: usize) -> usize {
        let b = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.add(b, 5123, ty, v.len() / n, false)
    }
    fn finish(self, mut doc: Value) -> Value {
        let b64 = common::b64(&self.bin);
        doc["asset"] = json!({"version": "2.0"});
        doc["buffers"] = json!([{"byteLength": self.bin.len(),
            "uri": format!("data:application/octet-stream;base64,{b64}")}]);
        doc["bufferViews"] = json!(self.views);
        doc["accessors"] = json!(self.accessors);
        doc
    }
}

fn load_doc(doc: &Value) -> marey_io::Result<marey_io::Scene> {
    marey_io::load_gltf_bytes(&serde_json::to_vec(doc).unwrap(), "hand.gltf")
}

/// Five vertices on a zig-zag; a skin of three joints; eight influences per vertex; a strip, a
/// fan, an unindexed list and a point cloud over the same vertices; two morph targets.
fn hand_document() -> Value {
    let mut d = Doc::default();
    let pos = d.f32s(
        &[
            0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 2.0, 0.0, 0.0, 3.0, 1.0, 0.0, 4.0, 0.0, 0.0,
        ],
        "VEC3",
        3,
    );
    let normal = d.f32s(&[0.0, 0.0, 1.0].repeat(5), "VEC3", 3);
    let j0 = d.u8s(&[0, 1, 2, 0].repeat(5), "VEC4", 4, false);
    let j1 = d.u16s(&[1, 2, 0, 1].repeat(5), "VEC4", 4);
    // Set 0 in unsigned bytes (sum 0.5 after decoding 255 * 0.25 ~ 64), set 1 in floats.
    let w0 = d.u8s(&[64, 64, 0, 0].repeat(5), "VEC4", 4, true);
    let w1 = d.f32s(&[0.25, 0.25, 0.0, 0.0].repeat(5), "VEC4", 4);
    let strip = d.u16s(&[0, 1, 2, 3, 4], "SCALAR", 1);
    let fan = d.u16s(&[2, 0, 1, 3], "SCALAR", 1);
    let t0 = d.f32s(&[0.0, 0.0, 1.0].repeat(5), "VEC3", 3);
    let t1 = d.f32s(&[1.0, 0.0, 0.0].repeat(5), "VEC3", 3);
    let ibm = d.f32s(
        &[
            1.0f32, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
        ]
        .repeat(3),
        "MAT4",
        16,
    );
    let _bad_indices = d.u16s(&[0, 1, 7], "SCALAR", 1); // accessor 11
    let attrs = json!({"POSITION": pos, "NORMAL": normal, "JOINTS_0": j0, "JOINTS_1": j1,
                       "WEIGHTS_0": w0, "WEIGHTS_1": w1});
    let targets = json!([{"POSITION": t0}, {"POSITION": t1, "NORMAL": t0}]);
    d.finish(json!({
        "nodes": [
            {"name": "skinned", "mesh": 0, "skin": 0, "translation": [100.0, 0.0, 0.0]},
            {"name": "root", "children": [2]}, {"name": "a", "children": [3]}, {"name": "b"}
        ],
        "scenes": [{"nodes": [0, 1]}],
        "skins": [{"joints": [1, 2, 3], "inverseBindMatrices": ibm}],
        "meshes": [{
            "name": "zigzag",
            "weights": [0.25, 0.5],
            "extras": {"targetNames": ["up", "right"]},
            "primitives": [
                {"attributes": attrs, "indices": strip, "mode": 5, "targets": targets},
                {"attributes": attrs, "indices": fan, "mode": 6, "targets": targets},
                {"attributes": {"POSITION": pos}, "mode": 4, "targets": [{"POSITION": t0}, {"POSITION": t1}]},
                {"attributes": {"POSITION": pos}, "mode": 0, "targets": [{"POSITION": t0}, {"POSITION": t1}]}
            ]
        }]
    }))
}

#[test]
fn strips_fans_lists_points_and_eight_influences() {
    let mut doc = hand_document();
    let s = load_doc(&doc);
    // Five vertices, not a multiple of 3: the unindexed TRIANGLES primitive is refused.
    let e = s
        .expect_err("5 unindexed vertices for TRIANGLES")
        .to_string();
    assert!(
        e.contains("hand.gltf") && e.contains("/meshes/0/primitives/2/attributes"),
        "{e}"
    );
    doc["meshes"][0]["primitives"][2]["mode"] = json!(5);
    let s = load_doc(&doc).unwrap_or_else(|e| panic!("{e}"));
    let m = &s.meshes[0];
    assert_eq!(m.name, "zigzag");
    assert_eq!(m.target_names, ["up", "right"]);
    assert_eq!(m.weights, [0.25, 0.5]);
    // Strip 0 1 2 3 4: (0 1 2) (1 3 2) (2 3 4), every triangle counter-clockwise like the first.
    assert_eq!(m.primitives[0].triangles, [[0, 1, 2], [1, 3, 2], [2, 3, 4]]);
    assert_eq!(m.primitives[0].topology, marey_io::Topology::TriangleStrip);
    // Fan 2 0 1 3: (0 1 2) (1 3 2).
    assert_eq!(m.primitives[1].triangles, [[0, 1, 2], [1, 3, 2]]);
    // Unindexed strip: the same as the indexed one.
    assert_eq!(m.primitives[2].triangles, m.primitives[0].triangles);
    // Points: no triangles, reported.
    assert!(m.primitives[3].triangles.is_empty());
    assert!(s
        .warnings
        .iter()
        .any(|w| w.contains("/meshes/0/primitives/3/mode") && w.contains("POINTS")));
    // Eight influences: set 0 (bytes, 64 / 255 each) then set 1 (floats), normalised together.
    let p = &m.primitives[0];
    assert_eq!(p.influences.per_vertex, 8);
    let (j, w) = p.influences.vertex(4);
    assert_eq!(j, [0, 1, 2, 0, 1, 2, 0, 1]);
    let b = 64.0 / 255.0;
    let sum = 2.0 * b + 0.5;
    let want = [b / sum, b / sum, 0.0, 0.0, 0.25 / sum, 0.25 / sum, 0.0, 0.0];
    for (a, b) in w.iter().zip(want) {
        assert!((a - b).abs() < 1e-15, "{w:?} vs {want:?}");
    }
    // Stored sums are 2 * 64 / 255 + 0.5 = 1.00196: within the tolerance, so not reported.
    assert!(
        !s.warnings.iter().any(|w| w.contains("do not sum to 1")),
        "{:?}",
        s.warnings
    );
    assert_eq!(p.targets[1].normals.len(), 5);
    assert_eq!(p.targets[0].name, "up");
    // The skinned node's own transform is not the mesh's: identity for skinned instances.
    let models = vec![marey::f64::Mat4::from_translation(marey::f64::Vec3::X); 4];
    assert_eq!(
        s.mesh_transform(&s.mesh_instances[0], 0, &models),
        Some(marey::f64::Mat4::IDENTITY)
    );
    // Primitives 2 and 3 have no influences: not skinned, moved by their node (joint 0 of the
    // runtime order is node 0), by `mesh_transform` and `surfaces` alike.
    let node = s.skeleton.from_raw_index(0).unwrap();
    let mut models = vec![marey::f64::Mat4::IDENTITY; 4];
    models[node] = marey::f64::Mat4::from_translation(marey::f64::Vec3::new(100.0, 0.0, 0.0));
    let inst = &s.mesh_instances[0];
    assert_eq!(s.primitive_skin(inst, 0), Some(0));
    assert_eq!(s.primitive_skin(inst, 2), None);
    assert_eq!(s.mesh_transform(inst, 2, &models), Some(models[node]));
    for surface in s.surfaces().unwrap() {
        let rigid =
            matches!(surface.placement, marey_io::Placement::Rigid { joint } if joint == node);
        assert_eq!(
            rigid,
            surface.primitive >= 2,
            "primitive {}",
            surface.primitive
        );
        assert_eq!(
            s.mesh_transform(inst, surface.primitive, &models),
            Some(if rigid {
                models[node]
            } else {
                marey::f64::Mat4::IDENTITY
            })
        );
    }
}

/// A change that breaks the document, and the JSON pointer the error must name.
type Damage = Box<dyn Fn(&mut Value)>;

#[test]
fn malformed_meshes_are_errors_naming_file_and_pointer() {
    let base = {
        let mut d = hand_document();
        d["meshes"][0]["primitives"][2]["mode"] = json!(5);
        d
    };
    load_doc(&base).unwrap_or_else(|e| panic!("the base document must load: {e}"));
    let p0 = "/meshes/0/primitives/0";
    let cases: Vec<(Damage, String)> = vec![
        // POSITION of the wrong type (the NORMAL accessor is VEC3 too: use a VEC4 one).
        (
            Box::new(|d| d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(2)),
            format!("{p0}/attributes/POSITION"),
        ),
        // An attribute with fewer elements than POSITION.
        (
            Box::new(|d| d["accessors"][1]["count"] = json!(4)),
            format!("{p0}/attributes/NORMAL"),
        ),
        // An accessor index past the end.
        (
            Box::new(|d| d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = json!(99)),
            "/meshes/0/primitives/0/attributes".into(),
        ),
        // Weights as unnormalized bytes.
        (
            Box::new(|d| d["accessors"][4]["normalized"] = json!(false)),
            format!("{p0}/attributes/WEIGHTS_0"),
        ),
        // JOINTS_1 without JOINTS_0.
        (
            Box::new(|d| {
                let a = d["meshes"][0]["primitives"][0]["attributes"]
                    .as_object_mut()
                    .unwrap();
                a.remove("JOINTS_0");
            }),
            format!("{p0}/attributes/JOINTS_1"),
        ),
        // WEIGHTS_1 without JOINTS_1.
        (
            Box::new(|d| {
                let a = d["meshes"][0]["primitives"][0]["attributes"]
                    .as_object_mut()
                    .unwrap();
                a.remove("JOINTS_1");
            }),
            format!("{p0}/attributes/WEIGHTS_1"),
        ),
        // An index past the vertices.
        (
            Box::new(|d| d["meshes"][0]["primitives"][0]["indices"] = json!(11)),
            format!("{p0}/indices"),
        ),
        // Indices as floats (a SCALAR accessor over the same bytes: half as many floats).
        (
            Box::new(|d| {
                let i = d["meshes"][0]["primitives"][0]["indices"].as_u64().unwrap() as usize;
                let a = &mut d["accessors"][i];
                assert_eq!(a["type"], "SCALAR");
                a["count"] = json!(a["count"].as_u64().unwrap() / 2);
                a["componentType"] = json!(5126);
            }),
            format!("{p0}/indices"),
        ),
        // Unknown mode.
        (
            Box::new(|d| d["meshes"][0]["primitives"][0]["mode"] = json!(9)),
            format!("{p0}/mode"),
        ),
        // Two indices for a strip.
        (
            Box::new(|d| d["accessors"][6]["count"] = json!(2)),
            format!("{p0}/indices"),
        ),
        // A primitive with a different number of morph targets.
        (
            Box::new(|d| {
                d["meshes"][0]["primitives"][1]["targets"]
                    .as_array_mut()
                    .unwrap()
                    .pop();
            }),
            "/meshes/0/primitives/1/targets".into(),
        ),
        // Default weights of the wrong length.
        (
            Box::new(|d| d["meshes"][0]["weights"] = json!([1.0])),
            "/meshes/0/weights".into(),
        ),
        // A morph target accessor of another length.
        (
            Box::new(|d| d["meshes"][0]["primitives"][0]["targets"][0]["POSITION"] = json!(7)),
            format!("{p0}/targets/0/POSITION"),
        ),
        // A joint index past the skin's three joints.
        (
            Box::new(|d| d["skins"][0]["joints"] = json!([1, 2])),
            format!("{p0}/attributes/JOINTS_"),
        ),
    ];
    for (k, (damage, pointer)) in cases.iter().enumerate() {
        let mut d = base.clone();
        damage(&mut d);
        match std::panic::catch_unwind(|| load_doc(&d)) {
            Err(_) => panic!("case {k}: panicked"),
            Ok(Ok(_)) => panic!("case {k}: accepted, expected an error at {pointer}"),
            Ok(Err(e)) => {
                let msg = e.to_string();
                assert!(matches!(e, marey_io::Error::Gltf { .. }), "case {k}: {msg}");
                assert!(msg.starts_with("hand.gltf: "), "case {k}: {msg}");
                assert!(
                    msg.contains(pointer.as_str()),
                    "case {k}: {msg} lacks {pointer}"
                );
            }
        }
    }
    // A NaN position and a negative weight, written into the bytes.
    for (acc, value, pointer) in [
        (0usize, f32::NAN, format!("{p0}/attributes/POSITION")),
        (5, -0.25, format!("{p0}/attributes/WEIGHTS_1")),
    ] {
        let mut d = hand_document();
        d["meshes"][0]["primitives"][2]["mode"] = json!(5);
        let view = d["accessors"][acc]["bufferView"].as_u64().unwrap() as usize;
        let off = d["bufferViews"][view]["byteOffset"].as_u64().unwrap() as usize;
        let uri = d["buffers"][0]["uri"].as_str().unwrap().to_string();
        let mut bin = b64_decode(&uri[uri.find(',').unwrap() + 1..]);
        bin[off..off + 4].copy_from_slice(&value.to_le_bytes());
        let mut d2 = Doc {
            bin,
            ..Doc::default()
        };
        d2.views = serde_json::from_value(d["bufferViews"].clone()).unwrap();
        d2.accessors = serde_json::from_value(d["accessors"].clone()).unwrap();
        let d = d2.finish(d);
        let e = load_doc(&d)
            .err()
            .unwrap_or_else(|| panic!("{pointer}: accepted"));
        assert!(e.to_string().contains(pointer.as_str()), "{e}");
    }
}

/// Damaged copies of real files (digits of the JSON changed, bytes of the binary chunk
/// replaced): each loads or fails with an error naming the file, and none panics.
#[test]
fn damaged_real_files_never_panic() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for f in [
        "khronos-sample-models/via-bevy/Fox.glb",
        "khronos-sample-models/via-raylib/AnimatedMorphCube.glb",
    ] {
        let bytes = std::fs::read(data.join(f)).unwrap();
        let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
        let digits: Vec<usize> = (20..20 + json_len)
            .filter(|&i| bytes[i].is_ascii_digit())
            .collect();
        let (mut errors, mut loaded) = (0, 0);
        for round in 0..300 {
            let mut b = bytes.clone();
            for _ in 0..1 + next() % 3 {
                if round % 2 == 0 {
                    let i = digits[next() as usize % digits.len()];
                    b[i] = b'0' + (next() % 10) as u8;
                } else {
                    let i = 20 + json_len + 8 + next() as usize % (b.len() - json_len - 28);
                    b[i] = (next() & 0xff) as u8;
                }
            }
            match std::panic::catch_unwind(|| marey_io::load_gltf_bytes(&b, "damaged.glb")) {
                Err(_) => panic!("{f} round {round}: panicked"),
                Ok(Ok(s)) => {
                    // Whatever loads also deforms (or refuses to) without panicking.
                    for surf in s.surfaces().into_iter().flatten() {
                        let mut p = vec![marey::f64::Vec3::ZERO; surf.mesh.num_vertices()];
                        let clip = s.clips.first();
                        let m = marey::f64::deform::Method::DualQuat;
                        let _ = surf.deform_times(&s.skeleton, clip, &[0.3], m, &mut p, &mut []);
                    }
                    loaded += 1;
                }
                Ok(Err(e)) => {
                    assert!(e.to_string().starts_with("damaged.glb"), "{e}");
                    errors += 1;
                }
            }
        }
        println!("{f}: {loaded} loaded, {errors} refused");
        assert!(errors > 0);
    }
}

/// Without a clip every frame is the rest pose with the default weights: each frame of
/// `deform_times` equals `deform_poses` of the rest pose, and a non-finite time is still an
/// error naming its index.
#[test]
fn deform_without_a_clip_is_the_rest_pose_every_frame() {
    let mut doc = hand_document();
    doc["meshes"][0]["primitives"][2]["mode"] = json!(5);
    let s = load_doc(&doc).unwrap();
    let rest = s.skeleton.rest_pose();
    for surf in s.surfaces().unwrap() {
        let v = surf.mesh.num_vertices();
        for method in [
            marey::f64::deform::Method::Linear,
            marey::f64::deform::Method::DualQuat,
        ] {
            let zero = marey::f64::Vec3::ZERO;
            let mut frames = vec![zero; 3 * v];
            surf.deform_times(
                &s.skeleton,
                None,
                &[0.0, 1.0, 2.5],
                method,
                &mut frames,
                &mut [],
            )
            .unwrap();
            let mut one = vec![zero; v];
            surf.deform_poses(&s.skeleton, rest, &[], method, &mut one, &mut [])
                .unwrap();
            for f in 0..3 {
                assert_eq!(
                    &frames[f * v..][..v],
                    &one[..],
                    "primitive {}",
                    surf.primitive
                );
            }
            let e = surf.deform_times(
                &s.skeleton,
                None,
                &[0.0, f64::NAN],
                method,
                &mut frames[..2 * v],
                &mut [],
            );
            assert!(matches!(
                e,
                Err(marey::Error::NonFinite {
                    what: "times",
                    index: 1,
                    ..
                })
            ));
        }
    }
}
