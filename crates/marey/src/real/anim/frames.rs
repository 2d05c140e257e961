//! [`frame_times`]: the one rule for sampling a clip at a frame rate (resampling, baking,
//! exporting frames, world positions per frame).

use super::super::prelude::*;

/// The frame times from `t0` to `t1` at `rate` frames per second: `t0 + f / rate` for
/// `f = 0, 1, ...` (a division, so that 10 fps gives 0.6 and not `6 * 0.1 =
/// 0.6000000000000001`; a rate within 1e-9 of a whole number is taken as that number), then
/// `t1` itself as the last frame, so that the end of the clip is never cut off.
///
/// Key times are saved as single-precision floats (glTF), and a clip read from such a file ends
/// on an f32 time (Fox's Survey: 82/24 s is 3.4166666666666665 in f64, its last key
/// 3.4166667461395264): a frame is left out where it would fall on `t1` or within a thousandth
/// of a frame before it, or where it would be equal in f32 to `t1` or to the frame before it,
/// so that no two frames collide when written. `t1 <= t0` gives `[t0]`; a rate that is not
/// positive and finite gives `[t0, t1]` (`[t0]` when they are equal): callers check rates.
#[must_use]
pub fn frame_times(t0: Real, t1: Real, rate: Real) -> Vec<Real> {
    // A no-op cast in the f32 build.
    #[allow(clippy::unnecessary_cast)]
    let same_f32 = |a: Real, b: Real| a as f32 == b as f32;
    let rate = if (rate - rate.round()).abs() <= 1e-9 * rate {
        rate.round()
    } else {
        rate
    };
    if t1.partial_cmp(&t0) != Some(core::cmp::Ordering::Greater) {
        return vec![t0];
    }
    if !(rate > 0.0 && rate.is_finite()) {
        return vec![t0, t1];
    }
    let near_end = |t: Real| t >= t1 || (t1 - t) * rate < 1e-3 || same_f32(t, t1);
    let n = ((t1 - t0) * rate + 1e-3).floor().max(0.0) as usize;
    let mut times: Vec<Real> = Vec::with_capacity(n + 2);
    times.push(t0);
    for f in 1..=n {
        let t = t0 + f as Real / rate;
        if near_end(t) {
            break;
        }
        if !times.last().is_some_and(|&p| same_f32(p, t)) {
            times.push(t);
        }
    }
    if times.last().is_some_and(|&t| t < t1) {
        times.push(t1);
    }
    times
}

#[cfg(test)]
// The casts to f32 are no-ops in the f32 build.
#[allow(clippy::unnecessary_cast)]
mod tests {
    use super::*;

    #[test]
    fn whole_frames_then_the_end() {
        // The literals are f64 times; the f32 build checks the f32 collisions below.
        if core::mem::size_of::<Real>() == 4 {
            return;
        }
        // Fox's Walk, 0.7083 s, at 10 fps: 0 to 0.7, then the end (not cut at 0.7).
        let end = f64::from(0.708_333_3_f32) as Real;
        let t = frame_times(0.0, end, 10.0);
        assert_eq!(t.len(), 9);
        assert_eq!(t[6], 0.6);
        assert_eq!(t[7], 0.7);
        assert_eq!(t[8], end);
        // An end a hair past a whole frame (an f32 duration) ends on the end, once.
        let t = frame_times(0.0, 2.000_000_1, 2.0);
        assert_eq!(t, [0.0, 0.5, 1.0, 1.5, 2.000_000_1]);
        // And a hair short of one.
        let t = frame_times(0.0, 1.999_999_9, 2.0);
        assert_eq!(t, [0.0, 0.5, 1.0, 1.5, 1.999_999_9]);
        // A rate of 1 / (1 / 30) is 30.
        let t = frame_times(0.0, 1.0, 1.0 / (1.0 / 30.0));
        assert_eq!(t[3], 0.1);
        assert_eq!(t.len(), 31);
        assert_eq!(frame_times(1.0, 1.0, 30.0), [1.0]);
        assert_eq!(frame_times(0.0, 1.0, Real::NAN), [0.0, 1.0]);
    }

    #[test]
    fn no_two_frames_equal_in_f32() {
        // Survey's end is an f32 time 8e-8 past 82/24: the last whole frame is dropped.
        let end = f64::from(3.416_666_7_f32) as Real;
        let t = frame_times(0.0, end, 24.0);
        assert_eq!(t.len(), 83);
        assert_eq!(*t.last().unwrap(), end);
        for w in t.windows(2) {
            assert!((w[0] as f32) < (w[1] as f32), "{w:?}");
        }
        // A rate too high for f32 near 1000 s.
        let t = frame_times(1000.0, 1000.001, 1e7);
        for w in t.windows(2) {
            assert!((w[0] as f32) < (w[1] as f32), "{w:?}");
        }
    }
}
