//! From the position loop's force demand (uₓ, u_y, u_z) to the total thrust
//! u1 and the desired roll φd and pitch θd, with the tilt and thrust limits
//! shared by every controller of the crate.

use nalgebra::{Vector2, Vector3};

use crate::params::Params;
use crate::{lit, Real};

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

/// The exact inverse of uₓ, u_y with limits (the default of every
/// controller). With `f = (uₓ, u_y, u_z)`:
///
/// 1. u_z is held in [thrust_min, thrust_max];
/// 2. the horizontal part h = (uₓ, u_y) is shortened, direction kept, to
///    ‖h‖ ≤ min(u_z·tan(tilt_max), √(thrust_max² − u_z²));
/// 3. `u1 = ‖(h, u_z)‖`,
///    `φd = arcsin((sinψd·uₓ − cosψd·u_y)/u1)`,
///    `θd = atan2(cosψd·uₓ + sinψd·u_y, u_z)`.
///
/// Then `cosφd·cosθd·u1 = u_z` and the uₓ, u_y of the model equal h
/// exactly; the paper's `θd = arctan(·/(u1·cosφd))` does not (see
/// [`as_printed`]).
pub fn robust<T: Real>(force: &Vector3<T>, yaw_d: T, limits: &Limits<T>) -> AttitudeCommand<T> {
    let uz = force.z.clamp(limits.thrust_min, limits.thrust_max);
    let mut thrust_limited = uz != force.z;
    let tilt_room = uz * limits.tilt_max.tan();
    let thrust_room = (limits.thrust_max * limits.thrust_max - uz * uz)
        .max(T::zero())
        .sqrt();
    let h_max = tilt_room.min(thrust_room);
    let h = Vector2::new(force.x, force.y);
    let norm = h.norm();
    let mut tilt_limited = false;
    let h = if norm > h_max {
        tilt_limited = tilt_room <= thrust_room;
        thrust_limited |= thrust_room < tilt_room;
        h * (h_max / norm)
    } else {
        h
    };
    let thrust = (h.norm_squared() + uz * uz).sqrt();
    let (s_psi, c_psi) = yaw_d.sin_cos();
    let roll = ((s_psi * h.x - c_psi * h.y) / thrust)
        .clamp(-T::one(), T::one())
        .asin();
    let pitch = (c_psi * h.x + s_psi * h.y).atan2(uz);
    AttitudeCommand {
        thrust,
        roll,
        pitch,
        tilt_limited,
        thrust_limited,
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
    let thrust = force.z / (phi.cos() * theta.cos());
    let (s_psi, c_psi) = yaw_d.sin_cos();
    let roll = ((s_psi * force.x - c_psi * force.y) / thrust).asin();
    let pitch = ((c_psi * force.x + s_psi * force.y) / (thrust * roll.cos())).atan();
    AttitudeCommand {
        thrust,
        roll,
        pitch,
        tilt_limited: false,
        thrust_limited: false,
    }
}
