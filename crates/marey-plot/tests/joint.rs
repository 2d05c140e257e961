//! A joint's curves on a clip built here (no files needed): the samples are the track's
//! Hermite values, keys sit at the key times, and the tangent handles are the stored tangents
//! times a third of the key interval; the demo's two SVG functions draw them.
//!
//! ```text
//!   hip (raw 0, bobs up and turns 1 rad about x) ── foot (raw 1), 0.5 below it
//! ```

use marey::f64::anim::{Clip, Interpolation, RawClip, RawJoint, RawSkeleton, RawTrack, Skeleton};
use marey::f64::{Quat, Vec3};
use marey_plot::series::{joint_chart, sample_times, Space, What};

fn rig() -> (Skeleton, Clip) {
    let raw = RawSkeleton {
        joints: vec![
            RawJoint::new("hip").with_children(vec![1]),
            RawJoint::new("foot").with_translation(Vec3::new(0.0, -0.5, 0.0)),
        ],
    };
    let (skeleton, _) = Skeleton::from_raw(&raw).unwrap();
    // Hip height 1.0 → 1.1 → 1.0 over 0.25 s keys, Hermite with the tangents written below
    // (in-tangent, value, out-tangent per key, units per second).
    let v = |y: f64| Vec3::new(0.0, y, 0.0);
    let clip = RawClip {
        name: "bob".into(),
        translations: vec![RawTrack {
            joint: 0,
            interpolation: Interpolation::CubicSpline,
            times: vec![0.0, 0.25, 0.5],
            values: vec![
                v(0.0),
                v(1.0),
                v(0.8),
                v(0.0),
                v(1.1),
                v(0.0),
                v(-0.8),
                v(1.0),
                v(0.0),
            ],
        }],
        rotations: vec![RawTrack {
            joint: 0,
            interpolation: Interpolation::Linear,
            times: vec![0.0, 0.5],
            values: vec![Quat::IDENTITY, Quat::from_rotation_x(1.0)],
        }],
        ..RawClip::default()
    };
    let (clip, _) = Clip::from_raw(&clip, &skeleton).unwrap();
    (skeleton, clip)
}

/// The cubic Hermite of the hip's height, written out: `h00 p0 + h10 Δ m0 + h01 p1 + h11 Δ m1`.
fn hermite(t: f64) -> f64 {
    let (k, t0) = if t < 0.25 { (0, 0.0) } else { (1, 0.25) };
    let (p0, m0, p1, m1) = [(1.0, 0.8, 1.1, 0.0), (1.1, 0.0, 1.0, -0.8)][k];
    let (s, d) = ((t - t0) / 0.25, 0.25);
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * p0
        + (s3 - 2.0 * s2 + s) * d * m0
        + (-2.0 * s3 + 3.0 * s2) * p1
        + (s3 - s2) * d * m1
}

#[test]
fn hip_height_is_the_hermite_with_its_keys_and_handles() {
    let (skeleton, clip) = rig();
    let hip = skeleton.find("hip").unwrap();
    let chart = joint_chart(
        &skeleton,
        &clip,
        &[hip],
        What::Position,
        Space::Local,
        100.0,
    )
    .unwrap();
    assert_eq!(chart.xs, sample_times(&clip, &[hip], 100.0));
    assert_eq!(chart.xs.len(), 51);
    let y = &chart.panels[0].lines[1];
    assert_eq!(y.name, "hip y");
    for (t, v) in chart.xs.iter().zip(&y.ys) {
        assert!(
            (v - hermite(*t)).abs() < 1e-12,
            "t = {t}: {v} vs {}",
            hermite(*t)
        );
    }
    let key_times: Vec<f64> = y.keys.iter().map(|&k| chart.xs[k]).collect();
    assert_eq!(key_times, [0.0, 0.25, 0.5]);
    // Handles: key 0 out, key 1 in, key 1 out, key 2 in; each a third of its interval long.
    let d = 0.25 / 3.0;
    let want = [
        [(0.0, 1.0), (d, 1.0 + 0.8 * d)],
        [(0.25 - d, 1.1), (0.25, 1.1)],
        [(0.25, 1.1), (0.25 + d, 1.1)],
        [(0.5 - d, 1.0 + 0.8 * d), (0.5, 1.0)],
    ];
    assert_eq!(y.tangents.len(), 4);
    for (got, want) in y.tangents.iter().zip(want) {
        for (a, b) in got.iter().zip(want) {
            assert!(
                (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                "{got:?} vs {want:?}"
            );
        }
    }
    // Velocity: the central difference of the Hermite (h = 1e-4 s), which at 0.1 s is its
    // derivative to O(h²).
    let v = joint_chart(
        &skeleton,
        &clip,
        &[hip],
        What::Velocity,
        Space::Local,
        100.0,
    )
    .unwrap();
    let i = v.xs.iter().position(|&t| t == 0.1).unwrap();
    let exact = (hermite(0.1 + 1e-6) - hermite(0.1 - 1e-6)) / 2e-6;
    assert!((v.panels[0].lines[1].ys[i] - exact).abs() < 1e-6);
}

#[test]
fn the_foot_in_world_space_swings_on_the_hip() {
    let (skeleton, clip) = rig();
    let foot = skeleton.find("foot").unwrap();
    let chart = joint_chart(
        &skeleton,
        &clip,
        &[foot],
        What::Position,
        Space::World,
        100.0,
    )
    .unwrap();
    let lines = &chart.panels[0].lines;
    assert!(
        lines
            .iter()
            .all(|l| l.keys.is_empty() && l.tangents.is_empty()),
        "world: no keys"
    );
    let last = chart.xs.len() - 1;
    // At 0.5 s: hip at y = 1, the foot 0.5 below it turned 1 rad about x.
    assert!((lines[1].ys[last] - (1.0 - 0.5 * 1f64.cos())).abs() < 1e-12);
    assert!((lines[2].ys[last] - (-0.5 * 1f64.sin())).abs() < 1e-12);
    // The hip's Euler angle about x grows linearly to 1 rad (slerp on one axis).
    let hip = skeleton.find("hip").unwrap();
    let e = joint_chart(
        &skeleton,
        &clip,
        &[hip],
        What::Euler("XYZ".parse().unwrap()),
        Space::Local,
        100.0,
    )
    .unwrap();
    for (t, a) in e.xs.iter().zip(&e.panels[0].lines[0].ys) {
        assert!((a - 2.0 * t).abs() < 1e-12);
    }
    // Angular velocity: 2 rad/s about x.
    let w = joint_chart(
        &skeleton,
        &clip,
        &[hip],
        What::AngularVelocity,
        Space::Local,
        100.0,
    )
    .unwrap();
    assert!(w.panels[0].lines[0]
        .ys
        .iter()
        .all(|x| (x - 2.0).abs() < 1e-6));
}

#[test]
fn the_demo_pictures() {
    let (skeleton, clip) = rig();
    let joints = [
        skeleton.find("hip").unwrap(),
        skeleton.find("foot").unwrap(),
    ];
    let svg =
        marey_plot::curves_svg(&skeleton, &clip, &joints, What::Position, Space::Local).unwrap();
    assert_eq!(
        svg.matches("class=\"tangent\"").count(),
        3 * 4,
        "the hip's handles, x y z"
    );
    assert_eq!(svg.matches("<polyline").count(), 6);
    assert!(svg.contains("data-name=\"foot z\""));
    let keys = [
        [0.0, 0.0, 0.0, 1.0],
        Quat::from_rotation_z(1.5).to_array(),
        (Quat::from_rotation_z(1.5) * Quat::from_rotation_x(1.0)).to_array(),
    ];
    let svg = marey_plot::slerp_svg(&keys).unwrap();
    for m in ["lerp", "nlerp", "slerp", "squad"] {
        assert!(svg.contains(&format!("data-name=\"{m} speed\"")), "{m}");
    }
    assert_eq!(svg.matches("class=\"panel\"").count(), 3);
    // Bad input is an error, not a picture.
    assert!(marey_plot::slerp_svg(&keys[..1]).is_err());
    assert!(marey_plot::slerp_svg(&[[0.0; 4], [0.0, 0.0, 0.0, 1.0]]).is_err());
    assert!(marey_plot::curves_svg(&skeleton, &clip, &[7], What::Position, Space::Local).is_err());
}

#[test]
fn a_key_a_rounding_error_off_the_grid_replaces_the_grid_time() {
    let (skeleton, _) = rig();
    // float32's 1/24 s, as glTF stores it.
    let k = f64::from(1.0f32 / 24.0);
    let raw = RawClip {
        name: "f32".into(),
        translations: vec![RawTrack {
            joint: 0,
            interpolation: Interpolation::Linear,
            times: vec![0.0, k, 0.125],
            values: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        }],
        ..RawClip::default()
    };
    let (clip, _) = Clip::from_raw(&raw, &skeleton).unwrap();
    let times = sample_times(&clip, &[0], 240.0);
    assert!(times.contains(&k));
    assert!(!times.contains(&(10.0 / 240.0)), "{times:?}");
    assert_eq!(times.len(), 31);
}
