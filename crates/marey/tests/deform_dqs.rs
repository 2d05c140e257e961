//! Dual quaternion skinning: its defining properties, the candy wrapper, and scale handling.
//!
//! The candy-wrapper scene: a cylinder of radius 1 along x from 0 to 2, two joints, the second's
//! weight rising linearly from 0 at x = 0.5 to 1 at x = 1.5; the second joint twists 180° about
//! the cylinder's axis.
//!
//! ```text
//!   joint 0 (rest)            joint 1 (twist 180° about x)
//!   |======================|======================|
//!   x = 0       0.5        1         1.5          2
//!               weight 1 rises 0 -> 1
//! ```

use marey::f64::deform::*;
use marey::f64::{Mat4, Quat, Vec3};
use std::f64::consts::PI;

const RING: usize = 64;

/// Rings of `RING` vertices at `rings` stations along x; normals point outward.
fn cylinder(rings: usize) -> RawMesh {
    let mut raw = RawMesh {
        influences_per_vertex: 2,
        ..RawMesh::default()
    };
    for i in 0..rings {
        let x = 2.0 * i as f64 / (rings - 1) as f64;
        let w1 = ((x - 0.5) / 1.0).clamp(0.0, 1.0);
        for k in 0..RING {
            let a = 2.0 * PI * k as f64 / RING as f64;
            raw.positions.push(Vec3::new(x, a.cos(), a.sin()));
            raw.normals.push(Vec3::new(0.0, a.cos(), a.sin()));
            raw.joints.extend([0, 1]);
            raw.weights.extend([1.0 - w1, w1]);
        }
    }
    raw
}

/// The area of ring `i` projected on the yz-plane (shoelace formula).
fn ring_area(p: &[Vec3], i: usize) -> f64 {
    let ring = &p[i * RING..(i + 1) * RING];
    let mut a = 0.0;
    for k in 0..RING {
        let (u, v) = (ring[k], ring[(k + 1) % RING]);
        a += u.y * v.z - v.y * u.z;
    }
    0.5 * a.abs()
}

fn skin(mesh: &SkinnedMesh, method: Method, m: &[Mat4]) -> (Vec<Vec3>, Vec<Vec3>) {
    let pal = Palette::from_matrices(method, m).unwrap();
    let n = mesh.num_vertices();
    let (mut p, mut nr) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
    let normals = if mesh.normals().is_empty() {
        &mut [][..]
    } else {
        &mut nr[..]
    };
    mesh.skin(&pal, &[], &mut p, normals, &mut []).unwrap();
    (p, nr)
}

fn close(a: &[Vec3], b: &[Vec3], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (*x - *y).length() < tol)
}

#[test]
fn candy_wrapper_keeps_its_area() {
    let rings = 21;
    let (mesh, _) = SkinnedMesh::from_raw(&cylinder(rings), 2).unwrap();
    // The twist about the cylinder's own axis: the pivot is on it, so no translation.
    let m = [Mat4::IDENTITY, Mat4::from_rotation_x(PI)];
    let rest = ring_area(mesh.positions(), 10);
    let (lbs, _) = skin(&mesh, Method::Linear, &m);
    let (dqs, dn) = skin(&mesh, Method::DualQuat, &m);
    // The middle ring (x = 1, weights 1/2, 1/2): LBS blends I and Rx(π) into diag(1, 0, 0).
    assert!(
        ring_area(&lbs, 10) < 0.1 * rest,
        "LBS area {}",
        ring_area(&lbs, 10)
    );
    assert!(ring_area(&lbs, 10) < 1e-12);
    // DQS rotates every ring rigidly, so every ring keeps its area exactly.
    for i in 0..rings {
        let a = ring_area(&dqs, i);
        assert!(
            (a - rest).abs() < 1e-9 * rest,
            "ring {i}: DQS area {a}, rest {rest}"
        );
        let x = 2.0 * i as f64 / (rings - 1) as f64;
        let w1 = (x - 0.5).clamp(0.0, 1.0);
        // DLB: the normalised blend of the quaternions of I and Rx(π) (not a slerp).
        let q = Quat::from_xyzw(w1, 0.0, 0.0, 1.0 - w1).normalize();
        for k in 0..RING {
            let v = i * RING + k;
            assert!(
                (dqs[v] - q * mesh.positions()[v]).length() < 1e-9,
                "ring {i} vertex {k}"
            );
            assert!((dn[v] - q * mesh.normals()[v]).length() < 1e-9);
        }
    }
}

#[test]
fn candy_wrapper_f32() {
    use marey::f32::deform as d;
    use marey::f32::{Mat4, Vec3};
    let raw = cylinder(21);
    let raw = d::RawMesh {
        positions: raw.positions.iter().map(|p| p.as_vec3()).collect(),
        influences_per_vertex: 2,
        joints: raw.joints.clone(),
        weights: raw.weights.iter().map(|&w| w as f32).collect(),
        ..d::RawMesh::default()
    };
    let (mesh, _) = d::SkinnedMesh::from_raw(&raw, 2).unwrap();
    let m = [Mat4::IDENTITY, Mat4::from_rotation_x(std::f32::consts::PI)];
    let n = mesh.num_vertices();
    let area = |method| {
        let pal = d::Palette::from_matrices(method, &m).unwrap();
        let mut p = vec![Vec3::ZERO; n];
        mesh.skin(&pal, &[], &mut p, &mut [], &mut []).unwrap();
        let p64: Vec<_> = p.iter().map(|v| v.as_dvec3()).collect();
        ring_area(&p64, 10)
    };
    let rest = ring_area(&cylinder(21).positions, 10);
    assert!(area(d::Method::Linear) < 0.1 * rest);
    assert!((area(d::Method::DualQuat) - rest).abs() < 1e-5 * rest);
}

/// Random rigid matrices from a fixed list of axes and angles.
fn rigid(k: usize) -> Mat4 {
    let axis = Vec3::new(1.0 + k as f64, -2.0 + 0.5 * k as f64, 0.7).normalize();
    Mat4::from_rotation_translation(
        Quat::from_axis_angle(axis, 0.4 + 0.9 * k as f64),
        Vec3::new(0.3 * k as f64, -1.0, 2.0 - k as f64),
    )
}

fn random_mesh(joints: &[u32], weights: &[f64], width: usize) -> SkinnedMesh {
    let n = weights.len() / width;
    let raw = RawMesh {
        positions: (0..n)
            .map(|i| Vec3::new(i as f64 * 0.1, (i as f64).sin(), -0.5))
            .collect(),
        normals: (0..n)
            .map(|i| Vec3::new(1.0, (i as f64).cos(), 0.3).normalize())
            .collect(),
        influences_per_vertex: width,
        joints: joints.to_vec(),
        weights: weights.to_vec(),
        ..RawMesh::default()
    };
    SkinnedMesh::from_raw(&raw, 6).unwrap().0
}

#[test]
fn one_joint_moves_rigidly_and_equals_lbs() {
    let m: Vec<Mat4> = (0..6).map(rigid).collect();
    let joints: Vec<u32> = (0..30).map(|i| i % 6).collect();
    let mesh = random_mesh(&joints, &[1.0; 30], 1);
    let (lp, ln) = skin(&mesh, Method::Linear, &m);
    let (dp, dn) = skin(&mesh, Method::DualQuat, &m);
    assert!(close(&lp, &dp, 1e-12) && close(&ln, &dn, 1e-12));
    for v in 0..30 {
        let mj = m[v % 6];
        assert!((dp[v] - mj.transform_point3(mesh.positions()[v])).length() < 1e-12);
        assert!((dn[v] - mj.transform_vector3(mesh.normals()[v])).length() < 1e-12);
    }
}

#[test]
fn equal_rotations_equal_lbs() {
    let q = Quat::from_axis_angle(Vec3::new(0.2, 1.0, -0.4).normalize(), 2.5);
    let m: Vec<Mat4> = (0..6)
        .map(|k| {
            Mat4::from_rotation_translation(q, Vec3::new(k as f64, 2.0 - k as f64, 0.5 * k as f64))
        })
        .collect();
    let joints: Vec<u32> = (0..60).map(|i| (i * 7 % 6) as u32).collect();
    let weights: Vec<f64> = (0..60).map(|i| 0.1 + (i % 4) as f64).collect();
    let mesh = random_mesh(&joints, &weights, 3);
    let (lp, ln) = skin(&mesh, Method::Linear, &m);
    let (dp, dn) = skin(&mesh, Method::DualQuat, &m);
    assert!(close(&lp, &dp, 1e-12) && close(&ln, &dn, 1e-12));
}

#[test]
fn antipodal_rotations_take_the_short_way() {
    // +170° and -170° about z: the short way between them passes through 180°.
    let m = [
        Mat4::from_rotation_z(170f64.to_radians()),
        Mat4::from_rotation_z(-170f64.to_radians()),
        Mat4::IDENTITY,
        Mat4::IDENTITY,
        Mat4::IDENTITY,
        Mat4::IDENTITY,
    ];
    let raw = RawMesh {
        positions: vec![Vec3::X],
        influences_per_vertex: 2,
        joints: vec![0, 1],
        weights: vec![0.5, 0.5],
        ..RawMesh::default()
    };
    let (mesh, _) = SkinnedMesh::from_raw(&raw, 6).unwrap();
    let (p, _) = skin(&mesh, Method::DualQuat, &m);
    assert!(
        (p[0] - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-12,
        "{}",
        p[0]
    );
    // The same with the second quaternion's sign flipped by a 360° turn: nothing changes.
    let m2 = [
        m[0],
        Mat4::from_rotation_z((360.0f64 - 170.0).to_radians()),
        m[2],
        m[3],
        m[4],
        m[5],
    ];
    let (p2, _) = skin(&mesh, Method::DualQuat, &m2);
    assert!((p2[0] - p[0]).length() < 1e-12);
}

#[test]
fn scale_by_two_phase_skinning() {
    let joints: Vec<u32> = (0..60).map(|i| (i * 5 % 6) as u32).collect();
    let weights: Vec<f64> = (0..60).map(|i| 0.1 + (i % 3) as f64).collect();
    let mesh = random_mesh(&joints, &weights, 3);
    // Rigid palettes skip the first phase; scaled ones do not.
    assert!(
        !Palette::from_matrices(Method::DualQuat, &(0..6).map(rigid).collect::<Vec<_>>())
            .unwrap()
            .has_stretch()
    );
    // 1. Scale and shear only (no rotation): the rigid parts are translations, and DQS is the
    // linear blend of the stretches plus the blend of translations: LBS exactly.
    let m: Vec<Mat4> = (0..6)
        .map(|k| {
            let s = Mat4::from_scale(Vec3::new(1.0 + 0.3 * k as f64, 0.5, 2.0 - 0.2 * k as f64));
            let mut shear = Mat4::IDENTITY;
            shear.y_axis.x = 0.1 * k as f64;
            Mat4::from_translation(Vec3::new(k as f64, 0.0, 1.0)) * shear * s
        })
        .collect();
    // (shear * scale has a rotational polar factor, so compare with the ideal split instead:)
    let pal = Palette::from_matrices(Method::DualQuat, &m).unwrap();
    assert!(pal.has_stretch());
    for (mk, dq) in m.iter().zip(pal.rigid_parts()) {
        // M = [R | t] S with S = Rᵀ A symmetric positive definite (the polar factor).
        let a = marey::f64::Mat3::from_mat4(*mk);
        let r = marey::f64::Mat3::from_quat(dq.rotation());
        let s = r.transpose() * a;
        assert!(
            (s - s.transpose())
                .to_cols_array()
                .iter()
                .all(|x| x.abs() < 1e-9),
            "{s}"
        );
        assert!((dq.translation() - mk.w_axis.truncate()).length() < 1e-12);
    }
    // 2. One joint with scale, shear and rotation: exactly M v, normals by the inverse transpose.
    let one = random_mesh(&(0..10).map(|i| i % 6).collect::<Vec<_>>(), &[1.0; 10], 1);
    let m2: Vec<Mat4> = (0..6).map(|k| rigid(k) * m[k]).collect();
    let (dp, dn) = skin(&one, Method::DualQuat, &m2);
    for v in 0..10 {
        let mk = m2[v % 6];
        assert!((dp[v] - mk.transform_point3(one.positions()[v])).length() < 1e-10);
        let n = mk
            .inverse()
            .transpose()
            .transform_vector3(one.normals()[v])
            .normalize();
        assert!((dn[v] - n).length() < 1e-10);
    }
    // 3. Every joint with the same rotation and stretch, different translations: LBS.
    let st = Mat4::from_scale(Vec3::new(2.0, 0.5, 1.5));
    let q = Quat::from_rotation_y(1.0);
    let m3: Vec<Mat4> = (0..6)
        .map(|k| Mat4::from_rotation_translation(q, Vec3::new(k as f64, 1.0, -(k as f64))) * st)
        .collect();
    let (lp, ln) = skin(&mesh, Method::Linear, &m3);
    let (dp, dn) = skin(&mesh, Method::DualQuat, &m3);
    assert!(close(&lp, &dp, 1e-10) && close(&ln, &dn, 1e-10));
    // 4. A uniformly scaled candy wrapper keeps its (scaled) area.
    let (cyl, _) = SkinnedMesh::from_raw(&cylinder(21), 2).unwrap();
    let s2 = Mat4::from_scale(Vec3::splat(2.0));
    let (p, _) = skin(
        &cyl,
        Method::DualQuat,
        &[s2, Mat4::from_rotation_x(PI) * s2],
    );
    let rest = ring_area(cyl.positions(), 10);
    assert!((ring_area(&p, 10) - 4.0 * rest).abs() < 1e-9 * rest);
}
