//! PX4's position and velocity controller (`mc_pos_control`,
//! `PositionControl.cpp`: `_positionControl`, `_velocityControl`,
//! `_accelerationControl`; `ControlMath::constrainXY`, `limitTilt`),
//! written in our inertial frame, z up (PX4 writes it in NED, z down: every
//! vertical sign below is PX4's with z flipped; the horizontal equations do
//! not change). Thrusts are normalized: h = `MPC_THR_HOVER` produces g.
//!
//! ```text
//! position P     v_sp = K_p ⊙ (p_d − p) + v_d, horizontal part held to MPC_XY_VEL_MAX
//!                (the P part first: constrainXY), vertical to [−MPC_Z_VEL_MAX_DN, MPC_Z_VEL_MAX_UP]
//! velocity PID   e_v = v_sp − v,  a_sp = a_d + K_vp ⊙ e_v + i_v − K_vd ⊙ v̇
//!                (D on the measured acceleration v̇, not on the error)
//! thrust         b_z = limitTilt((a_x, a_y, g)/‖·‖, MPC_TILTMAX_AIR)   (MPC_ACC_DECOUPLE = 1)
//!                T = max((a_z·h/g + h)/b_z·ẑ, MPC_THR_MIN),  t = T·b_z
//! thrust limits  t_z ≤ √(T_max² − min(‖t_xy‖, MPC_THR_XY_MARG)²),  ‖t_xy‖ ≤ √(T_max² − t_z²)
//! anti-windup    z: e_vz = 0 when t_z ≤ T_min and e_vz ≤ 0, or t_z ≥ T_max and e_vz ≥ 0
//!                xy: when ‖a_sp,xy‖ > ‖t_xy·g/h‖ (saturated only),
//!                    e_v,xy −= (2/K_vp,xy)·(a_sp,xy − t_xy·g/h)   (Rundqwist's tracking anti-windup)
//! integrator     i_v += K_vi ⊙ e_v·dt,  |i_vz| ≤ g
//! ```

use nalgebra::{Vector2, Vector3};

use crate::control::px4::derivative::Derivative;
use crate::control::px4::gains::Px4Gains;
use crate::math;
use crate::real::{lit, Real};
use crate::select;
use crate::state::Reference;

/// The position loop's gains and limits, prepared once from [`Px4Gains`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionGains<T: Real> {
    /// K_p = (MPC_XY_P, MPC_XY_P, MPC_Z_P).
    pub pos_p: Vector3<T>,
    /// K_vp = (MPC_XY_VEL_P_ACC, …, MPC_Z_VEL_P_ACC).
    pub vel_p: Vector3<T>,
    /// K_vi.
    pub vel_i: Vector3<T>,
    /// K_vd.
    pub vel_d: Vector3<T>,
    /// MPC_XY_VEL_MAX (m/s).
    pub vel_max_xy: T,
    /// MPC_Z_VEL_MAX_UP (m/s).
    pub vel_max_up: T,
    /// MPC_Z_VEL_MAX_DN (m/s).
    pub vel_max_down: T,
    /// sin(MPC_TILTMAX_AIR).
    pub tilt_max_sin: T,
    /// cos(MPC_TILTMAX_AIR).
    pub tilt_max_cos: T,
    /// MPC_THR_MIN (normalized).
    pub thr_min: T,
    /// MPC_THR_MAX (normalized).
    pub thr_max: T,
    /// MPC_THR_XY_MARG (normalized).
    pub thr_xy_marg: T,
    /// h, the normalized thrust that holds the vehicle's weight.
    pub hover: T,
    /// g (m/s²).
    pub g: T,
    /// h/g: acceleration (m/s²) to normalized thrust.
    pub hover_per_g: T,
    /// g/h: normalized thrust to acceleration (m/s²).
    pub g_per_hover: T,
    /// 2/K_vp,xy, the tracking anti-windup's gain.
    pub arw_gain: T,
}

impl<T: Real> PositionGains<T> {
    /// From PX4's parameters, the hover thrust `hover` and gravity `g`.
    pub fn new(p: &Px4Gains<T>, hover: T, g: T) -> Self {
        let (tilt_max_sin, tilt_max_cos) =
            math::sin_cos(p.mpc_tiltmax_air * lit(core::f64::consts::PI / 180.0));
        Self {
            pos_p: Vector3::new(p.mpc_xy_p, p.mpc_xy_p, p.mpc_z_p),
            vel_p: Vector3::new(p.mpc_xy_vel_p_acc, p.mpc_xy_vel_p_acc, p.mpc_z_vel_p_acc),
            vel_i: Vector3::new(p.mpc_xy_vel_i_acc, p.mpc_xy_vel_i_acc, p.mpc_z_vel_i_acc),
            vel_d: Vector3::new(p.mpc_xy_vel_d_acc, p.mpc_xy_vel_d_acc, p.mpc_z_vel_d_acc),
            vel_max_xy: p.mpc_xy_vel_max,
            vel_max_up: p.mpc_z_vel_max_up,
            vel_max_down: p.mpc_z_vel_max_dn,
            tilt_max_sin,
            tilt_max_cos,
            thr_min: p.mpc_thr_min,
            thr_max: p.mpc_thr_max,
            thr_xy_marg: p.mpc_thr_xy_marg,
            hover,
            g,
            hover_per_g: hover / g,
            g_per_hover: g / hover,
            arw_gain: lit::<T>(2.0) / p.mpc_xy_vel_p_acc,
        }
    }
}

/// What one position step gives the attitude loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrustSetpoint<T: Real> {
    /// t, the normalized thrust vector (inertial frame, z up).
    pub thrust: Vector3<T>,
    /// The position error p − p_d (m).
    pub pos_error: Vector3<T>,
    /// The thrust axis was tilted back to MPC_TILTMAX_AIR.
    pub tilt_limited: bool,
    /// A thrust limit (MPC_THR_MIN, MPC_THR_MAX, the horizontal share)
    /// cut the thrust vector.
    pub thrust_limited: bool,
}

/// The position and velocity controller's state: the velocity integrator
/// i_v (m/s²) and the velocity derivative's filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionControl<T: Real> {
    vel_int: Vector3<T>,
    vel_dot: Derivative<T>,
}

impl<T: Real> PositionControl<T> {
    /// A controller at rest, its velocity derivative low-passed at
    /// `veld_lp` (Hz).
    pub fn new(veld_lp: T) -> Self {
        Self {
            vel_int: Vector3::zeros(),
            vel_dot: Derivative::new(veld_lp),
        }
    }

    /// The velocity integrator i_v (m/s²).
    pub fn integrator(&self) -> Vector3<T> {
        self.vel_int
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.vel_int = Vector3::zeros();
        self.vel_dot.reset();
    }

    /// One step of period `dt` (s) at position `pos` and velocity `vel`
    /// toward `r` (its position, velocity and acceleration feed forward).
    pub fn update(
        &mut self,
        k: &PositionGains<T>,
        pos: &Vector3<T>,
        vel: &Vector3<T>,
        r: &Reference<T>,
        dt: T,
    ) -> ThrustSetpoint<T> {
        // Position P with the velocity feedforward, the P part first.
        let vel_sp_pos = (r.pos - pos).component_mul(&k.pos_p);
        let xy = constrain_xy(&vel_sp_pos.xy(), &r.vel.xy(), k.vel_max_xy);
        let vz = select::clamp(vel_sp_pos.z + r.vel.z, -k.vel_max_down, k.vel_max_up);
        let vel_sp = Vector3::new(xy.x, xy.y, vz);

        // Velocity PID, D on the measurement, with the acceleration feedforward.
        let mut e_v = vel_sp - vel;
        let vel_dot = self.vel_dot.update(vel, dt);
        let acc_sp =
            r.acc + e_v.component_mul(&k.vel_p) + self.vel_int - vel_dot.component_mul(&k.vel_d);

        // Acceleration to thrust: the thrust axis from the horizontal
        // demand and g (tilt decoupled from the vertical demand), tilted
        // back to the limit, the collective from the vertical demand.
        let axis = Vector3::new(acc_sp.x, acc_sp.y, k.g);
        let (body_z, tilt_limited) = limit_tilt(
            &(axis * (T::one() / axis.norm())),
            k.tilt_max_sin,
            k.tilt_max_cos,
        );
        let raw = (acc_sp.z * k.hover_per_g + k.hover) / body_z.z;
        let collective = select::max(raw, k.thr_min);
        let mut thrust = body_z * collective;
        let mut limited = collective != raw;

        // Vertical anti-windup: no integration further into a thrust limit.
        if (thrust.z <= k.thr_min && e_v.z <= T::zero())
            || (thrust.z >= k.thr_max && e_v.z >= T::zero())
        {
            e_v.z = T::zero();
        }

        // The vertical demand first, keeping a horizontal margin (compared
        // in squares, t_z > 0: a root only where a limit cuts).
        let xy_sq = thrust.xy().norm_squared();
        let max_sq = k.thr_max * k.thr_max;
        let kept_sq = select::min(xy_sq, k.thr_xy_marg * k.thr_xy_marg);
        let z_max_sq = select::max(max_sq - kept_sq, T::zero());
        if thrust.z * thrust.z > z_max_sq {
            thrust.z = math::sqrt(z_max_sq);
            limited = true;
        }
        let xy_max_sq = select::max(max_sq - thrust.z * thrust.z, T::zero());
        if xy_sq > xy_max_sq {
            let scale = math::sqrt(xy_max_sq / xy_sq);
            thrust.x *= scale;
            thrust.y *= scale;
            limited = true;
        }

        // Horizontal tracking anti-windup, only while saturated.
        let produced = thrust.xy() * k.g_per_hover;
        let demanded = acc_sp.xy();
        if demanded.norm_squared() > produced.norm_squared() {
            let arw = (demanded - produced) * k.arw_gain;
            e_v.x -= arw.x;
            e_v.y -= arw.y;
        }
        self.vel_int += e_v.component_mul(&k.vel_i) * dt;
        self.vel_int.z = select::clamp(self.vel_int.z, -k.g, k.g);

        ThrustSetpoint {
            thrust,
            pos_error: pos - r.pos,
            tilt_limited,
            thrust_limited: limited,
        }
    }
}

/// `ControlMath::constrainXY`: v0 + v1 held to length `max`, v0 (the
/// position P part) kept first: v0 + v1 if it fits, else v0 + s·v1 with
/// the s ∈ [0, 1] that reaches `max`, or v0 alone shortened to `max` when
/// it does not fit by itself.
pub fn constrain_xy<T: Real>(v0: &Vector2<T>, v1: &Vector2<T>, max: T) -> Vector2<T> {
    let sum = v0 + v1;
    if sum.norm_squared() <= max * max {
        return sum;
    }
    let n0 = v0.norm();
    if n0 >= max {
        return v0 * (max / n0);
    }
    // |v0 + s·v1|² = max²: a·s² + b·s + c = 0 with a > 0 (v1 ≠ 0 here, or
    // the sum would fit), c < 0, so the positive root is in (0, 1).
    let a = v1.norm_squared();
    let b = v0.dot(v1) * lit(2.0);
    let c = n0 * n0 - max * max;
    let s = (-b + math::sqrt(b * b - a * c * lit(4.0))) / (a * lit(2.0));
    v0 + v1 * s
}

/// `ControlMath::limitTilt` about the world's up axis: the unit vector
/// `b` turned toward up, in its vertical plane, to the tilt whose sine and
/// cosine are `s_max`, `c_max` when it is tilted further; and whether it
/// was. A vector with no horizontal part leans toward +x, as PX4's corner
/// case.
pub fn limit_tilt<T: Real>(b: &Vector3<T>, s_max: T, c_max: T) -> (Vector3<T>, bool) {
    if b.z >= c_max {
        return (*b, false);
    }
    let h = b.xy();
    let n = h.norm();
    let dir = if n > T::default_epsilon() {
        h / n
    } else {
        Vector2::new(T::one(), T::zero())
    };
    (Vector3::new(dir.x * s_max, dir.y * s_max, c_max), true)
}
