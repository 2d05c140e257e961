//! The charts' content: the interpolation comparison against the closed forms, gimbal lock
//! where the middle angle locks (±90°, or 0°/180° for proper Euler sequences), the SVG's pixels mapped back to the data, PNG pixels of each
//! line's colour, and the same bytes twice.

use marey::f64::euler::EulerSequence;
use marey::f64::Quat;
use marey_plot::chart::colour;
use marey_plot::series::{compare_chart, gimbal_chart, Compare};
use marey_plot::{csv, png, svg, Chart};

const ALL: [Compare; 4] = [
    Compare::Lerp,
    Compare::Nlerp,
    Compare::Slerp,
    Compare::Squad,
];

fn line<'a>(chart: &'a Chart, name: &str) -> &'a [f64] {
    &chart
        .panels
        .iter()
        .flat_map(|p| &p.lines)
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no line {name:?}"))
        .ys
}

/// 120° about a tilted axis: far enough for lerp's speed to vary a lot.
fn two_keys() -> [[f64; 4]; 2] {
    let axis = marey::f64::Vec3::new(1.0, 2.0, 2.0).normalize();
    let q1 = Quat::from_axis_angle(axis, 120f64.to_radians());
    [[0.0, 0.0, 0.0, 1.0], q1.to_array()]
}

#[test]
fn slerp_speed_is_constant_and_lerps_is_not() {
    let chart = compare_chart(&ALL, &two_keys(), 100).unwrap();
    let theta = 120f64.to_radians();
    assert_eq!(chart.xs.len(), 101);
    for (u, w) in chart.xs.iter().zip(line(&chart, "slerp speed")) {
        assert!((w - theta).abs() < 1e-9, "slerp speed {w} at u = {u}");
    }
    // slerp's angle grows linearly: u θ.
    for (u, a) in chart.xs.iter().zip(line(&chart, "slerp angle")) {
        assert!((a - u * theta).abs() < 1e-9, "slerp angle {a} at u = {u}");
    }
    for name in ["lerp speed", "nlerp speed"] {
        let w = line(&chart, name);
        let (lo, hi) = w
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
        assert!(hi - lo > 0.3, "{name} varies only from {lo} to {hi}");
        // nlerp covers the same angle as slerp over u but faster in the middle and slower at
        // the ends.
        assert!(
            w[50] > theta && w[0] < theta && w[100] < theta,
            "{name}: {w:?}"
        );
    }
    // lerp's quaternion is not unit between the keys; the others are.
    let norm = line(&chart, "lerp norm");
    // |(q0 + q1) / 2| = cos(θ / 4) for unit keys θ apart.
    assert!((norm[50] - (30f64.to_radians()).cos()).abs() < 1e-12);
    for name in ["nlerp norm", "slerp norm", "squad norm"] {
        assert!(
            line(&chart, name).iter().all(|n| (n - 1.0).abs() < 1e-12),
            "{name}"
        );
    }
    // Every method starts at the first key and ends at the last.
    for m in ALL {
        let a = line(&chart, &format!("{} angle", m.name()));
        assert!(a[0].abs() < 1e-9, "{m:?} at u = 0: {}", a[0]);
        assert!((a[100] - theta).abs() < 1e-9, "{m:?} at u = 1: {}", a[100]);
    }
    // squad through two keys is slerp.
    let (s, q) = (line(&chart, "squad angle"), line(&chart, "slerp angle"));
    assert!(s.iter().zip(q).all(|(a, b)| (a - b).abs() < 1e-9));
}

#[test]
fn via_keys_are_marked_and_slerp_is_constant_per_segment() {
    let z90 = Quat::from_rotation_z(90f64.to_radians()).to_array();
    let x90z90 = (Quat::from_rotation_z(90f64.to_radians())
        * Quat::from_rotation_x(60f64.to_radians()))
    .to_array();
    let keys = [[0.0, 0.0, 0.0, 1.0], z90, x90z90];
    let chart = compare_chart(&ALL, &keys, 100).unwrap();
    let angle = &chart.panels[0].lines[2];
    assert_eq!(angle.name, "slerp angle");
    assert_eq!(angle.keys, vec![0, 50, 100]);
    // Each segment is 1/2 of u: speeds 2 · 90° and 2 · 60°.
    let w = line(&chart, "slerp speed");
    assert!(w[..50]
        .iter()
        .all(|w| (w - 2.0 * 90f64.to_radians()).abs() < 1e-9));
    assert!(w[51..]
        .iter()
        .all(|w| (w - 2.0 * 60f64.to_radians()).abs() < 1e-9));
    assert!((line(&chart, "squad angle")[50] - 90f64.to_radians()).abs() < 1e-9);
}

#[test]
fn gimbal_lock_is_marked_where_the_middle_angle_locks_and_continuous_angles_do_not_jump() {
    for (seq, lock) in [("XYZ", 90.0), ("zyx", 90.0), ("ZXZ", 180.0), ("yxy", 180.0)] {
        let seq = EulerSequence::parse(seq).unwrap();
        let chart = gimbal_chart(seq, 240).unwrap();
        assert!(!chart.marks.is_empty(), "{seq}: no lock marked");
        for m in &chart.marks {
            assert!((m.x - lock).abs() < 1e-9, "{seq}: lock marked at {}", m.x);
        }
        let raw = &chart.panels[0].lines;
        let cont = &chart.panels[1].lines;
        let biggest_step = |ys: &[f64]| {
            ys.windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0, f64::max)
        };
        // The read-back angles jump (by 180° or more) at the lock; the continuous ones move by
        // at most a few sweep steps' worth (0.5° of the middle angle per sample).
        assert!(
            raw.iter().map(|l| biggest_step(&l.ys)).fold(0.0, f64::max) > 90.0,
            "{seq}"
        );
        for l in cont {
            let step = biggest_step(&l.ys);
            assert!(step < 5.0, "{seq} {}: a jump of {step}°", l.name);
        }
        // Past the lock, the continuous angles are the ones the sweep was made of.
        let k = 200;
        let s = k as f64 / 240.0;
        let truth = [20.0 + 40.0 * s, chart.xs[k], -10.0 + 60.0 * s];
        for (l, t) in cont.iter().zip(truth) {
            assert!(
                (l.ys[k] - t).abs() < 1e-6,
                "{seq} {}: {} vs {t}",
                l.name,
                l.ys[k]
            );
        }
    }
}

/// A panel read back from the SVG: `data-x`, `data-y`, and each line's name and pixels.
type SvgPanel = ([f64; 4], [f64; 4], Vec<(String, Vec<(f64, f64)>)>);

/// `(x0 x1 left right)` and `(y0 y1 bottom top)` of every panel, and every polyline's points
/// grouped by line name, parsed back from the SVG text.
fn parse_svg(text: &str) -> Vec<SvgPanel> {
    let attr = |s: &str, key: &str| -> String {
        let start = s.find(&format!("{key}=\"")).unwrap() + key.len() + 2;
        s[start..start + s[start..].find('"').unwrap()].to_string()
    };
    let nums = |s: String| -> [f64; 4] {
        let v: Vec<f64> = s.split(' ').map(|x| x.parse().unwrap()).collect();
        [v[0], v[1], v[2], v[3]]
    };
    let mut panels = Vec::new();
    for l in text.lines() {
        if l.starts_with("<g class=\"panel\"") {
            panels.push((nums(attr(l, "data-x")), nums(attr(l, "data-y")), Vec::new()));
        } else if l.starts_with("<g class=\"line\"") {
            panels
                .last_mut()
                .unwrap()
                .2
                .push((attr(l, "data-name"), Vec::new()));
        } else if l.starts_with("<polyline") {
            let pts = attr(l, "points");
            let line = panels.last_mut().unwrap().2.last_mut().unwrap();
            for p in pts.split(' ') {
                let (x, y) = p.split_once(',').unwrap();
                line.1.push((x.parse().unwrap(), y.parse().unwrap()));
            }
        }
    }
    panels
}

/// Checks that the SVG of `chart` maps back, through the transform it states, to the chart's
/// CSV, to the pixel rounding (0.0005 px).
pub fn svg_matches_csv(svg_text: &str, csv_text: &str) {
    let rows: Vec<Vec<String>> = csv_text
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let header = &rows[0];
    let col = |name: &str| -> Vec<f64> {
        let c = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        rows[1..].iter().map(|r| r[c].parse().unwrap()).collect()
    };
    let xs = col(&header[0]);
    for (dx, dy, lines) in parse_svg(svg_text) {
        let [x0, x1, left, right] = dx;
        let [y0, y1, bottom, top] = dy;
        let tol_x = 6e-4 * (x1 - x0) / (right - left);
        let tol_y = 6e-4 * (y1 - y0) / (bottom - top);
        for (name, pts) in lines {
            let ys = col(&name);
            assert_eq!(pts.len(), ys.len(), "{name}");
            for ((px, py), (x, y)) in pts.iter().zip(xs.iter().zip(&ys)) {
                let dx = x0 + (px - left) / (right - left) * (x1 - x0);
                let dy = y0 + (bottom - py) / (bottom - top) * (y1 - y0);
                assert!((dx - x).abs() <= tol_x, "{name}: x {dx} vs {x}");
                assert!((dy - y).abs() <= tol_y, "{name}: y {dy} vs {y}");
            }
        }
    }
}

#[test]
fn svg_points_map_back_to_the_csv() {
    let chart = compare_chart(&ALL, &two_keys(), 100).unwrap();
    svg_matches_csv(&svg::to_svg(&chart), &csv::to_csv(&chart));
    let chart = gimbal_chart(EulerSequence::parse("XYZ").unwrap(), 240).unwrap();
    svg_matches_csv(&svg::to_svg(&chart), &csv::to_csv(&chart));
}

#[test]
fn csv_columns_are_the_lines_in_legend_order() {
    let chart = gimbal_chart(EulerSequence::parse("XYZ").unwrap(), 4).unwrap();
    let text = csv::to_csv(&chart);
    let mut rows = text.lines();
    assert_eq!(
        rows.next().unwrap(),
        "sweep,x1,y2,z3,x1 continuous,y2 continuous,z3 continuous"
    );
    assert_eq!(rows.clone().count(), 5);
    let first: Vec<f64> = rows
        .next()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let want = [30.0, 20.0, 30.0, -10.0, 20.0, 30.0, -10.0];
    assert!(
        first.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
        "{first:?}"
    );
    assert!(text.ends_with('\n'));
}

#[test]
fn png_has_each_lines_colour_in_its_plot_and_the_same_bytes_twice() {
    let chart = compare_chart(&ALL, &two_keys(), 100).unwrap();
    let canvas = png::rasterise(&chart);
    assert_eq!((canvas.width, canvas.height), (800, chart.height()));
    for (panel, f) in chart.panels.iter().zip(chart.frames()) {
        for (i, l) in panel.lines.iter().enumerate() {
            // Lines drawn later may cover earlier ones where they coincide (lerp's angle is
            // nlerp's): count pixels inside the plot box only, not the legend.
            let mut n = 0;
            for y in f.top as u32..=f.bottom as u32 {
                for x in f.left as u32..=f.right as u32 {
                    n += usize::from(canvas.pixel(x, y) == colour(i));
                }
            }
            let covered = panel.lines[i + 1..].iter().any(|m| {
                m.ys.iter()
                    .zip(&l.ys)
                    .all(|(a, b)| (a - b).abs() <= 1e-9 * (1.0 + b.abs()))
            });
            assert!(covered || n > 200, "{}: {n} pixels of its colour", l.name);
        }
    }
    // The legend swatch of every line.
    let a = png::to_png(&chart).unwrap();
    let b = png::to_png(&chart.clone()).unwrap();
    assert_eq!(a, b);
    let decoder = ::png::Decoder::new(std::io::Cursor::new(&a));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (canvas.width, canvas.height));
    assert_eq!(&buf[..info.buffer_size()], &canvas.rgb[..]);
    assert_eq!(svg::to_svg(&chart), svg::to_svg(&chart.clone()));
}
