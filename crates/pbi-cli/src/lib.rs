//! # pbi-cli
//!
//! The `pbi` binary and the pieces it is made of: scenario files ([`scenario`]), run summaries
//! ([`summary`]) and CSV output ([`output`]).

pub mod imu;
pub mod measured;
pub mod output;
pub mod plot;
pub mod scenario;
pub mod summary;
pub mod sweep;
