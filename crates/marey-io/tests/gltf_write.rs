//! glTF writing: files converted from BVH and from glTF, as .glb, .gltf + .bin and embedded
//! .gltf, read back by marey (same poses) and checked by the Khronos glTF-Validator (0 errors)
//! when `node` and tests/validator/node_modules exist (`npm ci` in tests/validator).
mod common;

use std::path::Path;

use marey::f64::anim::{local_to_model, Clip, Skeleton, Transform};
use marey::f64::Mat4;
use marey_io::{GltfWriteOptions, SaveOptions, Scene};

use common::{validate, validate_like, validator};

fn world(skeleton: &Skeleton, clip: &Clip, t: f64) -> Vec<Mat4> {
    let n = skeleton.num_joints();
    let mut pose = vec![Transform::IDENTITY; n];
    clip.sample(t, skeleton.rest_pose(), &mut pose).unwrap();
    let mut m = vec![Mat4::IDENTITY; n];
    local_to_model(skeleton, &pose, Mat4::IDENTITY, &mut m).unwrap();
    m
}

/// Same world matrices (by raw node index) at a few times of every clip, to f32 precision.
fn same_motion(a: &Scene, b: &Scene, what: &str) {
    assert_eq!(a.skeleton.num_joints(), b.skeleton.num_joints(), "{what}");
    assert_eq!(a.clips.len(), b.clips.len(), "{what}");
    for (ca, cb) in a.clips.iter().zip(&b.clips) {
        assert_eq!(ca.name(), cb.name());
        assert!((ca.duration() - cb.duration()).abs() < 1e-5, "{what}");
        for k in 0..5 {
            let t = ca.duration() * k as f64 / 4.0 + 0.013;
            let (wa, wb) = (world(&a.skeleton, ca, t), world(&b.skeleton, cb, t));
            for raw in 0..a.skeleton.num_joints() {
                let ma = wa[a.skeleton.from_raw_index(raw).unwrap()].to_cols_array();
                let mb = wb[b.skeleton.from_raw_index(raw).unwrap()].to_cols_array();
                let scale = ma.iter().fold(1.0f64, |x, v| x.max(v.abs()));
                for i in 0..16 {
                    assert!(
                        (ma[i] - mb[i]).abs() < 2e-5 * scale,
                        "{what} clip {} t={t} node {raw}: {} vs {}",
                        ca.name(),
                        ma[i],
                        mb[i]
                    );
                }
            }
        }
    }
}

#[test]
fn writes_valid_gltf_that_reads_back() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = common::scratch("gltf-write");
    let v = validator();
    let sources = [
        "bvh/bvh-toolbox/walk01.bvh",
        "bvh/bandai-namco/dataset-2_wave-left-hand_active_011.bvh",
        "bvh/deep-motion-editing/rest.bvh",
        "khronos-sample-models/via-bevy/Fox.glb",
        "khronos-sample-models/via-ozz-animation/interpolation_test.gltf",
        "khronos-sample-models/via-ozz-animation/rigged_simple.gltf",
        "khronos-sample-models/via-bevy/SimpleSkin.gltf",
        "other-gltf/raylib/robot.glb",
        "peer-tests/magnum-gltfimporter/animation.gltf",
    ];
    for src in sources {
        let scene = marey_io::load(data.join(src)).unwrap_or_else(|e| panic!("{e}"));
        let stem = Path::new(src)
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        for (ext, embed) in [("glb", false), ("gltf", false), ("gltf", true)] {
            let out = dir.join(format!(
                "{stem}{}.{ext}",
                if embed { "-embedded" } else { "" }
            ));
            let opts = SaveOptions {
                gltf: GltfWriteOptions { embed },
                ..SaveOptions::default()
            };
            marey_io::save(&out, &scene, &opts).unwrap_or_else(|e| panic!("{e}"));
            let back = marey_io::load(&out).unwrap_or_else(|e| panic!("{e}"));
            // Empty clips (Magnum's keyless ones) are not written.
            let mut expect = scene.clone();
            expect.clips.retain(|c| {
                (0..c.num_joints()).any(|j| {
                    c.translation(j).is_some() || c.rotation(j).is_some() || c.scale(j).is_some()
                })
            });
            same_motion(&expect, &back, &out.display().to_string());
            if let Some(script) = &v {
                if src.ends_with(".bvh") {
                    validate(script, &out);
                } else {
                    validate_like(script, &out, &data.join(src));
                }
            }
        }
    }
    // A .bin is beside the non-embedded .gltf, and nothing temporary is left.
    assert!(dir.join("walk01.bin").is_file());
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left over: {name}");
    }
}

/// BVH -> glTF -> BVH keeps every joint's world position on every frame (to f32 precision).
#[test]
fn bvh_gltf_bvh_conversion() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = common::scratch("convert");
    let src = data.join("bvh/cmu-cgspeed/01_01.bvh");
    let glb = dir.join("01_01.glb");
    let bvh = dir.join("01_01.bvh");
    marey_io::convert(&src, &glb, &SaveOptions::default()).unwrap();
    marey_io::convert(&glb, &bvh, &SaveOptions::default()).unwrap();
    let a = marey_io::load(&src).unwrap();
    let b = marey_io::load(&bvh).unwrap();
    assert_eq!(a.skeleton.names(), b.skeleton.names());
    let (ca, cb) = (&a.clips[0], &b.clips[0]);
    let fa = marey_io::Bvh::read(&src).unwrap();
    let fb = marey_io::Bvh::read(&bvh).unwrap();
    assert_eq!(fa.frame_count, fb.frame_count);
    assert!(
        (fa.frame_time - fb.frame_time).abs() < 1e-7,
        "{} vs {}",
        fa.frame_time,
        fb.frame_time
    );
    for f in [0, 1, 500, fa.frame_count - 1] {
        let t = f as f64 * fa.frame_time;
        let (wa, wb) = (world(&a.skeleton, ca, t), world(&b.skeleton, cb, t));
        for j in 0..wa.len() {
            let d = (wa[j].w_axis - wb[j].w_axis).length();
            assert!(d < 1e-3, "frame {f} joint {j}: {d}");
        }
    }
    // End Sites came back as End Sites.
    assert_eq!(
        fa.joints.iter().filter(|j| j.end_site).count(),
        fb.joints.iter().filter(|j| j.end_site).count()
    );
    // Resampling at 30 fps on the way.
    let g30 = dir.join("01_01_30.gltf");
    marey_io::convert(
        &src,
        &g30,
        &SaveOptions {
            frame_time: Some(1.0 / 30.0),
            ..Default::default()
        },
    )
    .unwrap();
    let c = marey_io::load(&g30).unwrap();
    let j = (0..c.skeleton.num_joints())
        .find(|&j| c.clips[0].rotation(j).is_some())
        .unwrap();
    // Every 1/30 s, and the clip's end as the last key (22.925 s, not 22.9 s).
    let times = c.clips[0].rotation(j).unwrap().times();
    let whole = (fa.duration() * 30.0 + 1e-3).floor() as usize;
    assert_eq!(times.len(), whole + 2);
    assert_eq!(times[whole], f64::from((whole as f64 / 30.0) as f32));
    assert_eq!(
        *times.last().unwrap(),
        f64::from(a.clips[0].duration() as f32)
    );
    assert_eq!(
        c.clips[0].duration(),
        f64::from(a.clips[0].duration() as f32)
    );
}

#[test]
fn refuses_unknown_extensions() {
    let dir = common::scratch("gltf-refuse");
    let mut raw = marey::f64::anim::RawSkeleton::default();
    raw.joints.push(marey::f64::anim::RawJoint::new("a"));
    let (sk, _) = Skeleton::from_raw(&raw).unwrap();
    assert!(marey_io::save_gltf(
        dir.join("x.fbx"),
        &sk,
        &[],
        &[],
        &GltfWriteOptions::default()
    )
    .is_err());
    // A skeleton alone is a valid file too.
    let out = dir.join("only-nodes.glb");
    marey_io::save_gltf(&out, &sk, &[], &[], &GltfWriteOptions::default()).unwrap();
    let back = marey_io::load(&out).unwrap();
    assert_eq!(back.skeleton.names(), ["a"]);
    if let Some(v) = validator() {
        validate(&v, &out);
    }
}
