//! Skinning benchmarks: positions + normals, 4 influences per vertex, f32, per vertex, by
//! [`Method`]: a synthetic mesh sized like Fox (1728 vertices, 24 joints) and a
//! 1,000,000-vertex mesh (throughput in bytes, counting 72 bytes moved per vertex: position,
//! normal, 4 `u16` joints and 4 `f32` weights read, position and normal written). `stream` is
//! the memory-bound floor on the same data: it reads and writes the same bytes with one
//! multiply-add per vertex.
//!
//! One thread: [`SkinnedMesh::skin`], timed as the thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`;
//! `MAREY_BENCH_WALL=1` for wall time). Two threads: [`skin_frames`] over 8 frames (2 for the
//! large mesh) on a 2-thread rayon pool, per vertex and frame, timed as the **process's** CPU
//! time (both threads together, `CLOCK_PROCESS_CPUTIME_ID`) so that a loaded machine's waiting
//! does not count: the wall time on an idle machine is about half of it; `MAREY_BENCH_WALL=1`
//! measures wall time instead.
//!
//! `cor` on the large mesh uses given centres (halfway to the origin) instead of precomputed
//! ones: its random weights would make the precomputation slow, and the per-vertex cost does not
//! depend on the centres. The precomputation's time on the Fox-sized mesh is printed.
//!
//! `cargo bench -p marey --bench skin`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use marey::f32::deform::*;
use marey::f32::{Mat4, Quat, Vec3};
use std::hint::black_box;
use std::time::{Duration, Instant};

#[path = "common/timing.rs"]
mod timing;
use timing::timed;

/// A small deterministic generator (xorshift).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// `vertices` on a grid of triangles, 4 distinct joints each out of `joints` with decreasing
/// weights; neighbouring vertices share joints, as painted weights do.
fn mesh(vertices: usize, joints: usize) -> SkinnedMesh {
    let mut r = Rng(0x9e37_79b9_7f4a_7c15);
    let cols = (vertices as f32).sqrt() as usize;
    let mut raw = RawMesh {
        influences_per_vertex: 4,
        ..RawMesh::default()
    };
    for v in 0..vertices {
        let (x, y) = ((v % cols) as f32, (v / cols) as f32);
        raw.positions.push(Vec3::new(x * 0.01, y * 0.01, r.next()));
        raw.normals
            .push(Vec3::new(r.next() - 0.5, r.next() - 0.5, 1.0).normalize());
        let base = (v * joints / vertices) as u32;
        for k in 0..4u32 {
            raw.joints.push((base + k * 3) % joints as u32);
        }
        let w = [
            0.4 + 0.3 * r.next(),
            0.2 * r.next(),
            0.1 * r.next(),
            0.05 * r.next(),
        ];
        raw.weights.extend(w);
    }
    for v in 0..vertices.saturating_sub(cols + 1) {
        if v % cols != cols - 1 {
            let v = v as u32;
            let c = cols as u32;
            raw.indices
                .extend([v, v + 1, v + c, v + 1, v + c + 1, v + c]);
        }
    }
    SkinnedMesh::from_raw(&raw, joints).unwrap().0
}

/// Rigid skinning matrices, a different pose per frame.
fn matrices(joints: usize, frame: usize) -> Vec<Mat4> {
    (0..joints)
        .map(|j| {
            let a = 0.1 * frame as f32 + 0.37 * j as f32;
            Mat4::from_rotation_translation(
                Quat::from_rotation_x(a) * Quat::from_rotation_y(0.5 * a),
                Vec3::new(a.sin(), 0.1 * j as f32, a.cos()),
            )
        })
        .collect()
}

const METHODS: [(&str, Method); 3] = [
    ("lbs", Method::Linear),
    ("dqs", Method::DualQuat),
    ("cor", Method::CenterOfRotation),
];

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("skin");
    group.sample_size(20);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(1));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    for (label, vertices) in [("fox", 1728usize), ("1M", 1_000_000)] {
        let joints = 24;
        let m = mesh(vertices, joints);
        let m = if vertices < 1_000_000 {
            let t = Instant::now();
            let m = m.with_centers_of_rotation(&CorOptions::default()).unwrap();
            println!("centres of rotation for {label}: {:?}", t.elapsed());
            m
        } else {
            // The large mesh's random weights make the precomputation needlessly slow; the
            // per-vertex cost does not depend on where the centres are.
            let c = m.positions().iter().map(|p| *p * 0.5).collect();
            m.with_centers(c).unwrap()
        };
        let mut pos = vec![Vec3::ZERO; vertices];
        let mut nrm = vec![Vec3::ZERO; vertices];
        if vertices >= 1_000_000 {
            group.throughput(Throughput::Bytes(72 * vertices as u64));
        } else {
            group.throughput(Throughput::Elements(vertices as u64));
        }
        group.bench_function(BenchmarkId::new("stream/1t", label), |b| {
            let (src_p, src_n, w) = (m.positions(), m.normals(), m.influences().weights());
            let j = m.influences().joints();
            b.iter_custom(|iters| {
                timed(iters, || {
                    for v in 0..vertices {
                        let s = w[4 * v] + w[4 * v + 3] + (j[4 * v] ^ j[4 * v + 3]) as f32;
                        pos[v] = src_p[v] * s + src_n[v];
                        nrm[v] = src_n[v] * s;
                    }
                    black_box(&pos);
                })
            })
        });
        for (name, method) in METHODS {
            let pal = Palette::from_matrices(method, &matrices(joints, 1)).unwrap();
            group.bench_function(BenchmarkId::new(format!("{name}/1t"), label), |b| {
                b.iter_custom(|iters| {
                    timed(iters, || {
                        m.skin(&pal, &[], &mut pos, &mut nrm, &mut []).unwrap();
                        black_box(&pos);
                    })
                })
            });
        }
        let frames = if vertices >= 1_000_000 { 2 } else { 8 };
        let all: Vec<Mat4> = (0..frames).flat_map(|f| matrices(joints, f)).collect();
        let mut fpos = vec![Vec3::ZERO; frames * vertices];
        let mut fnrm = vec![Vec3::ZERO; frames * vertices];
        if vertices >= 1_000_000 {
            group.throughput(Throughput::Bytes(72 * (frames * vertices) as u64));
        } else {
            group.throughput(Throughput::Elements((frames * vertices) as u64));
        }
        for (name, method) in METHODS {
            group.bench_function(BenchmarkId::new(format!("{name}/2t"), label), |b| {
                b.iter_custom(|iters| {
                    timing::timed_on(timing::PROCESS, iters, || {
                        pool.install(|| {
                            skin_frames(&m, method, &all, &[], &mut fpos, &mut fnrm, &mut [])
                                .unwrap()
                        });
                        black_box(&fpos);
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
