//! A [`Chart`] rasterised to PNG: the same layout as the SVG ([`Chart::frames`]), lines 2 px
//! wide without anti-aliasing (so every drawn pixel of a line is exactly its colour), keys as
//! filled discs, tangents as 1 px segments, text in the embedded 5x7 [font](crate::font). The
//! same chart gives the same bytes (8-bit RGB, default compression, no time stamp).

use crate::chart::{colour, tick_label, Chart, Frame, WIDTH};
use crate::font::{glyph, GLYPH_H, GLYPH_W};
use crate::svg::runs;

const BLACK: [u8; 3] = [0, 0, 0];
const GRID: [u8; 3] = [0xe0, 0xe0, 0xe0];

/// An RGB image, row-major, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Canvas {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `3 * width * height` bytes, RGB.
    pub rgb: Vec<u8>,
}

impl Canvas {
    fn new(width: u32, height: u32) -> Canvas {
        Canvas {
            width,
            height,
            rgb: vec![0xff; 3 * width as usize * height as usize],
        }
    }

    /// The colour at `(x, y)`.
    ///
    /// # Panics
    /// Outside the image.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return;
        }
        let i = 3 * (y as usize * self.width as usize + x as usize);
        self.rgb[i..i + 3].copy_from_slice(&c);
    }

    /// A segment between pixel centres, Bresenham, with a square brush of `width` pixels
    /// (skipping the pixels where `dash(step)` is false).
    fn segment(
        &mut self,
        a: (f64, f64),
        b: (f64, f64),
        c: [u8; 3],
        width: i64,
        dash: fn(i64) -> bool,
    ) {
        let (mut x0, mut y0) = (a.0.round() as i64, a.1.round() as i64);
        let (x1, y1) = (b.0.round() as i64, b.1.round() as i64);
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
        let mut err = dx + dy;
        let mut step = 0;
        loop {
            if dash(step) {
                for ox in 0..width {
                    for oy in 0..width {
                        self.set(x0 + ox - width / 2, y0 + oy - width / 2, c);
                    }
                }
            }
            if x0 == x1 && y0 == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x0 += sx;
            }
            if e2 <= dx {
                err += dx;
                y0 += sy;
            }
            step += 1;
        }
    }

    fn disc(&mut self, cx: f64, cy: f64, r: f64, c: [u8; 3]) {
        let (x0, y0) = (cx.round() as i64, cy.round() as i64);
        let ri = r.ceil() as i64;
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if (dx * dx + dy * dy) as f64 <= r * r {
                    self.set(x0 + dx, y0 + dy, c);
                }
            }
        }
    }

    /// Text with its top-left corner at `(x, y)`, `scale` image pixels per font pixel; rotated
    /// a quarter turn counter-clockwise (reading upwards) when `up`.
    fn text(&mut self, s: &str, x: i64, y: i64, scale: i64, up: bool, c: [u8; 3]) {
        for (n, ch) in s.chars().enumerate() {
            let rows = glyph(ch);
            let origin = n as i64 * (GLYPH_W as i64 + 1) * scale;
            for (gy, row) in rows.iter().enumerate() {
                for (gx, p) in row.bytes().enumerate() {
                    if p != b'#' {
                        continue;
                    }
                    let (u, v) = (origin + gx as i64 * scale, gy as i64 * scale);
                    for a in 0..scale {
                        for b in 0..scale {
                            if up {
                                self.set(x + v + b, y - u - a, c);
                            } else {
                                self.set(x + u + a, y + v + b, c);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Width in image pixels of `s` at `scale`.
fn text_width(s: &str, scale: i64) -> i64 {
    s.chars().count() as i64 * (GLYPH_W as i64 + 1) * scale - scale
}

fn solid(_: i64) -> bool {
    true
}

fn dashed(step: i64) -> bool {
    step % 7 < 4
}

/// The chart drawn on a canvas.
#[must_use]
pub fn rasterise(chart: &Chart) -> Canvas {
    let mut cv = Canvas::new(WIDTH, chart.height());
    let title_w = text_width(&chart.title, 2);
    cv.text(
        &chart.title,
        (i64::from(WIDTH) - title_w) / 2,
        10,
        2,
        false,
        BLACK,
    );
    for (panel, f) in chart.panels.iter().zip(chart.frames()) {
        axes(&mut cv, chart, &f, &panel.y_label);
        for m in &chart.marks {
            let x = f.px(m.x);
            cv.segment((x, f.top), (x, f.bottom), BLACK, 1, dashed);
        }
        for (i, line) in panel.lines.iter().enumerate() {
            let c = colour(i);
            for run in runs(&chart.xs, &line.ys) {
                let pts: Vec<(f64, f64)> = run.iter().map(|&(x, y)| (f.px(x), f.py(y))).collect();
                if pts.len() == 1 {
                    cv.disc(pts[0].0, pts[0].1, 1.0, c);
                }
                for w in pts.windows(2) {
                    cv.segment(w[0], w[1], c, 2, solid);
                }
            }
            for t in &line.tangents {
                let [(x0, y0), (x1, y1)] = *t;
                if y0.is_finite() && y1.is_finite() {
                    cv.segment((f.px(x0), f.py(y0)), (f.px(x1), f.py(y1)), c, 1, solid);
                }
            }
            for &k in &line.keys {
                let y = line.ys[k];
                if y.is_finite() {
                    cv.disc(f.px(chart.xs[k]), f.py(y), 3.0, c);
                }
            }
            let ly = f.top + 8.0 + 16.0 * i as f64;
            let lx = f.right + 12.0;
            cv.segment((lx, ly), (lx + 20.0, ly), c, 3, solid);
            cv.text(
                &line.name,
                (lx + 26.0) as i64,
                ly as i64 - 3,
                1,
                false,
                BLACK,
            );
        }
    }
    cv
}

fn axes(cv: &mut Canvas, chart: &Chart, f: &Frame, y_label: &str) {
    for &t in &f.y_ticks {
        let y = f.py(t);
        cv.segment((f.left, y), (f.right, y), GRID, 1, solid);
    }
    let (l, r, t, b) = (f.left, f.right, f.top, f.bottom);
    for (p, q) in [
        ((l, t), (r, t)),
        ((r, t), (r, b)),
        ((r, b), (l, b)),
        ((l, b), (l, t)),
    ] {
        cv.segment(p, q, BLACK, 1, solid);
    }
    for &x in &f.x_ticks {
        let px = f.px(x);
        cv.segment((px, b), (px, b + 5.0), BLACK, 1, solid);
        let s = tick_label(x, &f.x_ticks);
        cv.text(
            &s,
            px as i64 - text_width(&s, 1) / 2,
            b as i64 + 9,
            1,
            false,
            BLACK,
        );
    }
    for &y in &f.y_ticks {
        let py = f.py(y);
        cv.segment((l - 5.0, py), (l, py), BLACK, 1, solid);
        let s = tick_label(y, &f.y_ticks);
        let h = GLYPH_H as i64 / 2;
        cv.text(
            &s,
            l as i64 - 8 - text_width(&s, 1),
            py as i64 - h,
            1,
            false,
            BLACK,
        );
    }
    let xw = text_width(&chart.x_label, 1);
    cv.text(
        &chart.x_label,
        ((l + r) / 2.0) as i64 - xw / 2,
        b as i64 + 26,
        1,
        false,
        BLACK,
    );
    let yw = text_width(y_label, 1);
    cv.text(y_label, 12, ((t + b) / 2.0) as i64 + yw / 2, 1, true, BLACK);
}

/// The chart as PNG bytes.
///
/// # Errors
/// Only if the encoder fails (it writes to memory, so in practice never).
pub fn to_png(chart: &Chart) -> Result<Vec<u8>, png::EncodingError> {
    encode(&rasterise(chart))
}

/// A canvas as PNG bytes (8-bit RGB).
///
/// # Errors
/// Only if the encoder fails.
pub fn encode(cv: &Canvas) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, cv.width, cv.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header()?;
        w.write_image_data(&cv.rgb)?;
        w.finish()?;
    }
    Ok(out)
}
