//! `marey plot` on the real files: the CSV's columns are the engine's sampling of the joint at
//! those times (recomputed here from the tracks, with an independent forward kinematics for
//! world values, and Fox's hand value), the SVG's polylines map back to the CSV, keys sit at
//! the tracks' key times, CUBICSPLINE tangents are the stored ones, PNG bytes are the same
//! twice; and every bad argument is one line, status 1, nothing written.

mod common;

use std::path::Path;

use common::{data, fails, marey, mul, tmpdir, trs};
use marey::f64::anim::Interpolation;

/// The header and the rows of a CSV of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Runs `marey plot ARGS --out DIR/NAME.svg --data DIR/NAME.csv`, asserting success; returns
/// the SVG text and the CSV.
fn plot(dir: &Path, name: &str, args: &[&str]) -> (String, Vec<String>, Vec<Vec<f64>>) {
    let svg = dir.join(format!("{name}.svg"));
    let csv = dir.join(format!("{name}.csv"));
    let mut all: Vec<&str> = args.to_vec();
    all.extend([
        "--out",
        svg.to_str().unwrap(),
        "--data",
        csv.to_str().unwrap(),
    ]);
    let out = marey(&all);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{all:?}: {err}");
    assert!(
        err.contains("marey: wrote") && err.contains(".svg"),
        "{err}"
    );
    let (header, rows) = read_csv(&csv);
    (std::fs::read_to_string(&svg).unwrap(), header, rows)
}

/// World matrix of runtime joint `j` at `t`, from the tracks and the rest pose by this file's
/// own TRS-to-matrix product (not the engine's forward kinematics).
fn world(scene: &marey_io::Scene, c: usize, j: usize, t: f64) -> [f64; 16] {
    let clip = &scene.clips[c];
    let rest = scene.skeleton.rest_pose()[j];
    let tr = clip
        .translation(j)
        .map_or(rest.translation, |k| k.sample(t));
    let r = clip.rotation(j).map_or(rest.rotation, |k| k.sample(t));
    let s = clip.scale(j).map_or(rest.scale, |k| k.sample(t));
    let local = trs(tr.to_array(), r.to_array(), s.to_array());
    match scene.skeleton.parent(j) {
        Some(p) => mul(&world(scene, c, p, t), &local),
        None => local,
    }
}

fn clip_index(scene: &marey_io::Scene, name: &str) -> usize {
    scene.clip_index(name).unwrap()
}

/// Attributes `key` of every element of `class` in the SVG.
fn attrs(svg: &str, class: &str, key: &str) -> Vec<String> {
    svg.lines()
        .filter(|l| l.contains(&format!("class=\"{class}\"")))
        .map(|l| {
            let start = l.find(&format!(" {key}=\"")).unwrap() + key.len() + 3;
            l[start..start + l[start..].find('"').unwrap()].to_string()
        })
        .collect()
}

/// Every polyline of the SVG mapped back through its panel's `data-x` / `data-y` transform
/// equals the CSV column of its line, to the 3 decimals of pixels it is written with.
fn svg_matches_csv(svg: &str, header: &[String], rows: &[Vec<f64>]) {
    let nums = |s: &str| -> Vec<f64> { s.split(' ').map(|x| x.parse().unwrap()).collect() };
    let (mut fx, mut fy) = (Vec::new(), Vec::new());
    let mut name = String::new();
    let mut checked = 0;
    for l in svg.lines() {
        let attr = |key: &str| {
            let start = l.find(&format!(" {key}=\"")).unwrap() + key.len() + 3;
            l[start..start + l[start..].find('"').unwrap()].to_string()
        };
        if l.starts_with("<g class=\"panel\"") {
            (fx, fy) = (nums(&attr("data-x")), nums(&attr("data-y")));
        } else if l.starts_with("<g class=\"line\"") {
            name = attr("data-name");
        } else if l.starts_with("<polyline") {
            let c = header
                .iter()
                .position(|h| *h == name)
                .expect("a column per line");
            let (x0, x1, left, right) = (fx[0], fx[1], fx[2], fx[3]);
            let (y0, y1, bottom, top) = (fy[0], fy[1], fy[2], fy[3]);
            let pts: Vec<(f64, f64)> = attr("points")
                .split(' ')
                .map(|p| {
                    let (a, b) = p.split_once(',').unwrap();
                    (a.parse().unwrap(), b.parse().unwrap())
                })
                .collect();
            assert_eq!(pts.len(), rows.len(), "{name}");
            for ((px, py), row) in pts.iter().zip(rows) {
                let x = x0 + (px - left) / (right - left) * (x1 - x0);
                let y = y0 + (bottom - py) / (bottom - top) * (y1 - y0);
                assert!(
                    (x - row[0]).abs() <= 6e-4 * (x1 - x0) / (right - left),
                    "{name}"
                );
                assert!(
                    (y - row[c]).abs() <= 6e-4 * (y1 - y0) / (bottom - top),
                    "{name}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, header.len() - 1, "a polyline per column");
}

#[test]
fn fox_head_world_position_is_the_sampled_one_and_the_hand_value() {
    let Some(fox) = data("khronos-sample-models/via-bevy/Fox.glb") else {
        return;
    };
    let dir = tmpdir("plot-fox");
    let f = fox.to_str().unwrap();
    let args = [
        "plot",
        f,
        "--clip",
        "Walk",
        "--joint",
        "b_Head_05",
        "--what",
        "position",
    ];
    let (svg, header, rows) = plot(&dir, "world", &[&args[..], &["--space", "world"]].concat());
    assert_eq!(
        header,
        ["time", "b_Head_05 x", "b_Head_05 y", "b_Head_05 z"]
    );
    let scene = marey_io::load(&fox).unwrap();
    let c = clip_index(&scene, "Walk");
    let j = scene.find_joint("b_Head_05").unwrap();
    let duration = scene.clips[c].duration();
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows.last().unwrap()[0], duration);
    assert!(rows.windows(2).all(|w| w[0][0] < w[1][0]));
    for row in &rows {
        let m = world(&scene, c, j, row[0]);
        for k in 0..3 {
            let d = (row[1 + k] - m[12 + k]).abs();
            assert!(
                d < 1e-9 * (1.0 + m[12 + k].abs()),
                "t = {}: {row:?} vs {m:?}",
                row[0]
            );
        }
    }
    // The hand value in ../shared/data/MANIFEST.md (three.js, float32).
    let half = rows
        .iter()
        .find(|r| r[0] == 0.5)
        .expect("t = 0.5 is a sample (120 / 240)");
    for (v, want) in half[1..].iter().zip([-0.244342, 53.124714, 39.433202]) {
        assert!((v - want).abs() < 1e-4, "{half:?}");
    }
    svg_matches_csv(&svg, &header, &rows);
    // Local space: the rotation track itself (the head has no translation track in Walk),
    // a key marker at each of its key times for each component.
    let mut local = args.to_vec();
    local[7] = "rotation";
    let (svg, header, rows) = plot(&dir, "local", &local);
    let track = scene.clips[c].rotation(j).expect("Walk turns the head");
    for row in &rows {
        assert_eq!(
            &row[1..],
            &track.sample(row[0]).to_array()[..],
            "t = {}",
            row[0]
        );
    }
    svg_matches_csv(&svg, &header, &rows);
    let keys: Vec<f64> = attrs(&svg, "key", "data-t")
        .iter()
        .map(|t| t.parse().unwrap())
        .collect();
    let want: Vec<f64> = (0..4).flat_map(|_| track.times().iter().copied()).collect();
    assert!(want.len() > 8);
    assert_eq!(keys, want, "one marker per key and component");
}

#[test]
fn rotation_euler_and_velocities_are_the_tracks_and_their_differences() {
    let Some(fox) = data("khronos-sample-models/via-bevy/Fox.glb") else {
        return;
    };
    let dir = tmpdir("plot-fox-rot");
    let f = fox.to_str().unwrap();
    let scene = marey_io::load(&fox).unwrap();
    let j = scene.find_joint("b_Hip_01").unwrap();
    let track = scene.clips[2].rotation(j).expect("Run rotates the hip");
    let base = ["plot", f, "--clip", "2", "--joint", "b_Hip_01", "--what"];
    let (svg, header, rows) = plot(&dir, "rot", &[&base[..], &["rotation"]].concat());
    assert_eq!(
        header[1..],
        ["b_Hip_01 x", "b_Hip_01 y", "b_Hip_01 z", "b_Hip_01 w"]
    );
    for row in &rows {
        assert_eq!(&row[1..], &track.sample(row[0]).to_array()[..]);
    }
    svg_matches_csv(&svg, &header, &rows);
    // Euler: the same rotations' angles, continuous (no step near 2π), and each row the same
    // rotation as the track's.
    let (_, header, rows) = plot(
        &dir,
        "euler",
        &[&base[..], &["euler", "--seq", "zyx"]].concat(),
    );
    assert_eq!(header[1..], ["b_Hip_01 z1", "b_Hip_01 y2", "b_Hip_01 x3"]);
    let seq = marey::f64::euler::EulerSequence::parse("zyx").unwrap();
    for row in &rows {
        let q = marey::f64::euler::from_euler(seq, row[1], row[2], row[3]);
        assert!(
            q.dot(track.sample(row[0])).abs() > 1.0 - 1e-12,
            "t = {}",
            row[0]
        );
    }
    for w in rows.windows(2) {
        for k in 1..4 {
            assert!((w[1][k] - w[0][k]).abs() < 1.0, "a jump at t = {}", w[1][0]);
        }
    }
    // Angular velocity: Log(q(t + h) q(t - h)⁻¹) / 2h with h = 1e-4 s (one-sided at the ends).
    let (_, _, rows) = plot(&dir, "omega", &[&base[..], &["angular-velocity"]].concat());
    let end = scene.clips[2].duration();
    for row in &rows {
        let (a, b) = ((row[0] - 1e-4).max(0.0), (row[0] + 1e-4).min(end));
        let d = track.sample(b) * track.sample(a).conjugate();
        let d = if d.w < 0.0 { -d } else { d };
        let w = d.to_scaled_axis() / (b - a);
        assert_eq!(&row[1..], &w.to_array()[..], "t = {}", row[0]);
    }
}

#[test]
fn cubicspline_tangents_are_drawn_from_the_stored_ones() {
    let Some(file) = data("khronos-sample-models/via-ozz-animation/interpolation_test.gltf") else {
        return;
    };
    let dir = tmpdir("plot-tangents");
    let scene = marey_io::load(&file).unwrap();
    let c = clip_index(&scene, "CubicSpline Translation");
    let clip = &scene.clips[c];
    let j = (0..scene.skeleton.num_joints())
        .find(|&j| clip.translation(j).is_some())
        .unwrap();
    let track = clip.translation(j).unwrap();
    assert_eq!(track.interpolation(), Interpolation::CubicSpline);
    let node = format!("#{}", scene.skeleton.raw_index(j));
    let f = file.to_str().unwrap();
    let (svg, header, rows) = plot(
        &dir,
        "it",
        &[
            "plot",
            f,
            "--clip",
            "CubicSpline Translation",
            "--joint",
            &node,
            "--what",
            "position",
        ],
    );
    svg_matches_csv(&svg, &header, &rows);
    let n = track.times().len();
    let segments = attrs(&svg, "tangent", "x1");
    assert_eq!(
        segments.len(),
        3 * 2 * (n - 1),
        "an in and an out handle per key but the ends"
    );
    // The y component's out-handle of key 1 has the stored out-tangent's slope: map the
    // segment's pixels back through the panel transform.
    let panel = svg
        .lines()
        .find(|l| l.starts_with("<g class=\"panel\""))
        .unwrap();
    let get = |l: &str, key: &str| -> String {
        let start = l.find(&format!(" {key}=\"")).unwrap() + key.len() + 3;
        l[start..start + l[start..].find('"').unwrap()].to_string()
    };
    let fx: Vec<f64> = get(panel, "data-x")
        .split(' ')
        .map(|x| x.parse().unwrap())
        .collect();
    let fy: Vec<f64> = get(panel, "data-y")
        .split(' ')
        .map(|x| x.parse().unwrap())
        .collect();
    let lines: Vec<&str> = svg
        .lines()
        .filter(|l| l.contains("class=\"tangent\""))
        .collect();
    // Per component: key 0 out, key 1 in, key 1 out, ...; y is the second component.
    let seg = lines[2 * (n - 1) + 2];
    let p = |k: &str| -> f64 { get(seg, k).parse().unwrap() };
    let slope_px = (p("y2") - p("y1")) / (p("x2") - p("x1"));
    let slope =
        -slope_px * ((fy[1] - fy[0]) / (fy[2] - fy[3])) / ((fx[1] - fx[0]) / (fx[3] - fx[2]));
    let stored = track.values()[3 + 2].y;
    assert!(
        (slope - stored).abs() < 1e-3 * (1.0 + stored.abs()),
        "{slope} vs {stored}"
    );
    // PNG: the same bytes twice, and the lines' colours in it.
    let a = dir.join("a.png");
    let b = dir.join("b.png");
    for out in [&a, &b] {
        let args = [
            "plot", f, "--clip", "7", "--joint", &node, "--what", "position", "--out",
        ];
        let o = marey(&[&args[..], &[out.to_str().unwrap()]].concat());
        assert!(o.status.success());
    }
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(bytes, std::fs::read(&b).unwrap());
    let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    for colour in &marey_plot::chart::PALETTE[..3] {
        let n = buf[..info.buffer_size()]
            .chunks(3)
            .filter(|p| p == colour)
            .count();
        assert!(n > 300, "{colour:?}: {n} pixels");
    }
}

#[test]
fn every_file_of_the_issue_plots_every_quantity() {
    let cases = [
        ("khronos-sample-models/via-bevy/Fox.glb", "b_Tail01_012"),
        (
            "khronos-sample-models/via-ozz-animation/cesium_man.gltf",
            "#2",
        ),
        ("other-gltf/raylib/robot.glb", "#33"),
        ("bvh/cmu-cgspeed/01_01.bvh", "LeftFoot"),
    ];
    let dir = tmpdir("plot-files");
    for (rel, joint) in cases {
        let Some(file) = data(rel) else { continue };
        let scene = marey_io::load(&file).unwrap();
        let j = scene.find_joint(joint).unwrap();
        let clip = &scene.clips[0];
        let f = file.to_str().unwrap();
        for what in [
            "position",
            "rotation",
            "scale",
            "euler",
            "velocity",
            "angular-velocity",
        ] {
            let (svg, header, rows) =
                plot(&dir, what, &["plot", f, "--joint", joint, "--what", what]);
            let comps = if what == "rotation" { 4 } else { 3 };
            assert_eq!(header.len(), 1 + comps, "{rel} {what}");
            assert!(
                rows.len() as f64 >= clip.duration() * 240.0,
                "{rel} {what}: {} rows",
                rows.len()
            );
            svg_matches_csv(&svg, &header, &rows);
            if what == "position" {
                let rest = scene.skeleton.rest_pose()[j].translation;
                for row in rows.iter().step_by(37) {
                    let want = clip.translation(j).map_or(rest, |k| k.sample(row[0]));
                    assert_eq!(&row[1..], &want.to_array()[..], "{rel} t = {}", row[0]);
                }
            }
        }
        // Overlaid joints: one line per joint and component.
        let root = format!("#{}", scene.skeleton.raw_index(0));
        let (_, header, _) = plot(
            &dir,
            "two",
            &[
                "plot", f, "--joint", joint, "--joint", &root, "--what", "position",
            ],
        );
        assert_eq!(header.len(), 7, "{rel}: {header:?}");
    }
}

#[test]
fn compare_and_gimbal_from_the_command_line() {
    let dir = tmpdir("plot-compare");
    let (svg, header, rows) = plot(
        &dir,
        "cmp",
        &[
            "plot",
            "--compare",
            "lerp,slerp",
            "--from",
            "0,0,0,1",
            "--to",
            "0,0,0.7071067811865476,0.7071067811865476",
        ],
    );
    assert_eq!(
        header,
        [
            "u",
            "lerp angle",
            "slerp angle",
            "lerp speed",
            "slerp speed",
            "lerp norm",
            "slerp norm"
        ]
    );
    svg_matches_csv(&svg, &header, &rows);
    let quarter = std::f64::consts::FRAC_PI_2;
    assert!(
        rows.iter().all(|r| (r[4] - quarter).abs() < 1e-9),
        "slerp's constant speed"
    );
    assert!(
        rows.iter().any(|r| (r[3] - quarter).abs() > 0.05),
        "lerp's is not"
    );
    for r in [&rows[0], rows.last().unwrap()] {
        assert!((r[1] - r[2]).abs() < 1e-12, "{r:?}");
    }
    // A negative first component is a value, not an option.
    let (_, _, rows) = plot(
        &dir,
        "via",
        &[
            "plot",
            "--compare",
            "squad,slerp",
            "--from",
            "0,0,0,1",
            "--via",
            "-0.5,0,0,0.8660254037844386",
            "--to",
            "0,1,0,0",
        ],
    );
    assert!((rows[100][1] - 60f64.to_radians()).abs() < 1e-9);
    let (svg, header, _) = plot(&dir, "gimbal", &["plot", "--gimbal", "XYZ"]);
    assert_eq!(header[0], "sweep");
    let marks = attrs(&svg, "mark", "data-x");
    assert!(
        !marks.is_empty() && marks.iter().all(|m| m == "90"),
        "{marks:?}"
    );
}

#[test]
fn bad_arguments_are_one_line_and_write_nothing() {
    let dir = tmpdir("plot-errors");
    let out = dir.join("p.svg");
    let csv = dir.join("p.csv");
    let o = out.to_str().unwrap();
    let d = csv.to_str().unwrap();
    let cmp = ["plot", "--compare", "slerp", "--out", o, "--data", d];
    fails(
        &[&cmp[..], &["--from", "1,2,3", "--to", "0,0,0,1"]].concat(),
        &["--from", "\"1,2,3\"", "x,y,z,w", "3 numbers"],
    );
    fails(
        &[&cmp[..], &["--from", "0,0,0,1", "--to", "a,0,0,1"]].concat(),
        &["--to", "\"a\""],
    );
    fails(
        &[&cmp[..], &["--from", "0,0,0,1", "--to", "0,0,0,inf"]].concat(),
        &["--to", "\"inf\""],
    );
    fails(
        &[&cmp[..], &["--from", "0,0,0,0", "--to", "0,0,0,1"]].concat(),
        &["--from", "zero quaternion"],
    );
    fails(
        &[
            &cmp[..],
            &[
                "--from",
                "0,0,0,1",
                "--to",
                "0,0,0,1",
                "--via",
                "0, 0, 0, 0",
            ],
        ]
        .concat(),
        &["--via", "zero"],
    );
    fails(&[&cmp[..], &["--from", "0,0,0,1"]].concat(), &["--to QUAT"]);
    fails(
        &[
            "plot",
            "--compare",
            "slerp,cubic",
            "--from",
            "0,0,0,1",
            "--to",
            "0,0,1,0",
            "--out",
            o,
        ],
        &["--compare", "\"cubic\"", "lerp, nlerp, slerp or squad"],
    );
    fails(
        &["plot", "--gimbal", "XXY", "--out", o],
        &["--gimbal", "\"XXY\"", "Euler sequence"],
    );
    fails(
        &["plot", "--out", o],
        &["FILE", "--compare", "--gimbal", "got none"],
    );
    fails(
        &[
            "plot",
            "--gimbal",
            "XYZ",
            "--out",
            dir.join("p.jpg").to_str().unwrap(),
        ],
        &["p.jpg", ".svg, .png"],
    );
    fails(
        &[
            "plot",
            "--gimbal",
            "XYZ",
            "--out",
            o,
            "--data",
            dir.join("p.tsv").to_str().unwrap(),
        ],
        &["p.tsv", ".csv"],
    );
    let missing = dir.join("no-such-folder").join("p.svg");
    fails(
        &[
            "plot",
            "--gimbal",
            "XYZ",
            "--out",
            missing.to_str().unwrap(),
        ],
        &["no-such-folder"],
    );
    // The picture cannot be written (its name is a folder): the CSV is not left behind.
    let folder = dir.join("taken.svg");
    std::fs::create_dir_all(&folder).unwrap();
    fails(
        &[
            "plot",
            "--gimbal",
            "XYZ",
            "--out",
            folder.to_str().unwrap(),
            "--data",
            d,
        ],
        &["taken.svg"],
    );
    assert!(!out.exists() && !csv.exists(), "nothing written");
    let Some(fox) = data("khronos-sample-models/via-bevy/Fox.glb") else {
        return;
    };
    let f = fox.to_str().unwrap();
    let base = ["plot", f, "--out", o, "--data", d];
    fails(
        &[&base[..], &["--joint", "b_Tentacle", "--what", "position"]].concat(),
        &["Fox.glb", "b_Tentacle", "#N"],
    );
    fails(
        &[&base[..], &["--joint", "#99", "--what", "position"]].concat(),
        &["Fox.glb", "#99"],
    );
    fails(
        &[&base[..], &["--joint", "b_Hip_01", "--what", "speed"]].concat(),
        &["--what", "\"speed\"", "angular-velocity"],
    );
    fails(
        &[&base[..], &["--joint", "b_Hip_01"]].concat(),
        &["Fox.glb", "--what is required"],
    );
    fails(
        &[&base[..], &["--what", "position"]].concat(),
        &["Fox.glb", "--joint"],
    );
    fails(
        &[
            &base[..],
            &["--joint", "b_Hip_01", "--what", "euler", "--seq", "XY"],
        ]
        .concat(),
        &["--seq", "\"XY\""],
    );
    fails(
        &[
            &base[..],
            &[
                "--joint", "b_Hip_01", "--what", "position", "--space", "model",
            ],
        ]
        .concat(),
        &["--space", "\"model\""],
    );
    fails(
        &[
            &base[..],
            &["--joint", "b_Hip_01", "--what", "position", "--fps", "0"],
        ]
        .concat(),
        &["Fox.glb", "--fps 0"],
    );
    fails(
        &[
            &base[..],
            &[
                "--joint", "b_Hip_01", "--what", "position", "--clip", "Swim",
            ],
        ]
        .concat(),
        &["Fox.glb", "Swim", "Walk"],
    );
    fails(
        &[
            &base[..],
            &[
                "--joint", "b_Hip_01", "--joint", "b_Hip_01", "--what", "position",
            ],
        ]
        .concat(),
        &["twice"],
    );
    fails(
        &[
            &base[..],
            &[
                "--joint", "b_Hip_01", "--what", "position", "--from", "0,0,0,1",
            ],
        ]
        .concat(),
        &["--from", "--compare"],
    );
    fails(
        &["plot", f, "--gimbal", "XYZ", "--out", o],
        &["FILE", "got 2"],
    );
    assert!(!out.exists() && !csv.exists(), "nothing written");
    if let Some(tri) = data("khronos-sample-models/via-ozz-animation/triangle.gltf") {
        let t = tri.to_str().unwrap();
        fails(
            &["plot", t, "--joint", "#0", "--what", "position", "--out", o],
            &["triangle.gltf", "no clips"],
        );
    }
    let nope = dir.join("nope.glb");
    fails(
        &[
            "plot",
            nope.to_str().unwrap(),
            "--joint",
            "#0",
            "--what",
            "position",
            "--out",
            o,
        ],
        &["nope.glb"],
    );
    assert!(!out.exists() && !csv.exists(), "nothing written");
}
