//! Alignment of two records by cross-correlation, and resampling to a common rate.

/// The lag L (in samples, |L| ≤ `max_lag`) maximising `Σᵢ a[i] b[i − L]`: `b` delayed by L
/// matches `a`. Direct O(n·max_lag) sum, exact.
pub fn best_lag(a: &[f64], b: &[f64], max_lag: usize) -> Option<isize> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let mut best = (f64::NEG_INFINITY, 0isize);
    let max_lag = max_lag as isize;
    for lag in -max_lag..=max_lag {
        let mut s = 0.0;
        for (i, &ai) in a.iter().enumerate() {
            let j = i as isize - lag;
            if j >= 0 && (j as usize) < b.len() {
                s += ai * b[j as usize];
            }
        }
        if s > best.0 {
            best = (s, lag);
        }
    }
    Some(best.1)
}

/// Linear resampling of `x` (rate `fs_in` \[Hz\]) onto the grid `i / fs_out`, `i = 0..`, up to the
/// last input time.
pub fn resample_linear(x: &[f64], fs_in: f64, fs_out: f64) -> Vec<f64> {
    if x.is_empty() {
        return Vec::new();
    }
    let duration = (x.len() - 1) as f64 / fs_in;
    let n = (duration * fs_out).floor() as usize + 1;
    (0..n)
        .map(|i| {
            let pos = i as f64 / fs_out * fs_in;
            let k = (pos.floor() as usize).min(x.len() - 1);
            if k + 1 >= x.len() {
                return x[x.len() - 1];
            }
            let f = pos - k as f64;
            x[k] * (1.0 - f) + x[k + 1] * f
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record and its copy delayed by 137 samples: the lag is recovered to the sample.
    #[test]
    fn alignment_recovers_a_known_lag() {
        let x: Vec<f64> = (0..3000)
            .map(|i| ((i as f64) * 0.013).sin() * (-(i as f64 - 1500.0).powi(2) / 2e5).exp())
            .collect();
        for lag in [-211isize, 0, 137] {
            let b: Vec<f64> = (0..3000)
                .map(|i| {
                    let j = i as isize + lag;
                    if (0..3000).contains(&j) {
                        x[j as usize]
                    } else {
                        0.0
                    }
                })
                .collect();
            // b[i] = x[i + lag]: x matches b delayed by lag.
            assert_eq!(best_lag(&x, &b, 400), Some(lag));
        }
    }

    #[test]
    fn resampling_a_line_is_exact() {
        let x: Vec<f64> = (0..101).map(|i| 2.0 * i as f64 / 100.0).collect(); // 2t at 100 Hz
        let y = resample_linear(&x, 100.0, 256.0);
        assert_eq!(y.len(), 257);
        for (i, v) in y.iter().enumerate() {
            assert!((v - 2.0 * i as f64 / 256.0).abs() < 1e-12);
        }
    }
}
