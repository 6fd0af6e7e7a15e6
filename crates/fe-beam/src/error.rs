//! Errors of the beam model. Each names the key, the value and what is allowed.

use pbi_param::{KeyPath, ParameterError};

/// What went wrong while building or analysing a beam.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum BeamError {
    /// A parameter is outside its allowed range (its key as in the bridge file).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The supports do not prevent rigid-body motion.
    #[error(
        "the beam is a mechanism: its supports ({supports}) do not restrain both rigid-body \
         motions (vertical translation and rotation); give at least two vertical supports or \
         one fixed support"
    )]
    Mechanism {
        /// The supports, as listed.
        supports: String,
    },
    /// A position is not on the deck.
    #[error("position {position_m} m is off the deck, which spans [0, {length_m}] m")]
    OffDeck {
        /// The position asked for \[m\].
        position_m: f64,
        /// The deck length \[m\].
        length_m: f64,
    },
    /// A file is wrong.
    #[error("`{path}`{}: {message}", line.map_or(String::new(), |l| format!(", line {l}")))]
    File {
        /// The file.
        path: String,
        /// The line (1-based), where one applies.
        line: Option<usize>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A matrix factorisation failed.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

impl BeamError {
    /// The same error with `prefix` in front of its key, when it is a parameter error.
    pub fn within(self, prefix: impl Into<KeyPath>) -> BeamError {
        match self {
            BeamError::Parameter(e) => BeamError::Parameter(e.within(prefix)),
            other => other,
        }
    }
}
