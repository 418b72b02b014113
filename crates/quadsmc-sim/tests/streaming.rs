//! The online metrics against the whole-record definitions of
//! `quadsmc_sim::record` on the paper scenario: the run's trace, kept at
//! every step, is the record; every metric but the chattering index is the
//! same number, bit for bit. The chattering index (now Welch's estimate,
//! see `quadsmc_sim::chattering`) is printed next to the whole-record FFT.
//! Measured, SBC / BSMC / ASMC / PC: Welch 6.8e-11 / 0.7648 / 0.3883 /
//! 2.0e-4, whole record 3.7e-4 / 0.7623 / 0.3813 / 3.6e-4. The two that
//! chatter agree to 2 %; the whole record's 3.7e-4 for the smooth two is
//! the leakage of its unwindowed edges, which the Hann window removes.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use quadsmc_sim::record;
use quadsmc_sim::trace::Trace;
use quadsmc_sim::{simulate_traced, ControllerKind, Scenario, Summary};

/// A column of the trace.
fn col(trace: &Trace, name: &str) -> Vec<f64> {
    trace.column(name).unwrap()
}

/// `run`'s summary with every metric recomputed from the whole trace by
/// the slice functions, as the simulator computed them before it streamed;
/// the chattering index by the whole-record FFT. What the trace does not
/// hold (status, estimates, band) stays as it was.
fn from_the_record(trace: &Trace, scenario: &Scenario, run: &Summary) -> Summary {
    let settings = &scenario.metrics;
    let t = col(trace, "t");
    let minus = |a: &str, b: &str| -> Vec<f64> {
        col(trace, a)
            .iter()
            .zip(col(trace, b))
            .map(|(x, y)| x - y)
            .collect()
    };
    let (ex, ey, ez) = (minus("x", "x_d"), minus("y", "y_d"), minus("z", "z_d"));
    let pos_error: Vec<f64> = (0..t.len())
        .map(|k| nalgebra::Vector3::new(ex[k], ey[k], ez[k]).norm())
        .collect();
    let att_error = [
        minus("phi", "phi_d"),
        minus("theta", "theta_d"),
        minus("psi", "psi_d"),
    ];
    let inputs = ["u1", "u2", "u3", "u4"].map(|u| col(trace, u));
    let k0 = t.partition_point(|&x| x < settings.transient_s);
    let weight = scenario.plant().weight();
    let effort: Vec<f64> = (0..t.len())
        .map(|k| {
            let [u1, u2, u3, u4] = inputs.each_ref().map(|u| u[k]);
            ((u1 - weight).powi(2) + u2 * u2 + u3 * u3 + u4 * u4).sqrt()
        })
        .collect();
    let (phi, theta) = (col(trace, "phi"), col(trace, "theta"));
    let tilt = (0..t.len())
        .map(|k| (phi[k].cos() * theta[k].cos()).clamp(-1.0, 1.0).acos())
        .fold(0.0, f64::max);
    let limited = col(trace, "rotor_limited");
    let mut s = run.clone();
    s.samples = t.len();
    s.settling_time_s = record::settling_time_relative(&t, &pos_error, 0.05);
    s.settling_time_band_s = record::settling_time(&t, &pos_error, settings.band_m);
    s.rms_position_error_m = record::rms_after(&t, &pos_error, settings.transient_s);
    s.max_position_error_m = record::max_abs_after(&t, &pos_error, settings.transient_s);
    s.attitude_overshoot_rad = att_error
        .iter()
        .map(|e| record::overshoot(e))
        .fold(0.0, f64::max);
    s.attitude_error_peak_rad = att_error
        .iter()
        .filter_map(|e| record::max_abs_after(&t, e, f64::NEG_INFINITY))
        .fold(0.0, f64::max);
    s.chattering_index = inputs
        .iter()
        .map(|u| {
            record::high_frequency_share(
                &u[k0..],
                scenario.control_rate,
                settings.chattering_cutoff_hz,
            )
        })
        .try_fold(0.0, |most: f64, share| share.map(|v| most.max(v)));
    s.input_total_variation = inputs
        .each_ref()
        .map(|u| record::total_variation_rate(&t[k0..], &u[k0..]));
    s.disturbance_rejection_rms_m = record::rms_after(&t, &pos_error, settings.steady_state_s);
    s.control_effort = record::integral_of_square(&t, &effort);
    s.final_position_error_m = *pos_error.last().unwrap();
    s.max_tilt_deg = tilt.to_degrees();
    s.rotor_limit_share = limited.iter().filter(|v| **v == 1.0).count() as f64 / t.len() as f64;
    s
}

#[test]
fn online_metrics_equal_the_whole_record_ones_on_the_paper_scenario() {
    let scenario = Scenario::load("paper").unwrap();
    assert_eq!(scenario.log_every, 1);
    let mut chattering = Vec::new();
    for kind in ControllerKind::ALL {
        let (run, trace) = simulate_traced(&scenario, kind).unwrap();
        if kind == ControllerKind::Px4 {
            // PX4's defaults diverge on the paper's vehicle
            // (docs/controllers.md): no window to compare.
            assert!(run.summary.diverged);
            continue;
        }
        let new = run.summary;
        let mut old = from_the_record(&trace, &scenario, &new);
        let (old_index, new_index) = (old.chattering_index.unwrap(), new.chattering_index.unwrap());
        println!("{kind}: chattering index whole-record {old_index:.3e}, Welch {new_index:.3e}");
        if old_index > 0.01 {
            assert!(
                (new_index / old_index - 1.0).abs() < 0.03,
                "{kind}: {new_index} against {old_index}"
            );
        } else {
            assert!(
                new_index < 1e-3 && old_index < 1e-3,
                "{kind}: {new_index}, {old_index}"
            );
        }
        if ControllerKind::PAPER.contains(&kind) {
            chattering.push((kind, old_index, new_index));
        }
        // Everything else is the same number.
        old.chattering_index = new.chattering_index;
        assert_eq!(old, new, "{kind}");
    }
    let order = |pick: fn(&(ControllerKind, f64, f64)) -> f64| {
        let mut by = chattering.clone();
        by.sort_by(|a, b| pick(a).total_cmp(&pick(b)));
        by.iter().map(|c| c.0).collect::<Vec<_>>()
    };
    // Of the paper's four, SBC and PC, both below 10⁻³ (the old index
    // could not tell them apart), may swap; ASMC and BSMC keep their places above them.
    let (old, new) = (order(|c| c.1), order(|c| c.2));
    assert_eq!(old[2..], new[2..]);
    assert_eq!(new[2..], [ControllerKind::Asmc, ControllerKind::Bsmc]);
}

#[test]
fn a_run_of_any_length_keeps_no_trace_unless_asked() {
    // An hour at 1 kHz, every step logged: refused in memory (with the
    // way out), flown without a trace.
    let mut long = Scenario::load("paper").unwrap();
    long.set_duration(3600.0).unwrap();
    let err = simulate_traced(&long, ControllerKind::Sbc).unwrap_err();
    assert_eq!(
        err.to_string(),
        "field `log_every` = 1: keeps 3.600001e6 trace rows in memory, more than 2e6; \
         a log_every of at least 2 keeps the run under it, or stream the trace to a file \
         (`quadsmc run --out`)"
    );
    long.log_every = 2;
    assert_eq!(long.check_trace_in_memory().unwrap(), 1_800_001);
}
