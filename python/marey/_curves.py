"""Animation curves: keyframed values over time, called like ``scipy.interpolate.CubicSpline``.

Every class takes strictly increasing key ``times`` of shape ``(K,)`` and ``values`` of shape
``(K,)`` (scalars) or ``(K, D)`` with ``D`` in 1..4 (float64; other real dtypes are converted),
and is called on a time or an array of times, ``c(t, nu=0)``, ``nu`` being the derivative order
(0: value, 1: velocity, 2: acceleration; all analytic). The result has shape
``t.shape + values.shape[1:]``, like scipy. Each array is evaluated by one call into marey's Rust
engine, with the GIL released.

Outside ``[times[0], times[-1]]`` a curve extrapolates as ``extrapolate`` says: one mode for both
ends or a pair ``(before, after)``, each one of ``"clamp"`` (the default: hold the end value),
``"linear"`` (continue along the end tangent), ``"repeat"`` (cycle), ``"repeat_offset"`` (cycle,
adding the end-to-start difference each cycle) and ``"ping_pong"`` (forwards, backwards, ...).

Examples
--------
>>> import numpy as np, marey
>>> c = marey.CatmullRom([0.0, 1.0, 3.0], [[0.0, 0.0], [1.0, 2.0], [4.0, 0.0]])
>>> c(1.0)
array([1., 2.])
>>> c([0.5, 2.0], nu=1).shape
(2, 2)
>>> marey.NaturalCubic([0, 1, 2], [0.0, 1.0, 0.0])(1.0, nu=2)
array(-3.)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from . import _marey

__all__ = [
    "Curve",
    "StepCurve",
    "LinearCurve",
    "HermiteCurve",
    "CatmullRom",
    "Cardinal",
    "KochanekBartels",
    "BezierCurve",
    "NaturalCubic",
    "ArcLength",
    "arc_length",
    "basis_matrix",
    "basis_conversion",
]

Extrapolate = Union[str, "tuple[str, str]", None]
_MODES = ("clamp", "linear", "repeat", "repeat_offset", "ping_pong")


def _real_array(a: Any, what: str) -> np.ndarray:
    arr = np.asarray(a)
    if arr.dtype == object or not (
        np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer) or arr.dtype == bool
    ):
        raise TypeError(f"Expected `{what}` to be an array of real numbers, got dtype {arr.dtype}.")
    # astype keeps 0-d arrays 0-d (np.ascontiguousarray would make them 1-d).
    return arr.astype(np.float64, order="C", copy=False)


def _times(times: Any) -> np.ndarray:
    t = _real_array(times, "times")
    if t.ndim != 1:
        raise ValueError(f"Expected `times` to have shape (K,), got {t.shape}.")
    return t


def _values(values: Any, what: str = "values") -> tuple[np.ndarray, bool]:
    v = _real_array(values, what)
    if v.ndim == 1:
        return np.ascontiguousarray(v[:, None]), True
    if v.ndim == 2 and 1 <= v.shape[1] <= 4:
        return v, False
    raise ValueError(f"Expected `{what}` to have shape (K,) or (K, D) with D in 1..4, got {v.shape}.")


def _like(a: Any, what: str, k: int, d: int) -> np.ndarray:
    """An array of shape (K, D) (or (K,) when D == 1) as C-contiguous float64 (K, D)."""
    v = _real_array(a, what)
    if v.ndim == 1 and d == 1:
        v = v[:, None]
    if v.shape != (k, d):
        want = f"({k},)" if d == 1 else f"({k}, {d})"
        raise ValueError(f"Expected `{what}` to have shape {want}, got {v.shape}.")
    return np.ascontiguousarray(v)


def _extrapolate(extrapolate: Extrapolate) -> tuple[str, str]:
    if extrapolate is None:
        return "clamp", "clamp"
    if isinstance(extrapolate, str):
        pair = (extrapolate, extrapolate)
    elif isinstance(extrapolate, (tuple, list)) and len(extrapolate) == 2:
        pair = (extrapolate[0], extrapolate[1])
    else:
        raise ValueError(
            f"Expected `extrapolate` to be one of {_MODES} or a pair (before, after), got {extrapolate!r}."
        )
    for m in pair:
        if not isinstance(m, str):
            raise TypeError(f"Expected `extrapolate` modes to be strings, got {m!r}.")
    return pair


def _nu(nu: Any) -> int:
    if isinstance(nu, (bool, np.bool_)) or not isinstance(nu, (int, np.integer)) or not 0 <= int(nu) <= 2:
        raise ValueError(f"Expected `nu` to be 0, 1 or 2, got {nu!r}.")
    return int(nu)


class Curve:
    """Base class of marey's keyframe curves (not constructed directly).

    Attributes
    ----------
    x, times : ndarray, shape (K,)
        The key times.
    values : ndarray, shape (K,) or (K, D)
        The key values.
    domain : tuple of float
        ``(times[0], times[-1])``.
    extrapolate : tuple of str
        The modes ``(before, after)``.
    """

    _core: Any
    _scalar: bool

    def _init(self, core: Any, times: np.ndarray, values: np.ndarray, scalar: bool, extrapolate: tuple[str, str]) -> None:
        self._core = core
        # A copy: `times` may be the caller's own array, which must stay writable.
        self._times = times.copy()
        self._times.flags.writeable = False
        self._vals = values[:, 0].copy() if scalar else values.copy()
        self._vals.flags.writeable = False
        self._scalar = scalar
        self._extrapolate = extrapolate

    def __call__(self, t: npt.ArrayLike, nu: int = 0) -> np.ndarray:
        """Derivative ``nu`` (0, 1, 2) at times ``t``; shape ``t.shape + values.shape[1:]``."""
        order = _nu(nu)
        ta = _real_array(t, "t")
        shape = ta.shape
        flat = np.ascontiguousarray(ta.reshape(-1))
        d = self._core.dim
        out = np.empty((flat.size, d), dtype=np.float64)
        self._core.evaluate(flat, order, out)
        return out.reshape(shape) if self._scalar else out.reshape(shape + (d,))

    @property
    def x(self) -> np.ndarray:
        """The key times (as ``CubicSpline.x``)."""
        return self._times

    @property
    def times(self) -> np.ndarray:
        """The key times."""
        return self._times

    @property
    def values(self) -> np.ndarray:
        """The key values."""
        return self._vals

    @property
    def domain(self) -> tuple[float, float]:
        """``(times[0], times[-1])``."""
        return tuple(self._core.domain)  # type: ignore[return-value]

    @property
    def dim(self) -> int:
        """The number of components D of each value (1 for scalars)."""
        return int(self._core.dim)

    @property
    def extrapolate(self) -> tuple[str, str]:
        """The extrapolation modes ``(before, after)``."""
        return self._extrapolate

    def __repr__(self) -> str:
        return f"{type(self).__name__}(K={len(self._times)}, D={self.dim}, domain={self.domain})"


def _simple(ctor: Any, obj: Curve, times: Any, values: Any, extrapolate: Extrapolate, *args: Any) -> None:
    t = _times(times)
    v, scalar = _values(values)
    ext = _extrapolate(extrapolate)
    obj._init(ctor(t, v, *args, *ext), t, v, scalar, ext)


class StepCurve(Curve):
    """Hold each key's value until the next key (at least one key).

    Velocity and acceleration are zero. ``c(t)`` is ``values[i]`` for ``times[i] <= t < times[i+1]``.
    """

    def __init__(self, times: npt.ArrayLike, values: npt.ArrayLike, *, extrapolate: Extrapolate = "clamp") -> None:
        _simple(_marey.CurveCore.step, self, times, values, extrapolate)


class LinearCurve(Curve):
    """Piecewise-linear interpolation (C0), like ``numpy.interp``; at least two keys.

    The velocity at a key is that of the segment starting there (at the last key, of the last).
    """

    def __init__(self, times: npt.ArrayLike, values: npt.ArrayLike, *, extrapolate: Extrapolate = "clamp") -> None:
        _simple(_marey.CurveCore.linear, self, times, values, extrapolate)


class _HermiteFamily(Curve):
    @property
    def in_tangents(self) -> np.ndarray:
        """The tangents arriving at each key (the glTF ``a_k``), value units per second."""
        a, _ = self._core.tangents()
        return a if self._scalar else a.reshape(-1, self.dim)

    @property
    def out_tangents(self) -> np.ndarray:
        """The tangents leaving each key (the glTF ``b_k``), value units per second."""
        _, b = self._core.tangents()
        return b if self._scalar else b.reshape(-1, self.dim)


class HermiteCurve(_HermiteFamily):
    """Cubic Hermite curve with explicit in- and out-tangents, scaled as glTF's CUBICSPLINE.

    On ``[t_k, t_{k+1}]``, ``td = t_{k+1} - t_k``, ``s = (t - t_k) / td``::

        p(t) = (2s³-3s²+1) v_k + td (s³-2s²+s) b_k + (-2s³+3s²) v_{k+1} + td (s³-s²) a_{k+1}

    Parameters
    ----------
    times : array_like, shape (K,)
        Strictly increasing key times, K >= 2.
    values : array_like, shape (K,) or (K, D)
        Key values.
    in_tangents : array_like, like `values`
        ``a_k``: the derivative arriving at each key (value units per second).
    out_tangents : array_like, like `values`, optional
        ``b_k``: the derivative leaving each key; defaults to `in_tangents` (a C1 curve, the same
        as ``scipy.interpolate.CubicHermiteSpline(times, values, in_tangents)``).
    extrapolate : str or (str, str)
        See the module docs.
    """

    def __init__(
        self,
        times: npt.ArrayLike,
        values: npt.ArrayLike,
        in_tangents: npt.ArrayLike,
        out_tangents: npt.ArrayLike | None = None,
        *,
        extrapolate: Extrapolate = "clamp",
    ) -> None:
        t = _times(times)
        v, scalar = _values(values)
        k, d = v.shape
        a = _like(in_tangents, "in_tangents", k, d)
        b = a if out_tangents is None else _like(out_tangents, "out_tangents", k, d)
        ext = _extrapolate(extrapolate)
        self._init(_marey.CurveCore.hermite(t, v, a, b, *ext), t, v, scalar, ext)

    @classmethod
    def from_gltf(cls, times: npt.ArrayLike, data: npt.ArrayLike, *, extrapolate: Extrapolate = "clamp") -> HermiteCurve:
        """From a glTF CUBICSPLINE sampler: `data` of shape (3K,) or (3K, D), laid out as
        (in-tangent, value, out-tangent) per key."""
        t = _times(times)
        g = _real_array(data, "data")
        if g.ndim not in (1, 2) or g.shape[0] != 3 * t.size:
            raise ValueError(f"Expected `data` to have shape ({3 * t.size},) or ({3 * t.size}, D), got {g.shape}.")
        return cls(t, g[1::3], g[0::3], g[2::3], extrapolate=extrapolate)


class CatmullRom(_HermiteFamily):
    """Catmull-Rom curve through the keys (C1), over uneven times.

    Parameters
    ----------
    kind : {"uniform", "centripetal", "chordal"}
        The knot parametrisation (α = 0, 1/2, 1). ``"uniform"`` uses the tangent
        ``(v_{k+1} - v_{k-1}) / (t_{k+1} - t_{k-1})`` (the textbook matrix form for evenly spaced
        keys); the others take the Barry-Goldman tangent for knot spacings ``|Δv|^α`` and convert
        it to time with the knot parameter's mean rate around the key. End keys use the one-sided
        slope.
    """

    def __init__(
        self, times: npt.ArrayLike, values: npt.ArrayLike, kind: str = "uniform", *, extrapolate: Extrapolate = "clamp"
    ) -> None:
        _simple(_marey.CurveCore.catmull_rom, self, times, values, extrapolate, kind)


def _per_key(x: Any, what: str, k: int) -> np.ndarray:
    a = _real_array(x, what)
    if a.ndim == 0:
        return a.reshape(1)
    if a.shape != (k,):
        raise ValueError(f"Expected `{what}` to be a number or have shape ({k},), got {a.shape}.")
    return a


class KochanekBartels(_HermiteFamily):
    """Kochanek-Bartels (TCB) spline; `tension`, `continuity`, `bias` are numbers or (K,) arrays.

    Tangents, with ``Δ_k = v_{k+1} - v_k``::

        in_k  = (1-T) [(1+B)(1+C) Δ_{k-1} + (1-B)(1-C) Δ_k] / (t_{k+1} - t_{k-1})
        out_k = (1-T) [(1+B)(1-C) Δ_{k-1} + (1-B)(1+C) Δ_k] / (t_{k+1} - t_{k-1})

    (Kochanek and Bartels' scaling for uneven intervals); end keys use ``(1-T)`` times the
    one-sided slope. C1 where ``C = 0``.
    """

    def __init__(
        self,
        times: npt.ArrayLike,
        values: npt.ArrayLike,
        tension: npt.ArrayLike = 0.0,
        continuity: npt.ArrayLike = 0.0,
        bias: npt.ArrayLike = 0.0,
        *,
        extrapolate: Extrapolate = "clamp",
    ) -> None:
        t = _times(times)
        v, scalar = _values(values)
        k = v.shape[0]
        parts = np.broadcast_arrays(
            _per_key(tension, "tension", k), _per_key(continuity, "continuity", k), _per_key(bias, "bias", k)
        )
        tcb = np.ascontiguousarray(np.stack(parts, axis=1), dtype=np.float64)
        ext = _extrapolate(extrapolate)
        self._init(_marey.CurveCore.kochanek_bartels(t, v, tcb, *ext), t, v, scalar, ext)


class Cardinal(KochanekBartels):
    """Cardinal spline: Catmull-Rom tangents scaled by ``1 - tension`` (number or (K,) array)."""

    def __init__(
        self, times: npt.ArrayLike, values: npt.ArrayLike, tension: npt.ArrayLike = 0.0, *, extrapolate: Extrapolate = "clamp"
    ) -> None:
        super().__init__(times, values, tension, 0.0, 0.0, extrapolate=extrapolate)


class NaturalCubic(_HermiteFamily):
    """Natural cubic spline (C2, zero second derivative at both ends), the same curve as
    ``scipy.interpolate.CubicSpline(times, values, bc_type='natural')``."""

    def __init__(self, times: npt.ArrayLike, values: npt.ArrayLike, *, extrapolate: Extrapolate = "clamp") -> None:
        _simple(_marey.CurveCore.natural, self, times, values, extrapolate)


_KINDS = ("free", "aligned", "vector", "auto", "auto_clamped")


def _kinds(kind: Any, what: str, k: int) -> list[str]:
    if isinstance(kind, str):
        return [kind] * k
    names = list(kind)
    if len(names) != k:
        raise ValueError(f"Expected `{what}` to be a string or a sequence of {k} strings, got {len(names)}.")
    for n in names:
        if not isinstance(n, str):
            raise TypeError(f"Expected `{what}` entries to be strings from {_KINDS}, got {n!r}.")
    return names


class BezierCurve(Curve):
    """Bezier keys with 2-D (time, value) handles, like Blender's F-curves.

    Parameters
    ----------
    times, values : array_like
        The keys.
    left, right : (array_like (K,), array_like like `values`), optional
        Handle positions ``(handle_times, handle_values)``, used by ``"free"`` and ``"aligned"``
        handles (a left handle must lie before its key in time, a right handle after).
    kind : str or sequence of str
        Handle kind of both sides, per key or for all: ``"free"``, ``"aligned"``, ``"vector"``,
        ``"auto"``, ``"auto_clamped"`` (the default).
    left_kind, right_kind : str or sequence of str, optional
        Override `kind` for one side.

    Notes
    -----
    Auto handles take the slope ``(δ_{k-1} + δ_k) / 2`` (mean of the neighbouring secant slopes)
    at a third of each interval; auto-clamped ones are flat at extrema and at the ends and limited
    to ``3 min(|δ|)`` elsewhere (no overshoot). Overlapping handles are scaled towards their keys
    so that time is monotonic along each segment; evaluation solves ``x(u) = t`` by bracketed
    Newton iteration. `handles` gives the handles as used.
    """

    def __init__(
        self,
        times: npt.ArrayLike,
        values: npt.ArrayLike,
        left: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
        right: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
        *,
        kind: str | Sequence[str] = "auto_clamped",
        left_kind: str | Sequence[str] | None = None,
        right_kind: str | Sequence[str] | None = None,
        extrapolate: Extrapolate = "clamp",
    ) -> None:
        t = _times(times)
        v, scalar = _values(values)
        k, d = v.shape

        def side(h: Any, what: str) -> tuple[np.ndarray, np.ndarray]:
            if h is None:
                return t.copy(), v.copy()
            if not isinstance(h, (tuple, list)) or len(h) != 2:
                raise ValueError(f"Expected `{what}` to be a pair (handle_times, handle_values).")
            ht = _real_array(h[0], f"{what}[0]")
            if ht.shape != (k,):
                raise ValueError(f"Expected `{what}[0]` to have shape ({k},), got {ht.shape}.")
            return ht, _like(h[1], f"{what}[1]", k, d)

        lt, lv = side(left, "left")
        rt, rv = side(right, "right")
        lk = _kinds(kind if left_kind is None else left_kind, "left_kind", k)
        rk = _kinds(kind if right_kind is None else right_kind, "right_kind", k)
        for h, names, what in ((left, lk, "left"), (right, rk, "right")):
            if h is None and any(n in ("free", "aligned") for n in names):
                raise ValueError(f"'free' and 'aligned' handles need positions: pass `{what}`=(times, values).")
        ext = _extrapolate(extrapolate)
        core = _marey.CurveCore.bezier(t, v, lt, lv, rt, rv, lk, rk, *ext)
        self._init(core, t, v, scalar, ext)

    @property
    def handles(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(left_times, left_values, right_times, right_values)`` as used (kinds resolved,
        overlaps clamped)."""
        lt, lv, rt, rv = self._core.handles()
        if not self._scalar:
            lv, rv = lv.reshape(-1, self.dim), rv.reshape(-1, self.dim)
        return lt, lv, rt, rv


class ArcLength:
    """A curve reparametrised by arc length: ``a(s, nu)`` for ``s`` in ``[0, a.length]``.

    The table integrates the speed ``|c'(t)|`` by adaptive Gauss-Legendre quadrature, breaking
    at the keys, to the absolute tolerance `tol` (in value units): `arc_length_at` and the length
    reached at `time_at` are within `tol` of exact, so the reparametrised curve has unit speed.

    Parameters
    ----------
    curve : Curve
        Any marey curve (vectors or scalars).
    tol : float
        Absolute tolerance on arc length.
    """

    def __init__(self, curve: Curve, tol: float = 1e-9) -> None:
        if not isinstance(curve, Curve):
            raise TypeError(f"Expected a marey curve, got {type(curve).__name__}.")
        self.curve = curve
        self._core = curve._core.arc_length(curve.times, float(tol))
        self.tol = float(tol)

    @property
    def length(self) -> float:
        """The total arc length over the curve's domain."""
        return float(self._core.length)

    @property
    def domain(self) -> tuple[float, float]:
        """``(0, length)``."""
        return 0.0, self.length

    def __call__(self, s: npt.ArrayLike, nu: int = 0) -> np.ndarray:
        """Position (nu=0), unit tangent (1) or curvature vector (2) at arc lengths `s`."""
        order = _nu(nu)
        sa = _real_array(s, "s")
        flat = np.ascontiguousarray(sa.reshape(-1))
        d = self._core.dim
        out = np.empty((flat.size, d), dtype=np.float64)
        self._core.evaluate(flat, order, out)
        return out.reshape(sa.shape) if self.curve._scalar else out.reshape(sa.shape + (d,))

    def time_at(self, s: npt.ArrayLike) -> np.ndarray:
        """The curve time at which the arc length from the start reaches `s`."""
        sa = _real_array(s, "s")
        flat = np.ascontiguousarray(sa.reshape(-1))
        out = np.empty(flat.size, dtype=np.float64)
        self._core.time_at(flat, out)
        return out.reshape(sa.shape)

    def arc_length_at(self, t: npt.ArrayLike) -> np.ndarray:
        """The arc length from the start of the domain to time `t`."""
        ta = _real_array(t, "t")
        flat = np.ascontiguousarray(ta.reshape(-1))
        out = np.empty(flat.size, dtype=np.float64)
        self._core.arc_length_at(flat, out)
        return out.reshape(ta.shape)


def arc_length(curve: Curve, tol: float = 1e-9) -> ArcLength:
    """The arc-length reparametrisation of `curve` (see `ArcLength`)."""
    return ArcLength(curve, tol)


def basis_matrix(name: str) -> np.ndarray:
    """The 4x4 cubic basis matrix ``M`` of ``"hermite"``, ``"bezier"``, ``"catmull_rom"`` or
    ``"b_spline"``, in the convention ``γ(u) = G @ M @ [1, u, u², u³]``: row ``j`` holds the power
    coefficients of geometry entry ``j`` (Hermite geometry ``[p, q, v, w]``).

    >>> basis_matrix("hermite")[1]
    array([ 0.,  0.,  3., -2.])
    """
    return np.array(_marey.basis_matrix(name), dtype=np.float64)


def basis_conversion(from_: str, to: str) -> np.ndarray:
    """The 4x4 matrix ``C = M_from @ inv(M_to)`` (exact inverses): the same segment has geometry
    ``G_to = G_from @ C`` in basis `to`."""
    return np.array(_marey.basis_conversion(from_, to), dtype=np.float64)
