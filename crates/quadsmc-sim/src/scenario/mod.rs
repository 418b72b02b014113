//! Scenarios: what to fly, read from TOML. The file is parsed into raw
//! serde structs (`deny_unknown_fields`) and then validated into
//! [`Scenario`]; every error names the field path and the bad value.
//!
//! The module's parts: `schema` (the raw serde structs), `validate`
//! (raw into checked, every error naming its field), `trajectories` (the
//! `[trajectory]` table into its checked kind), [`spec`] (the checked
//! parts of a scenario) and this file (the built-in scenarios, the limits,
//! the errors, [`Scenario`] and its loading).

mod gain_files;
mod overrides;
mod schema;
pub mod spec;
mod trajectories;
mod validate;

use std::path::Path;

use nalgebra::Vector3;
use quadsmc_core::model::rigid_body::MotorLag;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::{CascadeOptions, ConfigError, Faults, Params, State};

use crate::controllers::{AnyController, ControllerKind, GainRule, Tuning};

pub use gain_files::OwnGains;
use schema::RawScenario;
pub use spec::*;
use validate::{check_reference, check_steps};

/// The built-in scenarios, by name, with their TOML text.
pub const BUILT_IN: [(&str, &str); 20] = [
    ("paper", include_str!("../../../../scenarios/paper.toml")),
    (
        "paper-wind",
        include_str!("../../../../scenarios/paper-wind.toml"),
    ),
    (
        "paper-motor-fault",
        include_str!("../../../../scenarios/paper-motor-fault.toml"),
    ),
    (
        "paper-heavy",
        include_str!("../../../../scenarios/paper-heavy.toml"),
    ),
    (
        "paper-noisy",
        include_str!("../../../../scenarios/paper-noisy.toml"),
    ),
    (
        "hover-gust",
        include_str!("../../../../scenarios/hover-gust.toml"),
    ),
    (
        "crazyflie-hover",
        include_str!("../../../../scenarios/crazyflie-hover.toml"),
    ),
    (
        "crazyflie-helix",
        include_str!("../../../../scenarios/crazyflie-helix.toml"),
    ),
    (
        "crazyflie-step",
        include_str!("../../../../scenarios/crazyflie-step.toml"),
    ),
    (
        "crazyflie-lemniscate",
        include_str!("../../../../scenarios/crazyflie-lemniscate.toml"),
    ),
    (
        "x500-helix",
        include_str!("../../../../scenarios/x500-helix.toml"),
    ),
    (
        "x500-step",
        include_str!("../../../../scenarios/x500-step.toml"),
    ),
    (
        "x500-wind",
        include_str!("../../../../scenarios/x500-wind.toml"),
    ),
    (
        "x500-motor-fault",
        include_str!("../../../../scenarios/x500-motor-fault.toml"),
    ),
    (
        "x500-heavy",
        include_str!("../../../../scenarios/x500-heavy.toml"),
    ),
    (
        "x500-waypoints",
        include_str!("../../../../scenarios/x500-waypoints.toml"),
    ),
    (
        "crazyflie-slow-motors",
        include_str!("../../../../scenarios/crazyflie-slow-motors.toml"),
    ),
    (
        "crazyflie-slow-motors-mixer",
        include_str!("../../../../scenarios/crazyflie-slow-motors-mixer.toml"),
    ),
    (
        "x500-slow-motors",
        include_str!("../../../../scenarios/x500-slow-motors.toml"),
    ),
    (
        "x500-slow-motors-mixer",
        include_str!("../../../../scenarios/x500-slow-motors-mixer.toml"),
    ),
];

/// The robustness scenarios of `quadsmc robustness` (docs/robustness.md).
pub const ROBUSTNESS: [&str; 6] = [
    "paper",
    "paper-wind",
    "paper-motor-fault",
    "paper-heavy",
    "paper-noisy",
    "hover-gust",
];

/// The most control steps one run may take, round(duration ×
/// control_rate). A run's memory does not grow with its length; this
/// bounds its time: 10⁹ steps (11.6 days of flight at 1 kHz) take about
/// half an hour at 1 to 2 µs a step.
pub const MAX_STEPS: f64 = 1.0e9;

/// The most rows a trace kept in memory may hold (Python's `simulate`,
/// one row per `log_every` control steps, about 450 bytes each): 2·10⁶
/// rows, 0.9 GB. A trace streamed to a file has no such limit.
pub const MAX_TRACE_ROWS: f64 = 2.0e6;

/// The most samples one chattering segment may hold
/// (`metrics.chattering_segment_s` × control_rate): 2¹⁸, 16 MB of buffers
/// for the four inputs.
pub const MAX_SEGMENT_SAMPLES: f64 = 262_144.0;

/// The real vehicles' scenarios (`quadsmc vehicles`, docs/vehicles.md).
pub const VEHICLES: [&str; 10] = [
    "crazyflie-hover",
    "crazyflie-helix",
    "crazyflie-step",
    "crazyflie-lemniscate",
    "x500-helix",
    "x500-step",
    "x500-wind",
    "x500-motor-fault",
    "x500-heavy",
    "x500-waypoints",
];

/// Why a scenario could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario file `{path}`: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Not valid TOML, or not the schema: unknown key, wrong type, missing field.
    #[error("field `{field}`: {message}")]
    Parse {
        /// Dotted path of the field (`.` for the document).
        field: String,
        /// What the parser said, with the value it saw.
        message: String,
    },
    /// Parsed, but a value is out of its domain.
    #[error("field `{field}` = {value}: {reason}")]
    Invalid {
        /// Dotted path of the field.
        field: String,
        /// The value as written.
        value: String,
        /// What it must be.
        reason: String,
    },
    /// Neither a built-in name nor an existing file.
    #[error("unknown scenario `{0}`: not a built-in ({1}) nor a file")]
    Unknown(String, String),
}

fn invalid(field: &str, value: impl Shown, reason: &str) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.to_string(),
        value: value.shown(),
        reason: reason.to_string(),
    }
}

/// `x` when finite, else the error naming `field`.
fn finite(field: &str, x: f64) -> Result<f64, ScenarioError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(invalid(field, x, "must be finite"))
    }
}

/// `x` when finite and > 0.
fn positive(field: &str, x: f64) -> Result<f64, ScenarioError> {
    if finite(field, x)? > 0.0 {
        Ok(x)
    } else {
        Err(invalid(field, x, "must be > 0"))
    }
}

/// The vector `v` when every component is finite.
fn vector(field: &str, v: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    for x in v {
        finite(field, x)?;
    }
    Ok(Vector3::from(v))
}

/// The names a word must be one of, as a message lists them:
/// `"paper", "crazyflie" or "x500"`.
fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    match quoted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// A refused value as a message shows it: a number in its short form
/// ([`quadsmc_core::config::Short`]: `1e300`, not 301 digits), text as
/// it is.
pub(crate) trait Shown {
    /// The value's text.
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        quadsmc_core::config::Short(*self).to_string()
    }
}

impl Shown for String {
    fn shown(&self) -> String {
        self.clone()
    }
}

impl Shown for i64 {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for usize {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for &str {
    fn shown(&self) -> String {
        (*self).to_string()
    }
}

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Short name.
    pub name: String,
    /// One line on what it is.
    pub description: String,
    /// Simulated time (s).
    pub duration: f64,
    /// Control rate (Hz): the runner's tick, at which measurements are
    /// taken and the plant's inputs held.
    pub control_rate: f64,
    /// The position loop runs every `position_every` ticks (position_rate =
    /// control_rate / position_every).
    pub position_every: usize,
    /// The attitude loop runs every `attitude_every` ticks.
    pub attitude_every: usize,
    /// RK4 plant steps per control period.
    pub substeps: u32,
    /// Keep every n-th control step in the trace.
    pub log_every: usize,
    /// Seed of the scenario's random parts.
    pub seed: u64,
    /// The vehicle: its parameters as the controller models them (and as
    /// the plant flies them, unless `plant_params` says otherwise), its
    /// rotor frame and its motors (the rigid-body plant's).
    pub vehicle: Vehicle<f64>,
    /// The vehicle the plant actually flies, when it differs from the
    /// controller's model `params` (model mismatch, as in Monte Carlo
    /// batches); `None` in every scenario read from a file. See
    /// [`Scenario::plant`].
    pub plant_params: Option<Params<f64>>,
    /// The motors the rigid-body plant flies, when they differ from the
    /// vehicle's (`[model_mismatch] motor_lag`; the gain rule and the
    /// controllers keep the vehicle's). See [`Scenario::plant_motors`].
    pub plant_motors: Option<MotorLag<f64>>,
    /// The controller `run` flies by default.
    pub controller: ControllerKind,
    /// Which rule gave the gains (before the file's own values).
    pub gain_rule: GainRule,
    /// The gains every controller is built from, unless it has its own.
    pub tuning: Tuning,
    /// The controllers with their own gain file (`[controller.gains]`),
    /// in the order of their names.
    pub own_gains: Vec<OwnGains>,
    /// The options every controller shares: limits, command filter,
    /// adaptation, PC's mode, the rotor frame of Ω (the vehicle's on the
    /// rigid body, the plus frame on the paper's plant).
    pub options: CascadeOptions<f64>,
    /// What to follow.
    pub trajectory: TrajectorySpec,
    /// What pushes the vehicle off.
    pub disturbance: DisturbanceSum,
    /// Where it starts.
    pub initial: State<f64>,
    /// Ideal or limited actuators.
    pub actuator: ActuatorKind,
    /// Metric windows.
    pub metrics: MetricSettings,
    /// A run diverges when the position error exceeds this (m).
    pub position_error_max: f64,
    /// Wind (`None`: still air).
    pub wind: Option<WindSpec>,
    /// Actuator faults (applied to the plant's rotors).
    pub faults: Faults<f64>,
    /// Sensor noise and delay (`None`: the controller sees the true state).
    pub sensors: Option<SensorSpec>,
    /// The plant the runner flies.
    pub plant: PlantModel,
}

/// The plant of a scenario (`plant = "paper" | "rigid-body"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantModel {
    /// The paper's Euler-angle model behind the `[actuator]` (the default).
    Paper,
    /// The rigid body of [`quadsmc_core::model::rigid_body`] with the
    /// vehicle's frame and motors, its rotors commanded through
    /// [`quadsmc_core::control::allocation::Allocation`].
    RigidBody,
}

impl Scenario {
    /// Flies `duration` s instead of the file's, refused as the file's
    /// would be (finite, > 0, within [`MAX_STEPS`], the reference usable
    /// over it).
    pub fn set_duration(&mut self, duration: f64) -> Result<(), ScenarioError> {
        check_steps(positive("duration", duration)?, self.control_rate)?;
        check_reference(&self.trajectory, duration)?;
        self.duration = duration;
        Ok(())
    }

    /// The rows of the trace when it fits [`MAX_TRACE_ROWS`] in memory;
    /// else the error says which `log_every` keeps it under, or to stream
    /// it to a file.
    pub fn check_trace_in_memory(&self) -> Result<usize, ScenarioError> {
        // One row per `log_every` control steps, the first step included.
        let steps = (self.duration * self.control_rate).round();
        let rows = (steps / self.log_every.max(1) as f64).floor() + 1.0;
        if rows > MAX_TRACE_ROWS {
            let needed = (steps / (MAX_TRACE_ROWS - 1.0)).ceil();
            return Err(invalid(
                "log_every",
                self.log_every,
                &format!(
                    "keeps {rows:e} trace rows in memory, more than {MAX_TRACE_ROWS:e}; \
                     a log_every of at least {needed} keeps the run under it, \
                     or stream the trace to a file (`quadsmc run --out`)"
                ),
            ));
        }
        Ok(rows as usize)
    }

    /// The gains and options the controller `kind` is built from: its
    /// own gain file's when it has one, else the scenario's.
    pub fn gains_for(&self, kind: ControllerKind) -> (Tuning, CascadeOptions<f64>) {
        match self.own_gains.iter().find(|g| g.controller == kind) {
            Some(own) => (
                own.tuning,
                CascadeOptions {
                    filter_omega: own.filter_omega,
                    ..self.options
                },
            ),
            None => (self.tuning, self.options),
        }
    }

    /// The controller `kind` with this scenario's vehicle (as the
    /// controller's model), gains and options ([`Scenario::gains_for`]).
    pub fn controller_for(&self, kind: ControllerKind) -> Result<AnyController, ConfigError<f64>> {
        let (tuning, options) = self.gains_for(kind);
        AnyController::new(kind, &self.vehicle.params, &tuning, options)
    }

    /// The parameters of the flown vehicle (plant, actuator and hover
    /// weight): `plant_params` when set, else the model `params`.
    pub fn plant(&self) -> &Params<f64> {
        self.plant_params.as_ref().unwrap_or(&self.vehicle.params)
    }

    /// The motors the rigid-body plant flies: `plant_motors` when set,
    /// else the vehicle's.
    pub fn plant_motors(&self) -> Option<MotorLag<f64>> {
        self.plant_motors.or(self.vehicle.motors)
    }

    /// A built-in scenario by name, or else a TOML file by path.
    pub fn load(name_or_path: &str) -> Result<Self, ScenarioError> {
        if let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name_or_path) {
            return Self::from_toml(text);
        }
        let path = Path::new(name_or_path);
        if !path.exists() {
            let names: Vec<&str> = BUILT_IN.iter().map(|(n, _)| *n).collect();
            return Err(ScenarioError::Unknown(
                name_or_path.to_string(),
                names.join(", "),
            ));
        }
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: name_or_path.to_string(),
            source,
        })?;
        Self::from_toml_in(&text, path.parent())
    }

    /// Parses and validates a scenario written as JSON, with the same schema
    /// as the TOML files (the form a Python dict takes on its way in).
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        // Read as a value first: what it then fails on is reported by its
        // field path alone, with no position in text the user (Python's
        // dict overrides) never saw.
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| ScenarioError::Parse {
                field: ".".to_string(),
                message: e.to_string(),
            })?;
        let raw: RawScenario =
            serde_path_to_error::deserialize(value).map_err(|e| ScenarioError::Parse {
                field: e.path().to_string(),
                message: e.into_inner().to_string(),
            })?;
        raw.validate(None)
    }

    /// Parses and validates TOML text; a relative path in it (a CSV
    /// trajectory's) is read from the current directory.
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_in(text, None)
    }

    /// Parses and validates the TOML text of a file in `dir`: a relative
    /// path in it is read from `dir` (from the current directory when
    /// `dir` is `None`).
    pub fn from_toml_in(text: &str, dir: Option<&Path>) -> Result<Self, ScenarioError> {
        let de = toml::Deserializer::parse(text).map_err(|e| ScenarioError::Parse {
            field: ".".to_string(),
            message: e.message().to_string(),
        })?;
        let raw: RawScenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let field = e.path().to_string();
            ScenarioError::Parse {
                field,
                message: e.into_inner().message().to_string(),
            }
        })?;
        raw.validate(dir)
    }
}
