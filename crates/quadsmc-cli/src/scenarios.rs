//! `quadsmc scenarios`: the built-in scenarios and their descriptions.

use quadsmc_sim::scenario::BUILT_IN;
use quadsmc_sim::Scenario;

use crate::report::{say, Failure};

/// `quadsmc scenarios`: one line per built-in scenario.
pub fn scenarios() -> Result<(), Failure> {
    for (name, text) in BUILT_IN {
        let description = Scenario::from_toml(text)
            .map(|s| s.description)
            .unwrap_or_default();
        say(format!("{name:<18} {description}"))?;
    }
    Ok(())
}
