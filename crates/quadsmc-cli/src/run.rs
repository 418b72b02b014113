//! `quadsmc run`: one scenario, one controller, its metrics; the trace
//! written to `--out`.

use clap::Args;
use quadsmc_sim::{simulate, simulate_to_file};

use crate::args::{ControllerArg, DurationArg, JsonArg, OutputArgs, ScenarioArg};
use crate::report::{bad_input, output, say, to_json, Failure};
use crate::stop::Stop;

/// The arguments of `quadsmc run`.
#[derive(Args)]
#[command(
    mut_arg("scenario", |a| a.help("A built-in scenario name (see `quadsmc scenarios`) or a TOML file")),
    mut_arg("out", |a| a.help("Write the trace to this CSV file (whole or not at all)")),
    mut_arg("json", |a| a.help("Print the summary as JSON")),
)]
pub struct RunArgs {
    #[command(flatten)]
    scenario: ScenarioArg,
    #[command(flatten)]
    controller: ControllerArg,
    #[command(flatten)]
    duration: DurationArg,
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    json: JsonArg,
}

/// `quadsmc run`: the summary (as JSON, after a status line unless
/// `--json`), exit 1 when the run diverged or was lost.
pub fn run(args: RunArgs) -> Result<(), Failure> {
    let scenario = args.scenario.load(args.duration.duration)?;
    let kind = args.controller.kind(&scenario)?;
    let trace = match &args.output.out {
        Some(path) => Some(output(path, args.output.force)?),
        None => None,
    };
    let run = match &trace {
        Some(file) => {
            let stop = Stop::on_signals()?;
            let nothing = format!("nothing written to {}", file.path().display());
            simulate_to_file(&scenario, kind, file, stop.flag())
                .map_err(|e| stop.failed(e, &nothing))?
        }
        None => simulate(&scenario, kind).map_err(bad_input)?,
    };
    let summary = run.summary;
    if args.json.json {
        say(to_json(&summary)?)?;
    } else {
        say(format!(
            "scenario `{}`, controller {kind}: {}",
            scenario.name, summary.status
        ))?;
        say(to_json(&summary)?)?;
    }
    if summary.safe_output_steps > 0 {
        eprintln!(
            "quadsmc: the controller flew its safe output (hover thrust, no torque) \
             on {} of {} control steps: its input was unusable or its output not \
             finite (the trace's invalid_input column)",
            summary.safe_output_steps, summary.samples
        );
    }
    match (summary.diverged_at_s, summary.lost_at_s) {
        (Some(t), _) => Err(Failure(
            1,
            format!(
                "the run diverged at t = {t:.3} s ({})",
                summary.divergence_reason.unwrap_or("?")
            ),
        )),
        (None, Some(t)) => Err(Failure(
            1,
            format!(
                "the flight was lost at t = {t:.3} s: its position error stayed above \
                 {:.3} m for {} s (metrics.lost_error_m, metrics.lost_after_s)",
                scenario.metrics.lost_error_m, scenario.metrics.lost_after_s
            ),
        )),
        (None, None) => Ok(()),
    }
}
