//! Every invalid input of the deformation engine, each in its own block: the builders, palettes
//! and skinning jobs return the documented `Error`, never panic.

use marey::f64::deform::*;
use marey::f64::{Mat4, Vec3, Vec4};
use marey::Error;

fn raw() -> RawMesh {
    RawMesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: vec![Vec3::Z; 3],
        influences_per_vertex: 2,
        joints: vec![0, 1, 1, 0, 0, 0],
        weights: vec![0.5, 0.5, 1.0, 0.0, 1.0, 0.0],
        indices: vec![0, 1, 2],
        ..RawMesh::default()
    }
}

fn mesh() -> SkinnedMesh {
    SkinnedMesh::from_raw(&raw(), 2).unwrap().0
}

#[test]
fn invalid_meshes() {
    {
        let r = RawMesh::default();
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::TooFewKeys {
                what: "positions",
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.positions[1].y = f64::NAN;
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::NonFinite {
                what: "positions",
                index: 1,
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.normals.pop();
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::Length {
                what: "normals",
                found: 2,
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.normals[2] = Vec3::new(0.0, f64::INFINITY, 0.0);
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::NonFinite {
                what: "normals",
                index: 2,
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.tangents = vec![Vec4::X; 2];
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::Length {
                what: "tangents",
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.tangents = vec![Vec4::X, Vec4::X, Vec4::new(1.0, 0.0, 0.0, f64::NAN)];
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::NonFinite {
                what: "tangents",
                index: 2,
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.indices.push(0);
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::Length {
                what: "indices",
                found: 4,
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.indices[2] = 3;
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::InvalidArgument {
                what: "indices",
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.morph_targets.push(MorphTarget {
            positions: vec![Vec3::X],
            ..MorphTarget::default()
        });
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::Length {
                what: "morph_targets.positions",
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.morph_targets.push(MorphTarget {
            normals: vec![Vec3::NAN; 3],
            ..MorphTarget::default()
        });
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::NonFinite {
                what: "morph_targets.normals",
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.weights.pop();
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::Length {
                what: "weights",
                found: 5,
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.joints.pop();
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::Length {
                what: "joints",
                found: 5,
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.influences_per_vertex = 0;
        assert!(matches!(
            SkinnedMesh::from_raw(&r, 2),
            Err(Error::Length {
                what: "weights",
                ..
            })
        ));
    }
}

#[test]
fn invalid_influences() {
    {
        assert!(matches!(
            Influences::from_fixed(0, &[], &[], 2),
            Err(Error::InvalidArgument {
                what: "influences_per_vertex",
                ..
            })
        ));
    }
    {
        assert!(matches!(
            Influences::from_fixed(1, &[0], &[1.0], 70_000),
            Err(Error::InvalidArgument {
                what: "num_joints",
                ..
            })
        ));
    }
    {
        assert!(matches!(
            Influences::from_fixed(2, &[0, 1, 0], &[1.0, 0.0, 1.0], 2),
            Err(Error::Length {
                what: "weights",
                found: 3,
                ..
            })
        ));
    }
    {
        assert!(matches!(
            Influences::from_fixed(2, &[0, 1], &[1.0, f64::NAN], 2),
            Err(Error::NonFinite {
                what: "weights",
                index: 1,
                ..
            })
        ));
    }
    {
        assert!(matches!(
            Influences::from_fixed(2, &[0, 1], &[1.0, -0.5], 2),
            Err(Error::InvalidArgument {
                what: "weights",
                ..
            })
        ));
    }
    {
        // Joint 2 with a weight, palette of 2.
        let e = Influences::from_fixed(2, &[0, 2], &[0.5, 0.5], 2).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidArgument { what: "joints", message } if message.contains("joint 2")),
            "{e}"
        );
        // A weightless joint is not checked.
        assert!(Influences::from_fixed(2, &[0, 9], &[1.0, 0.0], 2).is_ok());
    }
    {
        assert!(matches!(
            Influences::from_fixed(2, &[0, 1, 0, 1], &[1.0, 0.0, 0.0, 0.0], 2),
            Err(Error::Degenerate {
                what: "weights",
                index: 1,
                ..
            })
        ));
    }
    {
        // Sums overflowing to infinity.
        assert!(matches!(
            Influences::from_fixed(2, &[0, 1], &[f64::MAX, f64::MAX], 2),
            Err(Error::NonFinite {
                what: "weights",
                ..
            })
        ));
    }
}

#[test]
fn invalid_palettes_and_jobs() {
    let m = mesh();
    let pal = Palette::from_matrices(Method::Linear, &[Mat4::IDENTITY; 2]).unwrap();
    let mut p = vec![Vec3::ZERO; 3];
    {
        let mut bad = [Mat4::IDENTITY; 2];
        bad[1].w_axis.x = f64::NAN;
        assert!(matches!(
            Palette::from_matrices(Method::DualQuat, &bad),
            Err(Error::NonFinite {
                what: "matrices",
                index: 1,
                ..
            })
        ));
    }
    {
        let mut pal = Palette::new(Method::Linear, 2);
        assert!(matches!(
            pal.update(&[Mat4::IDENTITY; 3]),
            Err(Error::Length {
                what: "matrices",
                found: 3,
                ..
            })
        ));
    }
    {
        let small = Palette::new(Method::Linear, 1);
        assert!(matches!(
            m.skin(&small, &[], &mut p, &mut [], &mut []),
            Err(Error::Length {
                what: "palette",
                found: 1,
                ..
            })
        ));
    }
    {
        assert!(matches!(
            m.skin(&pal, &[], &mut p[..2], &mut [], &mut []),
            Err(Error::Length {
                what: "positions",
                found: 2,
                ..
            })
        ));
    }
    {
        let mut n = vec![Vec3::ZERO; 4];
        assert!(matches!(
            m.skin(&pal, &[], &mut p, &mut n, &mut []),
            Err(Error::Length {
                what: "normals",
                found: 4,
                ..
            })
        ));
    }
    {
        let mut t = vec![Vec4::ZERO; 3];
        assert!(matches!(
            m.skin(&pal, &[], &mut p, &mut [], &mut t),
            Err(Error::InvalidArgument {
                what: "tangents",
                ..
            })
        ));
    }
    {
        assert!(matches!(
            m.skin(&pal, &[1.0], &mut p, &mut [], &mut []),
            Err(Error::Length {
                what: "morph_weights",
                ..
            })
        ));
    }
    {
        let mut r = raw();
        r.morph_targets.push(MorphTarget {
            positions: vec![Vec3::X; 3],
            ..MorphTarget::default()
        });
        let mm = SkinnedMesh::from_raw(&r, 2).unwrap().0;
        assert!(matches!(
            mm.skin(&pal, &[f64::NAN], &mut p, &mut [], &mut []),
            Err(Error::NonFinite {
                what: "morph_weights",
                ..
            })
        ));
        assert!(matches!(
            mm.morph(&[1.0, 2.0], &mut p, &mut [], &mut []),
            Err(Error::Length {
                what: "morph_weights",
                ..
            })
        ));
    }
    {
        let cor = Palette::from_matrices(Method::CenterOfRotation, &[Mat4::IDENTITY; 2]).unwrap();
        assert!(matches!(
            m.skin(&cor, &[], &mut p, &mut [], &mut []),
            Err(Error::InvalidArgument { what: "method", .. })
        ));
    }
    {
        let e = mesh().with_centers_of_rotation(&CorOptions {
            sigma: 0.0,
            resolution: 10,
        });
        assert!(matches!(
            e,
            Err(Error::InvalidArgument {
                what: "options",
                ..
            })
        ));
        let e = mesh().with_centers_of_rotation(&CorOptions {
            sigma: f64::NAN,
            resolution: 10,
        });
        assert!(matches!(
            e,
            Err(Error::InvalidArgument {
                what: "options",
                ..
            })
        ));
        let e = mesh().with_centers_of_rotation(&CorOptions {
            sigma: 0.1,
            resolution: 0,
        });
        assert!(matches!(
            e,
            Err(Error::InvalidArgument {
                what: "options",
                ..
            })
        ));
    }
    {
        assert!(matches!(
            mesh().with_centers(vec![Vec3::ZERO; 2]),
            Err(Error::Length {
                what: "centers",
                ..
            })
        ));
        assert!(matches!(
            mesh().with_centers(vec![Vec3::NAN; 3]),
            Err(Error::NonFinite {
                what: "centers",
                ..
            })
        ));
    }
}

#[test]
fn invalid_batches() {
    let m = mesh();
    let mut p = vec![Vec3::ZERO; 6];
    {
        assert!(matches!(
            skin_frames(
                &m,
                Method::Linear,
                &[Mat4::IDENTITY; 3],
                &[],
                &mut p,
                &mut [],
                &mut []
            ),
            Err(Error::Length {
                what: "matrices",
                found: 3,
                ..
            })
        ));
    }
    {
        assert!(matches!(
            skin_frames(
                &m,
                Method::Linear,
                &[Mat4::IDENTITY; 4],
                &[],
                &mut p[..5],
                &mut [],
                &mut []
            ),
            Err(Error::Length {
                what: "positions",
                found: 5,
                ..
            })
        ));
    }
    {
        let mut bad = [Mat4::IDENTITY; 4];
        bad[3].x_axis.y = f64::INFINITY;
        assert!(matches!(
            skin_frames(&m, Method::DualQuat, &bad, &[], &mut p, &mut [], &mut []),
            Err(Error::NonFinite {
                what: "matrices",
                index: 3,
                ..
            })
        ));
    }
    {
        let mut n = vec![Vec3::ZERO; 3];
        assert!(matches!(
            skin_frames(
                &m,
                Method::Linear,
                &[Mat4::IDENTITY; 4],
                &[],
                &mut p,
                &mut n,
                &mut []
            ),
            Err(Error::Length {
                what: "normals",
                found: 3,
                ..
            })
        ));
    }
    {
        assert!(matches!(
            skin_frames(
                &m,
                Method::CenterOfRotation,
                &[Mat4::IDENTITY; 4],
                &[],
                &mut p,
                &mut [],
                &mut []
            ),
            Err(Error::InvalidArgument { what: "method", .. })
        ));
    }
    {
        // Nothing to skin is fine: zero frames.
        assert!(skin_frames(&m, Method::Linear, &[], &[], &mut [], &mut [], &mut []).is_ok());
    }
}

#[test]
fn degenerate_but_valid_inputs_do_not_panic() {
    // A zero matrix flattens everything: positions at the origin, normals zero, no NaN.
    let m = mesh();
    for method in [Method::Linear, Method::DualQuat] {
        let pal = Palette::from_matrices(method, &[Mat4::ZERO; 2]).unwrap();
        let (mut p, mut n) = (vec![Vec3::ONE; 3], vec![Vec3::ONE; 3]);
        m.skin(&pal, &[], &mut p, &mut n, &mut []).unwrap();
        assert!(
            p.iter().chain(&n).all(|v| v.is_finite()),
            "{method:?}: {p:?} {n:?}"
        );
    }
}
