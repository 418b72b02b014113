//! The contract of issue 28, for every controller in f32 and f64: the same
//! attitude in any turn gives the same torques; a caller's attitude
//! setpoint is held to the limits (or refused when never set); no step
//! returns an output that is not finite without `invalid_input`, over the
//! whole documented input range (every component within
//! ±`MAX_INPUT_MAGNITUDE`, dt within [`MIN_DT`, `MAX_DT`]), on the paper's
//! vehicle and on the real presets by the gain rule; construction refuses
//! the numbers that would overflow.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

mod common;

use common::{reference_of, state_of};
use core::f64::consts::TAU;
use nalgebra::{UnitQuaternion, Vector3};
use proptest::prelude::*;
use quadsmc_core::control::inputs::{MAX_DT, MAX_INPUT_MAGNITUDE, MIN_DT};
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::tuning::scaling::Scaling;
use quadsmc_core::{
    AnyController, AttitudeSetpoint, CascadeOptions, ControlOutput, Controller, ControllerKind,
    Measurement, Mode, Params, PcBounds, PcGains, Problem, ProposedController, Real, Section,
    Tuning,
};

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// The four controllers for `vehicle` flown at `rates` (position, attitude
/// Hz) by the scaling rule, as the simulator builds them (the registry,
/// baselines matched to PC's gains); PC in `mode`.
fn controllers<T: Real>(
    vehicle: &Vehicle<T>,
    rates: (f64, f64),
    mode: Mode,
) -> Vec<AnyController<T>> {
    let s = Scaling::new(vehicle, c(rates.0), c(rates.1)).unwrap();
    let options = CascadeOptions {
        mode,
        ..s.options(&CascadeOptions::for_params(&vehicle.params))
    };
    let tuning = Tuning::scaled(&s);
    [
        ControllerKind::Pc,
        ControllerKind::Sbc,
        ControllerKind::Bsmc,
        ControllerKind::Asmc,
    ]
    .map(|kind| AnyController::new(kind, &vehicle.params, &tuning, options).unwrap())
    .to_vec()
}

/// The vehicles and loop rates of the built-in scenarios.
fn presets<T: Real>() -> [(Vehicle<T>, (f64, f64)); 3] {
    [
        (Vehicle::paper(), (1000.0, 1000.0)),
        (Vehicle::crazyflie(), (100.0, 500.0)),
        (Vehicle::x500(), (100.0, 500.0)),
    ]
}

/// Issue 28, item 1: roll −0.05 rad and 2π − 0.05 (and the same attitude
/// with the other angles a turn off, and as a quaternion) give every
/// controller the same torques; before, PC's u2 was +46.9 N against
/// −5 843.6 N.
fn same_attitude_same_torques<T: Real>() {
    let p = Params::<T>::paper();
    let att = [-0.05, 0.08, 2.5];
    let rates = Vector3::new(c::<T>(0.2), c(-0.1), c(0.3));
    let pos = Vector3::new(c::<T>(0.5), c(0.5), c(0.0));
    let reference =
        reference_of::<T>(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 0.0, 0.0]);
    let angles = |a: [f64; 3]| Vector3::new(c::<T>(a[0]), c(a[1]), c(a[2]));
    let q = UnitQuaternion::from_euler_angles(c::<T>(att[0]), c(att[1]), c(att[2]));
    let forms = [
        Measurement::from_body_rates(pos, Vector3::zeros(), angles(att), rates),
        Measurement::from_body_rates(
            pos,
            Vector3::zeros(),
            angles([att[0] + TAU, att[1] - TAU, att[2] + 2.0 * TAU]),
            rates,
        ),
        Measurement::from_quaternion(pos, Vector3::zeros(), &q, rates),
    ];
    let tolerance: T = c(if core::mem::size_of::<T>() == 4 {
        1e-3
    } else {
        1e-9
    });
    for k in 0..4 {
        let outputs: Vec<ControlOutput<T>> = forms
            .iter()
            .map(|m| {
                let mut all = controllers(&Vehicle::paper(), (1000.0, 1000.0), Mode::Robust);
                all[k].step(m, &reference, c(1e-3))
            })
            .collect();
        let first = outputs[0];
        assert!(
            first.inputs.y > T::zero(),
            "controller {k}: u2 {}",
            first.inputs.y
        );
        for out in &outputs[1..] {
            let scale = first.inputs.abs().max() + T::one();
            let worst = (out.inputs - first.inputs).abs().max();
            assert!(
                worst <= tolerance * scale,
                "controller {k}: {out:?} vs {first:?}"
            );
        }
    }
    let m = &forms[1];
    assert!(m.att.iter().all(|a| a.abs() <= c(core::f64::consts::PI)));
    let _ = p;
}

#[test]
fn the_same_attitude_in_any_turn_gives_the_same_torques_f32() {
    same_attitude_same_torques::<f32>();
}

#[test]
fn the_same_attitude_in_any_turn_gives_the_same_torques_f64() {
    same_attitude_same_torques::<f64>();
}

/// Issue 28, item 2: a setpoint thrust of −1000 N or 0 (a setpoint never
/// written) is refused with the safe output; 10⁶ N is held at thrust_max
/// and a roll of 80° at the tilt limit, with their flags, by every
/// controller on every preset.
fn setpoints_are_held<T: Real>() {
    for (vehicle, rates) in presets::<T>() {
        let weight = vehicle.params.weight();
        let m = Measurement::from_state(&state_of::<T>(&[0.0; 12]));
        let dt: T = c(1.0 / rates.1);
        let limits = Scaling::new(&vehicle, c(rates.0), c(rates.1))
            .unwrap()
            .limits;
        let good = AttitudeSetpoint {
            limits: Default::default(),
            ..AttitudeSetpoint::safe(weight, T::zero())
        };
        let leaning = AttitudeSetpoint {
            attitude: Vector3::new(c(80f64.to_radians()), T::zero(), T::zero()),
            ..good
        };
        let fresh = || controllers(&vehicle, rates, Mode::Robust);
        for k in 0..4 {
            let mut ctrl = fresh().remove(k);
            for thrust in [-1000.0, 0.0] {
                let sp = AttitudeSetpoint {
                    thrust: c(thrust),
                    ..good
                };
                assert_eq!(ctrl.attitude_step(&m, &sp, dt), ControlOutput::safe(weight));
            }
            let zeroed = AttitudeSetpoint {
                thrust: T::zero(),
                ..AttitudeSetpoint::safe(T::zero(), T::zero())
            };
            assert!(ctrl.attitude_step(&m, &zeroed, dt).limits.invalid_input);

            let inside = ctrl.attitude_step(&m, &good, dt);
            assert!(!inside.limits.tilt && !inside.limits.thrust && !inside.limits.invalid_input);
            assert_eq!(inside.inputs.x, weight);

            let high = ctrl.attitude_step(
                &m,
                &AttitudeSetpoint {
                    thrust: c(1e6),
                    ..good
                },
                dt,
            );
            assert_eq!(high.inputs.x, limits.thrust_max);
            assert!(high.limits.thrust && !high.limits.invalid_input);

            // A fresh command filter starts at its first input: the held roll.
            let out = fresh().remove(k).attitude_step(&m, &leaning, dt);
            assert!(out.limits.tilt && !out.limits.invalid_input);
            let roll = out.attitude_ref.x;
            assert!((roll - limits.tilt_max).abs() < c(1e-5), "{k}: {roll}");
        }
    }
}

#[test]
fn attitude_setpoints_are_held_to_the_limits_f32() {
    setpoints_are_held::<f32>();
}

#[test]
fn attitude_setpoints_are_held_to_the_limits_f64() {
    setpoints_are_held::<f64>();
}

/// Issue 28, item 3: the numbers the adversary found are refused at
/// construction, naming the field: mass 10¹⁹, g = 10³⁰, filter_omega
/// 10³⁰ (they gave thrust = ∞ and non-finite outputs at step 1).
#[test]
fn construction_refuses_what_would_overflow() {
    let p = Params::<f32>::paper();
    let limits = quadsmc_core::Limits::for_params(&p);
    let printed = CascadeOptions {
        mode: Mode::AsPrinted,
        ..CascadeOptions::new(limits)
    };
    let build = |p: &Params<f32>, options: CascadeOptions<f32>| {
        ProposedController::new(p, PcGains::paper(), PcBounds::default(), options).unwrap_err()
    };
    let heavy = Params { mass: 1e19, ..p };
    let e = build(&heavy, printed);
    assert_eq!(
        (e.section, e.field, e.problem),
        (Section::Params, "mass", Problem::TooLarge(1e3))
    );
    let e = build(&Params { g: 1e30, ..p }, printed);
    assert_eq!((e.field, e.problem), ("g", Problem::TooLarge(100.0)));
    let e = build(
        &p,
        CascadeOptions {
            filter_omega: 1e30,
            ..printed
        },
    );
    assert_eq!(
        (e.section, e.field, e.problem),
        (Section::Gains, "filter_omega", Problem::TooLarge(1e6))
    );
    assert_eq!(e.to_string(), "gains.filter_omega = 1e30: must be <= 1e6");
    let e = build(
        &Params {
            arm_length: 1e-30,
            ..p
        },
        printed,
    );
    assert_eq!(
        (e.field, e.problem),
        ("arm_length", Problem::TooSmall(1e-3))
    );
}

/// Any number of the documented range: mostly flight-sized, often at or
/// near the bound ±`MAX_INPUT_MAGNITUDE`, at every scale between.
fn anywhere() -> impl Strategy<Value = f64> {
    let m = MAX_INPUT_MAGNITUDE;
    prop_oneof![
        3 => -10.0..10.0f64,
        2 => (-6.0..6.0f64, any::<bool>()).prop_map(|(e, neg)| {
            let x = 10f64.powf(e);
            if neg { -x } else { x }
        }),
        1 => prop_oneof![Just(m), Just(-m), Just(0.0)],
    ]
}

fn twelve() -> impl Strategy<Value = [f64; 12]> {
    proptest::array::uniform12(anywhere())
}

/// A period of the documented range, often at either end.
fn period() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => 1e-4..1e-2f64,
        1 => (-6.0..0.0f64).prop_map(|e| 10f64.powf(e).clamp(MIN_DT, MAX_DT)),
        1 => prop_oneof![Just(MIN_DT), Just(MAX_DT)],
    ]
}

/// Runs of random steps (every component anywhere in range, each step
/// independent of the last, so that the adaptation winds up as it may)
/// through both loops and the one-rate step of every controller on every
/// preset: in the robust mode no output is ever refused and every one is
/// finite; PC as printed gives finite numbers or the safe output, flagged.
fn whole_range<T: Real>(steps: &[([f64; 12], [f64; 12], f64)]) -> Result<(), TestCaseError> {
    for (vehicle, rates) in presets::<T>() {
        for mode in [Mode::Robust, Mode::AsPrinted] {
            let robust = mode == Mode::Robust;
            let mut all = controllers(&vehicle, rates, mode);
            if !robust {
                all.truncate(1); // the baselines have no as-printed mode
            }
            for (k, ctrl) in all.iter_mut().enumerate() {
                for (s, r, dt) in steps {
                    let m = Measurement::from_state(&state_of::<T>(s));
                    let reference = reference_of::<T>(r);
                    let dt: T = c(*dt);
                    let sp = ctrl.position_step(&m, &reference, dt);
                    let two = ctrl.attitude_step(&m, &sp, dt);
                    let one = ctrl.step(&m, &reference, dt);
                    prop_assert!(sp.is_finite(), "{k}: {sp:?}");
                    for out in [two, one] {
                        prop_assert!(out.is_finite(), "{k}: {out:?}");
                        prop_assert!(!robust || !out.limits.invalid_input, "{k}: {s:?} {r:?}");
                    }
                    // As printed, a refused one-rate step gives the safe
                    // output (a two-rate one may carry a refused setpoint's
                    // flag on the attitude loop's own output).
                    if one.limits.invalid_input {
                        prop_assert_eq!(one, ControlOutput::safe(vehicle.params.weight()));
                    }
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn no_step_returns_a_number_that_is_not_finite_f32(
        steps in proptest::collection::vec((twelve(), twelve(), period()), 1..12)
    ) {
        whole_range::<f32>(&steps)?;
    }

    #[test]
    fn no_step_returns_a_number_that_is_not_finite_f64(
        steps in proptest::collection::vec((twelve(), twelve(), period()), 1..12)
    ) {
        whole_range::<f64>(&steps)?;
    }
}
