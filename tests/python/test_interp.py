"""marey.Slerp, marey.RotationSpline, marey.Squad and the two-rotation methods, against scipy."""

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation as SR
from scipy.spatial.transform import RotationSpline as SSpline
from scipy.spatial.transform import Slerp as SSlerp

import marey

TOL = 1e-12


def smooth_keys(seed, n, step=1.0):
    """Uneven times and rotations turning by about `step` rad between keys (where scipy's
    spline iteration converges, as for animation data)."""
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.2, 2.0, n)) - 3.0
    d = SR.from_rotvec(rng.normal(size=(n - 1, 3)) * step / np.sqrt(3))
    q = [SR.random(random_state=seed)]
    for i in range(n - 1):
        q.append(q[-1] * d[i])
    return t, SR.concatenate(q)


def samples(t, seed, n=500):
    rng = np.random.default_rng(seed + 1000)
    return np.concatenate([t, rng.uniform(t[0], t[-1], n), [t[0], t[-1]]])


def close_quat(a, b, tol=TOL):
    """Quaternions equal to `tol`, as stored (the signs agree with scipy's too)."""
    np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=0, atol=tol)


# ---- Slerp ----------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(12))
def test_slerp_matches_scipy_random(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 30))
    t = np.cumsum(rng.uniform(0.01, 3.0, n))
    r = SR.random(n, random_state=seed)  # large, arbitrary turns: slerp has no iteration
    x = samples(t, seed)
    close_quat(marey.Slerp(t, r)(x).as_quat(), SSlerp(t, r)(x).as_quat())
    # Unsorted and sorted sample times agree (cursor path vs binary search).
    xs = np.sort(x)
    close_quat(marey.Slerp(t, r)(xs).as_quat(), SSlerp(t, r)(xs).as_quat())


def test_slerp_near_antipodal_consecutive_keys():
    rng = np.random.default_rng(5)
    axes = rng.normal(size=(6, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    base = SR.random(random_state=1)
    for eps in [0.0, 1e-12, 1e-9, 1e-6, 1e-3]:
        rots = [base]
        for k in range(6):
            rots.append(rots[-1] * SR.from_rotvec(axes[k] * (np.pi - eps)))
        r = SR.concatenate(rots)
        t = np.cumsum(rng.uniform(0.1, 1.0, 7))
        x = samples(t, 3, 200)
        a, b = marey.Slerp(t, r)(x), SSlerp(t, r)(x)
        close_quat(a.as_quat(), b.as_quat(), 1e-11)


def test_slerp_small_steps_and_identical_keys():
    r = SR.from_rotvec([[0.1, 0.2, 0.3], [0.1, 0.2, 0.3], [0.1, 0.2, 0.3 + 1e-10], [0, 0, 1e-300]])
    t = [0.0, 1.0, 2.0, 3.0]
    x = np.linspace(0, 3, 101)
    close_quat(marey.Slerp(t, r)(x).as_quat(), SSlerp(t, r)(x).as_quat())


def test_slerp_single_time_and_shapes():
    t, r = smooth_keys(2, 5)
    ms, ss = marey.Slerp(t, r), SSlerp(t, r)
    one = ms(t[1] + 0.1)
    assert isinstance(one, marey.Rotation) and one.single
    close_quat(one.as_quat(), ss(t[1] + 0.1).as_quat())
    assert len(ms([t[0]])) == 1 and not ms([t[0]]).single
    assert len(ms(np.array([]))) == 0
    close_quat(ms(np.float32(t[2])).as_quat(), ss(t[2]).as_quat(), 1e-6)
    close_quat(ms([t[0], t[-1]]).as_quat(), r[[0, -1]].as_quat())
    np.testing.assert_array_equal(ms.times, t)


def test_slerp_accepts_marey_rotations():
    t, r = smooth_keys(3, 6)
    m = marey.Rotation.from_quat(r.as_quat())
    x = samples(t, 3)
    close_quat(marey.Slerp(t, m)(x).as_quat(), SSlerp(t, r)(x).as_quat())


def test_slerp_extrapolate_options():
    t, r = smooth_keys(4, 4)
    s = marey.Slerp(t, r)
    with pytest.raises(ValueError, match="Interpolation times must be within the range"):
        s([t[0] - 1])
    with pytest.raises(ValueError, match="Interpolation times must be within the range"):
        s([np.nan])
    clamped = s([t[0] - 5, t[-1] + 5], extrapolate="clamp")
    close_quat(clamped.as_quat(), r[[0, -1]].as_quat(), 1e-15)
    # Extrapolation continues the end intervals: scipy's formula with alpha outside [0, 1].
    x = t[-1] + 0.7
    alpha = (x - t[-2]) / (t[-1] - t[-2])
    expected = r[-2] * SR.from_rotvec((r[-2].inv() * r[-1]).as_rotvec() * alpha)
    close_quat(s(x, extrapolate=True).as_quat(), expected.as_quat())
    with pytest.raises(ValueError, match="extrapolate"):
        s(t[0], extrapolate="yes")


def test_slerp_long_way_is_the_complement():
    r = SR.from_euler("z", [[0], [60], [100]], degrees=True)
    s = marey.Slerp([0, 1, 2], r, long=True)
    ang = s([0.0, 0.5, 1.0, 1.5, 2.0]).as_euler("zyx", degrees=True)[:, 0]
    np.testing.assert_allclose(ang, [0, -150, 60, -100, 100], atol=1e-10)
    w = s.angular_velocity([0.5, 1.5], frame="world")
    np.testing.assert_allclose(w, [[0, 0, -np.deg2rad(300)], [0, 0, -np.deg2rad(320)]], atol=1e-12)


def test_slerp_angular_velocity_constant_and_correct():
    t, r = smooth_keys(6, 6, 2.0)
    s = marey.Slerp(t, r)
    x = np.linspace(t[1] + 1e-3, t[2] - 1e-3, 7)
    wb = s.angular_velocity(x)
    expected = (r[1].inv() * r[2]).as_rotvec() / (t[2] - t[1])
    np.testing.assert_allclose(wb, np.tile(expected, (7, 1)), atol=1e-12)
    h = 1e-6
    num = (s(x + h) * s(x - h).inv()).as_rotvec() / (2 * h)
    np.testing.assert_allclose(s.angular_velocity(x, frame="world"), num, atol=1e-6)


# ---- RotationSpline -------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(15))
@pytest.mark.parametrize("order", [0, 1, 2])
def test_spline_matches_scipy(seed, order):
    n = 2 + seed % 11
    t, r = smooth_keys(seed, n, step=0.8 if seed % 2 else 1.4)
    x = samples(t, seed)
    a, b = marey.RotationSpline(t, r)(x, order), SSpline(t, r)(x, order)
    if order == 0:
        close_quat(a.as_quat(), b.as_quat())
    else:
        scale = max(1.0, np.abs(b).max())
        np.testing.assert_allclose(a, b, rtol=0, atol=TOL * scale)


@pytest.mark.parametrize("order", [0, 1, 2])
def test_spline_single_time_and_extrapolation(order):
    t, r = smooth_keys(21, 6)
    m, s = marey.RotationSpline(t, r), SSpline(t, r)
    for x in [t[2], t[0] + 0.3, t[0] - 0.8, t[-1] + 1.1]:  # scipy extrapolates the end cubics
        a, b = m(x, order), s(x, order)
        if order == 0:
            assert a.single
            close_quat(a.as_quat(), b.as_quat())
        else:
            assert a.shape == (3,)
            np.testing.assert_allclose(a, b, rtol=0, atol=TOL * max(1, np.abs(b).max()))
    with pytest.raises(ValueError, match="within the range"):
        m([t[-1] + 1], order, extrapolate=False)
    held = m([t[0] - 1, t[-1] + 1], order, extrapolate="clamp")
    if order == 0:
        close_quat(held.as_quat(), s([t[0], t[-1]]).as_quat())
    else:
        np.testing.assert_array_equal(held, 0.0)


def test_spline_near_antipodal_and_uneven():
    # Consecutive keys nearly 180° apart, with very uneven intervals: the shortest-arc deltas.
    base = SR.random(random_state=3)
    d = SR.from_rotvec([[0, 0, np.pi - 1e-7], [0.2, 0.1, 0], [np.pi - 1e-9, 0, 0]])
    r = SR.concatenate([base, base * d[0], base * d[0] * d[1], base * d[0] * d[1] * d[2]])
    t = np.array([0.0, 5.0, 5.3, 9.0])
    x = samples(t, 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = SSpline(t, r)
    m = marey.RotationSpline(t, r)
    close_quat(m(x).as_quat(), s(x).as_quat())
    for order in (1, 2):
        b = s(x, order)
        np.testing.assert_allclose(m(x, order), b, rtol=0, atol=TOL * max(1, np.abs(b).max()))


def test_spline_world_frame_and_c2_at_keys():
    t, r = smooth_keys(8, 7)
    m = marey.RotationSpline(t, r)
    x = samples(t, 8, 50)[7:]
    wb, ww = m(x, 1), m(x, 1, frame="world")
    np.testing.assert_allclose(ww, m(x).apply(wb), atol=1e-12)
    np.testing.assert_allclose(m(x, 2, frame="world"), m(x).apply(m(x, 2)), atol=1e-12)
    h = 1e-9
    for k in t[1:-1]:
        for order in (1, 2):
            left, right = m(k - h, order), m(k + h, order)
            np.testing.assert_allclose(left, right, atol=1e-6 * (1 + np.abs(left).max()))


def test_spline_slow_convergence_matches_scipy():
    # Large turns between keys: scipy's iteration stops after 10 solves short of its tolerance;
    # marey returns the same result (it raises only where the iteration diverges).
    compared = 0
    for seed in range(12):
        t, r = smooth_keys(seed, 4 + seed % 5, step=2.5)
        try:
            m = marey.RotationSpline(t, r)
        except ValueError as e:
            assert "did not converge" in str(e)
            continue
        s, x = SSpline(t, r), samples(t, seed, 200)
        close_quat(m(x).as_quat(), s(x).as_quat())
        for order in (1, 2):
            b = s(x, order)
            np.testing.assert_allclose(m(x, order), b, rtol=0, atol=TOL * max(1, np.abs(b).max()))
        compared += 1
    assert compared >= 8


def test_spline_non_convergence_raises():
    # Large turns between keys close in time: scipy's iteration diverges (and returns garbage).
    t = [0.0, 0.1, 0.2, 2.0, 2.1, 2.2]
    r = SR.from_rotvec([[0, 0, 0], [3.0, 0, 0], [0, 0.5, 0], [0, 0, 2.5], [-0.3, 0, 0], [0, 2.9, 0]])
    with pytest.raises(ValueError, match="did not converge"):
        marey.RotationSpline(t, r)


# ---- Squad ----------------------------------------------------------------------------------


def shoemake_squad(r, h_all, i):
    """Shoemake's squad on interval i of uniformly timed keys, with scipy operations."""

    def slerp(a, b, h):
        return a * SR.from_rotvec((a.inv() * b).as_rotvec() * h)

    def inner(k):
        lk = (r[k].inv() * r[k + 1]).as_rotvec() + (r[k].inv() * r[k - 1]).as_rotvec()
        return r[k] * SR.from_rotvec(-lk / 4)

    a, b = inner(i), inner(i + 1)
    return SR.concatenate(
        [slerp(slerp(r[i], r[i + 1], h), slerp(a, b, h), 2 * h * (1 - h)) for h in h_all]
    )


def test_squad_uniform_times_is_shoemake():
    _, r = smooth_keys(11, 6, 1.0)
    t = np.arange(6.0)
    sq = marey.Squad(t, r)
    h = np.linspace(0, 1, 9)
    for i in (1, 2, 3):
        a, b = sq(i + h), shoemake_squad(r, h, i)
        np.testing.assert_allclose(a.as_matrix(), b.as_matrix(), atol=1e-12)


def test_squad_keys_rates_and_c1():
    t, r = smooth_keys(12, 7, 1.2)
    sq = marey.Squad(t, r)
    np.testing.assert_allclose(sq(t).as_matrix(), r.as_matrix(), atol=1e-12)
    x = samples(t, 12, 40)[7:]
    x = x[(x > t[0] + 1e-4) & (x < t[-1] - 1e-4)]
    h = 1e-6
    num = (sq(x - h).inv() * sq(x + h)).as_rotvec() / (2 * h)
    np.testing.assert_allclose(sq(x, 1), num, atol=1e-6)
    np.testing.assert_allclose(sq(x, 1, frame="world"), sq(x).apply(sq(x, 1)), atol=1e-12)
    for k in t[1:-1]:
        np.testing.assert_allclose(sq(k - 1e-9, 1), sq(k + 1e-9, 1), atol=1e-6)
    with pytest.raises(ValueError, match="`order` must be 0 or 1"):
        sq(t[0], 2)


# ---- two rotations --------------------------------------------------------------------------


def test_pair_methods():
    r0 = SR.from_euler("XYZ", [10, -20, 30], degrees=True)
    r1 = SR.from_euler("XYZ", [100, 40, -70], degrees=True)
    a = np.linspace(0, 1, 11)
    ref = SSlerp([0, 1], SR.concatenate([r0, r1]))(a)
    close_quat(marey.slerp(r0, r1, a).as_quat(), ref.as_quat())
    q = marey.lerp(r0, r1, a)
    assert q.shape == (11, 4) and np.linalg.norm(q, axis=1)[5] < 0.95
    n = marey.nlerp(r0, r1, a)
    np.testing.assert_allclose(n.as_quat(), q / np.linalg.norm(q, axis=1)[:, None], atol=1e-15)
    m0, m1 = r0.as_matrix(), r1.as_matrix()
    ref_m = SR.from_matrix((1 - a)[:, None, None] * m0 + a[:, None, None] * m1)
    np.testing.assert_allclose(marey.matrix_blend(r0, r1, a).as_matrix(), ref_m.as_matrix(),
                               atol=1e-12)
    e0, e1 = r0.as_euler("zxz"), r1.as_euler("zxz")
    ref_e = SR.from_euler("zxz", (1 - a)[:, None] * e0 + a[:, None] * e1)
    np.testing.assert_allclose(marey.euler_lerp(r0, r1, a, "zxz").as_matrix(), ref_e.as_matrix(),
                               atol=1e-12)
    one = marey.slerp(r0, r1, 0.25)
    assert one.single
    close_quat(one.as_quat(), SSlerp([0, 1], SR.concatenate([r0, r1]))(0.25).as_quat())


def test_only_slerp_has_constant_angular_velocity():
    r0 = SR.from_euler("XYZ", [10, -20, 30], degrees=True)
    r1 = SR.from_euler("XYZ", [100, 70, -70], degrees=True)
    a = np.linspace(0.05, 0.95, 10)
    speeds = {}
    for name, f in [("slerp", marey.slerp), ("nlerp", marey.nlerp),
                    ("matrix", marey.matrix_blend), ("euler", marey.euler_lerp)]:
        rot, w = f(r0, r1, a, return_angular_velocity=True)
        h = 1e-6
        num = (f(r0, r1, a + h) * f(r0, r1, a - h).inv()).as_rotvec() / (2 * h)
        np.testing.assert_allclose(w, num, atol=1e-6, err_msg=name)
        speeds[name] = np.linalg.norm(w, axis=1)
    assert np.ptp(speeds["slerp"]) < 1e-12
    for name in ("nlerp", "matrix", "euler"):
        assert np.ptp(speeds[name]) > 0.05, name


def test_pair_long_and_errors():
    r0, r1 = SR.identity(), SR.from_euler("z", 90, degrees=True)
    np.testing.assert_allclose(
        marey.slerp(r0, r1, 0.5, long=True).as_euler("zyx", degrees=True)[0], -135, atol=1e-12)
    with pytest.raises(ValueError, match="singular"):
        marey.matrix_blend(r0, SR.from_euler("z", 180, degrees=True), 0.5)
    with pytest.raises(ValueError):
        marey.slerp(SR.random(2, random_state=0), r1, 0.5)
    with pytest.raises(ValueError):
        marey.slerp(r0, r1, [[0.5]])
    with pytest.raises(ValueError):
        marey.slerp(r0, [0, 0, 0, 0], 0.5)


# ---- errors: the same exception types as scipy ------------------------------------------------


def both_raise(make_scipy, make_marey, exc=ValueError, same_message=True):
    with pytest.raises(exc) as es:
        make_scipy()
    with pytest.raises(exc) as em:
        make_marey()
    if same_message:
        assert str(em.value).startswith(str(es.value)), (str(em.value), str(es.value))


def test_slerp_errors_like_scipy():
    r = SR.random(4, random_state=0)
    t = [0, 1, 2, 3]
    both_raise(lambda: SSlerp(t, r[:1]), lambda: marey.Slerp(t, r[:1]))
    both_raise(lambda: SSlerp(t, r[0]), lambda: marey.Slerp(t, r[0]))
    both_raise(lambda: SSlerp(t[:3], r), lambda: marey.Slerp(t[:3], r))
    both_raise(lambda: SSlerp([[0, 1, 2, 3]], r), lambda: marey.Slerp([[0, 1, 2, 3]], r))
    both_raise(lambda: SSlerp([0, 2, 1, 3], r), lambda: marey.Slerp([0, 2, 1, 3], r))
    both_raise(lambda: SSlerp([0, 1, 1, 3], r), lambda: marey.Slerp([0, 1, 1, 3], r))
    both_raise(lambda: SSlerp(t, r.as_quat()), lambda: marey.Slerp(t, r.as_quat()), TypeError)
    both_raise(lambda: SSlerp(t, r)([[0.5]]), lambda: marey.Slerp(t, r)([[0.5]]))
    both_raise(lambda: SSlerp(t, r)(3.5), lambda: marey.Slerp(t, r)(3.5))
    both_raise(lambda: SSlerp(t, r)(-0.5), lambda: marey.Slerp(t, r)(-0.5))
    # marey names the offending item.
    with pytest.raises(ValueError, match="Item 2 is 1.0 after 1.0"):
        marey.Slerp([0, 1, 1, 3], r)
    with pytest.raises(ValueError, match="index 2"):
        marey.Slerp([0, 1, np.inf, 3], r)


def test_spline_errors_like_scipy():
    r = SR.random(4, random_state=0)
    t = [0, 1, 2, 3]
    both_raise(lambda: SSpline(t, r[:1]), lambda: marey.RotationSpline(t, r[:1]))
    both_raise(lambda: SSpline(t, r[0]), lambda: marey.RotationSpline(t, r[0]))
    both_raise(lambda: SSpline(t[:3], r), lambda: marey.RotationSpline(t[:3], r))
    both_raise(lambda: SSpline([t], r), lambda: marey.RotationSpline([t], r))
    both_raise(lambda: SSpline([0, 2, 1, 3], r), lambda: marey.RotationSpline([0, 2, 1, 3], r))
    both_raise(lambda: SSpline(t, r)(1.0, 3), lambda: marey.RotationSpline(t, r)(1.0, 3))
    both_raise(lambda: SSpline(t, r)([[1.0]]), lambda: marey.RotationSpline(t, r)([[1.0]]))
    with pytest.raises(TypeError):
        marey.RotationSpline(t, r.as_quat())
    with pytest.raises(ValueError, match="index 1"):
        marey.RotationSpline([0, np.nan, 2, 3], r)
    with pytest.raises(ValueError, match="zero norm"):
        marey.RotationSpline([0, 1], _FakeRotation(np.array([[0, 0, 0, 1.0], [0, 0, 0, 0]])))


class _FakeRotation:
    """Duck-typed rotation with raw (even invalid) quaternions."""

    def __init__(self, q):
        self._q = q
        self.single = q.ndim == 1

    def as_quat(self):
        return self._q
