//! The spectrogram of a record as a study, as `pbi spectrogram` and the Python package take
//! it: a [`Request`] (the record, a window in seconds, an overlap as a share, a zero-padding
//! factor, the band of the dominant-frequency track), checked against the record and the size
//! budgets with keys of its own field names, run into a [`Report`] ([`run`]): the STFT and the
//! track.

use crate::StudyError;
use pbi_metrics::spectral::{Segments, Spectrogram, Window};
use pbi_param::{Num, ParameterError};
use serde::{Deserialize, Serialize};

/// A spectrogram to take.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// The record (a deck or body acceleration \[m/s²\], or any signal).
    pub signal: Vec<f64>,
    /// Its sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// The time of its first sample \[s\] (the windows' times count from it).
    #[serde(default)]
    pub start_s: f64,
    /// The band of the dominant-frequency track, `[lo, hi]` \[Hz\].
    pub band_hz: (f64, f64),
    /// The window length \[s\].
    pub window_s: f64,
    /// The overlap of consecutive windows, a share in [0, 1).
    pub overlap: f64,
    /// The FFT is this many times the window (≥ 1).
    pub zero_pad: usize,
}

/// What a spectrogram found (`pbi spectrogram --json` prints all but the spectra).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The record's sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Samples per window.
    pub window_samples: usize,
    /// Samples shared by consecutive windows.
    pub overlap_samples: usize,
    /// FFT length (the window zero-padded).
    pub fft_length: usize,
    /// The band searched for the dominant frequency \[Hz\].
    pub band_hz: [f64; 2],
    /// Window centres \[s\] (from the request's `start_s`).
    pub times_s: Vec<f64>,
    /// Dominant frequency of each window \[Hz\] (NaN where the window's spectrum peaks
    /// outside the band).
    pub dominant_frequency_hz: Vec<f64>,
    /// The frequencies of the spectra \[Hz\].
    #[serde(skip)]
    pub frequencies_hz: Vec<f64>,
    /// The power spectral density of each window (times × frequencies, in signal units² / Hz).
    #[serde(skip)]
    pub power: Vec<Vec<f64>>,
}

/// The request's spectrogram and track: the rate, the band, the windows checked, then the
/// STFT (a constant or non-finite record refused).
pub fn run(request: &Request) -> Result<Report, StudyError> {
    let fs = pbi_param::positive("sample_rate_hz", request.sample_rate_hz)?;
    if let Some(k) = request.signal.iter().position(|v| !v.is_finite()) {
        return Err(ParameterError::new(
            format!("signal[{k}]"),
            Num(request.signal[k]),
            "must be a finite number",
        )
        .into());
    }
    if !request.start_s.is_finite() {
        return Err(ParameterError::new(
            "start_s",
            Num(request.start_s),
            "must be a finite number",
        )
        .into());
    }
    let (lo, hi) = band(request.band_hz.0, request.band_hz.1, fs)?;
    let seg = segments(
        request.signal.len(),
        fs,
        request.window_s,
        request.overlap,
        request.zero_pad,
    )?;
    let (s, track) = spectrogram(&request.signal, fs, &seg, (lo, hi)).map_err(|e| {
        ParameterError::new("signal", format!("{} samples", request.signal.len()), e)
    })?;
    Ok(Report {
        sample_rate_hz: fs,
        window_samples: seg.length,
        overlap_samples: seg.overlap,
        fft_length: seg.fft_length,
        band_hz: [lo, hi],
        times_s: s.times_s.iter().map(|t| t + request.start_s).collect(),
        dominant_frequency_hz: track,
        frequencies_hz: s.frequencies_hz,
        power: s.power,
    })
}

/// Hann windows of `window_s` overlapping by `overlap` (a share in [0, 1)), FFTs
/// `zero_pad` times the window, for a record of `samples` at `sample_rate_hz`; checked, the
/// errors keyed by the request's fields.
fn segments(
    samples: usize,
    sample_rate_hz: f64,
    window_s: f64,
    overlap: f64,
    zero_pad: usize,
) -> Result<Segments, ParameterError> {
    let fs = sample_rate_hz;
    if !(window_s.is_finite() && window_s > 0.0) {
        return Err(ParameterError::new(
            "window_s",
            window_s,
            "must be a finite number > 0",
        ));
    }
    if !(0.0..1.0).contains(&overlap) {
        return Err(ParameterError::new(
            "overlap",
            overlap,
            "must lie in [0, 1)",
        ));
    }
    if zero_pad == 0 {
        return Err(ParameterError::new("zero_pad", 0, "must be at least 1"));
    }
    let length = window_s * fs;
    if length.round() > samples as f64 {
        return Err(ParameterError::new(
            "window_s",
            window_s,
            format!(
                "a window of {} samples is longer than the record ({samples} samples, {:.3} s \
                 at {fs} Hz)",
                length.round(),
                samples as f64 / fs
            ),
        ));
    }
    let length = length.round() as usize;
    if length < 2 {
        return Err(ParameterError::new(
            "window_s",
            window_s,
            format!("a window needs at least two samples at {fs} Hz"),
        ));
    }
    let fft_length = pbi_param::limits::FFT_POINTS.check(
        "zero_pad",
        zero_pad,
        length as f64 * zero_pad as f64,
        &format!("windows of {length} samples × {zero_pad}; 4 to 8 is plenty"),
    )?;
    let overlap_samples = ((overlap * length as f64).round() as usize).min(length - 1);
    let windows = ((samples - length) as f64 / (length - overlap_samples) as f64).floor() + 1.0;
    pbi_param::limits::SPECTROGRAM_CELLS.check(
        "overlap",
        overlap,
        windows * (fft_length / 2 + 1) as f64,
        &format!(
            "{windows} windows × {} bins; overlap less",
            fft_length / 2 + 1
        ),
    )?;
    Ok(Segments {
        length,
        overlap: overlap_samples,
        fft_length,
        window: Window::Hann,
    })
}

/// A band `(lo, hi)` \[Hz\] checked: 0 ≤ lo < hi ≤ the Nyquist frequency.
fn band(lo: f64, hi: f64, sample_rate_hz: f64) -> Result<(f64, f64), ParameterError> {
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
        return Err(ParameterError::new(
            "band_hz",
            format!("\"{lo}:{hi}\""),
            "give LO:HI in Hz with 0 ≤ LO < HI, e.g. 1:4",
        ));
    }
    if hi > sample_rate_hz / 2.0 {
        return Err(ParameterError::new(
            "band_hz",
            format!("\"{lo}:{hi}\""),
            format!(
                "the upper limit exceeds the Nyquist frequency {:.3} Hz",
                sample_rate_hz / 2.0
            ),
        ));
    }
    Ok((lo, hi))
}

/// The spectrogram of `values` and its dominant-frequency track in `(lo, hi)` \[Hz\] (NaN
/// where a window's spectrum peaks outside the band,
/// [`pbi_metrics::spectral::dominant_frequency_track`]); a constant record is refused.
fn spectrogram(
    values: &[f64],
    sample_rate_hz: f64,
    segments: &Segments,
    (lo, hi): (f64, f64),
) -> Result<(Spectrogram, Vec<f64>), String> {
    if values.iter().all(|v| *v == values[0]) {
        return Err(format!(
            "the record is {} throughout: a constant has no spectrum to track",
            values[0]
        ));
    }
    let s = pbi_metrics::spectral::spectrogram(values, sample_rate_hz, segments)?;
    let track = pbi_metrics::spectral::dominant_frequency_track(&s, lo, hi);
    Ok((s, track))
}
