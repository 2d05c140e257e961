//! `marey ik` on real files from ../shared/data (skipped when missing): the JSON of `marey
//! sample` plus `reached`, `error` and `iterations`; every world matrix recomputed here from the
//! printed local TRS (parent world x local); the tip on the target when reached; nodes outside
//! the chain as `marey sample` prints them; `#N` chains on robot.glb (two nodes named `Foot.L`);
//! one-line errors with exit status 1; `--bake` over a clip.

mod common;

use common::{arr, data, fails, mul, ok, read_npy, tmpdir, trs};
use serde_json::Value;

const FOX: &str = "khronos-sample-models/via-bevy/Fox.glb";
const ROBOT: &str = "other-gltf/raylib/robot.glb";
const CMU: &str = "bvh/cmu-cgspeed/01_01.bvh";

fn json(args: &[&str]) -> (String, Value) {
    let text = ok(args);
    assert_eq!(text.lines().count(), 1, "one JSON object on one line");
    (
        text.clone(),
        serde_json::from_str(&text).expect("valid JSON"),
    )
}

fn position(node: &Value) -> [f64; 3] {
    let w = arr::<16>(&node["world"]);
    [w[12], w[13], w[14]]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The node with this name (the first).
fn named<'a>(nodes: &'a [Value], name: &str) -> &'a Value {
    nodes
        .iter()
        .find(|n| n["name"] == name)
        .unwrap_or_else(|| panic!("no node {name}"))
}

/// Checks the key order and set, and world = parent world x local TRS for every node.
fn check_shape_and_fk(text: &str, v: &Value) -> Vec<Value> {
    let pos: Vec<usize> = [
        "\"clip\"",
        "\"time\"",
        "\"reached\"",
        "\"error\"",
        "\"iterations\"",
        "\"nodes\"",
    ]
    .iter()
    .map(|k| text.find(k).unwrap_or_else(|| panic!("no key {k}")))
    .collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "key order: {pos:?}");
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["clip", "error", "iterations", "nodes", "reached", "time"]
    );
    assert!(v["reached"].is_boolean() && v["error"].is_f64() && v["iterations"].is_u64());
    let nodes = v["nodes"].as_array().unwrap().clone();
    for (i, node) in nodes.iter().enumerate() {
        assert_eq!(node["index"].as_u64(), Some(i as u64));
        let local = trs(
            arr::<3>(&node["local"]["translation"]),
            arr::<4>(&node["local"]["rotation"]),
            arr::<3>(&node["local"]["scale"]),
        );
        let parent = node["parent"].as_i64().unwrap();
        let expected = if parent < 0 {
            local
        } else {
            mul(&arr::<16>(&nodes[parent as usize]["world"]), &local)
        };
        let world = arr::<16>(&node["world"]);
        let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in world.iter().zip(&expected) {
            assert!(
                (a - b).abs() <= 1e-9 * scale,
                "node {i}: {world:?} vs {expected:?}"
            );
        }
    }
    nodes
}

/// A reachable target for the chain root..tip of `file` at `time`: the tip's position pulled
/// 10% of the way toward the chain root (inside the reach of any chain whose tip can come that
/// close, as legs and arms can).
fn pulled_target(file: &str, clip: &str, time: &str, root: &str, tip: &str) -> [f64; 3] {
    let (_, v) = json(&[
        "sample", file, "--clip", clip, "--time", time, "--format", "json",
    ]);
    let nodes = v["nodes"].as_array().unwrap();
    let (r, t) = (position(named(nodes, root)), position(named(nodes, tip)));
    [0, 1, 2].map(|k| t[k] + 0.1 * (r[k] - t[k]))
}

fn ik_args<'a>(
    file: &'a str,
    root: &'a str,
    tip: &'a str,
    target: &'a [String; 3],
) -> Vec<&'a str> {
    vec![
        "ik", file, "--chain", root, tip, "--target", &target[0], &target[1], &target[2],
        "--format", "json",
    ]
}

#[test]
fn fox_leg_reaches_with_every_solver() {
    let Some(fox) = data(FOX) else { return };
    let fox = fox.to_str().unwrap();
    let (root, tip) = ("b_LeftLeg01_015", "b_LeftFoot01_017");
    let target = pulled_target(fox, "Walk", "0.25", root, tip);
    let t = target.map(|x| x.to_string());
    let (_, sampled) = json(&[
        "sample", fox, "--clip", "Walk", "--time", "0.25", "--format", "json",
    ]);
    let sampled = sampled["nodes"].as_array().unwrap().clone();
    for solver in [
        "two-bone",
        "ccd",
        "fabrik",
        "jacobian-transpose",
        "jacobian-pinv",
        "jacobian-dls",
        "jacobian-sdls",
    ] {
        let mut args = ik_args(fox, root, tip, &t);
        args.extend(["--clip", "Walk", "--time", "0.25", "--solver", solver]);
        let (text, v) = json(&args);
        let nodes = check_shape_and_fk(&text, &v);
        assert_eq!(v["clip"], "Walk");
        assert_eq!(v["time"].as_f64(), Some(0.25));
        let got = position(named(&nodes, tip));
        let err = v["error"].as_f64().unwrap();
        assert!(
            (dist(got, target) - err).abs() <= 1e-9,
            "{solver}: error {err} vs {}",
            dist(got, target)
        );
        if solver == "two-bone" || solver == "jacobian-dls" {
            assert_eq!(v["reached"], true, "{solver}: error {err}");
        }
        // marey's default tolerance: 1e-4 of the chain's length (in model space).
        let (hip, knee) = (
            position(named(&nodes, root)),
            position(named(&nodes, "b_LeftLeg02_016")),
        );
        let length = dist(hip, knee) + dist(knee, got);
        if v["reached"] == true {
            assert!(
                dist(got, target) <= 1e-4 * length * (1.0 + 1e-9),
                "{solver}: {got:?} vs {target:?}"
            );
        }
        // Nodes outside the chain are as `sample` prints them; the tip keeps its rotation (up
        // to its normalisation).
        for (a, b) in nodes.iter().zip(&sampled) {
            match a["name"].as_str().unwrap() {
                "b_LeftLeg01_015" | "b_LeftLeg02_016" => {}
                "b_LeftFoot01_017" => {
                    let (qa, qb) = (
                        arr::<4>(&a["local"]["rotation"]),
                        arr::<4>(&b["local"]["rotation"]),
                    );
                    assert!(
                        qa.iter().zip(&qb).all(|(x, y)| (x - y).abs() <= 1e-12),
                        "{solver}"
                    );
                }
                _ => assert_eq!(a["local"], b["local"], "{solver}: {}", a["name"]),
            }
        }
    }
}

#[test]
fn robot_chain_by_node_index() {
    let Some(robot) = data(ROBOT) else { return };
    let robot = robot.to_str().unwrap();
    // #38 Body -> #35 UpperLeg.L -> #34 LowerLeg.L; "Foot.L" names both #0 and #45.
    let (_, v) = json(&["sample", robot, "--time", "0", "--format", "json"]);
    let nodes = v["nodes"].as_array().unwrap();
    let (r, tp) = (position(&nodes[38]), position(&nodes[34]));
    let target = [0, 1, 2].map(|k| tp[k] + 0.1 * (r[k] - tp[k]));
    let t = target.map(|x| x.to_string());
    let mut args = ik_args(robot, "#38", "#34", &t);
    args.extend(["--solver", "two-bone"]);
    let (text, v) = json(&args);
    let nodes = check_shape_and_fk(&text, &v);
    assert_eq!(v["reached"], true);
    assert_eq!(v["iterations"].as_u64(), Some(1));
    assert!(dist(position(&nodes[34]), target) <= 1e-6);
}

#[test]
fn cmu_arm_unreachable_target_gives_the_closest_pose() {
    let Some(cmu) = data(CMU) else { return };
    let cmu = cmu.to_str().unwrap();
    let t = ["0".to_string(), "1000".to_string(), "0".to_string()];
    // Not reached: exit status 2, the closest pose still printed.
    let out = common::marey(&ik_args(cmu, "LeftArm", "LeftHand", &t));
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8(out.stdout).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    let nodes = check_shape_and_fk(&text, &v);
    assert_eq!(v["reached"], false);
    let hand = position(named(&nodes, "LeftHand"));
    let arm = position(named(&nodes, "LeftArm"));
    assert!(v["error"].as_f64().unwrap() > 100.0);
    // Stretched toward the target: the hand is above the shoulder's arm joint.
    assert!(hand[1] > arm[1], "{hand:?} {arm:?}");
}

#[test]
fn fox_neck_aims_its_head_at_a_point() {
    let Some(fox) = data(FOX) else { return };
    let fox = fox.to_str().unwrap();
    let target = [30.0, 80.0, 60.0];
    let t = target.map(|x| x.to_string());
    let mut args = ik_args(fox, "b_Neck_04", "b_Head_05", &t);
    args.extend(["--solver", "aim", "--clip", "Survey", "--time", "1"]);
    let (text, v) = json(&args);
    let nodes = check_shape_and_fk(&text, &v);
    let (neck, head) = (
        position(named(&nodes, "b_Neck_04")),
        position(named(&nodes, "b_Head_05")),
    );
    let (a, b) = (
        [0, 1, 2].map(|k| head[k] - neck[k]),
        [0, 1, 2].map(|k| target[k] - neck[k]),
    );
    let cos = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / dist(a, [0.0; 3]) / dist(b, [0.0; 3]);
    let angle = cos.clamp(-1.0, 1.0).acos();
    assert_eq!(v["reached"], true);
    assert!(angle <= 1e-6, "{angle}");
    assert!((v["error"].as_f64().unwrap() - angle).abs() <= 1e-6);
    // Only the neck turned.
    let (_, sampled) = json(&[
        "sample", fox, "--clip", "Survey", "--time", "1", "--format", "json",
    ]);
    for (x, y) in nodes.iter().zip(sampled["nodes"].as_array().unwrap()) {
        if x["name"] != "b_Neck_04" {
            assert_eq!(x["local"], y["local"]);
        }
    }
}

#[test]
fn bake_holds_the_fox_foot_on_the_target_on_every_frame() {
    let Some(fox) = data(FOX) else { return };
    let fox = fox.to_str().unwrap();
    let (root, tip) = ("b_LeftLeg01_015", "b_LeftFoot01_017");
    let dir = tmpdir("ik-bake");
    let out = dir.join("baked.glb");
    // Inside the leg's reach on every frame of the walk: 30% of the way from the foot to the hip.
    let (_, v) = json(&[
        "sample", fox, "--clip", "Walk", "--time", "0", "--format", "json",
    ]);
    let nodes = v["nodes"].as_array().unwrap();
    let (r, t) = (position(named(nodes, root)), position(named(nodes, tip)));
    let target = [0, 1, 2].map(|k| t[k] + 0.3 * (r[k] - t[k]));
    let ts = target.map(|x| x.to_string());
    for solver in ["two-bone", "jacobian-dls"] {
        let mut args = ik_args(fox, root, tip, &ts);
        args.extend([
            "--clip",
            "Walk",
            "--solver",
            solver,
            "--bake",
            out.to_str().unwrap(),
        ]);
        let (text, v) = json(&args);
        check_shape_and_fk(&text, &v);
        // Every frame of the baked clip, through `marey fk` (node-index order).
        let npy = dir.join("fk.npy");
        ok(&[
            "fk",
            out.to_str().unwrap(),
            "--clip",
            "Walk",
            "--out",
            npy.to_str().unwrap(),
        ]);
        let fk = read_npy(&std::fs::read(&npy).unwrap());
        let (frames, joints) = (fk.shape[0], fk.shape[1]);
        assert_eq!(joints, nodes.len());
        assert!(frames >= 17, "{frames} frames");
        let (hip, knee, foot) = (18, 19, 20);
        assert_eq!(nodes[foot]["name"], tip);
        for f in 0..frames {
            let p = |j: usize| [0, 1, 2].map(|k| fk.values[(f * joints + j) * 3 + k]);
            let length = dist(p(hip), p(knee)) + dist(p(knee), p(foot));
            let d = dist(p(foot), target);
            assert!(d <= 1e-4 * length, "{solver}: frame {f}: {d}");
        }
        // Joints outside the chain move as in the source clip.
        let src = dir.join("src.npy");
        ok(&["fk", fox, "--clip", "Walk", "--out", src.to_str().unwrap()]);
        let src = read_npy(&std::fs::read(&src).unwrap());
        assert_eq!(src.shape, fk.shape);
        let head = 8;
        for f in 0..frames {
            for k in 0..3 {
                let (a, b) = (
                    fk.values[(f * joints + head) * 3 + k],
                    src.values[(f * joints + head) * 3 + k],
                );
                assert!((a - b).abs() <= 1e-4, "head, frame {f}: {a} vs {b}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Fox's default clip (Survey) ends on the f32 time 3.4166667461395264 s, next to frame 82 at
/// 24 fps (3.4166666666666665 s): the bake must not make two keys equal in single precision.
#[test]
fn bake_on_the_default_clip_ending_on_an_f32_time() {
    let Some(fox) = data(FOX) else { return };
    let fox = fox.to_str().unwrap();
    let dir = tmpdir("ik-bake-survey");
    let out = dir.join("p.glb");
    let out = out.to_str().unwrap();
    let mut args = vec![
        "ik", fox, "--chain", "#18", "#20", "--target", "7", "35", "-40",
    ];
    args.extend(["--bake", out]);
    ok(&args);
    let (_, baked) = json(&[
        "sample",
        out,
        "--time",
        "3.4166667461395264",
        "--format",
        "json",
    ]);
    assert_eq!(baked["clip"], "Survey");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn table_format() {
    let Some(fox) = data(FOX) else { return };
    // Out of the leg's reach: exit status 2, the table printed all the same.
    let out = common::marey(&[
        "ik",
        fox.to_str().unwrap(),
        "--chain",
        "b_LeftLeg01_015",
        "b_LeftFoot01_017",
        "--target",
        "0",
        "10",
        "0",
        "--format",
        "table",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = String::from_utf8(out.stdout).unwrap();
    let mut lines = out.lines();
    assert!(lines
        .next()
        .unwrap()
        .contains("chain b_LeftLeg01_015 .. b_LeftFoot01_017 (3 joints solved)"));
    assert!(lines.next().unwrap().starts_with("reached false"));
    assert!(lines.next().unwrap().starts_with("index name"));
    assert_eq!(lines.count(), 26);
}

#[test]
fn user_errors_exit_1_with_one_line() {
    let Some(fox) = data(FOX) else { return };
    let fox = fox.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "--chain",
                "b_LeftFoot01_017",
                "b_LeftLeg01_015",
                "--target",
                "0",
                "0",
                "0",
            ],
            "does not descend",
        ),
        (
            &[
                "--chain",
                "nope",
                "b_LeftLeg01_015",
                "--target",
                "0",
                "0",
                "0",
            ],
            "no node \"nope\"",
        ),
        (
            &["--chain", "#0", "#99", "--target", "0", "0", "0"],
            "no node \"#99\"",
        ),
        (
            &[
                "--chain",
                "b_Hip_01",
                "b_LeftFoot01_017",
                "--target",
                "0",
                "0",
                "0",
                "--solver",
                "two-bone",
            ],
            "3 joints",
        ),
        (
            &[
                "--chain", "#20", "#20", "--target", "0", "0", "0", "--solver", "two-bone",
            ],
            "--chain #20 #20 has 1 joint",
        ),
        (
            &["--chain", "#18", "#20", "--target", "0", "nan", "0"],
            "--target",
        ),
        (
            &[
                "--chain", "#18", "#20", "--target", "0", "0", "0", "--clip", "Swim",
            ],
            "no clip \"Swim\"",
        ),
        (&["--chain", "#18", "#20", "--target", "0", "0"], "--target"),
        (
            &[
                "--chain", "#18", "#20", "--target", "0", "0", "0", "--solver", "newton",
            ],
            "newton",
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["ik", fox];
        args.extend_from_slice(extra);
        fails(&args, &[want]);
    }
}
