//! `marey sample`, `fk` and `convert` on real files from ../shared/data: the pinned JSON shape,
//! world matrices checked against an independent forward kinematics, the MANIFEST's Fox value,
//! `.npy` output against `sample`, and a BVH -> glb -> BVH round trip.

mod common;

use common::{arr, data, mul, ok, read_npy, tmpdir, trs};
use serde_json::Value;

const FOX: &str = "khronos-sample-models/via-bevy/Fox.glb";
const WALK01: &str = "bvh/bvh-toolbox/walk01.bvh";

fn sample_json(file: &std::path::Path, extra: &[&str]) -> (String, Value) {
    let mut args = vec!["sample", file.to_str().unwrap(), "--format", "json"];
    args.extend_from_slice(extra);
    let text = ok(&args);
    assert_eq!(text.lines().count(), 1, "one JSON object on one line");
    let v: Value = serde_json::from_str(&text).expect("valid JSON");
    (text, v)
}

/// Checks the pinned shape and that world = parent world x local TRS (root: world = local).
/// Returns the nodes.
fn check_shape_and_fk(text: &str, v: &Value, clip: &str, time: f64) -> Vec<Value> {
    // Keys in the documented order.
    let (c, t, n) = (
        text.find("\"clip\"").unwrap(),
        text.find("\"time\"").unwrap(),
        text.find("\"nodes\"").unwrap(),
    );
    assert!(c < t && t < n, "key order clip, time, nodes");
    let obj = v.as_object().expect("an object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["clip", "nodes", "time"]);
    assert_eq!(v["clip"], clip);
    assert_eq!(v["time"].as_f64(), Some(time));
    let nodes = v["nodes"].as_array().expect("nodes").clone();
    assert!(!nodes.is_empty());
    let mut roots = 0;
    for (i, node) in nodes.iter().enumerate() {
        let mut k: Vec<&str> = node
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        k.sort_unstable();
        assert_eq!(k, ["index", "local", "name", "parent", "world"], "{node}");
        let mut lk: Vec<&str> = node["local"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        lk.sort_unstable();
        assert_eq!(lk, ["rotation", "scale", "translation"]);
        assert_eq!(node["index"].as_u64(), Some(i as u64), "index order");
        assert!(node["name"].is_string());
        let local = trs(
            arr::<3>(&node["local"]["translation"]),
            arr::<4>(&node["local"]["rotation"]),
            arr::<3>(&node["local"]["scale"]),
        );
        let world = arr::<16>(&node["world"]);
        assert_eq!(
            [world[3], world[7], world[11], world[15]],
            [0.0, 0.0, 0.0, 1.0]
        );
        let parent = node["parent"].as_i64().expect("integer parent");
        let expected = if parent == -1 {
            roots += 1;
            local
        } else {
            assert!(parent >= 0 && (parent as usize) < nodes.len(), "{parent}");
            let pw = arr::<16>(&nodes[parent as usize]["world"]);
            mul(&pw, &local)
        };
        let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in world.iter().zip(&expected) {
            assert!(
                (a - b).abs() <= 1e-9 * scale,
                "node {i}: world {world:?} expected {expected:?}"
            );
        }
    }
    assert!(roots >= 1);
    nodes
}

#[test]
fn sample_json_fox_shape_fk_and_manifest_value() {
    let Some(fox) = data(FOX) else { return };
    let (text, v) = sample_json(&fox, &["--clip", "Walk", "--time", "0.5"]);
    let nodes = check_shape_and_fk(&text, &v, "Walk", 0.5);
    // Every node of the file, joints or not: 24 joints + "root" + the mesh node "fox".
    assert_eq!(nodes.len(), 26);
    assert_eq!(nodes[1]["name"], "fox");
    // MANIFEST.md: Fox, Walk, b_Head_05, t = 0.5 s: (-0.244342, 53.124714, 39.433202).
    let head = nodes.iter().find(|n| n["name"] == "b_Head_05").unwrap();
    let w = arr::<16>(&head["world"]);
    let want = [-0.244342, 53.124714, 39.433202];
    for k in 0..3 {
        assert!((w[12 + k] - want[k]).abs() < 1e-5, "{:?}", &w[12..15]);
    }
    // The clip by index and the joint by #N give the same node.
    let idx = head["index"].as_u64().unwrap();
    let sel = format!("#{idx}");
    let (_, by_index) = sample_json(&fox, &["--clip", "1", "--time", "0.5", "--joint", &sel]);
    assert_eq!(by_index["clip"], "Walk");
    assert_eq!(by_index["nodes"].as_array().unwrap().len(), 1);
    assert_eq!(&by_index["nodes"][0], head);
    let (_, by_name) = sample_json(
        &fox,
        &["--clip", "Walk", "--time", "0.5", "--joint", "b_Head_05"],
    );
    assert_eq!(&by_name["nodes"][0], head);
    // The table form runs and lists every node.
    let table = ok(&[
        "sample",
        fox.to_str().unwrap(),
        "--clip",
        "Walk",
        "--time",
        "0.5",
    ]);
    assert!(table.contains("b_Head_05"));
    assert_eq!(table.lines().count(), 2 + 26);
}

#[test]
fn sample_json_bvh_shape_and_end_sites() {
    let Some(bvh) = data(WALK01) else { return };
    let (text, v) = sample_json(&bvh, &["--time", "0.25"]);
    let nodes = check_shape_and_fk(&text, &v, "walk01", 0.25);
    assert_eq!(nodes[0]["name"], "Hips");
    assert_eq!(nodes[0]["parent"], -1);
    // End Sites are joints named after their parent with "_end", right after it in file order.
    let ends: Vec<&Value> = nodes
        .iter()
        .filter(|n| n["name"].as_str().unwrap().ends_with("_end"))
        .collect();
    assert!(!ends.is_empty());
    for e in ends {
        let p = e["parent"].as_i64().unwrap() as usize;
        let pname = nodes[p]["name"].as_str().unwrap();
        assert_eq!(e["name"].as_str().unwrap(), format!("{pname}_end"));
    }
    // A time between frames differs from the rest pose: the clip is really sampled.
    let (_, t0) = sample_json(&bvh, &["--time", "0"]);
    assert_ne!(t0["nodes"][0]["world"], v["nodes"][0]["world"]);
}

fn fk_npy(
    file: &std::path::Path,
    dir: &std::path::Path,
    name: &str,
    extra: &[&str],
) -> common::Npy {
    let out = dir.join(name);
    let mut args = vec!["fk", file.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    ok(&args);
    read_npy(&std::fs::read(&out).expect("npy written"))
}

/// `fk --fps 10` on Fox's Walk (0.7083 s): frames at `i / 10` s, printed short (`0.6`, not
/// `0.6000000000000001` as `6 * 0.1` prints), then the clip's end as the last frame, the same
/// in the CSV and the JSON.
#[test]
fn fk_frames_are_i_over_fps_printed_short_and_end_on_the_clip_end() {
    let Some(fox) = data(FOX) else { return };
    let dir = tmpdir("fk-times");
    let (csv, json) = (dir.join("walk.csv"), dir.join("walk.json"));
    for out in [&csv, &json] {
        let args = ["fk", fox.to_str().unwrap(), "--clip", "Walk", "--fps", "10"];
        ok(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let times: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(times.len(), 9, "{times:?}");
    for (i, t) in times[..8].iter().enumerate() {
        assert_eq!(*t, format!("{}", i as f64 / 10.0));
    }
    assert_eq!(times[6], "0.6");
    let end: f64 = times[8].parse().unwrap();
    assert!(end > 0.708 && end < 0.709, "{end}");
    let j: Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let jt: Vec<f64> = j["times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    let want: Vec<f64> = times.iter().map(|t| t.parse().unwrap()).collect();
    assert_eq!(jt, want);
    assert_eq!(j["frame_time"], 0.1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fk_npy_matches_sample_at_frame_times() {
    let Some(bvh) = data(WALK01) else { return };
    let dir = tmpdir("fk-npy");
    let npy = fk_npy(&bvh, &dir, "walk.npy", &[]);
    assert_eq!(npy.shape.len(), 3);
    let (nf, nj) = (npy.shape[0], npy.shape[1]);
    assert_eq!(npy.shape[2], 3);
    assert!(
        npy.header.contains(&format!("'shape': ({nf}, {nj}, 3)")),
        "{}",
        npy.header
    );
    // The same run as JSON: its times and positions equal the .npy's.
    let json_path = dir.join("walk.json");
    ok(&[
        "fk",
        bvh.to_str().unwrap(),
        "--out",
        json_path.to_str().unwrap(),
    ]);
    let j: Value = serde_json::from_slice(&std::fs::read(&json_path).unwrap()).unwrap();
    let times: Vec<f64> = j["times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert_eq!(times.len(), nf);
    assert_eq!(j["joints"].as_array().unwrap().len(), nj);
    let dt = j["frame_time"].as_f64().unwrap();
    assert!(dt > 0.0);
    for f in [0, 1, nf / 2, nf - 1] {
        assert!((times[f] - f as f64 * dt).abs() < 1e-12);
        let (_, s) = sample_json(&bvh, &["--time", &times[f].to_string()]);
        let nodes = s["nodes"].as_array().unwrap();
        assert_eq!(nodes.len(), nj);
        for (r, node) in nodes.iter().enumerate() {
            let w = arr::<16>(&node["world"]);
            for k in 0..3 {
                let v = npy.values[(f * nj + r) * 3 + k];
                assert!(
                    (v - w[12 + k]).abs() < 1e-9,
                    "frame {f} joint {r}: {v} vs {}",
                    w[12 + k]
                );
                let jv = j["positions"][f][r][k].as_f64().unwrap();
                // serde_json's default float parser is within an ulp or two, not exact.
                assert!((jv - v).abs() <= 1e-14 * v.abs().max(1.0), "{jv} vs {v}");
            }
        }
    }
    // Frames cover the clip: the last is within one frame of the end.
    let inspect = ok(&["inspect", bvh.to_str().unwrap()]);
    assert!(inspect.contains("walk01"), "{inspect}");
    // --fps resamples: Fox's Walk (0.708333 s) at 30 fps has 23 frames (0 to 0.7 s, then the
    // clip's end) of 26 nodes.
    if let Some(fox) = data(FOX) {
        let npy = fk_npy(&fox, &dir, "fox.npy", &["--clip", "Walk", "--fps", "30"]);
        assert_eq!(npy.shape, [23, 26, 3]);
        let (_, s) = sample_json(
            &fox,
            &["--clip", "Walk", "--time", &(10.0f64 / 30.0).to_string()],
        );
        for (r, node) in s["nodes"].as_array().unwrap().iter().enumerate() {
            let w = arr::<16>(&node["world"]);
            for k in 0..3 {
                assert!((npy.values[(10 * 26 + r) * 3 + k] - w[12 + k]).abs() < 1e-9);
            }
        }
        // CSV: a header of frame, time and 3 columns per node, one row per frame.
        let csv = dir.join("fox.csv");
        ok(&[
            "fk",
            fox.to_str().unwrap(),
            "--clip",
            "Walk",
            "--fps",
            "30",
            "--out",
            csv.to_str().unwrap(),
        ]);
        let text = std::fs::read_to_string(&csv).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + 23);
        assert_eq!(lines[0].split(',').count(), 2 + 3 * 26);
        assert!(lines[0].starts_with("frame,time,root.x,root.y,root.z,fox.x"));
        let row: Vec<f64> = lines[11].split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(row[0], 10.0);
        assert_eq!(&row[2..], &npy.values[10 * 78..11 * 78]);
    }
    // No temporary files are left beside the outputs.
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.starts_with('.'), "leftover {name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn convert_bvh_glb_bvh_round_trip() {
    let Some(bvh) = data(WALK01) else { return };
    let dir = tmpdir("convert");
    let glb = dir.join("walk.glb");
    let back = dir.join("walk01.bvh");
    ok(&["convert", bvh.to_str().unwrap(), glb.to_str().unwrap()]);
    ok(&["convert", glb.to_str().unwrap(), back.to_str().unwrap()]);
    let a = fk_npy(&bvh, &dir, "a.npy", &[]);
    let b = fk_npy(&back, &dir, "b.npy", &[]);
    assert_eq!(a.shape, b.shape);
    let worst = a
        .values
        .iter()
        .zip(&b.values)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    // Frame 0 (t = 0 in both) differs only by glb's f32 storage: positions about 100 units.
    let nj3 = a.shape[1] * 3;
    let first = a.values[..nj3]
        .iter()
        .zip(&b.values[..nj3])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(
        first < 1e-4,
        "round trip moved a joint at frame 0 by {first}"
    );
    // Later frames also drift in time: walk01's "Frame Time: 0.0416667" is read back from the glb
    // as exactly 1/24 s (marey-io snaps even key spacing to a whole rate), 3.3e-7 s per frame,
    // about 1.6e-3 units at the last frame.
    assert!(worst < 1e-2, "round trip moved a joint by {worst}");
    // The same joints by name, in the same order.
    let (_, sa) = sample_json(&bvh, &["--time", "0"]);
    let (_, sb) = sample_json(&back, &["--time", "0"]);
    let names = |v: &Value| -> Vec<String> {
        v["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n["name"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(names(&sa), names(&sb));
    // Resampling on request: 10 fps over walk01's 4.17 s gives 42 whole frames (0 to 4.1 s) and
    // a 43rd holding the clip's end (BVH frames are evenly spaced, so it is at 4.2 s).
    let slow = dir.join("slow.bvh");
    ok(&[
        "convert",
        bvh.to_str().unwrap(),
        slow.to_str().unwrap(),
        "--fps",
        "10",
    ]);
    let s = fk_npy(&slow, &dir, "s.npy", &[]);
    assert_eq!(s.shape[0], 43);
    // The glTF text form also works.
    let gltf = dir.join("walk.gltf");
    ok(&["convert", bvh.to_str().unwrap(), gltf.to_str().unwrap()]);
    let g = fk_npy(&gltf, &dir, "g.npy", &[]);
    assert_eq!(g.shape, a.shape);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn inspect_lists_tree_clips_skins_meshes_warnings() {
    let Some(fox) = data(FOX) else { return };
    let text = ok(&["inspect", fox.to_str().unwrap()]);
    for want in [
        "skeleton: 26 nodes",
        "#8 b_Head_05",
        "clips: 3",
        "\"Walk\": duration 0.708333 s",
        "LINEAR",
        "skins: 1",
        "24 joints",
        "meshes: 1",
        "1728 vertices",
        "warnings: 0",
    ] {
        assert!(text.contains(want), "{want:?} missing from\n{text}");
    }
    // Indentation follows depth: b_Root_00 (depth 2) is indented more than _rootJoint.
    let indent = |name: &str| {
        let l = text.lines().find(|l| l.contains(name)).unwrap();
        l.len() - l.trim_start().len()
    };
    assert!(indent("b_Root_00") > indent("_rootJoint"));
    // A file with warnings lists them (SimpleSkin's non-unit keyframe quaternions).
    if let Some(skin) = data("khronos-sample-models/via-bevy/SimpleSkin.gltf") {
        let text = ok(&["inspect", skin.to_str().unwrap()]);
        let line = text.lines().find(|l| l.starts_with("warnings: ")).unwrap();
        let n: usize = line["warnings: ".len()..].parse().unwrap();
        assert!(n >= 1, "{text}");
        let after: Vec<&str> = text
            .lines()
            .skip_while(|l| !l.starts_with("warnings: "))
            .skip(1)
            .collect();
        assert_eq!(after.len(), n);
    }
}

#[test]
fn fk_npy_matches_three_js_bvh_answers() {
    let Some(answers) = data("answers/bvh-world-three-r187.json") else {
        return;
    };
    let doc: Value = serde_json::from_slice(&std::fs::read(answers).unwrap()).unwrap();
    let dir = tmpdir("fk-three");
    let mut checked = 0;
    for case in doc["cases"].as_array().unwrap() {
        let Some(file) = data(case["file"].as_str().unwrap()) else {
            continue;
        };
        let npy = fk_npy(&file, &dir, "three.npy", &[]);
        // three.js adds the root OFFSET to the root's position channels; marey (like bvh-toolbox
        // and bvhio) lets the channels replace it, so every joint of three.js's answer is shifted
        // by the root OFFSET (zero in 01_01 and Boxing_Toes, not in the PyMO walk).
        let text = std::fs::read_to_string(&file).unwrap();
        let offset_line = text
            .lines()
            .find(|l| l.trim_start().starts_with("OFFSET"))
            .unwrap();
        let root_offset: Vec<f64> = offset_line
            .split_whitespace()
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        let names = case["names"].as_array().unwrap();
        let nj = npy.shape[1];
        assert_eq!(nj, names.len(), "{}", file.display());
        for (i, f) in case["frames"].as_array().unwrap().iter().enumerate() {
            let f = f.as_u64().unwrap() as usize;
            assert!(f < npy.shape[0]);
            let want = &case["positions"][i];
            // three.js computes in float32: compare to 2e-4 of the skeleton's size.
            let size = (0..nj)
                .map(|j| {
                    arr::<3>(&want[j])
                        .iter()
                        .fold(0.0f64, |m, x| m.max(x.abs()))
                })
                .fold(1.0, f64::max);
            for j in 0..nj {
                let w = arr::<3>(&want[j]);
                for k in 0..3 {
                    let v = npy.values[(f * nj + j) * 3 + k] + root_offset[k];
                    assert!(
                        (v - w[k]).abs() <= 2e-4 * size,
                        "{} frame {f} joint {j} ({}): {v} vs three.js {}",
                        file.display(),
                        names[j],
                        w[k]
                    );
                }
            }
            checked += 1;
        }
    }
    eprintln!("checked {checked} frames against three.js");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sample_json_matches_three_js_gltf_answers() {
    let Some(answers) = data("answers/gltf-world-three-r187.json") else {
        return;
    };
    let doc: Value = serde_json::from_slice(&std::fs::read(answers).unwrap()).unwrap();
    // One thread per case: the runs are separate processes.
    let checked: usize = std::thread::scope(|scope| {
        let handles: Vec<_> = doc["cases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|case| scope.spawn(move || check_three_case(case)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).sum()
    });
    eprintln!("checked {checked} poses against three.js");
}

/// Compares `sample` with one case of gltf-world-three-r187.json; returns the poses checked.
fn check_three_case(case: &Value) -> usize {
    let mut checked = 0;
    {
        let rel = case["file"].as_str().unwrap();
        let Some(file) = data(rel) else { return 0 };
        // three.js uses SimpleSkin's non-unit quaternions as stored (norm 1.000232); marey
        // normalises them, so its matrices differ by about 5e-4 there.
        let tol = if rel.ends_with("SimpleSkin.gltf") {
            2e-3
        } else {
            2e-4
        };
        let clip = case["clip_index"].as_u64().unwrap().to_string();
        for (i, t) in case["times"].as_array().unwrap().iter().enumerate() {
            let t = t.as_f64().unwrap();
            let (_, v) = sample_json(&file, &["--clip", &clip, "--time", &t.to_string()]);
            assert_eq!(v["clip"], case["clip"]);
            let nodes = v["nodes"].as_array().unwrap();
            let want = case["world"][i].as_array().unwrap();
            assert_eq!(nodes.len(), want.len(), "{rel}: node count");
            for (n, (node, w)) in nodes.iter().zip(want).enumerate() {
                let got = arr::<16>(&node["world"]);
                let w = arr::<16>(w);
                let size = w.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                for k in 0..16 {
                    assert!(
                        (got[k] - w[k]).abs() <= tol * size,
                        "{rel} clip {clip} t {t} node {n}: {got:?} vs three.js {w:?}"
                    );
                }
            }
            checked += 1;
        }
    }
    checked
}
