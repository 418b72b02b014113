//! Robustness options of the adaptive laws, beside projection: leakage
//! (σ-modification) and a dead zone, held in one [`AdaptationOptions`] that
//! PC and ASMC take alike. Every adaptive estimate of PC (d̂, Δ̂, â, μ̂) and
//! ASMC (k̂) goes through one shared step ([`AdaptStep::advance`]).
//!
//! For an estimate θ̂ with nominal law θ̂̇ = ρ (ρ the controller's printed
//! law, e.g. ρ = β·s for Δ̂) and initial value θ̂₀ (the controller's model):
//!
//! ```text
//! σ-modification:  θ̂̇ = ρ − σ·(θ̂ − θ̂₀)         (leakage toward θ̂₀)
//! dead zone:       θ̂̇ = 0   while |s| < δ       (s the channel's surface)
//! ```
//!
//! One step of `dt` integrates the leak exactly and the law by Euler:
//!
//! ```text
//! θ̂(k+1) = θ̂₀ + (θ̂(k) − θ̂₀)·e^{−σ·dt} + ρ·dt
//! ```
//!
//! so with ρ ≡ 0 the estimate returns to θ̂₀ as e^{−σt} for any dt (no
//! step-size limit as with an Euler leak, which overshoots for σ·dt > 2).
//! With [`Leakage::None`] the step is θ̂ + ρ·dt, bit for bit the law
//! without this module; with δ = 0 the dead zone is off (|s| < 0 never
//! holds). Inside the dead zone neither the law nor the leak acts: the
//! estimate is frozen. Projection (clamping into the box) follows the step.
//!
//! σ trades a bias (the estimate no longer converges to the true value
//! when ρ does not vanish on average) for boundedness without a box; the
//! dead zone stops the slow drift that measurement noise in s causes
//! (θ̂̇ ∝ s averages to a nonzero value with noise correlated with the
//! regressor), at the cost of a residual |s| up to δ.

use core::ops::{Add, Mul, Sub};

use crate::config::{Check, ConfigError, Section};
use crate::real::Real;

/// Leakage of an adaptive law toward its initial value.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Leakage<T> {
    /// The printed law, no leakage (the default).
    #[default]
    None,
    /// σ-modification θ̂̇ = ρ − σ·(θ̂ − θ̂₀), σ > 0 in 1/s (0.01 to 0.1 is
    /// a typical start).
    Sigma(T),
}

/// The adaptation options of a controller's laws, applied to every
/// estimate alike.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AdaptationOptions<T: Real> {
    /// Leakage of every law toward the estimate's initial value (the
    /// controller's model, Δ̂ = 0, μ̂ = 0, k̂ = 0). Default
    /// [`Leakage::None`].
    #[cfg_attr(feature = "serde", serde(default))]
    pub leakage: Leakage<T>,
    /// Dead zone δ ≥ 0: a channel's laws stop while its surface |s| < δ
    /// (rad/s for attitude, m/s for position). 0 (the default) is off.
    /// Pick δ above the noise level of s.
    #[cfg_attr(feature = "serde", serde(default = "zero"))]
    pub dead_zone: T,
}

impl<T: Real> Default for AdaptationOptions<T> {
    /// No leakage, no dead zone: the printed laws.
    fn default() -> Self {
        Self {
            leakage: Leakage::None,
            dead_zone: T::zero(),
        }
    }
}

impl<T: Real> AdaptationOptions<T> {
    /// Checks that σ is finite and > 0 when given and that δ is finite and
    /// ≥ 0.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        let check = Check(Section::Adaptation);
        if let Leakage::Sigma(sigma) = self.leakage {
            check.positive("leakage", sigma)?;
        }
        check.non_negative("dead_zone", self.dead_zone)
    }
}

/// The prepared robustness options of one control step. `LEAKY` is a
/// type parameter rather than a run-time flag so that the step without
/// leakage compiles without the leak's arithmetic: with a flag LLVM
/// computed both arms for every estimate and selected (measured, 5 ns of
/// an 88 ns PC step), and when the leak was an `Option` the unused arm
/// multiplied the `None`'s uninitialised payload, once a stack address
/// that reads as a subnormal f64, a microcode assist per estimate and a
/// 2–5× slower step. The cascade branches once per step on the options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptStep<T: Real, const LEAKY: bool> {
    dt: T,
    /// e^{−σ·dt} (1 and unused when not `LEAKY`).
    decay: T,
    /// δ; 0 (or NaN) is off.
    dead_zone: T,
}

/// [`AdaptStep`] with or without leakage, as the options ask.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Prepared<T: Real> {
    /// No leakage: θ̂ + ρ·dt.
    Plain(AdaptStep<T, false>),
    /// σ-modification.
    Leaky(AdaptStep<T, true>),
}

impl<T: Real> Prepared<T> {
    /// The options (validated: σ > 0) for a step of `dt`.
    #[inline(always)]
    pub(crate) fn new(options: &AdaptationOptions<T>, dt: T) -> Self {
        let dead_zone = options.dead_zone;
        match options.leakage {
            Leakage::Sigma(sigma) => Self::Leaky(AdaptStep {
                dt,
                decay: (-sigma * dt).el_exp(),
                dead_zone,
            }),
            Leakage::None => Self::Plain(AdaptStep::plain(dead_zone, dt)),
        }
    }
}

impl<T: Real> AdaptStep<T, false> {
    /// The options of a step of `dt` without leakage.
    pub fn plain(dead_zone: T, dt: T) -> Self {
        Self {
            dt,
            decay: T::one(),
            dead_zone,
        }
    }
}

impl<T: Real, const LEAKY: bool> AdaptStep<T, LEAKY> {
    /// The mean rate over the step of an estimate that moved by `change`:
    /// change/dt. A division, not a product with 1/dt: 1/dt overflows f32
    /// for dt below 3·10⁻³⁹ s, and ∞·0 is NaN (the fuzzer found it).
    #[inline]
    pub fn rate(&self, change: T) -> T {
        change / self.dt
    }

    /// False while the channel's surface `s` is inside the dead zone
    /// |s| < δ (adaptation off).
    #[inline]
    // Negated on purpose: a NaN δ (or s) leaves adaptation on, as without
    // a dead zone.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn active(&self, s: T) -> bool {
        !(s.abs() < self.dead_zone)
    }

    /// One step of θ̂ with law `rate` and initial value `initial` (see the
    /// module documentation), for one estimate or a vector of them
    /// (component by component); the caller checks [`Self::active`] first.
    #[inline(always)]
    pub fn advance<V>(&self, value: V, rate: V, initial: V) -> V
    where
        V: Copy + Add<Output = V> + Sub<Output = V> + Mul<T, Output = V>,
    {
        if LEAKY {
            initial + (value - initial) * self.decay + rate * self.dt
        } else {
            value + rate * self.dt
        }
    }
}

/// 0, the serde default of a dead zone (off).
#[cfg(feature = "serde")]
fn zero<T: Real>() -> T {
    T::zero()
}
