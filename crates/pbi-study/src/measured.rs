//! Reading signal files: CSV with a header naming `time_s` and a value column, and heel-strike
//! files (`time_s` alone).

use crate::FileError;
use std::path::Path;

/// A uniformly sampled record read from a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Time of the first sample \[s\].
    pub start_s: f64,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// The values.
    pub values: Vec<f64>,
}

/// Reads `path`: a header line with `time_s` and `column`, then one sample per line. Time must
/// increase uniformly ([`read_record_at`] says how exactly); every value must be a finite
/// number; at least `min_samples` rows. Errors name the file and the line.
pub fn read_record(path: &Path, column: &str, min_samples: usize) -> Result<Record, FileError> {
    read_record_at(path, column, min_samples, None)
}

/// [`read_record`], at the sample rate `sample_rate_hz` when given (else the one the time
/// stamps give).
///
/// Time stamps are often written rounded (1024 Hz to 4–6 decimals), so each stamp is checked
/// against the uniform grid `t₀ + k/f_s` to the stamps' resolution r: half a unit in the last
/// decimal of the stamp written with the most (a file is written in one format; shorter stamps
/// had trailing zeros dropped), plus 10⁻⁶ of a step (for stamps in exponent form). A stamp is
/// off by at most 2r from the grid through t₀, a step by at most 4r from the others; neither
/// allowance exceeds half a step, so a dropped or doubled sample is always caught. Without a
/// given rate, `f_s` is the mean rate of the stamps, or the whole number of Hz next to it when
/// that lies within what the first and last stamps' rounding allows (a 1024 Hz record written
/// to 4 decimals reads as 1024 Hz, not 1023.99998 Hz).
pub fn read_record_at(
    path: &Path,
    column: &str,
    min_samples: usize,
    sample_rate_hz: Option<f64>,
) -> Result<Record, FileError> {
    let text = FileError::read(path)?;
    let at = |line: usize, message: String| FileError::at(path, Some(line), message);
    let table =
        pbi_table::parse_columns(&text, &["time_s", column]).map_err(|e| table_error(path, e))?;
    // Decimals of the stamp written with the most.
    let decimals = table.decimals[0];
    let rows = table.lines;
    let mut columns = table.columns.into_iter();
    let (t, v) = (
        columns.next().expect("time_s"),
        columns.next().expect("the value"),
    );
    if let Some(k) = (1..t.len()).find(|&k| !(t[k] > t[k - 1])) {
        return Err(at(
            rows[k],
            format!(
                "time {} s does not increase (previous {} s)",
                t[k],
                t[k - 1]
            ),
        ));
    }
    if t.len() < min_samples.max(2) {
        return Err(FileError::at(
            path,
            None,
            format!(
                "{} samples, at least {} are needed",
                t.len(),
                min_samples.max(2)
            ),
        ));
    }
    let n = t.len();
    // Half a unit in the last written decimal [s].
    let rounding = 0.5 * 10f64.powi(-(decimals as i32));
    let mean_dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    // A step unlike the others (a gap, a jump) is named at its line.
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    for k in 1..n {
        let step = t[k] - t[k - 1];
        // Each of the two steps is off by at most two roundings; never half a step.
        let allowed = (4.0 * rounding).min(0.5 * median) + 1e-6 * median + 1e-12 * t[k].abs();
        if (step - median).abs() > allowed {
            return Err(FileError::at(
                path,
                Some(rows[k]),
                format!(
                    "irregular time step: {step} s from the previous stamp, where the record's \
                     step is {median} s; resample the record to a uniform rate first"
                ),
            ));
        }
    }
    let dt = match sample_rate_hz {
        Some(fs) => {
            if !(fs.is_finite() && fs > 0.0) {
                return Err(FileError::at(
                    path,
                    None,
                    format!("the sample rate {fs} Hz given for it must be a positive number"),
                ));
            }
            1.0 / fs
        }
        None => {
            // The mean step is known to 2r/(n − 1): take a whole number of Hz within that.
            let slack = 2.0 * rounding / (n - 1) as f64;
            let whole = (1.0 / mean_dt).round();
            if whole > 0.0 && (1.0 / whole - mean_dt).abs() <= slack + 1e-12 * mean_dt {
                1.0 / whole
            } else {
                mean_dt
            }
        }
    };
    for k in 1..n {
        let off = t[k] - (t[0] + k as f64 * dt);
        let allowed = (2.0 * rounding).min(0.5 * dt) + 1e-6 * dt + 1e-12 * t[k].abs();
        if off.abs() > allowed {
            let rate = 1.0 / dt;
            return Err(FileError::at(
                path,
                Some(rows[k]),
                format!(
                    "time {} s is {off:.3e} s off the uniform grid of {rate} Hz from {} s \
                     (the stamps' rounding allows {allowed:.1e} s){}",
                    t[k],
                    t[0],
                    if sample_rate_hz.is_some() {
                        ": the stamps do not match the sample rate given"
                    } else {
                        ": resample the record to a uniform rate first, or give its rate \
                         (`--sample-rate-hz`)"
                    }
                ),
            ));
        }
    }
    Ok(Record {
        start_s: t[0],
        sample_rate_hz: 1.0 / dt,
        values: v,
    })
}

/// Reads a heel-strike file: a header `time_s`, then one time \[s\] per line, increasing.
/// Errors name the file and the line.
pub fn read_heel_strikes(path: &Path) -> Result<Vec<f64>, FileError> {
    let text = FileError::read(path)?;
    let table = pbi_table::parse_columns(&text, &["time_s"]).map_err(|e| table_error(path, e))?;
    let mut out: Vec<f64> = Vec::with_capacity(table.len());
    for (&t, &line) in table.columns[0].iter().zip(&table.lines) {
        if out.last().is_some_and(|&p| t <= p) {
            return Err(FileError::at(
                path,
                Some(line),
                format!(
                    "heel strikes must increase: {t} s after {} s",
                    out[out.len() - 1]
                ),
            ));
        }
        out.push(t);
    }
    Ok(out)
}

/// A table's error as the file's: its line, and the column in the message.
fn table_error(path: &Path, e: pbi_table::TableError) -> FileError {
    let message = match &e.column {
        Some((c, name)) => format!("column {c} (`{name}`): {}", e.message),
        None => e.message.clone(),
    };
    FileError::at(path, e.line, message)
}
