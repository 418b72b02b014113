//! PX4's quaternion attitude controller (`mc_att_control`,
//! `AttitudeControl::update` and `setProportionalGain` in
//! `src/modules/mc_att_control/AttitudeControl/AttitudeControl.cpp`, as
//! released before the reference model of `MC_REF_W_N`): the tilt is
//! corrected first, yaw with the weight w = `MC_YAW_WEIGHT`.
//!
//! ```text
//! reduced attitude   q_red = q(e_z → e_z,d) · q       (the shortest turn of the thrust axis;
//!                                                     q_red = q_d when the axes are opposite)
//! yaw share          q_mix = q_red⁻¹ · q_d (canonical, a turn about z),
//!                    q_d' = q_red · (cos(w·acos q_mix,w), 0, 0, sin(w·asin q_mix,z))
//! error              q_e = q⁻¹ · q_d',   e_q = 2·Im(q_e) (canonical: q_e,w ≥ 0)
//! rate setpoint      ω_sp = K ⊙ e_q + (R(q)ᵀ·ẑ)·ψ̇_d,  K = (MC_ROLL_P, MC_PITCH_P, MC_YAW_P/w)
//!                    each held to ±MC_*RATE_MAX
//! ```
//!
//! K_ψ/w undoes the weight on small yaw errors, so that `MC_YAW_P` is the
//! yaw gain (PX4's "this ratio has no impact on the yaw gain"); the weight
//! orders large errors: the tilt is corrected at the full gain, the yaw
//! at w of it.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::control::px4::gains::Px4Gains;
use crate::math;
use crate::real::{lit, Real};
use crate::select;

/// The attitude loop's gains, prepared once from [`Px4Gains`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeGains<T: Real> {
    /// K = (MC_ROLL_P, MC_PITCH_P, MC_YAW_P/w) (w > 10⁻⁴; MC_YAW_P else).
    pub p: Vector3<T>,
    /// w = MC_YAW_WEIGHT ∈ [0, 1].
    pub yaw_weight: T,
    /// MC_ROLLRATE_MAX, MC_PITCHRATE_MAX, MC_YAWRATE_MAX (rad/s).
    pub rate_max: Vector3<T>,
}

impl<T: Real> AttitudeGains<T> {
    /// From PX4's parameters.
    pub fn new(g: &Px4Gains<T>) -> Self {
        let w = select::clamp(g.mc_yaw_weight, T::zero(), T::one());
        let yaw_p = if w > lit(1e-4) {
            g.mc_yaw_p / w
        } else {
            g.mc_yaw_p
        };
        let deg: T = lit(core::f64::consts::PI / 180.0);
        Self {
            p: Vector3::new(g.mc_roll_p, g.mc_pitch_p, yaw_p),
            yaw_weight: w,
            rate_max: Vector3::new(g.mc_rollrate_max, g.mc_pitchrate_max, g.mc_yawrate_max) * deg,
        }
    }
}

/// What the attitude loop gives the rate loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateSetpoint<T: Real> {
    /// ω_sp, body frame (rad/s).
    pub rate: Vector3<T>,
    /// e_q, the attitude error toward the weighted setpoint (rad, body).
    pub error: Vector3<T>,
    /// Which rates were held at ±MC_*RATE_MAX.
    pub limited: [bool; 3],
}

/// The rate setpoint that turns the attitude `q` toward `q_d`, with the
/// yaw-rate feedforward `yaw_rate` (rad/s, about the world's z).
///
/// PX4's steps, written in the body frame where they are cheaper (the same
/// quaternions, exactly; `tests/px4.rs` checks it against PX4's order):
///
/// ```text
/// q_rel = q⁻¹·q_d,   b = R(q_rel)·ẑ           the desired thrust axis, in body axes
/// q_tilt = q⁻¹·q(e_z → e_z,d)·q = (1 + b_z, −b_y, b_x, 0)/‖·‖      (so q_red = q·q_tilt;
///          q_tilt = q_rel, q_mix = 1 when the axes are opposite)
/// q_mix = q_tilt⁻¹·q_rel = (cos ψ_e/2, 0, 0, sin ψ_e/2),  ψ_e/2 = atan2(q_mix,z, q_mix,w)
///          (canonical, so cos(w·acos q_mix,w) = cos(w·ψ_e/2) and sin(w·asin q_mix,z) = sin(w·ψ_e/2))
/// q_e = q⁻¹·q_red·(cos w·ψ_e/2, 0, 0, sin w·ψ_e/2) = q_tilt·(cos w·ψ_e/2, 0, 0, sin w·ψ_e/2)
/// ```
pub fn rate_setpoint<T: Real>(
    k: &AttitudeGains<T>,
    q: &UnitQuaternion<T>,
    q_d: &UnitQuaternion<T>,
    yaw_rate: T,
) -> RateSetpoint<T> {
    let two = lit::<T>(2.0);
    let rel = (q.inverse() * q_d).into_inner();
    let (w, x, y, z) = (rel.w, rel.i, rel.j, rel.k);
    let b = Vector3::new(
        two * (x * z + w * y),
        two * (y * z - w * x),
        T::one() - two * (x * x + y * y),
    );
    let (tilt, mix) = match shortest_turn_about_body_z(&b) {
        Some(tilt) => (tilt, canonical(&(tilt.conjugate() * rel))),
        None => (rel, Quaternion::identity()),
    };
    let half_yaw = math::atan2(mix.k, mix.w);
    let (s, c) = math::sin_cos(k.yaw_weight * half_yaw);
    let q_e = canonical(&(tilt * Quaternion::new(c, T::zero(), T::zero(), s)));
    let error = q_e.imag() * two;
    let world_z_in_body = world_z_in_body(q);
    let raw = error.component_mul(&k.p) + world_z_in_body * yaw_rate;
    let rate = Vector3::new(
        select::clamp(raw.x, -k.rate_max.x, k.rate_max.x),
        select::clamp(raw.y, -k.rate_max.y, k.rate_max.y),
        select::clamp(raw.z, -k.rate_max.z, k.rate_max.z),
    );
    RateSetpoint {
        rate,
        error,
        limited: [rate.x != raw.x, rate.y != raw.y, rate.z != raw.z],
    }
}

/// The shortest rotation taking ẑ to the unit vector `b`,
/// (1 + b_z, −b_y, b_x, 0)/‖·‖; `None` when they are opposite (1 + b_z <
/// 4·10⁻⁵: the turn's half-angle cosine below 0.0045, PX4's test |q_x| or
/// |q_y| > 1 − 10⁻⁵) and its axis is undefined (PX4's corner case).
fn shortest_turn_about_body_z<T: Real>(b: &Vector3<T>) -> Option<Quaternion<T>> {
    let w = T::one() + b.z;
    if w < lit(4e-5) {
        return None;
    }
    let turn = Quaternion::new(w, -b.y, b.x, T::zero());
    Some(turn * (T::one() / turn.norm()))
}

/// R(q)ᵀ·ẑ, the world's up axis in body axes: the third row of R(q).
fn world_z_in_body<T: Real>(q: &UnitQuaternion<T>) -> Vector3<T> {
    let two = lit::<T>(2.0);
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    Vector3::new(
        two * (x * z - w * y),
        two * (y * z + w * x),
        T::one() - two * (x * x + y * y),
    )
}

/// q with w ≥ 0 (q and −q are one attitude).
fn canonical<T: Real>(q: &Quaternion<T>) -> Quaternion<T> {
    if q.w < T::zero() {
        -*q
    } else {
        *q
    }
}
