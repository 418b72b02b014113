//! The paper's comparison: every controller on one scenario, measured the
//! same way, printed next to the claims of the paper's Table 4 (the
//! paper's four, [`ControllerKind::PAPER`], then the field's baselines,
//! which the paper makes no claim about).

use std::collections::BTreeMap;
use std::fmt::Write;
use std::sync::atomic::AtomicBool;

use serde::Serialize;

use crate::controllers::ControllerKind;
use crate::output::{Output, Staged};
use crate::runner::{simulate_into, simulate_staged, Run, SimError};
use crate::scenario::Scenario;
use crate::sink::Until;
use crate::summary::{
    Summary, ATTITUDE_OVERSHOOT, CHATTERING_INDEX, DISTURBANCE_REJECTION, FINAL_POSITION_ERROR,
    METRICS, SETTLING_TIME,
};

/// The paper's Table 4, per controller in [`ControllerKind::PAPER`] order
/// (SBC, BSMC, ASMC, PC), under the row it is a claim about: a metric's
/// key, or `estimates` for the row of the estimates adapted.
pub const PAPER_CLAIMS: [(&str, [&str; 4]); 5] = [
    (
        SETTLING_TIME.key,
        [">10 s (oscill.)", "~4-6 s", "~4-6 s", "~1 s"],
    ),
    (
        ATTITUDE_OVERSHOOT.key,
        ["very high", "high", "moderate", "very low"],
    ),
    (
        CHATTERING_INDEX.key,
        ["low", "severe", "moderate", "negligible"],
    ),
    (
        DISTURBANCE_REJECTION.key,
        ["poor", "good", "good", "excellent"],
    ),
    (ESTIMATES_ROW, ["no", "no", "gains only", "params + dist."]),
];

/// The key of the comparison's last row, the estimates each controller
/// adapts.
const ESTIMATES_ROW: &str = "estimates";

/// `quadsmc compare --json`: the scenario's name and each controller's summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Scenario name.
    pub scenario: String,
    /// Summary per controller name.
    pub controllers: BTreeMap<String, Summary>,
}

/// Flies every controller ([`ControllerKind::ALL`]), each on a thread of
/// its own; with `traces` (one file per controller, in that order) each run's
/// trace is streamed to its file and staged ([`simulate_staged`]): the
/// caller commits the files once every run (and whatever else it writes)
/// is complete, so that a failure writes none. Once `stop` is set the
/// runs end within [`crate::sink::PROCEED_EVERY`] steps with an error. A
/// panic in a run is passed on.
pub fn run_all(
    scenario: &Scenario,
    traces: Option<&[Output]>,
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

/// The measured Table 4 with the paper's claim under each number: the
/// status, the metrics of [`METRICS`] but the final error (a Monte Carlo
/// column, not a row of the comparison), the estimates adapted.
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
    let status = cell(&|s| match (s.diverged_at_s, s.lost_at_s) {
        (Some(t), _) => format!("diverged {t:.2} s"),
        (None, Some(t)) => format!("lost {t:.2} s"),
        (None, None) => "completed".into(),
    });
    let estimates = cell(&|s| match s.final_estimates.len() {
        0 => "none".into(),
        n => format!("{n}"),
    });
    let rows: Vec<(String, Vec<String>, &str)> = std::iter::once(("status".into(), status, ""))
        .chain(
            METRICS
                .iter()
                .filter(|m| m.key != FINAL_POSITION_ERROR.key)
                .map(|m| {
                    let label = m.label.replace("{band}", &band.to_string());
                    (label, cell(&|s| m.cell(s)), m.key)
                }),
        )
        .chain([("estimates adapted".into(), estimates, ESTIMATES_ROW)])
        .collect();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Table 4, scenario `{}`: measured, with the paper's claim below (in parentheses)",
        c.scenario
    );
    let _ = write!(out, "{:<30}", "metric");
    for kind in ControllerKind::ALL {
        let _ = write!(out, "{:>18}", kind.name().to_uppercase());
    }
    let _ = writeln!(out);
    for (name, cells, key) in rows {
        let _ = write!(out, "{name:<30}");
        for v in &cells {
            let _ = write!(out, "{v:>18}");
        }
        let _ = writeln!(out);
        if let Some((_, claims)) = PAPER_CLAIMS.iter().find(|(k, _)| *k == key) {
            let _ = write!(out, "{:<30}", "");
            // The paper's claims stand under its four columns, which
            // lead the table; the field's baselines have none.
            for v in claims {
                let _ = write!(out, "{:>18}", format!("({v})"));
            }
            let _ = writeln!(out);
        }
    }
    out
}
