//! Bindings: animation files, skeletons, clips and skins (`marey_io`, `marey::f64::anim`), behind
//! `marey.load`, `marey.save`, `marey.Scene`, `marey.Skeleton`, `marey.Clip` and `marey.Skin`
//! (`python/marey/_scene.py`).
//!
//! Three opaque classes hold the engine's runtime data: `SkeletonCore`, `ClipCore`, `SkinCore`.
//! Joints cross in the file's order, the one public order (`order.rs`: the engine's runtime
//! order stays inside; every row written or read is permuted per joint, at no cost). Poses cross
//! as flat, C-contiguous float64 rows, frame-major (`row = frame * J + joint`): translations `(N, 3)`, rotations `(N, 4)` `(x, y, z,
//! w)`, scales `(N, 3)`; 4 x 4 matrices as `(N, 16)` rows in numpy's row-major layout
//! (`m[4 * row + col]`, column vectors, translation in the last column). Outputs are preallocated
//! by the Python layer; batch work (sampling, forward kinematics) runs with the GIL released, in
//! parallel over blocks of frames, each frame taken from its input rows to its output rows before
//! the next, so that nothing of the size of the batch is stored between the steps (whole-clip
//! intermediates made FK memory-bound: 6x slower on 01_01.bvh); the engine does the work:
//! `Clip::sample_forward` with one cursor per block (no binary search for increasing times; the
//! same values for any order) and `local_to_model_with`, which reads the numpy rows. File errors keep
//! marey-io's message (file, place, found, expected): I/O problems become `OSError`
//! (`FileNotFoundError`, `PermissionError`), bad content `ValueError`.

use marey::f64::anim::{
    local_to_model_with, Clip, Interpolation, SamplingCursor, Skeleton, Skin, Track, Transform,
};
use marey::f64::{Mat4, Quat, Vec3};
use marey_io::{
    BvhLayout, GltfWriteOptions, PositionChannels, PositionMode, SaveOptions, Scene, SceneRoots,
    Source,
};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray2};
use pyo3::exceptions::{
    PyFileNotFoundError, PyIsADirectoryError, PyNotADirectoryError, PyOSError, PyPermissionError,
    PyValueError,
};
use pyo3::prelude::*;

use crate::convert::{rows, rows_mut, IntoPy};
use crate::order::{file_index, find_err, permutation, runtime_index, sources, to_file_order};

/// Maps a marey-io error to `OSError` (I/O) or `ValueError` (content), keeping its message.
pub(crate) fn io_err(e: marey_io::Error) -> PyErr {
    let msg = e.to_string();
    match &e {
        marey_io::Error::Io { source, .. } => match source.kind() {
            std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(msg),
            std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(msg),
            std::io::ErrorKind::IsADirectory => PyIsADirectoryError::new_err(msg),
            std::io::ErrorKind::NotADirectory => PyNotADirectoryError::new_err(msg),
            _ => PyOSError::new_err(msg),
        },
        _ => PyValueError::new_err(msg),
    }
}

fn slice<'a>(a: &'a PyReadonlyArray1<'_, f64>, what: &str) -> PyResult<&'a [f64]> {
    a.as_slice()
        .map_err(|_| PyValueError::new_err(format!("`{what}` must be a C-contiguous 1-D array")))
}

fn rows_of(what: &str, found: usize, expected: usize) -> PyResult<()> {
    if found == expected {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "Expected `{what}` to have {expected} rows, got {found}."
        )))
    }
}

/// Row-major 16 numbers to a glam matrix.
pub(crate) fn mat_from_rows(m: &[f64; 16]) -> Mat4 {
    Mat4::from_cols_array(m).transpose()
}

/// A glam matrix to row-major 16 numbers.
#[inline(always)]
fn mat_to_rows(m: &Mat4) -> [f64; 16] {
    m.transpose().to_cols_array()
}

/// Flat `(x, y, z)` values of vectors.
fn flat3(v: impl ExactSizeIterator<Item = Vec3>) -> Vec<f64> {
    let mut out = Vec::with_capacity(3 * v.len());
    for x in v {
        out.extend_from_slice(&x.to_array());
    }
    out
}

/// Flat `(x, y, z, w)` values of quaternions.
fn flat4(v: impl ExactSizeIterator<Item = Quat>) -> Vec<f64> {
    let mut out = Vec::with_capacity(4 * v.len());
    for x in v {
        out.extend_from_slice(&x.to_array());
    }
    out
}

/// Flat row-major matrices.
fn flat16(v: impl ExactSizeIterator<Item = Mat4>) -> Vec<f64> {
    let mut out = Vec::with_capacity(16 * v.len());
    for m in v {
        out.extend_from_slice(&mat_to_rows(&m));
    }
    out
}

/// Writes runtime-ordered poses of whole frames of `j` joints into the three output row sets,
/// in file order (`src`: [`sources`], `None` for the identity).
fn write_pose(
    poses: &[Transform],
    j: usize,
    src: Option<&[usize]>,
    t: &mut [[f64; 3]],
    r: &mut [[f64; 4]],
    s: &mut [[f64; 3]],
) {
    let write = |p: &Transform, t: &mut [f64; 3], r: &mut [f64; 4], s: &mut [f64; 3]| {
        *t = p.translation.to_array();
        *r = p.rotation.to_array();
        *s = p.scale.to_array();
    };
    let j = j.max(1);
    for (((poses, t), r), s) in poses
        .chunks(j)
        .zip(t.chunks_mut(j))
        .zip(r.chunks_mut(j))
        .zip(s.chunks_mut(j))
    {
        let rows = t.iter_mut().zip(r).zip(s).enumerate();
        match src {
            Some(src) => rows.for_each(|(k, ((t, r), s))| write(&poses[src[k]], t, r, s)),
            None => rows.for_each(|(k, ((t, r), s))| write(&poses[k], t, r, s)),
        }
    }
}

/// Matrices to row-major rows in file order (`out[k] = mat_to_rows(&models[src[k]])`, `src`
/// `None` for the identity; rows written in order). With AVX where the CPU has it: four 4-wide
/// rows per matrix from half-column loads and four interleaves, instead of sixteen single-number
/// copies, and, with `stream`, stored past the caches (non-temporal) when `out` is 32-byte
/// aligned: a batch's matrices (13 MB for 01_01.bvh) are more than the caches hold, and ordinary
/// stores first read every line they write from memory. Moves only: the same
/// numbers either way. Streamed stores are weakly ordered: the caller ends with [`fence`].
#[inline(always)]
fn matrices_to_rows(models: &[Mat4], src: Option<&[usize]>, out: &mut [[f64; 16]], stream: bool) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX, checked just above.
        return unsafe {
            match src {
                Some(src) => matrices_to_rows_avx(|k| &models[src[k]], out, stream),
                None => matrices_to_rows_avx(|k| &models[k], out, stream),
            }
        };
    }
    let _ = stream;
    for (k, o) in out.iter_mut().enumerate() {
        *o = mat_to_rows(&models[src.map_or(k, |s| s[k])]);
    }
}

/// Makes the streamed stores of [`matrices_to_rows`] visible before the call returns to Python.
fn fence() {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE is part of x86-64.
    unsafe {
        std::arch::x86_64::_mm_sfence()
    };
}

/// [`matrices_to_rows`] in AVX.
///
/// # Safety
/// The CPU must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn matrices_to_rows_avx<'a>(
    model: impl Fn(usize) -> &'a Mat4,
    out: &mut [[f64; 16]],
    stream: bool,
) {
    use std::arch::x86_64::{
        __m256d, _mm256_loadu2_m128d, _mm256_storeu_pd, _mm256_stream_pd, _mm256_unpackhi_pd,
        _mm256_unpacklo_pd,
    };
    // Every row starts 32 bytes after the one before, so one check covers them all (the Python
    // layer allocates its outputs 32-byte aligned; a caller's `out=` may not be). No 16-byte
    // variant: std's `_mm_stream_pd` is the legacy SSE encoding, slow amid AVX code on Intel.
    let stream = stream && (out.as_ptr() as usize).is_multiple_of(32);
    // SAFETY: `p` is valid for 4 numbers, and 32-byte aligned when streaming (checked above).
    let store = |p: *mut f64, v: __m256d| unsafe {
        if stream {
            _mm256_stream_pd(p, v)
        } else {
            _mm256_storeu_pd(p, v)
        }
    };
    for (row, o) in out.iter_mut().enumerate() {
        // Column c is c[4 c..4 c + 4]; row r of the result is o[4 r..4 r + 4].
        let m = model(row);
        let c: &[f64; 16] = m.as_ref();
        let (c, o) = (c.as_ptr(), o.as_mut_ptr());
        // SAFETY: every offset read is below 16 of `c`'s 16 numbers, and every 4-number store
        // starts at most at 12 of `o`'s 16; unaligned loads and stores.
        unsafe {
            // (c0[k], c0[k+1] | c2[k], c2[k+1]) and the same of columns 1 and 3, for k = 0, 2:
            // interleaving them gives rows k and k + 1.
            for k in [0, 2] {
                let a = _mm256_loadu2_m128d(c.add(8 + k), c.add(k));
                let b = _mm256_loadu2_m128d(c.add(12 + k), c.add(4 + k));
                store(o.add(4 * k), _mm256_unpacklo_pd(a, b));
                store(o.add(4 * k + 4), _mm256_unpackhi_pd(a, b));
            }
        }
    }
}

/// Writes one frame's model matrices (row-major) and/or their translation columns, in file
/// order (`src`: [`sources`], `None` for the identity).
#[inline(always)]
fn write_models(
    models: &[Mat4],
    src: Option<&[usize]>,
    matrices: Option<&mut [[f64; 16]]>,
    positions: Option<&mut [[f64; 3]]>,
    stream: bool,
) {
    if let Some(out) = matrices {
        matrices_to_rows(models, src, out, stream);
    }
    if let Some(out) = positions {
        match src {
            Some(src) => {
                for (o, &i) in out.iter_mut().zip(src) {
                    *o = models[i].w_axis.truncate().to_array();
                }
            }
            None => {
                for (o, m) in out.iter_mut().zip(models) {
                    *o = m.w_axis.truncate().to_array();
                }
            }
        }
    }
}

/// About this many joint-frames per block of [`by_frames`] (the unit of parallel work).
const BLOCK: usize = 2048;

/// Runs `frame(state, f, models)` for each of `frames` frames of the joints of `sk`, which fills
/// `models` with frame `f`'s model matrices (runtime order); they are then written at once,
/// while in cache, to the frame's rows of `matrices` and/or `positions`, in file order. Frames go in blocks of about [`BLOCK`]
/// joint-frames, in parallel over blocks, each block in order with its own `init()` state (a
/// sampling cursor, say). Doing a frame from its input to its output rows before the next,
/// rather than a block's poses, then its matrices, then its rows, overlaps the memory traffic
/// with the arithmetic.
fn by_frames<S, I, F>(
    frames: usize,
    sk: &Skeleton,
    matrices: Option<&mut [[f64; 16]]>,
    positions: Option<&mut [[f64; 3]]>,
    init: I,
    frame: F,
) -> marey::Result<()>
where
    I: Fn() -> S + Sync,
    F: Fn(&mut S, usize, &mut [Mat4]) -> marey::Result<()> + Sync,
{
    use rayon::prelude::*;
    let (joints, src) = (sk.num_joints(), sources(sk));
    let src = src.as_deref();
    if frames == 0 || joints == 0 {
        return Ok(());
    }
    let per = (BLOCK / joints).max(1);
    let rows = per * joints;
    // Matrices bigger than this go past the caches (see `matrices_to_rows`).
    let stream = frames * joints * std::mem::size_of::<[f64; 16]>() >= 4 << 20;
    let n = frames.div_ceil(per);
    let mut om: Vec<Option<&mut [[f64; 16]]>> = match matrices {
        Some(o) => o.chunks_mut(rows).map(Some).collect(),
        None => (0..n).map(|_| None).collect(),
    };
    let mut op: Vec<Option<&mut [[f64; 3]]>> = match positions {
        Some(o) => o.chunks_mut(rows).map(Some).collect(),
        None => (0..n).map(|_| None).collect(),
    };
    om.resize_with(n, || None);
    op.resize_with(n, || None);
    om.into_par_iter().zip(op).enumerate().try_for_each_init(
        || vec![Mat4::IDENTITY; joints],
        |models: &mut Vec<Mat4>, (b, (mut m, mut p))| {
            let range = b * per..((b + 1) * per).min(frames);
            // The conversions in and out are compiled into the engine's AVX2 build too.
            let done = marey::simd::dispatch(
                #[inline(always)]
                || {
                    let mut state = init();
                    for (k, f) in range.enumerate() {
                        frame(&mut state, f, models)?;
                        let rows = k * joints..(k + 1) * joints;
                        write_models(
                            models,
                            src,
                            m.as_deref_mut().map(|m| &mut m[rows.clone()]),
                            p.as_deref_mut().map(|p| &mut p[rows]),
                            stream,
                        );
                    }
                    Ok(())
                },
            );
            if stream {
                fence();
            }
            done
        },
    )
}

/// The root of frame `f`: the one root, or the frame's own.
fn root_of(roots: &[Mat4], f: usize) -> Mat4 {
    roots[if roots.len() == 1 { 0 } else { f }]
}

/// The first non-finite time as the engine's error (blocks would report indices within a block).
fn check_times(times: &[f64]) -> marey::Result<()> {
    match times.iter().position(|t| !t.is_finite()) {
        None => Ok(()),
        Some(index) => Err(marey::Error::NonFinite {
            what: "times",
            index,
            value: times[index],
        }),
    }
}

/// Samples one block of frames (`out`: `times.len() * J` poses) with the engine's forward
/// sampler: each track's key search starts from the key of the previous frame, which for the
/// usual increasing times avoids the binary search of [`Clip::sample_many`] (same values either
/// way: `sample_forward` searches again when a time goes back). Blocks run in parallel.
fn sample_block(
    clip: &Clip,
    times: &[f64],
    rest: &[Transform],
    out: &mut [Transform],
) -> marey::Result<()> {
    let j = rest.len();
    if j == 0 {
        return Ok(());
    }
    let mut cursor = SamplingCursor::new(clip);
    for (&t, pose) in times.iter().zip(out.chunks_mut(j)) {
        clip.sample_forward(t, &mut cursor, rest, pose)?;
    }
    Ok(())
}

fn interpolation_name(i: Interpolation) -> &'static str {
    match i {
        Interpolation::Step => "STEP",
        Interpolation::Linear => "LINEAR",
        Interpolation::CubicSpline => "CUBICSPLINE",
    }
}

/// The engine's skeleton (runtime order inside, file order outside), with what joint names
/// need: which joints are skin joints, and the file it came from (for messages).
#[pyclass(module = "marey._marey", frozen)]
pub struct SkeletonCore {
    pub(crate) inner: Skeleton,
    /// `skin_joints[j]`: runtime joint `j` is a joint of one of the file's skins.
    skin_joints: Vec<bool>,
    /// The file read, if any.
    file: Option<String>,
    /// The glTF document it was read from: what `save_file` writes back with new animations,
    /// keeping the file's meshes, materials and extras.
    document: Option<std::sync::Arc<marey_io::GltfDocument>>,
}

impl SkeletonCore {
    /// Wraps an engine skeleton built in code: no skins, no file (for the other binding files).
    pub(crate) fn new(inner: Skeleton) -> SkeletonCore {
        let skin_joints = vec![false; inner.num_joints()];
        SkeletonCore {
            inner,
            skin_joints,
            file: None,
            document: None,
        }
    }

    /// The engine skeleton.
    pub(crate) fn core(&self) -> &Skeleton {
        &self.inner
    }

    /// The glTF document it was read from, if any.
    pub(crate) fn document(&self) -> Option<&std::sync::Arc<marey_io::GltfDocument>> {
        self.document.as_ref()
    }
}

/// Checks the shapes of a batch FK call and returns the number of frames.
fn fk_frames(
    joints: usize,
    rows_local: usize,
    roots: usize,
    matrices: Option<usize>,
    positions: Option<usize>,
) -> PyResult<usize> {
    if joints == 0 {
        return Ok(0);
    }
    if !rows_local.is_multiple_of(joints) {
        return Err(PyValueError::new_err(format!(
            "Expected a multiple of {joints} (frames x joints) pose rows, got {rows_local}."
        )));
    }
    let frames = rows_local / joints;
    if roots != 1 && roots != frames {
        return Err(PyValueError::new_err(format!(
            "Expected `root` to hold 1 or {frames} matrices, got {roots}."
        )));
    }
    if let Some(n) = matrices {
        rows_of("out_matrices", n, rows_local)?;
    }
    if let Some(n) = positions {
        rows_of("out_positions", n, rows_local)?;
    }
    Ok(frames)
}

#[pymethods]
impl SkeletonCore {
    /// The number of joints.
    #[getter]
    fn num_joints(&self) -> usize {
        self.inner.num_joints()
    }

    /// Joint names, file order.
    #[getter]
    fn names(&self) -> Vec<String> {
        to_file_order(&self.inner, self.inner.names())
    }

    /// Parent of every joint (file indices), -1 for roots.
    #[getter]
    fn parents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let sk = &self.inner;
        let parents: Vec<i64> = (0..sk.num_joints())
            .map(|j| sk.parent(j).map_or(-1, |p| file_index(sk, p)))
            .collect();
        PyArray1::from_vec(py, to_file_order(sk, &parents))
    }

    /// Rest pose as flat arrays, file order: translations (3J), rotations (4J, xyzw), scales
    /// (3J).
    #[allow(clippy::type_complexity)]
    fn rest_pose<'py>(
        &self,
        py: Python<'py>,
    ) -> (
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    ) {
        let rest = to_file_order(&self.inner, self.inner.rest_pose());
        (
            PyArray1::from_vec(py, flat3(rest.iter().map(|p| p.translation))),
            PyArray1::from_vec(py, flat4(rest.iter().map(|p| p.rotation))),
            PyArray1::from_vec(py, flat3(rest.iter().map(|p| p.scale))),
        )
    }

    /// The file index of the joint given by name or as `#N`, by marey-io's rule (a name that
    /// several nodes share picks the one skin joint among them). `IndexError` for `#N` out of
    /// range, `KeyError` for a name no node has, `ValueError` for an ambiguous one.
    fn find(&self, name: &str) -> PyResult<usize> {
        marey_io::scene::find_joint(&self.inner, &self.skin_joints, name)
            .map(|j| self.inner.raw_index(j))
            .map_err(|e| find_err(self.file.as_deref(), &e))
    }

    /// Model matrices and/or positions of F frames of local poses (rows `f * J + j`, file
    /// order), each frame under `roots[f]` (or `roots[0]`), row-major `(N, 16)` matrices, file
    /// order; GIL released.
    #[pyo3(signature = (translations, rotations, scales, roots, out_matrices=None, out_positions=None))]
    #[allow(clippy::too_many_arguments)]
    fn world(
        &self,
        py: Python<'_>,
        translations: PyReadonlyArray2<'_, f64>,
        rotations: PyReadonlyArray2<'_, f64>,
        scales: PyReadonlyArray2<'_, f64>,
        roots: PyReadonlyArray2<'_, f64>,
        mut out_matrices: Option<PyReadwriteArray2<'_, f64>>,
        mut out_positions: Option<PyReadwriteArray2<'_, f64>>,
    ) -> PyResult<()> {
        let t = rows::<3>(&translations, "translations")?;
        let r = rows::<4>(&rotations, "rotations")?;
        let s = rows::<3>(&scales, "scales")?;
        let roots = rows::<16>(&roots, "root")?;
        rows_of("rotations", r.len(), t.len())?;
        rows_of("scales", s.len(), t.len())?;
        let om = match out_matrices.as_mut() {
            Some(a) => Some(rows_mut::<16>(a, "out_matrices")?),
            None => None,
        };
        let op = match out_positions.as_mut() {
            Some(a) => Some(rows_mut::<3>(a, "out_positions")?),
            None => None,
        };
        let frames = fk_frames(
            self.inner.num_joints(),
            t.len(),
            roots.len(),
            om.as_ref().map(|o| o.len()),
            op.as_ref().map(|o| o.len()),
        )?;
        let sk = &self.inner;
        let (j, raw) = (sk.num_joints(), permutation(sk));
        py.detach(|| {
            let roots: Vec<Mat4> = roots.iter().map(mat_from_rows).collect();
            by_frames(
                frames,
                sk,
                om,
                op,
                || (),
                #[inline(always)]
                |_, f, models| {
                    // Straight from the numpy rows: runtime joint `i` from file row `raw[i]`
                    // (one build for each case, the identity without the lookup).
                    let (t, r, s) = (&t[f * j..][..j], &r[f * j..][..j], &s[f * j..][..j]);
                    let at = |k: usize| Transform {
                        translation: Vec3::from_array(t[k]),
                        rotation: Quat::from_array(r[k]),
                        scale: Vec3::from_array(s[k]),
                    };
                    let root = root_of(&roots, f);
                    match raw {
                        Some(raw) => local_to_model_with(sk, |i| at(raw[i]), root, models),
                        None => local_to_model_with(sk, at, root, models),
                    }
                },
            )
        })
        .py()
    }
}

/// A runtime clip for one skeleton.
#[pyclass(module = "marey._marey", frozen)]
pub struct ClipCore {
    pub(crate) inner: Clip,
}

impl ClipCore {
    /// Wraps an engine clip (for the other binding files).
    pub(crate) fn new(inner: Clip) -> ClipCore {
        ClipCore { inner }
    }

    /// The engine clip.
    pub(crate) fn core(&self) -> &Clip {
        &self.inner
    }
}

pub(crate) fn check_clip(clip: &Clip, skeleton: &Skeleton) -> PyResult<()> {
    if clip.num_joints() == skeleton.num_joints() {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "the clip {:?} was made for a skeleton of {} joints, this one has {}",
            clip.name(),
            clip.num_joints(),
            skeleton.num_joints()
        )))
    }
}

/// A track as (interpolation, times, flat values).
fn track_parts<'py, T: Copy>(
    py: Python<'py>,
    tr: &Track<T>,
    flat: impl Fn(&[T]) -> Vec<f64>,
) -> (
    &'static str,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
) {
    (
        interpolation_name(tr.interpolation()),
        PyArray1::from_vec(py, tr.times().to_vec()),
        PyArray1::from_vec(py, flat(tr.values())),
    )
}

/// The parts of one track of [`ClipCore::track`].
type TrackParts<'py> = (
    &'static str,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

#[pymethods]
impl ClipCore {
    /// The clip's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Last key time of all tracks, seconds.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// First key time of all tracks, seconds.
    #[getter]
    fn start(&self) -> f64 {
        self.inner.start()
    }

    /// Joints of the skeleton the clip was made for.
    #[getter]
    fn num_joints(&self) -> usize {
        self.inner.num_joints()
    }

    /// Number of morph-weight tracks.
    #[getter]
    fn num_morph_tracks(&self) -> usize {
        self.inner.morph_tracks().len()
    }

    /// The joints of `skeleton` (file indices, ascending) with a track on `channel`
    /// ("translation", "rotation", "scale").
    fn animated(&self, skeleton: &SkeletonCore, channel: &str) -> PyResult<Vec<usize>> {
        let (c, sk) = (&self.inner, &skeleton.inner);
        check_clip(c, sk)?;
        if !["translation", "rotation", "scale"].contains(&channel) {
            return Err(channel_err(channel));
        }
        let has = |j| match channel {
            "translation" => c.translation(j).is_some(),
            "rotation" => c.rotation(j).is_some(),
            _ => c.scale(j).is_some(),
        };
        let mut joints: Vec<usize> = (0..c.num_joints())
            .filter(|&j| has(j))
            .map(|j| sk.raw_index(j))
            .collect();
        joints.sort_unstable();
        Ok(joints)
    }

    /// The track of joint `joint` (file index) of `skeleton` on `channel`: (interpolation,
    /// times (K,), values flat: 3 or 4 per value, 3 values per key for CUBICSPLINE), or None.
    fn track<'py>(
        &self,
        py: Python<'py>,
        skeleton: &SkeletonCore,
        joint: usize,
        channel: &str,
    ) -> PyResult<Option<TrackParts<'py>>> {
        let c = &self.inner;
        check_clip(c, &skeleton.inner)?;
        let joint = runtime_index(&skeleton.inner, joint, "joint")?;
        let v3 = |v: &[Vec3]| flat3(v.iter().copied());
        let v4 = |v: &[Quat]| flat4(v.iter().copied());
        Ok(match channel {
            "translation" => c.translation(joint).map(|t| track_parts(py, t, v3)),
            "rotation" => c.rotation(joint).map(|t| track_parts(py, t, v4)),
            "scale" => c.scale(joint).map(|t| track_parts(py, t, v3)),
            _ => return Err(channel_err(channel)),
        })
    }

    /// Local poses at `times` (F,) into rows `f * J + j` (file order) of the outputs; GIL
    /// released.
    fn sample(
        &self,
        py: Python<'_>,
        skeleton: &SkeletonCore,
        times: PyReadonlyArray1<'_, f64>,
        mut out_translations: PyReadwriteArray2<'_, f64>,
        mut out_rotations: PyReadwriteArray2<'_, f64>,
        mut out_scales: PyReadwriteArray2<'_, f64>,
    ) -> PyResult<()> {
        let sk = &skeleton.inner;
        check_clip(&self.inner, sk)?;
        let ts = slice(&times, "times")?;
        let n = ts.len() * sk.num_joints();
        let ot = rows_mut::<3>(&mut out_translations, "out_translations")?;
        let or = rows_mut::<4>(&mut out_rotations, "out_rotations")?;
        let os = rows_mut::<3>(&mut out_scales, "out_scales")?;
        rows_of("out_translations", ot.len(), n)?;
        rows_of("out_rotations", or.len(), n)?;
        rows_of("out_scales", os.len(), n)?;
        let clip = &self.inner;
        let j = sk.num_joints().max(1);
        let src = sources(sk);
        let src = src.as_deref();
        py.detach(|| {
            use rayon::prelude::*;
            check_times(ts)?;
            let per = (BLOCK / j).max(1);
            ts.par_chunks(per)
                .zip(ot.par_chunks_mut(per * j))
                .zip(or.par_chunks_mut(per * j))
                .zip(os.par_chunks_mut(per * j))
                .try_for_each_init(Vec::new, |poses, (((ts, ot), or), os)| {
                    poses.resize(ts.len() * sk.num_joints(), Transform::IDENTITY);
                    sample_block(clip, ts, sk.rest_pose(), poses)?;
                    write_pose(poses, sk.num_joints(), src, ot, or, os);
                    Ok(())
                })
        })
        .py()
    }

    /// Model matrices and/or positions at `times` (F,), file order: sampling then forward
    /// kinematics, each frame under `roots[f]` (or `roots[0]`); GIL released.
    #[pyo3(signature = (skeleton, times, roots, out_matrices=None, out_positions=None))]
    fn world(
        &self,
        py: Python<'_>,
        skeleton: &SkeletonCore,
        times: PyReadonlyArray1<'_, f64>,
        roots: PyReadonlyArray2<'_, f64>,
        mut out_matrices: Option<PyReadwriteArray2<'_, f64>>,
        mut out_positions: Option<PyReadwriteArray2<'_, f64>>,
    ) -> PyResult<()> {
        let sk = &skeleton.inner;
        check_clip(&self.inner, sk)?;
        let ts = slice(&times, "times")?;
        let roots = rows::<16>(&roots, "root")?;
        let n = ts.len() * sk.num_joints();
        let om = match out_matrices.as_mut() {
            Some(a) => Some(rows_mut::<16>(a, "out_matrices")?),
            None => None,
        };
        let op = match out_positions.as_mut() {
            Some(a) => Some(rows_mut::<3>(a, "out_positions")?),
            None => None,
        };
        if n > 0 {
            fk_frames(
                sk.num_joints(),
                n,
                roots.len(),
                om.as_ref().map(|o| o.len()),
                op.as_ref().map(|o| o.len()),
            )?;
        }
        let clip = &self.inner;
        let j = sk.num_joints();
        py.detach(|| {
            check_times(ts)?;
            let roots: Vec<Mat4> = roots.iter().map(mat_from_rows).collect();
            by_frames(
                ts.len(),
                sk,
                om,
                op,
                || (SamplingCursor::new(clip), vec![Transform::IDENTITY; j]),
                #[inline(always)]
                |(cursor, pose), f, models| {
                    // The forward sampler: see `sample_block`.
                    clip.sample_forward(ts[f], cursor, sk.rest_pose(), pose)?;
                    local_to_model_with(sk, |i| pose[i], root_of(&roots, f), models)
                },
            )
        })
        .py()
    }
}

fn channel_err(channel: &str) -> PyErr {
    PyValueError::new_err(format!(
        "`channel` must be 'translation', 'rotation' or 'scale', got {channel:?}"
    ))
}

/// A skin: joints and inverse bind matrices.
#[pyclass(module = "marey._marey", frozen)]
pub struct SkinCore {
    inner: Skin,
    /// The file index of each skin joint.
    file_joints: Vec<i64>,
}

impl SkinCore {
    /// The engine skin (for the other binding files).
    pub(crate) fn core(&self) -> &Skin {
        &self.inner
    }

    /// Wraps an engine skin over `skeleton`.
    fn new(inner: Skin, skeleton: &Skeleton) -> SkinCore {
        let file_joints = inner
            .joints()
            .iter()
            .map(|&j| file_index(skeleton, j))
            .collect();
        SkinCore { inner, file_joints }
    }
}

#[pymethods]
impl SkinCore {
    /// The skin's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// File index of each skin joint.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.file_joints.clone())
    }

    /// Inverse bind matrices, flat row-major (16 K).
    fn inverse_bind_matrices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(
            py,
            flat16(self.inner.inverse_bind_matrices().iter().copied()),
        )
    }

    /// Bind pose (inverses of the inverse bind matrices), flat row-major (16 K).
    fn bind_pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, flat16(self.inner.bind_pose().into_iter()))
    }

    /// Skinning matrices of F frames: `models` (F J, 16) row-major model matrices of all joints
    /// of `skeleton` (file order), `out` (F K, 16); GIL released.
    fn skinning_matrices(
        &self,
        py: Python<'_>,
        skeleton: &SkeletonCore,
        models: PyReadonlyArray2<'_, f64>,
        mut out: PyReadwriteArray2<'_, f64>,
    ) -> PyResult<()> {
        let m = rows::<16>(&models, "world")?;
        let o = rows_mut::<16>(&mut out, "out")?;
        let k = self.inner.joints().len();
        let (joints, raw) = (skeleton.inner.num_joints(), skeleton.inner.raw_order());
        if let Some(&j) = self.inner.joints().iter().find(|&&j| j >= joints) {
            return Err(PyValueError::new_err(format!(
                "the skin {:?} uses joint {j}, the skeleton has {joints} joints",
                self.inner.name()
            )));
        }
        if joints == 0 || !m.len().is_multiple_of(joints) {
            return Err(PyValueError::new_err(format!(
                "Expected `world` to hold frames x {joints} matrices, got {}.",
                m.len()
            )));
        }
        let frames = m.len() / joints;
        rows_of("out", o.len(), frames * k)?;
        let skin = &self.inner;
        py.detach(|| {
            let mut models = vec![Mat4::IDENTITY; joints];
            let mut sk = vec![Mat4::IDENTITY; k];
            for (mf, of) in m.chunks(joints).zip(o.chunks_mut(k.max(1))) {
                for (d, &r) in models.iter_mut().zip(raw) {
                    *d = mat_from_rows(&mf[r]);
                }
                skin.skinning_matrices(&models, &mut sk)?;
                for (d, s) in of.iter_mut().zip(&sk) {
                    *d = mat_to_rows(s);
                }
            }
            Ok(())
        })
        .py()
    }
}

/// What `load` returns: skeleton, clips, skins, warnings, source ("gltf"/"bvh"), BVH frame
/// time, mesh names.
type Loaded = (
    SkeletonCore,
    Vec<ClipCore>,
    Vec<SkinCore>,
    Vec<String>,
    &'static str,
    Option<f64>,
    Vec<String>,
    Option<crate::skin::MeshesCore>,
);

/// Reads a .bvh, .gltf or .glb file; `position_mode` ("replace" or "add") says how BVH
/// position channels combine with OFFSETs. GIL released while reading.
#[pyfunction]
#[pyo3(signature = (path, position_mode = "replace"))]
fn load_file(py: Python<'_>, path: std::path::PathBuf, position_mode: &str) -> PyResult<Loaded> {
    let mode = match position_mode {
        "replace" => PositionMode::Replace,
        "add" => PositionMode::Add,
        _ => {
            return Err(PyValueError::new_err(format!(
                "`position_mode` must be 'replace' or 'add', got {position_mode:?}"
            )))
        }
    };
    let is_bvh = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("bvh"));
    let mut scene = py
        .detach(|| {
            if is_bvh {
                marey_io::load_bvh(&path, mode)
            } else {
                marey_io::load(&path)
            }
        })
        .map_err(io_err)?;
    let names = scene.meshes.iter().map(|m| m.name.clone()).collect();
    let meshes = crate::skin::MeshesCore::take(&mut scene);
    let Scene {
        skeleton,
        clips,
        skins,
        warnings,
        source,
        document,
        ..
    } = scene;
    let (kind, frame_time) = match source {
        Source::Gltf => ("gltf", None),
        Source::Bvh { frame_time } => ("bvh", Some(frame_time)),
    };
    let skin_joints = marey_io::scene::skin_joint_mask(&skeleton, &skins);
    let skins = skins
        .into_iter()
        .map(|inner| SkinCore::new(inner, &skeleton))
        .collect();
    Ok((
        SkeletonCore {
            inner: skeleton,
            skin_joints,
            file: Some(path.display().to_string()),
            document,
        },
        clips.into_iter().map(|inner| ClipCore { inner }).collect(),
        skins,
        warnings,
        kind,
        frame_time,
        names,
        meshes,
    ))
}

/// Writes a skeleton with clips and skins to `path` (.bvh, .gltf or .glb by extension) with
/// marey-io's `save`; returns its warnings. `clip` picks the clip written to BVH; `frame_time`
/// resamples; `source_frame_time` is the BVH frame time of the source (the default sampling
/// rate for BVH output); `rotation_order` and `positions` ("animated", "roots", "all") lay out
/// BVH channels; `embed` puts a .gltf's binary data in a data URI; a skeleton read from glTF
/// brings its document, so that a glTF output keeps the file's meshes, materials and extras,
/// and `overwrite` allows writing over that file. GIL released while writing.
#[pyfunction]
#[pyo3(signature = (path, skeleton, clips, skins, clip = 0, frame_time = None,
    source_frame_time = None, rotation_order = None, positions = "animated", embed = false,
    overwrite = false))]
#[allow(clippy::too_many_arguments)]
fn save_file(
    py: Python<'_>,
    path: std::path::PathBuf,
    skeleton: &SkeletonCore,
    clips: Vec<PyRef<'_, ClipCore>>,
    skins: Vec<PyRef<'_, SkinCore>>,
    clip: usize,
    frame_time: Option<f64>,
    source_frame_time: Option<f64>,
    rotation_order: Option<String>,
    positions: &str,
    embed: bool,
    overwrite: bool,
) -> PyResult<Vec<String>> {
    let positions = match positions {
        "animated" => PositionChannels::Animated,
        "roots" => PositionChannels::Roots,
        "all" => PositionChannels::All,
        _ => {
            return Err(PyValueError::new_err(format!(
                "`positions` must be 'animated', 'roots' or 'all', got {positions:?}"
            )))
        }
    };
    let sk = &skeleton.inner;
    for c in &clips {
        check_clip(&c.inner, sk)?;
    }
    for s in &skins {
        if let Some(&j) = s.inner.joints().iter().find(|&&j| j >= sk.num_joints()) {
            return Err(PyValueError::new_err(format!(
                "the skin {:?} uses joint {j}, the skeleton has {} joints",
                s.inner.name(),
                sk.num_joints()
            )));
        }
    }
    let roots = (0..sk.num_joints())
        .filter(|&j| sk.parent(j).is_none())
        .map(|j| sk.raw_index(j))
        .collect();
    let scene = Scene {
        skeleton: sk.clone(),
        clips: clips.iter().map(|c| c.inner.clone()).collect(),
        skins: skins.iter().map(|s| s.inner.clone()).collect(),
        meshes: Vec::new(),
        mesh_instances: Vec::new(),
        scenes: vec![SceneRoots {
            name: String::new(),
            nodes: roots,
        }],
        default_scene: 0,
        warnings: Vec::new(),
        source: match source_frame_time {
            Some(frame_time) => Source::Bvh { frame_time },
            None => Source::Gltf,
        },
        document: skeleton.document.clone(),
    };
    let options = SaveOptions {
        clip,
        frame_time,
        bvh_layout: BvhLayout {
            rotation_order,
            positions,
        },
        gltf: GltfWriteOptions { embed },
        overwrite_source: overwrite,
    };
    py.detach(|| marey_io::save(&path, &scene, &options))
        .map_err(io_err)
}

/// Adds the classes and functions of this file to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<SkeletonCore>()?;
    m.add_class::<ClipCore>()?;
    m.add_class::<SkinCore>()?;
    m.add_function(wrap_pyfunction!(load_file, m)?)?;
    m.add_function(wrap_pyfunction!(save_file, m)?)?;
    Ok(())
}
