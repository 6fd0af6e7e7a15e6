//! The structured integrator (`Integrator::Structured`: the Taylor series of the matrix
//! exponential through the system's structure) against the matrix exponential of each
//! configuration (`Integrator::ExactDense`, which forms A) and the eigen engine: the same
//! events, transfers and outputs, two independent ways of propagating between them.

use crate::support::*;

use biodyn::{Gait, HeelStrikeRule, Pedestrian};
use fe_beam::{Attachment, AttachmentKind, Bridge, BridgeSpec, Mesh};
use pbi_core::{
    Channel, Direction, Impulse, Integrator, OutputOptions, Placement, Response, Solver,
    SolverOptions, Walker,
};

fn paper_beam() -> Bridge {
    let mut spec = BridgeSpec::paper_beam();
    spec.beam.mesh = Mesh::ElementsPerSpan(21);
    spec.build().unwrap()
}

/// A crowd of `count` walkers of three bodies, paces 1.6–2.2 Hz, steps 0.6–0.8 m, every
/// third walking backward, entering at irregular times (Weyl sequences: no randomness).
fn crowd(bridge: &Bridge, count: usize, mean_headway_s: f64) -> Vec<Walker> {
    let weyl = |i: usize, a: f64| ((i as f64 + 1.0) * a).fract();
    let mut entry = 0.0;
    (0..count)
        .map(|i| {
            entry += mean_headway_s * (0.2 + 1.6 * weyl(i, 0.618_033_988_749_894_9));
            let gait = Gait {
                pace_frequency_hz: 1.6 + 0.6 * weyl(i, 0.754_877_666_246_692_7),
                step_length_m: 0.6 + 0.2 * weyl(i, 0.569_840_290_998_053_3),
            };
            let body = [Pedestrian::SA, Pedestrian::SB, Pedestrian::SC][i % 3];
            let direction = match i % 3 {
                2 => Direction::Backward,
                _ => Direction::Forward,
            };
            Walker::crossing_in(
                direction,
                bridge,
                body,
                gait,
                &Placement::StepLength,
                entry,
                HeelStrikeRule::Set,
            )
            .unwrap()
        })
        .collect()
}

fn run(
    bridge: &Bridge,
    walkers: &[Walker],
    impulses: &[Impulse],
    options: &SolverOptions,
    integrator: Integrator,
) -> Response {
    let options = SolverOptions {
        integrator,
        ..options.clone()
    };
    Solver::new(bridge, options)
        .unwrap()
        .run_with_impulses(walkers, impulses)
        .unwrap()
}

/// The largest difference between the two runs over every channel, relative to each
/// channel's peak, after checking that they hold the same samples (a walker's channels NaN
/// off the deck in both).
fn largest_difference(a: &Response, b: &Response) -> (f64, Channel) {
    assert_eq!(a.channels, b.channels);
    assert_eq!(a.contact_tracks, b.contact_tracks);
    let mut worst = (0.0, a.channels[0]);
    for (c, (x, y)) in a.data.iter().zip(&b.data).enumerate() {
        for (i, (p, q)) in x.iter().zip(y).enumerate() {
            assert_eq!(p.is_nan(), q.is_nan(), "{:?} at sample {i}", a.channels[c]);
        }
        let on: Vec<usize> = (0..x.len()).filter(|&i| !x[i].is_nan()).collect();
        let pick = |v: &[f64]| on.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let (x, y) = (pick(x), pick(y));
        let top = peak(&y);
        if top > 0.0 {
            let e = max_abs_diff(&x, &y) / top;
            if e > worst.0 {
                worst = (e, a.channels[c]);
            }
        }
    }
    worst
}

fn every_channel(walkers: usize, points: usize) -> Vec<Channel> {
    let mut c = vec![
        Channel::ResponseAccel,
        Channel::ResponseVelocity,
        Channel::ResponseDisplacement,
    ];
    for i in 0..points {
        c.extend([
            Channel::PointAccel(i),
            Channel::PointVelocity(i),
            Channel::PointDisplacement(i),
        ]);
    }
    for w in 0..walkers {
        c.extend([Channel::ContactForce(w), Channel::BodyAccel(w)]);
    }
    c
}

/// A crowd of 30 on the paper's beam (21 elements, 20 modes to 435 Hz, as stiff as decks
/// come): every channel of the deck at three points and of every walker within 3e-12 of its
/// peak from the matrix exponential's run (measured 3.5e-13), and the states around every
/// event within 1e-10 (3.6e-12).
#[test]
fn a_crowd_is_the_matrix_exponential() {
    let b = paper_beam();
    let walkers = crowd(&b, 30, 0.7);
    let options = SolverOptions {
        output: OutputOptions {
            channels: Some(every_channel(walkers.len(), 2)),
            response_positions_m: vec![3.1, 7.9],
            free_vibration_s: 2.0,
            ..OutputOptions::default()
        },
        record_events: true,
        ..SolverOptions::default()
    };
    let structured = run(&b, &walkers, &[], &options, Integrator::Structured);
    let dense = run(&b, &walkers, &[], &options, Integrator::ExactDense);
    let (error, channel) = largest_difference(&structured, &dense);
    assert!(error < 3e-12, "{channel:?}: {error:e} of its peak");
    assert_eq!(structured.events.len(), dense.events.len());
    for (s, d) in structured.events.iter().zip(&dense.events) {
        assert_eq!(
            (s.time_s, &s.contacts_before, &s.contacts_after),
            (d.time_s, &d.contacts_before, &d.contacts_after)
        );
        let scale = peak(&d.after).max(1e-300);
        assert!(max_abs_diff(&s.after, &d.after) < 1e-10 * scale);
        assert!(max_abs_diff(&s.before, &d.before) < 1e-10 * scale);
    }
    // Several walkers were on the deck at once, most of the time.
    let most = (0..structured.samples)
        .map(|i| {
            structured
                .contact_tracks
                .iter()
                .filter(|t| t.at(i).is_some())
                .count()
        })
        .max()
        .unwrap();
    assert!(most >= 6, "{most} walkers on the deck at most");
}

/// Everything the transfer and the rate hold besides the plain crowd: the walkers' weight
/// (the constant term), continuous body motion, the heel-strike rule that adds, impulses on
/// the deck, a deck whose modal damping is full (a damper fixed to it), and identical walkers
/// whose footfalls coincide (a group at 2 Hz with 1 s headways).
#[test]
fn weight_impulses_full_damping_and_coincident_footfalls() {
    let b = coarse_bridge();
    let damped = b
        .with_attachments(&[Attachment {
            kind: AttachmentKind::Damper,
            position_m: 5.856,
            mass_kg: 400.0,
            frequency_hz: 2.05,
            damping_ratio: 0.07,
        }])
        .unwrap();
    let mut walkers = crowd(&b, 8, 0.8);
    for w in walkers.iter_mut().step_by(2) {
        w.rule = HeelStrikeRule::Add;
    }
    let one = walker(&b, Pedestrian::SA, 2.0);
    walkers.extend((0..4).map(|i| one.delayed(2.0 + i as f64)));
    let impulses = [
        Impulse {
            time_s: 1.234,
            position_m: 4.0,
            impulse_n_s: 30.0,
        },
        Impulse {
            time_s: 5.5,
            position_m: 9.5,
            impulse_n_s: -12.0,
        },
    ];
    for (bridge, name) in [
        (&b, "proportional damping"),
        (&damped, "a damper on the deck"),
    ] {
        for (weight, continuous) in [(false, false), (true, false), (true, true)] {
            let options = SolverOptions {
                output: OutputOptions {
                    channels: Some(every_channel(walkers.len(), 0)),
                    include_weight: weight,
                    free_vibration_s: 1.0,
                    ..OutputOptions::default()
                },
                continuous_body_motion: continuous,
                ..SolverOptions::default()
            };
            let structured = run(
                bridge,
                &walkers,
                &impulses,
                &options,
                Integrator::Structured,
            );
            let dense = run(
                bridge,
                &walkers,
                &impulses,
                &options,
                Integrator::ExactDense,
            );
            let exact = run(bridge, &walkers, &impulses, &options, Integrator::Exact);
            let (error, channel) = largest_difference(&structured, &dense);
            let (eigen, _) = largest_difference(&exact, &dense);
            assert!(
                error < 3e-12,
                "{name}, weight {weight}, continuous {continuous}: {channel:?} {error:e} \
                 (the eigen engine: {eigen:e})"
            );
        }
    }
}

/// The 50 m deck of docs/examples/crowd/deck-50m.toml: simply supported, 2000 kg/m, first
/// mode 2.0 Hz, 0.5 % damping, nodes every 0.5 m.
fn deck_50m() -> Bridge {
    let mut spec = BridgeSpec::paper_beam();
    spec.beam = fe_beam::BeamSpec::simply_supported(50.0, 2.0e10, 2000.0, Mesh::NodeSpacingM(0.5));
    spec.damping = fe_beam::Damping::Modal {
        ratios: vec![0.005],
    };
    spec.tuning.first_frequency_hz = Some(2.0);
    spec.measured = Default::default();
    spec.build().unwrap()
}

/// The default (`auto`) picks the engine by its estimate of their costs: the exact engine for
/// one walker, and for a group on the paper's beam (20 modes to 435 Hz, the stiffest deck:
/// the series needs many terms); the structured integrator for a crowd at HiVoSS's TC3
/// density on the 50 m deck (4 modes). Measured on this project's machine (`engine_choice`
/// example, BENCHMARKS.md session 20): a group of 10 on the beam 0.02–0.04 s exact against
/// 0.17–0.20 s structured; a TC3 stream on the 50 m deck 3.1–4.2 s against 0.13–0.16 s. The test
/// holds the estimates to that order, with margins of 3× or more.
#[test]
fn auto_takes_the_cheaper_engine() {
    let options = |modes| SolverOptions {
        output: OutputOptions {
            channels: Some(vec![Channel::ResponseAccel]),
            ..OutputOptions::default()
        },
        modes,
        ..SolverOptions::default()
    };
    assert_eq!(options(None).integrator, Integrator::Auto);
    let ran = |bridge: &Bridge, walkers: &[Walker], options: SolverOptions| {
        let mut solver = Solver::new(bridge, options).unwrap();
        let r = solver.run(walkers).unwrap();
        let (exact, structured) = solver.estimated_costs_s(walkers, r.samples);
        (r.stats.series_steps > 0, exact / structured)
    };
    let b = paper_beam();
    let one = walker(&b, Pedestrian::SA, 1.9);
    assert_eq!(
        ran(&b, std::slice::from_ref(&one), options(None)),
        (false, 0.0)
    );
    let group: Vec<Walker> = (0..10).map(|i| one.delayed(i as f64)).collect();
    let (structured, ratio) = ran(&b, &group, options(None));
    assert!(!structured && ratio < 1.0 / 3.0, "exact/structured {ratio}");
    // TC3, 0.5 persons/m² on a 2.5 m wide deck: about 62 on the deck, 1.1 s apart.
    let deck = deck_50m();
    let crowd = crowd(&deck, 120, 0.5);
    let (structured, ratio) = ran(&deck, &crowd, options(Some(4)));
    assert!(structured && ratio > 3.0, "exact/structured {ratio}");
}

/// Where the series' steps are set by other rates than the deck's: a low sample rate (100 Hz,
/// several steps between samples), and a heavy, stiff walker (1000 kg at 1000 Hz, beyond the
/// bound's first guess: steps halved). Both within 3e-12 of the matrix exponential (measured
/// 2.5e-13 and 5.3e-12 by the review of session 20 before the bound counted a walker's own
/// coupling).
#[test]
fn low_sample_rates_and_fast_walkers() {
    let b = coarse_bridge();
    let mut walkers = crowd(&b, 6, 0.8);
    let channels = every_channel(walkers.len(), 0);
    let options = |fs: f64| SolverOptions {
        output: OutputOptions {
            channels: Some(channels.clone()),
            sample_rate_hz: fs,
            free_vibration_s: 1.0,
            ..OutputOptions::default()
        },
        ..SolverOptions::default()
    };
    for fs in [100.0, 5000.0] {
        let structured = run(&b, &walkers, &[], &options(fs), Integrator::Structured);
        let dense = run(&b, &walkers, &[], &options(fs), Integrator::ExactDense);
        let (error, channel) = largest_difference(&structured, &dense);
        assert!(error < 3e-12, "{fs} Hz: {channel:?} {error:e}");
    }
    let omega = 2.0 * std::f64::consts::PI * 1000.0;
    walkers[2].pedestrian = Pedestrian::new(1000.0, 2000.0, 1000.0 * omega * omega, 0.1);
    let structured = run(&b, &walkers, &[], &options(1000.0), Integrator::Structured);
    let dense = run(&b, &walkers, &[], &options(1000.0), Integrator::ExactDense);
    let (error, channel) = largest_difference(&structured, &dense);
    assert!(error < 3e-11, "a 1000 Hz walker: {channel:?} {error:e}");
}

/// A walker channel naming no walker of the run is an error keyed by the channel, by either
/// engine (the structured integrator indexed past its
/// tables, the exact engine past a walker's force); and a walker so damped that the series
/// would need more steps than the budget is refused by the structured integrator by its key,
/// while `auto` takes the exact engine for it.
#[test]
fn channels_and_step_budgets_are_checked() {
    let b = coarse_bridge();
    let walkers = crowd(&b, 3, 0.8);
    for integrator in [Integrator::Structured, Integrator::Exact] {
        for channel in [Channel::BodyAccel(3), Channel::ContactForce(7)] {
            let options = SolverOptions {
                output: OutputOptions {
                    channels: Some(vec![Channel::ResponseAccel, channel]),
                    ..OutputOptions::default()
                },
                integrator: integrator.clone(),
                ..SolverOptions::default()
            };
            let error = Solver::new(&b, options).unwrap().run(&walkers).unwrap_err();
            let text = error.to_string();
            assert!(text.contains("output.channels[1]"), "{text}");
        }
    }
    let mut damped = walkers.clone();
    damped[1].pedestrian = Pedestrian::new(70.0, 1e13, 20_000.0, 0.1);
    let options = |integrator| SolverOptions {
        output: OutputOptions {
            channels: Some(vec![Channel::ResponseAccel]),
            ..OutputOptions::default()
        },
        integrator,
        ..SolverOptions::default()
    };
    let refused = Solver::new(&b, options(Integrator::Structured))
        .unwrap()
        .run(&damped)
        .unwrap_err()
        .to_string();
    assert!(refused.contains("solver.integrator"), "{refused}");
    let mut solver = Solver::new(&b, options(Integrator::Auto)).unwrap();
    let r = solver.run(&damped).unwrap();
    assert_eq!(r.stats.series_steps, 0, "{:?}", r.stats);
}
