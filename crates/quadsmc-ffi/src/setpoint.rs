//! What the loops track: [`qs_reference`], the trajectory's setpoint the
//! position loop (or the one-rate step) takes, and
//! [`qs_attitude_setpoint`], what the position loop hands the attitude
//! loop in two-rate use.

use nalgebra::Vector3;
use quadsmc_core::{AttitudeSetpoint, Reference};

use crate::error::Failure;
use crate::output::{flags, limit_bits, QS_LIMIT_ALL};
use crate::status::qs_status;
use crate::usable;

/// The trajectory's setpoint at one instant (SI units, inertial frame with
/// z up): position with four derivatives, yaw with two derivatives. Every
/// number must be finite with magnitude ≤ `QS_MAX_INPUT_MAGNITUDE`. The
/// sliding-mode kinds read position to acceleration; `QS_KIND_SE3` reads
/// the jerk too (its desired body rates); leave what a kind does not read
/// zero.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_reference {
    /// Desired position [x, y, z] (m).
    pub pos: [f32; 3],
    /// Desired velocity (m/s).
    pub vel: [f32; 3],
    /// Desired acceleration (m/s²), the feed-forward.
    pub acc: [f32; 3],
    /// Desired jerk (m/s³): the geometric controller's rate feed-forward.
    pub jerk: [f32; 3],
    /// Desired snap (m/s⁴).
    pub snap: [f32; 3],
    /// Desired yaw ψd (rad), any angle (the yaw error is wrapped).
    pub yaw: f32,
    /// ψ̇d (rad/s).
    pub yaw_rate: f32,
    /// ψ̈d (rad/s²).
    pub yaw_acc: f32,
}

impl qs_reference {
    /// The core's reference, or the `QS_INVALID_INPUT` failure of the
    /// first unusable field.
    pub fn to_core(&self) -> Result<Reference<f32>, Failure> {
        let arg = c"reference";
        usable::array(arg, c"pos", &self.pos)?;
        usable::array(arg, c"vel", &self.vel)?;
        usable::array(arg, c"acc", &self.acc)?;
        usable::array(arg, c"jerk", &self.jerk)?;
        usable::array(arg, c"snap", &self.snap)?;
        usable::scalar(arg, c"yaw", self.yaw)?;
        usable::scalar(arg, c"yaw_rate", self.yaw_rate)?;
        usable::scalar(arg, c"yaw_acc", self.yaw_acc)?;
        Ok(self.core())
    }

    /// The core's reference, unchecked: the steps' fast path, where the
    /// core's step checks every number of it.
    #[inline(always)]
    pub fn core(&self) -> Reference<f32> {
        Reference {
            pos: Vector3::from(self.pos),
            vel: Vector3::from(self.vel),
            acc: Vector3::from(self.acc),
            jerk: Vector3::from(self.jerk),
            snap: Vector3::from(self.snap),
            yaw: self.yaw,
            yaw_rate: self.yaw_rate,
            yaw_acc: self.yaw_acc,
        }
    }
}

/// What `qs_position_step` hands `qs_attitude_step`: the collective thrust
/// and the attitude to hold, with the yaw reference's derivatives. Hold
/// the last one between position steps and pass it, unchanged, to every
/// attitude step.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_attitude_setpoint {
    /// Collective thrust u1 (N), along the body z axis; > 0 (a setpoint
    /// `qs_position_step` never wrote, all zeros, is refused with
    /// `QS_INVALID_INPUT`). In the robust mode the attitude step holds it
    /// in [`thrust_min`, `thrust_max`] and the tilt of `attitude` to
    /// `tilt_max`, as the position step holds its own, and sets
    /// `QS_LIMIT_THRUST` / `QS_LIMIT_TILT` when it did.
    pub thrust: f32,
    /// Desired attitude [φd, θd, ψd] (rad), before the roll/pitch command
    /// filter.
    pub attitude: [f32; 3],
    /// ψ̇d (rad/s).
    pub yaw_rate: f32,
    /// ψ̈d (rad/s²).
    pub yaw_acc: f32,
    /// Position sliding surfaces (or backstepping errors) [s_x, s_y, s_z],
    /// for logging; passed through to the attitude step's output.
    pub s_pos: [f32; 3],
    /// `QS_LIMIT_*` bits of the position loop: tilt, thrust, adaptation
    /// frozen, invalid input. The attitude step carries them into its
    /// output.
    pub limits: u32,
}

impl qs_attitude_setpoint {
    /// The C struct of a core setpoint.
    pub fn from_core(sp: &AttitudeSetpoint<f32>) -> Self {
        Self {
            thrust: sp.thrust,
            attitude: sp.attitude.into(),
            yaw_rate: sp.yaw_rate,
            yaw_acc: sp.yaw_acc,
            s_pos: sp.s_pos.into(),
            limits: limit_bits(&sp.limits),
        }
    }

    /// The core's setpoint: `QS_INVALID_ARGUMENT` for bits that are not a
    /// `QS_LIMIT_*`, `QS_INVALID_INPUT` for an unusable number.
    pub fn to_core(&self) -> Result<AttitudeSetpoint<f32>, Failure> {
        let arg = c"setpoint";
        if !self.known_limits() {
            return Err(Failure::field(
                qs_status::QS_INVALID_ARGUMENT,
                arg,
                c"limits",
                -1,
                self.limits as f32,
                c"holds bits that are not QS_LIMIT_* flags",
            ));
        }
        usable::scalar(arg, c"thrust", self.thrust)?;
        // NaN was refused above.
        if self.thrust <= 0.0 {
            return Err(Failure::field(
                qs_status::QS_INVALID_INPUT,
                arg,
                c"thrust",
                -1,
                self.thrust,
                c"must be > 0 (a setpoint qs_position_step never wrote is all zeros)",
            ));
        }
        usable::array(arg, c"attitude", &self.attitude)?;
        usable::scalar(arg, c"yaw_rate", self.yaw_rate)?;
        usable::scalar(arg, c"yaw_acc", self.yaw_acc)?;
        usable::array(arg, c"s_pos", &self.s_pos)?;
        Ok(self.core())
    }

    /// Whether every bit of `limits` is a `QS_LIMIT_*` (the steps' fast
    /// path; the core's attitude step checks the numbers it reads).
    #[inline(always)]
    pub fn known_limits(&self) -> bool {
        self.limits & !QS_LIMIT_ALL == 0
    }

    /// The core's setpoint, unchecked: the steps' fast path.
    #[inline(always)]
    pub fn core(&self) -> AttitudeSetpoint<f32> {
        AttitudeSetpoint {
            thrust: self.thrust,
            attitude: Vector3::from(self.attitude),
            yaw_rate: self.yaw_rate,
            yaw_acc: self.yaw_acc,
            s_pos: Vector3::from(self.s_pos),
            limits: flags(self.limits),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_setpoint_round_trips_and_unknown_bits_are_refused() {
        let core = AttitudeSetpoint::safe(19.62_f32, 0.3);
        let c = qs_attitude_setpoint::from_core(&core);
        assert_eq!(c.to_core().ok(), Some(core));
        let mut bad = c;
        bad.limits |= 1 << 31;
        assert_eq!(
            bad.to_core().err().map(|f| f.status),
            Some(qs_status::QS_INVALID_ARGUMENT)
        );
    }

    #[test]
    fn a_setpoint_never_written_is_refused() {
        let zeroed = qs_attitude_setpoint {
            thrust: 0.0,
            attitude: [0.0; 3],
            yaw_rate: 0.0,
            yaw_acc: 0.0,
            s_pos: [0.0; 3],
            limits: 0,
        };
        let failure = zeroed.to_core().err();
        assert_eq!(failure.map(|f| f.status), Some(qs_status::QS_INVALID_INPUT));
        assert_eq!(failure.map(|f| f.detail.value), Some(0.0));
    }
}
