//! The render bench's two figures as on-CPU time, for a machine shared with other work (where
//! criterion's wall-clock figures include the time the thread waited for a core): one 640 x 480
//! frame of the Fox (Walk, mesh and grid, front camera) on one thread, averaged over 300 frames,
//! and a 60-frame GIF (rendering and encoding) on one thread. Linux only: it reads the thread's
//! time on a CPU from `/proc/thread-self/schedstat`.
//!
//! `cargo run --release -p marey-render --example render_time -- PATH/TO/Fox.glb`

use std::time::Instant;

/// Seconds this thread has spent on a CPU.
fn on_cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").expect("Linux's schedstat");
    let ns: f64 = s
        .split_whitespace()
        .next()
        .and_then(|v| v.parse().ok())
        .expect("a number of nanoseconds");
    ns * 1e-9
}

fn main() {
    let path = std::env::args().nth(1).expect("usage: render_time Fox.glb");
    let scene = marey_io::load(&path).expect("load");
    let walk = scene.clip_index("Walk");
    let duration = scene.clips[walk.expect("a Walk clip")].duration();
    let options = marey_render::Options::default_for(&scene);
    let times: Vec<f64> = (0..60).map(|i| duration * f64::from(i) / 60.0).collect();
    let renderer = marey_render::Renderer::new(&scene, walk, &times, &options).expect("renderer");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    pool.install(|| {
        let n = 300;
        let (cpu, wall) = (on_cpu(), Instant::now());
        for i in 0..n {
            std::hint::black_box(renderer.frame(times[i % times.len()]).expect("frame"));
        }
        println!(
            "one frame:     {:.2} ms on a CPU, {:.2} ms wall (mean of {n})",
            (on_cpu() - cpu) / n as f64 * 1e3,
            wall.elapsed().as_secs_f64() / n as f64 * 1e3
        );
        let (cpu, wall) = (on_cpu(), Instant::now());
        let frames = renderer.frames(&times).expect("frames");
        let bytes = marey_render::gif(&frames, &times).expect("gif");
        println!(
            "60-frame GIF:  {:.0} ms on a CPU, {:.0} ms wall ({} bytes)",
            (on_cpu() - cpu) * 1e3,
            wall.elapsed().as_secs_f64() * 1e3,
            bytes.len()
        );
    });
}
