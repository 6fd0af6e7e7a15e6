//! `pbi run` on a scenario with `[monte_carlo]`: the realisations of its streams in parallel,
//! per model, and the distribution of what the guides check; in shards that merge into exactly
//! the files of one run ([`realise_part`], [`merge`]).
//!
//! As a study: a [`Request`] (the realisations and seed over the scenario's `[monte_carlo]`,
//! the models, a shard and an output folder), resolved on a scenario ([`settings`]) and run
//! into a [`Report`] ([`run`]). The command line and Python map their flags and keywords to
//! the same request.

use crate::output::{csv_of, json};
use crate::shard::{ShardInfo, in_order, read_json};
use crate::{Model, Scenario, StudyError};
use crowd::{MonteCarlo, Realisation, Statistics};
use pbi_core::Channel;
use pbi_param::ParameterError;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

/// A Monte Carlo: its draws over the scenario's `[monte_carlo]`, the models, and where its
/// files go.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// Realisations to draw (over `[monte_carlo] realisations`).
    pub realisations: Option<usize>,
    /// Seed of the draws (over `[monte_carlo] seed`).
    pub seed: Option<u64>,
    /// The models, in the order run and reported.
    #[serde(default = "crate::model::all_models")]
    pub models: Vec<Model>,
    /// Only part K of N of the realisations, written to `out` for a merge.
    pub shard: Option<crate::shard::Shard>,
    /// The folder the files are written into (created; its files replaced whole).
    pub out: Option<PathBuf>,
}

impl Default for Request {
    fn default() -> Request {
        Request {
            realisations: None,
            seed: None,
            models: crate::MODELS.to_vec(),
            shard: None,
            out: None,
        }
    }
}

/// What a Monte Carlo found: the whole run's report, or a shard's part.
#[derive(Debug, Clone)]
pub enum Report {
    /// The whole run, with the warnings on its inputs and results.
    Whole {
        /// The report (`monte-carlo.json`).
        report: MonteCarloReport,
        /// What is legal but suspect ([`warnings`](crate::summary::warnings)).
        warnings: Vec<String>,
    },
    /// One shard's realisations and the description a merge checks them by.
    Shard {
        /// The realisations.
        part: MonteCarloPart,
        /// `shard.json`.
        info: ShardInfo,
    },
}

/// The draws the request asks of `scenario`: its `[monte_carlo]` with the request's
/// realisations and seed over it, checked (streams to draw, at least one realisation, the
/// jobs' budget, a shard with `out`); `None` when neither asks for a Monte Carlo (then a
/// shard is refused: it splits realisations).
pub fn settings(scenario: &Scenario, request: &Request) -> Result<Option<MonteCarlo>, StudyError> {
    let asked = request.realisations.is_some() || request.seed.is_some();
    if asked && scenario.streams.is_empty() {
        let key = if request.realisations.is_some() {
            "realisations"
        } else {
            "seed"
        };
        return Err(StudyError::scenario(
            None,
            crate::ScenarioProblem::conflict(
                key,
                "the scenario has no stream to draw (add a `[[streams]]` table)",
            ),
        ));
    }
    if request.realisations.is_none() && request.seed.is_some() && scenario.monte_carlo.is_none() {
        return Err(ParameterError::new(
            "seed",
            request.seed.unwrap_or_default(),
            "given alone: give `realisations` too (or a `[monte_carlo]` table)",
        )
        .into());
    }
    if request.realisations == Some(0) {
        return Err(ParameterError::new("realisations", 0, "run at least one realisation").into());
    }
    let mc = match (scenario.monte_carlo, asked) {
        (None, false) => None,
        (given, _) => {
            let mut mc = given.unwrap_or_default();
            mc.realisations = request.realisations.unwrap_or(mc.realisations);
            mc.seed = request.seed.unwrap_or(mc.seed);
            Some(mc)
        }
    };
    if let Some(n) = request.realisations {
        pbi_param::limits::JOBS.check(
            "realisations",
            n,
            n as f64,
            "a few hundred realisations give the 95th percentile to a few per cent",
        )?;
    }
    if let Some(shard) = request.shard {
        shard.check("shard")?;
        let value = format!("{}/{}", shard.index, shard.count);
        if mc.is_none() {
            return Err(ParameterError::new(
                "shard",
                value,
                "splits a Monte Carlo's realisations; this scenario has none (give \
                 `realisations`, or a `[monte_carlo]` table)",
            )
            .into());
        }
        if request.out.is_none() {
            return Err(crate::sweep::shard_without_out("realisations"));
        }
    }
    if request.models.is_empty() {
        return Err(
            ParameterError::new("models", "none", "name at least one of pbi, mf, mo").into(),
        );
    }
    crate::model::one_direction(&request.models, "models")?;
    if let Some(dir) = &request.out {
        crate::output::check_folder(dir, "out")?;
    }
    Ok(mc)
}

/// Runs the request's Monte Carlo of `scenario` (the shard of it, if one), calling `progress`
/// after each realisation of each model, and writes `out`: `monte-carlo.csv` and
/// `monte-carlo.json`, or a shard's part. A scenario without one is refused (keyed
/// `realisations`).
pub fn run(
    scenario: &Scenario,
    request: &Request,
    progress: &(dyn Fn() -> ControlFlow<()> + Sync),
) -> Result<Report, StudyError> {
    let Some(mc) = settings(scenario, request)? else {
        return Err(StudyError::scenario(
            None,
            crate::ScenarioProblem::Missing {
                key: "realisations".into(),
                hint: "give the number of realisations (or a `[monte_carlo]` table in the \
                       scenario)"
                    .into(),
            },
        ));
    };
    let models = &request.models;
    if let Some(shard) = request.shard {
        let (part, info) = realise_shard(scenario, models, mc, shard, progress)?;
        if let Some(dir) = &request.out {
            write_shard(dir, &part, &info)?;
        }
        return Ok(Report::Shard { part, info });
    }
    let results = realise(scenario, models, mc, progress)?;
    let peaks = results.iter().map(|m| {
        (
            m.model.as_str(),
            "the largest peak",
            m.statistics.peak_accel_m_s2.max,
        )
    });
    let warnings = crate::summary::warnings(scenario, peaks);
    let report = MonteCarloReport::new(scenario, mc, results);
    if let Some(dir) = &request.out {
        write_report(dir, &report)?;
    }
    Ok(Report::Whole { report, warnings })
}

/// One model's realisations and their statistics.
#[derive(Debug, Clone, Serialize)]
pub struct ModelRealisations {
    /// Model name.
    pub model: String,
    /// The distribution.
    pub statistics: Statistics,
    /// Every realisation, in order.
    pub realisations: Vec<Realisation>,
}

/// What a Monte Carlo reports (`monte-carlo.json`, `pbi run --json`): the scenario, the
/// draws, and each model's realisations and statistics.
#[derive(Debug, Clone, Serialize)]
pub struct MonteCarloReport {
    /// The scenario's name.
    pub scenario: String,
    /// Number of realisations.
    pub realisations: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// The signal the peaks and RMS are of (`[output] signal`).
    pub signal: pbi_metrics::Signal,
    /// Per model, in the order run.
    pub models: Vec<ModelRealisations>,
}

/// One shard's realisations of a Monte Carlo (`realisations.json` in the shard's folder).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MonteCarloPart {
    /// The scenario's name.
    pub scenario: String,
    /// Realisations of the whole run.
    pub realisations: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// The signal the peaks and RMS are of.
    pub signal: pbi_metrics::Signal,
    /// Per model, in the order run: this shard's realisations.
    pub models: Vec<ModelPart>,
}

/// One model's realisations in a shard.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ModelPart {
    /// Model name.
    pub model: String,
    /// The shard's realisations, in order.
    pub realisations: Vec<Realisation>,
}

/// Runs the Monte Carlo for each model (realisation i draws the same walkers for every model),
/// calling `progress` after each realisation (when it breaks, the run ends in
/// [`StudyError::Interrupted`]).
pub fn realise(
    scenario: &Scenario,
    models: &[Model],
    mc: MonteCarlo,
    progress: &(dyn Fn() -> ControlFlow<()> + Sync),
) -> Result<Vec<ModelRealisations>, StudyError> {
    let parts = realise_part(scenario, models, mc, 0..mc.realisations, progress)?;
    parts
        .into_iter()
        .zip(models)
        .map(|(part, &model)| with_statistics(part).ok_or(StudyError::NotFinite { model }))
        .collect()
}

impl MonteCarloReport {
    /// The report of `models`' realisations of the Monte Carlo `mc` of `scenario`.
    pub fn new(scenario: &Scenario, mc: MonteCarlo, models: Vec<ModelRealisations>) -> Self {
        MonteCarloReport {
            scenario: scenario.name.clone(),
            realisations: mc.realisations,
            seed: mc.seed,
            signal: scenario.signal,
            models,
        }
    }
}

/// Shard `shard` of the Monte Carlo `mc` for each model: its realisations
/// ([`realise_part`]) and the description a merge checks them by.
pub fn realise_shard(
    scenario: &Scenario,
    models: &[Model],
    mc: MonteCarlo,
    shard: crate::shard::Shard,
    progress: &(dyn Fn() -> ControlFlow<()> + Sync),
) -> Result<(MonteCarloPart, ShardInfo), StudyError> {
    let parts = realise_part(scenario, models, mc, shard.range(mc.realisations), progress)?;
    let part = MonteCarloPart {
        scenario: scenario.name.clone(),
        realisations: mc.realisations,
        seed: mc.seed,
        signal: scenario.signal,
        models: parts,
    };
    let info = ShardInfo {
        shard,
        plan: fingerprint(scenario, models, mc),
        jobs: mc.realisations,
        rows: part.models.iter().map(|m| m.realisations.len()).sum(),
    };
    Ok((part, info))
}

/// The part with the statistics of its realisations (`None` when there are none, or one is
/// not finite).
fn with_statistics(part: ModelPart) -> Option<ModelRealisations> {
    let mut statistics = Statistics::of(&part.realisations)?;
    if part.model == crate::Model::Lateral.name() {
        // The lateral model's peaks are lateral: Sétra's lateral classes.
        statistics.comfort_class_p95 =
            pbi_metrics::ComfortClass::of_lateral(statistics.peak_accel_m_s2.p95);
    }
    Some(ModelRealisations {
        statistics,
        model: part.model,
        realisations: part.realisations,
    })
}

/// The realisations `indices` of the Monte Carlo for each model (a shard): the very
/// realisations the whole run gives at those indices.
pub fn realise_part(
    scenario: &Scenario,
    models: &[Model],
    mc: MonteCarlo,
    indices: std::ops::Range<usize>,
    progress: &(dyn Fn() -> ControlFlow<()> + Sync),
) -> Result<Vec<ModelPart>, StudyError> {
    let mut scenario = scenario.clone();
    scenario.options.output.channels = Some(vec![Channel::ResponseAccel]);
    let mut out = Vec::new();
    for &model in models {
        // Built once here for its errors: inside the realisations the same construction
        // cannot fail.
        scenario.model(model)?;
        let realisations = mc
            .run_part(
                indices.clone(),
                &scenario.bridge,
                &scenario.walkers,
                &scenario.streams,
                scenario.signal,
                |walkers| scenario.build_model(model)?.simulate(walkers),
                progress,
            )
            .map_err(|e| match e {
                pbi_core::ModelError::Interrupted => StudyError::Interrupted,
                e => scenario.model_error(model, e),
            })?;
        let finite =
            |r: &Realisation| r.peak_accel_m_s2.is_finite() && r.max_rms_1s_m_s2.is_finite();
        if !realisations.iter().all(finite) {
            return Err(StudyError::NotFinite { model });
        }
        out.push(ModelPart {
            model: model.to_string(),
            realisations,
        });
    }
    Ok(out)
}

/// A fingerprint of everything that decides a Monte Carlo's realisations: the scenario (but
/// the path it was read from), the models and the draws.
pub fn fingerprint(scenario: &Scenario, models: &[Model], mc: MonteCarlo) -> String {
    let mut scenario = scenario.clone();
    scenario.source = String::new();
    crate::shard::fingerprint(&format!("{scenario:?}|{models:?}|{mc:?}"))
}

/// Writes `monte-carlo.csv` (the realisations), `monte-carlo.json` (the report) and the
/// manifest into `dir`.
pub fn write_report(dir: &Path, report: &MonteCarloReport) -> Result<(), StudyError> {
    crate::output::write_folder(
        dir,
        &[
            ("monte-carlo.csv", to_csv(report)),
            ("monte-carlo.json", json(report)),
        ],
    )
}

/// Writes one shard's realisations (`realisations.json`), `shard.json` and the manifest into
/// `dir`.
pub fn write_shard(dir: &Path, part: &MonteCarloPart, info: &ShardInfo) -> Result<(), StudyError> {
    crate::output::write_folder(
        dir,
        &[
            ("realisations.json", json(part)),
            ("shard.json", json(info)),
        ],
    )
}

/// Reads the shard folders of a Monte Carlo and joins their realisations in shard order into
/// the report of one whole run, checking that they are the N shards of one plan, each once,
/// and that together they hold every realisation.
pub fn merge(dirs: &[&Path]) -> Result<MonteCarloReport, StudyError> {
    let mut parts = Vec::new();
    for &dir in dirs {
        crate::output::verify_folder(dir)?;
        let info: ShardInfo = read_json(&dir.join("shard.json"), "a shard description")?;
        let part: MonteCarloPart =
            read_json(&dir.join("realisations.json"), "a Monte Carlo shard")?;
        let rows = part.models.iter().map(|m| m.realisations.len()).sum();
        crate::shard::check_rows(dir, &info, rows)?;
        parts.push((info, part, dir));
    }
    let parts = in_order(parts, "Monte Carlo")?;
    let first = &parts[0];
    let mut models: Vec<ModelPart> = first
        .models
        .iter()
        .map(|m| ModelPart {
            model: m.model.clone(),
            realisations: Vec::new(),
        })
        .collect();
    for part in &parts {
        for (all, m) in models.iter_mut().zip(&part.models) {
            all.realisations.extend(m.realisations.iter().cloned());
        }
    }
    for m in &models {
        let indices: Vec<usize> = m.realisations.iter().map(|r| r.index).collect();
        if indices != (0..first.realisations).collect::<Vec<_>>() {
            return Err(StudyError::Shards(format!(
                "model {}: the shards hold {} realisations, not 0..{} each once",
                m.model,
                indices.len(),
                first.realisations
            )));
        }
    }
    let models = models
        .into_iter()
        .map(|m| {
            let name = m.model.clone();
            with_statistics(m).ok_or_else(|| {
                StudyError::Shards(format!(
                    "model {name}: the shards hold no realisation, or one that is not finite"
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(MonteCarloReport {
        scenario: first.scenario.clone(),
        realisations: first.realisations,
        seed: first.seed,
        signal: first.signal,
        models,
    })
}

/// A row of `monte-carlo.csv`: its columns, in order, through serde ([`records`] makes them).
#[derive(Serialize)]
pub struct Record<'a> {
    model: &'a str,
    realisation: usize,
    walkers: usize,
    signal: pbi_metrics::Signal,
    peak_accel_m_s2: f64,
    max_rms_1s_m_s2: f64,
    raw_peak_accel_m_s2: f64,
}

/// The realisations as CSV (no timings: the same seed writes the same bytes).
pub fn to_csv(report: &MonteCarloReport) -> String {
    csv_of(records(report))
}

/// The realisations as the records of `monte-carlo.csv`: per model, in order.
pub fn records(report: &MonteCarloReport) -> impl Iterator<Item = Record<'_>> {
    report.models.iter().flat_map(|m| {
        m.realisations.iter().map(|r| Record {
            model: &m.model,
            realisation: r.index,
            walkers: r.walkers,
            signal: report.signal,
            peak_accel_m_s2: r.peak_accel_m_s2,
            max_rms_1s_m_s2: r.max_rms_1s_m_s2,
            raw_peak_accel_m_s2: r.raw_peak_accel_m_s2,
        })
    })
}
