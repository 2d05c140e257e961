//! `marey demo`: the lecture's interpolation chapter, computed by the engine.

use std::io::Write;

use anyhow::Result;
use marey::f64::curve::{Curve, HermiteCurve};
use marey::f64::interp::{
    lerp, nlerp, nlerp_angular_velocity, slerp, slerp_angular_velocity, Path,
};
use marey::f64::{Quat, Vec3};

/// Rotation angle of a unit quaternion, in degrees, in [0, 360).
fn angle_deg(q: Quat) -> f64 {
    2.0 * q.xyz().length().atan2(q.w).to_degrees()
}

pub fn run(out: &mut impl Write) -> Result<()> {
    quiz(out)?;
    lerp_vs_slerp(out)?;
    hermite(out)?;
    Ok(())
}

/// The lecture's quiz: four quaternions `[cos(θ/2), sin(θ/2) n]`; which rotations are they?
fn quiz(out: &mut impl Write) -> Result<()> {
    writeln!(
        out,
        "== The lecture's quiz: q = [cos(θ/2), sin(θ/2) n] rotates by θ about n"
    )?;
    writeln!(out)?;
    let h = std::f64::consts::FRAC_1_SQRT_2;
    // (w, x, y, z) as the lecture writes them.
    let quiz = [
        ("[1, 0, 0, 0]", [1.0, 0.0, 0.0, 0.0]),
        ("[0, 0, 0, 1]", [0.0, 0.0, 0.0, 1.0]),
        ("[√2/2, 0, √2/2, 0]", [h, 0.0, h, 0.0]),
        ("[√2/2, -√2/2, 0, 0]", [h, -h, 0.0, 0.0]),
    ];
    writeln!(
        out,
        "| q = [w, x, y, z]      | axis n             | angle θ   | q (1, 2, 3) q⁻¹          |"
    )?;
    writeln!(
        out,
        "|-----------------------|--------------------|-----------|--------------------------|"
    )?;
    for (label, [w, x, y, z]) in quiz {
        let q = Quat::from_xyzw(x, y, z, w);
        let (axis, angle) = q.to_axis_angle();
        // Name the turn about a positive axis, with a signed angle, as the lecture does.
        let (axis, angle) = if axis.min_element() < 0.0 {
            (-axis, -angle)
        } else {
            (axis, angle)
        };
        let v = q * Vec3::new(1.0, 2.0, 3.0);
        let name = if angle.abs() < 1e-12 {
            "identity".to_string()
        } else {
            format!("{:+.0}°", angle.to_degrees())
        };
        let axis = if angle.abs() < 1e-12 {
            "any".to_string()
        } else {
            format!(
                "({:+.0}, {:+.0}, {:+.0})",
                axis.x + 0.0,
                axis.y + 0.0,
                axis.z + 0.0
            )
        };
        writeln!(
            out,
            "| {label:<21} | {axis:<18} | {name:<9} | ({:+.3}, {:+.3}, {:+.3}) |",
            v.x + 0.0,
            v.y + 0.0,
            v.z + 0.0
        )?;
    }
    let q = Quat::from_xyzw(0.0, h, 0.0, h);
    let v = Vec3::new(1.0, 2.0, 3.0);
    let same = ((q * v) - (-q * v)).length() < 1e-12;
    writeln!(
        out,
        "q and -q are the same rotation: -[√2/2, 0, √2/2, 0] sends (1, 2, 3) to the same point: {same}."
    )?;
    writeln!(out)?;
    Ok(())
}

/// Lerp, nlerp and slerp from the identity to 160° about z: only slerp turns at a constant rate.
fn lerp_vs_slerp(out: &mut impl Write) -> Result<()> {
    let total = 160.0_f64;
    let q0 = Quat::IDENTITY;
    let q1 = Quat::from_axis_angle(Vec3::Z, total.to_radians());
    writeln!(
        out,
        "== Lerp against slerp, from the identity to {total}° about z"
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "|   a  | |lerp| | nlerp angle | slerp angle | nlerp rate °/a | slerp rate °/a |"
    )?;
    writeln!(
        out,
        "|------|--------|-------------|-------------|----------------|----------------|"
    )?;
    let slerp_rate = slerp_angular_velocity(q0, q1, Path::Shortest)
        .length()
        .to_degrees();
    for i in 0..=10 {
        let a = i as f64 / 10.0;
        let l = lerp(q0, q1, a);
        let n = nlerp(q0, q1, a, Path::Shortest)?;
        let s = slerp(q0, q1, a, Path::Shortest);
        let n_rate = nlerp_angular_velocity(q0, q1, a, Path::Shortest)
            .length()
            .to_degrees();
        writeln!(
            out,
            "| {a:4.1} | {:6.4} | {:10.3}° | {:10.3}° | {n_rate:14.2} | {slerp_rate:14.2} |",
            l.length(),
            angle_deg(n),
            angle_deg(s),
        )?;
    }
    writeln!(
        out,
        "lerp leaves the unit sphere (|q| < 1: not a rotation); nlerp is a rotation but"
    )?;
    writeln!(
        out,
        "speeds up in the middle; slerp turns at a constant {slerp_rate:.0}° per unit of a."
    )?;
    writeln!(out)?;
    Ok(())
}

/// The lecture's piecewise cubic: keys p, q, r at uneven times a < b < c with one tangent per
/// key (the shared key's tangent w is the same on both sides, so the curve is C1).
fn hermite(out: &mut impl Write) -> Result<()> {
    let times = [0.0, 1.0, 3.0];
    let values = [0.0, 2.0, 1.0];
    let slopes = [0.0, 1.0, 0.0];
    let curve = HermiteCurve::from_slopes(&times, &values, &slopes)?;
    writeln!(out, "== A cubic Hermite curve over uneven keys")?;
    writeln!(out)?;
    writeln!(
        out,
        "keys (t, value, tangent per second): (0, 0, 0), (1, 2, 1), (3, 1, 0)"
    )?;
    writeln!(
        out,
        "on [t_k, t_k+1]: s = (t - t_k) / (t_k+1 - t_k), tangents scaled by the interval"
    )?;
    writeln!(out)?;
    writeln!(out, "|    t |   value | velocity | acceleration |")?;
    writeln!(out, "|------|---------|----------|--------------|")?;
    for i in 0..=12 {
        let t = i as f64 * 0.25;
        let key = if times.contains(&t) { " key" } else { "" };
        writeln!(
            out,
            "| {t:4.2} | {:7.4} | {:8.4} | {:12.4} |{key}",
            curve.value(t),
            curve.velocity(t),
            curve.acceleration(t)
        )?;
    }
    let left = curve.acceleration(1.0 - 1e-9);
    writeln!(
        out,
        "The velocity is continuous at the key t = 1 (C1); the acceleration jumps there, \
         from {left:.1} on the left to {:.1} on the right.",
        curve.acceleration(1.0)
    )?;
    Ok(())
}
