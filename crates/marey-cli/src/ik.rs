//! `marey ik`: a chain of a file's skeleton solved for a target, at one clip time or baked over
//! the whole clip.
//!
//! JSON: the object of `marey sample` (see `sample.rs`) for the solved pose, with `"reached"`
//! (bool), `"error"` (the effector's distance to the target, model units) and `"iterations"`
//! at the top level, between `"time"` and `"nodes"`. The target is in model space (the space of
//! the printed world matrices); the effector is the tip joint's origin. With `--bake OUT`, the
//! solver runs on every frame of the clip (same target throughout: the tip is held there) and
//! the file is written with the clip replaced by the solved one; the JSON then describes the
//! pose at `--time`.

use std::io::Write;
use std::path::Path;

use anyhow::Result;
use clap::ValueEnum;
use marey::f64::anim::{local_to_model, Clip, Skeleton, Transform};
use marey::f64::ik::{
    self, AimIk, BakeGoal, BakeOptions, Chain, IkOptions, Solver, Target, TwoBoneIk, Workspace,
};
use marey::f64::{Mat4, Quat, Vec3};

use crate::sample::{pose_at, pose_json, pose_table, PoseView};
use crate::{
    check_extension, check_time, clip_time, count, io_error, load, pick_clip, pick_joint,
    report_written, seconds, user_error, Format, NotReached,
};

/// The solvers of `marey ik --solver`: the two closed-form ones, then the engine's iterative
/// solvers under their own names ([`Solver::ALL`], [`Solver::name`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkSolver {
    /// Analytic two-bone (a chain of exactly 3 joints: start, mid, end).
    TwoBone,
    /// Aim (look-at): turns ROOT so that the direction to TIP (its +x axis when TIP is ROOT)
    /// points at the target; "error" is the angle left, radians.
    Aim,
    /// An iterative solver of the engine.
    Iterative(Solver),
}

/// Every [`IkSolver`], for clap.
const IK_SOLVERS: [IkSolver; 2 + Solver::ALL.len()] = {
    let mut all = [IkSolver::TwoBone; 2 + Solver::ALL.len()];
    all[1] = IkSolver::Aim;
    let mut i = 0;
    while i < Solver::ALL.len() {
        all[2 + i] = IkSolver::Iterative(Solver::ALL[i]);
        i += 1;
    }
    all
};

impl ValueEnum for IkSolver {
    fn value_variants<'a>() -> &'a [Self] {
        &IK_SOLVERS
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        use clap::builder::PossibleValue;
        Some(match self {
            IkSolver::TwoBone => PossibleValue::new("two-bone")
                .help("Analytic two-bone (a chain of exactly 3 joints: start, mid, end)"),
            IkSolver::Aim => PossibleValue::new("aim").help(
                "Aim (look-at): turns ROOT so that the direction to TIP (its +x axis when TIP \
                 is ROOT) points at the target; \"error\" is the angle left, radians",
            ),
            IkSolver::Iterative(s) => PossibleValue::new(s.name()).help(s.summary()),
        })
    }
}

impl IkSolver {
    fn iterative(self) -> Option<Solver> {
        match self {
            IkSolver::Iterative(s) => Some(s),
            IkSolver::TwoBone | IkSolver::Aim => None,
        }
    }
}

/// What `marey ik` was asked.
pub struct IkArgs<'a> {
    /// The file.
    pub file: &'a Path,
    /// ROOT and TIP (names or `#N`).
    pub chain: &'a [String],
    /// X Y Z.
    pub target: &'a [f64],
    /// The clip (name or index), if any.
    pub clip: Option<&'a str>,
    /// The clip time.
    pub time: f64,
    /// The solver.
    pub solver: IkSolver,
    /// Output format.
    pub format: Option<Format>,
    /// Where to write the baked clip.
    pub bake: Option<&'a Path>,
}

/// One solve: reached, error, iterations.
struct Solved {
    reached: bool,
    error: f64,
    iterations: usize,
}

/// The chain as `marey ik` solves it: for `aim`, the root joint alone and the forward axis (the
/// direction of the tip's origin in the root's frame, +x when they are the same joint).
pub struct Problem {
    chain: Chain,
    solver: IkSolver,
    forward: Vec3,
}

impl Problem {
    /// The problem of `--chain ROOT TIP --solver S` on this skeleton and pose (`world`: its
    /// world matrices).
    fn new(
        sk: &Skeleton,
        root: usize,
        tip: usize,
        solver: IkSolver,
        world: &[Mat4],
    ) -> marey::Result<Problem> {
        let full = Chain::new(sk, root, tip)?;
        if solver != IkSolver::Aim {
            return Ok(Problem {
                chain: full,
                solver,
                forward: Vec3::X,
            });
        }
        let forward = if root == tip {
            Vec3::X
        } else {
            world[root]
                .inverse()
                .transform_point3(world[tip].w_axis.truncate())
        };
        if forward.length_squared() < 1e-24 {
            return Err(marey::Error::Degenerate {
                what: "chain",
                index: tip,
                detail: "the tip sits at the root joint: no direction to aim".into(),
            });
        }
        Ok(Problem {
            chain: Chain::new(sk, root, root)?,
            solver,
            forward,
        })
    }
}

/// Solves the problem in `local` (in place) for `target`.
fn solve_pose(
    sk: &Skeleton,
    problem: &Problem,
    target: Vec3,
    local: &mut [Transform],
    ws: &mut Workspace,
    out: &mut [Quat],
) -> marey::Result<Solved> {
    let (chain, solver) = (&problem.chain, problem.solver);
    let solved = match solver.iterative() {
        None if solver == IkSolver::Aim => {
            let job = AimIk {
                forward: problem.forward,
                ..AimIk::new(target)
            };
            let r = job.solve(sk, chain, local, Mat4::IDENTITY, ws, out)?;
            Solved {
                reached: r.reached,
                error: r.error,
                iterations: 1,
            }
        }
        None => {
            let r = TwoBoneIk::new(target).solve(sk, chain, local, Mat4::IDENTITY, ws, out)?;
            Solved {
                reached: r.reached,
                error: r.error,
                iterations: 1,
            }
        }
        Some(s) => {
            let options = IkOptions {
                solver: s,
                ..IkOptions::default()
            };
            let t = Target::position(target);
            let r = ik::solve(sk, chain, local, Mat4::IDENTITY, &t, &options, ws, out)?;
            Solved {
                reached: r.reached,
                error: r.error,
                iterations: r.iterations,
            }
        }
    };
    chain.apply(out, local)?;
    Ok(solved)
}

/// Runs `marey ik`.
pub fn run(args: &IkArgs<'_>, out: &mut impl Write) -> Result<()> {
    let path = args.file;
    check_time(path, args.time)?;
    if let Some(bad) = args.target.iter().find(|x| !x.is_finite()) {
        return Err(user_error(
            path,
            format!("--target: expected three finite numbers, got {bad}"),
        ));
    }
    let target = Vec3::new(args.target[0], args.target[1], args.target[2]);
    let mut scene = load(path)?;
    let clip = pick_clip(&scene, path, args.clip)?;
    let root = pick_joint(&scene, path, &args.chain[0])?;
    let tip = pick_joint(&scene, path, &args.chain[1])?;
    let sk = &scene.skeleton;
    let time = clip_time(&scene, path, clip, Some(args.time))?;
    let (mut local, world) = pose_at(&scene, path, clip, time)?;
    let problem = Problem::new(sk, root, tip, args.solver, &world).map_err(|e| {
        let why = match e {
            marey::Error::Degenerate { detail, .. } => detail,
            _ => "the tip does not descend from the root".to_string(),
        };
        user_error(
            path,
            format!("--chain {} {}: {why}", args.chain[0], args.chain[1]),
        )
    })?;
    let chain = &problem.chain;
    if args.solver == IkSolver::TwoBone && chain.len() != 3 {
        return Err(user_error(
            path,
            format!(
                "--solver two-bone needs a chain of 3 joints (start, mid, end), --chain {} {} has {}",
                args.chain[0],
                args.chain[1],
                count(chain.len(), "joint")
            ),
        ));
    }
    let mut ws = Workspace::default();
    let mut rot = vec![Quat::IDENTITY; chain.len()];
    let solved = solve_pose(sk, &problem, target, &mut local, &mut ws, &mut rot)
        .map_err(|e| user_error(path, format!("solving: {e}")))?;
    let mut world = vec![Mat4::IDENTITY; sk.num_joints()];
    local_to_model(sk, &local, Mat4::IDENTITY, &mut world)
        .map_err(|e| user_error(path, format!("forward kinematics: {e}")))?;
    let missed = match args.bake {
        Some(dest) => {
            let (frames, missed) = bake(&mut scene, path, clip, &problem, target, dest)?;
            (missed > 0).then(|| {
                format!(
                    "{}: --bake: target not reached on {missed} of {} (exit status 2)",
                    path.display(),
                    count(frames, "frame")
                )
            })
        }
        None => (!solved.reached).then(|| {
            format!(
                "{}: target not reached: the tip stays {:.3e} from it after {} (exit status \
                 2)",
                path.display(),
                solved.error,
                count(solved.iterations, "iteration")
            )
        }),
    };
    let scene = &scene;
    let raws: Vec<usize> = (0..scene.skeleton.num_joints()).collect();
    let clip_name = clip.map(|c| scene.clips[c].name().to_string());
    let view = PoseView {
        scene,
        path,
        local: &local,
        world: &world,
    };
    let format = match (args.format, args.bake) {
        (Some(f), _) => Some(f),
        (None, None) => Some(Format::Table),
        (None, Some(_)) => None,
    };
    match format {
        None => {}
        Some(Format::Json) => {
            let extra = [
                ("reached", solved.reached.to_string()),
                ("error", serde_json::to_string(&solved.error)?),
                ("iterations", solved.iterations.to_string()),
            ];
            let s = pose_json(view, clip_name.as_deref(), time, &raws, &extra)?;
            out.write_all(s.as_bytes())?;
        }
        Some(Format::Table) => {
            writeln!(
                out,
                "{}: chain {} .. {} ({} solved), target {} {} {}, clip {}, t = {} s",
                path.display(),
                args.chain[0],
                args.chain[1],
                count(chain.len(), "joint"),
                target.x,
                target.y,
                target.z,
                clip_name.map_or("(none: rest pose)".to_string(), |c| format!("{c:?}")),
                seconds(time)
            )?;
            writeln!(
                out,
                "reached {}, error {:.3e}, iterations {}",
                solved.reached, solved.error, solved.iterations
            )?;
            pose_table(view, &raws, out)?;
        }
    }
    match missed {
        Some(m) => Err(NotReached(m).into()),
        None => Ok(()),
    }
}

/// `--bake OUT`: the solver on every frame of the clip (at the clip's natural frame rate), the
/// tip held at `target` throughout (`ik::bake` with a plant goal over the whole clip); writes
/// the scene with the clip replaced by the baked one (same name), other clips kept.
fn bake(
    scene: &mut marey_io::Scene,
    path: &Path,
    clip: Option<usize>,
    problem: &Problem,
    target: Vec3,
    dest: &Path,
) -> Result<(usize, usize)> {
    check_extension(dest, &["bvh", "gltf", "glb"])?;
    let Some(c) = clip else {
        return Err(user_error(path, "--bake: the file has no clip to bake"));
    };
    let two_bone = match problem.solver {
        IkSolver::Aim => {
            return Err(user_error(
                path,
                "--bake: the aim solver is not baked; choose another --solver",
            ))
        }
        IkSolver::TwoBone => Some(TwoBoneIk::default()),
        _ => None,
    };
    let source = &scene.clips[c];
    let options = BakeOptions {
        frame_rate: 1.0 / marey_io::convert::natural_frame_time(scene, source),
        two_bone,
        options: IkOptions {
            solver: problem.solver.iterative().unwrap_or_default(),
            ..IkOptions::default()
        },
        ..BakeOptions::default()
    };
    let goal = BakeGoal::Plant {
        start: source.start(),
        end: source.duration(),
        position: Some(target),
    };
    let baked = ik::bake(&scene.skeleton, source, &problem.chain, &goal, &options)
        .map_err(|e| user_error(path, format!("--bake: {e}")))?;
    let frames = baked.times.len();
    let missed = baked
        .results
        .iter()
        .filter(|r| r.is_some_and(|r| !r.reached))
        .count();
    let duration = baked.times.last().map_or(0.0, |t| t - baked.times[0]);
    let mut raw = baked.clip;
    raw.name = source.name().to_string();
    let (clip, _) = Clip::from_raw_owned(raw, &scene.skeleton)
        .map_err(|e| user_error(path, format!("--bake: the baked clip: {e}")))?;
    scene.clips[c] = clip;
    let options = marey_io::SaveOptions {
        clip: c,
        ..Default::default()
    };
    for w in marey_io::save(dest, scene, &options).map_err(io_error)? {
        eprintln!("marey: warning: {}", w.replace('\n', " "));
    }
    report_written(dest, scene.skeleton.num_joints(), frames, duration);
    Ok((frames, missed))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--solver` offers every solver of the engine under its name, and the two closed-form ones.
    #[test]
    fn every_engine_solver_is_offered() {
        for s in Solver::ALL {
            let v = IkSolver::from_str(s.name(), false).unwrap();
            assert_eq!(v.iterative(), Some(s));
        }
        assert_eq!(IkSolver::from_str("aim", false), Ok(IkSolver::Aim));
        assert_eq!(IkSolver::from_str("two-bone", false), Ok(IkSolver::TwoBone));
        assert_eq!(IkSolver::value_variants().len(), 2 + Solver::ALL.len());
    }
}
