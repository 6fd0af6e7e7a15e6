//! The default integrator's choice (`auto`) against measured times: for a range of runs, the
//! estimates of `Solver::estimated_costs_s` beside the best of RUNS measured times by the
//! exact engine and by the structured integrator, and which `auto` takes; for setting and
//! checking the estimate's constants (BENCHMARKS.md). `engine_choice [RUNS]`.
use crowd::{Arrivals, Stream};
use pbi_benches::{default_walker, paper_beam};
use pbi_core::{Bridge, Channel, Integrator, OutputOptions, Solver, SolverOptions, Walker};
use rand::SeedableRng;
use std::path::Path;

fn time(bridge: &Bridge, walkers: &[Walker], options: &SolverOptions, runs: usize) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..runs {
        let start = std::time::Instant::now();
        Solver::new(bridge, options.clone())
            .unwrap()
            .run(walkers)
            .unwrap();
        best = best.min(start.elapsed().as_secs_f64());
    }
    best
}

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2);
    let beam = paper_beam(21);
    let deck = pbi_study::scenario::load_bridge(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/examples/crowd/deck-50m.toml"),
    )
    .unwrap();
    let stream = |bridge: &Bridge, width_m: f64, per_m2: f64, seed: u64| {
        let s = Stream {
            arrivals: Arrivals::Density {
                persons_per_m2: per_m2,
                deck_width_m: width_m,
            },
            duration_s: 60.0,
            ..Stream::flow(1.0)
        };
        s.realise(bridge, &mut rand_chacha::ChaCha8Rng::seed_from_u64(seed))
            .unwrap()
    };
    let one = default_walker(&beam);
    let group = |n: usize| (0..n).map(|i| one.delayed(i as f64)).collect::<Vec<_>>();
    let cases: Vec<(&str, &Bridge, Option<usize>, Vec<Walker>)> = vec![
        ("paper beam, 1 walker", &beam, None, vec![one.clone()]),
        ("paper beam, group of 10", &beam, None, group(10)),
        ("paper beam, group of 100", &beam, None, group(100)),
        (
            "paper beam, TC2 stream",
            &beam,
            None,
            stream(&beam, 2.0, 0.2, 1),
        ),
        (
            "paper beam, TC4 stream",
            &beam,
            None,
            stream(&beam, 2.0, 1.0, 2),
        ),
        (
            "paper beam 4 modes, TC2",
            &beam,
            Some(4),
            stream(&beam, 2.0, 0.2, 3),
        ),
        (
            "paper beam 4 modes, TC4",
            &beam,
            Some(4),
            stream(&beam, 2.0, 1.0, 4),
        ),
        (
            "50 m deck, 0.05/m2",
            &deck,
            Some(4),
            stream(&deck, 2.5, 0.05, 5),
        ),
        ("50 m deck, TC2", &deck, Some(4), stream(&deck, 2.5, 0.2, 6)),
        ("50 m deck, TC3", &deck, Some(4), stream(&deck, 2.5, 0.5, 7)),
    ];
    println!(
        "case,walkers,estimate_exact_s,estimate_structured_s,exact_s,structured_s,auto_takes,\
         auto_is_right"
    );
    for (name, bridge, modes, walkers) in cases {
        let options = SolverOptions {
            output: OutputOptions {
                channels: Some(vec![Channel::ResponseAccel]),
                ..OutputOptions::default()
            },
            modes,
            ..SolverOptions::default()
        };
        let mut solver = Solver::new(bridge, options.clone()).unwrap();
        let samples = solver.run(&walkers).unwrap().samples;
        let (e_exact, e_structured) = solver.estimated_costs_s(&walkers, samples);
        let with = |integrator| SolverOptions {
            integrator,
            ..options.clone()
        };
        let exact = time(bridge, &walkers, &with(Integrator::Exact), runs);
        let structured = time(bridge, &walkers, &with(Integrator::Structured), runs);
        let takes_structured = e_structured < e_exact;
        println!(
            "{name},{},{e_exact:.3},{e_structured:.3},{exact:.3},{structured:.3},{},{}",
            walkers.len(),
            if takes_structured {
                "structured"
            } else {
                "exact"
            },
            takes_structured == (structured < exact)
        );
    }
}
