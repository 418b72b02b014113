//! Vehicles: the physical parameters, the rotor frame and the motor lag of
//! a quadrotor, for the rigid-body plant. Presets for the paper's vehicle
//! and two real ones, each value with its source.

use crate::config::ConfigError;
use crate::frame::Frame;
use crate::model::rigid_body::{MotorLag, RigidBody};
use crate::params::Params;
use crate::real::{lit, Real};

/// A quadrotor: parameters, rotor frame and motors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vehicle<T: Real> {
    /// Mass, inertia, arm, rotor coefficients and limits, drag.
    pub params: Params<T>,
    /// Where the rotors sit.
    pub frame: Frame,
    /// First-order motor dynamics; `None` for motors that follow their
    /// command at once (the paper's assumption).
    pub motors: Option<MotorLag<T>>,
}

/// A named vehicle preset: its name and its constructor.
pub type Preset<T> = (&'static str, fn() -> Vehicle<T>);

impl<T: Real> Vehicle<T> {
    /// The paper's vehicle ([`Params::paper`]): plus frame, ideal motors.
    pub fn paper() -> Self {
        Self {
            params: Params::paper(),
            frame: Frame::Plus,
            motors: None,
        }
    }

    /// A Crazyflie 2.x (27–30 g, X frame), with the parameter set RotorPy
    /// 3.0.0 ships (`rotorpy/vehicles/crazyflie_params.py`), so that the
    /// two simulators fly the same vehicle:
    ///
    /// - mass 0.03 kg; inertia 1.43·10⁻⁵, 1.43·10⁻⁵, 2.89·10⁻⁵ kg·m²
    ///   (Förster's identification, "System Identification of the
    ///   Crazyflie 2.0 Nano Quadrocopter", ETH Zürich 2015, measured
    ///   1.66·10⁻⁵, 1.67·10⁻⁵, 2.93·10⁻⁵ kg·m² for 27 g);
    /// - rotors 4.3 cm from the centre; thrust 2.3·10⁻⁸ N·s² (14.5 g at
    ///   2 500 rad/s), yaw moment 7.8·10⁻¹⁰ N·m·s² (RotorPy after Förster
    ///   2015); speeds 0–2 500 rad/s;
    /// - one motor time constant, 72 ms, up and down (RotorPy after
    ///   Eschmann et al., "Data-Driven System Identification of Quadrotors
    ///   Subject to Motor Delays", 2024);
    /// - no linear drag and no rotor inertia (RotorPy models neither).
    ///
    /// Hover at 1 789 rad/s, thrust-to-weight 1.95.
    pub fn crazyflie() -> Self {
        let params = Params {
            mass: lit(0.03),
            arm_length: lit(0.043),
            ix: lit(1.43e-5),
            iy: lit(1.43e-5),
            iz: lit(2.89e-5),
            jr: T::zero(),
            k_phi: T::zero(),
            k_theta: T::zero(),
            k_psi: T::zero(),
            k_x: T::zero(),
            k_y: T::zero(),
            k_z: T::zero(),
            g: lit(9.81),
            thrust_factor: lit(2.3e-8),
            drag_factor: lit(7.8e-10),
            omega_min: T::zero(),
            omega_max: lit(2500.0),
        };
        Self {
            params,
            frame: Frame::X,
            motors: Some(MotorLag {
                tau_up: lit(0.072),
                tau_down: lit(0.072),
            }),
        }
    }

    /// PX4's x500 reference airframe (2 kg, X frame), from the Gazebo
    /// model PX4 simulates it with (PX4-gazebo-models,
    /// `models/x500_base/model.sdf` and `models/x500/model.sdf`):
    ///
    /// - mass 2.0 kg; inertia 0.0216667, 0.0216667, 0.04 kg·m²;
    /// - rotors at (±0.174, ±0.174) m, 0.246 m from the centre; rotor
    ///   inertia about its axis 2.65·10⁻⁵ kg·m²;
    /// - motor constant 8.54858·10⁻⁶ N·s², moment constant 0.016 m (yaw
    ///   moment 1.368·10⁻⁷ N·m·s²), speeds 0–1 000 rad/s;
    /// - time constants 12.5 ms up, 25 ms down;
    /// - no linear drag (the model's `velocity_decay` is empty).
    ///
    /// Hover at 757 rad/s, thrust-to-weight 1.74.
    pub fn x500() -> Self {
        let thrust: T = lit(8.54858e-6);
        let params = Params {
            mass: lit(2.0),
            arm_length: lit(0.174 * core::f64::consts::SQRT_2),
            ix: lit(0.021_666_666_666_666_67),
            iy: lit(0.021_666_666_666_666_67),
            iz: lit(0.04),
            jr: lit(2.649_858_234_714_004e-5),
            k_phi: T::zero(),
            k_theta: T::zero(),
            k_psi: T::zero(),
            k_x: T::zero(),
            k_y: T::zero(),
            k_z: T::zero(),
            g: lit(9.81),
            thrust_factor: thrust,
            drag_factor: thrust * lit(0.016),
            omega_min: T::zero(),
            omega_max: lit(1000.0),
        };
        Self {
            params,
            frame: Frame::X,
            motors: Some(MotorLag {
                tau_up: lit(0.0125),
                tau_down: lit(0.025),
            }),
        }
    }

    /// Every preset by name, in one table: a vehicle added later is its
    /// constructor above and its row here.
    pub const PRESETS: [Preset<T>; 3] = [
        ("paper", Self::paper),
        ("crazyflie", Self::crazyflie),
        ("x500", Self::x500),
    ];

    /// The preset called `name` (one of [`Vehicle::PRESETS`]).
    pub fn preset(name: &str) -> Option<Self> {
        Self::PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, make)| make())
    }

    /// The rigid-body plant of this vehicle (checks the parameters and the
    /// motor time constants).
    pub fn rigid_body(&self) -> Result<RigidBody<T>, ConfigError<T>> {
        RigidBody::new(&self.params, self.frame, self.motors)
    }
}
