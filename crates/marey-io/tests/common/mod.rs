//! Helpers shared by the integration tests: where ../shared/data is, and file walking.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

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
