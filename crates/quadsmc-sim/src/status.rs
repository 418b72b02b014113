//! How a run ended: completed, or stopped early and why.

/// Why a run stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DivergenceReason {
    /// A state component became NaN or infinite.
    NotFinite,
    /// The position error passed the scenario's bound.
    PositionErrorBound,
    /// Roll or pitch passed ±90°, where the Euler-angle model is singular.
    AttitudePast90,
}

impl DivergenceReason {
    /// A short name for files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::NotFinite => "nan",
            Self::PositionErrorBound => "error-bound",
            Self::AttitudePast90 => "attitude-past-90deg",
        }
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Status {
    /// Flew the whole duration.
    Completed,
    /// Stopped at `t` (s).
    Diverged {
        /// Time of the divergence (s).
        t: f64,
        /// What went wrong.
        reason: DivergenceReason,
    },
}
