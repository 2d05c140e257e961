//! Static meshes to .glb (`static_meshes_to_glb`, behind `marey skin --out FILE.glb`): posed
//! surfaces of the real files written, read back by marey's reader (the same vertices in single
//! precision, the same triangles), checked by the Khronos glTF-Validator (no errors, no warnings)
//! when `node` and tests/validator/node_modules exist, and every invalid input refused.
mod common;

use std::path::Path;

use marey::f64::deform::Method;
use marey::f64::Vec3;
use marey_io::{static_meshes_to_glb, StaticMesh};

use common::{validate, validator};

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
    ] {
        let s = marey_io::load(data.join(f)).unwrap_or_else(|e| panic!("{e}"));
        let clip = &s.clips[s.find_clip(clip).unwrap()];
        let mut posed = Vec::new();
        for surf in s.surfaces().unwrap() {
            let v = surf.mesh.num_vertices();
            let mut p = vec![Vec3::ZERO; v];
            let mut n = vec![Vec3::ZERO; if surf.mesh.normals().is_empty() { 0 } else { v }];
            surf.deform_times(
                &s.skeleton,
                Some(clip),
                &[t],
                Method::DualQuat,
                &mut p,
                &mut n,
            )
            .unwrap();
            posed.push((
                format!("n{}p{}", surf.node, surf.primitive),
                p,
                n,
                surf.mesh.triangles().to_vec(),
            ));
        }
        let meshes: Vec<StaticMesh<'_>> = posed
            .iter()
            .map(|(name, p, n, t)| StaticMesh {
                name,
                positions: p,
                normals: n,
                triangles: t,
            })
            .collect();
        let out = dir.join(format!("{}.glb", f.rsplit('/').next().unwrap()));
        let bytes = static_meshes_to_glb(&meshes, &out).unwrap();
        std::fs::write(&out, &bytes).unwrap();
        let back = marey_io::load(&out).unwrap_or_else(|e| panic!("{e}"));
        assert!(back.warnings.is_empty(), "{:?}", back.warnings);
        assert_eq!(back.meshes.len(), posed.len());
        for (m, (name, p, n, t)) in back.meshes.iter().zip(&posed) {
            assert_eq!(&m.name, name);
            let q = &m.primitives[0];
            assert_eq!(&q.triangles, t);
            for (a, b) in q.positions.iter().zip(p) {
                assert_eq!(*a, b.to_array().map(|x| f64::from(x as f32)));
            }
            assert_eq!(q.normals.len(), n.len());
        }
        if let Some(v) = validator() {
            let issues = validate(&v, &out);
            assert_eq!(issues["numWarnings"], 0, "{issues}");
        }
    }
}

#[test]
fn invalid_static_meshes_are_refused() {
    let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
    let n = [Vec3::Z; 3];
    let tri = [[0u32, 1, 2]];
    let nan = [Vec3::ZERO, Vec3::new(f64::NAN, 0.0, 0.0), Vec3::Y];
    let cases: [(StaticMesh<'_>, &str); 4] = [
        (
            StaticMesh {
                name: "a",
                positions: &[],
                normals: &[],
                triangles: &[],
            },
            "no vertices",
        ),
        (
            StaticMesh {
                name: "b",
                positions: &p,
                normals: &n[..2],
                triangles: &tri,
            },
            "2 normals",
        ),
        (
            StaticMesh {
                name: "c",
                positions: &p,
                normals: &n,
                triangles: &[[0, 1, 3]],
            },
            "index 3",
        ),
        (
            StaticMesh {
                name: "d",
                positions: &nan,
                normals: &[],
                triangles: &tri,
            },
            "non-finite",
        ),
    ];
    for (m, want) in cases {
        let e = static_meshes_to_glb(&[m], Path::new("out.glb"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("out.glb: mesh 0") && e.contains(want), "{e}");
    }
    let ok = static_meshes_to_glb(
        &[StaticMesh {
            name: "ok",
            positions: &p,
            normals: &n,
            triangles: &tri,
        }],
        Path::new("out.glb"),
    )
    .unwrap();
    let s = marey_io::load_gltf_bytes(&ok, "out.glb").unwrap();
    assert_eq!(s.meshes[0].primitives[0].normals, [[0.0, 0.0, 1.0]; 3]);
}
