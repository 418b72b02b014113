//! What a controller measures, in the form firmware has it: position and
//! velocity from the estimator, attitude as Euler angles or a unit
//! quaternion, and body rates from the gyro. The paper's laws are written
//! in Euler-angle rates; the conversion is made once, here, and every
//! Euler angle is wrapped to (−π, π] once, here, so that every form of one
//! attitude (a quaternion, angles in [0, 2π), angles a turn off) gives the
//! controllers the same measurement. The laws written on rotations (the
//! geometric controller, [`crate::control::se3`]) read the body rates and
//! the attitude as a rotation ([`Measurement::rotation`]): the caller's
//! quaternion when it gave one, kept as given, else the matrix of the
//! angles.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::control::inputs::in_range;
use crate::control::rotation;
use crate::math;
use crate::real::wrap_angle;
use crate::real::{lit, Real};
use crate::state::State;

/// One measurement of the vehicle (SI units, inertial frame with z up,
/// Euler angles roll-pitch-yaw, R = R_z(ψ)·R_y(θ)·R_x(φ) as in the plant).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Measurement<T: Real> {
    /// Position ξ = [x, y, z] (m).
    pub pos: Vector3<T>,
    /// Velocity [ẋ, ẏ, ż] (m/s), inertial frame.
    pub vel: Vector3<T>,
    /// Euler angles Θ = [φ, θ, ψ] (rad), each in (−π, π] as the
    /// constructors leave them ([`wrapped`]).
    pub att: Vector3<T>,
    /// Euler-angle rates [φ̇, θ̇, ψ̇] (rad/s), the rates the laws use
    /// ([`euler_rates`] of the gyro's body rates).
    pub euler_rates: Vector3<T>,
    /// Body rates ω = [p, q, r] (rad/s, body frame): the gyro's as given,
    /// or [`body_rates`] of a state's Euler-angle rates
    /// ([`Measurement::from_state`]).
    pub body_rates: Vector3<T>,
    /// The attitude quaternion (body to inertial) when the caller gave
    /// one ([`Measurement::from_quaternion`]), kept as given; `None` when
    /// the attitude came as angles. Read through [`Measurement::rotation`].
    pub quaternion: Option<UnitQuaternion<T>>,
}

impl<T: Real> Measurement<T> {
    /// From Euler angles (any turn: [`wrapped`]) and the gyro's body rates
    /// ω = [p, q, r] (rad/s, body frame), converted by [`euler_rates`].
    pub fn from_body_rates(
        pos: Vector3<T>,
        vel: Vector3<T>,
        att: Vector3<T>,
        body_rates: Vector3<T>,
    ) -> Self {
        let att = wrapped(&att);
        Self {
            pos,
            vel,
            att,
            euler_rates: euler_rates(&att, &body_rates),
            body_rates,
            quaternion: None,
        }
    }

    /// From a unit quaternion (body to inertial frame) and the gyro's body
    /// rates ω = [p, q, r] (rad/s); the angles by [`euler_angles`], the
    /// quaternion kept.
    pub fn from_quaternion(
        pos: Vector3<T>,
        vel: Vector3<T>,
        attitude: &UnitQuaternion<T>,
        body_rates: Vector3<T>,
    ) -> Self {
        Self {
            quaternion: Some(*attitude),
            ..Self::from_body_rates(pos, vel, euler_angles(attitude), body_rates)
        }
    }

    /// From a state of the paper's model, whose rates are already
    /// Euler-angle rates (a simulator's exact measurement); the angles
    /// [`wrapped`], the body rates by [`body_rates`].
    pub fn from_state(state: &State<T>) -> Self {
        let att = wrapped(&state.att);
        Self {
            pos: state.pos,
            vel: state.vel,
            att,
            euler_rates: state.rate,
            body_rates: body_rates(&att, &state.rate),
            quaternion: None,
        }
    }

    /// The attitude as a rotation matrix R (body to inertial): of the
    /// quaternion when there is one, else of the angles
    /// ([`rotation::from_euler`]).
    pub fn rotation(&self) -> Matrix3<T> {
        match &self.quaternion {
            Some(q) => rotation::from_quaternion(q),
            None => rotation::from_euler(&self.att),
        }
    }

    /// Whether what [`Measurement::rotation`] and the body rates are made
    /// of is finite and in range ([`crate::control::inputs`]).
    pub(crate) fn rotation_usable(&self) -> bool {
        let q_ok = match &self.quaternion {
            Some(q) => in_range(q.w) & in_range(q.i) & in_range(q.j) & in_range(q.k),
            None => true,
        };
        q_ok & in_range(self.att.x)
            & in_range(self.att.y)
            & in_range(self.att.z)
            & in_range(self.body_rates.x)
            & in_range(self.body_rates.y)
            & in_range(self.body_rates.z)
    }
}

/// Each Euler angle wrapped to (−π, π] ([`wrap_angle`]): φ = 2π − 0.05
/// is the roll of −0.05 rad, and gets its torques. An angle already inside
/// is kept to the bit; one beyond
/// [`crate::control::inputs::MAX_INPUT_MAGNITUDE`] (or NaN, ±∞) is
/// kept as given, for the step to refuse.
#[inline(always)]
pub fn wrapped<T: Real>(att: &Vector3<T>) -> Vector3<T> {
    Vector3::new(wrapped_one(att.x), wrapped_one(att.y), wrapped_one(att.z))
}

/// One angle of [`wrapped`].
#[inline(always)]
fn wrapped_one<T: Real>(a: T) -> T {
    if in_range(a) {
        wrap_angle(a)
    } else {
        a
    }
}

/// Body rates ω = [p, q, r] to Euler-angle rates, Θ̇ = W(φ, θ)·ω:
///
/// ```text
/// φ̇ = p + sinφ·tanθ·q + cosφ·tanθ·r
/// θ̇ =      cosφ·q     − sinφ·r
/// ψ̇ =     (sinφ·q     + cosφ·r)/cosθ
/// ```
///
/// W is singular at θ = ±90°, where the Euler angles themselves are: near
/// it φ̇ and ψ̇ grow as 1/cosθ, and once they pass
/// [`crate::control::inputs::MAX_INPUT_MAGNITUDE`] a controller given
/// them returns its safe output.
pub fn euler_rates<T: Real>(att: &Vector3<T>, body_rates: &Vector3<T>) -> Vector3<T> {
    let (s_phi, c_phi) = math::sin_cos(att.x);
    let (s_theta, c_theta) = math::sin_cos(att.y);
    let (p, q, r) = (body_rates.x, body_rates.y, body_rates.z);
    let along = s_phi * q + c_phi * r;
    Vector3::new(
        p + along * s_theta / c_theta,
        c_phi * q - s_phi * r,
        along / c_theta,
    )
}

/// The inverse of [`euler_rates`], ω = W⁻¹(φ, θ)·Θ̇:
///
/// ```text
/// p = φ̇ − sinθ·ψ̇
/// q = cosφ·θ̇ + sinφ·cosθ·ψ̇
/// r = −sinφ·θ̇ + cosφ·cosθ·ψ̇
/// ```
pub fn body_rates<T: Real>(att: &Vector3<T>, euler_rates: &Vector3<T>) -> Vector3<T> {
    let (s_phi, c_phi) = math::sin_cos(att.x);
    let (s_theta, c_theta) = math::sin_cos(att.y);
    let (dphi, dtheta, dpsi) = (euler_rates.x, euler_rates.y, euler_rates.z);
    Vector3::new(
        dphi - s_theta * dpsi,
        c_phi * dtheta + s_phi * c_theta * dpsi,
        -s_phi * dtheta + c_phi * c_theta * dpsi,
    )
}

/// Roll, pitch and yaw [φ, θ, ψ] of a unit quaternion q = w + xi + yj + zk
/// (R = R_z(ψ)·R_y(θ)·R_x(φ)):
///
/// ```text
/// φ = atan2(2(wx + yz), 1 − 2(x² + y²))
/// θ = atan2(2(wy − zx), ‖(2(wx + yz), 1 − 2(x² + y²))‖)   (= asin(2(wy − zx)))
/// ψ = atan2(2(wz + xy), 1 − 2(y² + z²))
/// ```
///
/// θ from atan2 with cosθ taken from the roll terms stays accurate near
/// ±90°, where asin loses digits as ε/cosθ.
pub fn euler_angles<T: Real>(q: &UnitQuaternion<T>) -> Vector3<T> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let two: T = lit(2.0);
    let one = T::one();
    let (roll_sin, roll_cos) = (two * (w * x + y * z), one - two * (x * x + y * y));
    let cos_theta = math::sqrt(roll_sin * roll_sin + roll_cos * roll_cos);
    Vector3::new(
        math::atan2(roll_sin, roll_cos),
        math::atan2(two * (w * y - z * x), cos_theta),
        math::atan2(two * (w * z + x * y), one - two * (y * y + z * z)),
    )
}
