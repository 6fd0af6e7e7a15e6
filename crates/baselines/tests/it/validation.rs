//! The baselines against closed forms, a published sprung-mass formulation and each other.

use crate::dopri5::dopri5;
use biodyn::{HeelStrikeRule, Pedestrian};
use fe_beam::{BeamSpec, Bridge, BridgeSpec, Damping, Mesh, ModeShapeField, Tuning};
use nalgebra::DVector;
use pbi_baselines::{
    ForceApplication, Harmonic, HarmonicSet, MovingForce, MovingForceOptions, MovingOscillator,
    MovingOscillatorOptions,
};
use pbi_core::{Channel, OutputOptions, Simulate, SolverOptions, Walker};
use std::f64::consts::PI;

use crate::common::{against_dopri5, rider};

const G: f64 = 9.80665;

fn beam(span: f64, ei: f64, m: f64, elements: usize, damping: Damping) -> Bridge {
    BridgeSpec {
        name: "test".into(),
        beam: BeamSpec::simply_supported(span, ei, m, Mesh::ElementsPerSpan(elements)),
        damping,
        tuning: Tuning::default(),
        measured: Default::default(),
        lateral: None,
    }
    .build()
    .unwrap()
}

fn out(channels: Vec<Channel>, tail: f64, weight: bool) -> OutputOptions {
    OutputOptions {
        channels: Some(channels),
        free_vibration_s: tail,
        include_weight: weight,
        ..OutputOptions::default()
    }
}

/// PBI with the same output as the baselines.
fn pbi_options(output: &OutputOptions) -> SolverOptions {
    SolverOptions {
        output: output.clone(),
        ..SolverOptions::default()
    }
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// A constant force P crossing a simply supported beam at speed c (Frýba 1999, §1.3; reference
/// data in Olsson, J. Sound Vib. 145(2), 1991): with Ωⱼ = jπc/L, ωⱼ = (jπ/L)²√(EI/m), αⱼ = Ωⱼ/ωⱼ,
/// w(x, t) = Σⱼ 2P/(mLωⱼ²) · [sin Ωⱼt − αⱼ sin ωⱼt]/(1 − αⱼ²) · sin(jπx/L) while on the beam,
/// then free vibration. MF with all modes (the nodal force on the FE model) follows it at
/// several speed parameters α = c/(2 f₁ L) (α = 1 is the series' resonance, left out); the
/// dynamic amplification peaks near α ≈ 0.6.
#[test]
fn constant_moving_force_matches_the_series_solution() {
    let (l, ei, m) = (20.0, 4.0e8, 1000.0);
    let bridge = beam(l, ei, m, 40, Damping::None);
    let mass = 1000.0; // P = −m g
    let p = -mass * G;
    let f1 = PI / (2.0 * l * l) * (ei / m).sqrt();
    let static_mid = p * l.powi(3) / (48.0 * ei);
    let mut dafs = Vec::new();
    for alpha in [0.1, 0.3, 0.5, 0.6, 0.7, 0.9] {
        let c = alpha * 2.0 * f1 * l;
        let walker = rider(Pedestrian::new(mass, 1.0, 1.0, 0.0), c, 1.0, l);
        let mut mf = MovingForce::new(
            &bridge,
            out(vec![Channel::ResponseDisplacement], 0.5, true),
            MovingForceOptions {
                modes: None,
                harmonics: HarmonicSet(vec![]),
                substeps: 16,
            },
        )
        .unwrap();
        let r = mf.simulate(&[walker]).unwrap();
        let w = &r.data[0];
        let t_exit = l / c;
        let series: Vec<f64> = (0..r.samples)
            .map(|s| {
                let t = r.time_s(s);
                (1..=60)
                    .map(|j| {
                        let jf = j as f64;
                        let wj = (jf * PI / l).powi(2) * (ei / m).sqrt();
                        let om = jf * PI * c / l;
                        let a = om / wj;
                        let amp = 2.0 * p / (m * l * wj * wj) / (1.0 - a * a);
                        let q = if t <= t_exit {
                            amp * ((om * t).sin() - a * (wj * t).sin())
                        } else {
                            let q0 = amp * ((om * t_exit).sin() - a * (wj * t_exit).sin());
                            let v0 =
                                amp * (om * (om * t_exit).cos() - a * wj * (wj * t_exit).cos());
                            let tau = t - t_exit;
                            q0 * (wj * tau).cos() + v0 / wj * (wj * tau).sin()
                        };
                        q * (jf * PI / 2.0).sin()
                    })
                    .sum()
            })
            .collect();
        let err = max_diff(w, &series) / peak(&series);
        assert!(err < 2e-3, "α = {alpha}: error {err:e}");
        dafs.push((alpha, peak(w) / static_mid.abs()));
    }
    let (best, daf) = dafs
        .iter()
        .copied()
        .fold((0.0, 0.0), |b, d| if d.1 > b.1 { d } else { b });
    assert!(
        (0.5..=0.7).contains(&best) && daf > 1.6 && daf < 1.8,
        "{dafs:?}"
    );
}

/// q̈ + 2ζωq̇ + ω²q = A cos(νt) from rest, in closed form.
fn cos_response(a: f64, nu: f64, w: f64, z: f64, t: f64) -> (f64, f64, f64) {
    // Particular: Re[X e^{iνt}], X = A / (ω² − ν² + 2iζων).
    let (dr, di) = (w * w - nu * nu, 2.0 * z * w * nu);
    let den = dr * dr + di * di;
    let (xr, xi) = (a * dr / den, -a * di / den);
    let (c, s) = ((nu * t).cos(), (nu * t).sin());
    let qp = xr * c - xi * s;
    let vp = -nu * (xr * s + xi * c);
    // Homogeneous from q(0) = −xr, q̇(0) = nu·xi.
    let (q0, v0) = (-xr, nu * xi);
    let wd = w * (1.0 - z * z).sqrt();
    let e = (-z * w * t).exp();
    let (sd, cd) = (wd * t).sin_cos();
    let b = (v0 + z * w * q0) / wd;
    let qh = e * (q0 * cd + b * sd);
    let vh = e * (-z * w * (q0 * cd + b * sd) + wd * (-q0 * sd + b * cd));
    let (q, v) = (qp + qh, vp + vh);
    (q, v, a * c - 2.0 * z * w * v - w * w * q)
}

/// A harmonic force at the first frequency crossing the paper's beam, one mode: the modal load
/// ψ₁(ct)·F(t) with ψ₁ = √(2/(mL)) sin(πx/L) and F = +αW sin(2πf₁t) (Eq. 9's sign, up
/// positive) is a sum of two cosines,
/// whose response from rest is closed form; damped (0.28 %) and undamped.
#[test]
fn harmonic_force_at_resonance_matches_the_single_mode_closed_form() {
    for zeta in [0.0, 0.0028] {
        let mut spec = BridgeSpec::paper_beam();
        spec.damping = if zeta == 0.0 {
            Damping::None
        } else {
            Damping::Modal { ratios: vec![zeta] }
        };
        let bridge = spec.build().unwrap();
        let l = 14.64;
        let m = bridge.beam_spec().unwrap().beam.mass_per_length_kg_per_m;
        let w = 2.0 * PI * bridge.modes.frequencies_hz()[0];
        let fp = w / (2.0 * PI);
        let c = 1.33;
        let ped = Pedestrian::SA;
        let mut mf = MovingForce::new(
            &bridge,
            out(vec![Channel::ResponseAccel], 2.0, false),
            MovingForceOptions::default(),
        )
        .unwrap();
        let r = mf.simulate(&[rider(ped, c, fp, l)]).unwrap();
        let amp = 0.4 * ped.mass_kg * G * (2.0 / (m * l)).sqrt();
        let om = PI * c / l;
        let psi_mid = (2.0 / (m * l)).sqrt();
        let t_exit = l / c;
        // sin(wt) sin(Ωt) = ½[cos((w−Ω)t) − cos((w+Ω)t)]
        let on: Vec<usize> = (0..r.samples).filter(|&s| r.time_s(s) < t_exit).collect();
        let exact: Vec<f64> = on
            .iter()
            .map(|&s| {
                let t = r.time_s(s);
                let a1 = cos_response(amp / 2.0, w - om, w, zeta, t).2;
                let a2 = cos_response(-amp / 2.0, w + om, w, zeta, t).2;
                psi_mid * (a1 + a2)
            })
            .collect();
        let got: Vec<f64> = on.iter().map(|&s| r.data[0][s]).collect();
        let err = max_diff(&got, &exact) / peak(&exact);
        assert!(err < 1e-4, "ζ = {zeta}: {err:e}");
    }
}

/// Biggs' sprung mass on a simply supported beam (J. M. Biggs, *Introduction to Structural
/// Dynamics*, McGraw-Hill 1964, §8.5, pp. 322–325): one beam mode q with ψ(x) = √(2/(mL))
/// sin(πx/L), the vehicle's absolute displacement z, contact y_c = ψ(ct) q:
/// q̈ + ω² q = ψ (k(z − y_c) + c(ż − ẏ_c) − M g·0),  M z̈ = −k(z − y_c) − c(ż − ẏ_c) − M g,
/// integrated by Dormand-Prince at 1e-11. MO (one mode) with the weight agrees.
#[test]
fn sprung_mass_matches_the_biggs_formulation() {
    let (l, ei, mb) = (25.0, 2.943e10 * 3.81, 2303.0); // a 25 m railway-girder-like beam
    let bridge = beam(l, ei, mb, 20, Damping::None);
    let (mv, kv, cv) = (5750.0, 1.595e6, 0.0);
    let speed = 100.0 / 3.6;
    let ped = Pedestrian::new(mv, 1e-9 + cv, kv, 0.0);
    let w1 = 2.0 * PI * bridge.modes.frequencies_hz()[0];
    let opts = MovingOscillatorOptions {
        modes: Some(1),
        harmonics: HarmonicSet(vec![]),
        substeps: 32,
        ..Default::default()
    };
    let mut mo = MovingOscillator::new(
        &bridge,
        out(
            vec![Channel::ResponseDisplacement, Channel::BodyAccel(0)],
            0.0,
            true,
        ),
        opts,
    )
    .unwrap();
    let r = mo.simulate(&[rider(ped, speed, 1.0, l)]).unwrap();
    let norm = (2.0 / (mb * l)).sqrt();
    let psi = |t: f64| norm * (PI * speed * t / l).sin();
    let psid = |t: f64| norm * PI * speed / l * (PI * speed * t / l).cos();
    let rhs = |t: f64, x: &DVector<f64>| {
        let (q, qd, z, zd) = (x[0], x[1], x[2], x[3]);
        let yc = psi(t) * q;
        let ycd = psid(t) * q + psi(t) * qd;
        let f = kv * (z - yc) + (1e-9 + cv) * (zd - ycd);
        DVector::from_vec(vec![qd, -w1 * w1 * q + psi(t) * f, zd, (-f - mv * G) / mv])
    };
    // Time is carried as a state so that the autonomous integrator can be reused.
    let mut x = DVector::from_vec(vec![0.0, 0.0, -mv * G / kv, 0.0, 0.0]);
    let aug = |x: &DVector<f64>| {
        let d = rhs(x[4], &x.rows(0, 4).into_owned());
        DVector::from_vec(vec![d[0], d[1], d[2], d[3], 1.0])
    };
    let mut h = 1e-5;
    let (mut t, t_exit) = (0.0, l / speed);
    let mut reference = Vec::new();
    let mut got = Vec::new();
    for s in 0..r.samples {
        let ts = r.time_s(s);
        if ts >= t_exit {
            break;
        }
        dopri5(&aug, &mut x, t, ts, 1e-11, 1e-15, &mut h);
        t = ts;
        // Midspan displacement: ψ(L/2)·q = √(2/(mL))·q.
        reference.push(norm * x[0]);
        got.push(r.data[0][s]);
    }
    let err = max_diff(&got, &reference) / peak(&reference);
    assert!(
        err < 1e-3,
        "midspan deflection error {err:e} of {}",
        peak(&reference)
    );
}

/// MO with a vanishing oscillator mass is MF with the same force (all modes, force on the deck).
#[test]
fn massless_oscillator_is_the_moving_force() {
    let bridge = BridgeSpec::paper_beam().build().unwrap();
    let eps = 1e-7;
    let p = Pedestrian::SB;
    let tiny = Pedestrian::new(
        p.mass_kg * eps,
        p.damping_n_s_per_m * eps,
        p.stiffness_n_per_m * eps,
        0.0,
    );
    // MF's force uses the walker's weight: give MF the real walker, MO the tiny one with the same
    // harmonic force amplitude (α scaled by 1/ε).
    let fp = 1.9;
    let c = 0.7 * fp;
    let mut mf = MovingForce::new(
        &bridge,
        out(vec![Channel::ResponseAccel], 1.0, false),
        MovingForceOptions {
            modes: None,
            ..Default::default()
        },
    )
    .unwrap();
    let a = mf.simulate(&[rider(p, c, fp, 14.64)]).unwrap();
    let harmonics = HarmonicSet(vec![Harmonic {
        order: 1,
        amplitude: 0.4 / eps,
        phase_rad: 0.0,
    }]);
    let mut mo = MovingOscillator::new(
        &bridge,
        out(vec![Channel::ResponseAccel], 1.0, false),
        MovingOscillatorOptions {
            harmonics,
            ..Default::default()
        },
    )
    .unwrap();
    let b = mo.simulate(&[rider(tiny, c, fp, 14.64)]).unwrap();
    let err = max_diff(&a.data[0], &b.data[0]) / peak(&a.data[0]);
    assert!(err < 2e-3, "{err:e}");
}

/// MO with a very stiff spring is a moving mass: (I + mψψᵀ)η̈ = −Dη̇ − Ω²η + ψ(F − m(2ψ̇·η̇ + ψ̈·η)),
/// integrated independently (Dormand-Prince, 3 modes).
#[test]
fn stiff_oscillator_is_a_moving_mass() {
    let mut spec = BridgeSpec::paper_beam();
    spec.damping = Damping::Modal { ratios: vec![0.02] };
    let bridge = spec.build().unwrap();
    let k = 3;
    let (mass, fp, c, l) = (80.0, 1.9, 1.33, 14.64);
    let stiff = Pedestrian::new(mass, 2.0 * 0.1 * (1e9f64 * mass).sqrt(), 1e9, 0.0);
    let opts = MovingOscillatorOptions {
        modes: Some(k),
        substeps: 16,
        ..Default::default()
    };
    let mut mo =
        MovingOscillator::new(&bridge, out(vec![Channel::ResponseAccel], 0.0, false), opts)
            .unwrap();
    let r = mo.simulate(&[rider(stiff, c, fp, l)]).unwrap();
    let field = ModeShapeField::along(&bridge.line, &bridge.modes, k);
    let omega: Vec<f64> = bridge.modes.omega[..k].to_vec();
    let zeta = 0.02;
    let mut mid = vec![0.0; k];
    field.values(bridge.midspan_m(), &mut mid);
    let rhs = |x: &DVector<f64>| {
        let t = x[2 * k];
        let (mut p, mut pd, mut pdd) = (vec![0.0; k], vec![0.0; k], vec![0.0; k]);
        field.values_and_derivatives(c * t, &mut p, &mut pd, &mut pdd);
        let f = 0.4 * mass * G * (2.0 * PI * fp * t).sin();
        let conv: f64 = (0..k)
            .map(|j| 2.0 * c * pd[j] * x[k + j] + c * c * pdd[j] * x[j])
            .sum();
        let mut mm = nalgebra::DMatrix::<f64>::identity(k, k);
        let mut b = DVector::zeros(k);
        for i in 0..k {
            for j in 0..k {
                mm[(i, j)] += mass * p[i] * p[j];
            }
            b[i] = -2.0 * zeta * omega[i] * x[k + i] - omega[i] * omega[i] * x[i]
                + p[i] * (f - mass * conv);
        }
        let acc = mm.lu().solve(&b).unwrap();
        let mut d = DVector::zeros(2 * k + 1);
        for i in 0..k {
            d[i] = x[k + i];
            d[k + i] = acc[i];
        }
        d[2 * k] = 1.0;
        d
    };
    let (got, reference) = against_dopri5(&r, l / c, 2 * k + 1, 1e-4, rhs, |x| {
        let acc = rhs(x);
        (0..k).map(|j| mid[j] * acc[k + j]).sum::<f64>()
    });
    let err = max_diff(&got, &reference) / peak(&reference);
    assert!(err < 1e-2, "{err:e}");
}

/// After the walker has left, each model's record is the bare bridge ringing down: the
/// zero-crossing frequency and the decay of the midspan displacement (mode 1 dominates it) over
/// the last 6 s match mode 1 (2.15 Hz, ζ = 0.28 %) for PBI, MF and MO alike.
#[test]
fn all_models_ring_down_as_the_bare_bridge() {
    let bridge = BridgeSpec::paper_beam().build().unwrap();
    let gait = biodyn::Gait {
        pace_frequency_hz: 1.9,
        step_length_m: 0.7,
    };
    let walker = Walker::crossing(
        &bridge,
        Pedestrian::SA,
        gait,
        &pbi_core::Placement::Nodes,
        0.0,
        HeelStrikeRule::Set,
    )
    .unwrap();
    let options = out(vec![Channel::ResponseDisplacement], 12.0, false);
    let mut models: Vec<Box<dyn Simulate>> = vec![
        Box::new(pbi_core::Solver::new(&bridge, pbi_options(&options)).unwrap()),
        Box::new(
            MovingForce::new(&bridge, options.clone(), MovingForceOptions::default()).unwrap(),
        ),
        Box::new(
            MovingOscillator::new(
                &bridge,
                options.clone(),
                MovingOscillatorOptions {
                    application: ForceApplication::Deck,
                    ..Default::default()
                },
            )
            .unwrap(),
        ),
    ];
    for model in models.iter_mut() {
        let r = model.simulate(std::slice::from_ref(&walker)).unwrap();
        let a = &r.data[0];
        let start = r.samples - 6 * 1024;
        let tail = &a[start..];
        // Zero crossings (upward), interpolated.
        let mut ups = Vec::new();
        for i in 1..tail.len() {
            if tail[i - 1] < 0.0 && tail[i] >= 0.0 {
                ups.push((i - 1) as f64 + tail[i - 1] / (tail[i - 1] - tail[i]));
            }
        }
        let f = (ups.len() - 1) as f64 / ((ups[ups.len() - 1] - ups[0]) / 1024.0);
        let fd = 2.15 * (1.0f64 - 0.0028 * 0.0028).sqrt();
        assert!((f / fd - 1.0).abs() < 2e-3, "{}: {f} Hz", model.model());
        // Decay: least-squares slope of ln(positive peaks) against time is −ζω.
        let peaks: Vec<(f64, f64)> = (1..tail.len() - 1)
            .filter(|&i| tail[i] > tail[i - 1] && tail[i] >= tail[i + 1] && tail[i] > 0.0)
            .map(|i| (i as f64 / 1024.0, tail[i].ln()))
            .collect();
        let n = peaks.len() as f64;
        let (mt, my) = (
            peaks.iter().map(|p| p.0).sum::<f64>() / n,
            peaks.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let slope = peaks.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum::<f64>()
            / peaks.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
        let zeta = -slope / (2.0 * PI * 2.15);
        assert!(
            (zeta / 0.0028 - 1.0).abs() < 0.05,
            "{}: ζ = {zeta}",
            model.model()
        );
    }
}

#[test]
fn bad_options_are_rejected() {
    let bridge = BridgeSpec::paper_beam().build().unwrap();
    assert!(
        HarmonicSet::preset("eurocode")
            .unwrap_err()
            .to_string()
            .contains("paper")
    );
    let bad = MovingForce::new(
        &bridge,
        OutputOptions::default(),
        MovingForceOptions {
            substeps: 0,
            ..Default::default()
        },
    );
    // Keys name the field of the options passed (a scenario puts `mf.` in front).
    let key = |e: pbi_types::ModelError| e.parameter().map(|p| p.key.to_string());
    assert_eq!(key(bad.err().unwrap()).as_deref(), Some("substeps"));
    let bad = MovingOscillator::new(
        &bridge,
        OutputOptions::default(),
        MovingOscillatorOptions {
            beta: 0.1,
            ..Default::default()
        },
    );
    assert_eq!(key(bad.err().unwrap()).as_deref(), Some("beta"));
    let bad = MovingForce::new(
        &bridge,
        OutputOptions {
            response_position_m: Some(-1.0),
            ..OutputOptions::default()
        },
        MovingForceOptions::default(),
    );
    assert!(
        bad.err()
            .unwrap()
            .to_string()
            .contains("response_position_m")
    );
}

/// The output options every model reads are checked by the baselines too (they were run
/// with a negative sample rate as if it were one).
#[test]
fn bad_output_options_are_refused_by_every_model() {
    let bridge = BridgeSpec::paper_beam().build().unwrap();
    let cases = [
        (
            "output.sample_rate_hz",
            OutputOptions {
                sample_rate_hz: -1.0,
                ..OutputOptions::default()
            },
        ),
        (
            "output.sample_rate_hz",
            OutputOptions {
                sample_rate_hz: f64::NAN,
                ..OutputOptions::default()
            },
        ),
        (
            "output.free_vibration_s",
            OutputOptions {
                free_vibration_s: -1.0,
                ..OutputOptions::default()
            },
        ),
        (
            "gravity_m_s2",
            OutputOptions {
                gravity_m_s2: 0.0,
                ..OutputOptions::default()
            },
        ),
    ];
    for (key, options) in cases {
        let errors = [
            pbi_core::Solver::new(&bridge, pbi_options(&options))
                .err()
                .map(|e| e.to_string()),
            MovingForce::new(&bridge, options.clone(), MovingForceOptions::default())
                .err()
                .map(|e| e.to_string()),
            MovingOscillator::new(&bridge, options, MovingOscillatorOptions::default())
                .err()
                .map(|e| e.to_string()),
        ];
        for error in errors {
            let error = error.unwrap_or_default();
            assert!(error.contains(key), "{key}: {error}");
        }
    }
}

/// A record too long to hold (free vibration of 1e12 s, or 1e300 s, whose sample count is no
/// integer at all) is refused by every model with the keys to change, not by an abort.
#[test]
fn records_too_long_to_hold_are_refused() {
    let bridge = BridgeSpec::paper_beam().build().unwrap();
    let walkers = [rider(
        Pedestrian::SA,
        1.33,
        1.9,
        bridge.line.deck_length_m(),
    )];
    for tail in [1e12, 1e300] {
        let options = out(vec![Channel::ResponseAccel], tail, false);
        let models: Vec<Box<dyn Simulate>> = vec![
            Box::new(pbi_core::Solver::new(&bridge, pbi_options(&options)).unwrap()),
            Box::new(
                MovingForce::new(&bridge, options.clone(), MovingForceOptions::default()).unwrap(),
            ),
            Box::new(
                MovingOscillator::new(&bridge, options, MovingOscillatorOptions::default())
                    .unwrap(),
            ),
        ];
        for mut model in models {
            let error = model.simulate(&walkers).unwrap_err().to_string();
            assert!(
                error.contains("output.free_vibration_s") && error.contains("samples"),
                "{}, {tail} s: {error}",
                model.model()
            );
        }
    }
}

/// The default MO step (2 Newmark steps per 1/1024 s sample) against 64 steps per sample on the
/// paper's scenario: the difference (≈ the default's error, Newmark being second order) is
/// below 1e-4 of the peak acceleration, and falls by about 4 per halving of the step.
#[test]
fn moving_oscillator_default_step_is_accurate() {
    let bridge = BridgeSpec::paper_beam().build().unwrap();
    let walker = rider(Pedestrian::SA, 0.697 * 1.9, 1.9, 14.64);
    let run = |substeps| {
        let mut mo = MovingOscillator::new(
            &bridge,
            out(vec![Channel::ResponseAccel], 1.0, false),
            MovingOscillatorOptions {
                substeps,
                ..Default::default()
            },
        )
        .unwrap();
        mo.simulate(std::slice::from_ref(&walker)).unwrap().data[0].clone()
    };
    assert_eq!(MovingOscillatorOptions::default().substeps, 2);
    let (coarse, mid, fine) = (run(2), run(4), run(64));
    let e2 = max_diff(&coarse, &fine) / peak(&fine);
    let e4 = max_diff(&mid, &fine) / peak(&fine);
    assert!(e2 < 1e-4, "default step: {e2:e}");
    assert!(
        e4 < 0.35 * e2 && e4 > 0.15 * e2,
        "second order: {e2:e} → {e4:e}"
    );
}

/// A walker that enters at t = 0 is on the deck in sample 0, in MO as in PBI: its position is
/// the deck's start and its channels are values, not the "off the deck" NaN.
#[test]
fn a_walker_entering_at_zero_is_on_the_deck_in_the_first_sample() {
    let bridge = BridgeSpec::paper_beam().build().unwrap();
    let output = out(
        vec![
            Channel::ResponseAccel,
            Channel::BodyAccel(0),
            Channel::ContactForce(0),
        ],
        1.0,
        true,
    );
    let mut mo =
        MovingOscillator::new(&bridge, output, MovingOscillatorOptions::default()).unwrap();
    let r = mo
        .simulate(&[rider(Pedestrian::SA, 1.33, 1.9, 14.64)])
        .unwrap();
    assert_eq!(r.contact_tracks[0].at(0), Some(0.0));
    let body = r.channel(Channel::BodyAccel(0)).unwrap();
    assert!(body[0].is_finite(), "{}", body[0]);
    // Entering at rest under its weight: the body does not accelerate at first.
    assert!(body[0].abs() < 1e-9, "{}", body[0]);
}

/// One sign convention (ARCHITECTURE.md): on a stiff bridge (f₁ = 40 Hz, far above the pace)
/// every model's deck responds quasi-statically to its load, so PBI (heel-strike kicks), MF and
/// MO (the harmonic load, Eq. 9) must push the deck the same way: their records' first
/// harmonics at the pace are within 90° of one another, and each record correlates positively
/// with PBI's. With MF's load of the other sign the correlation is negative (checked below with
/// the harmonic's phase turned by π, which is that sign).
#[test]
fn every_model_pushes_the_deck_the_same_way() {
    use pbi_baselines::{Harmonic, HarmonicSet};
    // A 14.64 m beam of 1 t/m, EI for f₁ ≈ 40 Hz: f₁ = (π/2L²)√(EI/m).
    let ei = (40.0 * 2.0 * 14.64f64.powi(2) / PI).powi(2) * 1e3;
    let bridge = beam(14.64, ei, 1e3, 20, Damping::Modal { ratios: vec![0.02] });
    assert!(bridge.modes.frequencies_hz()[0] > 30.0);
    let ped = Pedestrian::SA;
    let fp = 1.9;
    let walker = Walker::crossing(
        &bridge,
        ped,
        biodyn::Gait {
            pace_frequency_hz: fp,
            step_length_m: 0.7,
        },
        &pbi_core::Placement::Nodes,
        0.0,
        HeelStrikeRule::Set,
    )
    .unwrap();
    let output = out(vec![Channel::ResponseDisplacement], 0.0, false);
    let pbi = pbi_core::Solver::new(&bridge, pbi_options(&output))
        .unwrap()
        .run(std::slice::from_ref(&walker))
        .unwrap();
    let mf_with = |harmonics: HarmonicSet| {
        MovingForce::new(
            &bridge,
            output.clone(),
            MovingForceOptions {
                harmonics,
                ..Default::default()
            },
        )
        .unwrap()
        .simulate(std::slice::from_ref(&walker))
        .unwrap()
    };
    let mf = mf_with(HarmonicSet::paper());
    let mo = MovingOscillator::new(&bridge, output.clone(), MovingOscillatorOptions::default())
        .unwrap()
        .simulate(std::slice::from_ref(&walker))
        .unwrap();
    let flipped = mf_with(HarmonicSet(vec![Harmonic {
        order: 1,
        amplitude: 0.4,
        phase_rad: PI,
    }]));
    let fs = pbi.sample_rate_hz;
    let on = (2.0 * fs) as usize..(9.0 * fs) as usize;
    let first_harmonic = |x: &[f64]| -> (f64, f64) {
        let (mut s, mut c) = (0.0, 0.0);
        for i in on.clone() {
            let ph = 2.0 * PI * fp * i as f64 / fs;
            s += x[i] * ph.sin();
            c += x[i] * ph.cos();
        }
        (s, c)
    };
    let correlation = |a: &[f64], b: &[f64]| -> f64 {
        let (a, b) = (&a[on.clone()], &b[on.clone()]);
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let (ma, mb) = (mean(a), mean(b));
        let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
        let var = |x: &[f64], m: f64| x.iter().map(|v| (v - m).powi(2)).sum::<f64>();
        cov / (var(a, ma) * var(b, mb)).sqrt()
    };
    let d = |r: &pbi_core::Response| r.data[0].clone();
    let (p, f, o, x) = (d(&pbi), d(&mf), d(&mo), d(&flipped));
    let (hp, hf, ho) = (first_harmonic(&p), first_harmonic(&f), first_harmonic(&o));
    // Within 90°: a positive dot product of the phasors.
    assert!(hp.0 * hf.0 + hp.1 * hf.1 > 0.0, "PBI {hp:?}, MF {hf:?}");
    assert!(hp.0 * ho.0 + hp.1 * ho.1 > 0.0, "PBI {hp:?}, MO {ho:?}");
    let (cf, co, cx) = (
        correlation(&p, &f),
        correlation(&p, &o),
        correlation(&p, &x),
    );
    assert!(
        cf > 0.1 && co > 0.1,
        "correlations with PBI: MF {cf}, MO {co}"
    );
    assert!(cx < -0.1, "the other sign correlates negatively: {cx}");
}
