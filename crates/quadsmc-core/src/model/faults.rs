//! Actuator faults, applied between the controller and the plant through the
//! mixer: commanded inputs → rotor speeds (the actuator model) → fault →
//! the inputs the plant sees.
//!
//! With wᵢ = Ωᵢ² the squared rotor speeds the actuator delivers (signed for
//! an ideal actuator, so that an unreachable command still passes through
//! unchanged when no fault is active), each active fault changes the
//! effective wᵢ and the plant receives the mixer's forward map of them:
//!
//! ```text
//! loss of effectiveness f of rotor i:  wᵢ,eff = (1 − f)·wᵢ  (its thrust b·wᵢ and torque d·wᵢ scale by 1 − f)
//! stuck rotor i at Ω_s:                 wᵢ,eff = Ω_s²,  Ωᵢ = Ω_s
//! thrust bias β:                        u1 ← u1 + β
//! u = [b Σw, b(w4 − w2), b(w1 − w3), d(−w1 + w2 − w3 + w4)]
//! ```
//!
//! A rotor with lost effectiveness keeps spinning at its commanded speed
//! (the residual Ω of the gyroscopic terms uses it); a stuck rotor's speed
//! is the stuck value.

use nalgebra::Vector4;

use crate::mixer::{residual, Mixer};
use crate::model::actuator::Actuation;
use crate::real::Real;

/// How many faults a [`Faults`] set holds.
pub const MAX_FAULTS: usize = 8;

/// One actuator fault, active from time `t0` on.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Fault<T: Real> {
    /// Rotor `motor` (0-based, 0..=3) loses the fraction `fraction` ∈ [0, 1]
    /// of its thrust and torque.
    LossOfEffectiveness {
        /// 0-based rotor index.
        motor: usize,
        /// Lost fraction f.
        fraction: T,
        /// Onset (s).
        t0: T,
    },
    /// Rotor `motor` (0-based) runs at `speed` (rad/s) whatever is commanded.
    Stuck {
        /// 0-based rotor index.
        motor: usize,
        /// Held speed Ω_s (rad/s).
        speed: T,
        /// Onset (s).
        t0: T,
    },
    /// `bias` (N) added to the total thrust u1.
    ThrustBias {
        /// Added thrust (N).
        bias: T,
        /// Onset (s).
        t0: T,
    },
}

impl<T: Real> Fault<T> {
    fn onset(&self) -> T {
        match *self {
            Fault::LossOfEffectiveness { t0, .. }
            | Fault::Stuck { t0, .. }
            | Fault::ThrustBias { t0, .. } => t0,
        }
    }
}

/// A fixed-capacity set of faults (no heap).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Faults<T: Real> {
    list: [Option<Fault<T>>; MAX_FAULTS],
}

impl<T: Real> Default for Faults<T> {
    fn default() -> Self {
        Self {
            list: [None; MAX_FAULTS],
        }
    }
}

/// The set already holds [`MAX_FAULTS`] faults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FaultsFull;

impl core::fmt::Display for FaultsFull {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "at most {MAX_FAULTS} faults")
    }
}

impl core::error::Error for FaultsFull {}

impl<T: Real> Faults<T> {
    /// No faults.
    pub fn none() -> Self {
        Self::default()
    }

    /// Adds a fault.
    pub fn push(&mut self, fault: Fault<T>) -> Result<(), FaultsFull> {
        match self.list.iter_mut().find(|f| f.is_none()) {
            Some(slot) => {
                *slot = Some(fault);
                Ok(())
            }
            None => Err(FaultsFull),
        }
    }

    /// Whether the set holds no fault.
    pub fn is_empty(&self) -> bool {
        self.list.iter().all(Option::is_none)
    }

    /// The faults in the set.
    pub fn iter(&self) -> impl Iterator<Item = &Fault<T>> {
        self.list.iter().flatten()
    }

    /// The actuation the plant sees at time `t` when the healthy actuators
    /// deliver `healthy` (see the module documentation). With no active
    /// fault, `healthy` is returned unchanged.
    pub fn apply(&self, t: T, mixer: &Mixer<T>, healthy: &Actuation<T>) -> Actuation<T> {
        if !self.iter().any(|f| t >= f.onset()) {
            return *healthy;
        }
        let faults = self.rotor_faults(t);
        let mut w = mixer.squared_speeds(&healthy.inputs);
        let mut speeds = healthy.rotor_speeds;
        for (i, stuck) in faults.stuck.iter().enumerate() {
            if let (Some(s), Some(wi), Some(si)) = (stuck, w.get_mut(i), speeds.get_mut(i)) {
                *wi = *s * *s;
                *si = *s;
            }
        }
        let mut inputs = forward(mixer, &w.component_mul(&faults.effectiveness));
        inputs.x += faults.thrust_bias;
        Actuation {
            inputs,
            rotor_speeds: speeds,
            omega_r: residual(&speeds),
            clipped: healthy.clipped,
        }
    }
}

/// What the active faults do to the rotors of the rigid-body plant
/// ([`crate::model::rigid_body::RigidBody::set_faults`]) and, through
/// [`Faults::apply`], to the mixer's: the share of each rotor's thrust
/// b·Ωᵢ² and torque d·Ωᵢ² left, the speed of a stuck rotor, and the bias
/// of the collective thrust.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorFaults<T: Real> {
    /// 1 − f per rotor: the share of its thrust and torque left.
    pub effectiveness: Vector4<T>,
    /// The speed a stuck rotor runs at, whatever is commanded (rad/s).
    pub stuck: [Option<T>; 4],
    /// Added to the collective thrust (N).
    pub thrust_bias: T,
}

impl<T: Real> RotorFaults<T> {
    /// Healthy rotors.
    pub fn none() -> Self {
        Self {
            effectiveness: Vector4::repeat(T::one()),
            stuck: [None; 4],
            thrust_bias: T::zero(),
        }
    }
}

impl<T: Real> Default for RotorFaults<T> {
    fn default() -> Self {
        Self::none()
    }
}

impl<T: Real> Faults<T> {
    /// The faults active at time `t`, taken in the order of the set: losses
    /// multiply, a rotor sticking runs at its speed with the losses before
    /// it dropped (the later ones still apply), biases add.
    pub fn rotor_faults(&self, t: T) -> RotorFaults<T> {
        let mut out = RotorFaults::none();
        for fault in self.iter().filter(|f| t >= f.onset()) {
            match *fault {
                Fault::LossOfEffectiveness {
                    motor, fraction, ..
                } => {
                    if let Some(k) = out.effectiveness.get_mut(motor) {
                        *k *= T::one() - fraction;
                    }
                }
                Fault::Stuck { motor, speed, .. } => {
                    if let (Some(slot), Some(k)) =
                        (out.stuck.get_mut(motor), out.effectiveness.get_mut(motor))
                    {
                        *slot = Some(speed);
                        *k = T::one();
                    }
                }
                Fault::ThrustBias { bias, .. } => out.thrust_bias += bias,
            }
        }
        out
    }
}

/// The mixer's forward map of squared speeds w.
fn forward<T: Real>(mixer: &Mixer<T>, w: &Vector4<T>) -> Vector4<T> {
    let (b, d) = (mixer.thrust_factor, mixer.drag_factor);
    Vector4::new(
        b * (w.x + w.y + w.z + w.w),
        b * (w.w - w.y),
        b * (w.x - w.z),
        d * (-w.x + w.y - w.z + w.w),
    )
}
