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
pub fn rate_setpoint<T: Real>(
    k: &AttitudeGains<T>,
    q: &UnitQuaternion<T>,
    q_d: &UnitQuaternion<T>,
    yaw_rate: T,
) -> RateSetpoint<T> {
    let e_z = q * Vector3::z();
    let e_z_d = q_d * Vector3::z();
    let q_red = match shortest_turn(&e_z, &e_z_d) {
        Some(turn) => turn * q,
        None => *q_d,
    };
    let mix = canonical(&(q_red.inverse() * q_d).into_inner());
    let w = select::clamp(mix.w, -T::one(), T::one());
    let z = select::clamp(mix.k, -T::one(), T::one());
    let acos_w = math::atan2(math::sqrt(select::max(T::one() - w * w, T::zero())), w);
    let yaw_part = Quaternion::new(
        math::cos(k.yaw_weight * acos_w),
        T::zero(),
        T::zero(),
        math::sin(k.yaw_weight * math::asin(z)),
    );
    let q_weighted = q_red * UnitQuaternion::new_normalize(yaw_part);
    let q_e = canonical(&(q.inverse() * q_weighted).into_inner());
    let error = q_e.imag() * lit::<T>(2.0);
    let world_z_in_body = q.inverse() * Vector3::z();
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

/// The shortest rotation taking the unit vector `a` to `b`, `None` when
/// they are opposite (1 + a·b < 4·10⁻⁵: the turn's half-angle cosine below
/// 0.0045, PX4's test |q_x| or |q_y| > 1 − 10⁻⁵) and its axis is undefined
/// (PX4's corner case).
fn shortest_turn<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Option<UnitQuaternion<T>> {
    let w = T::one() + a.dot(b);
    if w < lit(4e-5) {
        return None;
    }
    let axis = a.cross(b);
    Some(UnitQuaternion::new_normalize(Quaternion::new(
        w, axis.x, axis.y, axis.z,
    )))
}

/// q with w ≥ 0 (q and −q are one attitude).
fn canonical<T: Real>(q: &Quaternion<T>) -> Quaternion<T> {
    if q.w < T::zero() {
        -*q
    } else {
        *q
    }
}
