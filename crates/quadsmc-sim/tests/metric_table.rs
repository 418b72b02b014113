//! The metric table (`summary::METRICS`) says what a summary holds: each
//! metric's value is its summary field's, its window is the one its value
//! goes missing for, and docs/metrics.md defines every one.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeSet;

use quadsmc_sim::summary::{Window, BATCH_METRICS, METRICS, U2_TOTAL_VARIATION};
use quadsmc_sim::{simulate, ControllerKind, Scenario};

#[test]
fn every_metric_reads_its_own_summary_field() {
    let mut s = Scenario::load("paper").unwrap();
    s.set_duration(12.0).unwrap();
    let summary = simulate(&s, ControllerKind::Asmc).unwrap().summary;
    let json = serde_json::to_value(&summary).unwrap();
    for m in METRICS {
        let value = (m.value)(&summary);
        let field = if m.key == U2_TOTAL_VARIATION.key {
            &json["input_total_variation"][1]
        } else {
            &json[m.key]
        };
        assert_eq!(field.as_f64(), value, "{}", m.key);
        assert!(
            value.is_some(),
            "{}: a 12 s paper run has every metric",
            m.key
        );
    }
}

#[test]
fn a_windowed_metric_is_missing_when_the_run_ends_before_its_window() {
    let mut s = Scenario::load("paper").unwrap();
    // Past neither transient_s (5 s) nor steady_state_s (10 s).
    s.set_duration(1.0).unwrap();
    let summary = simulate(&s, ControllerKind::Pc).unwrap().summary;
    for m in METRICS {
        match m.window {
            Window::Transient | Window::SteadyState => {
                assert_eq!((m.value)(&summary), None, "{}", m.key)
            }
            // A settling time may be missing too (the error never settles
            // in 1 s); every other whole-run metric has a value.
            Window::Run if m.key.starts_with("settling") => {}
            Window::Run => assert!((m.value)(&summary).is_some(), "{}", m.key),
        }
    }
}

#[test]
fn keys_are_unique_and_the_batch_metrics_are_metrics() {
    let keys: BTreeSet<&str> = METRICS.iter().map(|m| m.key).collect();
    assert_eq!(keys.len(), METRICS.len());
    for m in BATCH_METRICS {
        assert!(keys.contains(m.key), "{}", m.key);
    }
}

#[test]
fn docs_define_every_metric_with_its_unit_and_window() {
    let docs = include_str!("../../../docs/metrics.md");
    for m in METRICS {
        let start = format!("| `{}` | ", m.key);
        let row = docs
            .lines()
            .find(|l| l.starts_with(&start))
            .unwrap_or_else(|| panic!("docs/metrics.md has no row for `{}`", m.key));
        let cells: Vec<&str> = row.trim_matches('|').split(" | ").map(str::trim).collect();
        let window = match m.window {
            Window::Run => "whole run",
            Window::Transient => "t ≥ transient_s",
            Window::SteadyState => "t ≥ steady_state_s",
        };
        assert_eq!(cells.get(1), Some(&m.unit), "`{}`'s unit", m.key);
        assert_eq!(cells.last(), Some(&window), "`{}`'s window", m.key);
    }
}
