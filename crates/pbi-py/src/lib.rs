//! # pbi-py
//!
//! The Python bindings of pbi: the extension module `pbi._pbi` of the `pbi` package
//! (`python/pbi/`), built by maturin (`pip install .` at the repository's root). The package
//! wraps these classes and functions with docstrings, type stubs and the pandas and Dask
//! helpers; the heavy work runs here, with the GIL released.

mod data;
mod errors;
mod model;
mod study;
mod value;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _pbi(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::Bridge>()?;
    m.add_class::<model::Scenario>()?;
    m.add_class::<model::Response>()?;
    m.add_class::<model::Run>()?;
    m.add_function(wrap_pyfunction!(model::default_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(model::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(model::_bridge, m)?)?;
    m.add_function(wrap_pyfunction!(model::_scenario, m)?)?;
    study::register(m)?;
    Ok(())
}
