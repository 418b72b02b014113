//! PC's Table 4 metrics do not depend on the last bits of its arithmetic
//! (issue 15): moving the initial roll by rounding-sized amounts, or
//! flying in f32 instead of f64, moves RMS error, attitude overshoot and
//! control effort by a bounded, small amount on `paper`, `paper-noisy` and
//! `paper-motor-fault`.
//!
//! Before the fix (docs/reproduction.md, "What made PC's transient depend
//! on rounding") the same perturbations moved PC's paper overshoot between
//! 0.013 and 0.058 rad and its motor-fault RMS between 1.05 and 6.31 m.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)]

use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::{
    Actuator, Controller, Helix, Measurement, Mixer, Mode, Params, Plant, ProposedController, Real,
    State, Trajectory,
};
use quadsmc_sim::summary::{Metrics, Sample};
use quadsmc_sim::{simulate, ControllerKind, Scenario, Status, Summary};

/// The perturbations of the initial roll (rad) the issue names.
const PERTURBATIONS: [f64; 5] = [1e-12, -1e-12, 1e-9, -1e-9, 1e-6];

/// Largest relative change of a metric under [`PERTURBATIONS`]: 0.1 %.
const TOLERANCE: f64 = 1e-3;

/// (RMS error after the transient, attitude overshoot, control effort).
fn table4(s: &Summary) -> [f64; 3] {
    [
        s.rms_position_error_m.unwrap(),
        s.attitude_overshoot_rad,
        s.control_effort,
    ]
}

/// PC's metrics on `name` with the initial roll moved by `d_roll`.
fn pc_metrics(name: &str, d_roll: f64) -> [f64; 3] {
    let mut s = Scenario::load(name).unwrap();
    s.initial.att.x += d_roll;
    let run = simulate(&s, ControllerKind::Pc).unwrap();
    assert_eq!(run.status, Status::Completed, "{name}, roll {d_roll:e}");
    table4(&run.summary)
}

/// The largest relative difference of two metric triples.
fn worst_relative(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()))
        .fold(0.0, f64::max)
}

fn assert_insensitive(name: &str) {
    let nominal = pc_metrics(name, 0.0);
    for d in PERTURBATIONS {
        let moved = pc_metrics(name, d);
        let change = worst_relative(nominal, moved);
        println!("{name}: roll + {d:e}: largest relative change {change:.2e}");
        assert!(
            change < TOLERANCE,
            "{name}: roll + {d:e} rad moved (RMS, overshoot, effort) from {nominal:?} to {moved:?}, {:.3} %",
            100.0 * change
        );
    }
}

/// Measured: largest change 1.0·10⁻⁷ (at 10⁻⁶ rad), 1.0·10⁻¹⁰ at 10⁻⁹.
#[test]
fn pc_on_the_paper_scenario_does_not_depend_on_rounding() {
    assert_insensitive("paper");
}

/// Sensor noise (seeded, so the same in every run) and one period of
/// delay. Measured: largest change 1.5·10⁻⁸ (at 10⁻⁶ rad).
#[test]
fn pc_on_the_noisy_scenario_does_not_depend_on_rounding() {
    assert_insensitive("paper-noisy");
}

/// The hardest case: after the fault at 10 s PC tracks again by 14 s and
/// departs at 15.8 s (docs/robustness.md). Measured: largest change
/// 5.7·10⁻⁵ at 10⁻⁶ rad, 5.3·10⁻⁸ at 10⁻⁹: the change scales with the
/// perturbation, as in a loop that does not amplify rounding.
#[test]
fn pc_on_the_motor_fault_scenario_does_not_depend_on_rounding() {
    assert_insensitive("paper-motor-fault");
}

/// `scenario` (the paper's helix, vehicle and sinusoids, ideal actuator,
/// its initial state and faults, one RK4 step per control step) flown in
/// f64 with PC computing in precision `T`, as firmware in f32 flies a
/// vehicle: the measurement and the reference (the paper's helix, in `T`)
/// are rounded to `T` on the way in, the inputs widened on the way out.
fn fly_with_pc_in<T: Real>(scenario: &Scenario) -> Summary {
    let narrow = |x: f64| -> T { nalgebra::convert(x) };
    let wide = |x: T| -> f64 { nalgebra::convert_unchecked(x) };
    let params = scenario.plant();
    let plant = Plant::new(params);
    let mixer = Mixer::new(params);
    let actuator = Actuator::Ideal(mixer);
    let trajectory_t = Helix::<T>::paper();
    let mut pc = ProposedController::paper(&Params::<T>::paper(), Mode::Robust).unwrap();
    let mut state = scenario.initial;
    let dt = 1.0 / scenario.control_rate;
    let steps = (scenario.duration / dt).round() as usize;
    let mut metrics = Metrics::new(&scenario.metrics, params.weight(), scenario.control_rate);
    for k in 0..=steps {
        let t = k as f64 * dt;
        let reference = scenario.trajectory.reference(t);
        let measured = Measurement::from_state(&State {
            pos: state.pos.map(narrow),
            att: state.att.map(narrow),
            vel: state.vel.map(narrow),
            rate: state.rate.map(narrow),
        });
        let out = pc.step(&measured, &trajectory_t.reference(narrow(t)), narrow(dt));
        let inputs = out.inputs.map(wide);
        metrics.sample(&Sample {
            t,
            pos_error: (state.pos - reference.pos).norm(),
            att_error: std::array::from_fn(|i| state.att[i] - wide(out.attitude_ref[i])),
            inputs: inputs.into(),
            tilt: 0.0,
            rotor_limited: false,
            safe_output: out.limits.invalid_input,
        });
        if k == steps {
            break;
        }
        let act = scenario.faults.apply(t, &mixer, &actuator.apply(&inputs));
        state = step_plant(&plant, &scenario.disturbance, &act, t, &state, dt, 1);
        assert!(state.is_finite(), "diverged at step {k}");
    }
    metrics.finish(Status::Completed, Some(steps as f64 * dt), &[])
}

/// f32 against f64, the same loop. f32 rounds every operation of the
/// controller to 6·10⁻⁸ relative where f64 rounds to 10⁻¹⁶, and reads a
/// measurement rounded by as much: a perturbation at every step the size of
/// the 10⁻⁷ to 10⁻⁶ cases above, so the same 0.1 % holds for f32 if the
/// loop does not amplify rounding. The loop in f64 gives the simulator's
/// own numbers, checked first, so the f32 run flies the scenario the
/// simulator does. Measured: largest change 4.9·10⁻⁶ on the paper run
/// (20 s) and 2.6·10⁻⁵ on the motor fault up to its departure.
fn assert_f32_agrees_with_f64(name: &str, duration: f64) {
    let mut scenario = Scenario::load(name).unwrap();
    scenario.duration = duration;
    let run = simulate(&scenario, ControllerKind::Pc).unwrap();
    let sim = table4(&run.summary);
    let wide = table4(&fly_with_pc_in::<f64>(&scenario));
    assert!(
        worst_relative(sim, wide) < 1e-9,
        "{name}: the f64 loop {wide:?} is not the simulator's {sim:?}"
    );
    let narrow = table4(&fly_with_pc_in::<f32>(&scenario));
    let change = worst_relative(wide, narrow);
    println!("{name} {duration}: f32 against f64: {change:.2e} ({wide:?} / {narrow:?})");
    assert!(
        change < TOLERANCE,
        "{name}: f64 {wide:?}, f32 {narrow:?}, {:.3} %",
        100.0 * change
    );
}

#[test]
fn pc_in_f32_flies_the_paper_scenario_as_in_f64() {
    assert_f32_agrees_with_f64("paper", 20.0);
}

/// The motor-fault run up to PC's departure at 15.8 s. The departure (a
/// growing 5–11 Hz oscillation of u2 and u3 after 12 s that bursts to
/// 4 500 N at 16.05 s) is a loss of stability of the faulted loop, not of
/// the adaptation: with every rate γ, β, η set to 10⁻⁹ PC departs too, at
/// 17–18 s. Through it the
/// f32-f64 difference of 2.6·10⁻⁵ grows to 0.5 % of the metrics at 16 s
/// and 13 % at 20 s (f64 itself is steady through it, see
/// `pc_on_the_motor_fault_scenario_does_not_depend_on_rounding`).
const MOTOR_FAULT_DEPARTURE_S: f64 = 15.5;

#[test]
fn pc_in_f32_flies_the_motor_fault_scenario_as_in_f64_until_it_departs() {
    assert_f32_agrees_with_f64("paper-motor-fault", MOTOR_FAULT_DEPARTURE_S);
}
