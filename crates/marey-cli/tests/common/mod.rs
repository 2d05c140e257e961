//! Shared helpers of the CLI tests: running the binary, finding ../shared/data, temporary
//! directories, and an independent TRS-to-matrix implementation.

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// `../shared/data` from the project root, if present.
pub fn data(rel: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    let p = root.join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} is missing", p.display());
        None
    }
}

/// A fresh, empty temporary directory for one test.
pub fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("marey-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("create temp dir");
    d
}

/// Runs `marey` with these arguments.
pub fn marey<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_marey"))
        .args(args)
        .output()
        .expect("run marey")
}

/// Runs `marey`, asserting success, and returns stdout.
pub fn ok<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> String {
    let out = marey(args);
    assert!(
        out.status.success(),
        "exit status {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

/// Column-major 4x4 product `a * b`.
pub fn mul(a: &[f64; 16], b: &[f64; 16]) -> [f64; 16] {
    let mut m = [0.0; 16];
    for c in 0..4 {
        for r in 0..4 {
            m[4 * c + r] = (0..4).map(|k| a[4 * k + r] * b[4 * c + k]).sum();
        }
    }
    m
}

/// Column-major matrix of translation `t`, unit quaternion `q` (x, y, z, w) and scale `s`:
/// `T * R * S`.
pub fn trs(t: [f64; 3], q: [f64; 4], s: [f64; 3]) -> [f64; 16] {
    let [x, y, z, w] = q;
    // Rotation matrix rows.
    let r = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    let mut m = [0.0; 16];
    for c in 0..3 {
        for row in 0..3 {
            m[4 * c + row] = r[row][c] * s[c];
        }
    }
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    m[15] = 1.0;
    m
}

/// An array of `K` numbers from JSON.
pub fn arr<const K: usize>(v: &serde_json::Value) -> [f64; K] {
    let a = v.as_array().expect("an array");
    assert_eq!(a.len(), K, "{v}");
    let mut out = [0.0; K];
    for (o, x) in out.iter_mut().zip(a) {
        *o = x.as_f64().expect("a number");
    }
    out
}

/// A parsed NPY file: shape and float64 values.
pub struct Npy {
    pub shape: Vec<usize>,
    pub values: Vec<f64>,
    pub header: String,
}

/// Parses an NPY 1.0 file of little-endian float64 in C order, checking its header.
pub fn read_npy(bytes: &[u8]) -> Npy {
    assert_eq!(&bytes[..6], b"\x93NUMPY", "magic");
    assert_eq!(&bytes[6..8], &[1, 0], "version 1.0");
    let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + hlen) % 16, 0, "header not aligned");
    let header = std::str::from_utf8(&bytes[10..10 + hlen])
        .expect("ascii header")
        .to_string();
    assert!(header.ends_with('\n'), "{header:?}");
    assert!(header.starts_with('{'), "{header:?}");
    assert!(header.contains("'descr': '<f8'"), "{header:?}");
    assert!(header.contains("'fortran_order': False"), "{header:?}");
    let open = header.find("'shape': (").expect("shape") + "'shape': (".len();
    let close = open + header[open..].find(')').expect("shape end");
    let shape: Vec<usize> = header[open..close]
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().expect("a dimension"))
        .collect();
    let data = &bytes[10 + hlen..];
    let n: usize = shape.iter().product();
    assert_eq!(data.len(), n * 8, "data length for shape {shape:?}");
    let values = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    Npy {
        shape,
        values,
        header,
    }
}

/// Runs `marey args`, asserting exit status 1, empty stdout and a single stderr line that
/// starts with "marey: " and contains every `want`. Returns the line.
pub fn fails(args: &[&str], want: &[&str]) -> String {
    let out = marey(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err:?}");
    let line = lines[0];
    assert!(line.starts_with("marey: "), "{line}");
    for w in want {
        assert!(line.contains(w), "{args:?}: {w:?} not in {line:?}");
    }
    for bad in ["panicked", "backtrace", "RUST_BACKTRACE", "internal error"] {
        assert!(!line.contains(bad), "{line}");
    }
    line.to_string()
}
