//! Forward kinematics: local transforms to model-space (world) matrices.
//!
//! The model matrix of joint `i` is `M_i = M_parent(i) * L_i`, with `L_i = T * R * S` its local
//! transform and `M_parent = root` for a root joint. Because the runtime [`Skeleton`] stores every
//! parent before its children, this is one forward loop. The functions own nothing: they read
//! borrowed poses and write caller-owned slices, check the lengths first, and allocate nothing.
//! Non-finite inputs give non-finite outputs (they are not checked, for speed).
//!
//! ```
//! use marey::f64::anim::*;
//! use marey::f64::{Mat4, Vec3};
//! let mut raw = RawSkeleton::default();
//! raw.joints.push(RawJoint::new("root").with_children(vec![1]));
//! raw.joints.push(RawJoint::new("tip").with_translation(Vec3::X));
//! let (skeleton, _) = Skeleton::from_raw(&raw).unwrap();
//! let mut models = vec![Mat4::IDENTITY; 2];
//! let root = Mat4::from_translation(Vec3::Y);
//! local_to_model(&skeleton, skeleton.rest_pose(), root, &mut models).unwrap();
//! let mut positions = vec![Vec3::ZERO; 2];
//! model_positions(&models, &mut positions).unwrap();
//! assert_eq!(positions, [Vec3::Y, Vec3::new(1.0, 1.0, 0.0)]);
//! ```

use super::super::prelude::*;
use super::{Skeleton, Transform};

/// The 3 x 3 part (rotation times scale) of a local matrix `T R S` from the rotation's
/// components and the scale, `m[3 c + r]` being row `r` of column `c`: written once for one
/// joint (`Real`) and for four joints in SIMD lanes (`Vec4`).
#[inline(always)]
fn rotation_scale<T>(x: T, y: T, z: T, w: T, s: [T; 3], one: T) -> [T; 9]
where
    T: Copy + core::ops::Add<Output = T> + core::ops::Sub<Output = T> + core::ops::Mul<Output = T>,
{
    let (x2, y2, z2) = (x + x, y + y, z + z);
    let (xx, xy, xz) = (x * x2, x * y2, x * z2);
    let (yy, yz, zz) = (y * y2, y * z2, z * z2);
    let (wx, wy, wz) = (w * x2, w * y2, w * z2);
    [
        (one - (yy + zz)) * s[0],
        (xy + wz) * s[0],
        (xz - wy) * s[0],
        (xy - wz) * s[1],
        (one - (xx + zz)) * s[1],
        (yz + wx) * s[1],
        (xz + wy) * s[2],
        (yz - wx) * s[2],
        (one - (xx + yy)) * s[2],
    ]
}

/// `parent * local` from the local matrix's 3 x 3 part `m` (as [`rotation_scale`] gives it) and
/// its translation `t`: its last row is `(0, 0, 0, 1)`, so each of the first three columns costs
/// three products of `parent`'s columns, not four.
#[inline(always)]
fn assemble(parent: &Mat4, m: &[Real; 9], t: Vec3) -> Mat4 {
    let column =
        |a: Real, b: Real, c: Real| parent.x_axis * a + parent.y_axis * b + parent.z_axis * c;
    Mat4::from_cols(
        column(m[0], m[1], m[2]),
        column(m[3], m[4], m[5]),
        column(m[6], m[7], m[8]),
        column(t.x, t.y, t.z) + parent.w_axis,
    )
}

/// `parent * (T R S)` without forming the local matrix.
#[inline(always)]
fn compose(parent: &Mat4, l: &Transform) -> Mat4 {
    let (q, s) = (l.rotation, l.scale);
    let m = rotation_scale(q.x, q.y, q.z, q.w, [s.x, s.y, s.z], 1.0);
    assemble(parent, &m, l.translation)
}

/// The 3 x 3 parts of four joints' local matrices, one joint per lane: [`rotation_scale`] four
/// at a time.
#[inline(always)]
fn linear4(l: &[Transform; 4]) -> [[Real; 4]; 9] {
    let q = Mat4::from_cols(
        Vec4::from(l[0].rotation),
        Vec4::from(l[1].rotation),
        Vec4::from(l[2].rotation),
        Vec4::from(l[3].rotation),
    )
    .transpose();
    let s = |f: fn(&Vec3) -> Real| {
        Vec4::new(
            f(&l[0].scale),
            f(&l[1].scale),
            f(&l[2].scale),
            f(&l[3].scale),
        )
    };
    let scale = [s(|v| v.x), s(|v| v.y), s(|v| v.z)];
    rotation_scale(q.x_axis, q.y_axis, q.z_axis, q.w_axis, scale, Vec4::ONE).map(|v| v.to_array())
}

/// `parent * local` from the local matrix's 3 x 3 part in lane `lane` of [`linear4`]'s result:
/// bit for bit [`compose`].
#[inline(always)]
fn compose_lane(parent: &Mat4, m: &[[Real; 4]; 9], lane: usize, t: Vec3) -> Mat4 {
    assemble(parent, &m.map(|c| c[lane]), t)
}

/// The kernel: the `count` joints `joint(0), joint(1), ...` of the pose, in that order, each
/// reading its parent's model matrix from `out` (so every parent comes earlier in the order, or
/// is outside it and already final in `out`). In `f32`, the rotation-and-scale parts of the
/// local matrices are computed four joints at a time (SIMD lanes), then each joint is multiplied
/// by its parent.
///
/// The order matters for speed, not for the results (every joint gets the same operations):
/// in depth-first order each joint of a chain waits on the one before it (a multiply and two
/// additions, about 15 cycles), while in the order of [`Skeleton::by_depth`] consecutive joints
/// are mostly independent and the processor overlaps them.
#[inline(always)]
fn run(
    parents: &[i16],
    local: impl Fn(usize) -> Transform,
    root: Mat4,
    out: &mut [Mat4],
    count: usize,
    joint: impl Fn(usize) -> usize,
) {
    let parent_of = |out: &[Mat4], i: usize| {
        let p = parents[i];
        if p < 0 {
            root
        } else {
            out[p as usize]
        }
    };
    let mut n = 0;
    // Four lanes pay in f32 (glam's Vec4 is SIMD there), not in f64.
    if Real::EPSILON > 1e-10 {
        while n + 4 <= count {
            let idx = [joint(n), joint(n + 1), joint(n + 2), joint(n + 3)];
            let l = idx.map(&local);
            let m = linear4(&l);
            for (lane, &i) in idx.iter().enumerate() {
                let parent = parent_of(out, i);
                out[i] = compose_lane(&parent, &m, lane, l[lane].translation);
            }
            n += 4;
        }
    }
    for n in n..count {
        let i = joint(n);
        let parent = parent_of(out, i);
        out[i] = compose(&parent, &local(i));
    }
}

/// All joints of a pose (joint `i` is `local(i)`), in the order of [`Skeleton::by_depth`].
#[inline(always)]
fn run_all(skeleton: &Skeleton, local: impl Fn(usize) -> Transform, root: Mat4, out: &mut [Mat4]) {
    let order = skeleton.by_depth();
    run(
        skeleton.parents(),
        local,
        root,
        &mut out[..order.len()],
        order.len(),
        |n| order[n] as usize,
    );
}

/// [`local_to_model`] for a pose kept in another layout: joint `i`'s local transform is
/// `local(i)` (the Python bindings read numpy rows this way, without first copying a batch of
/// poses into `Transform`s). It makes no choice of build: call it inside
/// [`crate::simd::dispatch`], which then compiles it and `local` into the AVX2 build.
///
/// # Errors
/// [`Error::Length`] unless `out` has one item per joint.
#[inline(always)]
pub fn local_to_model_with(
    skeleton: &Skeleton,
    local: impl Fn(usize) -> Transform,
    root: Mat4,
    out: &mut [Mat4],
) -> Result<()> {
    check_len("out", out.len(), skeleton.num_joints(), false)?;
    run_all(skeleton, local, root, out);
    Ok(())
}

fn check(skeleton: &Skeleton, local: &[Transform], out: &[Mat4]) -> Result<()> {
    check_len("local", local.len(), skeleton.num_joints(), false)?;
    check_len("out", out.len(), skeleton.num_joints(), false)
}

/// Model matrices of all joints of one pose: `out[i] = M_i`, with `root` placed above every root
/// joint (`Mat4::IDENTITY` for none).
///
/// # Errors
/// [`Error::Length`] unless `local` and `out` have one item per joint.
pub fn local_to_model(
    skeleton: &Skeleton,
    local: &[Transform],
    root: Mat4,
    out: &mut [Mat4],
) -> Result<()> {
    check(skeleton, local, out)?;
    crate::simd::dispatch(
        #[inline(always)]
        || run_all(skeleton, |i| local[i], root, out),
    );
    Ok(())
}

/// Recomputes only the subtree of `joint` (the range `joint..skeleton.subtree_end(joint)`), for
/// a pose whose other joints are unchanged: `out` must already hold the model matrices of the
/// joint's ancestors (`root` is used if `joint` is a root). Other entries are left untouched.
///
/// # Errors
/// [`Error::Length`] as [`local_to_model`]; [`Error::InvalidArgument`] for `joint` out of range.
pub fn local_to_model_from(
    skeleton: &Skeleton,
    joint: usize,
    local: &[Transform],
    root: Mat4,
    out: &mut [Mat4],
) -> Result<()> {
    check(skeleton, local, out)?;
    if joint >= skeleton.num_joints() {
        return Err(Error::InvalidArgument {
            what: "joint",
            message: format!(
                "joint {joint} out of range for {} joints",
                skeleton.num_joints()
            ),
        });
    }
    let end = skeleton.subtree_end(joint);
    crate::simd::dispatch(
        #[inline(always)]
        || {
            run(
                skeleton.parents(),
                |i| local[i],
                root,
                out,
                end - joint,
                |n| joint + n,
            )
        },
    );
    Ok(())
}

/// Model matrices for `F` frames: frame `f` is `local[f * J..(f + 1) * J]` (`J` joints), its
/// matrices go to `out[f * J..(f + 1) * J]`, and its root transform is `roots[f]` (or `roots[0]`
/// for all frames when `roots` has one item). In parallel over frames with the `parallel`
/// feature; bit for bit the results of [`local_to_model`] frame by frame.
///
/// # Errors
/// [`Error::Length`] unless `local.len()` is a multiple of `J`, `out.len() == local.len()` and
/// `roots.len()` is 1 or `F`.
pub fn local_to_model_batch(
    skeleton: &Skeleton,
    local: &[Transform],
    roots: &[Mat4],
    out: &mut [Mat4],
) -> Result<()> {
    let j = skeleton.num_joints();
    if j == 0 {
        return check_len("local", local.len(), 0, false).and(check_len(
            "out",
            out.len(),
            0,
            false,
        ));
    }
    if !local.len().is_multiple_of(j) {
        return Err(Error::Length {
            what: "local",
            expected: format!("a multiple of {j} (frames x joints)"),
            found: local.len(),
        });
    }
    let frames = local.len() / j;
    check_len("out", out.len(), local.len(), false)?;
    check_len("roots", roots.len(), frames, true)?;
    let frame = |(f, (l, o)): (usize, (&[Transform], &mut [Mat4]))| {
        let root = roots[if roots.len() == 1 { 0 } else { f }];
        crate::simd::dispatch(
            #[inline(always)]
            || run_all(skeleton, |i| l[i], root, o),
        );
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        local
            .par_chunks(j)
            .zip(out.par_chunks_mut(j))
            .enumerate()
            .for_each(frame);
    }
    #[cfg(not(feature = "parallel"))]
    local
        .chunks(j)
        .zip(out.chunks_mut(j))
        .enumerate()
        .for_each(frame);
    Ok(())
}

/// World positions (the translation column) of model matrices: `out[i] = models[i] * (0, 0, 0, 1)`.
/// Works on one pose or on a batch (`F * J` items) alike.
///
/// # Errors
/// [`Error::Length`] unless `out.len() == models.len()`.
pub fn model_positions(models: &[Mat4], out: &mut [Vec3]) -> Result<()> {
    check_len("out", out.len(), models.len(), false)?;
    for (o, m) in out.iter_mut().zip(models) {
        *o = m.w_axis.truncate();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The four-lane path gives bit for bit the one-joint [`compose`], and a reference built from
    /// full matrix products agrees to rounding. (`run` takes the four-lane path in f32 only: in
    /// the f64 build the bit-for-bit check holds trivially and the rounding check is the test.)
    #[test]
    fn lanes_match_compose() {
        let n = 11; // two groups of four and a tail of three
        let parents: Vec<i16> = (0..n)
            .map(|i| if i % 3 == 0 { -1 } else { i - 1 })
            .collect();
        let local: Vec<Transform> = (0..n)
            .map(|i| {
                let a = i as Real * 0.7;
                Transform::from_trs(
                    Vec3::new(a.sin(), 1.0 - a, 0.3 * a),
                    Quat::from_rotation_x(a) * Quat::from_rotation_z(0.4 - a),
                    Vec3::new(1.0 + 0.1 * a, 0.9, 1.2 - 0.05 * a),
                )
            })
            .collect();
        let root = Mat4::from_translation(Vec3::new(0.5, -1.0, 2.0));
        let mut out = vec![Mat4::IDENTITY; n as usize];
        // By depth, as `Skeleton::by_depth` orders them: lanes hold joints that are not
        // consecutive, and every parent comes from an earlier group.
        let order = [0, 3, 6, 9, 1, 4, 7, 10, 2, 5, 8];
        run(
            &parents,
            |i| local[i],
            root,
            &mut out,
            n as usize,
            |k| order[k],
        );
        for i in 0..n as usize {
            let p = parents[i];
            let parent = if p < 0 { root } else { out[p as usize] };
            assert_eq!(out[i], compose(&parent, &local[i]), "joint {i}");
            let full = parent * local[i].to_mat4();
            assert!(out[i].abs_diff_eq(full, 1e-5), "joint {i}");
        }
    }
}
