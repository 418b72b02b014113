//! The per-axis tracking errors every controller of the crate works on, and
//! the regressors of the attitude model, built once for PC and the
//! baselines alike.

use nalgebra::Vector3;

use crate::command_filter::Filtered;
use crate::state::{Reference, State};
use crate::Real;

/// One axis' tracking error
///
/// ```text
/// e = q − q_d,  ė = q̇ − q̇_d
/// ```
///
/// with the measured rate q̇ and the reference's acceleration q̈_d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AxisError<T: Real> {
    /// e.
    pub(crate) e: T,
    /// ė.
    pub(crate) e_dot: T,
    /// q̇, the measured rate.
    pub(crate) rate: T,
    /// q̈_d.
    pub(crate) acc_d: T,
}

/// [x, y, z] errors against the trajectory: e = ξ − ξ_d, ė = ξ̇ − ξ̇_d.
pub(crate) fn position_errors<T: Real>(
    state: &State<T>,
    reference: &Reference<T>,
) -> [AxisError<T>; 3] {
    let e = state.pos - reference.pos;
    let e_dot = state.vel - reference.vel;
    let (v, a) = (state.vel, reference.acc);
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
/// trajectory's ψ_d: e_φ = φ − φd, ė_φ = φ̇ − φ̇d, … e_ψ = ψ − ψd.
pub(crate) fn attitude_errors<T: Real>(
    state: &State<T>,
    roll_d: &Filtered<T>,
    pitch_d: &Filtered<T>,
    reference: &Reference<T>,
) -> [AxisError<T>; 3] {
    let (att, rate) = (state.att, state.rate);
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
            e: att.z - reference.yaw,
            e_dot: rate.z - reference.yaw_rate,
            rate: rate.z,
            acc_d: reference.yaw_acc,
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
