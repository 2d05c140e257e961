//! `marey skin --out`: deformed exports keep every attribute and the material, and `--fps`
//! exports many frames (one glTF file that plays them, or one .obj/.ply per frame).

mod common;

use common::{data, marey, ok, tmpdir};
use serde_json::Value;

const CESIUM: &str = "khronos-sample-models/via-ozz-animation/cesium_man.gltf";

fn gltf_json(path: &std::path::Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn cesium_man_export_keeps_uvs_and_material() {
    let Some(src) = data(CESIUM) else { return };
    let dir = tmpdir("skin-export");
    let out = dir.join("x.gltf");
    ok(&[
        "skin",
        src.to_str().unwrap(),
        "--time",
        "0.8",
        "--out",
        out.to_str().unwrap(),
    ]);
    let doc = gltf_json(&out);
    let source = gltf_json(&src);
    let p = &doc["meshes"][0]["primitives"][0];
    assert!(p["attributes"].get("TEXCOORD_0").is_some(), "{p}");
    assert!(p["attributes"].get("NORMAL").is_some(), "{p}");
    assert_eq!(p["material"], 0);
    assert_eq!(doc["materials"], source["materials"]);
    assert_eq!(doc["textures"], source["textures"]);
    assert_eq!(doc["images"].as_array().unwrap().len(), 1);
    // The written positions are the ones `--format json` prints (to f32).
    let printed: Value = serde_json::from_str(&ok(&[
        "skin",
        src.to_str().unwrap(),
        "--time",
        "0.8",
        "--format",
        "json",
    ]))
    .unwrap();
    let back = marey_io::load(&out).unwrap();
    let want = printed["meshes"][0]["positions"].as_array().unwrap();
    let got = &back.meshes[0].primitives[0].positions;
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        for k in 0..3 {
            let w = w[k].as_f64().unwrap();
            assert_eq!(g[k], f64::from(w as f32));
        }
    }
}

#[test]
fn fps_exports_every_frame_up_to_the_end() {
    let Some(src) = data(CESIUM) else { return };
    let dir = tmpdir("skin-frames");
    // CesiumMan's clip is 2 s long: 0, 0.5, ..., 2.0 at 2 fps, 5 frames.
    let obj = dir.join("walk.obj");
    ok(&[
        "skin",
        src.to_str().unwrap(),
        "--fps",
        "2",
        "--out",
        obj.to_str().unwrap(),
    ]);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "walk_0000.obj",
            "walk_0001.obj",
            "walk_0002.obj",
            "walk_0003.obj",
            "walk_0004.obj"
        ]
    );
    assert!(std::fs::read_to_string(dir.join("walk_0004.obj"))
        .unwrap()
        .contains(" at 2 s"));
    let glb = dir.join("walk.glb");
    ok(&[
        "skin",
        src.to_str().unwrap(),
        "--fps",
        "2",
        "--from",
        "0.5",
        "--out",
        glb.to_str().unwrap(),
    ]);
    let back = marey_io::load(&glb).unwrap();
    assert_eq!(back.meshes.len(), 4);
    assert_eq!(back.clips.len(), 1);
    assert_eq!(back.clips[0].duration(), 2.0);
    // Exactly one of --time and --fps.
    let both = marey(&["skin", src.to_str().unwrap(), "--fps", "2", "--time", "1"]);
    assert_eq!(both.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&both.stderr).contains("not both"));
    let neither = marey(&["skin", src.to_str().unwrap()]);
    assert_eq!(neither.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&neither.stderr).contains("--time T"));
}
