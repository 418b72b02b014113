//! The checked parts of a scenario: trajectory, disturbance, actuator,
//! wind, sensors and metric settings.

use std::sync::Arc;

use nalgebra::Vector3;
use quadsmc_core::{
    Circle, Disturbance, Dryden, Gust, Helix, Hover, Lemniscate, Lumped, PaperSinusoids, Reference,
    Trajectory,
};

use crate::trajectory::Piecewise;

/// The reference trajectory of a scenario (docs/trajectories.md).
#[derive(Clone, Debug, PartialEq)]
pub enum TrajectorySpec {
    /// The paper's helix family.
    Helix(Helix<f64>),
    /// Hold a point.
    Hover(Hover<f64>),
    /// A horizontal circle.
    Circle(Circle<f64>),
    /// Gerono's figure-eight.
    Lemniscate(Lemniscate<f64>),
    /// Minimum-snap segments through timed waypoints (shared: a Monte
    /// Carlo batch copies its scenario per run).
    MinSnap(Arc<Piecewise>),
    /// Samples read from a CSV file, interpolated.
    Csv(Arc<Piecewise>),
}

impl Trajectory<f64> for TrajectorySpec {
    fn reference(&self, t: f64) -> Reference<f64> {
        match self {
            TrajectorySpec::Helix(h) => h.reference(t),
            TrajectorySpec::Hover(h) => h.reference(t),
            TrajectorySpec::Circle(c) => c.reference(t),
            TrajectorySpec::Lemniscate(l) => l.reference(t),
            TrajectorySpec::MinSnap(p) | TrajectorySpec::Csv(p) => p.reference(t),
        }
    }

    fn peak(&self, until: f64) -> f64 {
        match self {
            TrajectorySpec::Helix(h) => h.peak(until),
            TrajectorySpec::Hover(h) => h.peak(until),
            TrajectorySpec::Circle(c) => c.peak(until),
            TrajectorySpec::Lemniscate(l) => l.peak(until),
            TrajectorySpec::MinSnap(p) | TrajectorySpec::Csv(p) => p.peak(until),
        }
    }
}

/// One disturbance term; a scenario's disturbance is the sum of its terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DisturbanceSpec {
    /// Δ1..3 = k·cos(0.5t + 0.1), Δ4..6 = k·sin(t + 0.1).
    PaperSinusoids(PaperSinusoids<f64>),
    /// Constant Δ.
    Constant(Lumped<f64>),
    /// Δ from time `t` on.
    Step(quadsmc_core::Step<f64>),
}

/// The sum of a scenario's disturbance terms.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DisturbanceSum(pub Vec<DisturbanceSpec>);

impl Disturbance<f64> for DisturbanceSum {
    fn delta(&self, t: f64) -> Lumped<f64> {
        let mut sum = Lumped::zero();
        for term in &self.0 {
            let d = match term {
                DisturbanceSpec::PaperSinusoids(p) => p.delta(t),
                DisturbanceSpec::Constant(c) => *c,
                DisturbanceSpec::Step(s) => s.delta(t),
            };
            sum.att += d.att;
            sum.pos += d.pos;
        }
        sum
    }
}

/// The actuator model between controller and plant (`[actuator] kind`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActuatorKind {
    /// Inputs pass unchanged (the paper's assumption; paper plant only).
    Ideal,
    /// Rotor speeds within the vehicle's limits, each rotor clipped on its
    /// own, nothing reported to the controller (on the rigid body:
    /// [`quadsmc_core::control::allocation::Allocation::clip`], RotorPy's
    /// mixer).
    Mixer,
    /// The rigid body's priority allocation, which desaturates yaw first
    /// and reports its cut to the controller
    /// ([`quadsmc_core::control::allocation::Allocation::allocate`]; the
    /// rigid body's default).
    Allocation,
}

/// The wind of a scenario (`[wind]`); see [`quadsmc_core::model::wind`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindSpec {
    /// Mean wind (m/s).
    pub mean: Vector3<f64>,
    /// A discrete gust on top of the mean.
    pub gust: Option<Gust<f64>>,
    /// Dryden turbulence.
    pub turbulence: Option<Dryden<f64>>,
}

/// Sensor noise and delay (`[sensors]`): the controller sees
/// `state(t − k·dt) + noise`, the metrics the true state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SensorSpec {
    /// Standard deviation of the position noise, per axis (m).
    pub position_std: f64,
    /// Standard deviation of the attitude noise, per angle (rad).
    pub attitude_std: f64,
    /// Standard deviation of the velocity noise, per axis (m/s).
    pub velocity_std: f64,
    /// Standard deviation of the angular-rate noise, per axis (rad/s).
    pub rates_std: f64,
    /// Measurement delay in control periods.
    pub delay_steps: usize,
}

/// The largest `sensors.delay_steps`.
pub const MAX_DELAY_STEPS: usize = 10_000;

/// Windows and thresholds of the metrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricSettings {
    /// End of the transient: RMS/max error and chattering are measured after it (s).
    pub transient_s: f64,
    /// Start of the steady state for the disturbance-rejection error (s).
    pub steady_state_s: f64,
    /// The fixed band of the second settling time (m).
    pub band_m: f64,
    /// Chattering: the share of input power above this frequency (Hz).
    pub chattering_cutoff_hz: f64,
    /// Chattering: the length of the segments its spectra are taken over
    /// (s; see [`crate::chattering`]).
    pub chattering_segment_s: f64,
    /// A flight is lost when, after `transient_s`, its position error stays
    /// above this (m) for `lost_after_s`.
    pub lost_error_m: f64,
    /// How long the error must stay above `lost_error_m` (s).
    pub lost_after_s: f64,
}
