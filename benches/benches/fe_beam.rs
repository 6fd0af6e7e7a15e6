//! FE assembly, condensation and modal analysis for 20, 200 and 2000 condensed DOFs.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fe_beam::{BeamSpec, CondensedBeam, FullModel, Mesh, Modes};
use std::hint::black_box;

fn build(c: &mut Criterion) {
    let mut g = c.benchmark_group("fe_beam");
    g.sample_size(10);
    for dofs in [20usize, 200, 2000] {
        let spec = BeamSpec::simply_supported(14.64, 1.7e7, 196.7, Mesh::ElementsPerSpan(dofs + 1));
        let beam = spec.build().unwrap();
        g.bench_with_input(BenchmarkId::new("assemble", dofs), &dofs, |b, _| {
            b.iter(|| black_box(FullModel::assemble(black_box(&beam))))
        });
        let full = FullModel::assemble(&beam);
        g.bench_with_input(BenchmarkId::new("condense", dofs), &dofs, |b, _| {
            b.iter(|| black_box(full.condense().unwrap()))
        });
        let condensed = CondensedBeam::new(&beam).unwrap();
        g.bench_with_input(BenchmarkId::new("modes", dofs), &dofs, |b, _| {
            b.iter(|| black_box(Modes::of(black_box(&condensed)).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, build);
criterion_main!(benches);
