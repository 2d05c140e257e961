//! The keyframe core shared by every keyframe curve: key times, checked once, and the lookup of
//! the segment that holds a time.

use super::super::super::prelude::*;
use super::Interval;

/// Key times: finite, strictly increasing, at least as many as the curve kind needs.
///
/// The invariant is established once, by [`Keys::new`]; lookups never re-check it.
#[derive(Debug, Clone, PartialEq)]
pub struct Keys {
    times: Vec<Real>,
}

/// Where a time falls relative to the keys; returned by [`Keys::locate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// Before the first key.
    Before,
    /// Exactly at key `k`.
    Exact(usize),
    /// Strictly between keys `i` and `i + 1`, at local parameter `s` in `(0, 1)`.
    Between(usize, Real),
    /// After the last key.
    After,
}

impl Keys {
    /// Checks and stores the key times.
    ///
    /// `what` names the argument in errors (usually `"times"`); `needed` is the minimum number of
    /// keys the curve kind needs.
    ///
    /// # Errors
    ///
    /// [`Error::TooFewKeys`] if fewer than `needed` times; [`Error::NonFinite`] naming the index
    /// and value of the first time that is NaN or infinite; [`Error::NotIncreasing`] naming the
    /// first time that is not greater than its predecessor.
    pub fn new(what: &'static str, times: &[Real], needed: usize) -> Result<Self> {
        if times.len() < needed {
            return Err(Error::TooFewKeys {
                what,
                needed,
                found: times.len(),
            });
        }
        check_finite(what, times)?;
        for (i, w) in times.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(Error::NotIncreasing {
                    what,
                    index: i + 1,
                    previous: wide(w[0]),
                    value: wide(w[1]),
                });
            }
        }
        Ok(Self {
            times: times.to_vec(),
        })
    }

    /// The key times.
    #[must_use]
    pub fn times(&self) -> &[Real] {
        &self.times
    }

    /// The number of keys.
    #[must_use]
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false: a `Keys` holds at least one key.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// First to last key time.
    #[must_use]
    pub fn domain(&self) -> Interval {
        Interval::new(self.times[0], self.times[self.times.len() - 1])
    }

    /// Where `t` falls: before, exactly at a key, between two keys (with the local parameter), or
    /// after. A NaN `t` is reported as [`Segment::Before`].
    #[must_use]
    pub fn locate(&self, t: Real) -> Segment {
        let ts = &self.times;
        let n = ts.len();
        // NaN compares false everywhere: treat it as before (callers check finiteness).
        if t.is_nan() || t < ts[0] {
            return Segment::Before;
        }
        if t > ts[n - 1] {
            return Segment::After;
        }
        // First index with ts[i] > t, minus one: ts[i] <= t < ts[i+1].
        let i = ts.partition_point(|&x| x <= t) - 1;
        if ts[i] == t {
            Segment::Exact(i)
        } else {
            Segment::Between(i, (t - ts[i]) / (ts[i + 1] - ts[i]))
        }
    }

    /// The index `i` of the segment `[t_i, t_{i+1}]` that evaluates time `t`, for curves with at
    /// least two keys: `t_i <= t < t_{i+1}`, with times at or after the last key in the last
    /// segment and times before the first in the first.
    #[must_use]
    pub fn segment(&self, t: Real) -> usize {
        let ts = &self.times;
        let n = ts.len();
        if n < 2 {
            return 0;
        }
        // Search the interior keys only, so the result is clamped to 0..=n-2.
        ts[1..n - 1].partition_point(|&x| x <= t)
    }

    /// A cursor positioned at the first segment.
    #[must_use]
    pub fn cursor(&self) -> Cursor {
        Cursor { seg: 0 }
    }
}

/// A remembered segment, for playback: looking up a time at or just after the previous one costs
/// O(1); any other time falls back to a binary search.
///
/// ```
/// use marey::f64::curve::Keys;
/// let keys = Keys::new("times", &[0.0, 1.0, 2.0, 4.0], 2).unwrap();
/// let mut cur = keys.cursor();
/// let segs: Vec<usize> = [0.0, 0.5, 1.0, 1.5, 3.9, 4.0, 0.2]
///     .iter()
///     .map(|&t| cur.seek(&keys, t))
///     .collect();
/// assert_eq!(segs, [0, 0, 1, 1, 2, 2, 0]);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cursor {
    seg: usize,
}

impl Cursor {
    /// The segment index that evaluates `t` (the same as [`Keys::segment`]), starting the search
    /// from the previous answer.
    #[inline]
    pub fn seek(&mut self, keys: &Keys, t: Real) -> usize {
        let ts = &keys.times;
        let n = ts.len();
        if n < 2 {
            return 0;
        }
        let last = n - 2;
        let i = self.seg.min(last);
        let lo_ok = i == 0 || ts[i] <= t;
        if lo_ok {
            if i == last || t < ts[i + 1] {
                self.seg = i;
                return i;
            }
            if i + 1 == last || t < ts[i + 2] {
                self.seg = i + 1;
                return i + 1;
            }
        }
        self.seg = keys.segment(t);
        self.seg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_invalid_input() {
        // Too few keys.
        {
            let e = Keys::new("times", &[1.0], 2).unwrap_err();
            assert_eq!(
                e,
                Error::TooFewKeys {
                    what: "times",
                    needed: 2,
                    found: 1
                }
            );
        }
        // Non-finite time: index and value.
        {
            let e = Keys::new("times", &[0.0, 1.0, Real::NAN], 2).unwrap_err();
            assert!(
                matches!(e, Error::NonFinite { what: "times", index: 2, value } if value.is_nan())
            );
            let e = Keys::new("times", &[0.0, Real::INFINITY], 2).unwrap_err();
            assert!(matches!(e, Error::NonFinite { index: 1, .. }));
        }
        // Equal times.
        {
            let e = Keys::new("times", &[0.0, 1.0, 1.0], 2).unwrap_err();
            assert_eq!(
                e,
                Error::NotIncreasing {
                    what: "times",
                    index: 2,
                    previous: 1.0,
                    value: 1.0
                }
            );
        }
        // Decreasing times.
        {
            let e = Keys::new("times", &[0.0, 2.0, 1.5, 3.0], 2).unwrap_err();
            assert_eq!(
                e,
                Error::NotIncreasing {
                    what: "times",
                    index: 2,
                    previous: 2.0,
                    value: 1.5
                }
            );
            assert!(e.to_string().contains("item 2 is 1.5 after 2"));
        }
    }

    #[test]
    fn locate_and_segment() {
        let k = Keys::new("times", &[0.0, 1.0, 3.0], 2).unwrap();
        assert_eq!(k.locate(-1.0), Segment::Before);
        assert_eq!(k.locate(0.0), Segment::Exact(0));
        assert_eq!(k.locate(0.5), Segment::Between(0, 0.5));
        assert_eq!(k.locate(1.0), Segment::Exact(1));
        assert_eq!(k.locate(2.0), Segment::Between(1, 0.5));
        assert_eq!(k.locate(3.0), Segment::Exact(2));
        assert_eq!(k.locate(3.5), Segment::After);
        let segs: Vec<usize> = [-1.0, 0.0, 0.9, 1.0, 2.0, 3.0, 9.0]
            .iter()
            .map(|&t| k.segment(t))
            .collect();
        assert_eq!(segs, [0, 0, 0, 1, 1, 1, 1]);
    }

    #[test]
    fn cursor_agrees_with_binary_search() {
        let times: Vec<Real> = (0..20)
            .map(|i| (i as Real) * 0.5 + ((i * 7 % 5) as Real) * 0.05)
            .collect();
        let k = Keys::new("times", &times, 2).unwrap();
        let mut c = k.cursor();
        let mut t: Real = -1.0;
        let mut state: u32 = 12345;
        for _ in 0..2000 {
            state = state.wrapping_mul(1664525).wrapping_add(1013904223);
            let r = (state >> 8) as Real / (1u32 << 24) as Real;
            // Mostly forward steps, sometimes a jump anywhere.
            t = if r < 0.9 {
                t + r * 0.1
            } else {
                -1.0 + r * 12.0
            };
            assert_eq!(c.seek(&k, t), k.segment(t), "t = {t}");
        }
    }
}
