//! `marey plot`: curves as a picture (.svg or .png), and with `--data` the same numbers as CSV.
//!
//! Three modes (exactly one):
//! - `marey plot FILE [--clip C] --joint J [--joint J2 ...] --what WHAT [--space local|world]
//!   [--seq SEQ] [--fps F]`: a joint's position, rotation, scale, euler, velocity or angular-velocity
//!   against time, keys marked and CUBICSPLINE tangents drawn (local space);
//! - `marey plot --compare lerp,nlerp,slerp,squad --from QUAT --to QUAT [--via QUAT ...]`: the
//!   angle, angular speed and norm of each method over `u` in `[0, 1]`;
//! - `marey plot --gimbal SEQ`: Euler angles through gimbal lock, read back and continuous.
//!
//! What each mode computes is documented in `marey_plot::series`. Nothing is written unless
//! every argument is good; with `--data` both files are written or neither.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Result};
use marey::f64::euler::EulerSequence;
use marey_plot::series::{compare_chart, gimbal_chart, joint_chart, Compare, Space, What};
use marey_plot::Chart;

use crate::{check_extension, count, load, pick_clip, pick_joint, user_error};

/// The arguments of `marey plot`.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// A .bvh, .gltf or .glb file (not with --compare or --gimbal).
    file: Option<PathBuf>,
    /// The clip, by name or index (default: the first clip).
    #[arg(long, value_name = "NAME|INDEX")]
    clip: Option<String>,
    /// A joint to plot (a name or #N; repeat to overlay joints).
    #[arg(long, value_name = "NAME|#N")]
    joint: Vec<String>,
    /// What to plot: position, rotation, scale, euler, velocity or angular-velocity.
    #[arg(long, value_name = "WHAT")]
    what: Option<String>,
    /// The joint's own (local) transform, with keys and tangents, or its world transform.
    #[arg(long, value_name = "local|world", default_value = "local")]
    space: String,
    /// The Euler sequence of --what euler (XYZ intrinsic, xyz extrinsic, ...).
    #[arg(long, value_name = "SEQ", default_value = "XYZ")]
    seq: String,
    /// Samples per second (key times are always added).
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    fps: Option<f64>,
    /// Compare these interpolation methods (comma-separated: lerp, nlerp, slerp, squad).
    #[arg(long, value_name = "METHODS")]
    compare: Option<String>,
    /// The first rotation of --compare, x,y,z,w.
    #[arg(long, value_name = "QUAT", allow_hyphen_values = true)]
    from: Option<String>,
    /// The last rotation of --compare, x,y,z,w.
    #[arg(long, value_name = "QUAT", allow_hyphen_values = true)]
    to: Option<String>,
    /// Rotations between --from and --to (repeatable), keys at even steps of u.
    #[arg(long, value_name = "QUAT", allow_hyphen_values = true)]
    via: Vec<String>,
    /// Plot Euler angles in this sequence through gimbal lock.
    #[arg(long, value_name = "SEQ")]
    gimbal: Option<String>,
    /// The picture: .svg or .png (written atomically).
    #[arg(long, value_name = "PLOT.svg|PLOT.png")]
    out: PathBuf,
    /// Also write the plotted numbers as CSV: the x column, then one column per line.
    #[arg(long, value_name = "PLOT.csv")]
    data: Option<PathBuf>,
}

/// A user error about an argument (no file to name).
fn arg_error(arg: &str, problem: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("{arg}: {problem}")
}

/// A quaternion `x,y,z,w`: four finite numbers, not all zero.
pub fn parse_quat(arg: &str, text: &str) -> Result<[f64; 4]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let expected = "expected a quaternion x,y,z,w (4 comma-separated numbers, scalar last)";
    if parts.len() != 4 {
        return Err(arg_error(
            &format!("{arg} {text:?}"),
            format!("{expected}, got {}", count(parts.len(), "number")),
        ));
    }
    let mut q = [0.0; 4];
    for (v, p) in q.iter_mut().zip(&parts) {
        *v = match p.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => {
                return Err(arg_error(
                    &format!("{arg} {text:?}"),
                    format!("{expected}, got {p:?}"),
                ))
            }
        };
    }
    if q.iter().all(|&x| x == 0.0) {
        return Err(arg_error(
            &format!("{arg} {text:?}"),
            "a zero quaternion is no rotation: expected a non-zero x,y,z,w",
        ));
    }
    Ok(q)
}

fn parse_seq(arg: &str, text: &str) -> Result<EulerSequence> {
    EulerSequence::parse(text).map_err(|_| {
        arg_error(
            &format!("{arg} {text:?}"),
            "expected an Euler sequence of 3 axes from x, y, z, no axis twice in a row \
             (upper case intrinsic, XYZ; lower case extrinsic, xyz)",
        )
    })
}

/// Runs `marey plot`.
pub fn run(args: &PlotArgs) -> Result<()> {
    let kind = check_extension(&args.out, &["svg", "png"])?;
    if let Some(d) = &args.data {
        check_extension(d, &["csv"])?;
    }
    let modes = [
        args.file.is_some(),
        args.compare.is_some(),
        args.gimbal.is_some(),
    ];
    let given = modes.iter().filter(|&&m| m).count();
    if given != 1 {
        return Err(anyhow!(
            "plot: expected one of FILE (with --joint and --what), --compare METHODS or \
             --gimbal SEQ, got {}",
            if given == 0 {
                "none".to_string()
            } else {
                format!("{given}")
            }
        ));
    }
    let chart = if let Some(file) = &args.file {
        joint_plot(file, args)?
    } else if let Some(methods) = &args.compare {
        compare_plot(methods, args)?
    } else {
        let seq = parse_seq("--gimbal", args.gimbal.as_deref().unwrap_or_default())?;
        gimbal_chart(seq, 240).map_err(|e| anyhow!("--gimbal: {e}"))?
    };
    let picture = match kind.as_str() {
        "svg" => marey_plot::svg::to_svg(&chart).into_bytes(),
        _ => marey_plot::png::to_png(&chart)
            .map_err(|e| user_error(&args.out, format!("encoding the PNG: {e}")))?,
    };
    let lines: usize = chart.panels.iter().map(|p| p.lines.len()).sum();
    let summary = format!(
        "{}, {}",
        count(lines, "line"),
        count(chart.xs.len(), "sample")
    );
    // Both files or neither: the CSV first, taken back if the picture cannot be written.
    if let Some(d) = &args.data {
        let existed = d.exists();
        marey_io::write_atomic(d, marey_plot::csv::to_csv(&chart).as_bytes())
            .map_err(crate::io_error)?;
        if let Err(e) = marey_io::write_atomic(&args.out, &picture) {
            if !existed {
                let _ = std::fs::remove_file(d);
            }
            return Err(crate::io_error(e));
        }
        eprintln!("marey: wrote {}: {summary}", d.display());
    } else {
        marey_io::write_atomic(&args.out, &picture).map_err(crate::io_error)?;
    }
    eprintln!("marey: wrote {}: {summary}", args.out.display());
    Ok(())
}

fn joint_plot(file: &Path, args: &PlotArgs) -> Result<Chart> {
    for (name, given) in [
        ("--compare", args.compare.is_some()),
        ("--from", args.from.is_some()),
        ("--to", args.to.is_some()),
        ("--via", !args.via.is_empty()),
    ] {
        if given {
            return Err(user_error(
                file,
                format!("{name} belongs to --compare, which plots no file"),
            ));
        }
    }
    let Some(what) = args.what.as_deref() else {
        return Err(user_error(
            file,
            "--what is required: position, rotation, scale, euler, velocity or angular-velocity",
        ));
    };
    let seq = parse_seq("--seq", &args.seq)?;
    let what = What::parse(what, seq).ok_or_else(|| {
        arg_error(
            &format!("--what {what:?}"),
            "expected position, rotation, scale, euler, velocity or angular-velocity",
        )
    })?;
    let space = match args.space.as_str() {
        "local" => Space::Local,
        "world" => Space::World,
        s => {
            return Err(arg_error(
                &format!("--space {s:?}"),
                "expected local or world",
            ))
        }
    };
    let fps = match args.fps {
        None => marey_plot::DEFAULT_FPS,
        Some(f) if f.is_finite() && f > 0.0 => f,
        Some(f) => {
            return Err(user_error(
                file,
                format!("--fps {f}: expected a positive number of samples per second"),
            ))
        }
    };
    if args.joint.is_empty() {
        return Err(user_error(file, "--joint J is required (a name or #N)"));
    }
    let scene = load(file)?;
    let Some(c) = pick_clip(&scene, file, args.clip.as_deref())? else {
        return Err(user_error(file, "the file has no clips: nothing to plot"));
    };
    let joints = args
        .joint
        .iter()
        .map(|j| pick_joint(&scene, file, j))
        .collect::<Result<Vec<_>>>()?;
    let clip = &scene.clips[c];
    if let Some(dup) = joints
        .iter()
        .enumerate()
        .find(|(i, j)| joints[..*i].contains(j))
    {
        return Err(user_error(
            file,
            format!("--joint {:?} is given twice", args.joint[dup.0]),
        ));
    }
    joint_chart(&scene.skeleton, clip, &joints, what, space, fps)
        .map_err(|e| user_error(file, format!("sampling clip {:?}: {e}", clip.name())))
}

fn compare_plot(methods: &str, args: &PlotArgs) -> Result<Chart> {
    let arg = format!("--compare {methods:?}");
    let mut list = Vec::new();
    for name in methods.split(',').map(str::trim) {
        let m = Compare::parse(name).ok_or_else(|| {
            arg_error(
                &arg,
                format!("unknown method {name:?}: expected lerp, nlerp, slerp or squad"),
            )
        })?;
        if list.contains(&m) {
            return Err(arg_error(&arg, format!("{name:?} is given twice")));
        }
        list.push(m);
    }
    if args.gimbal.is_some() || !args.joint.is_empty() || args.what.is_some() || args.clip.is_some()
    {
        return Err(arg_error(
            &arg,
            "--clip, --joint, --what and --gimbal belong to other modes",
        ));
    }
    let (Some(from), Some(to)) = (&args.from, &args.to) else {
        return Err(arg_error(&arg, "--from QUAT and --to QUAT are required"));
    };
    let mut keys = vec![parse_quat("--from", from)?];
    for v in &args.via {
        keys.push(parse_quat("--via", v)?);
    }
    keys.push(parse_quat("--to", to)?);
    compare_chart(&list, &keys, marey_plot::DEFAULT_SAMPLES).map_err(|e| arg_error(&arg, e))
}
