//! Centre-of-rotation skinning (Le and Hodgins 2016): the precomputed centres against the
//! paper's formula evaluated directly (every vertex against every triangle), and the method's
//! properties: one influence moves rigidly, equal rotations give linear blending, a 180° twist
//! keeps the cross-section (no candy wrapper), and a 90° bend does not bulge the way dual
//! quaternions do.
//!
//! ```text
//!   joint 0                  joint 1 (pivot at x = 1)
//!   |===========|============|=============|===========|
//!   x = 0       0.5          1             1.5         2
//!               weight of joint 1 rises 0 -> 1 (smoothstep)
//! ```

use marey::f64::deform::*;
use marey::f64::{Mat4, Quat, Vec3};
use std::f64::consts::PI;

const RING: usize = 32;
const RINGS: usize = 41;

/// A closed-ring cylinder of radius 1 along x in [0, 2], triangulated, two joints.
fn cylinder() -> RawMesh {
    let mut raw = RawMesh {
        influences_per_vertex: 2,
        ..RawMesh::default()
    };
    for i in 0..RINGS {
        let x = 2.0 * i as f64 / (RINGS - 1) as f64;
        let s = (x - 0.5).clamp(0.0, 1.0);
        let w1 = s * s * (3.0 - 2.0 * s);
        for k in 0..RING {
            let a = 2.0 * PI * k as f64 / RING as f64;
            raw.positions.push(Vec3::new(x, a.cos(), a.sin()));
            raw.normals.push(Vec3::new(0.0, a.cos(), a.sin()));
            raw.joints.extend([0, 1]);
            raw.weights.extend([1.0 - w1, w1]);
        }
    }
    for i in 0..RINGS as u32 - 1 {
        for k in 0..RING as u32 {
            let (a, b) = (i * RING as u32 + k, i * RING as u32 + (k + 1) % RING as u32);
            raw.indices
                .extend([a, b, a + RING as u32, b, b + RING as u32, a + RING as u32]);
        }
    }
    raw
}

fn built() -> SkinnedMesh {
    SkinnedMesh::from_raw(&cylinder(), 2)
        .unwrap()
        .0
        .with_centers_of_rotation(&CorOptions::default())
        .unwrap()
}

fn skin(mesh: &SkinnedMesh, method: Method, m: &[Mat4]) -> (Vec<Vec3>, Vec<Vec3>) {
    let pal = Palette::from_matrices(method, m).unwrap();
    let n = mesh.num_vertices();
    let (mut p, mut nr) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
    mesh.skin(&pal, &[], &mut p, &mut nr, &mut []).unwrap();
    (p, nr)
}

/// The paper's formula, every vertex against every triangle, no grouping, no rounding.
fn direct_centres(raw: &RawMesh, sigma: f64) -> Vec<Option<Vec3>> {
    let n = raw.positions.len();
    let w = |v: usize| [raw.weights[2 * v], raw.weights[2 * v + 1]];
    let sim = |a: [f64; 2], b: [f64; 2]| {
        let d = a[0] * b[1] - a[1] * b[0];
        a[0] * a[1] * b[0] * b[1] * (-d * d / (sigma * sigma)).exp()
    };
    (0..n)
        .map(|v| {
            let (mut num, mut den) = (Vec3::ZERO, 0.0);
            for t in raw.indices.chunks(3) {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
                let p = &raw.positions;
                let area = 0.5 * (p[b] - p[a]).cross(p[c] - p[a]).length();
                let wt = [0, 1].map(|j| (w(a)[j] + w(b)[j] + w(c)[j]) / 3.0);
                let s = sim(w(v), wt);
                num += (p[a] + p[b] + p[c]) / 3.0 * s * area;
                den += s * area;
            }
            (den > 0.0).then(|| num / den)
        })
        .collect()
}

#[test]
fn centres_match_the_formula() {
    let raw = cylinder();
    let mesh = built();
    let direct = direct_centres(&raw, 0.1);
    let mut compared = 0;
    for (v, (c, d)) in mesh.centers_of_rotation().iter().zip(&direct).enumerate() {
        match d {
            // Weight rounding to 1/1024 is the only difference.
            Some(d) => {
                assert!((*c - *d).length() < 2e-3, "vertex {v}: {c} vs {d}");
                compared += 1;
            }
            None => assert_eq!(*c, raw.positions[v], "vertex {v} keeps itself"),
        }
        // By symmetry every centre lies on the axis.
        assert!(
            c.y.abs() < 1e-9 && c.z.abs() < 1e-9 || d.is_none(),
            "vertex {v}: {c}"
        );
    }
    assert!(compared > 10 * RING);
    // A finer resolution gets closer.
    let (fine, _) = SkinnedMesh::from_raw(&raw, 2).unwrap();
    let fine = fine
        .with_centers_of_rotation(&CorOptions {
            sigma: 0.1,
            resolution: 1 << 20,
        })
        .unwrap();
    for (c, d) in fine.centers_of_rotation().iter().zip(&direct) {
        if let Some(d) = d {
            assert!((*c - *d).length() < 1e-5);
        }
    }
}

#[test]
fn one_influence_moves_rigidly() {
    let raw = RawMesh {
        positions: (0..12)
            .map(|i| Vec3::new(i as f64, 1.0, -0.5 * i as f64))
            .collect(),
        normals: vec![Vec3::Y; 12],
        influences_per_vertex: 1,
        joints: (0..12).map(|i| i % 3).collect(),
        weights: vec![1.0; 12],
        indices: (0..10).flat_map(|i| [i, i + 1, i + 2]).collect(),
        ..RawMesh::default()
    };
    let mesh = SkinnedMesh::from_raw(&raw, 3).unwrap().0;
    let mesh = mesh
        .with_centers_of_rotation(&CorOptions::default())
        .unwrap();
    for scale in [Vec3::ONE, Vec3::new(2.0, 0.5, 1.5)] {
        let m: Vec<Mat4> = (0..3)
            .map(|k| {
                Mat4::from_rotation_translation(
                    Quat::from_axis_angle(
                        Vec3::new(1.0, k as f64, 2.0).normalize(),
                        1.0 + k as f64,
                    ),
                    Vec3::new(k as f64, 1.0, 2.0),
                ) * Mat4::from_scale(scale)
            })
            .collect();
        let (p, n) = skin(&mesh, Method::CenterOfRotation, &m);
        for v in 0..12 {
            let mk = m[v % 3];
            assert!((p[v] - mk.transform_point3(raw.positions[v])).length() < 1e-12);
            let nn = mk
                .inverse()
                .transpose()
                .transform_vector3(Vec3::Y)
                .normalize();
            assert!((n[v] - nn).length() < 1e-12);
        }
    }
}

#[test]
fn equal_rotations_equal_lbs() {
    let mesh = built();
    let q = Quat::from_axis_angle(Vec3::new(0.3, -1.0, 0.2).normalize(), 2.0);
    let m = [
        Mat4::from_rotation_translation(q, Vec3::new(1.0, 2.0, 3.0)),
        Mat4::from_rotation_translation(q, Vec3::new(-1.0, 0.5, 0.0)),
    ];
    let (lp, ln) = skin(&mesh, Method::Linear, &m);
    let (cp, cn) = skin(&mesh, Method::CenterOfRotation, &m);
    for v in 0..mesh.num_vertices() {
        assert!((lp[v] - cp[v]).length() < 1e-12 && (ln[v] - cn[v]).length() < 1e-12);
    }
}

fn ring_area(p: &[Vec3], i: usize) -> f64 {
    let ring = &p[i * RING..(i + 1) * RING];
    let c = ring.iter().copied().sum::<Vec3>() / RING as f64;
    // The ring is planar; its vector area is half the sum of the cross products about c.
    let mut a = Vec3::ZERO;
    for k in 0..RING {
        a += (ring[k] - c).cross(ring[(k + 1) % RING] - c);
    }
    0.5 * a.length()
}

#[test]
fn no_candy_wrapper() {
    let mesh = built();
    let m = [Mat4::IDENTITY, Mat4::from_rotation_x(PI)];
    let rest = ring_area(mesh.positions(), RINGS / 2);
    let (lbs, _) = skin(&mesh, Method::Linear, &m);
    let (cor, _) = skin(&mesh, Method::CenterOfRotation, &m);
    assert!(ring_area(&lbs, RINGS / 2) < 0.1 * rest);
    for i in 0..RINGS {
        let a = ring_area(&cor, i);
        assert!(
            (a - rest).abs() < 1e-9 * rest,
            "ring {i}: area {a}, rest {rest}"
        );
    }
}

/// Distance from `p` to the segment `a`-`b`.
fn to_segment(p: Vec3, a: Vec3, b: Vec3) -> f64 {
    let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    (p - (a + (b - a) * t)).length()
}

/// How far the surface pokes out of the ideal bent tube: the largest distance of a vertex from
/// the bent bone (segment 0 -> pivot -> the rotated second bone) minus the radius 1; and how far
/// it sinks in: the smallest such distance.
fn bulge(p: &[Vec3], pivot: Vec3, end: Vec3) -> (f64, f64) {
    let d = p
        .iter()
        .map(|&v| to_segment(v, Vec3::ZERO, pivot).min(to_segment(v, pivot, end)));
    let (mut hi, mut lo) = (f64::MIN, f64::MAX);
    for x in d {
        hi = hi.max(x - 1.0);
        lo = lo.min(x - 1.0);
    }
    (hi, lo)
}

#[test]
fn bend_without_bulge() {
    // 90° about z through the pivot (1, 0, 0).
    let mesh = built();
    let pivot = Vec3::X;
    let r = Mat4::from_translation(pivot)
        * Mat4::from_rotation_z(PI / 2.0)
        * Mat4::from_translation(-pivot);
    let m = [Mat4::IDENTITY, r];
    let end = r.transform_point3(Vec3::new(2.0, 0.0, 0.0));
    let (lbs, _) = skin(&mesh, Method::Linear, &m);
    let (dqs, _) = skin(&mesh, Method::DualQuat, &m);
    let (cor, _) = skin(&mesh, Method::CenterOfRotation, &m);
    let (l, d, c) = (
        bulge(&lbs, pivot, end),
        bulge(&dqs, pivot, end),
        bulge(&cor, pivot, end),
    );
    println!("bulge (out, in) LBS {l:?} DQS {d:?} CoR {c:?}");
    // DQS turns every vertex about the joint: the outer side of the elbow swells out of the tube.
    // (Measured here: LBS 0.002, DQS 0.034, CoR 0.021 of the radius.)
    assert!(d.0 > 0.03, "DQS bulge {d:?}");
    // CoR bulges clearly less: its rings turn about centres inside the limb that follow linear
    // blending, not about the joint...
    assert!(c.0 < 0.7 * d.0, "CoR bulge {c:?}, DQS {d:?}");
    // ... and loses less than linear blending on the inside of the bend.
    assert!(c.1 > l.1, "CoR {c:?} LBS {l:?}");
}

/// The 4-influence fast paths (taken when no tangents are asked) and the general per-vertex
/// path (taken with tangents) agree, for every method, with and without morph targets, on a
/// mesh whose vertex count is not a multiple of 4.
#[test]
fn fast_paths_match_the_general_path() {
    let mut raw = cylinder();
    raw.positions.truncate(RING * 20 + 3);
    raw.normals.truncate(RING * 20 + 3);
    let n = raw.positions.len();
    raw.indices.retain(|_| false);
    for v in 0..n as u32 - 2 {
        raw.indices.extend([v, v + 1, v + 2]);
    }
    raw.influences_per_vertex = 4;
    raw.joints = (0..n)
        .flat_map(|v| [v % 5, (v + 1) % 5, (v + 3) % 5, (v + 4) % 5].map(|j| j as u32))
        .collect();
    raw.weights = (0..n)
        .flat_map(|v| [0.5, 0.1 + 0.01 * (v % 7) as f64, 0.2, 0.05])
        .collect();
    raw.tangents = vec![marey::f64::Vec4::new(0.0, 0.0, 1.0, -1.0); n];
    raw.morph_targets.push(MorphTarget {
        positions: (0..n)
            .map(|v| Vec3::new(0.0, 0.01 * v as f64, 0.0))
            .collect(),
        normals: vec![Vec3::new(0.1, 0.0, 0.0); n],
        tangents: vec![],
    });
    let mesh = SkinnedMesh::from_raw(&raw, 5).unwrap().0;
    let mesh = mesh
        .with_centers_of_rotation(&CorOptions::default())
        .unwrap();
    let m: Vec<Mat4> = (0..5)
        .map(|k| {
            Mat4::from_rotation_translation(
                Quat::from_axis_angle(
                    Vec3::new(1.0, 0.5 * k as f64, -1.0).normalize(),
                    0.7 * k as f64 + 2.5,
                ),
                Vec3::new(0.2 * k as f64, -1.0, 0.5),
            )
        })
        .collect();
    for method in [Method::Linear, Method::DualQuat, Method::CenterOfRotation] {
        let pal = Palette::from_matrices(method, &m).unwrap();
        assert!(!pal.has_stretch(), "rigid matrices: the fast paths apply");
        for w in [&[][..], &[0.7][..]] {
            let (mut p1, mut n1) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
            let (mut p2, mut n2, mut t2) = (
                vec![Vec3::ZERO; n],
                vec![Vec3::ZERO; n],
                vec![marey::f64::Vec4::ZERO; n],
            );
            mesh.skin(&pal, w, &mut p1, &mut n1, &mut []).unwrap();
            mesh.skin(&pal, w, &mut p2, &mut n2, &mut t2).unwrap();
            for v in 0..n {
                assert!(
                    (p1[v] - p2[v]).length() < 1e-12,
                    "{method:?} {w:?} vertex {v}: {} {}",
                    p1[v],
                    p2[v]
                );
                assert!(
                    (n1[v] - n2[v]).length() < 1e-12,
                    "{method:?} {w:?} vertex {v} normal"
                );
            }
        }
    }
}
