//! glTF 2.0 sampling rules, checked against the spec's formulas written out independently here:
//! key values as-is at key times, clamping, the slerp sign rule, CUBICSPLINE Hermite (normalised
//! for rotations), STEP; the forward cursor against random access; morph weights; non-unit keys
//! reported; playback time mapping.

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

            fn one_joint() -> Skeleton {
                let mut raw = RawSkeleton::default();
                raw.joints
                    .push(RawJoint::new("j").with_translation(Vec3::new(7.0, 8.0, 9.0)));
                Skeleton::from_raw(&raw).unwrap().0
            }

            fn build(raw: RawClip) -> (Skeleton, Clip) {
                let sk = one_joint();
                let (clip, warnings) = Clip::from_raw(&raw, &sk).unwrap();
                assert!(warnings.is_empty(), "{warnings:?}");
                (sk, clip)
            }

            fn rot_clip(
                interpolation: Interpolation,
                times: Vec<Real>,
                values: Vec<Quat>,
            ) -> (Skeleton, Clip) {
                build(RawClip {
                    rotations: vec![RawTrack {
                        joint: 0,
                        interpolation,
                        times,
                        values,
                    }],
                    ..RawClip::default()
                })
            }

            /// The spec's slerp, Appendix C, literally: acos of |dot|, the sign of the dot.
            fn spec_slerp(a: Quat, b: Quat, t: Real) -> Quat {
                let d = a.dot(b);
                let angle = d.abs().min(1.0).acos();
                let s = d.signum();
                if angle < 1e-3 {
                    return a * (1.0 - t) + b * (s * t);
                }
                a * ((angle * (1.0 - t)).sin() / angle.sin())
                    + b * (s * (angle * t).sin() / angle.sin())
            }

            fn spec_hermite<
                T: Copy + core::ops::Add<Output = T> + core::ops::Mul<Real, Output = T>,
            >(
                v0: T,
                b0: T,
                v1: T,
                a1: T,
                dt: Real,
                t: Real,
            ) -> T {
                let (t2, t3) = (t * t, t * t * t);
                v0 * (2.0 * t3 - 3.0 * t2 + 1.0)
                    + b0 * (dt * (t3 - 2.0 * t2 + t))
                    + v1 * (-2.0 * t3 + 3.0 * t2)
                    + a1 * (dt * (t3 - t2))
            }

            fn same_rotation(a: Quat, b: Quat) -> bool {
                (a - b).length() < tol()
            }

            fn keys() -> Vec<Quat> {
                vec![
                    Quat::IDENTITY,
                    Quat::from_rotation_z(1.0),
                    // Negated: the same rotation, the far hemisphere.
                    -(Quat::from_rotation_x(0.3) * Quat::from_rotation_z(2.0)),
                    Quat::from_rotation_y(-2.5),
                    Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 3.0),
                ]
            }

            #[test]
            fn key_values_exact_and_clamped() {
                let times: Vec<Real> = vec![0.25, 0.5, 1.25, 2.0, 3.5];
                for interpolation in [Interpolation::Step, Interpolation::Linear] {
                    let (sk, clip) = rot_clip(interpolation, times.clone(), keys());
                    let mut out = vec![Transform::IDENTITY];
                    for (k, &t) in times.iter().enumerate() {
                        clip.sample(t, sk.rest_pose(), &mut out).unwrap();
                        assert_eq!(out[0].rotation, keys()[k], "{interpolation:?} key {k}");
                    }
                    clip.sample(-10.0, sk.rest_pose(), &mut out).unwrap();
                    assert_eq!(out[0].rotation, keys()[0]);
                    clip.sample(0.0, sk.rest_pose(), &mut out).unwrap();
                    assert_eq!(out[0].rotation, keys()[0]);
                    clip.sample(1e6, sk.rest_pose(), &mut out).unwrap();
                    assert_eq!(out[0].rotation, keys()[4]);
                    // Untracked channels keep the rest pose.
                    assert_eq!(out[0].translation, Vec3::new(7.0, 8.0, 9.0));
                    assert_eq!(out[0].scale, Vec3::ONE);
                }
                // CUBICSPLINE: the middle of each triplet, as is.
                let v: Vec<Vec3> = (0..15)
                    .map(|i| Vec3::new(i as Real, 2.0 * i as Real, -1.0))
                    .collect();
                let (sk, clip) = build(RawClip {
                    translations: vec![RawTrack {
                        joint: 0,
                        interpolation: Interpolation::CubicSpline,
                        times: times.clone(),
                        values: v.clone(),
                    }],
                    ..RawClip::default()
                });
                let mut out = vec![Transform::IDENTITY];
                for (k, &t) in times.iter().enumerate() {
                    clip.sample(t, sk.rest_pose(), &mut out).unwrap();
                    assert_eq!(out[0].translation, v[3 * k + 1]);
                }
                clip.sample(-1.0, sk.rest_pose(), &mut out).unwrap();
                assert_eq!(out[0].translation, v[1]);
                clip.sample(99.0, sk.rest_pose(), &mut out).unwrap();
                assert_eq!(out[0].translation, v[13]);
                assert_eq!(clip.duration(), 3.5);
                // Track-level sampling: a NaN time gives the first key (never a panic).
                let track = clip.translation(0).unwrap();
                assert_eq!(track.sample(Real::NAN), v[1]);
                assert_eq!(track.sample(1.25), v[7]);
                assert_eq!(clip.start(), 0.25);
            }

            #[test]
            fn step_holds_until_next_key() {
                let (sk, clip) = rot_clip(
                    Interpolation::Step,
                    vec![0.0, 1.0, 2.0],
                    keys()[..3].to_vec(),
                );
                let mut out = vec![Transform::IDENTITY];
                for (t, k) in [(0.5, 0), (0.999, 0), (1.0, 1), (1.5, 1), (2.5, 2)] {
                    clip.sample(t, sk.rest_pose(), &mut out).unwrap();
                    assert_eq!(out[0].rotation, keys()[k], "t = {t}");
                }
            }

            #[test]
            fn linear_rotation_is_the_spec_slerp_with_the_sign_rule() {
                let times: Vec<Real> = vec![0.0, 1.0, 1.5, 4.0, 4.1];
                let (sk, clip) = rot_clip(Interpolation::Linear, times.clone(), keys());
                let mut out = vec![Transform::IDENTITY];
                for i in 0..=400 {
                    let t = i as Real * 0.0103;
                    let k = times.iter().rposition(|&x| x <= t).unwrap().min(3);
                    let s = ((t - times[k]) / (times[k + 1] - times[k])).min(1.0);
                    // Past the last key: its value as is (the formula at s = 1 would give sign * v).
                    let expected = if t >= 4.1 {
                        keys()[4]
                    } else {
                        spec_slerp(keys()[k], keys()[k + 1], s)
                    };
                    clip.sample(t, sk.rest_pose(), &mut out).unwrap();
                    assert!(
                        same_rotation(out[0].rotation, expected),
                        "t = {t}: {:?} vs {expected:?}",
                        out[0].rotation
                    );
                    assert!((out[0].rotation.length() - 1.0).abs() < tol());
                }
                // Between key 1 and the negated key 2 the path is the short arc: the angle to key 1
                // grows monotonically to the (small) angle between the two rotations.
                let direct = keys()[1].angle_between(keys()[2]);
                assert!(direct < 2.5, "{direct}");
                let mut last: Real = 0.0;
                for i in 1..=50 {
                    clip.sample(1.0 + 0.01 * i as Real, sk.rest_pose(), &mut out)
                        .unwrap();
                    let angle = keys()[1].angle_between(out[0].rotation);
                    assert!(angle >= last - tol() && angle <= direct + tol());
                    last = angle;
                }
            }

            #[test]
            fn q_and_minus_q_keys_hold_still() {
                // q then -q: the same rotation; the sign rule must not swing through 360°.
                let q = Quat::from_axis_angle(Vec3::new(0.0, 0.6, 0.8), 1.2);
                let (sk, clip) = rot_clip(Interpolation::Linear, vec![0.0, 1.0], vec![q, -q]);
                let mut out = vec![Transform::IDENTITY];
                for i in 0..=20 {
                    clip.sample(i as Real / 20.0, sk.rest_pose(), &mut out)
                        .unwrap();
                    let r = out[0].rotation;
                    assert!(same_rotation(r, q) || same_rotation(r, -q), "{r:?}");
                    // Until the last key (returned as is, -q) the result stays on q's side.
                    if i < 20 {
                        assert!(same_rotation(r, q), "i = {i}: {r:?}");
                    }
                }
                // Opposite ends of a half turn: q0 = identity, q1 = -Rz(90°): slerp takes the sign
                // of the dot (negative) and passes through Rz(45°), not Rz(-135°).
                let (sk, clip) = rot_clip(
                    Interpolation::Linear,
                    vec![0.0, 1.0],
                    vec![
                        Quat::IDENTITY,
                        -Quat::from_rotation_z(0.5 * std::$m::consts::PI as Real),
                    ],
                );
                clip.sample(0.5, sk.rest_pose(), &mut out).unwrap();
                assert!(same_rotation(
                    out[0].rotation,
                    Quat::from_rotation_z(0.25 * std::$m::consts::PI as Real)
                ));
            }

            #[test]
            fn cubic_rotation_is_normalised_hermite() {
                let times: Vec<Real> = vec![0.0, 0.5, 2.0];
                let ks = keys();
                // in-tangent, value, out-tangent per key; tangents of any size.
                let tangent =
                    |i: usize| Quat::from_xyzw(0.3 * i as Real, -0.2, 0.5, 0.1 * i as Real);
                let values = vec![
                    tangent(0),
                    ks[0],
                    tangent(1),
                    tangent(2),
                    ks[1],
                    tangent(3),
                    tangent(4),
                    ks[3],
                    tangent(5),
                ];
                let (sk, clip) =
                    rot_clip(Interpolation::CubicSpline, times.clone(), values.clone());
                let mut out = vec![Transform::IDENTITY];
                for i in 0..=100 {
                    let t = i as Real * 0.02;
                    let k = if t < 0.5 { 0 } else { 1 };
                    let dt = times[k + 1] - times[k];
                    let s = ((t - times[k]) / dt).min(1.0);
                    let raw = spec_hermite(
                        values[3 * k + 1],
                        values[3 * k + 2],
                        values[3 * k + 4],
                        values[3 * k + 3],
                        dt,
                        s,
                    );
                    clip.sample(t, sk.rest_pose(), &mut out).unwrap();
                    assert!((out[0].rotation.length() - 1.0).abs() < tol(), "t = {t}");
                    assert!(same_rotation(out[0].rotation, raw.normalize()), "t = {t}");
                }
            }

            #[test]
            fn cubic_and_linear_translation() {
                let times: Vec<Real> = vec![1.0, 3.0];
                let v = vec![
                    Vec3::new(9.0, 9.0, 9.0),
                    Vec3::new(0.0, 1.0, 2.0),
                    Vec3::new(1.0, 0.0, -1.0),
                    Vec3::new(2.0, 2.0, 0.0),
                    Vec3::new(4.0, -1.0, 0.5),
                    Vec3::new(-9.0, -9.0, -9.0),
                ];
                let (sk, clip) = build(RawClip {
                    translations: vec![RawTrack {
                        joint: 0,
                        interpolation: Interpolation::CubicSpline,
                        times: times.clone(),
                        values: v.clone(),
                    }],
                    scales: vec![RawTrack {
                        joint: 0,
                        interpolation: Interpolation::Linear,
                        times: times.clone(),
                        values: vec![Vec3::ONE, Vec3::new(3.0, 1.0, 0.0)],
                    }],
                    ..RawClip::default()
                });
                let mut out = vec![Transform::IDENTITY];
                for s in [0.1, 0.25, 0.5, 0.9] {
                    clip.sample(1.0 + 2.0 * s, sk.rest_pose(), &mut out)
                        .unwrap();
                    let expected = spec_hermite(v[1], v[2], v[4], v[3], 2.0, s);
                    assert!(
                        (out[0].translation - expected).length() < tol() * 10.0,
                        "s = {s}"
                    );
                    let scale = Vec3::ONE * (1.0 - s) + Vec3::new(3.0, 1.0, 0.0) * s;
                    assert!((out[0].scale - scale).length() < tol());
                }
                // The Hermite at s = 0.5 by hand: (v0 + v1)/2 + dt (b0 - a1)/8.
                clip.sample(2.0, sk.rest_pose(), &mut out).unwrap();
                let by_hand = (v[1] + v[4]) * 0.5 + (v[2] - v[3]) * (2.0 / 8.0);
                assert!((out[0].translation - by_hand).length() < tol() * 10.0);
            }

            #[test]
            fn forward_cursor_equals_random_access() {
                let times: Vec<Real> = (0..60)
                    .map(|k| k as Real / 30.0 + 0.01 * ((k * 7) % 3) as Real)
                    .collect();
                let quats: Vec<Quat> = (0..60)
                    .map(|k| {
                        Quat::from_rotation_y(0.4 * k as Real)
                            * Quat::from_rotation_x(0.1 * k as Real)
                    })
                    .collect();
                let trans: Vec<Vec3> = (0..60)
                    .map(|k| Vec3::new(k as Real, (k as Real).sin(), 0.0))
                    .collect();
                let mut raw = RawSkeleton::default();
                raw.joints.push(RawJoint::new("a").with_children(vec![1]));
                raw.joints.push(RawJoint::new("b"));
                let (sk, _) = Skeleton::from_raw(&raw).unwrap();
                let raw = RawClip {
                    rotations: vec![
                        RawTrack {
                            joint: 0,
                            interpolation: Interpolation::Linear,
                            times: times.clone(),
                            values: quats.clone(),
                        },
                        RawTrack {
                            joint: 1,
                            interpolation: Interpolation::Step,
                            times: times.clone(),
                            values: quats,
                        },
                    ],
                    translations: vec![RawTrack {
                        joint: 1,
                        interpolation: Interpolation::Linear,
                        times,
                        values: trans,
                    }],
                    ..RawClip::default()
                };
                let (clip, _) = Clip::from_raw(&raw, &sk).unwrap();
                let mut cursor = SamplingCursor::new(&clip);
                let (mut a, mut b) = (vec![Transform::IDENTITY; 2], vec![Transform::IDENTITY; 2]);
                // Forward at 60 fps, then jumps back, far forward, and outside the range.
                let mut ts: Vec<Real> = (0..150).map(|f| f as Real / 60.0).collect();
                ts.extend([0.5, 0.49, 1.9, 0.0, 2.2, -1.0, 1.0, 1.0 + 1e-9, 0.7]);
                for &t in &ts {
                    clip.sample_forward(t, &mut cursor, sk.rest_pose(), &mut a)
                        .unwrap();
                    clip.sample(t, sk.rest_pose(), &mut b).unwrap();
                    assert_eq!(a, b, "t = {t}");
                }
                // Many times at once: the same again.
                let mut many = vec![Transform::IDENTITY; 2 * ts.len()];
                clip.sample_many(&ts, sk.rest_pose(), &mut many).unwrap();
                for (f, &t) in ts.iter().enumerate() {
                    clip.sample(t, sk.rest_pose(), &mut b).unwrap();
                    assert_eq!(&many[2 * f..2 * f + 2], &b[..]);
                }
            }

            #[test]
            fn morph_weights() {
                let raw = RawClip {
                    weights: vec![
                        RawMorphTrack {
                            node: 5,
                            interpolation: Interpolation::Linear,
                            times: vec![0.0, 2.0],
                            count: 2,
                            values: vec![0.0, 1.0, 1.0, 0.0],
                        },
                        RawMorphTrack {
                            node: 5,
                            interpolation: Interpolation::CubicSpline,
                            times: vec![0.0, 1.0],
                            count: 1,
                            // key 0: in, value, out; key 1: in, value, out.
                            values: vec![0.0, 0.0, 3.0, -3.0, 1.0, 0.0],
                        },
                    ],
                    ..RawClip::default()
                };
                let (_, clip) = build(raw);
                assert_eq!(clip.duration(), 2.0);
                let mut w = [0.0; 2];
                clip.morph_tracks()[0].sample(0.5, &mut w).unwrap();
                assert_eq!(w, [0.25, 0.75]);
                clip.morph_tracks()[0].sample(5.0, &mut w).unwrap();
                assert_eq!(w, [1.0, 0.0]);
                let mut c = [0.0];
                clip.morph_tracks()[1].sample(1.0, &mut c).unwrap();
                assert_eq!(c, [1.0]);
                clip.morph_tracks()[1].sample(0.5, &mut c).unwrap();
                let expected = spec_hermite(0.0, 3.0, 1.0, -3.0, 1.0, 0.5);
                assert!((c[0] - expected).abs() < tol(), "{c:?} vs {expected}");
            }

            #[test]
            fn non_unit_keys_are_normalised_and_reported() {
                let sk = one_joint();
                let q = Quat::from_rotation_x(0.5);
                let raw = RawClip {
                    rotations: vec![RawTrack {
                        joint: 0,
                        interpolation: Interpolation::Linear,
                        times: vec![0.0, 1.0, 2.0],
                        // within the tolerance, off by 2x, off by 0.5x
                        values: vec![q * (1.0 + 1e-6), q * 2.0, q * 0.5],
                    }],
                    ..RawClip::default()
                };
                let (clip, warnings) = Clip::from_raw(&raw, &sk).unwrap();
                assert_eq!(warnings.len(), 2, "{warnings:?}");
                match &warnings[0] {
                    Warning::NonUnitQuat {
                        joint: 0,
                        key: 1,
                        norm,
                        ..
                    } => assert!((norm - 2.0).abs() < 1e-5),
                    w => panic!("{w:?}"),
                }
                assert!(warnings[1].to_string().contains("key 2"));
                for k in 0..3 {
                    assert!((clip.rotation(0).unwrap().key_value(k).length() - 1.0).abs() < tol());
                }
                // Rest rotations too.
                let mut raw = RawSkeleton::default();
                raw.joints.push(RawJoint::new("j").with_rotation(q * 3.0));
                let (sk, warnings) = Skeleton::from_raw(&raw).unwrap();
                assert_eq!(warnings.len(), 1);
                assert!(same_rotation(sk.rest_pose()[0].rotation, q));
            }

            #[test]
            fn playback_time() {
                let d = 2.0;
                let at = |looping, speed, t| Playback { speed, looping }.clip_time(t, d);
                assert_eq!(at(Looping::Clamp, 1.0, -1.0), 0.0);
                assert_eq!(at(Looping::Clamp, 1.0, 1.5), 1.5);
                assert_eq!(at(Looping::Clamp, 2.0, 1.5), 2.0);
                assert_eq!(at(Looping::Repeat, 1.0, 2.5), 0.5);
                assert_eq!(at(Looping::Repeat, 1.0, 2.0), 0.0);
                assert_eq!(at(Looping::Repeat, 1.0, -0.5), 1.5);
                assert_eq!(at(Looping::Repeat, -1.0, 0.5), 1.5);
                assert_eq!(at(Looping::PingPong, 1.0, 2.5), 1.5);
                assert_eq!(at(Looping::PingPong, 1.0, 4.5), 0.5);
                assert_eq!(at(Looping::PingPong, 1.0, 2.0), 2.0);
                assert_eq!(at(Looping::PingPong, 0.5, 7.0), 0.5);
                assert_eq!(at(Looping::PingPong, 0.5, 5.0), 1.5);
                assert_eq!(Playback::default().clip_time(3.0, 0.0), 0.0);
                assert!(Playback::default().clip_time(Real::NAN, 1.0).is_nan());
            }
        }
    };
}

suite!(p32, f32);
suite!(p64, f64);
