//! # quadsmc-sim
//!
//! Scenarios from TOML ([`scenario`]), the sensors ([`sensors`]), the
//! closed loop with its rates ([`runner`]), where its rows go ([`sink`],
//! [`trace`], [`columns`]), the metrics of a run, defined once in
//! [`summary::METRICS`] and taken online ([`summary`], [`online`],
//! [`chattering`], [`status`]; [`record`] has the whole-record
//! definitions they are tested against), the
//! four-controller comparison of the paper's Table 4 ([`compare`]) and Monte
//! Carlo batches ([`montecarlo`]). The `quadsmc` command-line tool that
//! drives them is the `quadsmc-cli` crate (`crates/quadsmc-cli`).

pub mod body;
pub mod chattering;
pub mod columns;
pub mod compare;
pub mod controllers;
pub mod montecarlo;
pub mod online;
pub mod output;
pub mod record;
pub mod runner;
pub mod scenario;
pub mod sensors;
pub mod sink;
pub mod status;
pub mod summary;
pub mod trace;
pub mod trajectory;

pub use controllers::{AnyController, ControllerKind};
pub use montecarlo::{Batch, Distribution, MonteCarlo, MonteCarloError, Variation};
pub use runner::{simulate, simulate_into, simulate_to_file, simulate_traced, Run, SimError};
pub use scenario::{Scenario, ScenarioError};
pub use status::Status;
pub use summary::Summary;
