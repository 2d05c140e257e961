//! Keyed rotation interpolation on N = 1,000,000 sample times (f64, one thread: these kernels
//! are sequential).
//!
//! `cargo bench -p marey --bench interp`; the time per iteration divided by 1e6 is the time per
//! sample. Keys: 20 rotations at uneven times, moderate turns between them; samples evenly
//! spaced over the keys (sorted: the cursor path) and the same samples shuffled (binary search).

use criterion::{Criterion, Throughput};
use marey::f64::interp::{Extrapolate, Frame, Slerp};
use marey::f64::spline::RotationSpline;
use marey::f64::squad::Squad;
use marey::f64::{Quat, Vec3};
use std::hint::black_box;

const N: usize = 1_000_000;
const KEYS: usize = 20;

fn rng(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn keys() -> (Vec<f64>, Vec<[f64; 4]>) {
    let mut next = rng(7);
    let mut t = vec![0.0];
    let mut q = vec![Quat::IDENTITY];
    for _ in 1..KEYS {
        t.push(t.last().unwrap() + 0.2 + 1.8 * next());
        let v = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 1.6;
        q.push(*q.last().unwrap() * Quat::from_scaled_axis(v));
    }
    (t, q.iter().map(|q| q.to_array()).collect())
}

fn bench(c: &mut Criterion) {
    let (t, q) = keys();
    let (lo, hi) = (t[0], t[KEYS - 1]);
    let sorted: Vec<f64> = (0..N)
        .map(|k| lo + (hi - lo) * k as f64 / (N - 1) as f64)
        .collect();
    let mut shuffled = sorted.clone();
    let mut next = rng(3);
    for i in (1..N).rev() {
        shuffled.swap(i, (next() * (i + 1) as f64) as usize);
    }
    let slerp = Slerp::new(&t, &q).unwrap();
    let spline = RotationSpline::new(&t, &q).unwrap();
    let squad = Squad::new(&t, &q).unwrap();
    let mut out4 = vec![[0.0; 4]; N];
    let mut out3 = vec![[0.0; 3]; N];
    let e = Extrapolate::Error;

    let mut g = c.benchmark_group("interp_1e6");
    g.throughput(Throughput::Elements(N as u64));
    g.sample_size(10);
    g.bench_function("slerp_sorted", |b| {
        b.iter(|| slerp.eval(black_box(&sorted), &mut out4, e).unwrap())
    });
    g.bench_function("slerp_shuffled", |b| {
        b.iter(|| slerp.eval(black_box(&shuffled), &mut out4, e).unwrap())
    });
    g.bench_function("spline_sorted", |b| {
        b.iter(|| spline.eval(black_box(&sorted), &mut out4, e).unwrap())
    });
    g.bench_function("spline_shuffled", |b| {
        b.iter(|| spline.eval(black_box(&shuffled), &mut out4, e).unwrap())
    });
    g.bench_function("spline_rate", |b| {
        b.iter(|| {
            spline
                .eval_rate(black_box(&sorted), &mut out3, Frame::Body, e)
                .unwrap()
        })
    });
    g.bench_function("spline_acceleration", |b| {
        b.iter(|| {
            spline
                .eval_acceleration(black_box(&sorted), &mut out3, Frame::Body, e)
                .unwrap()
        })
    });
    g.bench_function("squad_sorted", |b| {
        b.iter(|| squad.eval(black_box(&sorted), &mut out4, e).unwrap())
    });
    g.finish();
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
}
