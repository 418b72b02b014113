//! Wind: a mean wind, a discrete gust and Dryden turbulence, and the lumped
//! disturbance they cause through the plant's drag.
//!
//! The plant's translational drag is `−(k/m)·v` (`ẍ = −a9·ẋ + …`, a9 = kx/m).
//! In a moving air mass the drag acts on the air-relative velocity,
//! `−(k/m)(v − v_wind)`, so the wind adds, per axis,
//!
//! ```text
//! Δ4 = (kx/m)·v_wind,x,  Δ5 = (ky/m)·v_wind,y,  Δ6 = (kz/m)·v_wind,z
//! ```
//!
//! ([`drag_disturbance`]). Turbulence is stateful: [`Wind::step`] advances it
//! once per control period and returns the wind velocity for that period,
//! which the simulator holds constant over the period (zero-order hold, like
//! the actuation). Nothing is pre-generated and nothing is allocated.
//!
//! Random numbers come from [`Pcg32`] (O'Neill's PCG-XSH-RR 64/32, written
//! here so the core needs no extra crate) and Gaussian samples from the
//! Irwin–Hall sum of twelve uniforms ([`Pcg32::gaussian`]): mean 0, variance
//! exactly 1, tails cut at ±6σ, and no logarithm needed, so f32 stays
//! f32-native.

use nalgebra::Vector3;

use crate::params::Params;
use crate::state::Lumped;
use crate::{lit, Real};

/// PCG-XSH-RR with 64-bit state and 32-bit output (O'Neill 2014):
///
/// ```text
/// s ← s·6364136223846793005 + inc  (mod 2⁶⁴)
/// out = rotr32(((s ⊕ (s ≫ 18)) ≫ 27) as u32, s ≫ 59)
/// ```
///
/// Seeded by a seed and a stream number (distinct streams give independent
/// sequences for the same seed).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

const PCG_MULT: u64 = 6_364_136_223_846_793_005;

impl Pcg32 {
    /// The generator for `seed` on `stream` (PCG's reference seeding).
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = Self {
            state: 0,
            inc: (stream << 1) | 1,
        };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(seed);
        rng.next_u32();
        rng
    }

    /// The next 32 random bits.
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(PCG_MULT).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// A uniform sample in (0, 1) with 24 bits of resolution, computed in
    /// f32 (exact in both precisions).
    pub fn uniform<T: Real>(&mut self) -> T {
        let bits = (self.next_u32() >> 8) as f32;
        nalgebra::convert::<f32, T>((bits + 0.5) * (1.0 / 16_777_216.0))
    }

    /// A standard normal sample, approximately: the Irwin–Hall sum
    /// `Σ₁¹² Uᵢ − 6` of twelve uniforms has mean 0 and variance 1 exactly;
    /// its tails stop at ±6.
    pub fn gaussian<T: Real>(&mut self) -> T {
        let mut sum = T::zero();
        for _ in 0..12 {
            sum += self.uniform::<T>();
        }
        sum - lit(6.0)
    }
}

/// Dryden turbulence, one shaping filter per inertial axis: the first-order
/// (longitudinal) Dryden spectrum `Φ(ω) = σ²·(2L/πV)/(1 + (Lω/V)²)`, i.e. the
/// filter `H(s) = σ·√(2L/(πV)) / (1 + (L/V)·s)` driven by unit white noise.
/// It is discretised exactly for a period `dt` (a Gauss–Markov process):
///
/// ```text
/// wₖ₊₁ = a·wₖ + σ·√(1 − a²)·nₖ,   a = exp(−V·dt/L),  nₖ ~ N(0, 1)
/// ```
///
/// so the stationary variance is σ² at every control rate. (MIL-F-8785C's
/// lateral and vertical spectra are second order; this keeps their σ and L
/// with the first-order shape.)
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dryden<T: Real> {
    /// Turbulence intensities σ per axis (m/s).
    pub sigma: Vector3<T>,
    /// Scale lengths L per axis (m), > 0.
    pub length: Vector3<T>,
    /// The airspeed V of the frozen-turbulence hypothesis (m/s), > 0.
    pub airspeed: T,
}

impl<T: Real> Dryden<T> {
    /// The pole a = exp(−V·dt/L) of each axis for a period `dt`.
    pub fn poles(&self, dt: T) -> Vector3<T> {
        self.length.map(|l| {
            if l > T::zero() && self.airspeed > T::zero() {
                (-(self.airspeed * dt / l)).el_exp()
            } else {
                T::zero()
            }
        })
    }
}

/// A discrete gust, added to the mean wind: zero before `start`, rising as
/// `½(1 − cos(π(t − start)/rise))` over `rise` seconds (a step when
/// `rise` = 0), held at `velocity` until `start + duration`, zero after.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Gust<T: Real> {
    /// Start time (s).
    pub start: T,
    /// Rise time of the 1 − cos shape (s); 0 for a step.
    pub rise: T,
    /// How long the gust lasts from `start` (s); infinite for a step that stays.
    pub duration: T,
    /// The gust's full velocity (m/s).
    pub velocity: Vector3<T>,
}

impl<T: Real> Gust<T> {
    /// The gust velocity at `t`.
    pub fn velocity(&self, t: T) -> Vector3<T> {
        let since = t - self.start;
        if since < T::zero() || since >= self.duration {
            return Vector3::zeros();
        }
        if since < self.rise {
            let (_, c) = (T::pi() * since / self.rise).el_sin_cos();
            self.velocity * (lit::<T>(0.5) * (T::one() - c))
        } else {
            self.velocity
        }
    }
}

/// The wind of a flight: `v_wind(t) = mean + gust(t) + turbulence(t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wind<T: Real> {
    /// The mean wind (m/s), inertial frame.
    pub mean: Vector3<T>,
    /// An optional discrete gust.
    pub gust: Option<Gust<T>>,
    /// Optional Dryden turbulence.
    pub turbulence: Option<Dryden<T>>,
    state: Vector3<T>,
    rng: Pcg32,
    t: T,
}

impl<T: Real> Wind<T> {
    /// A wind starting at t = 0; the turbulence state starts from its
    /// stationary distribution (σ·n per axis), so it is stationary from the
    /// first step. `seed` seeds its generator.
    pub fn new(
        mean: Vector3<T>,
        gust: Option<Gust<T>>,
        turbulence: Option<Dryden<T>>,
        seed: u64,
    ) -> Self {
        let mut rng = Pcg32::new(seed, 0x5749_4e44); // "WIND"
        let state = match &turbulence {
            Some(d) => Vector3::new(
                d.sigma.x * rng.gaussian::<T>(),
                d.sigma.y * rng.gaussian::<T>(),
                d.sigma.z * rng.gaussian::<T>(),
            ),
            None => Vector3::zeros(),
        };
        Self {
            mean,
            gust,
            turbulence,
            state,
            rng,
            t: T::zero(),
        }
    }

    /// The current turbulence component (m/s).
    pub fn turbulence_velocity(&self) -> Vector3<T> {
        self.state
    }

    /// The wind velocity for the period starting now (to be held over it),
    /// then advances time and the turbulence filters by `dt`.
    pub fn step(&mut self, dt: T) -> Vector3<T> {
        let gust = match &self.gust {
            Some(g) => g.velocity(self.t),
            None => Vector3::zeros(),
        };
        let v = self.mean + gust + self.state;
        if let Some(d) = &self.turbulence {
            let a = d.poles(dt);
            let n = Vector3::new(
                self.rng.gaussian::<T>(),
                self.rng.gaussian::<T>(),
                self.rng.gaussian::<T>(),
            );
            for i in 0..3 {
                let (Some(ai), Some(si), Some(ni), Some(wi)) =
                    (a.get(i), d.sigma.get(i), n.get(i), self.state.get_mut(i))
                else {
                    continue;
                };
                let b = *si * (T::one() - *ai * *ai).max(T::zero()).sqrt();
                *wi = *ai * *wi + b * *ni;
            }
        }
        self.t += dt;
        v
    }
}

/// The lumped disturbance of a wind velocity through the drag model:
/// Δ1..3 = 0, Δ4..6 = (kx/m, ky/m, kz/m) ⊙ v_wind.
pub fn drag_disturbance<T: Real>(params: &Params<T>, v_wind: &Vector3<T>) -> Lumped<T> {
    Lumped {
        att: Vector3::zeros(),
        pos: Vector3::new(
            params.k_x / params.mass * v_wind.x,
            params.k_y / params.mass * v_wind.y,
            params.k_z / params.mass * v_wind.z,
        ),
    }
}
