//! Control allocation: the controllers' inputs as rotor speeds of a frame,
//! inside the rotors' limits, giving up yaw first, then collective thrust,
//! then roll and pitch together (direction kept), in the spirit of PX4's
//! sequential desaturation.
//!
//! The inputs u = [u1, u2, u3, u4] ask for the thrust and body torques
//! (T, τ) = (u1, l·u2, l·u3, u4) (the paper's inputs, whatever the frame).
//! With wᵢ = Ωᵢ² and the frame's effectiveness (T, τ) = B·w (see
//! [`crate::frame`]), A = B⁻¹ and the columns a_T, a_x, a_y, a_z
//! of A:
//!
//! ```text
//! 1. roll and pitch:  w = a_T·T + k·(a_x·τx + a_y·τy),  k = 1, or the largest
//!                     k ≤ 1 whose spread of w fits [Ω_min², Ω_max²]
//! 2. thrust:          w += δ·a_T, the smallest |δ| that brings w inside
//! 3. yaw:             w += s·a_z·τz, the largest s ∈ [0, 1] that keeps it inside
//! ```
//!
//! (the frames here are symmetric, so a_T is uniform and the thrust shift
//! moves every rotor alike). A reachable input is allocated exactly.

use nalgebra::{Matrix4, Vector4};

use crate::frame::Frame;
use crate::math;
use crate::params::Params;
use crate::real::Real;
use crate::select;

/// Rotor speeds for an input, and what of it they deliver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allocated<T: Real> {
    /// Ω1..Ω4 (rad/s), inside [Ω_min, Ω_max].
    pub speeds: Vector4<T>,
    /// The share k ∈ [0, 1] of the roll and pitch torque delivered.
    pub roll_pitch: T,
    /// The change of collective thrust δ (N) made to fit the rotors.
    pub thrust_shift: T,
    /// The share s ∈ [0, 1] of the yaw torque delivered.
    pub yaw: T,
}

impl<T: Real> Allocated<T> {
    /// True when the rotors could not deliver the input as asked.
    pub fn saturated(&self) -> bool {
        self.roll_pitch < T::one() || self.yaw < T::one() || self.thrust_shift != T::zero()
    }
}

/// The allocation of one vehicle's frame, prepared once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allocation<T: Real> {
    /// B: squared speeds to the wrench (T, τx, τy, τz).
    effectiveness: Matrix4<T>,
    /// A = B⁻¹.
    inverse: Matrix4<T>,
    arm_length: T,
    w_min: T,
    w_max: T,
}

impl<T: Real> Allocation<T> {
    /// The allocation of the vehicle `params` with its rotors in `frame`,
    /// or `None` when B is singular (it is not for a valid `Params`).
    pub fn new(params: &Params<T>, frame: Frame) -> Option<Self> {
        let (positions, signs) = frame.geometry(params.arm_length);
        let (b, d) = (params.thrust_factor, params.drag_factor);
        let mut effectiveness = Matrix4::zeros();
        for (i, (r, s)) in positions.iter().zip(signs.iter()).enumerate() {
            effectiveness.set_column(i, &Vector4::new(b, r.y * b, -r.x * b, *s * d));
        }
        Some(Self {
            inverse: effectiveness.try_inverse()?,
            effectiveness,
            arm_length: params.arm_length,
            w_min: params.omega_min * params.omega_min,
            w_max: params.omega_max * params.omega_max,
        })
    }

    /// The rotor speeds for the inputs `u` (steps 1–3 of the module
    /// documentation). The controllers' outputs are finite (or their safe
    /// output); a NaN in `u` gives Ω_min on the rotors it reaches and NaN
    /// shares.
    pub fn allocate(&self, u: &Vector4<T>) -> Allocated<T> {
        let (lo, hi) = (self.w_min, self.w_max);
        let col = |j: usize| self.inverse.column(j).into_owned();
        let (a_t, a_x, a_y, a_z) = (col(0), col(1), col(2), col(3));
        let l = self.arm_length;
        let base = a_t * u.x;
        let tilt = a_x * (l * u.y) + a_y * (l * u.z);
        let spread = |v: &Vector4<T>| v.max() - v.min();
        let room = hi - lo;
        let tilt_spread = spread(&tilt);
        let roll_pitch = if tilt_spread > room {
            room / tilt_spread
        } else {
            T::one()
        };
        let mut w = base + tilt * roll_pitch;
        // a_T is uniform: shift every rotor by the same amount.
        let per_newton = a_t.mean();
        let shift_up = select::max(lo - w.min(), T::zero());
        let shift_down = select::max(w.max() - hi, T::zero());
        let dw = shift_up - shift_down;
        w += Vector4::repeat(dw);
        let thrust_shift = dw / per_newton;
        let yaw_dir = a_z * u.w;
        let mut yaw = T::one();
        for (wi, di) in w.iter().zip(yaw_dir.iter()) {
            let limit = if *di > T::zero() {
                (hi - *wi) / *di
            } else if *di < T::zero() {
                (lo - *wi) / *di
            } else {
                T::one()
            };
            yaw = select::min(yaw, limit);
        }
        let yaw = select::clamp(yaw, T::zero(), T::one());
        w += yaw_dir * yaw;
        let speeds = w.map(|wi| math::sqrt(select::clamp(wi, lo, hi)));
        Allocated {
            speeds,
            roll_pitch,
            thrust_shift,
            yaw,
        }
    }

    /// The inputs [u1, u2, u3, u4] rotor speeds `speeds` produce (the
    /// forward map B, with u2, u3 the roll and pitch torques over l).
    pub fn inputs(&self, speeds: &Vector4<T>) -> Vector4<T> {
        let wrench = self.effectiveness * speeds.component_mul(speeds);
        let inv_l = T::one() / self.arm_length;
        Vector4::new(wrench.x, wrench.y * inv_l, wrench.z * inv_l, wrench.w)
    }
}
