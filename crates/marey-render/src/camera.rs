//! [`Camera`]: a perspective camera exactly as three.js's `PerspectiveCamera(fov, aspect, near,
//! far)` placed at `eye` and turned by `lookAt(target)` with up +Y; [`CameraSpec`]: how the
//! command line names one (a preset that frames the scene, or `eye=..,target=..[,fov=..]`).
//!
//! The view is three.js's `Matrix4.lookAt(eye, target, up)`: `z = normalize(eye - target)`,
//! `x = normalize(up × z)`, `y = z × x` (when `up` is parallel to `z`, three.js nudges `z` by
//! 0.0001 in x or z, and so does this), the camera's world matrix `[x y z eye]`, the view its
//! inverse. The projection is `makePerspective` with `top = near tan(fov / 2)` (`fov` vertical,
//! degrees): `x_ndc = x / (aspect tan(fov/2) (-z))`, `y_ndc = y / (tan(fov/2) (-z))`; pixels
//! are `((x_ndc + 1) W / 2, (1 - y_ndc) H / 2)`, y down, the top-left corner of the image at
//! (0, 0) and pixel `(i, j)`'s centre at `(i + 0.5, j + 0.5)`.

use marey::f64::{Mat4, Vec3, Vec4};

use crate::Error;

/// The vertical field of view of a camera that does not give one, degrees (three.js's
/// `PerspectiveCamera` default is 50; the issue asks for 45).
pub const DEFAULT_FOV: f64 = 45.0;

/// How far above the horizontal the front, side and orbit presets look down, degrees.
const ELEVATION: f64 = 15.0;

/// An axis-aligned box, world units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// The smallest x, y, z.
    pub min: Vec3,
    /// The largest x, y, z.
    pub max: Vec3,
}

impl Bounds {
    /// The box around `points` (`None` when there are none or one is not finite).
    #[must_use]
    pub fn around(points: impl IntoIterator<Item = Vec3>) -> Option<Bounds> {
        let mut b: Option<Bounds> = None;
        for p in points {
            if !p.is_finite() {
                return None;
            }
            b = Some(match b {
                None => Bounds { min: p, max: p },
                Some(b) => Bounds {
                    min: b.min.min(p),
                    max: b.max.max(p),
                },
            });
        }
        b
    }

    /// The centre.
    #[must_use]
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Half the diagonal: the radius of the sphere through the corners.
    #[must_use]
    pub fn radius(&self) -> f64 {
        (self.max - self.min).length() * 0.5
    }

    /// Whether `p` is inside or on the box.
    #[must_use]
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

impl std::fmt::Display for Bounds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (a, b) = (self.min, self.max);
        write!(
            f,
            "x {:.4} to {:.4}, y {:.4} to {:.4}, z {:.4} to {:.4}",
            a.x, b.x, a.y, b.y, a.z, b.z
        )
    }
}

/// A perspective camera, three.js's `PerspectiveCamera` after `position.copy(eye)` and
/// `lookAt(target)`, up +Y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Where the camera is.
    pub eye: Vec3,
    /// The point it looks at.
    pub target: Vec3,
    /// Vertical field of view, degrees.
    pub fov: f64,
    /// Width over height of the image.
    pub aspect: f64,
    /// Distance of the near plane.
    pub near: f64,
    /// Distance of the far plane.
    pub far: f64,
}

impl Camera {
    /// A camera at `eye` looking at `target`, with three.js's default near and far (0.1, 2000)
    /// until [`with_planes`](Self::with_planes) sets them.
    ///
    /// # Errors
    /// `eye` equal to `target`, a field of view outside (0, 180) degrees, a non-positive aspect or
    /// anything not finite.
    pub fn look_at(eye: Vec3, target: Vec3, fov: f64, aspect: f64) -> Result<Camera, Error> {
        if !(eye.is_finite() && target.is_finite()) {
            return Err(Error::new("the camera's eye and target must be finite"));
        }
        if eye == target {
            return Err(Error::new(format!(
                "the camera's eye and target are the same point ({}, {}, {}): it looks nowhere",
                eye.x, eye.y, eye.z
            )));
        }
        if !(fov > 0.0 && fov < 180.0) {
            return Err(Error::new(format!(
                "fov={fov}: expected a vertical field of view between 0 and 180 degrees"
            )));
        }
        if !(aspect > 0.0 && aspect.is_finite()) {
            return Err(Error::new(format!("aspect {aspect}: expected > 0")));
        }
        Ok(Camera {
            eye,
            target,
            fov,
            aspect,
            near: 0.1,
            far: 2000.0,
        })
    }

    /// The same camera with these near and far distances.
    #[must_use]
    pub fn with_planes(self, near: f64, far: f64) -> Camera {
        Camera { near, far, ..self }
    }

    /// The camera's axes in world space, three.js's `lookAt` basis: `x` right, `y` up, `z` back
    /// (from the target towards the eye).
    #[must_use]
    pub fn basis(&self) -> [Vec3; 3] {
        let up = Vec3::Y;
        let mut z = self.eye - self.target;
        if z.length_squared() == 0.0 {
            z.z = 1.0;
        }
        z = z.normalize();
        let mut x = up.cross(z);
        if x.length_squared() == 0.0 {
            if up.z.abs() == 1.0 {
                z.x += 0.0001;
            } else {
                z.z += 0.0001;
            }
            z = z.normalize();
            x = up.cross(z);
        }
        x = x.normalize();
        let y = z.cross(x);
        [x, y, z]
    }

    /// The camera's world matrix (three.js's `camera.matrixWorld`).
    #[must_use]
    pub fn world_matrix(&self) -> Mat4 {
        let [x, y, z] = self.basis();
        Mat4::from_cols(
            x.extend(0.0),
            y.extend(0.0),
            z.extend(0.0),
            self.eye.extend(1.0),
        )
    }

    /// The view matrix (three.js's `camera.matrixWorldInverse`).
    #[must_use]
    pub fn view_matrix(&self) -> Mat4 {
        let [x, y, z] = self.basis();
        let e = self.eye;
        Mat4::from_cols(
            Vec4::new(x.x, y.x, z.x, 0.0),
            Vec4::new(x.y, y.y, z.y, 0.0),
            Vec4::new(x.z, y.z, z.z, 0.0),
            Vec4::new(-x.dot(e), -y.dot(e), -z.dot(e), 1.0),
        )
    }

    /// The projection matrix (three.js's `camera.projectionMatrix`, WebGL clip space).
    #[must_use]
    pub fn projection_matrix(&self) -> Mat4 {
        let (n, f) = (self.near, self.far);
        let t = (self.fov.to_radians() * 0.5).tan();
        Mat4::from_cols(
            Vec4::new(1.0 / (self.aspect * t), 0.0, 0.0, 0.0),
            Vec4::new(0.0, 1.0 / t, 0.0, 0.0),
            Vec4::new(0.0, 0.0, -(f + n) / (f - n), -1.0),
            Vec4::new(0.0, 0.0, -2.0 * f * n / (f - n), 0.0),
        )
    }

    /// How far in front of the camera `p` is (along the view direction; negative behind).
    #[must_use]
    pub fn depth(&self, p: Vec3) -> f64 {
        let [_, _, z] = self.basis();
        (self.eye - p).dot(z)
    }

    /// `p` in pixels of a `width` x `height` image (x right, y down) and its depth; `None` when
    /// `p` is not in front of the camera.
    #[must_use]
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<[f64; 3]> {
        Projector::new(self, width, height).project(p)
    }
}

/// A camera's view and projection prepared for projecting many points.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Projector {
    view: Mat4,
    sx: f64,
    sy: f64,
    w: f64,
    h: f64,
}

impl Projector {
    pub(crate) fn new(camera: &Camera, width: u32, height: u32) -> Projector {
        let p = camera.projection_matrix();
        Projector {
            view: camera.view_matrix(),
            sx: p.x_axis.x,
            sy: p.y_axis.y,
            w: f64::from(width),
            h: f64::from(height),
        }
    }

    /// View-space position (the camera looks down -z).
    pub(crate) fn view(&self, p: Vec3) -> Vec3 {
        self.view.transform_point3(p)
    }

    /// Pixels and depth of a view-space point, `None` unless in front of the camera.
    pub(crate) fn project_view(&self, v: Vec3) -> Option<[f64; 3]> {
        let d = -v.z;
        if d <= 0.0 {
            return None;
        }
        let (xn, yn) = (self.sx * v.x / d, self.sy * v.y / d);
        Some([(xn + 1.0) * 0.5 * self.w, (1.0 - yn) * 0.5 * self.h, d])
    }

    pub(crate) fn project(&self, p: Vec3) -> Option<[f64; 3]> {
        self.project_view(self.view(p))
    }
}

/// A camera as the command line gives it: a preset that frames the scene's bounds over the whole
/// clip, or an explicit `eye`, `target` and `fov`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraSpec {
    /// From +Z (glTF's front), looking 15° down.
    Front,
    /// From +X, looking 15° down.
    Side,
    /// From straight above (+Y), screen up towards -Z (three.js's `lookAt` nudge).
    Top,
    /// Turning once around the vertical axis through the bounds' centre over the rendered
    /// times, starting at the front and going towards +X, looking 15° down.
    Orbit,
    /// `eye=X,Y,Z,target=X,Y,Z[,fov=DEG]`.
    LookAt {
        /// Where the camera is.
        eye: Vec3,
        /// The point it looks at.
        target: Vec3,
        /// Vertical field of view, degrees.
        fov: f64,
    },
}

impl CameraSpec {
    /// The names of the presets.
    pub const PRESETS: [&'static str; 4] = ["front", "side", "top", "orbit"];

    /// Reads `front`, `side`, `top`, `orbit` or `eye=X,Y,Z,target=X,Y,Z[,fov=DEG]`.
    ///
    /// # Errors
    /// A message naming `--camera`, what was found and what is expected.
    pub fn parse(s: &str) -> Result<CameraSpec, Error> {
        match s {
            "front" => return Ok(CameraSpec::Front),
            "side" => return Ok(CameraSpec::Side),
            "top" => return Ok(CameraSpec::Top),
            "orbit" => return Ok(CameraSpec::Orbit),
            _ => {}
        }
        let bad = |why: &str| {
            Error::new(format!(
                "--camera {s}: {why}; expected front, side, top, orbit or \
                 eye=X,Y,Z,target=X,Y,Z[,fov=DEG]"
            ))
        };
        let mut eye = None;
        let mut target = None;
        let mut fov = None;
        let mut items = s.split(',');
        while let Some(item) = items.next() {
            let Some((key, first)) = item.split_once('=') else {
                return Err(bad(&format!("unexpected {item:?}")));
            };
            let num = |t: &str| {
                t.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| bad(&format!("{key}: {t:?} is not a finite number")))
            };
            match key.trim() {
                "eye" | "target" => {
                    let x = num(first)?;
                    let (Some(y), Some(z)) = (items.next(), items.next()) else {
                        return Err(bad(&format!("{key} needs three numbers X,Y,Z")));
                    };
                    let v = Vec3::new(x, num(y)?, num(z)?);
                    let slot = if key.trim() == "eye" {
                        &mut eye
                    } else {
                        &mut target
                    };
                    if slot.replace(v).is_some() {
                        return Err(bad(&format!("{key} given twice")));
                    }
                }
                "fov" => {
                    let v = num(first)?;
                    if !(v > 0.0 && v < 180.0) {
                        return Err(bad(&format!("fov={v} is not between 0 and 180 degrees")));
                    }
                    if fov.replace(v).is_some() {
                        return Err(bad("fov given twice"));
                    }
                }
                other => return Err(bad(&format!("unknown key {other:?}"))),
            }
        }
        match (eye, target) {
            (Some(eye), Some(target)) => Ok(CameraSpec::LookAt {
                eye,
                target,
                fov: fov.unwrap_or(DEFAULT_FOV),
            }),
            (None, _) => Err(bad("eye= is missing")),
            (_, None) => Err(bad("target= is missing")),
        }
    }

    /// The camera for an image of `aspect` (width / height) at phase `turn` of an orbit (0 at
    /// the first rendered time, 1 a full turn; ignored by the other cameras). A preset looks at
    /// the centre of `bounds` from the nearest distance at which all eight corners are in view,
    /// plus 5 %; its near plane is half the way to the nearest corner's depth. For an explicit
    /// camera, `points` are what the image will show: near is half the nearest one's depth, far
    /// twice the farthest one's.
    ///
    /// # Errors
    /// An explicit camera whose eye is inside `bounds`, or with a point of `depths` not in front
    /// of it; the errors of [`Camera::look_at`].
    pub fn camera(
        &self,
        bounds: &Bounds,
        points: &[Vec3],
        aspect: f64,
        turn: f64,
    ) -> Result<Camera, Error> {
        let (eye, target, fov) = match *self {
            CameraSpec::LookAt { eye, target, fov } => (eye, target, fov),
            preset => {
                let fov = DEFAULT_FOV;
                let tan_v = (fov.to_radians() * 0.5).tan();
                let tan_h = tan_v * aspect;
                let (s, c) = ELEVATION.to_radians().sin_cos();
                let dir = match preset {
                    CameraSpec::Front => Vec3::new(0.0, s, c),
                    CameraSpec::Side => Vec3::new(c, s, 0.0),
                    CameraSpec::Top => Vec3::Y,
                    _ => {
                        let (st, ct) = (turn * std::f64::consts::TAU).sin_cos();
                        Vec3::new(st * c, s, ct * c)
                    }
                };
                let center = bounds.center();
                // The nearest distance along `dir` at which every corner of the box is inside the
                // frustum: a corner at (x, y, z) in the camera's axes needs
                // d >= z + |x| / tan_h and d >= z + |y| / tan_v.
                let [bx, by, bz] = Camera::look_at(center + dir, center, fov, aspect)?.basis();
                let (mut d, mut z_max) = (0.0f64, f64::NEG_INFINITY);
                for k in 0..8 {
                    let pick = |bit: usize, lo: f64, hi: f64| if k & bit == 0 { lo } else { hi };
                    let corner = Vec3::new(
                        pick(1, bounds.min.x, bounds.max.x),
                        pick(2, bounds.min.y, bounds.max.y),
                        pick(4, bounds.min.z, bounds.max.z),
                    ) - center;
                    let (x, y, z) = (corner.dot(bx), corner.dot(by), corner.dot(bz));
                    d = d.max(z + x.abs() / tan_h).max(z + y.abs() / tan_v);
                    z_max = z_max.max(z);
                }
                let r = bounds.radius().max(1e-6);
                let d = (1.05 * d).max(z_max + 0.05 * r);
                let cam = Camera::look_at(center + d * dir, center, fov, aspect)?;
                return Ok(cam.with_planes(0.5 * (d - z_max), 2.0 * (d + r)));
            }
        };
        let cam = Camera::look_at(eye, target, fov, aspect)?;
        if bounds.contains(eye) {
            return Err(Error::new(format!(
                "the camera at eye={},{},{} is inside the scene, whose bounds over the clip are \
                 {bounds}: place the eye outside them",
                eye.x, eye.y, eye.z
            )));
        }
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for &p in points {
            let d = cam.depth(p);
            lo = lo.min(d);
            hi = hi.max(d);
        }
        if lo <= 0.0 {
            return Err(Error::new(format!(
                "part of the scene (bounds {bounds}) is behind the camera at eye={},{},{}: \
                 place the eye where it sees the whole scene in front of it",
                eye.x, eye.y, eye.z
            )));
        }
        if lo.is_infinite() {
            return Ok(cam);
        }
        Ok(cam.with_planes(0.5 * lo, 2.0 * hi))
    }
}
