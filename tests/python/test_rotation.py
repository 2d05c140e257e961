"""marey.Rotation against scipy 1.17's Rotation (the reference), to 1e-12 in float64."""

from __future__ import annotations

import copy
import itertools
import pickle
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.spatial.transform import Rotation as SR

import marey
from marey import Rotation as R

TOL = 1e-12
SEQS = [
    "".join(p) for p in itertools.permutations("xyz", 3)
] + ["xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]
SEQS = SEQS + [s.upper() for s in SEQS]
assert len(SEQS) == 24
SHAPES = [(), (7,), (2, 3)]


def rand_quat(rng, shape):
    return rng.normal(size=shape + (4,))


def both_from_quat(q):
    return R.from_quat(q), SR.from_quat(q)


def close(a, b, tol=TOL):
    a = np.asarray(a)
    b = np.asarray(b)
    assert a.shape == b.shape, (a.shape, b.shape)
    np.testing.assert_allclose(a, b, rtol=0, atol=tol)


def same_rotation(a, b, tol=TOL):
    """Quaternions equal up to sign (the same rotations)."""
    qa = np.asarray(a.as_quat())
    qb = np.asarray(b.as_quat())
    assert qa.shape == qb.shape
    qa = qa.reshape(-1, 4)
    qb = qb.reshape(-1, 4)
    s = np.sign(np.sum(qa * qb, axis=-1))
    s[s == 0] = 1
    np.testing.assert_allclose(qa, qb * s[:, None], rtol=0, atol=tol)


def angles_close(a, b, tol=TOL):
    """Angles equal modulo 2 pi."""
    d = np.asarray(a) - np.asarray(b)
    d = (d + np.pi) % (2 * np.pi) - np.pi
    assert np.all(np.abs(d) <= tol), np.abs(d).max()


# ---- quaternions ------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("scalar_first", [False, True])
def test_from_as_quat(shape, scalar_first):
    rng = np.random.default_rng(1)
    q = rand_quat(rng, shape)
    m = R.from_quat(q, scalar_first=scalar_first)
    s = SR.from_quat(q, scalar_first=scalar_first)
    assert m.shape == s.shape and m.single == s.single
    for canonical in (False, True):
        for sf in (False, True):
            close(m.as_quat(canonical, scalar_first=sf), s.as_quat(canonical, scalar_first=sf))


def test_constructor_matches_scipy():
    rng = np.random.default_rng(2)
    q = rand_quat(rng, (5,))
    close(R(q).as_quat(), SR(q).as_quat())
    close(R(q, scalar_first=True).as_quat(), SR(q, scalar_first=True).as_quat())
    u = q / np.linalg.norm(q, axis=1, keepdims=True)
    close(R(u, normalize=False).as_quat(), u)
    close(R(u, normalize=False, copy=False).as_quat(), u)


def test_canonical_ties():
    q = np.array(
        [[1, 2, 3, -4], [-1, 2, 3, 0], [0, -2, 3, 0], [0, 0, -3, 0], [0, 0, 3, 0], [1, 0, 0, 0]],
        dtype=float,
    )
    m, s = both_from_quat(q)
    close(m.as_quat(canonical=True), s.as_quat(canonical=True))
    close(m.canonical().as_quat(), s.as_quat(canonical=True))


def test_float32_and_int_input():
    rng = np.random.default_rng(3)
    q = rand_quat(rng, (6,)).astype(np.float32)
    m, s = both_from_quat(q)
    assert m.as_quat().dtype == np.float64
    close(m.as_quat(), s.as_quat())
    v = rng.normal(size=(6, 3)).astype(np.float32)
    close(m.apply(v), s.apply(v))
    close(R.from_rotvec(v).as_quat(), SR.from_rotvec(v).as_quat())
    close(R.from_euler("xyz", v).as_quat(), SR.from_euler("xyz", v).as_quat())
    mat = s.as_matrix().astype(np.float32)
    same_rotation(R.from_matrix(mat), SR.from_matrix(mat))
    close(R.from_quat([0, 0, 1, 1]).as_quat(), SR.from_quat([0, 0, 1, 1]).as_quat())


# ---- matrices ---------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", SHAPES)
def test_as_matrix(shape):
    rng = np.random.default_rng(4)
    m, s = both_from_quat(rand_quat(rng, shape))
    close(m.as_matrix(), s.as_matrix())


@pytest.mark.parametrize("shape", SHAPES)
def test_from_matrix_orthogonal(shape):
    rng = np.random.default_rng(5)
    mats = SR.from_quat(rand_quat(rng, shape)).as_matrix()
    for assume_valid in (False, True):
        m = R.from_matrix(mats, assume_valid=assume_valid)
        s = SR.from_matrix(mats, assume_valid=assume_valid)
        assert m.shape == s.shape
        same_rotation(m, s)
        close(m.as_quat(), s.as_quat())


def test_from_matrix_special_cases():
    # each branch of the trace/diagonal choice, the identity and half turns
    mats = np.array(
        [
            np.eye(3),
            np.diag([1.0, -1, -1]),
            np.diag([-1.0, 1, -1]),
            np.diag([-1.0, -1, 1]),
            [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
            [[0, 1, 0], [1, 0, 0], [0, 0, -1]],
        ]
    )
    for av in (False, True):
        close(R.from_matrix(mats, assume_valid=av).as_quat(), SR.from_matrix(mats, assume_valid=av).as_quat())


def test_from_matrix_non_orthogonal():
    rng = np.random.default_rng(6)
    mats = SR.random(50, rng=rng).as_matrix() + rng.normal(scale=0.2, size=(50, 3, 3))
    mats = mats[np.linalg.det(mats) > 0]
    same_rotation(R.from_matrix(mats), SR.from_matrix(mats), tol=1e-11)
    # scaled rotation matrices
    sc = SR.random(10, rng=rng).as_matrix() * rng.uniform(0.5, 3, size=(10, 1, 1))
    same_rotation(R.from_matrix(sc), SR.from_matrix(sc))
    # slightly off orthogonal (inside and outside scipy's 1e-12 Gram tolerance)
    base = SR.random(10, rng=rng).as_matrix()
    for eps in (1e-14, 1e-10, 1e-6):
        x = base + eps * rng.normal(size=base.shape)
        same_rotation(R.from_matrix(x), SR.from_matrix(x))


def test_from_matrix_errors():
    with pytest.raises(ValueError, match=r"shape \(3, 3\) or \(N, 3, 3\), got \(5, 4\)"):
        R.from_matrix(np.zeros((5, 4)))
    bad = np.stack([np.eye(3), np.eye(3), np.diag([1.0, 1, -1])])
    with pytest.raises(ValueError, match="index 2"):
        R.from_matrix(bad)
    with pytest.raises(ValueError, match="index 1"):
        R.from_matrix(np.stack([np.eye(3), np.zeros((3, 3))]))
    nan = np.stack([np.eye(3), np.eye(3)])
    nan[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="index 1"):
        R.from_matrix(nan)
    with pytest.raises(ValueError):
        R.from_matrix(nan, assume_valid=True)


# ---- rotation vectors and MRPs ------------------------------------------------------------------


def rotvecs(rng, shape):
    v = rng.normal(size=shape + (3,))
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    flat = v.reshape(-1, 3)
    # angles spread over [0, pi], including tiny and near-pi ones
    angles = np.concatenate([[0.0, 1e-9, 1e-4, 9.99e-4, 1.001e-3, np.pi - 1e-9, np.pi, 2.5 * np.pi],
                             rng.uniform(0, np.pi, size=max(flat.shape[0] - 8, 0))])[: flat.shape[0]]
    return (v / n * angles.reshape(n.shape) if flat.shape[0] > 1 else v)


@pytest.mark.parametrize("shape", [(), (20,), (4, 5)])
@pytest.mark.parametrize("degrees", [False, True])
def test_rotvec(shape, degrees):
    rng = np.random.default_rng(7)
    v = rotvecs(rng, shape)
    if degrees:
        v = np.degrees(v)
    m = R.from_rotvec(v, degrees=degrees)
    s = SR.from_rotvec(v, degrees=degrees)
    assert m.shape == s.shape
    close(m.as_quat(), s.as_quat())
    tol = 1e-10 if degrees else TOL
    close(m.as_rotvec(degrees=degrees), s.as_rotvec(degrees=degrees), tol)


@pytest.mark.parametrize("shape", [(), (20,), (4, 5)])
def test_mrp(shape):
    rng = np.random.default_rng(8)
    q = rand_quat(rng, shape)
    m, s = both_from_quat(q)
    close(m.as_mrp(), s.as_mrp())
    p = rng.normal(size=shape + (3,)) * 2
    close(R.from_mrp(p).as_quat(), SR.from_mrp(p).as_quat())


def test_near_pi_and_antipodal():
    rng = np.random.default_rng(9)
    axis = rng.normal(size=(10, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    for eps in (0.0, 1e-12, 1e-8, 1e-4):
        # w close to 0 from either side: the two signs of an (almost) half turn
        w = np.full((10, 1), eps)
        for sign in (1, -1):
            q = np.hstack([axis * np.sqrt(1 - eps**2), sign * w])
            m, s = both_from_quat(q)
            close(m.as_rotvec(), s.as_rotvec())
            close(m.as_mrp(), s.as_mrp())
            close(m.magnitude(), s.magnitude())
            close(m.as_quat(canonical=True), s.as_quat(canonical=True))
    # composition of nearly antipodal quaternions: q * (-q^-1 + tiny)
    q = rand_quat(rng, (10,))
    p = -q + 1e-9 * rng.normal(size=q.shape)
    m1, s1 = both_from_quat(q)
    m2, s2 = both_from_quat(p)
    close((m1 * m2.inv()).as_quat(), (s1 * s2.inv()).as_quat())
    close((m1 * m2.inv()).magnitude(), (s1 * s2.inv()).magnitude())
    close(m1.approx_equal(m2, atol=1e-6), s1.approx_equal(s2, atol=1e-6))


# ---- Euler angles -----------------------------------------------------------------------------


def euler_angles(rng, seq, n):
    a = rng.uniform(-np.pi, np.pi, size=(n, 3))
    if seq[0].lower() == seq[2].lower():
        a[:, 1] = rng.uniform(0, np.pi, size=n)
    else:
        a[:, 1] = rng.uniform(-np.pi / 2, np.pi / 2, size=n)
    return a


@pytest.mark.parametrize("seq", SEQS)
def test_from_euler(seq):
    rng = np.random.default_rng(10)
    a = rng.uniform(-4, 4, size=(50, 3))
    close(R.from_euler(seq, a).as_quat(), SR.from_euler(seq, a).as_quat())
    close(R.from_euler(seq, np.degrees(a), degrees=True).as_quat(),
          SR.from_euler(seq, np.degrees(a), degrees=True).as_quat())
    a23 = a[:6].reshape(2, 3, 3)
    m, s = R.from_euler(seq, a23), SR.from_euler(seq, a23)
    assert m.shape == s.shape == (2, 3)
    close(m.as_quat(), s.as_quat())
    m, s = R.from_euler(seq, a[0]), SR.from_euler(seq, a[0])
    assert m.single and s.single
    close(m.as_quat(), s.as_quat())


@pytest.mark.parametrize("seq", ["x", "Y", "zx", "XY", "yz", "ZX"])
def test_from_euler_short_sequences(seq):
    rng = np.random.default_rng(11)
    n = len(seq)
    a = rng.uniform(-4, 4, size=(9, n))
    close(R.from_euler(seq, a).as_quat(), SR.from_euler(seq, a).as_quat())
    close(R.from_euler(seq, a[0]).as_quat(), SR.from_euler(seq, a[0]).as_quat())
    if n == 1:
        m, s = R.from_euler(seq, 0.3), SR.from_euler(seq, 0.3)
        assert m.single and s.single
        close(m.as_quat(), s.as_quat())
        m, s = R.from_euler(seq, [[0.3], [0.4]]), SR.from_euler(seq, [[0.3], [0.4]])
        assert m.shape == s.shape == (2,)


@pytest.mark.parametrize("seq", SEQS)
@pytest.mark.parametrize("shape", SHAPES)
def test_as_euler(seq, shape):
    rng = np.random.default_rng(12)
    m, s = both_from_quat(rand_quat(rng, shape))
    close(m.as_euler(seq), s.as_euler(seq))
    close(m.as_euler(seq, degrees=True), s.as_euler(seq, degrees=True), 1e-10)


@pytest.mark.parametrize("seq", SEQS)
def test_as_euler_round_trip(seq):
    rng = np.random.default_rng(13)
    a = euler_angles(rng, seq, 100)
    m = R.from_euler(seq, a)
    close(m.as_euler(seq), a, 1e-11)
    close(m.as_euler(seq), SR.from_euler(seq, a).as_euler(seq))


def gimbal_angles(seq, offsets):
    """Angles with the second angle at and near both gimbal-lock values."""
    proper = seq[0].lower() == seq[2].lower()
    locks = [0.0, np.pi] if proper else [-np.pi / 2, np.pi / 2]
    rows = []
    rng = np.random.default_rng(14)
    for lock in locks:
        for off in offsets:
            for sgn in (1, -1):
                second = lock + sgn * off
                if proper and not 0 <= second <= np.pi:
                    continue
                if not proper and abs(second) > np.pi / 2:
                    continue
                a, c = rng.uniform(-3, 3, size=2)
                rows.append([a, second, c])
    return np.array(rows)


@pytest.mark.parametrize("seq", SEQS)
def test_as_euler_gimbal_lock(seq):
    # exactly at lock: scipy's convention fixes every angle (third = 0); compare angles exactly
    at = gimbal_angles(seq, [0.0])
    q = SR.from_euler(seq, at).as_quat()
    m, s = both_from_quat(q)
    with pytest.warns(UserWarning, match="Gimbal lock detected"):
        me = m.as_euler(seq)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        se = s.as_euler(seq)
    angles_close(me, se, 1e-9)
    same_rotation(R.from_euler(seq, me), SR.from_euler(seq, se), 1e-9)
    assert np.all(m.gimbal_lock(seq))
    assert np.all(me[:, 2] == 0)  # scipy zeroes the last angle, intrinsic or extrinsic
    # near lock: inside and outside scipy's 1e-7 window; angles are ill-conditioned there, so
    # compare the rotations they give (and the angle where it is well determined)
    near = gimbal_angles(seq, [1e-9, 5e-8, 2e-7, 1e-6, 1e-4])
    q = SR.from_euler(seq, near).as_quat()
    m, s = both_from_quat(q)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        me = m.as_euler(seq)
        se = s.as_euler(seq)
    # inside the window both libraries drop the third angle (an O(offset) approximation)
    same_rotation(R.from_euler(seq, me), SR.from_euler(seq, se), 1e-9)
    angles_close(me[:, 1], se[:, 1], 1e-9)
    mask = m.gimbal_lock(seq)
    same_rotation(R.from_euler(seq, me[~mask]), SR.from_quat(q[~mask]), 1e-9)
    # the mask matches scipy's warning, sample by sample
    for i in range(len(q)):
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            SR.from_quat(q[i]).as_euler(seq)
        assert bool(mask[i]) == any("Gimbal" in str(x.message) for x in w), (i, near[i])


def test_as_euler_warning_suppressed():
    r = R.from_euler("xyz", [0.1, np.pi / 2, 0.2])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r.as_euler("xyz", suppress_warnings=True)
        R.from_euler("xyz", [0.1, 0.3, 0.2]).as_euler("xyz")
    with pytest.warns(UserWarning) as rec:
        r.as_euler("xyz")
    assert rec[0].filename == __file__  # stacklevel points at the caller, as in scipy
    assert r.gimbal_lock("xyz") and isinstance(r.gimbal_lock("xyz"), np.bool_)


# ---- marey's Euler extras ---------------------------------------------------------------------


@pytest.mark.parametrize("seq", SEQS)
def test_as_euler_continuous(seq):
    rng = np.random.default_rng(15)
    # a smooth path that wraps around +-pi several times and passes gimbal lock
    t = np.linspace(0, 1, 400)
    a = np.stack([7 * np.sin(3 * t), 2.5 * np.sin(5 * t), -9 * t], axis=1)
    r = R.from_euler(seq, a)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c = r.as_euler_continuous(seq)
    assert c.shape == (400, 3)
    same_rotation(R.from_euler(seq, c), r, 1e-9)
    close(c[0], r[0].as_euler(seq, suppress_warnings=True))
    assert np.abs(np.diff(c, axis=0)).max() < 0.5
    cd = r.as_euler_continuous(seq, degrees=True)
    close(cd, np.degrees(c), 1e-9)
    # N-D: continuity along axis 0, each column separately
    r2 = R.from_quat(np.stack([r.as_quat(), r.inv().as_quat()], axis=1))
    c2 = r2.as_euler_continuous(seq)
    close(c2[:, 0], c)
    close(c2[:, 1], r.inv().as_euler_continuous(seq))
    del rng


def test_gimbal_lock_mask_shapes():
    r = R.from_euler("xyz", [[[0, 90, 0], [0, 45, 0], [10, -90, 3]]], degrees=True)
    assert r.gimbal_lock("xyz").tolist() == [[True, False, True]]
    assert r.gimbal_lock("XYZ").shape == (1, 3)
    assert r.gimbal_lock("zxz").tolist() == [[False, False, False]]


def test_make_continuous():
    rng = np.random.default_rng(16)
    q = SR.from_rotvec(np.linspace(0, 1, 50)[:, None] * [0, 0, 20]).as_quat()
    q *= rng.choice([-1.0, 1.0], size=(50, 1))
    r = R.from_quat(q)
    c = r.make_continuous()
    same_rotation(c, r)
    cq = c.as_quat()
    assert np.all(np.sum(cq[1:] * cq[:-1], axis=1) >= 0)
    close(cq[0], q[0])
    r2 = R.from_quat(np.stack([q, -q], axis=1))
    c2 = r2.make_continuous().as_quat()
    close(c2[:, 0], cq)
    close(c2[:, 1], -cq)
    assert R.from_quat(q[0]).make_continuous().single


# ---- composition, application, powers ----------------------------------------------------------


@pytest.mark.parametrize(
    "sa, sb",
    [((), ()), ((), (5,)), ((5,), ()), ((5,), (5,)), ((1,), (5,)), ((5,), (1,)),
     ((2, 3), (2, 3)), ((2, 1), (1, 4)), ((3,), (2, 3)), ((), (2, 3)), ((1,), ())],
)
def test_mul_broadcast(sa, sb):
    rng = np.random.default_rng(17)
    qa, qb = rand_quat(rng, sa), rand_quat(rng, sb)
    m = R.from_quat(qa) * R.from_quat(qb)
    s = SR.from_quat(qa) * SR.from_quat(qb)
    assert m.shape == s.shape and m.single == s.single
    close(m.as_quat(), s.as_quat())


def test_mul_errors():
    with pytest.raises(ValueError, match=r"Cannot broadcast \(2,\) rotations in first to \(3,\)"):
        R.identity(2) * R.identity(3)
    with pytest.raises(TypeError):
        R.identity() * 2
    with pytest.raises(TypeError):
        2 * R.identity()


@pytest.mark.parametrize(
    "sr, sv",
    [((), ()), ((), (6,)), ((6,), ()), ((6,), (6,)), ((1,), ()), ((1,), (6,)), ((6,), (1,)),
     ((2, 3), (2, 3)), ((2, 1), (4,)), ((5, 1, 4), (3, 4)), ((), (2, 3))],
)
@pytest.mark.parametrize("inverse", [False, True])
def test_apply(sr, sv, inverse):
    rng = np.random.default_rng(18)
    q, v = rand_quat(rng, sr), rng.normal(size=sv + (3,)) * 5
    m = R.from_quat(q).apply(v, inverse=inverse)
    s = SR.from_quat(q).apply(v, inverse=inverse)
    assert m.shape == s.shape
    close(m, s)


def test_apply_errors():
    with pytest.raises(ValueError, match=r"Expected input of shape \(..., 3\), got \(2,\)"):
        R.identity().apply([1, 2])
    with pytest.raises(ValueError, match="Cannot broadcast 2 rotations to 3 vectors"):
        R.identity(2).apply(np.ones((3, 3)))
    with pytest.raises(ValueError, match=r"Cannot broadcast \(2, 2\) rotations to \(3, 3\)"):
        R.identity(shape=(2, 2)).apply(np.ones((3, 3, 3)))
    with pytest.raises(ValueError, match="index 1"):
        R.identity(3).apply([[1, 2, 3], [np.nan, 0, 0], [1, 1, 1]])


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("n", [0, 1, -1, 2, 0.5, -2.5, 3.7, 1e-9, np.array(2.0), np.array([0.3])])
def test_pow(shape, n):
    rng = np.random.default_rng(19)
    m, s = both_from_quat(rand_quat(rng, shape))
    pm, ps = m**n, s**n
    assert pm.shape == ps.shape and pm.single == ps.single
    close(pm.as_quat(), ps.as_quat())


def test_pow_special():
    # tiny and half-turn rotations
    q = np.array([[0, 0, 1e-10, 1], [1, 0, 0, 1e-12], [1, 0, 0, -1e-12], [0, 1, 0, 0]])
    m, s = both_from_quat(q)
    for n in (2, 0.5, -3, 1.5):
        close((m**n).as_quat(), (s**n).as_quat())
    with pytest.raises(ValueError, match="Array exponent must be a scalar"):
        m ** np.array([1, 2])
    with pytest.raises(NotImplementedError):
        pow(m, 2, 3)


@pytest.mark.parametrize("shape", SHAPES)
def test_inv_magnitude(shape):
    rng = np.random.default_rng(20)
    m, s = both_from_quat(rand_quat(rng, shape))
    close(m.inv().as_quat(), s.inv().as_quat())
    mm, sm = m.magnitude(), s.magnitude()
    assert type(mm) is type(sm)
    close(mm, sm)


def test_approx_equal():
    rng = np.random.default_rng(21)
    q = rand_quat(rng, (6,))
    p = q + rng.normal(scale=1e-9, size=q.shape) * np.array([[1], [0], [1], [100], [1], [1e4]])
    m1, s1 = both_from_quat(q)
    m2, s2 = both_from_quat(-p)
    for atol in (None, 1e-8, 1e-6):
        close(m1.approx_equal(m2, atol=atol), s1.approx_equal(s2, atol=atol))
    close(m1.approx_equal(m2, atol=1e-5, degrees=True), s1.approx_equal(s2, atol=1e-5, degrees=True))
    close(m1[0].approx_equal(m2[0]), s1[0].approx_equal(s2[0]))  # shape (1,), as scipy
    close(m1[0].approx_equal(m2), s1[0].approx_equal(s2))
    with pytest.warns(UserWarning, match="atol must be set"):
        m1.approx_equal(m2, degrees=True)
    with pytest.raises(ValueError, match="got 2 rotations in first and 3 rotations in second"):
        R.identity(2).approx_equal(R.identity(3))


# ---- mean, identity, random, align -------------------------------------------------------------


@pytest.mark.parametrize("shape", [(), (1,), (20,)])
def test_mean_1d(shape):
    rng = np.random.default_rng(22)
    q = rand_quat(rng, shape)
    m, s = both_from_quat(q)
    same_rotation(m.mean(), s.mean())
    assert m.mean().single
    if shape:
        w = rng.uniform(0, 3, size=shape)
        same_rotation(m.mean(weights=w), s.mean(weights=w))
        same_rotation(m.mean(axis=0), s.mean(axis=0))
        assert m.mean(axis=()).shape == s.mean(axis=()).shape
    # clustered rotations, including antipodal copies (the mean is sign-blind)
    base = SR.random(rng=rng).as_quat()
    c = base + rng.normal(scale=0.05, size=(30, 4))
    c[::2] *= -1
    same_rotation(R.from_quat(c).mean(), SR.from_quat(c).mean())


def test_mean_nd():
    rng = np.random.default_rng(23)
    q = rand_quat(rng, (3, 4, 5))
    m, s = both_from_quat(q)
    for axis in (None, 0, 1, 2, -1, (0, 2), (1,), ()):
        mm, sm = m.mean(axis=axis), s.mean(axis=axis)
        assert mm.shape == sm.shape, axis
        same_rotation(mm, sm, 1e-11)
    w = rng.uniform(0, 2, size=(4, 5))
    same_rotation(m.mean(weights=w, axis=1), s.mean(weights=w, axis=1), 1e-11)
    same_rotation(m.mean(weights=w), s.mean(weights=w), 1e-11)


def test_mean_errors():
    with pytest.raises(ValueError, match="empty"):
        R.from_quat(np.zeros((0, 4))).mean()
    with pytest.raises(ValueError, match="non-negative"):
        R.identity(2).mean(weights=[1, -1])
    with pytest.raises(ValueError, match="got 3 values and 2 rotations"):
        R.identity(2).mean(weights=[1, 1, 1])
    with pytest.raises(ValueError, match=r"1 dimensional, got \(1, 2\)"):
        R.identity(2).mean(weights=[[1, 1]])
    with pytest.raises(ValueError, match=r"got shape \(3,\) for \(2, 4\) rotations"):
        R.identity(shape=(2, 4)).mean(weights=[1, 0, 0])
    with pytest.raises(ValueError, match=r"axis \(2,\) is out of bounds"):
        R.identity(shape=(2, 4)).mean(axis=2)
    with pytest.raises(ValueError, match="`axis` must be None, int, or tuple"):
        R.identity(shape=(2, 4)).mean(axis=[0])


def test_identity():
    for args, kw in [((), {}), ((3,), {}), ((0,), {}), ((), {"shape": 4}), ((), {"shape": (2, 3)})]:
        m, s = R.identity(*args, **kw), SR.identity(*args, **kw)
        assert m.shape == s.shape and m.single == s.single
        close(m.as_quat(), s.as_quat())
    with pytest.raises(ValueError, match="Only one of `num` or `shape`"):
        R.identity(3, shape=3)


def test_random_same_draws():
    cases = lambda: [  # noqa: E731 (fresh generators for each library)
        ((), {"rng": 1}),
        ((5,), {"rng": 2}),
        ((), {"shape": (2, 3), "rng": 3}),
        ((), {"shape": 4, "rng": np.random.default_rng(4)}),
        ((6, 5), {}),  # positional seed: legacy RandomState, as in scipy
        ((6,), {"random_state": 7}),
        ((6,), {"random_state": np.random.RandomState(8)}),
    ]
    for (args, kw), (args2, kw2) in zip(cases(), cases()):
        m, s = R.random(*args, **kw), SR.random(*args2, **kw2)
        assert m.shape == s.shape and m.single == s.single
        close(m.as_quat(), s.as_quat(), 1e-15)
    with pytest.raises(ValueError, match="Only one of `num` or `shape`"):
        R.random(3, shape=3)


def test_align_vectors():
    rng = np.random.default_rng(24)
    b = rng.normal(size=(10, 3))
    rot = SR.random(rng=rng)
    a = rot.apply(b) + rng.normal(scale=0.1, size=b.shape)
    w = rng.uniform(0.1, 2, size=10)
    for kw in ({}, {"weights": w}):
        rm, em, sm = R.align_vectors(a, b, return_sensitivity=True, **kw)
        rs, es, ss = SR.align_vectors(a, b, return_sensitivity=True, **kw)
        assert rm.single
        same_rotation(rm, rs)
        close(em, es)
        close(sm, ss)
        rm2, em2 = R.align_vectors(a, b, **kw)
        same_rotation(rm2, rs)
    # one pair (shortest arc), one infinite weight, antiparallel and parallel pairs
    cases = [
        (a[0], b[0], None),
        (a[:1], b[:1], None),
        (a[0], b[0], [2.0]),
        (a, b, np.r_[w[:-1], np.inf]),
        ([1.0, 0, 0], [-1.0, 0, 0], None),
        ([0.0, 0, 2], [0.0, 0, 1], None),
        ([[1.0, 2, 3]], [[1.0, 2, 3 + 1e-5]], None),
    ]
    for ca, cb, cw in cases:
        rm, em = R.align_vectors(ca, cb, weights=cw)
        rs, es = SR.align_vectors(ca, cb, weights=cw)
        same_rotation(rm, rs, 1e-10)
        close(em, es, 1e-10)


def test_align_vectors_errors():
    a = np.ones((5, 3))
    with pytest.raises(ValueError, match=r"`a` to have shape \(3,\) or \(N, 3\), got \(5, 2\)"):
        R.align_vectors(a[:, :2], a)
    with pytest.raises(ValueError, match="same shapes"):
        R.align_vectors(a, a[:4])
    with pytest.raises(ValueError, match="1 dimensional"):
        R.align_vectors(a, a, weights=[[1, 2, 3, 4, 5]])
    with pytest.raises(ValueError, match="got 2 values and 5 vectors"):
        R.align_vectors(a, a, weights=[1, 2])
    with pytest.raises(ValueError, match="negative"):
        R.align_vectors(a, a, weights=[1, 2, 3, 4, -5])
    with pytest.raises(ValueError, match="Only one infinite weight"):
        R.align_vectors(a, a, weights=[1, 2, 3, np.inf, np.inf])
    with pytest.raises(ValueError, match="Cannot return sensitivity"):
        R.align_vectors(a[0], a[0], return_sensitivity=True)
    with pytest.raises(ValueError):
        R.align_vectors(np.zeros(3), a[0])
    with pytest.raises(ValueError, match="index 1"):
        R.align_vectors([[1.0, 0, 0], [np.nan, 1, 0]], [[1.0, 0, 0], [0, 1, 0]])


# ---- container protocol, repr, pickling ----------------------------------------------------------


def test_concatenate():
    rng = np.random.default_rng(25)
    qs = [rand_quat(rng, s) for s in [(), (3,), (1,), (2,)]]
    m = R.concatenate([R.from_quat(q) for q in qs])
    s = SR.concatenate([SR.from_quat(q) for q in qs])
    assert m.shape == s.shape
    close(m.as_quat(), s.as_quat())
    one = R.concatenate(R.from_quat(qs[0]))
    assert one.single
    nd = R.concatenate([R.identity(shape=(2, 2)), R.identity(shape=(1, 2))])
    assert nd.shape == (3, 2)
    with pytest.raises(TypeError, match="Rotation objects only"):
        R.concatenate([R.identity(), 1])


def test_len_getitem_setitem_iter():
    rng = np.random.default_rng(26)
    q = rand_quat(rng, (6,))
    m, s = both_from_quat(q)
    assert len(m) == len(s) == 6
    for idx in [0, -1, slice(1, 4), slice(None, None, -2), [0, 2, 2], np.array([5, 1]),
                np.array([True, False] * 3), np.array(3), None]:
        mi, si = m[idx], s[idx]
        assert mi.shape == si.shape and mi.single == si.single
        close(mi.as_quat(), si.as_quat())
    q23 = rand_quat(rng, (2, 3))
    m, s = both_from_quat(q23)
    for idx in [0, 1, (0, 1), slice(0, 1)]:
        assert m[idx].shape == s[idx].shape
        close(m[idx].as_quat(), s[idx].as_quat())
    with pytest.raises(IndexError):
        R.identity(2)[5]
    single = R.identity()
    with pytest.raises(TypeError, match="not subscriptable"):
        single[0]
    with pytest.raises(TypeError, match="has no len"):
        len(single)
    with pytest.raises(TypeError, match="not iterable"):
        list(single)
    assert bool(R.from_quat(np.zeros((0, 4)))) and bool(single)
    # setitem
    m, s = both_from_quat(rand_quat(rng, (5,)))
    v = rand_quat(rng, (2,))
    m[1:3] = R.from_quat(v)
    s[1:3] = SR.from_quat(v)
    close(m.as_quat(), s.as_quat())
    m[0] = R.from_quat(v[0])
    s[0] = SR.from_quat(v[0])
    close(m.as_quat(), s.as_quat())
    with pytest.raises(TypeError, match="value must be a Rotation"):
        m[0] = 1
    with pytest.raises(TypeError, match="not subscriptable"):
        single[0] = R.identity()
    # iteration
    items = list(m)
    assert len(items) == 5 and all(x.single for x in items)
    close(np.array([x.as_quat() for x in items]), s.as_quat())
    rows = list(R.identity(shape=(2, 3)))
    assert [x.shape for x in rows] == [(3,), (3,)]


@pytest.mark.parametrize("shape", [(), (2,), (2, 1), (0,)])
def test_repr(shape):
    rng = np.random.default_rng(27)
    q = rand_quat(rng, shape)
    m, s = both_from_quat(q)
    assert repr(m) == repr(s)


@pytest.mark.parametrize("shape", [(), (3,), (2, 2)])
def test_pickle_copy(shape):
    rng = np.random.default_rng(28)
    m = R.from_quat(rand_quat(rng, shape))
    for other in (pickle.loads(pickle.dumps(m)), copy.copy(m), copy.deepcopy(m)):
        assert isinstance(other, R)
        assert other.shape == m.shape and other.single == m.single
        close(other.as_quat(), m.as_quat())
    c = copy.copy(m)
    if shape:
        c[0] = R.identity()
        assert not np.allclose(c.as_quat(), m.as_quat())


def test_public_api_covers_scipy():
    skipped = {"from_davenport", "as_davenport", "reduce", "create_group"}
    for name in dir(SR):
        if name.startswith("_") and name not in ("__mul__", "__pow__", "__len__", "__getitem__",
                                                 "__setitem__", "__iter__", "__bool__", "__repr__"):
            continue
        if name in skipped:
            continue
        assert hasattr(R, name), name
    assert marey.Rotation is R


# ---- error paths ------------------------------------------------------------------------------


def test_quat_errors():
    with pytest.raises(ValueError, match=r"Expected `quat` to have shape \(..., 4\), got \(5, 3\)\."):
        R.from_quat(np.zeros((5, 3)))
    with pytest.raises(ValueError, match=r"got \(\)"):
        R.from_quat(1.0)
    q = np.ones((5, 4))
    q[3] = 0
    with pytest.raises(ValueError, match="index 3"):
        R.from_quat(q)
    for bad in (np.nan, np.inf, -np.inf):
        q = np.ones((4, 4))
        q[2, 1] = bad
        with pytest.raises(ValueError, match="index 2"):
            R.from_quat(q)
    q = np.ones((2, 3, 4))
    q[1, 1] = 0
    with pytest.raises(ValueError, match=r"index 4 .*position \(1, 1\) of batch shape \(2, 3\)"):
        R.from_quat(q)  # the flat row index, and the N-D position
    with pytest.raises(TypeError):
        R.from_quat(np.ones(4, dtype=complex))


def test_rotvec_mrp_errors():
    with pytest.raises(ValueError, match=r"`rot_vec` to have shape \(3,\) or \(N, 3\), got \(5, 4\)"):
        R.from_rotvec(np.zeros((5, 4)))
    with pytest.raises(ValueError, match=r"`rot_vec` to have shape \(..., 3\), got \(2, 5, 4\)"):
        R.from_rotvec(np.zeros((2, 5, 4)))
    with pytest.raises(ValueError, match=r"`mrp` to have shape \(3,\) or \(N, 3\), got \(5, 4\)"):
        R.from_mrp(np.zeros((5, 4)))
    with pytest.raises(ValueError, match="index 1"):
        R.from_rotvec([[0, 0, 0], [0, np.inf, 0]])
    with pytest.raises(ValueError, match="index 0"):
        R.from_mrp([[np.nan, 0, 0]])
    v = np.zeros((2, 2, 3))
    v[1, 0, 2] = np.inf
    with pytest.raises(ValueError, match=r"index 2 \(position \(1, 0\)"):
        R.from_rotvec(v)
    m = np.tile(np.eye(3), (2, 2, 1, 1))
    m[0, 1] *= -1
    with pytest.raises(ValueError, match=r"index 1 .*position \(0, 1\)"):
        R.from_matrix(m)
    a = np.zeros((3, 1, 3))
    a[2, 0, 0] = np.nan
    with pytest.raises(ValueError, match=r"position \(2, 0\)"):
        R.from_euler("xyz", a)


def test_euler_errors():
    with pytest.raises(ValueError, match="upto 3 characters, got xyzx"):
        R.from_euler("xyzx", [1, 2, 3])
    with pytest.raises(ValueError, match="upto 3 characters"):
        R.from_euler("", [1, 2, 3])
    with pytest.raises(ValueError, match=r"from \['x', 'y', 'z'\] or \['X', 'Y', 'Z'\], got xYz"):
        R.from_euler("xYz", [1, 2, 3])
    with pytest.raises(ValueError, match="got abc"):
        R.from_euler("abc", [1, 2, 3])
    with pytest.raises(ValueError, match="consecutive axes to be different, got xxz"):
        R.from_euler("xxz", [1, 2, 3])
    with pytest.raises(ValueError, match="number of sequence axes specified, got 2"):
        R.from_euler("xyz", [1, 2])
    with pytest.raises(ValueError, match="got 2"):
        R.from_euler("x", [1.0, 2.0])
    with pytest.raises(ValueError, match="index 2"):
        R.from_euler("xyz", [[0, 0, 0], [1, 1, 1], [0, np.nan, 0]])
    with pytest.raises(ValueError, match="index 0"):
        R.from_euler("z", np.inf)
    r = R.identity()
    with pytest.raises(ValueError, match="Expected 3 axes, got xy."):
        r.as_euler("xy")
    with pytest.raises(ValueError, match="got xYz"):
        r.as_euler("xYz")
    with pytest.raises(ValueError, match="consecutive axes to be different, got zzx"):
        r.as_euler("zzx")
    with pytest.raises(ValueError, match="got abc"):
        r.as_euler_continuous("abc")
    with pytest.raises(ValueError, match="Expected 3 axes"):
        r.gimbal_lock("xyzx")
    with pytest.raises(TypeError):
        r.as_euler(3)


def test_raw_constructor_nan_guarded_downstream():
    # normalize=False trusts the caller; the kernels still check what comes, naming the row
    r = R(np.array([[0.0, 0, 0, 1], [np.nan, 0, 0, 1]]), normalize=False)
    for f in (r.as_matrix, r.as_rotvec, r.magnitude, lambda: r.as_euler("xyz"), r.as_mrp,
              lambda: r.apply([1, 0, 0]), lambda: r * r, lambda: r.mean(), lambda: r**0.5):
        with pytest.raises(ValueError, match="index 1"):
            f()


# ---- hypothesis round trips -------------------------------------------------------------------

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
quats = hnp.arrays(np.float64, (4,), elements=st.floats(-1, 1, allow_nan=False)).filter(
    lambda q: np.linalg.norm(q) > 1e-3
)


@settings(max_examples=200, deadline=None)
@given(q=quats)
def test_hyp_matrix_round_trip(q):
    r = R.from_quat(q)
    same_rotation(R.from_matrix(r.as_matrix()), r, 1e-11)
    same_rotation(R.from_rotvec(r.as_rotvec()), r, 1e-11)
    same_rotation(R.from_mrp(r.as_mrp()), r, 1e-11)
    close(r.as_quat(), SR.from_quat(q).as_quat())


@settings(max_examples=200, deadline=None)
@given(q=quats, seq=st.sampled_from(SEQS))
def test_hyp_euler_round_trip(q, seq):
    r = R.from_quat(q)
    a = r.as_euler(seq, suppress_warnings=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = SR.from_quat(q).as_euler(seq)
    if r.gimbal_lock(seq):
        # within 1e-7 of lock the dropped third angle costs O(1e-7); scipy drops it the same way
        same_rotation(R.from_euler(seq, a), r, 3e-7)
        same_rotation(R.from_euler(seq, a), SR.from_euler(seq, s), 1e-9)
    else:
        same_rotation(R.from_euler(seq, a), r, 1e-9)
        # the first and third angles are conditioned like 1 / distance to lock (>= 1e-7 here)
        angles_close(a, s, 1e-8)


@settings(max_examples=200, deadline=None)
@given(p=quats, q=quats, v=hnp.arrays(np.float64, (3,), elements=finite))
def test_hyp_compose_apply(p, q, v):
    rp, rq = R.from_quat(p), R.from_quat(q)
    close((rp * rq).apply(v), rp.apply(rq.apply(v)), 1e-9 * max(1.0, np.abs(v).max()))
    close((rp * rp.inv()).magnitude(), 0.0, 1e-7)
    close(rp.apply(rp.apply(v), inverse=True), v, 1e-9 * max(1.0, np.abs(v).max()))
    same_rotation(rp**2, rp * rp, 1e-9)


# ---- the binding layer never crashes ----------------------------------------------------------


def test_bindings_reject_bad_arrays():
    from marey import _marey as K

    q = np.ones((4, 4))
    o = np.empty((4, 4))
    ro = np.ones((4, 4))
    ro.flags.writeable = False
    calls = [
        lambda: K.compose_quats(q, q, q),  # aliasing an input as the output
        lambda: K.normalize_quats(ro),
        lambda: K.compose_quats(q[:, ::-1], q, o),
        lambda: K.compose_quats(np.ones((8, 4))[::2], q, o),
        lambda: K.compose_quats(np.ones((4, 3)), q, o),
        lambda: K.compose_quats(q.astype(np.float32), q, o),
        lambda: K.compose_quats(q.ravel(), q, o),
        lambda: K.compose_quats(np.ones((3, 4)), q, o),
        lambda: K.compose_quats(q, q, np.empty((2, 4))),
        lambda: K.quats_from_euler("xyq", np.ones((4, 3)), o),
        lambda: K.quats_to_euler("xyz", q, np.empty((4, 3)), np.empty(2, bool)),
        lambda: K.quats_to_euler("xyz", q, np.empty((4, 3)), np.empty(4)),
        lambda: K.quats_to_euler("xyz", q, np.empty((4, 4))),
        lambda: K.mean_quats(np.ones((5, 4)), None, np.empty((2, 4))),
        lambda: K.mean_quats(np.ones((4, 4)), np.ones(3), np.empty((2, 4))),
        lambda: K.mean_quats(np.ones((0, 4)), None, np.empty((1, 4))),
        lambda: K.euler_make_continuous("xyz", np.ones((4, 3)), 0),
        lambda: K.euler_make_continuous("xyz", np.ones((4, 3)), -1),
        lambda: K.euler_make_continuous("xyz", np.ones((4, 3)), 3),
        lambda: K.make_hemisphere_continuous(np.ones((4, 4)), 3),
        lambda: K.align_vectors(np.ones((4, 3)), np.ones((3, 3)), None),
        lambda: K.align_vectors(np.ones((4, 3)), np.ones((4, 3)), np.ones(2)),
        lambda: K.align_vectors(np.ones((0, 3)), np.ones((0, 3)), None),
        lambda: K.magnitudes(q, np.empty(3)),
        lambda: K.pow_quats(q, 2.0, np.empty((3, 4))),
        lambda: K.pow_quats(q, np.nan, o),
        lambda: K.rotate_vectors(q, np.ones((1, 3)), np.empty((3, 3)), False),
        lambda: K.quats_from_matrices(np.ones((4, 9)), o, False),
        lambda: K.normalize_quats(None),
        lambda: K.normalize_quats([[1.0, 2, 3, 4]]),
    ]
    for i, call in enumerate(calls):
        with pytest.raises((TypeError, ValueError, OverflowError)):
            call()
            pytest.fail(f"call {i} did not raise")
