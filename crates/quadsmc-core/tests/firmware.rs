//! The host's f32 runs of the paper scenario and of the x500 helix (with
//! PC, SE3 and PX4), the references for the Cortex-M4F firmware
//! (`examples/firmware-cortex-m4`).
//!
//! Same scenario, same code as the firmware's `fly`: Table 3 initial state,
//! `PaperSinusoids`, helix, PC robust, 20 s at 1 kHz, one RK4 sub-step, f32.
//! Prints `e_pos t=<s> <m>` lines in the firmware's format. When
//! `QUADSMC_FIRMWARE_LOG` names a file holding the firmware's semihosting
//! output (`examples/firmware-cortex-m4/check.sh` sets it), every printed
//! error must agree with the host's within [`TOLERANCE_M`] +
//! [`TOLERANCE_REL`]·|e|. Both runs use the same f32-native elementary
//! functions and a correctly rounded `sqrt` (the host's, the M4F's
//! `vsqrt.f32`); they differ in codegen (the order and fusion of
//! operations), so they agree closely but need not be bitwise equal.

#![allow(clippy::expect_used)]

use nalgebra::Vector4;
use quadsmc_core::control::allocation::Allocation;
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::model::rigid_body::RigidBodyState;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::tuning::scaling::Scaling;
use quadsmc_core::{
    Actuator, AttitudeSetpoint, CascadeOptions, ConfigError, Controller, Helix, Measurement, Mixer,
    Mode, NoDisturbance, PaperSinusoids, Params, Plant, ProposedController, Px4, Px4Gains, Se3,
    Se3Gains, State, Trajectory,
};

/// Absolute part of the agreement tolerance (m).
const TOLERANCE_M: f32 = 1e-4;
/// Relative part of the agreement tolerance.
const TOLERANCE_REL: f32 = 1e-3;
/// Reporting times (control steps at 1 kHz).
const REPORT_AT: [u32; 5] = [1_000, 2_000, 5_000, 10_000, 20_000];

/// |e_pos| at [`REPORT_AT`], flown on the host in f32.
fn host_f32_errors() -> Result<Vec<(u32, f32)>, ConfigError<f32>> {
    let params = Params::<f32>::paper();
    let plant = Plant::new(&params);
    let actuator = Actuator::Ideal(Mixer::new(&params));
    let trajectory = Helix::paper();
    let disturbance = PaperSinusoids::paper();
    let mut pc = ProposedController::paper(&params, Mode::Robust)?;
    let mut state = State::paper();
    let dt = 1e-3_f32;
    let steps: u32 = 20_000;
    let mut out = Vec::new();
    for k in 0..=steps {
        let t = k as f32 * dt;
        let reference = trajectory.reference(t);
        if REPORT_AT.contains(&k) {
            out.push((k / 1000, (state.pos - reference.pos).norm()));
        }
        assert!(state.is_finite(), "diverged at step {k}");
        if k == steps {
            break;
        }
        let u = pc.step(&Measurement::from_state(&state), &reference, dt);
        let act = actuator.apply(&u.inputs);
        state = step_plant(&plant, &disturbance, &act, t, &state, dt, 1);
    }
    Ok(out)
}

/// PC for the x500 by the gain rule at 100/500 Hz, as the firmware's
/// `x500_pc_new` builds it.
fn x500_pc() -> Result<ProposedController<f32>, ConfigError<f32>> {
    let vehicle = Vehicle::<f32>::x500();
    Scaling::new(&vehicle, 100.0, 500.0)?.proposed_controller(&vehicle.params, Mode::Robust)
}

/// SE3 for the x500, RotorPy's gains with the rule's options, as the
/// firmware's `x500_se3_new` builds it.
fn x500_se3() -> Result<Se3<f32>, ConfigError<f32>> {
    let vehicle = Vehicle::<f32>::x500();
    let options =
        Scaling::new(&vehicle, 100.0, 500.0)?.options(&CascadeOptions::for_params(&vehicle.params));
    Se3::new(&vehicle.params, Se3Gains::rotorpy(), options)
}

/// PX4's cascade for the x500, PX4's defaults with the rule's options, as
/// the firmware's `x500_px4_new` builds it.
fn x500_px4() -> Result<Px4<f32>, ConfigError<f32>> {
    let vehicle = Vehicle::<f32>::x500();
    let options =
        Scaling::new(&vehicle, 100.0, 500.0)?.options(&CascadeOptions::for_params(&vehicle.params));
    Px4::new(&vehicle.params, Px4Gains::default(), options)
}

/// |e_pos| at [`REPORT_AT`] of the x500 on the paper's helix, flown as
/// the firmware's `fly_x500` flies it: the rigid body in f32 (one RK4 step
/// per 1 ms tick), `controller` (PC or SE3 as the rule builds them), the
/// position loop at 100 Hz and the attitude loop at 500 Hz fed from the
/// quaternion and the body rates, the inputs allocated to the rotors and
/// what they could not deliver fed back to the anti-windup. The
/// simulator's `x500-helix` scenario in f32.
fn host_f32_x500_errors(
    mut controller: impl Controller<f32>,
) -> Result<Vec<(u32, f32)>, ConfigError<f32>> {
    let vehicle = Vehicle::<f32>::x500();
    let body = vehicle.rigid_body()?;
    let allocation = Allocation::new(&vehicle.params, vehicle.frame).expect("x500 allocates");
    let trajectory = Helix::paper();
    let hover = vehicle.params.hover_speed();
    let mut state = RigidBodyState::at_rest(trajectory.reference(0.0).pos, Vector4::repeat(hover));
    let dt = 1e-3_f32;
    let steps: u32 = 20_000;
    let mut setpoint = AttitudeSetpoint::safe(vehicle.params.weight(), 0.0);
    let mut speeds = Vector4::repeat(hover);
    let mut out = Vec::new();
    for k in 0..=steps {
        let t = k as f32 * dt;
        let reference = trajectory.reference(t);
        if REPORT_AT.contains(&k) {
            out.push((k / 1000, (state.pos - reference.pos).norm()));
        }
        assert!(state.is_finite(), "diverged at step {k}");
        if k == steps {
            break;
        }
        let m = Measurement::from_quaternion(state.pos, state.vel, &state.att, state.rate);
        if k % 10 == 0 {
            setpoint = controller.position_step(&m, &reference, 10.0 * dt);
        }
        if k % 2 == 0 {
            let u = controller.attitude_step(&m, &setpoint, 2.0 * dt);
            let allocated = allocation.allocate(&u.inputs);
            controller.set_actuator_saturation(allocated.saturation());
            speeds = allocated.speeds;
        }
        state = body.step(&NoDisturbance, &speeds, t, &state, dt, 1);
    }
    Ok(out)
}

/// The `<prefix>e_pos t=<s> <m>` lines of a firmware log.
fn parse_log(text: &str, prefix: &str) -> Vec<(u32, f32)> {
    text.lines()
        .filter_map(|line| {
            let rest = line.trim().strip_prefix(prefix)?.strip_prefix("e_pos t=")?;
            let (t, e) = rest.split_once(' ')?;
            Some((t.parse().ok()?, e.trim().parse().ok()?))
        })
        .collect()
}

/// Every firmware error of one flight against the host's.
fn compare(name: &str, host: &[(u32, f32)], firmware: &[(u32, f32)]) {
    assert_eq!(
        firmware.iter().map(|p| p.0).collect::<Vec<_>>(),
        host.iter().map(|p| p.0).collect::<Vec<_>>(),
        "{name}: the firmware log lacks the reporting times"
    );
    let mut worst = 0.0_f32;
    for (&(t, fw), &(_, h)) in firmware.iter().zip(host) {
        let diff = (fw - h).abs();
        worst = worst.max(diff);
        println!("{name}: t = {t:2} s   firmware {fw:.6}   host {h:.6}   |diff| {diff:.2e} m");
        assert!(
            diff <= TOLERANCE_M + TOLERANCE_REL * h,
            "{name}: t = {t} s: firmware {fw} vs host {h}"
        );
    }
    println!("firmware vs host f32 ({name}): max |diff| {worst:.2e} m (tolerance {TOLERANCE_M:e} m + {TOLERANCE_REL:e}·|e|)");
}

#[test]
fn firmware_agrees_with_host_f32() -> Result<(), ConfigError<f32>> {
    let flights = [
        ("paper", "", host_f32_errors()?, 0.1),
        ("x500", "x500 ", host_f32_x500_errors(x500_pc()?)?, 0.1),
        (
            "x500-se3",
            "x500-se3 ",
            host_f32_x500_errors(x500_se3()?)?,
            0.1,
        ),
        // PX4's cascade tracks the helix 0.15-0.2 m behind (0.154 m RMS
        // in the simulator, docs/controllers.md).
        (
            "x500-px4",
            "x500-px4 ",
            host_f32_x500_errors(x500_px4()?)?,
            0.3,
        ),
    ];
    for (name, prefix, host, bound) in &flights {
        for (t, e) in host {
            println!("host f32: {prefix}e_pos t={t} {e:.6}");
        }
        let final_error = host.last().map_or(f32::NAN, |&(_, e)| e);
        assert!(
            final_error < *bound,
            "{name}: host f32 run did not converge: {final_error}"
        );
    }
    let Ok(path) = std::env::var("QUADSMC_FIRMWARE_LOG") else {
        println!("QUADSMC_FIRMWARE_LOG not set: host runs only (make firmware compares)");
        return Ok(());
    };
    let text = std::fs::read_to_string(&path).unwrap_or_default();
    for (name, prefix, host, _) in &flights {
        compare(name, host, &parse_log(&text, prefix));
    }
    Ok(())
}
