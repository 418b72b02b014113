//! The scenario file as written: serde structs that refuse unknown
//! fields, every value optional until [`super::validate`] checks it.

use quadsmc_core::{PcBounds, PcGains, Px4Gains, Se3Gains, SwitchingGains};
use serde::Deserialize;

use super::overrides::Overrides;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) duration: f64,
    pub(super) control_rate: f64,
    pub(super) position_rate: Option<f64>,
    pub(super) attitude_rate: Option<f64>,
    pub(super) physics_rate: Option<f64>,
    pub(super) plant: Option<String>,
    pub(super) log_every: Option<i64>,
    pub(super) seed: Option<u64>,
    pub(super) vehicle: Option<RawVehicle>,
    pub(super) controller: Option<RawController>,
    pub(super) trajectory: Option<RawTrajectory>,
    #[serde(default)]
    pub(super) disturbance: Vec<RawDisturbance>,
    pub(super) initial: Option<RawInitial>,
    pub(super) actuator: Option<RawActuator>,
    pub(super) limits: Option<RawLimits>,
    pub(super) metrics: Option<RawMetrics>,
    pub(super) divergence: Option<RawDivergence>,
    pub(super) wind: Option<RawWind>,
    #[serde(default)]
    pub(super) fault: Vec<RawFault>,
    pub(super) model_mismatch: Option<RawMismatch>,
    pub(super) sensors: Option<RawSensors>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawWind {
    pub(super) mean: Option<[f64; 3]>,
    pub(super) turbulence: Option<String>,
    pub(super) sigma: Option<[f64; 3]>,
    pub(super) length: Option<[f64; 3]>,
    pub(super) airspeed: Option<f64>,
    pub(super) altitude: Option<f64>,
    pub(super) gust: Option<RawGust>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGust {
    pub(super) t: f64,
    pub(super) velocity: [f64; 3],
    pub(super) rise: Option<f64>,
    pub(super) duration: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(super) enum RawFault {
    LossOfEffectiveness { motor: i64, t: f64, fraction: f64 },
    Stuck { motor: i64, t: f64, speed: f64 },
    ThrustBias { t: f64, bias: f64 },
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMismatch {
    pub(super) mass: Option<f64>,
    pub(super) inertia: Option<f64>,
    pub(super) drag: Option<f64>,
    pub(super) motor_lag: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSensors {
    pub(super) position_std: Option<f64>,
    pub(super) attitude_std: Option<f64>,
    pub(super) velocity_std: Option<f64>,
    pub(super) rates_std: Option<f64>,
    pub(super) delay_steps: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVehicle {
    pub(super) preset: Option<String>,
    pub(super) frame: Option<String>,
    pub(super) tau_up: Option<f64>,
    pub(super) tau_down: Option<f64>,
    pub(super) mass: Option<f64>,
    pub(super) arm_length: Option<f64>,
    pub(super) ix: Option<f64>,
    pub(super) iy: Option<f64>,
    pub(super) iz: Option<f64>,
    pub(super) jr: Option<f64>,
    pub(super) k_phi: Option<f64>,
    pub(super) k_theta: Option<f64>,
    pub(super) k_psi: Option<f64>,
    pub(super) k_x: Option<f64>,
    pub(super) k_y: Option<f64>,
    pub(super) k_z: Option<f64>,
    pub(super) g: Option<f64>,
    pub(super) thrust_factor: Option<f64>,
    pub(super) drag_factor: Option<f64>,
    pub(super) omega_min: Option<f64>,
    pub(super) omega_max: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawController {
    pub(super) name: Option<String>,
    pub(super) mode: Option<String>,
    pub(super) gain_rule: Option<String>,
    /// The former rule's one time scale: refused, naming its successors.
    pub(super) sigma: Option<f64>,
    pub(super) sigma_att: Option<f64>,
    pub(super) sigma_pos: Option<f64>,
    pub(super) filter_omega: Option<f64>,
    pub(super) desaturate: Option<bool>,
    pub(super) pc: Option<Overrides<PcGains<f64>>>,
    pub(super) bounds: Option<Overrides<PcBounds<f64>>>,
    pub(super) adaptation: Option<RawAdaptation>,
    pub(super) bsmc: Option<Overrides<SwitchingGains<f64>>>,
    pub(super) se3: Option<Overrides<Se3Gains<f64>>>,
    pub(super) px4: Option<Overrides<Px4Gains<f64>>>,
    /// Gain files by controller name ([`super::gain_files`]).
    pub(super) gains: Option<std::collections::BTreeMap<String, String>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAdaptation {
    pub(super) leakage: Option<f64>,
    pub(super) dead_zone: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(super) enum RawTrajectory {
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
    Circle {
        center: Option<[f64; 2]>,
        radius: f64,
        omega: Option<f64>,
        period: Option<f64>,
        phase: Option<f64>,
        height: f64,
        heading: Option<String>,
        yaw: Option<f64>,
    },
    Lemniscate {
        center: Option<[f64; 2]>,
        amplitude: f64,
        omega: Option<f64>,
        period: Option<f64>,
        phase: Option<f64>,
        height: f64,
        yaw: Option<f64>,
    },
    MinSnap {
        waypoints: Vec<RawWaypoint>,
    },
    Csv {
        path: String,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawWaypoint {
    pub(super) t: f64,
    pub(super) position: [f64; 3],
    pub(super) yaw: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(super) enum RawDisturbance {
    PaperSinusoids { scale: Option<f64> },
    Constant { values: [f64; 6] },
    Step { t: f64, values: [f64; 6] },
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInitial {
    pub(super) position: Option<[f64; 3]>,
    pub(super) attitude: Option<[f64; 3]>,
    pub(super) velocity: Option<[f64; 3]>,
    pub(super) rates: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawActuator {
    pub(super) kind: String,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLimits {
    pub(super) tilt_max_deg: Option<f64>,
    pub(super) thrust_min: Option<f64>,
    pub(super) thrust_max: Option<f64>,
    pub(super) torque_max: Option<[f64; 3]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMetrics {
    pub(super) transient_s: Option<f64>,
    pub(super) steady_state_s: Option<f64>,
    pub(super) band_m: Option<f64>,
    pub(super) chattering_cutoff_hz: Option<f64>,
    pub(super) chattering_segment_s: Option<f64>,
    pub(super) lost_error_m: Option<f64>,
    pub(super) lost_after_s: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDivergence {
    pub(super) position_error_max: Option<f64>,
}
