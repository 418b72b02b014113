//! `quadsmc robustness` and `quadsmc vehicles`: the four controllers on
//! each scenario of a list, one row per scenario and controller, as a
//! plain or a markdown table.

use std::sync::atomic::AtomicBool;

use clap::Args;
use quadsmc_sim::compare::{comparison, run_all};
use quadsmc_sim::scenario::{ROBUSTNESS, VEHICLES};
use quadsmc_sim::summary::{
    Metric, Shown, Summary, CHATTERING_INDEX, CONTROL_EFFORT, DISTURBANCE_REJECTION,
    MAX_POSITION_ERROR, MAX_TILT, RMS_POSITION_ERROR, ROTOR_LIMIT_SHARE, SETTLING_TIME,
};
use quadsmc_sim::ControllerKind;

use crate::args::MarkdownArg;
use crate::report::{bad_input, load, say, Failure};

/// The arguments of `quadsmc robustness`.
#[derive(Args)]
#[command(mut_arg("markdown", |a| a.help("Print a markdown table (as pasted in docs/robustness.md)")))]
pub struct RobustnessArgs {
    #[command(flatten)]
    markdown: MarkdownArg,
}

/// The arguments of `quadsmc vehicles`.
#[derive(Args)]
#[command(mut_arg("markdown", |a| a.help("Print a markdown table (as pasted in docs/vehicles.md)")))]
pub struct VehiclesArgs {
    #[command(flatten)]
    markdown: MarkdownArg,
}

/// `quadsmc robustness`: the four controllers on every robustness scenario.
pub fn robustness(args: RobustnessArgs) -> Result<(), Failure> {
    scenario_table(&ROBUSTNESS, &ROBUSTNESS_COLUMNS, args.markdown.markdown)
}

/// `quadsmc vehicles`: the four controllers on every real vehicle's
/// scenario, with what the rotors had to give.
pub fn vehicles(args: VehiclesArgs) -> Result<(), Failure> {
    scenario_table(&VEHICLES, &VEHICLE_COLUMNS, args.markdown.markdown)
}

/// The metric columns of a scenario table after the status: each metric
/// under its short name, written as the table writes it.
type Columns = [(&'static Metric, Shown)];

fn status_cell(s: &Summary) -> String {
    match (s.diverged_at_s, s.lost_at_s) {
        (Some(t), _) => format!(
            "diverged at {t:.2} s ({})",
            s.divergence_reason.unwrap_or("?")
        ),
        (None, Some(t)) => format!("lost at {t:.2} s"),
        (None, None) => s.status.to_string(),
    }
}

/// The columns of `quadsmc robustness`.
const ROBUSTNESS_COLUMNS: [(&Metric, Shown); 4] = [
    (&SETTLING_TIME, Shown::Seconds),
    (&RMS_POSITION_ERROR, Shown::Decimals(4)),
    (&DISTURBANCE_REJECTION, Shown::Decimals(4)),
    (&CHATTERING_INDEX, Shown::Decimals(4)),
];

/// The columns of `quadsmc vehicles`: with the metrics, what the rotors
/// had to give.
const VEHICLE_COLUMNS: [(&Metric, Shown); 6] = [
    (&RMS_POSITION_ERROR, Shown::Decimals(4)),
    (&MAX_POSITION_ERROR, Shown::Decimals(4)),
    (&MAX_TILT, Shown::Decimals(1)),
    (&ROTOR_LIMIT_SHARE, Shown::Percent),
    (&CHATTERING_INDEX, Shown::Decimals(4)),
    (&CONTROL_EFFORT, Shown::Decimals(4)),
];

/// The four controllers on each scenario of `names`, one row per
/// scenario and controller, as a markdown or a plain table.
fn scenario_table(names: &[&str], columns: &Columns, markdown: bool) -> Result<(), Failure> {
    let header: Vec<&str> = ["scenario", "controller", "status"]
        .into_iter()
        .chain(columns.iter().map(|(m, _)| m.short))
        .collect();
    let mut rows: Vec<Vec<String>> = Vec::new();
    for name in names {
        let scenario = load(name, None)?;
        let (runs, _) = run_all(&scenario, None, &AtomicBool::new(false)).map_err(bad_input)?;
        let c = comparison(&scenario, &runs);
        for kind in ControllerKind::ALL {
            let Some(s) = c.controllers.get(kind.name()) else {
                continue;
            };
            let cells = columns.iter().map(|(m, shown)| shown.cell((m.value)(s)));
            rows.push(
                [name.to_string(), kind.name().to_string(), status_cell(s)]
                    .into_iter()
                    .chain(cells)
                    .collect(),
            );
        }
    }
    if markdown {
        say(format!("| {} |", header.join(" | ")))?;
        say(format!("|{}", "---|".repeat(header.len())))?;
        for r in &rows {
            say(format!("| {} |", r.join(" | ")))?;
        }
    } else {
        let widths: Vec<usize> = (0..header.len())
            .map(|i| {
                rows.iter()
                    .filter_map(|r| r.get(i).map(String::len))
                    .chain(header.get(i).map(|h| h.len()))
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: Vec<&str>| {
            cells
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c:<w$}"))
                .collect::<Vec<_>>()
                .join("  ")
        };
        say(line(header.clone()))?;
        for r in &rows {
            say(line(r.iter().map(String::as_str).collect()))?;
        }
    }
    Ok(())
}
