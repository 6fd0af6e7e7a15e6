//! Identical walkers against scattered ones, cold, with the solver's counters (for profilers
//! and interleaved timing): `identical [RUNS]`. Cases: the group of 100 identical SA walkers
//! 1 s apart on every node (the issue's `g100.toml`); the same at 2 Hz, where every walker on
//! the deck steps at one instant; the benchmark stream of 100 (about 11 on
//! the deck, bodies scattered); the same stream with every body SA's. `CASE=i` runs case i
//! alone; `REFERENCE=1` adds each one's error against the dense exponential; `INTEGRATOR=exact`,
//! `structured` or `auto` (the default) sets the engine.
use pbi_benches::{default_walker, paper_beam, stream_walkers};
use pbi_core::OutputOptions;
use pbi_core::{Channel, Solver, SolverOptions, Walker};

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let bridge = paper_beam(21);
    let group = crowd::group(&default_walker(&bridge), 100, 1.0).unwrap();
    let lockstep = crowd::group(&default_walker(&bridge).at_pace(2.0).unwrap(), 100, 1.0).unwrap();
    let stream = stream_walkers(&bridge, 100, 1);
    let mut alike = stream.clone();
    for w in &mut alike {
        w.pedestrian = biodyn::Pedestrian::SA;
    }
    let integrator = match std::env::var("INTEGRATOR").as_deref() {
        Ok("exact") => pbi_core::Integrator::Exact,
        Ok("structured") => pbi_core::Integrator::Structured,
        Ok("auto") | Err(_) => pbi_core::Integrator::Auto,
        Ok(other) => panic!("INTEGRATOR={other}: exact, structured or auto"),
    };
    let options = SolverOptions {
        output: OutputOptions {
            channels: Some(vec![Channel::ResponseAccel]),
            ..OutputOptions::default()
        },
        integrator,
        ..SolverOptions::default()
    };
    let cases: [(&str, &[Walker]); 4] = [
        ("group of 100 identical", &group),
        (
            "group of 100 identical at 2 Hz (coincident footfalls)",
            &lockstep,
        ),
        ("stream of 100, scattered", &stream),
        ("stream of 100, identical", &alike),
    ];
    let only: Option<usize> = std::env::var("CASE").ok().and_then(|c| c.parse().ok());
    for (i, (name, walkers)) in cases.into_iter().enumerate() {
        if only.is_some_and(|o| o != i) {
            continue;
        }
        let mut best = f64::INFINITY;
        let mut stats = None;
        let mut check = 0.0;
        for _ in 0..runs {
            let start = std::time::Instant::now();
            let mut solver = Solver::new(&bridge, options.clone()).unwrap();
            let r = solver.run(walkers).unwrap();
            best = best.min(start.elapsed().as_secs_f64());
            check = r.data[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            stats = Some(r.stats);
        }
        let s = stats.unwrap();
        let reference = std::env::var_os("REFERENCE").map(|_| {
            let dense = SolverOptions {
                integrator: pbi_core::Integrator::ExactDense,
                ..options.clone()
            };
            let r = Solver::new(&bridge, dense).unwrap().run(walkers).unwrap();
            let ours = Solver::new(&bridge, options.clone())
                .unwrap()
                .run(walkers)
                .unwrap();
            let peak = r.data[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let error = r.data[0]
                .iter()
                .zip(&ours.data[0])
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            if std::env::var_os("PROFILE").is_some() {
                let fs = r.sample_rate_hz;
                for (k, (a, b)) in r.data[0]
                    .chunks(fs as usize * 5)
                    .zip(ours.data[0].chunks(fs as usize * 5))
                    .enumerate()
                {
                    let e = a
                        .iter()
                        .zip(b)
                        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                    eprintln!("t {:>4} s: {:.1e}", k * 5, e / peak);
                }
            }
            error / peak
        });
        println!(
            "{name}: {:.3} s, peak {check:.12}, {} configurations, {} updated, {} secular, {} dense, {} events, error against dense {reference:?}",
            best,
            s.configurations,
            s.updated_decompositions,
            s.secular_decompositions,
            s.dense_fallbacks,
            s.events
        );
    }
}
