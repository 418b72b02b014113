//! The per-axis tracking errors every controller of the crate works on, and
//! the regressors of the attitude model, built once by the cascade for
//! every controller's laws.

use nalgebra::Vector3;

use crate::control::command_filter::Filtered;
use crate::control::controller::AttitudeSetpoint;
use crate::control::measurement::Measurement;
use crate::real::wrap_angle;
use crate::real::Real;
use crate::state::Reference;

/// One axis' tracking error
///
/// ```text
/// e = q − q_d,  ė = q̇ − q̇_d
/// ```
///
/// with the measured rate q̇ and the reference's acceleration q̈_d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisError<T: Real> {
    /// e.
    pub e: T,
    /// ė.
    pub e_dot: T,
    /// q̇, the measured rate.
    pub rate: T,
    /// q̈_d.
    pub acc_d: T,
}

/// [x, y, z] errors against the trajectory: e = ξ − ξ_d, ė = ξ̇ − ξ̇_d.
pub(crate) fn position_errors<T: Real>(
    m: &Measurement<T>,
    reference: &Reference<T>,
) -> [AxisError<T>; 3] {
    let e = m.pos - reference.pos;
    let e_dot = m.vel - reference.vel;
    let (v, a) = (m.vel, reference.acc);
    [
        AxisError {
            e: e.x,
            e_dot: e_dot.x,
            rate: v.x,
            acc_d: a.x,
        },
        AxisError {
            e: e.y,
            e_dot: e_dot.y,
            rate: v.y,
            acc_d: a.y,
        },
        AxisError {
            e: e.z,
            e_dot: e_dot.z,
            rate: v.z,
            acc_d: a.z,
        },
    ]
}

/// [φ, θ, ψ] errors against the filtered roll and pitch commands and the
/// setpoint's ψd: e_φ = φ − φd, ė_φ = φ̇ − φ̇d, …, and the yaw error
/// wrapped, e_ψ = wrap(ψ − ψd) ∈ (−π, π] ([`crate::real::wrap_angle`]), so that a
/// reference across the ±π seam is reached the short way.
pub(crate) fn attitude_errors<T: Real>(
    m: &Measurement<T>,
    roll_d: &Filtered<T>,
    pitch_d: &Filtered<T>,
    setpoint: &AttitudeSetpoint<T>,
) -> [AxisError<T>; 3] {
    let (att, rate) = (m.att, m.euler_rates);
    [
        AxisError {
            e: att.x - roll_d.value,
            e_dot: rate.x - roll_d.rate,
            rate: rate.x,
            acc_d: roll_d.acc,
        },
        AxisError {
            e: att.y - pitch_d.value,
            e_dot: rate.y - pitch_d.rate,
            rate: rate.y,
            acc_d: pitch_d.acc,
        },
        AxisError {
            e: wrap_angle(att.z - setpoint.attitude.z),
            e_dot: rate.z - setpoint.yaw_rate,
            rate: rate.z,
            acc_d: setpoint.yaw_acc,
        },
    ]
}

/// The regressors r = (r1, r2, r3) of the three attitude axes, with the
/// rates (φ̇, θ̇, ψ̇) and the residual rotor speed Ω:
///
/// ```text
/// roll  (θ̇ψ̇, θ̇Ω, φ̇):  φ̈ = a1·r1 − a2·r2 − a3·r3 + b1(u2 + Δ1)
/// pitch (φ̇ψ̇, φ̇Ω, θ̇):  θ̈ = a4·r1 − a5·r2 − a6·r3 + b2(u3 + Δ2)
/// yaw   (φ̇θ̇, 0, ψ̇):    ψ̈ = a7·r1 − a8·r3 + b3(u4 + Δ3)
/// ```
pub(crate) fn attitude_regressors<T: Real>(rate: &Vector3<T>, omega_r: T) -> [Vector3<T>; 3] {
    let (p, q, r) = (rate.x, rate.y, rate.z);
    [
        Vector3::new(q * r, q * omega_r, p),
        Vector3::new(p * r, p * omega_r, q),
        Vector3::new(p * q, T::zero(), r),
    ]
}
