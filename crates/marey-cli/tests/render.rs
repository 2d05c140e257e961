//! `marey render` end to end: every file kind renders to real pixels, the output is the same
//! bytes twice, and bad arguments give one line, exit status 1 and no file.

mod common;

use std::path::Path;

use common::{data, marey, ok, tmpdir};

const FOX: &str = "khronos-sample-models/via-bevy/Fox.glb";
const CESIUM: &str = "khronos-sample-models/via-ozz-animation/cesium_man.gltf";
const ROBOT: &str = "other-gltf/raylib/robot.glb";
const BVH: &str = "bvh/cmu-cgspeed/01_01.bvh";

/// Width, height and RGB pixels of a PNG file.
fn read_png(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let file = std::fs::File::open(path).expect("open png");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("png header");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("png data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let px = buf[..info.buffer_size()]
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width, info.height, px)
}

/// The number of frames of a GIF file.
fn gif_frames(path: &Path) -> usize {
    let bytes = std::fs::read(path).expect("read gif");
    // Each frame is one image descriptor (0x2C) after a graphic control extension (21 F9 04).
    bytes
        .windows(3)
        .filter(|w| w == &[0x21, 0xF9, 0x04])
        .count()
}

#[test]
fn every_file_kind_renders_pixels() {
    let d = tmpdir("render-kinds");
    for (rel, clip) in [(FOX, "Walk"), (CESIUM, "0"), (ROBOT, "0"), (BVH, "0")] {
        let Some(file) = data(rel) else { return };
        let png = d.join("frame.png");
        ok(&[
            "render".as_ref(),
            file.as_os_str(),
            "--clip".as_ref(),
            clip.as_ref(),
            "--time".as_ref(),
            "0.5".as_ref(),
            "--size".as_ref(),
            "320x240".as_ref(),
            "--background".as_ref(),
            "000000".as_ref(),
            "--out".as_ref(),
            png.as_os_str(),
        ]);
        let (w, h, px) = read_png(&png);
        assert_eq!((w, h), (320, 240), "{rel}");
        let drawn = px.iter().filter(|&&p| p != [0, 0, 0]).count();
        // The grid alone covers a few hundred pixels; the mesh or skeleton thousands more.
        assert!(drawn > 2000, "{rel}: only {drawn} pixels drawn");
    }
}

#[test]
fn gif_and_folder_hold_one_frame_per_time() {
    let Some(file) = data(FOX) else { return };
    let d = tmpdir("render-gif");
    let gif = d.join("walk.gif");
    let args = |out: &Path| -> Vec<std::ffi::OsString> {
        let mut a: Vec<std::ffi::OsString> = ["render"].iter().map(Into::into).collect();
        a.push(file.clone().into());
        for s in [
            "--clip", "Walk", "--fps", "10", "--from", "0.2", "--to", "0.6",
        ] {
            a.push(s.into());
        }
        for s in [
            "--size",
            "160x120",
            "--show",
            "mesh,skeleton,joints,grid,trails=b_Head_05",
        ] {
            a.push(s.into());
        }
        a.push("--out".into());
        a.push(out.into());
        a
    };
    let out = marey(&args(&gif));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains("wrote") && said.contains("5 frames"),
        "{said}"
    );
    // 0.2, 0.3, 0.4, 0.5, 0.6
    assert_eq!(gif_frames(&gif), 5);
    let folder = d.join("frames");
    ok(&args(&folder));
    let mut names: Vec<String> = std::fs::read_dir(&folder)
        .expect("folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let want: Vec<String> = (0..5).map(|i| format!("frame_{i:04}.png")).collect();
    assert_eq!(names, want);
    let first = read_png(&folder.join("frame_0000.png"));
    let last = read_png(&folder.join("frame_0004.png"));
    assert_ne!(first.2, last.2, "the first and last frames are the same");
}

#[test]
fn the_same_command_gives_the_same_bytes() {
    let Some(file) = data(CESIUM) else { return };
    let d = tmpdir("render-twice");
    for name in ["a.gif", "b.gif", "a.png", "b.png"] {
        let out = d.join(name);
        let timing: &[&str] = if name.ends_with("gif") {
            &["--fps", "8", "--camera", "orbit"]
        } else {
            &["--time", "1", "--skin", "dqs"]
        };
        let mut a: Vec<std::ffi::OsString> = vec!["render".into(), file.clone().into()];
        a.extend(timing.iter().map(Into::into));
        a.extend(["--size", "200x150", "--out"].iter().map(Into::into));
        a.push(out.into());
        ok(&a);
    }
    let read = |n: &str| std::fs::read(d.join(n)).expect("read");
    assert_eq!(read("a.gif"), read("b.gif"));
    assert_eq!(read("a.png"), read("b.png"));
}

#[test]
fn bad_arguments_give_one_line_and_no_file() {
    let (Some(fox), Some(bvh)) = (data(FOX), data(BVH)) else {
        return;
    };
    let d = tmpdir("render-bad");
    let out = d.join("out.png");
    let fox_s = fox.to_string_lossy().into_owned();
    let bvh_s = bvh.to_string_lossy().into_owned();
    let out_s = out.to_string_lossy().into_owned();
    let missing = d
        .join("no/such/folder/out.png")
        .to_string_lossy()
        .into_owned();
    let jpg = d.join("out.jpg").to_string_lossy().into_owned();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                &fox_s,
                "--clip",
                "Walk",
                "--time",
                "0.5",
                "--show",
                "mesh,trails=nope",
            ],
            "\"nope\"",
        ),
        (
            vec![&fox_s, "--clip", "Walk", "--time", "0.5", "--size", "0x480"],
            "--size 0x480",
        ),
        (
            vec![&fox_s, "--clip", "Walk", "--time", "0.5", "--size", "640"],
            "--size 640",
        ),
        (
            vec![
                &fox_s,
                "--clip",
                "Walk",
                "--time",
                "0.5",
                "--camera",
                "eye=0,30,0,target=0,30,100",
            ],
            "inside the scene",
        ),
        (
            vec![
                &fox_s,
                "--clip",
                "Walk",
                "--time",
                "0.5",
                "--camera",
                "eye=1,2,3,target=1,2,3",
            ],
            "same point",
        ),
        (
            vec![
                &fox_s, "--clip", "Walk", "--time", "0.5", "--camera", "diagonal",
            ],
            "--camera diagonal",
        ),
        (
            vec![
                &fox_s,
                "--clip",
                "Walk",
                "--time",
                "0.5",
                "--background",
                "red",
            ],
            "--background red",
        ),
        (
            vec![&fox_s, "--clip", "Walk", "--time", "0.5", "--skin", "abc"],
            "unknown method",
        ),
        (
            vec![&fox_s, "--clip", "Walk", "--fps", "10"],
            "a .png holds one frame",
        ),
        (vec![&fox_s, "--clip", "Walk"], "--time T"),
        (
            vec![&fox_s, "--clip", "Walk", "--time", "0.5", "--fps", "10"],
            "give one",
        ),
        (vec![&fox_s, "--clip", "Walk", "--fps", "0"], "--fps 0"),
        (
            vec![
                &fox_s, "--clip", "Walk", "--fps", "10", "--from", "0.5", "--to", "0.2",
            ],
            "after --to",
        ),
        (
            vec![&fox_s, "--clip", "Nope", "--time", "0.5"],
            "no clip \"Nope\"",
        ),
        (vec![&bvh_s, "--time", "0.5", "--show", "mesh"], "no mesh"),
    ];
    for (args, needle) in cases {
        let mut a = vec!["render"];
        a.extend(&args);
        a.extend(["--out", &out_s]);
        let r = marey(&a);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("marey: ") && err.contains(needle),
            "{args:?}: {err}"
        );
        assert!(!out.exists(), "{args:?} left {out_s}");
    }
    for (dest, needle) in [
        (&missing, "does not exist"),
        (&jpg, "expected .png, .gif or a folder"),
    ] {
        let r = marey(&[
            "render", &fox_s, "--clip", "Walk", "--time", "0.5", "--out", dest,
        ]);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle) && err.contains(dest.as_str()), "{err}");
        assert!(!Path::new(dest).exists());
    }
    // Nothing was left behind in the folder, temporary files included.
    assert_eq!(std::fs::read_dir(&d).expect("dir").count(), 0);
}
