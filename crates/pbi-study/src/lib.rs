//! # pbi-study
//!
//! What a study with pbi is made of, as a library, so that a program (or the Python package)
//! does everything the `pbi` command does without it:
//!
//! * [`scenario`]: scenario files (TOML) checked once into a [`Scenario`], bridge files of the
//!   three kinds behind one loader ([`load_bridge`]), the models by name;
//! * [`summary`]: the one summary of a response ([`RunSummary`]);
//! * [`sweep`]: sweeps of pace over F_p/F_1 (plans, shards, merge) and their summaries;
//! * [`monte_carlo`]: Monte Carlo over a scenario's streams;
//! * [`output`]: time histories as CSV;
//! * [`imu`] and [`measured`]: records to identify walkers from and to compare models with.
//!
//! ```
//! use pbi_study::{RunSummary, load_scenario};
//! let scenario = load_scenario(None)?; // the built-in default: paper beam, SA, 1.9 Hz
//! let walkers = scenario.run_walkers()?;
//! let response = scenario.simulate(pbi_study::Model::Pbi, &walkers)?;
//! let summary = RunSummary::of("pbi", &response);
//! assert!(summary.peak_accel_m_s2 > 0.5 && summary.peak_accel_m_s2 < 2.0);
//! # Ok::<(), anyhow::Error>(())
//! ```

pub mod imu;
pub mod measured;
pub mod monte_carlo;
pub mod output;
pub mod scenario;
pub mod summary;
pub mod sweep;

pub use scenario::{
    MODELS, Model, Scenario, ScenarioFile, load_bridge, load_scenario, parse_models,
};
pub use summary::RunSummary;

use std::path::{Path, PathBuf};

/// An error in a file a study reads: which file, where in it, and what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The file cannot be read.
    #[error("cannot read `{}`: {io}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        io: std::io::Error,
    },
    /// The file is not valid JSON or TOML, or does not have the expected fields.
    #[error("in `{}`: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message (with its line and column).
        message: String,
    },
    /// The bridge the file describes cannot be built (its message names the key).
    #[error("in `{}`: {error}", path.display())]
    Bridge {
        /// The file.
        path: PathBuf,
        /// Why.
        error: fe_beam::BeamError,
    },
    /// A value in the file is wrong.
    #[error("`{}`{}: {message}", path.display(), line.map_or(String::new(), |l| format!(" line {l}")))]
    Content {
        /// The file.
        path: PathBuf,
        /// The line (1-based), where one applies.
        line: Option<usize>,
        /// What is wrong and what is allowed.
        message: String,
    },
}

impl FileError {
    /// The text of `path`, or the error that says it cannot be read.
    pub fn read(path: &Path) -> Result<String, FileError> {
        std::fs::read_to_string(path).map_err(|io| FileError::Read {
            path: path.into(),
            io,
        })
    }

    /// A wrong value in `path`, at `line` when one applies.
    pub fn at(path: &Path, line: Option<usize>, message: impl Into<String>) -> FileError {
        FileError::Content {
            path: path.into(),
            line,
            message: message.into(),
        }
    }
}
