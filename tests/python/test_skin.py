"""marey.Surface: meshes of a file and their deformation, on the real files of ../shared/data.

References: linear blend skinning and morph targets written here in numpy (skinning matrices
``world[joint] @ inverse_bind`` from the skeleton's world matrices, blended per vertex; normals by
the cofactor matrix), and a candy-wrapper scene built here (a tube twisted 180 degrees between
two joints) for dual quaternion skinning's defining property.
"""

from __future__ import annotations

import base64
import json
import pathlib
import threading
import time

import numpy as np
import pytest

import marey

DATA = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data"
KH = DATA / "khronos-sample-models"
SKINNED = [
    KH / "via-bevy" / "Fox.glb",
    KH / "via-ozz-animation" / "cesium_man.gltf",
    KH / "via-raylib" / "rigged_figure.glb",
    KH / "via-bevy" / "SimpleSkin.gltf",
]
MORPH_CUBE = KH / "via-raylib" / "AnimatedMorphCube.glb"
MORPH_STRESS = KH / "via-bevy" / "MorphStressTest.gltf"


def need(path: pathlib.Path) -> pathlib.Path:
    if not path.exists():
        pytest.skip(f"test file {path} is missing from ../shared/data")
    return path


def numpy_lbs(surface: marey.Surface, scene: marey.Scene, world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions and unit normals (F, V, 3) by linear blend skinning, from world matrices
    (F, J, 4, 4) of every joint."""
    skin = scene.skins[surface.skin]
    m = world[:, skin.joints] @ skin.inverse_bind_matrices  # (F, K, 4, 4)
    blended = np.einsum("vn,fvnij->fvij", surface.weights, m[:, surface.joints])  # (F, V, 4, 4)
    p = np.einsum("fvij,vj->fvi", blended[..., :3, :3], surface.positions) + blended[..., :3, 3]
    a = blended[..., :3, :3]
    cof = np.stack(
        [np.cross(a[..., :, 1], a[..., :, 2]), np.cross(a[..., :, 2], a[..., :, 0]), np.cross(a[..., :, 0], a[..., :, 1])],
        axis=-1,
    )
    n = np.einsum("fvij,vj->fvi", cof, surface.normals) if surface.normals.size else np.zeros((0,))
    if n.size:
        n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return p, n


@pytest.mark.parametrize("path", SKINNED, ids=lambda p: p.name)
def test_lbs_matches_numpy(path: pathlib.Path) -> None:
    scene = marey.load(need(path))
    clip = scene.clips[0]
    times = np.linspace(clip.start, clip.start + clip.duration, 7)
    surfaces = [s for s in scene.surfaces if s.is_skinned]
    assert surfaces
    world = scene.skeleton.world_matrices(clip, times)
    for s in surfaces:
        assert s.joints.shape == (s.num_vertices, 4)
        np.testing.assert_allclose(s.weights.sum(axis=1), 1.0, atol=1e-12)
        p, n = s.deform(clip, times, method="lbs")
        assert p.shape == (7, s.num_vertices, 3)
        want_p, want_n = numpy_lbs(s, scene, world)
        size = np.abs(want_p).max()
        np.testing.assert_allclose(p, want_p, rtol=0, atol=1e-9 * size)
        if s.normals.size:
            assert n is not None and n.shape == p.shape
            np.testing.assert_allclose(n, want_n, rtol=0, atol=1e-9)
        else:
            assert n is None
        # The same through poses.
        pose = clip.sample(times)
        p2, _ = s.deform(pose, normals=False)
        np.testing.assert_allclose(p2, p, rtol=0, atol=1e-12 * size)


def test_fox_arrays_and_answer_key() -> None:
    scene = marey.load(need(SKINNED[0]))
    (fox,) = scene.surfaces
    assert (fox.num_vertices, fox.triangles.shape, fox.skin, fox.mode) == (1728, (576, 3), 0, "TRIANGLES")
    assert fox.normals.shape == (0, 3) and fox.tangents.shape == (0, 4)
    assert not fox.positions.flags.writeable
    key = DATA / "answers" / "gltf-skinned-three-r187.json"
    if key.exists():
        case = json.loads(key.read_text())["cases"][0]
        assert case["file"].endswith("Fox.glb")
        p, _ = fox.deform(scene.clips["Walk"], 0.5)
        want = np.array(case["meshes"][0]["positions"])
        assert p.shape == want.shape
        assert np.abs(p - want).max() <= 2e-4 * np.abs(want).max()


def test_morph_targets_applied_rigidly() -> None:
    scene = marey.load(need(MORPH_CUBE))
    (cube,) = scene.surfaces
    assert not cube.is_skinned and cube.num_targets == 2
    assert cube.tangents.shape == (24, 4)
    clip = scene.clips[0]
    times = np.linspace(clip.start, clip.start + clip.duration, 9)
    w = cube.morph_weights(clip, times)
    assert w.shape == (9, 2) and np.ptp(w) > 0.5
    np.testing.assert_array_equal(cube.morph_weights(None, [0.0, 1.0]), [cube.default_weights] * 2)
    p, n = cube.deform(clip, times)
    world = scene.skeleton.world_matrices(clip, times)[:, scene.skeleton.find(f"#{cube.node}")]
    base = cube.positions + np.einsum("fk,kvi->fvi", w, np.stack([t.positions for t in cube.morph_targets]))
    want = np.einsum("fij,fvj->fvi", world[:, :3, :3], base) + world[:, None, :3, 3]
    np.testing.assert_allclose(p, want, rtol=0, atol=1e-9 * np.abs(want).max())
    nb = cube.normals + np.einsum("fk,kvi->fvi", w, np.stack([t.normals for t in cube.morph_targets]))
    wn = np.einsum("fij,fvj->fvi", np.linalg.inv(world[:, :3, :3]).transpose(0, 2, 1), nb)
    wn /= np.linalg.norm(wn, axis=-1, keepdims=True)
    assert n is not None
    np.testing.assert_allclose(n, wn, rtol=0, atol=1e-9)
    # Poses with explicit weights give the same as the clip.
    p2, _ = cube.deform(clip.sample(times), morph_weights=w)
    np.testing.assert_allclose(p2, p, rtol=0, atol=1e-12)
    # Every method deforms a rigid surface the same way.
    for method in ("dqs", "cor"):
        p3, _ = cube.deform(clip, times, method=method)
        np.testing.assert_allclose(p3, p, rtol=0, atol=1e-9 * np.abs(want).max())


def test_morph_target_names() -> None:
    scene = marey.load(need(MORPH_STRESS))
    assert len(scene.surfaces) == 2
    names = [t.name for t in scene.surfaces[0].morph_targets]
    assert names == [f"Key {k}" for k in range(1, 9)]


def test_errors() -> None:
    scene = marey.load(need(SKINNED[0]))
    fox = scene.surfaces[0]
    walk = scene.clips["Walk"]
    with pytest.raises(ValueError, match="unknown method"):
        fox.deform(walk, 0.5, method="slerp")
    with pytest.raises(TypeError, match="method"):
        fox.deform(walk, 0.5, method=1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="time"):
        fox.deform(walk, [0.0, np.nan])
    with pytest.raises(TypeError):
        fox.deform(walk)
    with pytest.raises(TypeError):
        fox.deform(walk, 0.5, morph_weights=[])
    with pytest.raises(TypeError):
        fox.deform("Walk", 0.5)
    with pytest.raises(ValueError, match="translations"):
        fox.deform((np.zeros((3, 5, 3)), np.zeros((3, 5, 4))))
    pose = walk.sample([0.1, 0.2])
    with pytest.raises(ValueError, match="morph_weights"):
        fox.deform(pose, morph_weights=np.zeros((2, 3)))


def progress_during(call) -> int:
    """How far a counting thread gets while ``call()`` runs on this thread. The counter gives
    the GIL back at every step (``time.sleep(0)``), so it only counts while this thread does
    not hold it: about nothing during a call that keeps the GIL, thousands during one that
    releases it."""
    count = [0]
    stop = threading.Event()
    started = threading.Event()

    def counter() -> None:
        started.set()
        while not stop.is_set():
            count[0] += 1
            time.sleep(0)

    t = threading.Thread(target=counter)
    t.start()
    started.wait()
    before = count[0]
    call()
    during = count[0] - before
    stop.set()
    t.join()
    return during


def test_threads_release_the_gil() -> None:
    scene = marey.load(need(SKINNED[0]))
    fox = scene.surfaces[0]
    walk = scene.clips["Walk"]
    times = np.linspace(0, walk.duration, 200)
    want, _ = fox.deform(walk, times)
    out: list[np.ndarray] = []
    threads = [threading.Thread(target=lambda: out.append(fox.deform(walk, times)[0])) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(out) == 3
    for o in out:
        np.testing.assert_array_equal(o, want)
    # The batch calls let other Python threads run: a counter thread advances during each.
    # (Each call repeated for a run of about 0.1 s.)
    many = np.linspace(0, walk.duration, 4000)
    pose = walk.sample(many)
    for name, call in [
        ("Surface.deform", lambda: [fox.deform(walk, times) for _ in range(10)]),
        ("Clip.sample", lambda: [walk.sample(many) for _ in range(30)]),
        ("Skeleton.world_matrices", lambda: [scene.skeleton.world_matrices(pose) for _ in range(20)]),
    ]:
        assert progress_during(call) > 100, name
    # The measure itself: a C call that keeps the GIL (sorting 2 million floats) lets it count
    # next to nothing.
    floats = list(np.random.default_rng(0).random(2_000_000))
    assert progress_during(lambda: sorted(floats)) < 50


# --- the candy wrapper ---------------------------------------------------------------------------


def tube_gltf(tmp: pathlib.Path) -> pathlib.Path:
    """A tube of radius 1 along x from 0 to 2, 9 rings of 8 vertices, bound to joint A (at x = 0)
    and joint B (at x = 1) with weights going from all-A to all-B over the tube's length."""
    rings, around = 9, 8
    xs = np.linspace(0.0, 2.0, rings)
    ang = np.linspace(0, 2 * np.pi, around, endpoint=False)
    pos = np.array([[x, np.cos(a), np.sin(a)] for x in xs for a in ang], dtype=np.float32)
    nrm = np.array([[0.0, np.cos(a), np.sin(a)] for _ in xs for a in ang], dtype=np.float32)
    wb = np.clip(np.repeat(xs, around) - 0.5, 0.0, 1.0)
    weights = np.stack([1 - wb, wb, 0 * wb, 0 * wb], axis=1).astype(np.float32)
    joints = np.tile(np.array([0, 1, 0, 0], dtype=np.uint8), (rings * around, 1))
    tri = []
    for r in range(rings - 1):
        for k in range(around):
            a, b = r * around + k, r * around + (k + 1) % around
            tri += [a, a + around, b, b, a + around, b + around]
    idx = np.array(tri, dtype=np.uint16)
    ibm = np.stack([np.eye(4), np.linalg.inv(np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]))])
    ibm = ibm.transpose(0, 2, 1).astype(np.float32)  # column-major
    blobs = [pos.tobytes(), nrm.tobytes(), joints.tobytes(), weights.tobytes(), idx.tobytes(), ibm.tobytes()]
    views, off = [], 0
    data = b""
    for b in blobs:
        views.append({"buffer": 0, "byteOffset": off, "byteLength": len(b)})
        b = b + b"\0" * (-len(b) % 4)
        data += b
        off += len(b)
    n = rings * around
    doc = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"name": "tube", "mesh": 0, "skin": 0},
            {"name": "A", "children": [2]},
            {"name": "B", "translation": [1.0, 0.0, 0.0]},
        ],
        "skins": [{"joints": [1, 2], "inverseBindMatrices": 5}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "JOINTS_0": 2, "WEIGHTS_0": 3}, "indices": 4}]}],
        "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": views,
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3",
             "min": pos.min(axis=0).tolist(), "max": pos.max(axis=0).tolist()},
            {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5121, "count": n, "type": "VEC4"},
            {"bufferView": 3, "componentType": 5126, "count": n, "type": "VEC4"},
            {"bufferView": 4, "componentType": 5123, "count": len(tri), "type": "SCALAR"},
            {"bufferView": 5, "componentType": 5126, "count": 2, "type": "MAT4"},
        ],
    }
    p = tmp / "tube.gltf"
    p.write_text(json.dumps(doc))
    return p


def test_candy_wrapper(tmp_path: pathlib.Path) -> None:
    """Joint B twisted 180 degrees about the tube's axis: linear blending collapses the middle
    ring (where A and B weigh half each) to a point; dual quaternions and centres of rotation keep
    its radius. Vertices bound to one joint move rigidly under every method, identically."""
    scene = marey.load(tube_gltf(tmp_path))
    (tube,) = scene.surfaces
    assert tube.is_skinned and tube.num_vertices == 72
    sk = scene.skeleton
    t, r, s = sk.rest_pose
    r = r.copy()
    r[sk.find("B")] = [1.0, 0.0, 0.0, 0.0]  # 180 degrees about x
    pose = (t, r, s)
    lbs, _ = tube.deform(pose, method="lbs")
    dqs, dn = tube.deform(pose, method="dqs")
    radius = lambda p: np.linalg.norm(p[:, 1:], axis=1)  # noqa: E731
    middle = slice(4 * 8, 5 * 8)  # the ring at x = 1: weights 0.5 / 0.5
    assert radius(lbs[middle]).max() < 1e-9
    np.testing.assert_allclose(radius(dqs[middle]), 1.0, atol=1e-9)
    np.testing.assert_allclose(radius(dqs), 1.0, atol=1e-9)
    # Rigid parts: rings 0-2 (all A) and 6-8 (all B) are the same under both methods.
    rigid = np.r_[0:24, 48:72]
    np.testing.assert_allclose(dqs[rigid], lbs[rigid], atol=1e-12)
    assert dn is not None
    np.testing.assert_allclose(np.linalg.norm(dn, axis=-1), 1.0, atol=1e-12)
    cor, _ = tube.deform(pose, method="cor")
    np.testing.assert_allclose(radius(cor), 1.0, atol=1e-6)
    np.testing.assert_allclose(cor[rigid], lbs[rigid], atol=1e-12)


def test_bvh_has_no_surfaces() -> None:
    scene = marey.load(need(DATA / "bvh" / "bvhio" / "example.bvh"))
    assert scene.surfaces == []


def test_surfaces_come_from_the_file_as_loaded(tmp_path: pathlib.Path) -> None:
    """``Scene.surfaces`` is built from what ``load`` read: the file may be gone or changed
    since (it used to be parsed again on first use)."""
    copy = tmp_path / "fox.glb"
    copy.write_bytes(need(SKINNED[0]).read_bytes())
    scene = marey.load(copy)
    reference = marey.load(SKINNED[0]).surfaces
    copy.write_bytes(b"not a glTF file any more")
    (fox,) = scene.surfaces
    copy.unlink()
    assert scene.surfaces is scene.surfaces
    np.testing.assert_array_equal(fox.positions, reference[0].positions)
    np.testing.assert_array_equal(fox.weights, reference[0].weights)
    # A scene built in memory has none.
    built = marey.Scene(scene.skeleton, list(scene.clips), scene.skins)
    assert built.surfaces == []
