//! Raw scenario into checked scenario: each value is checked where it is
//! read, and every error names the field path, the value and the rule.

use nalgebra::Vector3;
use quadsmc_core::{
    CascadeOptions, ConfigError, Dryden, Fault, Faults, Fields, Gust, Helix, Leakage, Limits,
    Lumped, Mode, PaperSinusoids, Params, Problem, Px4Gains, Se3Gains, Section, State, Trajectory,
};

use quadsmc_core::control::inputs::{MAX_DT, MAX_INPUT_MAGNITUDE};
use quadsmc_core::frame::Frame;
use quadsmc_core::model::rigid_body::MotorLag;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::tuning::scaling::Scaling;

use crate::controllers::{ControllerKind, GainRule, Tuning};
use quadsmc_core::registry::KindNames;

use super::gain_files::{self, OwnGains};
use super::schema::*;
use super::*;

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
            let names = Vehicle::<f64>::PRESETS.map(|(n, _)| n);
            return Err(invalid(
                "vehicle.preset",
                format!("\"{name}\""),
                &format!("must be {}", one_of(&names)),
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
    pub(super) fn tuning(&self, rule: Tuning) -> Tuning {
        Tuning {
            pc: self.pc.as_ref().map_or(rule.pc, |o| o.apply(rule.pc)),
            bounds: self
                .bounds
                .as_ref()
                .map_or(rule.bounds, |o| o.apply(rule.bounds)),
            switching: self
                .bsmc
                .as_ref()
                .map_or(rule.switching, |o| o.apply(rule.switching)),
            se3: self.se3.as_ref().map_or(rule.se3, |o| o.apply(rule.se3)),
            px4: self.px4.as_ref().map_or(rule.px4, |o| o.apply(rule.px4)),
        }
    }

    /// The options of the rule with the given command filter, adaptation
    /// options, desaturation and `mode` in place of its own.
    fn options(&self, rule: CascadeOptions<f64>, mode: Mode) -> CascadeOptions<f64> {
        let mut o = CascadeOptions { mode, ..rule };
        if let Some(d) = self.desaturate {
            o.desaturate = d;
        }
        if let Some(w) = self.filter_omega {
            o.filter_omega = w;
        }
        if let Some(a) = &self.adaptation {
            if let Some(sigma) = a.leakage {
                o.adaptation.leakage = Leakage::Sigma(sigma);
            }
            if let Some(v) = a.dead_zone {
                o.adaptation.dead_zone = v;
            }
        }
        o
    }
}

/// Whether the reference of `trajectory` stays usable over a run of
/// `duration` s: every component finite and within ±[`MAX_INPUT_MAGNITUDE`]
/// (by [`Trajectory::peak`]), or the controllers would fly their safe
/// output at every step.
pub(super) fn check_reference(
    trajectory: &TrajectorySpec,
    duration: f64,
) -> Result<(), ScenarioError> {
    let peak = trajectory.peak(duration);
    if peak <= MAX_INPUT_MAGNITUDE {
        Ok(())
    } else {
        Err(invalid(
            "trajectory",
            peak,
            &format!(
                "is the largest position, velocity, acceleration, jerk, snap or yaw (rate) \
                 component the reference reaches over the {duration} s run: it must be finite and \
                 within ±{MAX_INPUT_MAGNITUDE:e}, the range a controller takes"
            ),
        ))
    }
}

/// Whether a run of `duration` s at `control_rate` Hz fits [`MAX_STEPS`].
pub(super) fn check_steps(duration: f64, control_rate: f64) -> Result<(), ScenarioError> {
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

/// The default error bound of a lost flight, in arm lengths: ten times
/// the vehicle's diameter (0.86 m for the Crazyflie, 4.9 m for the x500,
/// 4 m for the paper's vehicle).
pub(super) const LOST_ARMS: f64 = 20.0;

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
        (Section::Gains, field) if Se3Gains::<f64>::default().shape(field).is_some() => {
            invalid(&format!("controller.se3.{path}"), e.value, &reason)
        }
        (Section::Gains, field) if Px4Gains::<f64>::default().shape(field).is_some() => {
            invalid(&format!("controller.px4.{path}"), e.value, &reason)
        }
        // The command filter is every controller's (`[controller]`).
        (Section::Gains, "filter_omega") => {
            invalid(&format!("controller.{path}"), e.value, &reason)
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

/// The loops' rates of a scenario, checked: the control rate, the plant's
/// RK4 steps per control period, the position and attitude loops' periods
/// in control ticks and the trace's thinning.
pub(super) struct Rates {
    /// Control steps per second (Hz).
    pub(super) control_rate: f64,
    /// RK4 plant steps per control period.
    pub(super) substeps: usize,
    /// The position loop runs every `position_every` ticks.
    pub(super) position_every: usize,
    /// The attitude loop runs every `attitude_every` ticks.
    pub(super) attitude_every: usize,
    /// Keep every n-th control step in the trace.
    pub(super) log_every: usize,
}

/// The controller a scenario flies by default and what every controller is
/// built from: the gains by the rule, with the file's in place, and the
/// shared options (the limits still the rule's).
struct Chosen {
    kind: ControllerKind,
    gain_rule: GainRule,
    tuning: Tuning,
    own_gains: Vec<OwnGains>,
    options: CascadeOptions<f64>,
}

impl RawController {
    /// The `[controller]` table checked for `vehicle` (the preset `preset`)
    /// flown at `rates`, its gain files read from `base`.
    fn validate(
        &self,
        vehicle: &Vehicle<f64>,
        preset: &str,
        rates: &Rates,
        base: Option<&Path>,
    ) -> Result<Chosen, ScenarioError> {
        let kind = match self.name.as_deref() {
            None => ControllerKind::Pc,
            Some(name) => name.parse().map_err(|_| {
                invalid(
                    "controller.name",
                    format!("\"{name}\""),
                    &format!("must be one of {KindNames}"),
                )
            })?,
        };
        let mode = match self.mode.as_deref() {
            None => Mode::Robust,
            Some(name) => Mode::from_name(name).ok_or_else(|| {
                invalid(
                    "controller.mode",
                    format!("\"{name}\""),
                    &format!("must be {}", one_of(&Mode::ALL.map(Mode::name))),
                )
            })?,
        };
        let gain_rule = match self.gain_rule.as_deref() {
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
        let paper_options = CascadeOptions::for_params(&vehicle.params);
        if let Some(sigma) = self.sigma {
            return Err(invalid(
                "controller.sigma",
                sigma,
                "the rule has one time scale per loop since issue 31: give controller.sigma_att and controller.sigma_pos",
            ));
        }
        let (rule, rule_options) = match gain_rule {
            GainRule::Paper => {
                for (field, value) in [
                    ("controller.sigma_att", self.sigma_att),
                    ("controller.sigma_pos", self.sigma_pos),
                ] {
                    if let Some(v) = value {
                        return Err(invalid(field, v, "needs gain_rule = \"scaled\""));
                    }
                }
                (Tuning::paper(), paper_options)
            }
            GainRule::Scaled => {
                let mut scaling = Scaling::new(
                    vehicle,
                    rates.control_rate / rates.position_every as f64,
                    rates.control_rate / rates.attitude_every as f64,
                )
                .map_err(|e| config_error(e, None))?;
                let b = &mut scaling.bandwidths;
                for (field, value, sigma) in [
                    ("controller.sigma_att", self.sigma_att, &mut b.attitude),
                    ("controller.sigma_pos", self.sigma_pos, &mut b.position),
                ] {
                    if let Some(v) = value {
                        if !(v > 0.0 && v <= 1.0) {
                            return Err(invalid(field, v, "must be in (0, 1]"));
                        }
                        *sigma = v;
                    }
                }
                (Tuning::scaled(&scaling), scaling.options(&paper_options))
            }
        };
        let mut own_gains = Vec::new();
        for (key, path) in self.gains.iter().flatten() {
            own_gains.push(gain_files::read(
                key,
                path,
                base,
                preset,
                rule,
                rule_options.filter_omega,
                self,
            )?);
        }
        Ok(Chosen {
            kind,
            gain_rule,
            tuning: self.tuning(rule),
            own_gains,
            options: self.options(rule_options, mode),
        })
    }
}

/// The `[[disturbance]]` terms, each checked and named by its index.
fn disturbances(raw: Vec<RawDisturbance>) -> Result<DisturbanceSum, ScenarioError> {
    let mut terms = Vec::with_capacity(raw.len());
    for (i, d) in raw.into_iter().enumerate() {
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
    Ok(DisturbanceSum(terms))
}

impl RawInitial {
    /// The initial state (at rest at the origin, level, where left out).
    fn validate(self) -> Result<State<f64>, ScenarioError> {
        let zero = [0.0; 3];
        Ok(State {
            pos: vector("initial.position", self.position.unwrap_or(zero))?,
            att: vector("initial.attitude", self.attitude.unwrap_or(zero))?,
            vel: vector("initial.velocity", self.velocity.unwrap_or(zero))?,
            rate: vector("initial.rates", self.rates.unwrap_or(zero))?,
        })
    }
}

/// The `[actuator]`: on the paper's plant `"ideal"` (when left out) or
/// `"mixer"`; on the rigid body `"allocation"` (when left out) or
/// `"mixer"`.
fn actuator_kind(
    raw: Option<&RawActuator>,
    plant: PlantModel,
) -> Result<ActuatorKind, ScenarioError> {
    let kind = raw.map(|a| a.kind.as_str());
    match (plant, kind) {
        (PlantModel::Paper, None | Some("ideal")) => Ok(ActuatorKind::Ideal),
        (PlantModel::RigidBody, None | Some("allocation")) => Ok(ActuatorKind::Allocation),
        (_, Some("mixer")) => Ok(ActuatorKind::Mixer),
        (PlantModel::Paper, Some(other)) => Err(invalid(
            "actuator.kind",
            format!("\"{other}\""),
            "must be \"ideal\" or \"mixer\" on the paper's plant",
        )),
        (PlantModel::RigidBody, Some(other)) => Err(invalid(
            "actuator.kind",
            format!("\"{other}\""),
            "must be \"allocation\" or \"mixer\" with plant = \"rigid-body\"",
        )),
    }
}

impl RawLimits {
    /// The `[limits]` given, in place of the rule's (checked when the
    /// controllers are built from them).
    fn apply(&self, limits: &mut Limits<f64>) {
        if let Some(deg) = self.tilt_max_deg {
            limits.tilt_max = deg.to_radians();
        }
        if let Some(v) = self.thrust_min {
            limits.thrust_min = v;
        }
        if let Some(v) = self.thrust_max {
            limits.thrust_max = v;
        }
        if let Some(v) = self.torque_max {
            limits.torque_max = Vector3::from(v);
        }
    }
}

impl RawMetrics {
    /// The metrics' windows and thresholds; the lost-flight bound defaults
    /// to [`LOST_ARMS`] arm lengths of `params`.
    fn validate(
        self,
        control_rate: f64,
        params: &Params<f64>,
    ) -> Result<MetricSettings, ScenarioError> {
        Ok(MetricSettings {
            transient_s: finite("metrics.transient_s", self.transient_s.unwrap_or(5.0))?,
            steady_state_s: finite(
                "metrics.steady_state_s",
                self.steady_state_s.unwrap_or(10.0),
            )?,
            band_m: positive("metrics.band_m", self.band_m.unwrap_or(0.1))?,
            chattering_cutoff_hz: positive(
                "metrics.chattering_cutoff_hz",
                self.chattering_cutoff_hz.unwrap_or(50.0),
            )?,
            chattering_segment_s: segment_length(
                self.chattering_segment_s.unwrap_or(1.0),
                control_rate,
            )?,
            lost_error_m: positive(
                "metrics.lost_error_m",
                self.lost_error_m.unwrap_or(LOST_ARMS * params.arm_length),
            )?,
            lost_after_s: positive("metrics.lost_after_s", self.lost_after_s.unwrap_or(1.0))?,
        })
    }
}

/// The plant (`plant = "paper" | "rigid-body"`); the rigid body integrates
/// the lag of its motors, the vehicle's (`vehicle.tau_up`, `tau_down`) and
/// the plant's own when `[model_mismatch] motor_lag` scales them, whose
/// time constants must span a physics step.
fn plant_model(
    plant: Option<&str>,
    vehicle: &Vehicle<f64>,
    plant_motors: Option<(&MotorLag<f64>, f64)>,
    rates: &Rates,
) -> Result<PlantModel, ScenarioError> {
    match plant {
        None | Some("paper") => match plant_motors {
            Some((_, factor)) => Err(invalid(
                "model_mismatch.motor_lag",
                factor,
                "must be left out with the paper's plant, which has no motors",
            )),
            None => Ok(PlantModel::Paper),
        },
        Some("rigid-body") => {
            // RK4 of Ω̇ = (Ω_cmd − Ω)/τ is stable for h/τ < 2.78; one step
            // per time constant keeps it accurate too.
            let h = 1.0 / (rates.control_rate * rates.substeps as f64);
            if let Some(lag) = &vehicle.motors {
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
            if let Some((lag, factor)) = plant_motors {
                let tau = lag.tau_up.min(lag.tau_down);
                if tau < h {
                    return Err(invalid(
                        "model_mismatch.motor_lag",
                        factor,
                        &format!(
                            "must keep the motors' time constants ({tau} s) at least the physics step 1/physics_rate"
                        ),
                    ));
                }
            }
            Ok(PlantModel::RigidBody)
        }
        Some(other) => Err(invalid(
            "plant",
            format!("\"{other}\""),
            "must be \"paper\" or \"rigid-body\"",
        )),
    }
}

impl RawScenario {
    /// The loops' rates: control within [100, 100000] Hz, the physics, position
    /// and attitude rates whole ratios of it, a position step on an
    /// attitude step.
    fn rates(&self) -> Result<Rates, ScenarioError> {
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
        Ok(Rates {
            control_rate,
            substeps,
            position_every,
            attitude_every,
            log_every: usize::try_from(log_every).unwrap_or(usize::MAX),
        })
    }

    /// The checked scenario; a relative path in it (a CSV trajectory's)
    /// is read from `base` (the scenario file's directory), or from the
    /// current directory without one.
    pub(super) fn validate(self, base: Option<&Path>) -> Result<Scenario, ScenarioError> {
        let duration = positive("duration", self.duration)?;
        let rates = self.rates()?;
        let control_rate = rates.control_rate;
        check_steps(duration, control_rate)?;
        let raw_vehicle = self.vehicle.unwrap_or_default();
        let preset = raw_vehicle
            .preset
            .clone()
            .unwrap_or_else(|| "paper".to_string());
        let vehicle = raw_vehicle.validate()?;
        let params = vehicle.params;
        let Chosen {
            kind,
            gain_rule,
            tuning,
            own_gains,
            mut options,
        } = self
            .controller
            .unwrap_or_default()
            .validate(&vehicle, &preset, &rates, base)?;
        let trajectory = match self.trajectory {
            None => TrajectorySpec::Helix(Helix::paper()),
            Some(raw) => raw.validate(base)?,
        };
        let disturbance = disturbances(self.disturbance)?;
        let initial = self.initial.unwrap_or_default().validate()?;
        let raw_limits = self.limits.unwrap_or_default();
        raw_limits.apply(&mut options.limits);
        let metrics = self
            .metrics
            .unwrap_or_default()
            .validate(control_rate, &params)?;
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
        let (plant_params, plant_motors) = match &self.model_mismatch {
            None => (None, None),
            Some(m) => {
                let plant = m.validate(&params, vehicle.motors)?;
                (Some(plant.params), plant.motors)
            }
        };
        let sensors = match self.sensors {
            None => None,
            Some(s) => Some(s.validate()?),
        };
        let motor_lag = self.model_mismatch.as_ref().and_then(|m| m.motor_lag);
        let plant = plant_model(
            self.plant.as_deref(),
            &vehicle,
            plant_motors.as_ref().zip(motor_lag),
            &rates,
        )?;
        let actuator = actuator_kind(self.actuator.as_ref(), plant)?;
        // The controllers' Ω from the rotors the plant flies: the vehicle's
        // on the rigid body; the paper's plant is the plus frame's.
        options.frame = match plant {
            PlantModel::Paper => Frame::Plus,
            PlantModel::RigidBody => vehicle.frame,
        };
        check_reference(&trajectory, duration)?;
        let scenario = Scenario {
            name: self.name.unwrap_or_else(|| "unnamed".to_string()),
            description: self.description.unwrap_or_default(),
            duration,
            control_rate,
            position_every: rates.position_every,
            attitude_every: rates.attitude_every,
            substeps: rates.substeps as u32,
            log_every: rates.log_every,
            seed: self.seed.unwrap_or(0),
            vehicle,
            plant_params,
            plant_motors,
            controller: kind,
            gain_rule,
            tuning,
            own_gains,
            options,
            trajectory,
            disturbance,
            initial,
            actuator,
            metrics,
            position_error_max,
            wind,
            faults,
            sensors,
            plant,
        };
        // Every controller built once, each from its own gains, to check
        // the numbers.
        for kind in ControllerKind::ALL {
            scenario.controller_for(kind).map_err(|e| {
                let mut err = config_error(e, raw_limits.tilt_max_deg);
                let own = scenario.own_gains.iter().find(|g| g.controller == kind);
                if let (Some(own), ScenarioError::Invalid { field, .. }) = (own, &mut err) {
                    field.push_str(&format!(" (controller.gains.{kind} \"{}\")", own.path));
                }
                err
            })?;
        }
        Ok(scenario)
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
            (Some(w20), None, None) => Some(Dryden::low_altitude(w20, altitude, airspeed)),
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

/// A check of the mismatched plant that failed, named by the key that made
/// it and the plant's field: `KEY (plant FIELD) = VALUE: PROBLEM`.
fn plant_error(key: &str, e: &ConfigError<f64>) -> ScenarioError {
    invalid(
        &format!("{key} (plant {})", e.path()),
        e.value,
        &e.problem.to_string(),
    )
}

/// What the plant flies of `[model_mismatch]`.
struct PlantMismatch {
    params: Params<f64>,
    /// Set when `motor_lag` is given.
    motors: Option<MotorLag<f64>>,
}

impl RawMismatch {
    /// The plant's parameters, and its motors when `motor_lag` is given
    /// (the factor on the vehicle's time constants `motors`).
    fn validate(
        &self,
        nominal: &Params<f64>,
        motors: Option<MotorLag<f64>>,
    ) -> Result<PlantMismatch, ScenarioError> {
        let plant_motors = match self.motor_lag {
            None => None,
            Some(f) => {
                let f = positive("model_mismatch.motor_lag", f)?;
                let Some(lag) = motors else {
                    return Err(invalid(
                        "model_mismatch.motor_lag",
                        f,
                        "needs motors with a lag (a preset's, or vehicle.tau_up/tau_down)",
                    ));
                };
                let lag = MotorLag {
                    tau_up: lag.tau_up * f,
                    tau_down: lag.tau_down * f,
                };
                lag.validate()
                    .map_err(|e| plant_error("model_mismatch.motor_lag", &e))?;
                Some(lag)
            }
        };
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
        p.validate()
            .map_err(|e| plant_error("model_mismatch", &e))?;
        Ok(PlantMismatch {
            params: p,
            motors: plant_motors,
        })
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
