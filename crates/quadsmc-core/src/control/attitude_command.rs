//! From the position loop's force demand (uₓ, u_y, u_z) to the total thrust
//! u1 and the desired roll φd and pitch θd, with the tilt and thrust limits
//! shared by every controller of the crate.

use nalgebra::{Vector2, Vector3};

use crate::config::{Check, ConfigError, Section};
use crate::math;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;

/// Output limits, the same for every controller so comparisons are fair.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Limits<T: Real> {
    /// Largest tilt of the thrust axis from vertical (rad).
    pub tilt_max: T,
    /// Smallest total thrust (N).
    pub thrust_min: T,
    /// Largest total thrust (N).
    pub thrust_max: T,
    /// Largest |u2|, |u3| (N) and |u4| (N·m).
    pub torque_max: Vector3<T>,
}

impl<T: Real> Limits<T> {
    /// The defaults for a vehicle: tilt ≤ 35° (a typical limit of flight
    /// stacks for trajectory tracking) and thrust within [0.1, 2]·m·g.
    ///
    /// The attitude inputs are not limited by default (10⁶): the paper's
    /// actuators are ideal, and with Table 3's inertias (60 times those of
    /// a real 2 kg vehicle) the attitude loop needs far more than any rotor
    /// set of that size gives — b·Ω²_max ≈ 15 N of u2 allows only 2.5 rad/s²
    /// of roll acceleration, and the paper's Δ3 = 1 N·m exceeds the yaw
    /// authority 2d·Ω²_max ≈ 0.7 N·m. Set `torque_max` to the actuator's
    /// reach when flying through a limited mixer.
    pub fn for_params(params: &Params<T>) -> Self {
        Self {
            tilt_max: lit(35.0_f64.to_radians()),
            thrust_min: params.weight() * lit(0.1),
            thrust_max: params.weight() * lit(2.0),
            torque_max: Vector3::repeat(lit(1.0e6)),
        }
    }

    /// Checks that 0 < tilt_max < π/2, thrust_min ≥ 0, thrust_max >
    /// thrust_min and every torque_max > 0 (all finite).
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        let check = Check(Section::Limits);
        // The bound of the tilt first: it is tighter than every number's.
        if self.tilt_max.is_finite() {
            check.below("tilt_max", self.tilt_max, core::f64::consts::FRAC_PI_2)?;
        }
        check.positive("tilt_max", self.tilt_max)?;
        check.non_negative("thrust_min", self.thrust_min)?;
        check.positive("thrust_max", self.thrust_max)?;
        check.above(
            "thrust_max",
            None,
            self.thrust_max,
            "thrust_min",
            self.thrust_min,
        )?;
        check.positive_each("torque_max", self.torque_max.as_slice())
    }
}

/// Thrust and desired roll and pitch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeCommand<T: Real> {
    /// u1 (N).
    pub thrust: T,
    /// φd (rad).
    pub roll: T,
    /// θd (rad).
    pub pitch: T,
    /// The horizontal force was cut back to the tilt limit.
    pub tilt_limited: bool,
    /// The thrust was held at a thrust limit.
    pub thrust_limited: bool,
}

/// How many units of rounding (ε) past a limit [`PreparedLimits::hold`]
/// lets a setpoint be before it holds it.
const HOLD_SLACK_ULPS: f64 = 64.0;

/// [`Limits`] made ready for the control step: the tangent, sine and
/// cosine of tilt_max are computed once here rather than at every step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedLimits<T: Real> {
    limits: Limits<T>,
    tan_tilt_max: T,
    sin_tilt_max: T,
    cos_tilt_max: T,
    /// 2·(1 − cos tilt_max): a setpoint with φd² + θd² within it is
    /// within the tilt limit ([`PreparedLimits::hold`]).
    tilt_circle: T,
}

impl<T: Real> PreparedLimits<T> {
    /// Prepares `limits`.
    pub fn new(limits: Limits<T>) -> Self {
        let (sin_tilt_max, cos_tilt_max) = math::sin_cos(limits.tilt_max);
        Self {
            tan_tilt_max: math::tan(limits.tilt_max),
            sin_tilt_max,
            cos_tilt_max,
            tilt_circle: (T::one() - cos_tilt_max) * lit(2.0),
            limits,
        }
    }

    /// A thrust u1 and attitude (φd, θd) that someone else commanded (an
    /// attitude setpoint given to the attitude loop) held to the limits,
    /// as [`PreparedLimits::robust`] holds the position loop's own:
    ///
    /// 1. u1 held in [thrust_min, thrust_max] (beyond the slack of
    ///    rounding, 64ε relative);
    /// 2. a tilt of the thrust axis acos(cosφd·cosθd) beyond tilt_max (and
    ///    the same slack) brought back to tilt_max, the direction of its lean kept: the
    ///    lean (cosφd·sinθd, sinφd) (along and across the heading) scaled
    ///    to length sin(tilt_max), the vertical cos(tilt_max), then
    ///    `φd = atan2(across, √(along² + cos²tilt_max))`,
    ///    `θd = atan2(along, cos tilt_max)`. (Past the limit the lean is
    ///    never zero: a zero lean is the level attitude.)
    ///
    /// φd² + θd² ≤ 2·(1 − cos tilt_max) bounds the tilt (cosφ·cosθ ≥
    /// (1 − φ²/2)(1 − θ²/2) ≥ 1 − (φ² + θ²)/2, both factors ≥ 0 there),
    /// so a setpoint inside that circle (34.5° of radius for a 35° limit),
    /// the common case, is passed on without a trigonometric call.
    #[inline(always)]
    pub fn hold(&self, thrust: T, roll: T, pitch: T) -> AttitudeCommand<T> {
        let limits = &self.limits;
        // A setpoint the position loop held itself sits on a limit to
        // within its rounding: it passes to the bit, so that two-rate use
        // flies as the one-rate step.
        let slack = T::one() + T::default_epsilon() * lit(HOLD_SLACK_ULPS);
        let held_thrust = if thrust > limits.thrust_max * slack {
            limits.thrust_max
        } else if thrust * slack < limits.thrust_min {
            limits.thrust_min
        } else {
            thrust
        };
        let mut cmd = AttitudeCommand {
            thrust: held_thrust,
            roll,
            pitch,
            tilt_limited: false,
            thrust_limited: held_thrust != thrust,
        };
        if roll * roll + pitch * pitch <= self.tilt_circle {
            return cmd;
        }
        let (s_phi, c_phi) = math::sin_cos(roll);
        let (s_theta, c_theta) = math::sin_cos(pitch);
        if c_phi * c_theta * slack >= self.cos_tilt_max {
            return cmd;
        }
        let (along, across) = (c_phi * s_theta, s_phi);
        let k = self.sin_tilt_max / math::sqrt(along * along + across * across);
        let (along, across, up) = (along * k, across * k, self.cos_tilt_max);
        cmd.roll = math::atan2(across, math::sqrt(along * along + up * up));
        cmd.pitch = math::atan2(along, up);
        cmd.tilt_limited = true;
        cmd
    }

    /// The limits.
    pub fn limits(&self) -> &Limits<T> {
        &self.limits
    }

    /// The exact inverse of uₓ, u_y with limits (the default of every
    /// controller). With `f = (uₓ, u_y, u_z)`:
    ///
    /// 1. u_z is held in [thrust_min, thrust_max];
    /// 2. the horizontal part h = (uₓ, u_y) is shortened, direction kept, to
    ///    ‖h‖ ≤ min(u_z·tan(tilt_max), √(thrust_max² − u_z²));
    /// 3. `u1 = ‖(h, u_z)‖`,
    ///    `φd = arcsin((sinψd·uₓ − cosψd·u_y)/u1)`, computed as
    ///    `atan2(sinψd·uₓ − cosψd·u_y, √((cosψd·uₓ + sinψd·u_y)² + u_z²))`
    ///    (the same angle, never outside the arcsin's domain),
    ///    `θd = atan2(cosψd·uₓ + sinψd·u_y, u_z)`.
    ///
    /// Then `cosφd·cosθd·u1 = u_z` and the uₓ, u_y of the model equal h
    /// exactly; the paper's `θd = arctan(·/(u1·cosφd))` does not (see
    /// [`as_printed`]).
    #[inline(always)]
    pub fn robust(&self, force: &Vector3<T>, yaw_d: T) -> AttitudeCommand<T> {
        let LimitedForce {
            h,
            uz,
            tilt_limited,
            thrust_limited,
        } = self.limited_force(force);
        let (s_psi, c_psi) = math::sin_cos(yaw_d);
        let across = s_psi * h.x - c_psi * h.y;
        let along = c_psi * h.x + s_psi * h.y;
        let tilt_plane = math::sqrt(along * along + uz * uz);
        AttitudeCommand {
            thrust: math::sqrt(h.norm_squared() + uz * uz),
            roll: math::atan2(across, tilt_plane),
            pitch: math::atan2(along, uz),
            tilt_limited,
            thrust_limited,
        }
    }
}

/// A force demand held to the limits (steps 1 and 2 of
/// [`PreparedLimits::robust`]): its horizontal part h and vertical part
/// u_z, and which limit acted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitedForce<T: Real> {
    /// The horizontal part (uₓ, u_y), shortened, direction kept (N).
    pub h: Vector2<T>,
    /// The vertical part, in [thrust_min, thrust_max] (N).
    pub uz: T,
    /// h was shortened to the tilt limit.
    pub tilt_limited: bool,
    /// u_z was held, or h shortened to the thrust limit.
    pub thrust_limited: bool,
}

impl<T: Real> PreparedLimits<T> {
    /// Steps 1 and 2 of [`PreparedLimits::robust`], every controller's
    /// rule for a force demand `force` = (uₓ, u_y, u_z): u_z held in
    /// [thrust_min, thrust_max], then h = (uₓ, u_y) shortened, direction
    /// kept, to ‖h‖ ≤ min(u_z·tan(tilt_max), √(thrust_max² − u_z²)).
    #[inline(always)]
    pub fn limited_force(&self, force: &Vector3<T>) -> LimitedForce<T> {
        let limits = &self.limits;
        let uz = select::clamp(force.z, limits.thrust_min, limits.thrust_max);
        let mut thrust_limited = uz != force.z;
        // The limit test in squares: the square roots are taken only when
        // h is shortened, off the common path.
        let tilt_room = uz * self.tan_tilt_max;
        let thrust_room_sq =
            select::max(limits.thrust_max * limits.thrust_max - uz * uz, T::zero());
        let tilt_room_sq = tilt_room * tilt_room;
        let h = Vector2::new(force.x, force.y);
        let norm_sq = h.norm_squared();
        let mut tilt_limited = false;
        let h = if norm_sq > select::min(tilt_room_sq, thrust_room_sq) {
            tilt_limited = tilt_room_sq <= thrust_room_sq;
            thrust_limited |= !tilt_limited;
            let h_max = select::min(tilt_room, math::sqrt(thrust_room_sq));
            h * (h_max / math::sqrt(norm_sq))
        } else {
            h
        };
        LimitedForce {
            h,
            uz,
            tilt_limited,
            thrust_limited,
        }
    }
}

/// The paper's formulas verbatim, without limits:
///
/// ```text
/// u1 = u_z/(cosφ·cosθ)                      (measured φ, θ)
/// φd = arcsin((sinψd·uₓ − cosψd·u_y)/u1)
/// θd = arctan((cosψd·uₓ + sinψd·u_y)/(u1·cosφd))
/// ```
///
/// The arcsin argument may leave [−1, 1] (NaN follows), and θd is not the
/// inverse of the model's uₓ, u_y: `(cosψ·uₓ + sinψ·u_y)/(u1·cosφ) = sinθ`,
/// not tanθ.
pub fn as_printed<T: Real>(force: &Vector3<T>, yaw_d: T, phi: T, theta: T) -> AttitudeCommand<T> {
    let thrust = force.z / (math::cos(phi) * math::cos(theta));
    let (s_psi, c_psi) = math::sin_cos(yaw_d);
    let roll = math::asin((s_psi * force.x - c_psi * force.y) / thrust);
    let pitch = math::atan((c_psi * force.x + s_psi * force.y) / (thrust * math::cos(roll)));
    AttitudeCommand {
        thrust,
        roll,
        pitch,
        tilt_limited: false,
        thrust_limited: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::plant::lateral_forces;

    fn limits() -> Limits<f64> {
        Limits::for_params(&Params::paper())
    }

    fn robust(force: &Vector3<f64>, yaw_d: f64, limits: &Limits<f64>) -> AttitudeCommand<f64> {
        PreparedLimits::new(*limits).robust(force, yaw_d)
    }

    /// The model's forces for the command: uₓ, u_y from [`lateral_forces`]
    /// and the vertical cosφ·cosθ·u1.
    fn realised(cmd: &AttitudeCommand<f64>, yaw: f64) -> Vector3<f64> {
        let att = Vector3::new(cmd.roll, cmd.pitch, yaw);
        let h = lateral_forces(&att, cmd.thrust);
        Vector3::new(h.x, h.y, cmd.roll.cos() * cmd.pitch.cos() * cmd.thrust)
    }

    #[test]
    fn robust_command_is_the_exact_inverse_inside_the_limits() {
        for (f, yaw) in [
            (Vector3::new(3.0, -2.0, 20.0), 0.3),
            (Vector3::new(-5.0, 4.0, 25.0), -1.2),
            (Vector3::new(0.0, 0.0, 19.62), 2.0),
        ] {
            let cmd = robust(&f, yaw, &limits());
            assert!(!cmd.tilt_limited && !cmd.thrust_limited);
            assert!((realised(&cmd, yaw) - f).norm() < 1e-12);
        }
    }

    #[test]
    fn robust_command_holds_the_tilt_and_keeps_the_direction() {
        let f = Vector3::new(400.0, -300.0, 20.0);
        let cmd = robust(&f, 0.4, &limits());
        assert!(cmd.tilt_limited);
        let r = realised(&cmd, 0.4);
        let tilt = (r.x.hypot(r.y)).atan2(r.z);
        assert!((tilt - limits().tilt_max).abs() < 1e-12);
        assert!((r.y.atan2(r.x) - f.y.atan2(f.x)).abs() < 1e-12);
        assert!((r.z - 20.0).abs() < 1e-12);
    }

    #[test]
    fn robust_command_holds_the_thrust_limits() {
        let l = limits();
        let up = robust(&Vector3::new(0.0, 0.0, 1e3), 0.0, &l);
        assert!(up.thrust_limited && (up.thrust - l.thrust_max).abs() < 1e-12);
        let down = robust(&Vector3::new(1.0, 0.0, -50.0), 0.0, &l);
        assert!(down.thrust_limited && down.thrust >= l.thrust_min);
        let near_max = robust(&Vector3::new(30.0, 0.0, 38.0), 0.0, &l);
        assert!(near_max.thrust <= l.thrust_max + 1e-12);
    }

    #[test]
    fn hold_keeps_a_setpoint_inside_the_limits_to_the_bit() {
        let limits = PreparedLimits::new(limits());
        for (thrust, roll, pitch) in [(19.62, 0.3, -0.2), (30.0, 0.6, 0.0), (5.0, -0.35, 0.25)] {
            let cmd = limits.hold(thrust, roll, pitch);
            assert_eq!((cmd.thrust, cmd.roll, cmd.pitch), (thrust, roll, pitch));
            assert!(!cmd.tilt_limited && !cmd.thrust_limited);
        }
    }

    #[test]
    fn hold_brings_thrust_and_tilt_back_keeping_the_lean() {
        let l = limits();
        let prepared = PreparedLimits::new(l);
        let high = prepared.hold(1e6, 0.0, 0.0);
        assert!(high.thrust_limited && high.thrust == l.thrust_max);
        let low = prepared.hold(1e-3, 0.0, 0.0);
        assert!(low.thrust_limited && low.thrust == l.thrust_min);
        for (roll, pitch) in [
            (0.5, 0.4),
            (-1.2, 0.1),
            (0.0, 1.4),
            (2.5, -2.9),
            (3.0, 0.0),
            (core::f64::consts::PI, 0.0),
        ] {
            let cmd = prepared.hold(20.0, roll, pitch);
            assert!(cmd.tilt_limited, "({roll}, {pitch})");
            let tilt = (cmd.roll.cos() * cmd.pitch.cos()).acos();
            assert!((tilt - l.tilt_max).abs() < 1e-12, "tilt {tilt}");
            // The lean's direction: (cosφ·sinθ, sinφ) before and after.
            let lean = |r: f64, p: f64| (r.cos() * p.sin()).atan2(r.sin());
            assert!((lean(cmd.roll, cmd.pitch) - lean(roll, pitch)).abs() < 1e-12);
        }
    }

    /// The paper's θd = arctan(·/(u1·cosφd)) with u1 = u_z/(cosφ·cosθ)
    /// inverts sinθ, not tanθ: once the vehicle flies at the exact pitch,
    /// the printed formula asks for another one and the realised uₓ misses
    /// the demand.
    #[test]
    fn printed_pitch_formula_is_not_the_inverse() {
        let f = Vector3::new(8.0, 0.0, 19.62);
        let exact = robust(&f, 0.0, &limits());
        let printed = as_printed(&f, 0.0, 0.0, exact.pitch);
        assert!((printed.pitch - exact.pitch).abs() > 0.01);
        let realised_x = printed.pitch.sin() * printed.roll.cos() * printed.thrust;
        assert!((realised_x - f.x).abs() > 0.1);
    }
}
