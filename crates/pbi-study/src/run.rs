//! `run`: a scenario's crossing through the models asked for, as a study: a [`Request`]
//! (the models, the walkers whose forces are recorded, a folder for the time histories) run on
//! a scenario into a [`Report`] ([`run`]): each model's response, its acceleration as the
//! scenario's signal, and the [`RunReport`] of their summaries. The command line prints,
//! writes and plots it; Python hands out the responses as arrays and the report as a dict.

use crate::{Model, RunReport, RunSummary, Scenario, StudyError};
use pbi_core::{Channel, Response};
use pbi_param::ParameterError;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;
use std::path::PathBuf;

/// Walkers up to this many have their contact force and body acceleration recorded when a
/// request does not say; in a larger crowd only the first walker's (every walker's would hold
/// 2 × walkers × samples values).
pub const RECORDED_WALKERS: usize = 8;

/// A run.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// The models, in the order run and reported.
    #[serde(default = "crate::model::all_models")]
    pub models: Vec<Model>,
    /// The walkers (the first N) whose contact force and body acceleration are recorded
    /// (default: every walker up to 8, else the first).
    pub recorded_walkers: Option<usize>,
    /// The folder the time histories are written into (`<model>.csv` each; created, its files
    /// replaced whole), once every model has run.
    pub out: Option<PathBuf>,
}

impl Default for Request {
    fn default() -> Request {
        Request {
            models: crate::MODELS.to_vec(),
            recorded_walkers: None,
            out: None,
        }
    }
}

/// One model's run.
#[derive(Debug, Clone)]
pub struct ModelRun {
    /// The model.
    pub model: Model,
    /// Its response.
    pub response: Response,
    /// The response point's acceleration as the scenario's signal \[m/s²\].
    pub filtered: Vec<f64>,
}

/// What a run found.
#[derive(Debug, Clone)]
pub struct Report {
    /// Each model's run, in the request's order.
    pub runs: Vec<ModelRun>,
    /// Their summaries, the walk and the warnings (what `pbi run --json` prints).
    pub report: RunReport,
}

/// What a run records: the response point's acceleration, velocity and displacement, the
/// first `walkers` walkers' contact forces and body accelerations, then every further response
/// point's three quantities.
pub fn channels(scenario: &Scenario, walkers: usize) -> Vec<Channel> {
    let mut out = vec![
        Channel::ResponseAccel,
        Channel::ResponseVelocity,
        Channel::ResponseDisplacement,
    ];
    for i in 0..walkers {
        out.extend([Channel::ContactForce(i), Channel::BodyAccel(i)]);
    }
    for i in 0..scenario.options.output.response_positions_m.len() {
        out.extend([
            Channel::PointAccel(i),
            Channel::PointVelocity(i),
            Channel::PointDisplacement(i),
        ]);
    }
    out
}

/// Runs the request's models on `scenario`'s walkers (its streams' realisation 0), calling
/// `progress` after each model (when it breaks, the run ends in [`StudyError::Interrupted`]),
/// and writes `out` once every model has run (a model that fails leaves no file behind).
pub fn run(
    scenario: &Scenario,
    request: &Request,
    progress: &dyn Fn() -> ControlFlow<()>,
) -> Result<Report, StudyError> {
    if request.models.is_empty() {
        return Err(
            ParameterError::new("models", "none", "name at least one of pbi, mf, mo").into(),
        );
    }
    crate::model::one_direction(&request.models, "models")?;
    if let Some(dir) = &request.out {
        crate::output::check_folder(dir, "out")?;
    }
    let walkers = scenario.run_walkers()?;
    let recorded = match request.recorded_walkers {
        Some(n) if n > walkers.len() => {
            return Err(ParameterError::new(
                "recorded_walkers",
                n,
                format!("the run has {} walkers", walkers.len()),
            )
            .into());
        }
        Some(n) => n,
        None if walkers.len() <= RECORDED_WALKERS => walkers.len(),
        None => 1,
    };
    let mut scenario = scenario.clone();
    scenario.options.output.channels = Some(channels(&scenario, recorded));
    let mut runs = Vec::new();
    let mut summaries = Vec::new();
    for &model in &request.models {
        let response = scenario.simulate(model, &walkers)?;
        // The acceleration as the signal, made once for the summary, the CSV and the figure.
        let filtered = crate::summary::as_signal(&response, scenario.signal)?.into_owned();
        summaries.push(RunSummary::of_filtered(
            model,
            &response,
            scenario.signal,
            &filtered,
        )?);
        runs.push(ModelRun {
            model,
            response,
            filtered,
        });
        if progress().is_break() {
            return Err(StudyError::Interrupted);
        }
    }
    if let Some(dir) = &request.out {
        let names: Vec<String> = runs.iter().map(|r| format!("{}.csv", r.model)).collect();
        let files: Vec<(&str, String)> = names
            .iter()
            .zip(&runs)
            .map(|(name, r)| {
                let csv =
                    crate::output::time_history_csv(&r.response, scenario.signal, &r.filtered);
                (name.as_str(), csv)
            })
            .collect();
        crate::output::write_folder(dir, &files)?;
    }
    let position = runs[0].response.response_position_m;
    let report = RunReport::of(&scenario, &walkers, position, summaries);
    Ok(Report { runs, report })
}
