//! What a step measures, as firmware has it: [`qs_measurement`], with the
//! attitude as a unit quaternion or as Euler angles and the gyro's body
//! rates, checked and converted into the core's `Measurement` (whose laws
//! use Euler-angle rates).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use quadsmc_core::control::measurement::{euler_angles, wrapped};
use quadsmc_core::{math, Measurement};

use crate::error::Failure;
use crate::status::qs_status;
use crate::usable::{self, in_range};

/// Which attitude field of a `qs_measurement` holds the attitude: one of
/// `QS_ATTITUDE_*`.
#[allow(non_camel_case_types)]
pub type qs_attitude = u32;
/// `quaternion` holds it (`euler` is ignored).
pub const QS_ATTITUDE_QUATERNION: qs_attitude = 0;
/// `euler` holds it (`quaternion` is ignored).
pub const QS_ATTITUDE_EULER: qs_attitude = 1;

/// How far from 1 the norm of a measured quaternion may be: within it the
/// quaternion is normalised, beyond it the step refuses it
/// (`QS_INVALID_INPUT`).
#[allow(clippy::unnecessary_cast)] // written so for cbindgen: `(float)1.0e-3` in C
pub const QS_QUATERNION_TOLERANCE: f32 = 1.0e-3 as f32;

/// One measurement of the vehicle (SI units). Frames: inertial with z up
/// (x, y horizontal, e.g. east-north-up); body x forward, y left, z up.
/// A north-east-down / forward-right-down stack converts first: position
/// and velocity (x, y, z)_NED → (y, x, −z) in east-north-up; body rates
/// (p, q, r)_FRD → (p, −q, −r); Euler angles (φ, θ, ψ)_NED → (φ, −θ,
/// π/2 − ψ).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_measurement {
    /// Position [x, y, z] (m), inertial frame.
    pub pos: [f32; 3],
    /// Velocity [ẋ, ẏ, ż] (m/s), inertial frame.
    pub vel: [f32; 3],
    /// Which of `quaternion` and `euler` holds the attitude: a
    /// `QS_ATTITUDE_*` (any other value is `QS_INVALID_ARGUMENT`).
    pub attitude: qs_attitude,
    /// The attitude as a unit quaternion [w, x, y, z] (scalar first), the
    /// rotation from the body to the inertial frame; its norm within
    /// `QS_QUATERNION_TOLERANCE` of 1.
    pub quaternion: [f32; 4],
    /// The attitude as Euler angles [φ, θ, ψ] (rad), roll-pitch-yaw with
    /// R = R_z(ψ)·R_y(θ)·R_x(φ), body to inertial; any turn: each is
    /// wrapped to (−π, π] (2π − 0.05 is −0.05), so that every form of one
    /// attitude gives the same torques.
    pub euler: [f32; 3],
    /// The gyro's body rates ω = [p, q, r] (rad/s), body frame. The core
    /// converts them to Euler-angle rates, Θ̇ = W(φ, θ)·ω, which grow as
    /// 1/cos θ: near θ = ±90° they leave the usable range.
    pub body_rates: [f32; 3],
}

impl qs_measurement {
    /// The core's measurement, or the failure of the first unusable field:
    /// `QS_INVALID_ARGUMENT` for an unknown attitude form,
    /// `QS_INVALID_INPUT` for a number out of range, a quaternion off
    /// unit norm, or Euler-angle rates out of range.
    pub fn to_core(&self) -> Result<Measurement<f32>, Failure> {
        let arg = c"measurement";
        usable::array(arg, c"pos", &self.pos)?;
        usable::array(arg, c"vel", &self.vel)?;
        let att = self.angles()?;
        usable::array(arg, c"body_rates", &self.body_rates)?;
        let m = self.core(att);
        if let Some(i) = m.euler_rates.iter().position(|r| !in_range(*r)) {
            return Err(Failure::field(
                qs_status::QS_INVALID_INPUT,
                arg,
                c"body_rates",
                i32::try_from(i).unwrap_or(-1),
                m.euler_rates.get(i).copied().unwrap_or(f32::NAN),
                c"give this Euler-angle rate (the value; index 0 roll, 1 pitch, 2 yaw) beyond QS_MAX_INPUT_MAGNITUDE: the rates grow as 1/cos(pitch)",
            ));
        }
        Ok(m)
    }

    /// The Euler angles [φ, θ, ψ] of the attitude field in use.
    fn angles(&self) -> Result<Vector3<f32>, Failure> {
        let arg = c"measurement";
        match self.attitude {
            QS_ATTITUDE_EULER => {
                usable::array(arg, c"euler", &self.euler)?;
                Ok(Vector3::from(self.euler))
            }
            QS_ATTITUDE_QUATERNION => {
                usable::array(arg, c"quaternion", &self.quaternion)?;
                quaternion_angles(self.quaternion).map_err(|norm| {
                    Failure::field(
                        qs_status::QS_INVALID_INPUT,
                        arg,
                        c"quaternion",
                        -1,
                        norm,
                        c"must have unit norm within QS_QUATERNION_TOLERANCE (the value is its norm)",
                    )
                })
            }
            other => Err(Failure::field(
                qs_status::QS_INVALID_ARGUMENT,
                arg,
                c"attitude",
                -1,
                other as f32,
                c"must be QS_ATTITUDE_QUATERNION or QS_ATTITUDE_EULER",
            )),
        }
    }

    /// The Euler angles on the steps' fast path, without the named
    /// checks: `None` when the attitude form is unknown or the quaternion
    /// off unit norm (what the core cannot see once converted). The angles
    /// are for the core's step to check.
    #[inline(always)]
    pub fn try_angles(&self) -> Option<Vector3<f32>> {
        match self.attitude {
            QS_ATTITUDE_EULER => Some(Vector3::from(self.euler)),
            QS_ATTITUDE_QUATERNION => quaternion_angles(self.quaternion).ok(),
            _ => None,
        }
    }

    /// The core's measurement with the attitude `att` (from
    /// [`qs_measurement::try_angles`]), unchecked: the steps' fast path,
    /// which checks the body rates; the core's step checks the rest.
    #[inline(always)]
    pub fn core(&self, att: Vector3<f32>) -> Measurement<f32> {
        Measurement::from_body_rates(
            Vector3::from(self.pos),
            Vector3::from(self.vel),
            att,
            Vector3::from(self.body_rates),
        )
    }

    /// The measured yaw ψ (rad) in (−π, π], or 0 when the attitude is not
    /// usable: the heading the safe setpoint holds.
    pub fn yaw(&self) -> f32 {
        self.angles().map_or(0.0, |att| wrapped(&att).z)
    }
}

/// The Euler angles of a quaternion [w, x, y, z] whose norm is within
/// `QS_QUATERNION_TOLERANCE` of 1 (normalised first), or its norm (NaN
/// or ∞ for a non-finite component, which fail the test as well).
#[inline(always)]
fn quaternion_angles([w, x, y, z]: [f32; 4]) -> Result<Vector3<f32>, f32> {
    let norm = math::sqrt(w * w + x * x + y * y + z * z);
    if (norm - 1.0).abs() <= QS_QUATERNION_TOLERANCE {
        let q = Quaternion::new(w, x, y, z) / norm;
        Ok(euler_angles(&UnitQuaternion::new_unchecked(q)))
    } else {
        Err(norm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn level() -> qs_measurement {
        qs_measurement {
            pos: [1.0, 2.0, 3.0],
            vel: [0.1, 0.2, 0.3],
            attitude: QS_ATTITUDE_QUATERNION,
            quaternion: [1.0, 0.0, 0.0, 0.0],
            euler: [f32::NAN; 3],
            body_rates: [0.0; 3],
        }
    }

    #[test]
    fn a_quaternion_and_its_euler_angles_measure_alike() {
        let (phi, theta, psi) = (0.1_f32, -0.2_f32, 0.7_f32);
        let q = UnitQuaternion::from_euler_angles(phi, theta, psi);
        let mut by_q = level();
        by_q.quaternion = [q.w, q.i, q.j, q.k];
        by_q.body_rates = [0.3, -0.1, 0.2];
        let mut by_euler = by_q;
        by_euler.attitude = QS_ATTITUDE_EULER;
        by_euler.euler = [phi, theta, psi];
        by_euler.quaternion = [f32::NAN; 4];
        let (a, b) = (by_q.to_core(), by_euler.to_core());
        assert!(a.is_ok() && b.is_ok());
        if let (Ok(a), Ok(b)) = (a, b) {
            assert!((a.att - b.att).norm() < 1e-6, "{} vs {}", a.att, b.att);
            assert!((a.euler_rates - b.euler_rates).norm() < 1e-6);
        }
        assert!((by_q.yaw() - psi).abs() < 1e-6);
    }

    #[test]
    fn unusable_fields_are_named() {
        let mut m = level();
        m.quaternion = [1.01, 0.0, 0.0, 0.0];
        let failure = m.to_core().err();
        assert_eq!(failure.map(|f| f.status), Some(qs_status::QS_INVALID_INPUT));
        assert_eq!(m.yaw(), 0.0);
        let mut m = level();
        m.vel[2] = f32::NAN;
        assert_eq!(m.to_core().err().map(|f| f.detail.index), Some(2));
        let mut m = level();
        m.attitude = 7;
        let failure = m.to_core().err();
        assert_eq!(
            failure.map(|f| f.status),
            Some(qs_status::QS_INVALID_ARGUMENT)
        );
        let mut m = level();
        m.attitude = QS_ATTITUDE_EULER;
        m.euler = [0.0, core::f32::consts::FRAC_PI_2, 0.0];
        m.body_rates = [0.0, 0.0, 1.0];
        assert!(m.to_core().is_err());
        // Large body rates at a moderate attitude: the Euler rate named.
        let mut m = level();
        m.attitude = QS_ATTITUDE_EULER;
        m.euler = [core::f32::consts::FRAC_PI_4, 0.0, 0.0];
        m.body_rates = [0.0, 1e6, 1e6];
        let failure = m.to_core().err();
        assert_eq!(failure.map(|f| f.detail.index), Some(2));
        assert!(failure.is_some_and(|f| f.detail.value > 1.4e6));
    }

    #[test]
    fn angles_a_turn_off_measure_as_the_wrapped_ones() {
        let mut inside = level();
        inside.attitude = QS_ATTITUDE_EULER;
        inside.euler = [-0.05, 0.1, 3.0];
        inside.body_rates = [0.2, -0.1, 0.3];
        let mut turned = inside;
        let tau = core::f32::consts::TAU;
        turned.euler = [tau - 0.05, 0.1 - tau, 3.0 + tau];
        let (a, b) = (inside.to_core(), turned.to_core());
        assert!(a.is_ok() && b.is_ok());
        if let (Ok(a), Ok(b)) = (a, b) {
            assert!((a.att - b.att).norm() < 1e-5, "{} vs {}", a.att, b.att);
            assert!((a.euler_rates - b.euler_rates).norm() < 1e-5);
        }
        assert!((turned.yaw() - inside.yaw()).abs() < 1e-5);
    }
}
