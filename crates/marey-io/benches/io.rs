//! Benchmarks of marey-io on the real files of ../shared/data: loading CMU 01_01.bvh (parse, and
//! parse plus local poses), and loading Fox.glb. Skipped when the data folder is missing.
use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use marey_io::{Bvh, PositionMode};

fn data() -> Option<std::path::PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    d.is_dir().then_some(d)
}

fn bvh(c: &mut Criterion) {
    let Some(d) = data() else {
        eprintln!("skipped: ../shared/data is missing");
        return;
    };
    let path = d.join("bvh/cmu-cgspeed/01_01.bvh");
    let bytes = std::fs::read(&path).unwrap();
    let mut g = c.benchmark_group("bvh_01_01");
    g.sample_size(20);
    g.bench_function("parse (bytes in memory)", |b| {
        b.iter(|| Bvh::parse(black_box(&bytes), &path).unwrap())
    });
    g.bench_function("read file + parse", |b| {
        b.iter(|| Bvh::read(black_box(&path)).unwrap())
    });
    let parsed = Bvh::parse(&bytes, &path).unwrap();
    g.bench_function("local poses (euler to quat)", |b| {
        b.iter(|| black_box(&parsed).local_poses(PositionMode::Replace))
    });
    g.bench_function("load to a Scene (skeleton + clip)", |b| {
        b.iter(|| marey_io::load(black_box(&path)).unwrap())
    });
    g.finish();
}

fn gltf(c: &mut Criterion) {
    let Some(d) = data() else { return };
    let mut g = c.benchmark_group("gltf");
    g.sample_size(20);
    for f in [
        "khronos-sample-models/via-bevy/Fox.glb",
        "other-gltf/raylib/robot.glb",
    ] {
        let path = d.join(f);
        g.bench_function(
            format!("load {}", path.file_name().unwrap().to_string_lossy()),
            |b| b.iter(|| marey_io::load(black_box(&path)).unwrap()),
        );
    }
    g.finish();
}

criterion_group!(benches, bvh, gltf);
criterion_main!(benches);
