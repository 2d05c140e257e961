//! Bindings: inverse kinematics (`marey::f64::ik`), behind `marey.solve_ik`, `marey.bake_ik` and
//! `marey.skeleton_from_parents` (`python/marey/_ik.py`). `ik_bake` returns the baked clip as a
//! `ClipCore`, which `marey.save` writes.
//!
//! Converts only. A batch crosses as flat, C-contiguous float64 rows: F targets (positions
//! `(F, 3)` and/or rotations `(F, 4)` `(x, y, z, w)`), local poses of P = 1 or F frames (rows
//! `p * J + j`, joints in file order, as in `scene.rs`), root matrices of 1 or F frames (`(R,
//! 16)` row-major); chain roots and tips are file indices too. Every solve writes the chain's new local rotations to rows `f * n + k` of `out_rotations` and its
//! `reached`, `error`, `rotation_error` and `iterations` to row `f` of the result arrays. The
//! batch runs with the GIL released, in parallel over targets with rayon (one
//! [`Workspace`] per thread; `threads` picks a pool of that many threads, 0 rayon's global one).
//! Limits cross as `(kind, numbers, sequence)` triples, one per chain joint (or one for all):
//! `("free", [], "")`, `("hinge", [ax, ay, az, min, max], "")`, `("swing-twist", [ax, ay, az,
//! swing, twist_min, twist_max], "")`, `("euler", [min0, min1, min2, max0, max1, max2], SEQ)`.

use marey::f64::anim::{Clip, RawJoint, RawSkeleton, Skeleton, Transform};
use marey::f64::euler::EulerSequence;
use marey::f64::ik::{
    self, AimIk, BakeGoal, BakeOptions, Chain, IkOptions, JointLimit, Solver, Target, TwoBoneIk,
    Workspace,
};
use marey::f64::{Mat4, Quat, Vec3};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray1, PyReadwriteArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{rows, rows_mut, to_py_err, IntoPy};
use crate::order::runtime_index;
use crate::scene::{mat_from_rows, ClipCore, SkeletonCore};

/// Local pose rows: translations, rotations, scales.
type PoseRows<'a> = (&'a [[f64; 3]], &'a [[f64; 4]], &'a [[f64; 3]]);

/// One limit as it crosses from Python.
type LimitSpec = (String, Vec<f64>, String);

fn limit_of(i: usize, (kind, v, seq): &LimitSpec) -> PyResult<JointLimit> {
    let want = |n: usize| {
        if v.len() == n {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "limits[{i}]: a {kind} limit takes {n} numbers, got {}",
                v.len()
            )))
        }
    };
    let limit = match kind.as_str() {
        "free" => JointLimit::Free,
        "hinge" => {
            want(5)?;
            JointLimit::hinge(Vec3::new(v[0], v[1], v[2]), v[3], v[4])
        }
        "swing-twist" => {
            want(6)?;
            JointLimit::SwingTwist {
                axis: Vec3::new(v[0], v[1], v[2]),
                swing: v[3],
                twist_min: v[4],
                twist_max: v[5],
            }
        }
        "euler" => {
            want(6)?;
            JointLimit::Euler {
                sequence: EulerSequence::parse(seq).py()?,
                min: [v[0], v[1], v[2]],
                max: [v[3], v[4], v[5]],
            }
        }
        _ => {
            return Err(PyValueError::new_err(format!(
                "limits[{i}]: unknown kind {kind:?}: expected free, hinge, swing-twist or euler"
            )))
        }
    };
    limit
        .validated()
        .map_err(|e| PyValueError::new_err(format!("limits[{i}]: {e}")))
}

/// The chain from `root` to `tip` (file indices) with its limits and references.
fn chain_of(
    sk: &Skeleton,
    root: usize,
    tip: usize,
    limits: &[LimitSpec],
    references: Option<&[[f64; 4]]>,
) -> PyResult<Chain> {
    let root = runtime_index(sk, root, "root")?;
    let tip = runtime_index(sk, tip, "tip")?;
    let mut chain = Chain::new(sk, root, tip).py()?;
    if !limits.is_empty() {
        let limits: Vec<JointLimit> = limits
            .iter()
            .enumerate()
            .map(|(i, l)| limit_of(i, l))
            .collect::<PyResult<_>>()?;
        chain = chain.with_limits(&limits).py()?;
    }
    if let Some(r) = references {
        let r: Vec<Quat> = r.iter().map(|q| Quat::from_array(*q)).collect();
        chain = chain.with_references(&r).py()?;
    }
    Ok(chain)
}

fn to_transform(t: &[f64; 3], r: &[f64; 4], s: &[f64; 3]) -> Transform {
    Transform {
        translation: Vec3::from_array(*t),
        rotation: Quat::from_array(*r),
        scale: Vec3::from_array(*s),
    }
}

/// Which solver: an iterative one, or the analytic two-bone job.
#[derive(Clone, Copy)]
enum Method {
    Iterative(Solver),
    TwoBone,
    Aim,
}

/// Everything one solve of the batch reads, shared by the threads.
struct Batch<'a> {
    sk: &'a Skeleton,
    chain: &'a Chain,
    method: Method,
    options: IkOptions,
    two_bone: TwoBoneIk,
    aim: AimIk,
    offset: Vec3,
    weights: (f64, f64),
    positions: Option<&'a [[f64; 3]]>,
    rotations: Option<&'a [[f64; 4]]>,
    /// One pose for all (converted once, runtime order) ...
    shared_pose: Option<Vec<Transform>>,
    /// ... or one per target (file order).
    poses: PoseRows<'a>,
    roots: Vec<Mat4>,
}

/// What one solve gives: reached, error, rotation error, iterations.
type Outcome = (bool, f64, f64, usize);

impl Batch<'_> {
    fn one(
        &self,
        f: usize,
        ws: &mut Workspace,
        pose: &mut Vec<Transform>,
        out: &mut [Quat],
    ) -> marey::Result<Outcome> {
        let j = self.sk.num_joints();
        let pose: &[Transform] = match &self.shared_pose {
            Some(p) => p,
            None => {
                let (t, r, s) = self.poses;
                let (t, r, s) = (&t[f * j..][..j], &r[f * j..][..j], &s[f * j..][..j]);
                pose.clear();
                pose.extend(
                    self.sk
                        .raw_order()
                        .iter()
                        .map(|&k| to_transform(&t[k], &r[k], &s[k])),
                );
                pose
            }
        };
        let root = if self.roots.len() == 1 {
            self.roots[0]
        } else {
            self.roots[f]
        };
        match self.method {
            Method::TwoBone => {
                let p = self
                    .positions
                    .map_or(Vec3::ZERO, |p| Vec3::from_array(p[f]));
                let job = TwoBoneIk {
                    target: p,
                    ..self.two_bone
                };
                let r = job.solve(self.sk, self.chain, pose, root, ws, out)?;
                Ok((r.reached, r.error, 0.0, 1))
            }
            Method::Aim => {
                let p = self
                    .positions
                    .map_or(Vec3::ZERO, |p| Vec3::from_array(p[f]));
                let job = AimIk {
                    target: p,
                    ..self.aim
                };
                let r = job.solve(self.sk, self.chain, pose, root, ws, out)?;
                Ok((r.reached, r.error, 0.0, 1))
            }
            Method::Iterative(solver) => {
                let target = Target {
                    position: self.positions.map(|p| Vec3::from_array(p[f])),
                    rotation: self.rotations.map(|q| Quat::from_array(q[f])),
                    position_weight: self.weights.0,
                    rotation_weight: self.weights.1,
                    offset: self.offset,
                };
                let options = IkOptions {
                    solver,
                    ..self.options
                };
                let r = ik::solve(self.sk, self.chain, pose, root, &target, &options, ws, out)?;
                Ok((r.reached, r.error, r.rotation_error, r.iterations))
            }
        }
    }
}

/// Runs `work` on a pool of `threads` threads (0: rayon's global pool).
fn with_threads<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    if threads == 0 {
        return Ok(work());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PyValueError::new_err(format!("`threads`: {e}")))?;
    Ok(pool.install(work))
}

fn rows_of(what: &str, found: usize, expected: &str, ok: bool) -> PyResult<()> {
    if ok {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "Expected `{what}` to have {expected} rows, got {found}."
        )))
    }
}

/// Solves `count` IK problems on one chain of `skeleton` (module docs); GIL released.
#[pyfunction]
#[pyo3(signature = (skeleton, root, tip, limits, references, translations, rotations, scales,
    roots, positions, target_rotations, count, solver, offset, position_weight, rotation_weight,
    max_iterations, tolerance, rotation_tolerance, damping, weight, restarts, pole, mid_axis,
    twist, soften, forward, up, out_rotations, out_reached, out_error, out_rotation_error, out_iterations,
    threads))]
#[allow(clippy::too_many_arguments)]
fn ik_solve(
    py: Python<'_>,
    skeleton: &SkeletonCore,
    root: usize,
    tip: usize,
    limits: Vec<LimitSpec>,
    references: Option<PyReadonlyArray2<'_, f64>>,
    translations: PyReadonlyArray2<'_, f64>,
    rotations: PyReadonlyArray2<'_, f64>,
    scales: PyReadonlyArray2<'_, f64>,
    roots: PyReadonlyArray2<'_, f64>,
    positions: Option<PyReadonlyArray2<'_, f64>>,
    target_rotations: Option<PyReadonlyArray2<'_, f64>>,
    count: usize,
    solver: &str,
    offset: [f64; 3],
    position_weight: f64,
    rotation_weight: f64,
    max_iterations: Option<usize>,
    tolerance: Option<f64>,
    rotation_tolerance: Option<f64>,
    damping: Option<f64>,
    weight: f64,
    restarts: Option<usize>,
    pole: Option<[f64; 3]>,
    mid_axis: Option<[f64; 3]>,
    twist: Option<f64>,
    soften: Option<f64>,
    forward: Option<[f64; 3]>,
    up: Option<[f64; 3]>,
    mut out_rotations: PyReadwriteArray2<'_, f64>,
    mut out_reached: PyReadwriteArray1<'_, bool>,
    mut out_error: PyReadwriteArray1<'_, f64>,
    mut out_rotation_error: PyReadwriteArray1<'_, f64>,
    mut out_iterations: PyReadwriteArray1<'_, u64>,
    threads: usize,
) -> PyResult<()> {
    let sk = skeleton.core();
    let refs = match references.as_ref() {
        Some(r) => Some(rows::<4>(r, "references")?),
        None => None,
    };
    let chain = chain_of(sk, root, tip, &limits, refs)?;
    let method = match solver {
        "two-bone" => Method::TwoBone,
        "aim" => Method::Aim,
        other => Method::Iterative(Solver::parse(other).py()?),
    };
    let j = sk.num_joints();
    let t = rows::<3>(&translations, "translations")?;
    let r = rows::<4>(&rotations, "rotations")?;
    let s = rows::<3>(&scales, "scales")?;
    let ok = t.len() == j || t.len() == count * j;
    rows_of(
        "translations",
        t.len(),
        &format!("{j} or {}", count * j),
        ok,
    )?;
    rows_of(
        "rotations",
        r.len(),
        &t.len().to_string(),
        r.len() == t.len(),
    )?;
    rows_of("scales", s.len(), &t.len().to_string(), s.len() == t.len())?;
    let roots = rows::<16>(&roots, "root")?;
    let ok = roots.len() == 1 || roots.len() == count;
    rows_of("root", roots.len(), &format!("1 or {count}"), ok)?;
    let p = match positions.as_ref() {
        Some(a) => Some(rows::<3>(a, "target")?),
        None => None,
    };
    let q = match target_rotations.as_ref() {
        Some(a) => Some(rows::<4>(a, "target_rotation")?),
        None => None,
    };
    if let Some(p) = p {
        rows_of("target", p.len(), &count.to_string(), p.len() == count)?;
    }
    if let Some(q) = q {
        rows_of(
            "target_rotation",
            q.len(),
            &count.to_string(),
            q.len() == count,
        )?;
    }
    let n = chain.len();
    let o_rot = rows_mut::<4>(&mut out_rotations, "out_rotations")?;
    rows_of(
        "out_rotations",
        o_rot.len(),
        &(count * n).to_string(),
        o_rot.len() == count * n,
    )?;
    let o_reached = out_reached.as_slice_mut()?;
    let o_error = out_error.as_slice_mut()?;
    let o_rot_err = out_rotation_error.as_slice_mut()?;
    let o_iter = out_iterations.as_slice_mut()?;
    for (what, len) in [
        ("out_reached", o_reached.len()),
        ("out_error", o_error.len()),
        ("out_rotation_error", o_rot_err.len()),
        ("out_iterations", o_iter.len()),
    ] {
        rows_of(what, len, &count.to_string(), len == count)?;
    }
    let (od, td, ad) = (IkOptions::default(), TwoBoneIk::default(), AimIk::default());
    let batch = Batch {
        sk,
        chain: &chain,
        method,
        options: IkOptions {
            solver: Solver::default(),
            max_iterations: max_iterations.unwrap_or(od.max_iterations),
            tolerance: tolerance.unwrap_or(od.tolerance),
            rotation_tolerance: rotation_tolerance.unwrap_or(od.rotation_tolerance),
            damping: damping.unwrap_or(od.damping),
            weight,
            restarts: restarts.unwrap_or(od.restarts),
        },
        two_bone: TwoBoneIk {
            target: Vec3::ZERO,
            pole: pole.map_or(td.pole, Vec3::from_array),
            mid_axis: mid_axis.map_or(td.mid_axis, Vec3::from_array),
            twist: twist.unwrap_or(td.twist),
            soften: soften.unwrap_or(td.soften),
            weight,
        },
        aim: AimIk {
            target: Vec3::ZERO,
            forward: forward.map_or(ad.forward, Vec3::from_array),
            up: up.map_or(ad.up, Vec3::from_array),
            pole: pole.map_or(ad.pole, Vec3::from_array),
            twist: twist.unwrap_or(ad.twist),
            offset: Vec3::from_array(offset),
            weight,
        },
        offset: Vec3::from_array(offset),
        weights: (position_weight, rotation_weight),
        positions: p,
        rotations: q,
        shared_pose: (t.len() == j).then(|| {
            sk.raw_order()
                .iter()
                .map(|&k| to_transform(&t[k], &r[k], &s[k]))
                .collect()
        }),
        poses: (t, r, s),
        roots: roots.iter().map(mat_from_rows).collect(),
    };
    let work = || -> Result<(), (usize, marey::Error)> {
        use rayon::prelude::*;
        o_rot
            .par_chunks_mut(n)
            .zip(o_reached.par_iter_mut())
            .zip(o_error.par_iter_mut())
            .zip(o_rot_err.par_iter_mut())
            .zip(o_iter.par_iter_mut())
            .enumerate()
            .try_for_each_init(
                || (Workspace::default(), Vec::new(), vec![Quat::IDENTITY; n]),
                |(ws, pose, out), (f, ((((rot, reached), error), rot_err), iters))| {
                    let (a, b, c, d) = batch.one(f, ws, pose, out).map_err(|e| (f, e))?;
                    for (o, q) in rot.iter_mut().zip(out.iter()) {
                        *o = q.to_array();
                    }
                    (*reached, *error, *rot_err, *iters) = (a, b, c, d as u64);
                    Ok(())
                },
            )
    };
    py.detach(|| with_threads(threads, work))?
        .map_err(|(f, e)| {
            if count > 1 {
                PyValueError::new_err(format!("target {f} (flat index): {e}"))
            } else {
                to_py_err(e)
            }
        })
}

/// What `ik_bake` returns: the new clip, the frame times, and per frame whether the goal was
/// active, reached, the error and the iterations (inactive frames: false, NaN, 0).
type BakedParts<'py> = (
    ClipCore,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<u64>>,
);

/// IK over a clip (`ik::bake`): `goal` is `"plant"` (`plant` = start, end; `plant_position` or
/// None for where the clip puts the tip at start) or `"follow"` (`follow_times` (K,),
/// `follow_targets` (K, 3)); `two_bone` picks the analytic solver, else `solver`. GIL released.
#[pyfunction]
#[pyo3(signature = (skeleton, clip, root, tip, limits, references, goal, plant, plant_position,
    follow_times, follow_targets, frame_rate, weight, fade, solver, max_iterations, tolerance,
    rotation_tolerance, damping, restarts, pole, mid_axis, twist, soften, root_matrix, name))]
#[allow(clippy::too_many_arguments)]
fn ik_bake<'py>(
    py: Python<'py>,
    skeleton: &SkeletonCore,
    clip: &ClipCore,
    root: usize,
    tip: usize,
    limits: Vec<LimitSpec>,
    references: Option<PyReadonlyArray2<'_, f64>>,
    goal: &str,
    plant: (f64, f64),
    plant_position: Option<[f64; 3]>,
    follow_times: Option<PyReadonlyArray1<'_, f64>>,
    follow_targets: Option<PyReadonlyArray2<'_, f64>>,
    frame_rate: f64,
    weight: f64,
    fade: f64,
    solver: &str,
    max_iterations: Option<usize>,
    tolerance: Option<f64>,
    rotation_tolerance: Option<f64>,
    damping: Option<f64>,
    restarts: Option<usize>,
    pole: Option<[f64; 3]>,
    mid_axis: Option<[f64; 3]>,
    twist: Option<f64>,
    soften: Option<f64>,
    root_matrix: [f64; 16],
    name: String,
) -> PyResult<BakedParts<'py>> {
    let sk = skeleton.core();
    let refs = match references.as_ref() {
        Some(r) => Some(rows::<4>(r, "references")?),
        None => None,
    };
    let chain = chain_of(sk, root, tip, &limits, refs)?;
    let goal = match goal {
        "plant" => BakeGoal::Plant {
            start: plant.0,
            end: plant.1,
            position: plant_position.map(Vec3::from_array),
        },
        "follow" => {
            let (Some(t), Some(p)) = (follow_times.as_ref(), follow_targets.as_ref()) else {
                return Err(PyValueError::new_err(
                    "a follow goal needs times and targets",
                ));
            };
            BakeGoal::Follow {
                times: t.as_slice()?.to_vec(),
                targets: rows::<3>(p, "targets")?
                    .iter()
                    .map(|v| Vec3::from_array(*v))
                    .collect(),
            }
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "`goal` must be 'plant' or 'follow', got {other:?}"
            )))
        }
    };
    let (od, td) = (IkOptions::default(), TwoBoneIk::default());
    let two_bone = (solver == "two-bone").then(|| TwoBoneIk {
        pole: pole.map_or(td.pole, Vec3::from_array),
        mid_axis: mid_axis.map_or(td.mid_axis, Vec3::from_array),
        twist: twist.unwrap_or(td.twist),
        soften: soften.unwrap_or(td.soften),
        ..td
    });
    let iterative = if two_bone.is_some() {
        Solver::default()
    } else {
        Solver::parse(solver).py()?
    };
    let options = BakeOptions {
        frame_rate,
        weight,
        fade,
        two_bone,
        options: IkOptions {
            solver: iterative,
            max_iterations: max_iterations.unwrap_or(od.max_iterations),
            tolerance: tolerance.unwrap_or(od.tolerance),
            rotation_tolerance: rotation_tolerance.unwrap_or(od.rotation_tolerance),
            damping: damping.unwrap_or(od.damping),
            weight: 1.0,
            restarts: restarts.unwrap_or(od.restarts),
        },
        root: mat_from_rows(&root_matrix),
    };
    let source = clip.core();
    let baked = py
        .detach(|| ik::bake(sk, source, &chain, &goal, &options))
        .py()?;
    let mut raw = baked.clip;
    raw.name = name;
    let (inner, _) = Clip::from_raw_owned(raw, sk).py()?;
    let results = &baked.results;
    Ok((
        ClipCore::new(inner),
        PyArray1::from_vec(py, baked.times),
        PyArray1::from_vec(py, results.iter().map(Option::is_some).collect()),
        PyArray1::from_vec(
            py,
            results
                .iter()
                .map(|r| r.is_some_and(|r| r.reached))
                .collect(),
        ),
        PyArray1::from_vec(
            py,
            results
                .iter()
                .map(|r| r.map_or(f64::NAN, |r| r.error))
                .collect(),
        ),
        PyArray1::from_vec(
            py,
            results
                .iter()
                .map(|r| r.map_or(0, |r| r.iterations as u64))
                .collect(),
        ),
    ))
}

/// A skeleton from parents (raw order, -1 for roots), names and rest TRS rows.
#[pyfunction]
fn skeleton_from_parents(
    names: Vec<String>,
    parents: PyReadonlyArray1<'_, i64>,
    translations: PyReadonlyArray2<'_, f64>,
    rotations: PyReadonlyArray2<'_, f64>,
    scales: PyReadonlyArray2<'_, f64>,
) -> PyResult<SkeletonCore> {
    let parents = parents.as_slice()?;
    let n = parents.len();
    let t = rows::<3>(&translations, "translations")?;
    let r = rows::<4>(&rotations, "rotations")?;
    let s = rows::<3>(&scales, "scales")?;
    for (what, len) in [
        ("names", names.len()),
        ("translations", t.len()),
        ("rotations", r.len()),
        ("scales", s.len()),
    ] {
        rows_of(what, len, &n.to_string(), len == n)?;
    }
    let mut raw = RawSkeleton::default();
    for (i, name) in names.into_iter().enumerate() {
        raw.joints.push(RawJoint {
            name,
            children: Vec::new(),
            translation: Vec3::from_array(t[i]),
            rotation: Quat::from_array(r[i]),
            scale: Vec3::from_array(s[i]),
        });
    }
    for (i, &p) in parents.iter().enumerate() {
        if p >= 0 {
            let p = usize::try_from(p).unwrap_or(usize::MAX);
            if p >= n || p == i {
                return Err(PyValueError::new_err(format!(
                    "Expected `parents[{i}]` to be -1 or another joint's index below {n}, got {p}."
                )));
            }
            raw.joints[p].children.push(i);
        } else if p != -1 {
            return Err(PyValueError::new_err(format!(
                "Expected `parents[{i}]` to be -1 or a joint index, got {p}."
            )));
        }
    }
    let (inner, _) = Skeleton::from_raw(&raw).py()?;
    Ok(SkeletonCore::new(inner))
}

/// Adds the functions of this file to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(ik_solve, m)?)?;
    m.add_function(wrap_pyfunction!(ik_bake, m)?)?;
    m.add_function(wrap_pyfunction!(skeleton_from_parents, m)?)?;
    Ok(())
}
