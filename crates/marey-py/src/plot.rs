//! Bindings: the series of `marey-plot` (`marey_plot::series`), behind `marey.plot`
//! (`python/marey/plot.py`), which draws them with matplotlib. Only the numbers cross: the
//! SVG and PNG writers stay on the Rust side.
//!
//! A chart crosses as `(title, x_label, x_name, xs, panels)`, `xs` the shared x grid `(N,)`
//! and each panel `(y_label, names, values, keys, tangents)`: `names` the L line names in
//! legend order, `values` `(L, N)` float64 (row `l` is line `l` at every x), `keys[l]` the
//! int64 indices into `xs` where line `l` has a key, `tangents[l]` its CUBICSPLINE handles
//! `(T, 2, 2)`, `[[x0, y0], [x1, y1]]` in data units. Joints cross in the file's order
//! (`order.rs`); quaternions are `(x, y, z, w)`. The work runs with the GIL released.
//!
//! `render_frame` is `marey_render::render_frame` (what `marey render --time T` draws) over the
//! scene put back together from what `marey.load` kept (skeleton, one clip, skins, meshes), as
//! an `(H, W, 3)` uint8 array.

use marey::f64::euler::EulerSequence;
use marey_plot::series::{compare_chart, joint_chart, Compare, Space, What};
use marey_plot::{Chart, Panel};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{rows, IntoPy};
use crate::order::runtime_index;
use crate::scene::{check_clip, ClipCore, SkeletonCore, SkinCore};
use crate::skin::MeshesCore;

/// One panel as Python values: y label, line names, values `(L, N)`, key indices per line,
/// tangent handles per line `(T, 2, 2)`.
type PanelParts<'py> = (
    String,
    Vec<String>,
    Bound<'py, PyArray2<f64>>,
    Vec<Bound<'py, PyArray1<i64>>>,
    Vec<Bound<'py, PyArray3<f64>>>,
);

/// A chart as Python values: title, x label, x name, xs `(N,)`, panels.
type ChartParts<'py> = (
    String,
    String,
    String,
    Bound<'py, PyArray1<f64>>,
    Vec<PanelParts<'py>>,
);

fn panel_parts<'py>(py: Python<'py>, n: usize, panel: Panel) -> PyResult<PanelParts<'py>> {
    let names = panel.lines.iter().map(|l| l.name.clone()).collect();
    let mut flat = Vec::with_capacity(panel.lines.len() * n);
    let mut keys = Vec::with_capacity(panel.lines.len());
    let mut tangents = Vec::with_capacity(panel.lines.len());
    for line in panel.lines {
        flat.extend_from_slice(&line.ys);
        keys.push(PyArray1::from_vec(
            py,
            line.keys.iter().map(|&k| k as i64).collect(),
        ));
        let h: Vec<f64> = line
            .tangents
            .iter()
            .flat_map(|[(x0, y0), (x1, y1)]| [*x0, *y0, *x1, *y1])
            .collect();
        tangents.push(PyArray1::from_vec(py, h).reshape([line.tangents.len(), 2, 2])?);
    }
    let lines = keys.len();
    let values = PyArray1::from_vec(py, flat).reshape([lines, n])?;
    Ok((panel.y_label, names, values, keys, tangents))
}

fn chart_parts(py: Python<'_>, chart: Chart) -> PyResult<ChartParts<'_>> {
    let n = chart.xs.len();
    let panels = chart
        .panels
        .into_iter()
        .map(|p| panel_parts(py, n, p))
        .collect::<PyResult<_>>()?;
    Ok((
        chart.title,
        chart.x_label,
        chart.x_name,
        PyArray1::from_vec(py, chart.xs),
        panels,
    ))
}

/// The curves of `joints` (file indices) of `skeleton` over `clip`: `what` ("position",
/// "rotation", "scale", "euler" in `seq`, "velocity", "angular-velocity") in `space` ("local"
/// or "world"), sampled `fps` times a second with every key time added
/// (`marey_plot::series::joint_chart`); GIL released.
#[pyfunction]
#[pyo3(signature = (skeleton, clip, joints, what, space = "local", seq = "XYZ", fps = 240.0))]
#[allow(clippy::too_many_arguments)]
fn joint_series<'py>(
    py: Python<'py>,
    skeleton: &SkeletonCore,
    clip: &ClipCore,
    joints: Vec<usize>,
    what: &str,
    space: &str,
    seq: &str,
    fps: f64,
) -> PyResult<ChartParts<'py>> {
    let sk = skeleton.core();
    check_clip(clip.core(), sk)?;
    let seq = EulerSequence::parse(seq).py()?;
    let what = What::parse(what, seq).ok_or_else(|| {
        PyValueError::new_err(format!(
            "`what` must be 'position', 'rotation', 'scale', 'euler', 'velocity' or \
             'angular-velocity', got {what:?}"
        ))
    })?;
    let space = match space {
        "local" => Space::Local,
        "world" => Space::World,
        _ => {
            return Err(PyValueError::new_err(format!(
                "`space` must be 'local' or 'world', got {space:?}"
            )))
        }
    };
    let joints = joints
        .into_iter()
        .map(|j| runtime_index(sk, j, "joint"))
        .collect::<PyResult<Vec<_>>>()?;
    let c = clip.core();
    let chart = py
        .detach(|| joint_chart(sk, c, &joints, what, space, fps))
        .py()?;
    chart_parts(py, chart)
}

/// The interpolation methods ("lerp", "nlerp", "slerp", "squad") compared through `keys`
/// `(K, 4)` `(x, y, z, w)`, K >= 2, at `u = k / (K - 1)`, over `samples + 1` values of `u`:
/// panels of angle from the first key, angular speed and norm
/// (`marey_plot::series::compare_chart`); GIL released.
#[pyfunction]
#[pyo3(signature = (methods, keys, samples = 200))]
fn compare_series<'py>(
    py: Python<'py>,
    methods: Vec<String>,
    keys: PyReadonlyArray2<'py, f64>,
    samples: usize,
) -> PyResult<ChartParts<'py>> {
    let methods = methods
        .iter()
        .map(|m| {
            Compare::parse(m).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "`methods`: expected 'lerp', 'nlerp', 'slerp' or 'squad', got {m:?}"
                ))
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let keys = rows::<4>(&keys, "keys")?;
    let chart = py.detach(|| compare_chart(&methods, keys, samples)).py()?;
    chart_parts(py, chart)
}

/// One frame of the scene `skeleton`, `skins` and `meshes` (None: no drawn meshes) at `time`
/// of `clip` (None: the rest pose), `width` x `height` pixels, as `marey render --time` draws
/// it: `camera` a preset or `eye=X,Y,Z,target=X,Y,Z[,fov=DEG]`, `show` a comma-separated list
/// (None: the default for the scene), `background` RGB, `skin` "lbs", "dqs" or "cor". Returns
/// the `(height, width, 3)` uint8 image, rows from the top; GIL released.
#[pyfunction]
#[pyo3(signature = (skeleton, clip, skins, meshes, time, width, height, camera = "front", show = None, background = None, skin = "lbs"))]
#[allow(clippy::too_many_arguments)]
fn render_frame<'py>(
    py: Python<'py>,
    skeleton: &SkeletonCore,
    clip: Option<&ClipCore>,
    skins: Vec<PyRef<'_, SkinCore>>,
    meshes: Option<&MeshesCore>,
    time: f64,
    width: u32,
    height: u32,
    camera: &str,
    show: Option<&str>,
    background: Option<[u8; 3]>,
    skin: &str,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let sk = skeleton.core();
    if let Some(c) = clip {
        check_clip(c.core(), sk)?;
    }
    let render_err = |e: marey_render::Error| PyValueError::new_err(e.to_string());
    let camera = marey_render::CameraSpec::parse(camera).map_err(render_err)?;
    let method = marey_io::method_from_name(skin).map_err(PyValueError::new_err)?;
    let clips: Vec<_> = clip.map(|c| c.core().clone()).into_iter().collect();
    let scene = match meshes {
        Some(m) => marey_io::Scene {
            clips,
            ..m.scene().clone()
        },
        None => marey_io::Scene {
            skeleton: sk.clone(),
            clips,
            skins: skins.iter().map(|s| s.core().clone()).collect(),
            meshes: Vec::new(),
            mesh_instances: Vec::new(),
            scenes: Vec::new(),
            default_scene: 0,
            warnings: Vec::new(),
            source: marey_io::Source::Gltf,
            document: skeleton.document().cloned(),
        },
    };
    let show = match show {
        Some(s) => marey_render::Show::parse(&scene, s).map_err(render_err)?,
        None => marey_render::Show::default_for(&scene),
    };
    let options = marey_render::Options {
        width,
        height,
        background: background.unwrap_or(marey_render::BACKGROUND),
        show,
        skin: method,
        camera,
    };
    let clip = (!scene.clips.is_empty()).then_some(0);
    let image = py
        .detach(|| marey_render::render_frame(&scene, clip, time, &options))
        .map_err(render_err)?;
    let (w, h) = (image.width as usize, image.height as usize);
    PyArray1::from_vec(py, image.pixels.as_flattened().to_vec()).reshape([h, w, 3])
}

// The defaults above, written out so that Python sees them (`help`, stubtest), are these.
const _: () = assert!(marey_plot::DEFAULT_FPS == 240.0 && marey_plot::DEFAULT_SAMPLES == 200);

/// Adds the functions of this file to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(joint_series, m)?)?;
    m.add_function(wrap_pyfunction!(compare_series, m)?)?;
    m.add_function(wrap_pyfunction!(render_frame, m)?)?;
    Ok(())
}
