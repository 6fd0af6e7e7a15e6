//! # pbi-study
//!
//! What a study with pbi is made of, as a library, so that a program (or the Python package)
//! does everything the `pbi` command does without it:
//!
//! * [`scenario`]: scenario files (TOML) checked once into a [`Scenario`], bridge files of the
//!   three kinds behind one loader ([`load_bridge`]); the models by name ([`Model`]);
//! * [`summary`]: the one summary of a response ([`RunSummary`]);
//! * [`check`](mod@check): the bridge checked to a guideline (HiVoSS, Sétra, UK NA, DG11, ISO 10137),
//!   and the guideline's resonant cases through the models;
//! * [`sweep`]: sweeps of pace over F_p/F_1 (plans, shards, merge) and their summaries;
//! * [`monte_carlo`]: Monte Carlo over a scenario's streams;
//! * [`shard`]: a sweep or a Monte Carlo split into parts that run apart and merge exactly;
//! * [`output`]: time histories as CSV;
//! * [`reference`](mod@reference): the reference of every key of the input files, from these types;
//! * [`spectral`]: the spectrogram of a record, its windows checked;
//! * [`compare`]: a model's response against a measured record (NRMSE, IRE);
//! * [`imu`] and [`measured`]: records to identify walkers from and to compare models with.
//!
//! ```
//! use pbi_study::{RunSummary, load_scenario};
//! let scenario = load_scenario(None)?; // the built-in default: paper beam, SA, 1.9 Hz
//! let walkers = scenario.run_walkers()?;
//! let response = scenario.simulate(pbi_study::Model::Pbi, &walkers)?;
//! // The scenario's signal (`[output] signal`, default `lowpass:10`), the raw peak beside it.
//! let summary = RunSummary::of("pbi", &response, scenario.signal)?;
//! assert!(summary.peak_accel_m_s2 > 0.5 && summary.peak_accel_m_s2 < summary.raw_peak_accel_m_s2);
//! # Ok::<(), pbi_study::StudyError>(())
//! ```

pub mod attachments;
pub mod check;
pub mod compare;
mod error;
pub mod export;
pub mod identify;
pub mod imu;
pub mod lateral;
pub mod measured;
mod model;
pub mod modes;
pub mod monte_carlo;
pub mod output;
pub mod reference;
pub mod run;
pub mod scenario;
pub mod shard;
pub mod spectral;
pub mod summary;
pub mod sweep;
pub mod tmd;

pub use error::{FileError, ScenarioProblem, StudyError};
pub use model::{MODELS, Model, parse_models};
/// The models' error, which [`StudyError::Bridge`] carries.
pub use pbi_types::ModelError;
pub use scenario::{Scenario, ScenarioFile, load_bridge, load_lateral_bridge, load_scenario};
pub use summary::{RunReport, RunSummary};
