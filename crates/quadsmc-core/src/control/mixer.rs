//! Rotor speeds from the inputs and back (plus configuration) and the
//! residual rotor speed Ω; the actuator models that use them are in
//! [`crate::model::actuator`].

use nalgebra::Vector4;

use crate::math;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;

/// The plus-configuration mixer: rotor 1 on +x, 2 on +y, 3 on −x, 4 on −y
/// as the paper labels them (labels that fit an x-forward, z-down frame;
/// in this crate's z-up frame the same torques put rotor 1 at −x and 2 at
/// −y, see [`crate::frame::Frame::Plus`]); rotors 1 and 3 spin one way, 2
/// and 4 the other. With wᵢ = Ωᵢ²:
///
/// ```text
/// u1 = b(w1 + w2 + w3 + w4)
/// u2 = b(w4 − w2)            (enters the model as (l/Ix)·u2)
/// u3 = b(w1 − w3)            (enters the model as (l/Iy)·u3)
/// u4 = d(−w1 + w2 − w3 + w4)
/// ```
///
/// From inputs to rotor speeds and back:
///
/// ```
/// use nalgebra::Vector4;
/// use quadsmc_core::{Mixer, Params};
///
/// let params = Params::<f64>::paper();
/// let mixer = Mixer::new(&params);
/// let hover = Vector4::new(params.weight(), 0.0, 0.0, 0.0);
/// let rotors = mixer.rotor_speeds(&hover);
/// assert!(!rotors.clipped && rotors.speeds.iter().all(|w| (w - rotors.speeds.x).abs() < 1e-9));
/// assert!((mixer.inputs(&rotors.speeds) - hover).norm() < 1e-9);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Mixer<T: Real> {
    /// Thrust factor b (N·s²).
    pub thrust_factor: T,
    /// Drag factor d (N·m·s²).
    pub drag_factor: T,
    /// Lowest rotor speed (rad/s).
    pub omega_min: T,
    /// Highest rotor speed (rad/s).
    pub omega_max: T,
}

/// Rotor speeds for a set of inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorSpeeds<T: Real> {
    /// Ω1..Ω4 (rad/s).
    pub speeds: Vector4<T>,
    /// True when a rotor had to be held at a speed limit.
    pub clipped: bool,
}

/// The residual rotor speed of the gyroscopic terms, Ω = Ω1 − Ω2 + Ω3 − Ω4.
pub fn residual<T: Real>(speeds: &Vector4<T>) -> T {
    speeds.x - speeds.y + speeds.z - speeds.w
}

impl<T: Real> Mixer<T> {
    /// The mixer of a parameter set.
    pub fn new(params: &Params<T>) -> Self {
        Self {
            thrust_factor: params.thrust_factor,
            drag_factor: params.drag_factor,
            omega_min: params.omega_min,
            omega_max: params.omega_max,
        }
    }

    /// The squared rotor speeds wᵢ = Ωᵢ² that produce `u` exactly, see
    /// [`InverseMixer::squared_speeds`].
    pub fn squared_speeds(&self, u: &Vector4<T>) -> Vector4<T> {
        InverseMixer::new(self).squared_speeds(u)
    }

    /// The rotor speeds for `u`, each held inside `[omega_min, omega_max]`;
    /// `clipped` says whether any was.
    pub fn rotor_speeds(&self, u: &Vector4<T>) -> RotorSpeeds<T> {
        let lo = self.omega_min * self.omega_min;
        let hi = self.omega_max * self.omega_max;
        let w = self.squared_speeds(u);
        let clipped = w.iter().any(|&wi| !(wi >= lo && wi <= hi));
        let speeds = w.map(|wi| math::sqrt(select::clamp(wi, lo, hi)));
        RotorSpeeds { speeds, clipped }
    }

    /// The speeds an unlimited motor set would run at for `u`: wᵢ floored
    /// at zero only, so the gyroscopic Ω of an ideal actuator is defined.
    pub fn unlimited_speeds(&self, u: &Vector4<T>) -> Vector4<T> {
        self.squared_speeds(u)
            .map(|wi| math::sqrt(select::max(wi, T::zero())))
    }

    /// The inputs a set of rotor speeds produces (the forward map above).
    pub fn inputs(&self, speeds: &Vector4<T>) -> Vector4<T> {
        let (b, d) = (self.thrust_factor, self.drag_factor);
        let w = speeds.component_mul(speeds);
        Vector4::new(
            b * (w.x + w.y + w.z + w.w),
            b * (w.w - w.y),
            b * (w.x - w.z),
            d * (-w.x + w.y - w.z + w.w),
        )
    }
}

/// The map from inputs to rotor speeds, prepared once for a loop that runs
/// it every step: 1/b, 1/d and the squared speed limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseMixer<T: Real> {
    inv_b: T,
    inv_d: T,
    w_min: T,
    w_max: T,
}

impl<T: Real> InverseMixer<T> {
    /// The inverse of `mixer`.
    pub fn new(mixer: &Mixer<T>) -> Self {
        Self {
            inv_b: T::one() / mixer.thrust_factor,
            inv_d: T::one() / mixer.drag_factor,
            w_min: mixer.omega_min * mixer.omega_min,
            w_max: mixer.omega_max * mixer.omega_max,
        }
    }

    /// The squared rotor speeds wᵢ = Ωᵢ² that produce `u` exactly (the
    /// inverse of [`Mixer`]'s map); some may be negative when `u` is not
    /// reachable:
    ///
    /// ```text
    /// w1 = (u1/b − u4/d)/4 + u3/(2b),  w3 = (u1/b − u4/d)/4 − u3/(2b)
    /// w2 = (u1/b + u4/d)/4 − u2/(2b),  w4 = (u1/b + u4/d)/4 + u2/(2b)
    /// ```
    #[inline(always)]
    pub fn squared_speeds(&self, u: &Vector4<T>) -> Vector4<T> {
        let (quarter, half): (T, T) = (lit(0.25), lit(0.5));
        let odd = (u.x * self.inv_b - u.w * self.inv_d) * quarter;
        let even = (u.x * self.inv_b + u.w * self.inv_d) * quarter;
        let (pitch, roll) = (u.z * self.inv_b * half, u.y * self.inv_b * half);
        Vector4::new(odd + pitch, even - roll, odd - pitch, even + roll)
    }

    /// The speeds to command for `u`: each √wᵢ with wᵢ held inside
    /// [Ω_min², Ω_max²], the speeds of [`Mixer::rotor_speeds`] without
    /// its flag.
    #[inline(always)]
    pub fn commanded_speeds(&self, u: &Vector4<T>) -> Vector4<T> {
        self.squared_speeds(u)
            .map(|w| math::sqrt(select::clamp(w, self.w_min, self.w_max)))
    }
}
