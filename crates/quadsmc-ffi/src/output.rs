//! What a step gives the mixer: [`qs_output`], the collective thrust and
//! the body torques in N·m, with the references, the surfaces and the
//! `QS_LIMIT_*` flags of the limits that shaped it.

use quadsmc_core::{ControlOutput, LimitFlags};

/// The thrust vector was tilted back to `limits.tilt_max`.
pub const QS_LIMIT_TILT: u32 = 1u32 << 0;
/// The thrust was held at `limits.thrust_min` or `limits.thrust_max`.
pub const QS_LIMIT_THRUST: u32 = 1u32 << 1;
/// The roll torque was held at ±`limits.torque_max[0]`.
pub const QS_LIMIT_TORQUE_ROLL: u32 = 1u32 << 2;
/// The pitch torque was held at ±`limits.torque_max[1]`.
pub const QS_LIMIT_TORQUE_PITCH: u32 = 1u32 << 3;
/// The yaw torque was held at ±`limits.torque_max[2]`.
pub const QS_LIMIT_TORQUE_YAW: u32 = 1u32 << 4;
/// Some adaptation was paused because its output was saturated (by a
/// limit above, or by the actuators: `qs_set_actuator_saturation`).
pub const QS_LIMIT_ADAPTATION_FROZEN: u32 = 1u32 << 5;
/// The input was unusable and the output is the safe one (hover thrust
/// m·g, zero torques, level): set with `QS_INVALID_INPUT`, and on an
/// attitude output whose setpoint carried it (the position loop's safe
/// setpoint, flown by a working attitude loop).
pub const QS_LIMIT_INVALID_INPUT: u32 = 1u32 << 6;

/// Every `QS_LIMIT_*` bit.
pub(crate) const QS_LIMIT_ALL: u32 = (1 << 7) - 1;

/// The `QS_LIMIT_*` bits of core flags.
pub fn limit_bits(flags: &LimitFlags) -> u32 {
    let [roll, pitch, yaw] = flags.torque;
    [
        (flags.tilt, QS_LIMIT_TILT),
        (flags.thrust, QS_LIMIT_THRUST),
        (roll, QS_LIMIT_TORQUE_ROLL),
        (pitch, QS_LIMIT_TORQUE_PITCH),
        (yaw, QS_LIMIT_TORQUE_YAW),
        (flags.adaptation_frozen, QS_LIMIT_ADAPTATION_FROZEN),
        (flags.invalid_input, QS_LIMIT_INVALID_INPUT),
    ]
    .into_iter()
    .filter(|(set, _)| *set)
    .fold(0, |bits, (_, bit)| bits | bit)
}

/// The core flags of `QS_LIMIT_*` bits (other bits ignored).
pub fn flags(bits: u32) -> LimitFlags {
    let set = |bit: u32| bits & bit != 0;
    LimitFlags {
        tilt: set(QS_LIMIT_TILT),
        thrust: set(QS_LIMIT_THRUST),
        torque: [
            set(QS_LIMIT_TORQUE_ROLL),
            set(QS_LIMIT_TORQUE_PITCH),
            set(QS_LIMIT_TORQUE_YAW),
        ],
        adaptation_frozen: set(QS_LIMIT_ADAPTATION_FROZEN),
        invalid_input: set(QS_LIMIT_INVALID_INPUT),
    }
}

/// A controller's output for one tick: what the mixer (or allocator)
/// needs, and what a flight log records.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_output {
    /// Collective thrust u1 (N), along the body z axis (up).
    pub thrust: f32,
    /// Body torques [τx, τy, τz] (N·m) about the body x (roll), y (pitch)
    /// and z (yaw) axes: l·u2, l·u3 and u4 of the core, whose roll and
    /// pitch inputs are forces entering the model as (l/I)·u. For the
    /// paper's plus mixer, τx = l·b·(Ω4² − Ω2²), τy = l·b·(Ω1² − Ω3²),
    /// τz = d·(−Ω1² + Ω2² − Ω3² + Ω4²).
    pub torque: [f32; 3],
    /// The attitude the inner loop tracked, [φd, θd, ψd] (rad): the command
    /// filter's roll and pitch, the setpoint's yaw.
    pub attitude_ref: [f32; 3],
    /// Its rates [φ̇d, θ̇d, ψ̇d] (rad/s).
    pub attitude_rate_ref: [f32; 3],
    /// Position sliding surfaces (or backstepping errors) [s_x, s_y, s_z].
    pub s_pos: [f32; 3],
    /// Attitude sliding surfaces (or backstepping errors) [s_φ, s_θ, s_ψ].
    pub s_att: [f32; 3],
    /// `QS_LIMIT_*` bits: which limits shaped this output.
    pub limits: u32,
}

impl qs_output {
    /// The C struct of a core output, the roll and pitch inputs turned into
    /// torques by the arm length `arm_length` (m). Inlined: the steps then
    /// write the caller's struct in place (a Cortex-M4F spent 109
    /// instructions a step on a temporary and its copy).
    #[inline(always)]
    pub fn from_core(out: &ControlOutput<f32>, arm_length: f32) -> Self {
        let u = out.inputs;
        Self {
            thrust: u.x,
            torque: [arm_length * u.y, arm_length * u.z, u.w],
            attitude_ref: out.attitude_ref.into(),
            attitude_rate_ref: out.attitude_rate_ref.into(),
            s_pos: out.s_pos.into(),
            s_att: out.s_att.into(),
            limits: limit_bits(&out.limits),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_and_bits_are_one_map() {
        for bits in 0..=QS_LIMIT_ALL {
            assert_eq!(limit_bits(&flags(bits)), bits);
        }
    }

    #[test]
    fn torques_are_the_inputs_times_the_arm() {
        let mut out = ControlOutput::safe(19.62_f32);
        out.inputs.y = 2.0;
        out.inputs.z = -3.0;
        out.inputs.w = 0.5;
        let c = qs_output::from_core(&out, 0.25);
        assert_eq!(c.torque, [0.5, -0.75, 0.5]);
        assert_eq!(c.thrust, 19.62);
        assert_eq!(c.limits, QS_LIMIT_INVALID_INPUT);
    }
}
