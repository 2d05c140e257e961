"""marey.solve_ik / marey.bake_ik on synthetic chains and on the real skeletons of ../shared/data.

Reference: an independent numpy forward kinematics written here (local T @ R @ S matrices from
scipy's Rotation, composed along the parents) applied to the returned rotations: the effector
must be on the target whenever `reached` says so, the reported error must be the distance found
here, and every rotation must lie within its joint's limit (checked here from the quaternion:
the rotation's axis and angle for a hinge, swing and twist for a cone).
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest
from scipy.spatial.transform import Rotation as R

import marey

DATA = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data"
FOX = DATA / "khronos-sample-models" / "via-bevy" / "Fox.glb"
ROBOT = DATA / "other-gltf" / "raylib" / "robot.glb"
CMU = DATA / "bvh" / "cmu-cgspeed" / "01_01.bvh"

ITERATIVE = ["ccd", "fabrik", "jacobian-transpose", "jacobian-pinv", "jacobian-dls", "jacobian-sdls"]
HALF = math.pi / 2


def need(path: pathlib.Path) -> pathlib.Path:
    if not path.exists():
        pytest.skip(f"test file {path} is missing (repo_root/../shared/data)")
    return path


# --- the independent reference -------------------------------------------------------------------


def fk(skeleton: marey.Skeleton, pose: marey.Pose) -> np.ndarray:
    """World matrices (..., J, 4, 4) of local poses, composed here from scipy's matrices."""
    t, r, s = (np.asarray(a, dtype=float) for a in pose)
    lead = t.shape[:-2]
    j = t.shape[-2]
    local = np.zeros(lead + (j, 4, 4))
    local[..., :3, :3] = R.from_quat(r.reshape(-1, 4)).as_matrix().reshape(lead + (j, 3, 3)) * s[..., None, :]
    local[..., :3, 3] = t
    local[..., 3, 3] = 1.0
    world = np.full_like(local, np.nan)
    parents = [int(p) for p in skeleton.parents]
    done = [False] * j

    def visit(k: int) -> None:
        # The file's order: a parent may come after its child.
        p = parents[k]
        if done[k]:
            return
        if p >= 0:
            visit(p)
        world[..., k, :, :] = local[..., k, :, :] if p < 0 else world[..., p, :, :] @ local[..., k, :, :]
        done[k] = True

    for k in range(j):
        visit(k)
    return world


def bench_chain(n: int) -> marey.Skeleton:
    """marey's benchmark chain: n unit links along +y, n + 1 joints."""
    parents = np.arange(-1, n)
    t = np.zeros((n + 1, 3))
    t[1:, 1] = 1.0
    return marey.skeleton_from_parents(parents, t, names=[f"link{i}" for i in range(n + 1)])


def hinge_axis(i: int) -> list[float]:
    return [0.0, 0.0, 1.0] if i % 2 == 0 else [1.0, 0.0, 0.0]


def hinges(n: int) -> list:
    return [marey.Hinge(hinge_axis(i), -HALF, HALF) for i in range(n)] + [None]


def reachable(n: int, count: int, seed: int) -> np.ndarray:
    """Tips of random hinge poses within the limits: reachable targets (count, 3)."""
    rng = np.random.default_rng(seed)
    angles = rng.uniform(-HALF, HALF, (count, n))
    out = np.zeros((count, 3))
    for c in range(count):
        m, p = np.eye(3), np.zeros(3)
        for i, a in enumerate(angles[c]):
            m = m @ R.from_rotvec(np.array(hinge_axis(i)) * a).as_matrix()
            p = p + m[:, 1]
        out[c] = p
    return out


def hinge_violation(q: np.ndarray, axis: list[float], lo: float, hi: float) -> np.ndarray:
    """How far (radians) rotations (..., 4) are from being a rotation about `axis` in [lo, hi]."""
    q = q * np.where(q[..., 3:] < 0, -1.0, 1.0)
    a = np.asarray(axis, dtype=float)
    along = q[..., :3] @ a
    off = np.linalg.norm(q[..., :3] - along[..., None] * a, axis=-1)
    angle = 2 * np.arctan2(along, q[..., 3])
    return np.maximum(2 * np.arcsin(np.clip(off, 0, 1)), np.maximum(np.maximum(lo - angle, angle - hi), 0))


# --- synthetic chains -----------------------------------------------------------------------------


@pytest.mark.parametrize("solver", ITERATIVE)
@pytest.mark.parametrize("n", [3, 7])
def test_hinge_chain_reaches_and_honours_limits(solver: str, n: int) -> None:
    sk = bench_chain(n)
    targets = reachable(n, 40, seed=n)
    res = marey.solve_ik(sk, ("link0", f"link{n}"), targets, solver=solver, limits=hinges(n))
    assert res.rotations.shape == (40, n + 1, 4)
    assert res.joints == list(range(n + 1))
    tips = fk(sk, res.pose)[:, n, :3, 3]
    dist = np.linalg.norm(tips - targets, axis=1)
    np.testing.assert_allclose(res.error, dist, atol=1e-9)
    assert np.all(dist[res.reached] <= 1e-4 * n * (1 + 1e-9))
    for i in range(n):
        assert np.all(hinge_violation(res.rotations[:, i], hinge_axis(i), -HALF, HALF) <= 1e-9), (solver, i)
    assert np.all(res.iterations >= 0)
    if solver == "jacobian-dls":  # the claim: DLS reaches every reachable target
        assert res.reached.mean() == 1.0, (solver, res.error[~res.reached])


def test_ball_chain_and_the_pose_through_marey_fk() -> None:
    sk = bench_chain(7)
    targets = reachable(7, 25, seed=1)
    res = marey.solve_ik(sk, (0, 7), targets)
    assert res.reached.all()
    tol = 1e-4 * 7  # the default tolerance: 1e-4 of the chain's length
    assert np.all(np.linalg.norm(sk.world_positions(res.pose)[:, 7] - targets, axis=1) <= tol)
    assert np.all(np.linalg.norm(fk(sk, res.pose)[:, 7, :3, 3] - targets, axis=1) <= tol)


def test_batches_over_leading_shapes_equal_single_solves() -> None:
    sk = bench_chain(3)
    targets = reachable(3, 6, seed=2).reshape(2, 3, 3)
    res = marey.solve_ik(sk, ("link0", "link3"), targets, solver="fabrik", limits=hinges(3))
    assert res.rotations.shape == (2, 3, 4, 4) and res.reached.shape == (2, 3)
    assert res.pose.rotations.shape == (2, 3, 4, 4)
    for a in range(2):
        for b in range(3):
            one = marey.solve_ik(sk, ("link0", "link3"), targets[a, b], solver="fabrik", limits=hinges(3))
            assert one.rotations.shape == (4, 4) and one.reached.shape == ()
            np.testing.assert_array_equal(one.rotations, res.rotations[a, b])  # deterministic
            assert one.error == res.error[a, b] and one.iterations == res.iterations[a, b]
    serial = marey.solve_ik(sk, ("link0", "link3"), targets, solver="fabrik", limits=hinges(3), threads=1)
    np.testing.assert_array_equal(serial.rotations, res.rotations)


def test_per_frame_poses_and_roots_broadcast() -> None:
    sk = bench_chain(3)
    targets = reachable(3, 5, seed=3)
    rest = sk.rest_pose
    t = np.broadcast_to(rest.translations, (5, 4, 3)).copy()
    r = np.broadcast_to(rest.rotations, (5, 4, 4)).copy()
    r[:, 3] = R.from_rotvec(np.outer(np.linspace(0, 1, 5), [0, 1, 0])).as_quat()  # the tip turns
    shift = np.tile(np.eye(4), (5, 1, 1))
    shift[:, :3, 3] = np.arange(15).reshape(5, 3) * 0.1
    res = marey.solve_ik(sk, ("link0", "link3"), targets + shift[:, :3, 3], pose=(t, r), root=shift)
    assert res.reached.all()
    world = shift[:, None] @ fk(sk, res.pose)
    assert np.all(np.linalg.norm(world[:, 3, :3, 3] - targets - shift[:, :3, 3], axis=1) <= 3e-4)
    np.testing.assert_allclose(res.pose.rotations[:, 3], r[:, 3], atol=1e-15)  # the tip's rotation kept


def test_unreachable_target_gives_closest_pose_not_nan() -> None:
    sk = bench_chain(3)
    for solver in ITERATIVE:
        res = marey.solve_ik(sk, (0, 3), [0.0, 10.0, 0.0], solver=solver)  # on the straight axis
        assert not res.reached and np.all(np.isfinite(res.rotations))
        assert res.error == pytest.approx(7.0, abs=1e-3), solver
        res = marey.solve_ik(sk, (0, 3), [10.0, 0.0, 0.0], solver=solver)
        # No pose is closer than 7; every solver stretches most of the way.
        assert not res.reached and 7.0 - 1e-9 <= res.error <= 8.0, (solver, res.error)  # rest: 10.4


def test_two_bone_reaches_with_pole() -> None:
    sk = bench_chain(2)  # start, mid, end: two unit bones
    rng = np.random.default_rng(5)
    d = rng.normal(size=(50, 3))
    targets = d / np.linalg.norm(d, axis=1, keepdims=True) * rng.uniform(0.2, 1.95, (50, 1))
    res = marey.solve_ik(sk, ("link0", "link2"), targets, solver="two-bone", pole=[0, 0, 1], mid_axis=[1, 0, 0])
    assert res.reached.all() and np.all(res.iterations == 1)
    np.testing.assert_allclose(fk(sk, res.pose)[:, 2, :3, 3], targets, atol=1e-9)
    far = marey.solve_ik(sk, (0, 2), [0.0, 0.0, 3.0], solver="two-bone")
    assert not far.reached and far.error == pytest.approx(1.0, abs=1e-9)


def test_aim_points_the_forward_axis_at_the_target() -> None:
    sk = bench_chain(2)
    rng = np.random.default_rng(9)
    targets = rng.normal(size=(30, 3)) * 3
    forward, up = np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0])
    res = marey.solve_ik(sk, "link1", targets, solver="aim", forward=forward, up=up, pole=[0, 0, 1])
    assert res.joints == [1] and res.rotations.shape == (30, 1, 4)
    world = fk(sk, res.pose)[:, 1]
    ray = np.einsum("fij,j->fi", world[:, :3, :3], forward)
    to = targets - world[:, :3, 3]
    angle = np.arccos(np.clip(np.einsum("fi,fi->f", ray, to) / np.linalg.norm(ray, axis=1) / np.linalg.norm(to, axis=1), -1, 1))
    np.testing.assert_allclose(res.error, angle, atol=1e-7)
    assert res.reached.all() and np.all(angle <= 1e-6)
    # The up axis lies in the half-plane of the pole around the aiming axis.
    upw = np.einsum("fij,j->fi", world[:, :3, :3], up)
    axis = to / np.linalg.norm(to, axis=1, keepdims=True)
    pole_p = np.array([0, 0, 1.0]) - axis * axis[:, 2:3]
    assert np.all(np.einsum("fi,fi->f", upw, pole_p) >= -1e-9)


def test_orientation_target_and_offset() -> None:
    sk = bench_chain(3)
    goal = R.from_euler("xyz", [0.3, -0.2, 0.5])
    res = marey.solve_ik(sk, (0, 3), [0.5, 2.0, 0.3], target_rotation=goal.as_quat(), offset=[0, 0.5, 0])
    world = fk(sk, res.pose)[3]
    if res.reached:
        np.testing.assert_allclose(world[:3, :3] @ [0, 0.5, 0] + world[:3, 3], [0.5, 2.0, 0.3], atol=1e-4)
        assert (R.from_matrix(world[:3, :3]) * goal.inv()).magnitude() <= 1e-3
    assert res.rotation_error >= 0


def test_swing_twist_and_euler_limits_honoured() -> None:
    sk = bench_chain(4)
    targets = reachable(4, 20, seed=7)
    cone = marey.SwingTwist([0, 1, 0], 0.6, -0.3, 0.3)
    res = marey.solve_ik(sk, (0, 4), targets, limits=cone)
    for i in range(4):
        q = R.from_quat(res.rotations[:, i])
        bone = q.apply([0, 1, 0])
        assert np.all(np.arccos(np.clip(bone[:, 1], -1, 1)) <= 0.6 + 1e-7)
    eul = marey.EulerLimit("XYZ", [-0.4, -0.4, -0.4], [0.4, 0.4, 0.4])
    res = marey.solve_ik(sk, (0, 4), targets, limits=eul, solver="ccd")
    angles = R.from_quat(res.rotations[:, :4].reshape(-1, 4)).as_euler("XYZ")
    assert np.all(np.abs(angles) <= 0.4 + 1e-7)


def test_limits_by_joint_name() -> None:
    sk = bench_chain(3)
    res = marey.solve_ik(sk, ("link0", "link3"), [1.0, 2.0, 0.0], limits={"link1": marey.Hinge([0, 0, 1], 0.0, 0.1)})
    assert hinge_violation(res.rotations[1], [0, 0, 1], 0.0, 0.1) <= 1e-9


def test_errors_name_the_argument() -> None:
    sk = bench_chain(3)
    with pytest.raises(ValueError, match=r"`target`.*\(\.\.\., 3\).*\(2, 4\)"):
        marey.solve_ik(sk, (0, 3), np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"`target` to be finite.*nan.*\(1, 2\)"):
        marey.solve_ik(sk, (0, 3), [[0, 1, 0], [0, 1, np.nan]])
    with pytest.raises(ValueError, match="`solver`.*'newton'"):
        marey.solve_ik(sk, (0, 3), [0, 1, 0], solver="newton")
    with pytest.raises(ValueError, match="does not descend"):
        marey.solve_ik(sk, (3, 0), [0, 1, 0])
    with pytest.raises(KeyError, match="nope"):
        marey.solve_ik(sk, ("nope", 3), [0, 1, 0])
    with pytest.raises(ValueError, match=r"one limit per chain joint \(4\), got 2"):
        marey.solve_ik(sk, (0, 3), [0, 1, 0], limits=[None, None])
    with pytest.raises(TypeError, match=r"`limits\[1\]`.*dict"):
        marey.solve_ik(sk, (0, 3), [0, 1, 0], limits=[None, {}, None, None])
    with pytest.raises(ValueError, match="limits"):
        marey.solve_ik(sk, (0, 3), [0, 1, 0], limits=marey.Hinge([0, 0, 0], -1, 1))
    with pytest.raises(ValueError, match="two-bone.*3 joints"):
        marey.solve_ik(sk, (0, 3), [0, 1, 0], solver="two-bone")
    with pytest.raises(ValueError, match="aim.*1 joint"):
        marey.solve_ik(sk, (0, 1), [0, 1, 0], solver="aim")
    with pytest.raises(ValueError, match=r"`forward`.*3 finite numbers"):
        marey.solve_ik(sk, 1, [0, 1, 0], solver="aim", forward=[1, 0])
    with pytest.raises(ValueError, match=r"`weight`.*\[0.0, 1.0\].*1.5"):
        marey.solve_ik(sk, (0, 3), [0, 1, 0], weight=1.5)
    with pytest.raises(TypeError, match="`max_iterations`.*int"):
        marey.solve_ik(sk, (0, 3), [0, 1, 0], max_iterations=2.5)
    with pytest.raises(ValueError, match="do not broadcast"):
        marey.solve_ik(sk, (0, 3), np.zeros((3, 3)), target_rotation=np.tile([0, 0, 0, 1.0], (2, 1)))
    with pytest.raises(TypeError, match="`target`"):
        marey.solve_ik(sk, (0, 3))
    with pytest.raises(ValueError, match=r"`parents\[1\]`"):
        marey.skeleton_from_parents([-1, 5], np.zeros((2, 3)))


# --- real skeletons -------------------------------------------------------------------------------


def _reachable_from_clip(sk: marey.Skeleton, clip: marey.Clip, chain: tuple, times: np.ndarray) -> np.ndarray:
    """Targets reachable from the clip's pose at `times`: the tip's position when the chain's
    joints take their rotations from the clip at the reversed times (everything else, the
    chain root's parents included, stays at `times`)."""
    root, tip = sk.find(chain[0]), sk.find(chain[1])
    joints = [tip]
    while joints[-1] != root:
        joints.append(int(sk.parents[joints[-1]]))
    a, b = clip.sample(times), clip.sample(times[::-1])
    rot = a.rotations.copy()
    rot[:, joints] = b.rotations[:, joints]
    return fk(sk, marey.Pose(a.translations, rot, a.scales))[:, tip, :3, 3]


@pytest.mark.parametrize(
    "path, clip, chain",
    [
        (FOX, "Walk", ("b_LeftLeg01_015", "b_LeftFoot01_017")),
        (FOX, "Run", ("b_Spine01_02", "b_LeftHand_011")),
        (ROBOT, 0, ("UpperArm.L", "Palm2.L")),
        (CMU, 0, ("LeftArm", "LeftHand")),
        (CMU, 0, ("LowerBack", "Head")),
    ],
)
def test_real_chains_reach_poses_of_their_own_clip(path: pathlib.Path, clip, chain) -> None:
    scene = marey.load(need(path))
    sk, c = scene.skeleton, scene.clips[clip]
    times = np.linspace(c.start, c.duration, 12)
    tip = sk.find(chain[1])
    targets = _reachable_from_clip(sk, c, chain, times)
    res = marey.solve_ik(sk, chain, targets, clip=c, times=times)
    world = fk(sk, res.pose)
    length = np.linalg.norm(np.diff(world[0][res.joints][:, :3, 3], axis=0), axis=1).sum()
    assert res.reached.all(), res.error
    np.testing.assert_allclose(world[:, tip, :3, 3], targets, atol=1e-4 * length)
    others = [k for k in range(sk.num_joints) if k not in res.joints]
    np.testing.assert_array_equal(res.pose.rotations[:, others], c.sample(times).rotations[:, others])


def test_robot_two_feet_by_node_index() -> None:
    scene = marey.load(need(ROBOT))
    sk = scene.skeleton
    assert sk.find("#0") != sk.find("#45")  # two nodes called Foot.L
    upper, lower = sk.find("#35"), sk.find("#34")
    assert sk.parents[lower] == upper
    chain = ("#38", "#34")  # Body -> UpperLeg.L -> LowerLeg.L: a two-bone chain
    clip = scene.clips[0]
    want = _reachable_from_clip(sk, clip, chain, np.array([0.0, clip.duration / 2]))[0]
    res = marey.solve_ik(sk, chain, want, solver="two-bone", clip=clip, times=0.0)
    assert res.joints == [sk.find("#38"), upper, lower]
    assert res.reached
    np.testing.assert_allclose(fk(sk, res.pose)[lower, :3, 3], want, atol=1e-6)


def test_chains_by_node_index() -> None:
    """Integer joints are node indices, as "#N" and the command line's: on Fox (whose node 18 is
    depth-first joint 17) the leg b_LeftLeg01_015 (#18) .. b_LeftFoot01_017 (#20) is (18, 20), and
    the result's joints and pose are by node index too."""
    scene = marey.load(need(FOX))
    sk, walk = scene.skeleton, scene.clips["Walk"]
    assert [sk.names[k] for k in (18, 19, 20)] == ["b_LeftLeg01_015", "b_LeftLeg02_016", "b_LeftFoot01_017"]
    target = _reachable_from_clip(sk, walk, (18, 20), np.array([0.1, 0.5]))[0]
    res = marey.solve_ik(sk, (18, 20), target, clip=walk, times=0.1)
    assert res.joints == [18, 19, 20] and bool(res.reached)
    np.testing.assert_allclose(fk(sk, res.pose)[20, :3, 3], target, atol=1e-3)
    by_name = marey.solve_ik(sk, ("#18", "b_LeftFoot01_017"), target, clip=walk, times=0.1)
    np.testing.assert_array_equal(by_name.rotations, res.rotations)
    baked = marey.bake_ik(walk, (18, 20), plant=(0.2, 0.3), fps=30, solver="two-bone")
    planted = fk(sk, walk.sample(0.2))[20, :3, 3]
    world = fk(sk, baked.clip.sample(baked.times[baked.active]))
    np.testing.assert_allclose(world[:, 20, :3, 3], np.broadcast_to(planted, (int(baked.active.sum()), 3)), atol=4e-3)


def test_fox_legs_with_a_knee_hinge() -> None:
    scene = marey.load(need(FOX))
    sk, walk = scene.skeleton, scene.clips["Walk"]
    chain = ("b_LeftLeg01_015", "b_LeftFoot01_017")
    times = np.linspace(0, walk.duration, 8)
    targets = _reachable_from_clip(sk, walk, chain, times)
    knee = marey.SwingTwist([0, 1, 0], 1.2)
    res = marey.solve_ik(sk, chain, targets, clip=walk, times=times, limits=[None, knee, None], solver="ccd")
    # The limit holds for the deviation from the rest rotation: d = rest^-1 * r.
    d = R.from_quat(sk.rest_pose.rotations[sk.find("b_LeftLeg02_016")]).inv() * R.from_quat(res.rotations[:, 1])
    assert np.all(np.arccos(np.clip(d.apply([0, 1, 0])[:, 1], -1, 1)) <= 1.2 + 1e-7)
    tips = fk(sk, res.pose)[:, sk.find(chain[1]), :3, 3]
    np.testing.assert_allclose(np.linalg.norm(tips - targets, axis=1), res.error, atol=1e-9)


# --- IK over clips -------------------------------------------------------------------------------


def test_bake_plants_the_fox_foot_and_saves(tmp_path: pathlib.Path) -> None:
    scene = marey.load(need(FOX))
    sk, walk = scene.skeleton, scene.clips["Walk"]
    chain = ("b_LeftLeg01_015", "b_LeftFoot01_017")
    foot = sk.find(chain[1])
    start, end = 0.2, 0.4
    baked = marey.bake_ik(walk, chain, plant=(start, end), fps=60, solver="two-bone")
    assert isinstance(baked.clip, marey.Clip) and baked.clip.name == "Walk"
    times = baked.times
    np.testing.assert_allclose(np.diff(times)[:-1], 1 / 60, atol=1e-9)  # the last frame: the clip's end
    assert times[0] == walk.start and times[-1] == pytest.approx(walk.duration)
    inside = (times >= start) & (times <= end)
    np.testing.assert_array_equal(baked.active, inside)
    assert baked.reached[inside].all() and np.all(np.isnan(baked.error[~inside]))
    planted = fk(sk, walk.sample(start))[foot, :3, 3]
    world = fk(sk, baked.clip.sample(times))
    np.testing.assert_allclose(world[inside, foot, :3, 3], np.broadcast_to(planted, (inside.sum(), 3)), atol=4e-3)
    # Outside the plant the pose is the clip's (keys at the frame times, linear).
    src = fk(sk, walk.sample(times[~inside]))
    np.testing.assert_allclose(world[~inside, :, :3, 3], src[:, :, :3, 3], atol=1e-6)
    # The baked clip is an ordinary clip: marey.save writes it, marey.load reads it back.
    path = tmp_path / "planted.glb"
    marey.save(path, (sk, [baked.clip]))
    back = marey.load(path)
    again = fk(back.skeleton, back.clips["Walk"].sample(times))
    np.testing.assert_allclose(again[:, back.skeleton.find(chain[1]), :3, 3], world[:, foot, :3, 3], atol=1e-3)


def test_bake_follows_a_moving_target_on_the_cmu_arm() -> None:
    scene = marey.load(need(CMU))
    sk, clip = scene.skeleton, scene.clips[0]
    chain = ("LeftArm", "LeftHand")
    hand = sk.find(chain[1])
    keys = np.array([0.0, 0.5, 1.0])
    # At the key times the targets are where the clip puts the hand (reachable); in between the
    # target moves linearly while the body walks on.
    targets = fk(sk, clip.sample(keys))[:, hand, :3, 3][::-1].copy()
    targets[1] = fk(sk, clip.sample(0.5))[hand, :3, 3]
    baked = marey.bake_ik(clip, chain, follow=(keys, targets), fps=10)
    assert baked.active.all() and baked.times[0] == clip.start
    got = fk(sk, baked.clip.sample(baked.times))[:, hand, :3, 3]
    want = np.stack([np.interp(baked.times, keys, targets[:, k]) for k in range(3)], axis=1)
    np.testing.assert_allclose(np.linalg.norm(got - want, axis=1), baked.error, atol=1e-6)
    at_key = np.isclose(baked.times, 0.5)
    assert at_key.sum() == 1 and baked.reached[at_key].all()


def test_bake_errors_name_the_argument() -> None:
    scene = marey.load(need(FOX))
    walk = scene.clips["Walk"]
    chain = ("b_LeftLeg01_015", "b_LeftFoot01_017")
    with pytest.raises(TypeError, match="exactly one goal"):
        marey.bake_ik(walk, chain)
    with pytest.raises(ValueError, match="`plant` to end after"):
        marey.bake_ik(walk, chain, plant=(0.5, 0.1))
    with pytest.raises(ValueError, match="`solver`.*'aim'"):
        marey.bake_ik(walk, chain, plant=(0, 1), solver="aim")
    with pytest.raises(ValueError, match="`fps`"):
        marey.bake_ik(walk, chain, plant=(0, 1), fps=float("nan"))
    with pytest.raises(ValueError, match="one follow target per time"):
        marey.bake_ik(walk, chain, follow=([0, 1], [[0, 0, 0]]))
    with pytest.raises(ValueError, match="times"):
        marey.bake_ik(walk, chain, follow=([1, 0], [[0, 0, 0], [1, 1, 1]]))
