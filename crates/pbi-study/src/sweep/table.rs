//! A sweep's rows as files: `sweep.csv` and `sweep.json`, their summaries per subject, model
//! and pace (`summary.csv`, `summary.json`), a shard's folder, and the merge of shards.

use super::{ShardInfo, SweepRow};
use crate::StudyError;
use crate::output::{csv_of, json};
use crate::shard::{in_order, read_json};
use pbi_metrics::{ComfortClass, Spread};
use serde::Serialize;
use std::path::Path;

/// A row of `sweep.csv`: its columns, in order, through serde (the CSV writer and Python's
/// DataFrame read the same record; [`records`] makes them).
#[derive(Serialize)]
pub struct Record<'a> {
    subject: &'a str,
    model: &'a str,
    pace_frequency_hz: f64,
    frequency_ratio: f64,
    repetition: usize,
    signal: pbi_metrics::Signal,
    peak_accel_m_s2: f64,
    raw_peak_accel_m_s2: f64,
    rms_accel_m_s2: f64,
    rms_crossing_accel_m_s2: f64,
    max_rms_1s_m_s2: f64,
    vdv_m_s1_75: f64,
    comfort_class: ComfortClass,
    nrmse_vs_pbi_percent: Option<f64>,
}

/// The rows as CSV (fixed column order, no timings: the same sweep writes the same bytes).
pub fn to_csv(rows: &[SweepRow]) -> String {
    csv_of(records(rows))
}

/// The rows as the records of `sweep.csv`.
pub fn records(rows: &[SweepRow]) -> impl Iterator<Item = Record<'_>> {
    rows.iter().map(|r| Record {
        subject: &r.subject,
        model: &r.summary.model,
        pace_frequency_hz: r.pace_frequency_hz,
        frequency_ratio: r.frequency_ratio,
        repetition: r.repetition,
        signal: r.summary.signal,
        peak_accel_m_s2: r.summary.peak_accel_m_s2,
        raw_peak_accel_m_s2: r.summary.raw_peak_accel_m_s2,
        rms_accel_m_s2: r.summary.rms_accel_m_s2,
        rms_crossing_accel_m_s2: r.summary.rms_crossing_accel_m_s2,
        max_rms_1s_m_s2: r.summary.max_rms_1s_m_s2,
        vdv_m_s1_75: r.summary.vdv_m_s1_75,
        comfort_class: r.summary.comfort_class,
        nrmse_vs_pbi_percent: r.nrmse_vs_pbi_percent,
    })
}

/// A spread as the sweep's JSON has it: mean and sample standard deviation (`std`).
struct MeanAndStd<'a>(&'a Spread);

impl Serialize for MeanAndStd<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut s = serializer.serialize_struct("Spread", 2)?;
        s.serialize_field("mean", &self.0.mean)?;
        s.serialize_field("std", &self.0.sd)?;
        s.end()
    }
}

fn mean_and_std<S: serde::Serializer>(spread: &Spread, serializer: S) -> Result<S::Ok, S::Error> {
    MeanAndStd(spread).serialize(serializer)
}

fn maybe_mean_and_std<S: serde::Serializer>(
    spread: &Option<Spread>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    spread.as_ref().map(MeanAndStd).serialize(serializer)
}

/// The repetitions of one (subject, model, pace) summarised: mean and sample standard deviation
/// (NaN, written as null and as an empty CSV field, for a single repetition).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SummaryRow {
    /// Subject name.
    pub subject: String,
    /// Model.
    pub model: String,
    /// Pace frequency F_p \[Hz\].
    pub pace_frequency_hz: f64,
    /// F_p / F_1 [-].
    pub frequency_ratio: f64,
    /// Number of repetitions.
    pub repetitions: usize,
    /// The signal the figures are of (`[output] signal`).
    pub signal: pbi_metrics::Signal,
    /// Peak acceleration [m/s²].
    #[serde(serialize_with = "mean_and_std")]
    pub peak_accel_m_s2: Spread,
    /// RMS acceleration [m/s²].
    #[serde(serialize_with = "mean_and_std")]
    pub rms_accel_m_s2: Spread,
    /// RMS while crossing [m/s²].
    #[serde(serialize_with = "mean_and_std")]
    pub rms_crossing_accel_m_s2: Spread,
    /// Largest 1 s running RMS [m/s²].
    #[serde(serialize_with = "mean_and_std")]
    pub max_rms_1s_m_s2: Spread,
    /// Comfort class of the mean peak.
    pub comfort_class: ComfortClass,
    /// NRMSE against PBI [%] (none for PBI).
    #[serde(serialize_with = "maybe_mean_and_std")]
    pub nrmse_vs_pbi_percent: Option<Spread>,
}

/// Summaries per (subject, model, pace), in the order of first appearance in `rows`.
pub fn summarise(rows: &[SweepRow]) -> Vec<SummaryRow> {
    let mut groups: Vec<(usize, Vec<&SweepRow>)> = Vec::new();
    let key = |r: &SweepRow| {
        (
            r.subject.clone(),
            r.summary.model.clone(),
            r.pace_frequency_hz.to_bits(),
        )
    };
    let mut index = std::collections::HashMap::new();
    for r in rows {
        let i = *index.entry(key(r)).or_insert_with(|| {
            groups.push((groups.len(), Vec::new()));
            groups.len() - 1
        });
        groups[i].1.push(r);
    }
    groups
        .into_iter()
        .map(|(_, g)| {
            // One repetition has no sample standard deviation: NaN (null in JSON, empty in
            // CSV), not a 0 that reads as a measured absence of scatter.
            let undefined_sd = |mut s: Spread| {
                if g.len() < 2 {
                    s.sd = f64::NAN;
                }
                s
            };
            let spread = |f: &dyn Fn(&SweepRow) -> f64| {
                undefined_sd(
                    Spread::of(&g.iter().map(|r| f(r)).collect::<Vec<_>>()).unwrap_or(Spread::NAN),
                )
            };
            let nrmse: Vec<f64> = g.iter().filter_map(|r| r.nrmse_vs_pbi_percent).collect();
            let peak = spread(&|r| r.summary.peak_accel_m_s2);
            SummaryRow {
                subject: g[0].subject.clone(),
                model: g[0].summary.model.clone(),
                pace_frequency_hz: g[0].pace_frequency_hz,
                frequency_ratio: g[0].frequency_ratio,
                repetitions: g.len(),
                signal: g[0].summary.signal,
                rms_accel_m_s2: spread(&|r| r.summary.rms_accel_m_s2),
                rms_crossing_accel_m_s2: spread(&|r| r.summary.rms_crossing_accel_m_s2),
                max_rms_1s_m_s2: spread(&|r| r.summary.max_rms_1s_m_s2),
                comfort_class: ComfortClass::of_vertical(peak.mean),
                peak_accel_m_s2: peak,
                nrmse_vs_pbi_percent: (nrmse.len() == g.len())
                    .then(|| undefined_sd(Spread::of(&nrmse).unwrap_or(Spread::NAN))),
            }
        })
        .collect()
}

/// A row of `summary.csv`: its columns, in order, through serde ([`summary_records`] makes
/// them).
#[derive(Serialize)]
pub struct SummaryRecord<'a> {
    subject: &'a str,
    model: &'a str,
    pace_frequency_hz: f64,
    frequency_ratio: f64,
    repetitions: usize,
    signal: pbi_metrics::Signal,
    peak_mean_m_s2: f64,
    peak_std_m_s2: Option<f64>,
    rms_mean_m_s2: f64,
    rms_std_m_s2: Option<f64>,
    rms_crossing_mean_m_s2: f64,
    rms_crossing_std_m_s2: Option<f64>,
    max_rms_1s_mean_m_s2: f64,
    max_rms_1s_std_m_s2: Option<f64>,
    comfort_class: ComfortClass,
    nrmse_vs_pbi_mean_percent: Option<f64>,
    nrmse_vs_pbi_std_percent: Option<f64>,
}

/// `v` when it is a number (an empty CSV field otherwise).
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The summaries as CSV (standard deviations empty for a single repetition).
pub fn summary_csv(rows: &[SummaryRow]) -> String {
    csv_of(summary_records(rows))
}

/// The summaries as the records of `summary.csv`.
pub fn summary_records(rows: &[SummaryRow]) -> impl Iterator<Item = SummaryRecord<'_>> {
    rows.iter().map(|r| SummaryRecord {
        subject: &r.subject,
        model: &r.model,
        pace_frequency_hz: r.pace_frequency_hz,
        frequency_ratio: r.frequency_ratio,
        repetitions: r.repetitions,
        signal: r.signal,
        peak_mean_m_s2: r.peak_accel_m_s2.mean,
        peak_std_m_s2: finite(r.peak_accel_m_s2.sd),
        rms_mean_m_s2: r.rms_accel_m_s2.mean,
        rms_std_m_s2: finite(r.rms_accel_m_s2.sd),
        rms_crossing_mean_m_s2: r.rms_crossing_accel_m_s2.mean,
        rms_crossing_std_m_s2: finite(r.rms_crossing_accel_m_s2.sd),
        max_rms_1s_mean_m_s2: r.max_rms_1s_m_s2.mean,
        max_rms_1s_std_m_s2: finite(r.max_rms_1s_m_s2.sd),
        comfort_class: r.comfort_class,
        nrmse_vs_pbi_mean_percent: r.nrmse_vs_pbi_percent.map(|n| n.mean),
        nrmse_vs_pbi_std_percent: r.nrmse_vs_pbi_percent.and_then(|n| finite(n.sd)),
    })
}

/// Writes a whole sweep's files into `dir`: `sweep.csv`, `sweep.json` (the rows),
/// `summary.csv` and `summary.json` (mean ± standard deviation per subject, model and pace),
/// then the [`MANIFEST`](crate::output::MANIFEST) that completes them.
pub fn write_sweep(dir: &Path, rows: &[SweepRow]) -> Result<(), StudyError> {
    let summary = summarise(rows);
    crate::output::write_folder(
        dir,
        &[
            ("sweep.csv", to_csv(rows)),
            ("sweep.json", json(rows)),
            ("summary.csv", summary_csv(&summary)),
            ("summary.json", json(&summary)),
        ],
    )
}

/// Writes one shard's rows (`sweep.csv`, `sweep.json`), `shard.json` and the manifest into
/// `dir`.
pub fn write_shard(dir: &Path, rows: &[SweepRow], info: &ShardInfo) -> Result<(), StudyError> {
    crate::output::write_folder(
        dir,
        &[
            ("sweep.csv", to_csv(rows)),
            ("sweep.json", json(rows)),
            ("shard.json", json(info)),
        ],
    )
}

/// Reads shard directories and joins their rows in shard order, checking that they are the N
/// shards of one plan, each once.
pub fn merge(dirs: &[&Path]) -> Result<Vec<SweepRow>, StudyError> {
    let mut parts = Vec::new();
    for &dir in dirs {
        crate::output::verify_folder(dir)?;
        let info: ShardInfo = read_json(&dir.join("shard.json"), "a shard description")?;
        let rows: Vec<SweepRow> = read_json(&dir.join("sweep.json"), "a sweep's rows")?;
        crate::shard::check_rows(dir, &info, rows.len())?;
        parts.push((info, rows, dir));
    }
    Ok(in_order(parts, "sweep")?.into_iter().flatten().collect())
}
