//! One entry point for every model: PBI here, moving force and moving oscillator in the
//! `baselines` crate, so that runs and sweeps treat them alike.

use crate::error::SolverError;
use crate::solve::{Response, Solver};
use crate::walk::Walker;

/// A model that simulates walkers crossing a bridge.
pub trait Simulate {
    /// Short name: `pbi`, `mf`, `mo`.
    fn model(&self) -> &'static str;
    /// Simulates the crossing and the free vibration after it.
    fn simulate(&mut self, walkers: &[Walker]) -> Result<Response, SolverError>;
}

impl Simulate for Solver {
    fn model(&self) -> &'static str {
        "pbi"
    }
    fn simulate(&mut self, walkers: &[Walker]) -> Result<Response, SolverError> {
        self.run(walkers)
    }
}
