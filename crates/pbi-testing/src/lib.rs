//! # pbi-testing
//!
//! What pbi's own tests and fuzz targets share, kept out of the public API of the crates they
//! test (a dev-dependency of pbi-study, a dependency of `fuzz/`; never published): every reader
//! of pbi driven from raw bytes ([`from_bytes`]), as the fuzz targets drive them and as
//! pbi-study's tests replay what fuzzing found.

pub mod from_bytes;
