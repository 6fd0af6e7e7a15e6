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

/// A Cholesky factorisation that failed, in words: faer's message is its debug form
/// (`Numeric(NonPositivePivot { index: 2 })`); this names the matrix, the degree of freedom
/// (from 1) at which it stopped being positive definite, and what that means for `what`.
pub(crate) fn not_positive_definite(
    matrix: &str,
    pivot: Option<usize>,
    meaning: &str,
) -> BeamError {
    BeamError::Numerical(format!(
        "the {matrix} is not positive definite{}: {meaning}",
        pivot.map_or(String::new(), |i| format!(
            " (its factorisation fails at degree of freedom {})",
            i + 1
        ))
    ))
}

/// The pivot at which a dense Cholesky factorisation failed.
pub(crate) fn dense_pivot(e: &faer::linalg::cholesky::llt::factor::LltError) -> Option<usize> {
    match e {
        faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => Some(*index),
    }
}

/// The pivot at which a sparse Cholesky factorisation failed.
pub(crate) fn sparse_pivot(e: &faer::sparse::linalg::LltError) -> Option<usize> {
    match e {
        faer::sparse::linalg::LltError::Numeric(e) => dense_pivot(e),
        faer::sparse::linalg::LltError::Generic(_) => None,
    }
}
