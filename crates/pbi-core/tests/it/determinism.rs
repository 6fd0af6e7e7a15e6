//! Determinism as a property: a run's response is the same to the bit whatever the solver's
//! cache holds from earlier runs and whatever the number of threads it builds on. A carried
//! decomposition depends on the configuration it was carried from, so before lineages keyed
//! the cache (session 15) a crowd's configurations found in the cache from another run, built
//! along another chain, changed the response in its 13th digit: a sweep gave other bytes on 1
//! and 2 threads, where each rayon worker's solver had run other walks before.

use biodyn::{Gait, HeelStrikeRule, Pedestrian};
use fe_beam::BridgeSpec;
use pbi_core::{Channel, Integrator, OutputOptions, Placement, Solver, SolverOptions, Walker};

fn group(pace_hz: f64, count: usize, headway_s: f64) -> Vec<Walker> {
    let bridge = BridgeSpec::paper_beam().build().unwrap();
    (0..count)
        .map(|k| {
            Walker::crossing(
                &bridge,
                Pedestrian::SB,
                Gait {
                    pace_frequency_hz: pace_hz,
                    step_length_m: 0.7,
                },
                &Placement::Nodes,
                k as f64 * headway_s,
                HeelStrikeRule::Set,
            )
            .unwrap()
        })
        .collect()
}

/// A solver of the exact engine, whose carried decompositions and cache these tests are about.
fn solver() -> Solver {
    solver_of(Integrator::Exact)
}

fn solver_of(integrator: Integrator) -> Solver {
    let options = SolverOptions {
        output: OutputOptions {
            channels: Some(vec![Channel::ResponseAccel]),
            free_vibration_s: 1.0,
            ..OutputOptions::default()
        },
        integrator,
        ..SolverOptions::default()
    };
    Solver::new(&BridgeSpec::paper_beam().build().unwrap(), options).unwrap()
}

fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// The first sample where two records differ in any bit, if one does.
fn first_difference(a: &[f64], b: &[f64]) -> Option<(usize, f64, f64)> {
    assert_eq!(a.len(), b.len());
    (0..a.len())
        .find(|&i| a[i].to_bits() != b[i].to_bits())
        .map(|i| (i, a[i], b[i]))
}

/// `target` run on a fresh solver against the same run on 1 or 2 threads after other runs
/// (`histories`): the same to the bit.
fn the_same_whatever_ran_before(target: &[Walker], histories: Vec<(usize, Vec<Vec<Walker>>)>) {
    let fresh = on_threads(1, || solver().run(target).unwrap());
    assert!(
        fresh.stats.updated_decompositions > 0,
        "chains are carried over: {:?}",
        fresh.stats
    );
    for (threads, before) in histories {
        let again = on_threads(threads, || {
            let mut s = solver();
            for walkers in &before {
                s.run(walkers).unwrap();
            }
            s.run(target).unwrap()
        });
        assert_eq!(
            first_difference(&again.data[0], &fresh.data[0]),
            None,
            "{threads} threads after {} other runs",
            before.len()
        );
    }
}

#[test]
fn a_crowd_run_is_the_same_whatever_ran_before_and_on_any_number_of_threads() {
    // Identical walkers on the same nodes: the groups at other paces or headways meet the
    // same contact sets (the same cache keys) in other orders.
    let target = group(2.0, 12, 0.37);
    the_same_whatever_ran_before(
        &target,
        vec![
            (1, vec![group(1.9, 12, 0.37)]),
            (2, vec![]),
            (2, vec![group(2.1, 12, 0.37), group(2.0, 8, 0.53)]),
            (1, vec![target.clone()]),
        ],
    );
}

/// Walkers stepping at one instant (2 Hz, 1 s apart: every footfall coincides with the
/// others'), carried over one walker at a time through the configurations between.
#[test]
fn coincident_footfalls_are_the_same_whatever_ran_before_and_on_any_number_of_threads() {
    let target = group(2.0, 4, 1.0);
    the_same_whatever_ran_before(
        &target,
        vec![
            (2, vec![]),
            (1, vec![group(2.0, 4, 0.5)]),
            (2, vec![group(2.0, 3, 1.0), target.clone()]),
        ],
    );
}

#[test]
fn a_cache_too_small_for_a_run_changes_nothing() {
    let target = group(2.0, 10, 0.37);
    let whole = solver().run(&target).unwrap();
    for budget in [0, 1 << 16, 1 << 20] {
        let mut s = solver();
        s.set_cache_budget_bytes(budget);
        s.run(&group(1.9, 10, 0.37)).unwrap();
        let r = s.run(&target).unwrap();
        assert_eq!(
            first_difference(&r.data[0], &whole.data[0]),
            None,
            "budget {budget}"
        );
    }
}

/// The structured integrator keeps no cache and runs on one thread, but a solver of either
/// engine can run the other's runs before: a crowd by the structured integrator is the same to
/// the bit on 1 and 2 threads, fresh or after runs of its own and of the exact engine.
#[test]
fn a_structured_crowd_is_the_same_whatever_ran_before_and_on_any_number_of_threads() {
    let target = group(2.0, 16, 0.37);
    let fresh = on_threads(1, || {
        solver_of(Integrator::Structured).run(&target).unwrap()
    });
    assert!(fresh.stats.series_steps > 0, "{:?}", fresh.stats);
    for threads in [1, 2] {
        let again = on_threads(threads, || {
            let mut s = solver_of(Integrator::Structured);
            s.run(&group(1.9, 12, 0.5)).unwrap();
            s.run(&target).unwrap()
        });
        assert_eq!(first_difference(&again.data[0], &fresh.data[0]), None);
        let mut auto = solver_of(Integrator::Auto);
        on_threads(threads, || auto.run(&group(2.1, 12, 0.37)).unwrap());
        let mut structured = solver_of(Integrator::Structured);
        let after = on_threads(threads, || {
            structured.run(&group(2.1, 12, 0.37)).unwrap();
            structured.run(&target).unwrap()
        });
        assert_eq!(first_difference(&after.data[0], &fresh.data[0]), None);
    }
}
