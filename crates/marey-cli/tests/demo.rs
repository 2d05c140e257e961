//! `marey demo` makes its three files with the content they claim, the same bytes every run, in
//! a bounded time; `marey demo --tables` prints what the lecture predicts.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use marey::f64::anim::local_to_model;
use marey::f64::Mat4;

fn demo() -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_marey"))
        .args(["demo", "--tables"])
        .output()
        .expect("run marey");
    assert!(
        out.status.success(),
        "exit status {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn quiz_names_the_four_rotations() {
    let text = demo();
    assert!(
        text.contains("| [0, 0, 0, 1]          | (+0, +0, +1)       | +180°"),
        "{text}"
    );
    assert!(
        text.contains("| [√2/2, 0, √2/2, 0]    | (+0, +1, +0)       | +90°"),
        "{text}"
    );
    assert!(
        text.contains("| [√2/2, -√2/2, 0, 0]   | (+1, +0, +0)       | -90°"),
        "{text}"
    );
}

#[test]
fn slerp_rate_is_constant_and_nlerp_is_not() {
    let text = demo();
    let rows: Vec<Vec<String>> = text
        .lines()
        .filter(|l| l.starts_with("|  0.") || l.starts_with("|  1.0 | 1.0000"))
        .map(|l| l.split('|').map(|c| c.trim().to_string()).collect())
        .collect();
    assert_eq!(rows.len(), 11, "{text}");
    let nlerp: Vec<f64> = rows.iter().map(|r| r[5].parse().unwrap()).collect();
    let slerp: Vec<f64> = rows.iter().map(|r| r[6].parse().unwrap()).collect();
    assert!(slerp.iter().all(|&s| (s - 160.0).abs() < 1e-9));
    assert!(
        nlerp[5] - nlerp[0] > 50.0,
        "nlerp speeds up in the middle: {nlerp:?}"
    );
}

#[test]
fn hermite_velocity_is_continuous_at_the_key() {
    let text = demo();
    let row = text
        .lines()
        .find(|l| l.starts_with("| 1.00 |"))
        .expect("row at t = 1");
    assert!(row.contains("2.0000") && row.contains("1.0000"), "{row}");
}

/// A fresh folder for one test's outputs.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("marey-cli-demo-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `marey demo --out DIR`; returns stdout and the wall time in seconds.
fn make(dir: &Path) -> (String, f64) {
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_marey"))
        .arg("demo")
        .arg("--out")
        .arg(dir)
        .output()
        .expect("run marey");
    let secs = start.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (String::from_utf8(out.stdout).unwrap(), secs)
}

/// Checks that `text` is well-formed XML (every element closed in order, attributes quoted) and
/// returns its start tags (name and raw attribute text), in order.
fn xml_tags(text: &str) -> Vec<(String, String)> {
    let mut stack: Vec<String> = Vec::new();
    let mut tags = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find('<') {
        rest = &rest[i..];
        if let Some(r) = rest.strip_prefix("<!--") {
            rest = &r[r.find("-->").expect("closed comment") + 3..];
            continue;
        }
        if let Some(r) = rest.strip_prefix("<?") {
            rest = &r[r.find("?>").expect("closed declaration") + 2..];
            continue;
        }
        // The tag ends at the first '>' outside quotes.
        let mut quote = None;
        let end = rest
            .char_indices()
            .find(|&(_, c)| match quote {
                Some(q) if c == q => {
                    quote = None;
                    false
                }
                Some(_) => false,
                None if c == '"' || c == '\'' => {
                    quote = Some(c);
                    false
                }
                None => c == '>',
            })
            .expect("closed tag")
            .0;
        let tag = &rest[1..end];
        rest = &rest[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "mismatched </{name}>"
            );
            continue;
        }
        let closed = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let (name, attrs) = tag.split_once(char::is_whitespace).unwrap_or((tag, ""));
        assert_eq!(
            attrs.matches('"').count() % 2,
            0,
            "<{name}>: unbalanced quotes"
        );
        tags.push((name.to_string(), attrs.to_string()));
        if !closed {
            stack.push(name.to_string());
        }
    }
    assert!(stack.is_empty(), "unclosed {stack:?}");
    tags
}

fn attr(attrs: &str, key: &str) -> Option<String> {
    let start = attrs.find(&format!("{key}=\""))? + key.len() + 2;
    Some(attrs[start..start + attrs[start..].find('"')?].to_string())
}

#[test]
fn makes_three_files_the_same_twice_in_bounded_time() {
    let (a, b) = (scratch("a"), scratch("b"));
    let (text, secs) = make(&a.join("demo"));
    let _ = make(&b.join("demo"));
    eprintln!("marey demo took {secs:.2} s (debug build)");
    // A sanity bound only: a release build takes about 1 s (see the README).
    assert!(secs < 60.0, "{secs} s");
    for name in ["demo.gif", "curves.svg", "slerp.svg"] {
        let (x, y) = (a.join("demo").join(name), b.join("demo").join(name));
        assert!(text.contains(&format!("wrote {}: ", x.display())), "{text}");
        assert_eq!(
            std::fs::read(&x).unwrap(),
            std::fs::read(&y).unwrap(),
            "{name}"
        );
    }
    let entries = std::fs::read_dir(a.join("demo")).unwrap().count();
    assert_eq!(entries, 3, "no temporary file left");
}

#[test]
fn the_gif_shows_a_moving_picture() {
    let dir = scratch("gif");
    let _ = make(&dir);
    let file = std::fs::File::open(dir.join("demo.gif")).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(file).unwrap();
    let (w, h) = (decoder.width(), decoder.height());
    assert_eq!((w, h), (400, 300));
    // Frames may be sub-rectangles over the previous picture: composite them (RGBA, alpha 0
    // keeps what was there).
    let mut canvas = vec![0u8; 4 * usize::from(w) * usize::from(h)];
    let mut frames: Vec<Vec<u8>> = Vec::new();
    while let Some(f) = decoder.read_next_frame().unwrap() {
        let (left, top) = (usize::from(f.left), usize::from(f.top));
        for y in 0..usize::from(f.height) {
            for x in 0..usize::from(f.width) {
                let s = 4 * (y * usize::from(f.width) + x);
                if f.buffer[s + 3] == 0 {
                    continue;
                }
                let d = 4 * ((top + y) * usize::from(w) + left + x);
                canvas[d..d + 4].copy_from_slice(&f.buffer[s..s + 4]);
            }
        }
        frames.push(canvas.clone());
    }
    assert!(
        frames[0].chunks(4).all(|p| p[3] == 255),
        "the first frame covers the image"
    );
    // 2 s at 15 frames per second, both ends included.
    assert_eq!(frames.len(), 31);
    for (i, pair) in frames.windows(2).enumerate() {
        let changed = pair[0]
            .chunks(4)
            .zip(pair[1].chunks(4))
            .filter(|(p, q)| p != q)
            .count();
        assert!(
            changed > 100,
            "frame {i} to {}: {changed} pixels changed",
            i + 1
        );
    }
}

#[test]
fn curves_svg_holds_the_hips_keys_and_the_planted_feet() {
    let dir = scratch("curves");
    let _ = make(&dir);
    let svg = std::fs::read_to_string(dir.join("curves.svg")).unwrap();
    let tags = xml_tags(&svg);
    assert_eq!(tags[0].0, "svg");
    let names: Vec<String> = tags
        .iter()
        .filter(|(n, a)| n == "g" && attr(a, "class").as_deref() == Some("line"))
        .filter_map(|(_, a)| attr(a, "data-name"))
        .collect();
    assert_eq!(
        names,
        [
            "hips x",
            "hips y",
            "hips z",
            "foot_l world y",
            "foot_r world y",
            "foot_l world z",
            "foot_r world z"
        ]
    );
    // Each foot polyline, mapped back through its panel's axes, is the foot's world position
    // in the planted walk (forward kinematics here), to the pixels' 3 decimals.
    let scene = marey_io::demo::walker().unwrap();
    let sk = &scene.skeleton;
    let walk = scene.clip(marey_io::demo::WALK).unwrap();
    let nums = |s: &str| -> Vec<f64> { s.split(' ').map(|x| x.parse().unwrap()).collect() };
    let (mut fx, mut fy, mut name) = (Vec::new(), Vec::new(), String::new());
    let mut checked = 0;
    let mut pose = sk.rest_pose().to_vec();
    let mut models = vec![Mat4::IDENTITY; sk.num_joints()];
    for (tag, a) in &tags {
        match (tag.as_str(), attr(a, "class").as_deref()) {
            ("g", Some("panel")) => {
                fx = nums(&attr(a, "data-x").unwrap());
                fy = nums(&attr(a, "data-y").unwrap());
            }
            ("g", Some("line")) => name = attr(a, "data-name").unwrap(),
            ("polyline", _) if name.starts_with("foot") => {
                let foot = sk.find(&name[..6]).unwrap();
                let c = if name.ends_with('y') { 1 } else { 2 };
                let (x0, x1, left, right) = (fx[0], fx[1], fx[2], fx[3]);
                let (y0, y1, bottom, top) = (fy[0], fy[1], fy[2], fy[3]);
                for p in attr(a, "points").unwrap().split(' ') {
                    let (px, py) = p.split_once(',').unwrap();
                    let (px, py): (f64, f64) = (px.parse().unwrap(), py.parse().unwrap());
                    let t = x0 + (px - left) / (right - left) * (x1 - x0);
                    let y = y0 + (bottom - py) / (bottom - top) * (y1 - y0);
                    walk.sample(t, sk.rest_pose(), &mut pose).unwrap();
                    local_to_model(sk, &pose, Mat4::IDENTITY, &mut models).unwrap();
                    let want = models[foot].w_axis.to_array()[c];
                    let tol = 1e-3 * (y1 - y0).abs() / (bottom - top).abs()
                        + 1e-3 * (x1 - x0).abs() / (right - left).abs() * 2.0;
                    assert!((y - want).abs() <= tol, "{name} at {t}: {y} against {want}");
                }
                checked += 1;
            }
            _ => {}
        }
    }
    assert_eq!(checked, 4);
    // The hips' three curves carry their 17 keys each and, CUBICSPLINE, a tangent handle on
    // either side of every key but the ends; the feet (sampled, not keyed) none.
    let count = |class: &str| {
        tags.iter()
            .filter(|(_, a)| attr(a, "class").as_deref() == Some(class))
            .count()
    };
    assert_eq!(count("key"), 3 * 17);
    assert_eq!(count("tangent"), 3 * (2 * 17 - 2));
}

#[test]
fn slerp_svg_compares_the_four_methods() {
    let dir = scratch("slerp");
    let _ = make(&dir);
    let svg = std::fs::read_to_string(dir.join("slerp.svg")).unwrap();
    let names: Vec<String> = xml_tags(&svg)
        .iter()
        .filter(|(n, a)| n == "g" && attr(a, "class").as_deref() == Some("line"))
        .filter_map(|(_, a)| attr(a, "data-name"))
        .collect();
    for m in ["lerp", "nlerp", "slerp", "squad"] {
        for q in ["angle", "speed"] {
            assert!(names.contains(&format!("{m} {q}")), "{m} {q}: {names:?}");
        }
    }
}

#[test]
fn a_missing_parent_or_a_file_is_one_line_and_exit_1() {
    let dir = scratch("bad");
    let file = dir.join("file");
    std::fs::write(&file, "x").unwrap();
    for (out, says) in [
        (dir.join("no/such"), "does not exist"),
        (file.clone(), "expected a folder"),
    ] {
        let run = Command::new(env!("CARGO_BIN_EXE_marey"))
            .arg("demo")
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(1));
        let err = String::from_utf8(run.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(says), "{err}");
    }
    assert!(!dir.join("no").exists());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}
