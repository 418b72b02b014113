//! # quadsmc-sim
//!
//! Scenarios from TOML ([`scenario`]), the closed loop with its rates
//! ([`runner`]), the metrics of a run ([`metrics`], [`summary`]), CSV
//! traces ([`trace`]), the four-controller comparison of the paper's
//! Table 4 ([`compare`]) and the `quadsmc` command-line tool.

pub mod compare;
pub mod controllers;
pub mod metrics;
pub mod runner;
pub mod scenario;
pub mod summary;
pub mod trace;

pub use controllers::{simulate, AnyController, ControllerKind};
pub use runner::{Run, Status};
pub use scenario::{Scenario, ScenarioError};
pub use summary::{summarize, Summary};
