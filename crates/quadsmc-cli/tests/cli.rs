//! The `quadsmc` command line: exit codes and messages.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::quadsmc;

fn scratch(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("quadsmc-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn run_prints_json_metrics_and_writes_the_trace() {
    let csv = std::env::temp_dir().join(format!("quadsmc-run-{}.csv", std::process::id()));
    let (code, out, _) = quadsmc(&[
        "run",
        "paper",
        "--duration",
        "1",
        "--json",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "completed");
    assert_eq!(v["diverged"], false);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("t [s],x [m],y [m],z [m],phi [rad],theta [rad],psi [rad],vx [m/s]"));
    assert_eq!(text.lines().count(), 1 + 1001);
}

#[test]
fn compare_json_has_every_controller_and_the_contract_keys() {
    // PX4's cascade with PX4's defaults diverges on the paper's vehicle
    // (docs/controllers.md): the comparison is written whole and exits 1,
    // naming it alone.
    let (code, out, err) = quadsmc(&["compare", "paper", "--json"]);
    assert_eq!((code, err.trim()), (1, "quadsmc: px4 diverged"));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["scenario"], "paper");
    assert_eq!(v["controllers"]["px4"]["status"], "diverged");
    for name in ["sbc", "bsmc", "asmc", "pc", "se3", "px4"] {
        let c = &v["controllers"][name];
        for key in [
            "status",
            "diverged",
            "settling_time_s",
            "rms_position_error_m",
            "max_position_error_m",
            "attitude_overshoot_rad",
            "chattering_index",
            "disturbance_rejection_rms_m",
            "control_effort",
        ] {
            assert!(c.get(key).is_some(), "{name} lacks {key}");
        }
    }
}

#[test]
fn bad_input_exits_2_with_the_field_and_value() {
    let (code, _, err) = quadsmc(&["run", "paper", "--controller", "pid"]);
    assert_eq!(code, 2);
    assert_eq!(
        err.trim(),
        "quadsmc: --controller: unknown controller `pid`: must be one of pc, sbc, bsmc, asmc, se3, px4"
    );
    let (code, _, err) = quadsmc(&["run", "paper", "--duration", "-3"]);
    assert_eq!(
        (code, err.trim()),
        (2, "quadsmc: --duration: field `duration` = -3: must be > 0")
    );
    let (code, _, err) = quadsmc(&["run", "nowhere.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown scenario `nowhere.toml`"), "{err}");
    let bad = scratch(
        "bad.toml",
        &include_str!("../../../scenarios/paper.toml")
            .replace("preset = \"paper\"", "preset = \"paper\"\nmass = 0.0"),
    );
    let (code, _, err) = quadsmc(&["validate", bad.to_str().unwrap()]);
    assert_eq!(
        (code, err.trim()),
        (2, "quadsmc: field `vehicle.mass` = 0: must be > 0")
    );
}

#[test]
fn a_diverging_run_exits_1() {
    let printed = scratch(
        "printed.toml",
        &include_str!("../../../scenarios/paper.toml")
            .replace("mode = \"robust\"", "mode = \"as-printed\""),
    );
    let (code, out, err) = quadsmc(&["run", printed.to_str().unwrap(), "--json"]);
    assert_eq!(code, 1);
    assert!(err.contains("diverged at t = 0.7"), "{err}");
    // Issue 28, item 4: the steps it flew its safe output are counted.
    assert!(err.contains("flew its safe output"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["safe_output_steps"].as_u64().unwrap() > 300, "{v}");
}

/// Issue 28, item 4: a reference no controller can use is refused by
/// `validate` and `run` before anything flies (it flew the safe output on
/// every step and was called completed).
#[test]
fn an_unusable_reference_is_refused() {
    let wild = scratch(
        "wild.toml",
        &include_str!("../../../scenarios/paper.toml").replace("omega = 0.5", "omega = 1e200"),
    );
    for command in ["validate", "run"] {
        let (code, _, err) = quadsmc(&[command, wild.to_str().unwrap()]);
        assert_eq!(code, 2, "{command}: {err}");
        assert!(
            err.contains("field `trajectory` = 2.5e400")
                || err.contains("field `trajectory` = inf"),
            "{err}"
        );
        assert!(err.contains("within ±1e6"), "{err}");
    }
    // Messages give large numbers in short form, not 301 digits.
    let heavy = scratch(
        "heavy.toml",
        &include_str!("../../../scenarios/paper.toml")
            .replace("preset = \"paper\"", "preset = \"paper\"\nmass = 1e300"),
    );
    let (code, _, err) = quadsmc(&["validate", heavy.to_str().unwrap()]);
    assert_eq!(
        (code, err.trim()),
        (2, "quadsmc: field `vehicle.mass` = 1e300: must be <= 1000")
    );
}

/// Issue 28, item 5: a flight that loses the reference is `lost`, not
/// completed (exit 1), and the ideal actuator reports the rotors at their
/// limits. The lost flight: PC on the Crazyflie's helix with the paper's
/// loop speeds (σ_att = σ_pos = 1, no bandwidth clipped), which its 72 ms
/// motors cannot carry.
#[test]
fn a_lost_flight_is_lost_and_the_ideal_rotors_report_their_limits() {
    let unclipped = scratch(
        "crazyflie-unclipped.toml",
        &include_str!("../../../scenarios/crazyflie-helix.toml").replace(
            "gain_rule = \"scaled\"",
            "gain_rule = \"scaled\"\nsigma_att = 1.0\nsigma_pos = 1.0",
        ),
    );
    let (code, out, err) = quadsmc(&["run", unclipped.to_str().unwrap(), "--json"]);
    assert_eq!(code, 1, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "lost");
    assert!(v["lost_at_s"].as_f64().unwrap() > 2.0, "{v}");
    assert!(err.contains("the flight was lost at t = "), "{err}");
    let (code, out, _) = quadsmc(&["run", "paper", "--duration", "2", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["rotor_limit_share"].as_f64().unwrap() > 0.5, "{v}");
}

#[test]
fn scenarios_and_validate_succeed_on_good_input() {
    let (code, out, _) = quadsmc(&["scenarios"]);
    assert_eq!(code, 0);
    assert!(out.starts_with("paper "));
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.toml");
    let (code, out, _) = quadsmc(&["validate", path]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("ok (scenario `paper`"));
    for sub in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["compare", "--help"],
        vec!["scenarios", "--help"],
        vec!["validate", "--help"],
    ] {
        assert_eq!(quadsmc(&sub).0, 0, "{sub:?}");
    }
}

/// `quadsmc scenarios | head -1`: a stdout whose reader is gone ends the
/// command quietly with 141 (128 + SIGPIPE), not a panic (exit 101).
#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    use std::process::{Command, Stdio};
    for args in [
        &["scenarios"][..],
        &["run", "paper", "--duration", "0.01", "--json"][..],
    ] {
        // The reader is closed before the command starts: every write fails.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_quadsmc"))
            .args(args)
            .stdout(Stdio::from(writer))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(141), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

/// A run shorter than its metric windows prints `null` for what it could
/// not measure and `—` in tables, never 0.
#[test]
fn empty_metric_windows_are_null_not_zero() {
    let (code, out, err) = quadsmc(&["run", "paper", "--duration", "4", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "rms_position_error_m",
        "max_position_error_m",
        "chattering_index",
        "disturbance_rejection_rms_m",
    ] {
        assert!(v[key].is_null(), "{key}: {}", v[key]);
    }
    assert!(v["short_of_windows"]
        .as_str()
        .unwrap()
        .starts_with("the run ends at 4 s"));
    let (code, out, _) = quadsmc(&["compare", "hover-gust"]);
    assert_eq!(code, 1, "PX4 diverges on the paper's vehicle");
    let rms = out
        .lines()
        .find(|l| l.starts_with("RMS position error"))
        .unwrap();
    assert!(!rms.contains('—'), "a 20 s run fills every window: {rms}");
    let short = std::env::temp_dir().join(format!("quadsmc-short-{}.toml", std::process::id()));
    let text = include_str!("../../../scenarios/hover-gust.toml")
        .replace("duration = 20.0", "duration = 0.5");
    std::fs::write(&short, text).unwrap();
    let (code, out, _) = quadsmc(&["compare", short.to_str().unwrap()]);
    assert_eq!(code, 0);
    let rms = out
        .lines()
        .find(|l| l.starts_with("RMS position error"))
        .unwrap();
    let columns = quadsmc_sim::ControllerKind::ALL.len();
    assert_eq!(rms.matches('—').count(), columns, "{rms}");
}
