//! Force impulses on the deck besides the walkers.

use crate::system::CoupledSystem;
use nalgebra::DVector;
use pbi_types::ParameterError;

/// A force impulse on the deck, as a hammer blow or a heel drop gives: at `time_s` the deck's
/// modal velocities jump by `ψ(x) I` (unit modal masses) and each walker's velocity relative
/// to its contact point by `−ψ_pᵀ ψ(x) I` (the body, held by its spring and damper, does not
/// jump). Added to a run (`Solver::run_with_impulses`), the difference from the same run
/// without it is the impulse response of the deck *with the walkers walking*: with either
/// heel-strike rule the run is affine in its impulses (tested).
#[derive(
    schemars::JsonSchema, Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize,
)]
#[serde(deny_unknown_fields)]
pub struct Impulse {
    /// When \[s\] (within the run, before its end).
    pub time_s: f64,
    /// Where on the deck \[m\].
    pub position_m: f64,
    /// Its size, ∫F dt \[N·s\], up positive.
    pub impulse_n_s: f64,
}

impl Impulse {
    /// Checks what can be checked without the run: the time finite and ≥ 0, the position on a
    /// deck of `deck_length_m`, the size finite; errors keyed `impulses[index].…`. (The run
    /// checks the time against its end.)
    pub fn check(&self, index: usize, deck_length_m: f64) -> Result<(), ParameterError> {
        let key = |k: &str| format!("impulses[{index}].{k}");
        if !(self.time_s.is_finite() && self.time_s >= 0.0) {
            return Err(ParameterError::new(
                key("time_s"),
                self.time_s,
                "finite and ≥ 0 s",
            ));
        }
        if !(self.position_m.is_finite() && (0.0..=deck_length_m).contains(&self.position_m)) {
            return Err(ParameterError::new(
                key("position_m"),
                self.position_m,
                format!("must lie on the deck, [0, {deck_length_m}] m"),
            ));
        }
        if !self.impulse_n_s.is_finite() {
            return Err(ParameterError::new(
                key("impulse_n_s"),
                self.impulse_n_s,
                "must be finite",
            ));
        }
        Ok(())
    }
}

/// Applies an impulse's jump of the modal velocities `dv` (= ψ(x) I) to the state `x` of
/// `system`: the deck's modal velocities, and each walker's relative velocity by `−ψ_pᵀ dv`.
pub(super) fn kick(system: &CoupledSystem, x: &mut DVector<f64>, dv: &DVector<f64>) {
    let layout = system.layout();
    for (j, d) in dv.iter().enumerate() {
        x[layout.eta_dot(j)] += d;
    }
    for (p, contact) in system.contacts.iter().enumerate() {
        x[layout.w_dot(p)] -= contact.psi.dot(dv);
    }
}

/// The run's impulses in time order: (time [s], the jump of the modal velocities ψ(x) I).
pub(super) type Kicks = std::iter::Peekable<std::vec::IntoIter<(f64, DVector<f64>)>>;
