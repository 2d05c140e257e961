//! The BVH reader and writer: grammar variants, every malformed input an error (never a panic),
//! channel semantics, and round trips (exact as written, within 1e-6 after changing the order).
mod common;

use std::path::Path;

use marey::f64::euler::{from_euler, EulerSequence};
use marey::f64::{Quat, Vec3};
use marey_io::{Bvh, BvhLayout, Channel, Error, PositionChannels, PositionMode};

fn parse(s: &str) -> marey_io::Result<Bvh> {
    Bvh::parse(s.as_bytes(), Path::new("test.bvh"))
}

const SIMPLE: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 0 10 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 5 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 3 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
1 2 3 10 20 30 40 50 60
4 5 6 -10 -20 -30 -40 -50 -60
";

#[test]
fn reads_the_simple_file() {
    let b = parse(SIMPLE).unwrap();
    let names: Vec<&str> = b.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["Hips", "Spine", "Spine_end"]);
    assert_eq!(b.joints[2].parent, Some(1));
    assert!(b.joints[2].end_site);
    assert_eq!(b.joints[1].first_channel, 6);
    assert_eq!((b.frame_count, b.channel_count, b.frame_time), (2, 9, 0.5));
    assert_eq!(b.frame(1).unwrap()[3], -10.0);
    assert!(b.frame(2).is_none());
    assert!(b.warnings.is_empty());
}

/// Rotation channels are intrinsic rotations in the listed order, in degrees.
#[test]
fn channels_are_intrinsic_in_listed_order() {
    let b = parse(SIMPLE).unwrap();
    let (t, r) = b.local_poses(PositionMode::Replace);
    let want = from_euler(
        EulerSequence::parse("ZXY").unwrap(),
        10f64.to_radians(),
        20f64.to_radians(),
        30f64.to_radians(),
    );
    assert!(r[0].dot(want).abs() > 1.0 - 1e-15, "{} vs {want}", r[0]);
    // The same as the matrix product Rz Rx Ry.
    let m = Quat::from_rotation_z(10f64.to_radians())
        * Quat::from_rotation_x(20f64.to_radians())
        * Quat::from_rotation_y(30f64.to_radians());
    assert!(r[0].dot(m).abs() > 1.0 - 1e-15);
    // Replace: the channel is the translation; Add: OFFSET + channel.
    assert_eq!(t[0], Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(t[1], Vec3::new(0.0, 5.0, 0.0));
    assert_eq!(t[2], Vec3::new(0.0, 3.0, 0.0));
    let (ta, _) = b.local_poses(PositionMode::Add);
    assert_eq!(ta[0], Vec3::new(1.0, 12.0, 3.0));
    assert_eq!(ta[3], Vec3::new(4.0, 15.0, 6.0));
    // joint_pose agrees with local_poses.
    let (tj, rj) = b.joint_pose(1, 1, PositionMode::Replace).unwrap();
    assert_eq!(tj, t[4]);
    assert!((rj.dot(r[4]).abs() - 1.0).abs() < 1e-14);
    assert!(b.joint_pose(2, 0, PositionMode::Replace).is_none());
}

#[test]
fn accepts_the_grammar_variants() {
    // CRLF, tabs, E-notation, padded and glued headers, a 1-frame file, names with colons and
    // spaces, a brace on the name's line, lower-case keywords, any channel count and order,
    // several roots, a byte-order mark.
    let text = "\u{feff}HIERARCHY\r\nROOT mixamorig:Hips {\r\n\tOFFSET\t1.5E+01 -2e-1 0\r\n\tCHANNELS 2 Yposition Xrotation\r\n\
                \tJOINT Left Up Leg\r\n\t{\r\n\t\toffset 0 0 0\r\n\t\tchannels 1 zrotation\r\n\t\tEnd Site {\r\n\t\t\tOFFSET 1 2 3\r\n\t\t}\r\n\t}\r\n}\r\n\
                ROOT Prop\r\n{\r\n OFFSET 0 0 0\r\n CHANNELS 0\r\n}\r\nMOTION\r\nFrames:\t   1\r\nFrame Time:0.0083333\r\n  1e1\t-9.5E-1  4 \r\n\r\n";
    let b = parse(text).unwrap();
    let names: Vec<&str> = b.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        ["mixamorig:Hips", "Left Up Leg", "Left Up Leg_end", "Prop"]
    );
    assert_eq!(b.joints[0].offset, [15.0, -0.2, 0.0]);
    assert_eq!(
        b.joints[0].channels,
        [Channel::Yposition, Channel::Xrotation]
    );
    assert_eq!(b.joints[3].parent, None);
    assert_eq!((b.frame_count, b.channel_count), (1, 3));
    assert_eq!(b.motion, [10.0, -0.95, 4.0]);
    assert_eq!(b.frame_time, 0.0083333);
    let (t, _) = b.local_poses(PositionMode::Replace);
    assert_eq!(t[0], Vec3::new(15.0, 10.0, 0.0));
    // Repeated channels compose in order.
    let b = parse(
        "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 9 Xrotation Xrotation Zrotation Xposition Xposition \
         Yrotation Yrotation Zrotation Zrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n10 20 30 1 2 40 50 60 70\n",
    )
    .unwrap();
    let (t, r) = b.local_poses(PositionMode::Add);
    assert_eq!(t[0].x, 3.0);
    let d = |x: f64| x.to_radians();
    let want = Quat::from_rotation_x(d(30.0))
        * Quat::from_rotation_z(d(30.0))
        * Quat::from_rotation_y(d(90.0))
        * Quat::from_rotation_z(d(130.0));
    assert!(r[0].dot(want).abs() > 1.0 - 1e-14);
}

#[test]
fn a_zero_frame_file_and_trailing_text() {
    let b = parse("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\nFrames: 0\nFrame Time: 1\n").unwrap();
    assert_eq!(b.frame_count, 0);
    let b = parse(&format!("{SIMPLE}1 2 3 4 5 6 7 8 9\n")).unwrap();
    assert_eq!(b.frame_count, 2);
    assert_eq!(b.warnings.len(), 1, "{:?}", b.warnings);
}

/// Every malformed input is an `Error::Syntax` naming the file and line; nothing panics.
#[test]
fn malformed_inputs_are_errors_with_lines() {
    let cases: Vec<(String, usize, &str)> = vec![
        (SIMPLE.replace("HIERARCHY", "HIERARCH"), 1, "HIERARCHY"),
        (
            SIMPLE.replace(
                "CHANNELS 3 Zrotation Xrotation Yrotation",
                "CHANNELS 3 Zrotation Xrotation",
            ),
            10,
            "channel 3 of 3",
        ),
        (
            SIMPLE.replace("CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation"),
            9,
            "channel 1 of 3",
        ),
        (
            SIMPLE.replace("CHANNELS 3 Z", "CHANNELS x Z"),
            9,
            "number of channels",
        ),
        (
            SIMPLE.replace("1 2 3 10 20 30 40 50 60", "1 2 3 10 20 30 40 50"),
            19,
            "9 values on frame 1",
        ),
        (
            SIMPLE.replace("1 2 3 10 20 30 40 50 60", "1 2 3 10 20 30 40 50 60 70"),
            19,
            "9 values on frame 1",
        ),
        (
            SIMPLE.replace("4 5 6 -10", "4 5 abc -10"),
            20,
            "finite number (channel 3 of frame 2)",
        ),
        (
            SIMPLE.replace("4 5 6 -10", "4 5 NaN -10"),
            20,
            "finite number",
        ),
        (
            SIMPLE.replace("4 5 6 -10", "4 5 inf -10"),
            20,
            "finite number",
        ),
        (
            SIMPLE.replace("4 5 6 -10", "4 5 1e999 -10"),
            20,
            "finite number",
        ),
        (SIMPLE.replace("Frames: 2", "Frames: 3"), 20, "3 frames"),
        (SIMPLE.replace("Frames: 2", "Frames: -2"), 17, "frame count"),
        (SIMPLE.replace("Frames: 2", "Frame: 2"), 17, "`Frames:`"),
        (
            SIMPLE.replace("Frame Time: 0.5", "Frame Time: 0"),
            18,
            "positive frame time",
        ),
        (
            SIMPLE.replace("Frame Time: 0.5", "Frame Time: x"),
            18,
            "positive frame time",
        ),
        (SIMPLE.replace("OFFSET 0 5 0", "OFFSET 0 5"), 9, "a number"),
        (SIMPLE.replace("OFFSET 0 3 0", ""), 13, "an OFFSET"),
        (SIMPLE.replace("End Site", "End Sit"), 10, "`Site`"),
        (SIMPLE.replace("JOINT Spine", "JOINT"), 6, "a joint name"),
        (SIMPLE.replace("MOTION", "MOTON"), 16, "`ROOT` or `MOTION`"),
        (
            SIMPLE.replace("  }\n}\nMOTION", "MOTION"),
            14,
            "`OFFSET`, `CHANNELS`",
        ),
        (
            "HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 1\n".to_string(),
            2,
            "`ROOT`",
        ),
        ("".to_string(), 1, "`HIERARCHY`"),
    ];
    for (text, line, expected) in &cases {
        match parse(text) {
            Err(Error::Syntax {
                path,
                line: l,
                expected: e,
                ..
            }) => {
                assert_eq!(path, Path::new("test.bvh"));
                assert!(e.contains(expected), "expected {expected:?} in {e:?}");
                assert_eq!(l, *line, "line of {expected:?}");
            }
            other => panic!("{expected}: {other:?}"),
        }
    }
    let msg = parse(&cases[6].0).unwrap_err().to_string();
    assert!(
        msg.starts_with("test.bvh:20: expected a finite number"),
        "{msg}"
    );
}

/// Every prefix of a file (a truncated download) and random byte damage parse or fail, never
/// panic.
#[test]
fn truncated_and_damaged_files_never_panic() {
    let bytes = SIMPLE.as_bytes();
    for n in 0..bytes.len() {
        let r = Bvh::parse(&bytes[..n], Path::new("t.bvh"));
        if n < bytes.len() - 30 {
            assert!(r.is_err(), "prefix of {n} bytes parsed");
        }
    }
    let mut x: u64 = 12345;
    for _ in 0..3000 {
        let mut b = bytes.to_vec();
        for _ in 0..3 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let i = (x as usize) % b.len();
            b[i] = (x >> 32) as u8;
        }
        let _ = Bvh::parse(&b, Path::new("t.bvh"));
    }
    // Absurd nesting and a huge frame count do not exhaust the stack or memory.
    let deep = format!(
        "HIERARCHY\n{}",
        "ROOT a\n{\nOFFSET 0 0 0\nJOINT b\n{\n".to_string()
            + &"JOINT b\n{\nOFFSET 0 0 0\n".repeat(100_000)
    );
    assert!(parse(&deep).is_err());
    let huge = SIMPLE.replace("Frames: 2", "Frames: 99999999999999");
    assert!(parse(&huge).is_err());
}

fn same_rotation(a: Quat, b: Quat) -> bool {
    a.dot(b).abs() > 1.0 - 1e-12 || (a - b).length() < 1e-6 || (a + b).length() < 1e-6
}

/// Writing a parsed file gives back the same file, bit for bit; writing with another rotation
/// order and position layout gives the same poses within 1e-6.
#[test]
fn round_trips_every_file() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = common::scratch("bvh-roundtrip");
    for f in common::files_with(&data, &["bvh"]) {
        let b = Bvh::read(&f).unwrap();
        let out = dir.join(f.file_name().unwrap());
        b.write(&out).unwrap();
        let back = Bvh::read(&out).unwrap();
        assert_eq!(back.joints, b.joints, "{}", f.display());
        assert_eq!(back.motion, b.motion, "{}", f.display());
        assert_eq!(back.frame_time, b.frame_time);

        let (t0, r0) = b.local_poses(PositionMode::Replace);
        for order in ["XYZ", "ZXY", "YZX"] {
            let layout = BvhLayout {
                rotation_order: Some(order.into()),
                positions: PositionChannels::All,
            };
            let re = b.reordered(&layout, PositionMode::Replace).unwrap();
            re.write(&out).unwrap();
            let back = Bvh::read(&out).unwrap();
            let (t1, r1) = back.local_poses(PositionMode::Replace);
            assert_eq!(back.joints.len(), b.joints.len());
            for i in 0..t0.len() {
                assert!(
                    (t0[i] - t1[i]).length() < 1e-6,
                    "{} {order}: translation {i}",
                    f.display()
                );
                assert!(
                    same_rotation(r0[i], r1[i]),
                    "{} {order}: rotation {i}: {} vs {}",
                    f.display(),
                    r0[i],
                    r1[i]
                );
            }
        }
        // The source's own order (layout default) with position channels only where needed.
        let re = b
            .reordered(&BvhLayout::default(), PositionMode::Replace)
            .unwrap();
        for (a, j) in re.joints.iter().zip(&b.joints) {
            let src: Vec<_> = j.channels.iter().filter(|c| c.is_rotation()).collect();
            let new: Vec<_> = a.channels.iter().filter(|c| c.is_rotation()).collect();
            if src.len() == 3 {
                assert_eq!(src, new);
            }
        }
    }
    // No temporary files are left behind.
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left over: {name}");
    }
}

#[test]
fn writer_refuses_bad_input_and_writes_atomically() {
    let dir = common::scratch("bvh-write");
    let mut b = parse(SIMPLE).unwrap();
    let good = dir.join("a.bvh");
    b.write(&good).unwrap();
    let before = std::fs::read(&good).unwrap();
    b.motion[3] = f64::NAN;
    assert!(matches!(b.write(&good), Err(Error::Unsupported { .. })));
    // The failed write left the old file intact.
    assert_eq!(std::fs::read(&good).unwrap(), before);
    let mut b = parse(SIMPLE).unwrap();
    b.joints[1].parent = None; // breaks depth-first nesting
    b.joints.swap(0, 1);
    assert!(b.to_text().is_err());
    let b = parse(SIMPLE).unwrap();
    assert!(b
        .reordered(
            &BvhLayout {
                rotation_order: Some("XYX".into()),
                ..Default::default()
            },
            PositionMode::Replace
        )
        .is_err());
    assert!(b.write(dir.join("missing-dir/x.bvh")).is_err());
}
