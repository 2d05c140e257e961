//! Morph targets: weights 0 give the base mesh, weight 1 base + delta, the result is affine in
//! the weights, morphing happens before skinning, and weights can come from a clip's morph track.

use marey::f64::anim::*;
use marey::f64::deform::*;
use marey::f64::{Mat4, Quat, Vec3, Vec4};

/// Four vertices, two joints, two targets: the first moves positions and normals, the second
/// positions and tangents.
fn mesh() -> RawMesh {
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.5)];
    RawMesh {
        normals: vec![Vec3::Z; 4],
        tangents: vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 4],
        influences_per_vertex: 2,
        joints: vec![0, 1, 0, 1, 1, 0, 1, 0],
        weights: vec![1.0, 0.0, 0.7, 0.3, 0.5, 0.5, 0.9, 0.1],
        morph_targets: vec![
            MorphTarget {
                positions: vec![
                    Vec3::new(0.0, 0.0, 1.0),
                    Vec3::ZERO,
                    Vec3::new(0.5, 0.0, 0.0),
                    Vec3::Y,
                ],
                normals: vec![Vec3::new(0.5, 0.0, 0.0); 4],
                tangents: vec![],
            },
            MorphTarget {
                positions: vec![
                    Vec3::X,
                    Vec3::new(0.0, 2.0, 0.0),
                    Vec3::ZERO,
                    Vec3::new(0.1, 0.2, 0.3),
                ],
                normals: vec![],
                tangents: vec![Vec3::new(0.0, 1.0, 0.0); 4],
            },
        ],
        positions,
        ..RawMesh::default()
    }
}

fn run(
    m: &SkinnedMesh,
    method: Method,
    mats: &[Mat4],
    w: &[f64],
) -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec4>) {
    let pal = Palette::from_matrices(method, mats).unwrap();
    let (mut p, mut n, mut t) = (
        vec![Vec3::ZERO; 4],
        vec![Vec3::ZERO; 4],
        vec![Vec4::ZERO; 4],
    );
    m.skin(&pal, w, &mut p, &mut n, &mut t).unwrap();
    (p, n, t)
}

fn mats() -> [Mat4; 2] {
    [
        Mat4::from_rotation_translation(Quat::from_rotation_y(0.3), Vec3::new(1.0, 0.0, 0.0)),
        Mat4::from_rotation_translation(Quat::from_rotation_x(-1.1), Vec3::new(0.0, 2.0, 0.0)),
    ]
}

#[test]
fn zero_weights_give_the_base() {
    let raw = mesh();
    let (m, _) = SkinnedMesh::from_raw(&raw, 2).unwrap();
    for method in [Method::Linear, Method::DualQuat] {
        assert_eq!(
            run(&m, method, &mats(), &[0.0, 0.0]),
            run(&m, method, &mats(), &[])
        );
    }
    let mut p = vec![Vec3::ZERO; 4];
    m.morph(&[0.0, 0.0], &mut p, &mut [], &mut []).unwrap();
    assert_eq!(p, raw.positions);
}

#[test]
fn weight_one_gives_base_plus_delta_and_is_affine() {
    let raw = mesh();
    let (m, _) = SkinnedMesh::from_raw(&raw, 2).unwrap();
    let morphed = |w: [f64; 2]| {
        let (mut p, mut n, mut t) = (
            vec![Vec3::ZERO; 4],
            vec![Vec3::ZERO; 4],
            vec![Vec4::ZERO; 4],
        );
        m.morph(&w, &mut p, &mut n, &mut t).unwrap();
        (p, n, t)
    };
    let (p, n, t) = morphed([1.0, 0.0]);
    for v in 0..4 {
        assert_eq!(p[v], raw.positions[v] + raw.morph_targets[0].positions[v]);
        assert!((n[v] - Vec3::new(0.5, 0.0, 1.0).normalize()).length() < 1e-15);
        assert_eq!(t[v], raw.tangents[v]);
    }
    let (_, _, t) = morphed([0.0, 1.0]);
    assert!(
        (t[0]
            - Vec4::new(1.0, 1.0, 0.0, 0.0)
                .normalize()
                .truncate()
                .extend(1.0))
        .length()
            < 1e-15
    );
    // Affine in the weights: p(a) - p(0) is linear.
    let base = morphed([0.0, 0.0]).0;
    let (a, b) = ([0.3, -0.7], [1.2, 0.4]);
    let (pa, pb, pab) = (
        morphed(a).0,
        morphed(b).0,
        morphed([a[0] + b[0], a[1] + b[1]]).0,
    );
    for v in 0..4 {
        let lin = (pa[v] - base[v]) + (pb[v] - base[v]);
        assert!((pab[v] - base[v] - lin).length() < 1e-14);
        let direct = raw.positions[v]
            + raw.morph_targets[0].positions[v] * a[0]
            + raw.morph_targets[1].positions[v] * a[1];
        assert!((pa[v] - direct).length() < 1e-15);
    }
}

#[test]
fn morphing_happens_before_skinning() {
    let raw = mesh();
    let (m, _) = SkinnedMesh::from_raw(&raw, 2).unwrap();
    let w = [0.6, -0.25];
    // Reference: morph the rest mesh by hand, then skin a mesh without targets.
    let mut pre = raw.clone();
    pre.morph_targets.clear();
    m.morph(&w, &mut pre.positions, &mut pre.normals, &mut pre.tangents)
        .unwrap();
    let (pm, _) = SkinnedMesh::from_raw(&pre, 2).unwrap();
    for method in [Method::Linear, Method::DualQuat] {
        let (a, b) = (run(&m, method, &mats(), &w), run(&pm, method, &mats(), &[]));
        for v in 0..4 {
            assert!((a.0[v] - b.0[v]).length() < 1e-14, "{method:?}");
            assert!((a.1[v] - b.1[v]).length() < 1e-14, "{method:?}");
            assert!((a.2[v] - b.2[v]).length() < 1e-14, "{method:?}");
        }
    }
}

#[test]
fn animated_weights_from_a_clip() {
    // One joint; the morph track of node 0 goes from (0, 1) to (1, 0) over 2 s.
    let mut rs = RawSkeleton::default();
    rs.joints.push(RawJoint::new("root"));
    let (skeleton, _) = Skeleton::from_raw(&rs).unwrap();
    let raw_clip = RawClip {
        weights: vec![RawMorphTrack {
            node: 0,
            interpolation: Interpolation::Linear,
            times: vec![0.0, 2.0],
            count: 2,
            values: vec![0.0, 1.0, 1.0, 0.0],
        }],
        ..RawClip::default()
    };
    let (clip, _) = Clip::from_raw(&raw_clip, &skeleton).unwrap();
    let mut raw = mesh();
    raw.influences_per_vertex = 0;
    raw.joints.clear();
    raw.weights.clear();
    let (m, _) = SkinnedMesh::from_raw(&raw, 1).unwrap();
    let mut w = [0.0; 2];
    let mut frames = vec![];
    for f in 0..5 {
        let t = 0.5 * f as f64;
        clip.morph_tracks()[0].sample(t, &mut w).unwrap();
        assert!((w[0] - t / 2.0).abs() < 1e-15 && (w[1] - (1.0 - t / 2.0)).abs() < 1e-15);
        frames.extend_from_slice(&w);
    }
    // Five frames at once, an unskinned mesh under a node matrix (the single palette joint).
    let node = Mat4::from_translation(Vec3::new(0.0, 0.0, -3.0));
    let mut p = vec![Vec3::ZERO; 20];
    skin_frames(
        &m,
        Method::Linear,
        &[node; 5],
        &frames,
        &mut p,
        &mut [],
        &mut [],
    )
    .unwrap();
    for f in 0..5 {
        let mut q = vec![Vec3::ZERO; 4];
        m.morph(&frames[2 * f..2 * f + 2], &mut q, &mut [], &mut [])
            .unwrap();
        for v in 0..4 {
            assert!((p[4 * f + v] - node.transform_point3(q[v])).length() < 1e-15);
        }
    }
}
