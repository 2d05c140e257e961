"""Meshes and their deformation: linear blend and dual quaternion skinning, morph targets.

``scene.surfaces`` lists what a renderer draws from a glTF file: one :class:`Surface` per node
and mesh primitive, with its arrays as read (positions, normals, tangents, triangles, every
``JOINTS_n``/``WEIGHTS_n`` set side by side with the weights normalised, morph targets), and
``Surface.deform`` gives its world-space vertices for arrays of clip times or of poses, shaped
``(F, V, 3)``, computed by marey's Rust engine with the GIL released and frames in parallel.

How a surface reaches world space, as glTF 2.0 says: a skinned one (its node has a skin and the
primitive has joint influences) by its skinning matrices ``world[joint] @ inverse_bind``, its
node's own transform ignored; any other by its node's world matrix. Morph targets are applied
first, in the mesh's own space, with the clip's weights for the node (else the mesh's default
weights).

Methods: ``"lbs"`` linear blend skinning; ``"dqs"`` dual quaternion skinning (Kavan et al.), which
keeps the volume that linear blending loses under twists; ``"cor"`` (optimised centres of
rotation) where the engine provides it.

Examples
--------
>>> import numpy as np, marey
>>> scene = marey.load("Fox.glb")                                       # doctest: +SKIP
>>> fox = scene.surfaces[0]                                             # doctest: +SKIP
>>> walk = scene.clips["Walk"]                                          # doctest: +SKIP
>>> positions, normals = fox.deform(walk, np.linspace(0, 1, 30))        # doctest: +SKIP
>>> positions.shape                                                     # doctest: +SKIP
(30, 1728, 3)
"""

from __future__ import annotations

from typing import Any, NamedTuple, Optional

import numpy as np

from . import _marey
from ._scene import Clip, Skeleton, _frozen, _real

__all__ = ["Surface", "MorphTarget", "SKINNING_METHODS"]

#: The names ``Surface.deform`` takes for ``method``.
SKINNING_METHODS = ("lbs", "dqs", "cor")


class MorphTarget(NamedTuple):
    """One morph target: displacements ``(V, 3)`` of positions, normals and tangents (``(0, 3)``
    where the target does not move that attribute), and its name (``""`` if the file has none)."""

    positions: np.ndarray
    normals: np.ndarray
    tangents: np.ndarray
    name: str


class Surface:
    """One drawn mesh primitive of a file: a node's mesh primitive, skinned or rigid.

    Attributes
    ----------
    node : int
        The glTF node that draws it.
    mesh, primitive : int
        The glTF mesh and the primitive's index in it.
    name : str
        The mesh's name.
    skin : int or None
        Index into ``scene.skins``, or None for a surface placed by its node.
    mode : str
        The primitive's glTF mode (``"TRIANGLES"``, ``"TRIANGLE_STRIP"``, ...).
    positions : ndarray, shape (V, 3)
    normals : ndarray, shape (V, 3) or (0, 3)
    tangents : ndarray, shape (V, 4) or (0, 4)
        ``xyz`` and the handedness ``w``.
    triangles : ndarray of int64, shape (T, 3)
        Counter-clockwise vertex indices (strips and fans converted).
    joints : ndarray of int64, shape (V, N)
        Indices into the skin's joints, N = 4 per ``JOINTS_n`` set (N = 0 when not skinned).
    weights : ndarray, shape (V, N)
        The matching weights, normalised to sum 1 per vertex.
    morph_targets : list of MorphTarget
    default_weights : ndarray, shape (K,)
        Morph weights when no clip animates them (the mesh's ``weights``, or zeros).

    All arrays are read-only.
    """

    def __init__(self, core: Any, skeleton: Skeleton) -> None:
        self._core = core
        self._skeleton = skeleton
        v = int(core.num_vertices)
        n = int(core.influences_per_vertex)
        self.node = int(core.node)
        self.mesh = int(core.mesh)
        self.primitive = int(core.primitive)
        self.name = str(core.name)
        self.skin: Optional[int] = core.skin
        self.mode = str(core.mode)
        self.positions = _frozen(core.positions().reshape(v, 3))
        self.normals = _frozen(core.normals().reshape(-1, 3))
        self.tangents = _frozen(core.tangents().reshape(-1, 4))
        self.triangles = _frozen(core.triangles().reshape(-1, 3))
        self.joints = _frozen(core.joints().reshape(v, n))
        self.weights = _frozen(core.weights().reshape(v, n))
        names = list(core.target_names)
        self.morph_targets = [
            MorphTarget(
                _frozen(p.reshape(-1, 3)),
                _frozen(nm.reshape(-1, 3)),
                _frozen(t.reshape(-1, 3)),
                names[k] if k < len(names) else "",
            )
            for k, (p, nm, t) in enumerate(core.targets())
        ]
        self.default_weights = _frozen(core.default_weights())

    @property
    def num_vertices(self) -> int:
        """V, the number of vertices."""
        return int(self.positions.shape[0])

    @property
    def num_targets(self) -> int:
        """K, the number of morph targets."""
        return len(self.morph_targets)

    @property
    def is_skinned(self) -> bool:
        """Whether the surface is skinned (else its node's world matrix places it)."""
        return self.skin is not None

    def __repr__(self) -> str:
        kind = f"skin {self.skin}" if self.is_skinned else "rigid"
        return (
            f"<marey.Surface node {self.node} mesh {self.mesh} {self.name!r} primitive {self.primitive}: "
            f"{self.num_vertices} vertices, {self.triangles.shape[0]} triangles, {kind}, "
            f"{self.num_targets} morph targets>"
        )

    def _clip(self, clip: Any) -> Any:
        if clip is None:
            return None
        if not isinstance(clip, Clip):
            raise TypeError(f"Expected a Clip or None, got {type(clip).__name__}.")
        if clip.skeleton is not self._skeleton and clip.skeleton.num_joints != self._skeleton.num_joints:
            raise ValueError("The clip is for another skeleton.")
        return clip._core

    def morph_weights(self, clip: Optional[Clip] = None, times: Any = 0.0) -> np.ndarray:
        """The morph weights ``T + (K,)`` at ``times`` (seconds, shape T) of ``clip``: its weights
        track for this surface's node, else :attr:`default_weights`.

        Raises
        ------
        ValueError
            A non-finite time where the clip animates the weights.
        """
        t = _real(times, "times")
        out = np.empty((t.size, self.num_targets))
        self._core.morph_weights(self._clip(clip), np.ascontiguousarray(t.reshape(-1)), out)
        return out.reshape(t.shape + (self.num_targets,))

    def deform(
        self,
        source: Any = None,
        times: Any = None,
        *,
        method: str = "lbs",
        morph_weights: Any = None,
        normals: bool = True,
    ) -> tuple[np.ndarray, Optional[np.ndarray]]:
        """World-space positions and normals of the deformed surface.

        Parameters
        ----------
        source : Clip or Pose or tuple or None
            A clip sampled at ``times``; local poses ``(translations, rotations[, scales])`` of
            shapes ``(..., J, 3)``, ``(..., J, 4)``, ``(..., J, 3)`` as
            :meth:`Skeleton.world_matrices` takes them; or None for the rest pose (at ``times``,
            which then only gives the shape, or once).
        times : array_like, optional
            Clip times in seconds, any shape T (the result's leading shape).
        method : {"lbs", "dqs", "cor"}
            Linear blend, dual quaternion or centre-of-rotation skinning (rigid surfaces are the
            same under every method).
        morph_weights : array_like, shape (..., K), optional
            With poses: the morph weights per pose (default :attr:`default_weights`). With a
            clip they come from the clip.
        normals : bool
            Also deform the normals (when the surface has them).

        Returns
        -------
        positions : ndarray, shape T + (V, 3)
        normals : ndarray, shape T + (V, 3), or None
            Unit normals, or None when not asked for or the surface has none.

        Raises
        ------
        ValueError
            An unknown or unavailable method, shapes that do not match, non-finite times.
        TypeError
            A source that is neither a clip, a pose nor None.
        """
        if not isinstance(method, str):
            raise TypeError(f"Expected `method` to be a str, got {type(method).__name__}.")
        v = self.num_vertices
        want_normals = bool(normals) and self.normals.shape[0] == v and v > 0
        if source is None or isinstance(source, Clip):
            if morph_weights is not None:
                raise TypeError("`morph_weights` is only taken with poses; a clip gives its own.")
            if source is not None and times is None:
                raise TypeError("Expected `times` with a Clip.")
            t = _real(0.0 if times is None else times, "times")
            lead = t.shape
            f = t.size
            op = np.empty((f * v, 3))
            on = np.empty((f * v, 3)) if want_normals else None
            self._core.deform_times(
                self._skeleton._core,
                self._clip(source),
                np.ascontiguousarray(t.reshape(-1)),
                method,
                op,
                on,
            )
        else:
            if times is not None:
                raise TypeError("`times` is only taken with a Clip, not with a pose.")
            tr, ro, sc, lead = self._skeleton._local(source)
            f = int(np.prod(lead, dtype=np.int64))
            k = self.num_targets
            w = None
            if morph_weights is not None:
                w = _real(morph_weights, "morph_weights")
                if w.shape != lead + (k,):
                    raise ValueError(f"Expected `morph_weights` to have shape {lead + (k,)}, got {w.shape}.")
                w = np.ascontiguousarray(w.reshape(f, k))
            op = np.empty((f * v, 3))
            on = np.empty((f * v, 3)) if want_normals else None
            self._core.deform_poses(self._skeleton._core, tr, ro, sc, w, method, op, on)
        return (
            op.reshape(lead + (v, 3)),
            None if on is None else on.reshape(lead + (v, 3)),
        )


def surfaces_of(meshes: Any, skeleton: Skeleton) -> list[Surface]:
    """The drawn primitives of a loaded file's ``meshes`` (``_marey.MeshesCore``), over
    ``skeleton`` (the same file's)."""
    return [Surface(c, skeleton) for c in _marey.surfaces_of(meshes)]
