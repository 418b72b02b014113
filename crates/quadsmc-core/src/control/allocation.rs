//! Control allocation: the controllers' inputs as rotor speeds of a frame,
//! inside the rotors' limits, giving up yaw first, then roll and pitch
//! together (direction kept), and never raising the collective thrust to
//! make room: PX4's sequential desaturation with airmode off.
//!
//! The inputs u = [u1, u2, u3, u4] ask for the thrust and body torques
//! (T, τ) = (u1, l·u2, l·u3, u4) (the paper's inputs, whatever the frame).
//! With wᵢ = Ωᵢ² and the frame's effectiveness (T, τ) = B·w (see
//! [`crate::frame`]), A = B⁻¹ and its columns a_T, a_x, a_y, a_z (a_T is
//! uniform for the symmetric frames here, so the thrust moves every rotor
//! alike), the speeds are w = c·1 + k·(a_x·τx + a_y·τy) + s·a_z·τz with
//!
//! ```text
//! c0 = a_T·T, the level the thrust asks for; r = a_x·τx + a_y·τy, its extremes r⁺ ≥ 0 ≥ r⁻
//! 1. level:  c = c0, lowered toward c* = (hi·(−r⁻) + lo·r⁺)/(r⁺ − r⁻) only as far
//!            as roll and pitch need (never raised, except up to lo), within [lo, hi]
//! 2. roll and pitch:  k = min(1, (hi − c)/r⁺, (c − lo)/(−r⁻))
//! 3. yaw:  the largest s ∈ [0, 1] that keeps every wᵢ in [lo, hi]
//! ```
//!
//! with [lo, hi] = [Ω_min², Ω_max²]. A reachable input is allocated exactly.

use nalgebra::{Matrix4, Vector4};

use crate::control::controller::ActuatorSaturation;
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

    /// What was cut, for the controller's anti-windup
    /// ([`crate::Controller::set_actuator_saturation`]): roll and pitch
    /// together (they are scaled together), yaw, the thrust.
    pub fn saturation(&self) -> ActuatorSaturation {
        let rp = self.roll_pitch < T::one();
        ActuatorSaturation {
            torque: [rp, rp, self.yaw < T::one()],
            thrust: self.thrust_shift != T::zero(),
        }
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
        let effectiveness =
            frame.effectiveness(params.arm_length, params.thrust_factor, params.drag_factor);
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
    /// output); an input with a NaN or infinite component gets every rotor
    /// at Ω_min and zero shares.
    pub fn allocate(&self, u: &Vector4<T>) -> Allocated<T> {
        let (lo, hi) = (self.w_min, self.w_max);
        if !u.iter().all(|x| x.is_finite()) {
            return Allocated {
                speeds: Vector4::repeat(math::sqrt(lo)),
                roll_pitch: T::zero(),
                thrust_shift: T::zero(),
                yaw: T::zero(),
            };
        }
        let col = |j: usize| self.inverse.column(j).into_owned();
        let (a_t, a_x, a_y, a_z) = (col(0), col(1), col(2), col(3));
        let l = self.arm_length;
        let per_newton = a_t.mean();
        let c0 = per_newton * u.x;
        let r = a_x * (l * u.y) + a_y * (l * u.z);
        let (r_hi, r_lo) = (
            select::max(r.max(), T::zero()),
            select::min(r.min(), T::zero()),
        );
        let span = r_hi - r_lo;
        let balanced = if span > T::zero() {
            (hi * -r_lo + lo * r_hi) / span
        } else {
            c0
        };
        let level = select::max(select::min(c0, balanced), select::min(c0, hi - r_hi));
        let c = select::clamp(level, lo, hi);
        let mut roll_pitch = T::one();
        if r_hi > T::zero() {
            roll_pitch = select::min(roll_pitch, (hi - c) / r_hi);
        }
        if r_lo < T::zero() {
            roll_pitch = select::min(roll_pitch, (c - lo) / -r_lo);
        }
        let roll_pitch = select::clamp(roll_pitch, T::zero(), T::one());
        let mut w = Vector4::repeat(c) + r * roll_pitch;
        let yaw_dir = a_z * u.w;
        let mut yaw = T::one();
        for (wi, di) in w.iter().zip(yaw_dir.iter()) {
            if *di > T::zero() {
                yaw = select::min(yaw, (hi - *wi) / *di);
            } else if *di < T::zero() {
                yaw = select::min(yaw, (lo - *wi) / *di);
            }
        }
        let yaw = select::clamp(yaw, T::zero(), T::one());
        w += yaw_dir * yaw;
        let speeds = w.map(|wi| math::sqrt(select::clamp(wi, lo, hi)));
        Allocated {
            speeds,
            roll_pitch,
            thrust_shift: (c - c0) / per_newton,
            yaw,
        }
    }

    /// The rotor speeds for the inputs `u` by clipping each rotor on its
    /// own, the mixer of RotorPy's `cmd_ctbm` and of many flight stacks:
    ///
    /// ```text
    /// w = A·(T, τ),   wᵢ ← clamp(wᵢ, lo, hi),   Ωᵢ = √wᵢ
    /// ```
    ///
    /// A clipped rotor changes every axis at once (the thrust, and the
    /// torques the other rotors balanced), which nothing here reports to
    /// the controller. The shares say what the clipped rotors delivered of
    /// the asked roll and pitch torque (its projection on the asked one,
    /// held to [0, 1]) and of the yaw torque, and the thrust's change;
    /// exactly 1, 1 and 0 when no rotor clipped. Non-finite inputs as
    /// [`Allocation::allocate`].
    pub fn clip(&self, u: &Vector4<T>) -> Allocated<T> {
        let (lo, hi) = (self.w_min, self.w_max);
        if !u.iter().all(|x| x.is_finite()) {
            return self.allocate(u);
        }
        let l = self.arm_length;
        let asked = Vector4::new(u.x, l * u.y, l * u.z, u.w);
        let w = self.inverse * asked;
        let held = w.map(|wi| select::clamp(wi, lo, hi));
        let speeds = held.map(math::sqrt);
        if held == w {
            return Allocated {
                speeds,
                roll_pitch: T::one(),
                thrust_shift: T::zero(),
                yaw: T::one(),
            };
        }
        let got = self.effectiveness * held;
        let asked_xy = asked.y * asked.y + asked.z * asked.z;
        let share = |num: T, den: T| {
            if den > T::zero() {
                select::clamp(num / den, T::zero(), T::one())
            } else {
                T::one()
            }
        };
        Allocated {
            speeds,
            roll_pitch: share(got.y * asked.y + got.z * asked.z, asked_xy),
            thrust_shift: got.x - asked.x,
            yaw: share(got.w * asked.w, asked.w * asked.w),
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
