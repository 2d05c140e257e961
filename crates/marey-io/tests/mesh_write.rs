//! Posed meshes to glTF (`save_deformed`, behind `marey skin --out`): posed surfaces of the real
//! files written, read back by marey's reader (the same vertices in single precision, the same
//! triangles), checked by the Khronos glTF-Validator (no errors, no warnings) when `node` and
//! tests/validator/node_modules exist, and every invalid input refused.
mod common;

use std::path::Path;

use marey::f64::deform::Method;
use marey::f64::Vec3;
use marey_io::PosedPrimitive;

use common::{validate, validator};

/// Every surface of `scene` posed at `t` of `clip`: (node, primitive, positions, normals).
type Posed = (usize, usize, Vec<Vec3>, Vec<Vec3>, Vec<[u32; 3]>);

fn pose(s: &marey_io::Scene, clip: usize, t: f64) -> Vec<Posed> {
    let mut posed = Vec::new();
    for surf in s.surfaces().unwrap() {
        let v = surf.mesh.num_vertices();
        let mut p = vec![Vec3::ZERO; v];
        let mut n = vec![Vec3::ZERO; if surf.mesh.normals().is_empty() { 0 } else { v }];
        surf.deform_times(
            &s.skeleton,
            Some(&s.clips[clip]),
            &[t],
            Method::DualQuat,
            &mut p,
            &mut n,
        )
        .unwrap();
        posed.push((
            surf.node,
            surf.primitive,
            p,
            n,
            surf.mesh.triangles().to_vec(),
        ));
    }
    posed
}

fn prims(posed: &[Posed]) -> Vec<PosedPrimitive<'_>> {
    posed
        .iter()
        .map(|(node, primitive, p, n, _)| PosedPrimitive {
            node: *node,
            primitive: *primitive,
            positions: p,
            normals: n,
        })
        .collect()
}

#[test]
fn posed_surfaces_round_trip_and_validate() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = common::scratch("mesh-write");
    for (f, clip, t) in [
        ("khronos-sample-models/via-bevy/Fox.glb", "Walk", 0.5),
        (
            "khronos-sample-models/via-bevy/MorphStressTest.gltf",
            "TheWave",
            1.0,
        ),
        (
            "khronos-sample-models/via-ozz-animation/cesium_man.gltf",
            "0",
            0.8,
        ),
        ("other-gltf/raylib/robot.glb", "0", 0.3),
        (
            "khronos-sample-models/via-raylib/rigged_figure.glb",
            "0",
            0.6,
        ),
    ] {
        let s = marey_io::load(data.join(f)).unwrap_or_else(|e| panic!("{e}"));
        let posed = pose(&s, s.find_clip(clip).unwrap(), t);
        let out = dir.join(format!("{}.glb", f.rsplit('/').next().unwrap()));
        marey_io::save_deformed(&out, &s, &[(t, prims(&posed))], &Default::default()).unwrap();
        let back = marey_io::load(&out).unwrap_or_else(|e| panic!("{e}"));
        // One mesh per drawing node, its primitives in order.
        let got: Vec<&marey_io::Primitive> =
            back.meshes.iter().flat_map(|m| &m.primitives).collect();
        assert_eq!(got.len(), posed.len(), "{f}");
        for (q, (_, _, p, n, t)) in got.iter().zip(&posed) {
            assert_eq!(&q.triangles, t);
            for (a, b) in q.positions.iter().zip(p) {
                assert_eq!(*a, b.to_array().map(|x| f64::from(x as f32)));
            }
            assert_eq!(q.normals.len(), n.len());
            assert!(!q.is_skinned());
            assert_eq!(q.morph_targets, 0);
        }
        if let Some(v) = validator() {
            let issues = validate(&v, &out);
            assert_eq!(issues["numWarnings"], 0, "{f}: {issues}");
        }
    }
}

#[test]
fn invalid_posed_meshes_are_refused() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let s = marey_io::load(data.join("khronos-sample-models/via-ozz-animation/cesium_man.gltf"))
        .unwrap();
    let posed = pose(&s, 0, 0.5);
    let (node, primitive, p, n, _) = &posed[0];
    let mut nan = p.clone();
    nan[7].y = f64::NAN;
    let out = Path::new("out.glb");
    let cases: [(PosedPrimitive<'_>, &str); 4] = [
        (
            PosedPrimitive {
                node: *node,
                primitive: *primitive,
                positions: &p[1..],
                normals: &[],
            },
            "3272 posed positions and 0 normals, expected 3273",
        ),
        (
            PosedPrimitive {
                node: *node,
                primitive: *primitive,
                positions: p,
                normals: &n[..2],
            },
            "2 normals",
        ),
        (
            PosedPrimitive {
                node: 0,
                primitive: 0,
                positions: p,
                normals: n,
            },
            "node 0: draws no mesh",
        ),
        (
            PosedPrimitive {
                node: *node,
                primitive: *primitive,
                positions: &nan,
                normals: &[],
            },
            "not finite",
        ),
    ];
    for (m, want) in cases {
        let e = marey_io::save_deformed(out, &s, &[(0.0, vec![m])], &Default::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("out.glb: frame 0, node") && e.contains(want),
            "{e}"
        );
    }
    assert!(!out.exists());
    // Frame times must increase, in single precision too.
    let e = marey_io::save_deformed(
        out,
        &s,
        &[(0.5, prims(&posed)), (0.5 + 1e-9, prims(&posed))],
        &Default::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("not increasing in single precision"), "{e}");
    // A scene that did not come from glTF has no document to write from.
    let bvh = marey_io::load(data.join("bvh/bvh-toolbox/walk01.bvh")).unwrap();
    let e = marey_io::save_deformed(out, &bvh, &[], &Default::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("has none"), "{e}");
}
