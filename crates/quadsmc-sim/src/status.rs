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

/// How a run ended, as its summary's `status` word says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Flew the whole duration and kept the reference.
    Completed,
    /// Flew the whole duration, but its position error stayed beyond the
    /// scenario's `metrics.lost_error_m` for `metrics.lost_after_s` after
    /// the transient.
    Lost,
    /// Stopped early ([`Status::Diverged`]).
    Diverged,
}

impl Outcome {
    /// All three, by [`Outcome::name`].
    pub const ALL: [Self; 3] = [Self::Completed, Self::Lost, Self::Diverged];

    /// The word of files and JSON: `completed`, `lost` or `diverged`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Completed => "completed",
            Self::Lost => "lost",
            Self::Diverged => "diverged",
        }
    }

    /// The outcome of a [`Outcome::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.name() == name)
    }
}
