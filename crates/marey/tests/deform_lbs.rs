//! Linear blend skinning against a straightforward reference written out here: the blended
//! matrix summed entry by entry in f64, normals by the inverse transpose (not the adjugate the
//! engine uses), on random meshes with 1 to 7 influences per vertex and random affine matrices
//! (rotation, non-uniform scale, shear, translation).

#![allow(clippy::needless_range_loop, clippy::type_complexity)]

use marey::f64::deform as d64;

/// A small deterministic generator (xorshift), so that the test needs no seed file.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// A random affine matrix as 16 column-major f64 values.
fn random_matrix(r: &mut Rng) -> [f64; 16] {
    let mut m = [0.0; 16];
    for c in 0..4 {
        for row in 0..3 {
            m[4 * c + row] = if c == row { 1.0 } else { 0.0 } + r.range(-0.6, 0.6);
        }
    }
    m[12] = r.range(-2.0, 2.0);
    m[13] = r.range(-2.0, 2.0);
    m[14] = r.range(-2.0, 2.0);
    m[15] = 1.0;
    m
}

struct Case {
    width: usize,
    positions: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    tangents: Vec<[f64; 4]>,
    joints: Vec<u32>,
    weights: Vec<f64>,
    matrices: Vec<[f64; 16]>,
}

fn case(seed: u64, width: usize, vertices: usize, joints: usize) -> Case {
    let mut r = Rng(seed);
    let mut c = Case {
        width,
        positions: vec![],
        normals: vec![],
        tangents: vec![],
        joints: vec![],
        weights: vec![],
        matrices: (0..joints).map(|_| random_matrix(&mut r)).collect(),
    };
    for _ in 0..vertices {
        c.positions
            .push([r.range(-1.0, 1.0), r.range(-1.0, 1.0), r.range(-1.0, 1.0)]);
        let n = [r.range(-1.0, 1.0), r.range(-1.0, 1.0), r.range(-1.0, 1.0)];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        c.normals.push([n[0] / l, n[1] / l, n[2] / l]);
        c.tangents.push([
            r.range(-1.0, 1.0),
            r.range(-1.0, 1.0),
            r.range(-1.0, 1.0),
            -1.0,
        ]);
        // Some weights zero, the rest not summing to one: the engine normalises.
        let active = 1 + (r.next() * width as f64) as usize % width;
        for k in 0..width {
            c.joints
                .push((r.next() * joints as f64) as u32 % joints as u32);
            c.weights
                .push(if k < active { r.range(0.05, 1.0) } else { 0.0 });
        }
    }
    c
}

/// The reference: `M = Σ wᵢ Mᵢ / Σ wᵢ`, `p' = M p`, `n' = normalise(M₃⁻ᵀ n)`, `t' = normalise(M₃ t)`.
fn reference(c: &Case) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let (mut ps, mut ns, mut ts) = (vec![], vec![], vec![]);
    for v in 0..c.positions.len() {
        let mut m = [0.0; 16];
        let mut sum = 0.0;
        for k in 0..c.width {
            let w = c.weights[v * c.width + k];
            let jm = &c.matrices[c.joints[v * c.width + k] as usize];
            for e in 0..16 {
                m[e] += w * jm[e];
            }
            sum += w;
        }
        for e in &mut m {
            *e /= sum;
        }
        let at = |row: usize, col: usize| m[4 * col + row];
        let p = c.positions[v];
        ps.push([0, 1, 2].map(|i| at(i, 0) * p[0] + at(i, 1) * p[1] + at(i, 2) * p[2] + at(i, 3)));
        // Inverse by the explicit formula, then its transpose applied to n.
        let a = [
            [at(0, 0), at(0, 1), at(0, 2)],
            [at(1, 0), at(1, 1), at(1, 2)],
            [at(2, 0), at(2, 1), at(2, 2)],
        ];
        let det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        let mut inv = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
                let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
                inv[i][j] = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
            }
        }
        let n = c.normals[v];
        let nn = [0, 1, 2].map(|i| inv[0][i] * n[0] + inv[1][i] * n[1] + inv[2][i] * n[2]);
        // Orientation: the adjugate keeps the sign of det; the inverse transpose divides it out.
        let s = det.signum() / (nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]).sqrt();
        ns.push(nn.map(|x| x * s));
        let t = c.tangents[v];
        let tt = [0, 1, 2].map(|i| a[i][0] * t[0] + a[i][1] * t[1] + a[i][2] * t[2]);
        let l = (tt[0] * tt[0] + tt[1] * tt[1] + tt[2] * tt[2]).sqrt();
        ts.push(tt.map(|x| x / l));
    }
    (ps, ns, ts)
}

macro_rules! compare {
    ($name:ident, $m:ident, $tol:expr) => {
        #[test]
        fn $name() {
            use marey::$m::deform::*;
            use marey::$m::{Mat4, Real, Vec3, Vec4};
            for (seed, width) in [(1, 4), (2, 1), (3, 2), (4, 7), (5, 4), (6, 12)] {
                let c = case(seed, width, 302, 9);
                let v3 = |a: &[f64; 3]| Vec3::new(a[0] as Real, a[1] as Real, a[2] as Real);
                let raw = RawMesh {
                    positions: c.positions.iter().map(v3).collect(),
                    normals: c.normals.iter().map(v3).collect(),
                    tangents: c
                        .tangents
                        .iter()
                        .map(|t| Vec4::new(t[0] as Real, t[1] as Real, t[2] as Real, t[3] as Real))
                        .collect(),
                    influences_per_vertex: c.width,
                    joints: c.joints.clone(),
                    weights: c.weights.iter().map(|&w| w as Real).collect(),
                    ..RawMesh::default()
                };
                let (mesh, report) = SkinnedMesh::from_raw(&raw, c.matrices.len()).unwrap();
                assert!(report.renormalised > 0, "the case has unnormalised weights");
                let mats: Vec<Mat4> = c
                    .matrices
                    .iter()
                    .map(|m| Mat4::from_cols_array(&m.map(|x| x as Real)))
                    .collect();
                let pal = Palette::from_matrices(Method::Linear, &mats).unwrap();
                let n = raw.positions.len();
                let (mut p, mut nr, mut t) = (
                    vec![Vec3::ZERO; n],
                    vec![Vec3::ZERO; n],
                    vec![Vec4::ZERO; n],
                );
                mesh.skin(&pal, &[], &mut p, &mut nr, &mut t).unwrap();
                let (rp, rn, rt) = reference(&c);
                let tol: f64 = $tol;
                for v in 0..n {
                    for i in 0..3 {
                        assert!(
                            (p[v][i] as f64 - rp[v][i]).abs() < tol * 10.0,
                            "width {width} vertex {v} position"
                        );
                        assert!(
                            (nr[v][i] as f64 - rn[v][i]).abs() < tol,
                            "width {width} vertex {v} normal {:?} {:?}",
                            nr[v],
                            rn[v]
                        );
                        assert!(
                            (t[v][i] as f64 - rt[v][i]).abs() < tol,
                            "width {width} vertex {v} tangent"
                        );
                    }
                    assert_eq!(t[v].w, -1.0);
                }
                // Positions only, and positions + normals (the 4-influence fast path runs when no
                // tangents are asked): the same values, to rounding.
                let near = |a: &[Vec3], b: &[Vec3]| {
                    a.iter()
                        .zip(b)
                        .all(|(x, y)| ((*x - *y).length() as f64) < tol * 10.0)
                };
                let mut p2 = vec![Vec3::ZERO; n];
                let mut n2 = vec![Vec3::ZERO; n];
                mesh.skin(&pal, &[], &mut p2, &mut [], &mut []).unwrap();
                assert!(near(&p2, &p), "width {width}: positions only");
                mesh.skin(&pal, &[], &mut p2, &mut n2, &mut []).unwrap();
                assert!(
                    near(&p2, &p) && near(&n2, &nr),
                    "width {width}: positions and normals"
                );
                // The batch over 3 frames equals frame by frame.
                let mut mats3 = mats.clone();
                mats3.extend(mats.iter().map(|m| *m * Mat4::from_rotation_x(0.3)));
                mats3.extend(
                    mats.iter()
                        .map(|m| *m * Mat4::from_scale(Vec3::new(1.0, 2.0, 0.5))),
                );
                let mut pb = vec![Vec3::ZERO; 3 * n];
                let mut nb = vec![Vec3::ZERO; 3 * n];
                skin_frames(
                    &mesh,
                    Method::Linear,
                    &mats3,
                    &[],
                    &mut pb,
                    &mut nb,
                    &mut [],
                )
                .unwrap();
                for f in 0..3 {
                    let pal = Palette::from_matrices(Method::Linear, &mats3[f * 9..][..9]).unwrap();
                    mesh.skin(&pal, &[], &mut p2, &mut n2, &mut []).unwrap();
                    assert_eq!(&pb[f * n..][..n], &p2[..]);
                    assert_eq!(&nb[f * n..][..n], &n2[..]);
                }
            }
        }
    };
}

compare!(lbs_matches_reference_f64, f64, 1e-12);
compare!(lbs_matches_reference_f32, f32, 2e-4);

/// Normalised weights are stored sorted by decreasing weight, zero-padded to 4 when no vertex
/// has more, to the largest count otherwise.
#[test]
fn influences_layout() {
    let (inf, report) = d64::Influences::from_fixed(
        5,
        &[3, 1, 2, 0, 9, 0, 0, 0, 0, 0],
        &[0.1, 0.6, 0.3, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0],
        4,
    )
    .unwrap();
    assert_eq!(inf.width(), 4);
    assert_eq!(inf.max_influences(), 3);
    assert_eq!(inf.num_vertices(), 2);
    assert_eq!(inf.vertex(0).0, &[1, 2, 3, 0]);
    assert_eq!(inf.vertex(0).1, &[0.6, 0.3, 0.1, 0.0]);
    assert_eq!(inf.vertex(1).1, &[1.0, 0.0, 0.0, 0.0]);
    assert_eq!(report.renormalised, 1);
    assert_eq!(report.first, Some((1, 2.0)));
    assert_eq!(report.max_deviation, 1.0);
    let (wide, _) = d64::Influences::from_fixed(6, &[0, 1, 2, 3, 4, 5], &[1.0; 6], 6).unwrap();
    assert_eq!(wide.width(), 6);
}
