//! The per-frame runtime benches (included by path from marey's `anim` bench, on synthetic
//! skeletons, and marey-io's `anim_files`, on real files; the including file also includes
//! `timing.rs` as `mod timing`): sampling in forward playback, sampling at random times,
//! local-to-model, and forward sampling plus local-to-model, each in f32 on one thread, with the
//! joint count as criterion's "elements" throughput.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Throughput};
use marey::f32::anim::{
    local_to_model, Clip, Looping, Playback, SamplingCursor, Skeleton, Transform,
};
use marey::f32::Mat4;
use std::hint::black_box;

use crate::timing::timed;

/// Registers the four benches of `skeleton` and `clip` under `id` in `group`. Playback is at
/// 60 Hz with looping.
pub fn per_frame(
    group: &mut BenchmarkGroup<'_, WallTime>,
    id: &str,
    skeleton: &Skeleton,
    clip: &Clip,
) {
    let (sk, j) = (skeleton, skeleton.num_joints());
    let mut pose = vec![Transform::IDENTITY; j];
    let mut models = vec![Mat4::IDENTITY; j];
    let mut cursor = SamplingCursor::new(clip);
    let play = Playback {
        speed: 1.0,
        looping: Looping::Repeat,
    };
    let duration = clip.duration();
    let step = 1.0 / 60.0;
    group.throughput(Throughput::Elements(j as u64));
    // The next frame's pose in 60 Hz forward playback (the frame count goes on across benches).
    let mut frame = 0u32;
    let mut next = |pose: &mut [Transform]| {
        frame = frame.wrapping_add(1);
        let t = play.clip_time(frame as f32 * step, duration);
        clip.sample_forward(t, &mut cursor, sk.rest_pose(), pose)
            .unwrap();
    };
    group.bench_function(BenchmarkId::new("sample_forward+local_to_model", id), |b| {
        b.iter_custom(|iters| {
            timed(iters, || {
                next(&mut pose);
                local_to_model(sk, &pose, Mat4::IDENTITY, &mut models).unwrap();
                black_box(&models);
            })
        })
    });
    group.bench_function(BenchmarkId::new("sample_forward", id), |b| {
        b.iter_custom(|iters| {
            timed(iters, || {
                next(&mut pose);
                black_box(&pose);
            })
        })
    });
    let mut x = 0.123f32;
    group.bench_function(BenchmarkId::new("sample_random", id), |b| {
        b.iter_custom(|iters| {
            timed(iters, || {
                x = (x + 0.618_034) % 1.0; // golden-ratio jumps across the clip
                clip.sample(x * duration, sk.rest_pose(), &mut pose)
                    .unwrap();
                black_box(&pose);
            })
        })
    });
    group.bench_function(BenchmarkId::new("local_to_model", id), |b| {
        b.iter_custom(|iters| {
            timed(iters, || {
                local_to_model(sk, black_box(&pose), Mat4::IDENTITY, &mut models).unwrap();
                black_box(&models);
            })
        })
    });
}
