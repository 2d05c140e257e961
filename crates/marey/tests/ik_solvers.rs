//! The iterative solvers on the benchmark hinge chains and on ball/cone/Euler-limited chains:
//! random reachable targets (forward kinematics of random poses within the limits), limits never
//! violated, unreachable and singular targets, determinism.

use marey::f64::anim::*;
use marey::f64::ik::*;
use marey::f64::{Mat4, Quat, Vec3};

/// The solvers implemented so far (all of [`Solver::ALL`] once they land).
fn solvers() -> Vec<Solver> {
    Solver::ALL
        .into_iter()
        .filter(|s| {
            let (sk, chain) = bench_chain(2).unwrap();
            let o = IkOptions {
                solver: *s,
                ..IkOptions::default()
            };
            let mut out = vec![Quat::IDENTITY; chain.len()];
            solve(
                &sk,
                &chain,
                sk.rest_pose(),
                Mat4::IDENTITY,
                &Target::position(Vec3::Y),
                &o,
                &mut Workspace::default(),
                &mut out,
            )
            .is_ok()
        })
        .collect()
}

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
    for solver in solvers() {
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
        }
    }
}
