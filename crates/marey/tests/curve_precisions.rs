//! The curve API from outside the crate, in both precisions: `marey::f32` and `marey::f64` build
//! the same curves from the same source, and agree to f32 precision.

use marey::{f32 as s, f64 as d};

fn keys() -> (Vec<f64>, Vec<[f64; 3]>) {
    let times = vec![0.0, 0.4, 1.5, 1.9, 3.2, 4.0];
    let values = vec![
        [0.0, 1.0, -1.0],
        [1.0, 0.5, 0.0],
        [0.3, -0.7, 2.0],
        [2.0, 0.0, 1.0],
        [1.5, 1.5, -0.5],
        [0.0, 0.2, 0.1],
    ];
    (times, values)
}

/// Evaluates the same kind of curve in both precisions at `n` times spanning and exceeding the
/// domain, for derivatives 0..=2, and returns the worst relative difference.
fn worst(kind: &str) -> f64 {
    let (t, v) = keys();
    let t32: Vec<f32> = t.iter().map(|&x| x as f32).collect();
    let v64: Vec<d::Vec3> = v.iter().map(|a| d::Vec3::from_array(*a)).collect();
    let v32: Vec<s::Vec3> = v
        .iter()
        .map(|a| s::Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32))
        .collect();
    use d::curve::Extrapolate as E64;
    use s::curve::Extrapolate as E32;
    let (c64, c32): (
        Box<dyn d::curve::Curve<d::Vec3>>,
        Box<dyn s::curve::Curve<s::Vec3>>,
    ) = match kind {
        "natural" => (
            Box::new(
                d::curve::HermiteCurve::natural(&t, &v64)
                    .unwrap()
                    .with_extrapolation(E64::Linear, E64::RepeatOffset),
            ),
            Box::new(
                s::curve::HermiteCurve::natural(&t32, &v32)
                    .unwrap()
                    .with_extrapolation(E32::Linear, E32::RepeatOffset),
            ),
        ),
        "chordal" => (
            Box::new(
                d::curve::HermiteCurve::catmull_rom(&t, &v64, d::curve::CatmullRomKind::Chordal)
                    .unwrap(),
            ),
            Box::new(
                s::curve::HermiteCurve::catmull_rom(&t32, &v32, s::curve::CatmullRomKind::Chordal)
                    .unwrap(),
            ),
        ),
        "tcb" => (
            Box::new(
                d::curve::HermiteCurve::kochanek_bartels(
                    &t,
                    &v64,
                    &[d::curve::Tcb::new(0.2, 0.3, -0.4)],
                )
                .unwrap(),
            ),
            Box::new(
                s::curve::HermiteCurve::kochanek_bartels(
                    &t32,
                    &v32,
                    &[s::curve::Tcb::new(0.2, 0.3, -0.4)],
                )
                .unwrap(),
            ),
        ),
        "bezier" => {
            let k64: Vec<_> = t
                .iter()
                .zip(&v64)
                .map(|(&t, &v)| d::curve::BezierKey::new(t, v))
                .collect();
            let k32: Vec<_> = t32
                .iter()
                .zip(&v32)
                .map(|(&t, &v)| s::curve::BezierKey::new(t, v))
                .collect();
            (
                Box::new(
                    d::curve::BezierCurve::new(&k64)
                        .unwrap()
                        .with_extrapolation(E64::PingPong, E64::Repeat),
                ),
                Box::new(
                    s::curve::BezierCurve::new(&k32)
                        .unwrap()
                        .with_extrapolation(E32::PingPong, E32::Repeat),
                ),
            )
        }
        _ => unreachable!(),
    };
    let mut worst: f64 = 0.0;
    for i in 0..=400 {
        let x = -2.0 + 8.0 * i as f64 / 400.0;
        for order in 0..3 {
            let a = c64.derivative(x, order);
            let b = c32.derivative(x as f32, order);
            let b = d::Vec3::new(b.x as f64, b.y as f64, b.z as f64);
            // Times near keys (or their images under repeat and ping-pong) can fall on different
            // sides in f32; the derivatives may differ there by a jump.
            let near = |y: f64, period: f64| {
                let r = y.rem_euclid(period);
                r.min(period - r) < 1e-4
            };
            let near_key = t.iter().any(|&k| near(x - k, 4.0) || near(x + k, 8.0));
            if !near_key {
                let e = (a - b).length() / (1.0 + a.length());
                worst = worst.max(e);
            }
        }
    }
    worst
}

#[test]
fn f32_and_f64_agree() {
    for kind in ["natural", "chordal", "tcb", "bezier"] {
        let w = worst(kind);
        assert!(w < 2e-4, "{kind}: f32 and f64 differ by {w}");
    }
}

#[test]
fn adaptors_and_tables_from_outside() {
    use d::curve::{ArcLength, Curve, CurveExt, Extrapolate, LinearCurve};
    let c = LinearCurve::new(
        &[0.0, 1.0, 2.0],
        &[
            d::Vec2::ZERO,
            d::Vec2::new(3.0, 4.0),
            d::Vec2::new(3.0, 0.0),
        ],
    )
    .unwrap();
    let r = (&c).reversed();
    assert_eq!(r.value(0.0), d::Vec2::new(3.0, 0.0));
    let e = (&c).extrapolated(Extrapolate::Linear, Extrapolate::Repeat);
    assert_eq!(e.value(-1.0), d::Vec2::new(-3.0, -4.0));
    assert_eq!(e.value(2.5), c.value(0.5));
    let table = ArcLength::new(&c, c.keys().times(), 1e-12).unwrap();
    assert!((table.length() - 9.0).abs() < 1e-12);
    let unit = table.reparametrise(&c);
    assert!((unit.value(5.0) - d::Vec2::new(3.0, 4.0)).length() < 1e-9);
    let mut out = vec![0.0; 6];
    d::curve::evaluate_into(&c, &[0.0, 0.5, 2.0], 1, &mut out).unwrap();
    assert_eq!(out, [3.0, 4.0, 3.0, 4.0, 0.0, -4.0]);
}
