"""Curve plots of what marey computes, drawn with matplotlib (``pip install marey[plot]``).

``marey.plot.joint(scene, clip, joint, what="position")`` plots a joint's position, rotation,
scale, Euler angles, velocity or angular velocity over a clip, one line per component, with the
keys marked and CUBICSPLINE tangents drawn; ``marey.plot.compare(keys)`` plots lerp, nlerp, slerp
and squad through rotations (the angle from the first key, the angular speed and the quaternion
norm over ``u``). The numbers are computed by marey's engine, the same series that ``marey plot``
draws as SVG and writes as CSV (``--data``), and the figure's lines hold exactly them:
``joint_series`` and ``compare_series`` give them without drawing.

``marey.plot.render(scene, clip, time)`` is the software renderer's frame (what ``marey render
--time`` writes) as an ``(H, W, 3)`` uint8 array, for ``plt.imshow`` or any image library.

This module imports without matplotlib; only :func:`joint` and :func:`compare` need it, and say
so when it is missing.

Conventions: times in seconds; joints by index in the file's order, by name or by ``"#N"`` (as
everywhere in marey); quaternions ``(x, y, z, w)``, scalar last; angles in radians; positions in
the file's units.

How the series are sampled:

- Times are ``i / fps`` from 0 to the clip's duration (the duration last), merged with every key
  time of the joints' tracks in the clip, so that keys sit on the lines; a regular time within
  1 µs of a key time gives way to it.
- At each time the pose is ``clip.sample(t)``; world values come from forward kinematics (the
  translation, rotation and scale of ``clip.world_matrices(t)[joint]``).
- ``"euler"``: the rotation's angles in ``seq`` (scipy's spelling: ``"XYZ"`` intrinsic, ``"xyz"``
  extrinsic), made continuous along the samples.
- ``"velocity"``: ``(p(t + h) - p(t - h)) / 2h`` with ``h = 1e-4`` s, one-sided at the clip's
  ends; ``"angular-velocity"``: ``Log(q(t + h) q(t - h)^-1) / 2h`` the short way, in the
  parent's frame (local) or the world frame (world), rad/s.
- Keys are marked in local space at the key times of the joint's track; for a CUBICSPLINE
  track its stored tangents ``a_k`` (in) and ``b_k`` (out) are drawn as the cubic's Bézier
  handles: ``(t_k, v_k)`` to ``(t_k + Δ/3, v_k + b_k Δ/3)`` with ``Δ`` the next key interval,
  and to ``(t_k - Δ'/3, v_k - a_k Δ'/3)`` with ``Δ'`` the previous one.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import marey, marey.plot
>>> scene = marey.load("Fox.glb")                                      # doctest: +SKIP
>>> ax = marey.plot.joint(scene, "Walk", "b_Hip_01", what="position")  # doctest: +SKIP
>>> ax.figure.savefig("hip.png")                                       # doctest: +SKIP
>>> axes = marey.plot.compare([[0, 0, 0, 1], [0, 0, 1, 0]], methods=("lerp", "slerp"))
>>> [a.get_ylabel() for a in axes]
['angle from the first key (rad)', 'angular speed (rad per unit u)', 'quaternion norm']
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple, Optional, Union

import numpy as np

from . import _marey
from ._scene import Clip, Scene

__all__ = ["joint", "compare", "render", "joint_series", "compare_series", "Series", "Panel"]

DEFAULT_FPS = 240.0
"""Samples per second of :func:`joint` (key times are always added)."""

DEFAULT_SAMPLES = 200
"""Steps of ``u`` of :func:`compare` (``samples + 1`` values)."""

_WHATS = ("position", "rotation", "scale", "euler", "velocity", "angular-velocity")
_METHODS = ("lerp", "nlerp", "slerp", "squad")
_INSTALL = "pip install marey[plot]"


class Panel(NamedTuple):
    """One panel of a :class:`Series`: a y axis and its lines.

    Attributes
    ----------
    y_label : str
        The y axis label with its unit.
    names : list of str
        The line names, in legend order (``"<joint> <component>"``, ``"<method> angle"``).
    values : ndarray, shape (L, N)
        Row ``l`` is line ``l`` at every x of the series.
    keys : list of ndarray of int64
        ``keys[l]``: indices into ``x`` where line ``l`` has a key.
    tangents : list of ndarray, shape (T, 2, 2)
        ``tangents[l]``: line ``l``'s CUBICSPLINE tangent handles ``[[x0, y0], [x1, y1]]``.
    """

    y_label: str
    names: list[str]
    values: np.ndarray
    keys: list[np.ndarray]
    tangents: list[np.ndarray]


class Series(NamedTuple):
    """What a plot shows, as numbers: one shared x grid and panels of lines.

    Attributes
    ----------
    title : str
    x_label : str
        The x axis label with its unit (``"time (s)"``, ``"u"``).
    x_name : str
        The x column's name in ``marey plot --data``'s CSV (``"time"``, ``"u"``).
    x : ndarray, shape (N,)
        The x values every line is sampled at, increasing.
    panels : list of Panel
    """

    title: str
    x_label: str
    x_name: str
    x: np.ndarray
    panels: list[Panel]


def _series(parts: Any) -> Series:
    title, x_label, x_name, xs, panels = parts
    return Series(
        str(title),
        str(x_label),
        str(x_name),
        xs,
        [Panel(str(y), [str(n) for n in names], v, list(k), list(t)) for y, names, v, k, t in panels],
    )


def _clip(scene: Any, clip: Any) -> Clip:
    if not isinstance(scene, Scene):
        raise TypeError(f"Expected `scene` to be a marey.Scene (from marey.load), got {type(scene).__name__}.")
    if clip is None:
        if len(scene.clips) == 0:
            raise ValueError(f"{scene.path or 'the scene'}: has no clips to plot")
        return scene.clips[0]
    if isinstance(clip, Clip):
        if clip.skeleton is not scene.skeleton:
            raise ValueError(f"the clip {clip.name!r} does not belong to this scene's skeleton")
        return clip
    if isinstance(clip, (str, int, np.integer)) and not isinstance(clip, (bool, np.bool_)):
        return scene.clip(clip if isinstance(clip, str) else int(clip))
    raise TypeError(f"Expected `clip` to be a marey.Clip, a clip name or an index, got {type(clip).__name__}.")


def _joints(scene: Scene, joint: Any) -> list[int]:
    many = isinstance(joint, Sequence) and not isinstance(joint, str)
    items = list(joint) if many else [joint]
    if not items:
        raise ValueError("Expected at least one joint, got none.")
    return [scene.skeleton.find(j) for j in items]


def joint_series(
    scene: Scene,
    clip: Union[Clip, str, int, None],
    joint: Union[int, str, Sequence[Union[int, str]]],
    what: str = "position",
    space: str = "local",
    *,
    seq: str = "XYZ",
    fps: float = DEFAULT_FPS,
) -> Series:
    """The numbers :func:`joint` draws, computed by marey's engine (see the module docs).

    Parameters
    ----------
    scene : Scene
    clip : Clip, str, int or None
        The clip, by object, name or index; None for the first one.
    joint : int, str or sequence of them
        A joint by index (file order), name or ``"#N"``; several overlay.
    what : {"position", "rotation", "scale", "euler", "velocity", "angular-velocity"}
    space : {"local", "world"}
        The joint's own transform in its parent's frame (keys and tangents marked) or its world
        transform.
    seq : str
        The Euler sequence of ``what="euler"``.
    fps : float
        Samples per second; every key time is added.

    Returns
    -------
    Series
        One panel; its lines are named ``"<joint> <component>"`` (``x``, ``y``, ``z``, ``w``, or
        the Euler angles ``x1``, ``y2``, ``z3`` of ``"XYZ"``).

    Raises
    ------
    TypeError
        ``scene`` is not a Scene, or ``clip`` or ``joint`` is of the wrong kind.
    KeyError, IndexError, ValueError
        An unknown joint name, an index out of range, an ambiguous name; an unknown ``what``,
        ``space`` or ``seq``; ``fps`` not positive and finite.
    """
    c = _clip(scene, clip)
    joints = _joints(scene, joint)
    if not isinstance(what, str):
        raise TypeError(f"Expected `what` to be a str, got {type(what).__name__}.")
    w = what.replace("_", "-")
    if w not in _WHATS:
        raise ValueError(f"`what` must be one of {', '.join(map(repr, _WHATS))}, got {what!r}")
    if not isinstance(space, str) or not isinstance(seq, str):
        raise TypeError("Expected `space` and `seq` to be str.")
    f = float(fps)
    return _series(_marey.joint_series(scene.skeleton._core, c._core, joints, w, space, seq, f))


def compare_series(
    keys: Any,
    methods: Sequence[str] = _METHODS,
    *,
    samples: int = DEFAULT_SAMPLES,
) -> Series:
    """The numbers :func:`compare` draws: ``methods`` through ``keys`` over ``u`` in ``[0, 1]``.

    Parameters
    ----------
    keys : array_like, shape (K, 4)
        Rotations ``(x, y, z, w)``, K >= 2, at ``u = k / (K - 1)`` (a :class:`marey.Rotation`
        of several rotations works too).
    methods : sequence of {"lerp", "nlerp", "slerp", "squad"}
        lerp, nlerp and slerp run key to key the short way; squad through all keys at once.
    samples : int
        ``u`` takes ``samples + 1`` values ``i / samples``.

    Returns
    -------
    Series
        Three panels: the angle of the interpolated rotation away from the first key (rad),
        its angular speed per unit of ``u`` (rad), and the quaternion's norm (lerp's dips below
        1); lines named ``"<method> angle"``, ``"<method> speed"``, ``"<method> norm"``.

    Raises
    ------
    ValueError
        ``keys`` not of shape (K, 4) with K >= 2, a zero or non-finite key, an unknown method,
        ``samples`` < 1, or nlerp between opposite rotations.
    """
    if hasattr(keys, "as_quat") and not isinstance(keys, np.ndarray):
        keys = keys.as_quat()
    k = np.ascontiguousarray(np.asarray(keys, dtype=np.float64))
    if k.ndim != 2 or k.shape[1] != 4:
        raise ValueError(f"Expected `keys` to have shape (K, 4), got {k.shape}.")
    if isinstance(methods, str):
        methods = [m.strip() for m in methods.split(",")]
    ms = list(methods)
    if not ms:
        raise ValueError("Expected at least one method, got none.")
    if any(not isinstance(m, str) for m in ms):
        raise TypeError("Expected `methods` to be names: 'lerp', 'nlerp', 'slerp', 'squad'.")
    if isinstance(samples, (bool, np.bool_)) or not isinstance(samples, (int, np.integer)):
        raise TypeError(f"Expected `samples` to be an int, got {type(samples).__name__}.")
    if samples < 1:
        raise ValueError(f"Expected `samples` to be at least 1, got {samples}.")
    return _series(_marey.compare_series(ms, k, int(samples)))


def _matplotlib(what: str) -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError(f"marey.plot.{what} needs matplotlib, which is not installed: {_INSTALL}") from e
    return plt


def _draw(ax: Any, series: Series, panel: Panel) -> None:
    """Draws one panel's lines into ``ax``: each line in colour ``C<l>``, its keys as markers of the
    same colour (gid ``"keys"``), its tangent handles as a LineCollection (gid ``"tangents"``)."""
    from matplotlib.collections import LineCollection

    x = series.x
    for i, name in enumerate(panel.names):
        y = panel.values[i]
        colour = f"C{i % 10}"
        (line,) = ax.plot(x, y, color=colour, label=name, linewidth=1.5)
        line.set_gid("line")
        k = panel.keys[i]
        if k.size:
            (marks,) = ax.plot(x[k], y[k], "o", color=colour, markersize=4, label=f"_{name} keys")
            marks.set_gid("keys")
        t = panel.tangents[i]
        if t.shape[0]:
            handles = LineCollection(list(t), colors=colour, linewidths=1.0, label=f"_{name} tangents")
            handles.set_gid("tangents")
            ax.add_collection(handles)
    ax.set_xlabel(series.x_label)
    ax.set_ylabel(panel.y_label)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")


def joint(
    scene: Scene,
    clip: Union[Clip, str, int, None],
    joint: Union[int, str, Sequence[Union[int, str]]],
    what: str = "position",
    ax: Any = None,
    space: str = "local",
    *,
    seq: str = "XYZ",
    fps: float = DEFAULT_FPS,
) -> Any:
    """Plots ``what`` of a joint over a clip: one line per component, keys marked, CUBICSPLINE
    tangents drawn, axes labelled with units, a legend.

    The parameters are :func:`joint_series`'s, plus ``ax``: a matplotlib Axes to draw into
    (None: a new figure). Each line's ``get_xdata()`` and ``get_ydata()`` are exactly the series'
    ``x`` and values; the key markers are Line2D artists with gid ``"keys"``, the tangent handles
    LineCollections with gid ``"tangents"``, each in its line's colour.

    Returns
    -------
    matplotlib.axes.Axes

    Raises
    ------
    ImportError
        matplotlib is not installed (``pip install marey[plot]``).
    TypeError, KeyError, IndexError, ValueError
        As :func:`joint_series`.
    """
    series = joint_series(scene, clip, joint, what, space, seq=seq, fps=fps)
    plt = _matplotlib("joint")
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    _draw(ax, series, series.panels[0])
    ax.set_title(series.title)
    return ax


def compare(
    keys: Any,
    methods: Sequence[str] = _METHODS,
    ax: Any = None,
    *,
    samples: int = DEFAULT_SAMPLES,
) -> list[Any]:
    """Plots interpolation methods through rotations: lerp's speed that is not constant and its
    norm that dips, slerp's constant speed, squad's smooth turns through several keys.

    The parameters are :func:`compare_series`'s, plus ``ax``: three matplotlib Axes to draw the
    three panels into (None: a new figure of three stacked panels sharing ``u``). Each line's
    data is exactly the series'; keys are marked on the angle panel (gid ``"keys"``).

    Returns
    -------
    list of matplotlib.axes.Axes
        The angle, speed and norm panels.

    Raises
    ------
    ImportError
        matplotlib is not installed (``pip install marey[plot]``).
    ValueError
        As :func:`compare_series`, or ``ax`` is not three Axes.
    """
    series = compare_series(keys, methods, samples=samples)
    plt = _matplotlib("compare")
    n = len(series.panels)
    if ax is None:
        _, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.5 * n + 1), layout="constrained")
        axes = list(axes)
    else:
        axes = list(np.ravel(np.asarray(ax, dtype=object)))
        if len(axes) != n:
            raise ValueError(f"Expected `ax` to be {n} Axes (angle, speed, norm), got {len(axes)}.")
    for a, panel in zip(axes, series.panels):
        _draw(a, series, panel)
    axes[0].set_title(series.title)
    return axes


def _camera(camera: Any) -> str:
    if isinstance(camera, str):
        return camera
    if isinstance(camera, dict):
        unknown = set(camera) - {"eye", "target", "fov"}
        if unknown or "eye" not in camera or "target" not in camera:
            raise ValueError(f"Expected `camera` as {{'eye': (x, y, z), 'target': (x, y, z), 'fov': deg}}, got keys {sorted(camera)}.")
        parts = []
        for key in ("eye", "target"):
            v = np.asarray(camera[key], dtype=np.float64)
            if v.shape != (3,):
                raise ValueError(f"Expected camera `{key}` to have shape (3,), got {v.shape}.")
            parts.append(f"{key}=" + ",".join(repr(float(x)) for x in v))
        if "fov" in camera:
            parts.append(f"fov={float(camera['fov'])!r}")
        return ",".join(parts)
    raise TypeError(f"Expected `camera` to be a str or a dict with eye, target and fov, got {type(camera).__name__}.")


def _background(background: Any) -> Optional[tuple[int, int, int]]:
    if background is None:
        return None
    if isinstance(background, str):
        h = background[1:] if background.startswith("#") else background
        if len(h) != 6 or any(c not in "0123456789abcdefABCDEF" for c in h):
            raise ValueError(f"Expected `background` as 'RRGGBB' (six hexadecimal digits), got {background!r}.")
        return (int(h[0:2], 16), int(h[2:4], 16), int(h[4:6], 16))
    b = np.asarray(background)
    if b.shape != (3,) or not np.issubdtype(b.dtype, np.integer) or b.min() < 0 or b.max() > 255:
        raise ValueError(f"Expected `background` as 'RRGGBB' or three ints from 0 to 255, got {background!r}.")
    return (int(b[0]), int(b[1]), int(b[2]))


def render(
    scene: Scene,
    clip: Union[Clip, str, int, None] = None,
    time: float = 0.0,
    size: tuple[int, int] = (640, 480),
    camera: Union[str, dict[str, Any]] = "front",
    show: Union[str, Sequence[str], None] = None,
    *,
    background: Union[str, Sequence[int], None] = None,
    skin: str = "lbs",
) -> np.ndarray:
    """The software renderer's frame of ``scene`` at ``time`` of ``clip``: the same pixels as
    ``marey render FILE --clip C --time T --out frame.png`` (no matplotlib needed).

    Parameters
    ----------
    scene : Scene
        From :func:`marey.load` (its meshes are drawn as read).
    clip : Clip, str, int or None
        The clip; None for the first one (the rest pose for a file without clips).
    time : float
        Seconds into the clip (clamped into it by the sampler).
    size : (int, int)
        ``(width, height)`` in pixels, each from 1 to 16384.
    camera : str or dict
        ``"front"``, ``"side"``, ``"top"`` or ``"orbit"`` (framing what is drawn over the whole
        clip), or a perspective camera ``{"eye": (x, y, z), "target": (x, y, z), "fov": 45}``
        (also as the string ``"eye=X,Y,Z,target=X,Y,Z,fov=DEG"``): three.js's
        ``PerspectiveCamera(fov, W / H)`` with ``lookAt(target)``, up +Y, ``fov`` vertical in
        degrees, in the file's units.
    show : str, sequence of str or None
        What is drawn: ``"mesh"``, ``"skeleton"``, ``"joints"``, ``"grid"``,
        ``"trails=J1,J2"`` (comma-separated or as a list); None: mesh and grid for a file with
        a mesh, else skeleton, joints and grid.
    background : str, (int, int, int) or None
        ``"RRGGBB"`` or RGB; None: ``f0f0ec``.
    skin : {"lbs", "dqs", "cor"}
        How skinned meshes are deformed.

    Returns
    -------
    ndarray of uint8, shape (height, width, 3)
        RGB, rows from the top.

    Raises
    ------
    TypeError
        ``scene``, ``clip``, ``size`` or ``camera`` of the wrong kind.
    ValueError
        A size out of range, a non-finite time, an unknown camera, show item, trail joint or
        skinning method, a camera inside what it looks at, ``mesh`` for a file without meshes.
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"Expected `scene` to be a marey.Scene (from marey.load), got {type(scene).__name__}.")
    c = _clip(scene, clip) if clip is not None or len(scene.clips) else None
    if isinstance(size, (str, bytes)) or not isinstance(size, Sequence) or len(size) != 2:
        raise TypeError(f"Expected `size` to be (width, height), got {size!r}.")
    for v in size:
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise TypeError(f"Expected `size` to be two ints (width, height), got {size!r}.")
    w, h = int(size[0]), int(size[1])
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise ValueError(f"Expected `size` (width, height) from 1 to 16384 pixels each, got {size!r}.")
    t = float(time)
    if not np.isfinite(t):
        raise ValueError(f"Expected `time` to be a finite number of seconds, got {time!r}.")
    if show is not None and not isinstance(show, str):
        show = ",".join(show)
    if not isinstance(skin, str):
        raise TypeError(f"Expected `skin` to be 'lbs', 'dqs' or 'cor', got {type(skin).__name__}.")
    return _marey.render_frame(
        scene.skeleton._core,
        None if c is None else c._core,
        [s._core for s in scene.skins],
        scene.__dict__.get("_meshes_core"),
        t,
        w,
        h,
        _camera(camera),
        show,
        _background(background),
        skin,
    )
