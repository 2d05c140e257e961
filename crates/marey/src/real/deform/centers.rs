//! Precomputing the optimised centres of rotation of Le and Hodgins, "Real-time Skeletal Skinning
//! with Optimized Centers of Rotation" (SIGGRAPH 2016), §4.
//!
//! Vertex `i`'s centre is the average of the mesh's surface weighted by how similar its skinning
//! weights are to `wᵢ`:
//!
//! ```text
//! cᵢ = Σₜ s(wᵢ, wₜ) aₜ vₜ / Σₜ s(wᵢ, wₜ) aₜ,
//! s(w, u) = Σ_{j<k} wⱼ wₖ uⱼ uₖ exp(-(wⱼ uₖ - wₖ uⱼ)² / σ²)
//! ```
//!
//! over triangles `t` with area `aₜ`, centroid `vₜ` and the mean weights `wₜ` of its corners.
//!
//! **Computation.** `s` is a sum over joint pairs that both weight vectors use, so each pair
//! `(j, k)` keeps a list of the triangle groups that use it, and a vertex visits only the lists
//! of its own pairs: `O(Σᵢ Σ_{pairs of i} |list|)` instead of `O(V T)`. Triangles whose weights
//! agree after rounding to `1 / resolution` form one group (areas and area-weighted centroids
//! summed, weights the rounded values), and vertices whose rounded weights agree share one
//! computation, in parallel with the `parallel` feature.
//!
//! **Approximations**, stated: weights rounded to `1 / resolution` (default 1/1024, changing the
//! exponent by at most `2 δ / σ²·|wⱼuₖ - wₖuⱼ|` with `δ = 1/2048`); the paper's subdivision of
//! triangles whose corners' weights differ by more than a threshold is **omitted** (each triangle
//! counts with its corners' mean weights); a mesh without triangles uses its vertices as samples
//! of equal area. A vertex with no similar triangle (one influence, or no other vertex sharing
//! two of its joints) keeps itself as centre, which makes its motion that of linear blending
//! (rigid, for one influence).

use super::super::prelude::*;
use super::SkinnedMesh;
use std::collections::HashMap;

/// Parameters of the centre-of-rotation precomputation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CorOptions {
    /// The width `σ` of the similarity kernel (the paper's 0.1).
    pub sigma: Real,
    /// Weights are rounded to `1 / resolution` to group triangles and vertices (at least 1).
    pub resolution: u32,
}

impl Default for CorOptions {
    fn default() -> Self {
        CorOptions {
            sigma: 0.1,
            resolution: 1024,
        }
    }
}

/// Rounded sparse weights: `(joint, round(w * resolution))`, zeros dropped, sorted by joint.
type Key = Vec<(u16, u32)>;

fn key(pairs: impl Iterator<Item = (u16, Real)>, res: Real) -> Key {
    let mut w: Vec<(u16, Real)> = pairs.collect();
    w.sort_unstable_by_key(|&(j, _)| j);
    // Merge repeated joints (a triangle's corners share joints), then round.
    let mut merged: Vec<(u16, Real)> = Vec::with_capacity(w.len());
    for (j, x) in w {
        match merged.last_mut() {
            Some(last) if last.0 == j => last.1 += x,
            _ => merged.push((j, x)),
        }
    }
    merged
        .into_iter()
        .map(|(j, x)| (j, (x * res).round() as u32))
        .filter(|&(_, q)| q > 0)
        .collect()
}

/// A group seen from one joint pair `(j, k)`: `(uⱼ, uₖ, area, area-weighted centroid)`.
type GroupWeights = (Real, Real, Real, Vec3);

/// Groups of triangles (or vertex samples) with equal rounded weights.
struct Group {
    area: Real,
    moment: Vec3,
}

pub(super) fn compute(mesh: &SkinnedMesh, options: &CorOptions) -> Result<Vec<Vec3>> {
    if !(options.sigma.is_finite() && options.sigma > 0.0) || options.resolution == 0 {
        return Err(Error::InvalidArgument {
            what: "options",
            message: format!(
                "sigma must be finite and > 0 and resolution >= 1, got sigma {} and resolution {}",
                options.sigma, options.resolution
            ),
        });
    }
    let inf = &mesh.influences;
    let res = options.resolution as Real;
    let sparse = |v: usize| {
        let (j, w) = inf.vertex(v);
        j.iter()
            .copied()
            .zip(w.iter().copied())
            .filter(|&(_, w)| w > 0.0)
    };
    // 1. Samples grouped by rounded weights.
    let mut groups: HashMap<Key, Group> = HashMap::new();
    let mut add = |k: Key, area: Real, centroid: Vec3| {
        let g = groups.entry(k).or_insert(Group {
            area: 0.0,
            moment: Vec3::ZERO,
        });
        g.area += area;
        g.moment += centroid * area;
    };
    let p = &mesh.positions;
    if mesh.triangles.is_empty() {
        for (v, &pv) in p.iter().enumerate() {
            add(key(sparse(v), res), 1.0, pv);
        }
    } else {
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| i as usize);
            let area = 0.5 * (p[b] - p[a]).cross(p[c] - p[a]).length();
            let w = sparse(a)
                .chain(sparse(b))
                .chain(sparse(c))
                .map(|(j, w)| (j, w / 3.0));
            add(key(w, res), area, (p[a] + p[b] + p[c]) / 3.0);
        }
    }
    // 2. Per joint pair, the groups using both joints, with their (rounded) weights.
    let mut pairs: HashMap<(u16, u16), Vec<GroupWeights>> = HashMap::new();
    for (k, g) in &groups {
        if g.area <= 0.0 {
            continue;
        }
        for (x, &(j, qj)) in k.iter().enumerate() {
            for &(l, ql) in &k[x + 1..] {
                pairs.entry((j, l)).or_default().push((
                    qj as Real / res,
                    ql as Real / res,
                    g.area,
                    g.moment,
                ));
            }
        }
    }
    // 3. One centre per distinct rounded vertex weights.
    let mut vertex_keys: HashMap<Key, usize> = HashMap::new();
    let mut of_vertex = Vec::with_capacity(p.len());
    for v in 0..p.len() {
        let n = vertex_keys.len();
        of_vertex.push(*vertex_keys.entry(key(sparse(v), res)).or_insert(n));
    }
    let mut keys: Vec<(&Key, usize)> = vertex_keys.iter().map(|(k, &i)| (k, i)).collect();
    keys.sort_unstable_by_key(|&(_, i)| i);
    let inv_s2 = 1.0 / (options.sigma * options.sigma);
    let centre = |k: &Key| -> Option<Vec3> {
        let (mut num, mut den) = (Vec3::ZERO, 0.0 as Real);
        for (x, &(j, qj)) in k.iter().enumerate() {
            for &(l, ql) in &k[x + 1..] {
                let (wj, wl) = (qj as Real / res, ql as Real / res);
                for &(uj, ul, area, moment) in pairs.get(&(j, l)).map_or(&[][..], |v| &v[..]) {
                    let d = wj * ul - wl * uj;
                    let s = wj * wl * uj * ul * (-d * d * inv_s2).exp();
                    num += moment * s;
                    den += s * area;
                }
            }
        }
        (den > 0.0 && num.is_finite()).then(|| num / den)
    };
    #[cfg(feature = "parallel")]
    let found: Vec<Option<Vec3>> = {
        use rayon::prelude::*;
        keys.par_iter().map(|&(k, _)| centre(k)).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let found: Vec<Option<Vec3>> = keys.iter().map(|&(k, _)| centre(k)).collect();
    Ok(of_vertex
        .iter()
        .enumerate()
        .map(|(v, &k)| found[k].unwrap_or(p[v]))
        .collect())
}

impl SkinnedMesh {
    /// The mesh with its optimised centres of rotation computed (see the module doc), ready for
    /// [`Method::CenterOfRotation`](super::Method::CenterOfRotation).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for a `sigma` that is not finite and positive or a
    /// `resolution` of 0.
    pub fn with_centers_of_rotation(mut self, options: &CorOptions) -> Result<SkinnedMesh> {
        self.centers = compute(&self, options)?;
        Ok(self)
    }

    /// The mesh with the given centres of rotation (e.g. computed once and stored).
    ///
    /// # Errors
    /// [`Error::Length`] unless one per vertex; [`Error::NonFinite`] for a non-finite one.
    pub fn with_centers(mut self, centers: Vec<Vec3>) -> Result<SkinnedMesh> {
        check_len("centers", centers.len(), self.num_vertices(), false)?;
        let rows: Vec<[Real; 3]> = centers.iter().map(|c| c.to_array()).collect();
        check_finite_rows("centers", &rows)?;
        self.centers = centers;
        Ok(self)
    }

    /// The centres of rotation, one per vertex (empty until computed or given).
    #[must_use]
    pub fn centers_of_rotation(&self) -> &[Vec3] {
        &self.centers
    }
}
