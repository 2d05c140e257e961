//! `marey convert` and `ik --bake` keep what they do not change, and never overwrite their input
//! unasked.

mod common;

use std::path::Path;
use std::process::Command;

use common::{data, marey, ok, tmpdir};

const FOX: &str = "khronos-sample-models/via-bevy/Fox.glb";

/// The Khronos glTF-Validator's report on `file` (marey-io's tests/validator, after `npm ci`), or
/// `None` with a message when node or the package is missing.
fn validator_report(file: &Path) -> Option<serde_json::Value> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../marey-io/tests/validator");
    if !dir.join("node_modules/gltf-validator").is_dir() {
        eprintln!(
            "skipped the glTF-Validator: needs node and `npm ci` in {}",
            dir.display()
        );
        return None;
    }
    let out = Command::new("node")
        .arg(dir.join("validate.js"))
        .arg(file)
        .output()
        .ok()?;
    Some(serde_json::from_slice(&out.stdout).expect("a validator report"))
}

/// The acceptance check: Fox.glb -> convert -> inspect keeps `meshes: 1`, `skins: 1`,
/// and the file passes the validator with no errors, warnings or infos.
#[test]
fn fox_convert_keeps_mesh_and_skin() {
    let Some(fox) = data(FOX) else { return };
    let dir = tmpdir("convert-fox");
    for name in ["fox2.glb", "fox2.gltf"] {
        let out = dir.join(name);
        ok(&["convert", fox.to_str().unwrap(), out.to_str().unwrap()]);
        let text = ok(&["inspect", out.to_str().unwrap()]);
        assert!(text.contains("\nmeshes: 1\n"), "{text}");
        assert!(text.contains("\nskins: 1\n"), "{text}");
        assert!(text.contains("#1 fox  [mesh 0 skin 0]"), "{text}");
        if let Some(r) = validator_report(&out) {
            let i = &r["issues"];
            assert_eq!(
                (&i["numErrors"], &i["numWarnings"], &i["numInfos"]),
                (&0.into(), &0.into(), &0.into()),
                "{name}: {i}"
            );
        }
    }
}

/// `convert a.glb a.glb` is refused (the input untouched) unless `--force`, which replaces it
/// in one piece.
#[test]
fn convert_onto_its_input_needs_force() {
    let Some(fox) = data(FOX) else { return };
    let dir = tmpdir("convert-force");
    let a = dir.join("a.glb");
    std::fs::copy(&fox, &a).unwrap();
    let before = std::fs::read(&a).unwrap();
    for same in [a.clone(), dir.join(".").join("a.glb")] {
        let out = marey(&["convert", a.to_str().unwrap(), same.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("is the input file") && err.contains("--force"),
            "{err}"
        );
        assert_eq!(std::fs::read(&a).unwrap(), before);
    }
    ok(&[
        "convert",
        a.to_str().unwrap(),
        a.to_str().unwrap(),
        "--force",
    ]);
    let text = ok(&["inspect", a.to_str().unwrap()]);
    assert!(text.contains("\nmeshes: 1\n"), "{text}");
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["a.glb"], "nothing temporary is left");
}

/// `ik --bake` writes the character with its mesh, skin and texture (it used to write bare
/// nodes).
#[test]
fn bake_keeps_the_character() {
    let Some(fox) = data(FOX) else { return };
    let dir = tmpdir("bake-keeps");
    let out = dir.join("planted.glb");
    let run = marey(&[
        "ik",
        fox.to_str().unwrap(),
        "--chain",
        "b_LeftLeg01_015",
        "b_LeftFoot01_017",
        "--target",
        "7",
        "35",
        "-40",
        "--clip",
        "Walk",
        "--bake",
        out.to_str().unwrap(),
    ]);
    assert!(out.is_file(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = ok(&["inspect", out.to_str().unwrap()]);
    assert!(text.contains("\nmeshes: 1\n"), "{text}");
    assert!(text.contains("\nskins: 1\n"), "{text}");
    if let Some(r) = validator_report(&out) {
        assert_eq!(r["issues"]["numErrors"], 0, "{}", r["issues"]);
    }
}
