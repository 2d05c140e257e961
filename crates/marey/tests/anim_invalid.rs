//! Every invalid input of the animation runtime, each in its own block: the builders, samplers,
//! forward kinematics, blending and skins return the documented `Error`, never panic.

macro_rules! suite {
    ($name:ident, $m:ident) => {
        mod $name {
            use marey::$m::anim::*;
            use marey::$m::{Mat4, Quat, Real, Vec3};
            use marey::Error;

            fn chain() -> Skeleton {
                let mut raw = RawSkeleton::default();
                raw.joints.push(RawJoint::new("a").with_children(vec![1]));
                raw.joints.push(RawJoint::new("b").with_children(vec![2]));
                raw.joints.push(RawJoint::new("c"));
                Skeleton::from_raw(&raw).unwrap().0
            }

            fn track<T>(
                joint: usize,
                interpolation: Interpolation,
                times: Vec<Real>,
                values: Vec<T>,
            ) -> RawTrack<T> {
                RawTrack {
                    joint,
                    interpolation,
                    times,
                    values,
                }
            }

            fn invalid_children(raw: &RawSkeleton) -> String {
                match raw.validate() {
                    Err(Error::InvalidArgument {
                        what: "children",
                        message,
                    }) => {
                        assert_eq!(
                            Skeleton::from_raw(raw).unwrap_err(),
                            raw.validate().unwrap_err()
                        );
                        message
                    }
                    other => panic!("expected a `children` error, got {other:?}"),
                }
            }

            #[test]
            fn invalid_skeletons() {
                let joints = |children: &[&[usize]]| RawSkeleton {
                    joints: children
                        .iter()
                        .enumerate()
                        .map(|(i, c)| RawJoint::new(format!("j{i}")).with_children(c.to_vec()))
                        .collect(),
                };
                {
                    // A valid forest, for contrast: two roots.
                    let raw = joints(&[&[1], &[], &[]]);
                    assert!(raw.validate().is_ok());
                }
                {
                    // Child (i.e. parent link) out of range.
                    let m = invalid_children(&joints(&[&[1], &[3], &[]]));
                    assert!(m.contains("child 3") && m.contains("3 joints"), "{m}");
                }
                {
                    // Joint as its own child.
                    let m = invalid_children(&joints(&[&[0]]));
                    assert!(m.contains("itself"), "{m}");
                }
                {
                    // Two parents.
                    let m = invalid_children(&joints(&[&[2], &[2], &[]]));
                    assert!(m.contains("two parents, 0 and 1"), "{m}");
                }
                {
                    // The same child twice under one parent.
                    let m = invalid_children(&joints(&[&[1, 1], &[]]));
                    assert!(m.contains("two parents"), "{m}");
                }
                {
                    // A cycle with no root at all.
                    let m = invalid_children(&joints(&[&[1], &[0]]));
                    assert!(m.contains("cycle"), "{m}");
                }
                {
                    // A cycle beside a valid tree.
                    let m = invalid_children(&joints(&[&[], &[2], &[3], &[1]]));
                    assert!(m.contains("joint 1") && m.contains("cycle"), "{m}");
                }
                {
                    let mut raw = joints(&[&[1], &[]]);
                    raw.joints[1].translation = Vec3::new(0.0, Real::NAN, 0.0);
                    assert!(matches!(
                        raw.validate(),
                        Err(Error::NonFinite {
                            what: "rest translation",
                            index: 1,
                            ..
                        })
                    ));
                }
                {
                    let mut raw = joints(&[&[1], &[]]);
                    raw.joints[0].rotation = Quat::from_xyzw(0.0, Real::INFINITY, 0.0, 1.0);
                    assert!(matches!(
                        raw.validate(),
                        Err(Error::NonFinite {
                            what: "rest rotation",
                            index: 0,
                            ..
                        })
                    ));
                }
                {
                    let mut raw = joints(&[&[1], &[]]);
                    raw.joints[1].scale = Vec3::new(1.0, 1.0, Real::NEG_INFINITY);
                    assert!(matches!(
                        raw.validate(),
                        Err(Error::NonFinite {
                            what: "rest scale",
                            index: 1,
                            ..
                        })
                    ));
                }
                {
                    let mut raw = joints(&[&[1], &[]]);
                    raw.joints[1].rotation = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
                    assert!(matches!(
                        raw.validate(),
                        Err(Error::Degenerate {
                            what: "rest rotation",
                            index: 1,
                            ..
                        })
                    ));
                }
                {
                    let raw = RawSkeleton {
                        joints: vec![RawJoint::new("x"); MAX_JOINTS + 1],
                    };
                    assert!(matches!(
                        raw.validate(),
                        Err(Error::Length { what: "joints", .. })
                    ));
                }
            }

            #[test]
            fn invalid_clips() {
                let sk = chain();
                let lin = Interpolation::Linear;
                let cubic = Interpolation::CubicSpline;
                let build = |c: &RawClip| Clip::from_raw(c, &sk).map(|_| ());
                let with_t = |t: RawTrack<Vec3>| RawClip {
                    translations: vec![t],
                    ..RawClip::default()
                };
                let with_r = |t: RawTrack<Quat>| RawClip {
                    rotations: vec![t],
                    ..RawClip::default()
                };
                let v = Vec3::ONE;
                {
                    // Valid, for contrast.
                    assert!(build(&with_t(track(2, lin, vec![0.0, 1.0], vec![v, v]))).is_ok());
                    assert!(build(&with_t(track(2, cubic, vec![0.0, 1.0], vec![v; 6]))).is_ok());
                }
                {
                    // A track for a joint the skeleton lacks.
                    let e = build(&with_t(track(3, lin, vec![0.0], vec![v])));
                    assert!(
                        matches!(
                            e,
                            Err(Error::InvalidArgument {
                                what: "translations",
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    // Two tracks for the same joint and channel.
                    let t = track(1, lin, vec![0.0], vec![v]);
                    let clip = RawClip {
                        scales: vec![t.clone(), t],
                        ..RawClip::default()
                    };
                    let e = build(&clip);
                    assert!(
                        matches!(e, Err(Error::InvalidArgument { what: "scales", .. })),
                        "{e:?}"
                    );
                }
                {
                    let e = build(&with_t(track(0, lin, vec![0.0, Real::NAN], vec![v, v])));
                    assert!(
                        matches!(
                            e,
                            Err(Error::NonFinite {
                                what: "times",
                                index: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    // Equal consecutive times (glTF: strictly increasing).
                    let e = build(&with_t(track(0, lin, vec![0.0, 1.0, 1.0], vec![v; 3])));
                    assert!(
                        matches!(
                            e,
                            Err(Error::NotIncreasing {
                                what: "times",
                                index: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = build(&with_r(track(
                        0,
                        Interpolation::Step,
                        vec![0.5, 0.25],
                        vec![Quat::IDENTITY; 2],
                    )));
                    assert!(
                        matches!(
                            e,
                            Err(Error::NotIncreasing {
                                what: "times",
                                index: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = build(&with_t(track(0, lin, vec![], vec![])));
                    assert!(
                        matches!(
                            e,
                            Err(Error::TooFewKeys {
                                what: "times",
                                needed: 1,
                                found: 0
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    // CUBICSPLINE needs 2 keys.
                    let e = build(&with_t(track(0, cubic, vec![0.0], vec![v; 3])));
                    assert!(
                        matches!(
                            e,
                            Err(Error::TooFewKeys {
                                what: "times",
                                needed: 2,
                                found: 1
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    // CUBICSPLINE with one value per key instead of three.
                    let e = build(&with_t(track(0, cubic, vec![0.0, 1.0], vec![v; 2])));
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "values",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    // LINEAR with three values per key.
                    let e = build(&with_r(track(
                        0,
                        lin,
                        vec![0.0, 1.0],
                        vec![Quat::IDENTITY; 6],
                    )));
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "values",
                                found: 6,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = build(&with_t(track(
                        0,
                        lin,
                        vec![0.0, 1.0],
                        vec![v, Vec3::new(Real::NAN, 0.0, 0.0)],
                    )));
                    assert!(
                        matches!(
                            e,
                            Err(Error::NonFinite {
                                what: "translations",
                                index: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let zero = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
                    let e = build(&with_r(track(
                        0,
                        lin,
                        vec![0.0, 1.0],
                        vec![Quat::IDENTITY, zero],
                    )));
                    assert!(
                        matches!(
                            e,
                            Err(Error::Degenerate {
                                what: "rotations",
                                index: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    // A zero CUBICSPLINE *tangent* is fine; a zero value is not.
                    let zero = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
                    let q = Quat::IDENTITY;
                    assert!(build(&with_r(track(
                        0,
                        cubic,
                        vec![0.0, 1.0],
                        vec![zero, q, zero, zero, q, zero]
                    )))
                    .is_ok());
                    let e = build(&with_r(track(
                        0,
                        cubic,
                        vec![0.0, 1.0],
                        vec![zero, q, zero, zero, zero, zero],
                    )));
                    assert!(
                        matches!(
                            e,
                            Err(Error::Degenerate {
                                what: "rotations",
                                index: 4,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let m = RawMorphTrack {
                        node: 0,
                        interpolation: lin,
                        times: vec![0.0],
                        count: 0,
                        values: vec![],
                    };
                    let e = build(&RawClip {
                        weights: vec![m],
                        ..RawClip::default()
                    });
                    assert!(
                        matches!(e, Err(Error::InvalidArgument { what: "count", .. })),
                        "{e:?}"
                    );
                }
                {
                    // Morph weights: 2 keys x 3 weights needed, 5 given.
                    let m = RawMorphTrack {
                        node: 0,
                        interpolation: lin,
                        times: vec![0.0, 1.0],
                        count: 3,
                        values: vec![0.0; 5],
                    };
                    let e = build(&RawClip {
                        weights: vec![m],
                        ..RawClip::default()
                    });
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "values",
                                found: 5,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let m = RawMorphTrack {
                        node: 0,
                        interpolation: lin,
                        times: vec![0.0],
                        count: 1,
                        values: vec![Real::NAN],
                    };
                    let e = build(&RawClip {
                        weights: vec![m],
                        ..RawClip::default()
                    });
                    assert!(
                        matches!(
                            e,
                            Err(Error::NonFinite {
                                what: "weights",
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
            }

            #[test]
            fn invalid_sampling() {
                let sk = chain();
                let raw = RawClip {
                    translations: vec![track(
                        1,
                        Interpolation::Linear,
                        vec![0.0, 1.0],
                        vec![Vec3::ZERO, Vec3::X],
                    )],
                    weights: vec![RawMorphTrack {
                        node: 7,
                        interpolation: Interpolation::Step,
                        times: vec![0.0],
                        count: 2,
                        values: vec![0.5, 1.0],
                    }],
                    ..RawClip::default()
                };
                let (clip, _) = Clip::from_raw(&raw, &sk).unwrap();
                let rest = sk.rest_pose();
                let mut out = vec![Transform::IDENTITY; 3];
                {
                    assert!(clip.sample(0.5, rest, &mut out).is_ok());
                }
                {
                    let e = clip.sample(Real::NAN, rest, &mut out);
                    assert!(
                        matches!(e, Err(Error::NonFinite { what: "time", .. })),
                        "{e:?}"
                    );
                }
                {
                    let e = clip.sample(0.5, &rest[..2], &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "rest",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = clip.sample(0.5, rest, &mut out[..1]);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "out",
                                found: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    // A cursor made for a clip of another skeleton.
                    let mut one = RawSkeleton::default();
                    one.joints.push(RawJoint::new("x"));
                    let (other_sk, _) = Skeleton::from_raw(&one).unwrap();
                    let (other, _) = Clip::from_raw(&RawClip::default(), &other_sk).unwrap();
                    let mut cursor = SamplingCursor::new(&other);
                    let e = clip.sample_forward(0.5, &mut cursor, rest, &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "cursor",
                                found: 3,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = clip.sample_forward(
                        Real::INFINITY,
                        &mut SamplingCursor::new(&clip),
                        rest,
                        &mut out,
                    );
                    assert!(
                        matches!(e, Err(Error::NonFinite { what: "time", .. })),
                        "{e:?}"
                    );
                }
                {
                    let mut many = vec![Transform::IDENTITY; 5];
                    let e = clip.sample_many(&[0.0, 1.0], rest, &mut many);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "out",
                                found: 5,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                    let mut many = vec![Transform::IDENTITY; 6];
                    let e = clip.sample_many(&[0.0, Real::NAN], rest, &mut many);
                    assert!(
                        matches!(
                            e,
                            Err(Error::NonFinite {
                                what: "times",
                                index: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let mut w = [0.0; 3];
                    let e = clip.morph_tracks()[0].sample(0.0, &mut w);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "out",
                                found: 3,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                    let e = clip.morph_tracks()[0].sample(Real::NAN, &mut w[..2]);
                    assert!(
                        matches!(e, Err(Error::NonFinite { what: "time", .. })),
                        "{e:?}"
                    );
                }
            }

            #[test]
            fn invalid_forward_kinematics() {
                let sk = chain();
                let pose = sk.rest_pose().to_vec();
                let mut out = vec![Mat4::IDENTITY; 3];
                {
                    assert!(local_to_model(&sk, &pose, Mat4::IDENTITY, &mut out).is_ok());
                }
                {
                    let e = local_to_model(&sk, &pose[..2], Mat4::IDENTITY, &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "local",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = local_to_model(&sk, &pose, Mat4::IDENTITY, &mut out[..1]);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "out",
                                found: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = local_to_model_from(&sk, 3, &pose, Mat4::IDENTITY, &mut out);
                    assert!(
                        matches!(e, Err(Error::InvalidArgument { what: "joint", .. })),
                        "{e:?}"
                    );
                }
                {
                    // 7 transforms are not whole frames of 3 joints.
                    let local = vec![Transform::IDENTITY; 7];
                    let mut o = vec![Mat4::IDENTITY; 7];
                    let e = local_to_model_batch(&sk, &local, &[Mat4::IDENTITY], &mut o);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "local",
                                found: 7,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let local = vec![Transform::IDENTITY; 6];
                    let mut o = vec![Mat4::IDENTITY; 3];
                    let e = local_to_model_batch(&sk, &local, &[Mat4::IDENTITY], &mut o);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "out",
                                found: 3,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    // 2 frames take 1 or 2 root transforms, not 3.
                    let local = vec![Transform::IDENTITY; 6];
                    let mut o = vec![Mat4::IDENTITY; 6];
                    let e = local_to_model_batch(&sk, &local, &[Mat4::IDENTITY; 3], &mut o);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "roots",
                                found: 3,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let mut p = vec![Vec3::ZERO; 2];
                    let e = model_positions(&out, &mut p);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "out",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
            }

            #[test]
            fn invalid_blending() {
                let a = vec![Transform::IDENTITY; 3];
                let short = vec![Transform::IDENTITY; 2];
                let mut out = vec![Transform::IDENTITY; 3];
                {
                    assert!(blend(&[Layer::new(&a, 1.0)], &a, 0.1, &mut out).is_ok());
                }
                {
                    let e = blend(
                        &[Layer::new(&a, 1.0), Layer::new(&short, 1.0)],
                        &a,
                        0.1,
                        &mut out,
                    );
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "pose",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = blend(&[Layer::new(&a, 1.0)], &short, 0.1, &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "rest",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = blend(
                        &[Layer::new(&a, 1.0).with_mask(&[1.0, 1.0])],
                        &a,
                        0.1,
                        &mut out,
                    );
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "mask",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = blend(
                        &[Layer::new(&a, 1.0), Layer::new(&a, Real::NAN)],
                        &a,
                        0.1,
                        &mut out,
                    );
                    assert!(
                        matches!(
                            e,
                            Err(Error::NonFinite {
                                what: "weight",
                                index: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = blend(&[Layer::new(&a, -1.0)], &a, 0.1, &mut out);
                    assert!(
                        matches!(e, Err(Error::InvalidArgument { what: "weight", .. })),
                        "{e:?}"
                    );
                }
                {
                    let e = blend(
                        &[Layer::new(&a, 1.0).with_mask(&[1.0, -0.5, 1.0])],
                        &a,
                        0.1,
                        &mut out,
                    );
                    assert!(
                        matches!(e, Err(Error::InvalidArgument { what: "mask", .. })),
                        "{e:?}"
                    );
                }
                {
                    let e = blend(
                        &[Layer::new(&a, 1.0).with_mask(&[1.0, Real::NAN, 1.0])],
                        &a,
                        0.1,
                        &mut out,
                    );
                    assert!(
                        matches!(
                            e,
                            Err(Error::NonFinite {
                                what: "mask",
                                index: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = blend(&[Layer::new(&a, 1.0)], &a, 0.0, &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::InvalidArgument {
                                what: "threshold",
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = additive_delta(&a, &short, &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "pose",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let e = add(&[Layer::new(&short, 1.0)], &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "pose",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                    let e = add(&[Layer::new(&a, Real::INFINITY)], &mut out);
                    assert!(
                        matches!(e, Err(Error::NonFinite { what: "weight", .. })),
                        "{e:?}"
                    );
                }
                {
                    let e = cross_fade(&a, &a, Real::NAN, 1.0, &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::NonFinite {
                                what: "elapsed",
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                    let e = cross_fade(&a, &short, 0.5, 1.0, &mut out);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "to",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
            }

            #[test]
            fn invalid_skins() {
                let sk = chain();
                let skin = |joints: Vec<usize>, ibm: Vec<Mat4>| RawSkin {
                    name: "s".into(),
                    joints,
                    inverse_bind_matrices: ibm,
                };
                {
                    assert!(Skin::from_raw(&skin(vec![0, 2], vec![]), &sk).is_ok());
                }
                {
                    let e = Skin::from_raw(&skin(vec![0, 3], vec![]), &sk);
                    assert!(
                        matches!(e, Err(Error::InvalidArgument { what: "joints", .. })),
                        "{e:?}"
                    );
                }
                {
                    let e = Skin::from_raw(&skin(vec![1, 1], vec![]), &sk);
                    assert!(
                        matches!(e, Err(Error::InvalidArgument { what: "joints", .. })),
                        "{e:?}"
                    );
                }
                {
                    let e = Skin::from_raw(&skin(vec![0, 1], vec![Mat4::IDENTITY]), &sk);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "inverse_bind_matrices",
                                found: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let mut m = Mat4::IDENTITY;
                    m.w_axis.x = Real::NAN;
                    let e = Skin::from_raw(&skin(vec![0, 1], vec![Mat4::IDENTITY, m]), &sk);
                    assert!(
                        matches!(
                            e,
                            Err(Error::NonFinite {
                                what: "inverse_bind_matrices",
                                index: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
                {
                    let s = Skin::from_raw(&skin(vec![0, 2], vec![]), &sk).unwrap();
                    let e = s.skinning_matrices(&[Mat4::IDENTITY; 3], &mut [Mat4::IDENTITY; 1]);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "out",
                                found: 1,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                    let e = s.skinning_matrices(&[Mat4::IDENTITY; 2], &mut [Mat4::IDENTITY; 2]);
                    assert!(
                        matches!(
                            e,
                            Err(Error::Length {
                                what: "models",
                                found: 2,
                                ..
                            })
                        ),
                        "{e:?}"
                    );
                }
            }
        }
    };
}

suite!(p32, f32);
suite!(p64, f64);
