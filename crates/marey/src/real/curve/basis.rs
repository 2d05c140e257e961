//! Basis matrices: the lecture's `γ(u) = G · M · T(u)` form of a cubic segment.
//!
//! `G = [g_0 g_1 g_2 g_3]` is the geometry (four points or vectors, as columns), `M` the 4x4 basis
//! matrix and `T(u) = [1 u u² u³]ᵀ`, `u ∈ [0, 1]`. Row `j` of `M` holds the power coefficients
//! of the blending function of `g_j`:
//!
//! | basis | geometry | `M` (rows) |
//! |---|---|---|
//! | Hermite | `[p, q, v, w]` (end points, end derivatives in `u`) | `[1 0 -3 2] [0 0 3 -2] [0 1 -2 1] [0 0 -1 1]` |
//! | Bezier | `[P0, P1, P2, P3]` | `[1 -3 3 -1] [0 3 -6 3] [0 0 3 -3] [0 0 0 1]` |
//! | Catmull-Rom | `[P0, P1, P2, P3]`, segment `P1 → P2` | `½ [0 -1 2 -1] [2 0 -5 3] [0 1 4 -3] [0 0 -1 1]` |
//! | B-spline | `[P0, P1, P2, P3]` (uniform, cubic) | `⅙ [1 -3 3 -1] [4 0 -6 3] [1 3 3 -3] [0 0 0 1]` |
//!
//! The Hermite rows are `h00 = 2u³ - 3u² + 1`, `h01 = -2u³ + 3u²`, `h10 = u³ - 2u² + u`,
//! `h11 = u³ - u²`; the second row is `0 0 3 -2` (the lecture's slide has a typo, `0 0 3 2`).
//!
//! The same segment in two bases satisfies `G₁ M₁ = G₂ M₂`, so `G₂ = G₁ · (M₁ M₂⁻¹)`:
//! [`BasisMatrix::conversion_to`] gives that 4x4 matrix, computed from the exact (rational)
//! inverses stored with each basis.
//!
//! ```
//! use marey::f64::curve::BasisMatrix;
//! let (b, h) = (BasisMatrix::bezier(), BasisMatrix::hermite());
//! let g = [0.0, 1.0, 3.0, 2.0];
//! let gh = b.convert(&g, &h); // [P0, P3, 3 (P1 - P0), 3 (P3 - P2)]
//! assert_eq!(gh, [0.0, 2.0, 3.0, -3.0]);
//! assert!((b.eval(&g, 0.3) - h.eval(&gh, 0.3)).abs() < 1e-15);
//! ```

use super::super::super::prelude::*;
use super::CurveValue;

/// A 4x4 cubic basis matrix with its exact inverse; see the module docs for the convention.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasisMatrix {
    name: &'static str,
    m: [[Real; 4]; 4],
    inv: [[Real; 4]; 4],
}

fn scaled(m: [[Real; 4]; 4], k: Real) -> [[Real; 4]; 4] {
    m.map(|r| r.map(|x| x * k))
}

impl BasisMatrix {
    /// Hermite: geometry `[p, q, v, w]`.
    #[must_use]
    pub fn hermite() -> Self {
        Self {
            name: "hermite",
            m: [
                [1.0, 0.0, -3.0, 2.0],
                [0.0, 0.0, 3.0, -2.0],
                [0.0, 1.0, -2.0, 1.0],
                [0.0, 0.0, -1.0, 1.0],
            ],
            inv: [
                [1.0, 1.0, 0.0, 0.0],
                [0.0, 1.0, 1.0, 1.0],
                [0.0, 1.0, 0.0, 2.0],
                [0.0, 1.0, 0.0, 3.0],
            ],
        }
    }

    /// Bezier (Bernstein): geometry `[P0, P1, P2, P3]`.
    #[must_use]
    pub fn bezier() -> Self {
        let third = 1.0 / 3.0;
        Self {
            name: "bezier",
            m: [
                [1.0, -3.0, 3.0, -1.0],
                [0.0, 3.0, -6.0, 3.0],
                [0.0, 0.0, 3.0, -3.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
            inv: [
                [1.0, 1.0, 1.0, 1.0],
                [0.0, third, 2.0 * third, 1.0],
                [0.0, 0.0, third, 1.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
        }
    }

    /// Uniform Catmull-Rom: geometry `[P0, P1, P2, P3]`, the segment from `P1` to `P2`.
    #[must_use]
    pub fn catmull_rom() -> Self {
        Self {
            name: "catmull_rom",
            m: scaled(
                [
                    [0.0, -1.0, 2.0, -1.0],
                    [2.0, 0.0, -5.0, 3.0],
                    [0.0, 1.0, 4.0, -3.0],
                    [0.0, 0.0, -1.0, 1.0],
                ],
                0.5,
            ),
            inv: [
                [1.0, 1.0, 1.0, 1.0],
                [-1.0, 0.0, 1.0, 2.0],
                [1.0, 0.0, 1.0, 4.0],
                [1.0, 0.0, 1.0, 6.0],
            ],
        }
    }

    /// Uniform cubic B-spline: geometry `[P0, P1, P2, P3]` (approximating, C2).
    #[must_use]
    pub fn b_spline() -> Self {
        let third = 1.0 / 3.0;
        Self {
            name: "b_spline",
            m: scaled(
                [
                    [1.0, -3.0, 3.0, -1.0],
                    [4.0, 0.0, -6.0, 3.0],
                    [1.0, 3.0, 3.0, -3.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
                1.0 / 6.0,
            ),
            inv: [
                [1.0, 1.0, 1.0, 1.0],
                [-1.0, 0.0, 1.0, 2.0],
                [2.0 * third, -third, 2.0 * third, 11.0 * third],
                [0.0, 0.0, 0.0, 6.0],
            ],
        }
    }

    /// The basis called `"hermite"`, `"bezier"`, `"catmull_rom"` (or `"catmull-rom"`) or
    /// `"b_spline"` (or `"bspline"`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for any other name.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "hermite" => Ok(Self::hermite()),
            "bezier" => Ok(Self::bezier()),
            "catmull_rom" | "catmull-rom" | "catmullrom" => Ok(Self::catmull_rom()),
            "b_spline" | "bspline" | "b-spline" => Ok(Self::b_spline()),
            _ => Err(Error::InvalidArgument {
                what: "name",
                message: format!(
                    "expected 'hermite', 'bezier', 'catmull_rom' or 'b_spline', got {name:?}"
                ),
            }),
        }
    }

    /// The canonical name.
    #[must_use]
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// `M`, row `j` = the power coefficients (of `1, u, u², u³`) of geometry entry `j`.
    #[must_use]
    pub fn matrix(&self) -> [[Real; 4]; 4] {
        self.m
    }

    /// `M⁻¹`, from exact rational entries: row `i` = power `u^i` as a combination of the
    /// basis functions.
    #[must_use]
    pub fn inverse(&self) -> [[Real; 4]; 4] {
        self.inv
    }

    /// `G · M`: the power coefficients `[c0, c1, c2, c3]` of the segment.
    #[must_use]
    pub fn power_coefficients<V: CurveValue>(&self, g: &[V; 4]) -> [V; 4] {
        core::array::from_fn(|i| {
            g[0] * self.m[0][i] + g[1] * self.m[1][i] + g[2] * self.m[2][i] + g[3] * self.m[3][i]
        })
    }

    /// `G · M · T(u)`: the point at parameter `u`.
    #[must_use]
    pub fn eval<V: CurveValue>(&self, g: &[V; 4], u: Real) -> V {
        self.eval_derivative(g, u, 0)
    }

    /// `G · M · T⁽ᵒʳᵈᵉʳ⁾(u)`: derivative number `order` with respect to `u` (0 to 3; higher are 0).
    #[must_use]
    pub fn eval_derivative<V: CurveValue>(&self, g: &[V; 4], u: Real, order: usize) -> V {
        let [c0, c1, c2, c3] = self.power_coefficients(g);
        match order {
            0 => c0 + (c1 + (c2 + c3 * u) * u) * u,
            1 => c1 + (c2 * 2.0 + c3 * (3.0 * u)) * u,
            2 => c2 * 2.0 + c3 * (6.0 * u),
            3 => c3 * 6.0,
            _ => V::ZERO,
        }
    }

    /// `C = M_self · M_to⁻¹`: the geometry of the same segment in basis `to` is `G_to = G · C`,
    /// `G_to[j] = Σ_i G[i] C[i][j]`.
    #[must_use]
    pub fn conversion_to(&self, to: &BasisMatrix) -> [[Real; 4]; 4] {
        core::array::from_fn(|i| {
            core::array::from_fn(|j| (0..4).map(|k| self.m[i][k] * to.inv[k][j]).sum())
        })
    }

    /// The geometry, in basis `to`, of the segment whose geometry in this basis is `g`.
    #[must_use]
    pub fn convert<V: CurveValue>(&self, g: &[V; 4], to: &BasisMatrix) -> [V; 4] {
        let c = self.conversion_to(to);
        core::array::from_fn(|j| g[0] * c[0][j] + g[1] * c[1][j] + g[2] * c[2][j] + g[3] * c[3][j])
    }
}
