//! Cost of a crowd against the walkers on the deck: Poisson streams of the default population,
//! both directions, on the 50 m deck of `docs/examples/crowd/deck-50m.toml` (4 modes, to
//! 32 Hz) at the densities that put about N walkers on it, arriving for `ARRIVALS_S` (default
//! 100 s), by the structured integrator and, up to `EXACT_UP_TO` walkers (default 80), the
//! exact engine; best of RUNS, cold, response acceleration only. Prints, per case, the mean
//! and largest walkers on the deck, the simulated time, the wall time and the wall time per
//! simulated second, and for the exact engine's cases the structured run's largest difference
//! from it, relative to the peak. `crowd_scaling [RUNS] [N,N,…]`.
use crowd::{Arrivals, Stream};
use pbi_core::{Channel, Integrator, OutputOptions, Solver, SolverOptions};
use rand::SeedableRng;
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let runs: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(3);
    let counts: Vec<usize> = args
        .get(2)
        .map(|s| s.split(',').map(|n| n.parse().unwrap()).collect())
        .unwrap_or_else(|| vec![20, 40, 80, 160, 300]);
    let env = |name: &str, default: f64| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let exact_up_to = env("EXACT_UP_TO", 80.0) as usize;
    let arrivals_s = env("ARRIVALS_S", 100.0);
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/examples/crowd/deck-50m.toml");
    let bridge = pbi_study::scenario::load_bridge(&deck).unwrap();
    let width_m = 2.5;
    let area_m2 = bridge.line.deck_length_m() * width_m;
    println!(
        "engine,target_on_deck,mean_on_deck,most_on_deck,simulated_s,wall_s,wall_s_per_simulated_s,\
         difference_from_exact"
    );
    for &n in &counts {
        let stream = Stream {
            arrivals: Arrivals::Density {
                persons_per_m2: n as f64 / area_m2,
                deck_width_m: width_m,
            },
            duration_s: arrivals_s,
            ..Stream::flow(1.0)
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(n as u64);
        let walkers = stream.realise(&bridge, &mut rng).unwrap();
        let mut engines = vec![("structured", Integrator::Structured)];
        if n <= exact_up_to {
            engines.push(("exact", Integrator::Exact));
        }
        let mut reference: Option<Vec<f64>> = None;
        let mut results = Vec::new();
        for (name, integrator) in engines.into_iter().rev() {
            let options = SolverOptions {
                output: OutputOptions {
                    channels: Some(vec![Channel::ResponseAccel]),
                    free_vibration_s: 5.0,
                    response_position_m: Some(25.0),
                    ..OutputOptions::default()
                },
                modes: Some(4),
                integrator,
                ..SolverOptions::default()
            };
            let mut best = f64::INFINITY;
            let mut response = None;
            for _ in 0..runs {
                let start = std::time::Instant::now();
                let r = Solver::new(&bridge, options.clone())
                    .unwrap()
                    .run(&walkers)
                    .unwrap();
                best = best.min(start.elapsed().as_secs_f64());
                response = Some(r);
            }
            let r = response.unwrap();
            let on_deck: Vec<usize> = (0..r.samples)
                .map(|i| {
                    r.contact_tracks
                        .iter()
                        .filter(|t| t.at(i).is_some())
                        .count()
                })
                .collect();
            let busy: Vec<usize> = on_deck.iter().copied().filter(|&c| c > 0).collect();
            let mean = busy.iter().sum::<usize>() as f64 / busy.len().max(1) as f64;
            let most = on_deck.iter().copied().max().unwrap_or(0);
            let simulated = r.samples as f64 / r.sample_rate_hz;
            let difference = match &reference {
                Some(e) => {
                    let peak = e.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let d = e
                        .iter()
                        .zip(&r.data[0])
                        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                    format!("{:.1e}", d / peak)
                }
                None => String::new(),
            };
            if name == "exact" {
                reference = Some(r.data[0].clone());
            }
            results.push(format!(
                "{name},{n},{mean:.1},{most},{simulated:.1},{best:.3},{:.5},{difference}",
                best / simulated
            ));
        }
        for line in results.iter().rev() {
            println!("{line}");
        }
    }
}
