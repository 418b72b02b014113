//! Rotor speeds from the inputs and back (plus configuration, and the
//! inverse on any [`Frame`] for the controllers' Ω) and the residual rotor
//! speed Ω; the actuator models that use them are in
//! [`crate::model::actuator`].

use nalgebra::Vector4;

use crate::frame::Frame;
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
        let speeds = w.map(|wi| math::sqrt(select::clamp(wi, lo, hi)));
        RotorSpeeds {
            speeds,
            clipped: self.beyond_limits(&w),
        }
    }

    /// The speeds an unlimited motor set would run at for `u`: wᵢ floored
    /// at zero only, so the gyroscopic Ω of an ideal actuator is defined;
    /// `clipped` says whether any falls outside `[omega_min, omega_max]`
    /// (a limited set would have held it).
    pub fn unlimited_speeds(&self, u: &Vector4<T>) -> RotorSpeeds<T> {
        let w = self.squared_speeds(u);
        RotorSpeeds {
            speeds: w.map(|wi| math::sqrt(select::max(wi, T::zero()))),
            clipped: self.beyond_limits(&w),
        }
    }

    /// Whether a squared speed wᵢ falls outside [Ω_min², Ω_max²] (NaN
    /// does).
    fn beyond_limits(&self, w: &Vector4<T>) -> bool {
        let lo = self.omega_min * self.omega_min;
        let hi = self.omega_max * self.omega_max;
        w.iter().any(|&wi| !(wi >= lo && wi <= hi))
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

/// The map from inputs to rotor speeds of a frame, prepared once for a
/// loop that runs it every step: 1/b, 1/d, the squared speed limits and
/// where the rotors sit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseMixer<T: Real> {
    inv_b: T,
    inv_d: T,
    w_min: T,
    w_max: T,
    frame: Frame,
}

impl<T: Real> InverseMixer<T> {
    /// The inverse of `mixer` (the paper's plus frame).
    pub fn new(mixer: &Mixer<T>) -> Self {
        Self {
            inv_b: T::one() / mixer.thrust_factor,
            inv_d: T::one() / mixer.drag_factor,
            w_min: mixer.omega_min * mixer.omega_min,
            w_max: mixer.omega_max * mixer.omega_max,
            frame: Frame::Plus,
        }
    }

    /// The same rotors on `frame`: the inverse of the map from squared
    /// rotor speeds to the inputs there ([`Frame::effectiveness`], with
    /// u2, u3 the roll and pitch torques over l).
    pub fn on_frame(self, frame: Frame) -> Self {
        Self { frame, ..self }
    }

    /// The squared rotor speeds wᵢ = Ωᵢ² that produce `u` exactly on the
    /// frame; some may be negative when `u` is not reachable. On the plus
    /// frame (the inverse of [`Mixer`]'s map):
    ///
    /// ```text
    /// w1 = (u1/b − u4/d)/4 + u3/(2b),  w3 = (u1/b − u4/d)/4 − u3/(2b)
    /// w2 = (u1/b + u4/d)/4 − u2/(2b),  w4 = (u1/b + u4/d)/4 + u2/(2b)
    /// ```
    ///
    /// On the X frame (rotors at l/√2·(1, 1), (1, −1), (−1, −1), (−1, 1),
    /// reaction signs +, −, +, −), with r = √2·u2/(4b), p = √2·u3/(4b):
    ///
    /// ```text
    /// w1 = (u1/b + u4/d)/4 + r − p,  w3 = (u1/b + u4/d)/4 − r + p
    /// w2 = (u1/b − u4/d)/4 − r − p,  w4 = (u1/b − u4/d)/4 + r + p
    /// ```
    #[inline(always)]
    pub fn squared_speeds(&self, u: &Vector4<T>) -> Vector4<T> {
        let quarter: T = lit(0.25);
        let thrust = u.x * self.inv_b;
        let yaw = u.w * self.inv_d;
        match self.frame {
            Frame::Plus => {
                let half: T = lit(0.5);
                let odd = (thrust - yaw) * quarter;
                let even = (thrust + yaw) * quarter;
                let (pitch, roll) = (u.z * self.inv_b * half, u.y * self.inv_b * half);
                Vector4::new(odd + pitch, even - roll, odd - pitch, even + roll)
            }
            Frame::X => {
                let diagonal: T = lit(core::f64::consts::SQRT_2 / 4.0);
                let odd = (thrust + yaw) * quarter;
                let even = (thrust - yaw) * quarter;
                let (roll, pitch) = (u.y * self.inv_b * diagonal, u.z * self.inv_b * diagonal);
                Vector4::new(
                    odd + roll - pitch,
                    even - roll - pitch,
                    odd - roll + pitch,
                    even + roll + pitch,
                )
            }
        }
    }

    /// The speeds to command for `u`: each √wᵢ with wᵢ held inside
    /// [Ω_min², Ω_max²], the speeds of [`Mixer::rotor_speeds`] without
    /// its flag on the plus frame.
    #[inline(always)]
    pub fn commanded_speeds(&self, u: &Vector4<T>) -> Vector4<T> {
        self.squared_speeds(u)
            .map(|w| math::sqrt(select::clamp(w, self.w_min, self.w_max)))
    }

    /// The residual rotor speed Ω of the gyroscopic terms for rotor speeds
    /// `speeds` on the frame, −Σ sᵢ·Ωᵢ with sᵢ the rotors' reaction
    /// signs: [`residual`] on the plus frame, its negative on the X frame
    /// (as the rigid-body plant's `RigidBody::residual`).
    #[inline(always)]
    pub fn residual(&self, speeds: &Vector4<T>) -> T {
        match self.frame {
            Frame::Plus => residual(speeds),
            Frame::X => -residual(speeds),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix4;

    /// Each frame's closed form inverts the frame's effectiveness B:
    /// B·w = (u1, l·u2, l·u3, u4), and its residual is −Σ sᵢ·Ωᵢ.
    #[test]
    fn each_frame_inverts_its_effectiveness() {
        let params = Params::<f64>::paper();
        let mixer = Mixer::new(&params);
        let l = params.arm_length;
        for frame in [Frame::Plus, Frame::X] {
            let b: Matrix4<f64> = frame.effectiveness(l, params.thrust_factor, params.drag_factor);
            let inverse = InverseMixer::new(&mixer).on_frame(frame);
            for u in [
                Vector4::new(19.62, 0.0, 0.0, 0.0),
                Vector4::new(25.0, 2.0, -1.5, 0.1),
                Vector4::new(20.0, -3.0, 4.0, -0.2),
            ] {
                let wrench = b * inverse.squared_speeds(&u);
                let asked = Vector4::new(u.x, l * u.y, l * u.z, u.w);
                assert!(
                    (wrench - asked).norm() < 1e-9 * asked.norm(),
                    "{frame:?} {u:?}"
                );
            }
            let speeds = Vector4::new(400.0, 410.0, 395.0, 380.0);
            let signs: Vector4<f64> = frame.yaw_signs();
            assert!((inverse.residual(&speeds) + signs.dot(&speeds)).abs() < 1e-9);
        }
    }
}
