//! The benchmark chains and targets, public so that every comparison (criterion benches, the
//! Python scripts against ikpy and three.js) solves exactly the same problems.
//!
//! **The chain of `n` links** ([`bench_chain`]): `n + 1` joints `link0 … link{n}` in a line;
//! `link0` at the origin, each `link{i}` (i ≥ 1) translated by `(0, 1, 0)` from its parent (unit
//! links along +y), all rest rotations the identity. Joints `link0 … link{n-1}` are hinges with
//! angles in `[-π/2, π/2]` about **z for even i, x for odd i** (`link0` about z, `link1` about x,
//! `link2` about z, ...); the tip `link{n}` carries no limit (its rotation does not move its
//! origin). The target is the tip's origin.
//!
//! **The targets** ([`bench_targets`]): for each target, draw every hinge angle uniformly in its
//! range with [`SplitMix64`] (`angle = -π/2 + π u`, `u = rng.unit()`, joints in order
//! `link0 … link{n-1}`), and take the tip's position by forward kinematics: every target is
//! reachable within the limits.

use super::super::anim::{RawJoint, RawSkeleton, Skeleton};
use super::super::prelude::*;
use super::{Chain, JointLimit};

/// SplitMix64 (Steele, Lea and Flood 2014), the seeded generator of the benchmark targets:
/// `state += 0x9E3779B97F4A7C15; z = state; z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9;
/// z = (z ^ (z >> 27)) * 0x94D049BB133111EB; z ^ (z >> 31)` (wrapping arithmetic).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator with this seed.
    #[must_use]
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `[0, 1)`: the top 53 bits over 2⁵³ (computed in f64, then rounded to
    /// [`Real`]).
    pub fn unit(&mut self) -> Real {
        ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) as Real
    }
}

/// The hinge axis of benchmark joint `i`: z for even `i`, x for odd.
#[must_use]
pub fn bench_axis(i: usize) -> Vec3 {
    if i.is_multiple_of(2) {
        Vec3::Z
    } else {
        Vec3::X
    }
}

/// The benchmark skeleton and chain of `n_links` unit links (module docs): `n_links + 1` joints,
/// the chain from `link0` to `link{n_links}` with its hinge limits.
///
/// # Errors
/// [`Error::InvalidArgument`] `"n_links"` for 0 or more than 10000 links.
pub fn bench_chain(n_links: usize) -> Result<(Skeleton, Chain)> {
    if n_links == 0 || n_links > 10_000 {
        return Err(Error::InvalidArgument {
            what: "n_links",
            message: format!("expected 1 to 10000 links, got {n_links}"),
        });
    }
    let mut raw = RawSkeleton::default();
    for i in 0..=n_links {
        let mut joint = RawJoint::new(format!("link{i}"));
        if i > 0 {
            joint = joint.with_translation(Vec3::Y);
        }
        if i < n_links {
            joint = joint.with_children(vec![i + 1]);
        }
        raw.joints.push(joint);
    }
    let (skeleton, _) = Skeleton::from_raw(&raw)?;
    let half = consts::FRAC_PI_2;
    let limits: Vec<JointLimit> = (0..=n_links)
        .map(|i| {
            if i < n_links {
                JointLimit::hinge(bench_axis(i), -half, half)
            } else {
                JointLimit::Free
            }
        })
        .collect();
    let chain = Chain::new(&skeleton, 0, n_links)?.with_limits(&limits)?;
    Ok((skeleton, chain))
}

/// `count` reachable targets for the benchmark chain of `n_links` links (module docs), from
/// [`SplitMix64::new(seed)`](SplitMix64::new).
///
/// # Errors
/// As [`bench_chain`].
pub fn bench_targets(n_links: usize, count: usize, seed: u64) -> Result<Vec<Vec3>> {
    bench_chain(n_links)?;
    let mut rng = SplitMix64::new(seed);
    let mut targets = Vec::with_capacity(count);
    for _ in 0..count {
        let mut frame = Quat::IDENTITY;
        let mut position = Vec3::ZERO;
        for i in 0..n_links {
            let angle = -consts::FRAC_PI_2 + consts::PI * rng.unit();
            frame *= Quat::from_axis_angle(bench_axis(i), angle);
            position += frame * Vec3::Y;
        }
        targets.push(position);
    }
    Ok(targets)
}
