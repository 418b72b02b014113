//! The actuator models between a controller's commanded inputs and the
//! plant: ideal (the paper's assumption) or rotor-limited.

use nalgebra::Vector4;

use crate::mixer::{residual, Mixer, RotorSpeeds};
use crate::real::Real;

/// What the actuators deliver to the plant for a commanded input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuation<T: Real> {
    /// The inputs [u1, u2, u3, u4] the plant receives.
    pub inputs: Vector4<T>,
    /// Rotor speeds Ω1..Ω4 (rad/s).
    pub rotor_speeds: Vector4<T>,
    /// Residual rotor speed Ω (rad/s).
    pub omega_r: T,
    /// True when the commanded rotor speeds fall outside [Ω_min, Ω_max]:
    /// the rotor-limited actuator held them, so the plant's inputs
    /// changed; the ideal one delivers the inputs all the same (the same
    /// test on both, so that "rotors at a limit" means one thing).
    pub clipped: bool,
}

/// The actuator model between the controller and the plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Actuator<T: Real> {
    /// The paper's assumption: the plant receives the commanded inputs
    /// unchanged; rotor speeds (and Ω) are those of an unlimited mixer.
    Ideal(Mixer<T>),
    /// Rotor speeds held inside their limits; the plant receives the inputs
    /// those speeds produce.
    Limited(Mixer<T>),
}

impl<T: Real> Actuator<T> {
    /// The actuation for a commanded input.
    pub fn apply(&self, u: &Vector4<T>) -> Actuation<T> {
        match self {
            Actuator::Ideal(mixer) => {
                let RotorSpeeds { speeds, clipped } = mixer.unlimited_speeds(u);
                Actuation {
                    inputs: *u,
                    rotor_speeds: speeds,
                    omega_r: residual(&speeds),
                    clipped,
                }
            }
            Actuator::Limited(mixer) => {
                let RotorSpeeds { speeds, clipped } = mixer.rotor_speeds(u);
                Actuation {
                    inputs: mixer.inputs(&speeds),
                    rotor_speeds: speeds,
                    omega_r: residual(&speeds),
                    clipped,
                }
            }
        }
    }
}
