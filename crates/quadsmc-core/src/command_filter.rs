//! A second-order command filter that turns the desired roll and pitch of
//! the position loop into smooth references with the first and second
//! derivatives the attitude laws need (φ̇d, φ̈d are not given by the paper).

use crate::Real;

/// Critically damped second-order filter
///
/// ```text
/// ẍ_f = ω²(u − x_f) − 2ω·ẋ_f
/// ```
///
/// discretised exactly for an input held over each step (so it is stable
/// and overshoot-free at any step size): with e = x_f − u, k = ẋ_f + ω·e,
///
/// ```text
/// e⁺ = (e + k·h)·e^{−ωh},  ẋ_f⁺ = (ẋ_f − ω·k·h)·e^{−ωh}
/// ```
///
/// Its step response never overshoots, so a limited input gives a limited
/// output. The first input initialises it at rest (no start-up transient).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandFilter<T: Real> {
    /// Natural frequency ω (rad/s).
    pub omega: T,
    x: T,
    v: T,
    started: bool,
}

/// A filtered command with its derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filtered<T: Real> {
    /// x_f.
    pub value: T,
    /// ẋ_f.
    pub rate: T,
    /// ẍ_f.
    pub acc: T,
}

impl<T: Real> CommandFilter<T> {
    /// A filter of natural frequency `omega` (rad/s).
    pub fn new(omega: T) -> Self {
        Self {
            omega,
            x: T::zero(),
            v: T::zero(),
            started: false,
        }
    }

    /// Forget the past: the next input starts the filter again.
    pub fn reset(&mut self) {
        *self = Self::new(self.omega);
    }

    /// Advance by `h` with the input `u` held over the step.
    pub fn update(&mut self, u: T, h: T) -> Filtered<T> {
        let w = self.omega;
        if !self.started {
            self.x = u;
            self.v = T::zero();
            self.started = true;
        } else {
            let e = self.x - u;
            let k = self.v + w * e;
            let decay = (-w * h).exp();
            self.x = u + (e + k * h) * decay;
            self.v = (self.v - w * k * h) * decay;
        }
        let two = T::one() + T::one();
        Filtered {
            value: self.x,
            rate: self.v,
            acc: w * w * (u - self.x) - two * w * self.v,
        }
    }
}
