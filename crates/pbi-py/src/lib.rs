//! # pbi-py
//!
//! The Python bindings of pbi: the extension module `pbi._pbi` of the `pbi` package
//! (`python/pbi/`), built by maturin (`pip install .` at the repository's root). The package
//! wraps these classes and functions with docstrings, type stubs and the pandas and Dask
//! helpers; the heavy work runs here, with the GIL released.

mod bridge;
mod data;
mod errors;
mod lateral;
mod run;
mod scenario;
mod study;
mod value;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _pbi(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<bridge::Bridge>()?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<run::Response>()?;
    m.add_class::<run::Run>()?;
    m.add_function(wrap_pyfunction!(scenario::default_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(bridge::_bridge, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(run::_run, m)?)?;
    m.add_function(wrap_pyfunction!(run::_response, m)?)?;
    study::register(m)?;
    lateral::register(m)?;
    Ok(())
}
