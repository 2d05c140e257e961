"""marey.plot: the figures' lines hold exactly the engine's series, and the series match an
independent computation here (clip sampling and forward kinematics read back through
``clip.sample`` / ``clip.world_matrices``, finite differences and quaternion formulas in numpy,
scipy's Euler angles), on Fox.glb and Khronos' InterpolationTest from ../shared/data and on
rotations made in the test.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from scipy.spatial.transform import Rotation as R  # noqa: E402

import marey  # noqa: E402
import marey.plot  # noqa: E402

DATA = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data"
FOX = DATA / "khronos-sample-models" / "via-bevy" / "Fox.glb"
INTERP = DATA / "khronos-sample-models" / "via-ozz-animation" / "interpolation_test.gltf"
H = 1e-4  # the documented finite-difference step


def need(path: pathlib.Path) -> pathlib.Path:
    if not path.exists():
        pytest.skip(f"test file {path} is missing from ../shared/data")
    return path


@pytest.fixture(scope="module")
def fox() -> marey.Scene:
    return marey.load(need(FOX))


@pytest.fixture(scope="module")
def interp() -> marey.Scene:
    return marey.load(need(INTERP))


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def lines_of(ax) -> list:
    return [line for line in ax.get_lines() if line.get_gid() == "line"]


def by_gid(ax, gid: str) -> list:
    return [a for a in ax.get_children() if a.get_gid() == gid]


def check_drawn(ax, series: marey.plot.Series, panel: int = 0) -> None:
    """Each drawn line is exactly its series line: the same x, the same y, the same name."""
    p = series.panels[panel]
    lines = lines_of(ax)
    assert [line.get_label() for line in lines] == p.names
    for line, y in zip(lines, p.values):
        assert np.array_equal(line.get_xdata(), series.x)
        assert np.array_equal(line.get_ydata(), y)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == p.names
    assert ax.get_ylabel() == p.y_label
    assert ax.get_xlabel() == series.x_label


def test_module_imports_without_matplotlib_and_says_how_to_get_it() -> None:
    code = (
        "import sys\n"
        "sys.modules['matplotlib'] = None\n"
        "import marey.plot\n"
        "s = marey.plot.compare_series([[0, 0, 0, 1], [0, 0, 1, 0]], ['slerp'], samples=4)\n"
        "assert s.panels[1].values.shape == (1, 5)\n"
        "try:\n"
        "    marey.plot.compare([[0, 0, 0, 1], [0, 0, 1, 0]])\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "matplotlib" in r.stdout and "pip install marey[plot]" in r.stdout


def test_joint_position_local_is_the_sampled_translation_with_keys(fox: marey.Scene) -> None:
    walk = fox.clips["Walk"]
    j = fox.skeleton.find("b_Hip_01")
    ax = marey.plot.joint(fox, "Walk", "b_Hip_01", what="position")
    series = marey.plot.joint_series(fox, walk, j, "position")
    check_drawn(ax, series)
    assert series.panels[0].names == ["b_Hip_01 x", "b_Hip_01 y", "b_Hip_01 z"]
    assert series.x_label == "time (s)" and "file units" in series.panels[0].y_label
    # The times: the 240 fps grid from 0 to the duration plus every key time of the joint.
    track = walk.track(j, "translation")
    t = series.x
    assert t[0] == 0.0 and t[-1] == walk.duration and np.all(np.diff(t) > 0)
    assert np.isin(track.times, t).all()
    grid = np.arange(int(walk.duration * 240 + 1e-3) + 1) / 240
    grid = grid[(walk.duration - grid) * 240 > 1e-3]
    near = np.abs(grid[:, None] - track.times[None, :]).min(axis=1) <= 1e-6
    assert np.isin(grid[~near], t).all()
    # The values: the clip sampled at those times.
    expected = walk.sample(t).translations[:, j]
    np.testing.assert_allclose(series.panels[0].values.T, expected, rtol=0, atol=1e-12)
    # Keys: markers at the key times, on the line.
    marks = by_gid(ax, "keys")
    assert len(marks) == 3
    for c, m in enumerate(marks):
        assert np.array_equal(m.get_xdata(), track.times)
        np.testing.assert_allclose(m.get_ydata(), walk.sample(track.times).translations[:, j, c], atol=1e-12)
    assert by_gid(ax, "tangents") == []  # LINEAR: no tangents


def test_joint_into_a_given_axes_and_several_joints(fox: marey.Scene) -> None:
    fig, ax = plt.subplots()
    got = marey.plot.joint(fox, 1, ["b_Hip_01", "#5"], what="rotation", ax=ax, fps=30)
    assert got is ax
    series = marey.plot.joint_series(fox, "Walk", ["b_Hip_01", 5], "rotation", fps=30)
    check_drawn(ax, series)
    names = fox.skeleton.names
    assert series.panels[0].names == [f"{n} {c}" for n in ("b_Hip_01", names[5]) for c in "xyzw"]
    walk = fox.clips["Walk"]
    q = walk.sample(series.x).rotations
    v = series.panels[0].values
    np.testing.assert_allclose(v[:4].T, q[:, fox.skeleton.find("b_Hip_01")], atol=1e-12)
    np.testing.assert_allclose(v[4:].T, q[:, 5], atol=1e-12)


def test_joint_world_position_and_rotation_are_forward_kinematics(fox: marey.Scene) -> None:
    walk = fox.clips["Walk"]
    j = fox.skeleton.find("b_Head_05")
    pos = marey.plot.joint_series(fox, walk, j, "position", "world", fps=60)
    m = walk.world_matrices(pos.x)[:, j]
    np.testing.assert_allclose(pos.panels[0].values.T, m[:, :3, 3], rtol=1e-12, atol=1e-9)
    rot = marey.plot.joint_series(fox, walk, j, "rotation", "world", fps=60)
    assert pos.panels[0].keys[0].size == 0  # no keys in world space
    lin = m[:, :3, :3] / np.linalg.norm(m[:, :3, :3], axis=1, keepdims=True)
    q = R.from_matrix(lin).as_quat()
    got = rot.panels[0].values.T
    sign = np.sign(np.sum(q * got, axis=1))[:, None]
    np.testing.assert_allclose(got, sign * q, atol=1e-7)
    ax = marey.plot.joint(fox, walk, j, "position", space="world", fps=60)
    check_drawn(ax, pos)
    assert ax.get_title().startswith("world position of b_Head_05")


def test_joint_euler_is_scipys_angles_made_continuous(fox: marey.Scene) -> None:
    walk = fox.clips["Walk"]
    j = fox.skeleton.find("b_Hip_01")
    for seq in ("XYZ", "zxz"):
        s = marey.plot.joint_series(fox, walk, j, "euler", seq=seq, fps=60)
        q = walk.sample(s.x).rotations[:, j]
        got = s.panels[0].values.T
        # The angles are those of the sampled rotation: scipy's, or (continuity may pick it) the
        # other triple of the same rotation (a + π, π - b, c + π; proper Euler: a + π, -b,
        # c + π), up to 2π.
        assert (R.from_euler(seq, got) * R.from_quat(q).inv()).magnitude().max() < 1e-9
        ref = R.from_quat(q).as_euler(seq)
        proper = seq[0].lower() == seq[2].lower()
        other = np.stack([ref[:, 0] + np.pi, (0 if proper else np.pi) - ref[:, 1], ref[:, 2] + np.pi], axis=1)
        wrap = lambda d: np.abs(np.angle(np.exp(1j * d))).max(axis=1)  # noqa: E731
        assert np.all(np.minimum(wrap(got - ref), wrap(got - other)) < 1e-9)
        assert np.abs(np.diff(s.panels[0].values, axis=1)).max() < 1.0  # no jumps of 2π
    s = marey.plot.joint_series(fox, walk, j, "euler", seq="ZXZ")
    assert s.panels[0].names == ["b_Hip_01 z1", "b_Hip_01 x2", "b_Hip_01 z3"]


def test_joint_velocities_are_central_differences(fox: marey.Scene) -> None:
    walk = fox.clips["Walk"]
    j = fox.skeleton.find("b_Hip_01")
    t = marey.plot.joint_series(fox, walk, j, "velocity", fps=60).x
    ta, tb = np.maximum(t - H, 0), np.minimum(t + H, walk.duration)
    a, b = walk.sample(ta), walk.sample(tb)
    vel = (b.translations[:, j] - a.translations[:, j]) / (tb - ta)[:, None]
    got = marey.plot.joint_series(fox, walk, j, "velocity", fps=60).panels[0].values.T
    np.testing.assert_allclose(got, vel, rtol=1e-6, atol=1e-6)
    w = (R.from_quat(b.rotations[:, j]) * R.from_quat(a.rotations[:, j]).inv()).as_rotvec() / (tb - ta)[:, None]
    s = marey.plot.joint_series(fox, walk, j, "angular_velocity", fps=60)
    np.testing.assert_allclose(s.panels[0].values.T, w, rtol=1e-6, atol=1e-6)
    assert "rad/s" in s.panels[0].y_label
    # World: the same difference of the world rotation.
    ma, mb = walk.world_matrices(ta)[:, j, :3, :3], walk.world_matrices(tb)[:, j, :3, :3]
    unit = lambda m: m / np.linalg.norm(m, axis=1, keepdims=True)  # noqa: E731
    ww = (R.from_matrix(unit(mb)) * R.from_matrix(unit(ma)).inv()).as_rotvec() / (tb - ta)[:, None]
    s = marey.plot.joint_series(fox, walk, j, "angular-velocity", "world", fps=60)
    np.testing.assert_allclose(s.panels[0].values.T, ww, rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize(
    ("clip", "channel", "what"),
    [("CubicSpline Translation", "translation", "position"), ("CubicSpline Rotation", "rotation", "rotation")],
)
def test_cubicspline_tangents_are_the_stored_tangents(interp: marey.Scene, clip: str, channel: str, what: str) -> None:
    c = interp.clips[clip]
    (j,) = c.animated_joints(channel)
    track = c.track(j, channel)
    assert track.interpolation == "CUBICSPLINE"
    ax = marey.plot.joint(interp, c, j, what=what)
    series = marey.plot.joint_series(interp, c, j, what)
    check_drawn(ax, series)
    handles = by_gid(ax, "tangents")
    p = series.panels[0]
    assert len(handles) == len(p.names)
    t, k = track.times, track.times.shape[0]
    for comp, (coll, drawn) in enumerate(zip(handles, p.tangents)):
        segs = np.array(coll.get_segments())
        assert np.array_equal(segs, drawn)
        expected = []
        for i in range(k):
            value = track.values[i, 1, comp]
            if i > 0:
                d = (t[i] - t[i - 1]) / 3
                expected.append([[t[i] - d, value - track.values[i, 0, comp] * d], [t[i], value]])
            if i + 1 < k:
                d = (t[i + 1] - t[i]) / 3
                expected.append([[t[i], value], [t[i] + d, value + track.values[i, 2, comp] * d]])
        # The sampled value at a key is the stored one (rotations: up to the normalisation).
        np.testing.assert_allclose(segs, np.array(expected), atol=1e-6)
    for comp, m in enumerate(by_gid(ax, "keys")):
        assert np.array_equal(m.get_xdata(), t)


def slerp_ref(q0: np.ndarray, q1: np.ndarray, u: np.ndarray) -> np.ndarray:
    if np.dot(q0, q1) < 0:
        q1 = -q1
    th = np.arccos(np.clip(np.dot(q0, q1), -1, 1))
    return (np.sin((1 - u) * th)[:, None] * q0 + np.sin(u * th)[:, None] * q1) / np.sin(th)


def angle_from(q0: np.ndarray, r: np.ndarray) -> np.ndarray:
    """The rotation angle between q0 and each r (normalised), rad."""
    r = r / np.linalg.norm(r, axis=1, keepdims=True)
    return R.from_quat(r).__mul__(R.from_quat(q0).inv()).magnitude()


def test_compare_two_keys_against_the_formulas() -> None:
    q0 = R.from_euler("xyz", [10, 20, 30], degrees=True).as_quat()
    q1 = R.from_euler("xyz", [100, -40, 170], degrees=True).as_quat()
    if np.dot(q0, q1) < 0:
        q1 = -q1
    n = 50
    u = np.arange(n + 1) / n
    axes = marey.plot.compare(np.array([q0, q1]), samples=n)
    series = marey.plot.compare_series([q0, q1], samples=n)
    assert len(axes) == 3
    for i, ax in enumerate(axes):
        check_drawn(ax, series, i)
    assert np.array_equal(series.x, u)
    angle, speed, norm = series.panels
    assert angle.names == ["lerp angle", "nlerp angle", "slerp angle", "squad angle"]
    theta = angle_from(q0, q1[None])[0]
    lerp = (1 - u)[:, None] * q0 + u[:, None] * q1
    # Angle: lerp and nlerp are the same rotation; slerp's (and squad's, with 2 keys) is u θ.
    np.testing.assert_allclose(angle.values[0], angle_from(q0, lerp), atol=1e-9)
    np.testing.assert_allclose(angle.values[1], angle_from(q0, lerp), atol=1e-9)
    np.testing.assert_allclose(angle.values[2], u * theta, atol=1e-9)
    np.testing.assert_allclose(angle.values[3], u * theta, atol=1e-9)
    np.testing.assert_allclose(angle.values[2], angle_from(q0, slerp_ref(q0, q1, u)), atol=1e-9)
    # Speed: nlerp's |ω| = 2 |d q̂/du|, from the derivative of the normalised lerp.
    nr = np.linalg.norm(lerp, axis=1, keepdims=True)
    qh = lerp / nr
    dr = q1 - q0
    dqh = (dr - qh * np.sum(qh * dr, axis=1, keepdims=True)) / nr
    w_nlerp = 2 * np.linalg.norm(dqh, axis=1)
    np.testing.assert_allclose(speed.values[0], w_nlerp, rtol=1e-9)
    np.testing.assert_allclose(speed.values[1], w_nlerp, rtol=1e-9)
    np.testing.assert_allclose(speed.values[2], theta, rtol=1e-9)
    np.testing.assert_allclose(speed.values[3], theta, rtol=1e-9)
    assert np.ptp(speed.values[0]) > 0.1 * theta  # the lecture's point: lerp's speed varies
    # Norm: lerp's dips below 1, the others stay on the unit sphere.
    np.testing.assert_allclose(norm.values[0], nr[:, 0], rtol=1e-12)
    np.testing.assert_allclose(norm.values[1:], 1.0, atol=1e-12)
    # Keys marked on the angle panel, at u = 0 and 1.
    for m in by_gid(axes[0], "keys"):
        assert np.array_equal(m.get_xdata(), [0.0, 1.0])


def test_compare_through_three_keys() -> None:
    keys = marey.Rotation.from_euler("z", [[0], [60], [90]], degrees=True)
    series = marey.plot.compare_series(keys, ("slerp", "squad"), samples=40)
    u = series.x
    angle, speed, _ = series.panels
    # Both pass through the keys, at u = 0, 1/2, 1.
    for row in angle.values:
        np.testing.assert_allclose(row[[0, 20, 40]], np.radians([0, 60, 90]), atol=1e-9)
    # slerp key to key: 60° then 30°, each over half of u.
    np.testing.assert_allclose(angle.values[0], np.where(u <= 0.5, u * 2 * np.pi / 3, np.pi / 3 + (u - 0.5) * np.pi / 3), atol=1e-9)
    # squad: marey.Squad over the same key positions.
    sq = marey.Squad([0.0, 0.5, 1.0], keys)
    np.testing.assert_allclose(angle.values[1], sq(u).magnitude(), atol=1e-9)
    np.testing.assert_allclose(speed.values[1], np.linalg.norm(sq(u, 1, frame="world"), axis=1), atol=1e-9)
    assert [m.get_xdata().tolist() for m in by_gid(marey.plot.compare(keys, "slerp,squad")[0], "keys")] == [[0, 0.5, 1]] * 2


def test_compare_into_given_axes() -> None:
    fig, axes = plt.subplots(3, 1)
    got = marey.plot.compare([[0, 0, 0, 1], [0, 1, 0, 0]], ["nlerp"], ax=axes)
    assert got == list(axes)
    with pytest.raises(ValueError, match="Expected `ax` to be 3 Axes"):
        marey.plot.compare([[0, 0, 0, 1], [0, 1, 0, 0]], ax=axes[:2])


def test_bad_input_gives_typed_errors(fox: marey.Scene) -> None:
    with pytest.raises(KeyError, match="no_such_joint"):
        marey.plot.joint_series(fox, "Walk", "no_such_joint")
    with pytest.raises(IndexError, match="out of range"):
        marey.plot.joint_series(fox, "Walk", 999)
    with pytest.raises(IndexError, match="#999"):
        marey.plot.joint_series(fox, "Walk", "#999")
    with pytest.raises(TypeError, match="joint"):
        marey.plot.joint_series(fox, "Walk", 1.5)
    with pytest.raises(ValueError, match="at least one joint"):
        marey.plot.joint_series(fox, "Walk", [])
    with pytest.raises(KeyError):
        marey.plot.joint_series(fox, "Jump", 4)
    with pytest.raises(TypeError, match="`clip`"):
        marey.plot.joint_series(fox, 1.0, 4)
    with pytest.raises(TypeError, match="marey.Scene"):
        marey.plot.joint("Fox.glb", "Walk", 4)
    with pytest.raises(ValueError, match="`what` must be one of"):
        marey.plot.joint(fox, "Walk", 4, what="acceleration")
    with pytest.raises(ValueError, match="`space` must be 'local' or 'world'"):
        marey.plot.joint_series(fox, "Walk", 4, space="model")
    with pytest.raises(ValueError, match="sequence"):
        marey.plot.joint_series(fox, "Walk", 4, "euler", seq="XXY")
    for fps in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="fps"):
            marey.plot.joint_series(fox, "Walk", 4, fps=fps)
    with pytest.raises(ValueError, match=r"shape \(K, 4\), got \(2, 3\)"):
        marey.plot.compare_series(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="at least 2 rotations"):
        marey.plot.compare_series([[0, 0, 0, 1]])
    with pytest.raises(ValueError, match="'lerp', 'nlerp', 'slerp' or 'squad', got \"cubic\""):
        marey.plot.compare_series([[0, 0, 0, 1], [0, 0, 1, 0]], ["slerp", "cubic"])
    with pytest.raises(ValueError, match="at least 1"):
        marey.plot.compare_series([[0, 0, 0, 1], [0, 0, 1, 0]], samples=0)
    with pytest.raises(TypeError, match="`samples`"):
        marey.plot.compare_series([[0, 0, 0, 1], [0, 0, 1, 0]], samples=2.5)
    with pytest.raises(ValueError):
        marey.plot.compare_series([[0, 0, 0, 0], [0, 0, 1, 0]])
    with pytest.raises(ValueError):
        marey.plot.compare_series([[0, 0, 0, np.nan], [0, 0, 1, 0]])
