//! Inverse kinematics on the real skeletons of ../shared/data: Fox's legs, robot.glb's arms,
//! CMU 01_01's arms and spine. Targets are reachable by construction: forward kinematics of
//! random poses within the chain's limits. Prints every solver's success rate and errors; asserts
//! that the two-bone and damped-least-squares solvers reach every target to 1e-4 of the chain's
//! length and that no solver leaves a limit or returns a non-finite rotation.

mod common;

use marey::f64::anim::{local_to_model, Skeleton};
use marey::f64::ik::*;
use marey::f64::{Mat4, Quat, Vec3};

const TARGETS: usize = 100;

fn models(skeleton: &Skeleton, pose: &[marey::f64::anim::Transform]) -> Vec<Mat4> {
    let mut m = vec![Mat4::IDENTITY; skeleton.num_joints()];
    local_to_model(skeleton, pose, Mat4::IDENTITY, &mut m).unwrap();
    m
}

/// `count` reachable targets for the chain: FK of random rotations within its limits.
fn targets(skeleton: &Skeleton, chain: &Chain, seed: u64, count: usize) -> Vec<Vec3> {
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            let mut pose = skeleton.rest_pose().to_vec();
            for (i, &j) in chain.joints().iter().enumerate() {
                let d = chain.limits()[i].sample([rng.unit(), rng.unit(), rng.unit()]);
                pose[j].rotation = chain.references()[i] * d;
            }
            models(skeleton, &pose)[chain.tip()].w_axis.truncate()
        })
        .collect()
}

/// The chain's length in the rest pose (model space).
fn length(skeleton: &Skeleton, chain: &Chain) -> f64 {
    let m = models(skeleton, skeleton.rest_pose());
    chain
        .joints()
        .windows(2)
        .map(|w| (m[w[1]].w_axis - m[w[0]].w_axis).truncate().length())
        .sum()
}

/// A unit axis about which the mid joint bends (ozz's convention, see `TwoBoneIk::mid_axis`),
/// in the mid joint's frame: from the rest pose's bend, or any perpendicular when straight.
fn mid_axis(skeleton: &Skeleton, chain: &Chain) -> Vec3 {
    let m = models(skeleton, skeleton.rest_pose());
    let [s, mid, e] = [0, 1, 2].map(|i| m[chain.joints()[i]].w_axis.truncate());
    let mut n = (s - mid).cross(e - mid);
    if n.length() < 1e-6 * (s - mid).length() * (e - mid).length() {
        n = (e - mid).any_orthonormal_vector();
    }
    m[chain.joints()[1]]
        .inverse()
        .transform_vector3(n)
        .normalize()
}

/// Solves for one target into the rotations; returns (reached, error).
type SolveOne<'a> = dyn FnMut(Vec3, &mut [Quat]) -> (bool, f64) + 'a;

struct Tally {
    reached: usize,
    worst: f64,
    sum: f64,
}

fn run_solver(
    label: &str,
    skeleton: &Skeleton,
    chain: &Chain,
    goals: &[Vec3],
    solve_one: &mut SolveOne<'_>,
) -> Tally {
    let len = length(skeleton, chain);
    let mut t = Tally {
        reached: 0,
        worst: 0.0,
        sum: 0.0,
    };
    let mut out = vec![Quat::IDENTITY; chain.len()];
    for &g in goals {
        let (reached, error) = solve_one(g, &mut out);
        assert!(
            out.iter().all(|q| q.is_finite()),
            "{label}: non-finite rotation"
        );
        assert!(
            chain.violation(&out).unwrap() < 1e-6,
            "{label}: outside the limits"
        );
        let mut pose = skeleton.rest_pose().to_vec();
        chain.apply(&out, &mut pose).unwrap();
        let tip = models(skeleton, &pose)[chain.tip()].w_axis.truncate();
        assert!(
            ((tip - g).length() - error).abs() <= 1e-9 * len.max(1.0),
            "{label}: error misreported"
        );
        let rel = error / len;
        t.reached += usize::from(reached && rel <= 1e-4);
        t.worst = t.worst.max(rel);
        t.sum += rel;
    }
    println!(
        "{label:44} {:3}/{} reached, error / length: worst {:.1e}, mean {:.1e}",
        t.reached,
        goals.len(),
        t.worst,
        t.sum / goals.len() as f64
    );
    t
}

/// Two-bone and DLS on the 3-joint chain `names` (free start, hinge mid, free end), then every
/// iterative solver on the longer chain `long` with cone limits.
fn check_file(path: &str, three: [&str; 3], long: [&str; 2], seed: u64) {
    let Some(dir) = common::data_dir() else {
        return;
    };
    let scene = marey_io::load(dir.join(path)).unwrap();
    let s = &scene.skeleton;
    let j = |n: &str| {
        scene
            .find_joint(n)
            .unwrap_or_else(|e| panic!("{path}: {e}"))
    };
    let file = std::path::Path::new(path)
        .file_name()
        .unwrap()
        .to_string_lossy()
        .to_string();

    // 1. The two-bone chain.
    let chain = Chain::new(s, j(three[0]), j(three[2])).unwrap();
    assert_eq!(chain.len(), 3, "{path}: {three:?} is not a 3-joint chain");
    let axis = mid_axis(s, &chain);
    let chain = chain
        .with_limit(
            1,
            JointLimit::hinge(axis, -std::f64::consts::PI, std::f64::consts::PI),
        )
        .unwrap();
    let goals = targets(s, &chain, seed, TARGETS);
    let mut ws = Workspace::default();
    let label = format!("{file} {}..{} two-bone", three[0], three[2]);
    let t = run_solver(&label, s, &chain, &goals, &mut |g, out| {
        let job = TwoBoneIk {
            mid_axis: axis,
            ..TwoBoneIk::new(g)
        };
        let r = job
            .solve(s, &chain, s.rest_pose(), Mat4::IDENTITY, &mut ws, out)
            .unwrap();
        (r.reached, r.error)
    });
    assert_eq!(t.reached, TARGETS, "{label}");
    for solver in Solver::ALL {
        let label = format!("{file} {}..{} {}", three[0], three[2], solver.name());
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        let t = run_solver(&label, s, &chain, &goals, &mut |g, out| {
            let r = solve(
                s,
                &chain,
                s.rest_pose(),
                Mat4::IDENTITY,
                &Target::position(g),
                &options,
                &mut ws,
                out,
            )
            .unwrap();
            (r.reached, r.error)
        });
        if solver == Solver::Dls {
            assert_eq!(t.reached, TARGETS, "{label}");
        }
    }

    // 2. The long chain, each joint in a cone about its bone.
    let base = Chain::new(s, j(long[0]), j(long[1])).unwrap();
    let limits: Vec<JointLimit> = base
        .joints()
        .iter()
        .enumerate()
        .map(|(i, _)| match base.joints().get(i + 1) {
            Some(&child) if s.rest_pose()[child].translation.length() > 1e-9 => {
                JointLimit::SwingTwist {
                    axis: s.rest_pose()[child].translation.normalize(),
                    swing: 1.2,
                    twist_min: -0.8,
                    twist_max: 0.8,
                }
            }
            _ => JointLimit::Free,
        })
        .collect();
    let chain = base.with_limits(&limits).unwrap();
    let goals = targets(s, &chain, seed + 1, TARGETS);
    for solver in Solver::ALL {
        let label = format!(
            "{file} {}..{} ({} joints) {}",
            long[0],
            long[1],
            chain.len(),
            solver.name()
        );
        let options = IkOptions {
            solver,
            ..IkOptions::default()
        };
        let t = run_solver(&label, s, &chain, &goals, &mut |g, out| {
            let r = solve(
                s,
                &chain,
                s.rest_pose(),
                Mat4::IDENTITY,
                &Target::position(g),
                &options,
                &mut ws,
                out,
            )
            .unwrap();
            (r.reached, r.error)
        });
        if solver == Solver::Dls {
            assert_eq!(t.reached, TARGETS, "{label}");
        }
    }
}

#[test]
fn fox_legs() {
    let f = "khronos-sample-models/via-bevy/Fox.glb";
    check_file(
        f,
        ["b_LeftLeg01_015", "b_LeftLeg02_016", "b_LeftFoot01_017"],
        ["b_Hip_01", "b_LeftFoot02_018"],
        1,
    );
    check_file(
        f,
        ["b_RightLeg01_019", "b_RightLeg02_020", "b_RightFoot01_021"],
        ["b_Hip_01", "b_RightFoot02_022"],
        2,
    );
}

#[test]
fn robot_arms() {
    // Names repeat in robot.glb (two `Foot.L`): address the arm joints by node index.
    let f = "other-gltf/raylib/robot.glb";
    check_file(f, ["#15", "#14", "#5"], ["#32", "#5"], 3);
    check_file(f, ["#29", "#28", "#19"], ["#32", "#19"], 4);
}

#[test]
fn cmu_arms_and_spine() {
    let f = "bvh/cmu-cgspeed/01_01.bvh";
    check_file(
        f,
        ["LeftArm", "LeftForeArm", "LeftHand"],
        ["LowerBack", "LeftHand"],
        5,
    );
    check_file(
        f,
        ["RightArm", "RightForeArm", "RightHand"],
        ["LowerBack", "Head"],
        6,
    );
}
