//! The paper scenario's flight with PC as a bare loop of the core's parts,
//! to set beside `scenario/paper/pc`: the difference is what the runner's
//! bookkeeping costs. In a binary of its own: beside the runner's loop in
//! `scenario.rs` it moved that loop's code and made it measure slower.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::{Actuator, Controller, Measurement, Mixer, Plant, Trajectory};
use quadsmc_sim::runner::Remembered;
use quadsmc_sim::{AnyController, ControllerKind, Scenario};

/// The closed loop with PC and nothing else: reference, control step,
/// ideal actuator, one RK4 step, Δ(t) remembered across steps as the
/// runner does. No trace, metric signals, divergence check, fault or wind
/// model, which the runner adds; the flight is the runner's, bit for bit.
/// Returns the final x so the loop is not optimised away.
fn bare_loop(scenario: &Scenario) -> f64 {
    let Ok(AnyController::Pc(mut pc)) = scenario.controller_for(ControllerKind::Pc) else {
        return f64::NAN;
    };
    let plant = Plant::new(scenario.plant());
    let actuator = Actuator::Ideal(Mixer::new(scenario.plant()));
    let dt = 1.0 / scenario.control_rate;
    let steps = (scenario.duration * scenario.control_rate).round() as usize;
    let disturbance = Remembered::new(&scenario.disturbance);
    let mut state = scenario.initial;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let reference = scenario.trajectory.reference(t);
        let out = pc.step(&Measurement::from_state(&state), &reference, dt);
        let act = actuator.apply(&out.inputs);
        state = step_plant(&plant, &disturbance, &act, t, &state, dt, scenario.substeps);
    }
    state.pos.x
}

fn bench(c: &mut Criterion) {
    let Ok(paper) = Scenario::load("paper") else {
        return;
    };
    let mut group = c.benchmark_group("bare_loop/paper");
    group.sample_size(20);
    group.bench_function("pc", |b| b.iter(|| black_box(bare_loop(black_box(&paper)))));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
