"""marey's curves against independent references: scipy.interpolate, numpy.interp, and the
formulas (glTF CUBICSPLINE, the textbook Catmull-Rom matrix, Bezier by polynomial roots) written
out here."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline, CubicSpline

import marey

TOL = 1e-12


def uneven_times(rng: np.random.Generator, k: int) -> np.ndarray:
    return rng.uniform(-1, 1) + np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 2.0, k - 1))])


def inside(times: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """Random times in the domain plus the keys themselves."""
    return np.concatenate([rng.uniform(times[0], times[-1], n), times])


def assert_close(a, b, tol=TOL):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = 1.0 + np.max(np.abs(b)) if b.size else 1.0
    err = np.max(np.abs(a - b)) if a.size else 0.0
    assert err <= tol * scale, f"max error {err} > {tol} * {scale}"


# ----------------------------------------------------------------------------------------------
# Natural cubic spline vs scipy


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("shape", [(), (1,), (3,), (4,)])
def test_natural_cubic_matches_scipy(seed, shape):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(2, 12))
    t = uneven_times(rng, k)
    v = rng.normal(size=(k,) + shape) * 3
    ours = marey.NaturalCubic(t, v)
    ref = CubicSpline(t, v, bc_type="natural")
    x = inside(t, 300, rng)
    for nu in range(3):
        assert_close(ours(x, nu=nu), ref(x, nu=nu), 1e-12 if nu < 2 else 1e-11)


def test_natural_cubic_two_and_three_keys():
    for t, v in [([0.0, 2.0], [1.0, 5.0]), ([0.0, 0.5, 3.0], [1.0, -2.0, 4.0])]:
        x = np.linspace(t[0], t[-1], 101)
        ref = CubicSpline(t, v, bc_type="natural")
        for nu in range(3):
            assert_close(marey.NaturalCubic(t, v)(x, nu), ref(x, nu))


# ----------------------------------------------------------------------------------------------
# Hermite vs scipy and vs the glTF formula


@pytest.mark.parametrize("seed", range(5))
def test_hermite_matches_scipy_cubic_hermite_spline(seed):
    rng = np.random.default_rng(100 + seed)
    k = int(rng.integers(2, 10))
    t = uneven_times(rng, k)
    v = rng.normal(size=(k, 3))
    m = rng.normal(size=(k, 3))
    # glTF tangents are time derivatives: scipy's dydx directly (the interval scaling td is
    # inside the basis, not in the data).
    ours = marey.HermiteCurve(t, v, m)
    ref = CubicHermiteSpline(t, v, m)
    x = inside(t, 300, rng)
    for nu in range(3):
        assert_close(ours(x, nu), ref(x, nu), 1e-12 if nu < 2 else 1e-11)


@pytest.mark.parametrize("seed", range(3))
def test_hermite_with_different_in_and_out_tangents_per_segment(seed):
    rng = np.random.default_rng(200 + seed)
    k = 6
    t = uneven_times(rng, k)
    v, a, b = rng.normal(size=(3, k, 2))
    ours = marey.HermiteCurve(t, v, a, b)
    for i in range(k - 1):
        # Segment i: leaves key i with b_i, arrives at key i+1 with a_{i+1}.
        ref = CubicHermiteSpline(t[i : i + 2], v[i : i + 2], np.stack([b[i], a[i + 1]]))
        x = np.linspace(t[i], t[i + 1], 50, endpoint=False)
        for nu in range(3):
            assert_close(ours(x, nu), ref(x, nu), 1e-11)


def test_hermite_gltf_cubicspline_formula():
    rng = np.random.default_rng(7)
    k = 5
    t = uneven_times(rng, k)
    v, a, b = rng.normal(size=(3, k, 4))
    c = marey.HermiteCurve(t, v, a, b)
    for i in range(k - 1):
        td = t[i + 1] - t[i]
        s = rng.uniform(0, 1, 40)[:, None]
        # glTF 2.0, Appendix C: p(t) = (2s³-3s²+1)v_k + td(s³-2s²+s)b_k + (-2s³+3s²)v_k+1 + td(s³-s²)a_k+1
        p = (
            (2 * s**3 - 3 * s**2 + 1) * v[i]
            + td * (s**3 - 2 * s**2 + s) * b[i]
            + (-2 * s**3 + 3 * s**2) * v[i + 1]
            + td * (s**3 - s**2) * a[i + 1]
        )
        assert_close(c(t[i] + s[:, 0] * td), p)
    # The sampler layout (in, value, out) per key.
    data = np.stack([a, v, b], axis=1).reshape(3 * k, 4)
    g = marey.HermiteCurve.from_gltf(t, data)
    x = inside(t, 50, rng)
    assert_close(g(x), c(x), 0)
    assert_close(c.in_tangents, a, 0)
    assert_close(c.out_tangents, b, 0)


# ----------------------------------------------------------------------------------------------
# Linear and step


@pytest.mark.parametrize("seed", range(4))
def test_linear_matches_numpy_interp(seed):
    rng = np.random.default_rng(300 + seed)
    k = int(rng.integers(2, 20))
    t = uneven_times(rng, k)
    v = rng.normal(size=k)
    x = np.concatenate([rng.uniform(t[0] - 3, t[-1] + 3, 500), t])
    # np.interp holds the end values outside: marey's default "clamp".
    assert_close(marey.LinearCurve(t, v)(x), np.interp(x, t, v), 1e-14)
    # Velocity: the segment slopes.
    xi = rng.uniform(t[0], t[-1], 200)
    i = np.clip(np.searchsorted(t, xi, side="right") - 1, 0, k - 2)
    slope = (v[i + 1] - v[i]) / (t[i + 1] - t[i])
    assert_close(marey.LinearCurve(t, v)(xi, 1), slope)
    assert_close(marey.LinearCurve(t, v)(xi, 2), np.zeros_like(xi), 0)


def test_step_curve():
    t = np.array([0.0, 1.0, 2.5])
    v = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]])
    c = marey.StepCurve(t, v)
    x = np.array([-1.0, 0.0, 0.5, 1.0, 2.49, 2.5, 9.0])
    idx = np.clip(np.searchsorted(t, x, side="right") - 1, 0, 2)
    assert_close(c(x), v[idx], 0)
    assert_close(c(x, 1), np.zeros((7, 2)), 0)
    assert marey.StepCurve([3.0], [7.0])(np.array([0.0, 5.0])).tolist() == [7.0, 7.0]


# ----------------------------------------------------------------------------------------------
# Automatic tangents


def test_catmull_rom_uniform_matches_textbook_matrix():
    rng = np.random.default_rng(11)
    k, dt = 8, 0.25
    t = 2.0 + dt * np.arange(k)
    p = rng.normal(size=(k, 3))
    # The textbook form: p(u) = 1/2 [1 u u² u³] M [P0 P1 P2 P3]ᵀ.
    m = 0.5 * np.array([[0, 2, 0, 0], [-1, 0, 1, 0], [2, -5, 4, -1], [-1, 3, -3, 1]], dtype=float)
    c = marey.CatmullRom(t, p, "uniform")
    for i in range(1, k - 2):
        u = np.linspace(0, 1, 21, endpoint=False)
        tu = np.stack([np.ones_like(u), u, u**2, u**3], axis=1)
        dtu = np.stack([np.zeros_like(u), np.ones_like(u), 2 * u, 3 * u**2], axis=1)
        g = p[i - 1 : i + 3]
        assert_close(c(t[i] + u * dt), tu @ m @ g)
        assert_close(c(t[i] + u * dt, 1), dtu @ m @ g / dt)


def test_catmull_rom_uneven_tangents_and_kinds():
    rng = np.random.default_rng(12)
    k = 7
    t = uneven_times(rng, k)
    p = rng.normal(size=(k, 2))
    c = marey.CatmullRom(t, p)
    want = (p[2:] - p[:-2]) / (t[2:] - t[:-2])[:, None]
    assert_close(c.out_tangents[1:-1], want)
    assert_close(c.out_tangents[0], (p[1] - p[0]) / (t[1] - t[0]))
    for kind in ["centripetal", "chordal"]:
        ck = marey.CatmullRom(t, p, kind)
        x = inside(t, 100, rng)
        assert_close(ck(t), p)  # interpolates
        # C1: in and out tangents are the same.
        assert_close(ck.in_tangents, ck.out_tangents, 0)
        alpha = 0.5 if kind == "centripetal" else 1.0
        d = np.linalg.norm(np.diff(p, axis=0), axis=1) ** alpha
        dp = np.diff(p, axis=0)
        for j in range(1, k - 1):
            m = dp[j - 1] / d[j - 1] - (dp[j - 1] + dp[j]) / (d[j - 1] + d[j]) + dp[j] / d[j]
            assert_close(ck.out_tangents[j], m * (d[j - 1] + d[j]) / (t[j + 1] - t[j - 1]))
        assert np.all(np.isfinite(ck(x, 2)))


def test_kochanek_bartels_and_cardinal():
    rng = np.random.default_rng(13)
    k = 6
    t = uneven_times(rng, k)
    p = rng.normal(size=k)
    T, C, B = rng.uniform(-0.8, 0.8, (3, k))
    c = marey.KochanekBartels(t, p, T, C, B)
    d = np.diff(p)
    for j in range(1, k - 1):
        f = (1 - T[j]) / (t[j + 1] - t[j - 1])
        a = f * ((1 + B[j]) * (1 + C[j]) * d[j - 1] + (1 - B[j]) * (1 - C[j]) * d[j])
        b = f * ((1 + B[j]) * (1 - C[j]) * d[j - 1] + (1 - B[j]) * (1 + C[j]) * d[j])
        assert_close(c.in_tangents[j], a)
        assert_close(c.out_tangents[j], b)
    assert_close(c.out_tangents[0], (1 - T[0]) * d[0] / (t[1] - t[0]))
    card = marey.Cardinal(t, p, 0.4)
    want = 0.6 * (p[2:] - p[:-2]) / (t[2:] - t[:-2])
    assert_close(card.out_tangents[1:-1], want)
    assert_close(marey.Cardinal(t, p)(t[:-1] + 0.1), marey.CatmullRom(t, p)(t[:-1] + 0.1))


# ----------------------------------------------------------------------------------------------
# Bezier


def bezier_reference(keys_t, keys_v, lt, lv, rt, rv, x):
    """Evaluate an F-curve by solving x(u) = t with numpy's polynomial roots."""
    out = np.empty(len(x))
    for n, tt in enumerate(x):
        i = int(np.clip(np.searchsorted(keys_t, tt, side="right") - 1, 0, len(keys_t) - 2))
        px = np.array([keys_t[i], rt[i], lt[i + 1], keys_t[i + 1]])
        py = np.array([keys_v[i], rv[i], lv[i + 1], keys_v[i + 1]])
        # Power coefficients of the Bernstein form.
        cx = [px[0], 3 * (px[1] - px[0]), 3 * (px[0] - 2 * px[1] + px[2]), px[3] - px[0] + 3 * (px[1] - px[2])]
        cy = [py[0], 3 * (py[1] - py[0]), 3 * (py[0] - 2 * py[1] + py[2]), py[3] - py[0] + 3 * (py[1] - py[2])]
        roots = np.roots([cx[3], cx[2], cx[1], cx[0] - tt])
        real = roots[np.abs(roots.imag) < 1e-7].real
        u = real[np.argmin(np.abs(np.clip(real, 0, 1) - real))]
        u = float(np.clip(u, 0, 1))
        # One Newton polish step on the root (np.roots is ~1e-10 accurate).
        for _ in range(3):
            f = cx[0] + u * (cx[1] + u * (cx[2] + u * cx[3])) - tt
            df = cx[1] + u * (2 * cx[2] + 3 * u * cx[3])
            u -= f / df
        out[n] = cy[0] + u * (cy[1] + u * (cy[2] + u * cy[3]))
    return out


@pytest.mark.parametrize("seed", range(4))
def test_bezier_free_handles_match_root_solving(seed):
    rng = np.random.default_rng(400 + seed)
    k = 6
    t = uneven_times(rng, k)
    v = rng.normal(size=k)
    gaps = np.diff(t)
    left_gap = np.concatenate([[1.0], gaps])
    right_gap = np.concatenate([gaps, [1.0]])
    lt = t - rng.uniform(0.05, 0.45, k) * left_gap  # no overlaps: the handles are used as given
    rt = t + rng.uniform(0.05, 0.45, k) * right_gap
    lv = v + rng.normal(size=k)
    rv = v + rng.normal(size=k)
    c = marey.BezierCurve(t, v, (lt, lv), (rt, rv), kind="free")
    h = c.handles
    assert_close(h[0], lt, 0)
    assert_close(h[3], rv, 0)
    x = rng.uniform(t[0], t[-1], 200)
    assert_close(c(x), bezier_reference(t, v, lt, lv, rt, rv, x), 1e-10)
    # Overlapping handles are scaled (single-valued in time) and still agree with the reference
    # on the handles as used.
    lt2 = t - rng.uniform(0.5, 0.95, k) * left_gap
    rt2 = t + rng.uniform(0.5, 0.95, k) * right_gap
    c2 = marey.BezierCurve(t, v, (lt2, lv), (rt2, rv), kind="free")
    h = c2.handles
    assert np.all(h[2][:-1] - t[:-1] + t[1:] - h[0][1:] <= gaps * (1 + 1e-12))
    assert_close(c2(x), bezier_reference(t, v, *h, x), 1e-10)


def test_bezier_kinds():
    t = np.array([0.0, 1.0, 2.5, 4.0])
    v = np.array([0.0, 2.0, 1.0, 1.5])
    auto = marey.BezierCurve(t, v, kind="auto")
    # Auto = Hermite with the mean of the neighbouring secant slopes.
    s = np.diff(v) / np.diff(t)
    m = np.concatenate([[s[0]], (s[:-1] + s[1:]) / 2, [s[-1]]])
    x = np.linspace(0, 4, 201)
    assert_close(auto(x), CubicHermiteSpline(t, v, m)(x), 1e-12)
    clamped = marey.BezierCurve(t, v)  # auto_clamped
    assert clamped(1.0, 1) == 0.0 and clamped(2.5, 1) == 0.0  # extrema are flat
    vec = marey.BezierCurve(t, v, kind="vector")
    h = vec.handles
    assert_close(h[2][:-1], t[:-1] + np.diff(t) / 3)
    assert_close(h[3][:-1], v[:-1] + np.diff(v) / 3)
    # Per-key kinds, 2-D values.
    vv = np.stack([v, -v], axis=1)
    mixed = marey.BezierCurve(t, vv, kind=["vector", "auto", "auto_clamped", "vector"])
    assert mixed(x).shape == (201, 2)
    assert_close(mixed(t), vv)


# ----------------------------------------------------------------------------------------------
# Derivatives, continuity, extrapolation


def all_curves(rng):
    t = uneven_times(rng, 7)
    v = rng.normal(size=(7, 3))
    m = rng.normal(size=(7, 3))
    return t, [
        marey.LinearCurve(t, v),
        marey.HermiteCurve(t, v, m),
        marey.CatmullRom(t, v, "centripetal"),
        marey.Cardinal(t, v, 0.3),
        marey.KochanekBartels(t, v, 0.1, -0.3, 0.4),
        marey.NaturalCubic(t, v),
        marey.BezierCurve(t, v, kind="auto_clamped"),
    ]


@pytest.mark.parametrize("mode", ["clamp", "linear", "repeat", "repeat_offset", "ping_pong"])
def test_derivatives_by_central_differences(mode):
    rng = np.random.default_rng(500)
    t, curves = all_curves(rng)
    h = 1e-6
    x = np.concatenate([rng.uniform(t[0], t[-1], 50), rng.uniform(t[0] - 9, t[0], 10), rng.uniform(t[-1], t[-1] + 9, 10)])
    # Keep away from keys and their periodic images, where derivatives may jump.
    period = t[-1] - t[0]
    phase = np.mod(x - t[0], period)
    images = np.concatenate([t - t[0], [period]])
    x = x[np.min(np.abs(phase[:, None] - images[None, :]), axis=1) > 1e-3]
    x = x[np.min(np.abs(np.mod(t[0] + t[-1] - x - t[0], period)[:, None] - images[None, :]), axis=1) > 1e-3]
    for base in curves:
        c = rebuild(base, mode)
        fd1 = (c(x + h) - c(x - h)) / (2 * h)
        fd2 = (c(x + h, 1) - c(x - h, 1)) / (2 * h)
        assert_close(c(x, 1), fd1, 1e-6)
        assert_close(c(x, 2), fd2, 1e-6)


def rebuild(c, mode):
    t, v = c.times, c.values
    if isinstance(c, marey.HermiteCurve):
        return marey.HermiteCurve(t, v, c.in_tangents, c.out_tangents, extrapolate=mode)
    if isinstance(c, marey.BezierCurve):
        return marey.BezierCurve(t, v, extrapolate=mode)
    if isinstance(c, marey.LinearCurve):
        return marey.LinearCurve(t, v, extrapolate=mode)
    # Hermite-family with automatic tangents: same tangents, new extrapolation.
    return marey.HermiteCurve(t, v, c.in_tangents, c.out_tangents, extrapolate=mode)


def test_continuity_at_keys():
    rng = np.random.default_rng(600)
    t, (lin, her, cr, card, kb, nat, bez) = all_curves(rng)
    e = 1e-9
    keys = t[1:-1]

    def jump(c, nu):
        return np.max(np.abs(c(keys + e, nu) - c(keys - e, nu)))

    for c in (lin, her, cr, card, kb, nat, bez):
        assert jump(c, 0) < 1e-7  # C0
    for c in (her, cr, card, nat, bez):
        assert jump(c, 1) < 1e-6  # C1
    assert jump(lin, 1) > 1e-3 and jump(kb, 1) > 1e-3  # not C1 (continuity != 0)
    assert jump(nat, 2) < 1e-6  # C2
    assert jump(cr, 2) > 1e-3  # Catmull-Rom is not C2


def test_extrapolation_modes():
    t = np.array([0.0, 1.0, 3.0])
    v = np.array([0.0, 2.0, 1.0])
    base = marey.CatmullRom(t, v)
    x = np.array([0.3, 1.7, 2.9])
    L = 3.0
    assert_close(marey.CatmullRom(t, v)(np.array([-5.0, 9.0])), np.array([0.0, 1.0]))
    lin = marey.CatmullRom(t, v, extrapolate="linear")
    assert_close(lin(t[-1] + 2.0), v[-1] + 2.0 * base(t[-1], 1))
    assert_close(lin(-2.0, 1), base(0.0, 1))
    rep = marey.CatmullRom(t, v, extrapolate="repeat")
    assert_close(rep(x + 2 * L), base(x))
    assert_close(rep(x - 3 * L, 1), base(x, 1))
    off = marey.CatmullRom(t, v, extrapolate="repeat_offset")
    assert_close(off(x + 2 * L), base(x) + 2 * (v[-1] - v[0]))
    assert_close(off(x - L), base(x) - (v[-1] - v[0]))
    pp = marey.CatmullRom(t, v, extrapolate="ping_pong")
    assert_close(pp(2 * L - x), base(x))
    assert_close(pp(2 * L - x, 1), -base(x, 1))
    both = marey.CatmullRom(t, v, extrapolate=("linear", "repeat"))
    assert both.extrapolate == ("linear", "repeat")
    assert_close(both(x + L), base(x))
    assert_close(both(-1.0), v[0] - base(0.0, 1))


# ----------------------------------------------------------------------------------------------
# Basis matrices


def test_basis_matrices():
    h = marey.basis_matrix("hermite")
    assert h[1].tolist() == [0.0, 0.0, 3.0, -2.0]  # the lecture's erratum fixed
    u = np.linspace(0, 1, 11)
    T = np.stack([np.ones_like(u), u, u**2, u**3])
    polys = np.stack([2 * u**3 - 3 * u**2 + 1, -2 * u**3 + 3 * u**2, u**3 - 2 * u**2 + u, u**3 - u**2])
    assert_close(h @ T, polys)
    rng = np.random.default_rng(700)
    G = rng.normal(size=(3, 4))
    names = ["hermite", "bezier", "catmull_rom", "b_spline"]
    for a in names:
        for b in names:
            C = marey.basis_conversion(a, b)
            assert_close((G @ C) @ marey.basis_matrix(b) @ T, G @ marey.basis_matrix(a) @ T, 1e-13)
    bs = marey.basis_matrix("b_spline")
    assert_close(bs, np.array([[1, -3, 3, -1], [4, 0, -6, 3], [1, 3, 3, -3], [0, 0, 0, 1]]) / 6, 0)
    with pytest.raises(ValueError, match="nurbs"):
        marey.basis_matrix("nurbs")


# ----------------------------------------------------------------------------------------------
# Arc length


def test_arc_length_of_a_parabola():
    # (t, t²) exactly, as a two-key Hermite curve; length ∫ sqrt(1 + 4t²) dt.
    c = marey.HermiteCurve([0.0, 2.0], [[0.0, 0.0], [2.0, 4.0]], [[1.0, 0.0], [1.0, 4.0]])
    exact = lambda t: 0.5 * t * np.sqrt(1 + 4 * t**2) + 0.25 * np.arcsinh(2 * t)  # noqa: E731
    a = marey.arc_length(c, tol=1e-11)
    assert abs(a.length - exact(2.0)) < 1e-11
    tt = np.linspace(0, 2, 41)
    assert_close(a.arc_length_at(tt), exact(tt), 1e-11)
    s = np.linspace(0, a.length, 41)
    assert np.max(np.abs(exact(a.time_at(s)) - s)) < 1e-11
    assert_close(np.linalg.norm(a(s, 1), axis=1), np.ones_like(s), 1e-12)


def test_arc_length_speed_error():
    rng = np.random.default_rng(800)
    t = uneven_times(rng, 9)
    c = marey.CatmullRom(t, rng.normal(size=(9, 3)), "centripetal")
    tol = 1e-8
    a = marey.ArcLength(c, tol)
    s = np.linspace(0, a.length, 401)
    ts = a.time_at(s)
    # Independent length of each step: Gauss-Legendre with many nodes, split at the keys.
    xg, wg = np.polynomial.legendre.leggauss(40)

    def length(t0, t1):
        cuts = np.concatenate([[t0], t[(t > t0) & (t < t1)], [t1]])
        total = 0.0
        for p, q in zip(cuts[:-1], cuts[1:]):
            nodes = 0.5 * (p + q) + 0.5 * (q - p) * xg
            total += 0.5 * (q - p) * np.sum(wg * np.linalg.norm(c(nodes, 1), axis=1))
        return total

    steps = np.array([length(p, q) for p, q in zip(ts[:-1], ts[1:])])
    speed_error = np.max(np.abs(steps - np.diff(s)))
    assert speed_error < 2 * tol, speed_error


# ----------------------------------------------------------------------------------------------
# Shapes, dtypes and errors


def test_shapes_and_dtypes():
    t = np.array([0.0, 1.0, 2.0], dtype=np.float32)
    c = marey.NaturalCubic(t, np.array([0.0, 1.0, 0.5], dtype=np.float32))
    assert c(0.5).shape == () and c(np.zeros((2, 3))).shape == (2, 3)
    assert c(np.float32(0.5)).dtype == np.float64
    c1 = marey.NaturalCubic(t, np.zeros((3, 1)))
    assert c1(0.5).shape == (1,) and c1([0.1, 0.2]).shape == (2, 1)
    c4 = marey.LinearCurve(t, np.arange(12.0).reshape(3, 4))
    assert c4(np.zeros((5, 2))).shape == (5, 2, 4)
    assert c4.x is c4.times and c4.domain == (0.0, 2.0)
    assert_close(marey.CatmullRom([0, 1, 2], [0, 1, 0])([0.5]), marey.CatmullRom([0.0, 1.0, 2.0], [0.0, 1.0, 0.0])([0.5]))


def test_errors():
    with pytest.raises(ValueError, match=r"item 2 is 1\.5 after 2"):
        marey.CatmullRom([0.0, 2.0, 1.5], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match=r"item 1 is 0 after 0"):
        marey.LinearCurve([0.0, 0.0], [0.0, 1.0])
    with pytest.raises(ValueError, match=r"`times` must be finite, found NaN at index 1"):
        marey.NaturalCubic([0.0, np.nan, 2.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match=r"`values` must be finite, found inf at index 2"):
        marey.HermiteCurve([0.0, 1.0, 2.0], [0.0, 1.0, np.inf], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="at least 2 keys, got 1"):
        marey.NaturalCubic([0.0], [1.0])
    with pytest.raises(ValueError, match=r"length 3, got 2"):
        marey.LinearCurve([0.0, 1.0, 2.0], [0.0, 1.0])
    with pytest.raises(ValueError, match=r"Expected `values` to have shape \(K,\) or \(K, D\) with D in 1..4, got \(3, 5\)"):
        marey.LinearCurve([0.0, 1.0, 2.0], np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"Expected `times` to have shape \(K,\)"):
        marey.LinearCurve(np.zeros((3, 1)), np.zeros(3))
    with pytest.raises(ValueError, match=r"in_tangents"):
        marey.HermiteCurve([0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]], [0.0, 1.0])
    with pytest.raises(ValueError, match="nu"):
        marey.LinearCurve([0.0, 1.0], [0.0, 1.0])(0.5, nu=3)
    with pytest.raises(ValueError, match="`t` must be finite, found NaN at index 1"):
        marey.LinearCurve([0.0, 1.0], [0.0, 1.0])([0.5, np.nan])
    with pytest.raises(ValueError, match="wrap"):
        marey.LinearCurve([0.0, 1.0], [0.0, 1.0], extrapolate="wrap")
    with pytest.raises(ValueError, match="sideways"):
        marey.CatmullRom([0.0, 1.0], [0.0, 1.0], "sideways")
    with pytest.raises(ValueError, match="smooth"):
        marey.BezierCurve([0.0, 1.0], [0.0, 1.0], kind="smooth")
    with pytest.raises(ValueError, match="left handle of key 1"):
        marey.BezierCurve([0.0, 1.0], [0.0, 1.0], ([-1.0, 1.2], [0.0, 1.0]), ([0.5, 2.0], [0.0, 1.0]), kind="free")
    with pytest.raises(ValueError, match="need positions: pass `right`"):
        marey.BezierCurve([0.0, 1.0], [0.0, 1.0], right_kind="free")
    with pytest.raises(ValueError, match="tension"):
        marey.KochanekBartels([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], tension=[0.1, 0.2])
    with pytest.raises(ValueError, match="`tcb` must be finite"):
        marey.KochanekBartels([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], bias=np.nan)
    with pytest.raises(TypeError):
        marey.LinearCurve([0.0, 1.0], np.array([1 + 1j, 2]))
    with pytest.raises(ValueError, match="tol"):
        marey.arc_length(marey.LinearCurve([0.0, 1.0], [0.0, 1.0]), tol=0.0)


def test_inputs_are_not_modified_or_frozen():
    t = np.array([0.0, 1.0, 2.0])
    v = np.array([[0.0, 1.0], [1.0, 0.0], [2.0, 2.0]])
    c = marey.NaturalCubic(t, v)
    assert t.flags.writeable and v.flags.writeable
    t[0] = -5.0  # the curve keeps its own copy
    assert c.times[0] == 0.0
    with pytest.raises(ValueError):
        c.times[0] = 1.0


def test_docstring_examples():
    import doctest

    import marey._curves

    assert doctest.testmod(marey._curves).failed == 0


try:
    from hypothesis import given, settings
    from hypothesis import strategies as st
except ImportError:  # pragma: no cover
    given = None

if given is not None:

    @settings(max_examples=60, deadline=None)
    @given(
        gaps=st.lists(st.floats(0.01, 10.0), min_size=1, max_size=12),
        start=st.floats(-100.0, 100.0),
        seed=st.integers(0, 2**32 - 1),
    )
    def test_natural_and_hermite_vs_scipy_property(gaps, start, seed):
        t = start + np.concatenate([[0.0], np.cumsum(gaps)])
        rng = np.random.default_rng(seed)
        v = rng.normal(size=(t.size, 2)) * 10
        m = rng.normal(size=(t.size, 2))
        x = np.concatenate([rng.uniform(t[0], t[-1], 64), t])
        nat, ref = marey.NaturalCubic(t, v), CubicSpline(t, v, bc_type="natural")
        her, href = marey.HermiteCurve(t, v, m), CubicHermiteSpline(t, v, m)
        for nu in range(3):
            # Tolerances relative to the derivative's scale, which grows as the gaps shrink.
            scale = 1.0 / min(gaps) ** nu
            assert_close(nat(x, nu), ref(x, nu), 1e-11 * scale)
            assert_close(her(x, nu), href(x, nu), 1e-11 * scale)
