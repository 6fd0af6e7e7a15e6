//! Errors of the coupled solver.

use fe_beam::BeamError;

/// What went wrong while setting up or running a simulation.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SolverError {
    /// A parameter outside its range.
    #[error("`{key}` = {value}: {allowed}")]
    InvalidParameter {
        /// The key, as in a scenario file.
        key: String,
        /// The value, as text.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The explicit integrator's time step exceeds its stability limit.
    #[error(
        "RK4 time step {time_step_s:e} s exceeds the stability limit {limit_s:e} s of the coupled \
         system (fastest mode {fastest_hz:.1} Hz); set `solver.time_step_s` ≤ {limit_s:e} or use \
         the exact integrator"
    )]
    UnstableTimeStep {
        /// Requested step [s].
        time_step_s: f64,
        /// Largest stable step [s].
        limit_s: f64,
        /// Frequency of the fastest eigenvalue [Hz].
        fastest_hz: f64,
    },
    /// An error of the bridge model.
    #[error(transparent)]
    Beam(#[from] BeamError),
    /// An error of the pedestrian model.
    #[error(transparent)]
    Pedestrian(#[from] biodyn::PedestrianError),
    /// A numerical failure.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

pub(crate) fn invalid(key: &str, value: impl ToString, allowed: impl Into<String>) -> SolverError {
    SolverError::InvalidParameter {
        key: key.into(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

pub(crate) fn positive(key: &str, value: f64) -> Result<f64, SolverError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(key, value, "must be a finite number > 0"))
    }
}

/// `Err` when no walker is given: every model needs at least one.
pub fn require_walkers<T>(walkers: &[T]) -> Result<(), SolverError> {
    if walkers.is_empty() {
        Err(invalid("walkers", "[]", "give at least one walker"))
    } else {
        Ok(())
    }
}
