"""``marey.save`` keeps what it does not change: a glTF scene written back to glTF keeps the
file's meshes, materials, textures and skins (compared here on the documents, read with the
standard library), whichever form the scene is given in; it never overwrites its source unasked.
"""

from __future__ import annotations

import json
import pathlib
import shutil
import struct

import numpy as np
import pytest

import marey

DATA = pathlib.Path(__file__).resolve().parents[3] / "shared" / "data"
FOX = DATA / "khronos-sample-models" / "via-bevy" / "Fox.glb"

pytestmark = pytest.mark.skipif(not FOX.exists(), reason=f"{FOX} is missing")


def glb_json(path: pathlib.Path) -> dict:
    data = path.read_bytes()
    (length,) = struct.unpack_from("<I", data, 12)
    return json.loads(data[20 : 20 + length])


@pytest.mark.parametrize("form", ["scene", "clip", "tuple"])
def test_glb_keeps_mesh_material_and_skin(tmp_path: pathlib.Path, form: str) -> None:
    scene = marey.load(FOX)
    walk = scene.clips["Walk"]
    what = {"scene": scene, "clip": walk, "tuple": (scene.skeleton, [walk], scene.skins)}[form]
    out = tmp_path / "fox.glb"
    assert marey.save(out, what) == []
    src, got = glb_json(FOX), glb_json(out)
    for key in ("materials", "textures", "samplers", "skins"):
        assert len(got[key]) == len(src[key]), key
    assert got["materials"] == src["materials"]
    assert got["nodes"][1] == src["nodes"][1]  # the fox node: mesh 0, skin 0
    assert set(got["meshes"][0]["primitives"][0]["attributes"]) == {
        "POSITION",
        "TEXCOORD_0",
        "JOINTS_0",
        "WEIGHTS_0",
    }
    back = marey.load(out)
    assert len(back.surfaces) == 1
    assert [c.name for c in back.clips] == ([c.name for c in scene.clips] if form == "scene" else ["Walk"])
    t = np.linspace(0, walk.duration, 7)
    a, _ = scene.surfaces[0].deform(walk, t)
    b, _ = back.surfaces[0].deform(back.clips["Walk"], t)
    np.testing.assert_allclose(b, a, atol=1e-4)


def test_baked_clip_keeps_the_character(tmp_path: pathlib.Path) -> None:
    scene = marey.load(FOX)
    planted = marey.bake_ik(scene.clips["Walk"], ("#18", "#20"), plant=(0.2, 0.4)).clip
    out = tmp_path / "planted.glb"
    marey.save(out, planted)
    back = marey.load(out)
    assert len(back.surfaces) == 1 and len(back.skins) == 1


def test_never_overwrites_the_source_unasked(tmp_path: pathlib.Path) -> None:
    src = tmp_path / "fox.glb"
    shutil.copy(FOX, src)
    scene = marey.load(src)
    before = src.read_bytes()
    with pytest.raises(ValueError, match="refusing to overwrite"):
        marey.save(src, scene)
    assert src.read_bytes() == before
    marey.save(src, scene, overwrite=True)
    assert len(marey.load(src).surfaces) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fox.glb"]
