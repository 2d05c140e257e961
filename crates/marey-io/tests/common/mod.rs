//! Helpers shared by the integration tests: where ../shared/data is, file walking, and the
//! glTF-Validator.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// `../shared/data` next to the project root, or `None` (the caller prints that it skips).
pub fn data_dir() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!("skipped: {} is missing", d.display());
        None
    }
}

/// Every file under `dir` whose extension is one of `exts` (lower case), sorted.
pub fn files_with(dir: &Path, exts: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if let Some(x) = p.extension().and_then(|x| x.to_str()) {
                if exts.contains(&x.to_ascii_lowercase().as_str()) {
                    out.push(p);
                }
            }
        }
    }
    out.sort();
    out
}

/// A fresh empty directory for a test's outputs.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("marey-io-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The Khronos glTF-Validator's script (tests/validator, after `npm ci`), or `None` with a
/// message when node or the package is missing.
pub fn validator() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/validator");
    let ok = dir.join("node_modules/gltf-validator").is_dir()
        && Command::new("node")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
    if ok {
        Some(dir.join("validate.js"))
    } else {
        eprintln!(
            "skipped the glTF-Validator: needs node and `npm ci` in {}",
            dir.display()
        );
        None
    }
}

/// Runs the validator; panics with its report when it finds errors, else returns its `issues`.
pub fn validate(script: &Path, file: &Path) -> serde_json::Value {
    let out = Command::new("node").arg(script).arg(file).output().unwrap();
    let report = String::from_utf8_lossy(&out.stdout);
    let v: serde_json::Value = serde_json::from_str(&report).unwrap_or_else(|e| {
        panic!(
            "{}: no report ({e}): {}",
            file.display(),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let errors = v["issues"]["numErrors"].as_u64().unwrap();
    assert_eq!(
        errors,
        0,
        "{}: {}",
        file.display(),
        serde_json::to_string_pretty(&v["issues"]).unwrap()
    );
    v["issues"].clone()
}

/// Runs the validator on `file` and on `source`, the file it was written from, and panics when
/// `file` has an error the source does not have (an error marey kept, such as an image missing
/// beside the source, is the source's); returns `file`'s `issues`.
pub fn validate_like(script: &Path, file: &Path, source: &Path) -> serde_json::Value {
    let report = |f: &Path| -> serde_json::Value {
        let out = Command::new("node").arg(script).arg(f).output().unwrap();
        serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{}: no report ({e})", f.display()))
    };
    let errors = |v: &serde_json::Value| -> Vec<String> {
        v["issues"]["messages"]
            .as_array()
            .into_iter()
            .flatten()
            .filter(|m| m["severity"] == 0)
            .map(|m| m["code"].as_str().unwrap_or("").to_string())
            .collect()
    };
    let (got, had) = (report(file), report(source));
    let had = errors(&had);
    let new: Vec<String> = errors(&got)
        .into_iter()
        .filter(|c| !had.contains(c))
        .collect();
    assert!(
        new.is_empty(),
        "{}: errors {new:?} that {} does not have: {}",
        file.display(),
        source.display(),
        serde_json::to_string_pretty(&got["issues"]).unwrap()
    );
    got["issues"].clone()
}

/// Standard base64 with padding (for `data:` URIs of hand-made documents).
pub fn b64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for i in 0..4 {
            s.push(if i <= c.len() {
                A[((n >> (18 - 6 * i)) & 63) as usize] as char
            } else {
                '='
            });
        }
    }
    s
}
