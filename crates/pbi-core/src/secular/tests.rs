//! Parity of the fast kernels with the portable ones, and the accuracy of the portable ones.

use super::*;

/// The pole nearest z by its Newton distance `|δⱼ/δⱼ'|`, plainly (ties to the lowest index).
fn nearest_by_distance(problem: &Problem, z: C64) -> Option<usize> {
    let distance = |j: usize| {
        let delta = z * z + z * problem.damping[j] + problem.omega2[j];
        (delta / (z * 2.0 + problem.damping[j])).norm()
    };
    (0..problem.poles).reduce(|a, b| if distance(b) < distance(a) { b } else { a })
}

/// The AVX2 sums against the portable ones, for pole counts that fill whole lanes and
/// not, with every pole skipped in turn and none.
#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_sums_match_the_portable_ones() {
    if !crate::simd::InstructionSets::detected().avx2_fma {
        return;
    }
    for k in 1..=9 {
        let omega: Vec<f64> = (1..=k).map(|j| 10.0 * (j * j) as f64).collect();
        let damping: Vec<f64> = omega.iter().map(|o| 0.02 * o).collect();
        let psi: Vec<f64> = (0..k).map(|j| (j as f64 * 0.9).sin() * 0.01).collect();
        let walker = WalkerCoupling {
            psi: &psi,
            mass_kg: 70.0,
            damping_n_s_per_m: 500.0,
            stiffness_n_per_m: 2e4,
        };
        let problem = Problem::new(&omega, &damping, &walker);
        let mut roots = Vec::new();
        for j in 0..k {
            push_quadratic_roots(1.0, damping[j], problem.omega2[j], &mut roots);
        }
        let soa = Roots::new(roots.iter().map(|r| (r.0, 1.0)));
        let free: Vec<C64> = roots.iter().flat_map(|r| [r.0, r.0.conj()]).collect();
        let free_soa = Roots::new(free.iter().map(|&z| (z, 0.0)));
        let close = |a: C64, b: C64| (a - b).norm() <= 1e-13 * (1.0 + b.norm());
        for z in [
            C64::new(-0.3, 11.0),
            C64::new(-1.0, 37.5),
            C64::new(-5.0, 0.0),
        ] {
            for skip in (0..k).chain([usize::MAX]) {
                // SAFETY: the features were detected above.
                let fast = unsafe { pole_sums_avx2(&problem, skip, z) };
                let plain = pole_sums(&problem, skip, z);
                for (a, b) in fast.terms.iter().zip(&plain.terms) {
                    assert!(close(*a, *b), "k {k}, skip {skip}: {a} vs {b}");
                }
                let (a, b) = (fast.magnitude, plain.magnitude);
                assert!((a - b).abs() <= 1e-13 * b);
                assert_eq!(fast.nearest, plain.nearest, "k {k}, z {z}");
                assert_eq!(
                    plain.nearest,
                    nearest_by_distance(&problem, z),
                    "k {k}, z {z}"
                );
            }
            for i in 0..roots.len() {
                // SAFETY: as above.
                let fast = unsafe { repulsion_avx2(&soa, i, z) };
                assert!(close(fast, repulsion(&soa, i, z)), "k {k}, root {i}");
            }
            // Free roots (no implicit partners), each pair's members both present: a root
            // meets the conjugate of its partner.
            for (i, z) in free.iter().enumerate() {
                // SAFETY: as above.
                let fast = unsafe { repulsion_avx2(&free_soa, i, *z) };
                let plain = repulsion(&free_soa, i, *z);
                assert!(
                    close(fast, plain),
                    "k {k}, free root {i}: {fast} vs {plain}"
                );
            }
        }
    }
}

/// The eigenvectors compiled for AVX2 and FMA against the portable build of the same
/// code, on coupled problems of 1 to 12 modes: the same roots, and the same modal
/// coordinates of a state to 1e-12 (FMA contracts some products).
#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_eigenvectors_match_the_portable_ones() {
    if !crate::simd::InstructionSets::detected().avx2_fma {
        return;
    }
    fn fast(c: &Converged, scale: &DVector<f64>) -> Option<Modal> {
        // SAFETY: the features were detected by the caller.
        unsafe { with_walker_avx2(c, scale) }
    }
    for k in 1..=12 {
        let omega: Vec<f64> = (1..=k).map(|j| 13.5 * (j * j) as f64).collect();
        let damping: Vec<f64> = omega.iter().map(|o| 0.006 * o).collect();
        let psi: Vec<f64> = (0..k)
            .map(|j| 0.03 * ((j as f64 + 0.5) * 0.7).sin())
            .collect();
        let walker = || WalkerCoupling {
            psi: &psi,
            mass_kg: 56.0,
            damping_n_s_per_m: 212.5,
            stiffness_n_per_m: 14_000.0,
        };
        let size = 2 * k + 2;
        let scale = DVector::from_fn(size, |i, _| if i < k { omega[i] } else { 1.0 });
        let plain = with_one_walker(&omega, &damping, walker(), &scale, with_walker_body)
            .expect("the portable decomposition converges");
        let simd = with_one_walker(&omega, &damping, walker(), &scale, fast)
            .expect("the AVX2 decomposition converges");
        assert_eq!(
            plain.lambda, simd.lambda,
            "k {k}: the roots are not the kernel's"
        );
        let x = DVector::from_fn(size, |i, _| ((i as f64 + 1.0) * 0.618).fract() - 0.5);
        let (a, b) = (plain.to_modal(&x), simd.to_modal(&x));
        let size_of = a.iter().map(|z| z.norm()).fold(0.0f64, f64::max);
        for (j, (a, b)) in a.iter().zip(&b).enumerate() {
            assert!(
                (a - b).norm() <= 1e-12 * size_of,
                "k {k}, mode {j}: {a} vs {b}"
            );
        }
    }
}
