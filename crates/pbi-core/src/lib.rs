//! # pbi-core
//!
//! The coupled, time-varying pedestrian-bridge interaction (PBI) model of the paper: the
//! condensed FE bridge of [`fe_beam`] and the walkers of [`biodyn`] coupled through moving
//! contact points, solved step by step (Fig. 5): during each step (1/F_p) the contacts stand
//! still and the coupled system is linear, time-invariant and autonomous; at a heel strike the
//! contact moves and ẇ takes the heel-strike velocity; the state at the end of a step is the
//! initial condition of the next. After the last walker leaves, the bridge rings down freely.
//!
//! * [`system`]: the coupled state-space `ẋ = A x + b` of one configuration;
//! * [`exact`]: exact propagation (eigen-decomposition, or the matrix exponential);
//! * [`stepping`]: Newmark-β and RK4;
//! * [`propagate`]: the plug-in point for integrators of one's own;
//! * [`solve`]: the event-driven procedure and its options and results;
//! * [`frozen`]: coupled modes with the walker standing still along the span;
//! * [`simd`]: which instruction set the fast kernels use (`PBI_SIMD=portable` forces none).
//!
//! Walkers, the response and its channels, the output options and the [`Simulate`] trait are
//! the vocabulary this solver shares with the baselines (crate `pbi-types`), re-exported here
//! with the bridge and pedestrian types the API takes.
//!
//! ```
//! use pbi_core::{BridgeSpec, Channel, Gait, HeelStrikeRule, Pedestrian, Placement, Solver,
//!     SolverOptions, Walker};
//! let bridge = BridgeSpec::paper_beam().build()?;
//! let gait = Gait { pace_frequency_hz: 1.9, step_length_m: 0.7 };
//! let walker = Walker::crossing(&bridge, Pedestrian::SA, gait, &Placement::Nodes, 0.0,
//!     HeelStrikeRule::Set)?;
//! let response = Solver::new(&bridge, SolverOptions::default())?.run(&[walker])?;
//! assert_eq!(response.samples, 21_019);
//! let peak = response.channel(Channel::ResponseAccel).unwrap().iter().fold(0.0f64, |m, a| m.max(a.abs()));
//! assert!(peak > 0.1 && peak < 2.0);
//! # Ok::<(), pbi_core::ModelError>(())
//! ```

pub mod exact;
pub mod frozen;
pub mod propagate;
pub mod secular;
pub mod simd;
pub mod solve;
pub mod stepping;
pub mod system;

pub use biodyn::{Gait, HeelStrikeRule, Pedestrian};
pub use fe_beam::{Bridge, BridgeSpec};
pub use pbi_types::{
    BridgeOperators, Channel, Direction, EventRecord, Footfall, ModelError, OutputOptions,
    ParameterError, Placement, Response, Simulate, SolveStats, Track, Walker,
};
pub use solve::{Impulse, Integrator, Solver, SolverOptions};
pub use system::{CoupledSystem, StateLayout};

impl Simulate for Solver {
    fn model(&self) -> &'static str {
        "pbi"
    }
    fn simulate(&mut self, walkers: &[Walker]) -> Result<Response, ModelError> {
        self.run(walkers)
    }
}
