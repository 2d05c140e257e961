"""Animation files, skeletons, clips and forward kinematics.

``marey.load(path)`` reads a glTF 2.0 (``.gltf``, ``.glb``) or BVH (``.bvh``) file into a
:class:`Scene`: one :class:`Skeleton` over every node of the file (glTF: joints or not; BVH: every
joint, End Sites included, named after their parent with ``"_end"``), its :class:`Clip` objects
by name and by index, its :class:`Skin` objects, and the warnings found (what was accepted but
repaired, e.g. non-unit keyframe quaternions, which are normalised). ``marey.save(path, scene)``
writes glTF or BVH, chosen by the extension.

Conventions: joints are in the file's order everywhere: joint ``j`` is glTF node ``j`` (BVH: the
``j``-th joint of the file, End Sites included, in the order the file lists them), the number the
command line's ``#N`` takes; ``names``, ``parents``, every array's joint axis and every integer
joint index use it (the engine's depth-first order stays inside). A local pose is three
arrays, ``translations (..., J, 3)``, ``rotations (..., J, 4)`` as unit quaternions ``(x, y, z,
w)`` (scipy's order) and ``scales (..., J, 3)``; a joint's local matrix is ``T @ R @ S`` (glTF's
node TRS). World (model-space) matrices are ``(..., J, 4, 4)`` for column vectors (translation in
the last column): ``world[j] = world[parent[j]] @ local[j]``, with ``root`` (identity by default)
above every root joint. Times are seconds; clips clamp outside their keys. BVH position channels
replace the OFFSET on their axis by default (``position_mode="add"`` for three.js's reading).

Sampling and forward kinematics run in marey's Rust engine with the GIL released, in parallel
over frames.

Examples
--------
>>> import numpy as np, marey
>>> scene = marey.load("Fox.glb")                       # doctest: +SKIP
>>> walk = scene.clips["Walk"]                          # doctest: +SKIP
>>> pose = walk.sample(np.linspace(0, walk.duration, 30))  # doctest: +SKIP
>>> pose.rotations.shape                                # doctest: +SKIP
(30, 26, 4)
>>> scene.skeleton.world_positions(walk, [0.5])[0, scene.skeleton.find("b_Head_05")]  # doctest: +SKIP
array([-0.24434..., 53.12471..., 39.43320...])
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from typing import Any, NamedTuple, Optional, Union, overload

import numpy as np

from . import _marey

__all__ = ["load", "save", "Scene", "Skeleton", "Clip", "Skin", "Pose", "Track", "ClipList"]

PathLike = Union[str, "os.PathLike[str]"]
_CHANNELS = ("translation", "rotation", "scale")


class Pose(NamedTuple):
    """A local pose: ``translations (..., J, 3)``, ``rotations (..., J, 4)`` ``(x, y, z, w)``,
    ``scales (..., J, 3)``; the leading shape is the shape of the times sampled (none for one
    pose)."""

    translations: np.ndarray
    rotations: np.ndarray
    scales: np.ndarray


class Track(NamedTuple):
    """One animated channel of one joint, as stored after import.

    ``interpolation`` is ``"STEP"``, ``"LINEAR"`` or ``"CUBICSPLINE"``; ``times (K,)`` seconds;
    ``values (K, D)`` (D = 3, or 4 for rotations, unit quaternions ``(x, y, z, w)``), or
    ``(K, 3, D)`` for CUBICSPLINE (in-tangent, value, out-tangent per key, as glTF stores them).
    """

    interpolation: str
    times: np.ndarray
    values: np.ndarray


def _real(a: Any, what: str) -> np.ndarray:
    arr = np.asarray(a)
    if arr.dtype == object or not (
        np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer) or arr.dtype == bool
    ):
        raise TypeError(f"Expected `{what}` to be an array of real numbers, got dtype {arr.dtype}.")
    # astype keeps 0-d arrays 0-d (np.ascontiguousarray would make them 1-d).
    return arr.astype(np.float64, order="C", copy=False)


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _out(out: Any, shape: tuple[int, ...], what: str) -> np.ndarray:
    """A fresh float64 array of ``shape`` (32-byte aligned), or the caller's ``out`` once checked: an ndarray of
    exactly that shape, float64, C-contiguous and writeable (it is written in place)."""
    if out is None:
        # 32-byte aligned, so that large batches can be stored past the caches (numpy's large
        # arrays start 16 bytes into a page).
        n = int(np.prod(shape, dtype=np.int64))
        buf = np.empty(n + 4)
        start = (-buf.ctypes.data // 8) % 4
        return buf[start : start + n].reshape(shape)
    if not isinstance(out, np.ndarray):
        raise TypeError(f"Expected `{what}` to be a numpy array, got {type(out).__name__}.")
    if out.shape != shape or out.dtype != np.float64:
        raise ValueError(f"Expected `{what}` to be a float64 array of shape {shape}, got {out.dtype} {out.shape}.")
    if not out.flags.c_contiguous or not out.flags.writeable:
        raise ValueError(f"Expected `{what}` to be C-contiguous and writeable.")
    return out


def _index(i: Any, n: int, what: str) -> int:
    if isinstance(i, (bool, np.bool_)) or not isinstance(i, (int, np.integer)):
        raise TypeError(f"Expected `{what}` to be an int or a str, got {type(i).__name__}.")
    k = int(i)
    if not -n <= k < n:
        raise IndexError(f"{what} index {k} out of range for {n} {what}s")
    return k % n if n else k


def _roots(root: Any, lead: tuple[int, ...]) -> np.ndarray:
    """The root transform(s) as C-contiguous (R, 16) rows, R = 1 or prod(lead)."""
    if root is None:
        return np.eye(4).reshape(1, 16)
    r = _real(root, "root")
    if r.shape == (4, 4):
        return r.reshape(1, 16)
    if r.shape == lead + (4, 4):
        return np.ascontiguousarray(r.reshape(-1, 16))
    want = "(4, 4)" if not lead else f"(4, 4) or {lead + (4, 4)}"
    raise ValueError(f"Expected `root` to have shape {want}, got {r.shape}.")


def _times(times: Any) -> np.ndarray:
    t = _real(times, "times")
    return t


class Skeleton:
    """A skeleton: joint names, parents (-1 for roots) and rest pose, in the file's order.

    Not constructed directly: ``marey.load(path).skeleton``.

    Attributes
    ----------
    names : list of str
        Joint names (glTF node names, may be empty or repeated; BVH joint names); ``names[j]``
        is node ``j``'s.
    parents : ndarray of int64, shape (J,)
        The parent of each joint, ``-1`` for roots (a parent may come after its child in the
        file).
    rest_pose : Pose
        The rest (bind-time node) pose, shapes (J, 3), (J, 4), (J, 3).
    """

    def __init__(self, core: Any) -> None:
        if not isinstance(core, _marey.SkeletonCore):
            raise TypeError("Skeleton objects come from marey.load(); they are not built directly.")
        self._core = core
        self._names: list[str] = list(core.names)
        self._parents = _frozen(core.parents)
        t, r, s = core.rest_pose()
        j = core.num_joints
        self._rest = Pose(_frozen(t.reshape(j, 3)), _frozen(r.reshape(j, 4)), _frozen(s.reshape(j, 3)))

    @property
    def num_joints(self) -> int:
        """The number of joints J."""
        return int(self._core.num_joints)

    def __len__(self) -> int:
        return self.num_joints

    @property
    def names(self) -> list[str]:
        return list(self._names)

    @property
    def parents(self) -> np.ndarray:
        return self._parents

    @property
    def rest_pose(self) -> Pose:
        return self._rest

    @property
    def roots(self) -> list[int]:
        """The root joints, ascending."""
        return [int(j) for j in np.flatnonzero(self._parents < 0)]

    def children(self, joint: Union[int, str]) -> list[int]:
        """The children of a joint (given by index, name or ``"#N"``), ascending."""
        j = self.find(joint)
        return [int(c) for c in np.flatnonzero(self._parents == j)]

    def find(self, joint: Union[int, str]) -> int:
        """The index of a joint given by name, by ``"#N"`` (the same as ``N``), or by index
        (returned as is; negative ones count from the end).

        A name that several nodes share (a glTF file may give a joint and the mesh node it moves
        the same name) is the skin joint among them when exactly one is, the rule of the
        command line.

        Raises
        ------
        KeyError
            No joint has this name.
        ValueError
            Several joints have this name and not exactly one of them is a skin joint (the
            message lists them as ``#N``).
        IndexError
            ``#N`` or an int out of range.
        """
        if isinstance(joint, str):
            return int(self._core.find(joint))
        return _index(joint, self.num_joints, "joint")

    def __repr__(self) -> str:
        return f"<marey.Skeleton with {self.num_joints} joints, roots {[self._names[r] for r in self.roots]}>"

    # --- forward kinematics -------------------------------------------------------------------

    def _local(self, pose: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[int, ...]]:
        t: Any
        r: Any
        s: Any
        if isinstance(pose, Pose):
            t, r, s = pose
        elif isinstance(pose, (tuple, list)) and len(pose) in (2, 3):
            t, r = pose[0], pose[1]
            s = pose[2] if len(pose) == 3 else None
        else:
            raise TypeError(
                "Expected a Clip (with times) or a local pose (translations, rotations[, scales]), "
                f"got {type(pose).__name__}."
            )
        j = self.num_joints
        t = _real(t, "translations")
        r = _real(r, "rotations")
        if t.ndim < 2 or t.shape[-2:] != (j, 3):
            raise ValueError(f"Expected `translations` to have shape (..., {j}, 3), got {t.shape}.")
        lead = t.shape[:-2]
        if r.shape != lead + (j, 4):
            raise ValueError(f"Expected `rotations` to have shape {lead + (j, 4)}, got {r.shape}.")
        if s is None:
            s = np.ones(lead + (j, 3))
        else:
            s = _real(s, "scales")
            if s.shape != lead + (j, 3):
                raise ValueError(f"Expected `scales` to have shape {lead + (j, 3)}, got {s.shape}.")
        return t.reshape(-1, 3), r.reshape(-1, 4), s.reshape(-1, 3), lead

    def _world(
        self, source: Any, times: Any, root: Any, out_m: Any, out_p: Any, matrices: bool, positions: bool
    ) -> tuple[Any, Any]:
        j = self.num_joints
        if isinstance(source, Clip):
            if times is None:
                raise TypeError("Expected `times` with a Clip.")
            t = _times(times)
            lead = t.shape
        else:
            if times is not None:
                raise TypeError("`times` is only taken with a Clip, not with a pose.")
            tr, ro, sc, lead = self._local(source)
        roots = _roots(root, lead)
        m = _out(out_m, lead + (j, 4, 4), "out") if matrices else None
        p = _out(out_p, lead + (j, 3), "out") if positions else None
        om = None if m is None else m.reshape(-1, 16)
        op = None if p is None else p.reshape(-1, 3)
        if isinstance(source, Clip):
            source._core.world(self._core, t.reshape(-1), roots, om, op)
        else:
            self._core.world(tr, ro, sc, roots, om, op)
        return m, p

    def world_matrices(self, source: Any, times: Any = None, *, root: Any = None, out: Any = None) -> np.ndarray:
        """World matrices ``(..., J, 4, 4)``.

        Parameters
        ----------
        source : Clip or Pose or tuple
            A clip (sampled at ``times``) or local poses ``(translations, rotations[, scales])``
            of shapes ``(..., J, 3)``, ``(..., J, 4)``, ``(..., J, 3)`` (scales default to 1;
            rotations are used as given and should be unit).
        times : array_like, optional
            Clip times in seconds, any shape (the result's leading shape); only with a clip.
        root : array_like, shape (4, 4) or (..., 4, 4), optional
            A transform placed above every root joint: one for all frames, or one per frame.
        out : ndarray, shape (..., J, 4, 4), optional
            Where to write the result (float64, C-contiguous), and the array returned: reusing
            one over many calls saves allocating, and the kernel's page faults on fresh memory.
        """
        return self._world(source, times, root, out, None, True, False)[0]

    def world_positions(self, source: Any, times: Any = None, *, root: Any = None, out: Any = None) -> np.ndarray:
        """World positions ``(..., J, 3)`` (the translation column of :meth:`world_matrices`);
        ``out`` as there, of shape ``(..., J, 3)``."""
        return self._world(source, times, root, None, out, False, True)[1]

    def world(self, source: Any, times: Any = None, *, root: Any = None) -> tuple[np.ndarray, np.ndarray]:
        """``(world_matrices, world_positions)`` in one pass."""
        m, p = self._world(source, times, root, None, None, True, True)
        return m, p


class Clip:
    """An animation clip for one skeleton: a track per joint and channel (translation, rotation,
    scale), sampled with glTF 2.0's rules (STEP, LINEAR with shortest-path slerp, CUBICSPLINE);
    joints and channels without a track keep the skeleton's rest values.

    Not constructed directly: ``scene.clips[name_or_index]``.

    Attributes
    ----------
    name : str
    duration : float
        The last key time of all tracks, seconds (the clip runs over ``[0, duration]``).
    start : float
        The first key time of all tracks.
    skeleton : Skeleton
        The skeleton the clip animates.
    """

    def __init__(self, core: Any, skeleton: Skeleton) -> None:
        if not isinstance(core, _marey.ClipCore):
            raise TypeError("Clip objects come from marey.load(); they are not built directly.")
        self._core = core
        self._skeleton = skeleton

    @property
    def name(self) -> str:
        return str(self._core.name)

    @property
    def duration(self) -> float:
        return float(self._core.duration)

    @property
    def start(self) -> float:
        return float(self._core.start)

    @property
    def skeleton(self) -> Skeleton:
        return self._skeleton

    @property
    def num_morph_tracks(self) -> int:
        """The number of morph-target weight tracks (kept for saving; not sampled here)."""
        return int(self._core.num_morph_tracks)

    def __repr__(self) -> str:
        return f"<marey.Clip {self.name!r}, {self.duration:.4g} s>"

    def animated_joints(self, channel: str = "rotation") -> list[int]:
        """The joints with a track on ``channel`` (``"translation"``, ``"rotation"``,
        ``"scale"``), ascending."""
        return [int(j) for j in self._core.animated(self._skeleton._core, channel)]

    def track(self, joint: Union[int, str], channel: str) -> Optional[Track]:
        """The track of a joint (index, name or ``"#N"``) on ``channel``, or None."""
        j = self._skeleton.find(joint)
        got = self._core.track(self._skeleton._core, j, channel)
        if got is None:
            return None
        interp, times, values = got
        d = 4 if channel == "rotation" else 3
        k = times.shape[0]
        v = values.reshape((k, 3, d) if interp == "CUBICSPLINE" else (k, d))
        return Track(interp, _frozen(times), _frozen(v))

    def sample(self, times: Any) -> Pose:
        """The local poses at ``times`` (seconds, any shape T): a :class:`Pose` of arrays
        ``T + (J, 3)``, ``T + (J, 4)``, ``T + (J, 3)``.

        Raises
        ------
        ValueError
            A non-finite time (naming its index and value).
        """
        t = _times(times)
        j = self._skeleton.num_joints
        n = t.size * j
        ot, orr, os_ = np.empty((n, 3)), np.empty((n, 4)), np.empty((n, 3))
        self._core.sample(self._skeleton._core, t.reshape(-1), ot, orr, os_)
        lead = t.shape
        return Pose(ot.reshape(lead + (j, 3)), orr.reshape(lead + (j, 4)), os_.reshape(lead + (j, 3)))

    def world_matrices(self, times: Any, *, root: Any = None, out: Any = None) -> np.ndarray:
        """``self.skeleton.world_matrices(self, times, root=root, out=out)``."""
        return self._skeleton.world_matrices(self, times, root=root, out=out)

    def world_positions(self, times: Any, *, root: Any = None, out: Any = None) -> np.ndarray:
        """``self.skeleton.world_positions(self, times, root=root, out=out)``."""
        return self._skeleton.world_positions(self, times, root=root, out=out)


class Skin:
    """A skin: the joints a mesh is bound to and their inverse bind matrices.

    Attributes
    ----------
    name : str
    joints : ndarray of int64, shape (K,)
        The joint (node index) of each skin joint, in the order a mesh's ``JOINTS_0`` refers to.
    inverse_bind_matrices : ndarray, shape (K, 4, 4)
    bind_pose : ndarray, shape (K, 4, 4)
        Each skin joint's world matrix at bind time (inverse of its inverse bind matrix).
    """

    def __init__(self, core: Any, skeleton: Skeleton) -> None:
        if not isinstance(core, _marey.SkinCore):
            raise TypeError("Skin objects come from marey.load(); they are not built directly.")
        self._core = core
        self._skeleton = skeleton
        self._joints = _frozen(core.joints)
        k = self._joints.shape[0]
        self._ibm = _frozen(core.inverse_bind_matrices().reshape(k, 4, 4))

    @property
    def name(self) -> str:
        return str(self._core.name)

    @property
    def joints(self) -> np.ndarray:
        return self._joints

    @property
    def inverse_bind_matrices(self) -> np.ndarray:
        return self._ibm

    @property
    def bind_pose(self) -> np.ndarray:
        return self._core.bind_pose().reshape(-1, 4, 4)

    def __repr__(self) -> str:
        return f"<marey.Skin {self.name!r}, {self._joints.shape[0]} joints>"

    def skinning_matrices(self, world: Any) -> np.ndarray:
        """``world[..., joints[k]] @ inverse_bind_matrices[k]`` for world matrices ``(..., J, 4,
        4)`` of all joints (as :meth:`Skeleton.world_matrices` gives them): ``(..., K, 4, 4)``."""
        j = self._skeleton.num_joints
        w = _real(world, "world")
        if w.ndim < 3 or w.shape[-3:] != (j, 4, 4):
            raise ValueError(f"Expected `world` to have shape (..., {j}, 4, 4), got {w.shape}.")
        lead = w.shape[:-3]
        k = self._joints.shape[0]
        out = np.empty((int(np.prod(lead, dtype=np.int64)) * k, 16))
        self._core.skinning_matrices(self._skeleton._core, np.ascontiguousarray(w.reshape(-1, 16)), out)
        return out.reshape(lead + (k, 4, 4))


class ClipList(Sequence[Clip]):
    """The clips of a scene, in file order, indexed by position (int) or by name (str: the first
    clip with that name)."""

    def __init__(self, clips: list[Clip]) -> None:
        self._clips = list(clips)

    @overload
    def __getitem__(self, key: Union[int, str]) -> Clip: ...
    @overload
    def __getitem__(self, key: slice) -> list[Clip]: ...
    def __getitem__(self, key: Any) -> Any:
        if isinstance(key, slice):
            return self._clips[key]
        if isinstance(key, str):
            for c in self._clips:
                if c.name == key:
                    return c
            raise KeyError(f"no clip named {key!r}; the clips are {self.names}")
        return self._clips[_index(key, len(self._clips), "clip")]

    def __len__(self) -> int:
        return len(self._clips)

    def __iter__(self) -> Iterator[Clip]:
        return iter(self._clips)

    def __contains__(self, key: object) -> bool:
        if isinstance(key, str):
            return any(c.name == key for c in self._clips)
        return any(c is key for c in self._clips)

    def index(self, key: Any, start: int = 0, stop: Optional[int] = None) -> int:
        """The position of a clip given by name or as a Clip."""
        items = self._clips[start:stop]
        for i, c in enumerate(items):
            if c is key or (isinstance(key, str) and c.name == key):
                return i + start
        raise KeyError(f"no clip {key!r}") if isinstance(key, str) else ValueError(f"{key!r} is not in the list")

    @property
    def names(self) -> list[str]:
        return [c.name for c in self._clips]

    def __repr__(self) -> str:
        return f"ClipList({self.names})"


class Scene:
    """What a file holds: a skeleton over all its nodes, clips, skins, and warnings.

    Attributes
    ----------
    skeleton : Skeleton
    clips : ClipList
        ``scene.clips[0]``, ``scene.clips["Walk"]``.
    skins : list of Skin
    warnings : list of str
        Everything accepted but repaired or ignored, each naming the file and the place.
    source : str
        ``"gltf"`` or ``"bvh"``.
    frame_time : float or None
        Seconds per frame of a BVH file (None for glTF).
    meshes : list of str
        The names of the file's meshes (glTF).
    path : str
        The file read.
    """

    def __init__(
        self,
        skeleton: Skeleton,
        clips: Sequence[Clip] = (),
        skins: Sequence[Skin] = (),
        warnings: Sequence[str] = (),
        source: str = "gltf",
        frame_time: Optional[float] = None,
        meshes: Sequence[str] = (),
        path: str = "",
    ) -> None:
        self.skeleton = skeleton
        self.clips = ClipList(list(clips))
        self.skins = list(skins)
        self.warnings = list(warnings)
        self.source = source
        self.frame_time = frame_time
        self.meshes = list(meshes)
        self.path = path

    @property
    def surfaces(self) -> list[Any]:
        """The file's drawn mesh primitives, :class:`marey.Surface` (glTF; built on first use from
        the meshes read by :func:`load`, empty for BVH or a scene built in memory)."""
        cached = self.__dict__.get("_surfaces")
        if cached is None:
            from ._skin import surfaces_of

            meshes = self.__dict__.get("_meshes_core")
            cached = surfaces_of(meshes, self.skeleton) if meshes is not None else []
            self.__dict__["_surfaces"] = cached
        return cached

    def clip(self, key: Union[int, str]) -> Clip:
        """``self.clips[key]``; a str that names no clip but is a number (``"2"``) is an index."""
        if isinstance(key, str) and key not in self.clips and key.isdigit():
            return self.clips[int(key)]
        return self.clips[key]

    def __repr__(self) -> str:
        return (
            f"<marey.Scene {os.path.basename(self.path)!r}: {self.skeleton.num_joints} joints, "
            f"clips {self.clips.names}, {len(self.skins)} skins, {len(self.warnings)} warnings>"
        )


def load(path: PathLike, *, position_mode: str = "replace") -> Scene:
    """Reads a ``.bvh``, ``.gltf`` or ``.glb`` file (BVH by extension, glTF by content).

    Parameters
    ----------
    path : str or os.PathLike
    position_mode : {"replace", "add"}
        BVH only: a position channel replaces the OFFSET on its axis (the default, as
        bvh-toolbox and bvhio read files) or adds to it (three.js's BVHLoader).

    Raises
    ------
    OSError
        The file cannot be read (``FileNotFoundError``, ``PermissionError``).
    ValueError
        The file is malformed; the message names the file, the line (BVH) or JSON pointer
        (glTF), what was found and what was expected.
    """
    skel, clips, skins, warnings, source, frame_time, meshes, meshes_core = _marey.load_file(
        os.fspath(path), position_mode
    )
    skeleton = Skeleton(skel)
    scene = Scene(
        skeleton,
        [Clip(c, skeleton) for c in clips],
        [Skin(s, skeleton) for s in skins],
        list(warnings),
        str(source),
        frame_time,
        list(meshes),
        os.fspath(path),
    )
    # What `surfaces` builds from: the meshes as read now, not the file again.
    scene.__dict__["_meshes_core"] = meshes_core
    return scene


def save(
    path: PathLike,
    scene: Any,
    *,
    clip: Union[int, str] = 0,
    frame_time: Optional[float] = None,
    fps: Optional[float] = None,
    rotation_order: Optional[str] = None,
    positions: str = "animated",
    embed: bool = False,
    overwrite: bool = False,
) -> list[str]:
    """Writes a scene (or parts of one) to ``path``: glTF 2.0 (``.gltf`` with a ``.bin`` beside
    it, or ``embed=True`` for a data URI; ``.glb``) or BVH (``.bvh``), chosen by the extension.
    Every file is written atomically. Returns the warnings (what the format could not hold, e.g.
    meshes and scale in BVH).

    A skeleton loaded from glTF remembers its file: glTF output is that document with the
    animations replaced by ``clips``, so its meshes, materials, textures, skins, cameras and
    extras are kept (a :class:`Clip` saved alone keeps the file's skins too). Writing over that
    file needs ``overwrite=True``.

    Parameters
    ----------
    scene : Scene, Skeleton, Clip or tuple
        A :class:`Scene`; a :class:`Skeleton` (no clips); a :class:`Clip` (with its skeleton); or
        ``(skeleton, clips)`` / ``(skeleton, clips, skins)``.
    clip : int or str
        The clip written to BVH (which holds one).
    frame_time, fps : float, optional
        Resample the clips every ``frame_time`` seconds (or at ``fps`` frames per second). BVH
        default: the source BVH's frame time, or the clip's own key spacing; glTF default: the
        clips' own keys.
    rotation_order : str, optional
        BVH rotation channels, an intrinsic sequence such as ``"ZXY"`` (the default).
    positions : {"animated", "roots", "all"}
        Which BVH joints get position channels.
    overwrite : bool
        Allow ``path`` to be the file the skeleton was read from (refused by default).

    Raises
    ------
    ValueError
        An unknown extension, a bad option, or parts that do not belong together.
    KeyError, IndexError
        ``clip`` names no clip / is out of range.
    OSError
        The file cannot be written.
    """
    source_frame_time: Optional[float] = None
    skins: Sequence[Skin] = ()
    if isinstance(scene, Scene):
        skeleton, clips, skins = scene.skeleton, list(scene.clips), scene.skins
        source_frame_time = scene.frame_time if scene.source == "bvh" else None
    elif isinstance(scene, Skeleton):
        skeleton, clips = scene, []
    elif isinstance(scene, Clip):
        skeleton, clips = scene.skeleton, [scene]
    elif isinstance(scene, (tuple, list)) and len(scene) in (2, 3) and isinstance(scene[0], Skeleton):
        skeleton = scene[0]
        clips = [scene[1]] if isinstance(scene[1], Clip) else list(scene[1])
        skins = list(scene[2]) if len(scene) == 3 else ()
    else:
        raise TypeError(
            f"Expected a Scene, Skeleton, Clip or (skeleton, clips[, skins]), got {type(scene).__name__}."
        )
    for c in clips:
        if not isinstance(c, Clip):
            raise TypeError(f"Expected clips to be marey.Clip objects, got {type(c).__name__}.")
    for s in skins:
        if not isinstance(s, Skin):
            raise TypeError(f"Expected skins to be marey.Skin objects, got {type(s).__name__}.")
    if fps is not None:
        if frame_time is not None:
            raise ValueError("Give `frame_time` or `fps`, not both.")
        if not (isinstance(fps, (int, float, np.number)) and np.isfinite(fps) and fps > 0):
            raise ValueError(f"Expected `fps` to be a positive number, got {fps!r}.")
        frame_time = 1.0 / float(fps)
    if frame_time is not None and not (np.isfinite(frame_time) and frame_time > 0):
        raise ValueError(f"Expected `frame_time` to be a positive number, got {frame_time!r}.")
    listed = ClipList(clips)
    ci = 0
    if clips:
        ci = listed.index(listed[clip]) if isinstance(clip, str) else _index(clip, len(clips), "clip")
    elif isinstance(clip, str) or clip not in (0, -1):
        raise IndexError(f"clip {clip!r} requested, but there are no clips")
    return list(
        _marey.save_file(
            os.fspath(path),
            skeleton._core,
            [c._core for c in clips],
            [s._core for s in skins],
            ci,
            None if frame_time is None else float(frame_time),
            source_frame_time,
            rotation_order,
            positions,
            bool(embed),
            bool(overwrite),
        )
    )
