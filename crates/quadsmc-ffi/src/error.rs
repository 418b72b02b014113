//! What a refused call tells the caller beyond its status: [`qs_error`],
//! filled from the core's [`ConfigError`] or from the boundary's own
//! checks, with static strings only.

use core::ffi::{c_char, CStr};

use quadsmc_core::{ConfigError, Problem, Section};

use crate::names::c_names;
use crate::status::qs_status;

/// The details of a refused call, written through the optional
/// `qs_error *error` argument (NULL: not written) when the status is not
/// `QS_OK`. Every string is static and NUL-terminated: keep the pointers,
/// nothing is to be freed. Print one as
/// `"%s.%s[%d] = %g: %s %s", argument, field, index, value, message, other`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_error {
    /// The argument refused, as its parameter is named in the prototype
    /// ("controller", "params", "gains", "limits", "kind", "mode",
    /// "measurement", "reference", "setpoint", "dt", "saturation",
    /// "index", "out", ...).
    pub argument: *const c_char,
    /// The field of that argument ("mass", "c_att", "quaternion", ...),
    /// "" when the argument itself is meant.
    pub field: *const c_char,
    /// The component of an array field (0 = x or roll, 1 = y or pitch, 2 =
    /// z or yaw; 0 = w for a quaternion), -1 for a scalar or a whole
    /// argument.
    pub index: i32,
    /// The refused value; NaN when the argument is a pointer. For an
    /// unusable quaternion, its norm.
    pub value: f32,
    /// What the value must be, e.g. "must be > 0", "is NULL".
    pub message: *const c_char,
    /// For "must exceed": the field of the same argument (or the quantity,
    /// "hover_speed") the value must exceed (e.g. "omega_min"); ""
    /// otherwise.
    pub other: *const c_char,
    /// For "must be below", "must be <=" and "must be >=": the bound
    /// (e.g. π/2 for `limits.tilt_max`, 1000 for `params.mass`); NaN
    /// otherwise. A double because the core states its bounds in double
    /// precision; it is only copied, never computed with.
    pub bound: f64,
}

c_names!(
    /// The fields a configuration error can name: every field of
    /// `qs_params`, `qs_gains` (PC's and BSMC's) and `qs_limits`, those of
    /// the baselines' gains that the matching rule derives, and SE3's and
    /// PX4's own gains (`qs_controller_set_gain`).
    FIELD_NAMES = [
        "mass",
        "arm_length",
        "ix",
        "iy",
        "iz",
        "jr",
        "k_phi",
        "k_theta",
        "k_psi",
        "k_x",
        "k_y",
        "k_z",
        "g",
        "thrust_factor",
        "drag_factor",
        "omega_min",
        "omega_max",
        "c_att",
        "c_pos",
        "lambda_att",
        "lambda_pos",
        "gamma",
        "beta",
        "eta",
        "filter_omega",
        "k_s_att",
        "k_s_pos",
        "k1_att",
        "k2_att",
        "k1_pos",
        "k2_pos",
        "gamma_att",
        "gamma_pos",
        "k_max_att",
        "k_max_pos",
        "tilt_max",
        "thrust_min",
        "thrust_max",
        "torque_max",
        "tau_up",
        "tau_down",
        "hover_speed",
        "kp_pos",
        "kd_pos",
        "k_r",
        "k_omega",
        "k_ff",
        "mpc_xy_p",
        "mpc_z_p",
        "mpc_xy_vel_p_acc",
        "mpc_xy_vel_i_acc",
        "mpc_xy_vel_d_acc",
        "mpc_z_vel_p_acc",
        "mpc_z_vel_i_acc",
        "mpc_z_vel_d_acc",
        "mpc_xy_vel_max",
        "mpc_z_vel_max_up",
        "mpc_z_vel_max_dn",
        "mpc_veld_lp",
        "mpc_tiltmax_air",
        "mpc_thr_min",
        "mpc_thr_max",
        "mpc_thr_xy_marg",
        "mc_roll_p",
        "mc_pitch_p",
        "mc_yaw_p",
        "mc_yaw_weight",
        "mc_rollrate_max",
        "mc_pitchrate_max",
        "mc_yawrate_max",
        "mc_rollrate_p",
        "mc_rollrate_i",
        "mc_rollrate_d",
        "mc_rollrate_ff",
        "mc_rr_int_lim",
        "mc_pitchrate_p",
        "mc_pitchrate_i",
        "mc_pitchrate_d",
        "mc_pitchrate_ff",
        "mc_pr_int_lim",
        "mc_yawrate_p",
        "mc_yawrate_i",
        "mc_yawrate_d",
        "mc_yawrate_ff",
        "mc_yr_int_lim",
        "imu_dgyro_cutoff",
    ]
);

/// A refused call: its status and what [`qs_error`] says about it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Failure {
    /// The status to return.
    pub status: qs_status,
    /// The details.
    pub detail: qs_error,
}

impl Failure {
    /// A failure of `argument` itself.
    pub fn argument(status: qs_status, argument: &'static CStr, message: &'static CStr) -> Self {
        Self {
            status,
            detail: qs_error {
                argument: argument.as_ptr(),
                field: c"".as_ptr(),
                index: -1,
                value: f32::NAN,
                message: message.as_ptr(),
                other: c"".as_ptr(),
                bound: f64::NAN,
            },
        }
    }

    /// A NULL pointer argument.
    pub fn null(argument: &'static CStr) -> Self {
        Self::argument(qs_status::QS_NULL_POINTER, argument, c"is NULL")
    }

    /// A pointer argument not aligned for its type.
    pub fn misaligned(argument: &'static CStr) -> Self {
        Self::argument(
            qs_status::QS_MISALIGNED,
            argument,
            c"is not aligned for its type",
        )
    }

    /// A field `field[index]` of `argument` with the value `value`
    /// (`index` -1 for a scalar).
    pub fn field(
        status: qs_status,
        argument: &'static CStr,
        field: &'static CStr,
        index: i32,
        value: f32,
        message: &'static CStr,
    ) -> Self {
        let mut failure = Self::argument(status, argument, message);
        failure.detail.field = field.as_ptr();
        failure.detail.index = index;
        failure.detail.value = value;
        failure
    }

    /// A configuration the core refused, as `QS_INVALID_ARGUMENT` of the
    /// argument that holds the section (`qs_controller_init`'s).
    pub fn config(error: &ConfigError<f32>) -> Self {
        let argument = match error.section {
            Section::Params => c"params",
            Section::Gains => c"gains",
            Section::Bounds => c"bounds",
            Section::Adaptation => c"adaptation",
            Section::Limits => c"limits",
            Section::Rates => c"rates",
        };
        let message = match error.problem {
            Problem::NotFinite => c"must be finite",
            Problem::NotPositive => c"must be > 0",
            Problem::Negative => c"must be >= 0",
            Problem::NotAbove(_) => c"must exceed",
            Problem::NotBelow(_) => c"must be below",
            Problem::TooSmall(_) => c"must be >=",
            Problem::TooLarge(_) => c"must be <=",
        };
        let field = FIELD_NAMES.find(error.field).unwrap_or(c"");
        let index = error.index.map_or(-1, i32::from);
        let mut failure = Self::field(
            qs_status::QS_INVALID_ARGUMENT,
            argument,
            field,
            index,
            error.value,
            message,
        );
        match error.problem {
            Problem::NotAbove(other) => {
                failure.detail.other = FIELD_NAMES.find(other).unwrap_or(c"").as_ptr();
            }
            Problem::NotBelow(bound) | Problem::TooSmall(bound) | Problem::TooLarge(bound) => {
                failure.detail.bound = bound;
            }
            Problem::NotFinite | Problem::NotPositive | Problem::Negative => {}
        }
        failure
    }

    /// A refusal of the core's for `qs_controller_init_for_vehicle`, named
    /// by what that call was given: a parameter as `vehicle.params`'s
    /// field, a time constant as `vehicle`'s, a rate by its argument
    /// (`position_rate_hz`, `attitude_rate_hz`), and a gain, estimate
    /// box or limit the gain rule derived out of range for this vehicle
    /// and these rates as "vehicle (by the gain rule)", with the derived
    /// field, the rule's value and what it must be (e.g. a γ that the σ⁻²
    /// of a loop too slow for the vehicle's input gain took past 1e6).
    pub fn for_vehicle(error: &ConfigError<f32>) -> Self {
        let mut failure = Self::config(error);
        let argument = match (error.section, error.field) {
            (Section::Params, "tau_up" | "tau_down") => c"vehicle",
            (Section::Params, _) => c"vehicle.params",
            (Section::Rates, "position_rate") => c"position_rate_hz",
            (Section::Rates, _) => c"attitude_rate_hz",
            _ => c"vehicle (by the gain rule)",
        };
        failure.detail.argument = argument.as_ptr();
        if error.section == Section::Rates {
            failure.detail.field = c"".as_ptr();
        }
        failure
    }

    /// The step's own refusal: the laws gave a number that is not finite
    /// for inputs the checks found usable (the as-printed formulas' NaN),
    /// so the controller was reset and the safe output written.
    pub fn not_finite_output() -> Self {
        Self::argument(
            qs_status::QS_INVALID_INPUT,
            c"controller",
            c"gave an output that is not finite for these usable inputs: reset to its constructed state, the safe output written",
        )
    }
}

#[cfg(test)]
#[allow(clippy::expect_used)]
mod tests {
    use super::*;
    use quadsmc_core::{
        AsmcGains, Fields, Limits, Params, PcGains, Px4Gains, SbcGains, Se3Gains, SwitchingGains,
    };

    fn text(p: *const c_char) -> &'static str {
        // SAFETY: every pointer of a Failure is a static C string.
        unsafe { CStr::from_ptr(p) }.to_str().expect("ASCII names")
    }

    #[test]
    fn every_parameter_field_has_its_c_name() {
        let good = Params::<f32>::paper();
        for (name, _) in good.fields() {
            let mut bad = good;
            for (field, value) in bad.fields_mut() {
                if field == name {
                    *value = f32::NAN;
                }
            }
            let error = bad.validate().expect_err("NaN is refused");
            let failure = Failure::config(&error);
            assert_eq!(text(failure.detail.field), name);
            assert_eq!(text(failure.detail.argument), "params");
            assert_eq!(text(failure.detail.message), "must be finite");
        }
    }

    /// A gain the core names (through the one description of each gain
    /// struct) is a name the C side can return. PC's boxes are not here:
    /// the C ABI takes the default ones.
    #[test]
    fn every_gain_field_has_its_c_name() {
        let mut names = Vec::new();
        let mut collect = |field: quadsmc_core::Field<'_, f32>| names.push(field.name);
        PcGains::<f32>::paper().visit(&mut collect);
        SwitchingGains::<f32>::paper().visit(&mut collect);
        SbcGains::<f32>::paper().visit(&mut collect);
        AsmcGains::<f32>::paper().visit(&mut collect);
        Se3Gains::<f32>::rotorpy().visit(&mut collect);
        Px4Gains::<f32>::default().visit(&mut collect);
        assert!(names.len() > 60, "{names:?}");
        for name in names {
            assert!(FIELD_NAMES.find(name).is_some(), "{name} has no C name");
        }
    }

    #[test]
    fn gains_limits_and_comparisons_are_named() {
        let mut gains = PcGains::<f32>::paper();
        gains.eta.z = -1.0;
        let failure = Failure::config(&gains.validate().expect_err("η3 < 0"));
        assert_eq!(
            (text(failure.detail.field), failure.detail.index),
            ("eta", 2)
        );
        assert_eq!(failure.detail.value, -1.0);

        let mut params = Params::<f32>::paper();
        params.omega_min = 100.0;
        params.omega_max = 100.0;
        let failure = Failure::config(&params.validate().expect_err("Ω_max = Ω_min"));
        assert_eq!(text(failure.detail.message), "must exceed");
        assert_eq!(text(failure.detail.other), "omega_min");

        let mut limits = Limits::for_params(&Params::<f32>::paper());
        limits.tilt_max = 2.0;
        let failure = Failure::config(&limits.validate().expect_err("tilt ≥ π/2"));
        assert_eq!(text(failure.detail.argument), "limits");
        assert_eq!(text(failure.detail.field), "tilt_max");
        assert_eq!(failure.detail.bound, core::f64::consts::FRAC_PI_2);
    }
}
