//! The one error type of marey-io.
//!
//! Every variant names the file, where in it the problem is (a line number for BVH, a JSON pointer
//! such as `/animations/0/samplers/1/output` for glTF), what was found and what was expected.

use std::fmt;
use std::path::{Path, PathBuf};

/// `Result<T, marey_io::Error>`.
pub type Result<T> = core::result::Result<T, Error>;

/// Everything that can go wrong reading or writing an animation file.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// The operating system refused to read or write a file.
    Io {
        /// The file.
        path: PathBuf,
        /// What was being done, e.g. `"reading"`, `"renaming the temporary file"`.
        action: &'static str,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A text file (BVH) does not follow its grammar at `line`.
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was found there (a token, or `"end of file"`).
        found: String,
        /// What was expected instead.
        expected: String,
    },
    /// A glTF document is malformed or inconsistent at a JSON pointer.
    Gltf {
        /// The file.
        path: PathBuf,
        /// JSON pointer to the offending item, e.g. `/accessors/3/count`; `""` for the whole file.
        pointer: String,
        /// What was wrong: what was found and what was expected.
        message: String,
    },
    /// The engine refused the data (for example a skeleton whose parents form a cycle).
    Engine {
        /// The file.
        path: PathBuf,
        /// What was being built.
        context: String,
        /// The engine's error.
        source: marey::Error,
    },
    /// A request that the writer or converter cannot honour (for example an unknown channel
    /// order, or a file extension that is neither `.bvh`, `.gltf` nor `.glb`).
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What was asked and what is possible.
        message: String,
    },
}

impl Error {
    /// The file the error is about.
    #[must_use]
    pub fn path(&self) -> &Path {
        match self {
            Error::Io { path, .. }
            | Error::Syntax { path, .. }
            | Error::Gltf { path, .. }
            | Error::Engine { path, .. }
            | Error::Unsupported { path, .. } => path,
        }
    }

    pub(crate) fn io(path: &Path, action: &'static str, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            action,
            source,
        }
    }

    /// An [`Error::Io`] of kind `kind` worded by marey-io (`message` is printed after the path,
    /// alone), e.g. a missing output folder.
    pub(crate) fn io_message(
        path: &Path,
        action: &'static str,
        kind: std::io::ErrorKind,
        message: impl Into<String>,
    ) -> Self {
        Error::io(path, action, std::io::Error::new(kind, message.into()))
    }

    pub(crate) fn gltf(
        path: &Path,
        pointer: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Error::Gltf {
            path: path.to_path_buf(),
            pointer: pointer.into(),
            message: message.into(),
        }
    }

    pub(crate) fn unsupported(path: &Path, message: impl Into<String>) -> Self {
        Error::Unsupported {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }

    pub(crate) fn engine(path: &Path, context: impl Into<String>, source: marey::Error) -> Self {
        Error::Engine {
            path: path.to_path_buf(),
            context: context.into(),
            source,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io {
                path,
                action,
                source,
            } => {
                let path = path.display();
                match source.kind() {
                    std::io::ErrorKind::IsADirectory => {
                        write!(f, "{path}: a directory, not a file")
                    }
                    std::io::ErrorKind::NotFound if *action == "reading" => {
                        write!(f, "{path}: no such file")
                    }
                    // Errors marey-io words itself (see `Error::io_message`) read alone.
                    _ if source.get_ref().is_some() => write!(f, "{path}: {source}"),
                    _ => write!(f, "{path}: error {action}: {source}"),
                }
            }
            Error::Syntax {
                path,
                line,
                found,
                expected,
            } => write!(
                f,
                "{}:{line}: expected {expected}, found {found}",
                path.display()
            ),
            Error::Gltf {
                path,
                pointer,
                message,
            } => {
                if pointer.is_empty() {
                    write!(f, "{}: {message}", path.display())
                } else {
                    write!(f, "{}: {pointer}: {message}", path.display())
                }
            }
            Error::Engine {
                path,
                context,
                source,
            } => write!(f, "{}: {context}: {source}", path.display()),
            Error::Unsupported { path, message } => write!(f, "{}: {message}", path.display()),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            Error::Engine { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// `n` and the noun, plural unless `n` is 1: `1 frame`, `3 frames`, `2 matrices`.
pub(crate) fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else if let Some(stem) = noun.strip_suffix("ix") {
        format!("{n} {stem}ices")
    } else if let Some(stem) = noun.strip_suffix("ex") {
        format!("{n} {stem}ices")
    } else {
        format!("{n} {noun}s")
    }
}
