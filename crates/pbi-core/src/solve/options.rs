//! What the PBI solver is asked for: the shared output options and its own.

use crate::propagate::Integrate;
use pbi_types::OutputOptions;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How the coupled system is integrated between events.
#[derive(schemars::JsonSchema, Debug, Clone, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Integrator {
    /// Whichever of `exact` and `structured` the run's estimated cost favours (default): the
    /// exact engine for a single walker and for a few at a time, the structured integrator for
    /// crowds. The estimate reads only the run's inputs (the walkers' times on the deck and
    /// footfalls, the modes and the sample rate), so the choice is the same on any machine and
    /// any number of threads; both are exact, they differ by rounding (below 1e-11 of the
    /// peak on the crowd tests).
    #[default]
    Auto,
    /// Exact: eigen-decomposition of each configuration, O(states) per sample and channel
    /// (falls back to `exact_dense` for a configuration whose eigenvectors are
    /// ill-conditioned).
    Exact,
    /// Exact by the matrix exponential, O(states²) per sample: the reference.
    ExactDense,
    /// Exact to rounding by the matrix exponential's Taylor series applied through the
    /// system's structure (walkers couple only through the bridge's modes), never forming a
    /// matrix: O(modes × walkers on the deck) per term of each step between events (plus
    /// O(modes²) with a full modal damping), with no decomposition at events. For crowds, where the exact engine's decompositions grow with the cube of the
    /// walkers on the deck.
    Structured,
    /// Newmark-β with time step ≤ `time_step_s` \[s\] (average acceleration: β = 1/4, γ = 1/2).
    Newmark {
        /// β [-] (default 0.25).
        #[serde(default = "quarter")]
        beta: f64,
        /// γ [-] (default 0.5).
        #[serde(default = "half")]
        gamma: f64,
        /// Largest time step \[s\]; the output step is divided into equal steps no longer.
        time_step_s: f64,
    },
    /// Classic fourth-order Runge-Kutta with time step ≤ `time_step_s` \[s\], checked against its
    /// stability limit before the run.
    Rk4 {
        /// Largest time step \[s\].
        time_step_s: f64,
    },
    /// An integrator of one's own ([`crate::propagate`]); not in files.
    #[serde(skip)]
    #[schemars(skip)]
    Custom(Arc<dyn Integrate>),
}

impl PartialEq for Integrator {
    /// Built-in integrators by their parameters; custom ones by identity.
    fn eq(&self, other: &Integrator) -> bool {
        use Integrator::*;
        match (self, other) {
            (Auto, Auto) | (Exact, Exact) | (ExactDense, ExactDense) | (Structured, Structured) => {
                true
            }
            (
                Newmark {
                    beta: b1,
                    gamma: g1,
                    time_step_s: h1,
                },
                Newmark {
                    beta: b2,
                    gamma: g2,
                    time_step_s: h2,
                },
            ) => (b1, g1, h1) == (b2, g2, h2),
            (Rk4 { time_step_s: h1 }, Rk4 { time_step_s: h2 }) => h1 == h2,
            (Custom(a), Custom(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

fn quarter() -> f64 {
    0.25
}
fn half() -> f64 {
    0.5
}

/// What the PBI solver computes and outputs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SolverOptions {
    /// What every model records and how: sample rate, free vibration, response point,
    /// channels, the walkers' weight.
    pub output: OutputOptions,
    /// Integrator (default auto: exact, or structured for crowds).
    pub integrator: Integrator,
    /// Keep the absolute body displacement (and velocity, before the heel-strike rule) continuous
    /// when the contact moves: `w ← w + (r_old − r_new)·y` (default false: `w` carried over).
    pub continuous_body_motion: bool,
    /// Keep the state before and after every event (default false).
    pub record_events: bool,
    /// Number of bridge modes kept (default: all, which is exact).
    pub modes: Option<usize>,
}
