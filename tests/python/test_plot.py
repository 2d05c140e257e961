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


# --- marey.plot.render: the software renderer's frame ---------------------------------------

CMU = DATA / "bvh" / "cmu-cgspeed" / "01_01.bvh"
JOINT_COLOR = (220, 40, 40)


def decode_png(data: bytes) -> np.ndarray:
    """An 8-bit RGB, non-interlaced PNG as an (H, W, 3) uint8 array: chunks, zlib, the five
    row filters of the PNG spec (section 9), written here so that the test needs no imaging
    library."""
    import struct
    import zlib

    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, colour, _, _, interlace = ihdr
    assert (depth, colour, interlace) == (8, 2, 0), ihdr
    raw = zlib.decompress(idat)
    stride, bpp = 3 * w, 3
    out = np.zeros((h, stride), dtype=np.int64)
    prev = np.zeros(stride, dtype=np.int64)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int64)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) % 256
        else:
            cur = line.copy()
            for i in range(stride):
                a = cur[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                if f == 1:
                    pred = a
                elif f == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[i] = (cur[i] + pred) % 256
        out[y] = cur
        prev = cur
    return out.astype(np.uint8).reshape(h, w, 3)


def three_js_pixels(eye, target, fov, w, h, points) -> np.ndarray:
    """Pixel coordinates of world points through three.js's PerspectiveCamera(fov, w / h) at
    `eye` after lookAt(target), up +Y: view basis z = eye - target, x = up x z, y = z x x;
    NDC (f / aspect * x / -z, f * y / -z), f = 1 / tan(fov / 2); pixels from the top left."""
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    z = eye - target
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    d = np.asarray(points, float) - eye
    xv, yv, zv = d @ x, d @ y, d @ z
    f = 1 / np.tan(np.radians(fov) / 2)
    ndc_x, ndc_y = f / (w / h) * xv / -zv, f * yv / -zv
    return np.stack([(ndc_x + 1) / 2 * w, (1 - ndc_y) / 2 * h], axis=1)


def test_render_is_the_command_lines_frame(fox: marey.Scene, tmp_path: pathlib.Path) -> None:
    image = marey.plot.render(fox, "Walk", 0.5, size=(96, 72))
    assert image.shape == (72, 96, 3) and image.dtype == np.uint8
    exe = pathlib.Path(sys.executable).parent / "marey"
    out = tmp_path / "fox.png"
    args = [str(FOX), "--clip", "Walk", "--time", "0.5", "--size", "96x72", "--out", str(out)]
    r = subprocess.run([str(exe), "render", *args], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert np.array_equal(image, decode_png(out.read_bytes()))
    # Something is drawn (the mesh over the grid), and it is deterministic.
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 10
    assert np.array_equal(image, marey.plot.render(fox, fox.clips["Walk"], 0.5, size=(96, 72)))
    # The same with the options the command line takes.
    kw = dict(camera="side", show="mesh,skeleton,joints", background="203040", skin="dqs")
    image = marey.plot.render(fox, "Run", 0.2, (80, 60), **kw)
    cli = ["--camera", "side", "--show", "mesh,skeleton,joints", "--background", "203040", "--skin", "dqs"]
    args = [str(FOX), "--clip", "Run", "--time", "0.2", "--size", "80x60", *cli, "--out", str(out)]
    r = subprocess.run([str(exe), "render", *args], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert np.array_equal(image, decode_png(out.read_bytes()))


def test_render_joints_at_their_projected_positions() -> None:
    scene = marey.load(need(CMU))
    clip = scene.clips[0]
    t = 2.0
    world = clip.world_positions([t])[0]
    lo, hi = world.min(axis=0), world.max(axis=0)
    centre, ext = (lo + hi) / 2, float(np.max(hi - lo))
    # From the -z side of the whole clip's bounds (the renderer refuses an eye inside them or
    # with part of them behind it), looking at the figure at time t.
    all_world = clip.world_positions(np.linspace(0, clip.duration, 60)).reshape(-1, 3)
    eye = np.array([centre[0] + 0.2 * ext, centre[1] + 0.3 * ext, all_world[:, 2].min() - 1.2 * ext])
    fov, (w, h) = 50.0, (480, 360)
    camera = {"eye": eye, "target": centre, "fov": fov}
    image = marey.plot.render(scene, clip, t, (w, h), camera=camera, show="joints", background=(0, 0, 0))
    px = three_js_pixels(eye, centre, fov, w, h, world)
    checked = 0
    for k, (x, y) in enumerate(px):
        others = np.delete(px, k, axis=0)
        alone = np.min(np.hypot(*(others - [x, y]).T)) > 13
        if not (alone and 8 < x < w - 8 and 8 < y < h - 8):
            continue
        # The pixel under the projected centre is the joint colour, and the disc's centroid
        # (pixels weighted by how far they went from black towards it) is within 0.5 px.
        assert tuple(image[int(y), int(x)]) == JOINT_COLOR, (k, x, y)
        ys, xs = np.mgrid[int(y) - 6 : int(y) + 7, int(x) - 6 : int(x) + 7]
        a = (image[ys, xs] / np.array(JOINT_COLOR)).mean(axis=2)
        cx, cy = (a * (xs + 0.5)).sum() / a.sum(), (a * (ys + 0.5)).sum() / a.sum()
        assert abs(cx - x) <= 0.5 and abs(cy - y) <= 0.5, (k, cx, cy, x, y)
        checked += 1
    assert checked >= 5, checked
    # Nothing but discs: far from every joint the background stays black.
    far = np.ones((h, w), bool)
    yy, xx = np.mgrid[0:h, 0:w]
    for x, y in px:
        far &= np.hypot(xx + 0.5 - x, yy + 0.5 - y) > 8
    assert far.sum() > 0.5 * w * h and not image[far].any()


def test_render_bad_input(fox: marey.Scene) -> None:
    with pytest.raises(TypeError, match="marey.Scene"):
        marey.plot.render("Fox.glb")
    with pytest.raises(ValueError, match="from 1 to 16384"):
        marey.plot.render(fox, "Walk", 0.5, size=(0, 10))
    with pytest.raises(TypeError, match="`size`"):
        marey.plot.render(fox, "Walk", 0.5, size=(10.5, 10))
    with pytest.raises(TypeError, match="`size`"):
        marey.plot.render(fox, "Walk", 0.5, size="64x48")
    with pytest.raises(ValueError, match="finite"):
        marey.plot.render(fox, "Walk", float("nan"))
    with pytest.raises(ValueError, match="camera"):
        marey.plot.render(fox, "Walk", 0.5, (32, 24), camera="behind")
    with pytest.raises(ValueError, match="camera"):
        marey.plot.render(fox, "Walk", 0.5, (32, 24), camera={"eye": (0, 0, 0)})
    with pytest.raises(ValueError, match="eye"):
        marey.plot.render(fox, "Walk", 0.5, (32, 24), camera={"eye": (0, 30, 0), "target": (0, 30, 10)})
    with pytest.raises(ValueError, match="unknown item"):
        marey.plot.render(fox, "Walk", 0.5, (32, 24), show="mesh,bones")
    with pytest.raises(ValueError, match="trail"):
        marey.plot.render(fox, "Walk", 0.5, (32, 24), show=["mesh", "trails=nobody"])
    with pytest.raises(ValueError, match="background"):
        marey.plot.render(fox, "Walk", 0.5, (32, 24), background="red")
    with pytest.raises(ValueError, match="lbs"):
        marey.plot.render(fox, "Walk", 0.5, (32, 24), skin="quat")
    with pytest.raises(KeyError):
        marey.plot.render(fox, "Jump", 0.5, (32, 24))
    scene = marey.load(need(CMU))
    with pytest.raises(ValueError, match="no mesh"):
        marey.plot.render(scene, 0, 0.5, (32, 24), show="mesh")


def test_clip_by_numpy_index_and_default(fox: marey.Scene) -> None:
    a = marey.plot.joint_series(fox, np.int64(1), "b_Hip_01", fps=30)
    b = marey.plot.joint_series(fox, "Walk", "b_Hip_01", fps=30)
    assert np.array_equal(a.panels[0].values, b.panels[0].values)
    first = marey.plot.joint_series(fox, None, "b_Hip_01", fps=30)
    assert first.title.endswith(f"({fox.clips[0].name})")
