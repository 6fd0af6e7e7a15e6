//! Sweeps over pace frequency: every (subject, pace, repetition) walk run through every model,
//! in parallel with rayon. Each walk is independent, its scatter drawn from its own seeded
//! generator, and the rows are collected in job order, so the output is the same, bit for bit,
//! whatever the number of threads; a sweep split into shards and merged gives the same bytes.
//!
//! As a study: a [`Request`] (a sweep file's settings, the caller's over them, a shard and an
//! output folder), checked ([`check`]) and resolved on a scenario into a [`SweepPlan`]
//! ([`plan`]), run into a [`Report`] ([`run`]). The command line maps its flags to a request
//! and prints or plots the report; Python maps its keywords and turns the report's rows
//! ([`records`]) into columns.

mod plan;
mod table;

pub use crate::shard::{Shard, ShardInfo};
pub use plan::*;
pub use table::*;

use crate::summary::RunSummary;
use crate::{Model, Scenario, StudyError};
use pbi_core::{Channel, Simulate};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

/// One row of a sweep: one model on one walk.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SweepRow {
    /// Subject name.
    pub subject: String,
    /// Pace frequency F_p \[Hz\] (nominal; a repetition's realised mean pace scatters about it).
    pub pace_frequency_hz: f64,
    /// F_p / F_1 [-].
    pub frequency_ratio: f64,
    /// Repetition index (0 for the nominal walk when there is one repetition).
    pub repetition: usize,
    /// The run's summary values (with the model name).
    #[serde(flatten)]
    pub summary: RunSummary,
    /// NRMSE of this model's response-point acceleration against PBI's for the same walk (both
    /// as the scenario's signal), over their common samples [%] (empty for PBI itself, or when
    /// PBI was not run).
    pub nrmse_vs_pbi_percent: Option<f64>,
}

/// A sweep: what a sweep file holds, the caller's settings over it, and where its files go.
#[derive(schemars::JsonSchema, Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// The sweep file's settings (its keys, every one optional; relative paths against its
    /// folder).
    #[serde(default)]
    pub file: SweepFile,
    /// The caller's settings over the file's.
    #[serde(default)]
    pub given: SweepSettings,
    /// Only part K of N of the walks, written to `out` for a merge.
    pub shard: Option<Shard>,
    /// The folder the sweep's files are written into (created; its files replaced whole).
    pub out: Option<PathBuf>,
}

impl Request {
    /// The request of a sweep file (its settings; the caller's none).
    pub fn of_file(path: &std::path::Path) -> Result<Request, StudyError> {
        Ok(Request {
            file: SweepFile::load(path)?,
            ..Request::default()
        })
    }

    /// The scenario the file names, resolved against its folder (`None`: the built-in
    /// default, unless the caller gives one).
    pub fn scenario_path(&self) -> Option<PathBuf> {
        self.file.scenario_path()
    }
}

/// What a sweep found: its rows, in job order, and what ran.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// One row per model and walk.
    pub rows: Vec<SweepRow>,
    /// The walks run (this shard's, for a shard).
    pub walks: usize,
    /// The shard run, if only a part.
    pub shard: Option<Shard>,
}

impl Report {
    /// The row of the largest peak acceleration (the last of equals).
    pub fn largest(&self) -> Option<&SweepRow> {
        self.rows
            .iter()
            .fold(None, |best: Option<&SweepRow>, r| match best {
                Some(b) if b.summary.peak_accel_m_s2 >= r.summary.peak_accel_m_s2 => Some(b),
                _ => Some(r),
            })
    }

    /// The rows summarised per subject, model and pace ([`summarise`]).
    pub fn summary(&self) -> Vec<SummaryRow> {
        summarise(&self.rows)
    }
}

/// Checks a request's own values, before any scenario is read: a shard needs `out` (a shard's
/// rows are for a merge); `out` must be a folder pbi may write ([`check_folder`]).
///
/// [`check_folder`]: crate::output::check_folder
pub fn check(request: &Request) -> Result<(), SettingError> {
    let refuse = |setting, error: StudyError| SettingError {
        setting,
        from_file: false,
        error,
    };
    if let Some(shard) = request.shard {
        shard
            .check("shard")
            .map_err(|e| refuse(Setting::Shard, e.into()))?;
        if request.out.is_none() {
            return Err(refuse(Setting::Out, shard_without_out("rows")));
        }
    }
    if let Some(dir) = &request.out {
        crate::output::check_folder(dir, "out").map_err(|e| refuse(Setting::Out, e))?;
    }
    Ok(())
}

/// A shard asked for without a folder to write it to (`what` it holds are for a merge).
pub(crate) fn shard_without_out(what: &str) -> StudyError {
    StudyError::scenario(
        None,
        crate::ScenarioProblem::Missing {
            key: "out".into(),
            hint: format!(
                "a `shard` holds part of the {what}, for a merge: give the folder to write it to"
            ),
        },
    )
}

/// The request checked and resolved on `scenario` (loaded, the file's or the caller's): the
/// caller's settings over the file's, over the defaults ([`SweepPlan::resolve`]).
pub fn plan(scenario: Scenario, request: &Request) -> Result<SweepPlan, SettingError> {
    check(request)?;
    SweepPlan::resolve(scenario, &request.file, &request.given)
}

/// Runs the plan's walks (the request's shard of them) on the current rayon pool, calling
/// `progress` after each walk (when it breaks, the run ends in [`StudyError::Interrupted`]),
/// and writes the request's `out`: a whole sweep's files ([`write_sweep`]) or a shard's
/// ([`write_shard`]).
pub fn run(
    plan: &SweepPlan,
    request: &Request,
    progress: &(dyn Fn() -> ControlFlow<()> + Sync),
) -> Result<Report, StudyError> {
    check(request).map_err(|e| e.error)?;
    let all = plan.jobs();
    let range = request.shard.map_or(0..all.len(), |s| s.range(all.len()));
    let jobs = &all[range];
    let rows = run_jobs(plan, jobs, progress)?;
    match (&request.out, request.shard) {
        (Some(dir), Some(shard)) => write_shard(dir, &rows, &plan.shard_info(shard, rows.len()))?,
        (Some(dir), None) => write_sweep(dir, &rows)?,
        _ => {}
    }
    Ok(Report {
        rows,
        walks: jobs.len(),
        shard: request.shard,
    })
}

/// Runs these jobs of the plan on the current rayon pool, calling `progress` after each walk;
/// when it breaks, the walks not yet begun are skipped and the run ends in
/// [`StudyError::Interrupted`].
pub fn run_jobs(
    plan: &SweepPlan,
    jobs: &[Job],
    progress: &(dyn Fn() -> ControlFlow<()> + Sync),
) -> Result<Vec<SweepRow>, StudyError> {
    let f1 = plan.scenario.bridge.modes.frequencies_hz()[0];
    let mut scenario = plan.scenario.clone();
    scenario.options.output.channels = Some(vec![Channel::ResponseAccel]);
    // Each worker keeps its models from walk to walk: PBI reuses the contact configurations
    // of the walker's other paces and repetitions (they depend on the footfall positions and
    // the body, not on the pace), and a cached configuration gives the same numbers as a
    // rebuilt one, so the rows do not depend on which worker ran which walk.
    let stop = AtomicBool::new(false);
    let rows: Vec<Result<Vec<SweepRow>, StudyError>> = jobs
        .par_iter()
        .map_init(HashMap::<Model, Box<dyn Simulate>>::new, |models, &job| {
            if stop.load(Ordering::Relaxed) {
                return Err(StudyError::Interrupted);
            }
            let walkers = plan.walkers(job)?;
            let (name, pace) = (&plan.subjects[job.subject].0, plan.paces_hz[job.pace]);
            let mut out = Vec::new();
            let mut pbi: Option<Vec<f64>> = None;
            for model in &plan.models {
                let simulator = match models.entry(*model) {
                    Entry::Occupied(e) => e.into_mut(),
                    Entry::Vacant(e) => e.insert(scenario.model(*model)?),
                };
                let r = simulator.simulate(&walkers).map_err(|e| StudyError::Walk {
                    scenario: scenario.source.clone(),
                    subject: name.clone(),
                    pace_frequency_hz: pace,
                    model: *model,
                    error: Box::new(scenario.file_key(*model, e)),
                })?;
                // The signal every figure and the NRMSE against PBI are of (checked when the
                // scenario was read, so the filter can be made).
                let a = crate::summary::as_signal(&r, scenario.signal)?.into_owned();
                let nrmse = match (&pbi, *model) {
                    (Some(p), m) if m != Model::Pbi => {
                        let n = p.len().min(a.len());
                        pbi_metrics::error::nrmse_percent(&p[..n], &a[..n])
                    }
                    _ => None,
                };
                out.push(SweepRow {
                    subject: name.clone(),
                    pace_frequency_hz: pace,
                    frequency_ratio: pace / f1,
                    repetition: job.repetition,
                    summary: RunSummary::of_filtered(model, &r, scenario.signal, &a)?,
                    nrmse_vs_pbi_percent: nrmse,
                });
                if *model == Model::Pbi {
                    pbi = Some(a);
                }
            }
            if progress().is_break() {
                stop.store(true, Ordering::Relaxed);
            }
            Ok(out)
        })
        .collect();
    let mut all = Vec::new();
    for r in rows {
        all.extend(r?);
    }
    Ok(all)
}
