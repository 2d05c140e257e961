//! The animation runtime on the real files of issue 3, item 10, against ozz-animation's figures:
//! Fox "Walk", robot.glb "Robot_Walking", CesiumMan and CMU 01_01.bvh, each loaded with
//! [`marey_io::load`] (which gives `f64`) and rebuilt in `f32` (ozz's precision) for the
//! per-frame runtime benches; one thread; 60 Hz forward playback with looping. Also, for
//! 01_01.bvh: the whole load, and the world positions of all its joint-frames.
//!
//! Single-thread times are **on-CPU time of the benchmark thread** (Linux
//! `CLOCK_THREAD_CPUTIME_ID`), so that other work on a shared machine does not count;
//! `MAREY_BENCH_WALL=1` uses wall time. The parallel bench always uses wall time.
//!
//! `MAREY_PORTABLE=1` runs the baseline x86-64 build of the hot loops instead of the AVX2 one
//! (see `marey::simd`).
//!
//! `cargo bench -p marey-io --bench anim_files` (skipped with a message when ../shared/data is
//! missing).

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use marey::f32::anim as a32;
use marey::f64::anim as a64;

fn data() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    d.is_dir().then_some(d)
}

#[path = "../../marey/benches/common/runtime.rs"]
mod runtime;
#[path = "../../marey/benches/common/timing.rs"]
mod timing;
use timing::timed;

/// The `f32` skeleton (same runtime order) and clip of an imported `f64` scene.
fn to_f32(sk: &a64::Skeleton, clip: &a64::Clip) -> (a32::Skeleton, a32::Clip) {
    let mut raw = a32::RawSkeleton::default();
    for i in 0..sk.num_joints() {
        let r = sk.rest_pose()[i];
        raw.joints.push(
            a32::RawJoint::new(sk.names()[i].clone())
                .with_children(sk.children(i).collect())
                .with_translation(r.translation.as_vec3())
                .with_rotation(r.rotation.as_quat())
                .with_scale(r.scale.as_vec3()),
        );
    }
    let sk32 = a32::Skeleton::from_raw(&raw).unwrap().0;
    let mut rc = a32::RawClip {
        name: clip.name().to_string(),
        ..a32::RawClip::default()
    };
    fn track<T: Copy, U>(j: usize, t: &a64::Track<T>, f: impl Fn(T) -> U) -> a32::RawTrack<U> {
        a32::RawTrack {
            joint: j,
            interpolation: match t.interpolation() {
                a64::Interpolation::Step => a32::Interpolation::Step,
                a64::Interpolation::Linear => a32::Interpolation::Linear,
                a64::Interpolation::CubicSpline => a32::Interpolation::CubicSpline,
            },
            times: t.times().iter().map(|&x| x as f32).collect(),
            values: t.values().iter().map(|&v| f(v)).collect(),
        }
    }
    for j in 0..sk.num_joints() {
        rc.translations
            .extend(clip.translation(j).map(|t| track(j, t, |v| v.as_vec3())));
        rc.rotations
            .extend(clip.rotation(j).map(|t| track(j, t, |v| v.as_quat())));
        rc.scales
            .extend(clip.scale(j).map(|t| track(j, t, |v| v.as_vec3())));
    }
    let clip32 = a32::Clip::from_raw(&rc, &sk32).unwrap().0;
    (sk32, clip32)
}

/// The files and clips of the issue, with ozz-animation's per-frame figure (ns, SSE2 build).
const FILES: [(&str, &str, Option<f64>); 4] = [
    (
        "khronos-sample-models/via-bevy/Fox.glb",
        "Walk",
        Some(358.0),
    ),
    ("other-gltf/raylib/robot.glb", "Robot_Walking", Some(720.0)),
    (
        "khronos-sample-models/via-ozz-animation/cesium_man.gltf",
        "0",
        Some(292.0),
    ),
    ("bvh/cmu-cgspeed/01_01.bvh", "0", None),
];

/// Honours `MAREY_PORTABLE=1` (see the module documentation).
fn portable() {
    if std::env::var_os("MAREY_PORTABLE").is_some_and(|v| v == "1") {
        eprintln!("MAREY_PORTABLE=1: the baseline build of the hot loops");
        marey::simd::force_portable(true);
    }
}

fn runtime(c: &mut Criterion) {
    portable();
    let Some(d) = data() else {
        eprintln!("anim_files skipped: ../shared/data is missing");
        return;
    };
    let mut g = c.benchmark_group("anim_files");
    for (file, clip_name, ozz) in FILES {
        let path = d.join(file);
        let scene = marey_io::load(&path).unwrap();
        let ci = scene.find_clip(clip_name).unwrap();
        let (sk, clip) = to_f32(&scene.skeleton, &scene.clips[ci]);
        let j = sk.num_joints();
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        let id = format!("{stem}/{}", clip.name());
        eprintln!(
            "{id}: {j} joints, {:.3} s, ozz {} ns/frame",
            clip.duration(),
            ozz.map_or("-".to_string(), |x| x.to_string())
        );
        runtime::per_frame(&mut g, &id, &sk, &clip);
    }
    g.finish();
}

/// 01_01.bvh: the whole load into a Scene, and the world positions of every joint-frame (f64,
/// as the Scene holds it) at the file's frame times.
fn bvh_01_01(c: &mut Criterion) {
    portable();
    let Some(d) = data() else { return };
    let path = d.join("bvh/cmu-cgspeed/01_01.bvh");
    let mut g = c.benchmark_group("bvh_01_01");
    g.sample_size(20);
    // The load alone: each Scene is dropped outside the timed part.
    g.bench_function("marey_io::load", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let mut scene = None;
                total += timed(1, || {
                    scene = Some(marey_io::load(black_box(&path)).unwrap())
                });
                drop(black_box(scene));
            }
            total
        })
    });
    let scene = marey_io::load(&path).unwrap();
    let (sk, clip) = (&scene.skeleton, &scene.clips[0]);
    let marey_io::Source::Bvh { frame_time } = scene.source else {
        unreachable!()
    };
    let frames = (clip.duration() / frame_time).round() as usize + 1;
    let times: Vec<f64> = (0..frames).map(|f| f as f64 * frame_time).collect();
    let j = sk.num_joints();
    eprintln!("01_01: {j} joints, {frames} frames");
    let mut poses = vec![a64::Transform::IDENTITY; frames * j];
    let mut models = vec![marey::f64::Mat4::IDENTITY; frames * j];
    let mut positions = vec![marey::f64::Vec3::ZERO; frames * j];
    g.throughput(Throughput::Elements((frames * j) as u64));
    g.bench_function("world positions, all frames, one thread", |b| {
        b.iter_custom(|iters| {
            timed(iters, || {
                let mut cursor = a64::SamplingCursor::new(clip);
                let (mut pose, mut model) = (
                    vec![a64::Transform::IDENTITY; j],
                    vec![marey::f64::Mat4::IDENTITY; j],
                );
                for (f, &t) in times.iter().enumerate() {
                    clip.sample_forward(t, &mut cursor, sk.rest_pose(), &mut pose)
                        .unwrap();
                    a64::local_to_model(sk, &pose, marey::f64::Mat4::IDENTITY, &mut model).unwrap();
                    a64::model_positions(&model, &mut positions[f * j..(f + 1) * j]).unwrap();
                }
                black_box(&positions);
            })
        })
    });
    g.bench_function("world positions, all frames, batch (parallel)", |b| {
        b.iter(|| {
            clip.sample_many(&times, sk.rest_pose(), &mut poses)
                .unwrap();
            a64::local_to_model_batch(sk, &poses, &[marey::f64::Mat4::IDENTITY], &mut models)
                .unwrap();
            a64::model_positions(&models, &mut positions).unwrap();
            black_box(&positions);
        })
    });
    g.finish();
}

criterion_group!(benches, runtime, bvh_01_01);
criterion_main!(benches);
