//! `marey._marey._cli_main`: the `marey` command line (marey-cli's library) inside the wheel, so
//! that `pip install` gives the `marey` command (`python/marey/_cli.py`, `[project.scripts]`),
//! the same program as the binary of `cargo install --path crates/marey-cli`.

use pyo3::prelude::*;

/// Runs the `marey` command line on `argv` (the program name first, as `sys.argv`) and returns
/// its exit status (0 success, 1 a user error, 2 `ik` did not reach its target). It writes to
/// the process's stdout and stderr itself; the GIL is released while it runs.
#[pyfunction]
fn _cli_main(py: Python<'_>, argv: Vec<std::ffi::OsString>) -> i32 {
    py.detach(|| marey_cli::main_with_args(argv))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_cli_main, m)?)
}
