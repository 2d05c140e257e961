//! `marey demo [--out DIR] [--tables]`: the walking character of [`marey_io::demo`] drawn three
//! ways into DIR (`./demo` by default, created if its parent exists):
//!
//! - `demo.gif`: the planted walk rendered by `marey_render` from the side, with the ground grid
//!   and the hips' and feet's trails, [`GIF_SIZE`] at [`GIF_FPS`];
//! - `curves.svg`: the hips' keyed Hermite curves (local position, keys and tangents) above the
//!   feet's world height and forward position in the planted walk, flat while planted;
//! - `slerp.svg`: lerp, nlerp, slerp and squad through [`slerp_keys`]: angle, angular speed and
//!   norm.
//!
//! One line per file made on stdout. Everything is computed before the first write, and each
//! file is written atomically. `--tables` prints the lecture's interpolation chapter as tables
//! instead (the quiz rotations, lerp against slerp, a Hermite curve) and writes nothing.

use std::io::Write;
use std::path::Path as FsPath;

use anyhow::Result;
use marey::f64::anim::{local_to_model, Clip, Skeleton};
use marey::f64::Mat4;
use marey_io::demo::{self as walker, WALK, WALK_KEYS};
use marey_plot::series::{joint_chart, Space, What};
use marey_plot::{Chart, Line, Mark, Panel};
use marey_render::{CameraSpec, Options, Show};

use crate::{count, io_error, seconds, user_error};
use marey::f64::curve::{Curve, HermiteCurve};
use marey::f64::interp::{
    lerp, nlerp, nlerp_angular_velocity, slerp, slerp_angular_velocity, Path,
};
use marey::f64::{Quat, Vec3};

/// Rotation angle of a unit quaternion, in degrees, in [0, 360).
fn angle_deg(q: Quat) -> f64 {
    2.0 * q.xyz().length().atan2(q.w).to_degrees()
}

/// The GIF's size in pixels (small enough to commit beside the README).
pub const GIF_SIZE: (u32, u32) = (400, 300);
/// The GIF's frames per second.
pub const GIF_FPS: f64 = 15.0;

/// Runs `marey demo`: the files into `dir`, or with `tables` the lecture's tables.
pub fn run(dir: &FsPath, tables: bool, out: &mut impl Write) -> Result<()> {
    if tables {
        return print_tables(out);
    }
    let scene = marey_io::demo::walker().map_err(io_error)?;
    let made = [
        ("demo.gif", gif(&scene)?),
        ("curves.svg", curves(&scene)?),
        ("slerp.svg", slerp_file()?),
    ];
    prepare(dir)?;
    let vertices: usize = scene.meshes[0].primitives[0].vertex_count;
    writeln!(
        out,
        "marey demo: a walker built in code ({}, {}), {} of {} s keyed as Hermite curves, \
         each foot planted by the two-bone IK while on the ground",
        count(scene.skins[0].joints().len(), "joint"),
        count(vertices, "vertex"),
        count(walker::CYCLES, "walk cycle"),
        seconds(walker::CYCLE)
    )?;
    for (name, (bytes, what)) in &made {
        let path = dir.join(name);
        marey_io::write_atomic(&path, bytes).map_err(io_error)?;
        writeln!(out, "wrote {}: {what}", path.display())?;
    }
    Ok(())
}

/// Makes `dir` when its parent exists; refuses a path that is not a folder.
fn prepare(dir: &FsPath) -> Result<()> {
    if dir.is_dir() {
        return Ok(());
    }
    if dir.exists() {
        return Err(user_error(dir, "--out: expected a folder, found a file"));
    }
    std::fs::create_dir(dir).map_err(|e| {
        let parent = dir.parent().filter(|p| !p.as_os_str().is_empty());
        match parent {
            Some(p) if !p.is_dir() => user_error(
                dir,
                format!("--out: the folder {} does not exist", p.display()),
            ),
            _ => user_error(dir, format!("--out: cannot create the folder: {e}")),
        }
    })
}

/// The planted walk from the side, with trails of the hips and feet, as a looping GIF.
fn gif(scene: &marey_io::Scene) -> Result<(Vec<u8>, String)> {
    let clip = scene.clip_index(WALK).expect("the demo has its walk");
    let end = scene.clips[clip].duration();
    let frames = (end * GIF_FPS).round() as usize;
    let times: Vec<f64> = (0..=frames).map(|i| i as f64 / GIF_FPS).collect();
    let joint = |n: &str| scene.skeleton.find(n).expect("a demo joint");
    let (width, height) = GIF_SIZE;
    let options = Options {
        width,
        height,
        show: Show {
            mesh: true,
            grid: true,
            trails: vec![joint("hips"), joint("foot_l"), joint("foot_r")],
            ..Show::default()
        },
        camera: CameraSpec::Side,
        ..Options::default_for(scene)
    };
    let bytes = marey_render::gif_bytes(scene, Some(clip), &times, &options)
        .map_err(|e| anyhow::anyhow!("demo.gif: {e}"))?;
    Ok((
        bytes,
        format!(
            "{}, {width}x{height}, {} s, from the side, trails of the hips and feet",
            count(times.len(), "frame"),
            seconds(end)
        ),
    ))
}

/// World positions of runtime joint `j` over clip `clip` at `times`.
fn world_path(sk: &Skeleton, clip: &Clip, j: usize, times: &[f64]) -> Result<Vec<[f64; 3]>> {
    let mut pose = sk.rest_pose().to_vec();
    let mut models = vec![Mat4::IDENTITY; sk.num_joints()];
    times
        .iter()
        .map(|&t| {
            clip.sample(t, sk.rest_pose(), &mut pose)?;
            local_to_model(sk, &pose, Mat4::IDENTITY, &mut models)?;
            Ok(models[j].w_axis.truncate().to_array())
        })
        .collect::<marey::Result<_>>()
        .map_err(|e| anyhow::anyhow!("curves.svg: {e}"))
}

/// The chart of `curves.svg` (module docs): the hips' keyed curves, then the feet's world height
/// and forward position in the planted walk, heel strikes marked.
pub fn curves_chart(scene: &marey_io::Scene) -> Result<Chart> {
    let sk = &scene.skeleton;
    let keyed = scene.clip(WALK_KEYS).expect("the demo has its keys");
    let walk = scene.clip(WALK).expect("the demo has its walk");
    let hips = sk.find("hips").expect("a demo joint");
    let mut chart = joint_chart(
        sk,
        keyed,
        &[hips],
        What::Position,
        Space::Local,
        marey_plot::DEFAULT_FPS,
    )
    .map_err(|e| anyhow::anyhow!("curves.svg: {e}"))?;
    chart.title =
        "the walker: hips keyed as Hermite curves, feet planted by the two-bone IK".to_string();
    chart.panels[0].y_label = "hips, local (m)".to_string();
    let mut height = Vec::new();
    let mut forward = Vec::new();
    for foot in ["foot_l", "foot_r"] {
        let path = world_path(sk, walk, sk.find(foot).expect("a demo joint"), &chart.xs)?;
        let line = |axis: &str, c: usize| Line {
            name: format!("{foot} world {axis}"),
            ys: path.iter().map(|p| p[c]).collect(),
            keys: Vec::new(),
            tangents: Vec::new(),
        };
        height.push(line("y", 1));
        forward.push(line("z", 2));
    }
    chart.panels.push(Panel {
        y_label: "feet, world height (m)".to_string(),
        lines: height,
    });
    chart.panels.push(Panel {
        y_label: "feet, world forward (m)".to_string(),
        lines: forward,
    });
    let mut marks: Vec<Mark> = walker::stance_phases()
        .into_iter()
        .filter(|&(_, _, start, _)| start > 0.0)
        .map(|(foot, _, start, _)| Mark {
            x: start,
            label: format!("{} down", sk.names()[sk.from_raw_index(foot).unwrap_or(0)]),
        })
        .collect();
    marks.sort_by(|a, b| a.x.total_cmp(&b.x));
    chart.marks = marks;
    Ok(chart)
}

fn curves(scene: &marey_io::Scene) -> Result<(Vec<u8>, String)> {
    let chart = curves_chart(scene)?;
    let lines: usize = chart.panels.iter().map(|p| p.lines.len()).sum();
    Ok((
        marey_plot::svg::to_svg(&chart).into_bytes(),
        format!(
            "{}: the hips' keys and tangents, the feet planted",
            count(lines, "curve")
        ),
    ))
}

/// The keys of `slerp.svg` (`(x, y, z, w)`): the identity, 120° about z, then a further 90°
/// about x, so that lerp's speed visibly changes within a segment and slerp's does not.
#[must_use]
pub fn slerp_keys() -> [[f64; 4]; 3] {
    let a = Quat::from_axis_angle(Vec3::Z, 120f64.to_radians());
    let b = Quat::from_axis_angle(Vec3::X, 90f64.to_radians()) * a;
    [Quat::IDENTITY.to_array(), a.to_array(), b.to_array()]
}

fn slerp_file() -> Result<(Vec<u8>, String)> {
    let svg =
        marey_plot::slerp_svg(&slerp_keys()).map_err(|e| anyhow::anyhow!("slerp.svg: {e}"))?;
    Ok((
        svg.into_bytes(),
        "lerp, nlerp, slerp and squad through 3 keys: angle, speed and norm".to_string(),
    ))
}

/// The lecture's interpolation chapter as tables (`--tables`).
fn print_tables(out: &mut impl Write) -> Result<()> {
    quiz(out)?;
    lerp_vs_slerp(out)?;
    hermite(out)?;
    Ok(())
}

/// The lecture's quiz: four quaternions `[cos(θ/2), sin(θ/2) n]`; which rotations are they?
fn quiz(out: &mut impl Write) -> Result<()> {
    writeln!(
        out,
        "== The lecture's quiz: q = [cos(θ/2), sin(θ/2) n] rotates by θ about n"
    )?;
    writeln!(out)?;
    let h = std::f64::consts::FRAC_1_SQRT_2;
    // (w, x, y, z) as the lecture writes them.
    let quiz = [
        ("[1, 0, 0, 0]", [1.0, 0.0, 0.0, 0.0]),
        ("[0, 0, 0, 1]", [0.0, 0.0, 0.0, 1.0]),
        ("[√2/2, 0, √2/2, 0]", [h, 0.0, h, 0.0]),
        ("[√2/2, -√2/2, 0, 0]", [h, -h, 0.0, 0.0]),
    ];
    writeln!(
        out,
        "| q = [w, x, y, z]      | axis n             | angle θ   | q (1, 2, 3) q⁻¹          |"
    )?;
    writeln!(
        out,
        "|-----------------------|--------------------|-----------|--------------------------|"
    )?;
    for (label, [w, x, y, z]) in quiz {
        let q = Quat::from_xyzw(x, y, z, w);
        let (axis, angle) = q.to_axis_angle();
        // Name the turn about a positive axis, with a signed angle, as the lecture does.
        let (axis, angle) = if axis.min_element() < 0.0 {
            (-axis, -angle)
        } else {
            (axis, angle)
        };
        let v = q * Vec3::new(1.0, 2.0, 3.0);
        let name = if angle.abs() < 1e-12 {
            "identity".to_string()
        } else {
            format!("{:+.0}°", angle.to_degrees())
        };
        let axis = if angle.abs() < 1e-12 {
            "any".to_string()
        } else {
            format!(
                "({:+.0}, {:+.0}, {:+.0})",
                axis.x + 0.0,
                axis.y + 0.0,
                axis.z + 0.0
            )
        };
        writeln!(
            out,
            "| {label:<21} | {axis:<18} | {name:<9} | ({:+.3}, {:+.3}, {:+.3}) |",
            v.x + 0.0,
            v.y + 0.0,
            v.z + 0.0
        )?;
    }
    let q = Quat::from_xyzw(0.0, h, 0.0, h);
    let v = Vec3::new(1.0, 2.0, 3.0);
    let same = ((q * v) - (-q * v)).length() < 1e-12;
    writeln!(
        out,
        "q and -q are the same rotation: -[√2/2, 0, √2/2, 0] sends (1, 2, 3) to the same point: {same}."
    )?;
    writeln!(out)?;
    Ok(())
}

/// Lerp, nlerp and slerp from the identity to 160° about z: only slerp turns at a constant rate.
fn lerp_vs_slerp(out: &mut impl Write) -> Result<()> {
    let total = 160.0_f64;
    let q0 = Quat::IDENTITY;
    let q1 = Quat::from_axis_angle(Vec3::Z, total.to_radians());
    writeln!(
        out,
        "== Lerp against slerp, from the identity to {total}° about z"
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "|   a  | |lerp| | nlerp angle | slerp angle | nlerp rate °/a | slerp rate °/a |"
    )?;
    writeln!(
        out,
        "|------|--------|-------------|-------------|----------------|----------------|"
    )?;
    let slerp_rate = slerp_angular_velocity(q0, q1, Path::Shortest)
        .length()
        .to_degrees();
    for i in 0..=10 {
        let a = i as f64 / 10.0;
        let l = lerp(q0, q1, a);
        let n = nlerp(q0, q1, a, Path::Shortest)?;
        let s = slerp(q0, q1, a, Path::Shortest);
        let n_rate = nlerp_angular_velocity(q0, q1, a, Path::Shortest)
            .length()
            .to_degrees();
        writeln!(
            out,
            "| {a:4.1} | {:6.4} | {:10.3}° | {:10.3}° | {n_rate:14.2} | {slerp_rate:14.2} |",
            l.length(),
            angle_deg(n),
            angle_deg(s),
        )?;
    }
    writeln!(
        out,
        "lerp leaves the unit sphere (|q| < 1: not a rotation); nlerp is a rotation but"
    )?;
    writeln!(
        out,
        "speeds up in the middle; slerp turns at a constant {slerp_rate:.0}° per unit of a."
    )?;
    writeln!(out)?;
    Ok(())
}

/// The lecture's piecewise cubic: keys p, q, r at uneven times a < b < c with one tangent per
/// key (the shared key's tangent w is the same on both sides, so the curve is C1).
fn hermite(out: &mut impl Write) -> Result<()> {
    let times = [0.0, 1.0, 3.0];
    let values = [0.0, 2.0, 1.0];
    let slopes = [0.0, 1.0, 0.0];
    let curve = HermiteCurve::from_slopes(&times, &values, &slopes)?;
    writeln!(out, "== A cubic Hermite curve over uneven keys")?;
    writeln!(out)?;
    writeln!(
        out,
        "keys (t, value, tangent per second): (0, 0, 0), (1, 2, 1), (3, 1, 0)"
    )?;
    writeln!(
        out,
        "on [t_k, t_k+1]: s = (t - t_k) / (t_k+1 - t_k), tangents scaled by the interval"
    )?;
    writeln!(out)?;
    writeln!(out, "|    t |   value | velocity | acceleration |")?;
    writeln!(out, "|------|---------|----------|--------------|")?;
    for i in 0..=12 {
        let t = i as f64 * 0.25;
        let key = if times.contains(&t) { " key" } else { "" };
        writeln!(
            out,
            "| {t:4.2} | {:7.4} | {:8.4} | {:12.4} |{key}",
            curve.value(t),
            curve.velocity(t),
            curve.acceleration(t)
        )?;
    }
    let left = curve.acceleration(1.0 - 1e-9);
    writeln!(
        out,
        "The velocity is continuous at the key t = 1 (C1); the acceleration jumps there, \
         from {left:.1} on the left to {:.1} on the right.",
        curve.acceleration(1.0)
    )?;
    Ok(())
}
