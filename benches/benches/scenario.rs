//! One whole paper scenario (20 s, 1 kHz control, RK4 physics, trace at the
//! default decimation) per controller.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use quadsmc_sim::{simulate, summarize, ControllerKind, Scenario};

fn scenario(c: &mut Criterion) {
    let Ok(paper) = Scenario::load("paper") else {
        return;
    };
    let mut group = c.benchmark_group("scenario/paper");
    group.sample_size(20);
    for kind in ControllerKind::ALL {
        group.bench_function(kind.name(), |b| {
            b.iter(|| black_box(simulate(black_box(&paper), kind)))
        });
    }
    group.finish();
    let run = simulate(&paper, ControllerKind::Pc);
    c.bench_function("summarize/paper/pc", |b| {
        b.iter(|| black_box(summarize(black_box(&run), &paper.metrics)))
    });
}

criterion_group!(benches, scenario);
criterion_main!(benches);
