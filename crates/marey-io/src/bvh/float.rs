//! Decimal to `f64`, bit-for-bit equal to `str::parse::<f64>`.
//!
//! The fast path is Clinger's: a decimal `m * 10^e` whose mantissa `m` has at most 53 bits and
//! whose exponent satisfies `|e| <= 22` is one IEEE multiplication or division of two exactly
//! representable numbers, hence correctly rounded, which is what `str::parse` returns. Every
//! other text (more digits, larger exponents, `inf`, `nan`, malformed) goes to `str::parse`.
//!
//! [`parse_prefix`] is the fast path alone, run on the file's bytes where a value starts: the
//! motion loop reads each value in one pass instead of finding its end and then parsing it.

/// Exact powers of ten up to 10^22 (all representable in `f64`).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parses `s` exactly as `s.parse::<f64>().ok()` does.
#[cfg(test)]
#[inline]
pub(crate) fn parse(s: &str) -> Option<f64> {
    parse_bytes(s.as_bytes())
}

/// Parses the bytes `b` exactly as `std::str::from_utf8(b).ok()?.parse::<f64>().ok()` does.
#[inline]
pub(crate) fn parse_bytes(b: &[u8]) -> Option<f64> {
    match fast(b) {
        Some(v) => Some(v),
        None => slow(b),
    }
}

#[cold]
#[inline(never)]
fn slow(b: &[u8]) -> Option<f64> {
    std::str::from_utf8(b).ok()?.parse::<f64>().ok()
}

#[inline(always)]
fn fast(b: &[u8]) -> Option<f64> {
    match parse_prefix(b, 0) {
        Some((v, end)) if end == b.len() => Some(v),
        _ => None,
    }
}

/// The fast path on the longest decimal `[+-]digits[.digits][(e|E)[+-]digits]` at `b[start..]`:
/// its value and the index just past it, or `None` where the fast path does not apply (no digit,
/// more than 19 digits, more than 4 exponent digits, a mantissa over 2^53, `|e| > 22`). When the
/// byte at the returned index ends the token (or there is none), the value is bit for bit
/// `str::parse` of the token `b[start..end]`; when it does not, the token is something else and
/// must go to [`parse_bytes`].
#[inline(always)]
pub(crate) fn parse_prefix(b: &[u8], start: usize) -> Option<(f64, usize)> {
    let n = b.len();
    // The sign without a branch: half of the values in motion data are negative.
    let first = b.get(start).copied().unwrap_or(0);
    let neg = first == b'-';
    let mut i = start + usize::from(neg || first == b'+');
    let mut m: u64 = 0;
    let mut digits = 0u32;
    let mut frac = 0i32;
    while i < n && b[i].is_ascii_digit() {
        m = m.wrapping_mul(10).wrapping_add(u64::from(b[i] - b'0'));
        digits += 1;
        i += 1;
    }
    if i < n && b[i] == b'.' {
        i += 1;
        while i < n && b[i].is_ascii_digit() {
            m = m.wrapping_mul(10).wrapping_add(u64::from(b[i] - b'0'));
            digits += 1;
            frac += 1;
            i += 1;
        }
    }
    if digits == 0 || digits > 19 {
        return None;
    }
    let mut e = -frac;
    if i < n && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        let eneg = match b.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let digits_at = i;
        let mut x: i32 = 0;
        while i < n && b[i].is_ascii_digit() && i - digits_at < 4 {
            x = x * 10 + i32::from(b[i] - b'0');
            i += 1;
        }
        if i == digits_at {
            return None;
        }
        e += if eneg { -x } else { x };
    }
    if m > (1u64 << 53) || !(-22..=22).contains(&e) {
        return None;
    }
    let v = m as f64;
    let v = if e >= 0 {
        v * POW10[e as usize]
    } else {
        v / POW10[(-e) as usize]
    };
    Some((if neg { -v } else { v }, i))
}

#[cfg(test)]
mod tests {
    use super::{parse, parse_prefix};

    fn same(s: &str) {
        let a = parse(s).map(f64::to_bits);
        let b = s.parse::<f64>().ok().map(f64::to_bits);
        assert_eq!(a, b, "{s:?}");
    }

    const EDGE_CASES: [&str; 47] = [
        "0",
        "-0",
        "-0.0",
        "+1",
        "1.",
        ".5",
        "-.5",
        ".",
        "-",
        "+",
        "",
        "1e",
        "1e+",
        "1e-",
        "1e5",
        "1E-5",
        "1.5e22",
        "1e23",
        "1e-22",
        "1e-23",
        "9007199254740992",
        "9007199254740993",
        "9007199254740993.0",
        "0.1",
        "0.2",
        "0.3",
        "123456789012345678",
        "1234567890123456789",
        "12345678901234567890",
        "00000000000000000000001",
        "inf",
        "-inf",
        "NaN",
        "nan",
        "infinity",
        "1.0.0",
        "1e5e5",
        "--1",
        "1-",
        "0x10",
        "1_0",
        "3.14159265358979323846",
        "-61.086524",
        "8.333333e-03",
        "1.0E+00",
        "1e0000022",
        "1e00023",
    ];

    #[test]
    fn equals_std_on_edge_cases() {
        for s in EDGE_CASES {
            same(s);
        }
    }

    /// `parse_prefix` inside a buffer: where it gives a value that ends at a separator, that is
    /// the whole token and its value is `str::parse`'s; where the token goes on, the caller
    /// falls back to `parse_bytes`.
    #[test]
    fn prefix_in_a_buffer_equals_std_on_edge_cases() {
        for s in EDGE_CASES {
            for sep in ["", " ", "\n", "\t", "\r\n", "x", "-", "e5", ".5"] {
                let buf = format!("7 {s}{sep}");
                let b = buf.as_bytes();
                let token_end = b[2..]
                    .iter()
                    .position(|c| c.is_ascii_whitespace())
                    .map_or(b.len(), |p| p + 2);
                if let Some((v, end)) = parse_prefix(b, 2) {
                    if b.get(end).is_none_or(|c| c.is_ascii_whitespace()) {
                        assert_eq!(end, token_end, "{buf:?}");
                        let expect = buf[2..end].parse::<f64>().ok().map(f64::to_bits);
                        assert_eq!(Some(v.to_bits()), expect, "{buf:?}");
                    }
                }
            }
        }
        // The fast path does apply to the values motion files are made of.
        for (token, value) in [("-61.086524", -61.086524), ("8.333333e-03", 8.333333e-03)] {
            let buf = format!("7 {token} ");
            assert_eq!(
                parse_prefix(buf.as_bytes(), 2),
                Some((value, 2 + token.len())),
                "{buf:?}"
            );
        }
    }

    #[test]
    fn equals_std_on_random_decimals() {
        // A small xorshift generator: deterministic, no dependency.
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..200_000 {
            let r = next();
            let int = (r >> 20) % 100_000;
            let fd = (r % 17) as usize;
            let frac = next() % 10u64.pow(fd as u32).max(1);
            let sign = if r & 1 == 1 { "-" } else { "" };
            let mut s = if fd == 0 {
                format!("{sign}{int}")
            } else {
                format!("{sign}{int}.{frac:0fd$}")
            };
            if r & 2 == 2 {
                s.push_str(&format!("e{}", (next() % 50) as i64 - 25));
            }
            same(&s);
            // Shortest round-trip representations of random doubles (what the writer emits).
            let d = f64::from_bits(next() >> 2) * if r & 4 == 4 { 1.0 } else { -1.0 };
            if d.is_finite() {
                same(&format!("{d}"));
                same(&format!("{d:e}"));
            }
            same(&format!("{}", (next() % 1_000_000_000) as f64 / 1e6));
        }
    }
}
