//! [`Playback`]: from playback time (a clock that runs on) to clip time (inside the clip).

use super::super::prelude::*;

/// What happens when playback runs past either end of a clip.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Looping {
    /// Hold the last (or, before 0, the first) pose.
    #[default]
    Clamp,
    /// Start again from 0: clip time is playback time modulo the duration.
    Repeat,
    /// Play forwards, then backwards, then forwards...: a period of twice the duration.
    PingPong,
}

/// How a clip is played: speed and looping. `clip_time = map(speed * playback_time)` on
/// `[0, duration]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Playback {
    /// Clip seconds per playback second; 1 is real time, negative plays backwards.
    pub speed: Real,
    /// What to do past the ends.
    pub looping: Looping,
}

impl Default for Playback {
    fn default() -> Self {
        Playback {
            speed: 1.0,
            looping: Looping::Clamp,
        }
    }
}

impl Playback {
    /// The clip time, in `[0, duration]`, for playback time `time` (seconds since the start).
    ///
    /// `Clamp` clamps `speed * time` to `[0, duration]`. `Repeat` wraps it into `[0, duration)`
    /// (so the end time maps to 0: a looping clip's last key should equal its first).
    /// `PingPong` reflects it: `u = (speed * time) mod 2 duration`, then `u` or `2 duration - u`.
    /// A zero (or non-positive, non-finite) duration gives 0; a non-finite time gives NaN.
    #[must_use]
    pub fn clip_time(&self, time: Real, duration: Real) -> Real {
        let u = self.speed * time;
        if !u.is_finite() {
            return Real::NAN;
        }
        if duration.is_nan() || duration <= 0.0 || duration.is_infinite() {
            return 0.0;
        }
        match self.looping {
            Looping::Clamp => u.clamp(0.0, duration),
            Looping::Repeat => {
                let r = u.rem_euclid(duration);
                // rem_euclid may round up to the modulus itself for tiny negative u.
                if r >= duration {
                    0.0
                } else {
                    r
                }
            }
            Looping::PingPong => {
                let r = u.rem_euclid(2.0 * duration);
                if r > duration {
                    (2.0 * duration - r).max(0.0)
                } else {
                    r
                }
            }
        }
    }
}
