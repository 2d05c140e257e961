"""Inverse kinematics: joint rotations that bring a chain's effector to a target.

``marey.solve_ik(skeleton, (root, tip), target)`` solves one chain of a :class:`Skeleton` (from
``marey.load``, or built with :func:`skeleton_from_parents`) for one target or for arrays of
them: many frames or many characters at once, batched over the leading dimensions, in parallel,
with the GIL released. The chain runs from ``root`` down to ``tip`` (joint names, ``"#N"`` or
joint indices, in the file's node order as everywhere in marey); the effector is the tip
joint's origin (plus ``offset`` in its frame). Solvers: ``"two-bone"`` (analytic, chains of 3 joints, as ozz-animation's
``IKTwoBoneJob``), ``"aim"`` (look-at, one joint, as ozz's ``IKAimJob``), ``"ccd"``, ``"fabrik"``, ``"jacobian-transpose"``, ``"jacobian-pinv"``,
``"jacobian-dls"`` (the default) and ``"jacobian-sdls"``. Joint limits (:class:`Hinge`,
:class:`SwingTwist`, :class:`EulerLimit`) are honoured by every solver: no returned rotation lies
outside them. Targets are in the skeleton's model space (under ``root``, identity by default).

:func:`bake_ik` applies a solver on every frame of a clip (a moving target, a planted foot) and
returns a new :class:`Clip` that ``marey.save`` writes.

Examples
--------
>>> import numpy as np, marey
>>> sk = marey.skeleton_from_parents([-1, 0, 1, 2], [[0, 0, 0], [0, 1, 0], [0, 1, 0], [0, 1, 0]])
>>> res = marey.solve_ik(sk, (0, 3), [1.5, 1.5, 0.0], limits=marey.Hinge([0, 0, 1], -2, 2))
>>> bool(res.reached), res.rotations.shape
(True, (4, 4))
>>> marey.solve_ik(sk, (0, 3), np.zeros((10, 2, 3)) + [1, 2, 0]).error.shape
(10, 2)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple, Optional, Union

import numpy as np

from . import _marey
from ._scene import Clip, Pose, Skeleton, _real

__all__ = [
    "solve_ik",
    "bake_ik",
    "BakeResult",
    "skeleton_from_parents",
    "IKResult",
    "Hinge",
    "SwingTwist",
    "EulerLimit",
    "IK_SOLVERS",
]

IK_SOLVERS = (
    "two-bone",
    "aim",
    "ccd",
    "fabrik",
    "jacobian-transpose",
    "jacobian-pinv",
    "jacobian-dls",
    "jacobian-sdls",
)

Joint = Union[int, str]


class Hinge(NamedTuple):
    """One degree of freedom: a rotation about ``axis`` (in the joint's own frame at its reference
    rotation, normalised) by an angle in ``[min, max]`` radians (within ``[-pi, pi]``)."""

    axis: Any
    min: float = -math.pi
    max: float = math.pi


class SwingTwist(NamedTuple):
    """A swing-twist cone: the bone (``axis``) may swing by at most ``swing`` radians from its
    reference direction and twist about itself by an angle in ``[twist_min, twist_max]``."""

    axis: Any
    swing: float
    twist_min: float = -math.pi
    twist_max: float = math.pi


class EulerLimit(NamedTuple):
    """Ranges ``[min[i], max[i]]`` on the three Euler angles of the joint's deviation from its
    reference rotation in ``sequence`` (scipy's notation: ``"XYZ"`` intrinsic, ``"xyz"``
    extrinsic), as ``Rotation.as_euler`` returns them."""

    sequence: str
    min: Any
    max: Any


Limit = Union[None, Hinge, SwingTwist, EulerLimit]


class IKResult(NamedTuple):
    """What :func:`solve_ik` found, for a batch of leading shape ``L`` (``()`` for one target).

    Attributes
    ----------
    rotations : ndarray, shape L + (n, 4)
        The new local rotation of every chain joint, root first, unit quaternions ``(x, y, z,
        w)``.
    reached : ndarray of bool, shape L
        Whether the returned pose is within the tolerances of the target.
    error : ndarray, shape L
        Distance from the effector to the target position (0 without one), model units.
    rotation_error : ndarray, shape L
        Angle from the tip's rotation to the target rotation (0 without one), radians.
    iterations : ndarray of int64, shape L
        Iterations used (summed over restarts; 1 for the analytic two-bone solver).
    joints : list of int
        The chain's joints (indices), root first.
    pose : Pose
        The whole local pose, shapes L + (J, 3), L + (J, 4), L + (J, 3), with the chain's
        rotations replaced: ``skeleton.world_positions(result.pose)`` puts the effector on the
        target.
    """

    rotations: np.ndarray
    reached: np.ndarray
    error: np.ndarray
    rotation_error: np.ndarray
    iterations: np.ndarray
    joints: list[int]
    pose: Pose


def _vec(v: Any, n: int, what: str) -> list[float]:
    a = _real(v, what)
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise ValueError(f"Expected `{what}` to be {n} finite numbers, got {np.asarray(v).tolist()!r}.")
    return [float(x) for x in a]


def _number(x: Any, what: str, *, low: Optional[float] = None, high: Optional[float] = None) -> float:
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise TypeError(f"Expected `{what}` to be a number, got {type(x).__name__}.")
    v = float(x)
    if not math.isfinite(v) or (low is not None and v < low) or (high is not None and v > high):
        rng = "" if low is None and high is None else f" in [{low}, {high}]" if high is not None else f" >= {low}"
        raise ValueError(f"Expected `{what}` to be a finite number{rng}, got {x!r}.")
    return v


def _vec3(v: Any, what: str) -> list[float]:
    return _vec(v, 3, what)


def _opt(check: Any, x: Any, what: str) -> Any:
    """None (the engine's default) or the checked value."""
    return None if x is None else check(x, what)


def _count(x: Any, what: str) -> int:
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, np.integer)):
        raise TypeError(f"Expected `{what}` to be an int, got {type(x).__name__}.")
    if int(x) < 0:
        raise ValueError(f"Expected `{what}` to be >= 0, got {x!r}.")
    return int(x)


def _limit_spec(limit: Limit, what: str) -> tuple[str, list[float], str]:
    if limit is None or (isinstance(limit, str) and limit in ("free", "ball")):
        return ("free", [], "")
    if isinstance(limit, Hinge):
        return ("hinge", _vec(limit.axis, 3, f"{what}.axis") + [_number(limit.min, f"{what}.min"), _number(limit.max, f"{what}.max")], "")
    if isinstance(limit, SwingTwist):
        nums = [_number(getattr(limit, k), f"{what}.{k}") for k in ("swing", "twist_min", "twist_max")]
        return ("swing-twist", _vec(limit.axis, 3, f"{what}.axis") + nums, "")
    if isinstance(limit, EulerLimit):
        if not isinstance(limit.sequence, str):
            raise TypeError(f"Expected `{what}.sequence` to be a str, got {type(limit.sequence).__name__}.")
        return ("euler", _vec(limit.min, 3, f"{what}.min") + _vec(limit.max, 3, f"{what}.max"), limit.sequence)
    raise TypeError(
        f"Expected `{what}` to be None, 'free', marey.Hinge, marey.SwingTwist or marey.EulerLimit, "
        f"got {type(limit).__name__}."
    )


def _limits(skeleton: Skeleton, joints: list[int], limits: Any) -> list[tuple[str, list[float], str]]:
    n = len(joints)
    if limits is None:
        return []
    if isinstance(limits, (Hinge, SwingTwist, EulerLimit, str)):
        return [_limit_spec(limits, "limits")]
    if isinstance(limits, Mapping):
        per: list[Limit] = [None] * n
        for key, lim in limits.items():
            j = skeleton.find(key)
            if j not in joints:
                raise ValueError(f"`limits` names joint {key!r} (joint {j}), which is not in the chain {joints}.")
            per[joints.index(j)] = lim
        return [_limit_spec(lim, f"limits[{k!r}]") for k, lim in zip(joints, per)]
    if isinstance(limits, Sequence):
        if len(limits) != n:
            raise ValueError(f"Expected `limits` to hold one limit per chain joint ({n}), got {len(limits)}.")
        return [_limit_spec(lim, f"limits[{i}]") for i, lim in enumerate(limits)]
    raise TypeError(f"Expected `limits` to be a limit, a list of them or a dict by joint, got {type(limits).__name__}.")


def _chain(skeleton: Skeleton, chain: Any) -> tuple[int, int, list[int]]:
    if not isinstance(skeleton, Skeleton):
        raise TypeError(f"Expected `skeleton` to be a marey.Skeleton, got {type(skeleton).__name__}.")
    if isinstance(chain, (str, int, np.integer)):
        chain = (chain, chain)
    if not isinstance(chain, (tuple, list)) or len(chain) != 2:
        raise TypeError(f"Expected `chain` to be a (root, tip) pair of joints (names, '#N' or indices), got {chain!r}.")
    root, tip = skeleton.find(chain[0]), skeleton.find(chain[1])
    joints = [tip]
    parents = skeleton.parents
    while joints[-1] != root:
        p = int(parents[joints[-1]])
        if p < 0:
            raise ValueError(f"`chain`: the tip {chain[1]!r} (joint {tip}) does not descend from the root {chain[0]!r} (joint {root}).")
        joints.append(p)
    return root, tip, joints[::-1]


def _rows(a: Any, what: str, width: int) -> np.ndarray:
    arr = _real(a, what)
    if arr.ndim < 1 or arr.shape[-1] != width:
        raise ValueError(f"Expected `{what}` to have shape (..., {width}), got {arr.shape}.")
    return arr


def _pose_source(skeleton: Skeleton, pose: Any, clip: Any, times: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[int, ...]]:
    j = skeleton.num_joints
    if clip is not None:
        if pose is not None:
            raise TypeError("Give `pose` or `clip` (with `times`), not both.")
        if not isinstance(clip, Clip):
            raise TypeError(f"Expected `clip` to be a marey.Clip, got {type(clip).__name__}.")
        if times is None:
            raise TypeError("Expected `times` with `clip`.")
        if clip.skeleton.num_joints != j:
            raise ValueError(f"`clip` animates a skeleton of {clip.skeleton.num_joints} joints, this one has {j}.")
        t, r, s = clip.sample(times)
    elif times is not None:
        raise TypeError("`times` is only taken with `clip`.")
    elif pose is None:
        t, r, s = skeleton.rest_pose
    else:
        t, r, s, lead = skeleton._local(pose)
        return t.reshape(lead + (j, 3)), r.reshape(lead + (j, 4)), s.reshape(lead + (j, 3)), lead
    return np.asarray(t), np.asarray(r), np.asarray(s), t.shape[:-2]


def solve_ik(
    skeleton: Skeleton,
    chain: Any,
    target: Any = None,
    *,
    target_rotation: Any = None,
    pose: Any = None,
    clip: Optional[Clip] = None,
    times: Any = None,
    root: Any = None,
    solver: str = "jacobian-dls",
    limits: Any = None,
    references: Any = None,
    offset: Any = (0.0, 0.0, 0.0),
    position_weight: float = 1.0,
    rotation_weight: float = 1.0,
    max_iterations: Optional[int] = None,
    tolerance: Optional[float] = None,
    rotation_tolerance: Optional[float] = None,
    damping: Optional[float] = None,
    weight: float = 1.0,
    restarts: Optional[int] = None,
    pole: Any = None,
    mid_axis: Any = None,
    twist: Optional[float] = None,
    soften: Optional[float] = None,
    forward: Any = None,
    up: Any = None,
    threads: Optional[int] = None,
) -> IKResult:
    """Solves a chain for a target position and/or rotation (or for arrays of them).

    Parameters
    ----------
    skeleton : Skeleton
    chain : (root, tip)
        The chain's first and last joints (names, ``"#N"`` or joint indices);
        ``tip`` must descend from ``root``. One joint alone is a chain of one.
    target : array_like, shape (..., 3), optional
        The effector's target position(s), in model space.
    target_rotation : array_like, shape (..., 4), optional
        The tip's target model-space rotation(s), unit quaternions ``(x, y, z, w)``.
    pose, clip, times :
        The starting pose: a local pose ``(translations, rotations[, scales])`` (shapes ``(...,
        J, 3)``, ``(..., J, 4)``, ``(..., J, 3)``), or a clip sampled at ``times``; the
        skeleton's rest pose by default. Joints outside the chain keep their pose.
    root : array_like, shape (4, 4) or (..., 4, 4), optional
        A transform above the skeleton's roots (the model space of the targets).
    solver : str
        One of :data:`IK_SOLVERS`.
    limits :
        A limit for every joint (``Hinge``, ``SwingTwist``, ``EulerLimit``, None for free), a
        list with one per chain joint, or a dict by joint (name, ``"#N"``, index); free joints
        otherwise.
    references : array_like, shape (n, 4), optional
        The rotations the limits are relative to (the rest rotations by default).
    offset : array_like, shape (3,)
        The effector point in the tip joint's frame.
    position_weight, rotation_weight : float
        Weights of the two errors (a rotation error of 1 radian weighs as a position error of one
        chain length).
    max_iterations, tolerance, rotation_tolerance, damping, restarts :
        Iterations per attempt (400); position tolerance as a fraction of the chain's length
        (1e-4); rotation tolerance in radians (1e-4); initial damping of ``"jacobian-dls"`` as a
        fraction of the chain's length (0.05); restarts from pseudo-random poses within the
        limits when a target is missed (8). None takes the engine's default (in parentheses).
    weight : float
        IK/FK blend in ``[0, 1]``: 0 keeps the starting pose, 1 the solved one.
    pole, mid_axis, twist, soften :
        ``"two-bone"`` only: the direction the mid joint points to (model space; +y), the axis
        it bends about (its own frame; +z), a twist about the root-to-target axis (radians; 0),
        and the soften ratio in ``[0, 1]`` (1: none). ``"aim"`` takes ``pole`` (+y) and
        ``twist`` too.
    forward, up :
        ``"aim"`` only (a chain of one joint, as ozz-animation's ``IKAimJob``): the joint's axis
        that should point at the target (+x) and its axis turned toward ``pole`` (+y; zero
        disables), in the joint's frame; ``offset`` is where the aiming ray starts. Its
        ``error`` is the angle (radians) between the ray and the direction to the target.
    threads : int, optional
        Threads for a batch (default: all cores).

    Returns
    -------
    IKResult
        Leading shape: the broadcast of the leading shapes of ``target``, ``target_rotation``,
        the pose (or ``times``) and ``root``.

    Raises
    ------
    ValueError
        A shape, number or name that does not fit (the message names the argument, what came and
        what was expected), or a non-finite target or pose.
    TypeError
        An argument of the wrong kind.
    KeyError, IndexError
        A joint that does not exist.
    """
    r_idx, t_idx, joints = _chain(skeleton, chain)
    if not isinstance(solver, str) or solver not in IK_SOLVERS:
        raise ValueError(f"Expected `solver` to be one of {', '.join(IK_SOLVERS)}, got {solver!r}.")
    if target is None and target_rotation is None:
        raise TypeError("Expected a `target` position and/or a `target_rotation`.")
    if solver in ("two-bone", "aim"):
        if target is None or target_rotation is not None:
            raise ValueError(f"The {solver} solver takes a `target` position only.")
        want = 3 if solver == "two-bone" else 1
        if len(joints) != want:
            raise ValueError(f"The {solver} solver needs a chain of {want} joint{'s' if want > 1 else ''}, got {len(joints)}: {joints}.")
    spec = _limits(skeleton, joints, limits)
    p = None if target is None else _rows(target, "target", 3)
    q = None if target_rotation is None else _rows(target_rotation, "target_rotation", 4)
    for arr, what in ((p, "target"), (q, "target_rotation")):
        if arr is not None and not np.all(np.isfinite(arr)):
            bad = np.argwhere(~np.isfinite(arr))[0]
            raise ValueError(f"Expected `{what}` to be finite, got {arr[tuple(bad)]} at index {tuple(int(i) for i in bad)}.")
    t, r, s, pose_lead = _pose_source(skeleton, pose, clip, times)
    rt = None if root is None else _real(root, "root")
    if rt is not None and (rt.ndim < 2 or rt.shape[-2:] != (4, 4)):
        raise ValueError(f"Expected `root` to have shape (4, 4) or (..., 4, 4), got {rt.shape}.")
    leads = [a.shape[:-1] for a in (p, q) if a is not None] + [pose_lead] + ([rt.shape[:-2]] if rt is not None else [])
    try:
        lead = np.broadcast_shapes(*leads)
    except ValueError:
        raise ValueError(
            f"The leading shapes of target {None if p is None else p.shape[:-1]}, target_rotation "
            f"{None if q is None else q.shape[:-1]}, the pose {pose_lead} and root "
            f"{None if rt is None else rt.shape[:-2]} do not broadcast together."
        ) from None
    count = int(np.prod(lead, dtype=np.int64))
    j, n = skeleton.num_joints, len(joints)

    def full(a: Optional[np.ndarray], width: int) -> Optional[np.ndarray]:
        if a is None:
            return None
        return np.ascontiguousarray(np.broadcast_to(a, lead + (width,)).reshape(count, width))

    if pose_lead == ():
        pt, pr, ps = (np.ascontiguousarray(a.reshape(j, -1)) for a in (t, r, s))
    else:
        pt, pr, ps = (np.ascontiguousarray(np.broadcast_to(a, lead + a.shape[-2:]).reshape(-1, a.shape[-1])) for a in (t, r, s))
    if rt is None:
        roots = np.eye(4).reshape(1, 16)
    elif rt.shape == (4, 4):
        roots = rt.reshape(1, 16)
    else:
        roots = np.ascontiguousarray(np.broadcast_to(rt, lead + (4, 4)).reshape(count, 16))
    refs = None
    if references is not None:
        refs = _real(references, "references")
        if refs.shape != (n, 4):
            raise ValueError(f"Expected `references` to have shape ({n}, 4), got {refs.shape}.")
        refs = np.ascontiguousarray(refs)
    out_rot = np.empty((count * n, 4))
    reached = np.empty(count, dtype=bool)
    error = np.empty(count)
    rot_err = np.empty(count)
    iters = np.empty(count, dtype=np.uint64)
    _marey.ik_solve(
        skeleton._core, r_idx, t_idx, spec, refs, pt, pr, ps, roots, full(p, 3), full(q, 4), count, solver,
        _vec(offset, 3, "offset"), _number(position_weight, "position_weight", low=0.0),
        _number(rotation_weight, "rotation_weight", low=0.0), _opt(_count, max_iterations, "max_iterations"),
        _opt(_number, tolerance, "tolerance"), _opt(_number, rotation_tolerance, "rotation_tolerance"),
        _opt(_number, damping, "damping"), _number(weight, "weight", low=0.0, high=1.0),
        _opt(_count, restarts, "restarts"), _opt(_vec3, pole, "pole"), _opt(_vec3, mid_axis, "mid_axis"),
        _opt(_number, twist, "twist"), _opt(_number, soften, "soften"), _opt(_vec3, forward, "forward"),
        _opt(_vec3, up, "up"), out_rot, reached, error, rot_err, iters,
        0 if threads is None else _count(threads, "threads"),
    )
    rotations = out_rot.reshape(lead + (n, 4))
    full_t = np.broadcast_to(t, lead + (j, 3)).copy()
    full_r = np.broadcast_to(r, lead + (j, 4)).copy()
    full_s = np.broadcast_to(s, lead + (j, 3)).copy()
    full_r[..., joints, :] = rotations
    shape = lead if lead else ()
    return IKResult(
        rotations,
        reached.reshape(shape) if shape else np.bool_(reached[0]),
        error.reshape(shape) if shape else np.float64(error[0]),
        rot_err.reshape(shape) if shape else np.float64(rot_err[0]),
        iters.astype(np.int64).reshape(shape) if shape else np.int64(iters[0]),
        joints,
        Pose(full_t, full_r, full_s),
    )


def skeleton_from_parents(
    parents: Any,
    translations: Any,
    rotations: Any = None,
    scales: Any = None,
    names: Optional[Sequence[str]] = None,
) -> Skeleton:
    """A skeleton built in code: ``parents[i]`` the parent of joint ``i`` (-1 for a root), rest
    ``translations (J, 3)``, ``rotations (J, 4)`` ``(x, y, z, w)`` (identity by default) and
    ``scales (J, 3)`` (1 by default), names (``"j0"``, ``"j1"``, ... by default). Joint ``i`` keeps
    index ``i`` (``"#i"``) in every array and index of the skeleton; parents may come after their
    children.

    Raises
    ------
    ValueError
        Shapes that disagree, a parent index out of range, or a cycle.
    """
    par = np.asarray(parents)
    if par.ndim != 1 or not (np.issubdtype(par.dtype, np.integer) or par.size == 0):
        raise TypeError(f"Expected `parents` to be a 1-D array of ints, got dtype {par.dtype} and shape {par.shape}.")
    n = par.shape[0]
    t = _real(translations, "translations")
    if t.shape != (n, 3):
        raise ValueError(f"Expected `translations` to have shape ({n}, 3), got {t.shape}.")
    r = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)) if rotations is None else _real(rotations, "rotations")
    if r.shape != (n, 4):
        raise ValueError(f"Expected `rotations` to have shape ({n}, 4), got {r.shape}.")
    s = np.ones((n, 3)) if scales is None else _real(scales, "scales")
    if s.shape != (n, 3):
        raise ValueError(f"Expected `scales` to have shape ({n}, 3), got {s.shape}.")
    nm = [f"j{i}" for i in range(n)] if names is None else [str(x) for x in names]
    core = _marey.skeleton_from_parents(
        nm, np.ascontiguousarray(par, dtype=np.int64), np.ascontiguousarray(t), np.ascontiguousarray(r), np.ascontiguousarray(s)
    )
    return Skeleton(core)


class BakeResult(NamedTuple):
    """What :func:`bake_ik` made.

    Attributes
    ----------
    clip : Clip
        The new clip (one linear key per frame on every animated or chain joint), for the same
        skeleton: ``marey.save(path, (skeleton, [clip]))`` writes it.
    times : ndarray, shape (F,)
        The frame times, seconds.
    active : ndarray of bool, shape (F,)
        Whether the goal acted on the frame (a plant's range, with its fade).
    reached : ndarray of bool, shape (F,)
        Whether the solve reached its target (False where inactive).
    error : ndarray, shape (F,)
        The solve's position error (NaN where inactive).
    iterations : ndarray of int64, shape (F,)
    """

    clip: Clip
    times: np.ndarray
    active: np.ndarray
    reached: np.ndarray
    error: np.ndarray
    iterations: np.ndarray


def bake_ik(
    clip: Clip,
    chain: Any,
    *,
    plant: Any = None,
    position: Any = None,
    follow: Any = None,
    fps: float = 30.0,
    weight: float = 1.0,
    fade: float = 0.0,
    root: Any = None,
    solver: str = "jacobian-dls",
    limits: Any = None,
    references: Any = None,
    max_iterations: Optional[int] = None,
    tolerance: Optional[float] = None,
    rotation_tolerance: Optional[float] = None,
    damping: Optional[float] = None,
    restarts: Optional[int] = None,
    pole: Any = None,
    mid_axis: Any = None,
    twist: Optional[float] = None,
    soften: Optional[float] = None,
    name: Optional[str] = None,
) -> BakeResult:
    """Inverse kinematics on every frame of a clip, as a new clip.

    Exactly one goal: ``plant=(start, end)`` keeps the chain's tip where the clip puts it at
    ``start`` (or at ``position``, model space) from clip time ``start`` to ``end`` (foot
    planting; ``fade`` seconds of blend on either side); ``follow=(times, targets)`` makes the
    tip reach for a target keyed at ``times (K,)`` (``targets (K, 3)``, linear between keys,
    held outside). The clip is sampled at ``fps`` frames per second from its first key to its
    last; ``weight`` blends the solved pose with the clip's (IK/FK). ``solver``, ``limits``,
    ``references`` and the options are those of :func:`solve_ik` (``"aim"`` is not baked).

    Returns
    -------
    BakeResult

    Raises
    ------
    ValueError, TypeError
        As :func:`solve_ik`, naming the argument.
    """
    if not isinstance(clip, Clip):
        raise TypeError(f"Expected `clip` to be a marey.Clip, got {type(clip).__name__}.")
    skeleton = clip.skeleton
    r_idx, t_idx, joints = _chain(skeleton, chain)
    if not isinstance(solver, str) or solver not in IK_SOLVERS or solver == "aim":
        names = ", ".join(s for s in IK_SOLVERS if s != "aim")
        raise ValueError(f"Expected `solver` to be one of {names}, got {solver!r}.")
    if solver == "two-bone" and len(joints) != 3:
        raise ValueError(f"The two-bone solver needs a chain of 3 joints, got {len(joints)}: {joints}.")
    if (plant is None) == (follow is None):
        raise TypeError("Give exactly one goal: `plant=(start, end)` or `follow=(times, targets)`.")
    plant_range = (0.0, 0.0)
    plant_pos = None
    ft = fp = None
    if plant is not None:
        if not isinstance(plant, (tuple, list)) or len(plant) != 2:
            raise TypeError(f"Expected `plant` to be a (start, end) pair of times, got {plant!r}.")
        plant_range = (_number(plant[0], "plant[0]"), _number(plant[1], "plant[1]"))
        if plant_range[1] < plant_range[0]:
            raise ValueError(f"Expected `plant` to end after it starts, got {plant!r}.")
        plant_pos = None if position is None else _vec(position, 3, "position")
        goal = "plant"
    else:
        if position is not None:
            raise TypeError("`position` goes with `plant`, not with `follow`.")
        if not isinstance(follow, (tuple, list)) or len(follow) != 2:
            raise TypeError("Expected `follow` to be a (times, targets) pair.")
        ft = np.ascontiguousarray(_real(follow[0], "follow times").reshape(-1))
        fp = np.ascontiguousarray(_rows(follow[1], "follow targets", 3).reshape(-1, 3))
        if fp.shape[0] != ft.shape[0]:
            raise ValueError(f"Expected one follow target per time ({ft.shape[0]}), got {fp.shape[0]}.")
        goal = "follow"
    rt = np.eye(4) if root is None else _real(root, "root")
    if rt.shape != (4, 4):
        raise ValueError(f"Expected `root` to have shape (4, 4), got {rt.shape}.")
    refs = None
    if references is not None:
        refs = _real(references, "references")
        if refs.shape != (len(joints), 4):
            raise ValueError(f"Expected `references` to have shape ({len(joints)}, 4), got {refs.shape}.")
        refs = np.ascontiguousarray(refs)
    core, times, active, reached, error, iters = _marey.ik_bake(
        skeleton._core, clip._core, r_idx, t_idx, _limits(skeleton, joints, limits), refs, goal,
        plant_range, plant_pos, ft, fp, _number(fps, "fps", low=0.0), _number(weight, "weight", low=0.0, high=1.0),
        _number(fade, "fade", low=0.0), solver, _opt(_count, max_iterations, "max_iterations"),
        _opt(_number, tolerance, "tolerance"), _opt(_number, rotation_tolerance, "rotation_tolerance"),
        _opt(_number, damping, "damping"), _opt(_count, restarts, "restarts"), _opt(_vec3, pole, "pole"),
        _opt(_vec3, mid_axis, "mid_axis"), _opt(_number, twist, "twist"), _opt(_number, soften, "soften"),
        [float(x) for x in rt.reshape(-1)], clip.name if name is None else str(name),
    )
    return BakeResult(Clip(core, skeleton), times, active, reached, error, iters.astype(np.int64))
