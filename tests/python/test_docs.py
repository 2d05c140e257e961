"""Every example a reader copies runs as written: the Python and ``marey`` command snippets of
README.md, and the docstring examples that need Fox.glb (marked ``+SKIP`` for plain doctest runs,
which have no Fox.glb at hand), run here in a folder that has Fox.glb and 01_01.bvh from
../shared/data (skipped when it is missing).
"""

from __future__ import annotations

import doctest
import pathlib
import re
import shlex
import subprocess
import sys

import pytest

import marey._scene
import marey._skin
import marey.plot

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data"
FILES = {
    "Fox.glb": DATA / "khronos-sample-models" / "via-bevy" / "Fox.glb",
    "01_01.bvh": DATA / "bvh" / "cmu-cgspeed" / "01_01.bvh",
}


@pytest.fixture()
def folder(tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch) -> pathlib.Path:
    """A working folder holding the README's files, made the current one."""
    for name, src in FILES.items():
        if not src.exists():
            pytest.skip(f"test file {src} is missing from ../shared/data")
        (tmp_path / name).symlink_to(src)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def blocks(language: str) -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_readme_python_snippets_run(folder: pathlib.Path) -> None:
    # One reader's session: the snippets in order, in one namespace (the first imports numpy and
    # marey for the rest).
    namespace: dict[str, object] = {}
    for i, code in enumerate(blocks("python")):
        try:
            exec(compile(code, f"README.md python block {i}", "exec"), namespace)
        except Exception as e:  # pragma: no cover - the message is the point
            pytest.fail(f"README python block {i} fails: {type(e).__name__}: {e}\n{code}")


def test_readme_marey_commands_run(folder: pathlib.Path) -> None:
    bindir = pathlib.Path(sys.executable).parent
    exe = str(bindir / "marey")
    # A command continued with a trailing backslash is one command, as a shell reads it.
    joined = [block.replace("\\\n", " ") for block in blocks("sh")]
    lines = [line for block in joined for line in block.splitlines() if line.startswith("marey ")]
    assert len(lines) >= 10
    for line in lines:
        args = shlex.split(line, comments=True)
        r = subprocess.run([exe, *args[1:]], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, f"{line}: status {r.returncode}: {r.stderr}"


def test_docstring_examples_on_fox(folder: pathlib.Path) -> None:
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    ran = 0
    for module in (marey._scene, marey._skin, marey.plot):
        for test in finder.find(module):
            if not any("Fox.glb" in ex.source for ex in test.examples):
                continue
            for ex in test.examples:
                ex.options.pop(doctest.SKIP, None)
            result = runner.run(test, out=lambda s: None)
            assert result.failed == 0, f"{test.name}: see `python -m doctest` on it"
            ran += result.attempted
    assert ran >= 10
