//! PX4's multicopter parameters that shape its cascade, under PX4's own
//! names (lower case) and in PX4's own units (normalized thrust, degrees,
//! deg/s, Hz), with PX4's defaults. Sources, PX4-Autopilot `main`:
//!
//! - `src/modules/mc_pos_control/multicopter_position_control_gain_params.yaml`
//!   (`MPC_XY_P`, `MPC_Z_P`, `MPC_*_VEL_{P,I,D}_ACC`);
//! - `…/multicopter_position_control_limits_params.yaml` (`MPC_XY_VEL_MAX`,
//!   `MPC_Z_VEL_MAX_UP/DN`, `MPC_TILTMAX_AIR`, `MPC_THR_MIN/MAX`);
//! - `…/multicopter_position_control_params.yaml` (`MPC_THR_XY_MARG`,
//!   `MPC_VELD_LP`; `MPC_THR_HOVER` is not a field: see
//!   [`crate::control::px4::Normalization`]);
//! - `src/modules/mc_att_control/mc_att_control_params.yaml` (`MC_ROLL_P`,
//!   `MC_PITCH_P`, `MC_YAW_P`, `MC_YAW_WEIGHT`, `MC_*RATE_MAX`);
//! - `src/modules/mc_rate_control/mc_rate_control_params.yaml`
//!   (`MC_*RATE_{P,I,D,FF}`, `MC_{RR,PR,YR}_INT_LIM`; `MC_*RATE_K` = 1 is
//!   folded into P, I and D);
//! - `IMU_DGYRO_CUTOFF` (30 Hz), the cutoff of the angular acceleration
//!   the rate controller's D term reads (`src/modules/sensors/vehicle_angular_velocity`).
//!
//! PX4's x500 airframe (`ROMFS/px4fmu_common/init.d-posix/airframes/4001_gz_x500`)
//! changes none of these (it sets the rotor geometry and `MPC_THR_HOVER`
//! 0.60 only), so [`Px4Gains::default`] is what PX4 flies the x500 with.

use crate::config::{Check, ConfigError, Field, Fields, Section, Sign};
use crate::real::{lit, Real};

/// PX4's cascade parameters (see the module documentation for the
/// sources). Thrusts are normalized (1 = the vehicle's full collective
/// thrust), torques normalized (1 = half the span of the rotors' torque on
/// the axis), angles in degrees and rates in deg/s as PX4's parameters are.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Px4Gains<T: Real> {
    /// `MPC_XY_P` = 0.95: horizontal position P, (m/s)/m.
    pub mpc_xy_p: T,
    /// `MPC_Z_P` = 1.0: vertical position P, (m/s)/m.
    pub mpc_z_p: T,
    /// `MPC_XY_VEL_P_ACC` = 1.8: horizontal velocity P, (m/s²)/(m/s).
    pub mpc_xy_vel_p_acc: T,
    /// `MPC_XY_VEL_I_ACC` = 0.4: horizontal velocity I, (m/s²)/m.
    pub mpc_xy_vel_i_acc: T,
    /// `MPC_XY_VEL_D_ACC` = 0.2: horizontal velocity D, (m/s²)/(m/s²).
    pub mpc_xy_vel_d_acc: T,
    /// `MPC_Z_VEL_P_ACC` = 4.0: vertical velocity P.
    pub mpc_z_vel_p_acc: T,
    /// `MPC_Z_VEL_I_ACC` = 2.0: vertical velocity I.
    pub mpc_z_vel_i_acc: T,
    /// `MPC_Z_VEL_D_ACC` = 0.0: vertical velocity D.
    pub mpc_z_vel_d_acc: T,
    /// `MPC_XY_VEL_MAX` = 12 m/s: the horizontal velocity setpoint's limit.
    pub mpc_xy_vel_max: T,
    /// `MPC_Z_VEL_MAX_UP` = 3 m/s: the climb rate's limit.
    pub mpc_z_vel_max_up: T,
    /// `MPC_Z_VEL_MAX_DN` = 1.5 m/s: the descent rate's limit.
    pub mpc_z_vel_max_dn: T,
    /// `MPC_VELD_LP` = 5 Hz: the cutoff of the velocity derivative (0: none).
    pub mpc_veld_lp: T,
    /// `MPC_TILTMAX_AIR` = 45°: the thrust axis' largest tilt, in (0, 90).
    pub mpc_tiltmax_air: T,
    /// `MPC_THR_MIN` = 0.12: the smallest collective thrust (normalized).
    pub mpc_thr_min: T,
    /// `MPC_THR_MAX` = 1.0: the largest collective thrust (normalized, ≤ 1,
    /// > `mpc_thr_min`).
    pub mpc_thr_max: T,
    /// `MPC_THR_XY_MARG` = 0.3: the horizontal thrust kept when the
    /// vertical demand saturates (normalized, < `mpc_thr_max`).
    pub mpc_thr_xy_marg: T,
    /// `MC_ROLL_P` = 4.0: roll attitude P, (rad/s)/rad.
    pub mc_roll_p: T,
    /// `MC_PITCH_P` = 4.0: pitch attitude P.
    pub mc_pitch_p: T,
    /// `MC_YAW_P` = 2.8: yaw attitude P.
    pub mc_yaw_p: T,
    /// `MC_YAW_WEIGHT` = 0.4 ∈ [0, 1]: how much of the yaw error the
    /// attitude loop corrects together with the tilt.
    pub mc_yaw_weight: T,
    /// `MC_ROLLRATE_MAX` = 220 deg/s.
    pub mc_rollrate_max: T,
    /// `MC_PITCHRATE_MAX` = 220 deg/s.
    pub mc_pitchrate_max: T,
    /// `MC_YAWRATE_MAX` = 200 deg/s.
    pub mc_yawrate_max: T,
    /// `MC_ROLLRATE_P` = 0.15: normalized torque per rad/s.
    pub mc_rollrate_p: T,
    /// `MC_ROLLRATE_I` = 0.2: normalized torque per rad.
    pub mc_rollrate_i: T,
    /// `MC_ROLLRATE_D` = 0.003: normalized torque per rad/s².
    pub mc_rollrate_d: T,
    /// `MC_ROLLRATE_FF` = 0: normalized torque per rad/s of setpoint.
    pub mc_rollrate_ff: T,
    /// `MC_RR_INT_LIM` = 0.3: the roll integrator's limit (normalized).
    pub mc_rr_int_lim: T,
    /// `MC_PITCHRATE_P` = 0.15.
    pub mc_pitchrate_p: T,
    /// `MC_PITCHRATE_I` = 0.2.
    pub mc_pitchrate_i: T,
    /// `MC_PITCHRATE_D` = 0.003.
    pub mc_pitchrate_d: T,
    /// `MC_PITCHRATE_FF` = 0.
    pub mc_pitchrate_ff: T,
    /// `MC_PR_INT_LIM` = 0.3.
    pub mc_pr_int_lim: T,
    /// `MC_YAWRATE_P` = 0.2.
    pub mc_yawrate_p: T,
    /// `MC_YAWRATE_I` = 0.1.
    pub mc_yawrate_i: T,
    /// `MC_YAWRATE_D` = 0.
    pub mc_yawrate_d: T,
    /// `MC_YAWRATE_FF` = 0.
    pub mc_yawrate_ff: T,
    /// `MC_YR_INT_LIM` = 0.3.
    pub mc_yr_int_lim: T,
    /// `IMU_DGYRO_CUTOFF` = 30 Hz: the cutoff of the angular acceleration
    /// the rate D term reads (0: none).
    pub imu_dgyro_cutoff: T,
}

impl<T: Real> Px4Gains<T> {
    /// PX4's defaults (the module documentation's files), which its x500
    /// airframe keeps.
    pub fn px4_defaults() -> Self {
        Self {
            mpc_xy_p: lit(0.95),
            mpc_z_p: lit(1.0),
            mpc_xy_vel_p_acc: lit(1.8),
            mpc_xy_vel_i_acc: lit(0.4),
            mpc_xy_vel_d_acc: lit(0.2),
            mpc_z_vel_p_acc: lit(4.0),
            mpc_z_vel_i_acc: lit(2.0),
            mpc_z_vel_d_acc: T::zero(),
            mpc_xy_vel_max: lit(12.0),
            mpc_z_vel_max_up: lit(3.0),
            mpc_z_vel_max_dn: lit(1.5),
            mpc_veld_lp: lit(5.0),
            mpc_tiltmax_air: lit(45.0),
            mpc_thr_min: lit(0.12),
            mpc_thr_max: lit(1.0),
            mpc_thr_xy_marg: lit(0.3),
            mc_roll_p: lit(4.0),
            mc_pitch_p: lit(4.0),
            mc_yaw_p: lit(2.8),
            mc_yaw_weight: lit(0.4),
            mc_rollrate_max: lit(220.0),
            mc_pitchrate_max: lit(220.0),
            mc_yawrate_max: lit(200.0),
            mc_rollrate_p: lit(0.15),
            mc_rollrate_i: lit(0.2),
            mc_rollrate_d: lit(0.003),
            mc_rollrate_ff: T::zero(),
            mc_rr_int_lim: lit(0.3),
            mc_pitchrate_p: lit(0.15),
            mc_pitchrate_i: lit(0.2),
            mc_pitchrate_d: lit(0.003),
            mc_pitchrate_ff: T::zero(),
            mc_pr_int_lim: lit(0.3),
            mc_yawrate_p: lit(0.2),
            mc_yawrate_i: lit(0.1),
            mc_yawrate_d: T::zero(),
            mc_yawrate_ff: T::zero(),
            mc_yr_int_lim: lit(0.3),
            imu_dgyro_cutoff: lit(30.0),
        }
    }

    /// Every field finite, ≥ 0 (the P gains of position, velocity and
    /// attitude and the limits > 0), then PX4's ranges where the cascade
    /// needs them: 0 < `mpc_tiltmax_air` < 90, `mpc_thr_max` ≤ 1 and >
    /// `mpc_thr_min`, `mpc_thr_xy_marg` < `mpc_thr_max`, `mc_yaw_weight` ≤ 1.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        self.check()?;
        let check = Check(Section::Gains);
        check.below("mpc_tiltmax_air", self.mpc_tiltmax_air, 90.0)?;
        check.at_most("mpc_thr_max", self.mpc_thr_max, 1.0)?;
        check.above(
            "mpc_thr_max",
            None,
            self.mpc_thr_max,
            "mpc_thr_min",
            self.mpc_thr_min,
        )?;
        check.above(
            "mpc_thr_max",
            None,
            self.mpc_thr_max,
            "mpc_thr_xy_marg",
            self.mpc_thr_xy_marg,
        )?;
        check.at_most("mc_yaw_weight", self.mc_yaw_weight, 1.0)
    }
}

impl<T: Real> Default for Px4Gains<T> {
    fn default() -> Self {
        Self::px4_defaults()
    }
}

impl<T: Real> Fields<T> for Px4Gains<T> {
    const SECTION: Section = Section::Gains;

    /// Every field, scalar, in declaration order.
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        use Sign::{NonNegative as Nn, Positive as Pos};
        let fields: [(&'static str, Sign, &mut T); 39] = [
            ("mpc_xy_p", Pos, &mut self.mpc_xy_p),
            ("mpc_z_p", Pos, &mut self.mpc_z_p),
            ("mpc_xy_vel_p_acc", Pos, &mut self.mpc_xy_vel_p_acc),
            ("mpc_xy_vel_i_acc", Nn, &mut self.mpc_xy_vel_i_acc),
            ("mpc_xy_vel_d_acc", Nn, &mut self.mpc_xy_vel_d_acc),
            ("mpc_z_vel_p_acc", Pos, &mut self.mpc_z_vel_p_acc),
            ("mpc_z_vel_i_acc", Nn, &mut self.mpc_z_vel_i_acc),
            ("mpc_z_vel_d_acc", Nn, &mut self.mpc_z_vel_d_acc),
            ("mpc_xy_vel_max", Pos, &mut self.mpc_xy_vel_max),
            ("mpc_z_vel_max_up", Pos, &mut self.mpc_z_vel_max_up),
            ("mpc_z_vel_max_dn", Pos, &mut self.mpc_z_vel_max_dn),
            ("mpc_veld_lp", Nn, &mut self.mpc_veld_lp),
            ("mpc_tiltmax_air", Pos, &mut self.mpc_tiltmax_air),
            ("mpc_thr_min", Nn, &mut self.mpc_thr_min),
            ("mpc_thr_max", Pos, &mut self.mpc_thr_max),
            ("mpc_thr_xy_marg", Nn, &mut self.mpc_thr_xy_marg),
            ("mc_roll_p", Pos, &mut self.mc_roll_p),
            ("mc_pitch_p", Pos, &mut self.mc_pitch_p),
            ("mc_yaw_p", Pos, &mut self.mc_yaw_p),
            ("mc_yaw_weight", Nn, &mut self.mc_yaw_weight),
            ("mc_rollrate_max", Pos, &mut self.mc_rollrate_max),
            ("mc_pitchrate_max", Pos, &mut self.mc_pitchrate_max),
            ("mc_yawrate_max", Pos, &mut self.mc_yawrate_max),
            ("mc_rollrate_p", Pos, &mut self.mc_rollrate_p),
            ("mc_rollrate_i", Nn, &mut self.mc_rollrate_i),
            ("mc_rollrate_d", Nn, &mut self.mc_rollrate_d),
            ("mc_rollrate_ff", Nn, &mut self.mc_rollrate_ff),
            ("mc_rr_int_lim", Nn, &mut self.mc_rr_int_lim),
            ("mc_pitchrate_p", Pos, &mut self.mc_pitchrate_p),
            ("mc_pitchrate_i", Nn, &mut self.mc_pitchrate_i),
            ("mc_pitchrate_d", Nn, &mut self.mc_pitchrate_d),
            ("mc_pitchrate_ff", Nn, &mut self.mc_pitchrate_ff),
            ("mc_pr_int_lim", Nn, &mut self.mc_pr_int_lim),
            ("mc_yawrate_p", Pos, &mut self.mc_yawrate_p),
            ("mc_yawrate_i", Nn, &mut self.mc_yawrate_i),
            ("mc_yawrate_d", Nn, &mut self.mc_yawrate_d),
            ("mc_yawrate_ff", Nn, &mut self.mc_yawrate_ff),
            ("mc_yr_int_lim", Nn, &mut self.mc_yr_int_lim),
            ("imu_dgyro_cutoff", Nn, &mut self.imu_dgyro_cutoff),
        ];
        for (name, sign, x) in fields {
            f(Field::scalar(name, sign, x));
        }
    }
}
