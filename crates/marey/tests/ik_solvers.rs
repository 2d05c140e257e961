//! The iterative solvers on the benchmark hinge chains and on ball/cone/Euler-limited chains:
//! random reachable targets (forward kinematics of random poses within the limits), limits never
//! violated, unreachable and singular targets, determinism.

use marey::f64::anim::*;
use marey::f64::ik::*;
use marey::f64::{Mat4, Quat, Vec3};

fn run(
    skeleton: &Skeleton,
    chain: &Chain,
    target: &Target,
    options: &IkOptions,
) -> (IkResult, Vec<Quat>) {
    let mut out = vec![Quat::IDENTITY; chain.len()];
    let r = solve(
        skeleton,
        chain,
        skeleton.rest_pose(),
        Mat4::IDENTITY,
        target,
        options,
        &mut Workspace::default(),
        &mut out,
    )
    .unwrap();
    (r, out)
}

/// The tip's model matrix under `rotations`.
fn tip_model(skeleton: &Skeleton, chain: &Chain, rotations: &[Quat]) -> Mat4 {
    let mut pose = skeleton.rest_pose().to_vec();
    chain.apply(rotations, &mut pose).unwrap();
    let mut models = vec![Mat4::IDENTITY; skeleton.num_joints()];
    local_to_model(skeleton, &pose, Mat4::IDENTITY, &mut models).unwrap();
    models[chain.tip()]
}

#[test]
fn bench_chains_reach_every_target_within_limits() {
    for solver in Solver::ALL {
        for n in [3, 7, 20] {
            let (skeleton, chain) = bench_chain(n).unwrap();
            let options = IkOptions {
                solver,
                ..IkOptions::default()
            };
            let targets = bench_targets(n, 100, 1).unwrap();
            let mut reached = 0;
            let mut worst: f64 = 0.0;
            for t in &targets {
                let (r, out) = run(&skeleton, &chain, &Target::position(*t), &options);
                assert!(
                    chain.violation(&out).unwrap() < 1e-9,
                    "{solver:?} n={n}: outside the limits"
                );
                let tip = tip_model(&skeleton, &chain, &out).w_axis.truncate();
                assert!(
                    ((tip - *t).length() - r.error).abs() < 1e-9,
                    "error reported wrongly"
                );
                assert_eq!(r.reached, r.error <= 1e-4 * n as f64);
                reached += usize::from(r.reached);
                worst = worst.max(r.error / n as f64);
            }
            println!(
                "{:20} n={n:2}: {reached}/100 reached, worst error {worst:.1e} of the length",
                solver.name()
            );
            // The README's claim: every solver but the first-order Jacobian transpose reaches
            // every reachable target (the transpose misses about 13 % on the 3-link chain).
            let floor = if solver == Solver::JacobianTranspose {
                75
            } else {
                100
            };
            assert!(reached >= floor, "{solver:?} n={n}: {reached}/100 reached");
        }
    }
}

/// A chain of 6 joints, unit links along +y, with every kind of limit:
///
/// ```text
///   j0 (cone)  j1 (hinge x)  j2 (Euler ZXY box)  j3 (hinge z)  j4 (free)  j5 tip
///   o----------o-------------o-------------------o-------------o----------o
/// ```
fn mixed() -> (Skeleton, Chain) {
    let mut raw = RawSkeleton::default();
    for i in 0..6 {
        let j = RawJoint::new(format!("j{i}")).with_translation(if i > 0 {
            Vec3::Y
        } else {
            Vec3::ZERO
        });
        raw.joints.push(if i < 5 {
            j.with_children(vec![i + 1])
        } else {
            j
        });
    }
    let (s, _) = Skeleton::from_raw(&raw).unwrap();
    let limits = [
        JointLimit::SwingTwist {
            axis: Vec3::Y,
            swing: 1.0,
            twist_min: -0.5,
            twist_max: 0.7,
        },
        JointLimit::hinge(Vec3::X, -0.3, 2.0),
        JointLimit::Euler {
            sequence: marey::f64::euler::EulerSequence::parse("ZXY").unwrap(),
            min: [-0.8, -0.4, -1.0],
            max: [0.6, 0.9, 1.0],
        },
        JointLimit::hinge(Vec3::Z, -1.5, 1.5),
        JointLimit::Free,
        JointLimit::Free,
    ];
    let c = Chain::new(&s, 0, 5).unwrap().with_limits(&limits).unwrap();
    (s, c)
}

/// FK of random rotations within the limits: reachable position and orientation targets.
fn random_targets(s: &Skeleton, c: &Chain, seed: u64, count: usize) -> Vec<(Vec3, Quat)> {
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            let r: Vec<Quat> = c
                .limits()
                .iter()
                .zip(c.references())
                .map(|(l, r)| *r * l.sample([rng.unit(), rng.unit(), rng.unit()]))
                .collect();
            let m = tip_model(s, c, &r);
            (m.w_axis.truncate(), Quat::from_mat4(&m).normalize())
        })
        .collect()
}

#[test]
fn every_limit_kind_holds_for_every_solver() {
    let (s, c) = mixed();
    let goals = random_targets(&s, &c, 5, 60);
    let mut rng = SplitMix64::new(9);
    for solver in Solver::ALL {
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        let mut reached = 0;
        for (p, _) in &goals {
            let (r, out) = run(&s, &c, &Target::position(*p), &options);
            assert!(
                c.violation(&out).unwrap() < 1e-9,
                "{solver:?}: outside the limits"
            );
            reached += usize::from(r.reached);
        }
        // Arbitrary (often unreachable) targets: still within limits, finite, not reached.
        for _ in 0..30 {
            let t = Vec3::new(rng.unit(), rng.unit(), rng.unit()) * 16.0 - Vec3::splat(8.0);
            let (r, out) = run(&s, &c, &Target::position(t), &options);
            assert!(out.iter().all(|q| q.is_finite()) && r.error.is_finite());
            assert!(
                c.violation(&out).unwrap() < 1e-9,
                "{solver:?}: outside the limits"
            );
            if t.length() > 5.0 + 1e-9 {
                assert!(!r.reached);
            }
        }
        println!("{:20} mixed limits: {reached}/60 reached", solver.name());
        if solver.is_jacobian() && solver != Solver::JacobianTranspose {
            assert!(reached >= 57, "{solver:?}: {reached}/60");
        }
    }
}

#[test]
fn orientation_and_pose_targets() {
    let (s, c) = mixed();
    let goals = random_targets(&s, &c, 21, 40);
    for solver in [Solver::Dls, Solver::PseudoInverse, Solver::Sdls] {
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        let (mut both, mut rot_only) = (0, 0);
        for (p, q) in &goals {
            let (r, out) = run(&s, &c, &Target::pose(*p, *q), &options);
            assert!(c.violation(&out).unwrap() < 1e-9);
            let m = tip_model(&s, &c, &out);
            let got = Quat::from_mat4(&m).normalize();
            assert!((angle_between(got, *q) - r.rotation_error).abs() < 1e-6);
            both += usize::from(r.reached);
            let (r, _) = run(&s, &c, &Target::rotation(*q), &options);
            rot_only += usize::from(r.reached && r.error == 0.0);
        }
        println!(
            "{}: position+rotation {both}/40, rotation only {rot_only}/40",
            solver.name()
        );
        assert!(
            both >= 36 && rot_only >= 38,
            "{solver:?}: {both} {rot_only}"
        );
    }
    // CCD and FABRIK meet rotation-only targets with the tip joint (free here).
    for solver in [Solver::Ccd, Solver::Fabrik] {
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        for (_, q) in goals.iter().take(10) {
            let (r, out) = run(&s, &c, &Target::rotation(*q), &options);
            assert!(r.reached, "{solver:?} {r:?}");
            assert!(c.violation(&out).unwrap() < 1e-9);
        }
    }
}

#[test]
fn singular_configurations_give_finite_results() {
    let (s, c) = bench_chain(4).unwrap();
    let free = c.clone().with_limits(&[JointLimit::Free]).unwrap();
    // The straight rest chain is along +y from the origin to (0, 4, 0).
    let targets = [
        Vec3::new(0.0, 4.0, 0.0),   // where the tip already is
        Vec3::new(0.0, 6.0, 0.0),   // on the axis, beyond reach
        Vec3::new(0.0, 2.0, 0.0),   // on the axis, inside
        Vec3::new(0.0, -3.0, 0.0),  // on the axis, behind the root
        Vec3::ZERO,                 // at the root
        Vec3::new(1e-12, 4.0, 0.0), // next to the tip
    ];
    for chain in [&c, &free] {
        for solver in Solver::ALL {
            let options = IkOptions {
                solver,
                ..IkOptions::default()
            };
            for t in targets {
                let (r, out) = run(&s, chain, &Target::position(t), &options);
                assert!(out.iter().all(|q| q.is_finite()), "{solver:?} {t}");
                assert!(r.error.is_finite() && r.rotation_error.is_finite());
                assert!(chain.violation(&out).unwrap() < 1e-9);
                if t.y > 4.0 + 1e-9 || t.y < -4.0 {
                    assert!(!r.reached);
                }
            }
        }
    }
    // Zero-length bones: the tip sits on its parent.
    let mut raw = RawSkeleton::default();
    raw.joints.push(RawJoint::new("a").with_children(vec![1]));
    raw.joints.push(RawJoint::new("b").with_children(vec![2]));
    raw.joints.push(
        RawJoint::new("c")
            .with_translation(Vec3::Y)
            .with_children(vec![3]),
    );
    raw.joints.push(RawJoint::new("d"));
    let (z, _) = Skeleton::from_raw(&raw).unwrap();
    let zc = Chain::new(&z, 0, 3).unwrap();
    for solver in Solver::ALL {
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        for t in [
            Vec3::X,
            Vec3::ZERO,
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::splat(5.0),
        ] {
            let (r, out) = run(&z, &zc, &Target::position(t), &options);
            assert!(
                out.iter().all(|q| q.is_finite()) && r.error.is_finite(),
                "{solver:?} {t}"
            );
        }
    }
    // A chain of a single joint and a tip at its origin: nothing can move the tip.
    let one = Chain::new(&z, 0, 1).unwrap();
    for solver in Solver::ALL {
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        let (r, out) = run(&z, &one, &Target::position(Vec3::X), &options);
        assert!(!r.reached && out.iter().all(|q| q.is_finite()));
    }
}

#[test]
fn deterministic() {
    let (s, c) = mixed();
    let goals = random_targets(&s, &c, 77, 10);
    for solver in Solver::ALL {
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        let mut ws = Workspace::default();
        for (p, q) in &goals {
            let target = Target::pose(*p, *q).with_weights(1.0, 0.3);
            let mut a = vec![Quat::IDENTITY; c.len()];
            let mut b = vec![Quat::IDENTITY; c.len()];
            let ra = solve(
                &s,
                &c,
                s.rest_pose(),
                Mat4::IDENTITY,
                &target,
                &options,
                &mut ws,
                &mut a,
            )
            .unwrap();
            // A fresh workspace and a reused one give the same bits.
            let rb = solve(
                &s,
                &c,
                s.rest_pose(),
                Mat4::IDENTITY,
                &target,
                &options,
                &mut Workspace::default(),
                &mut b,
            )
            .unwrap();
            assert_eq!(ra, rb);
            assert_eq!(a, b);
        }
    }
}

#[test]
fn weight_blends_with_the_input_pose() {
    let (s, c) = bench_chain(3).unwrap();
    let target = Target::position(bench_targets(3, 1, 4).unwrap()[0]);
    let full = run(&s, &c, &target, &IkOptions::default()).1;
    let none = run(
        &s,
        &c,
        &target,
        &IkOptions {
            weight: 0.0,
            ..IkOptions::default()
        },
    )
    .1;
    assert!(none
        .iter()
        .all(|q| angle_between(*q, Quat::IDENTITY) < 1e-12));
    let (r, half) = run(
        &s,
        &c,
        &target,
        &IkOptions {
            weight: 0.5,
            ..IkOptions::default()
        },
    );
    assert!(!r.reached);
    for (h, f) in half.iter().zip(&full) {
        assert!(
            (angle_between(*h, Quat::IDENTITY) - 0.5 * angle_between(*f, Quat::IDENTITY)).abs()
                < 1e-9
        );
    }
}

#[test]
fn invalid_inputs() {
    let (s, c) = bench_chain(3).unwrap();
    let o = IkOptions::default();
    let t = Target::position(Vec3::X);
    let mut ws = Workspace::default();
    let mut out = vec![Quat::IDENTITY; c.len()];
    let pose = s.rest_pose().to_vec();
    {
        // Tip not below root.
        assert!(matches!(
            Chain::new(&s, 2, 1),
            Err(marey::Error::InvalidArgument { what: "tip", .. })
        ));
    }
    {
        // Joint out of range.
        assert!(matches!(
            Chain::new(&s, 0, 99),
            Err(marey::Error::InvalidArgument { what: "tip", .. })
        ));
        assert!(matches!(
            Chain::new(&s, 99, 0),
            Err(marey::Error::InvalidArgument { what: "root", .. })
        ));
    }
    {
        // Limits: wrong count, zero axis, inverted or out-of-range ranges, NaN.
        assert!(matches!(
            c.clone().with_limits(&[JointLimit::Free; 2]),
            Err(marey::Error::Length { what: "limits", .. })
        ));
        assert!(matches!(
            c.clone()
                .with_limit(0, JointLimit::hinge(Vec3::ZERO, 0.0, 1.0)),
            Err(marey::Error::Degenerate { what: "axis", .. })
        ));
        assert!(c
            .clone()
            .with_limit(0, JointLimit::hinge(Vec3::X, 1.0, 0.0))
            .is_err());
        assert!(c
            .clone()
            .with_limit(0, JointLimit::hinge(Vec3::X, -4.0, 0.0))
            .is_err());
        assert!(matches!(
            c.clone()
                .with_limit(0, JointLimit::hinge(Vec3::X, f64::NAN, 0.0)),
            Err(marey::Error::NonFinite { .. })
        ));
        assert!(c
            .clone()
            .with_limit(
                0,
                JointLimit::SwingTwist {
                    axis: Vec3::Y,
                    swing: -0.1,
                    twist_min: 0.0,
                    twist_max: 0.0
                }
            )
            .is_err());
        let seq = marey::f64::euler::EulerSequence::parse("XYZ").unwrap();
        assert!(c
            .clone()
            .with_limit(
                0,
                JointLimit::Euler {
                    sequence: seq,
                    min: [0.0, -2.0, 0.0],
                    max: [0.0, 0.0, 0.0]
                }
            )
            .is_err());
        assert!(matches!(
            c.clone().with_limit(9, JointLimit::Free),
            Err(marey::Error::InvalidArgument { what: "index", .. })
        ));
        assert!(matches!(
            c.clone().with_references(&[Quat::IDENTITY]),
            Err(marey::Error::Length { .. })
        ));
    }
    {
        // Wrong output and pose lengths.
        let mut short = vec![Quat::IDENTITY; 2];
        assert!(matches!(
            solve(&s, &c, &pose, Mat4::IDENTITY, &t, &o, &mut ws, &mut short),
            Err(marey::Error::Length { what: "out", .. })
        ));
        assert!(matches!(
            solve(
                &s,
                &c,
                &pose[..2],
                Mat4::IDENTITY,
                &t,
                &o,
                &mut ws,
                &mut out
            ),
            Err(marey::Error::Length { what: "pose", .. })
        ));
    }
    {
        // Non-finite target, offset, weights; zero rotation target; negative weights.
        for bad in [
            Target::position(Vec3::new(f64::NAN, 0.0, 0.0)),
            Target::position(Vec3::X).with_offset(Vec3::splat(f64::INFINITY)),
            Target::rotation(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)),
            Target::rotation(Quat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0)),
            Target::position(Vec3::X).with_weights(-1.0, 1.0),
            Target::position(Vec3::X).with_weights(1.0, f64::NAN),
        ] {
            assert!(
                solve(&s, &c, &pose, Mat4::IDENTITY, &bad, &o, &mut ws, &mut out).is_err(),
                "{bad:?}"
            );
        }
    }
    {
        // Non-finite pose and root.
        let mut p = pose.clone();
        p[1].rotation.x = f64::NAN;
        assert!(matches!(
            solve(&s, &c, &p, Mat4::IDENTITY, &t, &o, &mut ws, &mut out),
            Err(marey::Error::NonFinite {
                what: "pose",
                index: 1,
                ..
            })
        ));
        let mut p = pose.clone();
        p[1].rotation = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
        assert!(matches!(
            solve(&s, &c, &p, Mat4::IDENTITY, &t, &o, &mut ws, &mut out),
            Err(marey::Error::Degenerate { .. })
        ));
        let mut root = Mat4::IDENTITY;
        root.w_axis.x = f64::INFINITY;
        assert!(solve(&s, &c, &pose, root, &t, &o, &mut ws, &mut out).is_err());
    }
    {
        // Options.
        for bad in [
            IkOptions {
                tolerance: 0.0,
                ..o
            },
            IkOptions {
                tolerance: f64::NAN,
                ..o
            },
            IkOptions {
                rotation_tolerance: -1.0,
                ..o
            },
            IkOptions { damping: -1.0, ..o },
            IkOptions { weight: 1.5, ..o },
            IkOptions { weight: -0.1, ..o },
        ] {
            assert!(
                solve(&s, &c, &pose, Mat4::IDENTITY, &t, &bad, &mut ws, &mut out).is_err(),
                "{bad:?}"
            );
        }
    }
    {
        // A chain of another skeleton.
        let (s7, c7) = bench_chain(7).unwrap();
        let _ = s7;
        let mut out7 = vec![Quat::IDENTITY; c7.len()];
        assert!(solve(&s, &c7, &pose, Mat4::IDENTITY, &t, &o, &mut ws, &mut out7).is_err());
    }
    {
        // Solver names.
        for solver in Solver::ALL {
            assert_eq!(Solver::parse(solver.name()).unwrap(), solver);
        }
        assert!(matches!(
            Solver::parse("newton"),
            Err(marey::Error::InvalidArgument { what: "solver", .. })
        ));
    }
}
