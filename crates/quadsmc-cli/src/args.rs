//! The arguments several subcommands take, each defined once here and
//! flattened into the subcommands' own (`#[command(flatten)]`). A
//! subcommand that says more than the help text given here (what its
//! `--out` writes, what its `--json` prints) sets its own with
//! `#[command(mut_arg(...))]`.

use std::path::PathBuf;

use clap::Args;
use quadsmc_sim::controllers::KindNames;
use quadsmc_sim::{ControllerKind, Scenario};

use crate::report::{bad_input, load, Failure};

/// The scenario a subcommand flies.
#[derive(Args)]
pub struct ScenarioArg {
    /// A built-in scenario name or a TOML file.
    pub scenario: String,
}

impl ScenarioArg {
    /// The scenario, its duration overridden by `duration` (`--duration`).
    pub fn load(&self, duration: Option<f64>) -> Result<Scenario, Failure> {
        load(&self.scenario, duration)
    }
}

/// `--controller`: the controller to fly.
#[derive(Args)]
pub struct ControllerArg {
    /// One of the registry's kinds (default: the scenario's controller).
    #[arg(long, help = controller_help())]
    pub controller: Option<String>,
}

/// `--controller`'s help: the kinds of the registry.
fn controller_help() -> String {
    format!("{KindNames} (default: the scenario's controller)")
}

impl ControllerArg {
    /// The controller `--controller` names, or else `scenario`'s.
    pub fn kind(&self, scenario: &Scenario) -> Result<ControllerKind, Failure> {
        match &self.controller {
            Some(name) => name
                .parse::<ControllerKind>()
                .map_err(|e| bad_input(format!("--controller: {e}"))),
            None => Ok(scenario.controller),
        }
    }
}

/// `--duration`: the scenario's duration overridden.
#[derive(Args)]
pub struct DurationArg {
    /// Override the scenario's duration (s).
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
}

/// `--out` and `--force`: where a subcommand writes its files, and
/// whether it may overwrite them.
#[derive(Args)]
pub struct OutputArgs {
    /// Write the output files here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

/// `--json`: the result printed as JSON.
#[derive(Args)]
pub struct JsonArg {
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `--markdown`: a table printed as markdown.
#[derive(Args)]
pub struct MarkdownArg {
    /// Print a markdown table.
    #[arg(long)]
    pub markdown: bool,
}
