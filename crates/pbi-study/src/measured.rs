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
/// increase uniformly (to 1e-6 of the step); every value must be a finite number; at least
/// `min_samples` rows. Errors name the file and the line.
pub fn read_record(path: &Path, column: &str, min_samples: usize) -> Result<Record, FileError> {
    let text = FileError::read(path)?;
    let at = |line: usize, message: String| FileError::at(path, Some(line), message);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(at(1, format!("empty; expected a header `time_s,{column}`")));
    };
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |c: &str| cols.iter().position(|h| *h == c);
    let (Some(it), Some(iv)) = (find("time_s"), find(column)) else {
        return Err(at(
            1,
            format!(
                "the header `{header}` lacks `time_s` or `{column}` (expected `time_s,{column}`)"
            ),
        ));
    };
    let mut t = Vec::new();
    let mut v = Vec::new();
    for (i, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |k: usize, what: &str| -> Result<f64, FileError> {
            let s = fields
                .get(k)
                .ok_or_else(|| at(i + 1, format!("missing `{what}`")))?;
            let x: f64 = s
                .parse()
                .map_err(|_| at(i + 1, format!("`{what}` = \"{s}\" is not a number")))?;
            if !x.is_finite() {
                return Err(at(i + 1, format!("`{what}` = {s} is not finite")));
            }
            Ok(x)
        };
        t.push(get(it, "time_s")?);
        v.push(get(iv, column)?);
        let n = t.len();
        if n >= 2 && !(t[n - 1] > t[n - 2]) {
            return Err(at(
                i + 1,
                format!(
                    "time {} s does not increase (previous {} s)",
                    t[n - 1],
                    t[n - 2]
                ),
            ));
        }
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
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for k in 1..t.len() {
        let step = t[k] - t[k - 1];
        if (step - dt).abs() > 1e-6 * dt.max(1e-12) + 1e-9 {
            return Err(FileError::at(
                path,
                None,
                format!(
                    "irregular time step at data row {} ({step} s against the mean {dt} s); \
                     resample the record to a uniform rate first",
                    k + 1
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
    let at = |line: usize, message: String| FileError::at(path, Some(line), message);
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some("time_s") {
        return Err(at(1, "expected the header `time_s`".into()));
    }
    let mut out: Vec<f64> = Vec::new();
    for (i, l) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let t: f64 = l
            .trim()
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite())
            .ok_or_else(|| at(i + 2, format!("`{}` is not a time in seconds", l.trim())))?;
        if out.last().is_some_and(|&p| t <= p) {
            return Err(at(i + 2, "heel strikes must increase".into()));
        }
        out.push(t);
    }
    Ok(out)
}
