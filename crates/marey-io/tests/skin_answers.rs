//! Deformed meshes against references computed another way, on the real files of
//! ../shared/data (skipped when missing):
//!
//! - linear blend skinning (the engine's, through [`marey_io::Surface`]) against three.js r187's
//!   skinned world-space vertices of Fox (Walk, 0.5 s), rigged_figure (0.6 s), SimpleSkin
//!   (1.0 s) and CesiumMan (0.8 s), and against a reference written here (stored `WEIGHTS_0`
//!   scaled to sum 1, `world[joint] * inverse_bind` summed by hand);
//! - morph targets on AnimatedMorphCube, SimpleMorph and MorphStressTest: the clip's weights
//!   sampled and applied, against the weights sampled by hand from the sampler's accessors, the
//!   displacements summed from the accessors and the node's world matrix multiplied from its
//!   JSON.
//!
//! Tolerances against three.js (float32, quaternions and weights as stored): the largest
//! coordinate difference at most 2e-4 of the mesh's size (its largest coordinate) for Fox and
//! rigged_figure, 1e-3 for SimpleSkin (keyframe quaternions of norm 1.000232, which marey
//! normalises) and CesiumMan (210 vertices whose weights do not sum to 1). Against the
//! references written here, 1e-9 of the size.
mod common;
mod raw_gltf;

use marey::f64::anim::{local_to_model, Transform};
use marey::f64::deform::Method;
use marey::f64::{Mat3, Mat4, Vec3};
use serde_json::Value;

fn load(path: &std::path::Path) -> marey_io::Scene {
    marey_io::load(path).unwrap_or_else(|e| panic!("{e}"))
}

fn size(points: &[Vec3]) -> f64 {
    points
        .iter()
        .fold(1e-9f64, |a, p| a.max(p.abs().max_element()))
}

fn max_diff(a: &[Vec3], b: &[Vec3]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (a, b)| m.max((*a - *b).abs().max_element()))
}

#[test]
fn linear_blend_skinning_matches_three_js() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let key: Value = serde_json::from_slice(
        &std::fs::read(data.join("answers/gltf-skinned-three-r187.json")).unwrap(),
    )
    .unwrap();
    let cases = key["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for case in cases {
        let file = case["file"].as_str().unwrap();
        let rel = if file.contains("SimpleSkin") || file.contains("cesium_man") {
            1e-3
        } else {
            2e-4
        };
        let path = data.join(file);
        let s = load(&path);
        let r = raw_gltf::raw(&path);
        let name = case["clip"].as_str().unwrap();
        let clip = &s.clips[s.find_clip(name).expect("clip")];
        let t = case["time"].as_f64().unwrap();
        let surfaces: Vec<_> = s
            .surfaces()
            .unwrap()
            .into_iter()
            .filter(|x| x.is_skinned())
            .collect();
        let meshes = case["meshes"].as_array().unwrap();
        assert_eq!(surfaces.len(), meshes.len(), "{file}");

        // World matrices of every joint (the engine's FK, itself checked against three.js's
        // world matrices in golden.rs).
        let n = s.skeleton.num_joints();
        let mut pose = vec![Transform::IDENTITY; n];
        clip.sample(t, s.skeleton.rest_pose(), &mut pose).unwrap();
        let mut models = vec![Mat4::IDENTITY; n];
        local_to_model(&s.skeleton, &pose, Mat4::IDENTITY, &mut models).unwrap();

        for (surf, want) in surfaces.iter().zip(meshes) {
            let v = surf.mesh.num_vertices();
            let mut got = vec![Vec3::ZERO; v];
            surf.deform_times(
                &s.skeleton,
                Some(clip),
                &[t],
                Method::Linear,
                &mut got,
                &mut [],
            )
            .unwrap();

            // The reference: stored JOINTS_0 / WEIGHTS_0, weights scaled to sum 1 here.
            let marey_io::Placement::Skinned { skin, .. } = &surf.placement else {
                unreachable!()
            };
            let p = &s.meshes[surf.mesh_index].primitives[surf.primitive];
            let reference: Vec<Vec3> = (0..v)
                .map(|i| {
                    let sum: f64 = p.weights[i].iter().sum();
                    let pos = Vec3::from(p.positions[i]);
                    (0..4).fold(Vec3::ZERO, |acc, k| {
                        let j = p.joints[i][k] as usize;
                        let w = p.weights[i][k] / sum;
                        if w == 0.0 {
                            return acc;
                        }
                        let m = models[skin.joints()[j]] * skin.inverse_bind_matrices()[j];
                        acc + w * m.transform_point3(pos)
                    })
                })
                .collect();
            let scale = size(&reference);
            let d = max_diff(&got, &reference);
            assert!(d <= 1e-9 * scale, "{file}: engine vs reference {d}");

            let three: Vec<Vec3> = want["positions"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| {
                    let c: Vec<f64> = p
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect();
                    Vec3::new(c[0], c[1], c[2])
                })
                .collect();
            let d3 = max_diff(&got, &three);
            println!(
                "{file}: {v} vertices, max difference from three.js {d3:.3e} = {:.2e} of size {scale:.3}",
                d3 / scale
            );
            assert!(d3 <= rel * scale, "{file}: {d3} > {rel} x {scale}");

            // The skinned node's own transform is ignored: where it is not the identity
            // (CesiumMan's and rigged_figure's mesh nodes sit under a Z-up to Y-up rotation),
            // applying it as well moves the vertices far from three.js's.
            let node_world = r.world_at_rest(surf.node);
            if (node_world - Mat4::IDENTITY)
                .abs()
                .to_cols_array()
                .iter()
                .any(|&x| x > 1e-3)
            {
                let wrong: Vec<Vec3> = got
                    .iter()
                    .map(|&p| node_world.transform_point3(p))
                    .collect();
                assert!(max_diff(&wrong, &three) > 100.0 * rel * scale, "{file}");
            }
        }
    }
}

#[test]
fn morph_weights_are_sampled_and_applied() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let files = [
        "khronos-sample-models/via-raylib/AnimatedMorphCube.glb",
        "khronos-sample-models/SimpleMorph/SimpleMorph.gltf",
        "khronos-sample-models/via-bevy/MorphStressTest.gltf",
    ];
    for f in files {
        let path = data.join(f);
        let s = load(&path);
        let r = raw_gltf::raw(&path);
        let surfaces = s.surfaces().unwrap();
        assert!(
            !surfaces.is_empty() && surfaces.iter().all(|x| !x.is_skinned()),
            "{f}"
        );
        assert!(!s.clips.is_empty(), "{f}");
        for (ai, clip) in s.clips.iter().enumerate() {
            // Only weights are animated, so the node's rest matrix places the mesh.
            let nj = s.skeleton.num_joints();
            assert!((0..nj).all(|j| clip.translation(j).is_none()
                && clip.rotation(j).is_none()
                && clip.scale(j).is_none()));
            let (t0, d) = (clip.start(), clip.duration());
            let times: Vec<f64> = (0..=20).map(|k| t0 + d * f64::from(k) / 19.0).collect();
            for surf in &surfaces {
                let v = surf.mesh.num_vertices();
                let has_normals = !surf.mesh.normals().is_empty();
                let mut pos = vec![Vec3::ZERO; times.len() * v];
                let mut nrm = vec![Vec3::ZERO; if has_normals { times.len() * v } else { 0 }];
                surf.deform_times(
                    &s.skeleton,
                    Some(clip),
                    &times,
                    Method::Linear,
                    &mut pos,
                    &mut nrm,
                )
                .unwrap();
                let prim = &r.doc["meshes"][surf.mesh_index]["primitives"][surf.primitive];
                let acc = |i: &Value| r.accessor(i.as_u64().unwrap() as usize).unwrap();
                let to3 = |rows: Vec<Vec<f64>>| -> Vec<Vec3> {
                    rows.into_iter()
                        .map(|c| Vec3::new(c[0], c[1], c[2]))
                        .collect()
                };
                let base = to3(acc(&prim["attributes"]["POSITION"]));
                let targets = prim["targets"].as_array().unwrap();
                let dpos: Vec<Vec<Vec3>> =
                    targets.iter().map(|t| to3(acc(&t["POSITION"]))).collect();
                let world = r.world_at_rest(surf.node);
                let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
                let mut moved = 0.0f64;
                for (fi, &t) in times.iter().enumerate() {
                    let w = r.weights_at(ai, surf.node, t).expect("a weights channel");
                    let mut got_w = vec![0.0; w.len()];
                    surf.morph_weights(Some(clip), t, &mut got_w).unwrap();
                    for (a, b) in got_w.iter().zip(&w) {
                        assert!(
                            (a - b).abs() < 1e-12,
                            "{f} clip {ai} t {t}: weights {got_w:?} vs {w:?}"
                        );
                    }
                    moved = moved.max(w.iter().fold(0.0f64, |m, x| m.max(x.abs())));
                    let want: Vec<Vec3> = (0..v)
                        .map(|i| {
                            let p = dpos
                                .iter()
                                .zip(&w)
                                .fold(base[i], |p, (d, &wk)| p + wk * d[i]);
                            world.transform_point3(p)
                        })
                        .collect();
                    let got = &pos[fi * v..][..v];
                    let dd = max_diff(got, &want);
                    assert!(dd <= 1e-9 * size(&want), "{f} clip {ai} t {t}: {dd}");
                    if has_normals {
                        let n0 = to3(acc(&prim["attributes"]["NORMAL"]));
                        let dn: Vec<Vec<Vec3>> =
                            targets.iter().map(|t| to3(acc(&t["NORMAL"]))).collect();
                        let want_n: Vec<Vec3> = (0..v)
                            .map(|i| {
                                let n = dn.iter().zip(&w).fold(n0[i], |n, (d, &wk)| n + wk * d[i]);
                                (normal_matrix * n).normalize()
                            })
                            .collect();
                        let dn = max_diff(&nrm[fi * v..][..v], &want_n);
                        assert!(dn <= 1e-9, "{f} clip {ai} t {t}: normals {dn}");
                    }
                }
                // The clip really moves the weights (so the comparison above could fail).
                assert!(moved > 0.2, "{f} clip {ai}: weights stay at {moved}");
            }
        }
    }
}

/// Dual quaternions and centres of rotation on the same files: every vertex bound to a single
/// joint moves exactly as under linear blending (rigidly), all finite, and the rest within a
/// quarter of the mesh's size of it (SimpleSkin's 90-degree bend, where linear blending thins the
/// joint, is the largest: 10% for dual quaternions).
#[test]
fn dqs_and_cor_agree_with_lbs_on_rigid_vertices() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let key: Value = serde_json::from_slice(
        &std::fs::read(data.join("answers/gltf-skinned-three-r187.json")).unwrap(),
    )
    .unwrap();
    for case in key["cases"].as_array().unwrap() {
        let file = case["file"].as_str().unwrap();
        let s = load(&data.join(file));
        let clip = &s.clips[s.find_clip(case["clip"].as_str().unwrap()).unwrap()];
        let t = case["time"].as_f64().unwrap();
        for surf in s.surfaces().unwrap().iter().filter(|x| x.is_skinned()) {
            let v = surf.mesh.num_vertices();
            let run = |m: Method| {
                let mut p = vec![Vec3::ZERO; v];
                surf.deform_times(&s.skeleton, Some(clip), &[t], m, &mut p, &mut [])
                    .unwrap();
                p
            };
            let lbs = run(Method::Linear);
            let scale = size(&lbs);
            let p = &s.meshes[surf.mesh_index].primitives[surf.primitive];
            let single: Vec<usize> = (0..v)
                .filter(|&i| {
                    p.influences
                        .vertex(i)
                        .1
                        .iter()
                        .filter(|&&w| w > 0.0)
                        .count()
                        == 1
                })
                .collect();
            for m in [Method::DualQuat, Method::CenterOfRotation] {
                let got = run(m);
                assert!(got.iter().all(|x| x.is_finite()), "{file} {m:?}");
                for &i in &single {
                    let d = (got[i] - lbs[i]).abs().max_element();
                    assert!(d <= 1e-9 * scale, "{file} {m:?} vertex {i}: {d}");
                }
                let d = max_diff(&got, &lbs);
                println!("{file} {m:?}: {} single-joint vertices equal, max difference from LBS {:.2e} of size", single.len(), d / scale);
                assert!(d <= 0.25 * scale, "{file} {m:?}: {d}");
            }
        }
    }
}
