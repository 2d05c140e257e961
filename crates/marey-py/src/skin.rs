//! Bindings: a file's drawn mesh primitives (`marey_io::Surface`) and their deformation
//! (`marey::f64::deform`), behind `marey.Scene.surfaces` and `marey.Surface`
//! (`python/marey/_skin.py`).
//!
//! One opaque class, `SurfaceCore`, holds a surface: the engine's validated mesh, its placement
//! (a skin, or its node's world matrix) and the primitive's arrays as read from the file;
//! `MeshesCore` holds a loaded file's meshes until `Scene.surfaces` first asks for them. Arrays
//! cross flat (1-D, C order) and are shaped by the Python layer; deformations fill preallocated
//! `(F V, 3)` outputs with the GIL released, frames in parallel (the engine's `skin_frames`).

use marey::f64::anim::Transform;
use marey::f64::{Quat, Vec3};
use marey_io::{Primitive, Scene, Surface};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{rows, rows_mut, IntoPy};
use crate::scene::{check_clip, io_err, ClipCore, SkeletonCore};

/// A drawn primitive of a file.
#[pyclass(module = "marey._marey", frozen)]
pub struct SurfaceCore {
    surface: Surface,
    primitive: Primitive,
    name: String,
    target_names: Vec<String>,
}

fn method(name: &str) -> PyResult<marey::f64::deform::Method> {
    marey_io::method_from_name(name).map_err(|m| PyValueError::new_err(format!("`method`: {m}")))
}

fn flat<const K: usize, T: Copy>(v: &[[T; K]]) -> Vec<T> {
    v.iter().flatten().copied().collect()
}

fn copy_out(src: &[Vec3], dst: &mut [[f64; 3]]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = s.to_array();
    }
}

#[pymethods]
impl SurfaceCore {
    /// The node drawing it (glTF node index).
    #[getter]
    fn node(&self) -> usize {
        self.surface.node
    }
    /// The mesh index.
    #[getter]
    fn mesh(&self) -> usize {
        self.surface.mesh_index
    }
    /// The primitive index within the mesh.
    #[getter]
    fn primitive(&self) -> usize {
        self.surface.primitive
    }
    /// The mesh's name.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }
    /// The skin index, or None for a rigid surface.
    #[getter]
    fn skin(&self) -> Option<usize> {
        match &self.surface.placement {
            marey_io::Placement::Skinned { index, .. } => Some(*index),
            marey_io::Placement::Rigid { .. } => None,
        }
    }
    /// Number of vertices.
    #[getter]
    fn num_vertices(&self) -> usize {
        self.primitive.vertex_count
    }
    /// Influences per vertex (4 per JOINTS_n/WEIGHTS_n set; 0 when not skinned).
    #[getter]
    fn influences_per_vertex(&self) -> usize {
        self.primitive.influences.per_vertex
    }
    /// glTF's name of the primitive's mode.
    #[getter]
    fn mode(&self) -> &'static str {
        self.primitive.topology.name()
    }
    /// Target names (empty if the file has none).
    #[getter]
    fn target_names(&self) -> Vec<String> {
        self.target_names.clone()
    }
    /// Positions, flat (3 V).
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, flat(&self.primitive.positions))
    }
    /// Normals, flat (3 V or empty).
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, flat(&self.primitive.normals))
    }
    /// Tangents, flat (4 V or empty).
    fn tangents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, flat(&self.primitive.tangents))
    }
    /// Triangles, flat (3 T).
    fn triangles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let t = self.primitive.triangles.iter().flatten();
        PyArray1::from_vec(py, t.map(|&i| i64::from(i)).collect())
    }
    /// Joint indices into the skin's joints, flat (N V), every set side by side.
    fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let j = self.primitive.influences.joints.iter();
        PyArray1::from_vec(py, j.map(|&i| i64::from(i)).collect())
    }
    /// Weights (normalised), flat (N V).
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.primitive.influences.weights.clone())
    }
    /// Morph targets: (positions, normals, tangents) per target, each flat (3 V or empty).
    fn targets<'py>(&self, py: Python<'py>) -> Vec<[Bound<'py, PyArray1<f64>>; 3]> {
        let a = |v: &[[f64; 3]]| PyArray1::from_vec(py, flat(v));
        self.primitive
            .targets
            .iter()
            .map(|t| [a(&t.positions), a(&t.normals), a(&t.tangents)])
            .collect()
    }
    /// Default morph weights (K).
    fn default_weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.surface.default_weights.clone())
    }

    /// Morph weights at each of `times` from `clip` (None: defaults) into `out` (N, K).
    fn morph_weights(
        &self,
        clip: Option<PyRef<'_, ClipCore>>,
        times: PyReadonlyArray1<'_, f64>,
        mut out: PyReadwriteArray2<'_, f64>,
    ) -> PyResult<()> {
        let t = times
            .as_slice()
            .map_err(|_| PyValueError::new_err("`times` must be C-contiguous"))?;
        let k = self.surface.mesh.num_morph_targets();
        let o = out
            .as_slice_mut()
            .map_err(|_| PyValueError::new_err("`out` must be C-contiguous"))?;
        if o.len() != t.len() * k {
            return Err(PyValueError::new_err(format!(
                "Expected `out` to hold {} x {k} weights, got {}.",
                t.len(),
                o.len()
            )));
        }
        let clip = clip.as_ref().map(|c| &c.inner);
        for (i, &ti) in t.iter().enumerate() {
            self.surface
                .morph_weights(clip, ti, &mut o[i * k..][..k])
                .py()?;
        }
        Ok(())
    }

    /// Deforms at each of `times` of `clip` (None: the rest pose) with `method`, into
    /// `out_positions` (F V, 3) and, if given, `out_normals`; world space; GIL released.
    #[pyo3(signature = (skeleton, clip, times, method_name, out_positions, out_normals=None))]
    #[allow(clippy::too_many_arguments)]
    fn deform_times(
        &self,
        py: Python<'_>,
        skeleton: PyRef<'_, SkeletonCore>,
        clip: Option<PyRef<'_, ClipCore>>,
        times: PyReadonlyArray1<'_, f64>,
        method_name: &str,
        mut out_positions: PyReadwriteArray2<'_, f64>,
        mut out_normals: Option<PyReadwriteArray2<'_, f64>>,
    ) -> PyResult<()> {
        let m = method(method_name)?;
        let t = times
            .as_slice()
            .map_err(|_| PyValueError::new_err("`times` must be C-contiguous"))?;
        let sk = &skeleton.inner;
        if let Some(c) = &clip {
            check_clip(&c.inner, sk)?;
        }
        let clip = clip.as_ref().map(|c| &c.inner);
        let op = rows_mut::<3>(&mut out_positions, "out_positions")?;
        let on = match out_normals.as_mut() {
            Some(a) => Some(rows_mut::<3>(a, "out_normals")?),
            None => None,
        };
        let s = &self.surface;
        py.detach(|| {
            let mut p = vec![Vec3::ZERO; op.len()];
            let mut n = vec![Vec3::ZERO; on.as_ref().map_or(0, |o| o.len())];
            s.deform_times(sk, clip, t, m, &mut p, &mut n)?;
            copy_out(&p, op);
            if let Some(on) = on {
                copy_out(&n, on);
            }
            Ok(())
        })
        .py()
    }

    /// As `deform_times` for F local poses (rows `f * J + j`, file order: translations (F J, 3), rotations
    /// (F J, 4), scales (F J, 3)) and morph weights (F, K) or None (defaults).
    #[pyo3(signature = (skeleton, translations, rotations, scales, morph_weights, method_name, out_positions, out_normals=None))]
    #[allow(clippy::too_many_arguments)]
    fn deform_poses(
        &self,
        py: Python<'_>,
        skeleton: PyRef<'_, SkeletonCore>,
        translations: PyReadonlyArray2<'_, f64>,
        rotations: PyReadonlyArray2<'_, f64>,
        scales: PyReadonlyArray2<'_, f64>,
        morph_weights: Option<PyReadonlyArray2<'_, f64>>,
        method_name: &str,
        mut out_positions: PyReadwriteArray2<'_, f64>,
        mut out_normals: Option<PyReadwriteArray2<'_, f64>>,
    ) -> PyResult<()> {
        let m = method(method_name)?;
        let tr = rows::<3>(&translations, "translations")?;
        let ro = rows::<4>(&rotations, "rotations")?;
        let sc = rows::<3>(&scales, "scales")?;
        if ro.len() != tr.len() || sc.len() != tr.len() {
            return Err(PyValueError::new_err(format!(
                "Expected as many rotations and scales as translations ({}), got {} and {}.",
                tr.len(),
                ro.len(),
                sc.len()
            )));
        }
        let w: &[f64] = match &morph_weights {
            Some(a) => a
                .as_slice()
                .map_err(|_| PyValueError::new_err("`morph_weights` must be C-contiguous"))?,
            None => &[],
        };
        let op = rows_mut::<3>(&mut out_positions, "out_positions")?;
        let on = match out_normals.as_mut() {
            Some(a) => Some(rows_mut::<3>(a, "out_normals")?),
            None => None,
        };
        let sk = &skeleton.inner;
        let s = &self.surface;
        let (j, raw) = (sk.num_joints(), sk.raw_order());
        if !tr.len().is_multiple_of(j) {
            return Err(PyValueError::new_err(format!(
                "Expected a multiple of {j} (frames x joints) pose rows, got {}.",
                tr.len()
            )));
        }
        py.detach(|| {
            // File rows to runtime order: runtime joint `i` of frame `f` is row `f J + raw[i]`.
            let poses: Vec<Transform> = (0..tr.len())
                .map(|n| {
                    let k = n - n % j + raw[n % j];
                    Transform {
                        translation: Vec3::from_array(tr[k]),
                        rotation: Quat::from_array(ro[k]),
                        scale: Vec3::from_array(sc[k]),
                    }
                })
                .collect();
            let mut p = vec![Vec3::ZERO; op.len()];
            let mut n = vec![Vec3::ZERO; on.as_ref().map_or(0, |o| o.len())];
            s.deform_poses(sk, &poses, w, m, &mut p, &mut n)?;
            copy_out(&p, op);
            if let Some(on) = on {
                copy_out(&n, on);
            }
            Ok(())
        })
        .py()
    }
}

/// A loaded file's meshes with what placing them takes (the scene without its clips): the Python
/// `Scene` keeps it so that `Scene.surfaces` is built, on first use, from the file as it was read.
#[pyclass(module = "marey._marey", frozen)]
pub struct MeshesCore {
    scene: Scene,
}

impl MeshesCore {
    /// The scene the meshes were read with (no clips), for the renderer (`plot.rs`).
    pub(crate) fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The meshes of `scene`, when it has drawn ones (moved out; the skeleton and skins copied).
    pub(crate) fn take(scene: &mut Scene) -> Option<MeshesCore> {
        if scene.mesh_instances.is_empty() {
            return None;
        }
        Some(MeshesCore {
            scene: Scene {
                skeleton: scene.skeleton.clone(),
                clips: Vec::new(),
                skins: scene.skins.clone(),
                meshes: std::mem::take(&mut scene.meshes),
                mesh_instances: std::mem::take(&mut scene.mesh_instances),
                scenes: Vec::new(),
                default_scene: 0,
                warnings: Vec::new(),
                source: scene.source.clone(),
                document: scene.document.clone(),
            },
        })
    }
}

/// Every drawn primitive of a loaded file, in node then primitive order; GIL released.
#[pyfunction]
fn surfaces_of(py: Python<'_>, meshes: &MeshesCore) -> PyResult<Vec<SurfaceCore>> {
    let scene = &meshes.scene;
    py.detach(|| {
        let surfaces = scene.surfaces()?;
        Ok(surfaces
            .into_iter()
            .map(|surface| {
                let mesh = &scene.meshes[surface.mesh_index];
                SurfaceCore {
                    primitive: mesh.primitives[surface.primitive].clone(),
                    name: mesh.name.clone(),
                    target_names: mesh.target_names.clone(),
                    surface,
                }
            })
            .collect())
    })
    .map_err(io_err)
}

/// Adds the classes and functions of this file to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<SurfaceCore>()?;
    m.add_class::<MeshesCore>()?;
    m.add_function(wrap_pyfunction!(surfaces_of, m)?)?;
    Ok(())
}
