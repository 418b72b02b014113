//! Lumped disturbance models Δ(t).

use nalgebra::Vector3;

use crate::math;
use crate::real::{lit, Real};
use crate::state::Lumped;

/// A lumped disturbance Δ1..Δ6 as a function of time.
pub trait Disturbance<T: Real> {
    /// Δ(t).
    fn delta(&self, t: T) -> Lumped<T>;
}

/// Δ = 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoDisturbance;

impl<T: Real> Disturbance<T> for NoDisturbance {
    fn delta(&self, _t: T) -> Lumped<T> {
        Lumped::zero()
    }
}

/// The paper's sinusoids, scaled: Δ1,2,3 = k·cos(0.5t + 0.1) and
/// Δ4,5,6 = k·sin(t + 0.1), with k = 1 in the paper.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PaperSinusoids<T: Real> {
    /// k, the scale of every channel (1 in the paper).
    pub scale: T,
}

impl<T: Real> PaperSinusoids<T> {
    /// The paper's disturbance (k = 1).
    pub fn paper() -> Self {
        Self { scale: T::one() }
    }
}

impl<T: Real> Disturbance<T> for PaperSinusoids<T> {
    fn delta(&self, t: T) -> Lumped<T> {
        let att = self.scale * math::cos(t * lit(0.5) + lit(0.1));
        let pos = self.scale * math::sin(t + lit(0.1));
        Lumped {
            att: Vector3::repeat(att),
            pos: Vector3::repeat(pos),
        }
    }
}

/// A constant Δ.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Constant<T: Real>(pub Lumped<T>);

impl<T: Real> Disturbance<T> for Constant<T> {
    fn delta(&self, _t: T) -> Lumped<T> {
        self.0
    }
}

/// Δ = 0 before `t_step`, `value` from `t_step` on.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Step<T: Real> {
    /// The time of the step (s).
    pub t_step: T,
    /// Δ after the step.
    pub value: Lumped<T>,
}

impl<T: Real> Disturbance<T> for Step<T> {
    fn delta(&self, t: T) -> Lumped<T> {
        if t >= self.t_step {
            self.value
        } else {
            Lumped::zero()
        }
    }
}
