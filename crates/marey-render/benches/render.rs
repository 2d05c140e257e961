//! Render timings on Fox.glb (1728 vertices, skinned), 640 x 480, mesh and grid, the front
//! camera: one frame on one thread (the goal: under 5 ms), and a 60-frame GIF of the Walk
//! clip (rendering in parallel, then encoding), on one thread and on all of them.
//!
//! `cargo bench -p marey-render --bench render` (skipped when ../shared/data is missing).

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use marey_render::{Options, Renderer};

fn fox() -> Option<marey_io::Scene> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/khronos-sample-models/via-bevy/Fox.glb");
    if !p.exists() {
        eprintln!("skipped: {} is missing", p.display());
        return None;
    }
    Some(marey_io::load(&p).expect("load Fox.glb"))
}

fn bench(c: &mut Criterion) {
    let Some(scene) = fox() else { return };
    let walk = scene.clip_index("Walk");
    let options = Options::default_for(&scene);
    let duration = scene.clips[walk.expect("Walk")].duration();
    let times: Vec<f64> = (0..60).map(|i| duration * f64::from(i) / 60.0).collect();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let renderer = Renderer::new(&scene, walk, &times, &options).expect("renderer");
    c.bench_function("fox 640x480 frame, 1 thread", |b| {
        one.install(|| b.iter(|| renderer.frame(0.5).expect("frame")));
    });
    let mut g = c.benchmark_group("fox 640x480 60-frame gif");
    g.sample_size(10);
    let gif = || {
        let frames = renderer.frames(&times).expect("frames");
        marey_render::gif(&frames, &times).expect("gif")
    };
    g.bench_function("1 thread", |b| one.install(|| b.iter(gif)));
    g.bench_function("all threads", |b| b.iter(gif));
    g.bench_function("encoding only", |b| {
        let frames = renderer.frames(&times).expect("frames");
        b.iter(|| marey_render::gif(&frames, &times).expect("gif"));
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
