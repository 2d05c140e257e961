//! Rotation batch kernels on N = 1,000,000 rotations (f64), one thread by default.
//!
//! `cargo bench -p marey --bench rotation`; the time per iteration divided by 1e6 is the time per
//! rotation (criterion also prints the throughput in elements per second). Set
//! `MAREY_BENCH_THREADS=k` to let rayon use `k` threads (default 1, the figure the README's table
//! compares with scipy).

use criterion::{Criterion, Throughput};
use marey::f64::batch::*;
use marey::f64::euler::EulerSequence;
use std::hint::black_box;

const N: usize = 1_000_000;

/// Deterministic pseudo-random unit quaternions.
fn quats(n: usize, seed: u64) -> Vec<[f64; 4]> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n)
        .map(|_| {
            let q = [next(), next(), next(), next()];
            let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            q.map(|v| v / n)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let q = quats(N, 1);
    let q2 = quats(N, 2);
    let seq = EulerSequence::parse("XYZ").unwrap();
    let mut angles = vec![[0.0; 3]; N];
    quats_to_euler(seq, &q, &mut angles, None).unwrap();
    let mut mats = vec![[0.0; 9]; N];
    quats_to_matrices(&q, &mut mats).unwrap();
    let vecs: Vec<[f64; 3]> = q2
        .iter()
        .map(|r| [r[0] * 3.0, r[1] - 1.0, r[2] + 2.0])
        .collect();
    let mut rotvecs = vec![[0.0; 3]; N];
    quats_to_rotvecs(&q, &mut rotvecs).unwrap();

    let mut out4 = vec![[0.0; 4]; N];
    let mut out3 = vec![[0.0; 3]; N];
    let mut out9 = vec![[0.0; 9]; N];
    let mut out1 = vec![0.0; N];
    let mut gimbal = vec![false; N];

    let mut g = c.benchmark_group("rotation_1e6");
    g.throughput(Throughput::Elements(N as u64));
    g.sample_size(20);
    g.bench_function("from_euler_XYZ", |b| {
        b.iter(|| quats_from_euler(seq, black_box(&angles), &mut out4).unwrap())
    });
    g.bench_function("as_euler_XYZ", |b| {
        b.iter(|| quats_to_euler(seq, black_box(&q), &mut out3, None).unwrap())
    });
    g.bench_function("as_euler_XYZ_gimbal_mask", |b| {
        b.iter(|| quats_to_euler(seq, black_box(&q), &mut out3, Some(&mut gimbal)).unwrap())
    });
    g.bench_function("from_matrix", |b| {
        b.iter(|| quats_from_matrices(black_box(&mats), &mut out4, false).unwrap())
    });
    g.bench_function("from_matrix_assume_valid", |b| {
        b.iter(|| quats_from_matrices(black_box(&mats), &mut out4, true).unwrap())
    });
    g.bench_function("as_matrix", |b| {
        b.iter(|| quats_to_matrices(black_box(&q), &mut out9).unwrap())
    });
    g.bench_function("compose", |b| {
        b.iter(|| compose_quats(black_box(&q), black_box(&q2), &mut out4).unwrap())
    });
    g.bench_function("apply", |b| {
        b.iter(|| rotate_vectors(black_box(&q), black_box(&vecs), &mut out3, false).unwrap())
    });
    g.bench_function("apply_one_rotation", |b| {
        b.iter(|| rotate_vectors(black_box(&q[..1]), black_box(&vecs), &mut out3, false).unwrap())
    });
    g.bench_function("from_rotvec", |b| {
        b.iter(|| quats_from_rotvecs(black_box(&rotvecs), &mut out4).unwrap())
    });
    g.bench_function("as_rotvec", |b| {
        b.iter(|| quats_to_rotvecs(black_box(&q), &mut out3).unwrap())
    });
    g.bench_function("magnitude", |b| {
        b.iter(|| magnitudes(black_box(&q), &mut out1).unwrap())
    });
    g.bench_function("normalize", |b| {
        b.iter(|| {
            out4.copy_from_slice(&q2);
            normalize_quats(&mut out4).unwrap()
        })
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
