//! Property tests of the dual quaternion algebra, in f64 and f32: products compose transforms,
//! the conjugate inverts, `q` and `-q` (and any positive multiple) act alike, and the matrix,
//! translation and point forms agree with glam's matrices.

use proptest::prelude::*;

macro_rules! dq_props {
    ($m:ident, $real:ty, $tol:expr) => {
        mod $m {
            use super::*;
            use marey::$m::deform::DualQuat;
            use marey::$m::{Mat4, Quat, Vec3};

            type Real = $real;
            const TOL: Real = $tol;

            fn unit_quat() -> impl Strategy<Value = Quat> {
                prop::array::uniform4(-1.0 as Real..1.0)
                    .prop_filter("non-zero", |a| a.iter().map(|v| v * v).sum::<Real>() > 1e-2)
                    .prop_map(|a| Quat::from_array(a).normalize())
            }

            fn vec3(r: Real) -> impl Strategy<Value = Vec3> {
                prop::array::uniform3(-r..r).prop_map(Vec3::from_array)
            }

            fn dq() -> impl Strategy<Value = DualQuat> {
                (unit_quat(), vec3(5.0)).prop_map(|(q, t)| DualQuat::from_rotation_translation(q, t))
            }

            fn near(a: Vec3, b: Vec3) -> bool {
                (a - b).length() <= TOL * (1.0 + b.length())
            }

            proptest! {
                #[test]
                fn product_composes(a in dq(), b in dq(), p in vec3(3.0)) {
                    let ab = a * b;
                    prop_assert!(near(ab.transform_point3(p), a.transform_point3(b.transform_point3(p))));
                    let m = a.to_mat4() * b.to_mat4();
                    prop_assert!(near(ab.transform_point3(p), m.transform_point3(p)));
                }

                #[test]
                fn associative(a in dq(), b in dq(), c in dq()) {
                    let (x, y) = ((a * b) * c, a * (b * c));
                    prop_assert!((x.real - y.real).length() <= TOL);
                    prop_assert!((x.dual - y.dual).length() <= 10.0 * TOL);
                }

                #[test]
                fn conjugate_inverts(a in dq(), p in vec3(3.0)) {
                    let i = a * a.conjugate();
                    prop_assert!((i.real - Quat::IDENTITY).length() <= TOL);
                    prop_assert!(i.dual.length() <= 10.0 * TOL);
                    prop_assert!(near(a.conjugate().transform_point3(a.transform_point3(p)), p));
                }

                #[test]
                fn matches_matrices(q in unit_quat(), t in vec3(5.0), p in vec3(3.0)) {
                    let a = DualQuat::from_rotation_translation(q, t);
                    let m = Mat4::from_rotation_translation(q, t);
                    prop_assert!(near(a.transform_point3(p), m.transform_point3(p)));
                    prop_assert!(near(a.transform_vector3(p), m.transform_vector3(p)));
                    prop_assert!(near(a.translation(), t));
                    let b = DualQuat::from_mat4(&m);
                    prop_assert!(near(b.transform_point3(p), m.transform_point3(p)));
                    prop_assert!((a.real.dot(a.dual)).abs() <= TOL * 10.0, "unit: r · d = 0");
                }

                #[test]
                fn sign_and_scale_do_not_matter(a in dq(), s in 0.1 as Real..10.0, p in vec3(3.0)) {
                    prop_assert!(near((-a).transform_point3(p), a.transform_point3(p)));
                    let b = (a * s).normalize();
                    prop_assert!(near(b.transform_point3(p), a.transform_point3(p)));
                    prop_assert!((b.norm() - 1.0).abs() <= TOL);
                    prop_assert!(near((a * s).translation(), a.translation()));
                    prop_assert!((a.dot(&a) - 1.0 - a.dual.length_squared()).abs() <= TOL * 10.0);
                }

                #[test]
                fn blend_of_equal_rotations_blends_translations(q in unit_quat(), t in vec3(5.0), u in vec3(5.0), w in 0.0 as Real..1.0) {
                    let (a, b) = (DualQuat::from_rotation_translation(q, t), DualQuat::from_rotation_translation(q, u));
                    let c = (a * (1.0 - w) + b * w).normalize();
                    prop_assert!(near(c.translation(), t * (1.0 - w) + u * w));
                    prop_assert!((c.real - q).length() <= TOL);
                }
            }

            #[test]
            fn identity() {
                let p = Vec3::new(1.0, -2.0, 3.0);
                assert_eq!(DualQuat::IDENTITY.transform_point3(p), p);
                assert_eq!(DualQuat::default(), DualQuat::IDENTITY);
                assert_eq!(DualQuat::from_translation(p).transform_point3(Vec3::ZERO), p);
                assert!(DualQuat::IDENTITY.is_finite());
            }
        }
    };
}

dq_props!(f64, f64, 1e-12);
dq_props!(f32, f32, 2e-5);
