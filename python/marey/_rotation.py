"""``marey.Rotation``: a drop-in for ``scipy.spatial.transform.Rotation`` (scipy 1.17).

A :class:`Rotation` holds a C-contiguous float64 ``(N, 4)`` array of unit quaternions in scalar-last
order ``(x, y, z, w)``, plus the leading batch shape (``()`` for a single rotation). Every numeric
step (normalising, converting, composing, rotating, averaging, aligning) is done by marey's Rust
engine through ``marey._marey``; this module checks shapes, broadcasts, converts degrees and writes
the error messages, which follow scipy's wording.

Conventions (as in scipy): quaternions are scalar-last unless ``scalar_first=True``; ``p * q``
applies ``q`` first (its matrix is ``P @ Q``); Euler sequences ``'XYZ'`` (upper case) are intrinsic,
``Rx @ Ry @ Rz``, and ``'xyz'`` (lower case) are extrinsic, ``Rz @ Ry @ Rx``; angles are radians
unless ``degrees=True``.

Where marey differs from scipy on purpose:

* non-finite quaternions, matrices, rotation vectors, Euler angles and vectors are rejected with a
  ``ValueError`` naming the (flat) index and value, instead of silently giving NaN rotations;
* the extras :meth:`Rotation.as_euler_continuous`, :meth:`Rotation.gimbal_lock`,
  :meth:`Rotation.make_continuous` and :meth:`Rotation.canonical` exist only here.
"""

from __future__ import annotations

import contextlib
import functools
import inspect
import itertools
import math
import re
import warnings
from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _marey

__all__ = ["Rotation"]

_F64 = np.float64
_GIMBAL_MSG = (
    "Gimbal lock detected. Setting third angle to zero since it is not possible to uniquely "
    "determine all angles."
)

Indexer = Any  # int, slice, Ellipsis, None, integer or boolean arrays, as numpy indexing


# ---- kernels ----------------------------------------------------------------------------------
# Thin wrappers over `marey._marey`: each takes and returns C-contiguous float64 row arrays.


def _empty(n: int, k: int) -> np.ndarray:
    return np.empty((n, k), dtype=_F64)


def _k_normalize(q: np.ndarray) -> np.ndarray:
    """Normalises the rows of an owned (N, 4) array in place."""
    _marey.normalize_quats(q)
    return q


def _k_compose(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    out = _empty(n, 4)
    if n:
        _marey.compose_quats(a, b, out)
    return out


def _k_convert(name: str, x: np.ndarray, k: int) -> np.ndarray:
    out = _empty(x.shape[0], k)
    getattr(_marey, name)(x, out)
    return out


_INDEX_RE = re.compile(r"at index (\d+)")


@contextlib.contextmanager
def _batch_position(shape: tuple[int, ...]):
    """Adds the N-D position to a kernel's "at index i" (a flat row index) for batches with more
    than one leading axis."""
    try:
        yield
    except ValueError as e:
        msg = str(e)
        m = _INDEX_RE.search(msg)
        if len(shape) < 2 or m is None or int(m.group(1)) >= math.prod(shape):
            raise
        pos = tuple(int(i) for i in np.unravel_index(int(m.group(1)), shape))
        raise ValueError(f"{msg} (position {pos} of batch shape {shape})") from None


# ---- input helpers ----------------------------------------------------------------------------


def _real_array(x: Any, name: str) -> np.ndarray:
    """`x` as a float64 array (any real dtype accepted, computed in float64 as scipy does)."""
    arr = np.asarray(x)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"Expected `{name}` to be an array of real numbers, got dtype {arr.dtype}.")
    return arr.astype(_F64, copy=False)


def _rows(arr: np.ndarray, k: int) -> np.ndarray:
    """C-contiguous float64 (N, k) view (or copy) of an array of shape (..., k)."""
    return np.ascontiguousarray(arr, dtype=_F64).reshape(-1, k)


def _owned_rows(arr: np.ndarray, k: int) -> np.ndarray:
    """A fresh C-contiguous float64 (N, k) copy of an array of shape (..., k)."""
    return np.array(arr, dtype=_F64, order="C", copy=True).reshape(-1, k)


def _broadcast_shapes(a: tuple[int, ...], b: tuple[int, ...]) -> tuple[int, ...] | None:
    if a == b or not b:
        return a
    if not a:
        return b
    try:
        return tuple(np.broadcast_shapes(a, b))
    except ValueError:
        return None


def _broadcast_rows(rows: np.ndarray, shape: tuple[int, ...], out_shape: tuple[int, ...]):
    """Rows laid out for a kernel over `out_shape`: as is, length 1 (the kernel broadcasts), or
    expanded."""
    n_out = math.prod(out_shape)
    if rows.shape[0] in (1, n_out):
        return rows
    k = rows.shape[1]
    expanded = np.broadcast_to(rows.reshape(shape + (k,)), out_shape + (k,))
    return np.ascontiguousarray(expanded).reshape(-1, k)


_AXES = "xyz"


def _check_seq_from(seq: str) -> tuple[str, int]:
    """Validates a 1- to 3-axis sequence like scipy's `from_euler`; returns it padded to 3 axes
    (the padding axes get zero angles, which compose exactly as the identity) and its length."""
    if seq in _SEQ3:  # fast path: the 24 valid 3-axis sequences
        return seq, 3
    if not isinstance(seq, str):
        raise TypeError(f"Expected `seq` to be a string, got {type(seq).__name__}.")
    n = len(seq)
    if n < 1 or n > 3:
        raise ValueError(
            "Expected axis specification to be a non-empty string of upto 3 characters, "
            f"got {seq}"
        )
    if not (all(c in "XYZ" for c in seq) or all(c in "xyz" for c in seq)):
        raise ValueError(
            f"Expected axes from `seq` to be from ['x', 'y', 'z'] or ['X', 'Y', 'Z'], got {seq}"
        )
    if any(seq[i] == seq[i + 1] for i in range(n - 1)):
        raise ValueError(f"Expected consecutive axes to be different, got {seq}")
    padded = seq
    upper = seq.isupper()
    while len(padded) < 3:
        last = padded[-1].lower()
        nxt = next(a for a in _AXES if a != last)
        padded += nxt.upper() if upper else nxt
    return padded, n


# The 24 valid 3-axis sequences (6 Tait-Bryan + 6 proper Euler, extrinsic and intrinsic).
_SEQ3 = frozenset(
    "".join(p)
    for axes in ("xyz", "XYZ")
    for p in itertools.product(axes, repeat=3)
    if p[0] != p[1] and p[1] != p[2]
)


def _check_seq_as(seq: str) -> str:
    """Validates a 3-axis sequence like scipy's `as_euler`."""
    if seq in _SEQ3:  # fast path: the 24 valid sequences
        return seq
    if not isinstance(seq, str):
        raise TypeError(f"Expected `seq` to be a string, got {type(seq).__name__}.")
    if len(seq) != 3:
        raise ValueError(f"Expected 3 axes, got {seq}.")
    if not (all(c in "XYZ" for c in seq) or all(c in "xyz" for c in seq)):
        raise ValueError(
            f"Expected axes from `seq` to be from ['x', 'y', 'z'] or ['X', 'Y', 'Z'], got {seq}"
        )
    if any(seq[i] == seq[i + 1] for i in range(2)):
        raise ValueError(f"Expected consecutive axes to be different, got {seq}")
    return seq


def _legacy_rng(func):
    """scipy's `rng` transition for `Rotation.random`: `rng=` by keyword goes through
    `np.random.default_rng`; a second positional argument or `random_state=` goes through the
    legacy `RandomState` rules (an int seeds a `RandomState`), exactly as scipy 1.17 does."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        if "random_state" in kwargs and "rng" in kwargs:
            raise TypeError("Rotation.random() got both `random_state` and `rng`.")
        if "random_state" in kwargs:
            gen = _check_random_state(kwargs.pop("random_state"))
        elif len(args) >= 2:
            gen = _check_random_state(args[1])
            args = args[:1] + args[2:]
        else:
            gen = np.random.default_rng(kwargs.pop("rng", None))
        return func(*args, rng=gen, **kwargs)

    sig = inspect.signature(func)
    params = list(sig.parameters.values())
    params.append(inspect.Parameter("random_state", inspect.Parameter.KEYWORD_ONLY, default=None))
    wrapper.__signature__ = sig.replace(parameters=params)  # type: ignore[attr-defined]
    return wrapper


def _check_random_state(seed: Any) -> np.random.Generator | np.random.RandomState:
    if seed is None or seed is np.random:
        return np.random.mtrand._rand
    if isinstance(seed, (int, np.integer)):
        return np.random.RandomState(seed)
    if isinstance(seed, (np.random.RandomState, np.random.Generator)):
        return seed
    raise ValueError(f"'{seed}' cannot be used to seed a numpy.random.RandomState instance")


class Rotation:
    """Rotations in 3 dimensions, computed by marey's Rust engine.

    A drop-in replacement for :class:`scipy.spatial.transform.Rotation` (scipy 1.17): the same
    constructors, methods, arguments, defaults, shapes and results (to rounding). Create rotations
    with the ``from_*`` class methods, not with the constructor.

    A `Rotation` is a single rotation (``single`` is True, ``shape == ()``) or an N-dimensional
    array of rotations with leading shape ``shape``; composition (``*``) and :meth:`apply`
    broadcast like numpy arrays.

    Parameters
    ----------
    quat : array_like, shape (..., 4)
        Quaternions, scalar-last ``(x, y, z, w)`` unless `scalar_first`.
    normalize : bool, optional
        Normalise the quaternions to unit norm (default True). With False they are stored as
        given: the caller guarantees unit norm.
    copy : bool, optional
        Ignored unless `normalize` is False: store a copy of `quat` (default True).
    scalar_first : bool, optional
        Whether `quat` is ``(w, x, y, z)``. Default False.

    Examples
    --------
    >>> import numpy as np
    >>> from marey import Rotation as R
    >>> r = R.from_euler("z", 90, degrees=True)
    >>> np.round(r.apply([1.0, 0.0, 0.0]), 12)
    array([0., 1., 0.])
    >>> round(float((r * r).magnitude()), 12)
    3.14159265359
    """

    _quat: np.ndarray
    _shape: tuple[int, ...]

    def __init__(
        self,
        quat: npt.ArrayLike,
        normalize: bool = True,
        copy: bool = True,
        scalar_first: bool = False,
    ) -> None:
        arr = _real_array(quat, "quat")
        if arr.ndim == 0 or arr.shape[-1] != 4:
            raise ValueError(f"Expected `quat` to have shape (..., 4), got {arr.shape}.")
        shape = arr.shape[:-1]
        if normalize or copy or scalar_first:
            rows = _owned_rows(arr, 4)
        else:
            rows = _rows(arr, 4)
        if scalar_first:
            rows = np.ascontiguousarray(rows[:, [1, 2, 3, 0]])
        if normalize:
            with _batch_position(shape):
                _k_normalize(rows)
        self._quat = rows
        self._shape = tuple(shape)

    @classmethod
    def _from_rows(cls, rows: np.ndarray, shape: tuple[int, ...]) -> Rotation:
        obj = cls.__new__(cls)
        obj._quat = rows
        obj._shape = tuple(shape)
        return obj

    # ---- properties ---------------------------------------------------------------------------

    @property
    def single(self) -> bool:
        """Whether this instance represents a single rotation."""
        return self._shape == ()

    @property
    def shape(self) -> tuple[int, ...]:
        """The shape of the rotation's leading dimensions (``()`` for a single rotation)."""
        return self._shape

    @property
    def _ishape(self) -> tuple[int, ...]:
        # scipy stores a single rotation as a (1, 4) array; some results (approx_equal, mean with
        # axis=()) and messages show that, so we reproduce it.
        return (1,) if self._shape == () else self._shape

    def _out(self, rows: np.ndarray, k: tuple[int, ...]) -> np.ndarray:
        return rows.reshape(self._shape + k)

    # ---- constructors -------------------------------------------------------------------------

    @staticmethod
    def from_quat(quat: npt.ArrayLike, *, scalar_first: bool = False) -> Rotation:
        """Initialize from quaternions.

        Parameters
        ----------
        quat : array_like, shape (..., 4)
            Quaternions (any non-zero norm; each is normalised), scalar-last ``(x, y, z, w)``
            unless `scalar_first`.
        scalar_first : bool, optional
            Whether the scalar component goes first. Default False.

        Returns
        -------
        rotation : Rotation
            Single if `quat` has shape (4,), else of shape ``quat.shape[:-1]``.

        Raises
        ------
        ValueError
            If the last axis is not 4 long, or a quaternion is zero or not finite (the message
            gives its flat index).

        Examples
        --------
        >>> from marey import Rotation as R
        >>> R.from_quat([0, 0, 1, 1]).as_quat()
        array([0.        , 0.        , 0.70710678, 0.70710678])
        """
        return Rotation(quat, normalize=True, scalar_first=scalar_first)

    @staticmethod
    def from_matrix(matrix: npt.ArrayLike, *, assume_valid: bool = False) -> Rotation:
        """Initialize from rotation matrices.

        Parameters
        ----------
        matrix : array_like, shape (..., 3, 3)
            Rotation matrices. Unless `assume_valid`, a matrix that is not orthogonal is replaced
            by the nearest rotation matrix (polar decomposition, as scipy's SVD does).
        assume_valid : bool, optional
            Skip the orthogonalisation: the caller guarantees proper rotation matrices.

        Returns
        -------
        rotation : Rotation
            Single if `matrix` has shape (3, 3).

        Raises
        ------
        ValueError
            On a wrong shape, a non-finite entry, or (unless `assume_valid`) a matrix whose
            determinant is not positive; the message names its flat index.

        Examples
        --------
        >>> import numpy as np
        >>> from marey import Rotation as R
        >>> np.round(R.from_matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]]).as_rotvec(), 8)
        array([0.        , 0.        , 1.57079633])
        """
        arr = _real_array(matrix, "matrix")
        if arr.ndim < 2 or arr.shape[-2:] != (3, 3):
            if arr.ndim <= 3:
                raise ValueError(
                    f"Expected `matrix` to have shape (3, 3) or (N, 3, 3), got {arr.shape}"
                )
            raise ValueError(f"Expected `matrix` to have shape (..., 3, 3), got {arr.shape}")
        shape = arr.shape[:-2]
        m = _rows(arr, 9)
        out = _empty(m.shape[0], 4)
        with _batch_position(shape):
            _marey.quats_from_matrices(m, out, bool(assume_valid))
        return Rotation._from_rows(out, shape)

    @staticmethod
    def _from_vec3(x: npt.ArrayLike, name: str, label: str, kernel: str, scale: float | None):
        arr = _real_array(x, name)
        if arr.ndim == 0 or arr.shape[-1] != 3:
            if arr.ndim <= 2:
                raise ValueError(
                    f"Expected `{label}` to have shape (3,) or (N, 3), got {arr.shape}"
                )
            raise ValueError(f"Expected `{label}` to have shape (..., 3), got {arr.shape}")
        if scale is not None:
            arr = arr * scale
        v = _rows(arr, 3)
        with _batch_position(arr.shape[:-1]):
            out = _k_convert(kernel, v, 4)
        return Rotation._from_rows(out, arr.shape[:-1])

    @staticmethod
    def from_rotvec(rotvec: npt.ArrayLike, degrees: bool = False) -> Rotation:
        """Initialize from rotation vectors.

        A rotation vector is the rotation axis times the angle (radians unless `degrees`).

        Parameters
        ----------
        rotvec : array_like, shape (..., 3)
            Rotation vectors.
        degrees : bool, optional
            Whether the magnitudes are in degrees. Default False.

        Returns
        -------
        rotation : Rotation
            Single if `rotvec` has shape (3,).

        Examples
        --------
        >>> import numpy as np
        >>> from marey import Rotation as R
        >>> R.from_rotvec([0, 0, np.pi / 2]).as_quat()
        array([0.        , 0.        , 0.70710678, 0.70710678])
        """
        return Rotation._from_vec3(
            rotvec, "rotvec", "rot_vec", "quats_from_rotvecs", np.pi / 180.0 if degrees else None
        )

    @staticmethod
    def from_mrp(mrp: npt.ArrayLike) -> Rotation:
        """Initialize from Modified Rodrigues Parameters (MRPs).

        An MRP is the rotation axis times ``tan(angle / 4)``.

        Parameters
        ----------
        mrp : array_like, shape (..., 3)
            MRPs.

        Returns
        -------
        rotation : Rotation
            Single if `mrp` has shape (3,).

        Examples
        --------
        >>> from marey import Rotation as R
        >>> R.from_mrp([0, 0, 1]).as_rotvec()
        array([0.        , 0.        , 3.14159265])
        """
        return Rotation._from_vec3(mrp, "mrp", "mrp", "quats_from_mrps", None)

    @staticmethod
    def from_euler(seq: str, angles: npt.ArrayLike, degrees: bool = False) -> Rotation:
        """Initialize from Euler angles.

        Parameters
        ----------
        seq : str
            1 to 3 characters from {'X', 'Y', 'Z'} (intrinsic) or {'x', 'y', 'z'} (extrinsic),
            no axis twice in a row. ``'XYZ'`` means ``Rx @ Ry @ Rz``; ``'xyz'`` means
            ``Rz @ Ry @ Rx``.
        angles : float or array_like, shape (..., len(seq))
            Euler angles, radians unless `degrees`. For a 1-axis `seq` a scalar is accepted.
        degrees : bool, optional
            Whether the angles are in degrees. Default False.

        Returns
        -------
        rotation : Rotation
            Single if `angles` is a scalar or has shape ``(len(seq),)``.

        Raises
        ------
        ValueError
            On an unknown sequence, a wrong last dimension, or a non-finite angle (its flat row
            index is given).

        Examples
        --------
        >>> import numpy as np
        >>> from marey import Rotation as R
        >>> r = R.from_euler("zyx", [90, 45, 30], degrees=True)
        >>> np.round(r.as_euler("zyx", degrees=True), 8)
        array([90., 45., 30.])
        """
        padded, n = _check_seq_from(seq)
        arr = _real_array(angles, "angles")
        if degrees:
            arr = arr * (np.pi / 180.0)
        arr = np.atleast_1d(arr)
        if arr.shape[-1] != n:
            raise ValueError(
                "Expected last dimension of `angles` to match number of sequence axes "
                f"specified, got {arr.shape[-1]}."
            )
        shape = arr.shape[:-1]
        if n < 3:
            full = np.zeros(shape + (3,), dtype=_F64)
            full[..., :n] = arr
            arr = full
        a = _rows(arr, 3)
        out = _empty(a.shape[0], 4)
        with _batch_position(shape):
            _marey.quats_from_euler(padded, a, out)
        return Rotation._from_rows(out, shape)

    @staticmethod
    def identity(num: int | None = None, *, shape: int | tuple[int, ...] | None = None) -> Rotation:
        """Get identity rotation(s).

        Parameters
        ----------
        num : int or None, optional
            Number of identity rotations; None (default) gives a single rotation.
        shape : int or tuple of ints, optional
            Leading shape of the identity rotations (instead of `num`).

        Returns
        -------
        identity : Rotation
        """
        if num is not None and shape is not None:
            raise ValueError("Only one of `num` or `shape` can be specified.")
        if shape is None:
            lead: tuple[int, ...] = () if num is None else (int(num),)
        elif isinstance(shape, (int, np.integer)):
            lead = (int(shape),)
        else:
            lead = tuple(int(s) for s in shape)
        n = math.prod(lead)
        q = np.zeros((n, 4), dtype=_F64)
        q[:, 3] = 1.0
        return Rotation._from_rows(q, lead)

    @staticmethod
    @_legacy_rng
    def random(
        num: int | None = None,
        rng: np.random.Generator | None = None,
        *,
        shape: int | tuple[int, ...] | None = None,
    ) -> Rotation:
        """Generate rotations uniformly distributed on SO(3).

        Draws exactly what scipy draws for the same `rng` (standard normal quaternions,
        normalised), so ``Rotation.random(5, rng=7)`` equals scipy's.

        Parameters
        ----------
        num : int or None, optional
            Number of rotations; None (default) gives a single rotation.
        rng : `numpy.random.Generator` or seed, optional
            Passed through `numpy.random.default_rng` when given by keyword. Given by position
            (or as ``random_state=``) it follows numpy's legacy `RandomState` rules, as in scipy.
        shape : int or tuple of ints, optional
            Leading shape of the rotations (instead of `num`).

        Returns
        -------
        random_rotation : Rotation
        """
        if num is not None and shape is not None:
            raise ValueError("Only one of `num` or `shape` can be specified.")
        if shape is None:
            size: tuple[int, ...] = (4,) if num is None else (int(num), 4)
        elif isinstance(shape, (int, np.integer)):
            size = (int(shape), 4)
        else:
            size = tuple(int(s) for s in shape) + (4,)
        sample = rng.normal(size=size)  # type: ignore[union-attr]
        return Rotation(sample, normalize=True, copy=False)

    @staticmethod
    def concatenate(rotations: Rotation | Iterable[Rotation]) -> Rotation:
        """Concatenate a sequence of `Rotation` objects along the first axis.

        Parameters
        ----------
        rotations : Rotation or sequence of Rotation
            Single rotations count as one.

        Returns
        -------
        concatenated : Rotation
        """
        if isinstance(rotations, Rotation):
            return Rotation(rotations.as_quat(), normalize=False, copy=True)
        rotations = list(rotations)
        if not all(isinstance(x, Rotation) for x in rotations):
            raise TypeError("input must contain Rotation objects only")
        quats = np.concatenate([np.atleast_2d(x.as_quat()) for x in rotations])
        return Rotation._from_rows(_owned_rows(quats, 4), quats.shape[:-1])

    @staticmethod
    def align_vectors(
        a: npt.ArrayLike,
        b: npt.ArrayLike,
        weights: npt.ArrayLike | None = None,
        return_sensitivity: bool = False,
    ) -> tuple[Rotation, float] | tuple[Rotation, float, np.ndarray]:
        """Estimate the rotation that best aligns vectors `b` to vectors `a`.

        Minimises ``1/2 sum_i w_i |a_i - C b_i|^2`` over rotations ``C`` (Kabsch / Wahba). With
        one vector pair, or one infinite weight (a primary vector), the primary pair is aligned
        exactly and the others best-fit about it, as in scipy.

        Parameters
        ----------
        a : array_like, shape (3,) or (N, 3)
            Vectors in the target frame.
        b : array_like, shape (3,) or (N, 3)
            Vectors in the source frame.
        weights : array_like, shape (N,), optional
            Non-negative weights; at most one may be infinite. Default: all ones.
        return_sensitivity : bool, optional
            Also return the sensitivity matrix (not available with an infinite weight or a single
            pair).

        Returns
        -------
        rotation : Rotation
            Single rotation ``C``.
        rssd : float
            Square root of the weighted sum of squared distances after alignment.
        sensitivity_matrix : ndarray, shape (3, 3)
            Only if `return_sensitivity`.
        """
        a_in = _real_array(a, "a")
        b_in = _real_array(b, "b")
        a2 = np.atleast_2d(a_in)
        b2 = np.atleast_2d(b_in)
        if a2.shape[-1] != 3:
            raise ValueError(f"Expected input `a` to have shape (3,) or (N, 3), got {a_in.shape}")
        if b2.shape[-1] != 3:
            raise ValueError(f"Expected input `b` to have shape (3,) or (N, 3), got {b_in.shape}")
        if a2.shape != b2.shape:
            raise ValueError(
                "Expected inputs `a` and `b` to have same shapes, got "
                f"{a_in.shape} and {b_in.shape} respectively."
            )
        if a2.ndim > 2:
            raise ValueError(
                "Expected inputs `a` and `b` to have shape (3,) or (N, 3), got "
                f"{a_in.shape} and {b_in.shape} respectively."
            )
        n = a2.shape[0]
        w: np.ndarray | None = None
        if weights is not None:
            w = _real_array(weights, "weights")
            if w.ndim != 1:
                raise ValueError(f"Expected `weights` to be 1 dimensional, got shape {w.shape}.")
            if w.shape[0] != n:
                raise ValueError(
                    "Expected `weights` to have number of values equal to number of input "
                    f"vectors, got {w.shape[0]} values and {n} vectors."
                )
            if np.any(w < 0):
                raise ValueError("`weights` may not contain negative values")
            n_inf = int(np.count_nonzero(np.isposinf(w)))
            if n_inf > 1:
                raise ValueError("Only one infinite weight is allowed")
        else:
            n_inf = 0
        if return_sensitivity and (n == 1 or n_inf == 1):
            raise ValueError(
                "Cannot return sensitivity matrix with an infinite weight or one vector pair"
            )
        quat, rssd, sensitivity = _marey.align_vectors(
            _rows(a2, 3), _rows(b2, 3), None if w is None else np.ascontiguousarray(w)
        )
        rot = Rotation._from_rows(np.asarray(quat, dtype=_F64).reshape(1, 4), ())
        if return_sensitivity:
            return rot, _F64(rssd), np.asarray(sensitivity).reshape(3, 3)
        return rot, _F64(rssd)

    # ---- representations ----------------------------------------------------------------------

    def as_quat(self, canonical: bool = False, *, scalar_first: bool = False) -> np.ndarray:
        """Represent as quaternions.

        Parameters
        ----------
        canonical : bool, optional
            Return the canonical quaternion of each rotation: ``w >= 0``, and where ``w == 0``
            the first non-zero of x, y, z positive. Default False (the stored sign).
        scalar_first : bool, optional
            Return ``(w, x, y, z)``. Default False: ``(x, y, z, w)``.

        Returns
        -------
        quat : ndarray, shape (..., 4)
            ``shape + (4,)``.
        """
        q = self._quat.copy()
        if canonical:
            _marey.canonicalize_quats(q)
        if scalar_first:
            q = q[:, [3, 0, 1, 2]]
        return self._out(q, (4,))

    def as_matrix(self) -> np.ndarray:
        """Represent as rotation matrices.

        Returns
        -------
        matrix : ndarray, shape (..., 3, 3)
            ``shape + (3, 3)``; ``matrix @ v`` rotates a column vector ``v``.
        """
        return self._out(_k_convert("quats_to_matrices", self._quat, 9), (3, 3))

    def as_rotvec(self, degrees: bool = False) -> np.ndarray:
        """Represent as rotation vectors (axis times angle, angle in ``[0, pi]``).

        Parameters
        ----------
        degrees : bool, optional
            Return magnitudes in degrees. Default False.

        Returns
        -------
        rotvec : ndarray, shape (..., 3)
        """
        v = _k_convert("quats_to_rotvecs", self._quat, 3)
        if degrees:
            v *= 180.0 / np.pi
        return self._out(v, (3,))

    def as_mrp(self) -> np.ndarray:
        """Represent as Modified Rodrigues Parameters (norm at most 1).

        Returns
        -------
        mrps : ndarray, shape (..., 3)
        """
        return self._out(_k_convert("quats_to_mrps", self._quat, 3), (3,))

    def _euler(self, seq: str, gimbal: bool) -> tuple[np.ndarray, np.ndarray | None]:
        out = _empty(self._quat.shape[0], 3)
        mask = np.empty(self._quat.shape[0], dtype=np.bool_) if gimbal else None
        _marey.quats_to_euler(seq, self._quat, out, mask)
        return out, mask

    def as_euler(
        self, seq: str, degrees: bool = False, *, suppress_warnings: bool = False
    ) -> np.ndarray:
        """Represent as Euler angles, with scipy's conventions.

        The first and third angles are in ``[-pi, pi]``; the second in ``[-pi/2, pi/2]`` for
        Tait-Bryan sequences (all axes different) and ``[0, pi]`` for proper Euler sequences
        (first axis == last). At gimbal lock (second angle within 1e-7 of its limits) the third
        angle is set to zero and a `UserWarning` is emitted unless `suppress_warnings`; see
        :meth:`gimbal_lock` for a per-rotation mask and :meth:`as_euler_continuous` for angles
        without 2-pi jumps along a sequence.

        Parameters
        ----------
        seq : str
            3 characters from {'X', 'Y', 'Z'} (intrinsic) or {'x', 'y', 'z'} (extrinsic).
        degrees : bool, optional
            Return degrees. Default False.
        suppress_warnings : bool, optional
            Do not warn about gimbal lock. Default False.

        Returns
        -------
        angles : ndarray, shape (..., 3)
        """
        seq = _check_seq_as(seq)
        out, mask = self._euler(seq, gimbal=not suppress_warnings)
        if mask is not None and mask.any():
            warnings.warn(_GIMBAL_MSG, UserWarning, stacklevel=2)
        if degrees:
            out *= 180.0 / np.pi
        return self._out(out, (3,))

    def as_euler_continuous(self, seq: str, degrees: bool = False) -> np.ndarray:
        """Euler angles without 2-pi jumps along the sequence (marey extra).

        The first rotation gets scipy's angles (:meth:`as_euler`); every later one, along the
        first axis of ``shape``, gets of all its equivalent triples (each angle shifted by
        multiples of 2 pi, and the second Euler solution) the one closest to its predecessor's.
        This is what animation curves need: the angles then change smoothly wherever the
        rotations do. Angles may leave scipy's ranges. No gimbal-lock warning is emitted (use
        :meth:`gimbal_lock`).

        Parameters
        ----------
        seq : str
            3 characters from {'X', 'Y', 'Z'} (intrinsic) or {'x', 'y', 'z'} (extrinsic).
        degrees : bool, optional
            Return degrees. Default False.

        Returns
        -------
        angles : ndarray, shape (..., 3)
            For an N-D rotation, each sequence along axis 0 is made continuous independently.

        Examples
        --------
        >>> import numpy as np
        >>> from marey import Rotation as R
        >>> r = R.from_euler("z", np.radians([170, 179, -179, -170])[:, None])
        >>> np.round(r.as_euler_continuous("zyx", degrees=True)[:, 0], 6)
        array([170., 179., 181., 190.])
        """
        seq = _check_seq_as(seq)
        out, _ = self._euler(seq, gimbal=False)
        if len(self._shape) >= 1 and out.shape[0] > 1:
            out = self._along_axis0(
                out, 3, lambda rows, groups: _marey.euler_make_continuous(seq, rows, groups)
            )
        if degrees:
            out *= 180.0 / np.pi
        return self._out(out, (3,))

    def _along_axis0(self, rows: np.ndarray, k: int, kernel) -> np.ndarray:
        """Runs an in-place sequence kernel along axis 0 of `shape`, one sequence per index of the
        other axes; returns the rows in the original order."""
        if len(self._shape) <= 1:
            kernel(rows, 1)
            return rows
        full = rows.reshape(self._shape + (k,))
        moved = np.ascontiguousarray(np.moveaxis(full, 0, -2))
        flat = moved.reshape(-1, k)
        kernel(flat, math.prod(self._shape[1:]))
        return np.ascontiguousarray(np.moveaxis(moved, -2, 0)).reshape(-1, k)

    def gimbal_lock(self, seq: str) -> np.ndarray:
        """Which rotations are at gimbal lock for Euler sequence `seq` (marey extra).

        A rotation is at gimbal lock when its second angle is within 1e-7 rad of 0 or pi
        (proper Euler) or of +-pi/2 (Tait-Bryan): exactly where :meth:`as_euler` warns and sets
        the third angle to zero.

        Parameters
        ----------
        seq : str
            3 characters from {'X', 'Y', 'Z'} (intrinsic) or {'x', 'y', 'z'} (extrinsic).

        Returns
        -------
        mask : ndarray of bool, shape ``shape`` (a numpy bool scalar for a single rotation)

        Examples
        --------
        >>> from marey import Rotation as R
        >>> R.from_euler("xyz", [[0, 90, 0], [0, 45, 0]], degrees=True).gimbal_lock("xyz")
        array([ True, False])
        """
        seq = _check_seq_as(seq)
        _, mask = self._euler(seq, gimbal=True)
        assert mask is not None
        if self.single:
            return mask[0]
        return mask.reshape(self._shape)

    def make_continuous(self) -> Rotation:
        """The same rotations with quaternion signs made continuous (marey extra).

        Along the first axis of ``shape``, each quaternion is negated (same rotation) when its dot
        product with the previous one is negative, so that the sequence stays in one hemisphere,
        as interpolation of animation keys needs.

        Returns
        -------
        rotation : Rotation
        """
        q = self._quat.copy()
        if len(self._shape) >= 1 and q.shape[0] > 1:
            q = self._along_axis0(q, 4, _marey.make_hemisphere_continuous)
        return Rotation._from_rows(q, self._shape)

    def canonical(self) -> Rotation:
        """The same rotations stored as canonical quaternions (marey extra).

        Canonical: ``w >= 0``, and where ``w == 0`` the first non-zero of x, y, z is positive
        (``as_quat(canonical=True)``).

        Returns
        -------
        rotation : Rotation
        """
        q = self._quat.copy()
        _marey.canonicalize_quats(q)
        return Rotation._from_rows(q, self._shape)

    # ---- operations ---------------------------------------------------------------------------

    def apply(self, vectors: npt.ArrayLike, inverse: bool = False) -> np.ndarray:
        """Apply the rotation(s) to vectors.

        Rotations and vectors broadcast like numpy arrays: the result has shape
        ``broadcast(shape, vectors.shape[:-1]) + (3,)``.

        Parameters
        ----------
        vectors : array_like, shape (..., 3)
        inverse : bool, optional
            Apply the inverse rotation(s). Default False.

        Returns
        -------
        rotated_vectors : ndarray, shape (..., 3)
        """
        arr = _real_array(vectors, "vectors")
        if arr.ndim == 0 or arr.shape[-1] != 3:
            raise ValueError(f"Expected input of shape (..., 3), got {arr.shape}.")
        vshape = arr.shape[:-1]
        out_shape = _broadcast_shapes(self._shape, vshape)
        if out_shape is None:
            if len(self._ishape) <= 1 and len(vshape) <= 1:
                m = vshape[0] if vshape else 1
                msg = f"Cannot broadcast {self._ishape[0]} rotations to {m} vectors."
            else:
                msg = f"Cannot broadcast {self._ishape} rotations to {vshape} vectors."
            raise ValueError(msg)
        n = math.prod(out_shape)
        out = _empty(n, 3)
        if n:
            q = _broadcast_rows(self._quat, self._shape, out_shape)
            v = _broadcast_rows(_rows(arr, 3), vshape, out_shape)
            _marey.rotate_vectors(q, v, out, bool(inverse))
        return out.reshape(out_shape + (3,))

    def __mul__(self, other: Rotation) -> Rotation:
        """Compose rotations: ``(p * q).apply(v) == p.apply(q.apply(v))``.

        Shapes broadcast like numpy arrays; the product of two single rotations is single.
        """
        if not isinstance(other, Rotation):
            return NotImplemented
        out_shape = _broadcast_shapes(self._ishape, other._ishape)
        if out_shape is None:
            raise ValueError(
                f"Cannot broadcast {self._ishape} rotations in first to {other._ishape} rotations "
                "in second object."
            )
        n = math.prod(out_shape)
        a = _broadcast_rows(self._quat, self._ishape, out_shape)
        b = _broadcast_rows(other._quat, other._ishape, out_shape)
        q = _k_compose(a, b, n)
        _k_normalize(q)
        if self.single and other.single:
            out_shape = ()
        return Rotation._from_rows(q, out_shape)

    def __pow__(self, n: float | npt.ArrayLike, modulus: None = None) -> Rotation:
        """Compose the rotation with itself `n` times (any real `n`: the angle is scaled by `n`).

        ``n == 1`` returns a copy, ``n == -1`` the inverse and ``n == 0`` the identity; otherwise
        the result is the rotation about the same axis by ``n`` times the angle in ``[0, pi]``.
        """
        if modulus is not None:
            raise NotImplementedError("modulus not supported")
        arr = _real_array(n, "n")
        if arr.shape == (1,):
            arr = arr[0]
        elif arr.ndim != 0:
            raise ValueError("Array exponent must be a scalar")
        p = float(arr)
        if p == 0:
            return Rotation.identity(shape=self._shape)
        if p == -1:
            return self.inv()
        if p == 1:
            return Rotation._from_rows(self._quat.copy(), self._shape)
        out = _empty(self._quat.shape[0], 4)
        _marey.pow_quats(self._quat, p, out)
        return Rotation._from_rows(out, self._shape)

    def inv(self) -> Rotation:
        """Invert the rotation(s) (conjugate quaternions; the sign of ``w`` is kept)."""
        q = self._quat.copy()
        q[:, :3] *= -1.0
        return Rotation._from_rows(q, self._shape)

    def magnitude(self) -> np.ndarray:
        """The rotation angles, in ``[0, pi]`` radians.

        Returns
        -------
        magnitude : ndarray, shape ``shape`` (a numpy float64 for a single rotation)
        """
        out = np.empty(self._quat.shape[0], dtype=_F64)
        _marey.magnitudes(self._quat, out)
        if self.single:
            return out[0]
        return out.reshape(self._shape)

    def approx_equal(
        self, other: Rotation, atol: float | None = None, degrees: bool = False
    ) -> np.ndarray:
        """Whether `other` is within angle `atol` of this rotation, element-wise (broadcasting).

        Parameters
        ----------
        other : Rotation
        atol : float, optional
            Tolerance on the angle between the rotations; default 1e-8 radians.
        degrees : bool, optional
            Whether `atol` is in degrees (warns and uses 1e-8 rad if `atol` is None).

        Returns
        -------
        approx_equal : ndarray of bool
            Of the broadcast shape, where a single rotation counts as shape (1,) (as in scipy).
        """
        if not isinstance(other, Rotation):
            raise TypeError(f"Expected `other` to be a Rotation, got {type(other).__name__}.")
        if atol is None:
            if degrees:
                warnings.warn(
                    "atol must be set to use the degrees flag, defaulting to 1e-8 radians.",
                    stacklevel=2,
                )
            atol = 1e-8
        elif degrees:
            atol = atol * (np.pi / 180.0)
        out_shape = _broadcast_shapes(self._ishape, other._ishape)
        if out_shape is None:
            if len(self._ishape) == 1 and len(other._ishape) == 1:
                a, b = self._ishape[0], other._ishape[0]
            else:
                a, b = self._ishape, other._ishape  # type: ignore[assignment]
            raise ValueError(
                f"Expected broadcastable shapes in both rotations, got {a} rotations in first "
                f"and {b} rotations in second object."
            )
        n = math.prod(out_shape)
        inv = self._quat.copy()
        inv[:, :3] *= -1.0
        d = _k_compose(
            _broadcast_rows(other._quat, other._ishape, out_shape),
            _broadcast_rows(inv, self._ishape, out_shape),
            n,
        )
        ang = np.empty(n, dtype=_F64)
        if n:
            _marey.magnitudes(d, ang)
        return (ang < atol).reshape(out_shape)

    def mean(
        self,
        weights: npt.ArrayLike | None = None,
        axis: None | int | tuple[int, ...] = None,
    ) -> Rotation:
        """The weighted chordal L2 mean of the rotations.

        The rotation ``M`` minimising ``sum_i w_i ||A_i - M||_F^2`` over the rotation matrices
        ``A_i`` (the eigenvector of the largest eigenvalue of ``sum_i w_i q_i q_i^T``).

        Parameters
        ----------
        weights : array_like, optional
            Non-negative weights, broadcastable to ``shape`` (for 1-D rotations: shape (N,)).
        axis : None, int or tuple of ints, optional
            Axes of ``shape`` to average over; default all (a single rotation results).

        Returns
        -------
        mean : Rotation
        """
        ishape = self._ishape
        nd = len(ishape)
        if ishape[0] == 0:
            raise ValueError("Mean of an empty rotation set is undefined.")
        if axis is None:
            axes: tuple[int, ...] = tuple(range(nd))
        elif isinstance(axis, (int, np.integer)):
            axes = (int(axis),)
        elif isinstance(axis, tuple):
            axes = tuple(int(a) for a in axis)
        else:
            raise ValueError("`axis` must be None, int, or tuple of ints.")
        if axes != () and (min(axes) < -nd or max(axes) > nd - 1):
            raise ValueError(f"axis {axes} is out of bounds for rotation with shape {ishape}.")
        axes = tuple(sorted({a % nd for a in axes}))
        w: np.ndarray | None = None
        if weights is not None:
            w = _real_array(weights, "weights")
            if nd == 1:
                if w.ndim != 1:
                    raise ValueError(f"Expected `weights` to be 1 dimensional, got {w.shape}.")
                if w.shape[0] != ishape[0]:
                    raise ValueError(
                        "Expected `weights` to have number of values equal to number of "
                        f"rotations, got {w.shape[0]} values and {ishape[0]} rotations."
                    )
            if np.any(w < 0):
                raise ValueError("`weights` must be non-negative.")
            if nd > 1 and _broadcast_shapes(ishape, w.shape) != ishape:
                raise ValueError(
                    "Expected `weights` to be broadcastable to rotation shape, got shape "
                    f"{w.shape} for {ishape} rotations."
                )
            w = np.broadcast_to(w, ishape)
        keep = tuple(i for i in range(nd) if i not in axes)
        order = keep + axes
        kshape = tuple(ishape[i] for i in keep)
        groups = math.prod(kshape)
        q = self._quat.reshape(ishape + (4,))
        if order != tuple(range(nd)):
            q = np.transpose(q, order + (nd,))
            if w is not None:
                w = np.transpose(w, order)
        q = _rows(q, 4)
        wr = None if w is None else np.ascontiguousarray(w, dtype=_F64).reshape(-1)
        out = _empty(groups, 4)
        if groups:
            _marey.mean_quats(q, wr, out)
        return Rotation._from_rows(out, kshape)

    # ---- container protocol -------------------------------------------------------------------

    def __getitem__(self, indexer: Indexer) -> Rotation:
        """Extract rotation(s) at the given index (numpy indexing of the leading axes, applied as
        ``quat[indexer, ...]`` exactly as scipy does)."""
        if self.single:
            raise TypeError("Single rotation is not subscriptable.")
        sub = self._quat.reshape(self._shape + (4,))[indexer, ...]
        return Rotation._from_rows(_owned_rows(sub, 4), sub.shape[:-1])

    def __setitem__(self, indexer: Indexer, value: Rotation) -> None:
        """Replace rotation(s) at the given index by those of `value` (numpy broadcasting)."""
        if self.single:
            raise TypeError("Single rotation is not subscriptable.")
        if not isinstance(value, Rotation):
            raise TypeError("value must be a Rotation object")
        view = self._quat.reshape(self._shape + (4,))
        view[indexer, ...] = value.as_quat()

    def __len__(self) -> int:
        """Number of rotations along the first axis; TypeError for a single rotation."""
        if self.single:
            raise TypeError("Single rotation has no len().")
        return self._shape[0]

    def __bool__(self) -> bool:
        """Always True (a Rotation of length 0 included), as in scipy."""
        return True

    def __iter__(self) -> Iterator[Rotation]:
        """Iterate over the first axis; TypeError (on first use) for a single rotation."""
        if self.single:
            raise TypeError("Single rotation is not iterable.")
        full = self._quat.reshape(self._shape + (4,))
        for i in range(self._shape[0]):
            sub = full[i]
            yield Rotation._from_rows(_owned_rows(sub, 4), sub.shape[:-1])

    def __repr__(self) -> str:
        m = f"{self.as_matrix()!r}".splitlines()
        m[1:] = [" " * 21 + line for line in m[1:]]
        return "Rotation.from_matrix(" + "\n".join(m) + ")"

    def __getstate__(self) -> tuple[np.ndarray, bool]:
        return (self._quat.reshape(self._ishape + (4,)).copy(), self.single)

    def __setstate__(self, state: tuple[np.ndarray, bool]) -> None:
        quat, single = state
        arr = np.asarray(quat, dtype=_F64)
        self._quat = _owned_rows(arr, 4)
        self._shape = () if single else tuple(arr.shape[:-1])
