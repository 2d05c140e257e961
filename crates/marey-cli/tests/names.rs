//! Repeated node names (issue 10, item 5). In robot.glb the joints `Foot.L`, `Head`, `Torso`,
//! `Shoulder.L` (and four more) share their names with the mesh nodes they move, the joint
//! first in the file (`Foot.L`: joint #0, mesh node #45); a name picks the skin joint, a name
//! that no single skin joint has is refused with its candidates, and `inspect` warns.

mod common;

use common::{data, fails, marey, ok, tmpdir};
use serde_json::Value;

const ROBOT: &str = "other-gltf/raylib/robot.glb";

#[test]
fn a_repeated_name_picks_the_skin_joint() {
    let Some(robot) = data(ROBOT) else { return };
    let robot = robot.to_str().unwrap();
    let v: Value = serde_json::from_str(&ok(&[
        "sample", robot, "--time", "0", "--format", "json", "--joint", "Foot.L", "--joint", "#45",
    ]))
    .unwrap();
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes[0]["index"], 0, "Foot.L is the joint #0");
    assert_eq!(nodes[1]["index"], 45, "#45 is still the mesh node");
    assert_eq!(nodes[1]["name"], "Foot.L");
}

#[test]
fn ik_on_a_chain_from_a_repeated_name() {
    let Some(robot) = data(ROBOT) else { return };
    let robot = robot.to_str().unwrap();
    // The target: where the clip puts the tip, so that the solve reaches it.
    let v: Value = serde_json::from_str(&ok(&[
        "sample", robot, "--time", "0", "--format", "json", "--joint", "Palm2.L",
    ]))
    .unwrap();
    let w = &v["nodes"][0]["world"];
    let target: Vec<String> = (12..15)
        .map(|i| w[i].as_f64().unwrap().to_string())
        .collect();
    let mut args = vec!["ik", robot, "--chain", "Shoulder.L", "Palm2.L", "--target"];
    args.extend(target.iter().map(String::as_str));
    args.extend(["--time", "0", "--format", "json"]);
    let out = marey(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?}: {err}");
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["reached"], true, "{v}");
}

#[test]
fn a_name_without_one_skin_joint_is_ambiguous() {
    let dir = tmpdir("names-ambiguous");
    let file = dir.join("twins.gltf");
    std::fs::write(
        &file,
        r#"{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
            "nodes": [{"name": "twin"}, {"name": "twin", "translation": [1, 0, 0]}]}"#,
    )
    .unwrap();
    let f = file.to_str().unwrap();
    fails(
        &["sample", f, "--time", "0", "--joint", "twin"],
        &[f, "ambiguous name \"twin\", candidates #0 and #1"],
    );
    // `#N` tells them apart.
    ok(&["sample", f, "--time", "0", "--joint", "#1"]);
    let text = ok(&["inspect", f]);
    assert!(text.contains("warnings: 1"), "{text}");
    assert!(
        text.contains("name \"twin\" shared by nodes #0 and #1: the name is ambiguous"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn inspect_warns_about_repeated_names() {
    let Some(robot) = data(ROBOT) else { return };
    let text = ok(&["inspect", robot.to_str().unwrap()]);
    let want = "name \"Foot.L\" shared by nodes #0 and #45: the name picks the skin joint #0";
    assert!(text.contains(want), "{want:?} missing from\n{text}");
    let warned = text
        .lines()
        .filter(|l| l.contains(" shared by nodes "))
        .count();
    assert_eq!(warned, 8, "{text}");
}
