//! The analytic two-bone solver: ozz-animation's `IKTwoBoneJob` test cases (vectors and
//! expectations from its test/animation/runtime/ik_two_bone_job_tests.cc), then the solver on a
//! skeleton against random reachable targets.
//!
//! The ozz set-up, in the xy plane (z toward the viewer):
//!
//! ```text
//!   y
//!   |  mid (0,1,0) ---- end (1,1,0)       mid is rotated 90° about z
//!   |   |
//!   |   |
//!   start (0,0,0) ---- x
//! ```

use marey::f64::anim::*;
use marey::f64::ik::*;
use marey::f64::{Mat4, Quat, Vec3};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, SQRT_2};

fn setup() -> (Mat4, Mat4, Mat4) {
    let start = Mat4::IDENTITY;
    let mid = Mat4::from_rotation_translation(Quat::from_rotation_z(FRAC_PI_2), Vec3::Y);
    let end = Mat4::from_translation(Vec3::X + Vec3::Y);
    (start, mid, end)
}

fn mid_axis(start: &Mat4, mid: &Mat4, end: &Mat4) -> Vec3 {
    (start.w_axis - mid.w_axis)
        .truncate()
        .cross((end.w_axis - mid.w_axis).truncate())
}

/// ozz's `_ExpectReached`: rebuilds the corrected end from the corrections.
fn end_distance(job: &TwoBoneIk, m: (&Mat4, &Mat4, &Mat4), r: &TwoBoneResult) -> f64 {
    let (start, mid, end) = m;
    let mid_local = start.inverse() * *mid;
    let end_local = mid.inverse() * *end;
    let start_c = *start * Mat4::from_quat(r.start_correction);
    let mid_c = start_c * mid_local * Mat4::from_quat(r.mid_correction);
    let end_c = mid_c * end_local;
    (end_c.w_axis.truncate() - job.target).length()
}

fn expect_reached(job: &TwoBoneIk, m: (&Mat4, &Mat4, &Mat4), r: &TwoBoneResult, reached: bool) {
    let d = end_distance(job, m, r);
    assert_eq!(d < 1e-2, reached, "distance {d} for target {}", job.target);
    assert_eq!(r.reached, reached, "reached flag for target {}", job.target);
    assert!((r.error - d).abs() < 1e-9, "error {} vs {d}", r.error);
}

fn quat_eq(q: Quat, e: Quat, tol: f64) {
    let e = e.normalize();
    let s = if q.dot(e) < 0.0 { -1.0 } else { 1.0 };
    assert!((q * s - e).length() < tol, "{q} != {e}");
}

fn axis(x: f64, y: f64, z: f64, angle: f64) -> Quat {
    Quat::from_axis_angle(Vec3::new(x, y, z).normalize(), angle)
}

#[test]
fn invalid_inputs() {
    let (start, mid, end) = setup();
    {
        // Zero mid axis (ozz: unnormalized mid axis is invalid; here any non-zero axis is
        // normalised and a zero one is an error).
        let job = TwoBoneIk {
            mid_axis: Vec3::ZERO,
            ..TwoBoneIk::new(Vec3::X)
        };
        assert!(matches!(
            job.run(&start, &mid, &end),
            Err(marey::Error::Degenerate {
                what: "mid_axis",
                ..
            })
        ));
    }
    {
        let job = TwoBoneIk::new(Vec3::new(f64::NAN, 0.0, 0.0));
        assert!(matches!(
            job.run(&start, &mid, &end),
            Err(marey::Error::NonFinite { what: "target", .. })
        ));
    }
    {
        let job = TwoBoneIk {
            pole: Vec3::splat(f64::INFINITY),
            ..TwoBoneIk::new(Vec3::X)
        };
        assert!(matches!(
            job.run(&start, &mid, &end),
            Err(marey::Error::NonFinite { what: "pole", .. })
        ));
    }
    for (what, job) in [
        (
            "twist",
            TwoBoneIk {
                twist: f64::NAN,
                ..TwoBoneIk::new(Vec3::X)
            },
        ),
        (
            "soften",
            TwoBoneIk {
                soften: f64::NAN,
                ..TwoBoneIk::new(Vec3::X)
            },
        ),
        (
            "weight",
            TwoBoneIk {
                weight: f64::NAN,
                ..TwoBoneIk::new(Vec3::X)
            },
        ),
    ] {
        match job.run(&start, &mid, &end) {
            Err(marey::Error::NonFinite { what: w, .. }) => assert_eq!(w, what),
            other => panic!("{what}: {other:?}"),
        }
    }
    {
        let mut bad = mid;
        bad.w_axis.x = f64::NAN;
        let job = TwoBoneIk::new(Vec3::X);
        assert!(matches!(
            job.run(&start, &bad, &end),
            Err(marey::Error::NonFinite { what: "mid", .. })
        ));
    }
    {
        // Valid.
        let job = TwoBoneIk {
            mid_axis: mid_axis(&start, &mid, &end),
            ..TwoBoneIk::new(Vec3::X)
        };
        assert!(job.run(&start, &mid, &end).is_ok());
    }
}

#[test]
fn start_joint_correction_under_parents() {
    let (bs, bm, be) = setup();
    let axis_z = mid_axis(&bs, &bm, &be);
    let parents = [
        Mat4::IDENTITY,
        Mat4::from_translation(Vec3::Y),
        Mat4::from_euler(glam::EulerRot::YXZ, PI / 3.0, 0.0, 0.0),
        Mat4::from_scale(Vec3::splat(2.0)),
        Mat4::from_scale(Vec3::new(1.0, 2.0, 1.0)),
        Mat4::from_scale(Vec3::splat(-3.0)),
    ];
    for parent in parents {
        let (s, m, e) = (parent * bs, parent * bm, parent * be);
        let mut job = TwoBoneIk {
            pole: parent.transform_vector3(Vec3::Y),
            mid_axis: axis_z,
            ..TwoBoneIk::default()
        };
        for (target, start_q) in [
            (Vec3::new(1.0, 1.0, 0.0), Quat::IDENTITY),
            (Vec3::new(0.0, 1.0, 1.0), axis(0.0, 1.0, 0.0, -FRAC_PI_2)),
            (Vec3::new(-1.0, 1.0, 0.0), axis(0.0, 1.0, 0.0, PI)),
            (Vec3::new(0.0, 1.0, -1.0), axis(0.0, 1.0, 0.0, FRAC_PI_2)),
        ] {
            job.target = parent.transform_point3(target);
            let r = job.run(&s, &m, &e).unwrap();
            expect_reached(&job, (&s, &m, &e), &r, true);
            quat_eq(r.start_correction, start_q, 2e-3);
            quat_eq(r.mid_correction, Quat::IDENTITY, 2e-3);
        }
    }
}

#[test]
fn pole() {
    let (s, m, e) = setup();
    let mut job = TwoBoneIk {
        mid_axis: mid_axis(&s, &m, &e),
        ..TwoBoneIk::default()
    };
    for (pole, target, start_q) in [
        (Vec3::Y, Vec3::new(1.0, 1.0, 0.0), Quat::IDENTITY),
        (
            Vec3::Z,
            Vec3::new(1.0, 0.0, 1.0),
            axis(1.0, 0.0, 0.0, FRAC_PI_2),
        ),
        (
            -Vec3::Z,
            Vec3::new(1.0, 0.0, -1.0),
            axis(1.0, 0.0, 0.0, -FRAC_PI_2),
        ),
        (
            Vec3::X,
            Vec3::new(1.0, -1.0, 0.0),
            axis(0.0, 0.0, 1.0, -FRAC_PI_2),
        ),
        (
            -Vec3::X,
            Vec3::new(-1.0, 1.0, 0.0),
            axis(0.0, 0.0, 1.0, FRAC_PI_2),
        ),
    ] {
        job.pole = pole;
        job.target = target;
        let r = job.run(&s, &m, &e).unwrap();
        expect_reached(&job, (&s, &m, &e), &r, true);
        quat_eq(r.start_correction, start_q, 2e-3);
        quat_eq(r.mid_correction, Quat::IDENTITY, 2e-3);
    }
}

#[test]
fn zero_scale() {
    let z = Mat4::from_scale(Vec3::ZERO);
    let r = TwoBoneIk::new(Vec3::ZERO).run(&z, &z, &z).unwrap();
    quat_eq(r.start_correction, Quat::IDENTITY, 2e-3);
    quat_eq(r.mid_correction, Quat::IDENTITY, 2e-3);
}

#[test]
fn soften() {
    let (s, m, e) = setup();
    let mut job = TwoBoneIk {
        mid_axis: mid_axis(&s, &m, &e),
        ..TwoBoneIk::default()
    };
    for (target_x, soften, reached) in [
        (2.0, 1.0, true),
        (2.0 * 0.5, 0.5, true),
        (2.0 * 0.4, 0.5, true),
        (2.0 * 0.6, 0.5, false),
        (2.0 * 0.6, 0.0, false),
        (2.0, 0.5, false),
        (3.0, 1.0, false),
    ] {
        job.target = Vec3::new(target_x, 0.0, 0.0);
        job.soften = soften;
        let r = job.run(&s, &m, &e).unwrap();
        expect_reached(&job, (&s, &m, &e), &r, reached);
        if target_x == 2.0 && soften == 1.0 {
            quat_eq(r.start_correction, axis(0.0, 0.0, 1.0, -FRAC_PI_2), 2e-3);
            quat_eq(r.mid_correction, axis(0.0, 0.0, 1.0, FRAC_PI_2), 2e-3);
        }
    }
}

#[test]
fn twist() {
    let (s, m, e) = setup();
    let mut job = TwoBoneIk {
        mid_axis: mid_axis(&s, &m, &e),
        target: Vec3::new(1.0, 1.0, 0.0),
        ..TwoBoneIk::default()
    };
    for (twist, start_q) in [
        (0.0, Quat::IDENTITY),
        (FRAC_PI_2, axis(1.0, 1.0, 0.0, FRAC_PI_2)),
        (PI, axis(1.0, 1.0, 0.0, -PI)),
        (2.0 * PI, Quat::IDENTITY),
    ] {
        job.twist = twist;
        let r = job.run(&s, &m, &e).unwrap();
        expect_reached(&job, (&s, &m, &e), &r, true);
        quat_eq(r.start_correction, start_q, 2e-3);
        quat_eq(r.mid_correction, Quat::IDENTITY, 2e-3);
    }
}

#[test]
fn weight() {
    let (s, m, e) = setup();
    let mut job = TwoBoneIk {
        mid_axis: mid_axis(&s, &m, &e),
        target: Vec3::new(2.0, 0.0, 0.0),
        ..TwoBoneIk::default()
    };
    for (weight, reached, w) in [
        (1.0, true, 1.0),
        (1.1, true, 1.0),
        (0.0, false, 0.0),
        (-0.1, false, 0.0),
        (0.5, false, 0.5),
    ] {
        job.weight = weight;
        let r = job.run(&s, &m, &e).unwrap();
        expect_reached(&job, (&s, &m, &e), &r, reached);
        quat_eq(
            r.start_correction,
            axis(0.0, 0.0, 1.0, -FRAC_PI_2 * w),
            2e-3,
        );
        quat_eq(r.mid_correction, axis(0.0, 0.0, 1.0, FRAC_PI_2 * w), 2e-3);
    }
}

#[test]
fn pole_target_alignment() {
    let (s, m, e) = setup();
    let mut job = TwoBoneIk {
        mid_axis: mid_axis(&s, &m, &e),
        ..TwoBoneIk::default()
    };
    // Reachable, start correction undefined (many solutions).
    job.target = Vec3::new(0.0, SQRT_2, 0.0);
    let r = job.run(&s, &m, &e).unwrap();
    expect_reached(&job, (&s, &m, &e), &r, true);
    quat_eq(r.mid_correction, Quat::IDENTITY, 2e-3);
    // Reachable, defined.
    job.target = Vec3::new(0.001, SQRT_2, 0.0);
    let r = job.run(&s, &m, &e).unwrap();
    expect_reached(&job, (&s, &m, &e), &r, true);
    quat_eq(r.start_correction, axis(0.0, 0.0, 1.0, FRAC_PI_4), 2e-3);
    quat_eq(r.mid_correction, Quat::IDENTITY, 2e-3);
    // Full extent, not reached.
    job.target = Vec3::new(0.0, 3.0, 0.0);
    let r = job.run(&s, &m, &e).unwrap();
    assert!(!r.reached);
    quat_eq(r.mid_correction, axis(0.0, 0.0, 1.0, FRAC_PI_2), 2e-3);
}

#[test]
fn mid_axis_sign_and_aligned_joints() {
    let (s, m, e) = setup();
    let axis_z = mid_axis(&s, &m, &e);
    let mut job = TwoBoneIk {
        target: Vec3::new(1.0, 1.0, 0.0),
        mid_axis: axis_z,
        ..TwoBoneIk::default()
    };
    let r = job.run(&s, &m, &e).unwrap();
    expect_reached(&job, (&s, &m, &e), &r, true);
    quat_eq(r.start_correction, Quat::IDENTITY, 2e-3);
    quat_eq(r.mid_correction, Quat::IDENTITY, 2e-3);

    job.mid_axis = -axis_z;
    let r = job.run(&s, &m, &e).unwrap();
    expect_reached(&job, (&s, &m, &e), &r, true);
    quat_eq(r.start_correction, axis(0.0, 1.0, 0.0, PI), 2e-3);
    quat_eq(r.mid_correction, axis(0.0, 0.0, 1.0, PI), 2e-3);

    let aligned = Mat4::from_translation(Vec3::new(0.0, 2.0, 0.0));
    job.mid_axis = axis_z;
    let r = job.run(&s, &m, &aligned).unwrap();
    expect_reached(&job, (&s, &m, &aligned), &r, true);
    quat_eq(r.start_correction, Quat::IDENTITY, 2e-3);
    quat_eq(r.mid_correction, axis(0.0, 0.0, 1.0, -FRAC_PI_2), 2e-3);
}

#[test]
fn aligned_joints_and_target() {
    let s = Mat4::IDENTITY;
    let m = Mat4::from_translation(Vec3::X);
    let e = Mat4::from_translation(2.0 * Vec3::X);
    let mut job = TwoBoneIk {
        mid_axis: Vec3::Z,
        ..TwoBoneIk::default()
    };
    for (x, reached) in [(2.0, true), (3.0, false)] {
        job.target = Vec3::new(x, 0.0, 0.0);
        let r = job.run(&s, &m, &e).unwrap();
        expect_reached(&job, (&s, &m, &e), &r, reached);
        quat_eq(r.start_correction, Quat::IDENTITY, 2e-3);
        quat_eq(r.mid_correction, Quat::IDENTITY, 2e-3);
    }
}

#[test]
fn zero_length_start_target_and_bones() {
    let (s, m, e) = setup();
    let job = TwoBoneIk {
        target: Vec3::ZERO,
        ..TwoBoneIk::default()
    };
    let r = job.run(&s, &m, &e).unwrap();
    quat_eq(r.start_correction, Quat::IDENTITY, 2e-3);
    quat_eq(r.mid_correction, axis(0.0, 0.0, 1.0, -FRAC_PI_2), 2e-3);

    let i = Mat4::IDENTITY;
    let job = TwoBoneIk {
        target: Vec3::X,
        ..TwoBoneIk::default()
    };
    let r = job.run(&i, &i, &i).unwrap();
    expect_reached(&job, (&i, &i, &i), &r, false);
    assert!(r.start_correction.is_finite() && r.mid_correction.is_finite());
}

/// hip (0, 1, 0) -> knee (0, 0.5, 0) -> ankle (0, 0, 0): a leg hanging down, knee bending about x.
fn leg() -> (Skeleton, Chain) {
    let mut raw = RawSkeleton::default();
    raw.joints.push(
        RawJoint::new("hip")
            .with_translation(Vec3::Y)
            .with_children(vec![1]),
    );
    raw.joints.push(
        RawJoint::new("knee")
            .with_translation(-0.5 * Vec3::Y)
            .with_children(vec![2]),
    );
    raw.joints
        .push(RawJoint::new("ankle").with_translation(-0.5 * Vec3::Y));
    let (s, _) = Skeleton::from_raw(&raw).unwrap();
    let c = Chain::new(&s, 0, 2).unwrap();
    (s, c)
}

#[test]
fn skeleton_random_reachable_targets() {
    let (skeleton, chain) = leg();
    let mut rng = SplitMix64::new(7);
    let mut ws = Workspace::default();
    let mut out = [Quat::IDENTITY; 3];
    for _ in 0..2000 {
        // FK of a random pose: the hip anywhere, the knee bent by 0.05..π-0.05 about x.
        let hip = Quat::from_euler(
            glam::EulerRot::ZYX,
            rng.unit() * 6.0,
            rng.unit() * 3.0 - 1.5,
            rng.unit() * 6.0,
        );
        let knee = Quat::from_rotation_x(0.05 + rng.unit() * (PI - 0.1));
        let mut pose = skeleton.rest_pose().to_vec();
        pose[0].rotation = hip;
        pose[1].rotation = knee;
        let mut models = vec![Mat4::IDENTITY; 3];
        local_to_model(&skeleton, &pose, Mat4::IDENTITY, &mut models).unwrap();
        let target = models[2].w_axis.truncate();
        let job = TwoBoneIk {
            mid_axis: Vec3::X,
            ..TwoBoneIk::new(target)
        };
        let r = job
            .solve(
                &skeleton,
                &chain,
                skeleton.rest_pose(),
                Mat4::IDENTITY,
                &mut ws,
                &mut out,
            )
            .unwrap();
        assert!(r.reached && r.error < 1e-9, "{r:?}");
        chain.apply(&out, &mut pose).unwrap();
        local_to_model(&skeleton, &pose, Mat4::IDENTITY, &mut models).unwrap();
        assert!((models[2].w_axis.truncate() - target).length() < 1e-9);
    }
}

#[test]
fn skeleton_unreachable_and_singular() {
    let (skeleton, chain) = leg();
    let mut ws = Workspace::default();
    let mut out = [Quat::IDENTITY; 3];
    // Far away: straight toward it, not reached.
    let job = TwoBoneIk {
        mid_axis: Vec3::X,
        ..TwoBoneIk::new(Vec3::new(5.0, 1.0, 0.0))
    };
    let r = job
        .solve(
            &skeleton,
            &chain,
            skeleton.rest_pose(),
            Mat4::IDENTITY,
            &mut ws,
            &mut out,
        )
        .unwrap();
    assert!(!r.reached && (r.error - 4.0).abs() < 1e-9, "{r:?}");
    // On the straight chain's axis, at the root, beyond the tip.
    for t in [
        Vec3::new(0.0, 0.5, 0.0),
        Vec3::Y,
        Vec3::new(0.0, -3.0, 0.0),
        Vec3::new(0.0, 1.0 - 1e-12, 0.0),
    ] {
        let job = TwoBoneIk {
            mid_axis: Vec3::X,
            ..TwoBoneIk::new(t)
        };
        let r = job
            .solve(
                &skeleton,
                &chain,
                skeleton.rest_pose(),
                Mat4::IDENTITY,
                &mut ws,
                &mut out,
            )
            .unwrap();
        assert!(
            r.error.is_finite() && out.iter().all(|q| q.is_finite()),
            "{t}: {r:?}"
        );
    }
    // Wrong chain length.
    let short = Chain::new(&skeleton, 0, 1).unwrap();
    assert!(TwoBoneIk::new(Vec3::X)
        .solve(
            &skeleton,
            &short,
            skeleton.rest_pose(),
            Mat4::IDENTITY,
            &mut ws,
            &mut out
        )
        .is_err());
}
