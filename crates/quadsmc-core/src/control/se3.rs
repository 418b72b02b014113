//! The geometric tracking controller on SE(3) of Lee, Leok & McClamroch
//! ("Geometric tracking control of a quadrotor UAV on SE(3)", CDC 2010),
//! in the form RotorPy's `SE3Control` flies it (rotorpy 3.0.0,
//! `rotorpy/controllers/quadrotor_control.py`), with the desired body
//! rates from the reference's jerk (the differential flatness of the
//! quadrotor, Mellinger & Kumar, ICRA 2011) as an option.
//!
//! Position loop, with e_p = ξ − ξ_d, e_v = ξ̇ − ξ̇_d (inertial frame, z up):
//!
//! ```text
//! F_des = m·(−K_p·e_p − K_d·e_v + ξ̈_d + g·e3)          K_p, K_d diagonal (per axis)
//! F     = F_des held to the limits: F_z in [T_min, T_max], the horizontal
//!         part shortened to F_z·tan(tilt_max) and √(T_max² − F_z²)
//!         (every controller's rule, PreparedLimits::limited_force)
//! b3_d  = F/‖F‖,   c1 = [cos ψ_d, sin ψ_d, 0]
//! b2_d  = (b3_d × c1)/‖b3_d × c1‖,   b1_d = b2_d × b3_d,   R_d = [b1_d b2_d b3_d]
//! ```
//!
//! Desired body rates from the jerk ξ⃛_d (the feedback's own derivative,
//! which needs the measured acceleration, left out):
//!
//! ```text
//! Ḟ    = m·ξ⃛_d,   ḃ3_d = (Ḟ − (b3_d·Ḟ)·b3_d)/‖F‖
//! ċ1   = ψ̇_d·[−sin ψ_d, cos ψ_d, 0],   ṅ = ḃ3_d × c1 + b3_d × ċ1
//! ω_d  = [−b2_d·ḃ3_d,  b1_d·ḃ3_d,  −(b1_d·ṅ)/‖b3_d × c1‖]      (R_dᵀṘ_d = ω̂_d)
//! ```
//!
//! Attitude loop, with R the measured attitude and ω the body rates:
//!
//! ```text
//! u1    = ‖F‖·(b3_d·R e3) = F·(R e3),  held in [T_min, T_max]
//! e_R   = ½·vee(R_dᵀR − RᵀR_d)
//! ω_ref = (1 − k_ff)·[0, 0, ψ̇_d] + k_ff·RᵀR_d·ω_d
//! e_ω   = ω − ω_ref
//! M     = J·(−k_R·e_R − k_ω·e_ω) + ω × Jω                 J = diag(Ix, Iy, Iz)
//! [u2, u3, u4] = [M_x/l, M_y/l, M_z], each held to ±torque_max
//! ```
//!
//! With k_ff = 0 this is RotorPy's `SE3Control.update` term for term
//! (its "oversimplified" ω_d = [0, 0, ψ̇_d], compared in the body frame);
//! with k_ff = 1 (the default) the attitude loop tracks the rates the
//! reference asks for, transported to the body frame as in Lee et al.
//! (their e_Ω = Ω − RᵀR_dΩ_d; their feedforward of the angular
//! acceleration, −J(Ω̂RᵀR_dΩ_d − RᵀR_dΩ̇_d), which needs the snap, is
//! left out, as RotorPy leaves it out). The gains are accelerations per
//! unit error (the law multiplies them by m and J), so the same gains give
//! every vehicle the same linearised closed loop: the vehicle rule of
//! docs/vehicles.md keeps them.
//!
//! The law has no integral and adapts nothing: an actuator saturation
//! ([`Controller::set_actuator_saturation`]) has nothing to wind up, and
//! is ignored. (Mellinger's integral terms are not implemented.)
//!
//! Two-rate use: the setpoint carries R_d as its ZYX angles (the attitude
//! loop rebuilds R_d from them, equal to rounding) and ‖F‖ as its thrust;
//! the desired rates ω_d of the controller's own last position step are
//! kept inside it and used for the setpoint that step made (a setpoint from
//! elsewhere brings its yaw rate alone, ω_d = [0, 0, ψ̇_d]).

use nalgebra::{Matrix3, Vector3, Vector4};

use crate::config::{Check, ConfigError, Field, Fields, Section, Sign};
use crate::control::attitude_command::{LimitedForce, PreparedLimits};
use crate::control::cascade::CascadeOptions;
use crate::control::controller::{
    ActuatorSaturation, AttitudeSetpoint, ControlOutput, Controller, Estimates, LimitFlags,
};
use crate::control::inputs::usable;
use crate::control::measurement::{euler_rates, Measurement};
use crate::control::rotation;
use crate::math;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;
use crate::state::Reference;

/// The gains of the geometric controller, each per axis [x, y, z] or
/// [roll, pitch, yaw], in accelerations per unit error: K_p (1/s²), K_d
/// (1/s), k_R (1/s²), k_ω (1/s), and the share k_ff ∈ [0, 1] of the
/// flatness rates in the attitude loop's rate reference.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Se3Gains<T: Real> {
    /// K_p, position (1/s²).
    pub kp_pos: Vector3<T>,
    /// K_d, velocity (1/s).
    pub kd_pos: Vector3<T>,
    /// k_R, attitude (1/s², multiplied by J).
    pub k_r: Vector3<T>,
    /// k_ω, body rates (1/s, multiplied by J).
    pub k_omega: Vector3<T>,
    /// k_ff: 0 for RotorPy's rate reference [0, 0, ψ̇_d], 1 for the
    /// flatness rates ω_d of the jerk (the default); between, the mix.
    pub k_ff: T,
}

impl<T: Real> Se3Gains<T> {
    /// RotorPy's `SE3Control` gains for its Crazyflie (rotorpy 3.0.0:
    /// `rotorpy/controllers/quadrotor_control.py` sets K_p = [6.5, 6.5,
    /// 15], K_d = [4, 4, 9]; `rotorpy/vehicles/crazyflie_params.py` sets
    /// `kp_att` = 310, `kd_att` = 57, which we take for each axis), with
    /// the flatness rates on (k_ff = 1, not RotorPy's: set k_ff = 0 for
    /// its form).
    pub fn rotorpy() -> Self {
        Self {
            kp_pos: Vector3::new(lit(6.5), lit(6.5), lit(15.0)),
            kd_pos: Vector3::new(lit(4.0), lit(4.0), lit(9.0)),
            k_r: Vector3::repeat(lit(310.0)),
            k_omega: Vector3::repeat(lit(57.0)),
            k_ff: T::one(),
        }
    }

    /// Checks that every gain is finite and > 0, k_ff in [0, 1].
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        self.check()?;
        Check(Section::Gains).at_most("k_ff", self.k_ff, 1.0)
    }
}

impl<T: Real> Fields<T> for Se3Gains<T> {
    const SECTION: Section = Section::Gains;

    /// K_p, K_d, k_R, k_ω (> 0), k_ff (≥ 0; ≤ 1 by [`Se3Gains::validate`]).
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        f(Field::vector("kp_pos", Sign::Positive, &mut self.kp_pos));
        f(Field::vector("kd_pos", Sign::Positive, &mut self.kd_pos));
        f(Field::vector("k_r", Sign::Positive, &mut self.k_r));
        f(Field::vector("k_omega", Sign::Positive, &mut self.k_omega));
        f(Field::scalar("k_ff", Sign::NonNegative, &mut self.k_ff));
    }
}

impl<T: Real> Default for Se3Gains<T> {
    fn default() -> Self {
        Self::rotorpy()
    }
}

/// What the position loop wants of the attitude: R_d, ‖F‖, ω_d, with
/// e_p and the limits that acted.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Desired<T: Real> {
    r_d: Matrix3<T>,
    thrust: T,
    omega_d: Vector3<T>,
    e_p: Vector3<T>,
    tilt_limited: bool,
    thrust_limited: bool,
}

/// The desired rates of the last position step, for the setpoint it made.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Feedforward<T: Real> {
    attitude: Vector3<T>,
    omega_d: Vector3<T>,
    valid: bool,
}

impl<T: Real> Feedforward<T> {
    fn none() -> Self {
        Self {
            attitude: Vector3::zeros(),
            omega_d: Vector3::zeros(),
            valid: false,
        }
    }
}

/// The geometric tracking controller on SE(3) (module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3<T: Real> {
    gains: Se3Gains<T>,
    mass: T,
    g: T,
    /// diag(J) = [Ix, Iy, Iz].
    inertia: Vector3<T>,
    arm_length: T,
    limits: PreparedLimits<T>,
    feedforward: Feedforward<T>,
}

impl<T: Real> Se3<T> {
    /// The controller for the model `params` with `gains` and the limits
    /// of `options` (its command filter, adaptation options, mode and
    /// frame are the sliding-mode cascade's and do not apply: the law has
    /// its own attitude loop and no estimate). Checks the parameters, the
    /// options and the gains.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use quadsmc_core::{CascadeOptions, Controller, Measurement, Params, Reference, Se3, Se3Gains, State};
    ///
    /// let p = Params::<f64>::paper();
    /// let mut se3 = Se3::new(&p, Se3Gains::rotorpy(), CascadeOptions::for_params(&p)).unwrap();
    /// let hover = Reference::hold(Vector3::zeros(), 0.0);
    /// let out = se3.step(&Measurement::from_state(&State::zero()), &hover, 1e-3);
    /// assert!((out.inputs.x - p.weight()).abs() < 1e-12); // u1 = m·g, no torque
    /// assert_eq!([out.inputs.y, out.inputs.z, out.inputs.w], [0.0; 3]);
    /// ```
    pub fn new(
        params: &Params<T>,
        gains: Se3Gains<T>,
        options: CascadeOptions<T>,
    ) -> Result<Self, ConfigError<T>> {
        params.validate()?;
        options.validate()?;
        gains.validate()?;
        Ok(Self {
            gains,
            mass: params.mass,
            g: params.g,
            inertia: Vector3::new(params.ix, params.iy, params.iz),
            arm_length: params.arm_length,
            limits: PreparedLimits::new(options.limits),
            feedforward: Feedforward::none(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &Se3Gains<T> {
        &self.gains
    }

    /// This controller with `gains` in place of its own, checked
    /// ([`Se3Gains::validate`]): the same vehicle and limits, started
    /// again (no rates kept from an earlier position step).
    pub fn with_gains(&self, gains: Se3Gains<T>) -> Result<Self, ConfigError<T>> {
        gains.validate()?;
        Ok(Self {
            gains,
            feedforward: Feedforward::none(),
            ..*self
        })
    }

    /// The weight m·g (N), the thrust of the safe outputs.
    pub fn weight(&self) -> T {
        self.mass * self.g
    }

    /// The position loop on usable input: F_des, its limits, R_d and ω_d.
    #[inline(always)]
    fn desired(&self, m: &Measurement<T>, r: &Reference<T>) -> Desired<T> {
        let k = &self.gains;
        let e_p = m.pos - r.pos;
        let e_v = m.vel - r.vel;
        let e3 = Vector3::z();
        let acc =
            -k.kp_pos.component_mul(&e_p) - k.kd_pos.component_mul(&e_v) + r.acc + e3 * self.g;
        let LimitedForce {
            h,
            uz,
            tilt_limited,
            thrust_limited,
        } = self.limits.limited_force(&(acc * self.mass));
        let force = Vector3::new(h.x, h.y, uz);
        let thrust = force.norm();
        // ‖F‖ ≥ u_z ≥ thrust_min; zero only with thrust_min = 0 and a
        // demand of free fall: then level.
        let b3_d = if thrust > T::zero() {
            force / thrust
        } else {
            e3
        };
        let (s_psi, c_psi) = math::sin_cos(r.yaw);
        let c1 = Vector3::new(c_psi, s_psi, T::zero());
        let n = b3_d.cross(&c1);
        // ‖n‖ ≥ cos(tilt) > 0: b3_d is within tilt_max < 90° of vertical.
        let n_norm = n.norm();
        let b2_d = n / n_norm;
        let b1_d = b2_d.cross(&b3_d);
        let r_d = Matrix3::from_columns(&[b1_d, b2_d, b3_d]);

        let f_dot = r.jerk * self.mass;
        let b3_dot = if thrust > T::zero() {
            (f_dot - b3_d * b3_d.dot(&f_dot)) / thrust
        } else {
            Vector3::zeros()
        };
        let c1_dot = Vector3::new(-s_psi, c_psi, T::zero()) * r.yaw_rate;
        let n_dot = b3_dot.cross(&c1) + b3_d.cross(&c1_dot);
        let omega_d = Vector3::new(
            -b2_d.dot(&b3_dot),
            b1_d.dot(&b3_dot),
            -b1_d.dot(&n_dot) / n_norm,
        );
        Desired {
            r_d,
            thrust,
            omega_d,
            e_p,
            tilt_limited,
            thrust_limited,
        }
    }

    /// The attitude loop on usable input, for R_d, ‖F‖ = `thrust` and ω_d:
    /// the inputs, e_R, the rate reference in Euler-angle rates for the
    /// log, and the limits of u1 and the torques.
    #[inline(always)]
    fn attitude(
        &self,
        m: &Measurement<T>,
        r_d: &Matrix3<T>,
        thrust: T,
        omega_d: &Vector3<T>,
        yaw_rate: T,
    ) -> (Vector4<T>, Vector3<T>, Vector3<T>, bool, [bool; 3]) {
        let k = &self.gains;
        let limits = self.limits.limits();
        let r = m.rotation();
        let b3 = r.column(2).into_owned();
        let b3_d = r_d.column(2).into_owned();
        let u1_wanted = thrust * b3_d.dot(&b3);
        let u1 = select::clamp(u1_wanted, limits.thrust_min, limits.thrust_max);
        let rd_t_r = r_d.transpose() * r;
        let e_r = rotation::vee_antisymmetric(&rd_t_r);
        let yaw_only = Vector3::new(T::zero(), T::zero(), yaw_rate);
        let omega_ref = yaw_only * (T::one() - k.k_ff) + rd_t_r.transpose() * omega_d * k.k_ff;
        let w = m.body_rates;
        let e_omega = w - omega_ref;
        let alpha = -k.k_r.component_mul(&e_r) - k.k_omega.component_mul(&e_omega);
        let torque = self.inertia.component_mul(&alpha) + w.cross(&self.inertia.component_mul(&w));
        let tm = limits.torque_max;
        let inv_l = T::one() / self.arm_length;
        let wanted = Vector3::new(torque.x * inv_l, torque.y * inv_l, torque.z);
        let held = Vector3::new(
            select::clamp(wanted.x, -tm.x, tm.x),
            select::clamp(wanted.y, -tm.y, tm.y),
            select::clamp(wanted.z, -tm.z, tm.z),
        );
        let torque_limited = [
            wanted.x.abs() > tm.x,
            wanted.y.abs() > tm.y,
            wanted.z.abs() > tm.z,
        ];
        let rates_d = yaw_only * (T::one() - k.k_ff) + omega_d * k.k_ff;
        (
            Vector4::new(u1, held.x, held.y, held.z),
            e_r,
            rates_d,
            u1 != u1_wanted,
            torque_limited,
        )
    }

    /// The output of the attitude loop for the desired attitude `att_d`
    /// (R_d's angles, for the log) with `flags` of the position loop.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn output(
        &self,
        m: &Measurement<T>,
        r_d: &Matrix3<T>,
        att_d: Vector3<T>,
        thrust: T,
        omega_d: &Vector3<T>,
        yaw_rate: T,
        s_pos: Vector3<T>,
        mut flags: LimitFlags,
    ) -> ControlOutput<T> {
        let (inputs, e_r, rates_d, thrust_held, torque) =
            self.attitude(m, r_d, thrust, omega_d, yaw_rate);
        flags.thrust |= thrust_held;
        flags.torque = torque;
        ControlOutput {
            inputs,
            attitude_ref: att_d,
            attitude_rate_ref: euler_rates(&att_d, &rates_d),
            s_pos,
            s_att: e_r,
            limits: flags,
        }
    }

    /// Whether the position loop can use `m` and `r`.
    #[inline(always)]
    fn position_usable(m: &Measurement<T>, r: &Reference<T>, dt: T) -> bool {
        usable(
            &[&m.pos, &m.vel, &r.pos, &r.vel, &r.acc, &r.jerk],
            &[r.yaw, r.yaw_rate, r.yaw_acc],
            dt,
        )
    }

    /// After an output that was not finite: back to the constructed
    /// state, the safe output.
    #[cold]
    #[inline(never)]
    fn start_again(&mut self) -> ControlOutput<T> {
        self.reset();
        ControlOutput::safe(self.weight())
    }
}

impl<T: Real> Controller<T> for Se3<T> {
    fn position_step(
        &mut self,
        m: &Measurement<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> AttitudeSetpoint<T> {
        if !Self::position_usable(m, reference, dt) {
            return AttitudeSetpoint::safe_holding(self.weight(), m.att.z);
        }
        let d = self.desired(m, reference);
        let sp = AttitudeSetpoint {
            thrust: d.thrust,
            attitude: rotation::to_euler(&d.r_d),
            yaw_rate: reference.yaw_rate,
            yaw_acc: reference.yaw_acc,
            s_pos: d.e_p,
            limits: LimitFlags {
                tilt: d.tilt_limited,
                thrust: d.thrust_limited,
                ..LimitFlags::default()
            },
        };
        let finite = sp.is_finite() && (d.omega_d.sum()).is_finite();
        if !finite {
            self.reset();
            return AttitudeSetpoint::safe_holding(self.weight(), m.att.z);
        }
        self.feedforward = Feedforward {
            attitude: sp.attitude,
            omega_d: d.omega_d,
            valid: true,
        };
        sp
    }

    fn attitude_step(
        &mut self,
        m: &Measurement<T>,
        sp: &AttitudeSetpoint<T>,
        dt: T,
    ) -> ControlOutput<T> {
        let ok = m.rotation_usable()
            && usable(&[&sp.attitude], &[sp.thrust, sp.yaw_rate, sp.yaw_acc], dt)
            && sp.thrust > T::zero()
            && sp.s_pos.sum().is_finite();
        if !ok {
            return ControlOutput::safe(self.weight());
        }
        let held = self.limits.hold(sp.thrust, sp.attitude.x, sp.attitude.y);
        let att_d = Vector3::new(held.roll, held.pitch, sp.attitude.z);
        let r_d = rotation::from_euler(&att_d);
        let ff = &self.feedforward;
        let omega_d = if ff.valid && ff.attitude == att_d {
            ff.omega_d
        } else {
            Vector3::new(T::zero(), T::zero(), sp.yaw_rate)
        };
        let mut flags = sp.limits;
        flags.thrust |= held.thrust_limited;
        flags.tilt |= held.tilt_limited;
        let out = self.output(
            m,
            &r_d,
            att_d,
            held.thrust,
            &omega_d,
            sp.yaw_rate,
            sp.s_pos,
            flags,
        );
        if out.is_finite() {
            out
        } else {
            self.start_again()
        }
    }

    fn step(&mut self, m: &Measurement<T>, reference: &Reference<T>, dt: T) -> ControlOutput<T> {
        if !(Self::position_usable(m, reference, dt) && m.rotation_usable()) {
            return ControlOutput::safe(self.weight());
        }
        let d = self.desired(m, reference);
        let flags = LimitFlags {
            tilt: d.tilt_limited,
            thrust: d.thrust_limited,
            ..LimitFlags::default()
        };
        let out = self.output(
            m,
            &d.r_d,
            rotation::to_euler(&d.r_d),
            d.thrust,
            &d.omega_d,
            reference.yaw_rate,
            d.e_p,
            flags,
        );
        if out.is_finite() {
            out
        } else {
            self.start_again()
        }
    }

    /// Nothing to pause: the law has no integral and no estimate.
    fn set_actuator_saturation(&mut self, _saturation: ActuatorSaturation) {}

    fn reset(&mut self) {
        self.feedforward = Feedforward::none();
    }

    fn estimates(&self) -> Estimates<T> {
        Estimates::none()
    }

    fn estimate_names(&self) -> &'static [&'static str] {
        &[]
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::model::trajectory::{Helix, Trajectory};
    use crate::state::State;

    fn se3(gains: Se3Gains<f64>) -> Se3<f64> {
        let p = Params::paper();
        Se3::new(&p, gains, CascadeOptions::for_params(&p)).unwrap()
    }

    #[test]
    fn hover_on_the_reference_is_the_equilibrium() {
        let p = Params::<f64>::paper();
        let mut c = se3(Se3Gains::rotorpy());
        let at = Vector3::new(1.0, -2.0, 3.0);
        let m = Measurement::from_state(&State {
            pos: at,
            ..State::zero()
        });
        let out = c.step(&m, &Reference::hold(at, 0.0), 1e-3);
        assert_eq!(out.inputs, Vector4::new(p.weight(), 0.0, 0.0, 0.0));
        assert_eq!(out.limits, LimitFlags::default());
        assert_eq!(out.s_att, Vector3::zeros());
    }

    /// R = R_x(α), R_d = I: e_R = [sin α, 0, 0], u1 = m·g·cos α and
    /// M_x = −Ix·k_R·sin α at rest.
    #[test]
    fn attitude_error_of_a_roll() {
        let p = Params::<f64>::paper();
        let mut c = se3(Se3Gains::rotorpy());
        let alpha: f64 = 0.4;
        let m = Measurement::from_state(&State {
            att: Vector3::new(alpha, 0.0, 0.0),
            ..State::zero()
        });
        let out = c.step(&m, &Reference::hold(Vector3::zeros(), 0.0), 1e-3);
        assert!((out.s_att - Vector3::new(alpha.sin(), 0.0, 0.0)).norm() < 1e-15);
        assert!((out.inputs.x - p.weight() * alpha.cos()).abs() < 1e-12);
        let mx = -p.ix * 310.0 * alpha.sin();
        assert!((out.inputs.y * p.arm_length - mx).abs() < 1e-12);
        assert!(out.inputs.z.abs() < 1e-15 && out.inputs.w.abs() < 1e-15);
    }

    /// On the reference (e_p = e_v = 0), ω_d is R_d's own rate:
    /// vee(R_dᵀ·Ṙ_d) with Ṙ_d by central differences along a helix that
    /// turns, climbs and yaws.
    #[test]
    fn flatness_rates_are_the_rates_of_the_desired_attitude() {
        let c = se3(Se3Gains::rotorpy());
        let helix = Helix {
            yaw_amplitude: 0.3,
            ..Helix::paper()
        };
        let desired_at = |t: f64| {
            let r = helix.reference(t);
            let s = State {
                pos: r.pos,
                vel: r.vel,
                ..State::zero()
            };
            c.desired(&Measurement::from_state(&s), &r)
        };
        let h = 1e-5;
        for t in [0.3, 2.0, 7.5] {
            let d = desired_at(t);
            assert!(!d.tilt_limited && !d.thrust_limited);
            let r_dot = (desired_at(t + h).r_d - desired_at(t - h).r_d) / (2.0 * h);
            let numeric = rotation::vee_antisymmetric(&(d.r_d.transpose() * r_dot));
            assert!(
                (numeric - d.omega_d).norm() < 1e-7,
                "t = {t}: {numeric} vs {}",
                d.omega_d
            );
            assert!(d.omega_d.norm() > 1e-3, "the case is not trivial");
        }
    }

    #[test]
    fn two_rates_fly_the_one_rate_step_to_rounding() {
        let helix = Helix::paper();
        let r = helix.reference(1.3);
        let m = Measurement::from_state(&State {
            pos: r.pos + Vector3::new(0.1, -0.05, 0.02),
            att: Vector3::new(0.05, -0.02, 0.3),
            vel: r.vel,
            rate: Vector3::new(0.1, 0.2, -0.1),
        });
        let mut one = se3(Se3Gains::rotorpy());
        let mut two = one;
        let a = one.step(&m, &r, 1e-3);
        let sp = two.position_step(&m, &r, 1e-3);
        let b = two.attitude_step(&m, &sp, 1e-3);
        assert!((a.inputs - b.inputs).norm() < 1e-9 * a.inputs.norm());
        // A setpoint that is not its own: the yaw rate alone.
        let mut other = sp;
        other.attitude.x += 0.01;
        let c = two.attitude_step(&m, &other, 1e-3);
        assert!(!c.limits.invalid_input && (c.inputs - b.inputs).norm() > 1e-6);
    }

    #[test]
    fn rate_feedforward_changes_the_torques_only_when_asked() {
        let helix = Helix::paper();
        let r = helix.reference(2.0);
        let m = Measurement::from_state(&State {
            pos: r.pos,
            vel: r.vel,
            att: Vector3::new(0.01, 0.02, 0.1),
            rate: Vector3::new(0.05, -0.03, 0.02),
        });
        let on = se3(Se3Gains::rotorpy()).step(&m, &r, 1e-3);
        let off = se3(Se3Gains {
            k_ff: 0.0,
            ..Se3Gains::rotorpy()
        })
        .step(&m, &r, 1e-3);
        assert_eq!(on.inputs.x, off.inputs.x);
        assert!((on.inputs.fixed_rows::<3>(1) - off.inputs.fixed_rows::<3>(1)).norm() > 1e-6);
    }

    #[test]
    fn bad_input_gives_the_safe_output_and_bad_gains_are_named() {
        let p = Params::<f64>::paper();
        let mut c = se3(Se3Gains::rotorpy());
        let before = c;
        let mut m = Measurement::from_state(&State::zero());
        m.body_rates.y = f64::NAN;
        let r = Reference::hold(Vector3::zeros(), 0.0);
        assert_eq!(c.step(&m, &r, 1e-3), ControlOutput::safe(p.weight()));
        let mut r_bad = r;
        r_bad.jerk.x = f64::INFINITY;
        let good = Measurement::from_state(&State::zero());
        assert!(c.position_step(&good, &r_bad, 1e-3).limits.invalid_input);
        assert_eq!(c, before);
        let too_much = Se3Gains {
            k_ff: 1.5,
            ..Se3Gains::rotorpy()
        };
        let e = Se3::new(&p, too_much, CascadeOptions::for_params(&p)).unwrap_err();
        assert_eq!(e.field, "k_ff");
        let mut negative = Se3Gains::rotorpy();
        negative.k_r.y = -1.0;
        let e = Se3::new(&p, negative, CascadeOptions::for_params(&p)).unwrap_err();
        assert_eq!((e.field, e.index), ("k_r", Some(1)));
    }

    #[test]
    fn limits_hold_tilt_thrust_and_torque() {
        let p = Params::<f64>::paper();
        let mut c = se3(Se3Gains::rotorpy());
        // 10 m off sideways: the tilt limit; rolled far: the torque.
        let m = Measurement::from_state(&State {
            pos: Vector3::new(10.0, 0.0, 0.0),
            ..State::zero()
        });
        let out = c.step(&m, &Reference::hold(Vector3::zeros(), 0.0), 1e-3);
        assert!(out.limits.tilt && !out.limits.invalid_input);
        let tilt = out.attitude_ref.x.cos() * out.attitude_ref.y.cos();
        assert!((tilt - 35f64.to_radians().cos()).abs() < 1e-12);
        let options = CascadeOptions::for_params(&p);
        let mut limited = options;
        limited.limits.torque_max = Vector3::repeat(0.5);
        let mut c = Se3::new(&p, Se3Gains::rotorpy(), limited).unwrap();
        let rolled = Measurement::from_state(&State {
            att: Vector3::new(0.5, 0.0, 0.0),
            ..State::zero()
        });
        let out = c.step(&rolled, &Reference::hold(Vector3::zeros(), 0.0), 1e-3);
        assert_eq!(out.limits.torque, [true, false, false]);
        assert_eq!(out.inputs.y, -0.5);
        // Far below the reference: the thrust limit.
        let low = Measurement::from_state(&State {
            pos: Vector3::new(0.0, 0.0, -10.0),
            ..State::zero()
        });
        let out = c.step(&low, &Reference::hold(Vector3::zeros(), 0.0), 1e-3);
        assert!(out.limits.thrust);
        assert_eq!(out.inputs.x, options.limits.thrust_max);
    }
}
