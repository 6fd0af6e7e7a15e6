//! `compare`: a scenario's models against a measured deck acceleration (Eqs. 10–11 of the
//! paper), as a study: a [`Request`] (the record and how to compare), checked here and only
//! here with keys of its own field names, run on a scenario into a typed [`Report`]. Each
//! model's response is resampled to the record's rate, aligned on its own lag by
//! cross-correlation, then NRMSE and IRE are taken over the samples both cover. The command line
//! reads the record's file into a request; Python passes its array; both print or convert the
//! same report.

use crate::{Model, Scenario, StudyError};
use pbi_core::Response;
use pbi_metrics::Signal;
use pbi_param::{Num, ParameterError};
use serde::{Deserialize, Serialize};

/// The fewest samples a measured record may have.
pub const MIN_SAMPLES: usize = 64;

/// What to compare: the measured record and how.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// The measured vertical deck acceleration [m/s²] where the scenario reads its response.
    pub measured_accel_m_s2: Vec<f64>,
    /// Its sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// The models to compare.
    pub models: Vec<Model>,
    /// The largest lag either way searched for each model's alignment \[s\].
    pub max_lag_s: f64,
    /// IRE leaves out the samples below this fraction of the measured peak \[-\].
    pub ire_threshold: f64,
}

/// What `compare` found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The record's sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// The signal both records are compared as (the scenario's).
    pub signal: Signal,
    /// IRE's threshold, as a fraction of the measured peak.
    pub ire_threshold_of_peak: f64,
    /// What was done to the records (resampling, trimming).
    pub notes: Vec<String>,
    /// Each model's fit.
    pub models: Vec<ModelFit>,
    /// The measured record as the signal (what the fits read).
    #[serde(skip)]
    pub measured: Vec<f64>,
    /// Each model's record shifted onto the measured grid (NaN outside it), for figures.
    #[serde(skip)]
    pub shifted: Vec<Vec<f64>>,
    /// Where the response is read \[m\].
    #[serde(skip)]
    pub response_position_m: f64,
    /// The first walker's entry and exit on each model's own clock \[s\].
    #[serde(skip)]
    pub on_deck_s: Vec<(f64, f64)>,
}

/// Checks a request's own values (the record's length and values, the rate, the lag, the
/// threshold, the models).
pub fn check(request: &Request) -> Result<(), ParameterError> {
    let fs = pbi_param::positive("sample_rate_hz", request.sample_rate_hz)?;
    if !(0.0..1.0).contains(&request.ire_threshold) {
        return Err(ParameterError::new(
            "ire_threshold",
            Num(request.ire_threshold),
            "must lie in [0, 1)",
        ));
    }
    if !(request.max_lag_s.is_finite() && request.max_lag_s >= 0.0) {
        return Err(ParameterError::new(
            "max_lag_s",
            Num(request.max_lag_s),
            "must be a finite number ≥ 0",
        ));
    }
    let record = &request.measured_accel_m_s2;
    if record.len() < MIN_SAMPLES {
        return Err(ParameterError::new(
            "measured_accel_m_s2",
            format!("{} samples", record.len()),
            format!("give at least {MIN_SAMPLES} samples"),
        ));
    }
    if let Some(k) = record.iter().position(|v| !v.is_finite()) {
        return Err(ParameterError::new(
            format!("measured_accel_m_s2[{k}]"),
            Num(record[k]),
            "must be a finite number of m/s²",
        ));
    }
    let duration_s = record.len() as f64 / fs;
    if request.max_lag_s > duration_s {
        return Err(ParameterError::new(
            "max_lag_s",
            Num(request.max_lag_s),
            format!(
                "longer than the measured record ({duration_s:.3} s); a lag can be at most the \
                 record's length"
            ),
        ));
    }
    if request.models.is_empty() {
        return Err(ParameterError::new(
            "models",
            "none",
            "name at least one of pbi, mf, mo",
        ));
    }
    Ok(())
}

/// The request's models run on `scenario`, each against the measured record as the scenario's
/// signal.
pub fn run(scenario: &Scenario, request: &Request) -> Result<Report, StudyError> {
    check(request)?;
    let fs = request.sample_rate_hz;
    let signal = scenario.signal;
    let measured = signal
        .apply(&request.measured_accel_m_s2, fs)
        .map_err(|e| {
            ParameterError::new(
                "signal",
                signal.to_string(),
                format!("cannot be taken of the measured record: {e}"),
            )
        })?
        .into_owned();
    if !(pbi_metrics::peak(&measured) > 0.0) {
        return Err(ParameterError::new(
            "measured_accel_m_s2",
            "zero throughout",
            format!(
                "(as the {}): there is nothing to compare the models with",
                signal.describe()
            ),
        )
        .into());
    }
    let walkers = scenario.run_walkers()?;
    let max_lag = (request.max_lag_s * fs).round() as usize;
    let mut report = Report {
        sample_rate_hz: fs,
        signal,
        ire_threshold_of_peak: request.ire_threshold,
        notes: notes(signal, fs, scenario.options.output.sample_rate_hz),
        models: Vec::new(),
        measured: Vec::new(),
        shifted: Vec::new(),
        response_position_m: f64::NAN,
        on_deck_s: Vec::new(),
    };
    for &model in &request.models {
        let r = scenario.simulate(model, &walkers)?;
        let (fit, shifted) = fit_model(
            model,
            &r,
            signal,
            &measured,
            fs,
            max_lag,
            request.ire_threshold,
        )?;
        report.response_position_m = r.response_position_m;
        report.on_deck_s.push(r.on_deck_s[0]);
        report.models.push(fit);
        report.shifted.push(shifted);
    }
    report.measured = measured;
    Ok(report)
}

/// One model against the measured record, over their common samples.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModelFit {
    /// The model.
    pub model: Model,
    /// The shift of this model's record that best aligns it with the measured one \[s\].
    pub lag_s: f64,
    /// NRMSE (Eq. 10) [%] (`None` when the measured record is zero over the common samples).
    pub nrmse_percent: Option<f64>,
    /// Mean IRE (Eq. 11) over the samples above the threshold [%].
    pub ire_mean_percent: Option<f64>,
    /// Median IRE [%].
    pub ire_median_percent: Option<f64>,
    /// 95th percentile of IRE [%].
    pub ire_p95_percent: Option<f64>,
    /// Fraction of the common samples below IRE's threshold, left out of it [-].
    pub ire_excluded_fraction: Option<f64>,
    /// Samples both records cover.
    pub compared_samples: usize,
    /// Peak of the measured record over the common samples \[m/s²\].
    pub peak_measured_m_s2: f64,
    /// Peak of the model's record over the common samples \[m/s²\].
    pub peak_model_m_s2: f64,
}

/// `model`'s `response` against `measured` (already as `signal`, sampled at
/// `sample_rate_hz`): the response's acceleration as `signal`, resampled to the measured rate
/// (anti-aliased when coarser), shifted by the lag within ±`max_lag_samples` that best
/// correlates it with the record, then compared over the samples both cover, IRE leaving out
/// those below `ire_threshold` × the measured peak. Also returns the shifted record on the
/// measured grid (NaN outside the model's).
pub fn fit_model(
    model: Model,
    response: &Response,
    signal: Signal,
    measured: &[f64],
    sample_rate_hz: f64,
    max_lag_samples: usize,
    ire_threshold: f64,
) -> Result<(ModelFit, Vec<f64>), StudyError> {
    let fs = sample_rate_hz;
    let a = crate::summary::as_signal(response, signal)?;
    let sim = pbi_metrics::align::resample(&a, response.sample_rate_hz, fs);
    // This model's own alignment: measured[i] ↔ simulated[i − lag].
    let lag = pbi_metrics::align::best_lag(measured, &sim, max_lag_samples).unwrap_or(0);
    // The simulated record on the measured grid (NaN outside it).
    let shifted: Vec<f64> = (0..measured.len())
        .map(|i| {
            let j = i as isize - lag;
            if j >= 0 && (j as usize) < sim.len() {
                sim[j as usize]
            } else {
                f64::NAN
            }
        })
        .collect();
    let both: Vec<usize> = (0..shifted.len())
        .filter(|&i| shifted[i].is_finite())
        .collect();
    let e: Vec<f64> = both.iter().map(|&i| measured[i]).collect();
    let s: Vec<f64> = both.iter().map(|&i| shifted[i]).collect();
    let ire = pbi_metrics::error::ire(&e, &s, ire_threshold);
    let fit = ModelFit {
        model,
        lag_s: lag as f64 / fs,
        nrmse_percent: pbi_metrics::error::nrmse_percent(&e, &s),
        ire_mean_percent: ire.as_ref().map(|i| i.mean_percent),
        ire_median_percent: ire.as_ref().map(|i| i.median_percent),
        ire_p95_percent: ire.as_ref().map(|i| i.p95_percent),
        ire_excluded_fraction: ire.as_ref().map(|i| i.excluded_fraction),
        compared_samples: both.len(),
        peak_measured_m_s2: pbi_metrics::peak(&e),
        peak_model_m_s2: pbi_metrics::peak(&s),
    };
    Ok((fit, shifted))
}

/// What a comparison did to the records, in words (`pbi compare`'s notes): the signal both
/// are compared as, and the resampling when the models ran at another rate than the record's.
pub fn notes(signal: Signal, measured_rate_hz: f64, model_rate_hz: f64) -> Vec<String> {
    let (fs, model_fs) = (measured_rate_hz, model_rate_hz);
    let mut notes = vec![format!(
        "both records compared as the {} acceleration",
        signal.describe()
    )];
    if (fs - model_fs).abs() > 1e-9 * fs {
        notes.push(format!(
            "the models were sampled at {model_fs} Hz and resampled to the measured {fs} Hz{}",
            if fs < model_fs {
                " after an anti-alias low-pass at 0.4 × the measured rate (zero phase)"
            } else {
                " (linear interpolation)"
            }
        ));
    }
    notes
}
