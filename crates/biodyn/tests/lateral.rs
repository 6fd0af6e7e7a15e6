//! The lateral walker against Macdonald (2009), the paper that defines it (Proc. R. Soc. A 465,
//! 1055–1073; read from the copy in the DynSys repository's `references/`), and against an
//! independent integration of its equations.

#[path = "../../pbi-core/tests/it/support/dopri5.rs"]
mod dopri5;

use biodyn::lateral::{
    Averaging, EquivalentCoefficients, Foot, FootPlacement, LateralPedestrian,
    equivalent_coefficients, steady_gait, steady_state_coefficients,
};
use nalgebra::DVector;
use std::f64::consts::PI;

const G: f64 = 9.81;

fn curve(walker: &LateralPedestrian, lateral_hz: f64) -> Vec<EquivalentCoefficients> {
    (1..=700)
        .map(|k| steady_state_coefficients(walker, lateral_hz, k as f64 * 0.005, G).unwrap())
        .collect()
}

/// Where `value` of the curve changes sign: the frequencies of its crossings.
fn crossings(
    curve: &[EquivalentCoefficients],
    value: fn(&EquivalentCoefficients) -> f64,
) -> Vec<f64> {
    curve
        .windows(2)
        .filter(|w| value(&w[0]).signum() != value(&w[1]).signum())
        .map(|w| {
            let (a, b) = (value(&w[0]), value(&w[1]));
            w[0].frequency_hz + (w[1].frequency_hz - w[0].frequency_hz) * a / (a - b)
        })
        .collect()
}

fn minimum(
    curve: &[EquivalentCoefficients],
    value: fn(&EquivalentCoefficients) -> f64,
) -> (f64, f64) {
    curve
        .iter()
        .map(|c| (c.frequency_hz, value(c)))
        .fold(
            (f64::NAN, f64::INFINITY),
            |m, p| if p.1 < m.1 { p } else { m },
        )
}

#[test]
fn the_steady_gait_is_macdonalds_table_2_and_section_3a() {
    // Table 1's walker; Table 2's inverted-pendulum row: 3.9, 0, 1.6, 0, 1.0 % of body weight;
    // §3a: step width 92 mm, CoM sway 11.4 mm.
    let gait = steady_gait(&LateralPedestrian::MACDONALD_2009, 0.9, G).unwrap();
    let percent: Vec<f64> = gait.force_harmonics.iter().map(|h| 100.0 * h).collect();
    for (got, published) in percent.iter().zip([3.9, 0.0, 1.6, 0.0, 1.0]) {
        assert!((got - published).abs() < 0.05, "{percent:?}");
    }
    // Table 1 states both b_min = 15.7 mm and d = 92 mm, which §3's relation
    // b_min = (d/2)(1 − tanh(Ω_p/4f_p)) ties together only to their rounding: b_min = 15.7 mm
    // gives d = 92.6 mm and a sway of 11.5 mm; d = 92 mm gives b_min = 15.6 mm and 11.45 mm.
    assert!((gait.step_width_m - 0.092).abs() < 0.7e-3, "{gait:?}");
    assert!((gait.sway_m - 0.0114).abs() < 0.15e-3, "{gait:?}");
    let narrower = LateralPedestrian::MACDONALD_2009
        .with_step_width(0.092, 0.9, G)
        .unwrap();
    assert!((narrower.margin_m - 0.0157).abs() < 0.1e-3, "{narrower:?}");
    let gait = steady_gait(&narrower, 0.9, G).unwrap();
    assert!((gait.sway_m - 0.0114).abs() < 0.1e-3, "{gait:?}");
    assert!((gait.step_width_m - 0.092).abs() < 1e-12);
}

#[test]
fn the_equivalent_coefficients_are_macdonalds_figure_9() {
    // §5b, Fig. 9 (relative law, Table 1): c_p < 0 for deck frequencies 0.7–1.7 Hz, "in the
    // worst case k is just over 200 N s/m, at a frequency of 1.2 Hz"; ΔM < 0 for 0.3–1.2 Hz with
    // a minimum of 61 % of the body mass (−43 kg).
    let walker = LateralPedestrian::MACDONALD_2009;
    let c = curve(&walker, 0.9);
    let damping = |c: &EquivalentCoefficients| c.damping_n_s_per_m;
    let mass = |c: &EquivalentCoefficients| c.added_mass_kg;
    let negative_damping = crossings(&c, damping);
    // The curve's crossings up to 2.5 Hz (it wiggles again around the third harmonic).
    let below: Vec<f64> = negative_damping
        .iter()
        .copied()
        .filter(|&f| f < 2.5)
        .collect();
    assert_eq!(below.len(), 2, "{negative_damping:?}");
    assert!(
        (below[0] - 0.7).abs() < 0.05 && (below[1] - 1.7).abs() < 0.05,
        "{below:?}"
    );
    let (f, k) = minimum(&c, damping);
    assert!(
        (f - 1.2).abs() < 0.03 && (-215.0..-200.0).contains(&k),
        "{f} Hz: {k}"
    );
    let negative_mass = crossings(&c, mass);
    assert!((negative_mass[0] - 0.3).abs() < 0.05, "{negative_mass:?}");
    assert!((negative_mass[1] - 1.2).abs() < 0.05, "{negative_mass:?}");
    let (_, m) = minimum(&c, mass);
    assert!((m - -43.0).abs() < 0.5, "{m}");
    assert!((m / walker.mass_kg - -0.61).abs() < 0.01);
    // "Using [a lateral walking frequency of 0.7 Hz] gives a maximum value of k of 280 N s/m at
    // a bridge frequency of 0.9 Hz."
    let (f, k) = minimum(&curve(&walker, 0.7), damping);
    assert!(
        (f - 0.9).abs() < 0.05 && (k - -280.0).abs() < 5.0,
        "{f} Hz: {k}"
    );
    // §5c, Fig. 9 dashed (absolute law): "the minimum damping per pedestrian is similar to
    // before, but it occurs at a lower frequency, while the added mass is positive for all
    // frequencies above 0.5 Hz".
    let absolute = LateralPedestrian {
        placement: FootPlacement::Absolute,
        ..walker
    };
    let a = curve(&absolute, 0.9);
    let (f_abs, k_abs) = minimum(&a, damping);
    let (f_rel, k_rel) = minimum(&c, damping);
    assert!(f_abs < f_rel - 0.3, "{f_abs} Hz against {f_rel} Hz");
    assert!(
        (k_abs - k_rel).abs() < 0.05 * k_rel.abs(),
        "{k_abs} against {k_rel}"
    );
    assert!(
        a.iter()
            .filter(|c| c.frequency_hz > 0.52)
            .all(|c| c.added_mass_kg > 0.0)
    );
    // "The value of k is also proportional to the pedestrian mass."
    let heavier = LateralPedestrian {
        mass_kg: 140.0,
        ..walker
    };
    let twice = steady_state_coefficients(&heavier, 0.9, 1.2, G).unwrap();
    let once = steady_state_coefficients(&walker, 0.9, 1.2, G).unwrap();
    assert!((twice.damping_n_s_per_m / once.damping_n_s_per_m - 2.0).abs() < 1e-12);
}

#[test]
fn macdonalds_averages_converge_on_the_closed_form_and_ignore_amplitude_and_margin() {
    let walker = LateralPedestrian::MACDONALD_2009;
    for f in [0.45, 0.9, 1.11, 1.2, 1.8, 2.7] {
        let exact = steady_state_coefficients(&walker, 0.9, f, G).unwrap();
        let error = |cycles| {
            let averaging = Averaging {
                cycles,
                ..Averaging::default()
            };
            let c = equivalent_coefficients(&walker, 0.9, f, G, &averaging).unwrap();
            (
                (c.damping_n_s_per_m - exact.damping_n_s_per_m).abs(),
                (c.added_mass_kg - exact.added_mass_kg).abs(),
            )
        };
        // Macdonald's 200 cycles to within 2.5 N s/m and 0.5 kg; ten times as many to a fifth
        // of that (the error falls as 1/cycles, unevenly where the deck beats with the gait).
        let (short, long) = (error(200), error(2000));
        assert!(short.0 < 2.5 && short.1 < 0.5, "{f} Hz: {short:?}");
        assert!(long.0 < 0.5 && long.1 < 0.1, "{f} Hz: {long:?}");
        // Amplitude and margin (§5b: "independent of bridge amplitude", b_min "has no effect on
        // the self-excited forces"): the closed form has neither; the averages of a walker with
        // twice the margin on a deck 25 times the amplitude stay as close to it.
        let other = LateralPedestrian {
            margin_m: 0.03,
            ..walker
        };
        let averaging = Averaging {
            amplitude_m: 0.05,
            ..Averaging::default()
        };
        let c = equivalent_coefficients(&other, 0.9, f, G, &averaging).unwrap();
        assert!(
            (c.damping_n_s_per_m - exact.damping_n_s_per_m).abs() < 2.5,
            "{f} Hz: {c:?}"
        );
        assert!(
            (c.added_mass_kg - exact.added_mass_kg).abs() < 0.5,
            "{f} Hz: {c:?}"
        );
    }
}

#[test]
fn the_closed_form_steps_are_an_integration_of_the_equations() {
    // Eqs 2.2–2.3 with the foot-placement law 4.4 integrated by Dormand–Prince, event by event,
    // on x = X sin ω(t − τ); the components of H in phase with the deck (Eqs 5.1, 5.2) as two
    // quadrature states. Against one lag of the closed-form averaging over the same window.
    for placement in [FootPlacement::Relative, FootPlacement::Absolute] {
        let walker = LateralPedestrian {
            placement,
            ..LateralPedestrian::MACDONALD_2009
        };
        let (f_lat, f_b, x_amp, tau) = (0.9, 1.11, 0.002, 0.0);
        let averaging = Averaging {
            amplitude_m: x_amp,
            warm_up_cycles: 3,
            cycles: 20,
            lags: 1,
        };
        let ours = equivalent_coefficients(&walker, f_lat, f_b, G, &averaging).unwrap();
        let omega = walker.omega_rad_s(G);
        let w = 2.0 * PI * f_b;
        let (from, to) = (3.0 / f_b, 23.0 / f_b);
        let gait = steady_gait(&walker, f_lat, G).unwrap();
        // State: y, v, ∫H cos θ, ∫H sin θ (inside the window), t; `u` the foot's place.
        let rhs = |u: f64, inside: bool| {
            move |s: &DVector<f64>| {
                let t = s[4];
                let theta = w * (t - tau);
                let deck_accel = -x_amp * w * w * theta.sin();
                let h = walker.mass_kg * omega * omega * (u - s[0]);
                let on = if inside { 1.0 } else { 0.0 };
                DVector::from_vec(vec![
                    s[1],
                    omega * omega * (s[0] - u) - deck_accel,
                    on * h * theta.cos(),
                    on * h * theta.sin(),
                    1.0,
                ])
            }
        };
        let mut state = DVector::from_vec(vec![0.0, gait.footfall_speed_m_per_s, 0.0, 0.0, 0.0]);
        let (step, mut foot, mut h) = (0.5 / f_lat, Foot::Right, 1e-3);
        let mut t0 = 0.0;
        while t0 < to {
            let deck_velocity = x_amp * w * (w * (t0 - tau)).cos();
            let u = walker.foot_position_m(foot, state[0], state[1], deck_velocity, omega);
            let t1 = t0 + step;
            // Integrate to the window's edges as events of their own.
            let mut edges = vec![t0];
            edges.extend([from, to].into_iter().filter(|&e| e > t0 && e < t1));
            edges.push(t1);
            for pair in edges.windows(2) {
                let inside = pair[0] >= from - 1e-12 && pair[1] <= to + 1e-12;
                let f = rhs(u, inside);
                dopri5::dopri5(&f, &mut state, pair[0], pair[1], 1e-12, 1e-15, &mut h);
            }
            foot = foot.other();
            t0 = t1;
        }
        let window = to - from;
        let h_v = 2.0 / window * state[2];
        let h_a = -2.0 / window * state[3];
        let damping = -h_v / (x_amp * w);
        let added_mass = -h_a / (x_amp * w * w);
        assert!(
            (damping - ours.damping_n_s_per_m).abs() < 1e-5 * ours.damping_n_s_per_m.abs(),
            "{placement:?}: {damping} against {}",
            ours.damping_n_s_per_m
        );
        assert!(
            (added_mass - ours.added_mass_kg).abs() < 1e-5 * ours.added_mass_kg.abs(),
            "{placement:?}: {added_mass} against {}",
            ours.added_mass_kg
        );
    }
}

#[test]
fn bad_walkers_are_refused_with_their_key() {
    let bad = LateralPedestrian {
        pendulum_length_m: -1.0,
        ..LateralPedestrian::MACDONALD_2009
    };
    let e = steady_gait(&bad, 0.9, G).unwrap_err().to_string();
    assert!(e.contains("pendulum_length_m") && e.contains("-1"), "{e}");
    let e = steady_state_coefficients(&LateralPedestrian::MACDONALD_2009, 0.9, f64::NAN, G)
        .unwrap_err()
        .to_string();
    assert!(e.contains("frequency_hz"), "{e}");
    let e = LateralPedestrian::preset("SA").unwrap_err().to_string();
    assert!(e.contains("macdonald2009"), "{e}");
    let huge = Averaging {
        cycles: 1_000_000_000,
        ..Averaging::default()
    };
    let e = equivalent_coefficients(&LateralPedestrian::MACDONALD_2009, 0.9, 1.0, G, &huge)
        .unwrap_err()
        .to_string();
    assert!(e.contains("cycles"), "{e}");
}
