//! `quadsmc`: run the paper's scenario and others, compare the four
//! controllers, fly Monte Carlo batches, list and check scenario files.
//!
//! Exit status: 0 on success, 1 when a run diverged or was lost, 2 on bad input or an
//! output that cannot be written, 128 + the signal's number when Ctrl-C
//! (SIGINT: 130) or SIGTERM (143) stopped `run --out`, `compare --out` or
//! `montecarlo` (a Monte Carlo batch keeps its finished runs; a trace being
//! written is not written), 141 when stdout closed early.
//!
//! One module per subcommand ([`run`], [`compare`], [`montecarlo`],
//! [`table`] for `robustness` and `vehicles`, [`scenarios`],
//! [`validate`]); the arguments several of them take are defined once in
//! [`args`]; [`stop`] catches the signals, [`report`] holds what every
//! command reports through (stdout, failures and their exit statuses).

mod args;
mod compare;
mod montecarlo;
mod report;
mod run;
mod scenarios;
mod stop;
mod table;
mod validate;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use report::{Failure, BROKEN_PIPE};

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
    Run(run::RunArgs),
    /// Fly all four controllers and print the measured Table 4 next to the paper's claims.
    Compare(compare::CompareArgs),
    /// Fly N randomised copies of a scenario in parallel: the plant's vehicle,
    /// the disturbance and the initial position drawn per run, the controller
    /// keeping the nominal model. Prints the distribution of each metric;
    /// writes one row per run to DIR/montecarlo.csv.
    Montecarlo(montecarlo::MonteCarloArgs),
    /// Fly all four controllers on each robustness scenario (paper,
    /// paper-wind, paper-motor-fault, paper-heavy, paper-noisy, hover-gust)
    /// and print status, settling time, RMS error, disturbance rejection and
    /// chattering per controller and scenario.
    Robustness(table::RobustnessArgs),
    /// Fly all four controllers on each real vehicle's scenario
    /// (crazyflie-hover, -helix, -step, x500-helix, -wind, -motor-fault,
    /// -heavy: rigid body, rotor limits, motor lag, 100/500 Hz, scaled
    /// gains) and print status, RMS and max error, max tilt, the share of
    /// steps with the rotors at a limit, chattering and control effort.
    Vehicles(table::VehiclesArgs),
    /// List the built-in scenarios.
    Scenarios,
    /// Check a scenario file and say what is wrong with it.
    Validate(validate::ValidateArgs),
}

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

fn dispatch(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run(args) => run::run(args),
        Command::Compare(args) => compare::compare(args),
        Command::Montecarlo(args) => montecarlo::montecarlo(args),
        Command::Robustness(args) => table::robustness(args),
        Command::Vehicles(args) => table::vehicles(args),
        Command::Scenarios => scenarios::scenarios(),
        Command::Validate(args) => validate::validate(args),
    }
}
