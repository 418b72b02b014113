//! The cascade every controller of the crate shares, written once and
//! generic over the per-axis laws of each controller ([`Laws`]):
//!
//! ```text
//! position loop:  errors eₓ, e_y, e_z → per-axis demand v (PositionLaw)
//!                 → force f = m·(vₓ, v_y, v_z + g) → u1, φd, θd (attitude command,
//!                   tilt and thrust limits) → per-axis adaptation (paused when limited)
//! attitude loop:  command filter (φd, φ̇d, φ̈d) → errors e_φ, e_θ, e_ψ (ψ wrapped)
//!                 → per-axis input u2, u3, u4 (AttitudeLaw), held at ±torque_max
//!                 → per-axis adaptation (paused when held) → Ω of the command
//! ```
//!
//! A controller is its laws: [`PositionLaw`] for x, y, z, [`AttitudeLaw`]
//! for φ, θ, ψ, tied by [`Laws`]. The cascade checks the input once,
//! prepares the adaptation options once per step, and implements
//! [`Controller`] for every set of laws. A fifth controller is its laws
//! and nothing else:
//!
//! ```
//! use nalgebra::Vector3;
//! use quadsmc_core::{
//!     AdaptStep, AttitudeLaw, AxisError, Cascade, CascadeOptions, Controller, Demand, Hover,
//!     Laws, Limits, Measurement, Params, PositionLaw, State, Trajectory,
//! };
//!
//! /// PD on every axis: v = q̈d − kp·e − kd·ė.
//! #[derive(Clone, Copy)]
//! struct Pd { kp: f64, kd: f64, inv_b: f64 }
//!
//! impl PositionLaw<f64> for Pd {
//!     fn demand<const LEAKY: bool>(&mut self, e: &AxisError<f64>, _: &AdaptStep<f64, LEAKY>) -> Demand<f64> {
//!         Demand { v: e.acc_d - self.kp * e.e - self.kd * e.e_dot, s: e.e }
//!     }
//! }
//!
//! impl AttitudeLaw<f64> for Pd {
//!     fn input(&self, e: &AxisError<f64>, _regressors: &Vector3<f64>) -> Demand<f64> {
//!         let v = e.acc_d - self.kp * e.e - self.kd * e.e_dot;
//!         Demand { v: v * self.inv_b, s: e.e }
//!     }
//! }
//!
//! #[derive(Clone, Copy)]
//! struct PdLaws;
//! impl Laws<f64> for PdLaws {
//!     type Position = Pd;
//!     type Attitude = Pd;
//! }
//!
//! let p = Params::paper();
//! let c = p.coeffs();
//! let pos = [Pd { kp: 4.0, kd: 4.0, inv_b: 1.0 }; 3];
//! let att = [c.b1, c.b2, c.b3].map(|b| Pd { kp: 400.0, kd: 40.0, inv_b: 1.0 / b });
//! let options = CascadeOptions::new(Limits::for_params(&p));
//! let mut pd = Cascade::from_laws(&p, options, PdLaws, pos, att).unwrap();
//!
//! let hover = Hover { pos: Vector3::new(0.0, 0.0, 1.0), yaw: 0.0 }.reference(0.0);
//! let out = pd.step(&Measurement::from_state(&State::zero()), &hover, 1e-3);
//! assert!(out.inputs.x > p.weight()); // climbs toward z = 1 m
//! ```

use nalgebra::{Vector3, Vector4};

use crate::config::{Check, ConfigError, Section};
use crate::control::adaptation::{AdaptStep, AdaptationOptions, Prepared};
use crate::control::allocation::Allocation;
use crate::control::attitude_command::{self, Limits, PreparedLimits};
use crate::control::command_filter::CommandFilter;
use crate::control::controller::{
    ActuatorSaturation, AttitudeSetpoint, ControlOutput, Controller, Estimates, LimitFlags,
};
use crate::control::inputs::usable;
use crate::control::measurement::Measurement;
use crate::control::tracking::{attitude_errors, attitude_regressors, position_errors, AxisError};
use crate::frame::Frame;
use crate::mixer::{InverseMixer, Mixer};
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;
use crate::state::Reference;

/// What one axis' law gives: the demand `v` and the surface (or
/// backstepping error) `s` it is built on.
///
/// For a position axis `v` is the demanded acceleration (m/s², without g);
/// for an attitude axis it is the input (u2, u3 in N, u4 in N·m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Demand<T: Real> {
    /// The demand.
    pub v: T,
    /// The surface.
    pub s: T,
}

/// The law of one position axis (x, y or z).
pub trait PositionLaw<T: Real>: Copy {
    /// The demanded acceleration v (without g) and the surface s for the
    /// axis error `e`; `step` holds the period and the adaptation options
    /// for laws that adapt inside the demand (PC's μ̂).
    fn demand<const LEAKY: bool>(
        &mut self,
        e: &AxisError<T>,
        step: &AdaptStep<T, LEAKY>,
    ) -> Demand<T>;

    /// Adaptation after the thrust command, with `saturated` true when a
    /// limit cut this axis' demand (x, y: tilt or thrust; z: thrust).
    /// Default: nothing adapts.
    fn adapt<const LEAKY: bool>(
        &mut self,
        _e: &AxisError<T>,
        _s: T,
        _saturated: bool,
        _step: &AdaptStep<T, LEAKY>,
    ) {
    }

    /// Back to the constructed estimates. Default: nothing to reset.
    fn reset(&mut self) {}
}

/// The law of one attitude axis (φ, θ or ψ).
pub trait AttitudeLaw<T: Real>: Copy {
    /// The input u and the surface s for the axis error `e` and the
    /// attitude model's regressors `r` (θ̇ψ̇,
    /// θ̇Ω, φ̇ for roll; φ̇ψ̇, φ̇Ω, θ̇ for pitch; φ̇θ̇, 0, ψ̇ for yaw).
    fn input(&self, e: &AxisError<T>, r: &Vector3<T>) -> Demand<T>;

    /// Adaptation after the input, with `saturated` true when the input
    /// was held at ±torque_max. Default: nothing adapts.
    fn adapt<const LEAKY: bool>(
        &mut self,
        _e: &AxisError<T>,
        _r: &Vector3<T>,
        _s: T,
        _saturated: bool,
        _step: &AdaptStep<T, LEAKY>,
    ) {
    }

    /// Back to the constructed estimates. Default: nothing to reset.
    fn reset(&mut self) {}
}

/// A controller's set of laws: the axis types, and the telemetry of its
/// estimates.
pub trait Laws<T: Real>: Copy {
    /// The law of each position axis.
    type Position: PositionLaw<T>;
    /// The law of each attitude axis.
    type Attitude: AttitudeLaw<T>;

    /// Whether any law adapts, so that a saturated output reports
    /// [`LimitFlags::adaptation_frozen`]. Default: false.
    const ADAPTS: bool = false;

    /// The names of [`Laws::estimates`]. Default: none.
    fn estimate_names(&self) -> &'static [&'static str] {
        &[]
    }

    /// The current estimates of the axes, in the order of the names.
    /// Default: none.
    fn estimates(&self, _pos: &[Self::Position; 3], _att: &[Self::Attitude; 3]) -> Estimates<T> {
        Estimates::none()
    }
}

/// Which attitude command the position loop uses, and whether the limits
/// act.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Mode {
    /// The exact inverse with tilt, thrust and torque limits
    /// ([`PreparedLimits::robust`]); the default.
    #[default]
    Robust,
    /// The paper's formulas verbatim, with no limit at all
    /// ([`attitude_command::as_printed`]).
    AsPrinted,
}

impl Mode {
    /// Both modes, by [`Mode::name`].
    pub const ALL: [Self; 2] = [Self::Robust, Self::AsPrinted];

    /// The name scenario files and Python use: `robust` or `as-printed`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Robust => "robust",
            Self::AsPrinted => "as-printed",
        }
    }

    /// The mode of a [`Mode::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// What every cascade is built from besides the vehicle's parameters and
/// its laws: the options all controllers share, in one place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeOptions<T: Real> {
    /// Output limits.
    pub limits: Limits<T>,
    /// Natural frequency ω > 0 of the roll/pitch command filter (rad/s),
    /// not in the paper. We take 50 ([`CascadeOptions::FILTER_OMEGA`]):
    /// five times the attitude slope λ_att, so the filter adds little lag,
    /// and ω·h = 0.05 at 1 kHz.
    pub filter_omega: T,
    /// Leakage and dead zone of every adaptive law.
    pub adaptation: AdaptationOptions<T>,
    /// Robust or as-printed attitude command.
    pub mode: Mode,
    /// Where the vehicle's rotors sit: the residual rotor speed Ω of the
    /// gyroscopic terms comes from the speeds that frame's rotors run at
    /// for the commands ([`InverseMixer::on_frame`]).
    pub frame: Frame,
    /// The controller's own desaturation, an extension beside the paper's
    /// laws (off in [`CascadeOptions::new`] and so in the paper's
    /// scenarios; on in the vehicle rule's options,
    /// [`crate::tuning::scaling::Scaling::options`]): the inputs
    /// go out through the priority allocation of the model's rotors on
    /// `frame` ([`Allocation::allocate`]: yaw given up first, roll and
    /// pitch scaled together, thrust never raised), so that no mixer
    /// downstream has anything to clip, and what it cut pauses the
    /// adaptation and the anti-windup as an actuator's report does
    /// ([`Controller::set_actuator_saturation`]). docs/vehicles.md
    /// ("Slower motors") measures why.
    pub desaturate: bool,
}

impl<T: Real> CascadeOptions<T> {
    /// The command filter's ω of [`CascadeOptions::new`] (rad/s).
    pub const FILTER_OMEGA: f64 = 50.0;

    /// `limits` with the paper's options: ω = 50 rad/s, no adaptation
    /// options, the robust command, the plus frame.
    pub fn new(limits: Limits<T>) -> Self {
        Self {
            limits,
            filter_omega: lit(Self::FILTER_OMEGA),
            adaptation: AdaptationOptions::default(),
            mode: Mode::Robust,
            frame: Frame::Plus,
            desaturate: false,
        }
    }

    /// The paper's options ([`CascadeOptions::new`]) with the default
    /// limits of `params` ([`Limits::for_params`]).
    pub fn for_params(params: &Params<T>) -> Self {
        Self::new(Limits::for_params(params))
    }

    /// Checks the filter frequency (named as a gain, `gains.filter_omega`),
    /// the limits and the adaptation options, in that order.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        Check(Section::Gains).positive("filter_omega", self.filter_omega)?;
        self.limits.validate()?;
        self.adaptation.validate()
    }
}

/// The two-loop cascade with the laws `L`. Its own state is the command
/// filters and Ω of the last command; the laws hold theirs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cascade<T: Real, L: Laws<T>> {
    laws: L,
    pos: [L::Position; 3],
    att: [L::Attitude; 3],
    mass: T,
    g: T,
    mixer: InverseMixer<T>,
    limits: PreparedLimits<T>,
    adaptation: AdaptationOptions<T>,
    robust: bool,
    roll_filter: CommandFilter<T>,
    pitch_filter: CommandFilter<T>,
    /// Ω of the last command, from the rotor speeds the controller's own
    /// mixer model commands for it on its frame ([`CascadeOptions::frame`]),
    /// each inside [Ω_min, Ω_max] (a flight
    /// controller knows the speeds it sends, and sends none its motors
    /// cannot run). Unlimited speeds, √max(wᵢ, 0), made Ω a small
    /// difference of speeds up to 10⁴ rad/s with an infinite slope at
    /// wᵢ = 0, and the motor-fault flight depend on rounding
    /// (docs/reproduction.md).
    omega_r: T,
    /// What the actuators last reported they could not deliver.
    actuator: ActuatorSaturation,
    /// The model's allocation when the controller desaturates its own
    /// inputs ([`CascadeOptions::desaturate`]), and what it cut last.
    allocation: Option<Allocation<T>>,
    desaturated: ActuatorSaturation,
    /// What was cut last, the report's and the desaturation's together
    /// (kept up to date by both, so that a step reads one field).
    cut: ActuatorSaturation,
}

impl<T: Real, L: Laws<T>> Cascade<T, L> {
    /// The cascade for the controller's model `params` (which may differ
    /// from the plant's), with the laws `laws` and its axes `pos` = [x, y,
    /// z] and `att` = [φ, θ, ψ]. Checks `params` and the options
    /// ([`CascadeOptions::validate`]).
    pub fn from_laws(
        params: &Params<T>,
        options: CascadeOptions<T>,
        laws: L,
        pos: [L::Position; 3],
        att: [L::Attitude; 3],
    ) -> Result<Self, ConfigError<T>> {
        params.validate()?;
        options.validate()?;
        Ok(Self {
            laws,
            pos,
            att,
            mass: params.mass,
            g: params.g,
            mixer: InverseMixer::new(&Mixer::new(params)).on_frame(options.frame),
            limits: PreparedLimits::new(options.limits),
            adaptation: options.adaptation,
            robust: options.mode == Mode::Robust,
            roll_filter: CommandFilter::new(options.filter_omega),
            pitch_filter: CommandFilter::new(options.filter_omega),
            omega_r: T::zero(),
            actuator: ActuatorSaturation::default(),
            allocation: if options.desaturate {
                Allocation::new(params, options.frame)
            } else {
                None
            },
            desaturated: ActuatorSaturation::default(),
            cut: ActuatorSaturation::default(),
        })
    }

    /// The laws.
    pub fn laws(&self) -> &L {
        &self.laws
    }

    /// The position axes' laws [x, y, z].
    pub fn position_laws(&self) -> &[L::Position; 3] {
        &self.pos
    }

    /// The attitude axes' laws [φ, θ, ψ].
    pub fn attitude_laws(&self) -> &[L::Attitude; 3] {
        &self.att
    }

    /// The position and attitude axes' laws, mutable, for the unit tests
    /// that set an estimate directly.
    #[cfg(test)]
    pub(crate) fn laws_mut(&mut self) -> (&mut [L::Position; 3], &mut [L::Attitude; 3]) {
        (&mut self.pos, &mut self.att)
    }

    /// The output limits.
    pub fn limits(&self) -> &Limits<T> {
        self.limits.limits()
    }

    /// The weight m·g of the model (N), the thrust of the safe outputs.
    pub fn weight(&self) -> T {
        self.mass * self.g
    }

    /// The position loop on usable input.
    #[inline(always)]
    fn position<const LEAKY: bool>(
        &mut self,
        m: &Measurement<T>,
        reference: &Reference<T>,
        step: &AdaptStep<T, LEAKY>,
    ) -> AttitudeSetpoint<T> {
        let [ex, ey, ez] = position_errors(m, reference);
        let [px, py, pz] = &mut self.pos;
        let dx = px.demand(&ex, step);
        let dy = py.demand(&ey, step);
        let dz = pz.demand(&ez, step);
        let force = Vector3::new(dx.v, dy.v, dz.v + self.g) * self.mass;
        let cmd = if self.robust {
            self.limits.robust(&force, reference.yaw)
        } else {
            attitude_command::as_printed(&force, reference.yaw, m.att.x, m.att.y)
        };
        let thrust_held = cmd.thrust_limited || self.cut.thrust;
        let lateral = cmd.tilt_limited || thrust_held;
        px.adapt(&ex, dx.s, lateral, step);
        py.adapt(&ey, dy.s, lateral, step);
        pz.adapt(&ez, dz.s, thrust_held, step);
        AttitudeSetpoint {
            thrust: cmd.thrust,
            attitude: Vector3::new(cmd.roll, cmd.pitch, reference.yaw),
            yaw_rate: reference.yaw_rate,
            yaw_acc: reference.yaw_acc,
            s_pos: Vector3::new(dx.s, dy.s, dz.s),
            limits: LimitFlags {
                tilt: cmd.tilt_limited,
                thrust: cmd.thrust_limited,
                adaptation_frozen: L::ADAPTS && lateral,
                ..LimitFlags::default()
            },
        }
    }

    /// The attitude loop on usable input; with `hold` (a setpoint from
    /// outside, not this step's own position loop) the setpoint's thrust
    /// and tilt are held to the limits first ([`PreparedLimits::hold`]).
    #[inline(always)]
    fn attitude<const LEAKY: bool>(
        &mut self,
        m: &Measurement<T>,
        sp: &AttitudeSetpoint<T>,
        hold: bool,
        dt: T,
        step: &AdaptStep<T, LEAKY>,
    ) -> ControlOutput<T> {
        let mut limits = sp.limits;
        let (thrust, roll, pitch) = if hold {
            let held = self.limits.hold(sp.thrust, sp.attitude.x, sp.attitude.y);
            limits.thrust |= held.thrust_limited;
            limits.tilt |= held.tilt_limited;
            (held.thrust, held.roll, held.pitch)
        } else {
            (sp.thrust, sp.attitude.x, sp.attitude.y)
        };
        let phi_d = self.roll_filter.update(roll, dt);
        let theta_d = self.pitch_filter.update(pitch, dt);
        let [e_phi, e_theta, e_psi] = attitude_errors(m, &phi_d, &theta_d, sp);
        let [r_phi, r_theta, r_psi] = attitude_regressors(&m.euler_rates, self.omega_r);
        let tm = self.limits.limits().torque_max;
        let robust = self.robust;
        let cut = self.cut;
        let [c_phi, c_theta, c_psi] = cut.torque;
        let [a_phi, a_theta, a_psi] = &mut self.att;
        let (u2, s_phi, sat_phi) = attitude_axis(a_phi, &e_phi, &r_phi, tm.x, robust, c_phi, step);
        let (u3, s_theta, sat_theta) =
            attitude_axis(a_theta, &e_theta, &r_theta, tm.y, robust, c_theta, step);
        let (u4, s_psi, sat_psi) = attitude_axis(a_psi, &e_psi, &r_psi, tm.z, robust, c_psi, step);

        let mut inputs = Vector4::new(thrust, u2, u3, u4);
        limits.torque = [sat_phi, sat_theta, sat_psi];
        if let Some(allocation) = &self.allocation {
            // What the allocated rotors deliver, (T + δ, k·τx, k·τy, s·τz):
            // the inputs themselves, exactly, where nothing was cut.
            let allocated = allocation.allocate(&inputs);
            let k = allocated.roll_pitch;
            inputs = Vector4::new(
                thrust + allocated.thrust_shift,
                u2 * k,
                u3 * k,
                u4 * allocated.yaw,
            );
            self.desaturated = allocated.saturation();
            self.cut = self.actuator.or(self.desaturated);
            let [d_phi, d_theta, d_psi] = self.desaturated.torque;
            limits.torque = [sat_phi || d_phi, sat_theta || d_theta, sat_psi || d_psi];
            limits.thrust |= self.desaturated.thrust;
        }
        self.omega_r = self.mixer.residual(&self.mixer.commanded_speeds(&inputs));
        let was_cut = c_phi || c_theta || c_psi || cut.thrust;
        limits.adaptation_frozen |= L::ADAPTS && (sat_phi || sat_theta || sat_psi || was_cut);
        ControlOutput {
            inputs,
            attitude_ref: Vector3::new(phi_d.value, theta_d.value, sp.attitude.z),
            attitude_rate_ref: Vector3::new(phi_d.rate, theta_d.rate, sp.yaw_rate),
            s_pos: sp.s_pos,
            s_att: Vector3::new(s_phi, s_theta, s_psi),
            limits,
        }
    }

    /// Whether the position loop can use `m` and `reference`: what it
    /// reads (position, velocity, the reference; the attitude too for the
    /// as-printed command).
    #[inline(always)]
    fn position_usable(&self, m: &Measurement<T>, r: &Reference<T>, dt: T) -> bool {
        usable(
            &[&m.pos, &m.vel, &r.pos, &r.vel, &r.acc],
            &[r.yaw, r.yaw_rate, r.yaw_acc],
            dt,
        ) && (self.robust || usable(&[&m.att], &[], dt))
    }

    /// After a step whose output was not finite: the laws have left the
    /// range where their state means anything, so the controller starts
    /// again from its constructed state and the step gives the safe output
    /// ([`LimitFlags::invalid_input`]). Out of line, off the step's path.
    #[cold]
    #[inline(never)]
    fn start_again(&mut self) -> ControlOutput<T> {
        self.reset();
        ControlOutput::safe(self.weight())
    }
}

/// Whether the attitude and its rates are in range (what the attitude loop
/// reads of a measurement).
#[inline(always)]
fn attitude_measured<T: Real>(m: &Measurement<T>) -> bool {
    usable(&[&m.att, &m.euler_rates], &[], T::one())
}

/// One attitude axis: the law's input, held at ±`limit` in the robust
/// mode, then the law's adaptation, paused when the input was held or the
/// actuators `cut` the axis last time; returns (u, s, held).
#[inline(always)]
fn attitude_axis<T: Real, A: AttitudeLaw<T>, const LEAKY: bool>(
    law: &mut A,
    e: &AxisError<T>,
    r: &Vector3<T>,
    limit: T,
    robust: bool,
    cut: bool,
    step: &AdaptStep<T, LEAKY>,
) -> (T, T, bool) {
    let Demand { v: u, s } = law.input(e, r);
    let (u, saturated) = if robust {
        (select::clamp(u, -limit, limit), u.abs() > limit)
    } else {
        (u, false)
    };
    law.adapt(e, r, s, saturated || cut, step);
    (u, s, saturated)
}

impl<T: Real, L: Laws<T>> Controller<T> for Cascade<T, L> {
    fn position_step(
        &mut self,
        m: &Measurement<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> AttitudeSetpoint<T> {
        if !self.position_usable(m, reference, dt) {
            return AttitudeSetpoint::safe_holding(self.weight(), m.att.z);
        }
        let sp = match Prepared::new(&self.adaptation, dt) {
            Prepared::Plain(step) => self.position(m, reference, &step),
            Prepared::Leaky(step) => self.position(m, reference, &step),
        };
        if sp.is_finite() {
            sp
        } else {
            self.start_again();
            AttitudeSetpoint::safe_holding(self.weight(), m.att.z)
        }
    }

    fn attitude_step(
        &mut self,
        m: &Measurement<T>,
        sp: &AttitudeSetpoint<T>,
        dt: T,
    ) -> ControlOutput<T> {
        // What the attitude loop reads, and s_pos, which it passes on,
        // finite (it may pass 10⁶ on a usable position step). A thrust
        // must be > 0: a setpoint never set (all zeros, an attitude loop
        // started before the position loop) is refused, not flown at zero
        // thrust.
        let ok = attitude_measured(m)
            && usable(&[&sp.attitude], &[sp.thrust, sp.yaw_rate, sp.yaw_acc], dt)
            && sp.thrust > T::zero()
            && sp.s_pos.sum().is_finite();
        if !ok {
            return ControlOutput::safe(self.weight());
        }
        let hold = self.robust;
        let out = match Prepared::new(&self.adaptation, dt) {
            Prepared::Plain(step) => self.attitude(m, sp, hold, dt, &step),
            Prepared::Leaky(step) => self.attitude(m, sp, hold, dt, &step),
        };
        if out.is_finite() {
            out
        } else {
            self.start_again()
        }
    }

    fn step(&mut self, m: &Measurement<T>, reference: &Reference<T>, dt: T) -> ControlOutput<T> {
        // The union of the two loops' checks, written out as one
        // branch-free pass: built from the two (a short-circuit between
        // them) it cost the firmware 67 instructions a PC step.
        let ok = usable(
            &[
                &m.pos,
                &m.vel,
                &m.att,
                &m.euler_rates,
                &reference.pos,
                &reference.vel,
                &reference.acc,
            ],
            &[reference.yaw, reference.yaw_rate, reference.yaw_acc],
            dt,
        );
        if !ok {
            return ControlOutput::safe(self.weight());
        }
        let out = match Prepared::new(&self.adaptation, dt) {
            Prepared::Plain(step) => {
                let sp = self.position(m, reference, &step);
                self.attitude(m, &sp, false, dt, &step)
            }
            Prepared::Leaky(step) => {
                let sp = self.position(m, reference, &step);
                self.attitude(m, &sp, false, dt, &step)
            }
        };
        if out.is_finite() {
            out
        } else {
            self.start_again()
        }
    }

    fn set_actuator_saturation(&mut self, saturation: ActuatorSaturation) {
        self.actuator = saturation;
        self.cut = saturation.or(self.desaturated);
    }

    fn reset(&mut self) {
        self.actuator = ActuatorSaturation::default();
        self.desaturated = ActuatorSaturation::default();
        self.cut = ActuatorSaturation::default();
        self.pos.iter_mut().for_each(PositionLaw::reset);
        self.att.iter_mut().for_each(AttitudeLaw::reset);
        self.roll_filter.reset();
        self.pitch_filter.reset();
        self.omega_r = T::zero();
    }

    fn estimates(&self) -> Estimates<T> {
        self.laws.estimates(&self.pos, &self.att)
    }

    fn estimate_names(&self) -> &'static [&'static str] {
        self.laws.estimate_names()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::control::pc::{PcBounds, PcGains, ProposedController};
    use crate::model::vehicle::Vehicle;
    use crate::state::State;

    /// Issue 28, item 12: on an X-frame vehicle the controller's Ω is the
    /// X frame's rotors' residual (−Σ sᵢ·Ωᵢ of the speeds that frame
    /// commands), not the plus frame's.
    #[test]
    fn omega_comes_from_the_vehicles_own_frame() {
        let x500 = Vehicle::<f64>::x500();
        let p = x500.params;
        let on = |frame| {
            let options = CascadeOptions {
                frame,
                ..CascadeOptions::for_params(&p)
            };
            ProposedController::new(&p, PcGains::paper(), PcBounds::default(), options).unwrap()
        };
        let m = Measurement::from_state(&State {
            rate: Vector3::new(0.3, -0.2, 0.1),
            ..State::zero()
        });
        let r = Reference::hold(Vector3::new(1.0, -0.5, 0.3), 0.2);
        let mut on_x = on(Frame::X);
        let out = on_x.step(&m, &r, 1e-3);
        let speeds = InverseMixer::new(&Mixer::new(&p))
            .on_frame(Frame::X)
            .commanded_speeds(&out.inputs);
        let signs: Vector4<f64> = Frame::X.yaw_signs();
        assert!((on_x.omega_r + signs.dot(&speeds)).abs() < 1e-9);
        let mut on_plus = on(Frame::Plus);
        on_plus.step(&m, &r, 1e-3);
        assert!(
            (on_plus.omega_r - on_x.omega_r).abs() > 1.0,
            "the frames differ"
        );
    }
}
