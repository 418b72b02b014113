//! `quadsmc validate`: a scenario file checked, and what is wrong with it.

use std::path::PathBuf;

use clap::Args;
use quadsmc_sim::Scenario;

use crate::report::{bad_input, say, Failure};

/// The arguments of `quadsmc validate`.
#[derive(Args)]
pub struct ValidateArgs {
    /// The TOML file.
    file: PathBuf,
}

/// `quadsmc validate`: `ok` and what the file flies, or exit 2 and why not.
pub fn validate(args: ValidateArgs) -> Result<(), Failure> {
    let file = args.file;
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
