//! The wording of the errors a new user meets first (issue 10, item 9): an empty file says
//! "empty file", a file that is neither GLB nor glTF says so (not "not valid JSON"), a directory
//! is "a directory", a missing output folder is named, counts are pluralised. The CLI prints and
//! Python raises these same texts.

use std::path::{Path, PathBuf};

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("marey-io-msg-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn load_error(path: &Path) -> String {
    match marey_io::load(path) {
        Ok(_) => panic!("{} loaded", path.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn empty_files_say_empty_file() {
    let dir = tmpdir("empty");
    for name in ["a.glb", "a.gltf", "a.bvh", "blank.bvh"] {
        let p = dir.join(name);
        std::fs::write(&p, if name == "blank.bvh" { "\n  \n" } else { "" }).unwrap();
        let e = load_error(&p);
        assert!(e.starts_with(&p.display().to_string()), "{e}");
        assert!(e.contains("empty file"), "{e}");
        assert!(!e.contains("JSON: EOF"), "{e}");
    }
    let p = dir.join("a.glb");
    assert_eq!(
        load_error(&p),
        format!(
            "{}: empty file: expected a glTF (JSON) or GLB file",
            p.display()
        )
    );
    let p = dir.join("a.bvh");
    assert_eq!(
        load_error(&p),
        format!(
            "{}:1: expected `HIERARCHY` (a BVH file), found an empty file",
            p.display()
        )
    );
}

#[test]
fn a_file_that_is_not_gltf_says_so() {
    let dir = tmpdir("notgltf");
    for name in ["text.glb", "text.gltf"] {
        let p = dir.join(name);
        std::fs::write(&p, "hello world\n").unwrap();
        assert_eq!(
            load_error(&p),
            format!(
                "{}: not a glTF or GLB file: expected a JSON object (.gltf) or the GLB magic \
                 \"glTF\", found the file starts with \"hello world.\"",
                p.display()
            )
        );
    }
    // A document that starts as JSON but breaks is still "not valid JSON".
    let p = dir.join("broken.gltf");
    std::fs::write(&p, "{\"asset\": ").unwrap();
    assert!(load_error(&p).contains("not valid JSON"));
    // A GLB container shorter than its header: the count reads "1 byte".
    let p = dir.join("short.glb");
    std::fs::write(&p, "glTF").unwrap();
    assert!(load_error(&p).contains("4 bytes, shorter than"));
}

#[test]
fn directories_and_missing_files_and_folders() {
    let dir = tmpdir("dirs");
    let d = dir.join("scene.glb");
    std::fs::create_dir_all(&d).unwrap();
    assert_eq!(
        load_error(&d),
        format!("{}: a directory, not a file", d.display())
    );
    let missing = dir.join("nothing.bvh");
    assert_eq!(
        load_error(&missing),
        format!("{}: no such file", missing.display())
    );
    // Writing: onto a directory, into a folder that does not exist, into a file as a folder.
    let e = marey_io::write_atomic(&d, b"x").unwrap_err().to_string();
    assert_eq!(e, format!("{}: a directory, not a file", d.display()));
    let out = dir.join("no-such-dir").join("x.npy");
    let e = marey_io::write_atomic(&out, b"x").unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: the output folder {} does not exist",
            out.display(),
            dir.join("no-such-dir").display()
        )
    );
    assert!(matches!(&e, marey_io::Error::Io { source, .. }
        if source.kind() == std::io::ErrorKind::NotFound));
    let file = dir.join("plain");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("x.npy");
    let e = marey_io::write_atomic(&out, b"x").unwrap_err().to_string();
    assert!(e.ends_with(&format!(
        "the output folder {} is not a folder",
        file.display()
    )));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn counts_are_pluralised() {
    let dir = tmpdir("counts");
    // One channel, `Frames: 2`, one frame line: "after 1 frame", "2 frames".
    let p = dir.join("short.bvh");
    std::fs::write(
        &p,
        "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n\
         MOTION\nFrames: 2\nFrame Time: 0.1\n5\n",
    )
    .unwrap();
    let e = load_error(&p);
    assert!(
        e.contains(
            "expected 2 frames (as `Frames:` says), found the end of the file after 1 frame"
        ),
        "{e}"
    );
    // Two values where the one channel wants one: "1 value on frame 1".
    std::fs::write(
        &p,
        "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n\
         MOTION\nFrames: 1\nFrame Time: 0.1\n5 6\n",
    )
    .unwrap();
    let e = load_error(&p);
    assert!(e.contains("expected 1 value on frame 1"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
