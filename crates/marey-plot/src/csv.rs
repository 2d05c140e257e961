//! A [`Chart`]'s data as CSV: the x column (named [`Chart::x_name`], `time` for a joint's
//! curves), then one column per line of every panel, headed by the line's legend name; values
//! written shortest-roundtrip (`0.1`, `-3.4166666666666665`, `NaN`), `\n` line ends.

use crate::chart::Chart;

/// A CSV field, quoted (RFC 4180) when it holds a comma, quote or line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The chart's data as CSV text (see the module docs).
#[must_use]
pub fn to_csv(chart: &Chart) -> String {
    let lines: Vec<_> = chart.panels.iter().flat_map(|p| &p.lines).collect();
    let mut s = field(&chart.x_name);
    for l in &lines {
        s.push(',');
        s.push_str(&field(&l.name));
    }
    s.push('\n');
    for (i, x) in chart.xs.iter().enumerate() {
        s.push_str(&format!("{x}"));
        for l in &lines {
            s.push_str(&format!(",{}", l.ys[i]));
        }
        s.push('\n');
    }
    s
}
