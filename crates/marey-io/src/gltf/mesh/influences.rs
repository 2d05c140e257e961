//! Joint influences: every `JOINTS_n`/`WEIGHTS_n` set side by side, weights normalised (and
//! reported), joint indices checked against the skins that draw the mesh.

use std::collections::BTreeMap;
use std::path::Path;

use gltf::json;
use json::accessor::Type;
use marey::f64::anim::Skin;

use super::{Reader, JOINTS, JOINTS_U32, WEIGHTS};
use crate::error::{Error, Result};
use crate::mesh::{Influences, Mesh, Primitive, WEIGHT_SUM_TOLERANCE};
use crate::scene::MeshInstance;

impl Reader<'_, '_> {
    /// Every `JOINTS_n`/`WEIGHTS_n` set into `prim.influences`, weights normalised; `JOINTS_0`
    /// and `WEIGHTS_0` as stored into `prim.joints` and `prim.weights`.
    pub(super) fn influences(
        &mut self,
        prim: &mut Primitive,
        joints: &BTreeMap<u32, json::Index<json::Accessor>>,
        weights: &BTreeMap<u32, json::Index<json::Accessor>>,
        aptr: &str,
    ) -> Result<()> {
        let vc = prim.vertex_count;
        for (set, other, (name, missing)) in [
            (joints, weights, ("JOINTS", "WEIGHTS")),
            (weights, joints, ("WEIGHTS", "JOINTS")),
        ] {
            for (k, &n) in set.keys().enumerate() {
                if n as usize != k {
                    return Err(self.err(
                        &format!("{aptr}/{name}_{n}"),
                        format!("{name}_{n} without {name}_{k}: sets must be numbered from 0 without gaps"),
                    ));
                }
                if !other.contains_key(&n) {
                    return Err(self.err(
                        &format!("{aptr}/{name}_{n}"),
                        format!("{name}_{n} without {missing}_{n}"),
                    ));
                }
            }
        }
        let sets = joints.len();
        if sets == 0 {
            return Ok(());
        }
        let k = 4 * sets;
        let mut inf = Influences {
            per_vertex: k,
            joints: vec![0; vc * k],
            weights: vec![0.0; vc * k],
        };
        for s in 0..sets as u32 {
            let jptr = format!("{aptr}/JOINTS_{s}");
            let wptr = format!("{aptr}/WEIGHTS_{s}");
            let ja = joints[&s].value();
            let j = self.read(ja, &jptr, Type::Vec4, JOINTS_U32, Some(vc))?;
            if self
                .read_format(ja)
                .is_some_and(|c| !JOINTS.iter().any(|f| f.0 == c))
            {
                self.warnings.push(format!(
                    "{}: {jptr}: UNSIGNED_INT joint indices (glTF 2.0 allows UNSIGNED_BYTE and \
                     UNSIGNED_SHORT); accepted",
                    self.path.display()
                ));
            }
            let w = self.read(weights[&s].value(), &wptr, Type::Vec4, WEIGHTS, Some(vc))?;
            if let Some(i) = w.iter().position(|&x| x < 0.0) {
                return Err(self.err(
                    &wptr,
                    format!(
                        "vertex {} has the weight {}: weights must not be negative",
                        i / 4,
                        w[i]
                    ),
                ));
            }
            let s = s as usize;
            for v in 0..vc {
                for c in 0..4 {
                    inf.joints[v * k + 4 * s + c] = j[4 * v + c] as u32;
                    inf.weights[v * k + 4 * s + c] = w[4 * v + c];
                }
            }
            if s == 0 {
                prim.joints = j
                    .chunks_exact(4)
                    .map(|c| [c[0] as u32, c[1] as u32, c[2] as u32, c[3] as u32])
                    .collect();
                prim.weights = w
                    .chunks_exact(4)
                    .map(|c| [c[0], c[1], c[2], c[3]])
                    .collect();
            }
        }
        prim.influences = inf;
        Ok(())
    }
}

/// Normalises each vertex's weights to sum 1 (a vertex summing to 0 gets weight 1 on its first
/// joint), reporting the vertices whose stored sum was off.
pub(super) fn normalise(prim: &mut Primitive, ptr: &str, file: &str, warnings: &mut Vec<String>) {
    let k = prim.influences.per_vertex;
    if k == 0 {
        return;
    }
    let (mut off, mut zero, mut worst) = (0usize, 0usize, (1.0f64, 0usize));
    for (v, w) in prim.influences.weights.chunks_exact_mut(k).enumerate() {
        let sum: f64 = w.iter().sum();
        if (sum - 1.0).abs() > WEIGHT_SUM_TOLERANCE {
            off += 1;
            if (sum - 1.0).abs() > (worst.0 - 1.0).abs() {
                worst = (sum, v);
            }
        }
        if sum > 0.0 {
            w.iter_mut().for_each(|x| *x /= sum);
        } else {
            zero += 1;
            w[0] = 1.0;
        }
    }
    if off > 0 {
        let zeros = if zero > 0 {
            format!("; {zero} of them sum to 0 and are bound to their first joint")
        } else {
            String::new()
        };
        warnings.push(format!(
            "{file}: {ptr}: {off} of {} vertices have weights that do not sum to 1 (worst: vertex {} \
             sums to {:.6}){zeros}; normalised",
            prim.vertex_count, worst.1, worst.0
        ));
    }
}

/// Checks the joint indices of skinned primitives against the skins they are drawn with: an
/// index with a non-zero weight past the skin's joints is an error; one with zero weight is
/// replaced by 0 (reported).
pub(crate) fn check_joints(
    path: &Path,
    meshes: &mut [Mesh],
    instances: &[MeshInstance],
    skins: &[Skin],
    file: &str,
    warnings: &mut Vec<String>,
) -> Result<()> {
    for inst in instances {
        let (Some(si), Some(mesh)) = (inst.skin, meshes.get_mut(inst.mesh)) else {
            continue;
        };
        let Some(skin) = skins.get(si) else { continue };
        let nj = skin.joints().len();
        for (pi, p) in mesh.primitives.iter_mut().enumerate() {
            let k = p.influences.per_vertex;
            let mut fixed = 0;
            let inf = &mut p.influences;
            for (i, (j, &w)) in inf.joints.iter_mut().zip(&inf.weights).enumerate() {
                if (*j as usize) < nj {
                    continue;
                }
                if w != 0.0 {
                    return Err(Error::gltf(
                        path,
                        format!("/meshes/{}/primitives/{pi}/attributes/JOINTS_{}", inst.mesh, i % k / 4),
                        format!(
                            "vertex {} uses joint {j} with weight {w}, but skin {si} (of node {}) has {nj} joints",
                            i / k,
                            inst.node
                        ),
                    ));
                }
                *j = 0;
                fixed += 1;
            }
            if fixed > 0 {
                for (j, x) in p
                    .joints
                    .iter_mut()
                    .flatten()
                    .zip(p.weights.iter().flatten())
                {
                    if *j as usize >= nj && *x == 0.0 {
                        *j = 0;
                    }
                }
                warnings.push(format!(
                    "{file}: /meshes/{}/primitives/{pi}: {fixed} zero-weight influences name joints past \
                     skin {si}'s {nj}; set to joint 0",
                    inst.mesh
                ));
            }
        }
    }
    Ok(())
}
