//! Walking records for identification: plain CSV, and three-axis lower-back IMU trials of the
//! layout of `shared/data/gait-imu` (sensor frame, gravity included, heel-strike indices in JSON).

use crate::FileError;
use biodyn::identify::Segment;
use serde::Deserialize;
use std::path::Path;

/// The metadata of one IMU trial.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "PascalCase")]
pub struct TrialMeta {
    /// Subject number.
    pub subject: u32,
    /// Trial number.
    pub trial: u32,
    /// Body mass \[kg\].
    pub weight: f64,
    /// First and last sample of walking.
    pub trial_boundaries: [usize; 2],
    /// First and last sample of the U-turn.
    pub u_turn_boundaries: [usize; 2],
    /// `[heel strike, toe off]` sample indices of the left foot.
    pub left_foot_events: Vec<[usize; 2]>,
    /// `[heel strike, toe off]` sample indices of the right foot.
    pub right_foot_events: Vec<[usize; 2]>,
}

/// A trial ready to fit: the straight segments before and after the U-turn.
#[derive(Debug, Clone)]
pub struct Trial {
    /// Metadata.
    pub meta: TrialMeta,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Vertical acceleration of the whole record [m/s²] (up positive, gravity removed).
    pub vertical_m_s2: Vec<f64>,
    /// The straight walking segments.
    pub segments: Vec<Segment>,
    /// First sample of each segment in the record.
    pub segment_starts: Vec<usize>,
}

/// Reads `N-M.json` and `N-M_lb.txt`: gravity's direction is the mean specific force over the
/// standing part before walking starts; the signal is projected on it and |g| removed. The turn
/// is not steady walking: the segments are the heel strikes from the start of walking to the
/// turn, and from the end of the turn to the end of walking.
pub fn read_trial(json: &Path) -> Result<Trial, FileError> {
    let meta: TrialMeta =
        serde_json::from_str(&FileError::read(json)?).map_err(|e| FileError::Syntax {
            path: json.into(),
            message: e.to_string(),
        })?;
    let stem = json.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    let data = json.with_file_name(format!("{stem}_lb.txt"));
    let text = FileError::read(&data)?;
    let at = |line: usize, message: String| FileError::at(&data, Some(line), message);
    let mut lines = text.lines();
    let first = lines.next().unwrap_or("");
    let fs: f64 = first
        .strip_prefix("Acquisition frequency:")
        .and_then(|r| r.trim().trim_end_matches("Hz").trim().parse().ok())
        .ok_or_else(|| {
            at(
                1,
                format!("expected `Acquisition frequency: <f> Hz`, found `{first}`"),
            )
        })?;
    let header: Vec<&str> = lines.next().unwrap_or("").split('\t').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| h.trim() == n)
            .ok_or_else(|| at(2, format!("no column `{n}`")))
    };
    let (ix, iy, iz) = (col("Acc_X")?, col("Acc_Y")?, col("Acc_Z")?);
    let mut acc = Vec::new();
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split('\t').collect();
        let get = |k: usize| -> Result<f64, FileError> {
            f.get(k)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| at(i + 3, format!("column {} is not a finite number", k + 1)))
        };
        acc.push([get(ix)?, get(iy)?, get(iz)?]);
    }
    let [start, end] = meta.trial_boundaries;
    let [turn0, turn1] = meta.u_turn_boundaries;
    if !(start < turn0 && turn0 <= turn1 && turn1 < end && end < acc.len()) {
        return Err(FileError::at(
            json,
            None,
            format!(
                "boundaries {:?} and U-turn {:?} do not fit a record of {} samples",
                meta.trial_boundaries,
                meta.u_turn_boundaries,
                acc.len()
            ),
        ));
    }
    let standing = ((0.5 * fs) as usize).min(start);
    if standing < (0.2 * fs) as usize {
        return Err(FileError::at(
            json,
            None,
            format!(
                "no standing phase before walking (walking starts at sample {start}); \
                 gravity's direction cannot be found"
            ),
        ));
    }
    let mut g = [0.0; 3];
    for a in &acc[start - standing..start] {
        for k in 0..3 {
            g[k] += a[k] / standing as f64;
        }
    }
    let gn = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    let up = [g[0] / gn, g[1] / gn, g[2] / gn];
    let vertical: Vec<f64> = acc
        .iter()
        .map(|a| a[0] * up[0] + a[1] * up[1] + a[2] * up[2] - gn)
        .collect();
    let mut strikes: Vec<usize> = meta
        .left_foot_events
        .iter()
        .chain(&meta.right_foot_events)
        .map(|e| e[0])
        .collect();
    strikes.sort_unstable();
    let mut segments = Vec::new();
    let mut starts = Vec::new();
    for (a, b) in [(start, turn0), (turn1, end)] {
        let hs: Vec<usize> = strikes
            .iter()
            .copied()
            .filter(|&s| s >= a && s <= b)
            .collect();
        if hs.len() < 4 {
            continue;
        }
        let (s0, s1) = (hs[0], hs[hs.len() - 1]);
        segments.push(Segment {
            accel_m_s2: vertical[s0..=s1].to_vec(),
            heel_strikes_s: hs.iter().map(|&s| (s - s0) as f64 / fs).collect(),
        });
        starts.push(s0);
    }
    if segments.is_empty() {
        return Err(FileError::at(
            json,
            None,
            "no straight segment with four heel strikes",
        ));
    }
    Ok(Trial {
        meta,
        sample_rate_hz: fs,
        vertical_m_s2: vertical,
        segments,
        segment_starts: starts,
    })
}

/// Heel strikes detected as the largest upward acceleration peak in each step: local maxima above
/// half the record's 95th-percentile level, at least `min_step_s` apart.
pub fn detect_heel_strikes(accel: &[f64], fs: f64, min_step_s: f64) -> Vec<f64> {
    if accel.is_empty() {
        return Vec::new();
    }
    let mut sorted: Vec<f64> = accel.to_vec();
    sorted.sort_by(f64::total_cmp);
    let level = 0.5 * sorted[((sorted.len() - 1) as f64 * 0.95) as usize];
    let gap = (min_step_s * fs).round() as usize;
    let mut out: Vec<usize> = Vec::new();
    for i in 1..accel.len().saturating_sub(1) {
        if accel[i] > level && accel[i] >= accel[i - 1] && accel[i] > accel[i + 1] {
            match out.last() {
                Some(&j) if i - j < gap => {
                    if accel[i] > accel[j] {
                        *out.last_mut().expect("not empty") = i;
                    }
                }
                _ => out.push(i),
            }
        }
    }
    out.into_iter().map(|i| i as f64 / fs).collect()
}
