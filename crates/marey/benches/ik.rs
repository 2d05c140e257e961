//! Inverse kinematics benchmarks, f32, one thread: time per solve of every iterative solver on
//! the benchmark hinge chains of 3, 7 and 20 unit links (`marey::f32::ik::bench_chain`, defined
//! in its doc comment) over 1000 reachable targets each (`bench_targets(n, 1000, 2024)`: forward
//! kinematics of random hinge angles within the limits), cycling through the targets, every solve
//! starting from the rest pose with the default options (tolerance 1e-4 of the chain's length);
//! and the analytic two-bone job per solve. Before timing, each case solves all its targets once
//! and prints its success rate and worst error.
//!
//! Times are **on-CPU time of the benchmark thread** (Linux `CLOCK_THREAD_CPUTIME_ID`, wall time
//! elsewhere), so that a loaded machine's waiting does not count; `MAREY_BENCH_WALL=1` uses wall
//! time.
//!
//! `cargo bench -p marey --bench ik`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use marey::f32::ik::*;
use marey::f32::{Mat4, Quat, Vec3};
use std::hint::black_box;

#[path = "common/timing.rs"]
mod timing;
use timing::timed;

const TARGETS: usize = 1000;
const SEED: u64 = 2024;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("ik");
    for n in [3usize, 7, 20] {
        let (skeleton, chain) = bench_chain(n).unwrap();
        let targets = bench_targets(n, TARGETS, SEED).unwrap();
        for solver in Solver::ALL {
            let options = IkOptions {
                solver,
                ..IkOptions::default()
            };
            let mut ws = Workspace::default();
            let mut out = vec![Quat::IDENTITY; chain.len()];
            let solve_one = |t: Vec3, ws: &mut Workspace, out: &mut [Quat]| {
                solve(
                    &skeleton,
                    &chain,
                    skeleton.rest_pose(),
                    Mat4::IDENTITY,
                    &Target::position(t),
                    &options,
                    ws,
                    out,
                )
                .unwrap()
            };
            let (mut reached, mut worst, mut iterations) = (0, 0.0f32, 0);
            for &t in &targets {
                let r = solve_one(t, &mut ws, &mut out);
                assert!(chain.violation(&out).unwrap() < 1e-4);
                reached += usize::from(r.reached);
                worst = worst.max(r.error / n as f32);
                iterations += r.iterations;
            }
            println!(
                "ik {:20} {n:2} links: {:5.1}% reached, worst error {worst:.1e} of the length, \
                 {:.1} iterations per solve",
                solver.name(),
                100.0 * reached as f64 / TARGETS as f64,
                iterations as f64 / TARGETS as f64
            );
            let mut k = 0;
            group.bench_function(BenchmarkId::new(solver.name(), n), |b| {
                b.iter_custom(|iters| {
                    timed(iters, || {
                        k = (k + 1) % TARGETS;
                        black_box(solve_one(black_box(targets[k]), &mut ws, &mut out));
                    })
                })
            });
        }
    }

    // The analytic two-bone job on ozz's test set-up (start at the origin, mid at (0, 1, 0)
    // rotated 90° about z, end at (1, 1, 0)), targets within reach.
    let start = Mat4::IDENTITY;
    let mid = Mat4::from_rotation_translation(
        Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
        Vec3::Y,
    );
    let end = Mat4::from_translation(Vec3::new(1.0, 1.0, 0.0));
    let mut rng = SplitMix64::new(SEED);
    let targets: Vec<Vec3> = (0..TARGETS)
        .map(|_| {
            let d = Vec3::new(rng.unit(), rng.unit(), rng.unit()) * 2.0 - Vec3::ONE;
            d.normalize_or_zero() * (0.1 + 1.8 * rng.unit())
        })
        .collect();
    let job = TwoBoneIk {
        mid_axis: Vec3::Z,
        ..TwoBoneIk::default()
    };
    let reached = targets
        .iter()
        .filter(|&&t| {
            TwoBoneIk { target: t, ..job }
                .run(&start, &mid, &end)
                .unwrap()
                .reached
        })
        .count();
    println!("ik two-bone: {reached}/{TARGETS} reached");
    let mut k = 0;
    group.bench_function("two-bone", |b| {
        b.iter_custom(|iters| {
            timed(iters, || {
                k = (k + 1) % TARGETS;
                let j = TwoBoneIk {
                    target: black_box(targets[k]),
                    ..job
                };
                black_box(j.run(black_box(&start), &mid, &end).unwrap());
            })
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
