//! The random numbers of the stochastic models (turbulence, sensor noise):
//! [`Pcg32`] (O'Neill's PCG-XSH-RR 64/32, written here so the core needs no
//! extra crate) and Gaussian samples from the Irwin–Hall sum of twelve
//! uniforms ([`Pcg32::gaussian`]): mean 0, variance exactly 1, tails cut at
//! ±6σ, and no logarithm needed, so f32 stays f32-native.

use crate::real::{lit, Real};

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
