//! `quadsmc compare`: every controller on one scenario, the measured
//! Table 4 next to the paper's claims; the traces and summary.json written
//! to `--out`, all five or none.

use std::io::Write;

use clap::Args;
use quadsmc_sim::compare::{comparison, run_all, table};
use quadsmc_sim::ControllerKind;

use crate::args::{JsonArg, OutputArgs, ScenarioArg};
use crate::report::{bad_input, output, say, to_json, Failure};
use crate::stop::Stop;

/// The arguments of `quadsmc compare`.
#[derive(Args)]
#[command(
    mut_arg("scenario", |a| a.required(false).default_value("paper")),
    mut_arg("out", |a| a.help("Write one CSV trace per controller and summary.json into this directory")),
    mut_arg("json", |a| a.help("Print the comparison as JSON")),
)]
pub struct CompareArgs {
    #[command(flatten)]
    scenario: ScenarioArg,
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    json: JsonArg,
}

/// `quadsmc compare`: the table or JSON, exit 1 when any controller
/// diverged or was lost.
pub fn compare(args: CompareArgs) -> Result<(), Failure> {
    let scenario = args.scenario.load(None)?;
    let (out, force) = (&args.output.out, args.output.force);
    // Every output is checked before the runs.
    let outputs = match out {
        Some(dir) => {
            let files = ControllerKind::ALL
                .iter()
                .map(|kind| output(&dir.join(format!("{kind}.csv")), force))
                .collect::<Result<Vec<_>, _>>()?;
            Some((files, output(&dir.join("summary.json"), force)?))
        }
        None => None,
    };
    let stop = match &outputs {
        Some(_) => Stop::on_signals()?,
        None => Stop::never(),
    };
    let traces = outputs.as_ref().map(|(files, _)| files.as_slice());
    let (runs, staged) = run_all(&scenario, traces, stop.flag())
        .map_err(|e| stop.failed(e, "nothing was written"))?;
    let c = comparison(&scenario, &runs);
    let text = to_json(&c)?;
    // Every file, or none: the traces are committed with the
    // summary only once it too is written whole.
    if let Some((_, summary)) = &outputs {
        let ((), summary) = summary
            .stage(|w| w.write_all(text.as_bytes()))
            .map_err(bad_input)?;
        for file in staged.into_iter().chain([summary]) {
            file.commit().map_err(bad_input)?;
        }
    }
    if args.json.json {
        say(&text)?;
    } else {
        say(table(&c).trim_end_matches('\n'))?;
        if let Some(dir) = out {
            say(format!(
                "traces and summary.json written to {}",
                dir.display()
            ))?;
        }
    }
    let failed: Vec<String> = c
        .controllers
        .iter()
        .filter(|(_, s)| s.diverged || s.lost)
        .map(|(n, s)| format!("{n} {}", s.status))
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Failure(1, failed.join(", ")))
    }
}
