//! `quadsmc`: run the paper's scenario and others, compare the four
//! controllers, list and check scenario files.
//!
//! Exit status: 0 on success, 1 when a run diverged, 2 on bad input.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use quadsmc_sim::compare::{comparison, run_all, table};
use quadsmc_sim::scenario::BUILT_IN;
use quadsmc_sim::{simulate, summarize, ControllerKind, Run, Scenario};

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
        /// Write the trace to this CSV file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Fly all four controllers and print the measured Table 4 next to the paper's claims.
    Compare {
        /// A built-in scenario name or a TOML file.
        #[arg(default_value = "paper")]
        scenario: String,
        /// Write one CSV trace per controller into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the comparison as JSON.
        #[arg(long)]
        json: bool,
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

fn main() -> ExitCode {
    match dispatch(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(code, message)) => {
            eprintln!("quadsmc: {message}");
            ExitCode::from(code)
        }
    }
}

fn load(name: &str, duration: Option<f64>) -> Result<Scenario, Failure> {
    let mut scenario = Scenario::load(name).map_err(bad_input)?;
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(bad_input(format!(
                "--duration = {d}: must be a finite number > 0"
            )));
        }
        scenario.duration = d;
    }
    Ok(scenario)
}

fn write_trace(run: &Run, path: &PathBuf) -> Result<(), Failure> {
    let file = std::fs::File::create(path)
        .map_err(|e| Failure(2, format!("cannot write `{}`: {e}", path.display())))?;
    run.trace
        .write_csv(std::io::BufWriter::new(file))
        .map_err(|e| Failure(2, format!("cannot write `{}`: {e}", path.display())))
}

fn to_json<T: serde::Serialize>(value: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(value).map_err(|e| Failure(2, format!("cannot encode JSON: {e}")))
}

fn dispatch(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run {
            scenario,
            controller,
            duration,
            out,
            json,
        } => {
            let scenario = load(&scenario, duration)?;
            let kind = match controller {
                Some(name) => name
                    .parse::<ControllerKind>()
                    .map_err(|e| bad_input(format!("--controller: {e}")))?,
                None => scenario.controller,
            };
            let run = simulate(&scenario, kind);
            if let Some(path) = &out {
                write_trace(&run, path)?;
            }
            let summary = summarize(&run, &scenario.metrics);
            if json {
                println!("{}", to_json(&summary)?);
            } else {
                println!(
                    "scenario `{}`, controller {kind}: {}",
                    scenario.name, summary.status
                );
                println!("{}", to_json(&summary)?);
            }
            match summary.diverged_at_s {
                Some(t) => Err(Failure(
                    1,
                    format!(
                        "the run diverged at t = {t:.3} s ({})",
                        summary.divergence_reason.unwrap_or("?")
                    ),
                )),
                None => Ok(()),
            }
        }
        Command::Compare {
            scenario,
            out,
            json,
        } => {
            let scenario = load(&scenario, None)?;
            let runs = run_all(&scenario);
            if let Some(dir) = &out {
                std::fs::create_dir_all(dir)
                    .map_err(|e| Failure(2, format!("cannot create `{}`: {e}", dir.display())))?;
                for run in &runs {
                    write_trace(run, &dir.join(format!("{}.csv", run.controller)))?;
                }
            }
            let c = comparison(&scenario, &runs);
            if json {
                println!("{}", to_json(&c)?);
            } else {
                print!("{}", table(&c));
                if let Some(dir) = &out {
                    std::fs::write(dir.join("summary.json"), to_json(&c)?)
                        .map_err(|e| Failure(2, format!("cannot write summary.json: {e}")))?;
                    println!("traces and summary.json written to {}", dir.display());
                }
            }
            let diverged: Vec<&str> = c
                .controllers
                .iter()
                .filter(|(_, s)| s.diverged)
                .map(|(n, _)| n.as_str())
                .collect();
            if diverged.is_empty() {
                Ok(())
            } else {
                Err(Failure(1, format!("diverged: {}", diverged.join(", "))))
            }
        }
        Command::Scenarios => {
            for (name, text) in BUILT_IN {
                let description = Scenario::from_toml(text)
                    .map(|s| s.description)
                    .unwrap_or_default();
                println!("{name:<12} {description}");
            }
            Ok(())
        }
        Command::Validate { file } => {
            let path = file.to_string_lossy().to_string();
            if !file.exists() {
                return Err(bad_input(format!("no such file `{path}`")));
            }
            let s = Scenario::load(&path).map_err(bad_input)?;
            println!(
                "{path}: ok (scenario `{}`, {} s at {} Hz, controller {})",
                s.name, s.duration, s.control_rate, s.controller
            );
            Ok(())
        }
    }
}
