//! `identify`: the walker's c_p, k_p and ẇ(t₀) fitted to its body acceleration on a rigid
//! floor, one fit per heel-strike rule ([`biodyn::identify`]), as a study: a [`Request`] of
//! records (each its acceleration and heel strikes), checked here and only here, keyed by the
//! request's own field names, and a typed [`Report`]. The command line reads the files and
//! detects the heel strikes into a request; Python passes its arrays; both print or convert the
//! same report.

use crate::StudyError;
use biodyn::HeelStrikeRule;
use biodyn::identify::{Fit, FitOptions, Segment};
use pbi_param::{KeyPath, Num, ParameterError};
use serde::{Deserialize, Serialize};

/// Steps at the start of each record left out of the residuals while the model settles.
pub const SETTLE_STEPS: usize = 2;
/// Heel strikes a record needs: the settling steps, then two steps to fit.
pub const MIN_HEEL_STRIKES: usize = SETTLE_STEPS + 2;

/// Which heel-strike rules to fit.
#[derive(
    schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Rules {
    /// ẇ is set to ẇ(t₀) at each heel strike.
    Set,
    /// ẇ(t₀) is added to ẇ at each heel strike.
    Add,
    /// Both, and the better named.
    #[default]
    Both,
}

impl Rules {
    /// Every choice.
    pub const ALL: [Rules; 3] = [Rules::Set, Rules::Add, Rules::Both];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Rules::Set => "set",
            Rules::Add => "add",
            Rules::Both => "both",
        }
    }

    /// The choice of a name.
    pub fn named(name: &str) -> Option<Rules> {
        Rules::ALL.into_iter().find(|r| r.name() == name)
    }

    fn rules(self) -> Vec<HeelStrikeRule> {
        match self {
            Rules::Set => vec![HeelStrikeRule::Set],
            Rules::Add => vec![HeelStrikeRule::Add],
            Rules::Both => vec![HeelStrikeRule::Set, HeelStrikeRule::Add],
        }
    }
}

/// One record of steady walking on a rigid floor.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// Vertical acceleration of the body centre of mass [m/s²], up positive, gravity removed,
    /// from the record's first sample.
    pub accel_m_s2: Vec<f64>,
    /// Heel strikes \[s\] from the record's first sample, increasing, inside the record.
    pub heel_strikes_s: Vec<f64>,
}

/// What to identify.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// The records, fitted together (an IMU trial's two straight stretches, or one record).
    pub records: Vec<Record>,
    /// Their sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// The walker's body mass m_p \[kg\] (known; c_p, k_p and ẇ(t₀) are fitted).
    pub mass_kg: f64,
    /// Which rules to fit.
    #[serde(default)]
    pub rules: Rules,
}

/// The walker fitted with one heel-strike rule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleFit {
    /// The rule.
    pub rule: HeelStrikeRule,
    /// The fit.
    #[serde(flatten)]
    pub fit: Fit,
    /// The record does not determine the parameters ([`Fit::is_degenerate`]).
    pub degenerate: bool,
}

/// What `identify` found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// Records fitted.
    pub records: usize,
    /// Heel strikes in them.
    pub heel_strikes: usize,
    /// One fit per rule asked for, in the order set, add.
    pub fits: Vec<RuleFit>,
    /// The rule of lower NRMSE among the fits that identify something (`None`: none does).
    pub better_rule: Option<HeelStrikeRule>,
}

impl Report {
    /// The better fit, or the first when none identifies the walker.
    pub fn best(&self) -> &RuleFit {
        self.better_rule
            .and_then(|r| self.fits.iter().find(|f| f.rule == r))
            .unwrap_or(&self.fits[0])
    }
}

/// The key of record `i`'s field: `heel_strikes_s[k]` for one record, `records[i].…` for more.
fn key(request: &Request, i: usize, field: &str) -> KeyPath {
    match request.records.len() {
        1 => KeyPath::from(field),
        _ => KeyPath::from("records").index(i).key(field),
    }
}

/// Checks a request: the mass and sample rate, and each record's heel strikes (enough of them,
/// increasing, inside the record, steps no shorter than a pace of
/// [`biodyn::MAX_PACE_FREQUENCY_HZ`] allows), and the records' size.
pub fn check(request: &Request) -> Result<(), ParameterError> {
    pbi_param::positive("mass_kg", request.mass_kg)?;
    let fs = pbi_param::positive("sample_rate_hz", request.sample_rate_hz)?;
    if request.records.is_empty() {
        return Err(ParameterError::new(
            "records",
            "[]",
            "give at least one record",
        ));
    }
    let shortest_step_s = 1.0 / biodyn::MAX_PACE_FREQUENCY_HZ;
    for (i, r) in request.records.iter().enumerate() {
        let strikes = &r.heel_strikes_s;
        let at = |k: usize| key(request, i, "heel_strikes_s").index(k);
        if let Some(k) = r.accel_m_s2.iter().position(|v| !v.is_finite()) {
            return Err(ParameterError::new(
                key(request, i, "accel_m_s2").index(k),
                Num(r.accel_m_s2[k]),
                "must be a finite number of m/s²",
            ));
        }
        if strikes.len() < MIN_HEEL_STRIKES {
            return Err(ParameterError::new(
                key(request, i, "heel_strikes_s"),
                format!("{} heel strikes", strikes.len()),
                format!(
                    "a fit needs at least {MIN_HEEL_STRIKES} ({SETTLE_STEPS} steps to settle, \
                     then two to fit)"
                ),
            ));
        }
        let end_s = r.accel_m_s2.len().saturating_sub(1) as f64 / fs;
        for (k, &t) in strikes.iter().enumerate() {
            if !(t.is_finite() && (0.0..=end_s).contains(&t)) {
                return Err(ParameterError::new(
                    at(k),
                    Num(t),
                    format!("must lie inside the record, 0 to {end_s} s from its first sample"),
                ));
            }
            if k > 0 && t - strikes[k - 1] < shortest_step_s {
                return Err(ParameterError::new(
                    at(k),
                    Num(t),
                    format!(
                        "is {:.4} s after the heel strike before ({} s): a step takes at least \
                         {shortest_step_s} s (a pace of at most {} Hz), and they must increase",
                        t - strikes[k - 1],
                        strikes[k - 1],
                        biodyn::MAX_PACE_FREQUENCY_HZ
                    ),
                ));
            }
        }
    }
    let samples: usize = request.records.iter().map(|r| r.accel_m_s2.len()).sum();
    pbi_param::limits::FIT_SAMPLES.check(
        "accel_m_s2",
        format!("{samples} samples"),
        samples as f64,
        "identify from a stretch of steady walking (a minute or two)",
    )?;
    Ok(())
}

/// What the fit reads of a (checked) record: the record from its first heel strike, the heel
/// strikes from it.
pub fn segment(record: &Record, sample_rate_hz: f64) -> Segment {
    let t0 = record.heel_strikes_s[0];
    let s0 = ((t0 * sample_rate_hz).round() as usize).min(record.accel_m_s2.len());
    Segment {
        accel_m_s2: record.accel_m_s2[s0..].to_vec(),
        heel_strikes_s: record.heel_strikes_s.iter().map(|t| t - t0).collect(),
    }
}

/// Fits the walker to the request's records with each rule asked for.
pub fn run(request: &Request) -> Result<Report, StudyError> {
    check(request)?;
    let segments: Vec<Segment> = request
        .records
        .iter()
        .map(|r| segment(r, request.sample_rate_hz))
        .collect();
    let mut fits = Vec::new();
    for rule in request.rules.rules() {
        let fit = biodyn::identify::fit(
            request.mass_kg,
            &segments,
            FitOptions {
                sample_rate_hz: request.sample_rate_hz,
                rule,
                settle_steps: SETTLE_STEPS,
            },
        )
        .map_err(|e| match e {
            biodyn::PedestrianError::Parameter(p) => StudyError::Parameter(p),
            other => StudyError::Parameter(ParameterError::new("rules", "", other.to_string())),
        })?;
        fits.push(RuleFit {
            rule,
            degenerate: fit.is_degenerate(),
            fit,
        });
    }
    let better_rule = fits
        .iter()
        .filter(|f| !f.degenerate)
        .min_by(|a, b| a.fit.nrmse_percent.total_cmp(&b.fit.nrmse_percent))
        .map(|f| f.rule);
    Ok(Report {
        records: segments.len(),
        heel_strikes: segments.iter().map(|s| s.heel_strikes_s.len()).sum(),
        fits,
        better_rule,
    })
}
