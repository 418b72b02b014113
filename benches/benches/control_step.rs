//! One control step of each controller, f32 and f64, on inputs recorded
//! from the paper scenario (built outside the timed region), cycled
//! through in order; PC, SE3 and PX4 again on the same states measured
//! with the quaternion too (`control_step/quaternion/…`).

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use quadsmc_benches::{cycle, paper_inputs, with_quaternion, StepInput};
use quadsmc_core::{
    Asmc, Bsmc, CascadeOptions, Controller, Mode, Params, ProposedController, Px4, Px4Gains, Real,
    Sbc, Se3, Se3Gains,
};

/// Times steps in a loop of our own (`iter_custom`): each step's output is
/// kept (`black_box(&out)`), and neither criterion's per-iteration closure
/// call nor a by-value copy of the output is counted.
fn bench_controller<T: Real, C: Controller<T>, E>(
    c: &mut Criterion,
    name: &str,
    controller: Result<C, E>,
    inputs: &[StepInput<T>],
) {
    let Ok(mut controller) = controller else {
        return;
    };
    let dt: T = nalgebra::convert(1e-3);
    let mut next = cycle(inputs);
    c.bench_function(name, |b| {
        b.iter_custom(|steps| {
            let start = Instant::now();
            for _ in 0..steps {
                let Some(x) = next() else {
                    break;
                };
                let out = controller.step(
                    black_box(&x.measurement),
                    black_box(&x.reference),
                    black_box(dt),
                );
                black_box(&out);
            }
            start.elapsed()
        })
    });
}

/// PC and the field's two controllers (SE3, PX4) on `inputs`, named
/// `{group}/{pc,se3,px4}/{suffix}`.
fn pc_and_the_fields<T: Real>(
    c: &mut Criterion,
    group: &str,
    suffix: &str,
    p: &Params<T>,
    inputs: &[StepInput<T>],
) {
    bench_controller(
        c,
        &format!("{group}/pc/{suffix}"),
        ProposedController::paper(p, Mode::Robust),
        inputs,
    );
    bench_controller(
        c,
        &format!("{group}/se3/{suffix}"),
        Se3::new(p, Se3Gains::rotorpy(), CascadeOptions::for_params(p)),
        inputs,
    );
    bench_controller(
        c,
        &format!("{group}/px4/{suffix}"),
        Px4::new(p, Px4Gains::default(), CascadeOptions::for_params(p)),
        inputs,
    );
}

fn in_precision<T: Real>(c: &mut Criterion, suffix: &str) {
    let inputs = paper_inputs::<T>(1024);
    let p = Params::<T>::paper();
    pc_and_the_fields(c, "control_step", suffix, &p, &inputs);
    bench_controller(
        c,
        &format!("control_step/sbc/{suffix}"),
        Sbc::paper(&p),
        &inputs,
    );
    bench_controller(
        c,
        &format!("control_step/bsmc/{suffix}"),
        Bsmc::paper(&p),
        &inputs,
    );
    bench_controller(
        c,
        &format!("control_step/asmc/{suffix}"),
        Asmc::paper(&p),
        &inputs,
    );
    // The same states measured with the quaternion too, as firmware has
    // them: the geometric and PX4 controllers then skip the conversion.
    let measured = with_quaternion(&inputs);
    pc_and_the_fields(c, "control_step/quaternion", suffix, &p, &measured);
}

fn control_step(c: &mut Criterion) {
    in_precision::<f64>(c, "f64");
    in_precision::<f32>(c, "f32");
}

criterion_group!(benches, control_step);
criterion_main!(benches);
