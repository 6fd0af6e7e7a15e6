//! Parity of the fast kernels with the portable ones, and the accuracy of the portable ones.

use super::*;

/// The recurrence's worst cases over a long record (40 blocks): arguments θ near 0 and
/// near π (where the amplification `sin(sθ)/sin θ` is largest), real μ (the double root of
/// the recurrence's θ = 0 limit) and |μ| near 1, against `zⱼ μⱼˢ` formed directly as
/// `zⱼ e^{s log μⱼ}`. Measured: 2.1e-12 of the terms' size; the same recurrence run
/// through without restarts drifts to 1.4e-9 – 7.5e-9 over 20 480 samples (a plain Python
/// transcription), which this bound would refuse.
#[test]
fn sample_recurrence_keeps_its_accuracy_over_long_records() {
    let lambda_dt = [
        C64::new(-1e-7, 1e-4),
        C64::new(-2e-6, 5e-3),
        C64::new(-1e-6, std::f64::consts::PI - 1e-4),
        C64::new(-1e-7, 0.0),
        C64::new(-3e-3, 0.0),
        C64::new(-1e-5, 0.9),
    ];
    let n = lambda_dt.len();
    let g: Vec<C64> = (0..n).map(|j| C64::new(1.0, 0.3 * j as f64)).collect();
    let q: Vec<C64> = (0..n).map(|j| C64::new(0.5, -0.2 * j as f64)).collect();
    let mu: Vec<C64> = lambda_dt.iter().map(|l| l.exp()).collect();
    let mut channel = ModalChannel::default();
    let mut out = vec![f64::NAN; 40 * BLOCK];
    channel.load(&g, &q, &mu);
    channel.run(0.0, &mut out);
    let size: f64 = g.iter().zip(&q).map(|(g, q)| (g * q).norm()).sum();
    let mut worst = 0.0f64;
    for (s, o) in out.iter().enumerate() {
        let exact: f64 = (0..n)
            .map(|j| (g[j] * q[j] * (lambda_dt[j] * s as f64).exp()).re)
            .sum();
        worst = worst.max((o - exact).abs() / size);
    }
    assert!(worst < 1e-11, "largest error {worst:e} of the terms' size");
}

/// Every sample kernel this processor has against the plain sum `offset + Σ Re(gⱼ qⱼ μⱼˢ)`,
/// for every number of eigenvalues from none to more than two groups of lanes, across
/// block boundaries.
#[test]
fn sample_kernel_matches_the_plain_sum() {
    let mut channel = ModalChannel::default();
    for n in 0..=(2 * GROUP * LANES + 3) {
        let g: Vec<C64> = (0..n)
            .map(|j| C64::new((j as f64 * 0.37).sin(), (j as f64 * 0.71).cos()))
            .collect();
        let q: Vec<C64> = (0..n)
            .map(|j| C64::new(1.0 / (1.0 + j as f64), (j as f64).sqrt()))
            .collect();
        let mu: Vec<C64> = (0..n)
            .map(|j| C64::from_polar(1.0 - 1e-3 * (1 + j % 5) as f64, 0.01 * (j + 1) as f64))
            .collect();
        let detected = crate::simd::InstructionSets::detected();
        for kernel in Kernel::available(n.div_ceil(LANES), detected) {
            let mut out = vec![f64::NAN; 2 * BLOCK + 77];
            channel.load(&g, &q, &mu);
            channel.run_with(kernel, 0.25, &mut out);
            let mut z: Vec<C64> = g.iter().zip(&q).map(|(g, q)| g * q).collect();
            for (s, o) in out.iter().enumerate() {
                let plain = 0.25 + z.iter().map(|z| z.re).sum::<f64>();
                let size = 1.0 + z.iter().map(|z| z.norm()).sum::<f64>();
                assert!(
                    (o - plain).abs() <= 1e-12 * size,
                    "{kernel:?}, {n} eigenvalues, sample {s}"
                );
                for (z, m) in z.iter_mut().zip(&mu) {
                    *z *= m;
                }
            }
        }
    }
}

/// The AVX2 dot products and `axpy2` against the portable ones, for vector lengths that
/// fill whole lanes and not.
#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_dots_and_axpy_match_the_portable_ones() {
    if !crate::simd::InstructionSets::detected().avx2_fma {
        return;
    }
    for size in 1..=19 {
        let count = 5;
        let re: Vec<f64> = (0..count * size).map(|i| (i as f64 * 0.31).sin()).collect();
        let im: Vec<f64> = (0..count * size).map(|i| (i as f64 * 0.17).cos()).collect();
        let x: Vec<f64> = (0..size).map(|i| 1.0 / (1.0 + i as f64)).collect();
        // SAFETY: the features were detected above.
        let fast = unsafe { dots_avx2(&re, &im, size, &x) };
        let plain = dots_lanes(&re, &im, size, &x);
        for (j, (a, b)) in fast.iter().zip(&plain).enumerate() {
            assert!(
                (a - b).norm() <= 1e-14 * size as f64,
                "size {size}, vector {j}"
            );
        }
        let (mut y_fast, mut y_plain) = (x.clone(), x.clone());
        // SAFETY: as above.
        unsafe { axpy2_avx2(&mut y_fast, 0.7, &re[..size], -1.3, &im[..size]) };
        axpy2_lanes(&mut y_plain, 0.7, &re[..size], -1.3, &im[..size]);
        for (a, b) in y_fast.iter().zip(&y_plain) {
            assert!((a - b).abs() <= 1e-15 * (1.0 + b.abs()), "size {size}");
        }
    }
}
