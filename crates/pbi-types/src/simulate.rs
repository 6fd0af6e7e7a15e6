//! One entry point for every model (PBI in `pbi-core`, moving force and moving oscillator in
//! `pbi-baselines`), so that runs and sweeps treat them alike.

use crate::error::ModelError;
use crate::response::Response;
use crate::walker::Walker;

/// A model that simulates walkers crossing a bridge.
pub trait Simulate {
    /// Short name: `pbi`, `mf`, `mo`.
    fn model(&self) -> &'static str;
    /// Simulates the crossing and the free vibration after it.
    fn simulate(&mut self, walkers: &[Walker]) -> Result<Response, ModelError>;
}
