//! User errors exit with status 1 and one line on stderr, `marey: <file>: <problem>`, never a
//! panic or a backtrace; nothing is written on failure.

mod common;

use common::{data, fails, marey, tmpdir};

#[test]
fn missing_file() {
    let dir = tmpdir("err-missing");
    let f = dir.join("nope.glb");
    let f = f.to_str().unwrap();
    fails(&["inspect", f], &[&format!("{f}: no such file")]);
    fails(&["sample", f, "--time", "0"], &[f]);
    let out = dir.join("x.npy");
    fails(&["fk", f, "--out", out.to_str().unwrap()], &[f]);
    assert!(!out.exists());
    fails(&["convert", f, dir.join("y.bvh").to_str().unwrap()], &[f]);
}

#[test]
fn unknown_extensions() {
    let dir = tmpdir("err-ext");
    let txt = dir.join("motion.txt");
    std::fs::write(&txt, "hello").unwrap();
    let t = txt.to_str().unwrap();
    fails(&["inspect", t], &[t, "unknown extension", ".bvh"]);
    let Some(bvh) = data("bvh/bvh-toolbox/walk01.bvh") else {
        return;
    };
    let b = bvh.to_str().unwrap();
    let out = dir.join("pos.xyz");
    fails(
        &["fk", b, "--out", out.to_str().unwrap()],
        &["pos.xyz", ".npy"],
    );
    let out = dir.join("walk.fbx");
    fails(
        &["convert", b, out.to_str().unwrap()],
        &["walk.fbx", ".glb"],
    );
    assert!(!out.exists());
}

#[test]
fn bad_clip_joint_time_and_rate() {
    let Some(fox) = data("khronos-sample-models/via-bevy/Fox.glb") else {
        return;
    };
    let f = fox.to_str().unwrap();
    fails(
        &["sample", f, "--clip", "Swim", "--time", "0"],
        &["Fox.glb", "Swim", "Walk"],
    );
    fails(
        &["sample", f, "--clip", "3", "--time", "0"],
        &["Fox.glb", "\"3\""],
    );
    fails(
        &["sample", f, "--time", "0", "--joint", "b_Tentacle"],
        &["Fox.glb", "b_Tentacle"],
    );
    fails(
        &["sample", f, "--time", "0", "--joint", "#26"],
        &["Fox.glb", "#26"],
    );
    fails(&["sample", f, "--time", "nan"], &["Fox.glb", "--time"]);
    let dir = tmpdir("err-clip");
    let out = dir.join("x.npy");
    let o = out.to_str().unwrap();
    fails(
        &["fk", f, "--clip", "Swim", "--out", o],
        &["Fox.glb", "Swim"],
    );
    fails(&["fk", f, "--fps", "0", "--out", o], &["Fox.glb", "--fps"]);
    fails(&["fk", f, "--fps", "-5", "--out", o], &["Fox.glb", "--fps"]);
    assert!(!out.exists());
    // Bad arguments are user errors too: status 1, one line.
    fails(&["sample", f], &["--time"]);
    fails(&["sample", f, "--time", "1", "--format", "xml"], &["xml"]);
    fails(&["frobnicate"], &["frobnicate"]);
}

#[test]
fn malformed_files() {
    let dir = tmpdir("err-malformed");
    let bvh = dir.join("broken.bvh");
    std::fs::write(&bvh, "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n").unwrap();
    let b = bvh.to_str().unwrap();
    fails(&["inspect", b], &["broken.bvh:"]);
    fails(&["sample", b, "--time", "0"], &["broken.bvh"]);
    let gltf = dir.join("broken.gltf");
    std::fs::write(&gltf, "{\"asset\": ").unwrap();
    let g = gltf.to_str().unwrap();
    fails(&["inspect", g], &["broken.gltf"]);
    let glb = dir.join("broken.glb");
    std::fs::write(&glb, b"glTF\x02\x00\x00\x00\xff\xff\x00\x00garbage").unwrap();
    fails(&["inspect", glb.to_str().unwrap()], &["broken.glb"]);
    let out = dir.join("out.glb");
    fails(&["convert", b, out.to_str().unwrap()], &["broken.bvh"]);
    assert!(!out.exists());
    // An unwritable destination names it.
    if let Some(walk) = data("bvh/bvh-toolbox/walk01.bvh") {
        let dest = dir.join("no-such-dir").join("x.npy");
        fails(
            &[
                "fk",
                walk.to_str().unwrap(),
                "--out",
                dest.to_str().unwrap(),
            ],
            &["x.npy"],
        );
    }
}

/// The wording of the first errors a new user meets: the same texts as marey-io's (and Python's).
#[test]
fn first_hour_wording() {
    let dir = tmpdir("err-wording");
    let p = |name: &str| dir.join(name).to_str().unwrap().to_string();
    std::fs::write(p("empty.glb"), "").unwrap();
    std::fs::write(p("empty.bvh"), "").unwrap();
    std::fs::write(p("notes.gltf"), "hello world").unwrap();
    std::fs::create_dir_all(p("folder.glb")).unwrap();
    fails(
        &["inspect", &p("empty.glb")],
        &[&format!("{}: empty file", p("empty.glb"))],
    );
    fails(
        &["inspect", &p("empty.bvh")],
        &["empty.bvh:1:", "empty file"],
    );
    let line = fails(
        &["inspect", &p("notes.gltf")],
        &["notes.gltf: not a glTF or GLB file"],
    );
    assert!(!line.contains("JSON: expected value"), "{line}");
    fails(
        &["inspect", &p("folder.glb")],
        &[&format!("{}: a directory, not a file", p("folder.glb"))],
    );
    let Some(walk) = data("bvh/bvh-toolbox/walk01.bvh") else {
        return;
    };
    let w = walk.to_str().unwrap();
    let dest = dir.join("no-such-dir").join("x.npy");
    fails(
        &["fk", w, "--out", dest.to_str().unwrap()],
        &[&format!(
            "the output folder {} does not exist",
            dir.join("no-such-dir").display()
        )],
    );
    fails(
        &["fk", w, "--out", &p("folder.glb")],
        &["unknown extension"],
    );
    std::fs::create_dir_all(p("out.npy")).unwrap();
    fails(
        &["fk", w, "--out", &p("out.npy")],
        &[&format!("{}: a directory, not a file", p("out.npy"))],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `marey` alone prints its usage and the commands (it used to print "The `marey` command
/// line. (see marey --help)").
#[test]
fn no_arguments_print_the_usage() {
    let out = marey::<&str>(&[]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Usage: marey <COMMAND>"), "{text}");
    for c in ["inspect", "sample", "convert", "fk", "skin", "ik"] {
        assert!(text.contains(&format!("  {c} ")), "{c} not in {text}");
    }
    assert_eq!(text, String::from_utf8(marey(&["--help"]).stdout).unwrap());
}

#[test]
fn help_and_version_exit_zero() {
    for args in [&["--help"][..], &["--version"], &["sample", "--help"]] {
        let out = marey(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(!out.stdout.is_empty());
    }
}
