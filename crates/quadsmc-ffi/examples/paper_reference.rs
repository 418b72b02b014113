//! The Rust f32 runs the C test `tests/c/fly_paper.c` compares the C ABI
//! with: the paper scenario (Table 3 initial state, `PaperSinusoids`,
//! helix, 20 s at 1 kHz, one RK4 step per millisecond, f32) flown by the
//! core directly, as `crates/quadsmc-core/tests/firmware.rs` flies it, for
//! each controller at one rate and for PC at two rates (position 100 Hz,
//! attitude 500 Hz). The baselines' gains come from PC's by the core's
//! matching rule, as the C ABI builds them; SE3 flies RotorPy's gains
//! ([`Se3Gains::rotorpy`]), the C ABI's default for it.
//!
//! Prints, for each flight, `<flight> e_pos t=<s> <m>` at 1, 2, 5, 10 and
//! 20 s and `<flight> estimate <name> <value>` at 20 s. `make ffi` writes
//! it to `target/ffi/reference.txt` in the same run that builds and flies
//! the C test.
//!
//! `cargo run --release -p quadsmc-ffi --example paper_reference`

use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::tuning::matching;
use quadsmc_core::{
    Actuator, AdaptationOptions, Asmc, AttitudeSetpoint, Bsmc, BsmcGains, CascadeOptions,
    ConfigError, Controller, Helix, Limits, Measurement, Mixer, Mode, PaperSinusoids, Params,
    PcBounds, PcGains, Plant, ProposedController, Sbc, Se3, Se3Gains, State, Trajectory,
};

/// Reporting times (control steps at 1 kHz).
const REPORT_AT: [u32; 5] = [1_000, 2_000, 5_000, 10_000, 20_000];

/// How a flight runs its two loops.
#[derive(Clone, Copy)]
enum Rates {
    /// `step` every millisecond.
    One,
    /// `position_step` every 10 ms, `attitude_step` every 2 ms.
    Two,
}

fn main() -> Result<(), ConfigError<f32>> {
    let params = Params::<f32>::paper();
    let limits = Limits::for_params(&params);
    let pc = PcGains::paper();
    let bounds = PcBounds::default();
    let adaptation = AdaptationOptions::default();
    let switching = BsmcGains::paper().switching;
    let new_pc = || {
        ProposedController::new(
            &params,
            pc,
            bounds,
            CascadeOptions {
                adaptation,
                mode: Mode::Robust,
                ..CascadeOptions::new(limits)
            },
        )
    };
    fly("pc", &mut new_pc()?, Rates::One);
    fly(
        "sbc",
        &mut Sbc::new(&params, matching::sbc(&pc), CascadeOptions::new(limits))?,
        Rates::One,
    );
    let bsmc = matching::bsmc(&pc, switching);
    fly(
        "bsmc",
        &mut Bsmc::new(&params, bsmc, CascadeOptions::new(limits))?,
        Rates::One,
    );
    let asmc = matching::asmc(&pc, &bounds);
    fly(
        "asmc",
        &mut Asmc::new(
            &params,
            asmc,
            CascadeOptions {
                adaptation,
                ..CascadeOptions::new(limits)
            },
        )?,
        Rates::One,
    );
    fly(
        "se3",
        &mut Se3::new(&params, Se3Gains::rotorpy(), CascadeOptions::new(limits))?,
        Rates::One,
    );
    fly("pc-two-rate", &mut new_pc()?, Rates::Two);
    Ok(())
}

/// Flies the paper scenario with `controller` and prints its lines.
fn fly(name: &str, controller: &mut dyn Controller<f32>, rates: Rates) {
    let params = Params::<f32>::paper();
    let plant = Plant::new(&params);
    let actuator = Actuator::Ideal(Mixer::new(&params));
    let trajectory = Helix::paper();
    let disturbance = PaperSinusoids::paper();
    let mut state = State::paper();
    let dt = 1e-3_f32;
    let steps: u32 = 20_000;
    let mut setpoint = AttitudeSetpoint::safe(params.weight(), 0.0);
    let mut inputs = nalgebra::Vector4::new(params.weight(), 0.0, 0.0, 0.0);
    for k in 0..=steps {
        let t = k as f32 * dt;
        let reference = trajectory.reference(t);
        if REPORT_AT.contains(&k) {
            let e = (state.pos - reference.pos).norm();
            println!("{name} e_pos t={} {e:.9}", k / 1000);
        }
        if k == steps {
            break;
        }
        let m = Measurement::from_state(&state);
        match rates {
            Rates::One => inputs = controller.step(&m, &reference, dt).inputs,
            Rates::Two => {
                if k % 10 == 0 {
                    setpoint = controller.position_step(&m, &reference, 10.0 * dt);
                }
                if k % 2 == 0 {
                    inputs = controller.attitude_step(&m, &setpoint, 2.0 * dt).inputs;
                }
            }
        }
        let act = actuator.apply(&inputs);
        state = step_plant(&plant, &disturbance, &act, t, &state, dt, 1);
    }
    let estimates = controller.estimates();
    for (n, v) in controller.estimate_names().iter().zip(estimates.as_slice()) {
        println!("{name} estimate {n} {v:.9e}");
    }
}
