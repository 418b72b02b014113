//! `quadsmc`: run the paper's scenario and others, compare the four
//! controllers, fly Monte Carlo batches, list and check scenario files.
//!
//! Exit status: 0 on success, 1 when a run diverged or was lost, 2 on bad input or an
//! output that cannot be written, 128 + the signal's number when Ctrl-C
//! (SIGINT: 130) or SIGTERM (143) stopped `run --out`, `compare --out` or
//! `montecarlo` (a Monte Carlo batch keeps its finished runs; a trace being
//! written is not written), 141 when stdout closed early.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

use clap::{Parser, Subcommand};
use indicatif::ProgressBar;
use quadsmc_sim::compare::{comparison, run_all, table};
use quadsmc_sim::montecarlo::{self, parse_list, CsvRows, MonteCarlo};
use quadsmc_sim::output::Output;
use quadsmc_sim::scenario::{BUILT_IN, ROBUSTNESS, VEHICLES};
use quadsmc_sim::summary::{shown, Summary};
use quadsmc_sim::{simulate, simulate_to_file, ControllerKind, Scenario};
use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::flag;

#[derive(Parser)]
#[command(
    name = "quadsmc",
    version,
    about = "Quadrotor trajectory tracking with adaptive sliding-mode control"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Fly one scenario with one controller and print its metrics.
    Run {
        /// A built-in scenario name (see `quadsmc scenarios`) or a TOML file.
        scenario: String,
        /// pc, sbc, bsmc or asmc (default: the scenario's controller).
        #[arg(long)]
        controller: Option<String>,
        /// Override the scenario's duration (s).
        #[arg(long, allow_hyphen_values = true)]
        duration: Option<f64>,
        /// Write the trace to this CSV file (whole or not at all).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite existing output files.
        #[arg(long)]
        force: bool,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Fly all four controllers and print the measured Table 4 next to the paper's claims.
    Compare {
        /// A built-in scenario name or a TOML file.
        #[arg(default_value = "paper")]
        scenario: String,
        /// Write one CSV trace per controller and summary.json into this
        /// directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite existing output files.
        #[arg(long)]
        force: bool,
        /// Print the comparison as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Fly N randomised copies of a scenario in parallel: the plant's vehicle,
    /// the disturbance and the initial position drawn per run, the controller
    /// keeping the nominal model. Prints the distribution of each metric;
    /// writes one row per run to DIR/montecarlo.csv.
    Montecarlo {
        /// A built-in scenario name or a TOML file.
        scenario: String,
        /// Number of runs.
        #[arg(long)]
        runs: usize,
        /// pc, sbc, bsmc or asmc (default: the scenario's controller).
        #[arg(long)]
        controller: Option<String>,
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
        /// Override the scenario's duration (s).
        #[arg(long, allow_hyphen_values = true)]
        duration: Option<f64>,
        /// Write montecarlo.csv into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite existing output files.
        #[arg(long)]
        force: bool,
        /// Print the distribution as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Fly all four controllers on each robustness scenario (paper,
    /// paper-wind, paper-motor-fault, paper-heavy, paper-noisy, hover-gust)
    /// and print status, settling time, RMS error, disturbance rejection and
    /// chattering per controller and scenario.
    Robustness {
        /// Print a markdown table (as pasted in docs/robustness.md).
        #[arg(long)]
        markdown: bool,
    },
    /// Fly all four controllers on each real vehicle's scenario
    /// (crazyflie-hover, -helix, -step, x500-helix, -wind, -motor-fault,
    /// -heavy: rigid body, rotor limits, motor lag, 100/500 Hz, scaled
    /// gains) and print status, RMS and max error, max tilt, the share of
    /// steps with the rotors at a limit, chattering and control effort.
    Vehicles {
        /// Print a markdown table (as pasted in docs/vehicles.md).
        #[arg(long)]
        markdown: bool,
    },
    /// List the built-in scenarios.
    Scenarios,
    /// Check a scenario file and say what is wrong with it.
    Validate {
        /// The TOML file.
        file: PathBuf,
    },
}

/// A failure and its exit status.
struct Failure(u8, String);

fn bad_input(message: impl std::fmt::Display) -> Failure {
    Failure(2, message.to_string())
}

/// The exit status after stdout closed under us (`quadsmc scenarios | head
/// -1`): 128 + SIGPIPE, what a shell reports for a process the signal
/// ended, so pipelines read it as usual.
const BROKEN_PIPE: u8 = 141;

fn main() -> ExitCode {
    match dispatch(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(BROKEN_PIPE, _)) => ExitCode::from(BROKEN_PIPE),
        Err(Failure(code, message)) => {
            eprintln!("quadsmc: {message}");
            ExitCode::from(code)
        }
    }
}

/// Writes `text` and a newline to stdout. A closed stdout ends the
/// command quietly ([`BROKEN_PIPE`]); `println!` would panic.
fn say(text: impl std::fmt::Display) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}").map_err(|e| match e.kind() {
        std::io::ErrorKind::BrokenPipe => Failure(BROKEN_PIPE, String::new()),
        _ => Failure(2, format!("cannot write to stdout: {e}")),
    })
}

fn load(name: &str, duration: Option<f64>) -> Result<Scenario, Failure> {
    let mut scenario = Scenario::load(name).map_err(bad_input)?;
    if let Some(d) = duration {
        scenario
            .set_duration(d)
            .map_err(|e| bad_input(format!("--duration: {e}")))?;
    }
    Ok(scenario)
}

/// `path` checked as an output before anything runs ([`Output::prepare`]).
fn output(path: &Path, force: bool) -> Result<Output, Failure> {
    Output::prepare(path, force).map_err(bad_input)
}

fn to_json<T: serde::Serialize>(value: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(value).map_err(|e| Failure(2, format!("cannot encode JSON: {e}")))
}

/// The signals that stop a command which writes files as it runs, cleanly:
/// Ctrl-C's SIGINT, and the SIGTERM of `kill` or of a batch scheduler at a
/// job's time limit. (SIGHUP is left alone: `nohup` ignores it, and a
/// closed terminal takes the output with it.)
const STOPPING: [i32; 2] = [SIGINT, SIGTERM];

/// What stops a command that writes files as it runs: the flag its run
/// polls, set by the first of [`STOPPING`] to arrive, and that signal.
struct Stop {
    flag: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
}

impl Stop {
    /// The flag set by any of [`STOPPING`]. A second one ends the process
    /// at once, with 128 + its number.
    fn on_signals() -> Result<Self, Failure> {
        let stop = Self::never();
        for signal in STOPPING {
            // The shutdown first, so that only a second signal finds the
            // flag set; the signal's number before the flag, so that it is
            // known once the flag is seen.
            let registered =
                flag::register_conditional_shutdown(signal, 128 + signal, Arc::clone(&stop.flag))
                    .and_then(|_| {
                        // A signal's number is positive.
                        flag::register_usize(signal, Arc::clone(&stop.signal), signal as usize)
                    })
                    .and_then(|_| flag::register(signal, Arc::clone(&stop.flag)));
            registered.map_err(|e| Failure(2, format!("cannot catch signal {signal}: {e}")))?;
        }
        Ok(stop)
    }

    /// A flag that nothing sets.
    fn never() -> Self {
        Self {
            flag: Arc::new(AtomicBool::new(false)),
            signal: Arc::new(AtomicUsize::new(0)),
        }
    }

    /// Whether a signal asked the command to stop.
    fn stopped(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }

    /// The exit status of a command the signal stopped: 128 + its number,
    /// as a shell reports a process the signal ended (130 for SIGINT, 143
    /// for SIGTERM).
    fn status(&self) -> u8 {
        let signal = self.signal.load(Ordering::SeqCst);
        u8::try_from(128 + signal).unwrap_or(u8::MAX)
    }

    /// The failure of a command whose run ended with `e`: stopped by a
    /// signal ([`Stop::status`]) when the flag was set, bad input or output
    /// (2) otherwise.
    fn failed(&self, e: impl std::fmt::Display, what: &str) -> Failure {
        if self.stopped() {
            Failure(self.status(), format!("interrupted: {what}"))
        } else {
            bad_input(e)
        }
    }
}

/// `quadsmc montecarlo`: the batch streamed into its CSV as the runs
/// finish, the table or JSON, and exit 1 when any run diverged or was
/// lost, 130 when
/// Ctrl-C stopped it (the runs that finished are in the CSV and the table).
#[allow(clippy::too_many_arguments)] // one per command-line option
fn montecarlo(
    scenario: &str,
    runs: usize,
    controller: Option<String>,
    vary: Option<String>,
    seed: Option<u64>,
    threads: Option<usize>,
    duration: Option<f64>,
    out: Option<PathBuf>,
    force: bool,
    json: bool,
) -> Result<(), Failure> {
    let scenario = load(scenario, duration)?;
    let csv = match &out {
        Some(dir) => Some(output(&dir.join("montecarlo.csv"), force)?),
        None => None,
    };
    let kind = match controller {
        Some(name) => name
            .parse::<ControllerKind>()
            .map_err(|e| bad_input(format!("--controller: {e}")))?,
        None => scenario.controller,
    };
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
                    .stream(threads, &stop.flag, &mut take, &mut || ())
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
                .stream(threads, &stop.flag, &mut take, &mut || ())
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

/// One column of a scenario table: its header and its cell for a summary.
type Column = (&'static str, fn(&Summary) -> String);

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

/// `quadsmc robustness`: the four controllers on every robustness scenario.
const ROBUSTNESS_COLUMNS: [Column; 5] = [
    ("status", status_cell),
    ("settling (5 %)", |s| {
        s.settling_time_s
            .map_or_else(|| "never".to_string(), |v| format!("{v:.2} s"))
    }),
    ("RMS error [m]", |s| shown(s.rms_position_error_m, 4)),
    ("dist. rejection RMS [m]", |s| {
        shown(s.disturbance_rejection_rms_m, 4)
    }),
    ("chattering [-]", |s| shown(s.chattering_index, 4)),
];

/// `quadsmc vehicles`: the four controllers on every real vehicle's
/// scenario, with what the rotors had to give.
const VEHICLE_COLUMNS: [Column; 7] = [
    ("status", status_cell),
    ("RMS error [m]", |s| shown(s.rms_position_error_m, 4)),
    ("max error [m]", |s| shown(s.max_position_error_m, 4)),
    ("max tilt [deg]", |s| format!("{:.1}", s.max_tilt_deg)),
    ("rotors at a limit [%]", |s| {
        format!("{:.1}", 100.0 * s.rotor_limit_share)
    }),
    ("chattering [-]", |s| shown(s.chattering_index, 4)),
    ("control effort", |s| format!("{:.4}", s.control_effort)),
];

/// The four controllers on each scenario of `names`, one row per
/// scenario and controller, as a markdown or a plain table.
fn scenario_table(names: &[&str], columns: &[Column], markdown: bool) -> Result<(), Failure> {
    let header: Vec<&str> = ["scenario", "controller"]
        .into_iter()
        .chain(columns.iter().map(|(h, _)| *h))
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
            let cells = columns.iter().map(|(_, cell)| cell(s));
            rows.push(
                [name.to_string(), kind.name().to_string()]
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

fn dispatch(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run {
            scenario,
            controller,
            duration,
            out,
            force,
            json,
        } => {
            let scenario = load(&scenario, duration)?;
            let kind = match controller {
                Some(name) => name
                    .parse::<ControllerKind>()
                    .map_err(|e| bad_input(format!("--controller: {e}")))?,
                None => scenario.controller,
            };
            let trace = match &out {
                Some(path) => Some(output(path, force)?),
                None => None,
            };
            let run = match &trace {
                Some(file) => {
                    let stop = Stop::on_signals()?;
                    let nothing = format!("nothing written to {}", file.path().display());
                    simulate_to_file(&scenario, kind, file, &stop.flag)
                        .map_err(|e| stop.failed(e, &nothing))?
                }
                None => simulate(&scenario, kind).map_err(bad_input)?,
            };
            let summary = run.summary;
            if json {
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
        Command::Compare {
            scenario,
            out,
            force,
            json,
        } => {
            let scenario = load(&scenario, None)?;
            // Every output is checked before the four runs.
            let outputs = match &out {
                Some(dir) => {
                    let [a, b, c, d] = ControllerKind::ALL
                        .map(|kind| output(&dir.join(format!("{kind}.csv")), force));
                    Some(([a?, b?, c?, d?], output(&dir.join("summary.json"), force)?))
                }
                None => None,
            };
            let stop = match &outputs {
                Some(_) => Stop::on_signals()?,
                None => Stop::never(),
            };
            let traces = outputs.as_ref().map(|(files, _)| files);
            let (runs, staged) = run_all(&scenario, traces, &stop.flag)
                .map_err(|e| stop.failed(e, "nothing was written"))?;
            let c = comparison(&scenario, &runs);
            let text = to_json(&c)?;
            // All five files, or none: the traces are committed with the
            // summary only once it too is written whole.
            if let Some((_, summary)) = &outputs {
                let ((), summary) = summary
                    .stage(|w| w.write_all(text.as_bytes()))
                    .map_err(bad_input)?;
                for file in staged.into_iter().chain([summary]) {
                    file.commit().map_err(bad_input)?;
                }
            }
            if json {
                say(&text)?;
            } else {
                say(table(&c).trim_end_matches('\n'))?;
                if let Some(dir) = &out {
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
        Command::Montecarlo {
            scenario,
            runs,
            controller,
            vary,
            seed,
            threads,
            duration,
            out,
            force,
            json,
        } => montecarlo(
            &scenario, runs, controller, vary, seed, threads, duration, out, force, json,
        ),
        Command::Robustness { markdown } => {
            scenario_table(&ROBUSTNESS, &ROBUSTNESS_COLUMNS, markdown)
        }
        Command::Vehicles { markdown } => scenario_table(&VEHICLES, &VEHICLE_COLUMNS, markdown),
        Command::Scenarios => {
            for (name, text) in BUILT_IN {
                let description = Scenario::from_toml(text)
                    .map(|s| s.description)
                    .unwrap_or_default();
                say(format!("{name:<18} {description}"))?;
            }
            Ok(())
        }
        Command::Validate { file } => {
            let path = file.to_string_lossy().to_string();
            if !file.exists() {
                return Err(bad_input(format!("no such file `{path}`")));
            }
            let s = Scenario::load(&path).map_err(bad_input)?;
            say(format!(
                "{path}: ok (scenario `{}`, {} s at {} Hz, controller {})",
                s.name, s.duration, s.control_rate, s.controller
            ))?;
            Ok(())
        }
    }
}
