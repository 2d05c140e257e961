//! Blending local poses: N-way weighted blends with per-joint masks, additive layers, cross-fades.
//!
//! All functions work joint by joint on local poses (`[Transform]`, one per joint) and write a
//! caller-owned output; lengths are checked first.
//!
//! **Weighted blend** ([`blend()`]). Joint `j` of layer `l` has the weight
//! `w_lj = layer.weight * mask[j]` (mask absent: 1); weights must be finite and non-negative.
//! With `W = Σ_l w_lj`, if `W < threshold` the rest pose joins with the weight `threshold - W`,
//! so that a joint no layer covers keeps its rest pose and weights fade smoothly into it.
//! Translations and scales are the weighted means `Σ w x / Σ w`. Rotations are the normalised
//! weighted sum of quaternions, each first flipped to the hemisphere of the running sum
//! (`q` and `-q` are one rotation; without the flip two close rotations could cancel out). Only
//! the ratios of weights matter.
//!
//! **Additive layers** ([`additive_delta`], [`add`]). A delta describes a pose relative to a
//! reference pose `ref` (a frame of the clip, or the skeleton's rest pose):
//! rotation `Δr = ref.r⁻¹ * pose.r` (so `pose.r = ref.r * Δr`: the delta turns in the joint's
//! own frame), translation `Δt = pose.t - ref.t`, scale `Δs = pose.s / ref.s` componentwise (1
//! where `ref.s` is 0). Adding it to a base pose with weight `w` (times the mask) gives
//! `r = base.r * Δr^w` (`Δr^w` turns by `w` times `Δr`'s angle about its axis: negative `w`
//! subtracts), `t = base.t + w Δt`, `s = base.s * (1 + w (Δs - 1))`. A delta of a pose against
//! itself is the identity and adds nothing.
//!
//! **Cross-fade** ([`cross_fade`]): from one pose to another over `duration` seconds, the
//! two-layer blend with weights `1 - u` and `u`, `u = clamp(elapsed / duration, 0, 1)`.
//!
//! ```
//! use marey::f64::anim::*;
//! use marey::f64::{Quat, Vec3};
//! let a = [Transform::from_trs(Vec3::ZERO, Quat::IDENTITY, Vec3::ONE)];
//! let b = [Transform::from_trs(Vec3::X, Quat::from_rotation_z(1.0), Vec3::ONE)];
//! let mut out = [Transform::IDENTITY];
//! let layers = [Layer::new(&a, 1.0), Layer::new(&b, 3.0)];
//! blend(&layers, &a, 0.1, &mut out).unwrap();
//! assert!((out[0].translation - Vec3::new(0.75, 0.0, 0.0)).length() < 1e-12);
//! ```

use super::super::prelude::*;
use super::Transform;

/// One input of [`blend()`] or [`add`]: a pose, a weight, and optionally one weight per joint.
#[derive(Clone, Copy, Debug)]
pub struct Layer<'a> {
    /// The local pose (or, for [`add`], the delta pose), one transform per joint.
    pub pose: &'a [Transform],
    /// The layer's weight (finite; non-negative for [`blend()`]).
    pub weight: Real,
    /// Per-joint weights multiplying `weight` (finite, non-negative), or `None` for all 1.
    pub mask: Option<&'a [Real]>,
}

impl<'a> Layer<'a> {
    /// A layer without a mask.
    #[must_use]
    pub fn new(pose: &'a [Transform], weight: Real) -> Layer<'a> {
        Layer {
            pose,
            weight,
            mask: None,
        }
    }

    /// The same layer with a per-joint mask.
    #[must_use]
    pub fn with_mask(mut self, mask: &'a [Real]) -> Layer<'a> {
        self.mask = Some(mask);
        self
    }
}

fn check_layers(layers: &[Layer], n: usize, signed: bool) -> Result<()> {
    for (l, layer) in layers.iter().enumerate() {
        check_len("pose", layer.pose.len(), n, false)?;
        check_finite("weight", &[layer.weight]).map_err(|_| Error::NonFinite {
            what: "weight",
            index: l,
            value: wide(layer.weight),
        })?;
        if !signed && layer.weight < 0.0 {
            return Err(Error::InvalidArgument {
                what: "weight",
                message: format!("layer {l} has the negative weight {}", layer.weight),
            });
        }
        if let Some(mask) = layer.mask {
            check_len("mask", mask.len(), n, false)?;
            check_finite("mask", mask)?;
            if let Some(j) = mask.iter().position(|&m| m < 0.0) {
                return Err(Error::InvalidArgument {
                    what: "mask",
                    message: format!(
                        "layer {l} has the negative weight {} for joint {j}",
                        mask[j]
                    ),
                });
            }
        }
    }
    Ok(())
}

/// Weighted sums of one joint's transforms.
struct Accumulator {
    t: Vec3,
    r: Quat,
    s: Vec3,
    total: Real,
}

impl Default for Accumulator {
    fn default() -> Self {
        Accumulator {
            t: Vec3::ZERO,
            r: Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
            s: Vec3::ZERO,
            total: 0.0,
        }
    }
}

impl Accumulator {
    #[inline(always)]
    fn add(&mut self, x: &Transform, w: Real) {
        self.t += x.translation * w;
        self.s += x.scale * w;
        // Into the hemisphere of the running sum.
        let wr = if self.r.dot(x.rotation) < 0.0 { -w } else { w };
        self.r += x.rotation * wr;
        self.total += w;
    }
}

/// The weighted blend of `layers` (see the module doc), with `rest` blended in where a joint's
/// total weight is below `threshold`; into `out`.
///
/// # Errors
/// [`Error::Length`] unless every pose, mask, `rest` and `out` have the same length;
/// [`Error::NonFinite`] / [`Error::InvalidArgument`] for a non-finite or negative weight or mask
/// entry, or a `threshold` that is not finite and positive.
pub fn blend(
    layers: &[Layer],
    rest: &[Transform],
    threshold: Real,
    out: &mut [Transform],
) -> Result<()> {
    let n = out.len();
    check_len("rest", rest.len(), n, false)?;
    check_layers(layers, n, false)?;
    if !(threshold > 0.0 && threshold.is_finite()) {
        return Err(Error::InvalidArgument {
            what: "threshold",
            message: format!("expected a finite positive number, got {threshold}"),
        });
    }
    for j in 0..n {
        let mut acc = Accumulator::default();
        for layer in layers {
            let w = layer.weight * layer.mask.map_or(1.0, |m| m[j]);
            if w > 0.0 {
                acc.add(&layer.pose[j], w);
            }
        }
        if acc.total < threshold {
            acc.add(&rest[j], threshold - acc.total);
        }
        out[j] = Transform {
            rotation: acc.r.normalize(),
            translation: acc.t / acc.total,
            scale: acc.s / acc.total,
        };
    }
    Ok(())
}

/// The delta of `pose` against `reference` (see the module doc), into `out`.
///
/// # Errors
/// [`Error::Length`] unless the three have the same length.
pub fn additive_delta(
    reference: &[Transform],
    pose: &[Transform],
    out: &mut [Transform],
) -> Result<()> {
    check_len("reference", reference.len(), out.len(), false)?;
    check_len("pose", pose.len(), out.len(), false)?;
    for ((o, r), p) in out.iter_mut().zip(reference).zip(pose) {
        let ratio = |p: Real, r: Real| if r == 0.0 { 1.0 } else { p / r };
        *o = Transform {
            rotation: (r.rotation.conjugate() * p.rotation).normalize(),
            translation: p.translation - r.translation,
            scale: Vec3::new(
                ratio(p.scale.x, r.scale.x),
                ratio(p.scale.y, r.scale.y),
                ratio(p.scale.z, r.scale.z),
            ),
        };
    }
    Ok(())
}

/// `q^w` for a unit quaternion: the same axis, `w` times the angle (taken on the short arc).
fn power(q: Quat, w: Real) -> Quat {
    if w == 1.0 {
        return q;
    }
    let q = if q.w < 0.0 { -q } else { q };
    let v = Vec3::new(q.x, q.y, q.z);
    let sin_half = v.length();
    if sin_half == 0.0 {
        return Quat::IDENTITY;
    }
    let half = sin_half.atan2(q.w);
    let (s, c) = (w * half).sin_cos();
    let v = v * (s / sin_half);
    Quat::from_xyzw(v.x, v.y, v.z, c)
}

/// Adds the delta `layers` (poses made by [`additive_delta`]) to the pose in `out`, in place, one
/// after the other, each with its weight times its mask (see the module doc).
///
/// # Errors
/// [`Error::Length`] unless every delta and mask has `out.len()` items; [`Error::NonFinite`] /
/// [`Error::InvalidArgument`] for a non-finite weight or a non-finite or negative mask entry.
pub fn add(layers: &[Layer], out: &mut [Transform]) -> Result<()> {
    let n = out.len();
    check_layers(layers, n, true)?;
    for layer in layers {
        for (j, (o, d)) in out.iter_mut().zip(layer.pose).enumerate() {
            let w = layer.weight * layer.mask.map_or(1.0, |m| m[j]);
            if w == 0.0 {
                continue;
            }
            o.rotation = (o.rotation * power(d.rotation, w)).normalize();
            o.translation += d.translation * w;
            o.scale *= Vec3::ONE + (d.scale - Vec3::ONE) * w;
        }
    }
    Ok(())
}

/// Cross-fades from pose `from` to pose `to`: `u = clamp(elapsed / duration, 0, 1)` (1 for a
/// duration that is not positive), then the blend of `from` with weight `1 - u` and `to` with
/// weight `u`; returns `u`. At `u = 0` the result is `from` and at `u = 1` it is `to`, exactly.
///
/// # Errors
/// [`Error::Length`] unless the three have the same length; [`Error::NonFinite`] for a
/// non-finite `elapsed` or `duration`.
pub fn cross_fade(
    from: &[Transform],
    to: &[Transform],
    elapsed: Real,
    duration: Real,
    out: &mut [Transform],
) -> Result<Real> {
    check_len("from", from.len(), out.len(), false)?;
    check_len("to", to.len(), out.len(), false)?;
    check_finite("elapsed", &[elapsed])?;
    check_finite("duration", &[duration])?;
    let u = if duration > 0.0 {
        (elapsed / duration).clamp(0.0, 1.0)
    } else {
        1.0
    };
    if u == 0.0 {
        out.copy_from_slice(from);
    } else if u == 1.0 {
        out.copy_from_slice(to);
    } else {
        blend(
            &[Layer::new(from, 1.0 - u), Layer::new(to, u)],
            from,
            Real::MIN_POSITIVE,
            out,
        )?;
    }
    Ok(u)
}
