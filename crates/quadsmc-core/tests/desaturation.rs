//! The controllers' own desaturation ([`CascadeOptions::desaturate`]):
//! inputs the model's rotors deliver as they are, a demand past them cut
//! by priority (yaw first) and the cut fed to the adaptation, exactly as an
//! actuator's report; nothing changes where the rotors reach.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

use nalgebra::Vector3;
use quadsmc_core::control::allocation::Allocation;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::tuning::scaling::Scaling;
use quadsmc_core::{
    AnyController, CascadeOptions, Controller, ControllerKind, Hover, Measurement, State,
    Trajectory, Tuning,
};

const SLIDING_MODE: [ControllerKind; 4] = [
    ControllerKind::Pc,
    ControllerKind::Sbc,
    ControllerKind::Bsmc,
    ControllerKind::Asmc,
];

/// The x500's controller `kind` by the gain rule at 100/500 Hz, with or
/// without its own desaturation.
fn x500(kind: ControllerKind, desaturate: bool) -> AnyController<f64> {
    let vehicle = Vehicle::<f64>::x500();
    let s = Scaling::new(&vehicle, 100.0, 500.0).unwrap();
    let options = CascadeOptions {
        desaturate,
        ..s.options(&CascadeOptions::for_params(&vehicle.params))
    };
    AnyController::new(kind, &vehicle.params, &Tuning::scaled(&s), options).unwrap()
}

/// A state `roll` (rad) off level with a yaw rate `yaw_rate`, hovering at
/// the reference's point.
fn measured(roll: f64, yaw_rate: f64) -> Measurement<f64> {
    let mut state = State::zero();
    state.pos = Vector3::new(0.0, 0.0, 1.0);
    state.att.x = roll;
    state.rate.z = yaw_rate;
    Measurement::from_state(&state)
}

fn hold() -> quadsmc_core::Reference<f64> {
    Hover {
        pos: Vector3::new(0.0, 0.0, 1.0),
        yaw: 0.0,
    }
    .reference(0.0)
}

/// Near hover the rotors reach: the same inputs with or without it, for
/// each of the four.
#[test]
fn where_the_rotors_reach_nothing_changes() {
    for kind in SLIDING_MODE {
        let (mut plain, mut own) = (x500(kind, false), x500(kind, true));
        let m = measured(0.01, 0.0);
        let a = plain.step(&m, &hold(), 2e-3);
        let b = own.step(&m, &hold(), 2e-3);
        assert!(
            (a.inputs - b.inputs).amax() < 1e-9,
            "{kind}: {} vs {}",
            a.inputs,
            b.inputs
        );
        assert_eq!(a.limits, b.limits, "{kind}");
    }
}

/// A roll 0.6 rad off while spinning in yaw asks the x500 for more than
/// its rotors give: the output is what the priority allocation delivers
/// (every rotor inside its range, the thrust kept, the yaw given up
/// first) and the limit flags say what was cut.
#[test]
fn a_demand_past_the_rotors_goes_out_desaturated() {
    let vehicle = Vehicle::<f64>::x500();
    let allocation = Allocation::new(&vehicle.params, vehicle.frame).unwrap();
    for kind in SLIDING_MODE {
        let mut plain = x500(kind, false);
        let mut own = x500(kind, true);
        let m = measured(0.6, 3.0);
        let asked = plain.step(&m, &hold(), 2e-3);
        let out = own.step(&m, &hold(), 2e-3);
        let wanted = allocation.allocate(&asked.inputs);
        assert!(wanted.saturated(), "{kind}: {}", asked.inputs);
        let delivered = allocation.inputs(&wanted.speeds);
        assert!(
            (out.inputs - delivered).amax() < 1e-9,
            "{kind}: {} vs {delivered}",
            out.inputs
        );
        let again = allocation.allocate(&out.inputs);
        assert!(
            (again.speeds - wanted.speeds).amax() < 1e-6,
            "{kind}: the output is inside the rotors"
        );
        let cut = wanted.saturation();
        let flagged = out.limits.torque;
        for axis in 0..3 {
            assert!(
                !cut.torque[axis] || flagged[axis],
                "{kind}: axis {axis} {flagged:?}"
            );
        }
        assert!(
            (out.inputs.x - asked.inputs.x).abs() < 1e-9,
            "{kind}: thrust kept"
        );
    }
    // The next step knows the cut: PC pauses its adaptation, as after an
    // actuator's report.
    let m = measured(0.6, 3.0);
    let mut own = x500(ControllerKind::Pc, true);
    own.step(&m, &hold(), 2e-3);
    assert!(own.step(&m, &hold(), 2e-3).limits.adaptation_frozen);
}
