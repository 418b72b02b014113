//! PX4's multicopter cascade as one [`Controller`]: the position and
//! velocity controller of `mc_pos_control` ([`position`]), its attitude
//! setpoint ([`thrust_attitude`]), the quaternion attitude controller of
//! `mc_att_control` ([`attitude`]) and the body-rate PID of
//! `mc_rate_control` ([`rate`]), with PX4's parameters ([`gains`]).
//! Written from PX4's documentation and sources (PX4-Autopilot, each file
//! cited on its module), not copied.
//!
//! ```text
//! position_step:  p, v → v_sp (P) → a_sp (PID, feedforward) → thrust vector t (tilt, thrust limits)
//!                 → AttitudeSetpoint { thrust = ‖t‖·T_max, [φd, θd] of the attitude along t heading ψd, ψd, ψ̇_d }
//! attitude_step:  q(φ, θ, ψ), q_d(φd, θd, ψd) → ω_sp (attitude P, yaw weight, ψ̇_d feedforward, rate limits)
//!                 → normalized torque u (rate PID) → u2, u3, u4
//! ```
//!
//! # From PX4's normalized outputs to ours ([`Normalization`])
//!
//! PX4's controllers output a thrust in [0, 1] and torques in [−1, 1] to
//! its control allocator, which spreads them on the rotors by the frame's
//! effectiveness. Here, from the vehicle's parameters and rotor frame:
//!
//! - thrust: 1 = T_max = Σᵢ b·Ω_max², the rotors' full collective thrust;
//!   PX4's hover thrust `MPC_THR_HOVER` is h = m·g/T_max, the value PX4's
//!   hover-thrust estimator (`MPC_USE_HTE`, on by default) converges to.
//!   So u1 = ‖t‖·T_max and, below the limits, u1 = m·‖a_sp + g·ẑ‖ exactly.
//! - torque: 1 = τ_max,i, half the span of torque the rotors give about
//!   axis i (Σⱼ|B_ij|·(Ω_max² − Ω_min²)/2, B the frame's effectiveness):
//!   every rotor moves by the same share of its range for a unit of any
//!   axis, as PX4's normalized allocation does. Then τ_i = u_i·τ_max,i =
//!   I_i·(α_max,i·u_i), α_max,i = τ_max,i/I_i the axis' angular
//!   acceleration authority: PX4's rate gains are angular-acceleration
//!   gains in units of α_max (`MC_ROLLRATE_P` = 0.15 on the x500, α_max =
//!   137 rad/s², is 21 (rad/s²)/(rad/s)). Our inputs are u2 = τx/l, u3 =
//!   τy/l (the paper's roll and pitch inputs, N) and u4 = τz (N·m), held
//!   at the shared `torque_max` of [`CascadeOptions::limits`].
//!
//! PX4's own tilt and thrust limits (`MPC_TILTMAX_AIR`, `MPC_THR_MIN/MAX`)
//! apply, not the shared ones of [`CascadeOptions::limits`]: they are part
//! of what PX4 is. Measurement: the caller's quaternion where it gave one,
//! else q = q_z(ψ)·q_y(θ)·q_x(φ) of the Euler angles (ZYX, the plant's
//! convention), and the gyro's body rates ω ([`Measurement::body_rates`]).

pub mod attitude;
pub mod derivative;
pub mod gains;
pub mod position;
pub mod rate;
pub mod thrust_attitude;

use nalgebra::{Vector3, Vector4};

use crate::config::{ConfigError, Problem, Section};
use crate::control::cascade::CascadeOptions;
use crate::control::controller::{
    ActuatorSaturation, AttitudeSetpoint, ControlOutput, Controller, Estimates, LimitFlags,
};
use crate::control::inputs::usable;
use crate::control::measurement::{self, Measurement};
use crate::control::rotation;
use crate::frame::Frame;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;
use crate::state::Reference;

use attitude::{rate_setpoint, AttitudeGains};
pub use gains::Px4Gains;
use position::{PositionControl, PositionGains};
use rate::{RateControl, RateGains, Saturation};
use thrust_attitude::thrust_to_roll_pitch;

/// How PX4's normalized thrust and torques map to the vehicle's (see the
/// module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Normalization<T: Real> {
    /// T_max (N): normalized thrust 1.
    pub thrust_max: T,
    /// τ_max (N·m) per axis: normalized torque 1.
    pub torque: Vector3<T>,
    /// h = m·g/T_max, the normalized hover thrust.
    pub hover: T,
}

impl<T: Real> Normalization<T> {
    /// The normalization of the vehicle `params` with its rotors on
    /// `frame`; refused (`params.omega_max`) when its rotors cannot lift
    /// it (h ≥ 1).
    pub fn new(params: &Params<T>, frame: Frame) -> Result<Self, ConfigError<T>> {
        let b = frame.effectiveness(params.arm_length, params.thrust_factor, params.drag_factor);
        let w_max = params.omega_max * params.omega_max;
        let w_min = params.omega_min * params.omega_min;
        let half_span = (w_max - w_min) * lit(0.5);
        let row = |r: usize| b.row(r).iter().fold(T::zero(), |acc, x| acc + x.abs()) * half_span;
        let thrust_max = b.row(0).sum() * w_max;
        let weight = params.weight();
        if thrust_max <= weight {
            return Err(ConfigError {
                section: Section::Params,
                field: "omega_max",
                index: None,
                value: params.omega_max,
                problem: Problem::NotAbove("hover_speed"),
            });
        }
        Ok(Self {
            thrust_max,
            torque: Vector3::new(row(1), row(2), row(3)),
            hover: weight / thrust_max,
        })
    }
}

/// PX4's multicopter cascade for one vehicle.
///
/// ```
/// use nalgebra::Vector3;
/// use quadsmc_core::{CascadeOptions, Controller, Hover, Measurement, Px4, Px4Gains, State, Trajectory};
/// use quadsmc_core::model::vehicle::Vehicle;
///
/// let x500 = Vehicle::<f64>::x500();
/// let options = CascadeOptions { frame: x500.frame, ..CascadeOptions::for_params(&x500.params) };
/// let mut px4 = Px4::new(&x500.params, Px4Gains::default(), options).unwrap();
/// let hold = Hover { pos: Vector3::new(0.0, 0.0, 0.0), yaw: 0.0 }.reference(0.0);
/// let out = px4.step(&Measurement::from_state(&State::zero()), &hold, 0.002);
/// assert!((out.inputs.x - x500.params.weight()).abs() < 1e-9); // hover: u1 = m·g
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Px4<T: Real> {
    gains: Px4Gains<T>,
    position_gains: PositionGains<T>,
    attitude_gains: AttitudeGains<T>,
    rate_gains: RateGains<T>,
    position: PositionControl<T>,
    rate: RateControl<T>,
    normalization: Normalization<T>,
    arm_length: T,
    /// u2, u3 (N) and u4 (N·m) per unit of normalized torque:
    /// (τ_max,x/l, τ_max,y/l, τ_max,z).
    input_per_torque: Vector3<T>,
    weight: T,
    /// The shared limits of u2, u3 (N) and u4 (N·m).
    torque_max: Vector3<T>,
    /// What the actuators last reported they could not deliver.
    actuator: ActuatorSaturation,
    /// The last normalized torque, whose signs tell which way a reported
    /// saturation went; and which axes the torque limit held.
    last_torque: Vector3<T>,
    held: [bool; 3],
}

impl<T: Real> Px4<T> {
    /// PX4's cascade with `gains` for the vehicle `params` on the rotor
    /// frame `options.frame`, its torques held at `options.limits.torque_max`
    /// (the other options are the sliding-mode controllers'). Checks the
    /// parameters, the options and the gains ([`Px4Gains::validate`]).
    pub fn new(
        params: &Params<T>,
        gains: Px4Gains<T>,
        options: CascadeOptions<T>,
    ) -> Result<Self, ConfigError<T>> {
        params.validate()?;
        options.validate()?;
        gains.validate()?;
        let normalization = Normalization::new(params, options.frame)?;
        Ok(Self::assemble(
            gains,
            normalization,
            params.g,
            params.arm_length,
            params.weight(),
            options.limits.torque_max,
        ))
    }

    /// The cascade of checked `gains` on a vehicle (its normalization, g,
    /// arm length, weight and torque limits), in its started state.
    fn assemble(
        gains: Px4Gains<T>,
        normalization: Normalization<T>,
        g: T,
        arm_length: T,
        weight: T,
        torque_max: Vector3<T>,
    ) -> Self {
        Self {
            gains,
            position_gains: PositionGains::new(&gains, normalization.hover, g),
            attitude_gains: AttitudeGains::new(&gains),
            rate_gains: RateGains::new(&gains),
            position: PositionControl::new(gains.mpc_veld_lp),
            rate: RateControl::new(gains.imu_dgyro_cutoff),
            normalization,
            arm_length,
            input_per_torque: Vector3::new(
                normalization.torque.x / arm_length,
                normalization.torque.y / arm_length,
                normalization.torque.z,
            ),
            weight,
            torque_max,
            actuator: ActuatorSaturation::default(),
            last_torque: Vector3::zeros(),
            held: [false; 3],
        }
    }

    /// The gains.
    pub fn gains(&self) -> &Px4Gains<T> {
        &self.gains
    }

    /// This cascade with `gains` in place of its own, checked
    /// ([`Px4Gains::validate`]): the same vehicle, normalization and torque
    /// limits, its integrators and filters started again.
    pub fn with_gains(&self, gains: Px4Gains<T>) -> Result<Self, ConfigError<T>> {
        gains.validate()?;
        Ok(Self::assemble(
            gains,
            self.normalization,
            self.position_gains.g,
            self.arm_length,
            self.weight,
            self.torque_max,
        ))
    }

    /// The normalization of the vehicle.
    pub fn normalization(&self) -> &Normalization<T> {
        &self.normalization
    }

    /// The velocity integrator (m/s²) and the rate integrator
    /// (normalized torque).
    pub fn integrators(&self) -> (Vector3<T>, Vector3<T>) {
        (self.position.integrator(), self.rate.integrator())
    }

    /// The position loop on usable input.
    fn position(&mut self, m: &Measurement<T>, r: &Reference<T>, dt: T) -> AttitudeSetpoint<T> {
        let sp = self
            .position
            .update(&self.position_gains, &m.pos, &m.vel, r, dt);
        let tilt = thrust_to_roll_pitch(&sp.thrust, r.yaw);
        AttitudeSetpoint {
            thrust: sp.thrust.norm() * self.normalization.thrust_max,
            attitude: Vector3::new(tilt.x, tilt.y, r.yaw),
            yaw_rate: r.yaw_rate,
            yaw_acc: r.yaw_acc,
            s_pos: sp.pos_error,
            limits: LimitFlags {
                tilt: sp.tilt_limited,
                thrust: sp.thrust_limited,
                ..LimitFlags::default()
            },
        }
    }

    /// The attitude and rate loops on usable input.
    fn attitude(
        &mut self,
        m: &Measurement<T>,
        sp: &AttitudeSetpoint<T>,
        dt: T,
    ) -> ControlOutput<T> {
        let q = m
            .quaternion
            .unwrap_or_else(|| rotation::quaternion_from_euler(&m.att));
        let q_d = rotation::quaternion_from_euler(&sp.attitude);
        let omega = m.body_rates;
        let rates = rate_setpoint(&self.attitude_gains, &q, &q_d, sp.yaw_rate);
        let saturation = self.saturation();
        let u = self
            .rate
            .update(&self.rate_gains, &omega, &rates.rate, dt, &saturation);
        let raw = u.component_mul(&self.input_per_torque);
        let tm = &self.torque_max;
        let held = Vector3::new(
            select::clamp(raw.x, -tm.x, tm.x),
            select::clamp(raw.y, -tm.y, tm.y),
            select::clamp(raw.z, -tm.z, tm.z),
        );
        self.held = [held.x != raw.x, held.y != raw.y, held.z != raw.z];
        self.last_torque = u;
        let mut limits = sp.limits;
        limits.torque = self.held;
        ControlOutput {
            inputs: Vector4::new(sp.thrust, held.x, held.y, held.z),
            attitude_ref: sp.attitude,
            attitude_rate_ref: measurement::euler_rates(&m.att, &rates.rate),
            s_pos: sp.s_pos,
            s_att: rates.error,
            limits,
        }
    }

    /// Which way each axis is saturated: the actuators' report, or the
    /// torque limit, in the direction of the last torque.
    fn saturation(&self) -> Saturation {
        let [ax, ay, az] = self.actuator.torque;
        let [hx, hy, hz] = self.held;
        let cut = [ax || hx, ay || hy, az || hz];
        let u = &self.last_torque;
        let [cx, cy, cz] = cut;
        Saturation {
            positive: [
                cx && u.x > T::zero(),
                cy && u.y > T::zero(),
                cz && u.z > T::zero(),
            ],
            negative: [
                cx && u.x < T::zero(),
                cy && u.y < T::zero(),
                cz && u.z < T::zero(),
            ],
        }
    }

    /// After a step whose output was not finite: start again, safe output.
    #[cold]
    #[inline(never)]
    fn start_again(&mut self) -> ControlOutput<T> {
        self.reset();
        ControlOutput::safe(self.weight)
    }
}

impl<T: Real> Controller<T> for Px4<T> {
    fn position_step(
        &mut self,
        m: &Measurement<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> AttitudeSetpoint<T> {
        let r = reference;
        let ok = usable(
            &[&m.pos, &m.vel, &r.pos, &r.vel, &r.acc],
            &[r.yaw, r.yaw_rate, r.yaw_acc],
            dt,
        );
        if !ok {
            return AttitudeSetpoint::safe_holding(self.weight, m.att.z);
        }
        let sp = self.position(m, r, dt);
        if sp.is_finite() {
            sp
        } else {
            self.start_again();
            AttitudeSetpoint::safe_holding(self.weight, m.att.z)
        }
    }

    fn attitude_step(
        &mut self,
        m: &Measurement<T>,
        sp: &AttitudeSetpoint<T>,
        dt: T,
    ) -> ControlOutput<T> {
        // As the cascade: what the loop reads in range (the quaternion and
        // the body rates too), a thrust > 0 (a setpoint never set is
        // refused), s_pos finite.
        let ok = usable(
            &[&m.att, &m.euler_rates, &sp.attitude],
            &[sp.thrust, sp.yaw_rate, sp.yaw_acc],
            dt,
        ) && m.rotation_usable()
            && sp.thrust > T::zero()
            && sp.s_pos.sum().is_finite();
        if !ok {
            return ControlOutput::safe(self.weight);
        }
        let out = self.attitude(m, sp, dt);
        if out.is_finite() {
            out
        } else {
            self.start_again()
        }
    }

    fn step(&mut self, m: &Measurement<T>, reference: &Reference<T>, dt: T) -> ControlOutput<T> {
        let r = reference;
        let ok = usable(
            &[
                &m.pos,
                &m.vel,
                &m.att,
                &m.euler_rates,
                &r.pos,
                &r.vel,
                &r.acc,
            ],
            &[r.yaw, r.yaw_rate, r.yaw_acc],
            dt,
        ) && m.rotation_usable();
        if !ok {
            return ControlOutput::safe(self.weight);
        }
        let sp = self.position(m, r, dt);
        let out = self.attitude(m, &sp, dt);
        if out.is_finite() {
            out
        } else {
            self.start_again()
        }
    }

    fn set_actuator_saturation(&mut self, saturation: ActuatorSaturation) {
        self.actuator = saturation;
    }

    fn reset(&mut self) {
        self.position.reset();
        self.rate.reset();
        self.actuator = ActuatorSaturation::default();
        self.last_torque = Vector3::zeros();
        self.held = [false; 3];
    }

    /// PX4's cascade adapts nothing (its integrators are read with
    /// [`Px4::integrators`]).
    fn estimates(&self) -> Estimates<T> {
        Estimates::none()
    }

    fn estimate_names(&self) -> &'static [&'static str] {
        &[]
    }
}
