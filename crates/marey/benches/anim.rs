//! Animation runtime benchmarks: sampling and local-to-model per frame on synthetic skeletons of
//! 24 joints (Fox's size) and 43 joints (robot.glb's), every joint with 60-key LINEAR
//! translation, rotation and scale tracks, in f32 on one thread. Per-joint figures are the
//! per-frame time divided by the joint count (criterion's "elements" throughput).
//!
//! Times are **on-CPU time of the benchmark thread** (Linux `CLOCK_THREAD_CPUTIME_ID`, wall time
//! elsewhere), so that a loaded machine's waiting does not count; `MAREY_BENCH_WALL=1` uses
//! wall time.
//!
//! `cargo bench -p marey --bench anim`

use criterion::{criterion_group, criterion_main, Criterion};
use marey::f32::anim::*;
use marey::f32::{Quat, Vec3};

#[path = "common/runtime.rs"]
mod runtime;
#[path = "common/timing.rs"]
mod timing;

/// A humanoid-like tree: a spine chain with limbs of 4 hanging off every third spine joint.
fn skeleton(joints: usize) -> Skeleton {
    let mut raw = RawSkeleton::default();
    let mut spine: Vec<usize> = vec![];
    while raw.joints.len() < joints {
        let i = raw.joints.len();
        raw.joints
            .push(RawJoint::new(format!("j{i}")).with_translation(Vec3::new(
                0.0,
                0.1,
                0.02 * i as f32,
            )));
        if i % 5 == 0 || spine.is_empty() {
            if let Some(&p) = spine.last() {
                raw.joints[p].children.push(i);
            }
            spine.push(i);
        } else {
            let p = if (i - 1) % 5 == 0 {
                *spine.last().unwrap()
            } else {
                i - 1
            };
            raw.joints[p].children.push(i);
        }
    }
    Skeleton::from_raw(&raw).unwrap().0
}

fn clip(skeleton: &Skeleton, keys: usize, fps: f32) -> Clip {
    let times: Vec<f32> = (0..keys).map(|k| k as f32 / fps).collect();
    let mut raw = RawClip::default();
    for j in 0..skeleton.num_joints() {
        let a = |k: usize| 0.1 * k as f32 + 0.37 * j as f32;
        raw.translations.push(RawTrack {
            joint: j,
            interpolation: Interpolation::Linear,
            times: times.clone(),
            values: (0..keys)
                .map(|k| Vec3::new(a(k).sin(), 0.1, a(k).cos()))
                .collect(),
        });
        raw.rotations.push(RawTrack {
            joint: j,
            interpolation: Interpolation::Linear,
            times: times.clone(),
            values: (0..keys)
                .map(|k| Quat::from_rotation_x(a(k)) * Quat::from_rotation_y(0.5 * a(k)))
                .collect(),
        });
        raw.scales.push(RawTrack {
            joint: j,
            interpolation: Interpolation::Linear,
            times: times.clone(),
            values: (0..keys)
                .map(|k| Vec3::splat(1.0 + 0.01 * a(k).sin()))
                .collect(),
        });
    }
    Clip::from_raw(&raw, skeleton).unwrap().0
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("anim");
    for joints in [24usize, 43] {
        let sk = skeleton(joints);
        // 60 fps playback over a 30 fps clip: about half the frames cross a key.
        let clip = clip(&sk, 60, 30.0);
        runtime::per_frame(&mut group, &joints.to_string(), &sk, &clip);
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
