//! Scenarios: what to fly, read from TOML. The file is parsed into raw
//! serde structs (`deny_unknown_fields`) and then validated into
//! [`Scenario`]; every error names the field path and the bad value.

use std::path::Path;

use nalgebra::Vector3;
use quadsmc_core::{
    ConfigError, Disturbance, Dryden, Fault, Faults, Gust, Helix, Hover, Leakage, Limits, Lumped,
    PaperSinusoids, Params, PcGains, PcMode, Problem, Reference, Section, State, Trajectory,
};
use serde::Deserialize;

use quadsmc_core::control::controller::MAX_DT;
use quadsmc_core::control::scaling::Scaling;
use quadsmc_core::frame::Frame;
use quadsmc_core::model::rigid_body::MotorLag;
use quadsmc_core::model::vehicle::Vehicle;

use crate::controllers::{AnyController, ControllerKind, GainRule, Tuning};

/// The built-in scenarios, by name, with their TOML text.
pub const BUILT_IN: [(&str, &str); 13] = [
    ("paper", include_str!("../../../scenarios/paper.toml")),
    (
        "paper-wind",
        include_str!("../../../scenarios/paper-wind.toml"),
    ),
    (
        "paper-motor-fault",
        include_str!("../../../scenarios/paper-motor-fault.toml"),
    ),
    (
        "paper-heavy",
        include_str!("../../../scenarios/paper-heavy.toml"),
    ),
    (
        "paper-noisy",
        include_str!("../../../scenarios/paper-noisy.toml"),
    ),
    (
        "hover-gust",
        include_str!("../../../scenarios/hover-gust.toml"),
    ),
    (
        "crazyflie-hover",
        include_str!("../../../scenarios/crazyflie-hover.toml"),
    ),
    (
        "crazyflie-helix",
        include_str!("../../../scenarios/crazyflie-helix.toml"),
    ),
    (
        "crazyflie-step",
        include_str!("../../../scenarios/crazyflie-step.toml"),
    ),
    (
        "x500-helix",
        include_str!("../../../scenarios/x500-helix.toml"),
    ),
    (
        "x500-wind",
        include_str!("../../../scenarios/x500-wind.toml"),
    ),
    (
        "x500-motor-fault",
        include_str!("../../../scenarios/x500-motor-fault.toml"),
    ),
    (
        "x500-heavy",
        include_str!("../../../scenarios/x500-heavy.toml"),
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
pub const VEHICLES: [&str; 7] = [
    "crazyflie-hover",
    "crazyflie-helix",
    "crazyflie-step",
    "x500-helix",
    "x500-wind",
    "x500-motor-fault",
    "x500-heavy",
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

fn invalid(field: &str, value: impl std::fmt::Display, reason: &str) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: Option<String>,
    description: Option<String>,
    duration: f64,
    control_rate: f64,
    position_rate: Option<f64>,
    attitude_rate: Option<f64>,
    physics_rate: Option<f64>,
    plant: Option<String>,
    log_every: Option<i64>,
    seed: Option<u64>,
    vehicle: Option<RawVehicle>,
    controller: Option<RawController>,
    trajectory: Option<RawTrajectory>,
    #[serde(default)]
    disturbance: Vec<RawDisturbance>,
    initial: Option<RawInitial>,
    actuator: Option<RawActuator>,
    limits: Option<RawLimits>,
    metrics: Option<RawMetrics>,
    divergence: Option<RawDivergence>,
    wind: Option<RawWind>,
    #[serde(default)]
    fault: Vec<RawFault>,
    model_mismatch: Option<RawMismatch>,
    sensors: Option<RawSensors>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWind {
    mean: Option<[f64; 3]>,
    turbulence: Option<String>,
    sigma: Option<[f64; 3]>,
    length: Option<[f64; 3]>,
    airspeed: Option<f64>,
    altitude: Option<f64>,
    gust: Option<RawGust>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGust {
    t: f64,
    velocity: [f64; 3],
    rise: Option<f64>,
    duration: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum RawFault {
    LossOfEffectiveness { motor: i64, t: f64, fraction: f64 },
    Stuck { motor: i64, t: f64, speed: f64 },
    ThrustBias { t: f64, bias: f64 },
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMismatch {
    mass: Option<f64>,
    inertia: Option<f64>,
    drag: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSensors {
    position_std: Option<f64>,
    attitude_std: Option<f64>,
    velocity_std: Option<f64>,
    rates_std: Option<f64>,
    delay_steps: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVehicle {
    preset: Option<String>,
    frame: Option<String>,
    tau_up: Option<f64>,
    tau_down: Option<f64>,
    mass: Option<f64>,
    arm_length: Option<f64>,
    ix: Option<f64>,
    iy: Option<f64>,
    iz: Option<f64>,
    jr: Option<f64>,
    k_phi: Option<f64>,
    k_theta: Option<f64>,
    k_psi: Option<f64>,
    k_x: Option<f64>,
    k_y: Option<f64>,
    k_z: Option<f64>,
    g: Option<f64>,
    thrust_factor: Option<f64>,
    drag_factor: Option<f64>,
    omega_min: Option<f64>,
    omega_max: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawController {
    name: Option<String>,
    mode: Option<String>,
    gain_rule: Option<String>,
    sigma: Option<f64>,
    pc: Option<RawPcGains>,
    bounds: Option<RawBounds>,
    adaptation: Option<RawAdaptation>,
    bsmc: Option<RawBsmc>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBounds {
    param_rel: Option<f64>,
    d4_ratio: Option<[f64; 2]>,
    delta_att_max: Option<[f64; 3]>,
    delta_pos_max: Option<f64>,
    a_pos_max: Option<f64>,
    mu_max: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAdaptation {
    leakage: Option<f64>,
    dead_zone: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBsmc {
    k_s_att: Option<[f64; 3]>,
    k_s_pos: Option<[f64; 3]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPcGains {
    c_att: Option<[f64; 3]>,
    c_pos: Option<[f64; 3]>,
    lambda_att: Option<[f64; 3]>,
    lambda_pos: Option<[f64; 3]>,
    gamma: Option<[f64; 4]>,
    beta: Option<[f64; 3]>,
    eta: Option<[f64; 3]>,
    filter_omega: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum RawTrajectory {
    Helix {
        radius: Option<f64>,
        omega: Option<f64>,
        phase: Option<f64>,
        z0: Option<f64>,
        climb_rate: Option<f64>,
        yaw_amplitude: Option<f64>,
        yaw_omega: Option<f64>,
    },
    Hover {
        position: [f64; 3],
        yaw: Option<f64>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum RawDisturbance {
    PaperSinusoids { scale: Option<f64> },
    Constant { values: [f64; 6] },
    Step { t: f64, values: [f64; 6] },
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    position: Option<[f64; 3]>,
    attitude: Option<[f64; 3]>,
    velocity: Option<[f64; 3]>,
    rates: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawActuator {
    kind: String,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    tilt_max_deg: Option<f64>,
    thrust_min: Option<f64>,
    thrust_max: Option<f64>,
    torque_max: Option<[f64; 3]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMetrics {
    transient_s: Option<f64>,
    steady_state_s: Option<f64>,
    band_m: Option<f64>,
    chattering_cutoff_hz: Option<f64>,
    chattering_segment_s: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDivergence {
    position_error_max: Option<f64>,
}

/// The reference trajectory of a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrajectorySpec {
    /// The paper's helix family.
    Helix(Helix<f64>),
    /// Hold a point.
    Hover(Hover<f64>),
}

impl Trajectory<f64> for TrajectorySpec {
    fn reference(&self, t: f64) -> Reference<f64> {
        match self {
            TrajectorySpec::Helix(h) => h.reference(t),
            TrajectorySpec::Hover(h) => h.reference(t),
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

/// The actuator model between controller and plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActuatorKind {
    /// Inputs pass unchanged (the paper's assumption).
    Ideal,
    /// Rotor speeds within the vehicle's limits.
    Mixer,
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

/// The Dryden low-altitude model of MIL-F-8785C for a turbulence level
/// (W20 = 15, 30, 45 kt for light, moderate, severe) at `altitude` m
/// (h in feet, at least 10 ft): σ_w = 0.1·W20,
/// σ_u = σ_v = σ_w/(0.177 + 0.000823h)^0.4, L_w = h,
/// L_u = L_v = h/(0.177 + 0.000823h)^1.2. Returns (σ, L) per inertial axis
/// (x, y horizontal, z vertical), in m/s and m.
pub fn dryden_low_altitude(w20_knots: f64, altitude: f64) -> (Vector3<f64>, Vector3<f64>) {
    const FT: f64 = 0.3048;
    const KT: f64 = 0.514_444;
    let h = (altitude / FT).max(10.0);
    let sigma_w = 0.1 * w20_knots * KT;
    let q = 0.177 + 0.000823 * h;
    let sigma_uv = sigma_w / q.powf(0.4);
    let l_uv = h / q.powf(1.2) * FT;
    (
        Vector3::new(sigma_uv, sigma_uv, sigma_w),
        Vector3::new(l_uv, l_uv, h * FT),
    )
}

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
    /// The vehicle, as the controller models it (and as the plant flies
    /// it, unless `plant_params` says otherwise).
    pub params: Params<f64>,
    /// The vehicle the plant actually flies, when it differs from the
    /// controller's model `params` (model mismatch, as in Monte Carlo
    /// batches); `None` in every scenario read from a file. See
    /// [`Scenario::plant`].
    pub plant_params: Option<Params<f64>>,
    /// The controller `run` flies by default.
    pub controller: ControllerKind,
    /// PC's mode.
    pub mode: PcMode,
    /// Which rule gave the gains (before the file's own values).
    pub gain_rule: GainRule,
    /// The gains every controller is built from.
    pub tuning: Tuning,
    /// What to follow.
    pub trajectory: TrajectorySpec,
    /// What pushes the vehicle off.
    pub disturbance: DisturbanceSum,
    /// Where it starts.
    pub initial: State<f64>,
    /// Ideal or limited actuators.
    pub actuator: ActuatorKind,
    /// Output limits shared by every controller.
    pub limits: Limits<f64>,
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
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlantModel {
    /// The paper's Euler-angle model behind the `[actuator]` (the default).
    Paper,
    /// The rigid body of [`quadsmc_core::model::rigid_body`] with the
    /// vehicle's frame and motors, its rotors commanded through
    /// [`quadsmc_core::control::allocation::Allocation`].
    RigidBody {
        /// Where the rotors sit.
        frame: Frame,
        /// Motor lag (`None`: motors follow their command at once).
        motors: Option<MotorLag<f64>>,
    },
}

impl Scenario {
    /// Flies `duration` s instead of the file's, refused as the file's
    /// would be (finite, > 0, within [`MAX_STEPS`]).
    pub fn set_duration(&mut self, duration: f64) -> Result<(), ScenarioError> {
        check_steps(positive("duration", duration)?, self.control_rate)?;
        self.duration = duration;
        Ok(())
    }

    /// The rows of the run's trace, one per `log_every` control steps.
    pub fn trace_rows(&self) -> f64 {
        let steps = (self.duration * self.control_rate).round();
        (steps / self.log_every.max(1) as f64).floor() + 1.0
    }

    /// The rows of the trace when it fits [`MAX_TRACE_ROWS`] in memory;
    /// else the error says which `log_every` keeps it under, or to stream
    /// it to a file.
    pub fn check_trace_in_memory(&self) -> Result<usize, ScenarioError> {
        let rows = self.trace_rows();
        if rows > MAX_TRACE_ROWS {
            let steps = (self.duration * self.control_rate).round();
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

    /// The controller `kind` with this scenario's vehicle (as the
    /// controller's model), gains, mode and limits.
    pub fn controller_for(&self, kind: ControllerKind) -> Result<AnyController, ConfigError<f64>> {
        AnyController::new(kind, &self.params, &self.tuning, self.mode, self.limits)
    }

    /// The parameters of the flown vehicle (plant, actuator and hover
    /// weight): `plant_params` when set, else the model `params`.
    pub fn plant(&self) -> &Params<f64> {
        self.plant_params.as_ref().unwrap_or(&self.params)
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
        Self::from_toml(&text)
    }

    /// Parses and validates a scenario written as JSON, with the same schema
    /// as the TOML files (the form a Python dict takes on its way in).
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let raw: RawScenario =
            serde_path_to_error::deserialize(&mut de).map_err(|e| ScenarioError::Parse {
                field: e.path().to_string(),
                message: e.into_inner().to_string(),
            })?;
        raw.validate()
    }

    /// Parses and validates TOML text.
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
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
        raw.validate()
    }
}

fn finite(field: &str, x: f64) -> Result<f64, ScenarioError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(invalid(field, x, "must be finite"))
    }
}

fn positive(field: &str, x: f64) -> Result<f64, ScenarioError> {
    if finite(field, x)? > 0.0 {
        Ok(x)
    } else {
        Err(invalid(field, x, "must be > 0"))
    }
}

fn vector(field: &str, v: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    for x in v {
        finite(field, x)?;
    }
    Ok(Vector3::from(v))
}

fn positive_vector(field: &str, v: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    for x in v {
        positive(field, x)?;
    }
    Ok(Vector3::from(v))
}

impl RawVehicle {
    /// The preset with the given keys in place of its values.
    fn validate(self) -> Result<Vehicle<f64>, ScenarioError> {
        let name = self.preset.as_deref().unwrap_or("paper");
        let Some(mut v) = Vehicle::preset(name) else {
            return Err(invalid(
                "vehicle.preset",
                format!("\"{name}\""),
                "must be \"paper\", \"crazyflie\" or \"x500\"",
            ));
        };
        let p = &mut v.params;
        let fields = [
            (self.mass, &mut p.mass),
            (self.arm_length, &mut p.arm_length),
            (self.ix, &mut p.ix),
            (self.iy, &mut p.iy),
            (self.iz, &mut p.iz),
            (self.jr, &mut p.jr),
            (self.k_phi, &mut p.k_phi),
            (self.k_theta, &mut p.k_theta),
            (self.k_psi, &mut p.k_psi),
            (self.k_x, &mut p.k_x),
            (self.k_y, &mut p.k_y),
            (self.k_z, &mut p.k_z),
            (self.g, &mut p.g),
            (self.thrust_factor, &mut p.thrust_factor),
            (self.drag_factor, &mut p.drag_factor),
            (self.omega_min, &mut p.omega_min),
            (self.omega_max, &mut p.omega_max),
        ];
        for (given, slot) in fields {
            if let Some(v) = given {
                *slot = v;
            }
        }
        v.params.validate().map_err(|e| config_error(e, None))?;
        v.frame = match self.frame.as_deref() {
            None => v.frame,
            Some("plus") => Frame::Plus,
            Some("x") => Frame::X,
            Some(other) => {
                return Err(invalid(
                    "vehicle.frame",
                    format!("\"{other}\""),
                    "must be \"plus\" or \"x\"",
                ))
            }
        };
        if let Some(lag) = MotorLag::from_given(self.tau_up, self.tau_down) {
            v.motors = Some(lag);
            // The core's check of the time constants, named by its path.
            v.rigid_body().map_err(|e| config_error(e, None))?;
        }
        Ok(v)
    }
}

impl RawController {
    /// The gains of the rule with the given ones in place of its values;
    /// the core's constructors check them (see [`RawScenario::validate`]).
    fn tuning(self, rule: Tuning) -> Tuning {
        let mut t = rule;
        if let Some(pc) = self.pc {
            t.pc = pc.gains(t.pc);
        }
        if let Some(b) = self.bounds {
            let scalars = [
                (b.param_rel, &mut t.bounds.param_rel),
                (b.delta_pos_max, &mut t.bounds.delta_pos_max),
                (b.a_pos_max, &mut t.bounds.a_pos_max),
                (b.mu_max, &mut t.bounds.mu_max),
            ];
            for (given, slot) in scalars {
                if let Some(v) = given {
                    *slot = v;
                }
            }
            if let Some(v) = b.d4_ratio {
                t.bounds.d4_ratio = v.into();
            }
            if let Some(v) = b.delta_att_max {
                t.bounds.delta_att_max = v.into();
            }
        }
        if let Some(a) = self.adaptation {
            if let Some(sigma) = a.leakage {
                t.adaptation.leakage = Leakage::Sigma(sigma);
            }
            if let Some(v) = a.dead_zone {
                t.adaptation.dead_zone = v;
            }
        }
        if let Some(k) = self.bsmc {
            if let Some(v) = k.k_s_att {
                t.k_s_att = v.into();
            }
            if let Some(v) = k.k_s_pos {
                t.k_s_pos = v.into();
            }
        }
        t
    }
}

impl RawPcGains {
    /// `base` with the given gains in place of its own.
    fn gains(self, base: PcGains<f64>) -> PcGains<f64> {
        let mut g = base;
        let triples = [
            (self.c_att, &mut g.c_att),
            (self.c_pos, &mut g.c_pos),
            (self.lambda_att, &mut g.lambda_att),
            (self.lambda_pos, &mut g.lambda_pos),
            (self.beta, &mut g.beta),
            (self.eta, &mut g.eta),
        ];
        for (given, slot) in triples {
            if let Some(v) = given {
                *slot = Vector3::from(v);
            }
        }
        if let Some(v) = self.gamma {
            g.gamma = v.into();
        }
        if let Some(w) = self.filter_omega {
            g.filter_omega = w;
        }
        g
    }
}

/// Whether a run of `duration` s at `control_rate` Hz fits [`MAX_STEPS`].
fn check_steps(duration: f64, control_rate: f64) -> Result<(), ScenarioError> {
    // Both factors are finite and > 0: the product is > 0, or +inf.
    let steps = (duration * control_rate).round();
    if steps > MAX_STEPS {
        return Err(invalid(
            "duration",
            duration,
            &format!(
                "makes {steps:e} control steps at {control_rate} Hz, more than the {MAX_STEPS:e} \
                 one run may take"
            ),
        ));
    }
    Ok(())
}

/// The chattering segment of `seconds` when it holds 4 to
/// [`MAX_SEGMENT_SAMPLES`] samples at `control_rate`.
fn segment_length(seconds: f64, control_rate: f64) -> Result<f64, ScenarioError> {
    let field = "metrics.chattering_segment_s";
    let samples = (positive(field, seconds)? * control_rate).round();
    if !(4.0..=MAX_SEGMENT_SAMPLES).contains(&samples) {
        return Err(invalid(
            field,
            seconds,
            &format!(
                "makes segments of {samples:e} samples at {control_rate} Hz: \
                 must be 4 to {MAX_SEGMENT_SAMPLES}"
            ),
        ));
    }
    Ok(seconds)
}

/// `ratio` as a whole number in 1..=1000, or `None`.
fn whole_ratio(ratio: f64) -> Option<usize> {
    let whole = (1.0..=1000.0).contains(&ratio) && (ratio - ratio.round()).abs() <= 1e-9;
    whole.then(|| ratio.round() as usize)
}

/// The rate of one loop, `rate` (Hz), as a whole number of control ticks
/// whose period the controllers accept (at most `MAX_DT`).
fn loop_every(field: &str, rate: f64, control_rate: f64) -> Result<usize, ScenarioError> {
    let every = whole_ratio(control_rate / positive(field, rate)?).ok_or_else(|| {
        invalid(
            field,
            rate,
            "must be control_rate divided by a whole number in 1..=1000",
        )
    })?;
    if every as f64 / control_rate > MAX_DT {
        return Err(invalid(
            field,
            rate,
            &format!(
                "must be at least {} Hz (a period of at most {MAX_DT} s)",
                1.0 / MAX_DT
            ),
        ));
    }
    Ok(every)
}

/// A core constructor's refusal, with the field path and the value as the
/// scenario file has them (`tilt_max_deg`, as written, for the tilt limit
/// core checks in radians).
fn config_error(e: ConfigError<f64>, tilt_max_deg: Option<f64>) -> ScenarioError {
    let path = e.path().to_string();
    let reason = e.problem.to_string();
    match (e.section, e.field) {
        (Section::Params, _) => invalid(&format!("vehicle.{path}"), e.value, &reason),
        (Section::Gains, "k_s_att" | "k_s_pos") => {
            invalid(&format!("controller.bsmc.{path}"), e.value, &reason)
        }
        (Section::Gains, _) => invalid(&format!("controller.pc.{path}"), e.value, &reason),
        (Section::Limits, "tilt_max") => {
            let reason = match e.problem {
                Problem::NotBelow(_) => "must be < 90".to_string(),
                other => other.to_string(),
            };
            let degrees = tilt_max_deg.unwrap_or(e.value.to_degrees());
            invalid("limits.tilt_max_deg", degrees, &reason)
        }
        (Section::Limits, _) => invalid(&format!("limits.{path}"), e.value, &reason),
        // The rule's rates are the scenario's own top-level keys.
        (Section::Rates, _) => invalid(&path, e.value, &reason),
        // Bounds and adaptation options: `controller.bounds.*`,
        // `controller.adaptation.*`.
        (section, _) => invalid(
            &format!("controller.{}.{path}", section.name()),
            e.value,
            &reason,
        ),
    }
}

impl RawScenario {
    fn validate(self) -> Result<Scenario, ScenarioError> {
        let duration = positive("duration", self.duration)?;
        let control_rate = positive("control_rate", self.control_rate)?;
        if !(100.0..=100_000.0).contains(&control_rate) {
            return Err(invalid(
                "control_rate",
                control_rate,
                "must be within [100, 100000] Hz",
            ));
        }
        let physics_rate = positive("physics_rate", self.physics_rate.unwrap_or(control_rate))?;
        let substeps = whole_ratio(physics_rate / control_rate).ok_or_else(|| {
            invalid(
                "physics_rate",
                physics_rate,
                "must be control_rate times a whole number in 1..=1000",
            )
        })?;
        let position_every = loop_every(
            "position_rate",
            self.position_rate.unwrap_or(control_rate),
            control_rate,
        )?;
        let attitude_every = loop_every(
            "attitude_rate",
            self.attitude_rate.unwrap_or(control_rate),
            control_rate,
        )?;
        if position_every % attitude_every != 0 {
            return Err(invalid(
                "position_rate",
                control_rate / position_every as f64,
                "must divide attitude_rate (a position step falls on an attitude step)",
            ));
        }
        let log_every = self.log_every.unwrap_or(1);
        if log_every < 1 {
            return Err(invalid("log_every", log_every, "must be >= 1"));
        }
        let log_every = usize::try_from(log_every).unwrap_or(usize::MAX);
        check_steps(duration, control_rate)?;
        let vehicle = self.vehicle.unwrap_or_default().validate()?;
        let params = vehicle.params;
        let controller = self.controller.unwrap_or_default();
        let kind = match controller.name.as_deref() {
            None => ControllerKind::Pc,
            Some(name) => name.parse().map_err(|_| {
                invalid(
                    "controller.name",
                    format!("\"{name}\""),
                    "must be one of pc, sbc, bsmc, asmc",
                )
            })?,
        };
        let mode = match controller.mode.as_deref() {
            None => PcMode::Robust,
            Some(name) => PcMode::from_name(name).ok_or_else(|| {
                invalid(
                    "controller.mode",
                    format!("\"{name}\""),
                    "must be \"robust\" or \"as-printed\"",
                )
            })?,
        };
        let gain_rule = match controller.gain_rule.as_deref() {
            None | Some("paper") => GainRule::Paper,
            Some("scaled") => GainRule::Scaled,
            Some(other) => {
                return Err(invalid(
                    "controller.gain_rule",
                    format!("\"{other}\""),
                    "must be \"paper\" or \"scaled\"",
                ))
            }
        };
        let (rule, rule_limits) = match (gain_rule, controller.sigma) {
            (GainRule::Paper, None) => (Tuning::paper(), Limits::for_params(&params)),
            (GainRule::Paper, Some(sigma)) => {
                return Err(invalid(
                    "controller.sigma",
                    sigma,
                    "needs gain_rule = \"scaled\"",
                ))
            }
            (GainRule::Scaled, sigma) => {
                let mut scaling = Scaling::new(
                    &vehicle,
                    control_rate / position_every as f64,
                    control_rate / attitude_every as f64,
                )
                .map_err(|e| config_error(e, None))?;
                if let Some(sigma) = sigma {
                    if !(sigma > 0.0 && sigma <= 1.0) {
                        return Err(invalid("controller.sigma", sigma, "must be in (0, 1]"));
                    }
                    scaling.sigma = sigma;
                }
                (Tuning::scaled(&scaling), scaling.limits)
            }
        };
        let tuning = controller.tuning(rule);
        let trajectory = match self.trajectory {
            None => TrajectorySpec::Helix(Helix::paper()),
            Some(RawTrajectory::Helix {
                radius,
                omega,
                phase,
                z0,
                climb_rate,
                yaw_amplitude,
                yaw_omega,
            }) => {
                let p = Helix::paper();
                let pick =
                    |field: &str, v: Option<f64>, default: f64| finite(field, v.unwrap_or(default));
                TrajectorySpec::Helix(Helix {
                    radius: pick("trajectory.radius", radius, p.radius)?,
                    omega: pick("trajectory.omega", omega, p.omega)?,
                    phase: pick("trajectory.phase", phase, p.phase)?,
                    z0: pick("trajectory.z0", z0, p.z0)?,
                    climb_rate: pick("trajectory.climb_rate", climb_rate, p.climb_rate)?,
                    yaw_amplitude: pick(
                        "trajectory.yaw_amplitude",
                        yaw_amplitude,
                        p.yaw_amplitude,
                    )?,
                    yaw_omega: pick("trajectory.yaw_omega", yaw_omega, p.yaw_omega)?,
                })
            }
            Some(RawTrajectory::Hover { position, yaw }) => TrajectorySpec::Hover(Hover {
                pos: vector("trajectory.position", position)?,
                yaw: finite("trajectory.yaw", yaw.unwrap_or(0.0))?,
            }),
        };
        let mut terms = Vec::with_capacity(self.disturbance.len());
        for (i, d) in self.disturbance.into_iter().enumerate() {
            let field = |name: &str| format!("disturbance[{i}].{name}");
            let lumped = |name: &str, v: [f64; 6]| -> Result<Lumped<f64>, ScenarioError> {
                for x in v {
                    finite(&field(name), x)?;
                }
                Ok(Lumped::from_array(v))
            };
            terms.push(match d {
                RawDisturbance::PaperSinusoids { scale } => {
                    DisturbanceSpec::PaperSinusoids(PaperSinusoids {
                        scale: finite(&field("scale"), scale.unwrap_or(1.0))?,
                    })
                }
                RawDisturbance::Constant { values } => {
                    DisturbanceSpec::Constant(lumped("values", values)?)
                }
                RawDisturbance::Step { t, values } => DisturbanceSpec::Step(quadsmc_core::Step {
                    t_step: finite(&field("t"), t)?,
                    value: lumped("values", values)?,
                }),
            });
        }
        let init = self.initial.unwrap_or_default();
        let zero = [0.0; 3];
        let initial = State {
            pos: vector("initial.position", init.position.unwrap_or(zero))?,
            att: vector("initial.attitude", init.attitude.unwrap_or(zero))?,
            vel: vector("initial.velocity", init.velocity.unwrap_or(zero))?,
            rate: vector("initial.rates", init.rates.unwrap_or(zero))?,
        };
        let actuator = match self.actuator.as_ref().map(|a| a.kind.as_str()) {
            None | Some("ideal") => ActuatorKind::Ideal,
            Some("mixer") => ActuatorKind::Mixer,
            Some(other) => {
                return Err(invalid(
                    "actuator.kind",
                    format!("\"{other}\""),
                    "must be \"ideal\" or \"mixer\"",
                ))
            }
        };
        let raw_limits = self.limits.unwrap_or_default();
        let mut limits = rule_limits;
        if let Some(deg) = raw_limits.tilt_max_deg {
            limits.tilt_max = deg.to_radians();
        }
        if let Some(v) = raw_limits.thrust_min {
            limits.thrust_min = v;
        }
        if let Some(v) = raw_limits.thrust_max {
            limits.thrust_max = v;
        }
        if let Some(v) = raw_limits.torque_max {
            limits.torque_max = Vector3::from(v);
        }
        for kind in ControllerKind::ALL {
            AnyController::new(kind, &params, &tuning, mode, limits)
                .map_err(|e| config_error(e, raw_limits.tilt_max_deg))?;
        }
        let m = self.metrics.unwrap_or_default();
        let metrics = MetricSettings {
            transient_s: finite("metrics.transient_s", m.transient_s.unwrap_or(5.0))?,
            steady_state_s: finite("metrics.steady_state_s", m.steady_state_s.unwrap_or(10.0))?,
            band_m: positive("metrics.band_m", m.band_m.unwrap_or(0.1))?,
            chattering_cutoff_hz: positive(
                "metrics.chattering_cutoff_hz",
                m.chattering_cutoff_hz.unwrap_or(50.0),
            )?,
            chattering_segment_s: segment_length(
                m.chattering_segment_s.unwrap_or(1.0),
                control_rate,
            )?,
        };
        let position_error_max = positive(
            "divergence.position_error_max",
            self.divergence
                .unwrap_or_default()
                .position_error_max
                .unwrap_or(100.0),
        )?;
        let wind = match self.wind {
            None => None,
            Some(w) => Some(w.validate()?),
        };
        let mut faults = Faults::none();
        for (i, f) in self.fault.into_iter().enumerate() {
            let fault = f.validate(i, &params)?;
            faults
                .push(fault)
                .map_err(|e| invalid("fault", i + 1, &format!("{e}")))?;
        }
        let plant_params = match self.model_mismatch {
            None => None,
            Some(m) => Some(m.validate(&params)?),
        };
        let sensors = match self.sensors {
            None => None,
            Some(s) => Some(s.validate()?),
        };
        let plant = match self.plant.as_deref() {
            None | Some("paper") => PlantModel::Paper,
            Some("rigid-body") => {
                if let Some(a) = &self.actuator {
                    return Err(invalid(
                        "actuator.kind",
                        format!("\"{}\"", a.kind),
                        "must be left out with plant = \"rigid-body\", which allocates to its rotors",
                    ));
                }
                if let Some(lag) = &vehicle.motors {
                    // RK4 of Ω̇ = (Ω_cmd − Ω)/τ is stable for h/τ < 2.78;
                    // one step per time constant keeps it accurate too.
                    let h = 1.0 / (control_rate * substeps as f64);
                    for (field, tau) in [
                        ("vehicle.tau_up", lag.tau_up),
                        ("vehicle.tau_down", lag.tau_down),
                    ] {
                        if tau < h {
                            return Err(invalid(
                                field,
                                tau,
                                "must be at least the physics step 1/physics_rate",
                            ));
                        }
                    }
                }
                PlantModel::RigidBody {
                    frame: vehicle.frame,
                    motors: vehicle.motors,
                }
            }
            Some(other) => {
                return Err(invalid(
                    "plant",
                    format!("\"{other}\""),
                    "must be \"paper\" or \"rigid-body\"",
                ))
            }
        };
        Ok(Scenario {
            name: self.name.unwrap_or_else(|| "unnamed".to_string()),
            description: self.description.unwrap_or_default(),
            duration,
            control_rate,
            position_every,
            attitude_every,
            substeps: substeps as u32,
            log_every,
            seed: self.seed.unwrap_or(0),
            params,
            plant_params,
            controller: kind,
            mode,
            gain_rule,
            tuning,
            trajectory,
            disturbance: DisturbanceSum(terms),
            initial,
            actuator,
            limits,
            metrics,
            position_error_max,
            wind,
            faults,
            sensors,
            plant,
        })
    }
}

fn non_negative(field: &str, x: f64) -> Result<f64, ScenarioError> {
    if finite(field, x)? >= 0.0 {
        Ok(x)
    } else {
        Err(invalid(field, x, "must be >= 0"))
    }
}

impl RawWind {
    fn validate(self) -> Result<WindSpec, ScenarioError> {
        let mean = vector("wind.mean", self.mean.unwrap_or([0.0; 3]))?;
        let airspeed = positive("wind.airspeed", self.airspeed.unwrap_or(5.0))?;
        let altitude = positive("wind.altitude", self.altitude.unwrap_or(5.0))?;
        let level = match self.turbulence.as_deref() {
            None | Some("none") => None,
            Some("light") => Some(15.0),
            Some("moderate") => Some(30.0),
            Some("severe") => Some(45.0),
            Some(other) => {
                return Err(invalid(
                    "wind.turbulence",
                    format!("\"{other}\""),
                    "must be one of \"none\", \"light\", \"moderate\", \"severe\"",
                ))
            }
        };
        let turbulence = match (level, self.sigma, self.length) {
            (Some(_), Some(s), _) => {
                return Err(invalid(
                    "wind.sigma",
                    format!("{s:?}"),
                    "give either wind.turbulence or wind.sigma and wind.length, not both",
                ))
            }
            (Some(_), None, Some(l)) => {
                return Err(invalid(
                    "wind.length",
                    format!("{l:?}"),
                    "give either wind.turbulence or wind.sigma and wind.length, not both",
                ))
            }
            (Some(w20), None, None) => {
                let (sigma, length) = dryden_low_altitude(w20, altitude);
                Some(Dryden {
                    sigma,
                    length,
                    airspeed,
                })
            }
            (None, Some(s), Some(l)) => {
                for x in s {
                    non_negative("wind.sigma", x)?;
                }
                Some(Dryden {
                    sigma: Vector3::from(s),
                    length: positive_vector("wind.length", l)?,
                    airspeed,
                })
            }
            (None, Some(s), None) => {
                return Err(invalid(
                    "wind.sigma",
                    format!("{s:?}"),
                    "needs wind.length too",
                ))
            }
            (None, None, Some(l)) => {
                return Err(invalid(
                    "wind.length",
                    format!("{l:?}"),
                    "needs wind.sigma too",
                ))
            }
            (None, None, None) => None,
        };
        let gust = match self.gust {
            None => None,
            Some(g) => Some(Gust {
                start: finite("wind.gust.t", g.t)?,
                rise: non_negative("wind.gust.rise", g.rise.unwrap_or(0.0))?,
                duration: match g.duration {
                    None => f64::INFINITY,
                    Some(d) => positive("wind.gust.duration", d)?,
                },
                velocity: vector("wind.gust.velocity", g.velocity)?,
            }),
        };
        Ok(WindSpec {
            mean,
            gust,
            turbulence,
        })
    }
}

impl RawFault {
    fn validate(self, i: usize, params: &Params<f64>) -> Result<Fault<f64>, ScenarioError> {
        let field = |name: &str| format!("fault[{i}].{name}");
        let motor = |m: i64| -> Result<usize, ScenarioError> {
            if (1..=4).contains(&m) {
                Ok((m - 1) as usize)
            } else {
                Err(invalid(&field("motor"), m, "must be 1, 2, 3 or 4"))
            }
        };
        Ok(match self {
            RawFault::LossOfEffectiveness {
                motor: m,
                t,
                fraction,
            } => {
                let f = finite(&field("fraction"), fraction)?;
                if !(0.0..=1.0).contains(&f) {
                    return Err(invalid(&field("fraction"), f, "must be within [0, 1]"));
                }
                Fault::LossOfEffectiveness {
                    motor: motor(m)?,
                    fraction: f,
                    t0: non_negative(&field("t"), t)?,
                }
            }
            RawFault::Stuck { motor: m, t, speed } => {
                let v = non_negative(&field("speed"), speed)?;
                if v > params.omega_max {
                    return Err(invalid(
                        &field("speed"),
                        v,
                        &format!("must be <= vehicle.omega_max ({})", params.omega_max),
                    ));
                }
                Fault::Stuck {
                    motor: motor(m)?,
                    speed: v,
                    t0: non_negative(&field("t"), t)?,
                }
            }
            RawFault::ThrustBias { t, bias } => Fault::ThrustBias {
                bias: finite(&field("bias"), bias)?,
                t0: non_negative(&field("t"), t)?,
            },
        })
    }
}

impl RawMismatch {
    fn validate(self, nominal: &Params<f64>) -> Result<Params<f64>, ScenarioError> {
        let mass = positive("model_mismatch.mass", self.mass.unwrap_or(1.0))?;
        let inertia = positive("model_mismatch.inertia", self.inertia.unwrap_or(1.0))?;
        let drag = positive("model_mismatch.drag", self.drag.unwrap_or(1.0))?;
        let mut p = *nominal;
        p.mass *= mass;
        p.ix *= inertia;
        p.iy *= inertia;
        p.iz *= inertia;
        for k in [
            &mut p.k_phi,
            &mut p.k_theta,
            &mut p.k_psi,
            &mut p.k_x,
            &mut p.k_y,
            &mut p.k_z,
        ] {
            *k *= drag;
        }
        p.validate().map_err(|e| {
            invalid(
                &format!("model_mismatch (plant {})", e.path()),
                e.value,
                &e.problem.to_string(),
            )
        })?;
        Ok(p)
    }
}

impl RawSensors {
    fn validate(self) -> Result<SensorSpec, ScenarioError> {
        let std =
            |name: &str, v: Option<f64>| non_negative(&format!("sensors.{name}"), v.unwrap_or(0.0));
        let delay = self.delay_steps.unwrap_or(0);
        if !(0..=MAX_DELAY_STEPS as i64).contains(&delay) {
            return Err(invalid(
                "sensors.delay_steps",
                delay,
                &format!("must be within 0..={MAX_DELAY_STEPS}"),
            ));
        }
        Ok(SensorSpec {
            position_std: std("position_std", self.position_std)?,
            attitude_std: std("attitude_std", self.attitude_std)?,
            velocity_std: std("velocity_std", self.velocity_std)?,
            rates_std: std("rates_std", self.rates_std)?,
            delay_steps: delay as usize,
        })
    }
}
