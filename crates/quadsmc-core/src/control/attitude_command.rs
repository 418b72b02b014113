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
        check.positive("tilt_max", self.tilt_max)?;
        check.below("tilt_max", self.tilt_max, core::f64::consts::FRAC_PI_2)?;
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

/// [`Limits`] made ready for the control step: tan(tilt_max) is computed
/// once here rather than at every step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedLimits<T: Real> {
    limits: Limits<T>,
    tan_tilt_max: T,
}

impl<T: Real> PreparedLimits<T> {
    /// Prepares `limits`.
    pub fn new(limits: Limits<T>) -> Self {
        Self {
            tan_tilt_max: math::tan(limits.tilt_max),
            limits,
        }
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
