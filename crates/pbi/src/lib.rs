//! # pbi
//!
//! Footbridge vibration under walking people, including the two-way interaction between
//! walker and structure (the pedestrian-bridge interaction model of Gomez et al.,
//! *Experimental verification of a substructure-based model to describe pedestrian-bridge
//! interaction*), the moving-force and moving-oscillator models beside it, and the studies
//! engineers run with them. This crate re-exports the whole public API, so that a program
//! depends on it alone, one module per part, each also a crate of its own: [`fe_beam`] (the
//! bridge), [`biodyn`] (the walker's body), [`types`] (what every model shares: walkers,
//! responses, `Simulate`), [`core`] (the PBI solver), [`baselines`] (moving force and
//! oscillator), [`metrics`], [`guidelines`], [`crowd`], [`study`] (scenario files and every
//! study as a request run into a report) and [`param`] (the parameter error). The facade adds
//! no path of its own: a type is named under its part (each part also re-exports the types its
//! API takes, so that it stands alone as a crate: `pbi::core::Walker` is `pbi::types::Walker`).
//!
//! A scenario file, then a scenario built in code, through the three models:
//!
//! ```
//! use pbi::study::scenario::WalkRaw;
//! use pbi::study::{MODELS, RunSummary, ScenarioFile, load_scenario};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/examples/crowd/group.toml");
//! let from_file = load_scenario(Some(path.as_ref()))?;
//! let walk = WalkRaw { pace_frequency_hz: Some(2.0), ..Default::default() };
//! let in_code = ScenarioFile { walk: Some(walk), ..Default::default() }.build(None)?;
//! for scenario in [from_file, in_code] {
//!     let walkers = scenario.run_walkers()?;
//!     for model in MODELS {
//!         let s = RunSummary::of(model, &scenario.simulate(model, &walkers)?, scenario.signal)?;
//!         println!("{}, {model}: peak {:.3} m/s², {}", scenario.name, s.peak_accel_m_s2,
//!             s.comfort_class.label());
//!     }
//! }
//! # Ok::<(), pbi::study::StudyError>(())
//! ```
//!
//! One crossing from the parts, without a scenario:
//!
//! ```
//! use pbi::biodyn::{Gait, HeelStrikeRule, Pedestrian};
//! use pbi::core::{Solver, SolverOptions};
//! use pbi::fe_beam::BridgeSpec;
//! use pbi::types::{Channel, Placement, Simulate, Walker};
//! let bridge = BridgeSpec::paper_beam().build()?;
//! let gait = Gait { pace_frequency_hz: 1.9, step_length_m: 0.7 };
//! let walker = Walker::crossing(&bridge, Pedestrian::SA, gait, &Placement::Nodes, 0.0,
//!     HeelStrikeRule::Set)?;
//! let response = Solver::new(&bridge, SolverOptions::default())?.simulate(&[walker])?;
//! let peak = pbi::metrics::peak(response.channel(Channel::ResponseAccel).unwrap());
//! assert!(peak > 0.5 && peak < 2.0);
//! # Ok::<(), pbi::types::ModelError>(())
//! ```

pub use biodyn;
pub use crowd;
pub use fe_beam;
pub use pbi_baselines as baselines;
pub use pbi_core as core;
pub use pbi_guidelines as guidelines;
pub use pbi_lateral as lateral;
pub use pbi_metrics as metrics;
pub use pbi_param as param;
pub use pbi_study as study;
pub use pbi_types as types;
