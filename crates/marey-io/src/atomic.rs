//! Atomic file writes: the bytes go to a temporary file in the destination's directory, which is
//! flushed to disk and then renamed over the destination. Readers see either the old file or the
//! complete new one, never a half-written file; on any error the temporary file is removed.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, Result};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically (temporary file in the same directory, then rename).
///
/// # Errors
/// [`Error::Io`] naming `path` when `path` is a directory, its folder does not exist (the
/// message names the folder) or is not writable, the disk is full, or the rename fails. The
/// destination is then untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| Error::unsupported(path, "the destination has no file name"))?;
    // Said plainly, before the temporary file's error would say it obliquely.
    if path.is_dir() {
        return Err(Error::io_message(
            path,
            "writing",
            std::io::ErrorKind::IsADirectory,
            "a directory, not a file",
        ));
    }
    if !dir.is_dir() {
        let (kind, problem) = if dir.exists() {
            (std::io::ErrorKind::NotADirectory, "is not a folder")
        } else {
            (std::io::ErrorKind::NotFound, "does not exist")
        };
        return Err(Error::io_message(
            path,
            "writing",
            kind,
            format!("the output folder {} {problem}", dir.display()),
        ));
    }
    let tmp = dir.join(format!(
        ".{}.tmp-{}-{}",
        file_name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = (|| {
        let mut f = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .map_err(|e| Error::io(path, "creating the temporary file", e))?;
        f.write_all(bytes)
            .map_err(|e| Error::io(path, "writing the temporary file", e))?;
        f.sync_all()
            .map_err(|e| Error::io(path, "flushing the temporary file", e))?;
        drop(f);
        fs::rename(&tmp, path).map_err(|e| Error::io(path, "renaming the temporary file", e))
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Writes several files, each atomically (a `.gltf` and its `.bin`): the companions first, the
/// main file last, so that a reader never finds a main file whose companions are missing.
pub(crate) fn write_all_atomic(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    for (p, b) in files {
        write_atomic(p, b)?;
    }
    Ok(())
}
