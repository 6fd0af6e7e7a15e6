//! # crowd
//!
//! Many walkers on one bridge: the population their parameters are drawn from, streams of
//! walkers arriving at random, and Monte Carlo over streams. Every model (PBI, MF, MO) takes
//! the walkers this crate makes, since each is a [`pbi_types::Walker`] like any other.
//!
//! * [`Population`]: documented distributions of pace, step length, body mass and the
//!   oscillator's natural frequency, damping ratio and heel-strike velocity;
//! * [`Stream`]: Poisson arrivals at a flow [persons/s] or at the flow that carries a density
//!   [persons/m²] (or a HiVoSS traffic class), in one or both directions;
//! * [`Variability`]: one walker's own step-to-step scatter of step time and heel-strike
//!   velocity (the repetitions of a sweep);
//! * [`group`]: a group of identical walkers entering together or one after another;
//! * [`monte_carlo`]: many seeded realisations in parallel, the distribution of the peak and of
//!   the maximum 1 s RMS, their 95th percentiles and the comfort class they imply.
//!
//! Random draws come from ChaCha8 generators seeded by `(seed, realisation)`, so a realisation
//! is the same bit for bit whatever the number of threads.
//!
//! ```
//! use crowd::Stream;
//! use rand::SeedableRng;
//! let bridge = fe_beam::BridgeSpec::paper_beam().build()?;
//! let stream = Stream { duration_s: 60.0, ..Stream::flow(0.5) };
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//! let walkers = stream.realise(&bridge, &mut rng)?;
//! assert!(walkers.len() > 10 && walkers.len() < 50); // about 30 expected
//! # Ok::<(), pbi_types::ModelError>(())
//! ```

pub mod monte_carlo;
pub mod population;
pub mod stream;
pub mod variability;

pub use monte_carlo::{MonteCarlo, Realisation, Statistics};
pub use pbi_metrics::Spread;
pub use population::{Normal, Population};
pub use stream::{Arrivals, Stream, StreamPlacement, TrafficClass};
pub use variability::Variability;

pub use pbi_types::{Bridge, ModelError, Response, Walker};

use pbi_types::ParameterError;

/// A group of `count` copies of `walker`, member i entering `i · headway_s` after the first
/// (headway 0: all in step and in phase, on the same footfalls).
pub fn group(walker: &Walker, count: usize, headway_s: f64) -> Result<Vec<Walker>, ModelError> {
    if count == 0 {
        return Err(
            ParameterError::new("count", count, "a group needs at least one walker").into(),
        );
    }
    if !(headway_s.is_finite() && headway_s >= 0.0) {
        return Err(
            ParameterError::new("headway_s", headway_s, "must be a finite number ≥ 0").into(),
        );
    }
    pbi_param::limits::WALKERS.check(
        "count",
        count,
        count as f64,
        "a group this large is a stream: give a `[[streams]]` table with its flow or density",
    )?;
    pbi_param::limits::FOOTFALLS.check(
        "count",
        count,
        count as f64 * walker.footfalls.len() as f64,
        &format!(
            "each member has {} footfalls; make the group smaller",
            walker.footfalls.len()
        ),
    )?;
    Ok((0..count)
        .map(|i| walker.delayed(i as f64 * headway_s))
        .collect())
}
