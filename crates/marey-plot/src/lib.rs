//! # marey-plot
//!
//! Curve plots of what marey computes, drawn without a plotting library: a joint's position,
//! rotation, Euler angles, velocity or angular velocity over a clip with its keys and
//! CUBICSPLINE tangents; lerp, nlerp, slerp and squad compared; Euler angles through gimbal lock.
//!
//! The work is split in three:
//!
//! - [`series`] computes what is plotted, with the engine (`marey`'s sampler, forward
//!   kinematics, interpolators and Euler conversions), into a [`Chart`]: plain data, one shared
//!   x grid, panels of named lines, key markers, tangent handles and vertical marks.
//! - [`svg`] and [`png`] draw a chart through one layout ([`Chart::frames`], the axis transform
//!   of each panel); [`csv`] writes its data, one column per line, named as in the legend.
//! - [`font`] is the PNG writer's 5x7 bitmap font.
//!
//! Output is deterministic: the same chart gives the same bytes.
//!
//! ```
//! use marey_plot::series::{compare_chart, Compare};
//! let from = [0.0, 0.0, 0.0, 1.0];
//! let to = [0.0, 0.0, 1.0, 0.0]; // 180° about z
//! let chart = compare_chart(&[Compare::Lerp, Compare::Slerp], &[from, to], 10).unwrap();
//! let speed = &chart.panels[1].lines[1]; // "slerp speed"
//! assert_eq!(speed.name, "slerp speed");
//! assert!(speed.ys.iter().all(|w| (w - std::f64::consts::PI).abs() < 1e-12));
//! let csv = marey_plot::csv::to_csv(&chart);
//! assert!(csv.starts_with("u,lerp angle,slerp angle,lerp speed,slerp speed,lerp norm,slerp norm\n"));
//! assert!(marey_plot::svg::to_svg(&chart).starts_with("<svg"));
//! ```

pub mod chart;
pub mod csv;
pub mod font;
pub mod png;
pub mod series;
pub mod svg;

pub use chart::{Chart, Line, Mark, Panel};

use marey::f64::anim::{Clip, Skeleton};
use series::{compare_chart, joint_chart, Compare, Space, What};

/// Samples per second of [`curves_svg`] (and the CLI's default).
pub const DEFAULT_FPS: f64 = 240.0;

/// Samples over `u` of [`slerp_svg`] (and the CLI's default).
pub const DEFAULT_SAMPLES: usize = 200;

/// The curves of `joints` (runtime indices) of `skeleton` over `clip` as SVG: `what` in `space`,
/// sampled at [`DEFAULT_FPS`], with keys and CUBICSPLINE tangents in local space (the demo's
/// `curves.svg` of the hip and feet).
///
/// # Errors
/// As [`joint_chart`].
pub fn curves_svg(
    skeleton: &Skeleton,
    clip: &Clip,
    joints: &[usize],
    what: What,
    space: Space,
) -> Result<String, marey::Error> {
    let chart = joint_chart(skeleton, clip, joints, what, space, DEFAULT_FPS)?;
    Ok(svg::to_svg(&chart))
}

/// lerp, nlerp, slerp and squad through `keys` (`(x, y, z, w)`, at least 2) as SVG: angle,
/// angular speed and norm over `u` (the demo's `slerp.svg`).
///
/// # Errors
/// As [`compare_chart`].
pub fn slerp_svg(keys: &[[f64; 4]]) -> Result<String, marey::Error> {
    let all = [
        Compare::Lerp,
        Compare::Nlerp,
        Compare::Slerp,
        Compare::Squad,
    ];
    Ok(svg::to_svg(&compare_chart(&all, keys, DEFAULT_SAMPLES)?))
}
