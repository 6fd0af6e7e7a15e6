//! Errors of the beam model. Each names the key, the value and what is allowed.

/// What went wrong while building or analysing a beam.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum BeamError {
    /// A parameter is outside its allowed range.
    #[error("`{key}` = {value}: {allowed}")]
    InvalidParameter {
        /// The key of the parameter, as in the bridge file.
        key: String,
        /// The offending value, as text.
        value: String,
        /// What is allowed.
        allowed: String,
    },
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
        /// The position asked for [m].
        position_m: f64,
        /// The deck length [m].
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

pub(crate) fn invalid(key: &str, value: impl ToString, allowed: &str) -> BeamError {
    BeamError::InvalidParameter {
        key: key.to_string(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    }
}

/// `Ok` when `value` is finite and strictly positive.
pub(crate) fn positive(key: &str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(key, value, "must be a finite number > 0"))
    }
}

/// `Ok` when `value` is finite and not negative.
pub(crate) fn non_negative(key: &str, value: f64) -> Result<f64, BeamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(invalid(key, value, "must be a finite number ≥ 0"))
    }
}
