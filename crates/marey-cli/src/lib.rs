//! `marey`: the command line, as a library ([`main_with_args`]) that the `marey` binary and the
//! Python package's `marey` command call.
//!
//! - `marey demo [--out DIR]`: a character built in code walking with its feet planted by IK,
//!   drawn to DIR (`./demo`) as demo.gif, curves.svg and slerp.svg; `--tables` prints the
//!   lecture's interpolation chapter worked out by the engine instead (see [`demo`]).
//! - `marey inspect FILE`: the skeleton tree, clips, skins, meshes and warnings of a BVH, `.gltf`
//!   or `.glb` file.
//! - `marey sample FILE [--clip C] [--time T] [--format json|table]`: local and world
//!   transforms of every node at one time.
//! - `marey convert IN OUT [--fps F]`: between BVH, `.gltf` and `.glb`.
//! - `marey fk FILE [--clip C] [--fps F] --out FILE.npy|.npz|.csv|.json`: world positions of every
//!   joint on every frame.
//! - `marey skin FILE [--clip C] [--time T] [--method lbs|dqs|cor] [--format json|table] [--out
//!   FILE.obj|.ply|.glb]`: every mesh primitive deformed, in world space.
//! - `marey ik FILE --chain ROOT TIP --target X Y Z [--clip C --time T] [--solver S]
//!   [--format json|table] [--bake OUT]`: a chain solved by inverse kinematics, printed as
//!   `sample` prints a pose (plus `reached`, `error`, `iterations`), or baked over the clip.
//! - `marey plot`: a joint's curves, the interpolation methods, or gimbal lock, as .svg or .png
//!   (and `--data` CSV); see [`plot`].
//! - `marey render FILE [--clip C] (--time T | --fps F [--from A] [--to B]) --out PATH`: frames
//!   drawn by `marey_render` to a .png, an animated .gif or a folder of PNGs.
//!
//! Nodes are listed by their index in the file (glTF node index; BVH joint order with End Sites
//! as joints named `<parent>_end`). Wherever a command takes a joint it accepts a name or `#N`
//! (a node index). `marey` alone prints its usage, as `marey --help` does. `--time` is required when the file has clips and clamped into the clip (with a
//! note on stderr). A command that writes a file says so in one line on stderr, `marey: wrote
//! PATH: J joints, F frames, D s`. Exit status 0 on success, 1 on a user error with a one-line
//! message `marey: <file>: <problem>`, 2 when `marey ik` did not reach its target (the result is
//! printed all the same).

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use clap::{CommandFactory, Parser, Subcommand, ValueEnum};

mod convert;
pub mod demo;
mod fk;
mod ik;
mod inspect;
pub mod npz;
pub mod plot;
mod render;
mod sample;
mod skin;

/// marey: character-animation kinematics.
#[derive(Parser)]
#[command(name = "marey", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// How `sample`, `ik` and `skin` print their results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// One JSON object (the stable, scriptable form).
    Json,
    /// An aligned text table.
    Table,
}

#[derive(Subcommand)]
enum Command {
    /// Make the demo: a character built in code walking on Hermite curves with its feet planted
    /// by IK, drawn to DIR/demo.gif, DIR/curves.svg and DIR/slerp.svg (--tables: print the
    /// lecture's quiz rotations, lerp against slerp and a Hermite curve as tables instead).
    Demo {
        /// The folder to write into (made if its parent exists).
        #[arg(long, value_name = "DIR", default_value = "demo")]
        out: PathBuf,
        /// Print the lecture's interpolation tables instead of making the files.
        #[arg(long)]
        tables: bool,
    },
    /// Show a file's skeleton tree (with node indices), clips (durations, key counts,
    /// interpolation kinds), skins, meshes and every warning found while reading it.
    Inspect {
        /// A .bvh, .gltf or .glb file.
        file: PathBuf,
    },
    /// Local TRS and world matrix (column-major) of every node at one clip time.
    Sample {
        /// A .bvh, .gltf or .glb file.
        file: PathBuf,
        /// The clip, by name or index (default: the first clip).
        #[arg(long, value_name = "NAME|INDEX")]
        clip: Option<String>,
        /// Clip time in seconds (required when the file has clips; a time outside the clip is
        /// clamped into it, with a note).
        #[arg(long, value_name = "T", allow_negative_numbers = true)]
        time: Option<f64>,
        /// Output format.
        #[arg(long, value_enum, default_value = "table")]
        format: Format,
        /// Only list these nodes (a name or #N, repeatable); default every node.
        #[arg(long, value_name = "NAME|#N")]
        joint: Vec<String>,
    },
    /// Convert between BVH, .gltf and .glb (by the extensions), resampling on request.
    Convert {
        /// Input: a .bvh, .gltf or .glb file.
        input: PathBuf,
        /// Output: a .bvh, .gltf or .glb file name.
        output: PathBuf,
        /// Resample every clip at this many frames per second (BVH output: default the clip's
        /// natural frame rate).
        #[arg(long, value_name = "F", allow_negative_numbers = true)]
        fps: Option<f64>,
        /// For BVH output, which holds one clip: the clip by name or index (default the first).
        #[arg(long, value_name = "NAME|INDEX")]
        clip: Option<String>,
        /// Allow OUT to be the input file itself (replaced atomically).
        #[arg(long)]
        force: bool,
    },
    /// World positions of every joint on every frame of a clip, to .npy (float64, shape
    /// (frames, joints, 3), joints in node-index order, with a FILE.npy.json of their names),
    /// .npz, .csv or .json.
    Fk {
        /// A .bvh, .gltf or .glb file.
        file: PathBuf,
        /// The clip, by name or index (default: the first clip).
        #[arg(long, value_name = "NAME|INDEX")]
        clip: Option<String>,
        /// Frames per second (default: the clip's natural rate: BVH's frame time, or the key
        /// spacing of a baked clip).
        #[arg(long, value_name = "F", allow_negative_numbers = true)]
        fps: Option<f64>,
        /// Output file: .npy (with its joint names, parents and times in FILE.npy.json), .npz
        /// (arrays positions, names, parents, times), .csv or .json (written atomically).
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
    },
    /// Every mesh primitive deformed at one clip time (skinning, morph targets), in world space
    /// as a renderer draws it: JSON `{"meshes": [{"node", "primitive", "positions", "normals"}]}`,
    /// a table, or an .obj / .ply / .glb file.
    Skin {
        /// A .gltf or .glb file.
        file: PathBuf,
        /// The clip, by name or index (default: the first clip; the rest pose without clips).
        #[arg(long, value_name = "NAME|INDEX")]
        clip: Option<String>,
        #[command(flatten)]
        frames: FrameArgs,
        /// Skinning method: linear blend, dual quaternion, centres of rotation.
        #[arg(long, value_name = "lbs|dqs|cor", default_value = "lbs")]
        method: String,
        /// Output format (default: a table, or a one-line summary with --out).
        #[arg(long, value_enum)]
        format: Option<Format>,
        /// Also write the deformed meshes to this .obj, .ply, .glb or .gltf file (atomically;
        /// with --fps, one glTF file playing the frames, or one .obj/.ply per frame).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Solve a chain by inverse kinematics so that its tip reaches a target (model space), and
    /// print the pose as `sample` does, plus "reached", "error" and "iterations"; or bake the
    /// solve over every frame of the clip.
    Ik {
        /// A .bvh, .gltf or .glb file.
        file: PathBuf,
        /// The chain's root and tip joints (names or #N); the tip must descend from the root.
        #[arg(long, num_args = 2, value_names = ["ROOT", "TIP"], required = true)]
        chain: Vec<String>,
        /// The target position of the tip, in model space.
        #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], required = true,
              allow_negative_numbers = true)]
        target: Vec<f64>,
        /// The clip, by name or index (default: the first clip; the rest pose without clips).
        #[arg(long, value_name = "NAME|INDEX")]
        clip: Option<String>,
        /// Clip time in seconds of the starting pose (clamped into the clip, with a note).
        #[arg(
            long,
            value_name = "T",
            allow_negative_numbers = true,
            default_value_t = 0.0
        )]
        time: f64,
        /// The solver.
        #[arg(long, value_enum, default_value = "jacobian-dls")]
        solver: ik::IkSolver,
        /// Output format (default: a table; with --bake, no pose unless asked for).
        #[arg(long, value_enum)]
        format: Option<Format>,
        /// Apply the solver on every frame of the clip and write the file (.bvh, .gltf, .glb)
        /// with the clip replaced by the solved one.
        #[arg(long, value_name = "OUT")]
        bake: Option<PathBuf>,
    },
    /// Plot a joint's curves over a clip (keys and tangents marked), lerp/nlerp/slerp/squad
    /// compared (--compare), or Euler angles through gimbal lock (--gimbal), as .svg or .png.
    Plot(plot::PlotArgs),
    /// Draw frames of a clip (mesh, skeleton, joints, trails, grid) to a .png, an animated .gif
    /// or a folder of PNGs.
    Render(render::RenderArgs),
}

/// A time in seconds as marey prints it everywhere (CSV, tables, notes, errors): the shortest
/// decimal that reads back as the same `f64` (`0.6`, `3.4166666666666665`, `0`). Frame times are
/// made as `i / fps`, never `i * (1 / fps)`, so that they print short.
#[must_use]
pub fn seconds(t: f64) -> String {
    format!("{t}")
}

/// `n` and the noun, plural unless `n` is 1: `1 joint`, `26 joints`, `2 meshes`, `3 vertices`.
#[must_use]
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else if let Some(stem) = noun.strip_suffix("ex") {
        format!("{n} {stem}ices")
    } else if noun.ends_with("sh") || noun.ends_with('s') {
        format!("{n} {noun}es")
    } else {
        format!("{n} {noun}s")
    }
}

/// The line a command prints to stderr when it wrote a file: `marey: wrote PATH: J joints, F
/// frames, D s` (`D` the duration covered, 0 for one pose).
#[must_use]
pub fn written_line(path: &Path, joints: usize, frames: usize, duration: f64) -> String {
    format!(
        "marey: wrote {}: {}, {}, {} s",
        path.display(),
        count(joints, "joint"),
        count(frames, "frame"),
        seconds(duration)
    )
}

/// Prints [`written_line`] to stderr (`convert`, `fk`, `skin --out`, `ik --bake`).
pub fn report_written(path: &Path, joints: usize, frames: usize, duration: f64) {
    eprintln!("{}", written_line(path, joints, frames, duration));
}

/// [`report_written`] for a scene written with clip `clip` (its frames at `fps`, or its natural
/// rate), naming the clip when the scene has several.
pub fn report_scene_written(
    path: &Path,
    scene: &marey_io::Scene,
    clip: Option<usize>,
    fps: Option<f64>,
) {
    let joints = scene.skeleton.num_joints();
    let Some(c) = clip.filter(|&c| c < scene.clips.len()) else {
        report_written(path, joints, 1, 0.0);
        return;
    };
    let clip = &scene.clips[c];
    let rate = fps.unwrap_or_else(|| 1.0 / marey_io::convert::natural_frame_time(scene, clip));
    let frames = marey_io::frame_times(clip.duration(), 1.0 / rate, path).map_or(0, |t| t.len());
    let line = written_line(path, joints, frames, clip.duration());
    if scene.clips.len() > 1 {
        eprintln!(
            "{line} (clip {:?}, {} of {})",
            clip.name(),
            c + 1,
            scene.clips.len()
        );
    } else {
        eprintln!("{line}");
    }
}

/// `marey ik` solved but did not reach its target: the command exits with status 2 (after
/// printing its result) and this one-line message, so that scripts can tell.
#[derive(Debug)]
pub struct NotReached(pub String);

impl std::fmt::Display for NotReached {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NotReached {}

/// The clip time of `sample`, `skin` and `ik`: `--time` is required when a clip is sampled and
/// optional (0) for a file without clips; a time outside the clip's `[0, duration]` is clamped
/// into it with a note on stderr.
pub fn clip_time(
    scene: &marey_io::Scene,
    path: &Path,
    clip: Option<usize>,
    time: Option<f64>,
) -> anyhow::Result<f64> {
    let Some(c) = clip else {
        return Ok(time.unwrap_or(0.0));
    };
    let clip = &scene.clips[c];
    let Some(time) = time else {
        return Err(user_error(
            path,
            format!(
                "--time T is required: the file has {} (the first, {:?}, by default)",
                count(scene.clips.len(), "clip"),
                scene.clips[0].name()
            ),
        ));
    };
    let end = clip.duration();
    let clamped = time.clamp(0.0, end.max(0.0));
    if clamped != time {
        eprintln!(
            "marey: note: {}: --time {} is outside clip {:?} (0 to {} s): clamped to {} s",
            path.display(),
            seconds(time),
            clip.name(),
            seconds(end),
            seconds(clamped)
        );
    }
    Ok(clamped)
}

/// The frames a command poses or draws (`skin`, `render`): one at `--time T`, or every `1 / F`
/// seconds with `--fps F` from `--from A` (default 0) to `--to B` (default the clip's end), the
/// end included ([`marey::f64::anim::frame_times`]).
#[derive(clap::Args, Debug, Default)]
pub struct FrameArgs {
    /// One frame at this clip time in seconds (clamped into the clip, with a note; this or
    /// --fps is needed when the file has clips).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub time: Option<f64>,
    /// Frames at this many per second, from --from to --to (the end included).
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    pub fps: Option<f64>,
    /// With --fps: the first frame's time (default 0).
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// With --fps: the last frame's time (default the clip's end).
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    pub to: Option<f64>,
}

impl FrameArgs {
    /// The frame times over clip `clip` of `scene` (`None`: the rest pose, one frame at 0).
    /// Times outside the clip are clamped into it with a note.
    ///
    /// # Errors
    /// A user error naming `path` for non-finite times, `--time` with `--fps`, `--from`/`--to`
    /// without `--fps`, `--from` after `--to`, neither option on a file with clips, or more than
    /// `max_frames` frames.
    pub fn times(
        &self,
        scene: &marey_io::Scene,
        path: &Path,
        clip: Option<usize>,
        max_frames: f64,
    ) -> anyhow::Result<Vec<f64>> {
        let a = self;
        for (name, v) in [("--time", a.time), ("--from", a.from), ("--to", a.to)] {
            if let Some(t) = v {
                check_time(path, t).map_err(|_| {
                    user_error(
                        path,
                        format!("{name} {}: expected a finite number of seconds", seconds(t)),
                    )
                })?;
            }
        }
        let Some(step) = frame_time(path, a.fps)? else {
            if a.from.is_some() || a.to.is_some() {
                return Err(user_error(path, "--from and --to go with --fps F"));
            }
            if a.time.is_none() && clip.is_some() {
                return Err(user_error(
                    path,
                    format!(
                        "--time T is required (one frame), or --fps F (frames over the clip): \
                         the file has {}",
                        count(scene.clips.len(), "clip")
                    ),
                ));
            }
            return Ok(vec![clip_time(scene, path, clip, a.time)?]);
        };
        if a.time.is_some() {
            return Err(user_error(
                path,
                "--time and --fps: give one, not both (a single frame at --time, or frames at \
                 --fps)",
            ));
        }
        let end = clip.map_or(0.0, |c| scene.clips[c].duration());
        let clamp = |name: &str, t: f64| {
            let c = t.clamp(0.0, end);
            if c != t {
                eprintln!(
                    "marey: note: {}: {name} {} is outside the clip (0 to {} s): clamped to {} s",
                    path.display(),
                    seconds(t),
                    seconds(end),
                    seconds(c)
                );
            }
            c
        };
        if let (Some(from), Some(to)) = (a.from, a.to) {
            if to < from {
                return Err(user_error(
                    path,
                    format!(
                        "--from {} is after --to {}: expected from <= to",
                        seconds(from),
                        seconds(to)
                    ),
                ));
            }
        }
        let from = clamp("--from", a.from.unwrap_or(0.0));
        let to = clamp("--to", a.to.unwrap_or(end)).max(from);
        let rate = 1.0 / step;
        let frames = (to - from) * rate + 2.0;
        if frames > max_frames {
            return Err(user_error(
                path,
                format!(
                    "{frames:.0} frames at {rate} fps over {} s is too many (at most {max_frames})",
                    seconds(to - from)
                ),
            ));
        }
        Ok(marey::f64::anim::frame_times(from, to, rate))
    }
}

/// A progress bar over `frames` frames named `what` on stderr when `show` and stderr is a
/// terminal, else a hidden one (scripts and tests see nothing).
#[must_use]
pub fn frame_progress(frames: usize, what: &'static str, show: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !(show && std::io::stderr().is_terminal()) {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(frames as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames ({eta})")
    {
        b.set_style(style.progress_chars("=> "));
    }
    b.set_message(what);
    b
}

/// A user error naming the file: `<file>: <problem>`.
pub fn user_error(path: &Path, problem: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("{}: {problem}", path.display())
}

/// `--time` must be a finite number of seconds.
pub fn check_time(path: &Path, time: f64) -> anyhow::Result<()> {
    if time.is_finite() {
        Ok(())
    } else {
        Err(user_error(
            path,
            format!(
                "--time {}: expected a finite number of seconds",
                seconds(time)
            ),
        ))
    }
}

/// A marey-io error as a one-line message (its text already names the file and place).
pub fn io_error(error: marey_io::Error) -> anyhow::Error {
    anyhow!("{error}")
}

/// Loads a scene, refusing extensions other than .bvh, .gltf and .glb up front.
pub fn load(path: &Path) -> anyhow::Result<marey_io::Scene> {
    check_extension(path, &["bvh", "gltf", "glb"])?;
    marey_io::load(path).map_err(io_error)
}

/// The lower-case extension of `path` if it is one of `allowed`, else a user error.
pub fn check_extension(path: &Path, allowed: &[&str]) -> anyhow::Result<String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext {
        Some(e) if allowed.contains(&e.as_str()) => Ok(e),
        _ => {
            let list: Vec<String> = allowed.iter().map(|a| format!(".{a}")).collect();
            Err(user_error(
                path,
                format!("unknown extension: expected {}", list.join(", ")),
            ))
        }
    }
}

/// The clip index given by name or index (`None`: the first clip); `Ok(None)` when the file has
/// no clips and none was asked for.
pub fn pick_clip(
    scene: &marey_io::Scene,
    path: &Path,
    clip: Option<&str>,
) -> anyhow::Result<Option<usize>> {
    match clip {
        None if scene.clips.is_empty() => Ok(None),
        None => Ok(Some(0)),
        Some(c) => scene.find_clip(c).map(Some).ok_or_else(|| {
            let names: Vec<String> = scene
                .clips
                .iter()
                .enumerate()
                .map(|(i, c)| format!("{i} {:?}", c.name()))
                .collect();
            if names.is_empty() {
                user_error(path, format!("no clip {c:?}: the file has no clips"))
            } else {
                user_error(
                    path,
                    format!("no clip {c:?}: the file has {}", names.join(", ")),
                )
            }
        }),
    }
}

/// The runtime joint of a node given by name or `#N`.
pub fn pick_joint(scene: &marey_io::Scene, path: &Path, joint: &str) -> anyhow::Result<usize> {
    // marey-io's rule (a repeated name picks the one skin joint), its message with the file.
    scene.find_joint(joint).map_err(|e| user_error(path, e))
}

/// A frame rate as a frame time, refusing rates that are not positive and finite.
pub fn frame_time(path: &Path, fps: Option<f64>) -> anyhow::Result<Option<f64>> {
    match fps {
        None => Ok(None),
        Some(f) if f.is_finite() && f > 0.0 => Ok(Some(1.0 / f)),
        Some(f) => Err(user_error(
            path,
            format!("--fps {f}: expected a positive number of frames per second"),
        )),
    }
}

/// The node name to print: the name, or `#N` when it is empty.
pub fn display_name(scene: &marey_io::Scene, j: usize) -> String {
    match scene.skeleton.name(j) {
        Some(n) if !n.is_empty() => n.to_string(),
        _ => format!("#{}", scene.skeleton.raw_index(j)),
    }
}

fn run(command: Command) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match command {
        Command::Demo { out: dir, tables } => demo::run(&dir, tables, &mut out),
        Command::Inspect { file } => inspect::run(&file, &mut out),
        Command::Sample {
            file,
            clip,
            time,
            format,
            joint,
        } => sample::run(&file, clip.as_deref(), time, format, &joint, &mut out),
        Command::Convert {
            input,
            output,
            fps,
            clip,
            force,
        } => convert::run(&input, &output, fps, clip.as_deref(), force),
        Command::Fk {
            file,
            clip,
            fps,
            out: dest,
        } => fk::run(&file, clip.as_deref(), fps, &dest),
        Command::Skin {
            file,
            clip,
            frames,
            method,
            format,
            out: dest,
        } => skin::run(
            &file,
            clip.as_deref(),
            &frames,
            &method,
            format,
            dest.as_deref(),
            &mut out,
        ),
        Command::Ik {
            file,
            chain,
            target,
            clip,
            time,
            solver,
            format,
            bake,
        } => ik::run(
            &ik::IkArgs {
                file: &file,
                chain: &chain,
                target: &target,
                clip: clip.as_deref(),
                time,
                solver,
                format,
                bake: bake.as_deref(),
            },
            &mut out,
        ),
        Command::Plot(args) => plot::run(&args),
        Command::Render(args) => render::run(&args),
    }
}

/// Runs the command line on `args` (the program name first, as `std::env::args_os` gives them)
/// and returns the exit status: 0 on success, 1 on a user error (one line `marey: <file>:
/// <problem>` on stderr), 2 when `marey ik` did not reach its target. Output goes to this
/// process's stdout and stderr; the `marey` binary and the Python package's `marey` command both
/// call this.
pub fn main_with_args<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    // A bug must still end in one line, not a backtrace (the previous hook is restored after,
    // for callers such as Python that have their own). The hook is process-wide: calls from
    // several threads take turns, so that none restores another's hook mid-run.
    static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _turn = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|info| {
        let msg = info.to_string().replace('\n', " ");
        eprintln!("marey: internal error: {msg}");
    }));
    let status = run_args(args);
    std::panic::set_hook(previous);
    // A binary's stdout is flushed as it exits; a caller such as Python outlives this call.
    let _ = std::io::Write::flush(&mut std::io::stdout());
    status
}

fn run_args<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let args: Vec<std::ffi::OsString> = args.into_iter().map(Into::into).collect();
    if args.len() <= 1 {
        // `marey` alone: the usage and the commands, as --help prints them.
        let _ = Cli::command().print_help();
        return 0;
    }
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help, --version
            let _ = e.print();
            return 0;
        }
        Err(e) => {
            // clap's message without its usage and tip lines, on one line.
            let text = e.to_string();
            let body = text.split("\nUsage:").next().unwrap_or("");
            let body: Vec<&str> = body
                .lines()
                .map(str::trim)
                .filter(|l| {
                    !l.is_empty()
                        && !l.starts_with("tip:")
                        && !l.starts_with("For more information")
                })
                .collect();
            let body = body.join(" ");
            let body = body.strip_prefix("error: ").unwrap_or(&body);
            eprintln!("marey: {body} (see marey --help)");
            return 1;
        }
    };
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(cli.command)));
    match result {
        Ok(Ok(())) => 0,
        Ok(Err(error)) if error.downcast_ref::<NotReached>().is_some() => {
            eprintln!("marey: {error}");
            2
        }
        Ok(Err(error))
            if error
                .downcast_ref::<std::io::Error>()
                .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe) =>
        {
            // The reader went away (`marey sample ... | head`): not an error.
            0
        }
        Ok(Err(error)) => {
            let msg = format!("{error:#}").replace('\n', " ");
            eprintln!("marey: {msg}");
            1
        }
        Err(_) => 1,
    }
}
