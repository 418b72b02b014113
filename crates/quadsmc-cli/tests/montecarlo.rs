//! `quadsmc montecarlo`: its messages, its CSV (the library's rows, one
//! per run) and its table, and a signal that stops it keeping the finished
//! runs.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use quadsmc_sim::montecarlo::parse_list;
use quadsmc_sim::{ControllerKind, MonteCarlo, Scenario};

mod common;
use common::quadsmc;

/// The paper's scenario, shortened.
fn paper(duration: f64) -> Scenario {
    let mut s = Scenario::load("paper").unwrap();
    s.duration = duration;
    s
}

#[test]
fn cli_bad_variation_exits_2_naming_the_spec() {
    let (code, out, err) = quadsmc(&[
        "montecarlo",
        "paper",
        "--runs",
        "2",
        "--vary",
        "mass=±20%,ix=10%",
    ]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert_eq!(
        err.trim(),
        "quadsmc: variation `ix=10%`: range `10%`: expected ±P%, A..B or ±D"
    );
    let (code, _, err) = quadsmc(&["montecarlo", "paper", "--runs", "0"]);
    assert_eq!(
        (code, err.trim()),
        (2, "quadsmc: runs = 0: must be in 1..=1000000000")
    );
}

#[test]
fn cli_writes_one_csv_row_per_run_and_the_distribution() {
    let dir = std::env::temp_dir().join(format!("quadsmc-montecarlo-{}", std::process::id()));
    let (code, out, err) = quadsmc(&[
        "montecarlo",
        "paper",
        "--runs",
        "4",
        "--duration",
        "1",
        "--controller",
        "sbc",
        "--vary",
        "mass=±20%,disturbance_scale=0..2",
        "--seed",
        "5",
        "--threads",
        "2",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["controller"], "sbc");
    assert_eq!(
        (v["runs"].as_u64(), v["diverged"].as_u64()),
        (Some(4), Some(0))
    );
    assert_eq!(v["seed"], 5);
    for key in ["median", "p5", "p95", "count"] {
        assert!(v["metrics"]["rms_position_error_m"].get(key).is_some());
    }
    let text = std::fs::read_to_string(dir.join("montecarlo.csv")).unwrap();
    assert_eq!(text.lines().count(), 5);
    assert!(text.starts_with("run,mass,disturbance_scale,status,divergence_reason,diverged_at_s,"));
    // The CLI's rows are the library's.
    let s = paper(1.0);
    let vary = parse_list("mass=±20%,disturbance_scale=0..2").unwrap();
    let mut expected = Vec::new();
    MonteCarlo::new(&s, ControllerKind::Sbc, vary, 4, 5)
        .unwrap()
        .run(Some(1), &|| ())
        .unwrap()
        .write_csv(&mut expected)
        .unwrap();
    assert_eq!(text, String::from_utf8(expected).unwrap());
    let (code, table, _) = quadsmc(&["montecarlo", "paper", "--runs", "2", "--duration", "0.5"]);
    assert_eq!(code, 0);
    assert!(table.contains("completed 2, lost 0, diverged 0"), "{table}");
}

/// Ctrl-C (SIGINT) during `quadsmc montecarlo --out`: exit 130, and the
/// CSV holds a header and exactly the finished runs, 0..n in order.
#[cfg(unix)]
#[test]
fn sigint_leaves_a_complete_csv_of_the_finished_runs() {
    a_signal_leaves_a_complete_csv_of_the_finished_runs("INT", 130);
}

/// SIGTERM (`kill`, or a batch scheduler at a job's time limit) stops the
/// batch as Ctrl-C does: exit 143 (128 + 15), the finished runs kept.
#[cfg(unix)]
#[test]
fn sigterm_leaves_a_complete_csv_of_the_finished_runs() {
    a_signal_leaves_a_complete_csv_of_the_finished_runs("TERM", 143);
}

#[cfg(unix)]
fn a_signal_leaves_a_complete_csv_of_the_finished_runs(signal: &str, code: i32) {
    let dir = std::env::temp_dir().join(format!("quadsmc-sig{signal}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_quadsmc"))
        .args([
            "montecarlo",
            "paper",
            "--runs",
            "100000",
            "--duration",
            "1",
            "--out",
        ])
        .arg(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    common::signal_once_writing(&child, signal, &dir, 4096);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{stderr}");
    let text = std::fs::read_to_string(dir.join("montecarlo.csv")).unwrap();
    let runs: Vec<usize> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(
        !runs.is_empty() && runs.len() < 100_000,
        "{} rows",
        runs.len()
    );
    assert_eq!(runs, (0..runs.len()).collect::<Vec<_>>());
    assert!(text.ends_with('\n'));
    let flown = format!(
        "interrupted: {} of 100000 runs flown, their rows kept",
        runs.len()
    );
    assert!(stderr.contains(&flown), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains(&format!("interrupted: {} of 100000 runs flown", runs.len())));
    let _ = std::fs::remove_dir_all(&dir);
}
