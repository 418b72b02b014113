//! The mixer's round trip and its limits.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

use approx::assert_relative_eq;
use nalgebra::Vector4;
use quadsmc_core::mixer::{residual, InverseMixer};
use quadsmc_core::{Actuator, Mixer, Params, Real};

fn round_trip<T: Real>(tol: f64) {
    let params = Params::<T>::paper();
    let mixer = Mixer::new(&params);
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    for u in [
        Vector4::new(c(19.62), c(0.0), c(0.0), c(0.0)),
        Vector4::new(c(25.0), c(2.0), c(-1.5), c(0.1)),
        Vector4::new(c(10.0), c(-1.0), c(1.0), c(-0.02)),
    ] {
        let rs = mixer.rotor_speeds(&u);
        assert!(!rs.clipped, "{u:?} should be reachable");
        let back = mixer.inputs(&rs.speeds);
        for (a, b) in back.iter().zip(u.iter()) {
            let scale = c(1.0).max(b.abs());
            assert!((*a - *b).abs() <= c(tol) * scale, "{back:?} != {u:?}");
        }
    }
}

#[test]
fn inputs_round_trip_through_rotor_speeds_f64() {
    round_trip::<f64>(1e-12);
}

#[test]
fn inputs_round_trip_through_rotor_speeds_f32() {
    round_trip::<f32>(1e-5);
}

#[test]
fn hover_has_equal_speeds_and_zero_residual() {
    let params = Params::<f64>::paper();
    let rs = Mixer::new(&params).rotor_speeds(&Vector4::new(params.weight(), 0.0, 0.0, 0.0));
    let hover = (params.weight() / (4.0 * params.thrust_factor)).sqrt();
    for s in rs.speeds.iter() {
        assert_relative_eq!(*s, hover, max_relative = 1e-12);
    }
    assert_relative_eq!(residual(&rs.speeds), 0.0, epsilon = 1e-9);
}

#[test]
fn unreachable_inputs_are_clipped_and_flagged() {
    let params = Params::<f64>::paper();
    let mixer = Mixer::new(&params);
    // More thrust than four rotors at full speed give.
    let too_much = Vector4::new(100.0, 0.0, 0.0, 0.0);
    let rs = mixer.rotor_speeds(&too_much);
    assert!(rs.clipped);
    assert!(rs
        .speeds
        .iter()
        .all(|&s| (s - params.omega_max).abs() < 1e-9));
    // A yaw torque that needs negative squared speeds on rotors 1 and 3.
    let yaw = Vector4::new(19.62, 0.0, 0.0, 1.0);
    let rs = mixer.rotor_speeds(&yaw);
    assert!(rs.clipped);
    assert_eq!((rs.speeds.x, rs.speeds.z), (0.0, 0.0));
    let limited = Actuator::Limited(mixer).apply(&yaw);
    assert!(limited.clipped);
    assert!(
        limited.inputs.w < 1.0,
        "the delivered yaw torque is reduced"
    );
    // The ideal actuator passes the same inputs through unchanged, and
    // says that the rotors would have been at a limit.
    let ideal = Actuator::Ideal(mixer).apply(&yaw);
    assert!(ideal.clipped);
    assert_eq!(ideal.inputs, yaw);
    assert_relative_eq!(ideal.omega_r, residual(&ideal.rotor_speeds));
}

/// The cascade's Ω comes from `InverseMixer::commanded_speeds`: the speeds
/// of `Mixer::rotor_speeds`, within [Ω_min, Ω_max], bit for bit, for
/// reachable inputs, inputs past either limit, and a non-zero Ω_min.
#[test]
fn commanded_speeds_are_the_held_rotor_speeds() {
    let mut params = Params::<f64>::paper();
    for omega_min in [0.0, 150.0] {
        params.omega_min = omega_min;
        let mixer = Mixer::new(&params);
        let inverse = InverseMixer::new(&mixer);
        for u in [
            Vector4::new(params.weight(), 0.0, 0.0, 0.0),
            Vector4::new(25.0, 2.0, -1.5, 0.1),
            Vector4::new(100.0, 0.0, 0.0, 0.0),
            Vector4::new(20.0, -800.0, 600.0, 3.0),
            Vector4::new(0.0, 0.0, 0.0, 0.0),
        ] {
            let held = mixer.rotor_speeds(&u);
            let commanded = inverse.commanded_speeds(&u);
            assert_eq!(commanded, held.speeds, "{u:?}");
            assert!(commanded
                .iter()
                .all(|&s| s >= params.omega_min && s <= params.omega_max));
        }
    }
}
