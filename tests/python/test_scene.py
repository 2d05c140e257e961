"""marey.load / marey.save, Scene, Skeleton, Clip, Skin on the real files of ../shared/data.

References: an independent numpy forward kinematics written here (local T @ R @ S matrices from
scipy's Rotation, composed along the parents), the Fox value of MANIFEST.md, bvh-toolbox's
walk01_pos.csv answer key, and save -> load round trips.
"""

from __future__ import annotations

import csv
import json
import os
import pathlib
import struct
import threading

import numpy as np
import pytest
from scipy.spatial.transform import Rotation as R

import marey

DATA = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data"
if not DATA.is_dir():  # pragma: no cover - depends on the checkout
    pytest.skip(f"the test data folder {DATA} (repo_root/../shared/data) is missing", allow_module_level=True)

FOX = DATA / "khronos-sample-models" / "via-bevy" / "Fox.glb"
ROBOT = DATA / "other-gltf" / "raylib" / "robot.glb"
CMU = DATA / "bvh" / "cmu-cgspeed" / "01_01.bvh"
WALK = DATA / "bvh" / "bvh-toolbox" / "walk01.bvh"
WALK_POS = DATA / "bvh" / "bvh-toolbox" / "walk01_pos.csv"
SIMPLE_SKIN = DATA / "khronos-sample-models" / "via-bevy" / "SimpleSkin.gltf"
THREE_WORLD = DATA / "answers" / "gltf-world-three-r187.json"


def need(path: pathlib.Path) -> pathlib.Path:
    if not path.exists():
        pytest.skip(f"test file {path} is missing from ../shared/data")
    return path


@pytest.fixture(scope="module")
def fox() -> marey.Scene:
    return marey.load(need(FOX))


@pytest.fixture(scope="module")
def robot() -> marey.Scene:
    return marey.load(need(ROBOT))


@pytest.fixture(scope="module")
def cmu() -> marey.Scene:
    return marey.load(need(CMU))


def numpy_fk(parents: np.ndarray, t: np.ndarray, q: np.ndarray, s: np.ndarray, root: np.ndarray | None = None) -> np.ndarray:
    """World matrices (..., J, 4, 4) by the textbook recursion, independent of marey. Joints in
    any order (a parent may come after its child, as in a glTF file's node order)."""
    lead = t.shape[:-2]
    j = t.shape[-2]
    local = np.zeros(lead + (j, 4, 4))
    rot = R.from_quat(q.reshape(-1, 4)).as_matrix().reshape(lead + (j, 3, 3))
    local[..., :3, :3] = rot * s[..., None, :]  # R @ diag(s)
    local[..., :3, 3] = t
    local[..., 3, 3] = 1.0
    world = np.full_like(local, np.nan)
    base = np.broadcast_to(np.eye(4) if root is None else root, lead + (4, 4))
    done = [False] * j

    def visit(i: int) -> None:
        if done[i]:
            return
        p = int(parents[i])
        if p >= 0:
            visit(p)
        above = base if p < 0 else world[..., p, :, :]
        world[..., i, :, :] = above @ local[..., i, :, :]
        done[i] = True

    for i in range(j):
        visit(i)
    return world


def gltf_json(path: pathlib.Path) -> dict:
    """The JSON of a .glb (its first chunk) or .gltf, read here without marey."""
    data = path.read_bytes()
    if data[:4] == b"glTF":
        (length,) = struct.unpack_from("<I", data, 12)
        return json.loads(data[20 : 20 + length])
    return json.loads(data)


# --- loading and shapes ---------------------------------------------------------------------


def test_fox_scene(fox: marey.Scene) -> None:
    sk = fox.skeleton
    assert fox.source == "gltf" and fox.frame_time is None
    assert fox.clips.names == ["Survey", "Walk", "Run"]
    assert len(fox.clips) == 3
    assert fox.clips["Walk"] is fox.clips[1] is fox.clip("Walk") is fox.clip("1") is fox.clips[-2]
    assert "Run" in fox.clips and "Jump" not in fox.clips
    assert len(fox.skins) == 1
    skin = fox.skins[0]
    assert skin.joints.shape == (24,)
    assert skin.inverse_bind_matrices.shape == (24, 4, 4)
    assert isinstance(fox.warnings, list) and all(isinstance(w, str) for w in fox.warnings)
    assert len(sk) == sk.num_joints == len(sk.names) == sk.parents.shape[0]
    assert sk.num_joints >= 24  # every node, joints or not
    assert sk.parents.dtype == np.int64
    assert sk.parents[0] == -1 and np.all((sk.parents >= -1) & (sk.parents < sk.num_joints))
    t, q, s = sk.rest_pose
    assert t.shape == (sk.num_joints, 3) and q.shape == (sk.num_joints, 4) and s.shape == (sk.num_joints, 3)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    head = sk.find("b_Head_05")
    assert sk.names[head] == "b_Head_05"
    assert sk.find(f"#{head}") == head == 8
    assert sk.find(head) == head
    for c in sk.children(sk.parents[head]):
        assert sk.parents[c] == sk.parents[head]


def test_file_order_is_the_public_order(fox: marey.Scene) -> None:
    """Joint j is glTF node j everywhere (names, parents, rest pose, skins, tracks, "#N", every
    array's joint axis), checked against Fox.glb's JSON read here and three.js's world matrices
    by node index. Fox's depth-first order differs from its node order (node 18 is runtime joint
    17), so a runtime-order leak shows."""
    doc = gltf_json(FOX)
    nodes = doc["nodes"]
    sk = fox.skeleton
    assert sk.num_joints == len(nodes)
    assert sk.names == [n.get("name", "") for n in nodes]
    parents = [-1] * len(nodes)
    for i, n in enumerate(nodes):
        for c in n.get("children", []):
            parents[c] = i
    assert sk.parents.tolist() == parents
    assert sk.roots == [i for i, p in enumerate(parents) if p < 0]
    assert sk.children(18) == sorted(nodes[18].get("children", []))
    assert sk.find("#18") == 18 and sk.find(nodes[18]["name"]) == 18 == sk.find(18)
    t, q, s = sk.rest_pose
    for i, n in enumerate(nodes):
        np.testing.assert_allclose(t[i], n.get("translation", [0, 0, 0]), atol=1e-6)
        np.testing.assert_allclose(s[i], n.get("scale", [1, 1, 1]), atol=1e-6)
        want = np.array(n.get("rotation", [0, 0, 0, 1]), dtype=float)
        assert min(np.abs(q[i] - want).max(), np.abs(q[i] + want).max()) < 1e-6, i
    assert fox.skins[0].joints.tolist() == doc["skins"][0]["joints"]

    walk_doc = next(a for a in doc["animations"] if a["name"] == "Walk")
    walk = fox.clips["Walk"]
    for channel in ("translation", "rotation", "scale"):
        targets = sorted({c["target"]["node"] for c in walk_doc["channels"] if c["target"]["path"] == channel})
        assert walk.animated_joints(channel) == targets, channel
    ch = next(c for c in walk_doc["channels"] if c["target"] == {"node": 18, "path": "rotation"})
    keys = doc["accessors"][walk_doc["samplers"][ch["sampler"]]["input"]]["count"]
    track = walk.track(18, "rotation")
    assert track is not None and track.times.shape == (keys,)
    np.testing.assert_allclose(walk.sample(track.times).rotations[:, 18], track.values, atol=1e-12)

    # World matrices by node index from three.js (float32: 2e-4 relative).
    answers = json.loads(need(THREE_WORLD).read_text())
    case = next(c for c in answers["cases"] if c["file"].endswith("via-bevy/Fox.glb") and c["clip"] == "Walk")
    times = np.array(case["times"])
    want = np.array(case["world"]).reshape(len(times), len(nodes), 4, 4).transpose(0, 1, 3, 2)
    scale = float(np.abs(want[..., :3, 3]).max())
    world = sk.world_matrices(walk, times)
    np.testing.assert_allclose(world, want, rtol=0, atol=2e-4 * scale)
    pos = sk.world_positions(walk, times)
    np.testing.assert_allclose(pos[:, 18], want[:, 18, :3, 3], rtol=0, atol=2e-4 * scale)
    # The same order in and out of the pose path and of skinning.
    pose = walk.sample(times)
    np.testing.assert_allclose(sk.world_matrices(pose), world, rtol=0, atol=1e-9 * scale)
    skin = fox.skins[0]
    np.testing.assert_allclose(
        skin.skinning_matrices(world), world[:, skin.joints] @ skin.inverse_bind_matrices, rtol=0, atol=1e-9 * scale
    )


def test_repeated_names_pick_the_skin_joint(robot: marey.Scene) -> None:
    """robot.glb gives joints and the mesh nodes they move the same names (Foot.L: joint #0, mesh
    node #45): a name is the skin joint, as on the command line; "#N" any node."""
    doc = gltf_json(ROBOT)
    sk = robot.skeleton
    joints = set(doc["skins"][0]["joints"])
    for name, joint, mesh in [("Foot.L", 0, 45), ("Head", 1, 49), ("Shoulder.L", 16, 54), ("Torso", 31, 56)]:
        assert sk.names[joint] == sk.names[mesh] == name
        assert joint in joints and mesh not in joints and "mesh" in doc["nodes"][mesh]
        assert sk.find(name) == joint, name
        assert sk.find(f"#{mesh}") == mesh
    # The chain that failed with "does not descend" when Shoulder.L was the mesh node.
    res = marey.solve_ik(sk, ("Shoulder.L", "Palm2.L"), sk.world_positions(sk.rest_pose)[sk.find("Palm2.L")])
    assert res.joints[0] == 16 and bool(res.reached)
    # With no skin joint among them, the name is refused with its candidates.
    twins = marey.skeleton_from_parents([-1, 0, 0], np.zeros((3, 3)), names=["root", "twin", "twin"])
    with pytest.raises(ValueError, match=r'ambiguous name "twin", candidates #1 and #2'):
        twins.find("twin")
    with pytest.raises(ValueError, match="ambiguous"):
        marey.solve_ik(twins, ("root", "twin"), [0.0, 0.0, 0.0])


def test_robot_scene(robot: marey.Scene) -> None:
    assert len(robot.clips) == 14
    assert robot.skeleton.num_joints >= 43
    names = robot.clips.names
    assert robot.clips[names[3]] is robot.clips[3]
    walk = robot.clips["Robot_Walking"]
    pose = walk.sample(np.linspace(0.0, walk.duration, 7))
    j = robot.skeleton.num_joints
    assert pose.translations.shape == (7, j, 3)
    assert pose.rotations.shape == (7, j, 4)
    assert pose.scales.shape == (7, j, 3)
    np.testing.assert_allclose(np.linalg.norm(pose.rotations, axis=-1), 1.0, atol=1e-12)


def test_bvh_scene(cmu: marey.Scene) -> None:
    assert cmu.source == "bvh"
    assert cmu.frame_time == 0.0083333  # as written in the file
    assert cmu.clips.names == ["01_01"]
    assert cmu.skins == []
    sk = cmu.skeleton
    assert sk.num_joints == 31 + sum(1 for n in sk.names if n.lower().endswith("_end"))
    assert sk.roots == [0]
    clip = cmu.clips[0]
    assert clip.duration == pytest.approx(2751 * 0.0083333, rel=1e-12)
    assert cmu.frame_time is not None
    times = np.arange(2752) * cmu.frame_time
    world, pos = sk.world(clip, times)
    assert world.shape == (2752, sk.num_joints, 4, 4)
    assert pos.shape == (2752, sk.num_joints, 3)
    np.testing.assert_array_equal(pos, world[..., :3, 3])
    np.testing.assert_array_equal(world[..., 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], world[..., 3, :].shape))


def test_sample_shapes(fox: marey.Scene) -> None:
    walk = fox.clips["Walk"]
    j = fox.skeleton.num_joints
    p = walk.sample(0.5)
    assert p.translations.shape == (j, 3) and p.rotations.shape == (j, 4) and p.scales.shape == (j, 3)
    p = walk.sample(np.zeros((2, 5)))
    assert p.rotations.shape == (2, 5, j, 4)
    p0 = walk.sample([])
    assert p0.translations.shape == (0, j, 3)
    assert fox.skeleton.world_positions(walk, np.zeros((2, 5))).shape == (2, 5, j, 3)
    assert fox.skeleton.world_matrices(walk, 0.25).shape == (j, 4, 4)
    assert fox.skeleton.world_matrices(walk, []).shape == (0, j, 4, 4)
    # joints without tracks keep the rest pose
    rest_t, rest_q, rest_s = fox.skeleton.rest_pose
    animated = set(walk.animated_joints("rotation"))
    still = [i for i in range(j) if i not in animated]
    assert still
    np.testing.assert_array_equal(p.rotations[..., still, :], np.broadcast_to(rest_q[still], p.rotations[..., still, :].shape))


def test_sample_hits_keys(fox: marey.Scene) -> None:
    """At a key's time a LINEAR track gives the key's value."""
    walk = fox.clips["Walk"]
    j = walk.animated_joints("rotation")[0]
    tr = walk.track(j, "rotation")
    assert tr is not None
    assert tr.interpolation in ("LINEAR", "STEP", "CUBICSPLINE")
    vals = tr.values if tr.interpolation != "CUBICSPLINE" else tr.values[:, 1]
    got = walk.sample(tr.times).rotations[:, j]
    np.testing.assert_allclose(got, vals, atol=1e-15)
    by_name = walk.track(fox.skeleton.names[j], "rotation")
    assert by_name is not None and by_name.times.shape == tr.times.shape


# --- reference values -----------------------------------------------------------------------


def test_fox_manifest_value(fox: marey.Scene) -> None:
    """MANIFEST.md: Fox.glb, "Walk", b_Head_05 at 0.5 s is at (-0.244342, 53.124714, 39.433202)."""
    sk = fox.skeleton
    pos = sk.world_positions(fox.clips["Walk"], [0.5])[0, sk.find("b_Head_05")]
    np.testing.assert_allclose(pos, [-0.244342, 53.124714, 39.433202], atol=2e-6)
    m = fox.clips["Walk"].world_matrices(0.5)[sk.find("b_Head_05")]
    np.testing.assert_allclose(m[:3, 3], pos, atol=1e-12)


@pytest.mark.parametrize("which", ["fox", "robot", "cmu"])
def test_world_matches_numpy_fk(which: str, request: pytest.FixtureRequest) -> None:
    scene: marey.Scene = request.getfixturevalue(which)
    sk = scene.skeleton
    rng = np.random.default_rng(7)
    for clip in list(scene.clips)[:4]:
        times = np.concatenate([[clip.start, clip.duration, -1.0, clip.duration + 1.0], rng.uniform(0, clip.duration, 13)])
        pose = clip.sample(times)
        ref = numpy_fk(sk.parents, *pose)
        scale = max(1.0, float(np.abs(ref).max()))
        world = sk.world_matrices(clip, times)
        np.testing.assert_allclose(world, ref, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(sk.world_matrices(pose), ref, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(sk.world_positions(pose), ref[..., :3, 3], rtol=0, atol=1e-9 * scale)


def test_world_root_transform(fox: marey.Scene) -> None:
    sk = fox.skeleton
    walk = fox.clips["Walk"]
    times = np.array([0.1, 0.4, 0.7])
    root = np.eye(4)
    root[:3, :3] = R.from_euler("xyz", [0.3, -0.2, 1.1]).as_matrix() * 2.0
    root[:3, 3] = [1.0, -2.0, 3.0]
    plain = sk.world_matrices(walk, times)
    got = sk.world_matrices(walk, times, root=root)
    np.testing.assert_allclose(got, root @ plain, atol=1e-9)
    # one root per frame
    roots = np.stack([root, np.eye(4), 2 * np.eye(4)])
    roots[2, 3, 3] = 1.0
    got = sk.world_positions(walk, times, root=roots)
    expect = np.einsum("fab,fjb->fja", roots[:, :3, :3], plain[..., :3, 3]) + roots[:, None, :3, 3]
    np.testing.assert_allclose(got, expect, atol=1e-9)
    pose = walk.sample(times)
    np.testing.assert_allclose(sk.world_matrices(pose, root=roots), numpy_fk(sk.parents, *pose, root=roots), atol=1e-9)
    # scales default to ones
    unscaled = numpy_fk(sk.parents, pose.translations, pose.rotations, np.ones_like(pose.translations))
    np.testing.assert_allclose(sk.world_matrices((pose.translations, pose.rotations)), unscaled, atol=1e-9)


def test_many_frames_any_order(cmu: marey.Scene) -> None:
    """Thousands of frames (work is split in blocks of frames): any order of times, one root per
    frame, poses given or sampled, all equal the numpy reference."""
    sk, clip = cmu.skeleton, cmu.clips[0]
    rng = np.random.default_rng(3)
    times = rng.permutation(np.concatenate([np.arange(2752) * 0.0083333, rng.uniform(-1, 24, 500)]))
    roots = np.tile(np.eye(4), (times.size, 1, 1))
    roots[:, :3, :3] = R.random(times.size, random_state=5).as_matrix()
    roots[:, :3, 3] = rng.normal(size=(times.size, 3))
    pose = clip.sample(times)
    order = np.argsort(times)
    sorted_pose = clip.sample(times[order])
    for a, b in zip(pose, sorted_pose):
        np.testing.assert_array_equal(a[order], b)
    ref = numpy_fk(sk.parents, *pose, root=roots)
    m, p = sk.world(clip, times, root=roots)
    np.testing.assert_allclose(m, ref, rtol=0, atol=1e-9 * float(np.abs(ref).max()))
    np.testing.assert_array_equal(p, m[..., :3, 3])
    np.testing.assert_allclose(sk.world_matrices(pose, root=roots), ref, rtol=0, atol=1e-9 * float(np.abs(ref).max()))
    one = clip.sample(times[1234])
    for a, b in zip(one, pose):
        np.testing.assert_array_equal(a, b[1234])


def test_world_into_out(fox: marey.Scene) -> None:
    """``out=`` is written in place and returned, with the values of a fresh result, for poses
    and for clips; a wrong shape, dtype or layout is refused before anything is written."""
    sk, walk = fox.skeleton, fox.clips["Walk"]
    j = sk.num_joints
    times = np.array([[0.1, 0.2, 0.3], [0.4, 0.5, 0.6]])
    pose = walk.sample(times)
    om, op = np.full((2, 3, j, 4, 4), np.nan), np.full((2, 3, j, 3), np.nan)
    assert sk.world_matrices(walk, times, out=om) is om
    np.testing.assert_array_equal(om, sk.world_matrices(walk, times))
    assert walk.world_positions(times, out=op) is op
    np.testing.assert_array_equal(op, sk.world_positions(walk, times))
    om[:] = np.nan
    assert walk.world_matrices(times, out=om) is om and sk.world_positions(pose, out=op) is op
    np.testing.assert_array_equal(om, sk.world_matrices(pose))
    np.testing.assert_array_equal(op, om[..., :3, 3])
    for bad, err in [
        (np.full((3, 2, j, 4, 4), np.nan), ValueError),
        (np.full((2, 3, j, 4, 4), np.nan, dtype=np.float32), ValueError),
        (np.full((2, 3, j, 4, 8), np.nan)[..., :4], ValueError),
        ([[np.nan]], TypeError),
    ]:
        with pytest.raises(err, match="out"):
            sk.world_matrices(walk, times, out=bad)
        assert np.isnan(bad).all()
    frozen = np.empty((2, 3, j, 3))
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="writeable"):
        sk.world_positions(pose, out=frozen)


def test_large_matrix_output_any_alignment(cmu: marey.Scene) -> None:
    """Batches of matrices over 4 MiB are stored past the caches when the output is 32-byte
    aligned (as marey allocates it), the ordinary way otherwise: every alignment numpy can give
    (8, 16, 32 bytes) gets exactly the numbers of small batches."""
    sk, clip = cmu.skeleton, cmu.clips[0]
    j = sk.num_joints
    times = np.arange(1200) * 0.01  # 1200 x 38 matrices: 5.6 MB
    t, r, s = (a.reshape(-1, a.shape[-1]) for a in clip.sample(times))
    small = np.concatenate([sk.world_matrices(clip, times[i : i + 100]) for i in range(0, times.size, 100)])
    n = times.size * j
    for offset in range(4):  # in float64s: 0 to 3 x 8 bytes past a 32-byte boundary
        buf = np.empty(n * 16 + 8)
        start = (-buf.ctypes.data // 8) % 4 + offset
        out = buf[start : start + n * 16].reshape(n, 16)
        assert out.ctypes.data % 32 == 8 * offset
        sk._core.world(t, r, s, np.eye(4).reshape(1, 16), out, None)
        np.testing.assert_array_equal(out.reshape(-1, j, 4, 4), small)
        clip._core.world(sk._core, times, np.eye(4).reshape(1, 16), out, None)
        np.testing.assert_array_equal(out.reshape(-1, j, 4, 4), small)
    fresh = sk.world_matrices(clip, times)
    assert fresh.ctypes.data % 32 == 0 and fresh.flags.c_contiguous and fresh.shape == (times.size, j, 4, 4)
    np.testing.assert_array_equal(fresh, small)


def read_walk_csv() -> tuple[list[str], np.ndarray]:
    with open(need(WALK_POS), newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float)
    joints = [h[:-2] for h in header[1::3]]
    assert all(h.endswith(".x") for h in header[1::3])
    return joints, data


def test_bvh_toolbox_walk01() -> None:
    """bvh-toolbox's world positions of every joint (position channels replace the OFFSET)."""
    scene = marey.load(need(WALK))
    sk = scene.skeleton
    joints, data = read_walk_csv()
    lower = {n.lower(): i for i, n in enumerate(sk.names)}
    cols = [lower[j.lower()] for j in joints]
    frames = [0, 1, 2, 50, 99, data.shape[0] - 1]
    times = np.array(frames) * scene.frame_time
    pos = sk.world_positions(scene.clips[0], times)
    for k, f in enumerate(frames):
        ref = data[f, 1:].reshape(-1, 3)
        np.testing.assert_allclose(pos[k, cols], ref, atol=1e-4, err_msg=f"frame {f}")
    # the other reading differs by exactly the root OFFSET (0, 103.511, 0) on every joint
    add = marey.load(WALK, position_mode="add")
    pos_add = add.skeleton.world_positions(add.clips[0], times)
    np.testing.assert_allclose(pos_add - pos, np.broadcast_to([0.0, 103.511, 0.0], pos.shape), atol=1e-9)


def test_skin_matrices() -> None:
    scene = marey.load(need(SIMPLE_SKIN))
    assert any("norm" in w or "unit" in w for w in scene.warnings), scene.warnings
    skin = scene.skins[0]
    sk = scene.skeleton
    clip = scene.clips[0]
    world = sk.world_matrices(clip, [0.0, 1.0, 2.5])
    got = skin.skinning_matrices(world)
    assert got.shape == (3, skin.joints.shape[0], 4, 4)
    np.testing.assert_allclose(got, world[:, skin.joints] @ skin.inverse_bind_matrices, atol=1e-12)
    np.testing.assert_allclose(skin.bind_pose @ skin.inverse_bind_matrices, np.broadcast_to(np.eye(4), got.shape[1:]), atol=1e-9)


# --- saving ---------------------------------------------------------------------------------


@pytest.mark.parametrize("ext", [".glb", ".gltf"])
def test_gltf_round_trip(fox: marey.Scene, tmp_path: pathlib.Path, ext: str) -> None:
    out = tmp_path / f"fox{ext}"
    warnings = marey.save(out, fox)
    assert isinstance(warnings, list)
    back = marey.load(out)
    assert back.clips.names == fox.clips.names
    assert back.skeleton.names == fox.skeleton.names
    np.testing.assert_array_equal(back.skeleton.parents, fox.skeleton.parents)
    assert len(back.skins) == 1
    np.testing.assert_array_equal(back.skins[0].joints, fox.skins[0].joints)
    for name in fox.clips.names:
        a, b = fox.clips[name], back.clips[name]
        assert b.duration == pytest.approx(a.duration, abs=1e-6)
        times = np.linspace(0, a.duration, 23)
        pa = fox.skeleton.world_positions(a, times)
        pb = back.skeleton.world_positions(b, times)
        # glTF stores f32
        np.testing.assert_allclose(pb, pa, atol=1e-4 * max(1.0, float(np.abs(pa).max())))


def test_bvh_round_trip(tmp_path: pathlib.Path) -> None:
    scene = marey.load(need(WALK))
    out = tmp_path / "walk.bvh"
    marey.save(out, scene, rotation_order="XYZ")
    back = marey.load(out)
    assert back.source == "bvh"
    assert back.frame_time == pytest.approx(scene.frame_time, rel=1e-6)
    assert back.skeleton.names == scene.skeleton.names
    a, b = scene.clips[0], back.clips[0]
    assert scene.frame_time is not None
    times = np.arange(101) * scene.frame_time
    np.testing.assert_allclose(
        back.skeleton.world_positions(b, times), scene.skeleton.world_positions(a, times), atol=1e-5
    )


def test_gltf_to_bvh(fox: marey.Scene, tmp_path: pathlib.Path) -> None:
    out = tmp_path / "fox_walk.bvh"
    marey.save(out, fox, clip="Walk", fps=30)
    back = marey.load(out)
    assert back.frame_time == pytest.approx(1 / 30, rel=1e-9)
    walk = fox.clips["Walk"]
    times = np.arange(int(walk.duration * 30 + 1e-3) + 1) / 30
    sk, bsk = fox.skeleton, back.skeleton
    idx = [bsk.names.index(n) for n in sk.names]
    np.testing.assert_allclose(
        bsk.world_positions(back.clips[0], times)[:, idx],
        sk.world_positions(walk, times),
        atol=1e-5 * float(np.abs(sk.world_positions(walk, times)).max()),
    )


def test_save_parts(fox: marey.Scene, tmp_path: pathlib.Path) -> None:
    walk = fox.clips["Walk"]
    marey.save(tmp_path / "walk.glb", walk)
    assert marey.load(tmp_path / "walk.glb").clips.names == ["Walk"]
    marey.save(tmp_path / "two.glb", (fox.skeleton, [fox.clips[2], walk]))
    assert marey.load(tmp_path / "two.glb").clips.names == ["Run", "Walk"]
    marey.save(tmp_path / "rest.glb", fox.skeleton)
    rest = marey.load(tmp_path / "rest.glb")
    assert len(rest.clips) == 0 and rest.skeleton.num_joints == fox.skeleton.num_joints
    marey.save(tmp_path / "embed.gltf", walk, embed=True)
    assert not (tmp_path / "embed.bin").exists()
    assert marey.load(tmp_path / "embed.gltf").clips.names == ["Walk"]


# --- errors ---------------------------------------------------------------------------------


def test_file_errors(tmp_path: pathlib.Path) -> None:
    with pytest.raises(FileNotFoundError, match="nothing.glb"):
        marey.load(tmp_path / "nothing.glb")
    with pytest.raises(OSError):
        marey.load(tmp_path / "nothing.bvh")
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n}\n")
    with pytest.raises(ValueError, match=r"bad\.bvh:\d+: expected"):
        marey.load(bad)
    junk = tmp_path / "junk.gltf"
    junk.write_text("{ not json")
    with pytest.raises(ValueError, match="junk.gltf"):
        marey.load(junk)
    with pytest.raises(ValueError, match="position_mode"):
        marey.load(need(WALK), position_mode="sideways")
    # A folder is named as such, with the exception type Python's own open() raises.
    folder = tmp_path / "folder.glb"
    folder.mkdir()
    with pytest.raises(IsADirectoryError, match="folder.glb: a directory, not a file"):
        marey.load(folder)


def test_save_errors(fox: marey.Scene, tmp_path: pathlib.Path) -> None:
    with pytest.raises(ValueError, match=r"\.bvh, \.gltf or \.glb"):
        marey.save(tmp_path / "fox.fbx", fox)
    with pytest.raises(KeyError, match="Jump"):
        marey.save(tmp_path / "fox.bvh", fox, clip="Jump")
    with pytest.raises(IndexError):
        marey.save(tmp_path / "fox.bvh", fox, clip=7)
    with pytest.raises(ValueError, match="rotation order"):
        marey.save(tmp_path / "fox.bvh", fox, rotation_order="XXY")
    with pytest.raises(ValueError, match="positions"):
        marey.save(tmp_path / "fox.bvh", fox, positions="some")
    with pytest.raises(ValueError, match="fps"):
        marey.save(tmp_path / "fox.bvh", fox, fps=0)
    with pytest.raises(TypeError):
        marey.save(tmp_path / "fox.glb", "fox")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        marey.save(tmp_path / "no" / "such" / "dir" / "fox.glb", fox)
    (tmp_path / "taken.glb").mkdir()
    with pytest.raises(IsADirectoryError, match="a directory, not a file"):
        marey.save(tmp_path / "taken.glb", fox)
    (tmp_path / "plain").write_text("")
    with pytest.raises(NotADirectoryError, match="is not a folder"):
        marey.save(tmp_path / "plain" / "fox.glb", fox)
    assert not (tmp_path / "fox.bvh").exists()


def test_lookup_errors(fox: marey.Scene) -> None:
    sk = fox.skeleton
    with pytest.raises(KeyError, match="nobody"):
        sk.find("nobody")
    with pytest.raises(IndexError):
        sk.find(f"#{sk.num_joints}")
    with pytest.raises(IndexError):
        sk.find(sk.num_joints)
    with pytest.raises(KeyError, match="Jump"):
        fox.clips["Jump"]
    with pytest.raises(IndexError):
        fox.clips[3]
    with pytest.raises(TypeError):
        fox.clips[1.5]  # type: ignore[call-overload]
    with pytest.raises(ValueError, match="channel"):
        fox.clips[0].track(0, "colour")


def test_shape_errors(fox: marey.Scene, cmu: marey.Scene) -> None:
    sk = fox.skeleton
    j = sk.num_joints
    walk = fox.clips["Walk"]
    with pytest.raises(ValueError, match=rf"Expected `translations` to have shape \(\.\.\., {j}, 3\), got \(5, 3\)\."):
        sk.world_matrices((np.zeros((5, 3)), np.zeros((5, 4))))
    with pytest.raises(ValueError, match=r"Expected `rotations` to have shape \(2, \d+, 4\), got \(2, \d+, 3\)\."):
        sk.world_matrices((np.zeros((2, j, 3)), np.zeros((2, j, 3))))
    with pytest.raises(ValueError, match="Expected `scales`"):
        sk.world_matrices((np.zeros((j, 3)), np.tile([0, 0, 0, 1.0], (j, 1)), np.ones((j, 4))))
    with pytest.raises(ValueError, match=r"Expected `root` to have shape \(4, 4\) or \(3, 4, 4\), got \(3, 3\)\."):
        sk.world_matrices(walk, [0.0, 0.1, 0.2], root=np.eye(3))
    with pytest.raises(ValueError, match=r"`times` must be finite, found NaN at index 1"):
        walk.sample([0.0, np.nan])
    with pytest.raises(ValueError, match="finite"):
        sk.world_positions(walk, [np.inf])
    with pytest.raises(TypeError, match="times"):
        sk.world_matrices(walk)
    with pytest.raises(TypeError):
        sk.world_matrices(walk.sample(0.1), [0.1])
    with pytest.raises(TypeError, match="real numbers"):
        walk.sample(["a"])
    # a clip of another skeleton
    with pytest.raises(ValueError, match="joints"):
        sk.world_matrices(cmu.clips[0], [0.0])
    with pytest.raises(ValueError, match="world"):
        fox.skins[0].skinning_matrices(np.zeros((j, 4)))
    with pytest.raises(TypeError):
        marey.Skeleton(None)


# --- the GIL --------------------------------------------------------------------------------


def test_threads_agree(cmu: marey.Scene) -> None:
    """Batch FK releases the GIL: threads run it concurrently and agree with a serial call."""
    sk, clip = cmu.skeleton, cmu.clips[0]
    assert cmu.frame_time is not None
    times = np.arange(2752) * cmu.frame_time
    expect = sk.world_positions(clip, times)
    results: list[np.ndarray] = []
    lock = threading.Lock()

    def work() -> None:
        r = sk.world_positions(clip, times)
        with lock:
            results.append(r)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 4
    for r in results:
        np.testing.assert_array_equal(r, expect)


def test_public_names() -> None:
    for name in ("load", "save", "Scene", "Skeleton", "Clip", "Skin", "Pose"):
        assert name in marey.__all__
        assert hasattr(marey, name)
    assert os.fspath(DATA)
