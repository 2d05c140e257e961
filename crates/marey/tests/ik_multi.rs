//! Several effectors on one tree.
//!
//! ```text
//!              l_hand (-2, 2, 0)      r_hand (2, 2, 0)
//!                  |                     |
//!              l_elbow (-1, 2, 0)    r_elbow (1, 2, 0)
//!                   \                   /
//!                    +--- chest (0, 2, 0)
//!                            |
//!                          spine (0, 1, 0)
//!                            |
//!                          hips (0, 0, 0)
//! ```
//! Both arm chains start at the hips, so the spine is shared.

use marey::f64::anim::*;
use marey::f64::ik::*;
use marey::f64::{Mat4, Quat, Vec3};

fn tree() -> Skeleton {
    let mut raw = RawSkeleton::default();
    raw.joints
        .push(RawJoint::new("hips").with_children(vec![1]));
    raw.joints.push(
        RawJoint::new("spine")
            .with_translation(Vec3::Y)
            .with_children(vec![2]),
    );
    raw.joints.push(
        RawJoint::new("chest")
            .with_translation(Vec3::Y)
            .with_children(vec![3, 5]),
    );
    raw.joints.push(
        RawJoint::new("l_elbow")
            .with_translation(-Vec3::X)
            .with_children(vec![4]),
    );
    raw.joints
        .push(RawJoint::new("l_hand").with_translation(-Vec3::X));
    raw.joints.push(
        RawJoint::new("r_elbow")
            .with_translation(Vec3::X)
            .with_children(vec![6]),
    );
    raw.joints
        .push(RawJoint::new("r_hand").with_translation(Vec3::X));
    Skeleton::from_raw(&raw).unwrap().0
}

fn cone() -> JointLimit {
    JointLimit::SwingTwist {
        axis: Vec3::Y,
        swing: 0.6,
        twist_min: -0.5,
        twist_max: 0.5,
    }
}

fn chains(s: &Skeleton) -> (Chain, Chain) {
    let limits = |n: usize| -> Vec<JointLimit> {
        (0..n)
            .map(|i| if i < 3 { cone() } else { JointLimit::Free })
            .collect()
    };
    let l = Chain::new(s, 0, 4).unwrap();
    let r = Chain::new(s, 0, 6).unwrap();
    let (nl, nr) = (l.len(), r.len());
    (
        l.with_limits(&limits(nl)).unwrap(),
        r.with_limits(&limits(nr)).unwrap(),
    )
}

fn positions(s: &Skeleton, pose: &[Transform]) -> Vec<Vec3> {
    let mut m = vec![Mat4::IDENTITY; s.num_joints()];
    local_to_model(s, pose, Mat4::IDENTITY, &mut m).unwrap();
    m.iter().map(|m| m.w_axis.truncate()).collect()
}

#[test]
fn jacobian_solvers_reach_two_hands_jointly() {
    let s = tree();
    let (l, r) = chains(&s);
    let mut rng = SplitMix64::new(11);
    for solver in [Solver::Dls, Solver::PseudoInverse, Solver::Sdls] {
        let mut reached = 0;
        for _ in 0..50 {
            // A random pose within the limits gives jointly reachable targets.
            let mut pose = s.rest_pose().to_vec();
            for (j, t) in pose.iter_mut().enumerate() {
                let limit = if j < 3 { cone() } else { JointLimit::Free };
                t.rotation = limit.sample([rng.unit(), rng.unit(), rng.unit()]);
            }
            let p = positions(&s, &pose);
            let effectors = [
                Effector {
                    chain: &l,
                    target: Target::position(p[4]),
                    weight: 1.0,
                },
                Effector {
                    chain: &r,
                    target: Target::position(p[6]),
                    weight: 1.0,
                },
            ];
            let mut out = s.rest_pose().to_vec();
            let mut results = [IkResult::default(); 2];
            let options = IkOptions {
                solver,
                ..IkOptions::default()
            };
            let all = solve_multi(
                &s,
                &effectors,
                s.rest_pose(),
                Mat4::IDENTITY,
                &options,
                &mut Workspace::default(),
                &mut out,
                &mut results,
            )
            .unwrap();
            let q = positions(&s, &out);
            assert!(((q[4] - p[4]).length() - results[0].error).abs() < 1e-9);
            assert!(((q[6] - p[6]).length() - results[1].error).abs() < 1e-9);
            assert_eq!(all.reached, results[0].reached && results[1].reached);
            let mut lr = vec![Quat::IDENTITY; l.len()];
            l.rotations(&out, &mut lr).unwrap();
            assert!(l.violation(&lr).unwrap() < 1e-9);
            reached += usize::from(all.reached);
        }
        println!("{}: {reached}/50 pairs reached jointly", solver.name());
        assert!(reached >= 48, "{solver:?}: {reached}/50");
    }
}

#[test]
fn weights_decide_between_conflicting_targets() {
    let s = tree();
    let (l, r) = chains(&s);
    // Both hands pulled far to the same side: cannot both be met.
    let (tl, tr) = (Vec3::new(3.0, 1.0, 0.0), Vec3::new(3.0, 3.5, 0.0));
    let mut errors = vec![];
    for (wl, wr) in [(1.0, 10.0), (10.0, 1.0)] {
        let effectors = [
            Effector {
                chain: &l,
                target: Target::position(tl),
                weight: wl,
            },
            Effector {
                chain: &r,
                target: Target::position(tr),
                weight: wr,
            },
        ];
        let mut out = s.rest_pose().to_vec();
        let mut results = [IkResult::default(); 2];
        let options = IkOptions {
            solver: Solver::Dls,
            ..IkOptions::default()
        };
        solve_multi(
            &s,
            &effectors,
            s.rest_pose(),
            Mat4::IDENTITY,
            &options,
            &mut Workspace::default(),
            &mut out,
            &mut results,
        )
        .unwrap();
        assert!(out.iter().all(|t| t.is_finite()));
        errors.push((results[0].error, results[1].error));
    }
    // The heavier effector ends closer in each case.
    assert!(
        errors[0].1 < errors[1].1 && errors[1].0 < errors[0].0,
        "{errors:?}"
    );
}

#[test]
fn sequential_solvers_solve_the_chains_in_order() {
    let s = tree();
    let (l, r) = chains(&s);
    let p = [Vec3::new(-1.5, 2.5, 0.5), Vec3::new(1.2, 2.2, -0.6)];
    for solver in [Solver::Ccd, Solver::Fabrik] {
        let effectors = [
            Effector {
                chain: &l,
                target: Target::position(p[0]),
                weight: 1.0,
            },
            Effector {
                chain: &r,
                target: Target::position(p[1]),
                weight: 1.0,
            },
        ];
        let mut out = s.rest_pose().to_vec();
        let mut results = [IkResult::default(); 2];
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        solve_multi(
            &s,
            &effectors,
            s.rest_pose(),
            Mat4::IDENTITY,
            &options,
            &mut Workspace::default(),
            &mut out,
            &mut results,
        )
        .unwrap();
        // The last chain solved is reached; the first may have been moved by the shared spine.
        assert!(results[1].reached, "{solver:?} {results:?}");
        let q = positions(&s, &out);
        assert!(((q[6] - p[1]).length() - results[1].error).abs() < 1e-9);
    }
}

#[test]
fn invalid_effector_sets() {
    let s = tree();
    let (l, _) = chains(&s);
    let elbow = Chain::new(&s, 3, 4).unwrap();
    let options = IkOptions::default();
    let mut out = s.rest_pose().to_vec();
    // The rest pose, no root, a fresh workspace.
    let multi = |effectors: &[Effector<'_>],
                 options: &IkOptions,
                 out: &mut [Transform],
                 results: &mut [IkResult]| {
        solve_multi(
            &s,
            effectors,
            s.rest_pose(),
            Mat4::IDENTITY,
            options,
            &mut Workspace::default(),
            out,
            results,
        )
    };
    let at = |chain, target: Vec3, weight| Effector {
        chain,
        target: Target::position(target),
        weight,
    };
    {
        // No effectors.
        let mut results: [IkResult; 0] = [];
        assert!(multi(&[], &options, &mut out, &mut results).is_err());
    }
    {
        // Different roots under a Jacobian solver.
        let effectors = [at(&l, Vec3::X, 1.0), at(&elbow, Vec3::X, 1.0)];
        let mut results = [IkResult::default(); 2];
        let e = multi(&effectors, &options, &mut out, &mut results);
        assert!(
            matches!(
                e,
                Err(marey::Error::InvalidArgument {
                    what: "effectors",
                    ..
                })
            ),
            "{e:?}"
        );
    }
    {
        // Wrong results length.
        let effectors = [at(&l, Vec3::X, 1.0)];
        let mut results = [IkResult::default(); 2];
        assert!(matches!(
            multi(&effectors, &options, &mut out, &mut results),
            Err(marey::Error::Length {
                what: "results",
                ..
            })
        ));
    }
    // Weights that are not numbers >= 0, with every solver (CCD and FABRIK too, which could
    // have skipped them): a typed error, and `out` untouched.
    for solver in Solver::ALL {
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        for weight in [-1.0, f64::NAN, f64::INFINITY] {
            let effectors = [at(&l, Vec3::X, 1.0), at(&l, Vec3::Y, weight)];
            let mut results = [IkResult::default(); 2];
            let three = Transform::from_trs(Vec3::ZERO, Quat::IDENTITY, Vec3::splat(3.0));
            let mut out = vec![three; s.num_joints()];
            let e = multi(&effectors, &options, &mut out, &mut results);
            match e {
                Err(marey::Error::InvalidArgument {
                    what: "weight",
                    message,
                }) => {
                    assert!(message.contains("effector 1"), "{message}")
                }
                Err(marey::Error::NonFinite { what: "weight", .. }) => assert!(!weight.is_finite()),
                other => panic!("{solver:?}, weight {weight}: {other:?}"),
            }
            assert!(
                out.iter().all(|t| t.scale == Vec3::splat(3.0)),
                "{solver:?}"
            );
        }
    }
}
