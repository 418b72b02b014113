//! The paper's comparison: the four controllers on one scenario, measured
//! the same way, printed next to the claims of the paper's Table 4.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::sync::atomic::AtomicBool;

use serde::Serialize;

use crate::controllers::ControllerKind;
use crate::output::{Output, Staged};
use crate::runner::{simulate_into, simulate_staged, Run, SimError};
use crate::scenario::Scenario;
use crate::sink::Until;
use crate::summary::{shown, Summary};

/// The paper's Table 4, per controller in [`ControllerKind::ALL`] order
/// (SBC, BSMC, ASMC, PC): settling time, attitude overshoot, chattering,
/// disturbance rejection, adaptation.
pub const PAPER_CLAIMS: [(&str, [&str; 4]); 5] = [
    (
        "settling time (5 %)",
        [">10 s (oscill.)", "~4-6 s", "~4-6 s", "~1 s"],
    ),
    (
        "attitude overshoot",
        ["very high", "high", "moderate", "very low"],
    ),
    (
        "input chattering",
        ["low", "severe", "moderate", "negligible"],
    ),
    (
        "disturbance rejection",
        ["poor", "good", "good", "excellent"],
    ),
    (
        "parameter adaptation",
        ["no", "no", "gains only", "params + dist."],
    ),
];

/// `quadsmc compare --json`: the scenario's name and each controller's summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Scenario name.
    pub scenario: String,
    /// Summary per controller name.
    pub controllers: BTreeMap<String, Summary>,
}

/// Flies all four controllers, each on a thread of its own; with `traces`
/// (one file per controller, in [`ControllerKind::ALL`] order) each run's
/// trace is streamed to its file and staged ([`simulate_staged`]): the
/// caller commits the files once every run (and whatever else it writes)
/// is complete, so that a failure writes none. Once `stop` is set the
/// runs end within [`crate::sink::PROCEED_EVERY`] steps with an error. A
/// panic in a run is passed on.
pub fn run_all(
    scenario: &Scenario,
    traces: Option<&[Output; 4]>,
    stop: &AtomicBool,
) -> Result<(Vec<Run>, Vec<Staged>), SimError> {
    std::thread::scope(|scope| {
        let handles: Vec<_> = ControllerKind::ALL
            .into_iter()
            .enumerate()
            .map(|(i, kind)| {
                let file = traces.and_then(|files| files.get(i));
                scope.spawn(move || match file {
                    Some(file) => simulate_staged(scenario, kind, file, stop)
                        .map(|(run, staged)| (run, Some(staged))),
                    None => {
                        simulate_into(scenario, kind, &mut Until { stop }).map(|run| (run, None))
                    }
                })
            })
            .collect();
        let (mut runs, mut staged) = (Vec::new(), Vec::new());
        for handle in handles {
            let (run, file) = handle
                .join()
                .unwrap_or_else(|e| std::panic::resume_unwind(e))?;
            runs.push(run);
            staged.extend(file);
        }
        Ok((runs, staged))
    })
}

/// The comparison of already flown runs.
pub fn comparison(scenario: &Scenario, runs: &[Run]) -> Comparison {
    Comparison {
        scenario: scenario.name.clone(),
        controllers: runs
            .iter()
            .map(|r| (r.controller.name().to_string(), r.summary.clone()))
            .collect(),
    }
}

fn seconds(x: Option<f64>) -> String {
    x.map_or_else(|| "never".to_string(), |v| format!("{v:.2} s"))
}

/// The measured Table 4 with the paper's claim under each number.
pub fn table(c: &Comparison) -> String {
    let summaries: Vec<Option<&Summary>> = ControllerKind::ALL
        .iter()
        .map(|k| c.controllers.get(k.name()))
        .collect();
    let cell = |f: &dyn Fn(&Summary) -> String| -> Vec<String> {
        summaries
            .iter()
            .map(|s| s.map_or_else(|| "-".to_string(), f))
            .collect()
    };
    let band = summaries
        .iter()
        .flatten()
        .map(|s| s.band_m)
        .next()
        .unwrap_or(0.1);
    let rows: Vec<(String, Vec<String>, Option<usize>)> = vec![
        (
            "status".into(),
            cell(&|s| match (s.diverged_at_s, s.lost_at_s) {
                (Some(t), _) => format!("diverged {t:.2} s"),
                (None, Some(t)) => format!("lost {t:.2} s"),
                (None, None) => "completed".into(),
            }),
            None,
        ),
        (
            "settling time (5 %)".into(),
            cell(&|s| seconds(s.settling_time_s)),
            Some(0),
        ),
        (
            format!("settling time ({band} m band)"),
            cell(&|s| seconds(s.settling_time_band_s)),
            None,
        ),
        (
            "RMS position error [m]".into(),
            cell(&|s| shown(s.rms_position_error_m, 4)),
            None,
        ),
        (
            "max position error [m]".into(),
            cell(&|s| shown(s.max_position_error_m, 4)),
            None,
        ),
        (
            "max tilt [deg]".into(),
            cell(&|s| format!("{:.1}", s.max_tilt_deg)),
            None,
        ),
        (
            "rotors at a limit [% steps]".into(),
            cell(&|s| format!("{:.1}", 100.0 * s.rotor_limit_share)),
            None,
        ),
        (
            "safe output flown [steps]".into(),
            cell(&|s| s.safe_output_steps.to_string()),
            None,
        ),
        (
            "attitude overshoot [rad]".into(),
            cell(&|s| format!("{:.4}", s.attitude_overshoot_rad)),
            Some(1),
        ),
        (
            "attitude error peak [rad]".into(),
            cell(&|s| format!("{:.4}", s.attitude_error_peak_rad)),
            None,
        ),
        (
            "chattering index [-]".into(),
            cell(&|s| shown(s.chattering_index, 4)),
            Some(2),
        ),
        (
            "u2 total variation [N/s]".into(),
            cell(&|s| shown(s.input_total_variation[1], 1)),
            None,
        ),
        (
            "disturbance rejection [m]".into(),
            cell(&|s| shown(s.disturbance_rejection_rms_m, 4)),
            Some(3),
        ),
        (
            "control effort".into(),
            cell(&|s| format!("{:.1}", s.control_effort)),
            None,
        ),
        (
            "estimates adapted".into(),
            cell(&|s| match s.final_estimates.len() {
                0 => "none".into(),
                n => format!("{n}"),
            }),
            Some(4),
        ),
    ];
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Table 4, scenario `{}`: measured, with the paper's claim below (in parentheses)",
        c.scenario
    );
    let _ = writeln!(
        out,
        "{:<30}{:>18}{:>18}{:>18}{:>18}",
        "metric", "SBC", "BSMC", "ASMC", "PC"
    );
    for (name, cells, claim) in rows {
        let _ = write!(out, "{name:<30}");
        for v in &cells {
            let _ = write!(out, "{v:>18}");
        }
        let _ = writeln!(out);
        if let Some((_, claims)) = claim.and_then(|i| PAPER_CLAIMS.get(i)) {
            let _ = write!(out, "{:<30}", "");
            for v in claims {
                let _ = write!(out, "{:>18}", format!("({v})"));
            }
            let _ = writeln!(out);
        }
    }
    out
}
