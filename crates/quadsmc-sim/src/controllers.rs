//! The controllers of a scenario: the core's registry
//! ([`quadsmc_core::registry`]) in the simulator's precision, and where a
//! scenario's gains start from.

pub use quadsmc_core::registry::{ControllerKind, KindNames, UnknownController};

/// One of the controllers, built for a scenario (the core's, in f64).
pub type AnyController = quadsmc_core::AnyController<f64>;

/// What the controllers are built from besides the vehicle, the mode and
/// the limits (the core's, in f64).
pub type Tuning = quadsmc_core::Tuning<f64>;

/// Where a scenario's gains start from (`controller.gain_rule`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainRule {
    /// Table 3 and our documented choices, as they are (the default).
    Paper,
    /// The same by the vehicle's similarity with the paper's
    /// ([`quadsmc_core::tuning::scaling`]), with its rotors' limits.
    Scaled,
}
