//! [`Chart`]: what a plot shows, as plain data (one shared x grid, panels of lines, keys,
//! tangent handles and vertical marks), and [`Frame`], the one axis transform that the SVG and
//! PNG writers both draw through.

/// A plot: one or more panels stacked vertically over one shared x grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// The title, drawn above the first panel.
    pub title: String,
    /// The x axis label with its unit, e.g. `"time (s)"`.
    pub x_label: String,
    /// The name of the x column in the CSV, e.g. `"time"`.
    pub x_name: String,
    /// The x values every line is sampled at, increasing.
    pub xs: Vec<f64>,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Vertical marks across every panel (e.g. where gimbal lock is).
    pub marks: Vec<Mark>,
}

/// One panel: a y axis and the lines drawn against it.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// The y axis label with its unit, e.g. `"position (file units)"`.
    pub y_label: String,
    /// The lines, in legend order.
    pub lines: Vec<Line>,
}

/// One plotted line: a value per x of the chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The legend text, also the line's CSV column name (unique within a chart).
    pub name: String,
    /// One value per [`Chart::xs`]; a non-finite value breaks the line.
    pub ys: Vec<f64>,
    /// Indices into [`Chart::xs`] where the line has a key, drawn as markers.
    pub keys: Vec<usize>,
    /// Tangent handles `[(x0, y0), (x1, y1)]` in data units, drawn as short segments.
    pub tangents: Vec<[(f64, f64); 2]>,
}

/// A vertical mark at one x, with a label.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// Where, in x units.
    pub x: f64,
    /// What it marks.
    pub label: String,
}

/// Line colours, by index in the panel (RGB).
pub const PALETTE: [[u8; 3]; 10] = [
    [0xd6, 0x27, 0x28],
    [0x2c, 0xa0, 0x2c],
    [0x1f, 0x77, 0xb4],
    [0x94, 0x67, 0xbd],
    [0xff, 0x7f, 0x0e],
    [0x8c, 0x56, 0x4b],
    [0xe3, 0x77, 0xc2],
    [0x17, 0xbe, 0xcf],
    [0xbc, 0xbd, 0x22],
    [0x7f, 0x7f, 0x7f],
];

/// The colour of line `i` of a panel.
#[must_use]
pub fn colour(i: usize) -> [u8; 3] {
    PALETTE[i % PALETTE.len()]
}

/// Width of a whole chart in pixels.
pub const WIDTH: u32 = 800;
/// Height of one panel's plot area plus its margins, in pixels.
pub const PANEL_HEIGHT: u32 = 280;
/// Pixels above the first panel (the title).
pub const TOP: u32 = 40;
/// Pixels below the last panel (the x label).
pub const BOTTOM: u32 = 50;
/// Left margin (y ticks and label).
pub const LEFT: f64 = 80.0;
/// Right margin (the legend).
pub const RIGHT: f64 = 190.0;

/// Where a panel is drawn: the data ranges and the pixel box they map onto, and the ticks.
///
/// `px(x) = left + (x - x0) / (x1 - x0) * (right - left)` and
/// `py(y) = bottom - (y - y0) / (y1 - y0) * (bottom - top)` (pixels grow downwards).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The data x range.
    pub x0: f64,
    /// The data x range's end.
    pub x1: f64,
    /// The data y range.
    pub y0: f64,
    /// The data y range's end.
    pub y1: f64,
    /// The pixel column of `x0`.
    pub left: f64,
    /// The pixel column of `x1`.
    pub right: f64,
    /// The pixel row of `y1`.
    pub top: f64,
    /// The pixel row of `y0`.
    pub bottom: f64,
    /// x tick values.
    pub x_ticks: Vec<f64>,
    /// y tick values.
    pub y_ticks: Vec<f64>,
}

impl Frame {
    /// The pixel column of `x`.
    #[must_use]
    pub fn px(&self, x: f64) -> f64 {
        self.left + (x - self.x0) / (self.x1 - self.x0) * (self.right - self.left)
    }

    /// The pixel row of `y`.
    #[must_use]
    pub fn py(&self, y: f64) -> f64 {
        self.bottom - (y - self.y0) / (self.y1 - self.y0) * (self.bottom - self.top)
    }
}

impl Chart {
    /// The image height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        TOP + BOTTOM + PANEL_HEIGHT * self.panels.len().max(1) as u32
    }

    /// The frame of every panel, top to bottom.
    #[must_use]
    pub fn frames(&self) -> Vec<Frame> {
        let (x0, x1) = padded(range(self.xs.iter().copied()), 0.0);
        self.panels
            .iter()
            .enumerate()
            .map(|(i, panel)| {
                let ys = panel.lines.iter().flat_map(|l| {
                    l.ys.iter()
                        .copied()
                        .chain(l.tangents.iter().flat_map(|s| [s[0].1, s[1].1]))
                });
                let (y0, y1) = padded(range(ys), 0.05);
                let top = f64::from(TOP + PANEL_HEIGHT * i as u32) + 10.0;
                Frame {
                    x0,
                    x1,
                    y0,
                    y1,
                    left: LEFT,
                    right: f64::from(WIDTH) - RIGHT,
                    top,
                    bottom: top + f64::from(PANEL_HEIGHT) - 50.0,
                    x_ticks: ticks(x0, x1),
                    y_ticks: ticks(y0, y1),
                }
            })
            .collect()
    }
}

/// The smallest and largest finite value (`None` if there is none).
fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A range widened by `pad` of its length on each side; an empty or one-value range becomes
/// one of length 2 (or `2|v|/10`) around its value.
fn padded(r: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    match r {
        None => (0.0, 1.0),
        Some((lo, hi)) if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) => {
            let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
            (lo - d, hi + d)
        }
        Some((lo, hi)) => (lo - pad * (hi - lo), hi + pad * (hi - lo)),
    }
}

/// Tick values in `[lo, hi]`: multiples of 1, 2 or 5 times a power of ten, about 6 of them.
#[must_use]
pub fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick label: the value rounded to the tick step's decimals (`0.25`, `-10`, `0`).
#[must_use]
pub fn tick_label(v: f64, ticks: &[f64]) -> String {
    let step = if ticks.len() > 1 {
        ticks[1] - ticks[0]
    } else {
        1.0
    };
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    // "-0" and "-0.00" read as 0.
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        assert_eq!(
            ticks(0.0, 1.0),
            vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]
        );
        let t = ticks(-3.3, 47.0);
        assert_eq!(t, vec![0.0, 10.0, 20.0, 30.0, 40.0]);
        assert_eq!(tick_label(-0.0, &t), "0");
        assert_eq!(tick_label(0.6000000000000001, &[0.0, 0.2]), "0.6");
    }
}
