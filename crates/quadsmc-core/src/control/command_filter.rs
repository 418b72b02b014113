//! A second-order command filter that turns the desired roll and pitch of
//! the position loop into smooth references with the first and second
//! derivatives the attitude laws need (φ̇d, φ̈d are not given by the paper).

use crate::math;
use crate::real::Real;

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
    /// The last step size and its e^{−ωh}, so a fixed-rate loop computes
    /// the exponential once.
    h: T,
    decay: T,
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
            h: T::zero(),
            decay: T::one(),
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
            if h != self.h {
                self.h = h;
                self.decay = math::exp(-w * h);
            }
            let decay = self.decay;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_rises_without_overshoot_and_settles() {
        let mut f = CommandFilter::new(50.0);
        f.update(0.0, 1e-3);
        let mut last: f64 = 0.0;
        for _ in 0..1000 {
            let y = f.update(1.0, 1e-3);
            assert!(y.value >= last && y.value <= 1.0);
            last = y.value;
        }
        assert!((last - 1.0).abs() < 1e-9);
    }

    #[test]
    fn exact_discretisation_matches_the_analytic_step_response() {
        // x(t) = 1 − (1 + ωt)·e^{−ωt}, ẋ = ω²t·e^{−ωt}, at any step size.
        for h in [1e-3, 1e-2, 0.1] {
            let mut f = CommandFilter::new(20.0);
            f.update(0.0, h);
            let mut t: f64 = 0.0;
            for _ in 0..5 {
                let y = f.update(1.0, h);
                t += h;
                let e = (-20.0 * t).exp();
                assert!((y.value - (1.0 - (1.0 + 20.0 * t) * e)).abs() < 1e-12);
                assert!((y.rate - 400.0 * t * e).abs() < 1e-10);
            }
        }
    }

    #[test]
    fn starts_at_the_first_input_and_reset_forgets() {
        let mut f = CommandFilter::new(50.0);
        let y = f.update(0.3, 1e-3);
        assert_eq!((y.value, y.rate, y.acc), (0.3, 0.0, 0.0));
        f.update(1.0, 1e-3);
        f.reset();
        assert_eq!(f.update(-0.2, 1e-3).value, -0.2);
    }
}
