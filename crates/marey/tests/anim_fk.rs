//! Forward kinematics on a small hierarchy with hand-computed world positions; subtree updates;
//! batch FK equal to per-frame FK bit for bit; skinning matrices.

macro_rules! suite {
    ($name:ident, $m:ident) => {
        mod $name {
            use marey::$m::anim::*;
            use marey::$m::{Mat4, Quat, Real, Vec3};

            fn tol() -> Real {
                if Real::EPSILON < 1e-10 {
                    1e-12
                } else {
                    1e-5
                }
            }

            fn close(a: Vec3, b: Vec3) -> bool {
                (a - b).abs().max_element() < tol()
            }

            //            root          t = (1, 0, 0), r = 90° about z
            //           /    \
            //       spine     leg      spine: t = (0, 2, 0), s = 2;  leg: t = (0, -1, 0)
            //         |
            //        head              head: t = (1, 0, 0)
            //
            // Rz(90°) maps x to y and y to -x. World positions, by hand:
            //   root  = (1, 0, 0)
            //   spine = (1, 0, 0) + Rz(0, 2, 0)                       = (-1, 0, 0)
            //   head  = root(spine(1, 0, 0)) = root((0, 2, 0) + 2 (1, 0, 0)) = root(2, 2, 0)
            //         = (1, 0, 0) + Rz(2, 2, 0) = (1, 0, 0) + (-2, 2, 0) = (-1, 2, 0)
            //   leg   = (1, 0, 0) + Rz(0, -1, 0) = (1, 0, 0) + (1, 0, 0) = (2, 0, 0)
            //
            // The raw order is scrambled (head, leg, root, spine) to exercise the index maps.
            fn figure() -> Skeleton {
                let mut raw = RawSkeleton::default();
                raw.joints
                    .push(RawJoint::new("head").with_translation(Vec3::X));
                raw.joints
                    .push(RawJoint::new("leg").with_translation(Vec3::new(0.0, -1.0, 0.0)));
                raw.joints.push(
                    RawJoint::new("root")
                        .with_translation(Vec3::X)
                        .with_rotation(Quat::from_rotation_z(0.5 * (std::$m::consts::PI as Real)))
                        .with_children(vec![3, 1]),
                );
                raw.joints.push(
                    RawJoint::new("spine")
                        .with_translation(Vec3::new(0.0, 2.0, 0.0))
                        .with_scale(Vec3::splat(2.0))
                        .with_children(vec![0]),
                );
                let (sk, warnings) = Skeleton::from_raw(&raw).unwrap();
                assert!(warnings.is_empty());
                sk
            }

            #[test]
            fn runtime_order_and_maps() {
                let sk = figure();
                assert_eq!(sk.names(), ["root", "spine", "head", "leg"]);
                assert_eq!(sk.parents(), [NO_PARENT, 0, 1, 0]);
                assert_eq!(sk.raw_order(), [2, 3, 0, 1]);
                for i in 0..4 {
                    assert_eq!(sk.from_raw_index(sk.raw_index(i)), Some(i));
                }
                assert_eq!(sk.from_raw_index(4), None);
                assert_eq!(sk.find("leg"), Some(3));
                assert_eq!(sk.find("tail"), None);
                assert_eq!(sk.name(2), Some("head"));
                assert_eq!(sk.parent(0), None);
                assert_eq!(sk.parent(2), Some(1));
                assert_eq!(sk.children(0).collect::<Vec<_>>(), [1, 3]);
                assert_eq!(sk.children(2).count(), 0);
                assert_eq!(
                    (0..4).map(|i| sk.subtree_end(i)).collect::<Vec<_>>(),
                    [4, 3, 3, 4]
                );
            }

            #[test]
            fn world_positions_by_hand() {
                let sk = figure();
                let mut models = vec![Mat4::IDENTITY; 4];
                let mut p = vec![Vec3::ZERO; 4];
                local_to_model(&sk, sk.rest_pose(), Mat4::IDENTITY, &mut models).unwrap();
                model_positions(&models, &mut p).unwrap();
                let expected = [
                    Vec3::new(1.0, 0.0, 0.0),
                    Vec3::new(-1.0, 0.0, 0.0),
                    Vec3::new(-1.0, 2.0, 0.0),
                    Vec3::new(2.0, 0.0, 0.0),
                ];
                for i in 0..4 {
                    assert!(
                        close(p[i], expected[i]),
                        "joint {i}: {:?} vs {:?}",
                        p[i],
                        expected[i]
                    );
                }
                // The head's matrix carries the spine's scale 2 and the root's turn.
                let x = models[2].transform_vector3(Vec3::X);
                assert!(close(x, Vec3::new(0.0, 2.0, 0.0)), "{x:?}");

                // A root transform moves everything: up 5 along z.
                local_to_model(
                    &sk,
                    sk.rest_pose(),
                    Mat4::from_translation(Vec3::new(0.0, 0.0, 5.0)),
                    &mut models,
                )
                .unwrap();
                model_positions(&models, &mut p).unwrap();
                for i in 0..4 {
                    assert!(
                        close(p[i], expected[i] + Vec3::new(0.0, 0.0, 5.0)),
                        "joint {i}"
                    );
                }
            }

            #[test]
            fn subtree_update() {
                let sk = figure();
                let mut pose = sk.rest_pose().to_vec();
                let mut full = vec![Mat4::IDENTITY; 4];
                local_to_model(&sk, &pose, Mat4::IDENTITY, &mut full).unwrap();
                // Turn the spine by -90° about z: the head goes to root(spine'(1, 0, 0)) with
                // spine'(1, 0, 0) = (0, 2, 0) + 2 Rz(-90°)(1, 0, 0) = (0, 2, 0) + (0, -2, 0) = (0, 0, 0),
                // which the root maps to its own position (1, 0, 0).
                pose[1].rotation = Quat::from_rotation_z(-0.5 * (std::$m::consts::PI as Real));
                let mut part = full.clone();
                local_to_model_from(&sk, 1, &pose, Mat4::IDENTITY, &mut part).unwrap();
                let mut again = vec![Mat4::IDENTITY; 4];
                local_to_model(&sk, &pose, Mat4::IDENTITY, &mut again).unwrap();
                assert_eq!(part, again);
                assert_eq!(part[3], full[3]); // the leg is outside the subtree: untouched
                assert_eq!(part[0], full[0]);
                assert!(close(part[2].w_axis.truncate(), Vec3::new(1.0, 0.0, 0.0)));
                // From a root: the whole tree below it.
                let mut from_root = vec![Mat4::IDENTITY; 4];
                local_to_model_from(&sk, 0, &pose, Mat4::IDENTITY, &mut from_root).unwrap();
                assert_eq!(from_root, again);
            }

            /// The batch and `local_to_model_with` give every bit of the per-frame result, the
            /// last row included, for 0 to 9 frames and 37, per-frame roots and one root, roots
            /// that are not affine.
            #[test]
            fn batch_equals_per_frame_bit_for_bit() {
                let sk = figure();
                let j = sk.num_joints();
                let bits = |m: &[Mat4]| -> Vec<_> {
                    m.iter()
                        .flat_map(|m| m.to_cols_array().map(|x| x.to_bits()))
                        .collect()
                };
                for frames in (0..10).chain([37]) {
                    let mut local = Vec::new();
                    let mut roots = Vec::new();
                    for f in 0..frames {
                        let x = f as Real * 0.37;
                        for (j, rest) in sk.rest_pose().iter().enumerate() {
                            let a = x + j as Real;
                            local.push(Transform::from_trs(
                                rest.translation + Vec3::new(a.sin(), a.cos(), -0.1 * a),
                                (Quat::from_rotation_x(a) * Quat::from_rotation_y(0.5 * a))
                                    .normalize(),
                                Vec3::new(1.0, 1.0 + 0.1 * a.sin(), -0.5),
                            ));
                        }
                        let mut root = Mat4::from_rotation_translation(
                            Quat::from_rotation_z(x),
                            Vec3::new(x, 0.0, 1.0),
                        );
                        root.x_axis.w = -0.25 * x; // a projective last row
                        root.w_axis.w = 1.0 + x;
                        roots.push(root);
                    }
                    let mut batch = vec![Mat4::IDENTITY; frames * j];
                    local_to_model_batch(&sk, &local, &roots, &mut batch).unwrap();
                    let mut one = vec![Mat4::IDENTITY; j];
                    for f in 0..frames {
                        local_to_model(&sk, &local[f * j..(f + 1) * j], roots[f], &mut one)
                            .unwrap();
                        assert_eq!(bits(&batch[f * j..(f + 1) * j]), bits(&one), "frame {f}");
                        // The same through an accessor.
                        let mut with = vec![Mat4::IDENTITY; j];
                        local_to_model_with(&sk, |i| local[f * j + i], roots[f], &mut with)
                            .unwrap();
                        assert_eq!(bits(&with), bits(&one), "frame {f}");
                        let short = local_to_model_with(&sk, |i| local[i], roots[f], &mut one[1..]);
                        assert!(matches!(short, Err(marey::Error::Length { .. })));
                    }
                    // One root for all frames.
                    if frames > 5 {
                        local_to_model_batch(&sk, &local, &roots[..1], &mut batch).unwrap();
                        for f in [1, 5] {
                            local_to_model(&sk, &local[f * j..(f + 1) * j], roots[0], &mut one)
                                .unwrap();
                            assert_eq!(bits(&batch[f * j..(f + 1) * j]), bits(&one));
                        }
                    }
                }
            }

            #[test]
            fn matches_the_recursive_definition_on_random_forests() {
                // An LCG, for fixed pseudo-random inputs.
                let mut state = 0x2545_f491_4f6c_dd1du64;
                let mut next = move || {
                    state = state
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1_442_695_040_888_963_407);
                    ((state >> 11) as f64 / (1u64 << 53) as f64) as Real
                };
                for n in [1usize, 2, 7, 40] {
                    // Raw joint i's parent is a random earlier joint or none; then the raw order
                    // is reversed so that children come before parents in raw order.
                    let parent: Vec<Option<usize>> = (0..n)
                        .map(|i| {
                            if i == 0 || next() < 0.2 {
                                None
                            } else {
                                Some((next() * i as Real) as usize % i)
                            }
                        })
                        .collect();
                    let raw_of = |i: usize| n - 1 - i;
                    let mut raw = RawSkeleton {
                        joints: vec![RawJoint::new(""); n],
                    };
                    for i in 0..n {
                        let j = &mut raw.joints[raw_of(i)];
                        j.name = format!("j{i}");
                        j.translation = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 4.0;
                        j.rotation = Quat::from_axis_angle(
                            Vec3::new(next(), next(), next() + 0.1).normalize(),
                            6.0 * next(),
                        );
                        j.scale = Vec3::new(0.5 + next(), 0.5 + next(), 0.5 + next());
                        if let Some(p) = parent[i] {
                            raw.joints[raw_of(p)].children.push(raw_of(i));
                        }
                    }
                    let (sk, _) = Skeleton::from_raw(&raw).unwrap();
                    // The FK order: every joint once, each after its parent, by depth.
                    let order = sk.by_depth();
                    let mut seen = vec![false; n];
                    let depth = |mut j: usize| {
                        let mut d = 0;
                        while let Some(p) = sk.parent(j) {
                            (j, d) = (p, d + 1);
                        }
                        d
                    };
                    for (k, &j) in order.iter().enumerate() {
                        let j = j as usize;
                        assert!(!seen[j] && sk.parent(j).is_none_or(|p| seen[p]), "n = {n}");
                        seen[j] = true;
                        if k > 0 {
                            assert!(depth(order[k - 1] as usize) <= depth(j), "n = {n}");
                        }
                    }
                    assert!(seen.iter().all(|&s| s), "n = {n}");
                    let root = Mat4::from_rotation_translation(
                        Quat::from_rotation_y(0.7),
                        Vec3::new(1.0, 2.0, 3.0),
                    );
                    let mut models = vec![Mat4::IDENTITY; n];
                    local_to_model(&sk, sk.rest_pose(), root, &mut models).unwrap();
                    for i in 0..n {
                        // Walk up from joint i in raw terms, multiplying on the left.
                        let mut m = Mat4::IDENTITY;
                        let mut k = Some(i);
                        while let Some(j) = k {
                            let r = &raw.joints[raw_of(j)];
                            m = Mat4::from_scale_rotation_translation(
                                r.scale,
                                r.rotation,
                                r.translation,
                            ) * m;
                            k = parent[j];
                        }
                        m = root * m;
                        let runtime = sk.from_raw_index(raw_of(i)).unwrap();
                        assert_eq!(sk.name(runtime), Some(format!("j{i}").as_str()));
                        let scale = m
                            .abs()
                            .to_cols_array()
                            .iter()
                            .fold(1.0 as Real, |a, &b| a.max(b));
                        assert!(
                            models[runtime].abs_diff_eq(m, tol() * 100.0 * scale),
                            "n = {n}, joint {i}"
                        );
                    }
                }
            }

            #[test]
            fn skinning_at_bind_pose_is_identity() {
                let sk = figure();
                let mut models = vec![Mat4::IDENTITY; 4];
                local_to_model(&sk, sk.rest_pose(), Mat4::IDENTITY, &mut models).unwrap();
                // Skin over head and leg (raw 0 and 1), bound at the rest pose.
                let raw = RawSkin {
                    name: "body".into(),
                    joints: vec![0, 1],
                    inverse_bind_matrices: vec![models[2].inverse(), models[3].inverse()],
                };
                let skin = Skin::from_raw(&raw, &sk).unwrap();
                assert_eq!(skin.joints(), [2, 3]);
                let mut out = [Mat4::ZERO; 2];
                skin.skinning_matrices(&models, &mut out).unwrap();
                for m in out {
                    assert!(m.abs_diff_eq(Mat4::IDENTITY, tol() * 10.0), "{m:?}");
                }
                let bind = skin.bind_pose();
                assert!(bind[0].abs_diff_eq(models[2], tol() * 10.0));
                // No matrices given: identities (glTF's default).
                let skin = Skin::from_raw(
                    &RawSkin {
                        joints: vec![1],
                        ..RawSkin::default()
                    },
                    &sk,
                )
                .unwrap();
                assert_eq!(skin.inverse_bind_matrices(), [Mat4::IDENTITY]);
            }
        }
    };
}

suite!(p32, f32);
suite!(p64, f64);
