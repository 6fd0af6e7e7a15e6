//! # pbi-testing
//!
//! What pbi's own tests and fuzz targets share, kept out of the public API of the crates they
//! test (a dev-dependency of pbi-core, pbi-baselines and pbi-study, a dependency of `fuzz/`;
//! never published):
//!
//! * [`dopri5`]: an adaptive reference integrator, independent of the solvers, that the tests
//!   of pbi-core and the baselines check their integrators against;
//! * [`from_bytes`]: every reader of pbi driven from raw bytes, as the fuzz targets drive them
//!   and as pbi-study's tests replay what fuzzing found.

mod dopri5;
pub mod from_bytes;

pub use dopri5::dopri5;
