//! The paper scenario through the runner for each controller, and a golden
//! trace that makes any change to the numerics visible.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use quadsmc_sim::sink::CsvSink;
use quadsmc_sim::{simulate, simulate_into, simulate_traced, ControllerKind, Scenario, Status};

/// Bounds measured on the paper scenario (robust settings, `quadsmc
/// compare paper`), with margin; they guard against regressions, they are
/// not the paper's claims. Measured: settling (5 %) 3.4–3.5 s for the paper's four,
/// max error after 5 s 0.045 (PC) to 0.078 m (SBC), chattering index
/// 0.0004 (PC, SBC), 0.38 (ASMC), 0.76 (BSMC). The paper's four:
/// PX4's cascade is not built for its vehicle (below).
#[test]
fn every_controller_flies_the_paper_scenario_without_diverging() {
    let scenario = Scenario::load("paper").unwrap();
    for kind in ControllerKind::PAPER {
        let (run, trace) = simulate_traced(&scenario, kind).unwrap();
        assert_eq!(run.status, Status::Completed, "{kind}");
        let s = &run.summary;
        let settling = s.settling_time_s.expect("settles");
        assert!(settling < 5.0, "{kind}: settling {settling} s");
        assert!(
            s.max_position_error_m.unwrap() < 0.15,
            "{kind}: max error {}",
            s.max_position_error_m.unwrap()
        );
        assert_eq!(trace.len(), 20_001);
        assert_eq!(run.rows, 20_001);
        assert_eq!(s.samples, 20_001);
    }
}

/// PX4's cascade with PX4's normalized defaults on the paper's vehicle:
/// Table 3's inertias leave its rotors 2.45 rad/s² of roll, the rate loop
/// closes at 0.37 1/s inside a 4 rad/s attitude loop, and the flight
/// tips over (docs/controllers.md). The normalization is one rule for
/// every vehicle, not tuned per result: this pins what it gives here.
#[test]
fn px4_on_the_paper_vehicle_diverges_as_documented() {
    let scenario = Scenario::load("paper").unwrap();
    let run = simulate(&scenario, ControllerKind::Px4).unwrap();
    assert!(
        matches!(run.status, Status::Diverged { .. }),
        "{:?}",
        run.status
    );
    let at = run.summary.diverged_at_s.unwrap();
    assert!((2.0..4.0).contains(&at), "diverged at {at} s");
}

/// PC is smooth and the sign-switching BSMC chatters: the paper's claim
/// that does reproduce.
#[test]
fn bsmc_chatters_and_pc_does_not() {
    let scenario = Scenario::load("paper").unwrap();
    let pc = simulate(&scenario, ControllerKind::Pc).unwrap().summary;
    let bsmc = simulate(&scenario, ControllerKind::Bsmc).unwrap().summary;
    assert!(
        pc.chattering_index.unwrap() < 0.01,
        "{}",
        pc.chattering_index.unwrap()
    );
    assert!(
        bsmc.chattering_index.unwrap() > 0.3,
        "{}",
        bsmc.chattering_index.unwrap()
    );
    assert!(bsmc.input_total_variation[1].unwrap() > 1000.0 * pc.input_total_variation[1].unwrap());
}

/// The as-printed PC fails on the paper scenario (see the core's test
/// `as_printed_pc_refuses_its_nan_and_fails_in_the_first_second`): its
/// first outputs are NaN, which it refuses, so the vehicle flies the safe
/// output on most steps (the summary counts them and the trace's
/// `invalid_input` column marks them) until the printed laws, finite
/// again, tip it past 90° within the first second.
#[test]
fn as_printed_pc_flies_its_safe_output_then_diverges() {
    let text = include_str!("../../../scenarios/paper.toml")
        .replace("mode = \"robust\"", "mode = \"as-printed\"")
        .replace("duration = 20.0", "duration = 2.0");
    let scenario = Scenario::from_toml(&text).unwrap();
    let (run, trace) = simulate_traced(&scenario, ControllerKind::Pc).unwrap();
    match run.status {
        Status::Diverged { t, reason } => {
            assert_eq!(reason.name(), "attitude-past-90deg");
            assert!(t < 1.0, "{t}");
        }
        Status::Completed => panic!("as printed should diverge"),
    }
    let safe = run.summary.safe_output_steps;
    assert!(
        safe * 2 > run.summary.samples,
        "{safe} of {}",
        run.summary.samples
    );
    let column = trace.column("invalid_input [-]").unwrap();
    assert_eq!(column.iter().filter(|x| **x == 1.0).count(), safe);
    assert_eq!(column[0], 1.0, "the first step is refused");
}

/// The trace is decimated, the metrics are not.
#[test]
fn log_decimation_thins_the_trace_only() {
    let text = include_str!("../../../scenarios/paper.toml")
        .replace("log_every = 1 ", "log_every = 10 ")
        .replace("duration = 20.0", "duration = 2.0");
    let thin = Scenario::from_toml(&text).unwrap();
    let full = Scenario {
        log_every: 1,
        ..thin.clone()
    };
    let (a, b) = (
        simulate_traced(&thin, ControllerKind::Pc).unwrap(),
        simulate_traced(&full, ControllerKind::Pc).unwrap(),
    );
    assert_eq!(a.1.len(), 201);
    assert_eq!(b.1.len(), 2001);
    assert_eq!(a.0.summary, b.0.summary);
    // Without a trace the metrics are the same too.
    assert_eq!(
        simulate(&thin, ControllerKind::Pc).unwrap().summary,
        a.0.summary
    );
    // A `log_every` of 0 set in code (TOML refuses it) logs every step,
    // where `k % log_every` used to panic; usize::MAX logs the first only.
    for (log_every, rows) in [(0, 2001), (usize::MAX, 1)] {
        let (_, trace) = simulate_traced(
            &Scenario {
                log_every,
                ..thin.clone()
            },
            ControllerKind::Pc,
        )
        .unwrap();
        assert_eq!(trace.len(), rows, "log_every {log_every}");
    }
}

/// 50 ms of the paper scenario with PC, every 5th step, streamed as CSV,
/// against a stored CSV. Set `QUADSMC_UPDATE_GOLDEN=1` to rewrite it after an intended
/// change of the numerics, and say why in the commit.
#[test]
fn short_paper_run_matches_the_golden_trace() {
    let text = include_str!("../../../scenarios/paper.toml")
        .replace("log_every = 1 ", "log_every = 5 ")
        .replace("duration = 20.0", "duration = 0.05");
    let scenario = Scenario::from_toml(&text).unwrap();
    let mut csv = Vec::new();
    simulate_into(&scenario, ControllerKind::Pc, &mut CsvSink::new(&mut csv)).unwrap();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/golden/paper_pc_50ms.csv"
    );
    if std::env::var_os("QUADSMC_UPDATE_GOLDEN").is_some() {
        std::fs::write(path, &csv).unwrap();
    }
    let golden = std::fs::read_to_string(path).unwrap();
    let fresh = String::from_utf8(csv).unwrap();
    let (g, f): (Vec<&str>, Vec<&str>) = (golden.lines().collect(), fresh.lines().collect());
    assert_eq!(g.len(), f.len());
    assert_eq!(g[0], f[0], "header changed");
    for (row, (gl, fl)) in g.iter().zip(&f).enumerate().skip(1) {
        for (col, (gv, fv)) in gl.split(',').zip(fl.split(',')).enumerate() {
            let (gv, fv): (f64, f64) = (gv.parse().unwrap(), fv.parse().unwrap());
            let tol = 1e-9 * gv.abs().max(1.0);
            assert!(
                (gv - fv).abs() <= tol,
                "row {row}, column `{}`: golden {gv}, now {fv}",
                g[0].split(',').nth(col).unwrap_or("?")
            );
        }
    }
}

/// Position at 100 Hz and attitude at 500 Hz in a 1 kHz tick (the
/// Crazyflie's split) flies the paper scenario with every controller.
/// Measured, RMS error after 5 s at 100/500 Hz against one rate of 1 kHz:
/// SBC 0.0543 / 0.0543 m, BSMC 0.0166 / 0.0128 m (its switch acts through
/// slower loops), ASMC 0.0155 / 0.0149 m, PC 0.0307 / 0.0307 m; max error
/// 0.045 to 0.078 m. The chattering index rises (SBC and PC 0.0004 →
/// 0.93): the 100 Hz thrust steps put power above the 50 Hz cut-off.
/// (The paper's four; SE3 has a test of its own below.)
#[test]
fn two_rates_fly_the_paper_scenario_with_every_controller() {
    let text = include_str!("../../../scenarios/paper.toml").replace(
        "control_rate = 1000.0",
        "control_rate = 1000.0\nposition_rate = 100.0\nattitude_rate = 500.0",
    );
    let scenario = Scenario::from_toml(&text).unwrap();
    assert_eq!((scenario.position_every, scenario.attitude_every), (10, 2));
    let one_rate = Scenario::load("paper").unwrap();
    for kind in ControllerKind::PAPER {
        let run = simulate(&scenario, kind).unwrap();
        assert_eq!(run.status, Status::Completed, "{kind}");
        let s = &run.summary;
        let reference = simulate(&one_rate, kind).unwrap().summary;
        let (rms, rms_1k) = (
            s.rms_position_error_m.unwrap(),
            reference.rms_position_error_m.unwrap(),
        );
        assert!(rms < 0.08, "{kind}: RMS {rms} m");
        assert!(
            rms < 1.5 * rms_1k,
            "{kind}: {rms} against {rms_1k} at 1 kHz"
        );
        assert!(s.max_position_error_m.unwrap() < 0.15, "{kind}");
    }
}

/// A loop rate that is not the control rate divided by a whole number, a
/// period past the controllers' MAX_DT (1 s), or a position step that
/// falls between attitude steps is refused, naming the field.
#[test]
fn loop_rates_must_divide_the_control_rate() {
    let paper = include_str!("../../../scenarios/paper.toml");
    for (control, keys, field) in [
        ("1000.0", "position_rate = 300.0", "position_rate"),
        ("1000.0", "attitude_rate = 2000.0", "attitude_rate"),
        ("1000.0", "attitude_rate = 0.0", "attitude_rate"),
        ("100.0", "position_rate = 0.5", "position_rate"),
        (
            "1000.0",
            "position_rate = 200.0\nattitude_rate = 500.0",
            "position_rate",
        ),
    ] {
        let text = paper.replace(
            "control_rate = 1000.0",
            &format!("control_rate = {control}\n{keys}"),
        );
        let err = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(
            err.starts_with(&format!("field `{field}` = ")),
            "{keys}: {err}"
        );
    }
    let ok = paper.replace(
        "control_rate = 1000.0",
        "control_rate = 1000.0\nposition_rate = 250.0\nattitude_rate = 500.0",
    );
    let s = Scenario::from_toml(&ok).unwrap();
    assert_eq!((s.position_every, s.attitude_every), (4, 2));
}

/// `hover-gust` on the rigid-body plant (the paper's vehicle, plus frame,
/// its rotors' limits through the allocation, the measurement converted
/// from the attitude quaternion and body rates) against the paper's plant. At
/// hover, where the Euler-rate model holds, SBC, ASMC and PC keep their
/// RMS error (measured: the same to four digits, 0.0017, 0.0012 and
/// 0.0013 m); 2 % bounds it. BSMC is not compared: at hover its switching
/// inputs chatter at |u2|, |u3| ≈ 1 400 N, about 90 times what the rotors
/// give (l·b·Ω_max² = 3.1 N·m of torque, u2 = 15 N); the allocation cuts
/// them, BSMC loses its attitude after 3 s and the measured RMS is 13 m.
#[test]
fn hover_on_the_rigid_body_plant_matches_the_paper_plant() {
    let text = include_str!("../../../scenarios/hover-gust.toml");
    let paper = Scenario::from_toml(text).unwrap();
    let start = text.find("[actuator]").unwrap();
    let end = start + text[start..].find("\n\n").unwrap_or(text.len() - start);
    let rigid_text = format!("plant = \"rigid-body\"\n{}{}", &text[..start], &text[end..]);
    let rigid = Scenario::from_toml(&rigid_text).unwrap();
    for kind in [
        ControllerKind::Sbc,
        ControllerKind::Asmc,
        ControllerKind::Pc,
    ] {
        let a = simulate(&paper, kind).unwrap().summary;
        let b = simulate(&rigid, kind).unwrap().summary;
        assert_eq!(b.status, "completed", "{kind}");
        let (x, y) = (
            a.rms_position_error_m.unwrap(),
            b.rms_position_error_m.unwrap(),
        );
        assert!(
            (x - y).abs() < 0.02 * x,
            "{kind}: paper {x}, rigid body {y}"
        );
    }
}

/// SE3 flies the paper scenario as a PD does: it has no integral and no
/// estimate, so the paper's position disturbance Δ4..6 = sin(t + 0.1)
/// (m/s², every axis) leaves its forced response, per axis
/// 1/|k_p − ω² + i·k_d·ω| at ω = 1 rad/s: 0.147 m in x and y (k_p = 6.5,
/// k_d = 4), 0.060 m in z (15, 9); the three in phase, the largest norm
/// 0.217 m. Measured after 5 s: max 0.2244 m (the attitude loop's lag and
/// the attitude disturbance add 3 %), at one rate and at 100/500 Hz.
#[test]
fn se3_flies_the_paper_scenario_with_the_forced_response_of_its_pd() {
    let axis = |kp: f64, kd: f64| 1.0 / ((kp - 1.0).powi(2) + kd * kd).sqrt();
    let (x, z) = (axis(6.5, 4.0), axis(15.0, 9.0));
    let expected = (2.0 * x * x + z * z).sqrt();
    let two_rates = include_str!("../../../scenarios/paper.toml").replace(
        "control_rate = 1000.0",
        "control_rate = 1000.0\nposition_rate = 100.0\nattitude_rate = 500.0",
    );
    for scenario in [
        Scenario::load("paper").unwrap(),
        Scenario::from_toml(&two_rates).unwrap(),
    ] {
        let run = simulate(&scenario, ControllerKind::Se3).unwrap();
        assert_eq!(run.status, Status::Completed);
        let max = run.summary.max_position_error_m.unwrap();
        assert!(
            (max - expected).abs() < 0.1 * expected,
            "max error {max} m against the PD's forced response {expected} m"
        );
    }
}
