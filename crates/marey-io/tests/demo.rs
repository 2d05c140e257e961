//! The demo character of `marey_io::demo`: its skeleton, skin weights, mesh, clips, the feet
//! planted by the IK, determinism, and a round trip through glTF.

mod common;

use marey::f64::anim::{local_to_model, Clip, Interpolation, Skeleton};
use marey::f64::{Mat4, Vec3};
use marey_io::demo::{self, walker};

/// The world position of runtime joint `j` at time `t`.
fn world_at(sk: &Skeleton, clip: &Clip, j: usize, t: f64) -> Vec3 {
    let mut pose = sk.rest_pose().to_vec();
    let mut models = vec![Mat4::IDENTITY; sk.num_joints()];
    clip.sample(t, sk.rest_pose(), &mut pose).unwrap();
    local_to_model(sk, &pose, Mat4::IDENTITY, &mut models).unwrap();
    models[j].w_axis.truncate()
}

#[test]
fn about_twenty_joints_with_unique_names() {
    let s = walker().unwrap();
    let joints = s.skins[0].joints();
    assert_eq!(joints.len(), 21);
    let mut names: Vec<&str> = joints
        .iter()
        .map(|&j| s.skeleton.name(j).unwrap())
        .collect();
    assert_eq!(s.skeleton.name(joints[0]), Some("hips"));
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 21, "{names:?}");
    // The mesh node is a root of its own, not a joint.
    assert_eq!(s.skeleton.num_joints(), 22);
    assert!(s
        .skeleton
        .find("body")
        .is_some_and(|b| !joints.contains(&b)));
}

#[test]
fn weights_sum_to_one_and_name_skin_joints() {
    let s = walker().unwrap();
    let p = &s.meshes[0].primitives[0];
    assert!(
        p.vertex_count > 1000 && p.vertex_count < 5000,
        "{}",
        p.vertex_count
    );
    assert_eq!(p.normals.len(), p.vertex_count);
    for v in 0..p.vertex_count {
        let (j, w) = p.influences.vertex(v);
        let sum: f64 = w.iter().sum();
        assert!((sum - 1.0).abs() < 1e-12, "vertex {v}: {w:?}");
        assert!(w.iter().all(|&x| x >= 0.0));
        assert!(j.iter().all(|&k| (k as usize) < s.skins[0].joints().len()));
        let n = Vec3::from(p.normals[v]);
        assert!((n.length() - 1.0).abs() < 1e-12);
    }
    assert!(p
        .triangles
        .iter()
        .flatten()
        .all(|&i| (i as usize) < p.vertex_count));
}

#[test]
fn every_bone_has_a_tube_around_it() {
    let s = walker().unwrap();
    let sk = &s.skeleton;
    let p = &s.meshes[0].primitives[0];
    let mut models = vec![Mat4::IDENTITY; sk.num_joints()];
    local_to_model(sk, sk.rest_pose(), Mat4::IDENTITY, &mut models).unwrap();
    let skin = &s.skins[0];
    let mut bones = 0;
    for (k, &j) in skin.joints().iter().enumerate() {
        let Some(c) = sk.children(j).next() else {
            continue;
        };
        // With several children (hips, chest) the tube runs to the first.
        let (a, b) = (models[j].w_axis.truncate(), models[c].w_axis.truncate());
        let axis = (b - a).normalize();
        let len = (b - a).length();
        let mid = (a + b) / 2.0;
        let mut radii = Vec::new();
        for v in 0..p.vertex_count {
            let (jj, _) = p.influences.vertex(v);
            if jj[0] as usize != k {
                continue;
            }
            let x = Vec3::from(p.positions[v]);
            let along = (x - a).dot(axis) / len;
            if (0.2..=0.8).contains(&along) {
                radii.push((x - a - axis * (x - a).dot(axis)).length());
            }
        }
        let name = sk.name(j).unwrap();
        assert!(
            radii.len() >= demo::SEGMENTS,
            "{name}: {} vertices",
            radii.len()
        );
        let r = radii[0];
        assert!((0.02..0.2).contains(&r), "{name}: radius {r}");
        assert!(
            radii.iter().all(|x| (x - r).abs() < 1e-9),
            "{name}: {radii:?}"
        );
        // The midpoint is inside: its tube's nearest vertex is about the radius away.
        let nearest = (0..p.vertex_count)
            .filter(|&v| p.influences.vertex(v).0[0] as usize == k)
            .map(|v| (Vec3::from(p.positions[v]) - mid).length())
            .fold(f64::INFINITY, f64::min);
        assert!(
            (nearest - r).abs() < 0.25 * r,
            "{name}: a vertex {nearest} from the midpoint"
        );
        bones += 1;
    }
    assert_eq!(bones, 16);
}

#[test]
fn the_keyed_walk_is_hermite() {
    let s = walker().unwrap();
    let keys = s.clip(demo::WALK_KEYS).unwrap();
    let hips = s.skeleton.find("hips").unwrap();
    let tr = keys.translation(hips).unwrap();
    assert_eq!(tr.interpolation(), Interpolation::CubicSpline);
    for j in 0..s.skeleton.num_joints() {
        if let Some(r) = keys.rotation(j) {
            assert_eq!(r.interpolation(), Interpolation::CubicSpline);
        }
    }
    assert_eq!(keys.duration(), demo::CYCLE * demo::CYCLES as f64);
}

#[test]
fn planted_feet_stay_put_in_stance_and_move_in_swing() {
    let s = walker().unwrap();
    let sk = &s.skeleton;
    let walk = s.clip(demo::WALK).unwrap();
    let frames = (walk.duration() * demo::FRAME_RATE).round() as usize;
    let times: Vec<f64> = (0..=frames).map(|i| i as f64 / demo::FRAME_RATE).collect();
    let phases = demo::stance_phases();
    assert_eq!(phases.len(), 5);
    for &(foot, _, start, end) in &phases {
        let f = sk.from_raw_index(foot).unwrap();
        let planted = world_at(sk, walk, f, start);
        assert!((planted.y - demo::ANKLE_HEIGHT).abs() < 1e-9, "{planted}");
        for &t in times.iter().filter(|&&t| t >= start && t <= end) {
            let d = (world_at(sk, walk, f, t) - planted).length();
            assert!(
                d < 1e-9,
                "{} at {t}: {d} from {planted}",
                sk.name(f).unwrap()
            );
        }
    }
    // In swing (the 40% of a cycle between stances) each foot travels most of a stride.
    for (foot, heel) in [("foot_l", 0.0), ("foot_r", 0.5)] {
        let f = sk.find(foot).unwrap();
        let (lift, strike) = (
            (heel + demo::STANCE) * demo::CYCLE,
            (heel + 1.0) * demo::CYCLE,
        );
        let d = world_at(sk, walk, f, strike) - world_at(sk, walk, f, lift);
        assert!(d.z > 0.5 * demo::SPEED * demo::CYCLE, "{foot}: {d}");
    }
}

#[test]
fn it_walks_forward() {
    let s = walker().unwrap();
    let sk = &s.skeleton;
    let walk = s.clip(demo::WALK).unwrap();
    let hips = sk.find("hips").unwrap();
    let (a, b) = (
        world_at(sk, walk, hips, 0.0),
        world_at(sk, walk, hips, walk.duration()),
    );
    let expected = demo::SPEED * walk.duration();
    assert!(((b - a).z - expected).abs() < 1e-9, "{a} to {b}");
    // Upright: the head stays above the hips all along.
    let head = sk.find("head").unwrap();
    for i in 0..=20 {
        let t = walk.duration() * i as f64 / 20.0;
        assert!(world_at(sk, walk, head, t).y > world_at(sk, walk, hips, t).y + 0.4);
    }
}

#[test]
fn the_same_scene_twice_is_bit_identical() {
    let (a, b) = (walker().unwrap(), walker().unwrap());
    assert_eq!(a.meshes, b.meshes);
    assert_eq!(a.skins, b.skins);
    assert_eq!(format!("{:?}", a.clips), format!("{:?}", b.clips));
}

#[test]
fn round_trips_through_glb() {
    let s = walker().unwrap();
    let dir = common::scratch("demo");
    let out = dir.join("walker.glb");
    let w = marey_io::save(&out, &s, &marey_io::SaveOptions::default()).unwrap();
    // The mesh has no source document to be written from, and says so.
    assert!(w.iter().any(|w| w.contains("1 mesh not written")), "{w:?}");
    let back = marey_io::load(&out).unwrap();
    assert_eq!(back.clips.len(), 2);
    let sk = &back.skeleton;
    let walk = back.clip(demo::WALK).unwrap();
    for name in ["hips", "foot_l", "hand_r"] {
        let (j0, j1) = (s.skeleton.find(name).unwrap(), sk.find(name).unwrap());
        for t in [0.0, 0.37, 1.21] {
            let d = world_at(&s.skeleton, s.clip(demo::WALK).unwrap(), j0, t)
                - world_at(sk, walk, j1, t);
            assert!(d.length() < 1e-5, "{name} at {t}: {d}");
        }
    }
    if let Some(v) = common::validator() {
        common::validate(&v, &out);
    }
}
