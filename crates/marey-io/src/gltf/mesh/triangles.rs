//! Triangles from the `indices` accessor (or `0, 1, 2, ...`) and the primitive's mode, strips
//! and fans converted as glTF 2.0 §3.7.2.1 gives them.

use gltf::json;
use json::accessor::Type;
use json::mesh::Mode;
use json::validation::Checked;

use super::{Reader, INDICES};
use crate::error::Result;
use crate::mesh::{Primitive, Topology};

impl Reader<'_, '_> {
    /// `prim.triangles` from the `indices` accessor (or `0, 1, 2, ...`) and the mode.
    pub(super) fn triangles(
        &mut self,
        prim: &mut Primitive,
        p: &json::mesh::Primitive,
        pptr: &str,
    ) -> Result<()> {
        let Checked::Valid(mode) = p.mode else {
            return Err(self.err(&format!("{pptr}/mode"), "unknown mode: expected 0 to 6"));
        };
        prim.topology = match mode {
            Mode::Triangles => Topology::Triangles,
            Mode::TriangleStrip => Topology::TriangleStrip,
            Mode::TriangleFan => Topology::TriangleFan,
            Mode::Points => Topology::Points,
            Mode::Lines => Topology::Lines,
            Mode::LineLoop => Topology::LineLoop,
            Mode::LineStrip => Topology::LineStrip,
        };
        let vc = prim.vertex_count;
        let iptr = format!("{pptr}/indices");
        let idx: Vec<u32> = match p.indices {
            Some(a) => {
                let v = self.read(a.value(), &iptr, Type::Scalar, INDICES, None)?;
                if let Some(k) = v.iter().position(|&i| i >= vc as f64) {
                    return Err(self.err(
                        &iptr,
                        format!(
                            "index {k} is {}: expected below the vertex count {vc}",
                            v[k]
                        ),
                    ));
                }
                v.into_iter().map(|i| i as u32).collect()
            }
            None => (0..vc as u32).collect(),
        };
        if !prim.topology.is_triangles() {
            return Ok(());
        }
        let n = idx.len();
        let what = if p.indices.is_some() {
            "indices"
        } else {
            "vertices"
        };
        let bad = match prim.topology {
            Topology::Triangles => !n.is_multiple_of(3),
            _ => n != 0 && n < 3,
        };
        if bad {
            let ptr = if p.indices.is_some() {
                iptr
            } else {
                format!("{pptr}/attributes")
            };
            return Err(self.err(
                &ptr,
                format!(
                    "{n} {what} for mode {}: expected {}",
                    prim.topology.name(),
                    if prim.topology == Topology::Triangles {
                        "a multiple of 3"
                    } else {
                        "0 or at least 3"
                    }
                ),
            ));
        }
        let nt = n.saturating_sub(2);
        prim.triangles = match prim.topology {
            Topology::Triangles => idx.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            // §3.7.2.1: p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}.
            Topology::TriangleStrip => (0..nt)
                .map(|i| [idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]])
                .collect(),
            // p_i = {v_{i+1}, v_{i+2}, v_0}.
            _ => (0..nt).map(|i| [idx[i + 1], idx[i + 2], idx[0]]).collect(),
        };
        Ok(())
    }
}
