//! One whole paper scenario (20 s, 1 kHz control, RK4 physics, trace at the
//! default decimation) per controller, and the same flight as a bare loop
//! of the core's parts, which shows what the runner's bookkeeping costs.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use quadsmc_core::integrator::step_plant;
use quadsmc_core::{Actuator, Controller, Mixer, Plant, Trajectory};
use quadsmc_sim::{simulate, summarize, AnyController, ControllerKind, Scenario};

/// The paper scenario's closed loop with PC and nothing else: reference,
/// control step, ideal actuator, one RK4 step. No trace, metric signals,
/// divergence check, fault or wind model, which the runner adds. Returns the
/// final state's x so the loop cannot be optimised away.
fn bare_loop(scenario: &Scenario) -> f64 {
    let AnyController::Pc(mut pc) = AnyController::build(ControllerKind::Pc, scenario) else {
        return f64::NAN;
    };
    let plant = Plant::new(scenario.plant());
    let actuator = Actuator::Ideal(Mixer::new(scenario.plant()));
    let dt = 1.0 / scenario.control_rate;
    let steps = (scenario.duration * scenario.control_rate).round() as usize;
    let mut state = scenario.initial;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let reference = scenario.trajectory.reference(t);
        let out = pc.update(t, &state, &reference, dt);
        let act = actuator.apply(&out.inputs);
        state = step_plant(
            &plant,
            &scenario.disturbance,
            &act,
            t,
            &state,
            dt,
            scenario.substeps,
        );
    }
    state.pos.x
}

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
    group.bench_function("bare_loop_pc", |b| {
        b.iter(|| black_box(bare_loop(black_box(&paper))))
    });
    group.finish();
    let run = simulate(&paper, ControllerKind::Pc);
    c.bench_function("summarize/paper/pc", |b| {
        b.iter(|| black_box(summarize(black_box(&run), &paper.metrics)))
    });
}

criterion_group!(benches, scenario);
criterion_main!(benches);
