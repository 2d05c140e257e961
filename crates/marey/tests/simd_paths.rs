//! The AVX2 build and the baseline build of the per-frame runtime (`marey::simd`) give bit for
//! bit the same poses and model matrices, on a random skeleton with tracks of every kind. On a
//! CPU without AVX2 both runs take the baseline build and the test still checks determinism.

macro_rules! suite {
    ($name:ident, $m:ident) => {
        mod $name {
            use marey::$m::anim::*;
            use marey::$m::{Mat4, Quat, Real, Vec3};

            /// 30 joints (random parents), and a clip with LINEAR, STEP and CUBICSPLINE tracks
            /// on two sets of key times, constant tracks, and channels without a track.
            fn figure() -> (Skeleton, Clip) {
                let mut state = 0x9e37_79b9_7f4a_7c15u64;
                let mut next = move || {
                    state = state
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1_442_695_040_888_963_407);
                    ((state >> 11) as f64 / (1u64 << 53) as f64) as Real
                };
                let n = 30;
                let mut raw = RawSkeleton::default();
                for i in 0..n {
                    raw.joints.push(
                        RawJoint::new(format!("j{i}"))
                            .with_translation(Vec3::new(next(), next(), next()))
                            .with_rotation(Quat::from_rotation_z(next())),
                    );
                }
                for i in 1..n {
                    let p = (next() * i as Real) as usize % i;
                    raw.joints[p].children.push(i);
                }
                let (sk, _) = Skeleton::from_raw(&raw).unwrap();
                let a: Vec<Real> = (0..20).map(|k| k as Real / 12.0).collect();
                let b: Vec<Real> = vec![0.05, 0.5, 0.7, 1.9];
                let mut quat = || {
                    let v = Vec3::new(next() - 0.5, next() - 0.5, next() + 0.1).normalize();
                    Quat::from_axis_angle(v, 6.0 * next())
                };
                let mut clip = RawClip::default();
                for j in 0..n {
                    let (interpolation, times) = match j % 5 {
                        0..=2 => (Interpolation::Linear, a.clone()),
                        3 => (Interpolation::Step, b.clone()),
                        _ => (Interpolation::CubicSpline, b.clone()),
                    };
                    let keys = times.len() * if j % 5 == 4 { 3 } else { 1 };
                    let values = (0..keys).map(|_| quat()).collect();
                    if j != 7 {
                        clip.rotations.push(RawTrack {
                            joint: j,
                            interpolation,
                            times,
                            values,
                        });
                    }
                }
                for j in (0..n).step_by(3) {
                    let times = if j % 2 == 0 { a.clone() } else { b.clone() };
                    let values = (0..times.len())
                        .map(|k| Vec3::new(k as Real, 0.5 * j as Real, 1.0))
                        .collect::<Vec<_>>();
                    clip.translations.push(RawTrack {
                        joint: j,
                        interpolation: Interpolation::Linear,
                        times: times.clone(),
                        values: values.clone(),
                    });
                    clip.scales.push(RawTrack {
                        joint: (j + 1) % n,
                        interpolation: Interpolation::Linear,
                        times,
                        values: values.iter().map(|v| *v * 0.1 + Vec3::ONE).collect(),
                    });
                }
                let (clip, _) = Clip::from_raw(&clip, &sk).unwrap();
                (sk, clip)
            }

            /// Poses and model matrices at many times (between keys, at keys, outside).
            fn run(sk: &Skeleton, clip: &Clip) -> (Vec<Transform>, Vec<Mat4>) {
                let j = sk.num_joints();
                let times: Vec<Real> = (-3..140).map(|f| f as Real / 60.0).collect();
                let mut poses = vec![Transform::IDENTITY; times.len() * j];
                let mut cursor = SamplingCursor::new(clip);
                let mut models = vec![Mat4::IDENTITY; times.len() * j];
                for (f, &t) in times.iter().enumerate() {
                    let pose = &mut poses[f * j..(f + 1) * j];
                    clip.sample_forward(t, &mut cursor, sk.rest_pose(), pose)
                        .unwrap();
                    let root = Mat4::from_translation(Vec3::new(t, 1.0, 0.0));
                    local_to_model(sk, pose, root, &mut models[f * j..(f + 1) * j]).unwrap();
                }
                let mut many = vec![Transform::IDENTITY; times.len() * j];
                clip.sample_many(&times, sk.rest_pose(), &mut many).unwrap();
                assert_eq!(many, poses);
                let mut batch = vec![Mat4::IDENTITY; times.len() * j];
                let roots: Vec<Mat4> = times
                    .iter()
                    .map(|&t| Mat4::from_translation(Vec3::new(t, 1.0, 0.0)))
                    .collect();
                local_to_model_batch(sk, &poses, &roots, &mut batch).unwrap();
                assert_eq!(batch, models);
                (poses, models)
            }

            pub fn builds_agree() {
                let (sk, clip) = figure();
                marey::simd::force_portable(true);
                let portable = run(&sk, &clip);
                marey::simd::force_portable(false);
                let chosen = run(&sk, &clip);
                assert!(portable == chosen);
            }
        }
    };
}

suite!(f32, f32);
suite!(f64, f64);

/// One test for both precisions: the build switch is global, so the two must not overlap.
#[test]
fn avx2_and_baseline_builds_agree_bit_for_bit() {
    f32::builds_agree();
    f64::builds_agree();
}
