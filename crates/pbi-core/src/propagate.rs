//! The plug-in point for integrators. Between two events the contacts stand still and the
//! coupled system is linear and time-invariant, `ẋ = A x + b`; written about its equilibrium
//! `x_eq` (`A x_eq + b = 0`), the deviation `x̃ = x − x_eq` obeys `dx̃/dt = A x̃`. An integrator
//! is a way to advance `x̃` over a time: [`Integrate`] builds one [`Propagate`] per
//! configuration (the solver caches and reuses it), and the solver calls it for every output
//! sample and to the next event.
//!
//! The built-in integrators ([`crate::Integrator`]) are implemented through this interface,
//! except the exact one, whose modal form writes the samples of every channel in place (see
//! `solve`), and the structured one, which builds no configurations. A program adds its own
//! with [`crate::Integrator::Custom`]:
//!
//! ```
//! use std::sync::Arc;
//! use nalgebra::{DMatrix, DVector};
//! use pbi_core::propagate::{Integrate, Propagate};
//! use pbi_core::{BridgeSpec, CoupledSystem, Integrator, ModelError, Solver, SolverOptions};
//!
//! /// nalgebra's matrix exponential: `x̃(t + τ) = e^{Aτ} x̃(t)`.
//! #[derive(Debug)]
//! struct Expm;
//! struct Step(DMatrix<f64>);
//!
//! impl Propagate for Step {
//!     fn advance(&self, x: &mut DVector<f64>, tau_s: f64) -> Result<(), ModelError> {
//!         *x = (&self.0 * tau_s).exp() * &*x;
//!         Ok(())
//!     }
//! }
//! impl Integrate for Expm {
//!     fn propagator(&self, s: &CoupledSystem, _: f64) -> Result<Box<dyn Propagate>, ModelError> {
//!         Ok(Box::new(Step(s.a.clone())))
//!     }
//! }
//! let integrator = Integrator::Custom(Arc::new(Expm));
//! let options = SolverOptions { integrator, modes: Some(2), ..Default::default() };
//! let solver = Solver::new(&BridgeSpec::paper_beam().build()?, options)?;
//! # Ok::<(), ModelError>(())
//! ```

use crate::exact::Dense;
use crate::stepping::{Newmark, Rk4};
use crate::system::CoupledSystem;
use nalgebra::DVector;
use pbi_types::ModelError;

/// Advances the deviation from equilibrium of one configuration.
pub trait Propagate: Send + Sync {
    /// Advances `deviation` (`x̃ = x − x_eq`) by `tau_s` \[s\] (0 ≤ `tau_s`, at most a few
    /// output steps) under `dx̃/dt = A x̃`.
    fn advance(&self, deviation: &mut DVector<f64>, tau_s: f64) -> Result<(), ModelError>;
}

/// Builds the propagator of each configuration: an integrator.
pub trait Integrate: Send + Sync + std::fmt::Debug {
    /// The propagator of `system` (its `a` is A; `b` and the equilibrium are the solver's);
    /// `output_step_s` is the sample interval \[s\], the usual `tau_s` of the propagator. An
    /// error (an unstable step, a failed decomposition) stops the run with it.
    fn propagator(
        &self,
        system: &CoupledSystem,
        output_step_s: f64,
    ) -> Result<Box<dyn Propagate>, ModelError>;
}

impl Propagate for Dense {
    fn advance(&self, deviation: &mut DVector<f64>, tau_s: f64) -> Result<(), ModelError> {
        Dense::advance(self, deviation, tau_s);
        Ok(())
    }
}

/// A step-by-step engine that integrates the full inhomogeneous state, advancing the deviation
/// through its equilibrium.
pub(crate) struct AboutEquilibrium<E> {
    pub(crate) engine: E,
    pub(crate) equilibrium: DVector<f64>,
}

impl Propagate for AboutEquilibrium<Newmark> {
    fn advance(&self, deviation: &mut DVector<f64>, tau_s: f64) -> Result<(), ModelError> {
        let mut x = &*deviation + &self.equilibrium;
        self.engine.advance(&mut x, tau_s)?;
        *deviation = x - &self.equilibrium;
        Ok(())
    }
}

impl Propagate for AboutEquilibrium<Rk4> {
    fn advance(&self, deviation: &mut DVector<f64>, tau_s: f64) -> Result<(), ModelError> {
        let mut x = &*deviation + &self.equilibrium;
        self.engine.advance(&mut x, tau_s);
        *deviation = x - &self.equilibrium;
        Ok(())
    }
}
