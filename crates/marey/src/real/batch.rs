//! Batch kernels over plain arrays: the engine side of `marey.Rotation`.
//!
//! Every function works on slices of rows: quaternions `[Real; 4]` as `(x, y, z, w)`, vectors and
//! angle triples `[Real; 3]`, matrices `[Real; 9]` **row-major** (`m[3 * row + col]`, numpy's C
//! layout). Outputs are preallocated by the caller. Lengths are checked first
//! ([`Error::Length`]); where marked *broadcast*, an input of length 1 pairs with every row of
//! the other. Non-finite input is reported as [`Error::NonFinite`] with the index of the first
//! offending row; on error the contents of the outputs are unspecified.
//!
//! The kernels follow scipy 1.17's `Rotation` formulas, so results agree with it to rounding.
//!
//! ## Speed
//!
//! Work is done in blocks of 256 rows: a cheap vectorisable finiteness test on the block while it
//! is in L1, then a branch-free loop (selects, no calls: `fastmath`'s `sin_cos` and `atan2`), so
//! the hot loops have no early exits and LLVM can vectorise them. With the `parallel` feature
//! (default), slices longer than 16384 rows are split across rayon's threads in chunks of 16384;
//! `RAYON_NUM_THREADS=1` gives the one-thread figures.

use super::axis_angle::{quat_from_mrp, quat_from_rotvec_sc, quat_to_mrp, quat_to_rotvec_with};
use super::euler::{euler_from_quat_with, euler_near_edge, euler_quat_from_half_sc, EulerSequence};
use super::fastmath::{atan2 as fatan2, atan2_finite, sin_cos_fast, SIN_COS_FAST_LIMIT};
use super::matrix::{
    det_rows, is_orthogonal_rows, nearest_rotation_rows, quat_from_rows_assume_valid, quat_to_rows,
};
use super::prelude::*;
use super::quat::{canonical_arr, mul_arr, rotate_arr};

pub use super::euler::euler_make_continuous;

/// Rows per block: small enough that a block of input stays in L1 between the check and the
/// computation.
const BLOCK: usize = 256;

/// Rows per parallel task.
#[cfg(feature = "parallel")]
const PAR_CHUNK: usize = 16384;

/// Runs `f(start, block)` over consecutive blocks of `out` (in parallel for long slices); `f`
/// returns the index of the first bad row it met, if any. Returns the smallest such index.
fn drive<O: Send>(
    out: &mut [O],
    f: impl Fn(usize, &mut [O]) -> Option<usize> + Sync,
) -> Option<usize> {
    fn serial<O>(
        base: usize,
        out: &mut [O],
        f: &impl Fn(usize, &mut [O]) -> Option<usize>,
    ) -> Option<usize> {
        let mut first = None;
        for (n, blk) in out.chunks_mut(BLOCK).enumerate() {
            let r = f(base + n * BLOCK, blk);
            if first.is_none() {
                first = r;
            }
        }
        first
    }
    #[cfg(feature = "parallel")]
    if out.len() > PAR_CHUNK {
        use rayon::prelude::*;
        return out
            .par_chunks_mut(PAR_CHUNK)
            .enumerate()
            .map(|(n, chunk)| serial(n * PAR_CHUNK, chunk, &f))
            .reduce(
                || None,
                |a, b| match (a, b) {
                    (Some(x), Some(y)) => Some(x.min(y)),
                    (x, None) => x,
                    (None, y) => y,
                },
            );
    }
    serial(0, out, &f)
}

/// [`drive`] over two outputs of the same length, split together.
fn drive2<A: Send, B: Send>(
    out: &mut [A],
    out2: &mut [B],
    f: impl Fn(usize, &mut [A], &mut [B]) -> Option<usize> + Sync,
) -> Option<usize> {
    fn serial<A, B>(
        base: usize,
        out: &mut [A],
        out2: &mut [B],
        f: &impl Fn(usize, &mut [A], &mut [B]) -> Option<usize>,
    ) -> Option<usize> {
        let mut first = None;
        for (n, (blk, blk2)) in out
            .chunks_mut(BLOCK)
            .zip(out2.chunks_mut(BLOCK))
            .enumerate()
        {
            let r = f(base + n * BLOCK, blk, blk2);
            if first.is_none() {
                first = r;
            }
        }
        first
    }
    #[cfg(feature = "parallel")]
    if out.len() > PAR_CHUNK {
        use rayon::prelude::*;
        return out
            .par_chunks_mut(PAR_CHUNK)
            .zip(out2.par_chunks_mut(PAR_CHUNK))
            .enumerate()
            .map(|(n, (c, c2))| serial(n * PAR_CHUNK, c, c2, &f))
            .reduce(
                || None,
                |a, b| match (a, b) {
                    (Some(x), Some(y)) => Some(x.min(y)),
                    (x, None) => x,
                    (None, y) => y,
                },
            );
    }
    serial(0, out, out2, &f)
}

/// Lanes per structure-of-arrays block in [`soa`].
const LANES: usize = 32;

/// A branch-free map from `A` reals to `B` reals, evaluated lane by lane by [`soa`].
trait Lanes<const A: usize, const B: usize> {
    /// How many of the last outputs (at most 2) are *block flags*: 1.0 or 0.0 per item, reduced
    /// by [`soa_flagged`] to "any item set it" inside the vectorised loop instead of being handed
    /// to the sink (which then sees stale values in those columns).
    const FLAGS: usize = 0;
    /// One item. Implementations are `#[inline(always)]` so they are compiled into each of
    /// [`soa`]'s target-specific loops.
    fn eval(&self, x: [Real; A]) -> [Real; B];
}

/// The loops of [`soa_flagged`], compiled once per target feature set by the callers below.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn soa_loops<const A: usize, const B: usize, K: Lanes<A, B>>(
    n: usize,
    load: &impl Fn(usize) -> [Real; A],
    k: &K,
    sink: &mut impl FnMut(usize, [Real; B]),
) -> [bool; 2] {
    // Stale lanes past `n` in the last block hold values from an earlier block of this call
    // (valid items, already counted) or 0, so computing them is harmless; their results are not
    // stored. Their block flags are OR-ed in too: callers treat a flag as "look again".
    let mut src = [[0.0 as Real; LANES]; A];
    let mut dst = [[0.0 as Real; LANES]; B];
    let mut any = [false; 2];
    let plain = B - K::FLAGS;
    let mut start = 0;
    while start < n {
        let len = LANES.min(n - start);
        for i in 0..len {
            let r = load(start + i);
            for c in 0..A {
                src[c][i] = r[c];
            }
        }
        let mut f0 = false;
        let mut f1 = false;
        for i in 0..LANES {
            let r = k.eval(core::array::from_fn(|c| src[c][i]));
            for c in 0..plain {
                dst[c][i] = r[c];
            }
            if K::FLAGS >= 1 {
                f0 |= r[plain] != 0.0;
            }
            if K::FLAGS >= 2 {
                f1 |= r[plain + 1] != 0.0;
            }
        }
        any[0] |= f0;
        any[1] |= f1;
        for i in 0..len {
            sink(start + i, core::array::from_fn(|c| dst[c][i]));
        }
        start += len;
    }
    any
}

/// Structure-of-arrays driver: items `0..n` are loaded with `load` into `A` lane arrays of
/// [`LANES`], mapped by `k` lane by lane (a loop over plain arrays with no control flow, which
/// LLVM vectorises), and handed to `sink` in order. On x86-64 CPUs with AVX2 (checked at run
/// time, cached) the loops run in an AVX2 build of the same code, 4 lanes of f64 per
/// instruction; elsewhere in the baseline build. Returns the block flags of `k` (see
/// [`Lanes::FLAGS`]), `false` past its count.
#[inline(always)]
fn soa_flagged<const A: usize, const B: usize, K: Lanes<A, B>>(
    n: usize,
    load: impl Fn(usize) -> [Real; A],
    k: &K,
    mut sink: impl FnMut(usize, [Real; B]),
) -> [bool; 2] {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2")]
        unsafe fn avx2<const A: usize, const B: usize, K: Lanes<A, B>>(
            n: usize,
            load: &impl Fn(usize) -> [Real; A],
            k: &K,
            sink: &mut impl FnMut(usize, [Real; B]),
        ) -> [bool; 2] {
            soa_loops(n, load, k, sink)
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { avx2(n, &load, k, &mut sink) };
        }
    }
    soa_loops(n, &load, k, &mut sink)
}

/// [`soa_flagged`] for kernels without block flags.
#[inline(always)]
fn soa<const A: usize, const B: usize, K: Lanes<A, B>>(
    n: usize,
    load: impl Fn(usize) -> [Real; A],
    k: &K,
    sink: impl FnMut(usize, [Real; B]),
) {
    soa_flagged(n, load, k, sink);
}

/// The lane kernels of the batch functions (see [`Lanes`]).
struct FromEuler<const I: usize, const J: usize, const K: usize, const INTR: bool>;
impl<const I: usize, const J: usize, const K: usize, const INTR: bool> Lanes<3, 4>
    for FromEuler<I, J, K, INTR>
{
    #[inline(always)]
    fn eval(&self, a: [Real; 3]) -> [Real; 4] {
        let sc = [
            sin_cos_fast(0.5 * a[0]),
            sin_cos_fast(0.5 * a[1]),
            sin_cos_fast(0.5 * a[2]),
        ];
        euler_quat_from_half_sc([I, J, K], INTR, sc)
    }
}

/// Euler angles, then the gimbal flag and the near-edge flag as 1.0 / 0.0.
struct ToEuler<const I: usize, const J: usize, const K: usize, const INTR: bool>;
impl<const I: usize, const J: usize, const K: usize, const INTR: bool> Lanes<4, 5>
    for ToEuler<I, J, K, INTR>
{
    #[inline(always)]
    fn eval(&self, q: [Real; 4]) -> [Real; 5] {
        let (e, lock) = euler_from_quat_with([I, J, K], INTR, q, fatan2, false);
        let near = euler_near_edge(I == K, e);
        [
            e[0],
            e[1],
            e[2],
            if lock { 1.0 } else { 0.0 },
            if near { 1.0 } else { 0.0 },
        ]
    }
}

/// Largest quaternion component for which [`ToEulerFast`] is exact: every intermediate (squared
/// norms, their product) stays finite, so [`atan2_finite`] applies. Also rejects NaN and ∞.
/// (Squared norms reach `8 L²` and their product `64 L⁴`: far below the largest float.)
const EULER_FAST_LIMIT: Real = if Real::EPSILON < 1e-10 { 1e30 } else { 1e7 };

/// [`ToEuler`] for rows whose components are all within [`EULER_FAST_LIMIT`] (the same angles
/// bit for bit, with [`atan2_finite`]): angles, gimbal flag, then two block flags: near an edge,
/// and out of range (the block's results are then not used).
struct ToEulerFast<const I: usize, const J: usize, const K: usize, const INTR: bool>;
impl<const I: usize, const J: usize, const K: usize, const INTR: bool> Lanes<4, 6>
    for ToEulerFast<I, J, K, INTR>
{
    const FLAGS: usize = 2;
    #[inline(always)]
    fn eval(&self, q: [Real; 4]) -> [Real; 6] {
        let inside = (q[0].abs() <= EULER_FAST_LIMIT)
            & (q[1].abs() <= EULER_FAST_LIMIT)
            & (q[2].abs() <= EULER_FAST_LIMIT)
            & (q[3].abs() <= EULER_FAST_LIMIT);
        let (e, lock) = euler_from_quat_with([I, J, K], INTR, q, atan2_finite, false);
        let near = euler_near_edge(I == K, e);
        [
            e[0],
            e[1],
            e[2],
            if lock { 1.0 } else { 0.0 },
            if near { 1.0 } else { 0.0 },
            if inside { 0.0 } else { 1.0 },
        ]
    }
}

struct Shepperd;
impl Lanes<9, 4> for Shepperd {
    #[inline(always)]
    fn eval(&self, m: [Real; 9]) -> [Real; 4] {
        quat_from_rows_assume_valid(&m)
    }
}

/// Shepperd's quaternion, then a block flag: 1.0 where scipy would not take it as is
/// (orthogonalise, or reject) or an entry is not finite (so no separate finiteness pass).
struct ShepperdChecked;
impl Lanes<9, 5> for ShepperdChecked {
    const FLAGS: usize = 1;
    #[inline(always)]
    fn eval(&self, m: [Real; 9]) -> [Real; 5] {
        let q = quat_from_rows_assume_valid(&m);
        let finite = m.iter().fold(true, |ok, v| ok & (v.abs() <= Real::MAX));
        let ok = finite & (det_rows(&m) > 0.0) & is_orthogonal_rows(&m);
        [q[0], q[1], q[2], q[3], if ok { 0.0 } else { 1.0 }]
    }
}

struct ToRows;
impl Lanes<4, 9> for ToRows {
    #[inline(always)]
    fn eval(&self, q: [Real; 4]) -> [Real; 9] {
        quat_to_rows(q)
    }
}

struct FromRotvec;
impl Lanes<3, 4> for FromRotvec {
    #[inline(always)]
    fn eval(&self, r: [Real; 3]) -> [Real; 4] {
        let angle = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let (s, c) = sin_cos_fast(0.5 * angle);
        quat_from_rotvec_sc(r, angle, s, c)
    }
}

struct ToRotvec;
impl Lanes<4, 3> for ToRotvec {
    #[inline(always)]
    fn eval(&self, q: [Real; 4]) -> [Real; 3] {
        quat_to_rotvec_with(q, fatan2, |x| sin_cos_fast(x).0)
    }
}

struct Magnitude;
impl Lanes<4, 1> for Magnitude {
    #[inline(always)]
    fn eval(&self, q: [Real; 4]) -> [Real; 1] {
        [2.0 * fatan2((q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt(), q[3].abs())]
    }
}

/// Whether every value of `rows` is finite: a branch-free and-reduction, which vectorises.
#[inline(always)]
fn all_finite<const K: usize>(rows: &[[Real; K]]) -> bool {
    rows.as_flattened()
        .iter()
        .fold(true, |ok, v| ok & v.is_finite())
}

/// Index (within `rows`) of the first row with a non-finite value.
#[inline]
fn first_non_finite<const K: usize>(rows: &[[Real; K]]) -> Option<usize> {
    rows.iter().position(|r| !r.iter().all(|v| v.is_finite()))
}

/// The `NonFinite` error for row `index` of `rows` (which must contain a non-finite value).
fn non_finite_error<const K: usize>(what: &'static str, rows: &[[Real; K]], index: usize) -> Error {
    let value = rows[index]
        .iter()
        .copied()
        .find(|v| !v.is_finite())
        .unwrap_or(Real::NAN);
    Error::NonFinite {
        what,
        index,
        value: wide(value),
    }
}

/// Turns the first bad index found by [`drive`] into the error for a plain map kernel.
fn finish<const K: usize>(
    what: &'static str,
    rows: &[[Real; K]],
    bad: Option<usize>,
) -> Result<()> {
    match bad {
        None => Ok(()),
        Some(i) => Err(non_finite_error(
            what,
            rows,
            if rows.len() == 1 { 0 } else { i },
        )),
    }
}

/// Maps `f` over the rows of `input` into `out` (same length), checking finiteness per block.
#[inline(always)]
fn map_rows<const A: usize, const B: usize>(
    what: &'static str,
    input: &[[Real; A]],
    out: &mut [[Real; B]],
    f: impl Fn(&[[Real; A]], &mut [[Real; B]]) + Sync,
) -> Result<()> {
    check_len("out", out.len(), input.len(), false)?;
    let bad = drive(out, |start, blk| {
        let inp = &input[start..start + blk.len()];
        if !all_finite(inp) {
            return first_non_finite(inp).map(|i| start + i);
        }
        f(inp, blk);
        None
    });
    finish(what, input, bad)
}

/// Normalises quaternions in place to unit length.
///
/// # Errors
/// [`Error::NonFinite`] (`what = "quat"`) or [`Error::Degenerate`] (`"zero norm"`) for the first
/// bad row.
pub fn normalize_quats(q: &mut [[Real; 4]]) -> Result<()> {
    let bad = drive(q, |start, blk| {
        let mut ok = all_finite(blk);
        if !ok {
            return first_non_finite(blk).map(|i| start + i);
        }
        // Fast path: the squared norm is a normal number for all rows.
        for r in blk.iter() {
            let n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
            ok &= (Real::MIN_POSITIVE..=Real::MAX).contains(&n2);
        }
        if ok {
            for r in blk.iter_mut() {
                let n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
                let inv = 1.0 / n2.sqrt();
                *r = r.map(|v| v * inv);
            }
            return None;
        }
        // Slow path: scale by the largest component first (tiny or huge quaternions).
        let mut first = None;
        for (i, r) in blk.iter_mut().enumerate() {
            let m = r.iter().fold(0.0 as Real, |m, v| m.max(v.abs()));
            if m == 0.0 {
                first = first.or(Some(start + i));
                continue;
            }
            let s = r.map(|v| v / m);
            let n = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + s[3] * s[3]).sqrt();
            *r = s.map(|v| v / n);
        }
        first
    });
    match bad {
        None => Ok(()),
        Some(i) if !q[i].iter().all(|v| v.is_finite()) => Err(non_finite_error("quat", q, i)),
        Some(index) => Err(Error::Degenerate {
            what: "quat",
            index,
            detail: "zero norm".into(),
        }),
    }
}

macro_rules! dispatch_seq {
    ($seq:expr, $f:ident, $($arg:expr),*) => {{
        let s: EulerSequence = $seq;
        match (s.axes(), s.is_intrinsic()) {
            ([0, 1, 2], false) => $f::<0, 1, 2, false>($($arg),*),
            ([0, 2, 1], false) => $f::<0, 2, 1, false>($($arg),*),
            ([1, 0, 2], false) => $f::<1, 0, 2, false>($($arg),*),
            ([1, 2, 0], false) => $f::<1, 2, 0, false>($($arg),*),
            ([2, 0, 1], false) => $f::<2, 0, 1, false>($($arg),*),
            ([2, 1, 0], false) => $f::<2, 1, 0, false>($($arg),*),
            ([0, 1, 0], false) => $f::<0, 1, 0, false>($($arg),*),
            ([0, 2, 0], false) => $f::<0, 2, 0, false>($($arg),*),
            ([1, 0, 1], false) => $f::<1, 0, 1, false>($($arg),*),
            ([1, 2, 1], false) => $f::<1, 2, 1, false>($($arg),*),
            ([2, 0, 2], false) => $f::<2, 0, 2, false>($($arg),*),
            ([2, 1, 2], false) => $f::<2, 1, 2, false>($($arg),*),
            ([0, 1, 2], true) => $f::<0, 1, 2, true>($($arg),*),
            ([0, 2, 1], true) => $f::<0, 2, 1, true>($($arg),*),
            ([1, 0, 2], true) => $f::<1, 0, 2, true>($($arg),*),
            ([1, 2, 0], true) => $f::<1, 2, 0, true>($($arg),*),
            ([2, 0, 1], true) => $f::<2, 0, 1, true>($($arg),*),
            ([2, 1, 0], true) => $f::<2, 1, 0, true>($($arg),*),
            ([0, 1, 0], true) => $f::<0, 1, 0, true>($($arg),*),
            ([0, 2, 0], true) => $f::<0, 2, 0, true>($($arg),*),
            ([1, 0, 1], true) => $f::<1, 0, 1, true>($($arg),*),
            ([1, 2, 1], true) => $f::<1, 2, 1, true>($($arg),*),
            ([2, 0, 2], true) => $f::<2, 0, 2, true>($($arg),*),
            // EulerSequence can only hold the 24 forms above; this arm is never taken.
            _ => $f::<2, 1, 2, true>($($arg),*),
        }
    }};
}

fn from_euler_seq<const I: usize, const J: usize, const K: usize, const INTR: bool>(
    angles: &[[Real; 3]],
    out: &mut [[Real; 4]],
) -> Result<()> {
    check_len("out", out.len(), angles.len(), false)?;
    let limit = 2.0 * SIN_COS_FAST_LIMIT;
    let bad = drive(out, |start, blk| {
        let inp = &angles[start..start + blk.len()];
        // One test covers finiteness and the fast sine's range (NaN fails the comparison).
        let fast = inp
            .as_flattened()
            .iter()
            .fold(true, |ok, v| ok & (v.abs() <= limit));
        if fast {
            soa(
                inp.len(),
                |i| inp[i],
                &FromEuler::<I, J, K, INTR>,
                |i, q| blk[i] = q,
            );
            return None;
        }
        if !all_finite(inp) {
            return first_non_finite(inp).map(|i| start + i);
        }
        for (o, a) in blk.iter_mut().zip(inp) {
            let sc = a.map(|x| (0.5 * x).sin_cos());
            *o = euler_quat_from_half_sc([I, J, K], INTR, sc);
        }
        None
    });
    finish("angles", angles, bad)
}

/// Quaternions of Euler angles (radians) in `seq`, as scipy's `from_euler`: intrinsic `"ABC"`
/// gives `qA(a) qB(b) qC(c)`, extrinsic `"abc"` gives `qc(c) qb(b) qa(a)`.
///
/// # Errors
/// [`Error::Length`] if `out` and `angles` differ in length; [`Error::NonFinite`]
/// (`"angles"`) for the first non-finite row.
pub fn quats_from_euler(
    seq: EulerSequence,
    angles: &[[Real; 3]],
    out: &mut [[Real; 4]],
) -> Result<()> {
    dispatch_seq!(seq, from_euler_seq, angles, out)
}

/// Recomputes, with scipy's exact expressions, the rows of a block whose fast-path angles are
/// within rounding of ±π or of a gimbal-lock threshold (rare: a second pass over those rows only).
#[inline(never)]
fn fix_euler_edges<const I: usize, const J: usize, const K: usize, const INTR: bool>(
    q: &[[Real; 4]],
    out: &mut [[Real; 3]],
    mut gimbal: Option<&mut [bool]>,
) {
    let proper = I == K;
    for (i, q) in q.iter().enumerate() {
        if euler_near_edge(proper, out[i]) {
            let (e, lock) = euler_from_quat_with([I, J, K], INTR, *q, Real::atan2, true);
            out[i] = e;
            if let Some(g) = gimbal.as_deref_mut() {
                g[i] = lock;
            }
        }
    }
}

/// The fast path of a block: every component within [`EULER_FAST_LIMIT`] (tested inside the
/// kernel, so no separate finiteness pass). Returns `false`, with `out` and `gimbal`
/// unspecified, if some row is out of range; the caller then takes [`to_euler_block`].
#[inline(always)]
fn to_euler_fast_block<const I: usize, const J: usize, const K: usize, const INTR: bool>(
    q: &[[Real; 4]],
    out: &mut [[Real; 3]],
    mut gimbal: Option<&mut [bool]>,
) -> bool {
    let k = &ToEulerFast::<I, J, K, INTR>;
    let [edge, outside] = match gimbal.as_deref_mut() {
        Some(g) => soa_flagged(
            q.len(),
            |i| q[i],
            k,
            |i, r| {
                out[i] = [r[0], r[1], r[2]];
                g[i] = r[3] != 0.0;
            },
        ),
        None => soa_flagged(q.len(), |i| q[i], k, |i, r| out[i] = [r[0], r[1], r[2]]),
    };
    if outside {
        return false;
    }
    if edge {
        fix_euler_edges::<I, J, K, INTR>(q, out, gimbal);
    }
    true
}

/// The general path of a block of finite rows (any magnitude).
#[inline(never)]
fn to_euler_block<const I: usize, const J: usize, const K: usize, const INTR: bool>(
    q: &[[Real; 4]],
    out: &mut [[Real; 3]],
    mut gimbal: Option<&mut [bool]>,
) {
    let mut edge = false;
    soa(
        q.len(),
        |i| q[i],
        &ToEuler::<I, J, K, INTR>,
        |i, r| {
            out[i] = [r[0], r[1], r[2]];
            if let Some(g) = gimbal.as_deref_mut() {
                g[i] = r[3] != 0.0;
            }
            edge |= r[4] != 0.0;
        },
    );
    if edge {
        fix_euler_edges::<I, J, K, INTR>(q, out, gimbal);
    }
}

fn to_euler_seq<const I: usize, const J: usize, const K: usize, const INTR: bool>(
    q: &[[Real; 4]],
    out: &mut [[Real; 3]],
    gimbal: Option<&mut [bool]>,
) -> Result<()> {
    check_len("out", out.len(), q.len(), false)?;
    let bad = match gimbal {
        Some(g) => {
            check_len("gimbal", g.len(), q.len(), false)?;
            drive2(out, g, |start, blk, gblk| {
                let inp = &q[start..start + blk.len()];
                if to_euler_fast_block::<I, J, K, INTR>(inp, blk, Some(&mut *gblk)) {
                    return None;
                }
                if !all_finite(inp) {
                    return first_non_finite(inp).map(|i| start + i);
                }
                to_euler_block::<I, J, K, INTR>(inp, blk, Some(gblk));
                None
            })
        }
        None => drive(out, |start, blk| {
            let inp = &q[start..start + blk.len()];
            if to_euler_fast_block::<I, J, K, INTR>(inp, blk, None) {
                return None;
            }
            if !all_finite(inp) {
                return first_non_finite(inp).map(|i| start + i);
            }
            to_euler_block::<I, J, K, INTR>(inp, blk, None);
            None
        }),
    };
    finish("quat", q, bad)
}

/// Euler angles (radians) of unit quaternions in `seq`: the same angles as scipy's `as_euler`
/// (first and third in `[-π, π]`, second in `[-π/2, π/2]` or `[0, π]`; at gimbal lock the third
/// is 0). `gimbal[i]`, when given, is set to whether row `i` is at gimbal lock.
///
/// # Errors
/// [`Error::Length`] if `out` or `gimbal` differ in length from `q`; [`Error::NonFinite`]
/// (`"quat"`) for the first non-finite row.
pub fn quats_to_euler(
    seq: EulerSequence,
    q: &[[Real; 4]],
    out: &mut [[Real; 3]],
    gimbal: Option<&mut [bool]>,
) -> Result<()> {
    dispatch_seq!(seq, to_euler_seq, q, out, gimbal)
}

/// Quaternions of rotation matrices (row-major), as scipy's `from_matrix`.
///
/// With `assume_valid`, Shepperd/Markley's method directly (for matrices known to be rotations).
/// Otherwise each matrix is checked as scipy does: `det <= 0` is an error; a matrix that passes
/// `np.isclose(M Mᵀ, I, atol=1e-12)` goes the fast way; any other is replaced by its nearest
/// rotation ([`super::matrix::nearest_rotation`], equal to scipy's `U Vᵀ`).
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] (`"matrix"`); [`Error::Degenerate`] (`"matrix"`,
/// non-positive determinant) for the first bad matrix.
pub fn quats_from_matrices(
    m: &[[Real; 9]],
    out: &mut [[Real; 4]],
    assume_valid: bool,
) -> Result<()> {
    if assume_valid {
        return map_rows("matrix", m, out, |inp, blk| {
            soa(inp.len(), |i| inp[i], &Shepperd, |i, q| blk[i] = q)
        });
    }
    check_len("out", out.len(), m.len(), false)?;
    let bad = drive(out, |start, blk| {
        let inp = &m[start..start + blk.len()];
        // Branch-free fast pass for all (it also tests finiteness), then the rare slow rows.
        let [any_bad, _] = soa_flagged(
            inp.len(),
            |i| inp[i],
            &ShepperdChecked,
            |i, r| blk[i] = [r[0], r[1], r[2], r[3]],
        );
        if !any_bad {
            return None;
        }
        if !all_finite(inp) {
            return first_non_finite(inp).map(|i| start + i);
        }
        for (i, (o, r)) in blk.iter_mut().zip(inp).enumerate() {
            if !((det_rows(r) > 0.0) & is_orthogonal_rows(r)) {
                match nearest_rotation_rows(r, start + i) {
                    Ok(q) => *o = q,
                    Err(_) => return Some(start + i),
                }
            }
        }
        None
    });
    match bad {
        None => Ok(()),
        Some(i) if !m[i].iter().all(|v| v.is_finite()) => Err(non_finite_error("matrix", m, i)),
        Some(i) => match nearest_rotation_rows(&m[i], i) {
            Err(e) => Err(e),
            Ok(_) => Ok(()),
        },
    }
}

/// Rotation matrices (row-major) of unit quaternions, as scipy's `as_matrix`.
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] (`"quat"`).
pub fn quats_to_matrices(q: &[[Real; 4]], out: &mut [[Real; 9]]) -> Result<()> {
    map_rows("quat", q, out, |inp, blk| {
        soa(inp.len(), |i| inp[i], &ToRows, |i, m| blk[i] = m)
    })
}

/// Quaternions of rotation vectors `θ n` (radians), as scipy's `from_rotvec`.
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] (`"rotvec"`).
pub fn quats_from_rotvecs(v: &[[Real; 3]], out: &mut [[Real; 4]]) -> Result<()> {
    let limit = SIN_COS_FAST_LIMIT;
    map_rows("rotvec", v, out, |inp, blk| {
        let norm = |r: &[Real; 3]| (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let fast = inp.iter().fold(true, |ok, r| ok & (0.5 * norm(r) <= limit));
        if fast {
            soa(inp.len(), |i| inp[i], &FromRotvec, |i, q| blk[i] = q);
            return;
        }
        for (o, r) in blk.iter_mut().zip(inp) {
            let angle = norm(r);
            let (s, c) = (0.5 * angle).sin_cos();
            *o = quat_from_rotvec_sc(*r, angle, s, c);
        }
    })
}

/// Rotation vectors (radians, angle in `[0, π]`) of unit quaternions, as scipy's `as_rotvec`.
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] (`"quat"`).
pub fn quats_to_rotvecs(q: &[[Real; 4]], out: &mut [[Real; 3]]) -> Result<()> {
    map_rows("quat", q, out, |inp, blk| {
        soa(inp.len(), |i| inp[i], &ToRotvec, |i, v| blk[i] = v)
    })
}

/// Quaternions of modified Rodrigues parameters, as scipy's `from_mrp`.
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] (`"mrp"`).
pub fn quats_from_mrps(v: &[[Real; 3]], out: &mut [[Real; 4]]) -> Result<()> {
    map_rows("mrp", v, out, |inp, blk| {
        for (o, p) in blk.iter_mut().zip(inp) {
            *o = quat_from_mrp(*p);
        }
    })
}

/// Modified Rodrigues parameters (`|p| <= 1`) of unit quaternions, as scipy's `as_mrp`.
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] (`"quat"`).
pub fn quats_to_mrps(q: &[[Real; 4]], out: &mut [[Real; 3]]) -> Result<()> {
    map_rows("quat", q, out, |inp, blk| {
        for (o, q) in blk.iter_mut().zip(inp) {
            *o = quat_to_mrp(*q);
        }
    })
}

/// Products `out[i] = a[i] * b[i]` (apply `b` first), *broadcast*: `a` or `b` may have length 1.
///
/// # Errors
/// [`Error::Length`] if `a` or `b` is neither 1 nor `out.len()` long; [`Error::NonFinite`]
/// (`"a"` or `"b"`) for the first non-finite row.
pub fn compose_quats(a: &[[Real; 4]], b: &[[Real; 4]], out: &mut [[Real; 4]]) -> Result<()> {
    let n = out.len();
    check_len("a", a.len(), n, true)?;
    check_len("b", b.len(), n, true)?;
    if n == 0 {
        return Ok(());
    }
    if !all_finite(a) {
        return finish("a", a, first_non_finite(a));
    }
    if !all_finite(b) {
        return finish("b", b, first_non_finite(b));
    }
    drive(out, |start, blk| {
        let len = blk.len();
        match (a.len() == 1, b.len() == 1) {
            (false, false) => {
                for ((o, p), q) in blk
                    .iter_mut()
                    .zip(&a[start..start + len])
                    .zip(&b[start..start + len])
                {
                    *o = mul_arr(*p, *q);
                }
            }
            (true, false) => {
                let p = a[0];
                for (o, q) in blk.iter_mut().zip(&b[start..start + len]) {
                    *o = mul_arr(p, *q);
                }
            }
            (false, true) => {
                let q = b[0];
                for (o, p) in blk.iter_mut().zip(&a[start..start + len]) {
                    *o = mul_arr(*p, q);
                }
            }
            (true, true) => {
                let r = mul_arr(a[0], b[0]);
                blk.fill(r);
            }
        }
        None
    });
    Ok(())
}

/// Rotates vectors: `out[i] = q[i] v[i] q[i]⁻¹` (`q[i]⁻¹ v[i] q[i]` with `inverse`), *broadcast*.
/// The quaternions must be unit (as `marey.Rotation` stores them).
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] (`"quat"` or `"vectors"`).
pub fn rotate_vectors(
    q: &[[Real; 4]],
    v: &[[Real; 3]],
    out: &mut [[Real; 3]],
    inverse: bool,
) -> Result<()> {
    let n = out.len();
    check_len("quat", q.len(), n, true)?;
    check_len("vectors", v.len(), n, true)?;
    if n == 0 {
        return Ok(());
    }
    if q.len() == 1 && !all_finite(q) {
        return finish("quat", q, Some(0));
    }
    if v.len() == 1 && !all_finite(v) {
        return finish("vectors", v, Some(0));
    }
    let bad = drive(out, |start, blk| {
        let len = blk.len();
        match (q.len() == 1, v.len() == 1) {
            (false, false) => {
                let (qs, vs) = (&q[start..start + len], &v[start..start + len]);
                if !(all_finite(qs) & all_finite(vs)) {
                    let fq = first_non_finite(qs).unwrap_or(usize::MAX);
                    let fv = first_non_finite(vs).unwrap_or(usize::MAX);
                    return Some(start + fq.min(fv));
                }
                for ((o, q), v) in blk.iter_mut().zip(qs).zip(vs) {
                    *o = rotate_arr(*q, *v, inverse);
                }
            }
            (true, false) => {
                let vs = &v[start..start + len];
                if !all_finite(vs) {
                    return first_non_finite(vs).map(|i| start + i);
                }
                let m = quat_to_rows(q[0]);
                // Mᵀ for the inverse rotation.
                let m = if inverse {
                    [m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]]
                } else {
                    m
                };
                for (o, v) in blk.iter_mut().zip(vs) {
                    *o = [
                        m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
                        m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
                        m[6] * v[0] + m[7] * v[1] + m[8] * v[2],
                    ];
                }
            }
            (false, true) => {
                let qs = &q[start..start + len];
                if !all_finite(qs) {
                    return first_non_finite(qs).map(|i| start + i);
                }
                let v = v[0];
                for (o, q) in blk.iter_mut().zip(qs) {
                    *o = rotate_arr(*q, v, inverse);
                }
            }
            (true, true) => {
                let r = rotate_arr(q[0], v[0], inverse);
                blk.fill(r);
            }
        }
        None
    });
    match bad {
        None => Ok(()),
        Some(i) => {
            let qi = if q.len() == 1 { 0 } else { i };
            let vi = if v.len() == 1 { 0 } else { i };
            if !q[qi].iter().all(|x| x.is_finite()) {
                Err(non_finite_error("quat", q, qi))
            } else {
                Err(non_finite_error("vectors", v, vi))
            }
        }
    }
}

/// Rotation angles in `[0, π]` (radians) of unit quaternions, as scipy's `magnitude`.
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] (`"quat"`).
pub fn magnitudes(q: &[[Real; 4]], out: &mut [Real]) -> Result<()> {
    check_len("out", out.len(), q.len(), false)?;
    let bad = drive(out, |start, blk| {
        let inp = &q[start..start + blk.len()];
        if !all_finite(inp) {
            return first_non_finite(inp).map(|i| start + i);
        }
        soa(inp.len(), |i| inp[i], &Magnitude, |i, m| blk[i] = m[0]);
        None
    });
    finish("quat", q, bad)
}

/// Powers `q^n` as scipy's `__pow__`: `n = 0` gives the identity, `n = -1` the conjugate,
/// `n = 1` a copy, any other `n` the rotation vector scaled by `n` (so the result is
/// canonical, the short way round, and a rotation by more than π for `|n| > 1` wraps).
///
/// # Errors
/// [`Error::Length`]; [`Error::NonFinite`] for a non-finite `n` or row.
pub fn pow_quats(q: &[[Real; 4]], n: Real, out: &mut [[Real; 4]]) -> Result<()> {
    if !n.is_finite() {
        return Err(Error::NonFinite {
            what: "n",
            index: 0,
            value: wide(n),
        });
    }
    map_rows("quat", q, out, |inp, blk| {
        for (o, q) in blk.iter_mut().zip(inp) {
            *o = if n == 0.0 {
                [0.0, 0.0, 0.0, 1.0]
            } else if n == -1.0 {
                [-q[0], -q[1], -q[2], q[3]]
            } else if n == 1.0 {
                *q
            } else {
                let v = quat_to_rotvec_with(*q, Real::atan2, Real::sin).map(|x| n * x);
                let angle = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                let (s, c) = (0.5 * angle).sin_cos();
                quat_from_rotvec_sc(v, angle, s, c)
            };
        }
    })
}

/// Flips `q[i]` to `-q[i]` where its dot product with the (already processed) `q[i - 1]` is
/// negative, so consecutive quaternions are in the same hemisphere (interpolation then takes
/// the short way). The rotations are unchanged. Sequential by nature.
pub fn make_hemisphere_continuous(q: &mut [[Real; 4]]) {
    for i in 1..q.len() {
        let p = q[i - 1];
        let r = q[i];
        let d = p[0] * r[0] + p[1] * r[1] + p[2] * r[2] + p[3] * r[3];
        if d < 0.0 {
            q[i] = r.map(|v| -v);
        }
    }
}

/// Replaces each quaternion by scipy's canonical representative of `±q` (`w > 0`, ties broken by
/// the first non-zero of `x, y, z` being positive). The rotations are unchanged.
pub fn canonicalize_quats(q: &mut [[Real; 4]]) {
    drive(q, |_, blk| {
        for r in blk.iter_mut() {
            *r = canonical_arr(*r);
        }
        None
    });
}

#[cfg(test)]
mod tests {
    #![allow(clippy::needless_range_loop)]
    use super::super::axis_angle::{quat_from_rotvec, quat_to_rotvec};
    use super::super::euler::{quat_from_euler, quat_to_euler};
    use super::*;

    fn tol() -> Real {
        if Real::EPSILON < 1e-10 {
            1e-12
        } else {
            3e-5
        }
    }

    /// Deterministic pseudo-random unit quaternions.
    fn quats(n: usize, seed: u64) -> Vec<[Real; 4]> {
        let mut s = seed;
        let mut next = move || {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) as Real
        };
        (0..n)
            .map(|_| {
                let q = [next(), next(), next(), next()];
                let n = q.iter().map(|v| v * v).sum::<Real>().sqrt();
                q.map(|v| v / n)
            })
            .collect()
    }

    fn close<const K: usize>(a: &[Real; K], b: &[Real; K], tol: Real) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn euler_batch_matches_scalar_for_all_sequences() {
        let q = quats(1000, 1);
        for seq in EulerSequence::all() {
            let mut e = vec![[0.0; 3]; q.len()];
            let mut g = vec![true; q.len()];
            quats_to_euler(seq, &q, &mut e, Some(&mut g)).unwrap();
            let mut back = vec![[0.0; 4]; q.len()];
            quats_from_euler(seq, &e, &mut back).unwrap();
            for i in 0..q.len() {
                let (es, gs) = quat_to_euler(seq, q[i]);
                assert!(close(&e[i], &es, tol()), "{seq} {i}");
                assert_eq!(g[i], gs);
                assert!(close(&back[i], &quat_from_euler(seq, e[i]), tol()));
                let d: Real = back[i].iter().zip(&q[i]).map(|(a, b)| a * b).sum();
                assert!((d.abs() - 1.0).abs() < tol(), "{seq} {i}");
            }
            let mut e2 = vec![[0.0; 3]; q.len()];
            quats_to_euler(seq, &q, &mut e2, None).unwrap();
            assert_eq!(e, e2);
        }
    }

    #[test]
    fn errors_name_the_first_bad_row() {
        let mut q = quats(40_000, 2);
        q[30_001][2] = Real::NAN;
        q[39_000][0] = Real::INFINITY;
        let mut out = vec![[0.0; 9]; q.len()];
        assert!(matches!(
            quats_to_matrices(&q, &mut out),
            Err(Error::NonFinite {
                what: "quat",
                index: 30_001,
                ..
            })
        ));
        let mut short = vec![[0.0; 9]; 3];
        assert!(matches!(
            quats_to_matrices(&q, &mut short),
            Err(Error::Length { .. })
        ));
        let mut z = quats(10, 3);
        z[4] = [0.0; 4];
        assert!(matches!(
            normalize_quats(&mut z),
            Err(Error::Degenerate { index: 4, .. })
        ));
        let mut e = vec![[0.1, 0.2, 0.3]; 600];
        e[555][1] = Real::NEG_INFINITY;
        let mut o = vec![[0.0; 4]; 600];
        assert!(matches!(
            quats_from_euler(EulerSequence::parse("xyz").unwrap(), &e, &mut o),
            Err(Error::NonFinite {
                what: "angles",
                index: 555,
                ..
            })
        ));
        let mut m = vec![[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 300];
        m[299][8] = -1.0;
        let mut qo = vec![[0.0; 4]; 300];
        assert!(matches!(
            quats_from_matrices(&m, &mut qo, false),
            Err(Error::Degenerate { index: 299, .. })
        ));
        let a = quats(5, 4);
        let mut o5 = vec![[0.0; 4]; 5];
        assert!(matches!(
            compose_quats(&a, &a[..2], &mut o5),
            Err(Error::Length { what: "b", .. })
        ));
        let mut v = vec![[1.0, 2.0, 3.0]; 5];
        v[3][1] = Real::NAN;
        let mut o3 = vec![[0.0; 3]; 5];
        assert!(matches!(
            rotate_vectors(&a, &v, &mut o3, false),
            Err(Error::NonFinite {
                what: "vectors",
                index: 3,
                ..
            })
        ));
        assert!(matches!(
            pow_quats(&a, Real::NAN, &mut o5),
            Err(Error::NonFinite { what: "n", .. })
        ));
    }

    #[test]
    fn normalize_handles_tiny_and_huge() {
        // Squares underflow to 0 / overflow to infinity for these.
        let tiny = Real::MIN_POSITIVE.sqrt() * 1e-3;
        let huge = Real::MAX.sqrt() * 10.0;
        let mut q = vec![
            [tiny, 0.0, 0.0, tiny],
            [huge, huge, 0.0, 0.0],
            [0.0, 3.0, 0.0, 4.0],
        ];
        normalize_quats(&mut q).unwrap();
        let h = (0.5 as Real).sqrt();
        assert!(close(&q[0], &[h, 0.0, 0.0, h], tol()));
        assert!(close(&q[1], &[h, h, 0.0, 0.0], tol()));
        assert!(close(&q[2], &[0.0, 0.6, 0.0, 0.8], tol()));
    }

    #[test]
    fn matrices_round_trip_and_nearest() {
        let q = quats(2000, 5);
        let mut m = vec![[0.0; 9]; q.len()];
        quats_to_matrices(&q, &mut m).unwrap();
        for (i, mi) in m.iter_mut().enumerate() {
            if i % 3 == 0 {
                *mi = mi.map(|v| v * 2.0);
            }
        }
        for assume in [false, true] {
            let mut back = vec![[0.0; 4]; q.len()];
            quats_from_matrices(&m, &mut back, assume).unwrap();
            for i in 0..q.len() {
                if assume && i % 3 == 0 {
                    continue;
                }
                let d: Real = back[i].iter().zip(&q[i]).map(|(a, b)| a * b).sum();
                assert!((d.abs() - 1.0).abs() < tol(), "{i}");
            }
        }
    }

    #[test]
    fn compose_and_rotate_broadcast() {
        let a = quats(300, 6);
        let b = quats(300, 7);
        let mut o = vec![[0.0; 4]; 300];
        compose_quats(&a, &b, &mut o).unwrap();
        assert!(close(&o[17], &mul_arr(a[17], b[17]), tol()));
        compose_quats(&a[..1], &b, &mut o).unwrap();
        assert!(close(&o[17], &mul_arr(a[0], b[17]), tol()));
        compose_quats(&a, &b[..1], &mut o).unwrap();
        assert!(close(&o[17], &mul_arr(a[17], b[0]), tol()));
        let v: Vec<[Real; 3]> = (0..300).map(|i| [i as Real, 1.0, -2.0]).collect();
        let mut r = vec![[0.0; 3]; 300];
        for inverse in [false, true] {
            rotate_vectors(&a, &v, &mut r, inverse).unwrap();
            let m = Quat::from_array(a[9]);
            let want = if inverse {
                m.inverse() * Vec3::from_array(v[9])
            } else {
                m * Vec3::from_array(v[9])
            };
            assert!(Vec3::from_array(r[9]).abs_diff_eq(want, 1e3 * tol()));
            rotate_vectors(&a[9..10], &v, &mut r, inverse).unwrap();
            assert!(Vec3::from_array(r[9]).abs_diff_eq(want, 1e3 * tol()));
            rotate_vectors(&a, &v[9..10], &mut r, inverse).unwrap();
            let want0 = if inverse {
                Quat::from_array(a[0]).inverse()
            } else {
                Quat::from_array(a[0])
            } * Vec3::from_array(v[9]);
            assert!(Vec3::from_array(r[0]).abs_diff_eq(want0, 1e3 * tol()));
        }
    }

    #[test]
    fn rotvec_mrp_magnitude_pow_canonical() {
        let q = quats(500, 8);
        let mut v = vec![[0.0; 3]; 500];
        quats_to_rotvecs(&q, &mut v).unwrap();
        let mut back = vec![[0.0; 4]; 500];
        quats_from_rotvecs(&v, &mut back).unwrap();
        let mut mags = vec![0.0; 500];
        magnitudes(&q, &mut mags).unwrap();
        for i in 0..500 {
            assert!(close(&v[i], &quat_to_rotvec(q[i]), tol()));
            assert!(close(&back[i], &quat_from_rotvec(v[i]), tol()));
            let n = (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]).sqrt();
            assert!((mags[i] - n).abs() < tol());
        }
        let mut p = vec![[0.0; 3]; 500];
        quats_to_mrps(&q, &mut p).unwrap();
        quats_from_mrps(&p, &mut back).unwrap();
        let mut c = q.clone();
        canonicalize_quats(&mut c);
        for i in 0..500 {
            assert!(close(&back[i], &c[i], tol()));
        }
        let mut h = vec![[0.0; 4]; 500];
        pow_quats(&q, 0.5, &mut h).unwrap();
        let mut hh = vec![[0.0; 4]; 500];
        compose_quats(&h, &h, &mut hh).unwrap();
        for i in 0..500 {
            let d: Real = hh[i].iter().zip(&q[i]).map(|(a, b)| a * b).sum();
            assert!((d.abs() - 1.0).abs() < tol());
        }
        pow_quats(&q, -1.0, &mut h).unwrap();
        assert_eq!(h[3], [-q[3][0], -q[3][1], -q[3][2], q[3][3]]);
        pow_quats(&q, 0.0, &mut h).unwrap();
        assert_eq!(h[3], [0.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn hemisphere_continuity() {
        let mut q = vec![
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, -0.1, -0.99],
            [0.0, 0.0, 0.2, 0.98],
        ];
        make_hemisphere_continuous(&mut q);
        assert_eq!(q[1], [0.0, 0.0, 0.1, 0.99]);
        assert_eq!(q[2], [0.0, 0.0, 0.2, 0.98]);
    }
    #[test]
    fn euler_fast_and_general_paths_agree() {
        // A block with one huge (non-unit) quaternion takes the general path for that block
        // only; its other rows must be exactly what the fast path gives.
        let q = quats(700, 7);
        let mut q2 = q.clone();
        let big: Real = if Real::EPSILON < 1e-10 { 1e35 } else { 1e8 };
        q2[300] = [big, 2.0 * big, -3.0 * big, 4.0 * big];
        for seq in EulerSequence::all() {
            let (mut e, mut e2) = (vec![[0.0; 3]; q.len()], vec![[0.0; 3]; q.len()]);
            let (mut g, mut g2) = (vec![false; q.len()], vec![false; q.len()]);
            quats_to_euler(seq, &q, &mut e, Some(&mut g)).unwrap();
            quats_to_euler(seq, &q2, &mut e2, Some(&mut g2)).unwrap();
            for i in 0..q.len() {
                if i == 300 {
                    let (es, gs) = quat_to_euler(seq, q2[i]);
                    assert!(close(&e2[i], &es, tol()), "{seq}");
                    assert_eq!(g2[i], gs);
                } else {
                    assert_eq!(e[i], e2[i], "{seq} {i}");
                    assert_eq!(g[i], g2[i]);
                }
            }
        }
    }

    #[test]
    fn from_matrices_flags_non_finite_and_bad_rows_in_any_block() {
        let q = quats(600, 9);
        let mut m = vec![[0.0; 9]; q.len()];
        quats_to_matrices(&q, &mut m).unwrap();
        let mut out = vec![[0.0; 4]; q.len()];
        quats_from_matrices(&m, &mut out, false).unwrap();
        let mut m2 = m.clone();
        for v in &mut m2[517] {
            *v *= 2.0;
        }
        let mut out2 = vec![[0.0; 4]; q.len()];
        quats_from_matrices(&m2, &mut out2, false).unwrap();
        for i in 0..q.len() {
            let d: Real = out2[i].iter().zip(&out[i]).map(|(a, b)| a * b).sum();
            assert!((d.abs() - 1.0).abs() < tol(), "{i}");
            if i != 517 {
                assert_eq!(out[i], out2[i]);
            }
        }
        m2[555][4] = Real::INFINITY;
        let err = quats_from_matrices(&m2, &mut out2, false).unwrap_err();
        assert!(
            matches!(err, Error::NonFinite { index: 555, .. }),
            "{err:?}"
        );
        m2[555][4] = 0.5;
        m2[20][0] = Real::NAN;
        let err = quats_from_matrices(&m2, &mut out2, false).unwrap_err();
        assert!(matches!(err, Error::NonFinite { index: 20, .. }), "{err:?}");
    }
}
