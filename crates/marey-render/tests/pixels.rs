//! The renderer checked on its pixels against independent computations written here: joint
//! discs against FK positions projected with three.js's formulas, a skinned silhouette against
//! one rasterised here from the deformed mesh, GIF frames decoded back, and determinism.

use std::path::PathBuf;

use marey::f64::anim::local_to_model;
use marey::f64::deform::Method;
use marey::f64::{Mat4, Vec3};
use marey_render::{CameraSpec, Image, Options, Renderer, Show};

/// `../shared/data` from the project root, if present.
fn data(rel: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} is missing", p.display());
        None
    }
}

const FOX: &str = "khronos-sample-models/via-bevy/Fox.glb";
const BVH: &str = "bvh/cmu-cgspeed/01_01.bvh";

/// three.js's projection, written out from its sources (Matrix4.lookAt, makePerspective, the
/// NDC-to-window transform with y down): pixel x, y of `p`.
fn three_js_pixel(eye: Vec3, target: Vec3, fov_deg: f64, w: f64, h: f64, p: Vec3) -> [f64; 2] {
    // Matrix4.lookAt(eye, target, up): z = eye - target, x = up × z, y = z × x.
    let z = (eye - target).normalize();
    let x = Vec3::Y.cross(z).normalize();
    let y = z.cross(x);
    let d = p - eye;
    let (vx, vy, vz) = (d.dot(x), d.dot(y), d.dot(z));
    // makePerspective: m00 = 2n / (r - l) = 1 / (aspect tan(fov/2)), m11 = 1 / tan(fov/2), w = -z.
    let f = 1.0 / (fov_deg.to_radians() / 2.0).tan();
    let aspect = w / h;
    let ndc_x = (f / aspect) * vx / -vz;
    let ndc_y = f * vy / -vz;
    [(ndc_x + 1.0) / 2.0 * w, (1.0 - ndc_y) / 2.0 * h]
}

/// World positions of every runtime joint at `time` of `clip`, by the engine's FK.
fn world_positions(scene: &marey_io::Scene, clip: usize, time: f64) -> Vec<Vec3> {
    let sk = &scene.skeleton;
    let mut local = sk.rest_pose().to_vec();
    scene.clips[clip]
        .sample(time, sk.rest_pose(), &mut local)
        .expect("sample");
    let mut world = vec![Mat4::IDENTITY; sk.num_joints()];
    local_to_model(sk, &local, Mat4::IDENTITY, &mut world).expect("fk");
    world.iter().map(|m| m.w_axis.truncate()).collect()
}

/// 640 x 480 on black, linear blend skinning.
fn options(show: Show, camera: CameraSpec) -> Options {
    Options {
        width: 640,
        height: 480,
        background: [0, 0, 0],
        show,
        skin: Method::Linear,
        camera,
    }
}

/// Every drawn joint far enough from the others to be measured alone checks its disc's centre:
/// the centroid of the disc colour's coverage (each pixel weighted by how far it went from the
/// background towards the joint colour) is the FK position projected by three.js's formulas,
/// within 0.5 pixel.
fn check_joint_discs(rel: &str, clip: usize, time: f64, eye: Vec3, target: Vec3, fov: f64) {
    let Some(path) = data(rel) else { return };
    let scene = marey_io::load(&path).expect("load");
    let show = Show {
        joints: true,
        ..Show::default()
    };
    let camera = CameraSpec::LookAt { eye, target, fov };
    let o = options(show, camera);
    let img = Renderer::new(&scene, Some(clip), &[time], &o)
        .expect("renderer")
        .frame(time)
        .expect("frame");
    let color = marey_render::joint_color(o.background);
    let world = world_positions(&scene, clip, time);
    let drawn = marey_render::drawn_joints(&scene);
    let (w, h) = (f64::from(img.width), f64::from(img.height));
    let px: Vec<[f64; 2]> = drawn
        .iter()
        .map(|&j| three_js_pixel(eye, target, fov, w, h, world[j]))
        .collect();
    let radius = 4.0;
    let window = radius + 2.0;
    let mut checked = 0;
    for (k, &[x, y]) in px.iter().enumerate() {
        let alone = px
            .iter()
            .enumerate()
            .all(|(m, &[u, v])| m == k || (u - x).hypot(v - y) > 2.0 * window + 1.0);
        let inside =
            x > window + 1.0 && y > window + 1.0 && x < w - window - 1.0 && y < h - window - 1.0;
        if !(alone && inside) {
            continue;
        }
        let (mut sw, mut sx, mut sy) = (0.0, 0.0, 0.0);
        for py in (y - window).floor() as u32..=(y + window).ceil() as u32 {
            for pxl in (x - window).floor() as u32..=(x + window).ceil() as u32 {
                let p = img.pixel(pxl, py);
                let a: f64 = (0..3)
                    .map(|c| f64::from(p[c]) / f64::from(color[c].max(1)))
                    .sum::<f64>()
                    / 3.0;
                sw += a;
                sx += a * (f64::from(pxl) + 0.5);
                sy += a * (f64::from(py) + 0.5);
            }
        }
        assert!(
            sw > 20.0,
            "{rel}: joint {} has no disc at ({x:.2}, {y:.2})",
            drawn[k]
        );
        let (cx, cy) = (sx / sw, sy / sw);
        assert!(
            (cx - x).abs() <= 0.5 && (cy - y).abs() <= 0.5,
            "{rel}: joint {} disc centre ({cx:.3}, {cy:.3}), three.js projection ({x:.3}, {y:.3})",
            drawn[k]
        );
        checked += 1;
    }
    assert!(
        checked >= 8,
        "{rel}: only {checked} joints could be measured alone"
    );
}

#[test]
fn joint_discs_sit_on_projected_fk_positions_fox() {
    check_joint_discs(
        FOX,
        1,
        0.5,
        Vec3::new(180.0, 70.0, 120.0),
        Vec3::new(0.0, 35.0, -10.0),
        40.0,
    );
}

#[test]
fn joint_discs_sit_on_projected_fk_positions_bvh() {
    // 01_01 walks from about z = 20 to z = -40 (inches): seen from its side.
    check_joint_discs(
        BVH,
        0,
        1.0,
        Vec3::new(60.0, 30.0, 10.0),
        Vec3::new(0.0, 15.0, 5.0),
        45.0,
    );
}

/// The Fox at Walk 0.5 from a fixed camera, deformed here with the same skinning and projected
/// with three.js's formulas: how many of each pixel's 2 x 2 sample points (at a quarter and three
/// quarters of the pixel) are inside a triangle.
fn independent_coverage(scene: &marey_io::Scene, eye: Vec3, target: Vec3, fov: f64) -> Vec<u8> {
    let (w, h) = (640usize, 480usize);
    let mut mask = vec![0u8; w * h];
    let walk = scene.clip("Walk");
    for s in scene.surfaces().expect("surfaces") {
        let mut pos = vec![Vec3::ZERO; s.mesh.num_vertices()];
        s.deform_times(
            &scene.skeleton,
            walk,
            &[0.5],
            Method::Linear,
            &mut pos,
            &mut [],
        )
        .expect("deform");
        let px: Vec<[f64; 2]> = pos
            .iter()
            .map(|&p| three_js_pixel(eye, target, fov, w as f64, h as f64, p))
            .collect();
        for t in s.mesh.triangles() {
            let [a, b, c] = t.map(|i| px[i as usize]);
            let cross = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
                (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
            };
            let x0 = a[0].min(b[0]).min(c[0]).floor().max(0.0) as usize;
            let x1 = (a[0].max(b[0]).max(c[0]).ceil() as usize).min(w - 1);
            let y0 = a[1].min(b[1]).min(c[1]).floor().max(0.0) as usize;
            let y1 = (a[1].max(b[1]).max(c[1]).ceil() as usize).min(h - 1);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    for (k, (ox, oy)) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)]
                        .into_iter()
                        .enumerate()
                    {
                        let p = [x as f64 + ox, y as f64 + oy];
                        let (d0, d1, d2) = (cross(a, b, p), cross(b, c, p), cross(c, a, p));
                        if (d0 >= 0.0 && d1 >= 0.0 && d2 >= 0.0)
                            || (d0 <= 0.0 && d1 <= 0.0 && d2 <= 0.0)
                        {
                            mask[y * w + x] |= 1 << k;
                        }
                    }
                }
            }
        }
    }
    mask.iter().map(|m| m.count_ones() as u8).collect()
}

fn fox_mesh_frame(scene: &marey_io::Scene, background: [u8; 3], camera: CameraSpec) -> Image {
    let show = Show {
        mesh: true,
        ..Show::default()
    };
    let o = Options {
        background,
        ..options(show, camera)
    };
    let walk = scene.clip_index("Walk");
    Renderer::new(scene, walk, &[0.5], &o)
        .expect("renderer")
        .frame(0.5)
        .expect("frame")
}

#[test]
fn skinned_silhouette_matches_an_independent_rasterisation() {
    let Some(path) = data(FOX) else { return };
    let scene = marey_io::load(&path).expect("load");
    let (eye, target, fov) = (
        Vec3::new(-150.0, 60.0, 160.0),
        Vec3::new(0.0, 30.0, 0.0),
        45.0,
    );
    let bg = [0, 0, 0];
    let img = fox_mesh_frame(&scene, bg, CameraSpec::LookAt { eye, target, fov });
    // A pixel is in the silhouette when any of its samples is.
    let reference: Vec<bool> = independent_coverage(&scene, eye, target, fov)
        .iter()
        .map(|&n| n > 0)
        .collect();
    let (w, h) = (640usize, 480usize);
    let drawn: Vec<bool> = img.pixels.iter().map(|&p| p != bg).collect();
    let both = (0..w * h).filter(|&i| drawn[i] && reference[i]).count();
    let either = (0..w * h).filter(|&i| drawn[i] || reference[i]).count();
    let iou = both as f64 / either as f64;
    assert!(either > 5000, "the fox covers only {either} pixels");
    assert!(iou > 0.995, "silhouette IoU {iou:.4}");
    // Every differing pixel is on an edge: a neighbour of it is on the other side of the
    // reference silhouette.
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            if drawn[i] != reference[i] {
                let on_edge = (-1i64..=1).any(|dy| {
                    (-1i64..=1).any(|dx| {
                        let j = (y as i64 + dy) as usize * w + (x as i64 + dx) as usize;
                        reference[j] != reference[i]
                    })
                });
                assert!(
                    on_edge,
                    "pixel ({x}, {y}) differs from the reference away from any edge"
                );
            }
        }
    }
}

#[test]
fn no_mesh_pixel_is_the_background() {
    let Some(path) = data(FOX) else { return };
    let scene = marey_io::load(&path).expect("load");
    let (eye, target, fov) = (
        Vec3::new(-150.0, 60.0, 160.0),
        Vec3::new(0.0, 30.0, 0.0),
        45.0,
    );
    // Every pixel with a sample inside the mesh, however little.
    let reference: Vec<bool> = independent_coverage(&scene, eye, target, fov)
        .iter()
        .map(|&n| n > 0)
        .collect();
    // A dark, a light and a background equal to shades the mesh takes.
    let m = marey_render::MESH_COLOR;
    let shade = |k: f64| m.map(|v| (f64::from(v) * k).round() as u8);
    for bg in [[0, 0, 0], [255, 255, 255], m, shade(0.3), shade(0.65)] {
        let img = fox_mesh_frame(&scene, bg, CameraSpec::LookAt { eye, target, fov });
        let same = (0..reference.len())
            .filter(|&i| reference[i] && img.pixels[i] == bg)
            .count();
        assert_eq!(
            same, 0,
            "background {bg:?}: {same} mesh pixels in the background colour"
        );
    }
}

/// The GIF's frames composited as a viewer shows them (each frame's rectangle over the last,
/// its transparent index leaving what was there).
fn decode_gif(bytes: &[u8]) -> (Vec<Vec<[u8; 3]>>, gif::Repeat) {
    let mut dec = gif::DecodeOptions::new()
        .read_info(bytes)
        .expect("gif header");
    let (w, h) = (usize::from(dec.width()), usize::from(dec.height()));
    let global = dec.global_palette().map(<[u8]>::to_vec);
    let mut canvas = vec![[0u8; 3]; w * h];
    let mut frames = Vec::new();
    while let Some(f) = dec.read_next_frame().expect("gif frame") {
        let pal = f
            .palette
            .clone()
            .or_else(|| global.clone())
            .expect("palette");
        for y in 0..usize::from(f.height) {
            for x in 0..usize::from(f.width) {
                let k = f.buffer[y * usize::from(f.width) + x];
                if Some(k) == f.transparent {
                    continue;
                }
                let k = usize::from(k) * 3;
                canvas[(y + usize::from(f.top)) * w + x + usize::from(f.left)] =
                    [pal[k], pal[k + 1], pal[k + 2]];
            }
        }
        frames.push(canvas.clone());
    }
    let repeat = dec.repeat();
    (frames, repeat)
}

#[test]
fn gif_has_one_frame_per_time_each_different_and_loops() {
    let Some(path) = data(FOX) else { return };
    let scene = marey_io::load(&path).expect("load");
    let walk = scene.clip_index("Walk");
    let times: Vec<f64> = (0..8).map(|i| f64::from(i) / 10.0).collect();
    let o = Options {
        width: 160,
        height: 120,
        ..Options::default_for(&scene)
    };
    let frames = marey_render::render_frames(&scene, walk, &times, &o).expect("frames");
    let bytes = marey_render::gif(&frames, &times).expect("gif");
    let (decoded, repeat) = decode_gif(&bytes);
    assert_eq!(decoded.len(), times.len());
    assert_eq!(repeat, gif::Repeat::Infinite);
    for k in 1..decoded.len() {
        let changed = (0..decoded[k].len())
            .filter(|&i| decoded[k][i] != decoded[k - 1][i])
            .count();
        assert!(
            changed > 50,
            "frames {} and {k} differ in only {changed} pixels",
            k - 1
        );
    }
    // The palette is close to the rendered colours: each channel within 8 (5-bit bins).
    for (img, dec) in frames.iter().zip(&decoded) {
        for (p, q) in img.pixels.iter().zip(dec) {
            for c in 0..3 {
                assert!(
                    (i32::from(p[c]) - i32::from(q[c])).abs() <= 8,
                    "{p:?} became {q:?}"
                );
            }
        }
    }
    // The bytes are the same on a second encoding.
    assert_eq!(bytes, marey_render::gif(&frames, &times).expect("gif"));
}

#[test]
fn frames_are_the_same_on_one_thread_and_many_and_twice() {
    let Some(path) = data(FOX) else { return };
    let scene = marey_io::load(&path).expect("load");
    let walk = scene.clip_index("Walk");
    let times = [0.1, 0.4, 0.7];
    let o = Options {
        width: 200,
        height: 150,
        show: Show {
            mesh: true,
            skeleton: true,
            joints: true,
            grid: true,
            trails: vec![scene.find_joint("b_Head_05").expect("head")],
        },
        camera: CameraSpec::Orbit,
        ..Options::default_for(&scene)
    };
    let many = marey_render::render_frames(&scene, walk, &times, &o).expect("frames");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let one =
        pool.install(|| marey_render::render_frames(&scene, walk, &times, &o).expect("frames"));
    assert_eq!(many, one);
    let png = |i: &Image| i.to_png().expect("png");
    assert_eq!(png(&many[0]), png(&one[0]));
    // The orbit turns: the first and second frames differ.
    assert_ne!(many[0], many[1]);
}

#[test]
fn bad_options_are_refused_with_one_line() {
    let Some(path) = data(FOX) else { return };
    let scene = marey_io::load(&path).expect("load");
    let walk = scene.clip_index("Walk");
    let base = Options::default_for(&scene);
    let err = |o: &Options, times: &[f64]| {
        let e = Renderer::new(&scene, walk, times, o)
            .err()
            .expect("an error")
            .to_string();
        assert!(!e.contains('\n'), "{e}");
        e
    };
    {
        let o = Options {
            width: 0,
            ..base.clone()
        };
        assert!(err(&o, &[0.5]).contains("--size 0x480"));
    }
    {
        // The eye inside the fox's bounds over the clip.
        let camera = CameraSpec::LookAt {
            eye: Vec3::new(0.0, 30.0, 0.0),
            target: Vec3::new(0.0, 30.0, 100.0),
            fov: 45.0,
        };
        let o = Options {
            camera,
            ..base.clone()
        };
        assert!(err(&o, &[0.5]).contains("inside the scene"));
    }
    {
        // Outside the bounds, but with the fox behind the eye.
        let camera = CameraSpec::LookAt {
            eye: Vec3::new(0.0, 30.0, 300.0),
            target: Vec3::new(0.0, 30.0, 400.0),
            fov: 45.0,
        };
        let o = Options {
            camera,
            ..base.clone()
        };
        assert!(err(&o, &[0.5]).contains("behind the camera"));
    }
    {
        let camera = CameraSpec::LookAt {
            eye: Vec3::splat(300.0),
            target: Vec3::splat(300.0),
            fov: 45.0,
        };
        let o = Options {
            camera,
            ..base.clone()
        };
        assert!(err(&o, &[0.5]).contains("same point"));
    }
    assert!(err(&base, &[]).contains("no frame times"));
    assert!(err(&base, &[f64::NAN]).contains("finite"));
    // Parsing.
    assert!(CameraSpec::parse("eye=1,2,target=0,0,0").is_err());
    assert!(CameraSpec::parse("eye=1,2,3")
        .unwrap_err()
        .to_string()
        .contains("target="));
    assert!(CameraSpec::parse("eye=1,2,3,target=0,0,0,fov=180").is_err());
    assert!(CameraSpec::parse("diagonal").is_err());
    assert_eq!(
        CameraSpec::parse("eye=1,2,3,target=0,0,0").expect("camera"),
        CameraSpec::LookAt {
            eye: Vec3::new(1.0, 2.0, 3.0),
            target: Vec3::ZERO,
            fov: 45.0
        }
    );
    assert!(Show::parse(&scene, "mesh,trails=nope")
        .unwrap_err()
        .to_string()
        .contains("\"nope\""));
    assert!(Show::parse(&scene, "mesh,bones").is_err());
    assert!(Show::parse(&scene, "").is_err());
    let s = Show::parse(&scene, "grid,trails=b_Head_05,#3,mesh").expect("show");
    assert!(s.grid && s.mesh && !s.joints && s.trails.len() == 2);
}
