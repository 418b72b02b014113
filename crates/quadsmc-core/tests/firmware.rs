//! The host's f32 run of the paper scenario, the reference for the
//! Cortex-M4F firmware (`examples/firmware-cortex-m4`).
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

use nalgebra::Vector3;
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::{
    Actuator, ConfigError, Controller, Helix, Measurement, Mixer, PaperSinusoids, Params, PcMode,
    Plant, ProposedController, State, Trajectory,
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
    let mut pc = ProposedController::paper(&params, PcMode::Robust)?;
    let mut state = State {
        pos: Vector3::new(0.5, 0.5, 0.0),
        att: Vector3::new(0.05, 0.05, 0.05),
        vel: Vector3::new(0.0, 0.0, 0.01),
        rate: Vector3::zeros(),
    };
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

/// The `e_pos t=<s> <m>` lines of a firmware log.
fn parse_log(text: &str) -> Vec<(u32, f32)> {
    text.lines()
        .filter_map(|line| {
            let rest = line.trim().strip_prefix("e_pos t=")?;
            let (t, e) = rest.split_once(' ')?;
            Some((t.parse().ok()?, e.trim().parse().ok()?))
        })
        .collect()
}

#[test]
fn firmware_agrees_with_host_f32() -> Result<(), ConfigError<f32>> {
    let host = host_f32_errors()?;
    for (t, e) in &host {
        println!("host f32: e_pos t={t} {e:.6}");
    }
    let final_error = host.last().map_or(f32::NAN, |&(_, e)| e);
    assert!(
        final_error < 0.1,
        "host f32 run did not converge: {final_error}"
    );
    let Ok(path) = std::env::var("QUADSMC_FIRMWARE_LOG") else {
        println!("QUADSMC_FIRMWARE_LOG not set: host run only (make firmware compares)");
        return Ok(());
    };
    let text = std::fs::read_to_string(&path).unwrap_or_default();
    let firmware = parse_log(&text);
    assert_eq!(
        firmware.iter().map(|p| p.0).collect::<Vec<_>>(),
        host.iter().map(|p| p.0).collect::<Vec<_>>(),
        "firmware log {path} lacks the reporting times"
    );
    let mut worst = 0.0_f32;
    for (&(t, fw), &(_, h)) in firmware.iter().zip(&host) {
        let diff = (fw - h).abs();
        worst = worst.max(diff);
        println!("t = {t:2} s   firmware {fw:.6}   host {h:.6}   |diff| {diff:.2e} m");
        assert!(
            diff <= TOLERANCE_M + TOLERANCE_REL * h,
            "t = {t} s: firmware {fw} vs host {h}"
        );
    }
    println!("firmware vs host f32: max |diff| {worst:.2e} m (tolerance {TOLERANCE_M:e} m + {TOLERANCE_REL:e}·|e|)");
    Ok(())
}
