//! The rasteriser: triangles, segments and discs into a supersampled colour and depth buffer
//! ([`SS`] x [`SS`] samples per pixel, an ordered grid), then box-filtered down to the image.
//!
//! Coordinates are sample units: sample `(i, j)`'s centre is `(i + 0.5, j + 0.5)`, so pixel
//! `(x, y)`'s samples sit at `x + (k + 0.5) / SS`. A triangle covers the samples inside it or on
//! its edges (no gaps between triangles that share an edge). Depth is stored as `1 / d` (`d` the
//! view depth), which is affine in screen space, so interpolating it is exact under perspective;
//! a larger value is nearer. Colours come from a 256-entry table indexed by a per-vertex shade
//! interpolated across the triangle (Gouraud).

use crate::image::Image;

/// Samples per pixel along each axis.
pub const SS: usize = 2;

/// A projected vertex: x and y in samples, `1 / depth`, and a shade in [0, 255] (the index into
/// the colour table).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Vertex {
    pub x: f32,
    pub y: f32,
    pub inv_depth: f32,
    pub shade: f32,
}

/// 256 colours packed as `0x00RRGGBB`, indexed by shade.
pub(crate) type Lut = [u32; 256];

pub(crate) fn pack(c: [u8; 3]) -> u32 {
    (u32::from(c[0]) << 16) | (u32::from(c[1]) << 8) | u32::from(c[2])
}

/// A one-colour table.
pub(crate) fn flat(c: [u8; 3]) -> Lut {
    [pack(c); 256]
}

/// The supersampled colour and depth buffers of one image.
pub(crate) struct Target {
    w: usize,
    h: usize,
    color: Vec<u32>,
    depth: Vec<f32>,
}

impl Target {
    /// A `width` x `height` pixel image's buffers, cleared to `background`, depth infinitely far.
    pub(crate) fn new(width: u32, height: u32, background: [u8; 3]) -> Target {
        let (w, h) = (width as usize * SS, height as usize * SS);
        Target {
            w,
            h,
            color: vec![pack(background); w * h],
            depth: vec![0.0; w * h],
        }
    }

    /// Fills a triangle. With `depth_test`, only samples nearer than what is there are written,
    /// and their depth with them; without, it is drawn over everything (overlays), depth left.
    pub(crate) fn triangle(&mut self, v: [Vertex; 3], lut: &Lut, depth_test: bool) {
        let [a, mut b, mut c] = v;
        let edge = |p: &Vertex, q: &Vertex, x: f32, y: f32| {
            (q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x)
        };
        let mut area = edge(&a, &b, c.x, c.y);
        if !area.is_finite() || area == 0.0 {
            return;
        }
        if area < 0.0 {
            std::mem::swap(&mut b, &mut c);
            area = -area;
        }
        let min_x = a.x.min(b.x).min(c.x);
        let max_x = a.x.max(b.x).max(c.x);
        let min_y = a.y.min(b.y).min(c.y);
        let max_y = a.y.max(b.y).max(c.y);
        // Samples whose centre lies in the bounding box.
        let x0 = (min_x - 0.5).ceil().max(0.0);
        let y0 = (min_y - 0.5).ceil().max(0.0);
        let x1 = (max_x - 0.5).floor().min(self.w as f32 - 1.0);
        let y1 = (max_y - 0.5).floor().min(self.h as f32 - 1.0);
        if x0 > x1 || y0 > y1 {
            return;
        }
        let (x0, x1, y0, y1) = (x0 as usize, x1 as usize, y0 as usize, y1 as usize);
        let inv = 1.0 / area;
        // Edge functions at the first sample and their steps; e0 is opposite a, e1 opposite b.
        let (px, py) = (x0 as f32 + 0.5, y0 as f32 + 0.5);
        let e = [
            edge(&b, &c, px, py),
            edge(&c, &a, px, py),
            edge(&a, &b, px, py),
        ];
        let dx = [-(c.y - b.y), -(a.y - c.y), -(b.y - a.y)];
        let dy = [c.x - b.x, a.x - c.x, b.x - a.x];
        let z = [a.inv_depth * inv, b.inv_depth * inv, c.inv_depth * inv];
        let s = [a.shade * inv, b.shade * inv, c.shade * inv];
        let mut row = e;
        for y in y0..=y1 {
            // The samples of this row that can be inside: where each edge function, affine in
            // x, is not negative, widened by one sample so that the test below alone decides.
            let (mut lo, mut hi) = (x0 as f32, x1 as f32);
            for k in 0..3 {
                if dx[k] > 0.0 {
                    lo = lo.max(x0 as f32 - row[k] / dx[k] - 1.0);
                } else if dx[k] < 0.0 {
                    hi = hi.min(x0 as f32 - row[k] / dx[k] + 1.0);
                } else if row[k] < 0.0 {
                    hi = lo - 1.0;
                }
            }
            if lo <= hi {
                let (from, to) = (lo.ceil() as usize, (hi.floor() as usize).min(x1));
                let base = y * self.w;
                let skip = (from - x0) as f32;
                let mut w = [
                    row[0] + dx[0] * skip,
                    row[1] + dx[1] * skip,
                    row[2] + dx[2] * skip,
                ];
                for x in from..=to {
                    if w[0] >= 0.0 && w[1] >= 0.0 && w[2] >= 0.0 {
                        let i = base + x;
                        let d = w[0] * z[0] + w[1] * z[1] + w[2] * z[2];
                        if !depth_test || d > self.depth[i] {
                            let k = (w[0] * s[0] + w[1] * s[1] + w[2] * s[2]).clamp(0.0, 255.0);
                            self.color[i] = lut[k as usize];
                            if depth_test {
                                self.depth[i] = d;
                            }
                        }
                    }
                    for k in 0..3 {
                        w[k] += dx[k];
                    }
                }
            }
            for k in 0..3 {
                row[k] += dy[k];
            }
        }
    }

    /// A segment `half_width` samples either side of the line from `a` to `b` (a quad of two
    /// triangles), its shade 0 along one long side and 255 along the other, so that a table can
    /// shade it as a cylinder across its width.
    pub(crate) fn segment(
        &mut self,
        a: Vertex,
        b: Vertex,
        half_width: f32,
        lut: &Lut,
        depth_test: bool,
    ) {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let len = (dx * dx + dy * dy).sqrt();
        if len.partial_cmp(&1e-6) != Some(std::cmp::Ordering::Greater) {
            return;
        }
        let (nx, ny) = (-dy / len * half_width, dx / len * half_width);
        let at = |p: Vertex, sign: f32| Vertex {
            x: p.x + sign * nx,
            y: p.y + sign * ny,
            inv_depth: p.inv_depth,
            shade: if sign > 0.0 { 255.0 } else { 0.0 },
        };
        let (a0, a1, b0, b1) = (at(a, -1.0), at(a, 1.0), at(b, -1.0), at(b, 1.0));
        self.triangle([a0, a1, b1], lut, depth_test);
        self.triangle([a0, b1, b0], lut, depth_test);
    }

    /// A filled disc over everything, centre and radius in samples.
    pub(crate) fn disc(&mut self, cx: f32, cy: f32, r: f32, color: [u8; 3]) {
        if !(cx.is_finite() && cy.is_finite()) {
            return;
        }
        let c = pack(color);
        let x0 = (cx - r - 0.5).ceil().max(0.0);
        let y0 = (cy - r - 0.5).ceil().max(0.0);
        let x1 = (cx + r - 0.5).floor().min(self.w as f32 - 1.0);
        let y1 = (cy + r - 0.5).floor().min(self.h as f32 - 1.0);
        if x0 > x1 || y0 > y1 {
            return;
        }
        let r2 = r * r;
        for y in y0 as usize..=y1 as usize {
            let fy = y as f32 + 0.5 - cy;
            for x in x0 as usize..=x1 as usize {
                let fx = x as f32 + 0.5 - cx;
                if fx * fx + fy * fy <= r2 {
                    self.color[y * self.w + x] = c;
                }
            }
        }
    }

    /// The image: each pixel the rounded mean of its samples.
    pub(crate) fn resolve(&self) -> Image {
        let (w, h) = (self.w / SS, self.h / SS);
        let n = (SS * SS) as u32;
        let mut pixels = Vec::with_capacity(w * h);
        for y in 0..h {
            let rows: [&[u32]; SS] =
                std::array::from_fn(|sy| &self.color[(y * SS + sy) * self.w..][..self.w]);
            for x in 0..w {
                // Red and blue summed in two 16-bit lanes at once, green alone.
                let (mut rb, mut g) = (0u32, 0u32);
                for row in &rows {
                    for &c in &row[x * SS..x * SS + SS] {
                        rb += c & 0x00FF_00FF;
                        g += c & 0x0000_FF00;
                    }
                }
                let mean = |v: u32| ((v + n / 2) / n) as u8;
                pixels.push([mean(rb >> 16), mean(g >> 8), mean(rb & 0xFFFF)]);
            }
        }
        Image {
            width: w as u32,
            height: h as u32,
            pixels,
        }
    }
}
