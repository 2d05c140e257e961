//! [`Influences`]: which joints move each vertex, and how much.

use super::super::prelude::*;

/// Weights of a vertex whose sum differs from 1 by more than this are counted in
/// [`InfluenceReport::renormalised`] (all weights are normalised; smaller errors are rounding,
/// e.g. 8-bit normalised weights in glTF).
pub const WEIGHT_TOLERANCE: Real = 2e-3;

/// What [`Influences::from_fixed`] repaired.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InfluenceReport {
    /// The number of vertices whose weights summed to `1 ± WEIGHT_TOLERANCE` or worse.
    pub renormalised: usize,
    /// The first such vertex and its weight sum.
    pub first: Option<(usize, f64)>,
    /// The largest `|sum - 1|` over all vertices.
    pub max_deviation: f64,
}

/// Validated skinning influences, `width` per vertex: joint indices into the palette (`u16`) and
/// weights, each vertex's sorted by decreasing weight, non-negative and summing to one, padded with
/// `(joint 0, weight 0)`. `width` is 4 when no vertex has more than four non-zero weights.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Influences {
    pub(super) width: usize,
    pub(super) joints: Vec<u16>,
    pub(super) weights: Vec<Real>,
    pub(super) max_count: usize,
}

impl Influences {
    /// Builds influences from `width` joints and weights per vertex (vertex `v`'s are
    /// `joints[v * width..][..width]`), for a palette of `num_joints` skinning matrices.
    ///
    /// Weights are normalised to sum to one; vertices whose sum was off by more than
    /// [`WEIGHT_TOLERANCE`] are counted in the report. Joints with weight 0 are not checked (glTF
    /// files pad with any index).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for `width == 0` or `num_joints > 65536`; [`Error::Length`] if
    /// `joints` or `weights` is not `width` per vertex; [`Error::NonFinite`] for a non-finite
    /// weight and [`Error::InvalidArgument`] for a negative one (index = the flat index);
    /// [`Error::InvalidArgument`] for a weighted joint `>= num_joints`; [`Error::Degenerate`] for a
    /// vertex whose weights are all zero (index = the vertex).
    pub fn from_fixed(
        width: usize,
        joints: &[u32],
        weights: &[Real],
        num_joints: usize,
    ) -> Result<(Influences, InfluenceReport)> {
        if width == 0 {
            return Err(Error::InvalidArgument {
                what: "influences_per_vertex",
                message: "must be at least 1, got 0".into(),
            });
        }
        if num_joints > 1 << 16 {
            return Err(Error::InvalidArgument {
                what: "num_joints",
                message: format!("at most 65536 joints can be skinned, got {num_joints}"),
            });
        }
        if !weights.len().is_multiple_of(width) {
            return Err(Error::Length {
                what: "weights",
                expected: format!("a multiple of influences_per_vertex ({width})"),
                found: weights.len(),
            });
        }
        check_len("joints", joints.len(), weights.len(), false)?;
        check_finite("weights", weights)?;
        if let Some(i) = weights.iter().position(|&w| w < 0.0) {
            return Err(Error::InvalidArgument {
                what: "weights",
                message: format!("weight {i} is {}, expected >= 0", weights[i]),
            });
        }
        let n = weights.len() / width;
        let max_count = weights
            .chunks_exact(width)
            .map(|w| w.iter().filter(|&&w| w != 0.0).count())
            .max()
            .unwrap_or(0);
        let out_width = max_count.max(4);
        let mut out = Influences {
            width: out_width,
            joints: vec![0; n * out_width],
            weights: vec![0.0; n * out_width],
            max_count,
        };
        let mut report = InfluenceReport::default();
        let mut scratch: Vec<(u16, Real)> = Vec::with_capacity(width);
        for v in 0..n {
            scratch.clear();
            let mut sum = 0.0;
            for k in v * width..(v + 1) * width {
                let (j, w) = (joints[k], weights[k]);
                if w == 0.0 {
                    continue;
                }
                if j as usize >= num_joints {
                    return Err(Error::InvalidArgument {
                        what: "joints",
                        message: format!(
                            "vertex {v} is bound to joint {j} with weight {w}, but the palette \
                             has {num_joints} joints"
                        ),
                    });
                }
                sum += w;
                scratch.push((j as u16, w));
            }
            if scratch.is_empty() {
                return Err(Error::Degenerate {
                    what: "weights",
                    index: v,
                    detail: "all weights are zero".into(),
                });
            }
            if !sum.is_finite() {
                return Err(Error::NonFinite {
                    what: "weights",
                    index: v * width,
                    value: wide(sum),
                });
            }
            let dev = wide((sum - 1.0).abs());
            if dev > wide(WEIGHT_TOLERANCE) {
                report.renormalised += 1;
                report.first.get_or_insert((v, wide(sum)));
            }
            report.max_deviation = report.max_deviation.max(dev);
            // Decreasing weight: the first influence is the largest, the one dual quaternion
            // and centre-of-rotation skinning align the others' signs to.
            scratch.sort_by(|a, b| b.1.total_cmp(&a.1));
            for (k, &(j, w)) in scratch.iter().enumerate() {
                out.joints[v * out_width + k] = j;
                out.weights[v * out_width + k] = w / sum;
            }
        }
        Ok((out, report))
    }

    /// Influences stored per vertex.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// The number of vertices.
    #[must_use]
    pub fn num_vertices(&self) -> usize {
        self.weights.len().checked_div(self.width).unwrap_or(0)
    }

    /// The largest number of non-zero weights of any vertex.
    #[must_use]
    pub fn max_influences(&self) -> usize {
        self.max_count
    }

    /// All joint indices, `width` per vertex.
    #[must_use]
    pub fn joints(&self) -> &[u16] {
        &self.joints
    }

    /// All weights, `width` per vertex.
    #[must_use]
    pub fn weights(&self) -> &[Real] {
        &self.weights
    }

    /// Vertex `v`'s joints and weights (`width` each, decreasing weight, zero-padded).
    ///
    /// # Panics
    /// If `v >= num_vertices()`.
    #[must_use]
    pub fn vertex(&self, v: usize) -> (&[u16], &[Real]) {
        let r = v * self.width..(v + 1) * self.width;
        (&self.joints[r.clone()], &self.weights[r])
    }
}
