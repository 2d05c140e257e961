//! `marey skin`: the JSON shape, Fox's vertices at 0.5 s of Walk against three.js r187's answer
//! key, OBJ and PLY files read back, and user errors (one line, exit 1, nothing written).

mod common;

use common::{data, fails, ok, tmpdir};
use serde_json::Value;

const FOX: &str = "khronos-sample-models/via-bevy/Fox.glb";
const CUBE: &str = "khronos-sample-models/via-raylib/AnimatedMorphCube.glb";

fn points(v: &Value) -> Vec<[f64; 3]> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let c = p.as_array().unwrap();
            assert_eq!(c.len(), 3);
            [0, 1, 2].map(|k| c[k].as_f64().unwrap())
        })
        .collect()
}

fn max_diff(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn json_shape_and_fox_answer_key() {
    let Some(fox) = data(FOX) else { return };
    let f = fox.to_str().unwrap();
    let out = ok(&[
        "skin", f, "--clip", "Walk", "--time", "0.5", "--format", "json",
    ]);
    let doc: Value = serde_json::from_str(&out).unwrap();
    let obj = doc.as_object().unwrap();
    assert_eq!(obj.keys().collect::<Vec<_>>(), ["meshes"]);
    let meshes = doc["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), 1);
    let m = meshes[0].as_object().unwrap();
    let mut keys: Vec<&String> = m.keys().collect();
    keys.sort();
    assert_eq!(keys, ["node", "normals", "positions", "primitive"]);
    assert_eq!(
        (m["node"].as_u64(), m["primitive"].as_u64()),
        (Some(1), Some(0))
    );
    let got = points(&m["positions"]);
    assert_eq!(got.len(), 1728);
    assert!(
        m["normals"].as_array().unwrap().is_empty(),
        "Fox has no normals"
    );

    let Some(key) = data("answers/gltf-skinned-three-r187.json") else {
        return;
    };
    let key: Value = serde_json::from_slice(&std::fs::read(key).unwrap()).unwrap();
    let case = &key["cases"][0];
    assert!(case["file"].as_str().unwrap().ends_with("Fox.glb"));
    assert_eq!(case["time"].as_f64(), Some(0.5));
    let want = points(&case["meshes"][0]["positions"]);
    let size = want.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    let d = max_diff(&got, &want);
    // three.js computes in float32: 2e-4 of the mesh's size (MANIFEST.md).
    assert!(d <= 2e-4 * size, "{d} > 2e-4 x {size}");

    // Dual quaternions differ from linear blending, but not by much on a walking fox.
    let out = ok(&[
        "skin", f, "--clip", "Walk", "--time", "0.5", "--method", "dqs", "--format", "json",
    ]);
    let dq: Value = serde_json::from_str(&out).unwrap();
    let dq = points(&dq["meshes"][0]["positions"]);
    let d = max_diff(&dq, &got);
    assert!(d > 0.0 && d < 0.1 * size, "{d}");
    // So do centres of rotation.
    let out = ok(&[
        "skin", f, "--clip", "Walk", "--time", "0.5", "--method", "cor", "--format", "json",
    ]);
    let cor: Value = serde_json::from_str(&out).unwrap();
    let cor = points(&cor["meshes"][0]["positions"]);
    let d = max_diff(&cor, &got);
    assert!(d > 0.0 && d < 0.1 * size, "{d}");
}

#[test]
fn normals_and_rigid_morphed_meshes() {
    let Some(cube) = data(CUBE) else { return };
    let f = cube.to_str().unwrap();
    let out = ok(&["skin", f, "--time", "0.5", "--format", "json"]);
    let doc: Value = serde_json::from_str(&out).unwrap();
    let m = &doc["meshes"][0];
    let n = points(&m["normals"]);
    assert_eq!(n.len(), 24);
    for v in &n {
        let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-9, "{len}");
    }
    // The cube (vertices 0.01 from its centre) is drawn by its node, which scales it by 100.
    let p = points(&m["positions"]);
    assert!(p.iter().flatten().any(|x| x.abs() > 0.5));
    assert!(p.iter().flatten().all(|x| x.abs() < 3.0));
    // The table has one row per vertex and a header.
    let table = ok(&["skin", f, "--time", "0.5"]);
    assert_eq!(table.lines().count(), 25);
    assert!(table.lines().next().unwrap().contains("nx"));
}

#[test]
fn obj_and_ply_are_written_and_read_back() {
    let Some(fox) = data(FOX) else { return };
    let f = fox.to_str().unwrap();
    let dir = tmpdir("skin-out");
    let json = ok(&[
        "skin", f, "--clip", "Walk", "--time", "0.25", "--format", "json",
    ]);
    let want = points(&serde_json::from_str::<Value>(&json).unwrap()["meshes"][0]["positions"]);

    let objp = dir.join("fox.obj");
    let out = common::marey(&[
        "skin",
        f,
        "--clip",
        "Walk",
        "--time",
        "0.25",
        "--out",
        objp.to_str().unwrap(),
    ]);
    assert!(out.status.success() && out.stdout.is_empty());
    let summary = String::from_utf8(out.stderr).unwrap();
    assert!(
        summary.contains("1728 vertices") && summary.contains("576 triangles"),
        "{summary}"
    );
    let text = std::fs::read_to_string(&objp).unwrap();
    let mut v = Vec::new();
    let mut faces = 0;
    for line in text.lines() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("v") => {
                let c: Vec<f64> = w.map(|x| x.parse().unwrap()).collect();
                v.push([c[0], c[1], c[2]]);
            }
            Some("f") => {
                let idx: Vec<usize> = w
                    .map(|x| x.split('/').next().unwrap().parse().unwrap())
                    .collect();
                assert_eq!(idx.len(), 3);
                assert!(idx.iter().all(|&i| (1..=1728).contains(&i)));
                faces += 1;
            }
            _ => {}
        }
    }
    assert_eq!(faces, 576);
    assert!(max_diff(&v, &want) < 1e-9);

    let plyp = dir.join("fox.ply");
    ok(&[
        "skin",
        f,
        "--clip",
        "Walk",
        "--time",
        "0.25",
        "--out",
        plyp.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&plyp).unwrap();
    let (head, body) = text.split_once("end_header\n").unwrap();
    assert!(head.starts_with("ply\nformat ascii 1.0\n"));
    assert!(head.contains("element vertex 1728") && head.contains("element face 576"));
    let lines: Vec<&str> = body.lines().collect();
    assert_eq!(lines.len(), 1728 + 576);
    let pv: Vec<[f64; 3]> = lines[..1728]
        .iter()
        .map(|l| {
            let c: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [c[0], c[1], c[2]]
        })
        .collect();
    assert!(max_diff(&pv, &want) < 1e-9);
    assert!(lines[1728].starts_with("3 "));

    // .glb: a static mesh in single precision, read back by marey's own reader.
    let glbp = dir.join("fox.glb");
    ok(&[
        "skin",
        f,
        "--clip",
        "Walk",
        "--time",
        "0.25",
        "--out",
        glbp.to_str().unwrap(),
    ]);
    let back = marey_io::load(&glbp).unwrap_or_else(|e| panic!("{e}"));
    assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    assert_eq!(back.meshes.len(), 1);
    let p = &back.meshes[0].primitives[0];
    assert_eq!((p.vertex_count, p.triangles.len()), (1728, 576));
    let size = want.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(max_diff(&p.positions, &want) <= 1e-7 * size);
    assert!(back.skins.is_empty() && back.clips.is_empty());
}

#[test]
fn user_errors() {
    let dir = tmpdir("skin-err");
    let missing = dir.join("nope.glb");
    let m = missing.to_str().unwrap();
    fails(
        &["skin", m, "--time", "0"],
        &[&format!("{m}: no such file")],
    );
    let Some(fox) = data(FOX) else { return };
    let f = fox.to_str().unwrap();
    fails(
        &["skin", f, "--time", "0", "--method", "slerp"],
        &[f, "unknown method", "lbs"],
    );
    fails(&["skin", f, "--time", "nan"], &[f, "--time"]);
    fails(
        &["skin", f, "--time", "0", "--clip", "Fly"],
        &[f, "no clip \"Fly\""],
    );
    let bad = dir.join("fox.stl");
    fails(
        &["skin", f, "--time", "0", "--out", bad.to_str().unwrap()],
        &["fox.stl", ".obj"],
    );
    assert!(!bad.exists());
    fails(&["skin", f], &["--time"]);
    // A file without meshes.
    if let Some(bvh) = data("bvh/bvhio/example.bvh") {
        let b = bvh.to_str().unwrap();
        fails(&["skin", b, "--time", "0"], &[b, "no meshes"]);
    }
}
