//! Bytes → `Scenario::from_toml` and `Scenario::from_json`: any text must
//! give a validated scenario or a `ScenarioError`, never a panic. Seed
//! the corpus with `scenarios/*.toml` (`make fuzz` does).
#![no_main]

use libfuzzer_sys::fuzz_target;
use quadsmc_sim::Scenario;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = Scenario::from_toml(&text);
    let _ = Scenario::from_json(&text);
});
