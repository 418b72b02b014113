//! The proposed controller in closed loop on the paper's scenario and on
//! analytic cases.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

mod common;

use common::{fly, paper_initial_state};
use nalgebra::Vector3;
use quadsmc_core::control::pc::ESTIMATE_NAMES;
use quadsmc_core::{
    Constant, ControlOutput, Controller, Helix, Hover, Lumped, Measurement, Mode, NoDisturbance,
    PaperSinusoids, Params, ProposedController, Real, State, Trajectory,
};

const DT: f64 = 1e-3;
const STEPS: usize = 20_000;

/// Positions every 10 ms of the robust PC on the paper scenario, and the
/// worst position error after 10 s.
fn paper_run<T: Real>() -> (Vec<Vector3<f64>>, f64, ProposedController<T>) {
    let params = Params::<T>::paper();
    let mut pc = ProposedController::paper(&params, Mode::Robust).unwrap();
    let bounds = pc.estimate_bounds();
    let mut positions = Vec::new();
    let mut late_error = 0.0_f64;
    let mut k = 0;
    let to64 = |x: T| nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN);
    fly(
        &params,
        &mut pc,
        &Helix::paper(),
        &PaperSinusoids::paper(),
        paper_initial_state(),
        nalgebra::convert(DT),
        STEPS,
        |s| {
            k += 1;
            assert!(!s.output.limits.invalid_input);
            assert_eq!(s.estimates.as_slice().len(), ESTIMATE_NAMES.len());
            for ((value, (lo, hi)), name) in s
                .estimates
                .as_slice()
                .iter()
                .zip(bounds)
                .zip(ESTIMATE_NAMES)
            {
                assert!(
                    *value >= lo && *value <= hi,
                    "{name} = {value:?} left [{lo:?}, {hi:?}] at t = {:?}",
                    s.t
                );
            }
            if k % 10 == 0 {
                positions.push(s.state.pos.map(to64));
            }
            if to64(s.t) >= 10.0 {
                late_error = late_error.max(to64(s.pos_error));
            }
        },
    );
    (positions, late_error, pc)
}

/// Bound: after 10 s the helix is tracked and what is left is the
/// disturbance the estimators have not yet followed — Δ̂4..6 track the
/// 1 rad/s sinusoids through a first-order-like loop of rate ~η3, leaving
/// errors of a few cm (measured: 0.041 m). 0.1 m is that with margin.
#[test]
fn robust_pc_tracks_the_paper_helix_and_keeps_estimates_in_bounds_f64() {
    let (_, late_error, _) = paper_run::<f64>();
    assert!(
        late_error < 0.1,
        "max position error after 10 s: {late_error} m"
    );
}

#[test]
fn robust_pc_tracks_the_paper_helix_and_keeps_estimates_in_bounds_f32() {
    let (_, late_error, _) = paper_run::<f32>();
    assert!(
        late_error < 0.1,
        "max position error after 10 s: {late_error} m"
    );
}

/// f32 follows f64: single precision rounds each step at ~10⁻⁷ relative
/// and the loop contracts, so the paths stay close; the largest gap
/// (measured: 6.8 mm) opens in the saturated transient, where the tilt
/// limit switches on and off a step earlier or later. 2 cm bounds it.
#[test]
fn f32_agrees_with_f64_on_the_paper_scenario() {
    let (p64, _, _) = paper_run::<f64>();
    let (p32, _, _) = paper_run::<f32>();
    assert_eq!(p64.len(), p32.len());
    let worst = p64
        .iter()
        .zip(&p32)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(worst < 2e-2, "f32 and f64 paths differ by {worst} m");
}

/// As printed, the first lateral demand (a 5.8 m error through c = 20..40,
/// λ + μ̂ and the μ̂̇·e term) is tens of g while u1 ≈ m·g, so the argument of
/// φd = arcsin((sinψd·uₓ − cosψd·u_y)/u1) is far outside [−1, 1]: the very
/// first command is NaN. The controller does not return it: the step gives
/// the safe output with `invalid_input` set and starts again from its
/// constructed state, and so on while the laws give NaN. The printed laws
/// fail all the same: once their output is finite again it is so large
/// that the state is no longer finite within the first second.
#[test]
fn as_printed_pc_refuses_its_nan_and_fails_in_the_first_second() {
    let params = Params::<f64>::paper();
    let mut pc = ProposedController::paper(&params, Mode::AsPrinted).unwrap();
    let mut outputs = Vec::new();
    let end = fly(
        &params,
        &mut pc,
        &Helix::paper(),
        &PaperSinusoids::paper(),
        paper_initial_state(),
        DT,
        STEPS,
        |s| outputs.push(s.output),
    );
    assert_eq!(outputs[0], ControlOutput::safe(params.weight()));
    assert!(outputs.iter().all(ControlOutput::is_finite));
    assert!(!end.is_finite());
    assert!(outputs.len() < 1000, "failed at step {}", outputs.len());
}

/// Hover under a constant Δ: in steady state the regressors vanish
/// (rates and velocities are zero), so each Δ̂ must carry the whole of its
/// Δ for s → 0.
#[test]
fn disturbance_estimates_converge_to_a_constant_disturbance() {
    let params = Params::<f64>::paper();
    let truth = Lumped::from_array([0.5, -0.3, 0.2, 0.4, -0.2, 0.3]);
    let target = Vector3::new(0.0, 0.0, 1.0);
    let start = State {
        pos: target,
        ..State::zero()
    };
    for mode in [Mode::Robust, Mode::AsPrinted] {
        let mut pc = ProposedController::paper(&params, mode).unwrap();
        let end = fly(
            &params,
            &mut pc,
            &Hover {
                pos: target,
                yaw: 0.0,
            },
            &Constant(truth),
            start,
            DT,
            40_000,
            |_| {},
        );
        let est = pc.estimates();
        let delta_hat = &est.as_slice()[12..18];
        for (i, (got, want)) in delta_hat.iter().zip(truth.to_array()).enumerate() {
            assert!(
                (got - want).abs() < 0.01,
                "{mode:?}: Δ̂{} = {got}, Δ{} = {want}",
                i + 1,
                i + 1
            );
        }
        assert!((end.pos - target).norm() < 1e-3);
    }
}

#[test]
fn unusable_input_gives_the_safe_output_and_changes_nothing() {
    let params = Params::<f64>::paper();
    let mut pc = ProposedController::paper(&params, Mode::Robust).unwrap();
    let reference = Helix::paper().reference(0.0);
    let before = pc.estimates();
    let mut bad = paper_initial_state::<f64>();
    bad.att.y = f64::NAN;
    for (state, dt) in [
        (bad, DT),
        (paper_initial_state(), 0.0),
        (paper_initial_state(), f64::INFINITY),
    ] {
        let out = pc.step(&Measurement::from_state(&state), &reference, dt);
        assert!(out.limits.invalid_input);
        assert_eq!(
            out.inputs,
            nalgebra::Vector4::new(params.weight(), 0.0, 0.0, 0.0)
        );
        assert_eq!(pc.estimates(), before);
    }
    let mut nan_ref = reference;
    nan_ref.yaw_acc = f64::NAN;
    let m = Measurement::from_state(&paper_initial_state());
    assert!(pc.step(&m, &nan_ref, DT).limits.invalid_input);
    assert_eq!(pc.estimates(), before);
}

#[test]
fn reset_returns_to_the_constructed_controller() {
    let params = Params::<f64>::paper();
    let fresh = ProposedController::paper(&params, Mode::Robust).unwrap();
    let mut pc = fresh;
    fly(
        &params,
        &mut pc,
        &Helix::paper(),
        &NoDisturbance,
        paper_initial_state(),
        DT,
        500,
        |_| {},
    );
    assert_ne!(pc, fresh);
    pc.reset();
    assert_eq!(pc, fresh);
}

/// The gyroscopic d̂2 of roll and pitch is boxed by what its term can add
/// to the input: nominal ± (|nominal| + 0.01/(b·Ω_max)), Jr/l = 3·10⁻⁴ for
/// the paper's vehicle. The floor of d̂1 and d̂3, 0.01/b, on d̂2 let
/// d̂2·θ̇·Ω reach 8·10³ N and PC's flight depend on rounding (issue 15).
#[test]
fn the_gyroscopic_estimate_is_boxed_by_its_regressor_size() {
    let params = Params::<f64>::paper();
    let pc = ProposedController::paper(&params, Mode::Robust).unwrap();
    let bounds = pc.estimate_bounds();
    let c = params.coeffs();
    for (index, a, b) in [(1, c.a2, c.b1), (5, c.a5, c.b2)] {
        let nominal = a / b;
        let floor = 0.01 / (b * params.omega_max);
        let width = nominal.abs() + floor;
        let (lo, hi) = bounds[index];
        assert!(
            (lo - (nominal - width)).abs() < 1e-15,
            "{}",
            ESTIMATE_NAMES[index]
        );
        assert!(
            (hi - (nominal + width)).abs() < 1e-15,
            "{}",
            ESTIMATE_NAMES[index]
        );
        assert!((nominal.abs() - params.jr / params.arm_length).abs() < 1e-15);
        // The term d̂2·rate·Ω at 1 rad/s and |Ω| = 2·Ω_max stays below 1 N.
        assert!(lo.abs().max(hi.abs()) * 2.0 * params.omega_max < 1.0);
    }
}
