//! Flies the paper's scenario (Table 3 initial state, sinusoidal
//! disturbances, helix, 20 s at 1 kHz, RK4 physics) with the proposed
//! controller in both modes and prints the position error along the way
//! and the final estimates.
//!
//! `cargo run --release --example paper_closed_loop`

use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::{
    Actuator, Controller, Helix, Measurement, Mixer, Mode, PaperSinusoids, Params, Plant,
    ProposedController, State, Trajectory,
};

fn main() {
    for mode in [Mode::Robust, Mode::AsPrinted] {
        fly(mode);
    }
}

fn fly(mode: Mode) {
    let params = Params::<f64>::paper();
    let plant = Plant::new(&params);
    let actuator = Actuator::Ideal(Mixer::new(&params));
    let trajectory = Helix::paper();
    let disturbance = PaperSinusoids::paper();
    let mut pc = match ProposedController::paper(&params, mode) {
        Ok(pc) => pc,
        Err(e) => {
            println!("PC refused the paper's parameters: {e}");
            return;
        }
    };
    let mut state = State::paper();
    let dt = 1e-3;
    let steps = 20_000;
    let report_at = [1_000, 2_000, 5_000, 10_000, 20_000];
    println!("PC, mode {mode:?}");
    for k in 0..=steps {
        let t = f64::from(k) * dt;
        let reference = trajectory.reference(t);
        if report_at.contains(&k) || k == 0 {
            let e = (state.pos - reference.pos).norm();
            println!("  t = {t:5.1} s   |e_pos| = {e:.4} m");
        }
        if !state.is_finite() || state.att.x.abs().max(state.att.y.abs()) > 1.5 {
            println!(
                "  diverged at t = {t:.3} s (state {})",
                if state.is_finite() {
                    "past 86 deg tilt"
                } else {
                    "NaN"
                }
            );
            return;
        }
        if k == steps {
            break;
        }
        let out = pc.step(&Measurement::from_state(&state), &reference, dt);
        let act = actuator.apply(&out.inputs);
        state = step_plant(&plant, &disturbance, &act, t, &state, dt, 1);
    }
    println!("  final estimates:");
    let estimates = pc.estimates();
    for (name, value) in pc.estimate_names().iter().zip(estimates.as_slice()) {
        println!("    {name:>10} = {value:+.5}");
    }
}
