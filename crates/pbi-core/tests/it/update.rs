//! A decomposition carried over a footfall (`Modal::updated`, a rank-two change) against a new
//! decomposition of the same configuration by the general eigen-solver: along chains of
//! footfalls of several walkers, and in the cases built to be hard — a walker stepping onto a
//! support (decoupled), onto the node of a mode, several walkers at one position, identical
//! walkers (repeated eigenvalues). Where the update is accepted it must agree to 1e-9; it may
//! refuse (the solver then decomposes afresh), and the tests count how often.

use biodyn::Pedestrian;
use fe_beam::{BridgeSpec, Mesh};
use nalgebra::DVector;
use pbi_core::exact::{Dense, Modal};
use pbi_core::{CoupledSystem, Solver, SolverOptions, Walker};

use crate::support::{max_abs_diff, peak, spectrum, walker};

fn bridge() -> fe_beam::Bridge {
    let mut spec = BridgeSpec::paper_beam();
    spec.beam.mesh = Mesh::ElementsPerSpan(21);
    spec.build().unwrap()
}

/// The largest relative difference of an updated decomposition of `system` from the fresh
/// one's spectrum (where the general solver succeeds) and from the matrix exponential's
/// `e^{Aτ}x` for a fixed state over a sample, a step and several seconds.
fn difference(system: &CoupledSystem, updated: &Modal, fresh: Option<&Modal>) -> f64 {
    let mut worst = 0.0f64;
    if let Some(fresh) = fresh {
        let (sa, sb) = (spectrum(updated), spectrum(fresh));
        assert_eq!(sa.len(), sb.len());
        let scale = sb.iter().fold(0.0f64, |m, l| m.max(l.norm()));
        worst = sa
            .iter()
            .zip(&sb)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).norm() / scale));
    }
    let x = DVector::from_fn(system.size(), |i, _| {
        (((i * 7 + 3) % 11) as f64 - 5.0) / system.state_scale[i]
    });
    for tau in [1.0 / 1024.0, 0.31, 4.0] {
        let mut q = updated.to_modal(&x);
        updated.advance(&mut q, tau);
        let u = updated.from_modal(&q).component_mul(&system.state_scale);
        let mut v = x.clone();
        Dense::new(&system.a, &system.state_scale, tau).advance(&mut v, tau);
        let v = v.component_mul(&system.state_scale);
        worst = worst.max((&u - &v).amax() / v.amax());
    }
    worst
}

/// Walks a chain: each step moves one walker, the decomposition is carried over when the
/// update is accepted (else decomposed afresh); returns (accepted, worst difference).
fn chain(walkers: &[Walker], start: &[(usize, f64)], moves: &[(usize, f64)]) -> (usize, f64) {
    let b = bridge();
    let solver = Solver::new(&b, SolverOptions::default()).unwrap();
    let mut contacts = start.to_vec();
    let mut system = solver.system(walkers, &contacts).unwrap();
    let mut modal = Modal::new(&system.a, &system.state_scale);
    let (mut accepted, mut worst) = (0, 0.0f64);
    for &(p, x) in moves {
        contacts[p].1 = x;
        let next = solver.system(walkers, &contacts).unwrap();
        let change = next
            .change_from(&system, walkers)
            .expect("one contact moved: a rank-two change");
        let fresh = Modal::new(&next.a, &next.state_scale);
        let updated = modal
            .as_ref()
            .and_then(|m| m.updated(&next.a, &change, &next.state_scale));
        modal = match updated {
            Some(m) => {
                accepted += 1;
                worst = worst.max(difference(&next, &m, fresh.as_ref()));
                Some(m)
            }
            None => fresh,
        };
        system = next;
    }
    (accepted, worst)
}

/// Six walkers of the three subjects, each stepping 0.7 m in turn along the 14.6 m deck, 60
/// footfalls: every update accepted and within 1e-9 of the fresh decomposition.
#[test]
fn a_chain_of_footfalls_matches_fresh_decompositions() {
    let b = bridge();
    let subjects = [Pedestrian::SA, Pedestrian::SB, Pedestrian::SC];
    let walkers: Vec<Walker> = (0..6)
        .map(|i| walker(&b, subjects[i % 3], 1.6 + 0.1 * i as f64))
        .collect();
    let length = b.line.deck_length_m();
    let start: Vec<(usize, f64)> = (0..6).map(|i| (i, 0.35 + 2.3 * i as f64)).collect();
    let mut positions: Vec<f64> = start.iter().map(|s| s.1).collect();
    let mut moves = Vec::new();
    for s in 0..60 {
        let p = s % 6;
        positions[p] = (positions[p] + 0.7) % length;
        moves.push((p, positions[p]));
    }
    let (accepted, worst) = chain(&walkers, &start, &moves);
    assert_eq!(accepted, moves.len(), "worst {worst:e}");
    assert!(worst < 1e-9, "{worst:e}");
}

/// Steps onto a support (ψ = 0: the walker decoupled from every mode), onto midspan (the node
/// of the antisymmetric modes), off again; two walkers brought to one position; three
/// identical walkers (the same subject and position: repeated eigenvalues). Accepted updates
/// agree to 1e-9; the refused ones are decomposed afresh by the solver.
#[test]
fn hard_cases_are_accurate_or_refused() {
    let b = bridge();
    let length = b.line.deck_length_m();
    let walkers: Vec<Walker> = (0..4)
        .map(|i| walker(&b, Pedestrian::SA, 1.8 + 0.05 * i as f64))
        .collect();
    let start = [(0, 3.0), (1, 7.0), (2, 10.0), (3, 13.0)];
    let moves = [
        (0, 0.0),
        (0, 1.0),
        (1, length / 2.0),
        (1, length),
        (1, 7.0),
        (2, 7.0),
        (3, 7.0),
        (0, 7.0),
        (2, 8.0),
        (2, 7.0),
    ];
    let (accepted, worst) = chain(&walkers, &start, &moves);
    // Measured: 6 of the 10 (the general solver itself fails with three or four walkers
    // alike at 7 m, and the chain restarts from the matrix exponential's configurations).
    assert!(accepted >= 5, "{accepted} of {} accepted", moves.len());
    assert!(worst < 1e-9, "{worst:e}");
    // Identical walkers: the same subject and pace.
    let same: Vec<Walker> = (0..3).map(|_| walker(&b, Pedestrian::SB, 1.9)).collect();
    let (accepted, worst) = chain(
        &same,
        &[(0, 5.0), (1, 5.0), (2, 9.0)],
        &[(2, 5.0), (0, 6.0), (0, 5.0), (1, 0.0)],
    );
    assert!(worst < 1e-9, "{worst:e} ({accepted} of 4 accepted)");
}

/// A walker entering (its decoupled states added, then coupled by an update) and one
/// leaving (decoupled by an update, then its states removed), against the matrix exponential
/// and the fresh decomposition of the configuration after.
#[test]
fn walkers_enter_and_leave_by_updates() {
    let b = bridge();
    let solver = Solver::new(&b, SolverOptions::default()).unwrap();
    let subjects = [
        Pedestrian::SA,
        Pedestrian::SB,
        Pedestrian::SC,
        Pedestrian::SA,
    ];
    let walkers: Vec<Walker> = (0..4)
        .map(|i| walker(&b, subjects[i], 1.7 + 0.1 * i as f64))
        .collect();
    let three = solver
        .system(&walkers, &[(0, 2.1), (1, 6.3), (3, 11.0)])
        .unwrap();
    let four = solver
        .system(&walkers, &[(0, 2.1), (1, 6.3), (2, 0.7), (3, 11.0)])
        .unwrap();
    let modal = Modal::new(&three.a, &three.state_scale).unwrap();
    // Enter: walker 2 takes the third place.
    let p = 2;
    let ped = &walkers[2].pedestrian;
    let wider = modal
        .with_walker_inserted(
            four.layout().w(p),
            ped.stiffness_n_per_m / ped.mass_kg,
            ped.damping_n_s_per_m / ped.mass_kg,
        )
        .unwrap();
    let decoupled = four.with_decoupled(p, &walkers);
    let change = four.change_of_walker(&decoupled, p, &walkers).unwrap();
    let entered = wider.updated(&four.a, &change, &four.state_scale).unwrap();
    let fresh = Modal::new(&four.a, &four.state_scale).unwrap();
    let worst = difference(&four, &entered, Some(&fresh));
    assert!(worst < 1e-9, "entering: {worst:e}");
    // Leave again: back to the three.
    let change = decoupled.change_of_walker(&four, p, &walkers).unwrap();
    let left = entered
        .updated(&decoupled.a, &change, &four.state_scale)
        .unwrap()
        .without_states(four.layout().w(p), &four.state_scale)
        .unwrap()
        .checked_against(&three.a, &three.state_scale)
        .unwrap();
    let worst = difference(&three, &left, Some(&modal));
    assert!(worst < 1e-9, "leaving: {worst:e}");
    // An over-damped walker (real eigenvalues) is not carried.
    assert!(modal.with_walker_inserted(0, 100.0, 50.0).is_none());
}

/// The walkers' run by the exact engine (response acceleration only) and its largest
/// difference from the matrix exponential's run, relative to that run's peak.
fn against_the_exponential(b: &fe_beam::Bridge, walkers: &[Walker]) -> (pbi_core::Response, f64) {
    use pbi_core::{Channel, Integrator, OutputOptions};
    let run = |integrator| {
        let options = SolverOptions {
            output: OutputOptions {
                channels: Some(vec![Channel::ResponseAccel]),
                free_vibration_s: 1.0,
                ..OutputOptions::default()
            },
            integrator,
            ..SolverOptions::default()
        };
        Solver::new(b, options).unwrap().run(walkers).unwrap()
    };
    let (exact, dense) = (run(Integrator::Exact), run(Integrator::ExactDense));
    let error = max_abs_diff(&exact.data[0], &dense.data[0]) / peak(&dense.data[0]);
    (exact, error)
}

/// Groups of identical walkers, the guidelines' crowds: their eigenvalues cluster (1e-6 to
/// 1e-5 apart), where the closed-form vectors lose digits, and at 2 Hz with 1 s headways
/// every footfall coincides with the other walkers' (several change at one instant). The
/// run carries almost every configuration over (refined vectors, entries and exits among
/// identical walkers, coincident footfalls one walker at a time) and agrees with the matrix
/// exponential's run.
#[test]
fn identical_walkers_are_carried_over() {
    let b = bridge();
    // 16 at 1.9 Hz; 4 at 2 Hz, all stepping together (at most 4 walkers are carried over
    // one at a time at one instant).
    for (pace_hz, count) in [(1.9, 16), (2.0, 4)] {
        let one = walker(&b, Pedestrian::SA, pace_hz);
        let group: Vec<Walker> = (0..count).map(|i| one.delayed(i as f64)).collect();
        let (exact, error) = against_the_exponential(&b, &group);
        let stats = &exact.stats;
        let general = stats.configurations - stats.secular_decompositions;
        let fresh = general - stats.updated_decompositions;
        // The chains restart from a fresh decomposition every 32 event groups (cut at the
        // window's start): general/32 + 1 of them at most; a few updates are refused.
        // Measured: 1.9 Hz 11 of 325 afresh, 2 Hz none of 22 (session 18's code: 50 of 325),
        // and 1.2e-12 and 9.3e-13 of the peak from the matrix exponential's run.
        assert!(
            fresh <= general / 8 + 2,
            "{pace_hz} Hz: {fresh} of {general} decomposed afresh ({stats:?})"
        );
        assert!(error < 1e-10, "{pace_hz} Hz: {error:e} of the peak");
    }
}

/// A stream of identical bodies with scattered gaits (paces 1.6–2.2 Hz, steps 0.6–0.8 m,
/// entries at irregular times): where two bodies step close together, the system is nearly
/// defective. Each decomposition, fresh or carried, is checked pair by pair against its own
/// eigenvalue, and the run agrees with the matrix exponential's. Measured: 5.5e-12 of the
/// peak; 6.6e-10 with session 18's code, 3.0e-9 when the checks measured every pair against
/// the largest eigenvalue (commit 6f9a807), 5.0e-11 when the carried check divided by the
/// size of the whole probe (commit 7012057).
#[test]
fn a_stream_of_identical_bodies_agrees_with_the_exponential() {
    use biodyn::{Gait, HeelStrikeRule};
    use pbi_core::Placement;
    let b = bridge();
    let weyl = |i: usize, a: f64| ((i as f64 + 1.0) * a).fract();
    let mut entry = 0.0;
    let walkers: Vec<Walker> = (0..40)
        .map(|i| {
            entry += 0.3 + 2.0 * weyl(i, 0.618_033_988_749_894_9);
            let gait = Gait {
                pace_frequency_hz: 1.6 + 0.6 * weyl(i, 0.754_877_666_246_692_7),
                step_length_m: 0.6 + 0.2 * weyl(i, 0.569_840_290_998_053_3),
            };
            Walker::crossing(
                &b,
                Pedestrian::SA,
                gait,
                &Placement::StepLength,
                entry,
                HeelStrikeRule::Set,
            )
            .unwrap()
        })
        .collect();
    let (exact, error) = against_the_exponential(&b, &walkers);
    assert!(error < 3e-11, "{error:e} of the peak ({:?})", exact.stats);
    let stats = &exact.stats;
    let general = stats.configurations - stats.secular_decompositions;
    let fresh = general - stats.updated_decompositions - stats.dense_fallbacks;
    // Measured: 22 of 849 afresh (the chains' starts are most of them); 48 at commit 6f9a807.
    assert!(
        fresh <= general / 24,
        "{fresh} of {general} decomposed afresh ({stats:?})"
    );
}
