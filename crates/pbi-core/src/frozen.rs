//! Frozen-time coupled modes: the eigenvalues of the coupled system with one walker standing
//! at each position, giving the coupled frequencies and damping ratios along the span.

use crate::solve::Solver;
use pbi_types::{ModelError, Walker};
use serde::Serialize;

/// One coupled mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CoupledMode {
    /// Damped natural frequency |Im λ| / 2π \[Hz\].
    pub frequency_hz: f64,
    /// Undamped natural frequency |λ| / 2π \[Hz\].
    pub natural_frequency_hz: f64,
    /// Damping ratio −Re λ / |λ| [-].
    pub damping_ratio: f64,
}

/// The coupled modes with the walker at one position.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrozenModes {
    /// Walker position \[m\].
    pub position_m: f64,
    /// Oscillatory modes (Im λ > 0), lowest frequency first.
    pub modes: Vec<CoupledMode>,
}

/// Coupled modes with `walker` standing at each of `positions_m`.
pub fn frozen_modes(
    solver: &Solver,
    walker: &Walker,
    positions_m: &[f64],
) -> Result<Vec<FrozenModes>, ModelError> {
    let walkers = std::slice::from_ref(walker);
    positions_m
        .iter()
        .map(|&x| {
            let system = solver.system(walkers, &[(0, x)])?;
            let mut modes: Vec<CoupledMode> = system
                .scaled_a()
                .complex_eigenvalues()
                .iter()
                .filter(|l| l.im > 0.0)
                .map(|l| CoupledMode {
                    frequency_hz: l.im / (2.0 * std::f64::consts::PI),
                    natural_frequency_hz: l.norm() / (2.0 * std::f64::consts::PI),
                    damping_ratio: -l.re / l.norm(),
                })
                .collect();
            modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
            Ok(FrozenModes {
                position_m: x,
                modes,
            })
        })
        .collect()
}
