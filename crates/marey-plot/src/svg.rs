//! A [`Chart`] as SVG, written by hand: per panel a frame with ticks and labels, one polyline per
//! line, keys as circles, tangent handles as short segments with a dot at the free end, marks
//! as dashed verticals, and a legend; the title on top.
//!
//! Each panel is a `<g class="panel">` whose `data-x` (`x0 x1 left right`) and `data-y`
//! (`y0 y1 bottom top`) give its axis transform ([`Frame`]), so that a script can map the
//! polylines' pixels back to data. Numbers are written with 3 decimals (pixels) or
//! shortest-roundtrip (data); the output is the same bytes for the same chart.

use std::fmt::Write as _;

use crate::chart::{colour, tick_label, Chart, Frame, WIDTH};

/// Escapes `&`, `<`, `>` and `"` for XML text and attributes.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// The chart as an SVG document (UTF-8, one trailing newline).
#[must_use]
pub fn to_svg(chart: &Chart) -> String {
    let (w, h) = (WIDTH, chart.height());
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
         font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>");
    let _ = writeln!(
        s,
        "<text class=\"title\" x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">{}</text>",
        f64::from(w) / 2.0,
        esc(&chart.title)
    );
    let frames = chart.frames();
    for (panel, f) in chart.panels.iter().zip(&frames) {
        let _ = writeln!(
            s,
            "<g class=\"panel\" data-x=\"{} {} {} {}\" data-y=\"{} {} {} {}\">",
            f.x0, f.x1, f.left, f.right, f.y0, f.y1, f.bottom, f.top
        );
        axes(&mut s, chart, f, &panel.y_label);
        for m in &chart.marks {
            let x = f.px(m.x);
            let _ = writeln!(
                s,
                "<line class=\"mark\" data-x=\"{}\" x1=\"{x:.3}\" y1=\"{:.3}\" x2=\"{x:.3}\" y2=\"{:.3}\" \
                 stroke=\"#000000\" stroke-dasharray=\"4 3\"><title>{}</title></line>",
                m.x,
                f.top,
                f.bottom,
                esc(&m.label)
            );
        }
        for (i, line) in panel.lines.iter().enumerate() {
            let c = hex(colour(i));
            let _ = writeln!(s, "<g class=\"line\" data-name=\"{}\">", esc(&line.name));
            for run in runs(&chart.xs, &line.ys) {
                let pts: Vec<String> = run
                    .iter()
                    .map(|&(x, y)| format!("{:.3},{:.3}", f.px(x), f.py(y)))
                    .collect();
                let _ = writeln!(
                    s,
                    "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"1.5\" points=\"{}\"/>",
                    pts.join(" ")
                );
            }
            for &k in &line.keys {
                let (x, y) = (chart.xs[k], line.ys[k]);
                if y.is_finite() {
                    let _ = writeln!(
                        s,
                        "<circle class=\"key\" data-t=\"{x}\" cx=\"{:.3}\" cy=\"{:.3}\" r=\"3\" fill=\"{c}\"/>",
                        f.px(x),
                        f.py(y)
                    );
                }
            }
            for t in &line.tangents {
                let [(x0, y0), (x1, y1)] = *t;
                if !(y0.is_finite() && y1.is_finite()) {
                    continue;
                }
                let _ = writeln!(
                    s,
                    "<line class=\"tangent\" x1=\"{:.3}\" y1=\"{:.3}\" x2=\"{:.3}\" y2=\"{:.3}\" \
                     stroke=\"{c}\" stroke-width=\"1\"/>",
                    f.px(x0),
                    f.py(y0),
                    f.px(x1),
                    f.py(y1)
                );
            }
            s.push_str("</g>\n");
        }
        legend(
            &mut s,
            chart,
            f,
            panel.lines.iter().map(|l| l.name.as_str()),
        );
        s.push_str("</g>\n");
    }
    s.push_str("</svg>\n");
    s
}

/// The runs of consecutive finite points of a line (a non-finite value breaks it).
pub(crate) fn runs(xs: &[f64], ys: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (&x, &y) in xs.iter().zip(ys) {
        if y.is_finite() {
            out.last_mut().expect("never empty").push((x, y));
        } else if !out.last().expect("never empty").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

fn axes(s: &mut String, chart: &Chart, f: &Frame, y_label: &str) {
    let _ = writeln!(
        s,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000000\"/>",
        f.left,
        f.top,
        f.right - f.left,
        f.bottom - f.top
    );
    for &t in &f.x_ticks {
        let x = f.px(t);
        let _ = writeln!(
            s,
            "<line x1=\"{x:.3}\" y1=\"{b}\" x2=\"{x:.3}\" y2=\"{}\" stroke=\"#000000\"/>\
             <text x=\"{x:.3}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            f.bottom + 5.0,
            f.bottom + 18.0,
            tick_label(t, &f.x_ticks),
            b = f.bottom
        );
    }
    for &t in &f.y_ticks {
        let y = f.py(t);
        let _ = writeln!(
            s,
            "<line x1=\"{}\" y1=\"{y:.3}\" x2=\"{l}\" y2=\"{y:.3}\" stroke=\"#000000\"/>\
             <line x1=\"{l}\" y1=\"{y:.3}\" x2=\"{}\" y2=\"{y:.3}\" stroke=\"#e0e0e0\"/>\
             <text x=\"{}\" y=\"{:.3}\" text-anchor=\"end\">{}</text>",
            f.left - 5.0,
            f.right,
            f.left - 8.0,
            y + 4.0,
            tick_label(t, &f.y_ticks),
            l = f.left
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
        (f.left + f.right) / 2.0,
        f.bottom + 34.0,
        esc(&chart.x_label)
    );
    let (cx, cy) = (18.0, (f.top + f.bottom) / 2.0);
    let _ = writeln!(
        s,
        "<text x=\"{cx}\" y=\"{cy}\" text-anchor=\"middle\" transform=\"rotate(-90 {cx} {cy})\">{}</text>",
        esc(y_label)
    );
}

fn legend<'a>(s: &mut String, _chart: &Chart, f: &Frame, names: impl Iterator<Item = &'a str>) {
    for (i, name) in names.enumerate() {
        let y = f.top + 8.0 + 16.0 * i as f64;
        let x = f.right + 12.0;
        let _ = writeln!(
            s,
            "<line class=\"legend\" x1=\"{x}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"{}\" stroke-width=\"3\"/>\
             <text x=\"{}\" y=\"{}\">{}</text>",
            x + 20.0,
            hex(colour(i)),
            x + 26.0,
            y + 4.0,
            esc(name)
        );
    }
}
