//! The budgets: every count that a value implies (degrees of freedom, samples, walkers,
//! footfalls, integration steps, walks, FFT points) is computed *before* anything is allocated
//! or looped over, and checked against the budget here; the error names the key the user
//! wrote, its value, the count it implies and what to change. The figures are sized for a
//! workstation (a few GiB, minutes per job) and written once, here.
//!
//! ```
//! use pbi_param::limits::FOOTFALLS;
//! let e = FOOTFALLS
//!     .check("walk.step_length_m", pbi_param::Num(1e-9), 1.46e10, "lengthen the step")
//!     .unwrap_err();
//! assert_eq!(e.key.to_string(), "walk.step_length_m");
//! assert!(e.to_string().contains("1.46e10 footfalls"));
//! ```

use crate::{KeyPath, ParameterError};
use std::fmt;

/// A documented upper bound on one kind of count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// The count's unit, plural (`footfalls`).
    pub unit: &'static str,
    /// The largest count allowed.
    pub limit: usize,
    /// What the budget protects (memory, time), for the message.
    pub why: &'static str,
}

/// Degrees of freedom of a bridge model held as dense matrices (beam elements × 2 + 2, or a
/// Matrix Market size): 4000² × 8 B = 128 MB a matrix, a dense eigen-solve of about half a
/// minute on one core.
pub const DOFS: Budget = Budget {
    unit: "degrees of freedom",
    limit: 4000,
    why: "dense matrices of 128 MB each and an eigen-solve of about half a minute",
};

/// Samples of one record's channel: 2²⁷ (1 GiB a channel; 36 h at 1024 Hz).
pub const SAMPLES: Budget = Budget {
    unit: "samples",
    limit: 1 << 27,
    why: "1 GiB a channel (36 h at 1024 Hz)",
};

/// Walkers of one run (groups, streams): each holds its footfalls.
pub const WALKERS: Budget = Budget {
    unit: "walkers",
    limit: 100_000,
    why: "a run of a few hours",
};

/// Walkers on the deck at one time (a stream's flow × crossing time): the crowd engine holds
/// their coupled system dense, O(s³) a footfall in its size s = 2·modes + 2·walkers, about a
/// second a footfall at this many.
pub const WALKERS_ON_DECK: Budget = Budget {
    unit: "walkers on the deck at once",
    limit: 500,
    why: "the coupled system is decomposed densely at every footfall",
};

/// Footfalls of one run (the events the exact solver steps from).
pub const FOOTFALLS: Budget = Budget {
    unit: "footfalls",
    limit: 10_000_000,
    why: "each footfall is an event of the solver",
};

/// Integration steps of one run (samples × substeps of a time-stepping integrator).
pub const STEPS: Budget = Budget {
    unit: "integration steps",
    limit: 1_000_000_000,
    why: "about an hour of time stepping",
};

/// Walks of one sweep (ratios × subjects × models × repetitions), or realisations of one
/// Monte Carlo.
pub const JOBS: Budget = Budget {
    unit: "walks",
    limit: 10_000_000,
    why: "about a day on two cores",
};

/// Samples of a record a walker is identified from: every evaluation of the fit simulates the
/// whole record, and `pbi identify` (both rules) took 1.8 s on 845 samples and 132 s on 60 000
/// on this project's 2-core machine, so 100 000 samples take about four minutes (a trial of
/// steady walking is a minute or two: 6000 samples at 100 Hz).
pub const FIT_SAMPLES: Budget = Budget {
    unit: "samples to fit",
    limit: 100_000,
    why: "a fit of a few minutes",
};

/// Points of one FFT (window × zero padding): 2²⁶, 1 GiB of complex numbers.
pub const FFT_POINTS: Budget = Budget {
    unit: "FFT points",
    limit: 1 << 26,
    why: "1 GiB of complex numbers",
};

/// Cells of a spectrogram (windows × frequency bins), held as `f64`: 2²⁸, 2 GiB (a 1-hour
/// record at 1024 Hz with the default 4 s windows overlapping by 90 % has 7.4 × 10⁷).
pub const SPECTROGRAM_CELLS: Budget = Budget {
    unit: "spectrogram cells (windows × bins)",
    limit: 1 << 28,
    why: "2 GiB of power values",
};

/// Response points of one run (each a further three channels).
pub const RESPONSE_POINTS: Budget = Budget {
    unit: "response points",
    limit: 100,
    why: "three channels each",
};

impl Budget {
    /// `Ok(count)` when `implied` (the count that `key` = `value` implies, computed in floating
    /// point so that it cannot overflow) is within the budget; else the error that names the
    /// key, the value, the count and `remedy`. NaN is refused.
    pub fn check(
        &self,
        key: impl Into<KeyPath>,
        value: impl fmt::Display,
        implied: f64,
        remedy: &str,
    ) -> Result<usize, ParameterError> {
        if implied >= 0.0 && implied <= self.limit as f64 {
            return Ok(implied as usize);
        }
        Err(ParameterError::new(
            key,
            value,
            format!(
                "implies {} {}, above the budget of {} {} ({}): {remedy}",
                count(implied),
                self.unit,
                self.limit,
                self.unit,
                self.why
            ),
        ))
    }
}

/// A count as people read it: exact below a million, `1.46e10` above.
fn count(n: f64) -> String {
    if n.is_finite() && n.abs() < 1e6 {
        format!("{}", n.round())
    } else {
        let s = format!("{n:.3e}");
        // 1.460e10 -> 1.46e10
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_count_within_the_budget_passes_and_one_above_names_the_key() {
        assert_eq!(FOOTFALLS.check("k", 1, 10.0, "r"), Ok(10));
        assert_eq!(
            FOOTFALLS.check("k", 1, FOOTFALLS.limit as f64, "r"),
            Ok(FOOTFALLS.limit)
        );
        let e = FOOTFALLS
            .check("walkers[0].count", 1e9, 2e10, "split the group")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "`walkers[0].count` = 1000000000: implies 2e10 footfalls, above the budget of \
             10000000 footfalls (each footfall is an event of the solver): split the group"
        );
        for bad in [f64::NAN, f64::INFINITY, -1.0, FOOTFALLS.limit as f64 + 1.0] {
            assert!(FOOTFALLS.check("k", bad, bad, "r").is_err(), "{bad}");
        }
    }

    #[test]
    fn counts_print_exactly_when_small() {
        assert_eq!(count(123456.0), "123456");
        assert_eq!(count(1.46e10), "1.46e10");
        assert_eq!(count(f64::INFINITY), "inf");
    }
}
