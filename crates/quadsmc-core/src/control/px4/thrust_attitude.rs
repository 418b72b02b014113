//! PX4's attitude setpoint from a thrust vector and a yaw
//! (`ControlMath::thrustToAttitude`, `ControlMath::bodyzToAttitude` in
//! `src/modules/mc_pos_control/PositionControl/ControlMath.cpp`), in our
//! frame (z up, body z along the thrust). The construction is the same in
//! both frames: it only asks for a right-handed triad.
//!
//! ```text
//! b_z = t/‖t‖ (up when ‖t‖² < ε)
//! y_C = (−sinψ_d, cosψ_d, 0)         the heading's left axis
//! b_x = y_C × b_z / ‖·‖              (−b_x when b_z points down; (0, 0, 1) when b_z is horizontal)
//! b_y = b_z × b_x,   R_d = [b_x b_y b_z],   q_d = q(R_d)
//! ```

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::math;
use crate::real::{lit, Real};

/// q_d, the attitude whose body z axis is along the thrust vector `t`
/// and whose heading is `yaw` (rad).
pub fn bodyz_to_attitude<T: Real>(t: &Vector3<T>, yaw: T) -> UnitQuaternion<T> {
    let body_z = if t.norm_squared() < T::default_epsilon() {
        Vector3::z()
    } else {
        t.normalize()
    };
    let (s, c) = math::sin_cos(yaw);
    let y_c = Vector3::new(-s, c, T::zero());
    let mut body_x = y_c.cross(&body_z);
    if body_z.z < T::zero() {
        body_x = -body_x;
    }
    if body_z.z.abs() < lit(1e-6) {
        body_x = Vector3::z();
    }
    let body_x = body_x.normalize();
    let body_y = body_z.cross(&body_x);
    let r = Matrix3::from_columns(&[body_x, body_y, body_z]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r))
}
