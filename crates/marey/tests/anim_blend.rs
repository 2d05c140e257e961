//! Blending semantics: weights are ratios, masks per joint, the rest pose below the threshold,
//! sign-aligned quaternions, additive layers (an identity delta adds nothing, a full delta
//! restores the pose, half a delta turns half way), cross-fades.

macro_rules! suite {
    ($name:ident, $m:ident) => {
        mod $name {
            use marey::$m::anim::*;
            use marey::$m::{Quat, Real, Vec3};

            fn tol() -> Real {
                if Real::EPSILON < 1e-10 {
                    1e-12
                } else {
                    2e-6
                }
            }

            fn close(a: &Transform, b: &Transform) -> bool {
                let q = (a.rotation - b.rotation)
                    .length()
                    .min((a.rotation + b.rotation).length());
                q < tol()
                    && (a.translation - b.translation).length() < tol()
                    && (a.scale - b.scale).length() < tol()
            }

            fn pose(seed: Real, n: usize) -> Vec<Transform> {
                (0..n)
                    .map(|j| {
                        let a = seed + j as Real;
                        Transform::from_trs(
                            Vec3::new(a, -a, 0.5 * a),
                            (Quat::from_rotation_x(0.3 * a) * Quat::from_rotation_z(0.7 * a))
                                .normalize(),
                            Vec3::new(1.0 + 0.1 * a, 1.0, 2.0),
                        )
                    })
                    .collect()
            }

            #[test]
            fn weights_are_ratios_and_means() {
                let (a, b) = (pose(0.0, 3), pose(1.0, 3));
                let rest = pose(5.0, 3);
                let (mut x, mut y) = (vec![Transform::IDENTITY; 3], vec![Transform::IDENTITY; 3]);
                blend(
                    &[Layer::new(&a, 1.0), Layer::new(&b, 3.0)],
                    &rest,
                    0.1,
                    &mut x,
                )
                .unwrap();
                blend(
                    &[Layer::new(&a, 2.0), Layer::new(&b, 6.0)],
                    &rest,
                    0.1,
                    &mut y,
                )
                .unwrap();
                for j in 0..3 {
                    assert!(close(&x[j], &y[j]), "joint {j}");
                    let t = a[j].translation * 0.25 + b[j].translation * 0.75;
                    assert!((x[j].translation - t).length() < tol());
                    let s = a[j].scale * 0.25 + b[j].scale * 0.75;
                    assert!((x[j].scale - s).length() < tol());
                    let q = (a[j].rotation * 0.25 + b[j].rotation * 0.75).normalize();
                    assert!((x[j].rotation - q).length() < tol());
                }
                // A single layer is returned (to rounding) whatever its weight.
                blend(&[Layer::new(&a, 0.7)], &rest, 0.1, &mut x).unwrap();
                for j in 0..3 {
                    assert!(close(&x[j], &a[j]));
                }
            }

            #[test]
            fn masks_and_threshold() {
                let (a, b) = (pose(0.0, 3), pose(1.0, 3));
                let rest = pose(5.0, 3);
                let mut out = vec![Transform::IDENTITY; 3];
                // b only on joint 1; a everywhere but joint 1.
                let mask_a = [1.0, 0.0, 1.0];
                let mask_b = [0.0, 1.0, 0.0];
                blend(
                    &[
                        Layer::new(&a, 1.0).with_mask(&mask_a),
                        Layer::new(&b, 1.0).with_mask(&mask_b),
                    ],
                    &rest,
                    0.1,
                    &mut out,
                )
                .unwrap();
                assert!(close(&out[0], &a[0]) && close(&out[1], &b[1]) && close(&out[2], &a[2]));
                // No weight at all: the rest pose.
                blend(&[Layer::new(&a, 0.0)], &rest, 0.1, &mut out).unwrap();
                for j in 0..3 {
                    assert!(close(&out[j], &rest[j]));
                }
                blend(&[], &rest, 0.1, &mut out).unwrap();
                assert!(close(&out[2], &rest[2]));
                // Below the threshold the rest pose fills up to it: weight 0.05 of a, 0.05 of rest.
                blend(&[Layer::new(&a, 0.05)], &rest, 0.1, &mut out).unwrap();
                let t = (a[0].translation + rest[0].translation) * 0.5;
                assert!((out[0].translation - t).length() < tol());
            }

            #[test]
            fn quaternions_are_sign_aligned() {
                let q = Quat::from_rotation_y(0.8);
                let a = [Transform::from_trs(Vec3::ZERO, q, Vec3::ONE)];
                let b = [Transform::from_trs(Vec3::ZERO, -q, Vec3::ONE)];
                let mut out = [Transform::IDENTITY];
                // Naively q - q = 0; aligned, the blend of a rotation with itself is itself.
                blend(
                    &[Layer::new(&a, 1.0), Layer::new(&b, 1.0)],
                    &a,
                    0.1,
                    &mut out,
                )
                .unwrap();
                assert!(
                    (out[0].rotation - q).length() < tol(),
                    "{:?}",
                    out[0].rotation
                );
                // Two different rotations given in opposite hemispheres: halfway on the short arc.
                let c = [Transform::from_trs(
                    Vec3::ZERO,
                    -Quat::from_rotation_y(0.2),
                    Vec3::ONE,
                )];
                blend(
                    &[Layer::new(&a, 1.0), Layer::new(&c, 1.0)],
                    &a,
                    0.1,
                    &mut out,
                )
                .unwrap();
                assert!(out[0].rotation.angle_between(Quat::from_rotation_y(0.5)) < tol().sqrt());
            }

            #[test]
            fn additive_layers() {
                let base = pose(0.0, 4);
                let reference = pose(2.0, 4);
                let target = pose(3.0, 4);
                // The delta of a pose against itself is the identity; adding it changes nothing.
                let mut delta = vec![Transform::IDENTITY; 4];
                additive_delta(&reference, &reference, &mut delta).unwrap();
                for d in &delta {
                    assert!(close(d, &Transform::IDENTITY), "{d:?}");
                }
                let mut out = base.clone();
                add(&[Layer::new(&delta, 1.0)], &mut out).unwrap();
                for j in 0..4 {
                    assert!(close(&out[j], &base[j]));
                }
                // Against the rest pose... or any reference: reference + delta(reference, target) = target.
                additive_delta(&reference, &target, &mut delta).unwrap();
                let mut out = reference.clone();
                add(&[Layer::new(&delta, 1.0)], &mut out).unwrap();
                for j in 0..4 {
                    assert!(close(&out[j], &target[j]), "joint {j}");
                }
                // Weight 0.5 of a 1.2 rad turn about x: a 0.6 rad turn, applied in the joint's frame;
                // half the translation; scale ratio 3 at weight 0.5 gives 2.
                let r = [Transform::IDENTITY];
                let p = [Transform::from_trs(
                    Vec3::new(2.0, 0.0, 0.0),
                    Quat::from_rotation_x(1.2),
                    Vec3::new(3.0, 1.0, 1.0),
                )];
                let mut d = [Transform::IDENTITY];
                additive_delta(&r, &p, &mut d).unwrap();
                let b = [Transform::from_trs(
                    Vec3::ONE,
                    Quat::from_rotation_z(0.4),
                    Vec3::ONE,
                )];
                let mut out = b;
                add(&[Layer::new(&d, 0.5)], &mut out).unwrap();
                let expected = Transform::from_trs(
                    Vec3::new(2.0, 1.0, 1.0),
                    Quat::from_rotation_z(0.4) * Quat::from_rotation_x(0.6),
                    Vec3::new(2.0, 1.0, 1.0),
                );
                assert!(close(&out[0], &expected), "{out:?}");
                // Weight -1 undoes weight 1; a mask of 0 leaves a joint alone.
                add(
                    &[Layer::new(&d, 1.0), Layer::new(&d, -1.0).with_mask(&[1.0])],
                    &mut out,
                )
                .unwrap();
                let mut back = b;
                add(&[Layer::new(&d, 0.5)], &mut back).unwrap();
                assert!((out[0].rotation - back[0].rotation).length() < tol());
                let mut untouched = b;
                add(&[Layer::new(&d, 1.0).with_mask(&[0.0])], &mut untouched).unwrap();
                assert_eq!(untouched, b);
            }

            #[test]
            fn cross_fades() {
                let (a, b) = (pose(0.0, 2), pose(1.0, 2));
                let mut out = vec![Transform::IDENTITY; 2];
                assert_eq!(cross_fade(&a, &b, -1.0, 0.5, &mut out).unwrap(), 0.0);
                assert_eq!(out, a);
                assert_eq!(cross_fade(&a, &b, 0.5, 0.5, &mut out).unwrap(), 1.0);
                assert_eq!(out, b);
                assert_eq!(cross_fade(&a, &b, 0.0, 0.0, &mut out).unwrap(), 1.0);
                let u = cross_fade(&a, &b, 0.125, 0.5, &mut out).unwrap();
                assert_eq!(u, 0.25);
                let mut expected = vec![Transform::IDENTITY; 2];
                blend(
                    &[Layer::new(&a, 0.75), Layer::new(&b, 0.25)],
                    &a,
                    0.1,
                    &mut expected,
                )
                .unwrap();
                for j in 0..2 {
                    assert!(close(&out[j], &expected[j]));
                }
            }
        }
    };
}

suite!(p32, f32);
suite!(p64, f64);
