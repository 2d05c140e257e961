//! Curve evaluation on N = 1,000,000 times (f64, 3-vectors), one thread by default.
//!
//! `cargo bench -p marey --bench curve`; the time per iteration divided by 1e6 is the time per
//! sample. Each kind is measured on sorted times (playback: the cursor makes the segment lookup
//! O(1)) and, for Hermite, on shuffled times (binary search). Set `MAREY_BENCH_THREADS=k` to let
//! rayon use `k` threads (default 1).

use criterion::{Criterion, Throughput};
use marey::f64::curve::*;
use marey::f64::Vec3;
use std::hint::black_box;

const N: usize = 1_000_000;
const K: usize = 64;

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn bench(c: &mut Criterion) {
    let mut r = lcg(1);
    let mut t = 0.0;
    let times: Vec<f64> = (0..K)
        .map(|_| {
            t += 0.2 + r();
            t
        })
        .collect();
    let values: Vec<Vec3> = (0..K)
        .map(|_| Vec3::new(r(), r(), r()) * 4.0 - 2.0)
        .collect();
    let (a, b) = (times[0], times[K - 1]);
    let sorted: Vec<f64> = (0..N).map(|i| a + (b - a) * i as f64 / N as f64).collect();
    let shuffled: Vec<f64> = (0..N).map(|_| a + (b - a) * r()).collect();
    let mut out = vec![0.0; 3 * N];

    let linear = LinearCurve::new(&times, &values).unwrap();
    let natural = HermiteCurve::natural(&times, &values).unwrap();
    let centripetal =
        HermiteCurve::catmull_rom(&times, &values, CatmullRomKind::Centripetal).unwrap();
    let keys: Vec<BezierKey<Vec3>> = times
        .iter()
        .zip(&values)
        .map(|(&t, &v)| BezierKey::new(t, v))
        .collect();
    let bezier = BezierCurve::new(&keys).unwrap();
    let wrapped = natural
        .clone()
        .with_extrapolation(Extrapolate::RepeatOffset, Extrapolate::RepeatOffset);
    let outside: Vec<f64> = sorted.iter().map(|&x| x + 3.0 * (b - a)).collect();

    let mut g = c.benchmark_group("curve_1M");
    g.throughput(Throughput::Elements(N as u64));
    g.sample_size(10);
    g.bench_function("linear value, sorted", |bn| {
        bn.iter(|| evaluate_into(&linear, black_box(&sorted), 0, &mut out).unwrap())
    });
    g.bench_function("natural value, sorted", |bn| {
        bn.iter(|| evaluate_into(&natural, black_box(&sorted), 0, &mut out).unwrap())
    });
    g.bench_function("natural value, shuffled", |bn| {
        bn.iter(|| evaluate_into(&natural, black_box(&shuffled), 0, &mut out).unwrap())
    });
    g.bench_function("natural acceleration, sorted", |bn| {
        bn.iter(|| evaluate_into(&natural, black_box(&sorted), 2, &mut out).unwrap())
    });
    g.bench_function("centripetal value, sorted", |bn| {
        bn.iter(|| evaluate_into(&centripetal, black_box(&sorted), 0, &mut out).unwrap())
    });
    g.bench_function("bezier value, sorted", |bn| {
        bn.iter(|| evaluate_into(&bezier, black_box(&sorted), 0, &mut out).unwrap())
    });
    g.bench_function("natural repeat_offset, outside", |bn| {
        bn.iter(|| evaluate_into(&wrapped, black_box(&outside), 0, &mut out).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("arc_length");
    g.sample_size(10);
    g.bench_function("table K=64, tol 1e-9", |bn| {
        bn.iter(|| ArcLength::new(black_box(&centripetal), &times, 1e-9).unwrap())
    });
    g.finish();
}

fn main() {
    let threads = std::env::var("MAREY_BENCH_THREADS").unwrap_or_else(|_| "1".into());
    // Read by rayon when its global pool starts, which is after this line.
    std::env::set_var("RAYON_NUM_THREADS", threads);
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
}
