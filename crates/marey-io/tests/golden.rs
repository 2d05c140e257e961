//! Golden checks on the real files of ../shared/data: values from MANIFEST.md, bvh-toolbox's
//! world positions of walk01, and three.js r187's answer keys (world matrices of every node of 12
//! glTF files, every clip, at 5 times; BVH joint positions). Skipped when the data is missing.
mod common;

use marey::f64::anim::{local_to_model, Clip, Skeleton, Transform};
use marey::f64::{Mat4, Quat, Vec3};
use marey_io::{Bvh, PositionMode, Scene};
use serde_json::Value;

/// World matrices of every runtime joint of `skeleton` at `time` in `clip`.
fn world_at(skeleton: &Skeleton, clip: &Clip, time: f64) -> Vec<Mat4> {
    let n = skeleton.num_joints();
    let mut pose = vec![Transform::IDENTITY; n];
    clip.sample(time, skeleton.rest_pose(), &mut pose).unwrap();
    let mut models = vec![Mat4::IDENTITY; n];
    local_to_model(skeleton, &pose, Mat4::IDENTITY, &mut models).unwrap();
    models
}

fn local_at(skeleton: &Skeleton, clip: &Clip, time: f64) -> Vec<Transform> {
    let mut pose = vec![Transform::IDENTITY; skeleton.num_joints()];
    clip.sample(time, skeleton.rest_pose(), &mut pose).unwrap();
    pose
}

fn load(data: &std::path::Path, rel: &str) -> Scene {
    marey_io::load(data.join(rel)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn fox_walk_head_at_half_a_second() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let s = load(&data, "khronos-sample-models/via-bevy/Fox.glb");
    let walk = s.clip("Walk").expect("clip Walk");
    let j = s.skeleton.find("b_Head_05").expect("joint b_Head_05");
    let w = world_at(&s.skeleton, walk, 0.5)[j].w_axis.truncate();
    let want = Vec3::new(-0.244342, 53.124714, 39.433202);
    assert!(
        (w - want).abs().max_element() < 2e-5 * 53.0,
        "{w} vs {want}"
    );
    assert_eq!(s.clips.len(), 3);
    assert_eq!(s.skins[0].joints().len(), 24);
}

#[test]
fn magnum_spline_value() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let s = load(&data, "peer-tests/magnum-gltfimporter/animation.gltf");
    let c = s.clip("TRS animation, splines").expect("clip");
    let pose = local_at(&s.skeleton, c, 1.55);
    // The clip animates one node; find the one whose channels it has.
    let j = (0..s.skeleton.num_joints())
        .find(|&j| c.rotation(j).is_some())
        .expect("a rotation track");
    let r = pose[j].rotation;
    let want_r = Quat::from_xyzw(-0.309862, 0.174831, 0.809747, 0.466615);
    assert!(
        r.dot(want_r).abs() > 1.0 - 1e-10 && (r - want_r).length() < 2e-6,
        "{r}"
    );
    let jt = (0..s.skeleton.num_joints())
        .find(|&j| c.translation(j).is_some())
        .unwrap();
    let js = (0..s.skeleton.num_joints())
        .find(|&j| c.scale(j).is_some())
        .unwrap();
    let t = local_at(&s.skeleton, c, 1.55)[jt].translation;
    let sc = local_at(&s.skeleton, c, 1.55)[js].scale;
    assert!(
        (t - Vec3::new(1.04525, 0.357862, 0.540875))
            .abs()
            .max_element()
            < 2e-5,
        "{t}"
    );
    assert!(
        (sc - Vec3::new(0.118725, 0.8228, -2.711))
            .abs()
            .max_element()
            < 2e-5,
        "{sc}"
    );
}

#[test]
fn magnum_shortest_path_patching() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let s = load(
        &data,
        "peer-tests/magnum-gltfimporter/animation-patching.gltf",
    );
    let c = &s.clips[0];
    let j = (0..s.skeleton.num_joints())
        .find(|&j| c.rotation(j).is_some())
        .unwrap();
    for (t, deg, axis) in [(0.5, 247.5f64, Vec3::Z), (3.5, 337.5, -Vec3::Z)] {
        let r = local_at(&s.skeleton, c, t)[j].rotation;
        let want = Quat::from_axis_angle(axis, deg.to_radians());
        // The same rotation (q or -q).
        assert!(r.dot(want).abs() > 1.0 - 1e-6, "t={t}: {r} vs {want}");
    }
}

/// Every case of three.js's answer key: world matrix of every node (glTF index) at 5 times.
#[test]
fn gltf_world_matrices_match_three_js() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let key: Value = serde_json::from_slice(
        &std::fs::read(data.join("answers/gltf-world-three-r187.json")).unwrap(),
    )
    .unwrap();
    let mut checked = 0;
    let mut files = std::collections::BTreeSet::new();
    for case in key["cases"].as_array().unwrap() {
        let file = case["file"].as_str().unwrap();
        files.insert(file.to_string());
        let s = load(&data, file);
        // three.js uses non-unit keyframe quaternions as stored, marey normalises them (the
        // chosen rule): SimpleSkin's keys of norm 1.000232 then differ by about 5e-4.
        let rel = if s.warnings.iter().any(|w| w.contains("has norm")) {
            1e-3
        } else {
            2e-4
        };
        let ci = case["clip_index"].as_u64().unwrap() as usize;
        let clip = &s.clips[ci];
        assert_eq!(clip.name(), case["clip"].as_str().unwrap(), "{file}");
        let dur = case["duration"].as_f64().unwrap();
        assert!(
            (clip.duration() - dur).abs() < 1e-6,
            "{file} clip {ci}: duration {} vs {dur}",
            clip.duration()
        );
        for (ti, t) in case["times"].as_array().unwrap().iter().enumerate() {
            let t = t.as_f64().unwrap();
            let w = world_at(&s.skeleton, clip, t);
            for (node, m) in case["world"][ti].as_array().unwrap().iter().enumerate() {
                let want: Vec<f64> = m
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                let j = s.skeleton.from_raw_index(node).unwrap();
                let got = w[j].to_cols_array();
                let scale = want.iter().fold(1.0f64, |a, v| a.max(v.abs()));
                for k in 0..16 {
                    assert!(
                        (got[k] - want[k]).abs() <= rel * scale,
                        "{file} clip {ci} ({}) t={t} node {node} entry {k}: {} vs {}",
                        clip.name(),
                        got[k],
                        want[k]
                    );
                }
                checked += 1;
            }
        }
    }
    println!(
        "{checked} world matrices in {} files match three.js",
        files.len()
    );
    assert!(files.iter().any(|f| f.contains("interpolation_test")));
}

/// The nine InterpolationTest clips: names, interpolation kinds, and exact key values at key
/// times (a key's value as is) plus clamping before the first and after the last key.
#[test]
fn interpolation_test_nine_clips() {
    use marey::f64::anim::Interpolation::*;
    let Some(data) = common::data_dir() else {
        return;
    };
    let s = load(
        &data,
        "khronos-sample-models/via-ozz-animation/interpolation_test.gltf",
    );
    assert_eq!(s.clips.len(), 9);
    let mut kinds = Vec::new();
    for c in &s.clips {
        let n = s.skeleton.num_joints();
        let mut k = None;
        for j in 0..n {
            if let Some(t) = c.translation(j) {
                k = Some(("T", t.interpolation(), t.times().to_vec(), j));
            }
            if let Some(t) = c.rotation(j) {
                k = Some(("R", t.interpolation(), t.times().to_vec(), j));
            }
            if let Some(t) = c.scale(j) {
                k = Some(("S", t.interpolation(), t.times().to_vec(), j));
            }
        }
        let (what, ip, times, j) = k.expect("one track per clip");
        kinds.push((c.name().to_string(), what, ip));
        // At every key time the sampled value is the key's value.
        for (key, &t) in times.iter().enumerate() {
            let p = local_at(&s.skeleton, c, t)[j];
            match what {
                "T" => assert!(
                    (p.translation - c.translation(j).unwrap().key_value(key)).length() < 1e-12
                ),
                "R" => {
                    let q = c.rotation(j).unwrap().key_value(key);
                    assert!(
                        p.rotation.dot(q).abs() > 1.0 - 1e-12,
                        "{} key {key}",
                        c.name()
                    )
                }
                _ => assert!((p.scale - c.scale(j).unwrap().key_value(key)).length() < 1e-12),
            }
        }
        // Clamping outside the key range.
        let first = local_at(&s.skeleton, c, times[0] - 0.04)[j];
        let at0 = local_at(&s.skeleton, c, times[0])[j];
        assert_eq!(first, at0, "{}: before the first key", c.name());
        let last = local_at(&s.skeleton, c, times[times.len() - 1] + 1.0)[j];
        let atn = local_at(&s.skeleton, c, times[times.len() - 1])[j];
        assert_eq!(last, atn, "{}: after the last key", c.name());
    }
    let count = |ip| kinds.iter().filter(|k| k.2 == ip).count();
    // Three STEP and three LINEAR clips; this older copy's "Linear Scale" is CUBICSPLINE (4 then).
    assert_eq!(
        (count(Step), count(Linear), count(CubicSpline)),
        (3, 2, 4),
        "{kinds:?}"
    );
    assert!(kinds
        .iter()
        .any(|k| k.0 == "Linear Scale" && k.2 == CubicSpline));
    // Scale keys start at t = 0.0417: before that the value is the first key's.
    let c = s.clip("Step Scale").unwrap();
    let j = (0..s.skeleton.num_joints())
        .find(|&j| c.scale(j).is_some())
        .unwrap();
    let tr = c.scale(j).unwrap();
    assert!((tr.times()[0] - 0.0417).abs() < 1e-3);
    assert_eq!(local_at(&s.skeleton, c, 0.0)[j].scale, tr.key_value(0));
}

/// bvh-toolbox's world positions of every joint (End Sites included) on every frame of walk01.
#[test]
fn walk01_world_positions_match_bvh_toolbox() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("bvh/bvh-toolbox");
    let bvh = Bvh::read(dir.join("walk01.bvh")).unwrap();
    let csv = std::fs::read_to_string(dir.join("walk01_pos.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').map(str::trim).collect();
    let names: Vec<String> = header[1..]
        .chunks(3)
        .map(|c| c[0].trim_end_matches(".x").to_string())
        .collect();
    // bvh-toolbox names End Sites "<parent>_End"; marey "<parent>_end".
    let ours: Vec<String> = bvh
        .joints
        .iter()
        .map(|j| j.name.replace("_end", "_End"))
        .collect();
    assert_eq!(names, ours);
    let s = marey_io::scene_from_bvh(
        &bvh,
        "walk01",
        PositionMode::Replace,
        &dir.join("walk01.bvh"),
    )
    .unwrap();
    let clip = &s.clips[0];
    let mut frames = 0;
    for (f, line) in lines.enumerate() {
        let v: Vec<f64> = line.split(',').map(|x| x.trim().parse().unwrap()).collect();
        assert!((v[0] - f as f64 * bvh.frame_time).abs() < 1e-4);
        let w = world_at(&s.skeleton, clip, f as f64 * bvh.frame_time);
        for raw in 0..bvh.joints.len() {
            let p = w[s.skeleton.from_raw_index(raw).unwrap()].w_axis.truncate();
            let want = Vec3::new(v[1 + 3 * raw], v[2 + 3 * raw], v[3 + 3 * raw]);
            assert!(
                (p - want).abs().max_element() < 1e-4,
                "frame {f} joint {}: {p} vs {want}",
                bvh.joints[raw].name
            );
        }
        frames += 1;
    }
    assert_eq!(frames, bvh.frame_count);

    // The other reading (three.js: OFFSET + channel) differs by exactly the root OFFSET.
    let add = marey_io::scene_from_bvh(&bvh, "walk01", PositionMode::Add, &dir.join("walk01.bvh"))
        .unwrap();
    let wr = world_at(&s.skeleton, clip, 0.5);
    let wa = world_at(&add.skeleton, &add.clips[0], 0.5);
    let off = Vec3::from(bvh.joints[0].offset);
    for j in 0..wr.len() {
        let d = wa[j].w_axis.truncate() - wr[j].w_axis.truncate();
        assert!((d - off).length() < 1e-9);
    }
}

/// three.js's BVHLoader positions (it adds OFFSET and channel: PositionMode::Add) for 01_01,
/// Boxing_Toes and the PyMO walk at frames 0, 1, 100, 1000.
#[test]
fn bvh_world_positions_match_three_js_with_add_mode() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let key: Value = serde_json::from_slice(
        &std::fs::read(data.join("answers/bvh-world-three-r187.json")).unwrap(),
    )
    .unwrap();
    let cases = key
        .get("cases")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    assert!(!cases.is_empty(), "no cases in the BVH answer key");
    let mut checked = 0;
    for case in &cases {
        let file = case["file"].as_str().unwrap();
        let bvh = Bvh::read(data.join(file)).unwrap();
        let (t, r) = bvh.local_poses(PositionMode::Add);
        let nj = bvh.joints.len();
        let frames = case["frames"].as_array().unwrap();
        for (fi, fr) in frames.iter().enumerate() {
            let f = fr.as_u64().unwrap() as usize;
            // World positions by plain FK over the file order.
            let mut world = vec![Mat4::IDENTITY; nj];
            for j in 0..nj {
                let local = Mat4::from_rotation_translation(r[f * nj + j], t[f * nj + j]);
                world[j] = match bvh.joints[j].parent {
                    Some(p) => world[p] * local,
                    None => local,
                };
            }
            let pos = case["positions"][fi].as_array().unwrap();
            assert_eq!(pos.len(), nj, "{file}: joint count");
            for (j, p) in pos.iter().enumerate() {
                let p: Vec<f64> = p
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                let got = world[j].w_axis.truncate();
                let want = Vec3::new(p[0], p[1], p[2]);
                let tol = 2e-4 * (1.0 + want.length());
                assert!(
                    (got - want).length() < tol,
                    "{file} frame {f} joint {j}: {got} vs {want}"
                );
                checked += 1;
            }
        }
    }
    println!("{checked} BVH joint positions match three.js (Add mode)");
}

/// three.js's skinned vertex positions (Fox, rigged_figure, SimpleSkin, CesiumMan): the mesh
/// data marey-io decodes (POSITION, JOINTS_0, normalized WEIGHTS_0), its skins' inverse bind
/// matrices, and the engine's sampling and FK together give the same vertices. Weights are
/// scaled to sum 1 as three.js's loader does; SimpleSkin's non-unit keys are normalised by marey (1e-3 of the
/// mesh size then, as the answer key's notes allow).
#[test]
fn skinned_vertices_match_three_js() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let key: Value = serde_json::from_slice(
        &std::fs::read(data.join("answers/gltf-skinned-three-r187.json")).unwrap(),
    )
    .unwrap();
    let mut checked = 0;
    for case in key["cases"].as_array().unwrap() {
        let file = case["file"].as_str().unwrap();
        let s = load(&data, file);
        let name = case["clip"].as_str().unwrap();
        let ci = s
            .find_clip(name)
            .unwrap_or_else(|| panic!("{file}: clip {name}"));
        let t = case["time"].as_f64().unwrap();
        let models = world_at(&s.skeleton, &s.clips[ci], t);
        let skinned: Vec<_> = s
            .mesh_instances
            .iter()
            .filter(|m| m.skin.is_some())
            .collect();
        let meshes = case["meshes"].as_array().unwrap();
        assert_eq!(skinned.len(), meshes.len(), "{file}");
        for (inst, want) in skinned.iter().zip(meshes) {
            let skin = &s.skins[inst.skin.unwrap()];
            let mut mats = vec![Mat4::IDENTITY; skin.joints().len()];
            skin.skinning_matrices(&models, &mut mats).unwrap();
            let want = want["positions"].as_array().unwrap();
            let mut got = Vec::new();
            for p in &s.meshes[inst.mesh].primitives {
                for v in 0..p.vertex_count {
                    let pos = Vec3::from(p.positions[v]);
                    let mut acc = Vec3::ZERO;
                    // three.js's GLTFLoader calls normalizeSkinWeights() (weights scaled to sum
                    // 1; CesiumMan's vertex 0 sums to 0.685), whatever the key's notes say.
                    let sum: f64 = p.weights[v].iter().sum();
                    let scale = if sum > 0.0 { 1.0 / sum } else { 1.0 };
                    for k in 0..4 {
                        let w = p.weights[v][k] * scale;
                        if w != 0.0 {
                            acc += w * mats[p.joints[v][k] as usize].transform_point3(pos);
                        }
                    }
                    got.push(acc);
                }
            }
            assert_eq!(got.len(), want.len(), "{file}: vertex count");
            let size = want.iter().fold(0.0f64, |a, p| {
                a.max(
                    p.as_array()
                        .unwrap()
                        .iter()
                        .fold(0.0f64, |b, x| b.max(x.as_f64().unwrap().abs())),
                )
            });
            let rel = if s.warnings.iter().any(|w| w.contains("has norm")) {
                1e-3
            } else {
                2e-4
            };
            for (v, (g, w)) in got.iter().zip(want).enumerate() {
                let w: Vec<f64> = w
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                let d = (*g - Vec3::new(w[0], w[1], w[2])).abs().max_element();
                assert!(
                    d <= rel * size.max(1e-9),
                    "{file} vertex {v}: {g} vs {w:?} ({d} > {rel} x {size})"
                );
                checked += 1;
            }
        }
    }
    println!("{checked} skinned vertices match three.js");
}
