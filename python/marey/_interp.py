"""Rotation interpolation: `Slerp`, `RotationSpline`, `Squad` and the two-rotation methods.

`Slerp` and `RotationSpline` are drop-in replacements for their namesakes in
``scipy.spatial.transform`` (scipy 1.17): the same constructor and call arguments, checks, error
types and messages, and results to rounding (1e-12). They accept a `marey.Rotation` or a scipy
``Rotation`` (anything with ``as_quat()``) and return `marey.Rotation`. marey adds:

- ``extrapolate=`` on every call: ``False`` (raise outside the key times, `Slerp`'s and `Squad`'s
  default), ``"clamp"`` (hold the end keys; zero rates outside), ``True`` (continue the end
  pieces; `RotationSpline`'s default, as scipy's polynomial extrapolation);
- `Slerp(..., long=True)`: the long way round in every interval;
- `Slerp.angular_velocity` and `Squad` (Shoemake's squad over uneven times, C1);
- `RotationSpline(...)(t, order, frame="world")`: the rates in the fixed frame (scipy's, the
  default, are in the body frame of the interpolated rotation);
- the lecture's comparison of methods between two rotations: `lerp` (not a rotation), `nlerp`,
  `slerp` (constant angular velocity), `matrix_blend`, `euler_lerp`.

All evaluation runs in Rust with the GIL released; sorted sample times are found by a cursor
that walks forward, unsorted ones by binary search.
"""

from __future__ import annotations

from typing import Any, Union

import numpy as np
import numpy.typing as npt

from . import _marey

__all__ = [
    "Slerp",
    "RotationSpline",
    "Squad",
    "lerp",
    "nlerp",
    "slerp",
    "matrix_blend",
    "euler_lerp",
]

Extrapolate = Union[bool, str]


def _rotation_cls():
    # Imported lazily: `_rotation` imports nothing from here, but keeping the dependency one-way
    # and late lets either module load first.
    from ._rotation import Rotation

    return Rotation


def _make_rotation(rows: np.ndarray, single: bool):
    Rotation = _rotation_cls()
    return Rotation(rows[0] if single else rows, normalize=False, copy=False)


def _keys_quat(rotations: Any, *, cls_name: str) -> np.ndarray:
    """The (N, 4) float64 quaternions of a Rotation-like object (duck-typed on ``as_quat``)."""
    if not hasattr(rotations, "as_quat"):
        raise TypeError("`rotations` must be a `Rotation` instance.")
    q = np.asarray(rotations.as_quat(), dtype=np.float64)
    if q.ndim == 1 or getattr(rotations, "single", False):
        if cls_name == "Slerp":
            raise ValueError("`rotations` must be a sequence of at least 2 rotations.")
        raise ValueError("`rotations` must be a sequence of rotations.")
    if q.ndim > 2:
        raise ValueError("Rotations with more than 1 leading dimension are not supported.")
    if len(q) <= 1:
        if cls_name == "Slerp":
            raise ValueError("`rotations` must be a sequence of at least 2 rotations.")
        raise ValueError("`rotations` must contain at least 2 rotations.")
    return np.ascontiguousarray(q)


def _key_times(times: npt.ArrayLike, n: int, *, cls_name: str) -> np.ndarray:
    t = np.asarray(times, dtype=np.float64)
    if t.ndim != 1:
        if cls_name == "RotationSpline":
            raise ValueError("`times` must be 1-dimensional.")
        raise ValueError(
            f"Expected times to be specified in a 1 dimensional array, got {t.ndim} dimensions."
        )
    if len(t) != n:
        raise ValueError(
            "Expected number of rotations to be equal to number of timestamps given, "
            f"got {n} rotations and {len(t)} timestamps."
        )
    nonfinite = np.flatnonzero(~np.isfinite(t))
    if nonfinite.size:
        i = int(nonfinite[0])
        raise ValueError(f"`times` must be finite, found {t[i]} at index {i}.")
    bad = np.flatnonzero(~(np.diff(t) > 0))
    if bad.size:
        i = int(bad[0]) + 1
        if cls_name == "RotationSpline":
            head = "Values in `times` must be in a strictly increasing order."
        else:
            head = "Times must be in strictly increasing order."
        raise ValueError(f"{head} Item {i} is {t[i]} after {t[i - 1]}.")
    return np.ascontiguousarray(t)


def _sample_times(times: npt.ArrayLike) -> tuple[np.ndarray, bool]:
    t = np.asarray(times, dtype=np.float64)
    if t.ndim > 1:
        raise ValueError("`times` must be at most 1-dimensional.")
    single = t.ndim == 0
    return np.ascontiguousarray(np.atleast_1d(t)), single


def _mode(extrapolate: Extrapolate) -> str:
    if extrapolate is False:
        return "error"
    if extrapolate is True:
        return "extrapolate"
    if extrapolate == "clamp":
        return "clamp"
    raise ValueError(f"`extrapolate` must be True, False or 'clamp', got {extrapolate!r}.")


def _range_error(t: np.ndarray, key_times: np.ndarray, mode: str) -> None:
    """scipy's message for out-of-range times (checked here so the message is scipy's)."""
    if mode == "error" and t.size and not (t.min() >= key_times[0] and t.max() <= key_times[-1]):
        raise ValueError(
            f"Interpolation times must be within the range [{key_times[0]}, "
            f"{key_times[-1]}], both inclusive."
        )


class Slerp:
    """Spherical linear interpolation of rotations over keys at uneven times.

    Between consecutive keys the rotation turns about a fixed axis at a constant angular
    velocity, along the short arc (at most 180°) as scipy does, or the long one with
    ``long=True``. A drop-in replacement for :class:`scipy.spatial.transform.Slerp`.

    Parameters
    ----------
    times : array_like, shape (N,)
        Times of the known rotations, strictly increasing. At least 2.
    rotations : Rotation
        N rotations (`marey.Rotation` or scipy's ``Rotation``).
    long : bool, optional
        Interpolate each interval the long way round (marey extension). Default False.

    Raises
    ------
    TypeError
        If `rotations` is not a rotation object.
    ValueError
        Fewer than 2 rotations, mismatched lengths, times not strictly increasing or not finite,
        non-finite or zero quaternions.

    Examples
    --------
    >>> import numpy as np
    >>> from marey import Rotation, Slerp
    >>> keys = Rotation.from_euler("z", [[0], [90], [180]], degrees=True)
    >>> s = Slerp([0.0, 1.0, 3.0], keys)
    >>> np.round(s([0.5, 2.0]).as_euler("zyx", degrees=True)[:, 0], 9)
    array([ 45., 135.])
    >>> s(4.0)
    Traceback (most recent call last):
    ...
    ValueError: Interpolation times must be within the range [0.0, 3.0], both inclusive.
    >>> np.round(s(4.0, extrapolate="clamp").as_euler("zyx", degrees=True)[0], 9)
    np.float64(180.0)
    """

    def __init__(self, times: npt.ArrayLike, rotations: Any, *, long: bool = False) -> None:
        q = _keys_quat(rotations, cls_name="Slerp")
        t = _key_times(times, len(q), cls_name="Slerp")
        self._core = _marey.SlerpCore(t, q, bool(long))
        self.times = t
        self.timedelta = np.diff(t)
        self.long = bool(long)

    def __call__(self, times: npt.ArrayLike, *, extrapolate: Extrapolate = False):
        """Interpolate rotations at `times`.

        Parameters
        ----------
        times : array_like
            A scalar or 1-D array of times.
        extrapolate : bool or "clamp", optional
            Outside the key times: False (default) raises ``ValueError`` like scipy; True
            continues the end intervals' turns; "clamp" holds the end keys.

        Returns
        -------
        Rotation
            Single for a scalar `times`, else one per time.
        """
        t, single = _sample_times(times)
        mode = _mode(extrapolate)
        _range_error(t, self.times, mode)
        out = np.empty((len(t), 4))
        self._core.eval(t, out, mode)
        return _make_rotation(out, single)

    def angular_velocity(
        self, times: npt.ArrayLike, *, frame: str = "body", extrapolate: Extrapolate = False
    ) -> np.ndarray:
        """Angular velocity (rad/s) at `times`: constant within each interval.

        Parameters
        ----------
        times : array_like
            A scalar or 1-D array of times. At a key, the interval starting there is used.
        frame : {"body", "world"}, optional
            "body" (default, as `RotationSpline`): in the frame of the interpolated rotation;
            "world": in the fixed frame.
        extrapolate : bool or "clamp", optional
            As for calling; "clamp" gives zero outside the keys.

        Returns
        -------
        ndarray, shape (3,) or (N, 3)
        """
        t, single = _sample_times(times)
        mode = _mode(extrapolate)
        _range_error(t, self.times, mode)
        out = np.empty((len(t), 3))
        self._core.eval_angular_velocity(t, out, frame, mode)
        return out[0] if single else out


class RotationSpline:
    """Interpolate rotations with continuous angular rate and acceleration (C2).

    scipy's construction, reproduced to 1e-12: the rotation vectors between consecutive keys are
    cubics in time, the interior angular rates solve a block-tridiagonal system by fixed-point
    iteration (at most 10 solves, tolerance 1e-9). A drop-in replacement for
    :class:`scipy.spatial.transform.RotationSpline`; unlike scipy, an iteration that does not
    converge raises ``ValueError`` instead of returning the last iterate.

    Parameters
    ----------
    times : array_like, shape (N,)
        Times of the known rotations, strictly increasing. At least 2.
    rotations : Rotation
        N rotations (`marey.Rotation` or scipy's ``Rotation``).

    Examples
    --------
    >>> import numpy as np
    >>> from marey import Rotation, RotationSpline
    >>> keys = Rotation.from_euler("XYZ", [[-10, 20, 30], [0, 15, 40], [-30, 45, 30],
    ...                                    [20, 45, 90]], degrees=True)
    >>> spline = RotationSpline([0, 10, 20, 40], keys)
    >>> spline([5, 15]).as_quat().shape
    (2, 4)
    >>> np.round(np.rad2deg(spline(10, 1)), 6)  # deg/s, as scipy
    array([-0.188475,  1.782636, -1.03408 ])
    """

    def __init__(self, times: npt.ArrayLike, rotations: Any) -> None:
        q = _keys_quat(rotations, cls_name="RotationSpline")
        t = _key_times(times, len(q), cls_name="RotationSpline")
        self._core = _marey.RotationSplineCore(t, q)
        self.times = t

    def __call__(
        self,
        times: npt.ArrayLike,
        order: int = 0,
        *,
        frame: str = "body",
        extrapolate: Extrapolate = True,
    ):
        """Compute interpolated values.

        Parameters
        ----------
        times : float or array_like
            Times of interest.
        order : {0, 1, 2}, optional
            0 (default): rotations; 1: angular rate (rad/s); 2: angular acceleration (rad/s²).
        frame : {"body", "world"}, optional
            Frame of the rates: "body" (default, scipy's: the frame of the interpolated
            rotation) or "world" (fixed).
        extrapolate : bool or "clamp", optional
            Outside the key times: True (default, as scipy) evaluates the end cubics; False
            raises ``ValueError``; "clamp" holds the end keys with zero rates.

        Returns
        -------
        Rotation, or ndarray of shape (3,) or (N, 3)
        """
        if order not in (0, 1, 2):
            raise ValueError("`order` must be 0, 1 or 2.")
        t, single = _sample_times(times)
        mode = _mode(extrapolate)
        _range_error(t, self.times, mode)
        if order == 0:
            out = np.empty((len(t), 4))
            self._core.eval(t, out, mode)
            return _make_rotation(out, single)
        out = np.empty((len(t), 3))
        self._core.eval_derivative(t, out, int(order), frame, mode)
        return out[0] if single else out


class Squad:
    """Shoemake's spherical quadrangle interpolation (squad) over uneven key times.

    ``squad(h) = slerp(slerp(q_i, q_{i+1}, h), slerp(a_i, b_{i+1}, h), 2h(1 - h))`` with inner
    control points chosen from interval-aware key rates, so that the angular velocity is
    continuous at keys (C1); with equal intervals they are Shoemake's. See
    ``marey::f64::squad`` for the formulas.

    Parameters
    ----------
    times : array_like, shape (N,)
        Key times, strictly increasing. At least 2.
    rotations : Rotation
        N rotations (`marey.Rotation` or scipy's ``Rotation``).

    Examples
    --------
    >>> import numpy as np
    >>> from marey import Rotation, Squad
    >>> keys = Rotation.from_euler("z", [[0], [30], [90]], degrees=True)
    >>> sq = Squad([0.0, 1.0, 2.5], keys)
    >>> np.round(sq(1.0).as_euler("zyx", degrees=True)[0], 9)
    np.float64(30.0)
    """

    def __init__(self, times: npt.ArrayLike, rotations: Any) -> None:
        q = _keys_quat(rotations, cls_name="Slerp")
        t = _key_times(times, len(q), cls_name="Slerp")
        self._core = _marey.SquadCore(t, q)
        self.times = t

    def __call__(
        self,
        times: npt.ArrayLike,
        order: int = 0,
        *,
        frame: str = "body",
        extrapolate: Extrapolate = False,
    ):
        """Rotations (order 0) or angular velocities in rad/s (order 1) at `times`.

        Parameters
        ----------
        times : float or array_like
            Times of interest.
        order : {0, 1}, optional
            0 (default): rotations; 1: angular velocity.
        frame : {"body", "world"}, optional
            Frame of the angular velocity (default "body", as `RotationSpline`).
        extrapolate : bool or "clamp", optional
            Outside the keys: False (default) raises; True continues the end pieces; "clamp"
            holds the end keys.

        Returns
        -------
        Rotation, or ndarray of shape (3,) or (N, 3)
        """
        if order not in (0, 1):
            raise ValueError("`order` must be 0 or 1.")
        t, single = _sample_times(times)
        mode = _mode(extrapolate)
        _range_error(t, self.times, mode)
        if order == 0:
            out = np.empty((len(t), 4))
            self._core.eval(t, out, mode)
            return _make_rotation(out, single)
        out = np.empty((len(t), 3))
        self._core.eval_angular_velocity(t, out, frame, mode)
        return out[0] if single else out


# ---- two rotations ------------------------------------------------------------------------------


def _single_quat(r: Any, what: str) -> np.ndarray:
    q = r.as_quat() if hasattr(r, "as_quat") else r
    q = np.asarray(q, dtype=np.float64)
    if q.shape != (4,):
        raise ValueError(f"Expected `{what}` to be a single rotation (quaternion shape (4,)), "
                         f"got shape {q.shape}.")
    return np.ascontiguousarray(q)


def _pair(method: str, r0: Any, r1: Any, t: npt.ArrayLike, long: bool, velocity: bool):
    q0, q1 = _single_quat(r0, "r0"), _single_quat(r1, "r1")
    a = np.asarray(t, dtype=np.float64)
    if a.ndim > 1:
        raise ValueError("`t` must be at most 1-dimensional.")
    single = a.ndim == 0
    a = np.ascontiguousarray(np.atleast_1d(a))
    out = np.empty((len(a), 4))
    omega = np.empty((len(a), 3)) if velocity else None
    _marey.interpolate_pair(method, q0, q1, a, out, omega, long)
    if omega is not None and single:
        omega = omega[0]
    return out, single, omega


def _finish(out: np.ndarray, single: bool, omega, velocity: bool):
    rot = _make_rotation(out, single)
    return (rot, omega) if velocity else rot


def lerp(r0: Any, r1: Any, t: npt.ArrayLike) -> np.ndarray:
    """Componentwise linear interpolation of two quaternions, **not** normalised.

    ``(1 - t) q0 + t q1``: the lecture's first attempt. Its norm dips below 1 between
    different rotations, so it is not a rotation (and is returned as raw ``(x, y, z, w)``
    arrays, not a `Rotation`).

    Parameters
    ----------
    r0, r1 : Rotation or array_like, shape (4,)
        The two rotations (single), or their quaternions.
    t : float or array_like
        Parameters, 0 at `r0` and 1 at `r1`.

    Returns
    -------
    ndarray, shape (4,) or (N, 4)

    Examples
    --------
    >>> import numpy as np
    >>> from marey import Rotation, lerp
    >>> q = lerp(Rotation.identity(), Rotation.from_euler("z", 120, degrees=True), 0.5)
    >>> round(float(np.linalg.norm(q)), 6)
    0.866025
    """
    out, single, _ = _pair("lerp", r0, r1, t, False, False)
    return out[0] if single else out


def nlerp(r0: Any, r1: Any, t: npt.ArrayLike, *, long: bool = False,
          return_angular_velocity: bool = False):
    """Normalised linear interpolation of two rotations.

    Parameters
    ----------
    r0, r1 : Rotation or array_like, shape (4,)
        The two rotations (single).
    t : float or array_like
        Parameters, 0 at `r0` and 1 at `r1`.
    long : bool, optional
        Blend with the quaternion of `r1` on the far side (the long way). Default False.
    return_angular_velocity : bool, optional
        Also return the world-frame angular velocity, rad per unit of `t` (not constant).

    Returns
    -------
    Rotation, or (Rotation, ndarray of shape (3,) or (N, 3))
    """
    out, single, w = _pair("nlerp", r0, r1, t, long, return_angular_velocity)
    return _finish(out, single, w, return_angular_velocity)


def slerp(r0: Any, r1: Any, t: npt.ArrayLike, *, long: bool = False,
          return_angular_velocity: bool = False):
    """Spherical linear interpolation ``r0 (r0⁻¹ r1)^t`` of two rotations.

    A turn about one axis at constant angular velocity: the short way (at most 180°) by
    default, the long way with ``long=True``. Exact at ``t = 0`` and ``t = 1``, stable near 0°
    and 180°; any real `t` continues the turn.

    Parameters
    ----------
    r0, r1 : Rotation or array_like, shape (4,)
        The two rotations (single).
    t : float or array_like
        Parameters, 0 at `r0` and 1 at `r1`.
    long : bool, optional
        Take the long way round. Default False.
    return_angular_velocity : bool, optional
        Also return the (constant) world-frame angular velocity, rad per unit of `t`.

    Returns
    -------
    Rotation, or (Rotation, ndarray of shape (3,) or (N, 3))

    Examples
    --------
    >>> import numpy as np
    >>> from marey import Rotation, slerp
    >>> r1 = Rotation.from_euler("z", 90, degrees=True)
    >>> np.round(slerp(Rotation.identity(), r1, 0.5).as_euler("zyx", degrees=True)[0], 9)
    np.float64(45.0)
    >>> np.round(slerp(Rotation.identity(), r1, 0.5, long=True).as_euler("zyx", degrees=True)[0], 9)
    np.float64(-135.0)
    """
    out, single, w = _pair("slerp", r0, r1, t, long, return_angular_velocity)
    return _finish(out, single, w, return_angular_velocity)


def matrix_blend(r0: Any, r1: Any, t: npt.ArrayLike, *, return_angular_velocity: bool = False):
    """Blend the rotation matrices, then take the nearest rotation (polar decomposition).

    Parameters
    ----------
    r0, r1 : Rotation or array_like, shape (4,)
        The two rotations (single).
    t : float or array_like
        Parameters, 0 at `r0` and 1 at `r1`.
    return_angular_velocity : bool, optional
        Also return the world-frame angular velocity, rad per unit of `t` (exact, not constant).

    Returns
    -------
    Rotation, or (Rotation, ndarray)

    Raises
    ------
    ValueError
        Where the blend is singular (rotations 180° apart, at ``t = 0.5``).
    """
    out, single, w = _pair("matrix", r0, r1, t, False, return_angular_velocity)
    return _finish(out, single, w, return_angular_velocity)


def euler_lerp(r0: Any, r1: Any, t: npt.ArrayLike, seq: str = "XYZ", *,
               return_angular_velocity: bool = False):
    """Interpolate the Euler angles (`seq`, scipy's ranges) linearly, then convert back.

    Parameters
    ----------
    r0, r1 : Rotation or array_like, shape (4,)
        The two rotations (single).
    t : float or array_like
        Parameters, 0 at `r0` and 1 at `r1`.
    seq : str, optional
        Euler sequence, as for ``Rotation.as_euler`` (default "XYZ").
    return_angular_velocity : bool, optional
        Also return the world-frame angular velocity, rad per unit of `t` (not constant).

    Returns
    -------
    Rotation, or (Rotation, ndarray)
    """
    out, single, w = _pair("euler:" + seq, r0, r1, t, False, return_angular_velocity)
    return _finish(out, single, w, return_angular_velocity)
