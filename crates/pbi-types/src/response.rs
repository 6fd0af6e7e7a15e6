//! The response of a simulation: uniformly sampled channels, contact tracks and counters, the
//! same for every model; and the record's size.

use crate::error::{ModelError, ParameterError};
use serde::Serialize;

/// An output channel of the simulation. The lateral model (`pbi-lateral`) records the same
/// channels in the lateral direction: the deck's lateral motion, each walker's lateral force on
/// the deck (`ContactForce`) and its centre of mass's absolute lateral acceleration
/// (`BodyAccel`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Vertical acceleration of the deck at the response point \[m/s²\], up positive.
    ResponseAccel,
    /// Vertical displacement of the deck at the response point \[m\], up positive.
    ResponseDisplacement,
    /// Vertical velocity of the deck at the response point \[m/s\], up positive.
    ResponseVelocity,
    /// Vertical acceleration of the deck at further response point i,
    /// `OutputOptions::response_positions_m[i]` \[m/s²\], up positive.
    PointAccel(usize),
    /// Vertical velocity of the deck at further response point i \[m/s\], up positive.
    PointVelocity(usize),
    /// Vertical displacement of the deck at further response point i \[m\], up positive.
    PointDisplacement(usize),
    /// Contact force F_con of walker i on the deck \[N\], up positive.
    ContactForce(usize),
    /// Absolute vertical acceleration of walker i's body centre of mass, ẅ + ÿ_c \[m/s²\].
    BodyAccel(usize),
}

/// The state just before and just after an event.
#[derive(Debug, Clone, PartialEq)]
pub struct EventRecord {
    /// Event time \[s\].
    pub time_s: f64,
    /// State before, in the layout of `contacts_before`.
    pub before: Vec<f64>,
    /// State after, in the layout of `contacts_after`.
    pub after: Vec<f64>,
    /// `(walker, position [m])` on the deck before.
    pub contacts_before: Vec<(usize, f64)>,
    /// `(walker, position [m])` on the deck after.
    pub contacts_after: Vec<(usize, f64)>,
}

/// Counters of the solver that made a run. `events` is the run's own; the others accumulate
/// over the solver's life (a sweep's solver counts the configurations of every walk it ran, and
/// those a run found in the cache are not counted again): the difference of two runs' counters
/// is what the later run built.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SolveStats {
    /// Distinct contact configurations built.
    pub configurations: usize,
    /// Configurations decomposed by the secular equation (pbi-core's `secular` module); the others
    /// by the general eigen-solver.
    pub secular_decompositions: usize,
    /// Configurations decomposed by carrying the previous configuration's decomposition over
    /// the footfall between them (a rank-two update, pbi-core's `exact` module).
    pub updated_decompositions: usize,
    /// Configurations propagated densely because their eigenvectors were ill-conditioned.
    pub dense_fallbacks: usize,
    /// Largest eigen-decomposition residual.
    pub eigen_residual: f64,
    /// Events (heel strikes and exits, grouped by time).
    pub events: usize,
    /// Steps of the structured integrator's series in the last run, as `events` counts that
    /// run's (pbi-core's `Integrator::Structured`; attempts halved for convergence included; 0
    /// when the exact engine ran it, building configurations).
    pub series_steps: usize,
}

/// The response of a simulation on the uniform grid `tᵢ = i / sample_rate_hz`.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Number of samples.
    pub samples: usize,
    /// The channels, in the order of `data`.
    pub channels: Vec<Channel>,
    /// One vector of samples per channel; a walker's channels are NaN while it is off the deck
    /// (its contact force 0).
    pub data: Vec<Vec<f64>>,
    /// Per walker: its contact position at the samples it is on the deck.
    pub contact_tracks: Vec<Track>,
    /// Per walker: (entry, exit) times \[s\].
    pub on_deck_s: Vec<(f64, f64)>,
    /// Response point \[m\].
    pub response_position_m: f64,
    /// Further response points \[m\] (of the `Point…(i)` channels).
    pub response_positions_m: Vec<f64>,
    /// States around events, when asked for.
    pub events: Vec<EventRecord>,
    /// Counters.
    pub stats: SolveStats,
}

/// A walker's contact position \[m\] over the samples it is on the deck (stored only there, so a
/// long stream's response does not hold every walker at every sample).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Track {
    /// Index of the first sample on the deck.
    pub first_sample: usize,
    /// Position \[m\] at samples `first_sample..first_sample + len` (NaN at a sample between
    /// two stays on the deck).
    pub position_m: Vec<f64>,
}

impl Track {
    /// The position at sample `s`; `None` off the deck.
    pub fn at(&self, s: usize) -> Option<f64> {
        s.checked_sub(self.first_sample)
            .and_then(|i| self.position_m.get(i))
            .copied()
            .filter(|x| !x.is_nan())
    }

    /// The samples the track spans.
    pub fn samples(&self) -> std::ops::Range<usize> {
        self.first_sample..self.first_sample + self.position_m.len()
    }

    /// Sets the position at sample `s` (at or after the samples set so far).
    pub fn set(&mut self, s: usize, x: f64) {
        self.fill(s..s + 1, x);
    }

    /// Sets the position at the samples `range` (at or after the samples set so far).
    pub fn fill(&mut self, range: std::ops::Range<usize>, x: f64) {
        if range.is_empty() {
            return;
        }
        if self.position_m.is_empty() {
            self.first_sample = range.start;
        }
        let (a, b) = (
            range.start - self.first_sample,
            range.end - self.first_sample,
        );
        if self.position_m.len() < b {
            self.position_m.resize(b, f64::NAN);
        }
        self.position_m[a..b].fill(x);
    }
}

impl Response {
    /// Time of sample `i` \[s\].
    pub fn time_s(&self, i: usize) -> f64 {
        i as f64 / self.sample_rate_hz
    }
    /// Samples of a channel, if it was computed.
    pub fn channel(&self, channel: Channel) -> Option<&[f64]> {
        self.channels
            .iter()
            .position(|c| *c == channel)
            .map(|i| self.data[i].as_slice())
    }
    /// The first entry and the last exit of any walker \[s\].
    pub fn on_deck_span_s(&self) -> (f64, f64) {
        self.on_deck_s
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(e, x), (a, b)| {
                (e.min(*a), x.max(*b))
            })
    }

    /// `Ok` when every channel is finite: the deck's at every sample, a walker's while it is on
    /// the deck (off it, its channels are NaN by design). Every model checks its response so,
    /// before anything reads it: no summary, verdict, file or figure is made of NaN.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        for (c, data) in self.channels.iter().zip(&self.data) {
            let span = match c {
                Channel::ContactForce(w) | Channel::BodyAccel(w) => {
                    let (a, b) = self.on_deck_s.get(*w).copied().unwrap_or((0.0, 0.0));
                    let fs = self.sample_rate_hz;
                    samples_before(a, fs).min(data.len())..samples_before(b, fs).min(data.len())
                }
                _ => 0..data.len(),
            };
            let walker = matches!(c, Channel::ContactForce(_) | Channel::BodyAccel(_));
            if walker && data[span.clone()].iter().all(|v| v.is_nan()) {
                // Not computed by this model (the moving force has no body).
                continue;
            }
            if let Some(i) = span.clone().find(|&i| !data[i].is_finite()) {
                return Err(ModelError::NotFinite {
                    channel: format!("{c:?}"),
                    value: data[i],
                    time_s: self.time_s(i),
                });
            }
        }
        Ok(())
    }

    /// Duration \[s\] (time of the last sample).
    pub fn duration_s(&self) -> f64 {
        self.time_s(self.samples.saturating_sub(1))
    }
}

/// Most output samples a record may hold ([`pbi_param::limits::SAMPLES`]).
pub const MAX_SAMPLES: usize = pbi_param::limits::SAMPLES.limit;

/// The samples `tₛ = s / fs ≤ end_s` of a record and its buffers, one per channel, NaN until
/// written; an error that says what to shorten when the record is longer than [`MAX_SAMPLES`]
/// or does not fit in memory (not an abort).
pub fn record_buffers(
    end_s: f64,
    fs: f64,
    channels: usize,
) -> Result<(usize, Vec<Vec<f64>>), ModelError> {
    let too_long = |samples: f64| -> ModelError {
        ParameterError::new(
            "output",
            format!("{samples:e} samples ({end_s} s at {fs} Hz, {channels} channels)"),
            format!(
                "a record holds at most {MAX_SAMPLES} samples that fit in memory: shorten \
                 `output.free_vibration_s` or the walk, or lower `output.sample_rate_hz`"
            ),
        )
        .into()
    };
    let count = (end_s * fs).floor() + 1.0;
    if !(count >= 1.0 && count <= MAX_SAMPLES as f64) {
        return Err(too_long(count));
    }
    let samples = count as usize;
    let mut data = Vec::with_capacity(channels);
    for _ in 0..channels {
        let mut channel = Vec::new();
        channel
            .try_reserve_exact(samples)
            .map_err(|_| too_long(count))?;
        channel.resize(samples, f64::NAN);
        data.push(channel);
    }
    Ok((samples, data))
}

/// The number of samples `s` with `s / fs < t` (the first sample at or after `t`).
pub fn samples_before(t: f64, fs: f64) -> usize {
    let mut s = (t * fs).ceil().max(0.0) as usize;
    while s > 0 && (s - 1) as f64 / fs >= t {
        s -= 1;
    }
    while (s as f64 / fs) < t {
        s += 1;
    }
    s
}

#[cfg(test)]
mod track_tests {
    use super::Track;

    #[test]
    fn a_track_holds_only_the_samples_on_the_deck() {
        let mut t = Track::default();
        assert_eq!(t.at(0), None);
        t.fill(5..8, 1.5);
        t.set(8, 2.0);
        t.fill(10..12, 3.0);
        assert_eq!(t.samples(), 5..12);
        assert_eq!(t.first_sample, 5);
        let got: Vec<Option<f64>> = (3..13).map(|s| t.at(s)).collect();
        let none = None;
        assert_eq!(
            got,
            [
                none,
                none,
                Some(1.5),
                Some(1.5),
                Some(1.5),
                Some(2.0),
                none,
                Some(3.0),
                Some(3.0),
                none
            ]
        );
        t.fill(12..12, 9.0);
        assert_eq!(t.samples(), 5..12);
    }
}
