//! The rigid-body plant against what it must equal: the paper's model at
//! small angles, a hover equilibrium, the invariants of torque-free motion
//! and the analytic motor response.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

use nalgebra::{UnitQuaternion, Vector3, Vector4};
use quadsmc_core::frame::Frame;
use quadsmc_core::model::rigid_body::{MotorLag, RigidBody, RigidBodyState};
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::{Lumped, Mixer, NoDisturbance, Params, Plant, State};

fn paper() -> Params<f64> {
    Params::paper()
}

#[test]
fn each_frame_hovers_at_equal_rotor_speeds() {
    let p = paper();
    for frame in [Frame::Plus, Frame::X] {
        let body = RigidBody::new(&p, frame, None).unwrap();
        let rotors = Vector4::repeat(p.hover_speed());
        let s = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0), rotors);
        let d = body.derivative(&s, &rotors, &Lumped::zero());
        assert!(d.vel.norm() < 1e-12, "{frame:?}: {:?}", d.vel);
        assert!(d.rate.norm() < 1e-12, "{frame:?}: {:?}", d.rate);
        assert_eq!(d.rotors, Vector4::zeros());
    }
}

/// The plus frame's thrust and torques are the paper mixer's u1, l·u2,
/// l·u3 and u4 for the same rotor speeds.
#[test]
fn the_plus_frame_produces_the_paper_mixers_inputs() {
    let p = paper();
    let body = RigidBody::new(&p, Frame::Plus, None).unwrap();
    let rotors = Vector4::new(380.0, 410.0, 395.0, 402.0);
    let u = Mixer::new(&p).inputs(&rotors);
    let (thrust, torque) = body.wrench(&rotors);
    let l = p.arm_length;
    assert!((thrust - u.x).abs() < 1e-12);
    assert!((torque - Vector3::new(l * u.y, l * u.z, u.w)).norm() < 1e-12);
    assert!((body.residual(&rotors) - quadsmc_core::mixer::residual(&rotors)).abs() < 1e-12);
}

/// In the X frame (RotorPy's order) the +y rotors (1 and 4) roll it
/// positive, the +x rotors (1 and 2) pitch it negative (z up), and rotors
/// 1 and 3 turn it positive about z.
#[test]
fn the_x_frame_turns_the_way_its_geometry_says() {
    let p = paper();
    let body = RigidBody::new(&p, Frame::X, None).unwrap();
    let h = p.hover_speed();
    let more = |i: usize| {
        let mut w = Vector4::repeat(h);
        w[i] += 50.0;
        w
    };
    let roll = body.wrench(&(more(0) + more(3) - Vector4::repeat(h))).1;
    let pitch = body.wrench(&(more(0) + more(1) - Vector4::repeat(h))).1;
    let yaw = body.wrench(&(more(0) + more(2) - Vector4::repeat(h))).1;
    assert!(roll.x > 0.0 && roll.y.abs() < 1e-12);
    assert!(pitch.y < 0.0 && pitch.x.abs() < 1e-12);
    assert!(yaw.z > 0.0 && yaw.x.abs() < 1e-12 && yaw.y.abs() < 1e-12);
}

/// The paper's state and the rigid body's for the same Euler angles and
/// rates (body rates from W⁻¹, the same at zero angle).
fn both(
    att: Vector3<f64>,
    rate: Vector3<f64>,
    vel: Vector3<f64>,
) -> (State<f64>, RigidBodyState<f64>) {
    let q = UnitQuaternion::from_euler_angles(att.x, att.y, att.z);
    let body_rate = quadsmc_core::control::measurement::body_rates(&att, &rate);
    let paper = State {
        pos: Vector3::new(0.3, -0.2, 1.0),
        att,
        vel,
        rate,
    };
    let rigid = RigidBodyState {
        pos: paper.pos,
        vel,
        att: q,
        rate: body_rate,
        rotors: Vector4::zeros(),
    };
    (paper, rigid)
}

/// Max over the six accelerations of |rigid − paper| for the rotor speeds
/// `rotors` and the disturbance `delta`.
fn acceleration_gap(
    att: Vector3<f64>,
    rate: Vector3<f64>,
    vel: Vector3<f64>,
    rotors: Vector4<f64>,
    delta: &Lumped<f64>,
) -> (f64, f64) {
    let p = paper();
    let body = RigidBody::new(&p, Frame::Plus, None).unwrap();
    let plant = Plant::new(&p);
    let (paper_state, mut rigid) = both(att, rate, vel);
    rigid.rotors = rotors;
    let u = Mixer::new(&p).inputs(&rotors);
    let xd = plant.derivative(&paper_state, &u, body.residual(&rotors), delta);
    let d = body.derivative(&rigid, &rotors, delta);
    let translational = (d.vel - Vector3::new(xd[6], xd[7], xd[8])).amax();
    let rotational = (d.rate - Vector3::new(xd[9], xd[10], xd[11])).amax();
    (translational, rotational)
}

/// The translational accelerations are the same at any attitude (the same
/// R·e3, the same inertial drag). The paper's rotational model is Euler's
/// equation with the Euler rates taken for the body rates, so the body
/// rates' derivative ω̇ equals its Θ̈ exactly at zero angle and rate and to
/// second order in them: the gap falls a hundredfold when they fall
/// tenfold (measured 2.5e-7, 2.3e-9, 2.3e-11 rad/s² at 10⁻², 10⁻³, 10⁻⁴).
/// The gyroscopic term is first order in the rates (Ω = −37 rad/s here),
/// so a wrong sign of it would show as a tenfold fall.
#[test]
fn equals_the_paper_model_at_small_angles_and_rates() {
    let rotors = Vector4::new(380.0, 410.0, 395.0, 402.0);
    let delta = Lumped {
        att: Vector3::new(0.3, -0.2, 0.1),
        pos: Vector3::new(0.1, 0.05, -0.2),
    };
    let vel = Vector3::new(1.0, -0.5, 0.2);
    let (t0, r0) = acceleration_gap(Vector3::zeros(), Vector3::zeros(), vel, rotors, &delta);
    assert!(t0 < 1e-12 && r0 < 1e-12, "{t0} {r0}");

    let (att, rate) = (Vector3::new(0.6, -0.4, 1.0), Vector3::new(-0.5, 0.8, 0.3));
    let (t_big, _) = acceleration_gap(att * 0.5, rate, vel, rotors, &delta);
    assert!(t_big < 1e-12, "{t_big}");

    let gaps: Vec<f64> = [1e-2, 1e-3, 1e-4]
        .iter()
        .map(|&eps| acceleration_gap(att * eps, rate * eps, vel, rotors, &delta).1)
        .collect();
    for pair in gaps.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((80.0..125.0).contains(&ratio), "{gaps:?}");
    }
    assert!(gaps[2] < 1e-9, "{gaps:?}");
}

/// With no thrust, no drag and no disturbance the body falls and tumbles
/// freely: energy ½m|v|² + m·g·z + ½ωᵀJω and the inertial angular
/// momentum R·J·ω are conserved (RK4 at 1 ms, 2 s of a tumble about all
/// three axes of an asymmetric body).
#[test]
fn conserves_energy_and_angular_momentum_without_inputs_or_drag() {
    let mut p = paper();
    (p.ix, p.iy, p.iz) = (0.01, 0.02, 0.03);
    (p.k_phi, p.k_theta, p.k_psi, p.k_x, p.k_y, p.k_z) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let body = RigidBody::new(&p, Frame::X, None).unwrap();
    let inertia = Vector3::new(p.ix, p.iy, p.iz);
    let energy = |s: &RigidBodyState<f64>| {
        0.5 * p.mass * s.vel.norm_squared()
            + p.mass * p.g * s.pos.z
            + 0.5 * s.rate.dot(&inertia.component_mul(&s.rate))
    };
    let momentum = |s: &RigidBodyState<f64>| s.att * inertia.component_mul(&s.rate);
    let mut s = RigidBodyState {
        pos: Vector3::new(0.0, 0.0, 10.0),
        vel: Vector3::new(1.0, -2.0, 3.0),
        att: UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5),
        rate: Vector3::new(3.0, -1.0, 2.0),
        rotors: Vector4::zeros(),
    };
    let (e0, l0) = (energy(&s), momentum(&s));
    for k in 0..2000 {
        s = body.step(
            &NoDisturbance,
            &Vector4::zeros(),
            k as f64 * 1e-3,
            &s,
            1e-3,
            1,
        );
    }
    assert!(
        (energy(&s) - e0).abs() < 1e-9 * e0.abs(),
        "{} {e0}",
        energy(&s)
    );
    assert!(
        (momentum(&s) - l0).norm() < 1e-9 * l0.norm(),
        "{:?} {l0:?}",
        momentum(&s)
    );
    assert!((s.att.quaternion().norm() - 1.0).abs() < 1e-12);
}

/// A step of the command from 200 to 600 rad/s follows
/// Ω(t) = 600 − 400·e^{−t/τ_up}, and back down with τ_down, to RK4's error
/// on e^{−h/τ} ((h/τ)⁵/120 per step of the 400 rad/s gap, 7·10⁻⁶ over 50
/// steps at most; measured 1.3·10⁻⁶); commands past the limits are held at
/// them.
#[test]
fn motors_follow_their_first_order_lag_and_limits() {
    let p = paper();
    let lag = MotorLag {
        tau_up: 0.03,
        tau_down: 0.06,
    };
    let body = RigidBody::new(&p, Frame::Plus, Some(lag)).unwrap();
    let mut s = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 100.0), Vector4::repeat(200.0));
    let up = Vector4::repeat(600.0);
    for k in 0..50 {
        s = body.step(&NoDisturbance, &up, k as f64 * 1e-3, &s, 1e-3, 1);
    }
    let expected = 600.0 - 400.0 * (-0.05f64 / lag.tau_up).exp();
    assert!(
        (s.rotors.x - expected).abs() < 1e-5,
        "{} {expected}",
        s.rotors.x
    );
    let start = s.rotors.x;
    let down = Vector4::repeat(100.0);
    for k in 0..50 {
        s = body.step(&NoDisturbance, &down, k as f64 * 1e-3, &s, 1e-3, 1);
    }
    let expected = 100.0 + (start - 100.0) * (-0.05f64 / lag.tau_down).exp();
    assert!(
        (s.rotors.y - expected).abs() < 1e-5,
        "{} {expected}",
        s.rotors.y
    );
    let held = body.held(&Vector4::new(-5.0, 1e4, f64::NAN, 300.0));
    assert_eq!(
        held,
        Vector4::new(p.omega_min, p.omega_max, p.omega_min, 300.0)
    );
}

#[test]
fn bad_time_constants_are_named() {
    let lag = MotorLag {
        tau_up: 0.05,
        tau_down: 0.0,
    };
    let err = RigidBody::new(&paper(), Frame::X, Some(lag)).unwrap_err();
    assert_eq!(err.to_string(), "params.tau_down = 0: must be > 0");
}

/// Each preset is a valid vehicle that hovers level at equal rotor speeds
/// inside its limits, with u1 = m·g (the hover thrust of the mixer's model)
/// and a positive thrust margin.
#[test]
fn every_vehicle_preset_hovers_inside_its_rotor_limits() {
    for (name, _) in Vehicle::<f64>::PRESETS {
        let v = Vehicle::<f64>::preset(name).unwrap();
        let body = v.rigid_body().unwrap();
        let hover = v.params.hover_speed();
        let p = &v.params;
        assert!(
            hover > p.omega_min && hover < p.omega_max,
            "{name}: {hover}"
        );
        let rotors = Vector4::repeat(hover);
        let (thrust, torque) = body.wrench(&rotors);
        assert!((thrust - p.weight()).abs() < 1e-12 * p.weight(), "{name}");
        assert!(torque.norm() < 1e-12, "{name}: {torque:?}");
        let s = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0), rotors);
        let d = body.derivative(&s, &rotors, &Lumped::zero());
        assert!(d.vel.norm() < 1e-9 && d.rate.norm() < 1e-9, "{name}: {d:?}");
        let thrust_to_weight = (p.omega_max / hover).powi(2);
        assert!(thrust_to_weight > 1.5, "{name}: {thrust_to_weight}");
    }
    assert!(Vehicle::<f64>::preset("hummingbird").is_none());
}

/// The sources' figures, as the presets' doc comments state them: the
/// x500's yaw moment is its moment constant times its motor constant, the
/// arm the distance of (0.174, 0.174) m; hover 1 789 and 757 rad/s.
#[test]
fn presets_hold_their_sources_values() {
    let x500 = Vehicle::<f64>::x500();
    assert!((x500.params.drag_factor - 0.016 * 8.54858e-6).abs() < 1e-20);
    assert!((x500.params.arm_length - (2.0f64 * 0.174 * 0.174).sqrt()).abs() < 1e-15);
    assert!(
        (x500.params.hover_speed() - 757.5).abs() < 0.5,
        "{}",
        x500.params.hover_speed()
    );
    let cf = Vehicle::<f64>::crazyflie();
    assert!(
        (cf.params.hover_speed() - 1788.6).abs() < 0.5,
        "{}",
        cf.params.hover_speed()
    );
    assert_eq!(cf.frame, Frame::X);
    assert_eq!(Vehicle::<f64>::paper().params, Params::paper());
}

/// The faults act on the rigid body's rotors as on the paper plant's
/// mixer: in the plus frame a lost share, a stuck rotor and a thrust bias
/// give the wrench the faulted mixer gives.
#[test]
fn faults_change_the_rotors_as_through_the_mixer() {
    use quadsmc_core::model::actuator::Actuator;
    use quadsmc_core::{Fault, Faults};
    let p = paper();
    let mixer = Mixer::new(&p);
    let mut faults = Faults::none();
    for fault in [
        Fault::LossOfEffectiveness {
            motor: 0,
            fraction: 0.3,
            t0: 1.0,
        },
        Fault::Stuck {
            motor: 2,
            speed: 350.0,
            t0: 1.0,
        },
        Fault::ThrustBias {
            bias: -0.5,
            t0: 1.0,
        },
    ] {
        faults.push(fault).unwrap();
    }
    let rotors = Vector4::new(380.0, 410.0, 395.0, 402.0);
    let healthy = Actuator::Ideal(mixer).apply(&mixer.inputs(&rotors));
    let through_mixer = faults.apply(2.0, &mixer, &healthy);
    let mut body = RigidBody::new(&p, Frame::Plus, None).unwrap();
    // Before the onset, nothing changes.
    assert_eq!(
        faults.rotor_faults(0.5),
        quadsmc_core::model::faults::RotorFaults::none()
    );
    body.set_faults(faults.rotor_faults(2.0));
    let s = RigidBodyState::at_rest(Vector3::zeros(), rotors);
    let after = body.step(&NoDisturbance, &rotors, 2.0, &s, 1e-3, 1);
    assert_eq!(after.rotors[2], 350.0, "a stuck rotor runs at its speed");
    let (thrust, torque) = body.wrench(&after.rotors);
    let u = through_mixer.inputs;
    let l = p.arm_length;
    assert!((thrust - u.x).abs() < 1e-12, "{thrust} {}", u.x);
    assert!((torque.x - l * u.y).abs() < 1e-12);
    assert!((torque.y - l * u.z).abs() < 1e-12);
    assert!((torque.z - u.w).abs() < 1e-15);
    // With motor lag, a stuck rotor does not move toward its command.
    let lag = MotorLag {
        tau_up: 0.02,
        tau_down: 0.02,
    };
    let mut lagged = RigidBody::new(&p, Frame::Plus, Some(lag)).unwrap();
    lagged.set_faults(faults.rotor_faults(2.0));
    let fast = Vector4::repeat(600.0);
    let later = lagged.step(&NoDisturbance, &fast, 2.0, &s, 0.1, 100);
    assert_eq!(later.rotors[2], 350.0);
    assert!(
        later.rotors[0] > 590.0,
        "a rotor not stuck follows: {}",
        later.rotors[0]
    );
}
