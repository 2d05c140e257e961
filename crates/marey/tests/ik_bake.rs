//! IK over clips: foot planting and following a moving target, baked into a new clip.
//!
//! ```text
//!   pelvis (0, 1, 0)  -- swings about z over the clip
//!     hip
//!      \  thigh 0.5
//!      knee           bends about x
//!       \  shin 0.5
//!       ankle
//! ```

use marey::f64::anim::*;
use marey::f64::ik::*;
use marey::f64::{Mat4, Quat, Vec3};

fn leg() -> (Skeleton, Clip, Chain) {
    let mut raw = RawSkeleton::default();
    raw.joints.push(
        RawJoint::new("pelvis")
            .with_translation(Vec3::Y)
            .with_children(vec![1]),
    );
    raw.joints.push(RawJoint::new("hip").with_children(vec![2]));
    raw.joints.push(
        RawJoint::new("knee")
            .with_translation(-0.5 * Vec3::Y)
            .with_children(vec![3]),
    );
    raw.joints
        .push(RawJoint::new("ankle").with_translation(-0.5 * Vec3::Y));
    let (skeleton, _) = Skeleton::from_raw(&raw).unwrap();
    let mut clip = RawClip {
        name: "walk".into(),
        ..RawClip::default()
    };
    clip.translations.push(RawTrack {
        joint: 0,
        interpolation: Interpolation::Linear,
        times: vec![0.0, 1.0],
        values: vec![Vec3::new(-0.05, 0.9, 0.0), Vec3::new(0.05, 0.9, 0.0)],
    });
    clip.rotations.push(RawTrack {
        joint: 1,
        interpolation: Interpolation::Linear,
        times: vec![0.0, 1.0],
        values: vec![Quat::from_rotation_x(-0.4), Quat::from_rotation_x(0.4)],
    });
    clip.rotations.push(RawTrack {
        joint: 2,
        interpolation: Interpolation::Linear,
        times: vec![0.0, 1.0],
        values: vec![Quat::from_rotation_x(0.6), Quat::from_rotation_x(0.6)],
    });
    let (clip, _) = Clip::from_raw(&clip, &skeleton).unwrap();
    let knee = JointLimit::hinge(Vec3::X, 0.0, 2.5);
    let chain = Chain::new(&skeleton, 1, 3)
        .unwrap()
        .with_limit(1, knee)
        .unwrap();
    (skeleton, clip, chain)
}

fn ankle_at(skeleton: &Skeleton, clip: &Clip, t: f64) -> Vec3 {
    let mut pose = skeleton.rest_pose().to_vec();
    clip.sample(t, skeleton.rest_pose(), &mut pose).unwrap();
    let mut m = vec![Mat4::IDENTITY; skeleton.num_joints()];
    local_to_model(skeleton, &pose, Mat4::IDENTITY, &mut m).unwrap();
    m[3].w_axis.truncate()
}

#[test]
fn foot_planting_keeps_the_ankle_still() {
    let (skeleton, clip, chain) = leg();
    // ozz's convention: the mid axis is cross(start - mid, end - mid) of a bent knee, here -x.
    for two_bone in [
        None,
        Some(TwoBoneIk {
            mid_axis: -Vec3::X,
            pole: Vec3::Z,
            ..TwoBoneIk::default()
        }),
    ] {
        let goal = BakeGoal::Plant {
            start: 0.3,
            end: 0.7,
            position: None,
        };
        let options = BakeOptions {
            frame_rate: 20.0,
            two_bone,
            ..BakeOptions::default()
        };
        let baked = bake(&skeleton, &clip, &chain, &goal, &options).unwrap();
        assert_eq!(baked.times.len(), 21);
        let (out, _) = Clip::from_raw(&baked.clip, &skeleton).unwrap();
        let planted = ankle_at(&skeleton, &clip, 0.3);
        for (f, &t) in baked.times.iter().enumerate() {
            let p = ankle_at(&skeleton, &out, t);
            if (0.3..=0.7).contains(&t) {
                assert!(
                    (p - planted).length() < 1e-4,
                    "{two_bone:?} frame {f}: {p} vs {planted} {:?}",
                    baked.results[f]
                );
                assert!(baked.results[f].unwrap().reached);
            } else {
                assert!(
                    (p - ankle_at(&skeleton, &clip, t)).length() < 1e-9,
                    "frame {f} changed"
                );
                assert!(baked.results[f].is_none());
            }
            // The knee stays within its hinge.
            let mut pose = skeleton.rest_pose().to_vec();
            out.sample(t, skeleton.rest_pose(), &mut pose).unwrap();
            let mut r = vec![Quat::IDENTITY; 3];
            chain.rotations(&pose, &mut r).unwrap();
            assert!(chain.violation(&r).unwrap() < 1e-6);
        }
    }
}

#[test]
fn fade_and_weight_blend_with_the_clip() {
    let (skeleton, clip, chain) = leg();
    let goal = BakeGoal::Plant {
        start: 0.4,
        end: 0.6,
        position: Some(Vec3::new(0.0, 0.05, 0.2)),
    };
    let options = BakeOptions {
        frame_rate: 10.0,
        fade: 0.2,
        ..BakeOptions::default()
    };
    let baked = bake(&skeleton, &clip, &chain, &goal, &options).unwrap();
    // 0.3 is inside the fade: partly corrected, not reached.
    let f = baked
        .times
        .iter()
        .position(|&t| (t - 0.3).abs() < 1e-9)
        .unwrap();
    assert!(baked.results[f].is_some() && !baked.results[f].unwrap().reached);
    // Weight 0.5: every rotation of the chain halfway (slerp) between the clip's and the full
    // solve's, on every frame of the plant; outside it, the clip's.
    let [full, half] = [1.0, 0.5].map(|weight| {
        let o = BakeOptions {
            weight,
            frame_rate: 10.0,
            ..BakeOptions::default()
        };
        let b = bake(&skeleton, &clip, &chain, &goal, &o).unwrap();
        let (c, _) = Clip::from_raw(&b.clip, &skeleton).unwrap();
        (b, c)
    });
    let n = skeleton.num_joints();
    let mut moved = 0;
    for (f, &t) in half.0.times.iter().enumerate() {
        assert_eq!(
            half.0.results[f].is_some(),
            (0.4..=0.6).contains(&t),
            "t = {t}"
        );
        let [mut src, mut a, mut b] = [(); 3].map(|_| vec![Transform::IDENTITY; n]);
        clip.sample(t, skeleton.rest_pose(), &mut src).unwrap();
        full.1.sample(t, skeleton.rest_pose(), &mut a).unwrap();
        half.1.sample(t, skeleton.rest_pose(), &mut b).unwrap();
        for &j in chain.joints() {
            let want = src[j].rotation.slerp(a[j].rotation, 0.5);
            let d = want.dot(b[j].rotation).abs();
            assert!(
                d > 1.0 - 1e-12,
                "t = {t}, joint {j}: {} vs {want}",
                b[j].rotation
            );
            if src[j].rotation.angle_between(a[j].rotation) > 0.05 {
                moved += 1;
            }
        }
    }
    // The full solve did move the chain (so halfway differs from both ends).
    assert!(moved >= 3, "{moved}");
}

#[test]
fn following_a_moving_target() {
    let (skeleton, clip, chain) = leg();
    let times = vec![0.0, 0.5, 1.0];
    let targets = vec![
        Vec3::new(-0.1, 0.2, 0.3),
        Vec3::new(0.0, 0.3, 0.35),
        Vec3::new(0.1, 0.2, 0.3),
    ];
    let goal = BakeGoal::Follow {
        times: times.clone(),
        targets: targets.clone(),
    };
    let options = BakeOptions {
        frame_rate: 8.0,
        ..BakeOptions::default()
    };
    let baked = bake(&skeleton, &clip, &chain, &goal, &options).unwrap();
    let (out, _) = Clip::from_raw(&baked.clip, &skeleton).unwrap();
    for (f, &t) in baked.times.iter().enumerate() {
        let i = if t < 0.5 { 0 } else { 1 };
        let s = (t - times[i]) / 0.5;
        let want = targets[i].lerp(targets[(i + 1).min(2)], s.min(1.0));
        let p = ankle_at(&skeleton, &out, t);
        assert!((p - want).length() < 1e-4, "frame {f}: {p} vs {want}");
    }
}

#[test]
fn invalid_bakes() {
    let (skeleton, clip, chain) = leg();
    let plant = BakeGoal::Plant {
        start: 0.0,
        end: 1.0,
        position: None,
    };
    let o = BakeOptions::default();
    {
        let bad = BakeOptions {
            frame_rate: 0.0,
            ..o
        };
        assert!(bake(&skeleton, &clip, &chain, &plant, &bad).is_err());
    }
    {
        let bad = BakeOptions { weight: 1.5, ..o };
        assert!(bake(&skeleton, &clip, &chain, &plant, &bad).is_err());
    }
    {
        let bad = BakeOptions { fade: -1.0, ..o };
        assert!(bake(&skeleton, &clip, &chain, &plant, &bad).is_err());
    }
    {
        let goal = BakeGoal::Plant {
            start: 1.0,
            end: 0.0,
            position: None,
        };
        assert!(bake(&skeleton, &clip, &chain, &goal, &o).is_err());
    }
    {
        let goal = BakeGoal::Follow {
            times: vec![0.0, 0.0],
            targets: vec![Vec3::ZERO; 2],
        };
        assert!(matches!(
            bake(&skeleton, &clip, &chain, &goal, &o),
            Err(marey::Error::NotIncreasing { .. })
        ));
    }
    {
        let goal = BakeGoal::Follow {
            times: vec![0.0],
            targets: vec![],
        };
        assert!(matches!(
            bake(&skeleton, &clip, &chain, &goal, &o),
            Err(marey::Error::Length { .. })
        ));
    }
    {
        let goal = BakeGoal::Follow {
            times: vec![],
            targets: vec![],
        };
        assert!(bake(&skeleton, &clip, &chain, &goal, &o).is_err());
    }
    {
        let goal = BakeGoal::Follow {
            times: vec![0.0],
            targets: vec![Vec3::NAN],
        };
        assert!(matches!(
            bake(&skeleton, &clip, &chain, &goal, &o),
            Err(marey::Error::NonFinite { .. })
        ));
    }
    {
        let short = Chain::new(&skeleton, 2, 3).unwrap();
        let bad = BakeOptions {
            two_bone: Some(TwoBoneIk::default()),
            ..o
        };
        assert!(bake(&skeleton, &clip, &short, &plant, &bad).is_err());
    }
}

/// A clip read from glTF ends on a single-precision time: Fox's Survey ends at 82/24 s stored
/// as f32, 3.4166667461395264 s, while frame 82 at 24 fps is 3.4166666666666665 s. The baked
/// frames must end on the clip's own end time and stay distinct once saved as f32 key times.
#[test]
fn baked_times_end_on_the_clip_end_and_stay_distinct_in_f32() {
    let (skeleton, _, chain) = leg();
    for (frames, rate) in [(82.0, 24.0), (30.0, 30.0), (10.0, 20.0)] {
        let end = f64::from((frames / rate) as f32);
        let raw = RawClip {
            name: "survey".into(),
            rotations: vec![RawTrack {
                joint: 1,
                interpolation: Interpolation::Linear,
                times: vec![0.0, end],
                values: vec![Quat::from_rotation_x(-0.4), Quat::from_rotation_x(0.4)],
            }],
            ..RawClip::default()
        };
        let (clip, _) = Clip::from_raw(&raw, &skeleton).unwrap();
        let goal = BakeGoal::Plant {
            start: 0.0,
            end,
            position: None,
        };
        let options = BakeOptions {
            frame_rate: rate,
            ..BakeOptions::default()
        };
        let baked = bake(&skeleton, &clip, &chain, &goal, &options).unwrap();
        let t = &baked.times;
        assert_eq!(t.len(), frames as usize + 1, "{frames} frames at {rate}");
        assert_eq!(*t.last().unwrap(), clip.duration());
        for f in 0..t.len() - 1 {
            assert_eq!(t[f], f as f64 / rate);
            assert!((t[f] as f32) < (t[f + 1] as f32), "frames {f}, {}", f + 1);
        }
    }
}
