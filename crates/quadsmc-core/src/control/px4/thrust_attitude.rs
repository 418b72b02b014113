//! PX4's attitude setpoint from a thrust vector and a yaw
//! (`ControlMath::thrustToAttitude`, `ControlMath::bodyzToAttitude` in
//! `src/modules/mc_pos_control/PositionControl/ControlMath.cpp`), in our
//! frame (z up, body z along the thrust). PX4 builds the rotation column
//! by column:
//!
//! ```text
//! b_z = t/‖t‖ (up when ‖t‖² < ε)
//! y_C = (−sinψ_d, cosψ_d, 0)         the heading's left axis
//! b_x = y_C × b_z / ‖·‖,   b_y = b_z × b_x,   R_d = [b_x b_y b_z]
//! ```
//!
//! For b_z above the horizon (b_z,z > 0) this R_d is the ZYX attitude
//! R_z(ψ_d)·R_y(θ_d)·R_x(φ_d) with the same body z: b_x is the unit vector
//! ⟂ y_C and ⟂ b_z, as R_z(ψ)·R_y(θ)·x̂ is. Since R_d·ẑ = R_z(ψ_d)·(sinθ·cosφ,
//! −sinφ, cosθ·cosφ), its roll and pitch follow from t turned back by the
//! heading, v = R_z(−ψ_d)·t, with no normalization:
//!
//! ```text
//! θ_d = atan2(v_x, v_z),   φ_d = atan2(−v_y, √(v_x² + v_z²))
//! ```
//!
//! (t = 0 gives the level attitude, PX4's "up"). PX4's thrust vector is
//! always above the horizon: its tilt is held below 90° and the thrust
//! limits keep t_z > 0 (`MPC_THR_XY_MARG` < `MPC_THR_MAX`,
//! [`crate::control::px4::Px4Gains::validate`]). PX4's column-by-column
//! construction is kept in `tests/px4.rs`, which checks this form against it.

use nalgebra::{Vector2, Vector3};

use crate::math;
use crate::real::Real;

/// [φ_d, θ_d], the roll and pitch of the attitude whose body z axis is
/// along the thrust vector `t` (inertial, z up, t_z ≥ 0) and whose
/// heading is `yaw` (rad).
pub fn thrust_to_roll_pitch<T: Real>(t: &Vector3<T>, yaw: T) -> Vector2<T> {
    let (s, c) = math::sin_cos(yaw);
    let v_x = c * t.x + s * t.y;
    let v_y = c * t.y - s * t.x;
    let pitch = math::atan2(v_x, t.z);
    let roll = math::atan2(-v_y, math::sqrt(v_x * v_x + t.z * t.z));
    Vector2::new(roll, pitch)
}
