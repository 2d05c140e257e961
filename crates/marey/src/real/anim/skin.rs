//! Skins: the joints a mesh is bound to, their inverse bind matrices, and the skinning matrices.

use super::super::prelude::*;
use super::Skeleton;

/// An editable skin, as glTF stores one: joints by raw index and one inverse bind matrix each
/// (empty: all identity, glTF's default).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawSkin {
    /// The skin's name (may be empty).
    pub name: String,
    /// Raw joint indices (glTF node indices), in the order the mesh's `JOINTS_0` refers to.
    pub joints: Vec<usize>,
    /// The inverse of each joint's model matrix at bind time, or empty for identities.
    pub inverse_bind_matrices: Vec<Mat4>,
}

/// A validated skin over a [`Skeleton`]: runtime joint indices and inverse bind matrices.
#[derive(Clone, Debug, PartialEq)]
pub struct Skin {
    name: String,
    joints: Vec<usize>,
    inverse_bind: Vec<Mat4>,
}

impl Skin {
    /// Builds the skin of `raw` for `skeleton`.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for a joint the skeleton lacks or listed twice;
    /// [`Error::Length`] if `inverse_bind_matrices` is neither empty nor one per joint;
    /// [`Error::NonFinite`] for a non-finite matrix entry (index = the joint's position in the skin).
    pub fn from_raw(raw: &RawSkin, skeleton: &Skeleton) -> Result<Skin> {
        let mut seen = vec![false; skeleton.num_joints()];
        let mut joints = Vec::with_capacity(raw.joints.len());
        for &r in &raw.joints {
            let j = skeleton
                .from_raw_index(r)
                .ok_or_else(|| Error::InvalidArgument {
                    what: "joints",
                    message: format!("skin lists joint {r}, which is not in the skeleton"),
                })?;
            if std::mem::replace(&mut seen[j], true) {
                return Err(Error::InvalidArgument {
                    what: "joints",
                    message: format!("skin lists joint {r} twice"),
                });
            }
            joints.push(j);
        }
        let inverse_bind = if raw.inverse_bind_matrices.is_empty() {
            vec![Mat4::IDENTITY; joints.len()]
        } else {
            check_len(
                "inverse_bind_matrices",
                raw.inverse_bind_matrices.len(),
                joints.len(),
                false,
            )?;
            for (k, m) in raw.inverse_bind_matrices.iter().enumerate() {
                if !m.is_finite() {
                    return Err(Error::NonFinite {
                        what: "inverse_bind_matrices",
                        index: k,
                        value: wide(
                            m.to_cols_array()
                                .into_iter()
                                .find(|v| !v.is_finite())
                                .unwrap_or(0.0),
                        ),
                    });
                }
            }
            raw.inverse_bind_matrices.clone()
        };
        Ok(Skin {
            name: raw.name.clone(),
            joints,
            inverse_bind,
        })
    }

    /// The skin's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The runtime joint index of each skin joint.
    #[must_use]
    pub fn joints(&self) -> &[usize] {
        &self.joints
    }

    /// The inverse bind matrix of each skin joint.
    #[must_use]
    pub fn inverse_bind_matrices(&self) -> &[Mat4] {
        &self.inverse_bind
    }

    /// The bind pose: each skin joint's model matrix at bind time, the inverse of its inverse
    /// bind matrix (a singular one gives non-finite entries).
    #[must_use]
    pub fn bind_pose(&self) -> Vec<Mat4> {
        self.inverse_bind.iter().map(Mat4::inverse).collect()
    }

    /// Skinning matrices `out[k] = models[joints[k]] * inverse_bind[k]`, from the model matrices
    /// of all joints of the skeleton (as [`local_to_model`](super::local_to_model) gives them).
    ///
    /// # Errors
    /// [`Error::Length`] if `out` does not have one item per skin joint, or `models` is too short
    /// for the skin's joints.
    pub fn skinning_matrices(&self, models: &[Mat4], out: &mut [Mat4]) -> Result<()> {
        check_len("out", out.len(), self.joints.len(), false)?;
        let needed = self.joints.iter().max().map_or(0, |m| m + 1);
        if models.len() < needed {
            return Err(Error::Length {
                what: "models",
                expected: format!("at least {needed}"),
                found: models.len(),
            });
        }
        for ((o, &j), ib) in out.iter_mut().zip(&self.joints).zip(&self.inverse_bind) {
            *o = models[j] * *ib;
        }
        Ok(())
    }
}
