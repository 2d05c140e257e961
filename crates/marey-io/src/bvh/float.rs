//! Decimal to `f64`, bit-for-bit equal to `str::parse::<f64>`.
//!
//! The fast path is Clinger's: a decimal `m * 10^e` whose mantissa `m` has at most 53 bits and
//! whose exponent satisfies `|e| <= 22` is one IEEE multiplication or division of two exactly
//! representable numbers, hence correctly rounded, which is what `str::parse` returns. Every
//! other text (more digits, larger exponents, `inf`, `nan`, malformed) goes to `str::parse`.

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
    let n = b.len();
    let mut i = 0;
    let neg = match b.first() {
        Some(b'-') => {
            i = 1;
            true
        }
        Some(b'+') => {
            i = 1;
            false
        }
        _ => false,
    };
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
        let start = i;
        let mut x: i32 = 0;
        while i < n && b[i].is_ascii_digit() && i - start < 4 {
            x = x * 10 + i32::from(b[i] - b'0');
            i += 1;
        }
        if i == start {
            return None;
        }
        e += if eneg { -x } else { x };
    }
    if i != n || m > (1u64 << 53) || !(-22..=22).contains(&e) {
        return None;
    }
    let v = m as f64;
    let v = if e >= 0 {
        v * POW10[e as usize]
    } else {
        v / POW10[(-e) as usize]
    };
    Some(if neg { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::parse;

    fn same(s: &str) {
        let a = parse(s).map(f64::to_bits);
        let b = s.parse::<f64>().ok().map(f64::to_bits);
        assert_eq!(a, b, "{s:?}");
    }

    #[test]
    fn equals_std_on_edge_cases() {
        for s in [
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
        ] {
            same(s);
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
