"""The ``marey`` command installed by ``pip install .`` (``[project.scripts]``: the command line
compiled into the wheel), run as a user runs it: from the environment's ``bin`` folder.

Checks its usage, exit statuses (0, 1 for a user error, 2 for an ``ik`` target not reached), an
``.npz`` read back with numpy, and that the command and ``marey.load`` give the same message for
the same bad file. Tests on ../shared/data skip when it is missing.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

import marey

DATA = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data"
FOX = DATA / "khronos-sample-models" / "via-bevy" / "Fox.glb"
CMU = DATA / "bvh" / "cmu-cgspeed" / "01_01.bvh"


def command() -> str:
    """The installed ``marey`` script of this Python's environment."""
    bindir = pathlib.Path(sys.executable).parent
    for name in ("marey", "marey.exe"):
        if (bindir / name).exists():
            return str(bindir / name)
    found = shutil.which("marey")
    if found is None:  # pragma: no cover - depends on the install
        pytest.fail(f"no `marey` command in {bindir}: is the wheel installed?")
    return found


def run(*args: str | os.PathLike[str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run([command(), *map(os.fspath, args)], capture_output=True, text=True, timeout=120)


def need(path: pathlib.Path) -> pathlib.Path:
    if not path.exists():
        pytest.skip(f"test file {path} is missing from ../shared/data")
    return path


def test_no_arguments_print_the_usage() -> None:
    r = run()
    assert r.returncode == 0, r.stderr
    assert "Usage: marey <COMMAND>" in r.stdout
    for c in ("inspect", "sample", "convert", "fk", "skin", "ik"):
        assert f"  {c} " in r.stdout
    assert run("--help").stdout == r.stdout


def test_version_is_the_package_version() -> None:
    r = run("--version")
    assert r.returncode == 0
    assert r.stdout.strip() == f"marey {marey._marey.__version__}"


def test_user_error_exits_1_with_the_message_python_raises(tmp_path: pathlib.Path) -> None:
    for name, content in (("empty.glb", b""), ("notes.gltf", b"hello world")):
        p = tmp_path / name
        p.write_bytes(content)
        r = run("inspect", p)
        assert r.returncode == 1
        assert r.stdout == ""
        with pytest.raises(ValueError) as e:
            marey.load(p)
        assert r.stderr == f"marey: {e.value}\n"
    missing = tmp_path / "nothing.glb"
    r = run("inspect", missing)
    with pytest.raises(FileNotFoundError) as f:
        marey.load(missing)
    assert r.stderr == f"marey: {f.value}\n" == f"marey: {missing}: no such file\n"


def test_fk_npz_carries_its_joints(tmp_path: pathlib.Path) -> None:
    fox = need(FOX)
    out = tmp_path / "walk.npz"
    r = run("fk", fox, "--clip", "Walk", "--fps", "10", "--out", out)
    assert r.returncode == 0, r.stderr
    assert r.stdout == ""
    assert r.stderr == f"marey: wrote {out}: 26 joints, 9 frames, 0.7083333134651184 s\n"
    with np.load(out) as z:
        assert sorted(z.files) == ["names", "parents", "positions", "times"]
        positions, names, parents, times = z["positions"], z["names"], z["parents"], z["times"]
    assert positions.shape == (9, 26, 3) and positions.dtype == np.float64
    assert names.dtype.kind == "U" and names[20] == "b_LeftFoot01_017"
    assert parents.dtype == np.int64 and parents[0] == -1
    np.testing.assert_array_equal(times[:8], np.arange(8) / 10)
    assert times[-1] == pytest.approx(0.70833333, abs=1e-7)
    # The same positions as the .npy output, whose sidecar names the same joints.
    npy = tmp_path / "walk.npy"
    assert run("fk", fox, "--clip", "Walk", "--fps", "10", "--out", npy).returncode == 0
    np.testing.assert_array_equal(np.load(npy), positions)


def test_ik_not_reached_exits_2() -> None:
    cmu = need(CMU)
    r = run("ik", cmu, "--chain", "LeftArm", "LeftHand", "--target", "0", "1000", "0", "--format", "json")
    assert r.returncode == 2
    assert '"reached": false' in r.stdout
    assert r.stderr.startswith(f"marey: {cmu}: target not reached: ")
    assert r.stderr.endswith("(exit status 2)\n")
