//! Saying what happened (issue 10, item 8): a command that wrote a file prints one line to
//! stderr, `marey: wrote PATH: J joints, F frames, D s`; `ik --bake` prints no pose unless
//! asked; a time outside the clip is clamped with a note; `ik` exits with status 2 when the
//! target is not reached; `--time` is optional for a file without clips. Real files from
//! ../shared/data (skipped when missing).

mod common;

use common::{data, fails, marey, tmpdir};

const FOX: &str = "khronos-sample-models/via-bevy/Fox.glb";
const TRIANGLE: &str = "khronos-sample-models/via-ozz-animation/triangle.gltf";
const CMU: &str = "bvh/cmu-cgspeed/01_01.bvh";

/// Runs marey: exit status, stdout, stderr lines.
fn run(args: &[&str]) -> (Option<i32>, String, Vec<String>) {
    let out = marey(args);
    let err = String::from_utf8_lossy(&out.stderr);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        err.lines().map(str::to_string).collect(),
    )
}

/// Asserts success, nothing on stdout and one stderr line, the report of `dest`; returns it.
fn reports(args: &[&str], dest: &str, want: &[&str]) -> String {
    let (code, stdout, err) = run(args);
    assert_eq!(code, Some(0), "{args:?}: {err:?}");
    assert!(stdout.is_empty(), "{args:?} printed {stdout:?}");
    assert_eq!(err.len(), 1, "{args:?}: {err:?}");
    let line = &err[0];
    assert!(
        line.starts_with(&format!("marey: wrote {dest}: ")),
        "{line}"
    );
    for w in want {
        assert!(line.contains(w), "{w:?} not in {line:?}");
    }
    line.clone()
}

#[test]
fn written_files_are_reported_in_one_line() {
    let Some(fox) = data(FOX) else { return };
    let f = fox.to_str().unwrap();
    let dir = tmpdir("report");
    let csv = dir.join("walk.csv");
    let c = csv.to_str().unwrap();
    reports(
        &["fk", f, "--clip", "Walk", "--fps", "10", "--out", c],
        c,
        &["26 joints, 9 frames, 0.7083333134651184 s"],
    );
    let glb = dir.join("fox2.glb");
    let g = glb.to_str().unwrap();
    reports(
        &["convert", f, g],
        g,
        &["26 joints, 3 clips, 1 mesh, 1 skin"],
    );
    // BVH holds one clip: the one written is named, after the warning of what BVH drops.
    let bvh = dir.join("fox.bvh");
    let v = bvh.to_str().unwrap();
    let (code, _, err) = run(&["convert", f, v]);
    assert_eq!(code, Some(0));
    assert_eq!(err.len(), 2, "{err:?}");
    assert!(err[0].contains("1 mesh and 1 skin not written"), "{err:?}");
    for w in [
        "26 joints",
        "frames",
        "3.41666674",
        "(clip \"Survey\", 1 of 3)",
    ] {
        assert!(err[1].contains(w), "{w:?} not in {:?}", err[1]);
    }
    let obj = dir.join("fox.obj");
    let o = obj.to_str().unwrap();
    reports(
        &["skin", f, "--time", "0.5", "--out", o],
        o,
        &[
            "26 joints, 1 frame, 0 s",
            "1 primitive, 1728 vertices, 576 triangles",
        ],
    );
    // `ik --bake` reports the bake, and prints a pose only when asked with --format.
    let baked = dir.join("baked.glb");
    let b = baked.to_str().unwrap();
    let ik = [
        "ik", f, "--chain", "#18", "#20", "--target", "7", "35", "-40",
    ];
    reports(
        &[&ik[..], &["--bake", b]].concat(),
        b,
        &["26 joints, 83 frames, 3.4166667461395264 s"],
    );
    let (code, stdout, err) = run(&[&ik[..], &["--bake", b, "--format", "json"]].concat());
    assert_eq!(code, Some(0), "{err:?}");
    assert!(stdout.starts_with("{\"clip\": \"Survey\""), "{stdout}");
    assert_eq!(err.len(), 1, "{err:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn times_outside_the_clip_are_clamped_with_a_note() {
    let Some(fox) = data(FOX) else { return };
    let f = fox.to_str().unwrap();
    for (time, clamped) in [("100", "3.4166667461395264"), ("-1", "0")] {
        let args = [
            "sample", f, "--time", time, "--format", "json", "--joint", "#0",
        ];
        let (code, stdout, err) = run(&args);
        assert_eq!(code, Some(0), "{err:?}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        assert_eq!(v["time"].as_f64().unwrap(), clamped.parse::<f64>().unwrap());
        assert_eq!(err.len(), 1, "{err:?}");
        let want = format!(
            "marey: note: {f}: --time {time} is outside clip \"Survey\" (0 to \
             3.4166667461395264 s): clamped to {clamped} s"
        );
        assert_eq!(err[0], want);
    }
    // Inside the clip: no note.
    let (_, _, err) = run(&["sample", f, "--time", "1", "--joint", "#0"]);
    assert!(err.is_empty(), "{err:?}");
}

#[test]
fn ik_exits_2_when_the_target_is_not_reached() {
    let Some(cmu) = data(CMU) else { return };
    let c = cmu.to_str().unwrap();
    let args = [
        "ik", c, "--chain", "LeftArm", "LeftHand", "--target", "0", "1000", "0", "--format", "json",
    ];
    let (code, stdout, err) = run(&args);
    assert_eq!(code, Some(2), "{err:?}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["reached"], false);
    assert_eq!(err.len(), 1, "{err:?}");
    assert!(
        err[0].starts_with(&format!("marey: {c}: target not reached: ")),
        "{}",
        err[0]
    );
    assert!(err[0].ends_with("(exit status 2)"), "{}", err[0]);
}

#[test]
fn time_is_optional_without_clips() {
    let Some(tri) = data(TRIANGLE) else { return };
    let t = tri.to_str().unwrap();
    let (code, stdout, err) = run(&["sample", t, "--format", "json"]);
    assert_eq!(code, Some(0), "{err:?}");
    assert!(
        stdout.starts_with("{\"clip\": null, \"time\": 0.0"),
        "{stdout}"
    );
    let (code, _, err) = run(&["skin", t, "--format", "json"]);
    assert_eq!(code, Some(0), "{err:?}");
    // With clips, a time must be given.
    if let Some(fox) = data(FOX) {
        let f = fox.to_str().unwrap();
        fails(
            &["sample", f],
            &["Fox.glb", "--time T is required", "3 clips"],
        );
        fails(&["skin", f], &["Fox.glb", "--time T is required"]);
    }
}

/// A bake whose target is out of reach on some frames still writes the file, reports it, and
/// exits with status 2 saying on how many frames the target was missed.
#[test]
fn ik_bake_exits_2_when_frames_miss_the_target() {
    let Some(fox) = data(FOX) else { return };
    let f = fox.to_str().unwrap();
    let dir = tmpdir("report-bake-missed");
    let out = dir.join("missed.glb");
    let o = out.to_str().unwrap();
    let (code, stdout, err) = run(&[
        "ik",
        f,
        "--chain",
        "b_LeftLeg01_015",
        "b_LeftFoot01_017",
        "--target",
        "0",
        "10",
        "0",
        "--clip",
        "Walk",
        "--bake",
        o,
    ]);
    assert_eq!(code, Some(2), "{err:?}");
    assert!(stdout.is_empty(), "{stdout}");
    assert_eq!(err.len(), 2, "{err:?}");
    assert!(err[0].starts_with(&format!("marey: wrote {o}: 26 joints, 18 frames")));
    assert_eq!(
        err[1],
        format!("marey: {f}: --bake: target not reached on 18 of 18 frames (exit status 2)")
    );
    assert!(out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
