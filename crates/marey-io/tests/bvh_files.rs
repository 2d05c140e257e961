//! Every BVH file of ../shared/data loads; load times printed (meaningful in release builds:
//! `cargo test -p marey-io --release --test bvh_files -- --nocapture`).
mod common;
use std::time::{Duration, Instant};

use marey_io::{Bvh, PositionMode};

#[test]
fn every_bvh_file_loads() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let files = common::files_with(&data, &["bvh"]);
    assert!(files.len() >= 20, "found only {} BVH files", files.len());
    for f in &files {
        let b = Bvh::read(f).unwrap_or_else(|e| panic!("{e}"));
        let (t, r) = b.local_poses(PositionMode::Replace);
        assert_eq!(t.len(), b.frame_count * b.joints.len());
        assert!(r.iter().all(|q| (q.length() - 1.0).abs() < 1e-12));
        assert!(b.frame_count >= 1 && b.joints.len() >= 2, "{}", f.display());
        let s = marey_io::load(f).unwrap();
        assert_eq!(s.skeleton.num_joints(), b.joints.len());
        println!(
            "{}: {} joints, {} channels, {} frames, warnings {:?}",
            f.display(),
            b.joints.len(),
            b.channel_count,
            b.frame_count,
            b.warnings
        );
    }
}

/// Nanoseconds this thread has run on a CPU (Linux: /proc/thread-self/schedstat), so that the
/// numbers mean something on a busy machine; `None` elsewhere.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// (best wall time, best CPU time) of `n` runs.
fn best_of(n: usize, mut f: impl FnMut()) -> (Duration, Duration) {
    let mut wall = Duration::MAX;
    let mut cpu = Duration::MAX;
    for _ in 0..n {
        let c0 = cpu_ns();
        let t = Instant::now();
        f();
        wall = wall.min(t.elapsed());
        if let (Some(a), Some(b)) = (c0, cpu_ns()) {
            cpu = cpu.min(Duration::from_nanos(b - a));
        }
    }
    (wall, cpu)
}

/// Load times of CMU 01_01 (2 MB, 2752 frames), best of 30 runs.
#[test]
fn load_time_01_01() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let path = data.join("bvh/cmu-cgspeed/01_01.bvh");
    let bytes = std::fs::read(&path).unwrap();
    let parse = best_of(30, || {
        std::hint::black_box(Bvh::parse(&bytes, &path).unwrap());
    });
    let read = best_of(30, || {
        std::hint::black_box(Bvh::read(&path).unwrap());
    });
    let b = Bvh::read(&path).unwrap();
    let poses = best_of(30, || {
        std::hint::black_box(b.local_poses(PositionMode::Replace));
    });
    let scene = best_of(10, || {
        std::hint::black_box(marey_io::load(&path).unwrap());
    });
    println!(
        "01_01.bvh (wall, cpu): parse {parse:?}, read + parse {read:?}, local poses {poses:?}, \
         load to a Scene {scene:?} ({} profile)",
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
}
