//! Many walkers on the default bridge: a stream of 10 and of 100 PBI walkers (1 person/s, about
//! 11 on the deck at once), and a group of 10 in step and in phase; MF and MO for reference.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pbi_baselines::{MovingForce, MovingForceOptions, MovingOscillator, MovingOscillatorOptions};
use pbi_benches::{paper_beam, stream_walkers};
use pbi_core::OutputOptions;
use pbi_core::{Channel, Simulate, Solver, SolverOptions};
use std::hint::black_box;

fn only_accel() -> SolverOptions {
    SolverOptions {
        output: OutputOptions {
            channels: Some(vec![Channel::ResponseAccel]),
            ..OutputOptions::default()
        },
        ..SolverOptions::default()
    }
}

fn samples(walkers: &[pbi_core::Walker]) -> u64 {
    let mut s = Solver::new(&paper_beam(21), only_accel()).unwrap();
    s.run(walkers).unwrap().samples as u64
}

fn crowd(c: &mut Criterion) {
    let bridge = paper_beam(21);
    for count in [10, 100] {
        let walkers = stream_walkers(&bridge, count, 1);
        let mut g = c.benchmark_group(format!("stream_{count}_walkers"));
        g.sample_size(10);
        g.throughput(Throughput::Elements(samples(&walkers)));
        g.bench_function("pbi_exact_cold", |b| {
            b.iter(|| {
                let mut s = Solver::new(&bridge, only_accel()).unwrap();
                black_box(s.run(black_box(&walkers)).unwrap())
            })
        });
        g.bench_function("pbi_exact_cold_5_modes", |b| {
            b.iter(|| {
                let options = SolverOptions {
                    modes: Some(5),
                    ..only_accel()
                };
                let mut s = Solver::new(&bridge, options).unwrap();
                black_box(s.run(black_box(&walkers)).unwrap())
            })
        });
        g.bench_function("mf_all_modes", |b| {
            let options = MovingForceOptions {
                modes: None,
                ..MovingForceOptions::default()
            };
            let mut m = MovingForce::new(&bridge, only_accel().output, options).unwrap();
            b.iter(|| black_box(m.simulate(black_box(&walkers)).unwrap()))
        });
        g.bench_function("mo", |b| {
            let mut m = MovingOscillator::new(
                &bridge,
                only_accel().output,
                MovingOscillatorOptions::default(),
            )
            .unwrap();
            b.iter(|| black_box(m.simulate(black_box(&walkers)).unwrap()))
        });
        g.finish();
    }
    let one = pbi_benches::default_walker(&bridge);
    let group: Vec<_> = (0..10).map(|_| one.clone()).collect();
    let mut g = c.benchmark_group("group_10_in_phase");
    g.sample_size(10);
    g.throughput(Throughput::Elements(samples(&group)));
    g.bench_function("pbi_exact_cold", |b| {
        b.iter(|| {
            let mut s = Solver::new(&bridge, only_accel()).unwrap();
            black_box(s.run(black_box(&group)).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, crowd);
criterion_main!(benches);
