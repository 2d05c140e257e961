//! The aim (look-at) solver: ozz-animation's `IKAimJob` test cases (vectors and expectations
//! from its test/animation/runtime/ik_aim_job_tests.cc), plus offsets, limits and the skeleton
//! entry point.

use marey::f64::anim::*;
use marey::f64::ik::*;
use marey::f64::{Mat4, Quat, Vec3};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

fn quat_eq(q: Quat, e: Quat, tol: f64) {
    let s = if q.dot(e) < 0.0 { -1.0 } else { 1.0 };
    assert!((q * s - e).length() < tol, "{q} != {e}");
}

fn rot(axis: Vec3, angle: f64) -> Quat {
    Quat::from_axis_angle(axis, angle)
}

fn job(target: Vec3) -> AimIk {
    AimIk::new(target)
}

#[test]
fn invalid_inputs() {
    let m = Mat4::IDENTITY;
    {
        let j = AimIk {
            forward: Vec3::ZERO,
            ..job(Vec3::X)
        };
        assert!(matches!(
            j.run(&m),
            Err(marey::Error::Degenerate {
                what: "forward",
                ..
            })
        ));
    }
    for (what, j) in [
        (
            "target",
            AimIk {
                target: Vec3::splat(f64::NAN),
                ..job(Vec3::X)
            },
        ),
        (
            "forward",
            AimIk {
                forward: Vec3::splat(f64::NAN),
                ..job(Vec3::X)
            },
        ),
        (
            "up",
            AimIk {
                up: Vec3::splat(f64::INFINITY),
                ..job(Vec3::X)
            },
        ),
        (
            "pole",
            AimIk {
                pole: Vec3::splat(f64::NAN),
                ..job(Vec3::X)
            },
        ),
        (
            "offset",
            AimIk {
                offset: Vec3::splat(f64::NAN),
                ..job(Vec3::X)
            },
        ),
        (
            "twist",
            AimIk {
                twist: f64::NAN,
                ..job(Vec3::X)
            },
        ),
        (
            "weight",
            AimIk {
                weight: f64::NAN,
                ..job(Vec3::X)
            },
        ),
    ] {
        match j.run(&m) {
            Err(marey::Error::NonFinite { what: w, .. }) => assert_eq!(w, what),
            other => panic!("{what}: {other:?}"),
        }
    }
    {
        let mut bad = m;
        bad.x_axis.y = f64::NAN;
        assert!(matches!(
            job(Vec3::X).run(&bad),
            Err(marey::Error::NonFinite { what: "joint", .. })
        ));
    }
    assert!(job(Vec3::X).run(&m).is_ok());
}

#[test]
fn correction_under_parents() {
    let parents = [
        Mat4::IDENTITY,
        Mat4::from_translation(Vec3::Y),
        Mat4::from_euler(glam::EulerRot::YXZ, PI / 3.0, 0.0, 0.0),
        Mat4::from_scale(Vec3::splat(2.0)),
        Mat4::from_scale(Vec3::new(1.0, 2.0, 1.0)),
        Mat4::from_scale(Vec3::splat(-3.0)),
    ];
    for parent in parents {
        for (target, expected) in [
            (Vec3::X, Quat::IDENTITY),
            (-Vec3::X, rot(Vec3::Y, PI)),
            (Vec3::Z, rot(Vec3::Y, -FRAC_PI_2)),
            (-Vec3::Z, rot(Vec3::Y, FRAC_PI_2)),
            (Vec3::new(1.0, 1.0, 0.0), rot(Vec3::Z, FRAC_PI_4)),
            (Vec3::new(2.0, 2.0, 0.0), rot(Vec3::Z, FRAC_PI_4)),
        ] {
            let j = AimIk {
                pole: parent.transform_vector3(Vec3::Y),
                ..job(parent.transform_point3(target))
            };
            let r = j.run(&parent).unwrap();
            quat_eq(r.correction, expected, 2e-3);
            assert!(r.reached);
        }
    }
}

#[test]
fn forward_up_pole_twist() {
    let m = Mat4::IDENTITY;
    for (forward, expected) in [
        (Vec3::X, Quat::IDENTITY),
        (-Vec3::X, rot(Vec3::Y, -PI)),
        (Vec3::Z, rot(Vec3::Y, FRAC_PI_2)),
    ] {
        quat_eq(
            AimIk {
                forward,
                ..job(Vec3::X)
            }
            .run(&m)
            .unwrap()
            .correction,
            expected,
            2e-3,
        );
    }
    for (up, expected) in [
        (Vec3::Y, Quat::IDENTITY),
        (-Vec3::Y, rot(Vec3::X, PI)),
        (Vec3::Z, rot(Vec3::X, -FRAC_PI_2)),
    ] {
        quat_eq(
            AimIk { up, ..job(Vec3::X) }.run(&m).unwrap().correction,
            expected,
            2e-3,
        );
    }
    for (pole, expected) in [
        (Vec3::Y, Quat::IDENTITY),
        (-Vec3::Y, rot(Vec3::X, PI)),
        (Vec3::Z, rot(Vec3::X, FRAC_PI_2)),
    ] {
        quat_eq(
            AimIk {
                pole,
                ..job(Vec3::X)
            }
            .run(&m)
            .unwrap()
            .correction,
            expected,
            2e-3,
        );
    }
    for (pole, twist, expected) in [
        (Vec3::Y, 0.0, Quat::IDENTITY),
        (Vec3::Y, PI, rot(Vec3::X, -PI)),
        (Vec3::Y, -PI, rot(Vec3::X, -PI)),
        (Vec3::Y, FRAC_PI_2, rot(Vec3::X, FRAC_PI_2)),
        (Vec3::Z, FRAC_PI_2, rot(Vec3::X, PI)),
    ] {
        quat_eq(
            AimIk {
                pole,
                twist,
                ..job(Vec3::X)
            }
            .run(&m)
            .unwrap()
            .correction,
            expected,
            2e-3,
        );
    }
}

#[test]
fn aligned_target_up_and_pole() {
    let m = Mat4::IDENTITY;
    for (target, expected) in [
        (Vec3::X, Quat::IDENTITY),
        (Vec3::Y, rot(Vec3::Z, FRAC_PI_2)),
        (2.0 * Vec3::Y, rot(Vec3::Z, FRAC_PI_2)),
        (-2.0 * Vec3::Y, rot(Vec3::Z, -FRAC_PI_2)),
    ] {
        let r = job(target).run(&m).unwrap();
        assert!(r.correction.is_finite());
        quat_eq(r.correction, expected, 2e-3);
    }
}

#[test]
fn target_too_close_and_weight() {
    let m = Mat4::IDENTITY;
    let r = job(Vec3::ZERO).run(&m).unwrap();
    quat_eq(r.correction, Quat::IDENTITY, 2e-3);
    assert!(!r.reached);
    // The angle left: +x turned part of the way to +z.
    for (weight, expected, left) in [
        (1.0, rot(Vec3::Y, -FRAC_PI_2), 0.0),
        (2.0, rot(Vec3::Y, -FRAC_PI_2), 0.0),
        (0.5, rot(Vec3::Y, -FRAC_PI_4), FRAC_PI_4),
        (0.0, Quat::IDENTITY, FRAC_PI_2),
        (-0.5, Quat::IDENTITY, FRAC_PI_2),
    ] {
        let r = AimIk {
            weight,
            ..job(Vec3::Z)
        }
        .run(&m)
        .unwrap();
        quat_eq(r.correction, expected, 2e-3);
        assert!((r.error - left).abs() < 1e-9, "{weight}: {}", r.error);
    }
}

#[test]
fn offset_ray_passes_through_the_target() {
    let mut rng = SplitMix64::new(3);
    for _ in 0..500 {
        let mut v = || Vec3::new(rng.unit(), rng.unit(), rng.unit()) * 4.0 - 2.0;
        let (target, offset, forward, up) = (v(), v() * 0.2, v(), v());
        let joint = Mat4::from_rotation_translation(Quat::from_scaled_axis(v()), v());
        let j = AimIk {
            offset,
            forward,
            up,
            ..job(target)
        };
        let r = j.run(&joint).unwrap();
        let m = joint * Mat4::from_quat(r.correction);
        let origin = m.transform_point3(offset);
        let dir = m.transform_vector3(forward.normalize());
        let to = target - origin;
        // (acos, as glam's angle_between, is good to about 1e-8 near 0.)
        assert!((r.error - dir.angle_between(to)).abs() < 1e-7);
        if r.reached {
            assert!(r.error < 1e-6, "{}", r.error);
            // On the ray: along the forward axis, no perpendicular part.
            assert!(to.dot(dir) >= -1e-9, "behind");
            assert!(
                (to - dir * to.dot(dir)).length() < 1e-9,
                "{}",
                (to - dir * to.dot(dir)).length()
            );
        } else {
            let local = joint.inverse().transform_point3(target);
            let o_perp = offset - forward.normalize() * forward.normalize().dot(offset);
            assert!(local.length() < o_perp.length() + 1e-12);
        }
    }
}

#[test]
fn skeleton_solve_honours_the_limit() {
    // neck -> head (aims along +z).
    let mut raw = RawSkeleton::default();
    raw.joints
        .push(RawJoint::new("neck").with_children(vec![1]));
    raw.joints
        .push(RawJoint::new("head").with_translation(Vec3::Y));
    let (skeleton, _) = Skeleton::from_raw(&raw).unwrap();
    let free = Chain::new(&skeleton, 1, 1).unwrap();
    let cone = free
        .clone()
        .with_limits(&[JointLimit::SwingTwist {
            axis: Vec3::Z,
            swing: 0.5,
            twist_min: -0.2,
            twist_max: 0.2,
        }])
        .unwrap();
    let mut ws = Workspace::default();
    let mut out = [Quat::IDENTITY];
    let j = AimIk {
        forward: Vec3::Z,
        up: Vec3::Y,
        pole: Vec3::Y,
        ..AimIk::new(Vec3::new(1.0, 1.0, 1.0))
    };
    let r = j
        .solve(
            &skeleton,
            &free,
            skeleton.rest_pose(),
            Mat4::IDENTITY,
            &mut ws,
            &mut out,
        )
        .unwrap();
    assert!(r.reached);
    assert!(r.error < 1e-9, "{}", r.error);
    let dir = out[0] * Vec3::Z;
    assert!((dir - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-9);
    let r = j
        .solve(
            &skeleton,
            &cone,
            skeleton.rest_pose(),
            Mat4::IDENTITY,
            &mut ws,
            &mut out,
        )
        .unwrap();
    assert!(!r.reached);
    assert!(cone.violation(&out).unwrap() < 1e-12);
    // The head (at +y) aims along its limited +z: the angle to the target is what is left.
    let left = (out[0] * Vec3::Z).angle_between(Vec3::new(1.0, 1.0, 1.0) - Vec3::Y);
    assert!(
        left > 0.1 && (r.error - left).abs() < 1e-9,
        "{} {left}",
        r.error
    );
    assert!(j
        .solve(
            &skeleton,
            &Chain::new(&skeleton, 0, 1).unwrap(),
            skeleton.rest_pose(),
            Mat4::IDENTITY,
            &mut ws,
            &mut out
        )
        .is_err());
}
