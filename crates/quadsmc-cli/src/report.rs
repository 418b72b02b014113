//! What every command reports through: its stdout ([`say`], [`to_json`]),
//! its failure and exit status ([`Failure`]), and the scenario and output
//! files it checks before anything runs ([`load`], [`output`]).

use std::io::Write;
use std::path::Path;

use quadsmc_sim::output::Output;
use quadsmc_sim::Scenario;

/// A failure and its exit status.
pub struct Failure(pub u8, pub String);

/// Bad input, or an output that cannot be written: exit status 2.
pub fn bad_input(message: impl std::fmt::Display) -> Failure {
    Failure(2, message.to_string())
}

/// The exit status after stdout closed under us (`quadsmc scenarios | head
/// -1`): 128 + SIGPIPE, what a shell reports for a process the signal
/// ended, so pipelines read it as usual.
pub const BROKEN_PIPE: u8 = 141;

/// Writes `text` and a newline to stdout. A closed stdout ends the
/// command quietly ([`BROKEN_PIPE`]); `println!` would panic.
pub fn say(text: impl std::fmt::Display) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}").map_err(|e| match e.kind() {
        std::io::ErrorKind::BrokenPipe => Failure(BROKEN_PIPE, String::new()),
        _ => Failure(2, format!("cannot write to stdout: {e}")),
    })
}

/// The scenario `name` (a built-in name or a TOML file), its duration
/// overridden by `duration` (`--duration`).
pub fn load(name: &str, duration: Option<f64>) -> Result<Scenario, Failure> {
    let mut scenario = Scenario::load(name).map_err(bad_input)?;
    if let Some(d) = duration {
        scenario
            .set_duration(d)
            .map_err(|e| bad_input(format!("--duration: {e}")))?;
    }
    Ok(scenario)
}

/// `path` checked as an output before anything runs ([`Output::prepare`]).
pub fn output(path: &Path, force: bool) -> Result<Output, Failure> {
    Output::prepare(path, force).map_err(bad_input)
}

/// `value` as pretty-printed JSON.
pub fn to_json<T: serde::Serialize>(value: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(value).map_err(|e| Failure(2, format!("cannot encode JSON: {e}")))
}
