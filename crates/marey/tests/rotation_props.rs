//! Property tests of the rotation algebra and every conversion, in f64 and f32.

use proptest::prelude::*;

macro_rules! rotation_props {
    ($m:ident, $real:ty, $tol:expr) => {
        mod $m {
            use super::*;
            use marey::$m::align::{align_vectors, shortest_arc};
            use marey::$m::axis_angle::*;
            use marey::$m::batch::*;
            use marey::$m::euler::*;
            use marey::$m::matrix::*;
            use marey::$m::mean::mean_quats;
            use marey::$m::quat::{exp_pure, log_pure, QuatExt};
            use marey::$m::{Mat3, Quat, Vec3};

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

            fn same_rot(p: [Real; 4], q: [Real; 4], tol: Real) -> bool {
                let d: Real = p.iter().zip(&q).map(|(a, b)| a * b).sum();
                (1.0 - d.abs()) <= tol
            }

            fn one<const A: usize, const B: usize>(
                f: impl Fn(&[[Real; A]], &mut [[Real; B]]) -> marey::Result<()>,
                x: [Real; A],
            ) -> [Real; B] {
                let mut out = [[0.0; B]];
                f(&[x], &mut out).unwrap();
                out[0]
            }

            proptest! {
                #![proptest_config(ProptestConfig::with_cases(200))]

                #[test]
                fn composition_is_associative_and_matches_matrices(a in unit_quat(), b in unit_quat(), c in unit_quat()) {
                    let l = (a * b) * c;
                    let r = a * (b * c);
                    prop_assert!(l.abs_diff_eq(r, 10.0 * TOL));
                    let mut ab = [[0.0; 4]];
                    compose_quats(&[a.to_array()], &[b.to_array()], &mut ab).unwrap();
                    prop_assert!(Quat::from_array(ab[0]).abs_diff_eq(a * b, TOL));
                    prop_assert!(to_mat3(a * b).abs_diff_eq(to_mat3(a) * to_mat3(b), 10.0 * TOL));
                }

                #[test]
                fn inverse_and_double_cover(q in unit_quat(), v in vec3(10.0)) {
                    prop_assert!((q * q.inverse()).abs_diff_eq(Quat::IDENTITY, 10.0 * TOL));
                    let n = -q;
                    prop_assert!(to_mat3(q).abs_diff_eq(to_mat3(n), 10.0 * TOL));
                    prop_assert!((q * v).abs_diff_eq(n * v, 100.0 * TOL));
                    let mut out = [[0.0; 3]];
                    rotate_vectors(&[q.to_array()], &[v.to_array()], &mut out, false).unwrap();
                    let mut back = [[0.0; 3]];
                    rotate_vectors(&[q.to_array()], &out, &mut back, true).unwrap();
                    prop_assert!(Vec3::from_array(back[0]).abs_diff_eq(v, 100.0 * TOL));
                    prop_assert!(Vec3::from_array(out[0]).abs_diff_eq(to_mat3(q) * v, 100.0 * TOL));
                    // -q gives the same rotation vector and MRPs.
                    let r1 = one(quats_to_rotvecs, q.to_array());
                    let r2 = one(quats_to_rotvecs, n.to_array());
                    prop_assert!(Vec3::from_array(r1).abs_diff_eq(Vec3::from_array(r2), 10.0 * TOL));
                    prop_assert_eq!(q.canonical(), n.canonical());
                }

                #[test]
                fn matrix_rotvec_mrp_round_trips(q in unit_quat()) {
                    let m = one(quats_to_matrices, q.to_array());
                    for assume in [false, true] {
                        let mut back = [[0.0; 4]];
                        quats_from_matrices(&[m], &mut back, assume).unwrap();
                        prop_assert!(same_rot(back[0], q.to_array(), 10.0 * TOL));
                    }
                    let v = one(quats_to_rotvecs, q.to_array());
                    prop_assert!(same_rot(one(quats_from_rotvecs, v), q.to_array(), 10.0 * TOL));
                    let p = one(quats_to_mrps, q.to_array());
                    prop_assert!(p.iter().map(|x| x * x).sum::<Real>() <= 1.0 + TOL);
                    prop_assert!(same_rot(one(quats_from_mrps, p), q.to_array(), 10.0 * TOL));
                    let (axis, angle) = to_axis_angle(q);
                    prop_assert!(rodrigues_matrix(axis, angle).abs_diff_eq(to_mat3(q), 10.0 * TOL));
                }

                #[test]
                fn euler_round_trip_all_sequences(q in unit_quat()) {
                    for seq in EulerSequence::all() {
                        let (e, _) = to_euler(seq, q);
                        let back = from_euler(seq, e[0], e[1], e[2]);
                        prop_assert!(same_rot(back.to_array(), q.to_array(), 100.0 * TOL), "{}", seq);
                        let pi = core::f64::consts::PI as Real;
                        prop_assert!(e[0].abs() <= pi && e[2].abs() <= pi);
                        if seq.is_proper() {
                            prop_assert!(e[1] >= 0.0 && e[1] <= pi);
                        } else {
                            prop_assert!(e[1].abs() <= pi / 2.0 + TOL);
                        }
                    }
                }

                #[test]
                fn euler_round_trip_at_and_near_gimbal_lock(a in -3.0 as Real..3.0, c in -3.0 as Real..3.0, k in 0usize..4, off in prop::sample::select(vec![0.0 as Real, 1e-9, 1e-7, 1e-5, -1e-9, -1e-6])) {
                    let half = core::f64::consts::FRAC_PI_2 as Real;
                    for seq in EulerSequence::all() {
                        let b = if seq.is_proper() { [0.0, 2.0 * half, 0.0, 2.0 * half][k] + off.abs() * if k % 2 == 1 { -1.0 } else { 1.0 } } else { [half, -half, half, -half][k] + off };
                        let q = from_euler(seq, a, b, c);
                        let (e, lock) = to_euler(seq, q);
                        prop_assert!(same_rot(from_euler(seq, e[0], e[1], e[2]).to_array(), q.to_array(), 1e4 * TOL), "{} {:?}", seq, e);
                        if lock {
                            prop_assert_eq!(e[2], 0.0);
                        }
                        if off == 0.0 {
                            prop_assert!(lock, "{} b={}", seq, b);
                        }
                    }
                }

                #[test]
                fn nearest_rotation_of_rotations_scaled_and_skewed(q in unit_quat(), s in 0.01 as Real..100.0, d in prop::array::uniform3(0.2 as Real..3.0)) {
                    let m = to_mat3(q);
                    prop_assert!(same_rot(nearest_rotation(m).unwrap().to_array(), q.to_array(), 10.0 * TOL));
                    prop_assert!(same_rot(nearest_rotation(m * s).unwrap().to_array(), q.to_array(), 10.0 * TOL));
                    // R S with S symmetric positive definite: the polar factor is R.
                    let sp = Mat3::from_diagonal(Vec3::from_array(d));
                    let u = to_mat3(Quat::from_rotation_y(0.7) * Quat::from_rotation_x(-0.3));
                    let sym = u * sp * u.transpose();
                    prop_assert!(same_rot(nearest_rotation(m * sym).unwrap().to_array(), q.to_array(), 100.0 * TOL));
                    prop_assert!(orthonormalize(m * sym).unwrap().abs_diff_eq(m, 1e3 * TOL));
                }

                #[test]
                fn kabsch_recovers_rotation(q in unit_quat(), pts in prop::collection::vec(vec3(5.0), 3..12)) {
                    // Needs a set spanning at least a plane.
                    let span = pts[0].cross(pts[1]).length() + pts[1].cross(pts[2]).length();
                    prop_assume!(span > 0.5);
                    let b: Vec<[Real; 3]> = pts.iter().map(|p| p.to_array()).collect();
                    let a: Vec<[Real; 3]> = pts.iter().map(|p| (q * *p).to_array()).collect();
                    let res = align_vectors(&a, &b, None).unwrap();
                    prop_assert!(same_rot(res.quat, q.to_array(), 1e3 * TOL), "{:?} {:?}", res.quat, q);
                }

                #[test]
                fn mean_of_identical_quats_is_that_quat(q in unit_quat(), n in 1usize..6) {
                    let qs: Vec<[Real; 4]> = (0..n).map(|i| if i % 2 == 0 { q.to_array() } else { (-q).to_array() }).collect();
                    let m = mean_quats(&qs, None).unwrap();
                    prop_assert!(same_rot(m, q.to_array(), 10.0 * TOL));
                    prop_assert!(m[3] >= 0.0);
                }

                #[test]
                fn pow_exp_log(q in unit_quat(), s in -2.0 as Real..2.0, t in -2.0 as Real..2.0) {
                    let q = q.canonical();
                    let sum = q.pow(s) * q.pow(t);
                    prop_assert!(same_rot(sum.to_array(), q.pow(s + t).to_array(), 100.0 * TOL));
                    prop_assert!(exp_pure(log_pure(q)).abs_diff_eq(q, 10.0 * TOL));
                    prop_assert!(QuatExt::exp(QuatExt::ln(q)).abs_diff_eq(q, 10.0 * TOL));
                    let mut out = [[0.0; 4]];
                    pow_quats(&[q.to_array()], s, &mut out).unwrap();
                    prop_assert!(same_rot(out[0], q.pow(s).to_array(), 100.0 * TOL));
                }

                #[test]
                fn shortest_arc_maps_from_onto_to(a in vec3(3.0), b in vec3(3.0)) {
                    prop_assume!(a.length() > 1e-2 && b.length() > 1e-2);
                    let q = shortest_arc(a, b).unwrap();
                    prop_assert!((q * a.normalize()).abs_diff_eq(b.normalize(), 100.0 * TOL));
                    let qa = shortest_arc(a, -a).unwrap();
                    prop_assert!((qa * a.normalize()).abs_diff_eq(-a.normalize(), 100.0 * TOL));
                }
            }
        }
    };
}

rotation_props!(f64, f64, 1e-12);
rotation_props!(f32, f32, 2e-6);
