//! Sweeps over pace frequency: every (subject, pace) walk run through every model, in parallel
//! with rayon. Each walk is independent and the rows are collected in job order, so the output
//! is the same, bit for bit, whatever the number of threads.

use crate::scenario::Scenario;
use crate::summary::RunSummary;
use anyhow::{Result, anyhow};
use biodyn::{Gait, HeelStrikeRule, Pedestrian};
use pbi_core::{Channel, Placement, Walker};
use rayon::prelude::*;
use serde::Serialize;

/// One row of a sweep: one model on one walk.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SweepRow {
    /// Subject name.
    pub subject: String,
    /// Model.
    pub model: String,
    /// Pace frequency F_p [Hz].
    pub pace_frequency_hz: f64,
    /// F_p / F_1 [-].
    pub frequency_ratio: f64,
    /// Repetition index (0: the nominal walk).
    pub repetition: usize,
    /// The run's summary values.
    #[serde(flatten)]
    pub summary: RunSummary,
    /// NRMSE of this model's response-point acceleration against PBI's for the same walk, over
    /// their common samples [%] (empty for PBI itself, or when PBI was not run).
    pub nrmse_vs_pbi_percent: Option<f64>,
}

/// What a sweep runs.
pub struct SweepPlan {
    /// Bridge, options and baseline settings (its walkers are not used).
    pub scenario: Scenario,
    /// Subjects.
    pub subjects: Vec<(String, Pedestrian)>,
    /// Pace frequencies [Hz].
    pub paces_hz: Vec<f64>,
    /// Models.
    pub models: Vec<&'static str>,
    /// Step length [m].
    pub step_length_m: f64,
}

/// Runs the sweep on the current rayon pool.
pub fn run(plan: &SweepPlan) -> Result<Vec<SweepRow>> {
    let f1 = plan.scenario.bridge.modes.frequencies_hz()[0];
    let jobs: Vec<(usize, f64)> = (0..plan.subjects.len())
        .flat_map(|s| plan.paces_hz.iter().map(move |&p| (s, p)))
        .collect();
    let mut options = plan.scenario.options.clone();
    options.channels = Some(vec![Channel::ResponseAccel]);
    let scenario = Scenario {
        options,
        ..plan.scenario.clone()
    };
    let rows: Vec<Result<Vec<SweepRow>>> = jobs
        .par_iter()
        .map(|&(s, pace)| {
            let (name, ped) = &plan.subjects[s];
            let gait = Gait {
                pace_frequency_hz: pace,
                step_length_m: plan.step_length_m,
            };
            let walker = Walker::crossing(
                &scenario.bridge,
                *ped,
                gait,
                &Placement::Nodes,
                0.0,
                HeelStrikeRule::Set,
            )
            .map_err(|e| anyhow!("subject {name}, F_p = {pace} Hz: {e}"))?;
            let walkers = [walker];
            let mut out = Vec::new();
            let mut pbi: Option<Vec<f64>> = None;
            for model in &plan.models {
                let r = scenario
                    .model(model)?
                    .simulate(&walkers)
                    .map_err(|e| anyhow!("subject {name}, F_p = {pace} Hz, {model}: {e}"))?;
                let a = r
                    .channel(Channel::ResponseAccel)
                    .expect("asked for")
                    .to_vec();
                let nrmse = match (&pbi, *model) {
                    (Some(p), m) if m != "pbi" => {
                        let n = p.len().min(a.len());
                        metrics::error::nrmse_percent(&p[..n], &a[..n])
                    }
                    _ => None,
                };
                out.push(SweepRow {
                    subject: name.clone(),
                    model: model.to_string(),
                    pace_frequency_hz: pace,
                    frequency_ratio: pace / f1,
                    repetition: 0,
                    summary: RunSummary::of(model, &r),
                    nrmse_vs_pbi_percent: nrmse,
                });
                if *model == "pbi" {
                    pbi = Some(a);
                }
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

/// The rows as CSV (fixed column order, no timings: the same sweep writes the same bytes).
pub fn to_csv(rows: &[SweepRow]) -> String {
    let mut s = String::from(
        "subject,model,pace_frequency_hz,frequency_ratio,repetition,peak_accel_m_s2,rms_accel_m_s2,\
         rms_crossing_accel_m_s2,max_rms_1s_m_s2,comfort_class,nrmse_vs_pbi_percent\n",
    );
    for r in rows {
        let m = &r.summary;
        s.push_str(&format!(
            "{},{},{:.6},{:.6},{},{:.9e},{:.9e},{:.9e},{:.9e},{},{}\n",
            r.subject,
            r.model,
            r.pace_frequency_hz,
            r.frequency_ratio,
            r.repetition,
            m.peak_accel_m_s2,
            m.rms_accel_m_s2,
            m.rms_crossing_accel_m_s2,
            m.max_rms_1s_m_s2,
            serde_json::to_value(m.comfort_class)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default(),
            r.nrmse_vs_pbi_percent
                .map(|v| format!("{v:.6}"))
                .unwrap_or_default(),
        ));
    }
    s
}

/// Parses `FROM:TO:COUNT` into COUNT evenly spaced values.
pub fn parse_grid(text: &str, key: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    let bad = || {
        anyhow!(
            "`{key}` = \"{text}\": give FROM:TO:COUNT with 0 < FROM ≤ TO and COUNT ≥ 1, e.g. 0.7:1.1:81"
        )
    };
    if parts.len() != 3 {
        return Err(bad());
    }
    let (a, b): (f64, f64) = (
        parts[0].trim().parse().map_err(|_| bad())?,
        parts[1].trim().parse().map_err(|_| bad())?,
    );
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    if !(a > 0.0 && b >= a && a.is_finite() && b.is_finite()) || n == 0 || (n == 1 && a != b) {
        return Err(bad());
    }
    Ok((0..n)
        .map(|i| {
            if n == 1 {
                a
            } else {
                a + (b - a) * i as f64 / (n - 1) as f64
            }
        })
        .collect())
}
