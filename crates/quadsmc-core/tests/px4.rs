//! PX4's cascade stage by stage against PX4's equations
//! (`PositionControl.cpp`, `ControlMath.cpp`, `AttitudeControl.cpp`,
//! `RateControl.cpp`), then the whole controller: hover equilibrium, the
//! normalization, two rates against one, bad input.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use nalgebra::{Quaternion, UnitQuaternion, Vector2, Vector3};
use proptest::prelude::*;
use quadsmc_core::control::px4::attitude::{rate_setpoint, AttitudeGains};
use quadsmc_core::control::px4::position::{constrain_xy, PositionControl, PositionGains};
use quadsmc_core::control::px4::rate::{RateControl, RateGains, Saturation};
use quadsmc_core::control::px4::thrust_attitude::thrust_to_roll_pitch;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::{
    ActuatorSaturation, CascadeOptions, Controller, Measurement, Normalization, Px4, Px4Gains,
    Reference, State,
};

const G: f64 = 9.81;

fn x500() -> (Vehicle<f64>, Px4<f64>) {
    let v = Vehicle::<f64>::x500();
    let options = CascadeOptions {
        frame: v.frame,
        ..CascadeOptions::for_params(&v.params)
    };
    (
        v,
        Px4::new(&v.params, Px4Gains::default(), options).unwrap(),
    )
}

fn position_gains() -> PositionGains<f64> {
    PositionGains::new(&Px4Gains::default(), 0.5, G)
}

fn at(pos: Vector3<f64>) -> Reference<f64> {
    Reference::hold(pos, 0.0)
}

fn tilt_of(t: &Vector3<f64>) -> f64 {
    (t.z / t.norm()).acos()
}

/// Position P then velocity P on the first step (no integral, no
/// derivative yet): v_sp = MPC_XY_P·e, a = MPC_XY_VEL_P_ACC·v_sp, and the
/// thrust axis leans as (a_x, a_y, g); vertically a = MPC_Z_VEL_P_ACC·
/// MPC_Z_P·e_z and T = h·(1 + a_z/g).
#[test]
fn position_p_then_velocity_p() {
    let k = position_gains();
    let mut pc = PositionControl::new(5.0);
    let sp = pc.update(
        &k,
        &Vector3::zeros(),
        &Vector3::zeros(),
        &at(Vector3::new(1.0, -0.5, 0.0)),
        0.01,
    );
    let (ax, ay) = (1.8 * 0.95 * 1.0, 1.8 * 0.95 * -0.5);
    assert!((sp.thrust.x / sp.thrust.z - ax / G).abs() < 1e-12);
    assert!((sp.thrust.y / sp.thrust.z - ay / G).abs() < 1e-12);
    assert!(
        (sp.thrust.z - 0.5).abs() < 1e-12,
        "no vertical demand: t_z = h"
    );
    assert_eq!(sp.pos_error, Vector3::new(-1.0, 0.5, 0.0));

    let mut pc = PositionControl::new(5.0);
    let sp = pc.update(
        &k,
        &Vector3::zeros(),
        &Vector3::zeros(),
        &at(Vector3::new(0.0, 0.0, 0.5)),
        0.01,
    );
    let az = 4.0 * 1.0 * 0.5;
    assert!((sp.thrust.z - 0.5 * (1.0 + az / G)).abs() < 1e-12);
    assert!(!sp.thrust_limited && !sp.tilt_limited);
}

/// The reference's velocity and acceleration are fed forward.
#[test]
fn velocity_and_acceleration_feed_forward() {
    let k = position_gains();
    let mut pc = PositionControl::new(5.0);
    let r = Reference {
        vel: Vector3::new(1.0, 0.0, 0.0),
        acc: Vector3::new(0.0, 2.0, 0.0),
        ..at(Vector3::zeros())
    };
    let sp = pc.update(&k, &Vector3::zeros(), &Vector3::zeros(), &r, 0.01);
    assert!((sp.thrust.x / sp.thrust.z - 1.8 * 1.0 / G).abs() < 1e-12);
    assert!((sp.thrust.y / sp.thrust.z - 2.0 / G).abs() < 1e-12);
}

/// `constrainXY`: the position part keeps priority over the feedforward.
#[test]
fn horizontal_velocity_limit_keeps_the_position_part_first() {
    let v0 = nalgebra::Vector2::<f64>::new(3.0, 0.0);
    let v1 = nalgebra::Vector2::<f64>::new(0.0, 10.0);
    let v = constrain_xy(&v0, &v1, 5.0);
    assert!((v.norm() - 5.0).abs() < 1e-12);
    assert!((v.x - 3.0).abs() < 1e-12, "v0 kept whole: {v}");
    let v = constrain_xy(&nalgebra::Vector2::new(8.0, 0.0), &v1, 5.0);
    assert!((v - nalgebra::Vector2::new(5.0, 0.0)).norm() < 1e-12);
    assert_eq!(constrain_xy(&v0, &v1, 20.0), v0 + v1);
}

/// A large horizontal demand tilts the thrust axis by exactly
/// MPC_TILTMAX_AIR, and the collective is T = h/cos(tilt) (the vertical
/// part still holds the weight).
#[test]
fn tilt_limit_is_exactly_mpc_tiltmax_air() {
    let k = position_gains();
    let mut pc = PositionControl::new(5.0);
    let sp = pc.update(
        &k,
        &Vector3::zeros(),
        &Vector3::zeros(),
        &at(Vector3::new(50.0, 30.0, 0.0)),
        0.01,
    );
    assert!(sp.tilt_limited);
    assert!((tilt_of(&sp.thrust) - 45f64.to_radians()).abs() < 1e-12);
    assert!(
        (sp.thrust.y / sp.thrust.x - 0.6).abs() < 1e-12,
        "direction kept"
    );
    assert!((sp.thrust.z - 0.5).abs() < 1e-12);

    // The same through the whole controller: the setpoint's attitude.
    let (v, mut px4) = x500();
    let m = Measurement::from_state(&State::zero());
    let sp = px4.position_step(&m, &at(Vector3::new(50.0, 30.0, 0.0)), 0.01);
    let (phi, theta) = (sp.attitude.x, sp.attitude.y);
    assert!(sp.limits.tilt);
    assert!(((phi.cos() * theta.cos()).acos() - 45f64.to_radians()).abs() < 1e-12);
    assert!((sp.thrust * 45f64.to_radians().cos() - v.params.weight()).abs() < 1e-9);
}

/// The collective stays within MPC_THR_MIN..MPC_THR_MAX; with the vertical
/// demand saturated the horizontal margin MPC_THR_XY_MARG is kept.
#[test]
fn thrust_limits_and_horizontal_margin() {
    let k = position_gains();
    let r_up = at(Vector3::new(0.0, 0.0, 100.0));
    let sp =
        PositionControl::new(5.0).update(&k, &Vector3::zeros(), &Vector3::zeros(), &r_up, 0.01);
    assert!(sp.thrust_limited);
    assert!((sp.thrust.norm() - 1.0).abs() < 1e-12, "MPC_THR_MAX");

    let r_down = at(Vector3::new(0.0, 0.0, -100.0));
    let sp = PositionControl::new(5.0).update(
        &k,
        &Vector3::zeros(),
        &Vector3::new(0.0, 0.0, 5.0),
        &r_down,
        0.01,
    );
    assert!(sp.thrust_limited);
    assert!((sp.thrust.norm() - 0.12).abs() < 1e-12, "MPC_THR_MIN");

    // Up and sideways at once: the vertical part gets at most √(1 − 0.3²).
    let r = at(Vector3::new(100.0, 0.0, 100.0));
    let sp = PositionControl::new(5.0).update(&k, &Vector3::zeros(), &Vector3::zeros(), &r, 0.01);
    assert!(
        (sp.thrust.z - (1.0f64 - 0.09).sqrt()).abs() < 1e-12,
        "{}",
        sp.thrust
    );
    assert!((sp.thrust.xy().norm() - 0.3).abs() < 1e-12);
    assert!((sp.thrust.norm() - 1.0).abs() < 1e-12);

    // Through the controller: u1 = MPC_THR_MAX·T_max.
    let (_, mut px4) = x500();
    let m = Measurement::from_state(&State::zero());
    let sp = px4.position_step(&m, &r_up, 0.01);
    assert!(sp.limits.thrust);
    assert!((sp.thrust - px4.normalization().thrust_max).abs() < 1e-9);
}

/// PX4's anti-windup: vertically the integrator stops while the thrust
/// is at MPC_THR_MAX and the error asks for more; horizontally the
/// tracking anti-windup unwinds it while the tilt limit holds the output;
/// unsaturated, both integrate.
#[test]
fn velocity_integrator_stops_when_the_thrust_saturates() {
    let k = position_gains();
    let (zero, dt) = (Vector3::zeros(), 0.01);
    let mut pc = PositionControl::new(5.0);
    for _ in 0..100 {
        pc.update(&k, &zero, &zero, &at(Vector3::new(0.0, 0.0, 100.0)), dt);
    }
    assert_eq!(pc.integrator().z, 0.0, "saturated up: no windup");

    let mut pc = PositionControl::new(5.0);
    for _ in 0..100 {
        pc.update(&k, &zero, &zero, &at(Vector3::new(0.0, 0.0, 0.1)), dt);
    }
    let expected = 2.0 * 0.1 * 1.0; // MPC_Z_VEL_I_ACC · v_sp · 1 s
    assert!(
        (pc.integrator().z - expected).abs() < 1e-9,
        "{}",
        pc.integrator()
    );

    let mut pc = PositionControl::new(5.0);
    for _ in 0..100 {
        pc.update(&k, &zero, &zero, &at(Vector3::new(100.0, 0.0, 0.0)), dt);
    }
    assert!(
        pc.integrator().x < 0.0,
        "tilt-limited: unwound, {}",
        pc.integrator()
    );

    let mut pc = PositionControl::new(5.0);
    for _ in 0..100 {
        pc.update(&k, &zero, &zero, &at(Vector3::new(0.1, 0.0, 0.0)), dt);
    }
    let expected = 0.4 * 0.95 * 0.1 * 1.0;
    assert!(
        (pc.integrator().x - expected).abs() < 1e-9,
        "{}",
        pc.integrator()
    );
}

/// PX4's `bodyzToAttitude`, column by column as PX4 writes it (z up
/// here): the reference the closed form of `thrust_to_roll_pitch` is
/// checked against.
fn bodyz_to_attitude(t: &Vector3<f64>, yaw: f64) -> UnitQuaternion<f64> {
    let body_z = if t.norm_squared() < f64::EPSILON {
        Vector3::z()
    } else {
        t.normalize()
    };
    let y_c = Vector3::new(-yaw.sin(), yaw.cos(), 0.0);
    let mut body_x = y_c.cross(&body_z);
    if body_z.z < 0.0 {
        body_x = -body_x;
    }
    if body_z.z.abs() < 1e-6 {
        body_x = Vector3::z();
    }
    let body_x = body_x.normalize();
    let body_y = body_z.cross(&body_x);
    let r = nalgebra::Matrix3::from_columns(&[body_x, body_y, body_z]);
    UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(r))
}

proptest! {
    /// `thrustToAttitude`: the roll and pitch of the closed form are those
    /// of PX4's construction (whose yaw is the heading itself) for thrust
    /// vectors anywhere above the horizon and any heading, and the body z
    /// is along t.
    #[test]
    fn thrust_to_attitude_is_pxs_construction(
        tx in -2.0..2.0f64, ty in -2.0..2.0f64, tz in 1e-3..2.0f64, yaw in -3.1..3.1f64,
    ) {
        let t = Vector3::new(tx, ty, tz);
        let (roll, pitch, psi) = bodyz_to_attitude(&t, yaw).euler_angles();
        let ours = thrust_to_roll_pitch(&t, yaw);
        prop_assert!((ours.x - roll).abs() < 1e-12 && (ours.y - pitch).abs() < 1e-12);
        prop_assert!((psi - yaw).abs() < 1e-12);
        let q = UnitQuaternion::from_euler_angles(ours.x, ours.y, yaw);
        prop_assert!((q * Vector3::z() - t.normalize()).norm() < 1e-12);
    }
}

/// A zero thrust vector is level, PX4's "up".
#[test]
fn zero_thrust_is_level() {
    assert_eq!(
        thrust_to_roll_pitch(&Vector3::zeros(), 0.4),
        Vector2::zeros()
    );
    assert_eq!(
        bodyz_to_attitude(&Vector3::zeros(), 0.0),
        UnitQuaternion::identity()
    );
}

/// PX4's `AttitudeControl::update` in its own order, in the world frame
/// (z up here): the reference the body-frame form of `rate_setpoint` is
/// checked against.
fn pxs_attitude_error(q: &UnitQuaternion<f64>, q_d: &UnitQuaternion<f64>, w: f64) -> Vector3<f64> {
    let canonical = |q: Quaternion<f64>| if q.w < 0.0 { -q } else { q };
    let e_z = q * Vector3::z();
    let e_z_d = q_d * Vector3::z();
    let dot = 1.0 + e_z.dot(&e_z_d);
    let q_red = if dot < 4e-5 {
        *q_d
    } else {
        let axis = e_z.cross(&e_z_d);
        UnitQuaternion::new_normalize(Quaternion::new(dot, axis.x, axis.y, axis.z)) * q
    };
    let mix = canonical((q_red.inverse() * q_d).into_inner());
    let yaw = Quaternion::new(
        (w * mix.w.clamp(-1.0, 1.0).acos()).cos(),
        0.0,
        0.0,
        (w * mix.k.clamp(-1.0, 1.0).asin()).sin(),
    );
    let q_weighted = q_red * UnitQuaternion::new_normalize(yaw);
    canonical((q.inverse() * q_weighted).into_inner()).imag() * 2.0
}

proptest! {
    /// The attitude error equals PX4's sequence on random attitudes and
    /// setpoints, for yaw weights 0, 0.4 and 1, with the setpoint's thrust
    /// axis anywhere, near the opposite of the measured one too.
    #[test]
    fn attitude_error_is_pxs_sequence(
        att in prop::array::uniform3(-3.1..3.1f64),
        att_d in prop::array::uniform3(-3.1..3.1f64),
        opposite in prop::bool::weighted(0.2),
        weight in prop::sample::select(vec![0.0, 0.4, 1.0]),
    ) {
        let q = UnitQuaternion::from_euler_angles(att[0], att[1] / 2.0, att[2]);
        let q_d = if opposite {
            let near_pi = std::f64::consts::PI - att_d[0].abs() / 300.0;
            q * UnitQuaternion::from_euler_angles(near_pi, 0.0, att_d[2])
        } else {
            UnitQuaternion::from_euler_angles(att_d[0], att_d[1] / 2.0, att_d[2])
        };
        let ours = rate_setpoint(&att_gains(weight), &q, &q_d, 0.0).error;
        let theirs = pxs_attitude_error(&q, &q_d, weight);
        prop_assert!((ours - theirs).norm() < 1e-9, "{} vs {}", ours, theirs);
    }
}

fn att_gains(weight: f64) -> AttitudeGains<f64> {
    AttitudeGains::new(&Px4Gains {
        mc_yaw_weight: weight,
        ..Px4Gains::default()
    })
}

/// The yaw weight: a yaw error with a tilt error corrects the tilt first
/// (weight 0: the roll and pitch rates are the tilt's alone and no yaw);
/// a small yaw error alone is corrected at MC_YAW_P whatever the weight;
/// a large one at w of it, then scaled by 1/w (PX4's compensation).
#[test]
fn yaw_weight_puts_the_tilt_first() {
    let q = UnitQuaternion::identity();
    let both = UnitQuaternion::from_euler_angles(0.3, 0.0, 1.0);
    // The tilt alone: the shortest turn of the thrust axis to q_d's.
    let tilt_only =
        UnitQuaternion::rotation_between(&Vector3::z(), &(both * Vector3::z())).unwrap();
    let tilt = rate_setpoint(&att_gains(0.4), &q, &tilt_only, 0.0).rate;
    assert!((tilt.xy() - tilt_only.imag().xy() * 2.0 * 4.0).norm() < 1e-12);
    assert!(tilt.z.abs() < 1e-12);

    let none = rate_setpoint(&att_gains(0.0), &q, &both, 0.0).rate;
    assert!((none - tilt).norm() < 1e-12, "weight 0: tilt only, {none}");
    let weighted = rate_setpoint(&att_gains(0.4), &q, &both, 0.0).rate;
    let full = rate_setpoint(&att_gains(1.0), &q, &both, 0.0).rate;
    let gap = |r: Vector3<f64>| (r.xy() - tilt.xy()).norm();
    assert!(gap(weighted) < gap(full), "{weighted} vs {full}");
    assert!(weighted.z > 0.0 && full.z > 0.0);

    let yaw = |psi: f64, w: f64| {
        rate_setpoint(
            &att_gains(w),
            &q,
            &UnitQuaternion::from_euler_angles(0.0, 0.0, psi),
            0.0,
        )
        .rate
        .z
    };
    assert!((yaw(1.0, 0.4) - 2.8 / 0.4 * 2.0 * (0.2f64).sin()).abs() < 1e-12);
    assert!((yaw(1.0, 1.0) - 2.8 * 2.0 * (0.5f64).sin()).abs() < 1e-12);
    assert!((yaw(1e-3, 0.4) / 1e-3 - 2.8).abs() < 1e-5);
}

/// The yaw-rate feedforward enters about the world's z, in body axes
/// (R(q)ᵀ·ẑ·ψ̇_d); the rate limits hold each axis at MC_*RATE_MAX.
#[test]
fn yaw_rate_feed_forward_and_rate_limits() {
    let k = att_gains(0.4);
    let q = UnitQuaternion::from_euler_angles(0.4, 0.0, 0.0);
    let sp = rate_setpoint(&k, &q, &q, 0.5);
    let expected = Vector3::new(0.0, 0.4f64.sin(), 0.4f64.cos()) * 0.5;
    assert!((sp.rate - expected).norm() < 1e-12, "{}", sp.rate);
    assert_eq!(sp.limited, [false; 3]);

    let axis = nalgebra::Unit::new_normalize(Vector3::new(1.0, -1.0, 0.0));
    let q_d = UnitQuaternion::from_axis_angle(&axis, 2.5);
    let sp = rate_setpoint(&k, &UnitQuaternion::identity(), &q_d, 20.0);
    assert_eq!(sp.rate.x, 220f64.to_radians());
    assert_eq!(sp.rate.y, -220f64.to_radians());
    assert_eq!(sp.rate.z, 200f64.to_radians());
    assert_eq!(sp.limited, [true; 3]);
}

/// The rate PID: P on the error, feedforward on the setpoint, D on the
/// measured angular acceleration (not the error), I limited to
/// MC_*_INT_LIM and stopped in the direction the allocator saturated.
#[test]
fn rate_pid_feed_forward_derivative_and_integrator() {
    let g = Px4Gains {
        mc_rollrate_ff: 0.5,
        ..Px4Gains::default()
    };
    let k = RateGains::<f64>::new(&g);
    let none = Saturation::default();
    let mut rc = RateControl::new(0.0);
    let u = rc.update(
        &k,
        &Vector3::new(1.0, 0.0, 0.0),
        &Vector3::new(1.0, 0.0, 0.0),
        0.002,
        &none,
    );
    assert!((u.x - 0.5).abs() < 1e-15, "feedforward only: {u}");

    // A step of the measured rate with the setpoint moving with it: only
    // D answers (−K_D·ω̇, unfiltered here).
    let mut rc = RateControl::new(0.0);
    rc.update(&k, &Vector3::zeros(), &Vector3::zeros(), 0.002, &none);
    let k_no_ff = RateGains::<f64>::new(&Px4Gains::default());
    let u = rc.update(
        &k_no_ff,
        &Vector3::new(0.01, 0.0, 0.0),
        &Vector3::new(0.01, 0.0, 0.0),
        0.002,
        &none,
    );
    assert!((u.x - -0.003 * 0.01 / 0.002).abs() < 1e-12, "{u}");

    let error = Vector3::new(0.5, -0.5, 0.5);
    let mut rc = RateControl::new(0.0);
    for _ in 0..10_000 {
        rc.update(&k_no_ff, &Vector3::zeros(), &error, 0.002, &none);
    }
    assert_eq!(
        rc.integrator(),
        Vector3::new(0.3, -0.3, 0.3),
        "MC_*_INT_LIM"
    );

    let sat = Saturation {
        positive: [true, false, false],
        negative: [false, true, false],
    };
    let mut rc = RateControl::new(0.0);
    for _ in 0..100 {
        rc.update(&k_no_ff, &Vector3::zeros(), &error, 0.002, &sat);
    }
    let i = rc.integrator();
    assert_eq!((i.x, i.y), (0.0, 0.0), "no windup into the saturations");
    assert!(i.z > 0.0);
    for _ in 0..100 {
        rc.update(&k_no_ff, &Vector3::zeros(), &-error, 0.002, &sat);
    }
    let i = rc.integrator();
    assert!(i.x < 0.0 && i.y > 0.0, "away from them it integrates: {i}");
}

/// `set_actuator_saturation` stops the rate integrator in the direction
/// of the last torque (PX4's `setSaturationStatus`).
#[test]
fn actuator_saturation_feeds_the_rate_anti_windup() {
    let run = |saturated: bool, steps: usize| {
        let (_, mut px4) = x500();
        let m = Measurement::from_state(&State {
            att: Vector3::new(-0.2, 0.0, 0.0),
            ..State::zero()
        });
        let r = at(Vector3::zeros());
        for _ in 0..steps {
            px4.step(&m, &r, 0.002);
            px4.set_actuator_saturation(ActuatorSaturation {
                torque: [saturated, false, false],
                thrust: false,
            });
        }
        px4.integrators().1.x
    };
    // The first step's integration (no torque yet to tell a direction),
    // then none while the roll is reported cut.
    let first = run(true, 1);
    assert!(first > 0.0);
    assert_eq!(run(true, 50), first);
    assert!(run(false, 50) > 10.0 * first);
}

/// The normalization of the x500: h = m·g/(4bΩ_max²) and half the span of
/// the rotors' roll torque.
#[test]
fn x500_normalization() {
    let v = Vehicle::<f64>::x500();
    let n = Normalization::new(&v.params, v.frame).unwrap();
    let per_rotor = 8.54858e-6 * 1000.0 * 1000.0;
    assert!((n.thrust_max - 4.0 * per_rotor).abs() < 1e-9);
    assert!((n.hover - 2.0 * 9.81 / (4.0 * per_rotor)).abs() < 1e-12);
    assert!(
        (n.torque.x - 4.0 * 0.174 * per_rotor / 2.0).abs() < 1e-9,
        "{}",
        n.torque
    );
    assert!((n.torque.z - 4.0 * 0.016 * per_rotor / 2.0).abs() < 1e-9);
}

/// At rest on the reference: u1 = m·g and no torque, on every preset.
#[test]
fn hover_is_an_equilibrium() {
    for (name, make) in Vehicle::<f64>::PRESETS {
        let v = make();
        let options = CascadeOptions {
            frame: v.frame,
            ..CascadeOptions::for_params(&v.params)
        };
        let mut px4 = Px4::new(&v.params, Px4Gains::default(), options).unwrap();
        let s = State {
            pos: Vector3::new(1.0, 2.0, 3.0),
            att: Vector3::new(0.0, 0.0, 0.4),
            ..State::zero()
        };
        let r = Reference::hold(s.pos, 0.4);
        for _ in 0..100 {
            let out = px4.step(&Measurement::from_state(&s), &r, 0.002);
            assert!(
                (out.inputs.x - v.params.weight()).abs() < 1e-9 * v.params.weight(),
                "{name}"
            );
            assert!(
                out.inputs.fixed_rows::<3>(1).norm() < 1e-12,
                "{name}: {}",
                out.inputs
            );
            assert_eq!(out.limits, Default::default(), "{name}");
        }
    }
}

/// Two rates (position_step, then attitude_step) are the one-rate step.
#[test]
fn two_rates_fly_as_one() {
    let (_, mut one) = x500();
    let (_, mut two) = x500();
    let r = Reference {
        vel: Vector3::new(0.5, 0.0, 0.1),
        ..at(Vector3::new(1.0, -1.0, 2.0))
    };
    let mut s = State::zero();
    for k in 0..50 {
        s.att = Vector3::new(0.01 * k as f64, -0.02, 0.3);
        s.rate = Vector3::new(0.1, 0.05, -0.02);
        let m = Measurement::from_state(&s);
        let a = one.step(&m, &r, 0.002);
        let sp = two.position_step(&m, &r, 0.002);
        let b = two.attitude_step(&m, &sp, 0.002);
        assert_eq!(a, b);
    }
}

/// Bad input gives the safe output and changes nothing.
#[test]
fn bad_input_is_safe() {
    let (v, mut px4) = x500();
    let m = Measurement::from_state(&State::zero());
    let r = at(Vector3::new(1.0, 0.0, 0.0));
    px4.step(&m, &r, 0.002);
    let before = px4;
    let mut bad = m;
    bad.vel.y = f64::NAN;
    let out = px4.step(&bad, &r, 0.002);
    assert!(out.limits.invalid_input);
    assert_eq!(out.inputs.x, v.params.weight());
    assert_eq!(px4, before);
    let sp = px4.position_step(&m, &r, 0.0);
    assert!(sp.limits.invalid_input);
    let mut never_set = sp;
    never_set.thrust = 0.0;
    assert!(
        px4.attitude_step(&m, &never_set, 0.002)
            .limits
            .invalid_input
    );
    assert_eq!(px4, before);
}

/// A vehicle whose rotors cannot lift it is refused, as are gains outside
/// PX4's ranges.
#[test]
fn refuses_what_cannot_fly() {
    let mut v = Vehicle::<f64>::x500();
    v.params.omega_max = 300.0;
    let options = CascadeOptions::for_params(&v.params);
    let e = Px4::new(&v.params, Px4Gains::default(), options).unwrap_err();
    assert_eq!(e.field, "omega_max");
    let v = Vehicle::<f64>::x500();
    let options = CascadeOptions::for_params(&v.params);
    for (field, gains) in [
        (
            "mpc_tiltmax_air",
            Px4Gains {
                mpc_tiltmax_air: 90.0,
                ..Px4Gains::default()
            },
        ),
        (
            "mpc_thr_max",
            Px4Gains {
                mpc_thr_max: 1.2,
                ..Px4Gains::default()
            },
        ),
        (
            "mc_yaw_weight",
            Px4Gains {
                mc_yaw_weight: 1.5,
                ..Px4Gains::default()
            },
        ),
        (
            "mc_roll_p",
            Px4Gains {
                mc_roll_p: -1.0,
                ..Px4Gains::default()
            },
        ),
    ] {
        assert_eq!(
            Px4::new(&v.params, gains, options).unwrap_err().field,
            field
        );
    }
}

/// In the firmware's precision too: hover is an equilibrium.
#[test]
fn f32_hover() {
    let v = Vehicle::<f32>::x500();
    let options = CascadeOptions {
        frame: v.frame,
        ..CascadeOptions::for_params(&v.params)
    };
    let mut px4 = Px4::new(&v.params, Px4Gains::default(), options).unwrap();
    let out = px4.step(
        &Measurement::from_state(&State::zero()),
        &Reference::hold(Vector3::zeros(), 0.0),
        0.002,
    );
    assert!((out.inputs.x - v.params.weight()).abs() < 1e-5);
    assert!(!out.limits.invalid_input);
}

/// What the C ABI's storage must hold (`QS_CONTROLLER_SIZE`, 1024 B).
#[test]
fn px4_fits_the_c_storage() {
    let size = core::mem::size_of::<Px4<f32>>();
    println!(
        "Px4<f32>: {size} B, AnyController<f32>: {} B",
        core::mem::size_of::<quadsmc_core::AnyController<f32>>()
    );
    assert!(size <= 1024);
}
