//! Errors of a simulated record against a measured one (Eqs. 10–11 of the paper).

use serde::Serialize;

/// NRMSE (Eq. 11): `√(mean((exp − sim)²)) / max|exp| × 100` [%]. `None` when the records are
/// empty, of different lengths, or the measured one is identically zero.
pub fn nrmse_percent(measured: &[f64], simulated: &[f64]) -> Option<f64> {
    if measured.is_empty() || measured.len() != simulated.len() {
        return None;
    }
    let peak = crate::peak(measured);
    if !(peak > 0.0) {
        return None;
    }
    let mse = measured
        .iter()
        .zip(simulated)
        .map(|(e, s)| (e - s).powi(2))
        .sum::<f64>()
        / measured.len() as f64;
    Some(mse.sqrt() / peak * 100.0)
}

/// IRE (Eq. 10) over a record, with its treatment of small measured values made explicit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ire {
    /// `|exp − sim| / |exp| × 100` [%] at each sample; NaN where |exp| is below the threshold.
    pub values_percent: Vec<f64>,
    /// The threshold on |exp| [same unit as the records]: `relative_threshold × max|exp|`.
    pub threshold: f64,
    /// Share of the samples left out because |exp| < threshold [-].
    pub excluded_fraction: f64,
    /// Mean of the IRE over the samples kept [%].
    pub mean_percent: f64,
    /// Median [%].
    pub median_percent: f64,
    /// 95th percentile [%].
    pub p95_percent: f64,
}

/// IRE with samples whose |measured| is below `relative_threshold × max|measured|` left out
/// (the denominator vanishes where the measured signal crosses zero). `None` when the records
/// are empty, of different lengths, or every sample is left out.
pub fn ire(measured: &[f64], simulated: &[f64], relative_threshold: f64) -> Option<Ire> {
    if measured.is_empty() || measured.len() != simulated.len() || !(relative_threshold >= 0.0) {
        return None;
    }
    let threshold = relative_threshold * crate::peak(measured);
    let values: Vec<f64> = measured
        .iter()
        .zip(simulated)
        .map(|(e, s)| {
            if e.abs() >= threshold && e.abs() > 0.0 {
                (e - s).abs() / e.abs() * 100.0
            } else {
                f64::NAN
            }
        })
        .collect();
    let mut kept: Vec<f64> = values.iter().copied().filter(|v| !v.is_nan()).collect();
    if kept.is_empty() {
        return None;
    }
    kept.sort_by(f64::total_cmp);
    let q = |p: f64| kept[((p * (kept.len() - 1) as f64).round() as usize).min(kept.len() - 1)];
    Some(Ire {
        excluded_fraction: 1.0 - kept.len() as f64 / values.len() as f64,
        mean_percent: kept.iter().sum::<f64>() / kept.len() as f64,
        median_percent: q(0.5),
        p95_percent: q(0.95),
        values_percent: values,
        threshold,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::PI;

    /// `n` samples of a sine with 1000 samples per period.
    fn sine(n: usize, a: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (2.0 * PI * i as f64 / 1000.0 + phase).sin())
            .collect()
    }

    /// A sine against the same sine scaled by (1 + ε): NRMSE = ε·RMS/peak = ε/√2 × 100 %, and the
    /// IRE is ε × 100 % at every sample kept.
    #[test]
    fn scaled_sine_has_known_errors() {
        let x = sine(100_000, 2.0, 0.0);
        let y: Vec<f64> = x.iter().map(|v| v * 1.1).collect();
        let n = nrmse_percent(&x, &y).unwrap();
        assert!((n - 10.0 / 2f64.sqrt()).abs() < 1e-9, "{n}");
        let e = ire(&x, &y, 0.05).unwrap();
        assert!((e.mean_percent - 10.0).abs() < 1e-9 && (e.p95_percent - 10.0).abs() < 1e-9);
        // |sin| < 0.05 on a share 2·asin(0.05)/π of the period (to the sampling: 1000 a period).
        let expected = 2.0 * 0.05f64.asin() / PI;
        assert!(
            (e.excluded_fraction - expected).abs() < 2e-3,
            "{}",
            e.excluded_fraction
        );
    }

    /// A sine against a phase-shifted copy: NRMSE = |2 sin(δ/2)|/√2 × 100 %.
    #[test]
    fn shifted_sine_has_known_nrmse() {
        let d = 0.3;
        let (x, y) = (sine(10_000, 1.0, 0.0), sine(10_000, 1.0, d));
        let n = nrmse_percent(&x, &y).unwrap();
        assert!(
            (n - (2.0 * (d / 2.0).sin()).abs() / 2f64.sqrt() * 100.0).abs() < 1e-6,
            "{n}"
        );
    }

    #[test]
    fn degenerate_inputs_give_none() {
        assert_eq!(nrmse_percent(&[], &[]), None);
        assert_eq!(nrmse_percent(&[1.0], &[1.0, 2.0]), None);
        assert_eq!(nrmse_percent(&[0.0, 0.0], &[1.0, 2.0]), None);
        assert!(ire(&[0.0, 0.0], &[1.0, 1.0], 0.1).is_none());
    }

    proptest! {
        #[test]
        fn a_record_against_itself_has_no_error(x in prop::collection::vec(-5.0..5.0f64, 2..200)) {
            prop_assume!(crate::peak(&x) > 0.0);
            prop_assert_eq!(nrmse_percent(&x, &x), Some(0.0));
            prop_assert_eq!(ire(&x, &x, 0.0).unwrap().mean_percent, 0.0);
        }
    }
}
