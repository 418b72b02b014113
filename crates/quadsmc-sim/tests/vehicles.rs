//! The real vehicles' scenarios (rigid body, rotor limits, motor lag,
//! position at 100 Hz and attitude at 500 Hz, gains by the rule): what
//! docs/vehicles.md reports, asserted where it is a property, not a
//! number to keep.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use quadsmc_sim::scenario::VEHICLES;
use quadsmc_sim::{simulate, ControllerKind, Scenario, Summary};

fn fly(name: &str, kind: ControllerKind) -> Summary {
    let s = Scenario::load(name).unwrap();
    simulate(&s, kind).unwrap().summary
}

/// Issue 16's numbers that must hold: on both helices every controller
/// completes, inside the tilt limit (35°, the allocation keeps the
/// attitude the controller asks for), and PC tracks within 0.15 m RMS
/// (measured: 9.1 mm on the Crazyflie's, 3.2 mm on the x500's).
#[test]
fn every_controller_completes_both_helices() {
    for name in ["crazyflie-helix", "x500-helix"] {
        for kind in ControllerKind::ALL {
            let s = fly(name, kind);
            assert_eq!(s.status, "completed", "{name} {kind}");
            assert!(s.max_tilt_deg < 36.0, "{name} {kind}: {}", s.max_tilt_deg);
        }
        let pc = fly(name, ControllerKind::Pc);
        assert!(
            pc.rms_position_error_m.unwrap() < 0.15,
            "{name}: {}",
            pc.rms_position_error_m.unwrap()
        );
    }
}

/// Issue 30's numbers that must hold: through this simulator the
/// geometric controller tracks the Crazyflie helix within 10 mm RMS and
/// the x500 helix within 25 mm (measured: 0.085 mm and 0.52 mm), and
/// completes every vehicle scenario.
#[test]
fn se3_tracks_both_helices_and_completes_every_vehicle_scenario() {
    for (name, bound) in [("crazyflie-helix", 0.010), ("x500-helix", 0.025)] {
        let rms = fly(name, ControllerKind::Se3).rms_position_error_m.unwrap();
        assert!(rms <= bound, "{name}: {rms} m");
    }
    for name in VEHICLES {
        assert_eq!(fly(name, ControllerKind::Se3).status, "completed", "{name}");
    }
}

/// Every vehicle scenario loads, flies the rigid body with the scaled
/// gains at 100/500 Hz, and PC completes it.
#[test]
fn pc_completes_every_vehicle_scenario() {
    for name in VEHICLES {
        let scenario = Scenario::load(name).unwrap();
        assert_eq!(
            (scenario.position_every, scenario.attitude_every),
            (10, 2),
            "{name}"
        );
        assert_eq!(scenario.plant, quadsmc_sim::scenario::PlantModel::RigidBody);
        assert!(scenario.vehicle.motors.is_some(), "{name}");
        assert_eq!(scenario.options.frame, scenario.vehicle.frame, "{name}");
        let s = fly(name, ControllerKind::Pc);
        assert_eq!(s.status, "completed", "{name}");
    }
}

/// BSMC's switching gains are the paper's share of the rotors' authority,
/// and the paper's k_s = 1.5 N·m is twice its vehicle's yaw authority:
/// scaled, BSMC's yaw switch asks for more than the rotors have at every
/// step, and without its own desaturation the allocation gives up yaw
/// (measured: 100 % of the steps on the x500 helix); with it (the rule's
/// default) BSMC gives it up itself and its rotors sit at a limit 33 % of
/// the steps; the other three at most 1 %.
#[test]
fn bsmc_switches_beyond_the_rotors_and_the_others_do_not() {
    let mut s = Scenario::load("x500-helix").unwrap();
    s.options.desaturate = false;
    let undesaturated = simulate(&s, ControllerKind::Bsmc).unwrap().summary;
    assert!(undesaturated.rotor_limit_share > 0.95, "{undesaturated:?}");
    let bsmc = fly("x500-helix", ControllerKind::Bsmc);
    assert!(
        bsmc.rotor_limit_share > 0.2 && bsmc.rotor_limit_share < 0.5,
        "{}",
        bsmc.rotor_limit_share
    );
    for kind in [
        ControllerKind::Sbc,
        ControllerKind::Asmc,
        ControllerKind::Pc,
    ] {
        let s = fly("x500-helix", kind);
        assert!(
            s.rotor_limit_share < 0.01,
            "{kind}: {}",
            s.rotor_limit_share
        );
    }
}

/// A rotor losing 30 % on the rigid body: PC's Δ̂ takes up the fault's
/// torque (measured 0.069 m RMS); SBC, without integral action, keeps the
/// helix since issue 31's per-loop bandwidths (before: 0.7 rad of attitude
/// error and off the path) but holds an error the fault's torque over its
/// stiffness (measured 0.124 m, 1.8 times PC's).
#[test]
fn the_x500_motor_fault_separates_the_controllers() {
    let pc = fly("x500-motor-fault", ControllerKind::Pc);
    assert_eq!(pc.status, "completed");
    let pc_rms = pc.rms_position_error_m.unwrap();
    assert!(pc_rms < 0.1, "{pc_rms}");
    let sbc = fly("x500-motor-fault", ControllerKind::Sbc);
    assert_eq!(sbc.status, "completed");
    let sbc_rms = sbc.rms_position_error_m.unwrap();
    assert!(sbc_rms > 1.5 * pc_rms, "{sbc_rms} against PC's {pc_rms}");
}

/// Issue 31's scenarios, the plant's motors twice as slow as the model:
/// the geometric controller tracks all four within 2 mm (measured: 0.1
/// and 0.5 mm); without their own desaturation the clipping mixer holds
/// PC's rotors at a limit more of the flight than the priority
/// allocation does on the x500 (measured: 88 % against 4.6 %, and PC
/// passes 90° of tilt at 4.7 s through the mixer); on the
/// Crazyflie no rotor reaches a limit, so what PC does there is the lag's
/// alone (docs/vehicles.md, "Slower motors").
#[test]
fn slower_motors_separate_the_mixers_and_the_lag() {
    for name in [
        "crazyflie-slow-motors",
        "crazyflie-slow-motors-mixer",
        "x500-slow-motors",
        "x500-slow-motors-mixer",
    ] {
        let se3 = fly(name, ControllerKind::Se3);
        assert_eq!(se3.status, "completed", "{name}");
        assert!(se3.rms_position_error_m.unwrap() < 0.002, "{name}: {se3:?}");
    }
    let share = |name: &str| {
        let mut s = Scenario::load(name).unwrap();
        s.options.desaturate = false;
        simulate(&s, ControllerKind::Pc)
            .unwrap()
            .summary
            .rotor_limit_share
    };
    assert!(
        share("x500-slow-motors-mixer") > share("x500-slow-motors"),
        "{} {}",
        share("x500-slow-motors-mixer"),
        share("x500-slow-motors")
    );
    assert_eq!(share("crazyflie-slow-motors"), 0.0);
}

/// The controllers' own desaturation, the vehicle rule's default: through
/// the clipping mixer with the x500's motors twice as slow, every
/// controller completes and PC tracks as through the allocation
/// (measured: 3.2 mm; without it PC passes 90° of tilt at 4.7 s), which
/// the mixer then never has to cut.
#[test]
fn own_desaturation_flies_the_clipping_mixer() {
    let s = Scenario::load("x500-slow-motors-mixer").unwrap();
    assert!(s.options.desaturate);
    for kind in ControllerKind::ALL {
        let run = simulate(&s, kind).unwrap().summary;
        assert_eq!(run.status, "completed", "{kind}");
        if kind == ControllerKind::Pc {
            assert!(run.rms_position_error_m.unwrap() < 0.01, "{run:?}");
            assert!(run.rotor_limit_share < 0.10, "{run:?}");
        }
    }
}

/// Issue 31's numbers that must hold in this simulator: with each loop
/// clipped to the bandwidth its motors carry, PC tracks the Crazyflie
/// helix, 72 ms motors, within 10 mm RMS after 5 s (measured 9.1 mm; the
/// one-σ rule before: 97 mm), and every sliding-mode controller completes
/// both helices with the plant's motors twice as slow as the model,
/// through either mixer (the sweep's 2× point, docs/vehicles.md). (With
/// the paper's loop speeds PC loses the Crazyflie: the CLI's lost-flight
/// test.)
#[test]
fn per_loop_bandwidths_fly_the_crazyflie_helix_within_10_mm() {
    let pc = fly("crazyflie-helix", ControllerKind::Pc);
    let rms = pc.rms_position_error_m.unwrap();
    assert!(rms <= 0.010, "{rms}");
    for name in [
        "crazyflie-slow-motors",
        "crazyflie-slow-motors-mixer",
        "x500-slow-motors",
        "x500-slow-motors-mixer",
    ] {
        for kind in [
            ControllerKind::Pc,
            ControllerKind::Sbc,
            ControllerKind::Bsmc,
            ControllerKind::Asmc,
        ] {
            assert_eq!(fly(name, kind).status, "completed", "{name} {kind}");
        }
    }
}
