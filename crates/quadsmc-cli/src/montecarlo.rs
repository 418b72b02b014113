//! `quadsmc montecarlo`: N randomised copies of a scenario flown in
//! parallel, the distribution of each metric; one row per run streamed
//! into `--out`'s montecarlo.csv as the runs finish.

use std::io::IsTerminal;
use std::time::Instant;

use clap::Args;
use indicatif::ProgressBar;
use quadsmc_sim::montecarlo::{self, parse_list, CsvRows, MonteCarlo};

use crate::args::{ControllerArg, DurationArg, JsonArg, OutputArgs, ScenarioArg};
use crate::report::{bad_input, output, say, to_json, Failure};
use crate::stop::Stop;

/// The arguments of `quadsmc montecarlo`.
#[derive(Args)]
#[command(
    mut_arg("out", |a| a.help("Write montecarlo.csv into this directory")),
    mut_arg("json", |a| a.help("Print the distribution as JSON")),
)]
pub struct MonteCarloArgs {
    #[command(flatten)]
    scenario: ScenarioArg,
    /// Number of runs.
    #[arg(long)]
    runs: usize,
    #[command(flatten)]
    controller: ControllerArg,
    /// Comma-separated variations: PARAM=±P% or PARAM=A..B for any vehicle
    /// parameter (mass, ix, k_x, ...), disturbance_scale=A..B,
    /// initial_position=±D (m per axis); `+-` may replace `±`.
    #[arg(long, allow_hyphen_values = true)]
    vary: Option<String>,
    /// Seed of the draws (default: the scenario's seed).
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    duration: DurationArg,
    #[command(flatten)]
    output: OutputArgs,
    #[command(flatten)]
    json: JsonArg,
}

/// `quadsmc montecarlo`: the batch streamed into its CSV as the runs
/// finish, the table or JSON, and exit 1 when any run diverged or was
/// lost, 130 when Ctrl-C stopped it (the runs that finished are in the CSV
/// and the table).
pub fn montecarlo(args: MonteCarloArgs) -> Result<(), Failure> {
    let MonteCarloArgs {
        scenario,
        runs,
        controller,
        vary,
        seed,
        threads,
        duration,
        output: OutputArgs { out, force },
        json: JsonArg { json },
    } = args;
    let scenario = scenario.load(duration.duration)?;
    let csv = match &out {
        Some(dir) => Some(output(&dir.join("montecarlo.csv"), force)?),
        None => None,
    };
    let kind = controller.kind(&scenario)?;
    let variations = parse_list(vary.as_deref().unwrap_or("")).map_err(bad_input)?;
    let seed = seed.unwrap_or(scenario.seed);
    let batch = MonteCarlo::new(&scenario, kind, variations, runs, seed).map_err(bad_input)?;
    MonteCarlo::threads(threads).map_err(bad_input)?;
    let stop = Stop::on_signals()?;
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(runs as u64)
    } else {
        ProgressBar::hidden()
    };
    let mut statistics = batch.statistics();
    let start = Instant::now();
    let streamed = match &csv {
        Some(file) => file
            .write(|w| -> Result<_, std::io::Error> {
                let mut rows = CsvRows::new(w, &batch.drawn_names())?;
                let mut take = |row: &_| {
                    statistics.add(row);
                    bar.inc(1);
                    rows.write(row).map_err(|e| e.to_string())
                };
                let streamed = batch
                    .stream(threads, stop.flag(), &mut take, &mut || ())
                    .map_err(std::io::Error::other)?;
                rows.flush()?;
                Ok(streamed)
            })
            .map_err(bad_input)?,
        None => {
            let mut take = |row: &_| {
                statistics.add(row);
                bar.inc(1);
                Ok(())
            };
            batch
                .stream(threads, stop.flag(), &mut take, &mut || ())
                .map_err(bad_input)?
        }
    };
    let elapsed = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let d = statistics.distribution();
    let flown = streamed.flown;
    if json {
        say(to_json(&d)?)?;
    } else {
        say(montecarlo::table(&d).trim_end_matches('\n'))?;
        say(format!(
            "{flown} runs in {elapsed:.2} s ({:.1} runs/s)",
            flown as f64 / elapsed.max(f64::MIN_POSITIVE)
        ))?;
        if let Some(csv) = &csv {
            say(format!("rows written to {}", csv.path().display()))?;
        }
    }
    if streamed.interrupted {
        Err(Failure(
            stop.status(),
            format!("interrupted: {flown} of {runs} runs flown, their rows kept"),
        ))
    } else if d.diverged == 0 && d.lost == 0 {
        Ok(())
    } else {
        Err(Failure(
            1,
            format!(
                "of {runs} runs, {} lost the reference and {} diverged",
                d.lost, d.diverged
            ),
        ))
    }
}
