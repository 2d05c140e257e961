//! What a frame shows and how it is drawn: [`Show`], [`Options`] and the [`Renderer`], which
//! prepares a scene and a clip once (surfaces, bounds, camera, grid, trails) and then draws any
//! of its times.

use marey::f64::anim::{local_to_model, Clip};
use marey::f64::deform::Method;
use marey::f64::{Mat4, Vec3};
use marey_io::{Scene, Surface};
use rayon::prelude::*;

use crate::camera::{Bounds, Camera, CameraSpec, Projector};
use crate::image::Image;
use crate::raster::{flat, pack, Lut, Target, Vertex, SS};
use crate::Error;

/// The mesh's colour before shading.
pub const MESH_COLOR: [u8; 3] = [205, 185, 160];
/// The joints' colour (or [`JOINT_COLOR_ALT`] on a background too close to it).
pub const JOINT_COLOR: [u8; 3] = [220, 40, 40];
/// The joints' colour on a background close to [`JOINT_COLOR`].
pub const JOINT_COLOR_ALT: [u8; 3] = [30, 90, 230];
/// The bones' colour before shading.
pub const BONE_COLOR: [u8; 3] = [60, 64, 80];
/// The trails' colours, one per trail joint in turn.
pub const TRAIL_COLORS: [[u8; 3]; 4] =
    [[20, 110, 220], [20, 150, 70], [210, 120, 0], [150, 50, 180]];
/// The default background.
pub const BACKGROUND: [u8; 3] = [240, 240, 236];
/// The light's part that reaches every surface, whatever its orientation.
pub const AMBIENT: f64 = 0.3;
/// How far (in every channel's largest difference) a drawn mesh colour keeps from the background.
const MIN_CONTRAST: i32 = 24;
/// Samples of the clip per second for the bounds and the trails.
const SAMPLE_RATE: f64 = 30.0;
/// At most this many clip samples for the bounds.
const MAX_BOUND_SAMPLES: usize = 120;
/// At most this many samples per trail.
const MAX_TRAIL_SAMPLES: usize = 900;

/// What a frame draws (the command line's `--show mesh,skeleton,joints,grid,trails=J1,J2`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Show {
    /// The meshes, skinned and shaded.
    pub mesh: bool,
    /// The bones, as shaded sticks from each joint to its parent.
    pub skeleton: bool,
    /// The joints, as filled discs on top of everything.
    pub joints: bool,
    /// A ground grid on the lowest height the scene reaches over the clip.
    pub grid: bool,
    /// Runtime joints whose path over the whole clip is drawn.
    pub trails: Vec<usize>,
}

impl Show {
    /// The default: mesh and grid when the file has a mesh, else skeleton, joints and grid.
    #[must_use]
    pub fn default_for(scene: &Scene) -> Show {
        let has_mesh = !scene.mesh_instances.is_empty();
        Show {
            mesh: has_mesh,
            skeleton: !has_mesh,
            joints: !has_mesh,
            grid: true,
            trails: Vec::new(),
        }
    }

    /// Reads a comma-separated list of `mesh`, `skeleton`, `joints`, `grid` and
    /// `trails=J1,J2,...` (the joints after `trails=` run until the next keyword; a joint is a
    /// name or `#N`, a node index of the file).
    ///
    /// # Errors
    /// An unknown item or joint, nothing listed, or `mesh` for a scene without meshes.
    pub fn parse(scene: &Scene, s: &str) -> Result<Show, Error> {
        let mut show = Show::default();
        let mut in_trails = false;
        let mut any = false;
        for item in s.split(',').map(str::trim) {
            match item {
                "mesh" => show.mesh = true,
                "skeleton" => show.skeleton = true,
                "joints" => show.joints = true,
                "grid" => show.grid = true,
                _ => {
                    let joint = if let Some(j) = item.strip_prefix("trails=") {
                        in_trails = true;
                        j
                    } else if in_trails {
                        item
                    } else {
                        return Err(Error::new(format!(
                            "--show {s}: unknown item {item:?}: expected mesh, skeleton, joints, \
                             grid or trails=J1,J2,..."
                        )));
                    };
                    // marey-io's look-up: `#N`, or a name (a shared one is the skin joint
                    // among its nodes, else refused with its candidates).
                    let j = scene
                        .find_joint(joint)
                        .map_err(|e| Error::new(format!("--show {s}: a trail: {e}")))?;
                    if !show.trails.contains(&j) {
                        show.trails.push(j);
                    }
                    any = true;
                    continue;
                }
            }
            in_trails = false;
            any = true;
        }
        if !any {
            return Err(Error::new(format!(
                "--show {s:?}: nothing to draw: list mesh, skeleton, joints, grid or trails=J"
            )));
        }
        if show.mesh && scene.mesh_instances.is_empty() {
            return Err(Error::new(format!(
                "--show {s}: the file has no mesh: show skeleton, joints, grid or trails=J instead"
            )));
        }
        Ok(show)
    }
}

/// How to render: image size, background, what to draw, skinning and camera.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// The background colour.
    pub background: [u8; 3],
    /// What is drawn.
    pub show: Show,
    /// How skinned meshes are deformed.
    pub skin: Method,
    /// The camera.
    pub camera: CameraSpec,
}

impl Options {
    /// 640 x 480, [`BACKGROUND`], [`Show::default_for`] the scene, linear blend skinning, the
    /// front camera.
    #[must_use]
    pub fn default_for(scene: &Scene) -> Options {
        Options {
            width: 640,
            height: 480,
            background: BACKGROUND,
            show: Show::default_for(scene),
            skin: Method::Linear,
            camera: CameraSpec::Front,
        }
    }
}

/// The table of a base colour shaded from `AMBIENT` (index 0) to full light (255), each entry
/// kept at least `MIN_CONTRAST` away from the background.
fn shaded_lut(base: [u8; 3], background: [u8; 3], light: impl Fn(f64) -> f64) -> Lut {
    let mut lut = [0; 256];
    let bg = background.map(i32::from);
    let bright = bg.iter().sum::<i32>() > 3 * 127;
    for (k, e) in lut.iter_mut().enumerate() {
        let i = light(k as f64 / 255.0);
        let mut c = base.map(|v| (f64::from(v) * i).round().clamp(0.0, 255.0) as i32);
        if (0..3).all(|ch| (c[ch] - bg[ch]).abs() < MIN_CONTRAST) {
            let step = if bright { -MIN_CONTRAST } else { MIN_CONTRAST };
            c = bg.map(|v| (v + step).clamp(0, 255));
        }
        *e = pack(c.map(|v| v as u8));
    }
    lut
}

/// `color`, or `alt` when every channel of `color` is within 64 of the background.
fn contrasting(color: [u8; 3], alt: [u8; 3], background: [u8; 3]) -> [u8; 3] {
    let near = (0..3).all(|ch| (i32::from(color[ch]) - i32::from(background[ch])).abs() < 64);
    if near {
        alt
    } else {
        color
    }
}

/// The colour the joints are drawn in on `background`: [`JOINT_COLOR`], or [`JOINT_COLOR_ALT`]
/// when the background is close to it.
#[must_use]
pub fn joint_color(background: [u8; 3]) -> [u8; 3] {
    contrasting(JOINT_COLOR, JOINT_COLOR_ALT, background)
}

/// The joints drawn as the skeleton: every skin's joints when the file has skins (so that mesh
/// and armature nodes are left out), else every joint. Runtime indices, ascending.
#[must_use]
pub fn drawn_joints(scene: &Scene) -> Vec<usize> {
    let n = scene.skeleton.num_joints();
    if scene.skins.is_empty() {
        return (0..n).collect();
    }
    let mut keep = vec![false; n];
    for s in &scene.skins {
        for &j in s.joints() {
            if j < n {
                keep[j] = true;
            }
        }
    }
    (0..n).filter(|&j| keep[j]).collect()
}

/// `count` times from `from` to `to` inclusive, evenly spaced (one time when they are equal).
fn spaced(from: f64, to: f64, count: usize) -> Vec<f64> {
    if count <= 1 || to <= from {
        return vec![from];
    }
    (0..count)
        .map(|i| from + (to - from) * i as f64 / (count - 1) as f64)
        .collect()
}

/// A surface's deformed positions and normals (world space; normals empty without).
type Posed = (Vec<Vec3>, Vec<Vec3>);

/// A scene and clip prepared for rendering: its surfaces, the bounds over the clip, the grid,
/// the trails and the camera (fixed, or turning for [`CameraSpec::Orbit`]).
pub struct Renderer<'a> {
    scene: &'a Scene,
    clip: Option<&'a Clip>,
    options: Options,
    surfaces: Vec<Surface>,
    joints: Vec<usize>,
    bones: Vec<(usize, usize)>,
    bounds: Bounds,
    camera: Option<Camera>,
    start: Camera,
    span: (f64, f64),
    grid: Vec<(Vec3, Vec3)>,
    trails: Vec<Vec<Vec3>>,
    luts: Luts,
}

struct Luts {
    mesh: Lut,
    bone: Lut,
    grid: Lut,
    trails: Vec<[u8; 3]>,
    joint: [u8; 3],
}

impl<'a> Renderer<'a> {
    /// Prepares `scene` with clip `clip` (`None`: the rest pose) for rendering at `times` (which
    /// the bounds include, so that every rendered frame is in front of an explicit camera, and
    /// over which an orbit turns once).
    ///
    /// # Errors
    /// An image size of zero, no times or a time not finite, a clip index out of range, a trail
    /// joint out of range, a camera inside the scene or with part of it behind (see
    /// [`CameraSpec::camera`]), and the engine's errors sampling or skinning.
    pub fn new(
        scene: &'a Scene,
        clip: Option<usize>,
        times: &[f64],
        options: &Options,
    ) -> Result<Renderer<'a>, Error> {
        let (w, h) = (options.width, options.height);
        if w == 0 || h == 0 || w > 16384 || h > 16384 {
            return Err(Error::new(format!(
                "--size {w}x{h}: expected a width and a height from 1 to 16384 pixels"
            )));
        }
        if times.is_empty() {
            return Err(Error::new("no frame times to render"));
        }
        if let Some(t) = times.iter().find(|t| !t.is_finite()) {
            return Err(Error::new(format!(
                "time {t}: expected a finite number of seconds"
            )));
        }
        let clip = match clip {
            None => None,
            Some(c) => Some(scene.clips.get(c).ok_or_else(|| {
                Error::new(format!("no clip {c}: the file has {}", scene.clips.len()))
            })?),
        };
        let n = scene.skeleton.num_joints();
        if let Some(&j) = options.show.trails.iter().find(|&&j| j >= n) {
            return Err(Error::new(format!(
                "trail joint {j}: the skeleton has {n} joints"
            )));
        }
        let surfaces = if options.show.mesh {
            scene.surfaces().map_err(|e| Error::new(e.to_string()))?
        } else {
            Vec::new()
        };
        let joints = drawn_joints(scene);
        let mut is_drawn = vec![false; n];
        for &j in &joints {
            is_drawn[j] = true;
        }
        let bones = joints
            .iter()
            .filter_map(|&j| {
                scene
                    .skeleton
                    .parent(j)
                    .filter(|&p| is_drawn[p])
                    .map(|p| (p, j))
            })
            .collect();
        let bg = options.background;
        let cylinder = |k: f64| {
            let s = 2.0 * k - 1.0;
            0.45 + 0.55 * (1.0 - s * s).max(0.0).sqrt()
        };
        let toward = |c: [u8; 3], t: f64, to: u8| {
            c.map(|v| (f64::from(v) + (f64::from(to) - f64::from(v)) * t).round() as u8)
        };
        let bright = bg.iter().map(|&v| u32::from(v)).sum::<u32>() > 3 * 127;
        let bone = if bright { BONE_COLOR } else { [200, 204, 220] };
        let luts = Luts {
            mesh: shaded_lut(MESH_COLOR, bg, |k| AMBIENT + (1.0 - AMBIENT) * k),
            bone: shaded_lut(bone, bg, cylinder),
            grid: flat(toward(bg, 0.22, if bright { 0 } else { 255 })),
            trails: TRAIL_COLORS
                .iter()
                .map(|&c| contrasting(c, toward(c, 0.6, if bright { 0 } else { 255 }), bg))
                .collect(),
            joint: joint_color(bg),
        };
        let mut r = Renderer {
            scene,
            clip,
            options: options.clone(),
            surfaces,
            joints,
            bones,
            bounds: Bounds {
                min: Vec3::ZERO,
                max: Vec3::ZERO,
            },
            camera: None,
            start: Camera {
                eye: Vec3::Z,
                target: Vec3::ZERO,
                fov: crate::DEFAULT_FOV,
                aspect: f64::from(w) / f64::from(h),
                near: 0.1,
                far: 2000.0,
            },
            span: (
                times.iter().copied().fold(f64::INFINITY, f64::min),
                times.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ),
            grid: Vec::new(),
            trails: Vec::new(),
            luts,
        };
        // The bounds over the clip (and the rendered times): what is drawn, sampled.
        let duration = clip.map_or(0.0, Clip::duration);
        let count = ((duration * SAMPLE_RATE).ceil() as usize + 1).clamp(1, MAX_BOUND_SAMPLES);
        let mut samples = spaced(0.0, duration, count);
        samples.extend_from_slice(times);
        let mut points = Vec::new();
        for &t in &samples {
            r.points_at(t, &mut points)?;
        }
        let trail_times = spaced(
            0.0,
            duration,
            ((duration * SAMPLE_RATE).ceil() as usize + 1).clamp(1, MAX_TRAIL_SAMPLES),
        );
        for &j in &options.show.trails {
            let mut path = Vec::with_capacity(trail_times.len());
            for &t in &trail_times {
                path.push(r.world(t)?[j].w_axis.truncate());
            }
            points.extend_from_slice(&path);
            r.trails.push(path);
        }
        r.bounds = Bounds::around(points.iter().copied())
            .ok_or_else(|| Error::new("the scene's positions are not finite"))?;
        let aspect = f64::from(w) / f64::from(h);
        // The orbit's first position is checked here, and stands in should a later one fail.
        r.start = options.camera.camera(&r.bounds, &points, aspect, 0.0)?;
        if options.camera != CameraSpec::Orbit {
            r.camera = Some(r.start);
        }
        if options.show.grid {
            r.grid = grid_lines(&r.bounds);
        }
        Ok(r)
    }

    /// The bounds of what is drawn over the clip and the rendered times.
    #[must_use]
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// The camera at clip time `time`.
    #[must_use]
    pub fn camera_at(&self, time: f64) -> Camera {
        if let Some(c) = self.camera {
            return c;
        }
        let (t0, t1) = self.span;
        let turn = if t1 > t0 {
            (time - t0) / (t1 - t0)
        } else {
            0.0
        };
        let aspect = f64::from(self.options.width) / f64::from(self.options.height);
        CameraSpec::Orbit
            .camera(&self.bounds, &[], aspect, turn)
            .unwrap_or(self.start)
    }

    /// World matrices of every runtime joint at `time`.
    fn world(&self, time: f64) -> Result<Vec<Mat4>, Error> {
        let sk = &self.scene.skeleton;
        let mut local = sk.rest_pose().to_vec();
        if let Some(c) = self.clip {
            c.sample(time, sk.rest_pose(), &mut local)
                .map_err(|e| Error::new(format!("sampling clip {:?}: {e}", c.name())))?;
        }
        let mut world = vec![Mat4::IDENTITY; sk.num_joints()];
        local_to_model(sk, &local, Mat4::IDENTITY, &mut world)
            .map_err(|e| Error::new(format!("forward kinematics: {e}")))?;
        Ok(world)
    }

    /// The deformed positions and normals (world space) of every surface at `time`.
    fn meshes(&self, time: f64) -> Result<Vec<Posed>, Error> {
        let mut out = Vec::with_capacity(self.surfaces.len());
        for s in &self.surfaces {
            let v = s.mesh.num_vertices();
            let mut p = vec![Vec3::ZERO; v];
            let mut nrm = vec![Vec3::ZERO; if s.mesh.normals().is_empty() { 0 } else { v }];
            s.deform_times(
                &self.scene.skeleton,
                self.clip,
                &[time],
                self.options.skin,
                &mut p,
                &mut nrm,
            )
            .map_err(|e| {
                Error::new(format!(
                    "deforming node {} primitive {}: {e}",
                    s.node, s.primitive
                ))
            })?;
            out.push((p, nrm));
        }
        Ok(out)
    }

    /// Adds the points drawn at `time` (mesh vertices, and joints when the skeleton or joints
    /// are shown or nothing else is) to `points`.
    fn points_at(&self, time: f64, points: &mut Vec<Vec3>) -> Result<(), Error> {
        let show = &self.options.show;
        for (p, _) in self.meshes(time)? {
            points.extend_from_slice(&p);
        }
        if show.skeleton || show.joints || self.surfaces.is_empty() {
            let world = self.world(time)?;
            points.extend(self.joints.iter().map(|&j| world[j].w_axis.truncate()));
        }
        Ok(())
    }

    /// One frame at clip time `time`.
    ///
    /// # Errors
    /// The engine's errors sampling the clip or skinning.
    pub fn frame(&self, time: f64) -> Result<Image, Error> {
        let o = &self.options;
        let camera = self.camera_at(time);
        let proj = Projector::new(&camera, o.width * SS as u32, o.height * SS as u32);
        let mut target = Target::new(o.width, o.height, o.background);
        let near = camera.near;
        let vertex = |view: Vec3, shade: f64| -> Option<Vertex> {
            if -view.z <= near {
                return None;
            }
            let [x, y, d] = proj.project_view(view)?;
            Some(Vertex {
                x: x as f32,
                y: y as f32,
                inv_depth: (1.0 / d) as f32,
                shade: shade as f32,
            })
        };
        // The light comes from the camera's upper left, behind the viewer.
        let [cx, cy, cz] = camera.basis();
        let light = (-0.4 * cx + 0.6 * cy + 0.7 * cz).normalize();
        if o.show.mesh {
            for (s, (pos, nrm)) in self.surfaces.iter().zip(self.meshes(time)?) {
                let views: Vec<Vec3> = pos.iter().map(|&p| proj.view(p)).collect();
                let lit = |n: Vec3| 255.0 * n.dot(light).abs().min(1.0);
                for t in s.mesh.triangles() {
                    let [a, b, c] = t.map(|i| i as usize);
                    let shades = if nrm.is_empty() {
                        let n = (pos[b] - pos[a]).cross(pos[c] - pos[a]).normalize_or_zero();
                        [lit(n); 3]
                    } else {
                        [lit(nrm[a]), lit(nrm[b]), lit(nrm[c])]
                    };
                    if let (Some(va), Some(vb), Some(vc)) = (
                        vertex(views[a], shades[0]),
                        vertex(views[b], shades[1]),
                        vertex(views[c], shades[2]),
                    ) {
                        target.triangle([va, vb, vc], &self.luts.mesh, true);
                    }
                }
            }
        }
        let ss = SS as f32;
        let line = |target: &mut Target, a: Vec3, b: Vec3, half: f32, lut: &Lut, depth: bool| {
            if let Some((va, vb)) = clip_to_near(proj.view(a), proj.view(b), near) {
                if let (Some(va), Some(vb)) = (vertex(va, 0.0), vertex(vb, 0.0)) {
                    target.segment(va, vb, half, lut, depth);
                }
            }
        };
        for &(a, b) in &self.grid {
            line(&mut target, a, b, 0.5 * ss, &self.luts.grid, true);
        }
        let radius = (f64::from(o.width.min(o.height)) / 120.0).max(4.0) as f32;
        for (k, path) in self.trails.iter().enumerate() {
            let color = self.luts.trails[k % self.luts.trails.len()];
            let lut = flat(color);
            for pair in path.windows(2) {
                line(&mut target, pair[0], pair[1], 0.75 * ss, &lut, false);
            }
            // Marey's chronophotographs: the path, and the joint at regular instants on it.
            for p in path.iter().step_by(3) {
                if let Some(v) = vertex(proj.view(*p), 0.0) {
                    target.disc(v.x, v.y, 0.5 * radius * ss, color);
                }
            }
        }
        if o.show.skeleton || o.show.joints {
            let world = self.world(time)?;
            let at = |j: usize| world[j].w_axis.truncate();
            if o.show.skeleton {
                for &(p, j) in &self.bones {
                    line(
                        &mut target,
                        at(p),
                        at(j),
                        0.35 * radius * ss,
                        &self.luts.bone,
                        false,
                    );
                }
            }
            if o.show.joints {
                for &j in &self.joints {
                    if let Some(v) = vertex(proj.view(at(j)), 0.0) {
                        target.disc(v.x, v.y, radius * ss, self.luts.joint);
                    }
                }
            }
        }
        Ok(target.resolve())
    }

    /// Frames at each of `times`, rendered in parallel; `progress` is called once per finished
    /// frame (from any thread).
    ///
    /// # Errors
    /// As [`frame`](Self::frame).
    pub fn frames_with_progress(
        &self,
        times: &[f64],
        progress: &(dyn Fn() + Sync),
    ) -> Result<Vec<Image>, Error> {
        times
            .par_iter()
            .map(|&t| {
                let f = self.frame(t);
                progress();
                f
            })
            .collect()
    }

    /// Frames at each of `times`, rendered in parallel.
    ///
    /// # Errors
    /// As [`frame`](Self::frame).
    pub fn frames(&self, times: &[f64]) -> Result<Vec<Image>, Error> {
        self.frames_with_progress(times, &|| {})
    }
}

/// The segment `a`-`b` (view space) cut to the part at least `near` in front of the camera.
fn clip_to_near(a: Vec3, b: Vec3, near: f64) -> Option<(Vec3, Vec3)> {
    let near = near * 1.0001;
    let (da, db) = (-a.z - near, -b.z - near);
    match (da >= 0.0, db >= 0.0) {
        (true, true) => Some((a, b)),
        (false, false) => None,
        (true, false) => Some((a, a + (b - a) * (da / (da - db)))),
        (false, true) => Some((a + (b - a) * (da / (da - db)), b)),
    }
}

/// A step of 1, 2 or 5 times a power of ten that cuts `span` into at most 12 parts.
fn nice_step(span: f64) -> f64 {
    let raw = (span / 12.0).max(1e-9);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p)
}

/// The ground grid: lines at a round step on the plane `y = bounds.min.y`, over a square a
/// quarter wider than the bounds' larger horizontal side, centred under them.
fn grid_lines(b: &Bounds) -> Vec<(Vec3, Vec3)> {
    let c = b.center();
    let side = (b.max.x - b.min.x)
        .max(b.max.z - b.min.z)
        .max(b.radius() * 0.5)
        * 1.25;
    let step = nice_step(side);
    let y = b.min.y;
    let lo_x = ((c.x - side / 2.0) / step).floor() as i64;
    let hi_x = ((c.x + side / 2.0) / step).ceil() as i64;
    let lo_z = ((c.z - side / 2.0) / step).floor() as i64;
    let hi_z = ((c.z + side / 2.0) / step).ceil() as i64;
    let (x0, x1) = (lo_x as f64 * step, hi_x as f64 * step);
    let (z0, z1) = (lo_z as f64 * step, hi_z as f64 * step);
    let mut lines = Vec::new();
    for i in lo_x..=hi_x {
        let x = i as f64 * step;
        lines.push((Vec3::new(x, y, z0), Vec3::new(x, y, z1)));
    }
    for k in lo_z..=hi_z {
        let z = k as f64 * step;
        lines.push((Vec3::new(x0, y, z), Vec3::new(x1, y, z)));
    }
    lines
}
