//! `marey._marey`: the compiled half of the `marey` Python package.
//!
//! This crate only converts: numpy arrays in, slices into `marey`'s batch kernels, numpy arrays
//! out, with the GIL released around the work. The scipy-compatible classes (`Rotation`,
//! `Slerp`, ...) are written in Python on top of these functions (`python/marey/`), and every
//! algorithm is in the `marey` crate, tested there.

use pyo3::prelude::*;

mod cli;
mod convert;
mod curves;
mod interp;
// inverse kinematics
mod ik;
mod order;
mod plot;
mod rotation;
mod scene;
mod skin;

/// The extension module.
#[pymodule]
fn _marey(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    rotation::register(m)?;
    interp::register(m)?;
    curves::register(m)?;
    scene::register(m)?;
    skin::register(m)?;
    ik::register(m)?;
    cli::register(m)?;
    plot::register(m)?;
    Ok(())
}
