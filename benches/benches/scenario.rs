//! One whole paper scenario (20 s, 1 kHz control, RK4 physics, metrics
//! online, no trace kept) per controller, and with PC its trace kept in
//! memory or streamed as CSV (to `io::sink`), at one rate and with the position
//! loop at 100 Hz and the attitude loop at 500 Hz; `hover-gust` (20 s)
//! on the paper's plant and on the rigid-body plant of the same vehicle;
//! and `x500-helix` (20 s, rigid body with motor lag, allocation, 100/500
//! Hz) per controller; and one hour of the paper scenario with PC.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use quadsmc_core::frame::Frame;
use quadsmc_sim::scenario::PlantModel;
use quadsmc_sim::sink::CsvSink;
use quadsmc_sim::{simulate, simulate_into, simulate_traced, ControllerKind, Scenario};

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
    let mut two_rate = paper.clone();
    two_rate.position_every = 10;
    two_rate.attitude_every = 2;
    let mut group = c.benchmark_group("scenario/paper-100-500hz");
    group.sample_size(20);
    for kind in ControllerKind::ALL {
        group.bench_function(kind.name(), |b| {
            b.iter(|| black_box(simulate(black_box(&two_rate), kind)))
        });
    }
    group.finish();
    if let Ok(hover) = Scenario::load("hover-gust") {
        let mut rigid = hover.clone();
        rigid.plant = PlantModel::RigidBody;
        rigid.vehicle.frame = Frame::Plus;
        rigid.vehicle.motors = None;
        let mut group = c.benchmark_group("scenario/hover-gust");
        group.sample_size(20);
        for (name, s) in [("pc/paper-plant", &hover), ("pc/rigid-body", &rigid)] {
            group.bench_function(name, |b| {
                b.iter(|| black_box(simulate(black_box(s), ControllerKind::Pc)))
            });
        }
        group.finish();
    }
    if let Ok(x500) = Scenario::load("x500-helix") {
        let mut group = c.benchmark_group("scenario/x500-helix");
        group.sample_size(20);
        for kind in ControllerKind::ALL {
            group.bench_function(kind.name(), |b| {
                b.iter(|| black_box(simulate(black_box(&x500), kind)))
            });
        }
        group.finish();
    }
    let mut group = c.benchmark_group("scenario/paper-trace");
    group.sample_size(20);
    group.bench_function("pc/memory", |b| {
        b.iter(|| black_box(simulate_traced(black_box(&paper), ControllerKind::Pc)))
    });
    group.bench_function("pc/csv", |b| {
        b.iter(|| {
            let mut sink = CsvSink::new(std::io::sink());
            black_box(simulate_into(
                black_box(&paper),
                ControllerKind::Pc,
                &mut sink,
            ))
        })
    });
    group.finish();
    // An hour of the paper scenario, no trace kept: its cost per step
    // against the 20 s run's (`scenario/paper/pc`) shows that a run's cost
    // grows with its length in time only.
    let mut hour = paper.clone();
    if hour.set_duration(3600.0).is_ok() {
        let mut group = c.benchmark_group("scenario/paper-3600s");
        group.sample_size(10);
        group.measurement_time(std::time::Duration::from_secs(35));
        group.bench_function("pc", |b| {
            b.iter(|| black_box(simulate(black_box(&hour), ControllerKind::Pc)))
        });
        group.finish();
    }
}

criterion_group!(benches, scenario);
criterion_main!(benches);
