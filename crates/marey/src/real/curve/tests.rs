//! Tests of the curve module: formulas against independent write-ups, derivatives against
//! central differences, continuity at keys, extrapolation, Bezier handles, arc length.

use super::*;
use proptest::prelude::*;

/// Precision-dependent tolerances: (tight, derivative check).
fn tols() -> (Real, Real) {
    if Real::EPSILON < 1e-10 {
        (1e-12, 1e-6)
    } else {
        (2e-4, 3e-2)
    }
}

/// Finite-difference step for the derivative checks.
fn fd_step() -> Real {
    if Real::EPSILON < 1e-10 {
        1e-5
    } else {
        2e-2
    }
}

/// A small deterministic generator (tests must not depend on a global seed).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> Real {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) as Real
    }
    fn range(&mut self, a: Real, b: Real) -> Real {
        a + (b - a) * self.next()
    }
    fn vec3(&mut self) -> Vec3 {
        Vec3::new(
            self.range(-2.0, 2.0),
            self.range(-2.0, 2.0),
            self.range(-2.0, 2.0),
        )
    }
}

/// Uneven increasing times.
fn uneven_times(rng: &mut Lcg, n: usize) -> Vec<Real> {
    let mut t = rng.range(-1.0, 1.0);
    (0..n)
        .map(|_| {
            let out = t;
            t += rng.range(0.3, 2.0);
            out
        })
        .collect()
}

fn close<V: CurveValue>(a: V, b: V, tol: Real) -> bool {
    (a - b).norm() <= tol * (1.0 + a.norm().max(b.norm()))
}

/// Checks velocity and acceleration against central differences of value and velocity at
/// times strictly inside segments (away from keys by more than the step).
fn check_derivatives<V: CurveValue>(c: &impl Curve<V>, times: &[Real], name: &str) {
    let (_, tol) = tols();
    let h = fd_step();
    for &t in times {
        let s = c.sample(t);
        let fd_v = (c.value(t + h) - c.value(t - h)) / (2.0 * h);
        let fd_a = (c.velocity(t + h) - c.velocity(t - h)) / (2.0 * h);
        assert!(
            close(s.velocity, fd_v, tol),
            "{name}: velocity at {t}: {:?} vs {:?}",
            s.velocity,
            fd_v
        );
        assert!(
            close(s.acceleration, fd_a, tol),
            "{name}: acceleration at {t}: {:?} vs {:?}",
            s.acceleration,
            fd_a
        );
        assert_eq!(
            s.value,
            c.value(t),
            "{name}: value() and sample() disagree at {t}"
        );
    }
}

/// Times inside the segments, at least `margin` from each key.
fn interior_times(keys: &[Real], margin: Real) -> Vec<Real> {
    keys.windows(2)
        .flat_map(|w| {
            let h = w[1] - w[0];
            [0.2, 0.5, 0.77].map(|f| w[0] + margin + (h - 2.0 * margin) * f)
        })
        .collect()
}

/// Left and right limits of derivative `order` at `t` (sampled `eps` away).
fn jump<V: CurveValue>(c: &impl Curve<V>, t: Real, order: usize, eps: Real) -> Real {
    (c.derivative(t + eps, order) - c.derivative(t - eps, order)).norm()
}

/// The half-width used to sample one-sided limits at a key.
fn limit_eps() -> Real {
    if Real::EPSILON < 1e-10 {
        1e-8
    } else {
        1e-3
    }
}

/// Whether derivative `order` of `c` is continuous at `t`: the jump between `t ± eps` is what
/// the next derivative (its size `next`) explains, `2 eps next`, with room for rounding; a real
/// discontinuity of size `d` shows as `d` whatever `eps`.
fn is_continuous<V: CurveValue>(c: &impl Curve<V>, t: Real, order: usize) -> bool {
    let eps = limit_eps();
    let next = if order < 2 {
        c.derivative(t + eps, order + 1)
            .norm()
            .max(c.derivative(t - eps, order + 1).norm())
    } else {
        // No third derivative in the trait: bound it by a difference of accelerations.
        let (a, b) = (c.acceleration(t + eps), c.acceleration(t + 2.0 * eps));
        let (p, q) = (c.acceleration(t - eps), c.acceleration(t - 2.0 * eps));
        ((a - b).norm().max((p - q).norm()) / eps).max(1.0)
    };
    let size = c.derivative(t, order).norm();
    jump(c, t, order, eps) <= 4.0 * eps * (next + 1.0) + 1e3 * Real::EPSILON * (1.0 + size)
}

fn vec3_keys(seed: u64, n: usize) -> (Vec<Real>, Vec<Vec3>) {
    let mut rng = Lcg(seed);
    let t = uneven_times(&mut rng, n);
    let v = (0..n).map(|_| rng.vec3()).collect();
    (t, v)
}

// ---------------------------------------------------------------------------------------------
// Values

#[test]
fn curve_values_components() {
    let v = Vec4::new(1.0, 2.0, 3.0, 4.0);
    assert_eq!(<Vec4 as CurveValue>::DIM, 4);
    assert_eq!(v.component(2), 3.0);
    assert_eq!(Vec4::from_fn(|i| v.component(i)), v);
    let mut buf = [0.0; 4];
    v.write_to(&mut buf);
    assert_eq!(Vec4::from_slice(&buf), v);
    assert_eq!(<Real as CurveValue>::norm(-3.0), 3.0);
    assert_eq!(Vec2::new(3.0, 4.0).norm(), 5.0);
}

// ---------------------------------------------------------------------------------------------
// Hermite: the glTF formula and the lecture's example

#[test]
fn hermite_matches_gltf_cubicspline_formula() {
    let (tight, _) = tols();
    let mut rng = Lcg(7);
    let n = 6;
    let times = uneven_times(&mut rng, n);
    let v: Vec<Vec3> = (0..n).map(|_| rng.vec3()).collect();
    let a: Vec<Vec3> = (0..n).map(|_| rng.vec3()).collect();
    let b: Vec<Vec3> = (0..n).map(|_| rng.vec3()).collect();
    let c = HermiteCurve::new(&times, &v, &a, &b).unwrap();
    for k in 0..n - 1 {
        let td = times[k + 1] - times[k];
        for s in [0.0, 0.1, 0.35, 0.5, 0.9] {
            let t = times[k] + s * td;
            let (s2, s3) = (s * s, s * s * s);
            // glTF 2.0, Appendix C, cubic spline interpolation.
            let p = v[k] * (2.0 * s3 - 3.0 * s2 + 1.0)
                + b[k] * (td * (s3 - 2.0 * s2 + s))
                + v[k + 1] * (-2.0 * s3 + 3.0 * s2)
                + a[k + 1] * (td * (s3 - s2));
            assert!(close(c.value(t), p, tight * 10.0), "k={k} s={s}");
        }
        // One-sided end derivatives are the tangents.
        assert!(close(c.velocity(times[k]), b[k], tight * 10.0));
        let e = limit_eps();
        assert!(close(
            c.velocity(times[k + 1] - td * e),
            a[k + 1],
            100.0 * e
        ));
    }
    // glTF's accessor layout gives the same curve.
    let data: Vec<Vec3> = (0..n).flat_map(|k| [a[k], v[k], b[k]]).collect();
    let g = HermiteCurve::from_gltf(&times, &data).unwrap();
    assert_eq!(g, c);
    check_derivatives(&c, &interior_times(&times, 0.05), "hermite");
}

#[test]
fn lecture_three_key_example_is_c1_with_w_on_both_sides() {
    // Keys p, q, r at a < b < c with tangents v, w, x; the second piece uses +w (c - b).
    let (tight, _) = tols();
    let (a, b, c) = (0.0, 1.0, 3.0);
    let (p, q, r) = (
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 2.0),
        Vec2::new(3.0, -1.0),
    );
    let (v, w, x) = (
        Vec2::new(1.0, 0.0),
        Vec2::new(0.5, 1.0),
        Vec2::new(0.0, -2.0),
    );
    let h00 = |u: Real| 2.0 * u * u * u - 3.0 * u * u + 1.0;
    let h01 = |u: Real| -2.0 * u * u * u + 3.0 * u * u;
    let h10 = |u: Real| u * u * u - 2.0 * u * u + u;
    let h11 = |u: Real| u * u * u - u * u;
    let gamma = |t: Real| {
        if t <= b {
            let u = (t - a) / (b - a);
            p * h00(u) + q * h01(u) + (v * h10(u) + w * h11(u)) * (b - a)
        } else {
            let u = (t - b) / (c - b);
            q * h00(u) + r * h01(u) + (w * h10(u) + x * h11(u)) * (c - b)
        }
    };
    let curve = HermiteCurve::from_slopes(&[a, b, c], &[p, q, r], &[v, w, x]).unwrap();
    for i in 0..=30 {
        let t = a + (c - a) * (i as Real) / 30.0;
        assert!(close(curve.value(t), gamma(t), tight * 10.0), "t = {t}");
    }
    assert!(
        is_continuous(&curve, b, 0) && is_continuous(&curve, b, 1),
        "not C1 at b"
    );
    assert!(close(curve.velocity(b), w, tight * 10.0));
}

// ---------------------------------------------------------------------------------------------
// Automatic tangents

#[test]
fn uniform_catmull_rom_matches_textbook_matrix_for_even_keys() {
    let (tight, _) = tols();
    let (_, v) = vec3_keys(3, 7);
    let dt = 0.4;
    let times: Vec<Real> = (0..7).map(|i| 1.0 + dt * i as Real).collect();
    let c = HermiteCurve::catmull_rom(&times, &v, CatmullRomKind::Uniform).unwrap();
    let m = BasisMatrix::catmull_rom();
    for k in 1..5 {
        let g = [v[k - 1], v[k], v[k + 1], v[k + 2]];
        for u in [0.0, 0.25, 0.5, 0.8] {
            let t = times[k] + u * dt;
            assert!(close(c.value(t), m.eval(&g, u), tight * 10.0));
            assert!(close(
                c.velocity(t),
                m.eval_derivative(&g, u, 1) / dt,
                tight * 10.0
            ));
            assert!(close(
                c.acceleration(t),
                m.eval_derivative(&g, u, 2) / (dt * dt),
                tight * 100.0
            ));
        }
    }
}

#[test]
fn catmull_rom_tangents_over_uneven_times() {
    let (tight, _) = tols();
    let (t, v) = vec3_keys(4, 6);
    let c = HermiteCurve::catmull_rom(&t, &v, CatmullRomKind::Uniform).unwrap();
    for k in 1..5 {
        let m = (v[k + 1] - v[k - 1]) / (t[k + 1] - t[k - 1]);
        assert!(close(c.out_tangents()[k], m, tight));
        assert_eq!(c.in_tangents()[k], c.out_tangents()[k]);
    }
    assert!(close(
        c.out_tangents()[0],
        (v[1] - v[0]) / (t[1] - t[0]),
        tight
    ));
    // Cardinal with tension 0 and KB with (0, 0, 0) are the same curve.
    let card = HermiteCurve::cardinal(&t, &v, 0.0).unwrap();
    let kb = HermiteCurve::kochanek_bartels(&t, &v, &[Tcb::default()]).unwrap();
    for k in 0..6 {
        assert!(close(card.out_tangents()[k], c.out_tangents()[k], tight));
        assert!(close(kb.in_tangents()[k], c.in_tangents()[k], tight));
    }
    // Tension 1 gives zero tangents.
    let flat = HermiteCurve::cardinal(&t, &v, 1.0).unwrap();
    assert!(flat.out_tangents().iter().all(|m| m.norm() == 0.0));
}

/// The Barry-Goldman pyramid, evaluated directly, for knots `tk` and points `p` (4 each), at
/// knot parameter `x` in `[tk[1], tk[2]]`.
fn barry_goldman(p: [Vec3; 4], tk: [Real; 4], x: Real) -> Vec3 {
    let lerp = |a: Vec3, b: Vec3, ta: Real, tb: Real| {
        a * ((tb - x) / (tb - ta)) + b * ((x - ta) / (tb - ta))
    };
    let a1 = lerp(p[0], p[1], tk[0], tk[1]);
    let a2 = lerp(p[1], p[2], tk[1], tk[2]);
    let a3 = lerp(p[2], p[3], tk[2], tk[3]);
    let b1 = lerp(a1, a2, tk[0], tk[2]);
    let b2 = lerp(a2, a3, tk[1], tk[3]);
    lerp(b1, b2, tk[1], tk[2])
}

#[test]
fn centripetal_and_chordal_equal_barry_goldman_when_times_follow_the_knots() {
    let (tight, _) = tols();
    for kind in [
        CatmullRomKind::Centripetal,
        CatmullRomKind::Chordal,
        CatmullRomKind::Alpha(0.3),
    ] {
        let (_, v) = vec3_keys(11, 6);
        let alpha = kind.alpha();
        let mut tk = vec![0.5];
        for k in 0..5 {
            tk.push(tk[k] + (v[k + 1] - v[k]).norm().powf(alpha));
        }
        let c = HermiteCurve::catmull_rom(&tk, &v, kind).unwrap();
        for k in 1..4 {
            for f in [0.1, 0.4, 0.6, 0.95] {
                let x = tk[k] + f * (tk[k + 1] - tk[k]);
                let bg = barry_goldman(
                    [v[k - 1], v[k], v[k + 1], v[k + 2]],
                    [tk[k - 1], tk[k], tk[k + 1], tk[k + 2]],
                    x,
                );
                assert!(close(c.value(x), bg, tight * 100.0), "{kind:?} k={k} f={f}");
            }
        }
        check_derivatives(&c, &interior_times(&tk, 0.05), "catmull-rom");
    }
}

#[test]
fn catmull_rom_repeated_point_has_zero_tangent() {
    let t = [0.0, 1.0, 2.0, 3.0];
    let v = [Vec2::ZERO, Vec2::ONE, Vec2::ONE, Vec2::new(3.0, 0.0)];
    let c = HermiteCurve::catmull_rom(&t, &v, CatmullRomKind::Centripetal).unwrap();
    assert_eq!(c.out_tangents()[1], Vec2::ZERO);
    assert_eq!(c.out_tangents()[2], Vec2::ZERO);
    assert!(c.value(1.5).is_finite());
}

#[test]
fn kochanek_bartels_formula_and_continuity_parameter() {
    let (tight, _) = tols();
    let (t, v) = vec3_keys(5, 5);
    let p = Tcb::new(0.3, -0.4, 0.6);
    let c = HermiteCurve::kochanek_bartels(&t, &v, &[p]).unwrap();
    for k in 1..4 {
        let (da, db) = (v[k] - v[k - 1], v[k + 1] - v[k]);
        let f = (1.0 - p.tension) / (t[k + 1] - t[k - 1]);
        let a = (da * ((1.0 + p.bias) * (1.0 + p.continuity))
            + db * ((1.0 - p.bias) * (1.0 - p.continuity)))
            * f;
        let b = (da * ((1.0 + p.bias) * (1.0 - p.continuity))
            + db * ((1.0 - p.bias) * (1.0 + p.continuity)))
            * f;
        assert!(close(c.in_tangents()[k], a, tight));
        assert!(close(c.out_tangents()[k], b, tight));
        // C != 0: the velocity jumps at the key (C0 only) ...
        assert!(jump(&c, t[k], 1, limit_eps()) > 1e-2);
        assert!(!is_continuous(&c, t[k], 1));
    }
    // ... and with C = 0 it does not (C1).
    let smooth = HermiteCurve::kochanek_bartels(&t, &v, &[Tcb::new(0.3, 0.0, 0.6)]).unwrap();
    for &tk in &t[1..4] {
        assert!(is_continuous(&smooth, tk, 1));
        assert!(!is_continuous(&smooth, tk, 2), "Kochanek-Bartels is not C2");
    }
    // Per-key parameters.
    let per_key: Vec<Tcb> = (0..5)
        .map(|k| Tcb::new(0.1 * k as Real, 0.0, -0.2))
        .collect();
    let pk = HermiteCurve::kochanek_bartels(&t, &v, &per_key).unwrap();
    let one = HermiteCurve::kochanek_bartels(&t, &v, &[per_key[2]]).unwrap();
    assert!(close(pk.out_tangents()[2], one.out_tangents()[2], tight));
    check_derivatives(&c, &interior_times(&t, 0.05), "kochanek-bartels");
}

#[test]
fn natural_spline_is_c2_with_free_ends() {
    let (tight, _) = tols();
    let (t, v) = vec3_keys(9, 8);
    let c = HermiteCurve::natural(&t, &v).unwrap();
    let n = t.len();
    let scale = 1.0 + v.iter().map(|x| x.norm()).fold(0.0, Real::max);
    assert!(c.acceleration(t[0]).norm() < tight * 1e3 * scale);
    assert!(c.acceleration(t[n - 1]).norm() < tight * 1e3 * scale);
    for &tk in &t[1..n - 1] {
        assert!(is_continuous(&c, tk, 0));
        assert!(is_continuous(&c, tk, 1), "C1 at {tk}");
        assert!(is_continuous(&c, tk, 2), "C2 at {tk}");
    }
    // The second derivatives from the left and right of each key agree to rounding: check the
    // polynomial limits exactly, without finite differences.
    for k in 1..n - 1 {
        let left = c.acceleration(t[k] - (t[k] - t[k - 1]) * 1e-12);
        let right = c.acceleration(t[k]);
        assert!(close(
            left,
            right,
            if Real::EPSILON < 1e-10 { 1e-8 } else { 1e-1 }
        ));
    }
    // Collinear keys give the straight line.
    let line: Vec<Vec3> = t.iter().map(|&x| Vec3::new(2.0 * x, -x, 1.0)).collect();
    let l = HermiteCurve::natural(&t, &line).unwrap();
    for x in interior_times(&t, 0.01) {
        assert!(close(l.value(x), Vec3::new(2.0 * x, -x, 1.0), tight * 10.0));
    }
    check_derivatives(&c, &interior_times(&t, 0.05), "natural");
}

// ---------------------------------------------------------------------------------------------
// Step and linear

#[test]
fn step_and_linear() {
    let t = [0.0, 1.0, 3.0];
    let v = [
        Vec2::new(0.0, 1.0),
        Vec2::new(2.0, 1.0),
        Vec2::new(3.0, -1.0),
    ];
    let s = StepCurve::new(&t, &v).unwrap();
    assert_eq!(s.value(-1.0), v[0]);
    assert_eq!(s.value(0.999), v[0]);
    assert_eq!(s.value(1.0), v[1]);
    assert_eq!(s.value(3.0), v[2]);
    assert_eq!(s.velocity(0.5), Vec2::ZERO);
    let one = StepCurve::new(&[2.0], &[5.0]).unwrap();
    assert_eq!(one.value(7.0), 5.0);
    let l = LinearCurve::new(&t, &v).unwrap();
    assert_eq!(l.value(2.0), Vec2::new(2.5, 0.0));
    assert_eq!(l.velocity(2.0), Vec2::new(0.5, -1.0));
    assert_eq!(
        l.velocity(1.0),
        Vec2::new(0.5, -1.0),
        "right derivative at a key"
    );
    assert_eq!(
        l.velocity(3.0),
        Vec2::new(0.5, -1.0),
        "left derivative at the last key"
    );
    assert_eq!(l.acceleration(2.0), Vec2::ZERO);
    check_derivatives(&l, &interior_times(&t, 0.05), "linear");
}

// ---------------------------------------------------------------------------------------------
// Basis matrices

#[test]
fn hermite_basis_matrix_equals_the_polynomials() {
    let (tight, _) = tols();
    let m = BasisMatrix::hermite();
    // The lecture's erratum: the second row is 0 0 3 -2.
    assert_eq!(m.matrix()[1], [0.0, 0.0, 3.0, -2.0]);
    let mut rng = Lcg(1);
    let g = [rng.vec3(), rng.vec3(), rng.vec3(), rng.vec3()];
    for i in 0..=20 {
        let u = i as Real / 20.0;
        let h00 = 2.0 * u * u * u - 3.0 * u * u + 1.0;
        let h01 = -2.0 * u * u * u + 3.0 * u * u;
        let h10 = u * u * u - 2.0 * u * u + u;
        let h11 = u * u * u - u * u;
        let poly = g[0] * h00 + g[1] * h01 + g[2] * h10 + g[3] * h11;
        assert!(close(m.eval(&g, u), poly, tight));
    }
}

#[test]
#[allow(clippy::needless_range_loop)]
fn basis_inverses_are_exact() {
    let (tight, _) = tols();
    for b in [
        BasisMatrix::hermite(),
        BasisMatrix::bezier(),
        BasisMatrix::catmull_rom(),
        BasisMatrix::b_spline(),
    ] {
        let (m, inv) = (b.matrix(), b.inverse());
        for i in 0..4 {
            for j in 0..4 {
                let x: Real = (0..4).map(|k| m[i][k] * inv[k][j]).sum();
                let id = if i == j { 1.0 } else { 0.0 };
                assert!((x - id).abs() < tight, "{} ({i},{j}) = {x}", b.name());
            }
        }
        assert_eq!(BasisMatrix::from_name(b.name()).unwrap(), b);
    }
    assert!(BasisMatrix::from_name("nurbs").is_err());
}

#[test]
fn known_conversions() {
    let (tight, _) = tols();
    let (p0, p1, p2, p3) = (1.0, -2.0, 4.0, 0.5);
    // Catmull-Rom -> Hermite: [P1, P2, (P2 - P0)/2, (P3 - P1)/2].
    let h = BasisMatrix::catmull_rom().convert(&[p0, p1, p2, p3], &BasisMatrix::hermite());
    let want = [p1, p2, (p2 - p0) / 2.0, (p3 - p1) / 2.0];
    for (a, b) in h.iter().zip(want) {
        assert!((a - b).abs() < tight);
    }
    // Hermite -> Bezier: [p, p + v/3, q - w/3, q].
    let bz = BasisMatrix::hermite().convert(&[p0, p1, p2, p3], &BasisMatrix::bezier());
    let want = [p0, p0 + p2 / 3.0, p1 - p3 / 3.0, p1];
    for (a, b) in bz.iter().zip(want) {
        assert!((a - b).abs() < tight);
    }
}

proptest! {
    #[test]
    fn conversions_between_bases_give_the_same_curve(
        g in proptest::array::uniform4(proptest::array::uniform3(-10.0f64..10.0)),
        from in 0usize..4, to in 0usize..4, u in 0.0f64..=1.0,
    ) {
        let (tight, _) = tols();
        let bases = [BasisMatrix::hermite(), BasisMatrix::bezier(), BasisMatrix::catmull_rom(), BasisMatrix::b_spline()];
        let g: [Vec3; 4] = g.map(|c| Vec3::new(c[0] as Real, c[1] as Real, c[2] as Real));
        let u = u as Real;
        let g2 = bases[from].convert(&g, &bases[to]);
        for order in 0..3 {
            let a = bases[from].eval_derivative(&g, u, order);
            let b = bases[to].eval_derivative(&g2, u, order);
            prop_assert!(close(a, b, tight * 100.0), "{} -> {} order {order}: {a:?} vs {b:?}", bases[from].name(), bases[to].name());
        }
        // And back.
        let g3 = bases[to].convert(&g2, &bases[from]);
        for (a, b) in g.iter().zip(g3) {
            prop_assert!(close(*a, b, tight * 1000.0));
        }
    }

    #[test]
    fn hermite_derivatives_match_finite_differences(seed in 0u64..10_000) {
        let mut rng = Lcg(seed);
        let n = 2 + (seed % 5) as usize;
        let t = uneven_times(&mut rng, n);
        let v: Vec<Vec3> = (0..n).map(|_| rng.vec3()).collect();
        let a: Vec<Vec3> = (0..n).map(|_| rng.vec3()).collect();
        let b: Vec<Vec3> = (0..n).map(|_| rng.vec3()).collect();
        let c = HermiteCurve::new(&t, &v, &a, &b).unwrap();
        check_derivatives(&c, &interior_times(&t, 0.05), "hermite");
        // C0 at every key, whatever the tangents.
        for &tk in &t[1..n - 1] {
            prop_assert!(is_continuous(&c, tk, 0));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Extrapolation

#[test]
fn extrapolation_modes() {
    let (tight, _) = tols();
    let t = [1.0, 2.0, 4.0];
    let v = [0.0, 2.0, 1.0];
    let base = HermiteCurve::catmull_rom(&t, &v, CatmullRomKind::Uniform).unwrap();
    let (a, b, len) = (1.0, 4.0, 3.0);
    // Clamp (the default).
    assert_eq!(base.value(0.0), 0.0);
    assert_eq!(base.value(9.0), 1.0);
    assert_eq!(base.velocity(9.0), 0.0);
    // Linear, independently at each end.
    let c = base
        .clone()
        .with_extrapolation(Extrapolate::Linear, Extrapolate::Clamp);
    let va = base.velocity(a);
    assert!((c.value(a - 2.0) - (v[0] - 2.0 * va)).abs() < tight);
    assert_eq!(c.velocity(a - 2.0), va);
    assert_eq!(c.acceleration(a - 2.0), 0.0);
    assert_eq!(c.value(b + 2.0), 1.0);
    // Repeat.
    let c = base
        .clone()
        .with_extrapolation(Extrapolate::Repeat, Extrapolate::Repeat);
    for x in [1.3, 2.5, 3.9] {
        for n in [-2.0, -1.0, 1.0, 3.0] {
            let s = c.sample(x + n * len);
            let r = base.sample(x);
            assert!((s.value - r.value).abs() < tight * 10.0);
            assert!((s.velocity - r.velocity).abs() < tight * 10.0);
            assert!((s.acceleration - r.acceleration).abs() < tight * 10.0);
        }
    }
    // Repeat with offset: adds c(b) - c(a) = 1 per cycle.
    let c = base
        .clone()
        .with_extrapolation(Extrapolate::RepeatOffset, Extrapolate::RepeatOffset);
    for n in [-2.0, -1.0, 1.0, 2.0] {
        let x: Real = 2.7;
        assert!((c.value(x + n * len) - (base.value(x) + n)).abs() < tight * 10.0);
        assert!((c.velocity(x + n * len) - base.velocity(x)).abs() < tight * 10.0);
    }
    // The offset makes the cycles join: value continuous at the seams.
    assert!((c.value(b + 1e-9) - c.value(b)).abs() < 1e-3);
    // Ping-pong: odd cycles run backwards with negated velocity.
    let c = base
        .clone()
        .with_extrapolation(Extrapolate::PingPong, Extrapolate::PingPong);
    let x: Real = 1.6;
    assert!((c.value(b + (b - x)) - base.value(x)).abs() < tight * 10.0);
    assert!((c.velocity(b + (b - x)) + base.velocity(x)).abs() < tight * 10.0);
    assert!((c.value(x + 2.0 * len) - base.value(x)).abs() < tight * 10.0);
    assert!((c.value(a - (x - a)) - base.value(x)).abs() < tight * 10.0);
    assert!((c.velocity(a - (x - a)) + base.velocity(x)).abs() < tight * 10.0);
    // Derivatives consistent with the values outside the domain, for every mode.
    for mode in [
        Extrapolate::Clamp,
        Extrapolate::Linear,
        Extrapolate::Repeat,
        Extrapolate::RepeatOffset,
        Extrapolate::PingPong,
    ] {
        let c = base.clone().with_extrapolation(mode, mode);
        check_derivatives(&c, &[-3.3, -1.1, 0.2, 5.3, 6.6, 9.1], mode.name());
        assert_eq!(Extrapolate::from_name("x", mode.name()).unwrap(), mode);
    }
    assert!(Extrapolate::from_name("extrapolate", "wrap").is_err());
    // The adaptor does the same for any curve.
    let ad = base
        .clone()
        .extrapolated(Extrapolate::PingPong, Extrapolate::Linear);
    let own = base
        .clone()
        .with_extrapolation(Extrapolate::PingPong, Extrapolate::Linear);
    for x in [-5.0, -0.5, 2.0, 4.5, 11.0] {
        assert_eq!(ad.sample(x), own.sample(x));
    }
}

#[test]
fn reversed_adaptor() {
    let (t, v) = vec3_keys(21, 4);
    let c = HermiteCurve::natural(&t, &v).unwrap();
    let r = (&c).reversed();
    let (a, b) = (t[0], t[3]);
    let x = a + 0.3 * (b - a);
    assert_eq!(r.value(x), c.value(a + b - x));
    assert_eq!(r.velocity(x), -c.velocity(a + b - x));
    check_derivatives(
        &r,
        &interior_times(&t, 0.05)
            .iter()
            .map(|&x| a + b - x)
            .collect::<Vec<_>>(),
        "reversed",
    );
}

// ---------------------------------------------------------------------------------------------
// Bezier

/// Independent evaluation of one Bezier segment: bisection on x(u) = t to the last bit.
fn bezier_by_bisection(p: [(Real, Real); 4], t: Real) -> Real {
    let bern = |u: Real, c: [Real; 4]| {
        let w = 1.0 - u;
        c[0] * w * w * w + 3.0 * c[1] * u * w * w + 3.0 * c[2] * u * u * w + c[3] * u * u * u
    };
    let xs = p.map(|q| q.0);
    let ys = p.map(|q| q.1);
    let (mut lo, mut hi): (Real, Real) = (0.0, 1.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if bern(m, xs) < t {
            lo = m;
        } else {
            hi = m;
        }
    }
    bern(0.5 * (lo + hi), ys)
}

#[test]
fn bezier_free_handles_against_bisection_and_derivatives() {
    let (tight, _) = tols();
    let mut rng = Lcg(77);
    let n = 5;
    let times = uneven_times(&mut rng, n);
    let keys: Vec<BezierKey<Real>> = (0..n)
        .map(|k| {
            let v = rng.range(-2.0, 2.0);
            // Handle time offsets up to 0.9 of the neighbouring interval: some pairs overlap.
            let hl = if k > 0 { times[k] - times[k - 1] } else { 1.0 };
            let hr = if k + 1 < n {
                times[k + 1] - times[k]
            } else {
                1.0
            };
            BezierKey::new(times[k], v).with_handles(
                (
                    times[k] - rng.range(0.05, 0.9) * hl,
                    v + rng.range(-3.0, 3.0),
                ),
                (
                    times[k] + rng.range(0.05, 0.9) * hr,
                    v + rng.range(-3.0, 3.0),
                ),
            )
        })
        .collect();
    let c = BezierCurve::new(&keys).unwrap();
    let (l, r) = (c.left_handles(), c.right_handles());
    for i in 0..n - 1 {
        // Handles clamped: offsets add up to at most the interval.
        let a = r[i].0 - times[i];
        let b = times[i + 1] - l[i + 1].0;
        assert!(
            a > 0.0 && b > 0.0 && a + b <= (times[i + 1] - times[i]) * (1.0 + 4.0 * Real::EPSILON)
        );
        let p = [
            (times[i], keys[i].value),
            r[i],
            l[i + 1],
            (times[i + 1], keys[i + 1].value),
        ];
        for f in [0.01, 0.3, 0.5, 0.77, 0.99] {
            let t = times[i] + f * (times[i + 1] - times[i]);
            let want = bezier_by_bisection(p, t);
            assert!(
                (c.value(t) - want).abs() < tight * 100.0,
                "seg {i} f {f}: {} vs {want}",
                c.value(t)
            );
        }
    }
    check_derivatives(&c, &interior_times(&times, 0.05), "bezier free");
}

#[test]
fn bezier_auto_is_hermite_with_mean_slopes() {
    let (tight, _) = tols();
    let (t, v) = vec3_keys(31, 6);
    let keys: Vec<BezierKey<Vec3>> = t
        .iter()
        .zip(&v)
        .map(|(&t, &v)| BezierKey::new(t, v).with_kinds(HandleKind::Auto, HandleKind::Auto))
        .collect();
    let c = BezierCurve::new(&keys).unwrap();
    let n = t.len();
    let mut m = vec![Vec3::ZERO; n];
    m[0] = (v[1] - v[0]) / (t[1] - t[0]);
    m[n - 1] = (v[n - 1] - v[n - 2]) / (t[n - 1] - t[n - 2]);
    for k in 1..n - 1 {
        m[k] =
            ((v[k] - v[k - 1]) / (t[k] - t[k - 1]) + (v[k + 1] - v[k]) / (t[k + 1] - t[k])) * 0.5;
    }
    let h = HermiteCurve::from_slopes(&t, &v, &m).unwrap();
    for x in interior_times(&t, 0.0) {
        let (a, b) = (c.sample(x), h.sample(x));
        assert!(close(a.value, b.value, tight * 10.0));
        assert!(close(a.velocity, b.velocity, tight * 100.0));
        assert!(close(a.acceleration, b.acceleration, tight * 1e4));
    }
    // C1 at the keys.
    for &tk in &t[1..n - 1] {
        assert!(is_continuous(&c, tk, 0) && is_continuous(&c, tk, 1));
    }
}

#[test]
fn bezier_auto_clamped_is_flat_at_extrema_and_does_not_overshoot() {
    let t = [0.0, 1.0, 1.5, 4.0, 5.0, 5.2];
    let v = [0.0, 2.0, 2.1, 5.0, 1.0, 1.0];
    let keys: Vec<BezierKey<Real>> = t
        .iter()
        .zip(&v)
        .map(|(&t, &v)| BezierKey::new(t, v))
        .collect();
    let c = BezierCurve::new(&keys).unwrap();
    assert_eq!(c.velocity(0.0), 0.0, "flat at the first key");
    assert_eq!(c.velocity(4.0), 0.0, "flat at the maximum");
    assert_eq!(c.velocity(5.0), 0.0, "flat where level with a neighbour");
    assert_eq!(c.velocity(5.2), 0.0, "flat at the last key");
    // No overshoot: every segment stays within its keys' values.
    for i in 0..t.len() - 1 {
        let (lo, hi) = (v[i].min(v[i + 1]), v[i].max(v[i + 1]));
        for j in 0..=100 {
            let x = t[i] + (t[i + 1] - t[i]) * j as Real / 100.0;
            let y = c.value(x);
            assert!(
                y >= lo - 1e-6 && y <= hi + 1e-6,
                "segment {i}: {y} outside [{lo}, {hi}]"
            );
        }
    }
    // Plain auto overshoots on the same data (so the test above can fail): past the maximum.
    let auto: Vec<BezierKey<Real>> = keys
        .iter()
        .map(|k| k.with_kinds(HandleKind::Auto, HandleKind::Auto))
        .collect();
    let a = BezierCurve::new(&auto).unwrap();
    assert!((0..=100).any(|j| a.value(1.5 + 2.5 * j as Real / 100.0) > 5.0 + 1e-3));
}

#[test]
fn bezier_vector_and_aligned_handles() {
    let (tight, _) = tols();
    let t = [0.0, 1.0, 3.0];
    let v = [0.0, 3.0, 1.0];
    let keys = [
        BezierKey::new(0.0, 0.0).with_kinds(HandleKind::Vector, HandleKind::Vector),
        BezierKey::new(1.0, 3.0)
            .with_handles((0.8, 2.0), (1.5, 0.0))
            .with_kinds(HandleKind::Free, HandleKind::Aligned),
        BezierKey::new(3.0, 1.0).with_kinds(HandleKind::Vector, HandleKind::Vector),
    ];
    let c = BezierCurve::new(&keys).unwrap();
    // Vector: a third of the way to the neighbour.
    assert_eq!(c.right_handles()[0], (1.0 / 3.0, 1.0));
    assert!((c.left_handles()[2].0 - (3.0 - 2.0 / 3.0)).abs() < tight);
    assert!((c.left_handles()[2].1 - (1.0 + 2.0 / 3.0)).abs() < tight);
    // Aligned right handle of key 1: the left handle's slope (5), its own time offset (0.5).
    let r = c.right_handles()[1];
    assert!((r.0 - 1.5).abs() < tight && (r.1 - 5.5).abs() < tight * 10.0);
    assert!((c.velocity(1.0) - 5.0).abs() < tight * 100.0);
    assert!(is_continuous(&c, 1.0, 1), "aligned is C1");
    // The vector handles of key 2 point at different neighbours: a corner.
    let _ = c;
    let _ = (t, v);
}

#[test]
fn every_invalid_input() {
    let t = [0.0, 1.0, 2.0];
    let v = [0.0, 1.0, 0.0];
    // Too few keys, per kind.
    {
        assert!(matches!(
            LinearCurve::new(&[0.0], &[1.0]),
            Err(Error::TooFewKeys {
                needed: 2,
                found: 1,
                ..
            })
        ));
        assert!(matches!(
            StepCurve::<Real>::new(&[], &[]),
            Err(Error::TooFewKeys {
                needed: 1,
                found: 0,
                ..
            })
        ));
        assert!(matches!(
            HermiteCurve::natural(&[0.0], &[1.0]),
            Err(Error::TooFewKeys { .. })
        ));
        assert!(matches!(
            BezierCurve::new(&[BezierKey::new(0.0, 1.0)]),
            Err(Error::TooFewKeys { .. })
        ));
    }
    // Times not increasing: index and values.
    {
        let e =
            HermiteCurve::catmull_rom(&[0.0, 2.0, 1.0], &v, CatmullRomKind::Uniform).unwrap_err();
        assert_eq!(
            e,
            Error::NotIncreasing {
                what: "times",
                index: 2,
                previous: 2.0,
                value: 1.0
            }
        );
    }
    // Non-finite value: the key index and the value.
    {
        let e = LinearCurve::new(
            &t,
            &[Vec2::ZERO, Vec2::new(1.0, Real::INFINITY), Vec2::ZERO],
        )
        .unwrap_err();
        assert!(
            matches!(e, Error::NonFinite { what: "values", index: 1, value } if value == f64::INFINITY)
        );
        let e = HermiteCurve::new(&t, &v, &v, &[0.0, Real::NAN, 0.0]).unwrap_err();
        assert!(matches!(
            e,
            Error::NonFinite {
                what: "out_tangents",
                index: 1,
                ..
            }
        ));
    }
    // Wrong lengths.
    {
        let e = HermiteCurve::new(&t, &v, &v[..2], &v).unwrap_err();
        assert!(matches!(
            e,
            Error::Length {
                what: "in_tangents",
                found: 2,
                ..
            }
        ));
        let e = HermiteCurve::kochanek_bartels(&t, &v, &[Tcb::default(); 2]).unwrap_err();
        assert!(matches!(
            e,
            Error::Length {
                what: "tcb",
                found: 2,
                ..
            }
        ));
        assert!(HermiteCurve::from_gltf(&t, &v).is_err());
    }
    // Bad parameters.
    {
        let e =
            HermiteCurve::kochanek_bartels(&t, &v, &[Tcb::new(Real::NAN, 0.0, 0.0)]).unwrap_err();
        assert!(matches!(
            e,
            Error::NonFinite {
                what: "tcb",
                index: 0,
                ..
            }
        ));
        assert!(HermiteCurve::catmull_rom(&t, &v, CatmullRomKind::Alpha(1.5)).is_err());
        assert!(CatmullRomKind::from_name("sideways").is_err());
        assert!(HandleKind::from_name("kinds", 3, "smooth")
            .unwrap_err()
            .to_string()
            .contains("index 3"));
    }
    // Bezier handles pointing the wrong way in time.
    {
        let keys = [
            BezierKey::new(0.0, 0.0),
            BezierKey::new(1.0, 1.0).with_handles((1.2, 1.0), (1.5, 1.0)),
            BezierKey::new(2.0, 0.0),
        ];
        let e = BezierCurve::new(&keys).unwrap_err();
        assert!(e.to_string().contains("left handle of key 1"), "{e}");
        let keys = [
            BezierKey::new(0.0, 0.0).with_handles((-1.0, 0.0), (0.0, 1.0)),
            BezierKey::new(2.0, 0.0),
        ];
        assert!(BezierCurve::new(&keys)
            .unwrap_err()
            .to_string()
            .contains("right handle of key 0"));
        let keys = [
            BezierKey::new(0.0, 0.0).with_handles((-1.0, Real::NAN), (0.5, 1.0)),
            BezierKey::new(2.0, 0.0),
        ];
        assert!(matches!(
            BezierCurve::new(&keys),
            Err(Error::NonFinite {
                what: "handles",
                index: 0,
                ..
            })
        ));
    }
    // Batch evaluation: non-finite time, wrong output length, bad order.
    {
        let c = LinearCurve::new(&t, &v).unwrap();
        let mut out = [0.0; 2];
        assert!(matches!(
            evaluate_into(&c, &[0.0, Real::NAN], 0, &mut out),
            Err(Error::NonFinite {
                what: "t",
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            evaluate_into(&c, &[0.0], 0, &mut out),
            Err(Error::Length { what: "out", .. })
        ));
        assert!(matches!(
            evaluate_into(&c, &[0.0, 1.0], 3, &mut out),
            Err(Error::InvalidArgument { .. })
        ));
    }
    // Arc length: bad tolerance.
    {
        let c = LinearCurve::new(&t, &v).unwrap();
        assert!(ArcLength::new(&c, &t, 0.0).is_err());
        assert!(ArcLength::new(&c, &t, Real::NAN).is_err());
    }
}

#[test]
fn batch_evaluation_equals_single_calls() {
    let (t, v) = vec3_keys(41, 9);
    let c = HermiteCurve::catmull_rom(&t, &v, CatmullRomKind::Centripetal)
        .unwrap()
        .with_extrapolation(Extrapolate::PingPong, Extrapolate::Linear);
    let mut rng = Lcg(5);
    let (a, b) = (t[0], t[8]);
    let mut times: Vec<Real> = (0..700).map(|_| rng.range(a - 5.0, b + 5.0)).collect();
    times.extend(t.iter().copied());
    let mut sorted = times.clone();
    sorted.sort_by(|x, y| x.total_cmp(y));
    for ts in [&times, &sorted] {
        for order in 0..3 {
            let mut out = vec![0.0; ts.len() * 3];
            evaluate_into(&c, ts, order, &mut out).unwrap();
            for (i, &x) in ts.iter().enumerate() {
                assert_eq!(
                    Vec3::from_slice(&out[3 * i..]),
                    c.derivative(x, order),
                    "t = {x}"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Arc length

#[test]
fn arc_length_of_a_parabola() {
    // p(t) = (t, t²) on [0, 1.5] exactly, as a two-key Hermite curve; the length is known.
    let c = HermiteCurve::new(
        &[0.0, 1.5],
        &[Vec2::ZERO, Vec2::new(1.5, 2.25)],
        &[Vec2::X, Vec2::new(1.0, 3.0)],
        &[Vec2::X, Vec2::new(1.0, 3.0)],
    )
    .unwrap();
    assert!((c.value(0.7) - Vec2::new(0.7, 0.49)).length() < 1e-6);
    let exact = |t: Real| 0.5 * t * (1.0 + 4.0 * t * t).sqrt() + 0.25 * (2.0 * t).asinh();
    let tol = if Real::EPSILON < 1e-10 { 1e-10 } else { 1e-4 };
    let table = ArcLength::new(&c, c.keys().times(), tol).unwrap();
    assert!(
        (table.length() - exact(1.5)).abs() <= tol,
        "{} vs {}",
        table.length(),
        exact(1.5)
    );
    for i in 0..=50 {
        let t = 1.5 * i as Real / 50.0;
        assert!((table.arc_length_at(&c, t) - exact(t)).abs() <= tol);
        let s = table.length() * i as Real / 50.0;
        let back = table.time_at(&c, s);
        assert!((exact(back) - s).abs() <= tol, "s = {s}");
    }
    // Chords of equal steps of s on this gently curved path are all (nearly) equal.
    let unit = table.reparametrise(&c);
    let ds = table.length() / 500.0;
    for j in 0..500 {
        let chord = (unit.value(ds * (j + 1) as Real) - unit.value(ds * j as Real)).length();
        assert!(
            (chord - ds).abs() <= 2.0 * tol + ds * ds * ds * 2.0,
            "step {j}"
        );
    }
}

#[test]
fn arc_length_reparametrisation_has_unit_speed() {
    // A wiggly 3-D Catmull-Rom curve over uneven times, with speed varying a lot.
    let (t, v) = vec3_keys(99, 8);
    let c = HermiteCurve::catmull_rom(&t, &v, CatmullRomKind::Centripetal).unwrap();
    let tol = if Real::EPSILON < 1e-10 { 1e-9 } else { 1e-3 };
    let table = ArcLength::new(&c, c.keys().times(), tol).unwrap();
    let unit = table.reparametrise(&c);
    let total = table.length();
    // Speed error, measured: the length of the original curve between the times of equal
    // steps of s, by composite Simpson's rule (independent of the table), against the step.
    let keys = c.keys().times().to_vec();
    let simpson1 = |a: Real, b: Real| {
        let m = 64;
        let h = (b - a) / m as Real;
        let f = |x: Real| c.velocity(x).length();
        let mut sum = f(a) + f(b);
        for i in 1..m {
            sum += f(a + h * i as Real) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    };
    // Split at the keys, where the speed is only C0 in its derivative.
    let simpson = |a: Real, b: Real| {
        let mut cuts: Vec<Real> = keys.iter().copied().filter(|&k| k > a && k < b).collect();
        cuts.insert(0, a);
        cuts.push(b);
        cuts.windows(2).map(|w| simpson1(w[0], w[1])).sum::<Real>()
    };
    let steps = 1000;
    let ds = total / steps as Real;
    let mut worst: Real = 0.0;
    let mut prev = unit.time_at(0.0);
    for j in 0..steps {
        let next = unit.time_at(ds * (j + 1) as Real);
        worst = worst.max((simpson(prev, next) - ds).abs());
        prev = next;
    }
    let tol_f = if Real::EPSILON < 1e-10 {
        2.0 * tol
    } else {
        20.0 * tol
    };
    assert!(worst <= tol_f, "worst speed error {worst} per step {ds}");
    // The constant speed also shows in the original curve's arc length.
    for j in 0..=20 {
        let s = total * j as Real / 20.0;
        assert!((table.arc_length_at(&c, unit.time_at(s)) - s).abs() <= tol);
        let sp = unit.velocity(s).length();
        assert!((sp - 1.0).abs() < 1e-4, "unit tangent {sp}");
    }
    check_derivatives(
        &unit,
        &[0.1 * total, 0.33 * total, 0.71 * total],
        "arc-length curve",
    );
}

#[test]
fn arc_length_of_a_polyline_is_exact() {
    let t = [0.0, 1.0, 1.5, 4.0];
    let v = [
        Vec3::ZERO,
        Vec3::new(3.0, 4.0, 0.0),
        Vec3::new(3.0, 4.0, 2.0),
        Vec3::new(0.0, 0.0, 2.0),
    ];
    let c = LinearCurve::new(&t, &v).unwrap();
    let table = ArcLength::new(&c, &t, 1e-6).unwrap();
    assert!((table.length() - 12.0).abs() < 1e-5);
    assert_eq!(table.intervals(), 6, "straight pieces need no subdivision");
}
