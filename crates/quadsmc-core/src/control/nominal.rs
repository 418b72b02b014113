//! The nominal model the three baselines invert, and the channel law they
//! share: the surface and desired acceleration of backstepping or sliding
//! mode on one channel, the exact switch sign(σ), the attitude model and
//! the position drag.

use nalgebra::Vector3;

use crate::control::cascade::Demand;
use crate::control::tracking::AxisError;
use crate::params::Params;
use crate::real::Real;

/// The error dynamics a baseline's channel law imposes (see [`channel`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Design {
    /// Backstepping: z1 = e, z2 = ė + k1·e, ż2 = −z1 − k2·z2.
    Backstepping,
    /// Sliding mode: s = ė + λ·e, ṡ = −c·s.
    SlidingMode,
}

/// The switch of sliding mode, sign(σ) ∈ {−1, 0, 1}, exactly (no boundary
/// layer).
#[inline(always)]
pub fn sign<T: Real>(x: T) -> T {
    if x > T::zero() {
        T::one()
    } else if x < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

/// The surface σ and the desired acceleration v of one channel with slope
/// `k1` (λ) and rate `k2` (c):
///
/// ```text
/// σ = ė + k1·e
/// v = q̈d − k1·ė − κ·e − k2·σ
/// ```
///
/// so that on the nominal model σ̇ = q̈ − q̈d + k1·ė = −κ·e − k2·σ: κ = 1
/// for backstepping (z1 = e, z2 = σ, ż2 = −z1 − k2·z2), κ = 0 for sliding
/// mode (ṡ = −c·s). Returns (v, σ).
#[inline(always)]
pub fn channel<T: Real>(x: &AxisError<T>, k1: T, k2: T, design: Design) -> (T, T) {
    let sigma = x.e_dot + k1 * x.e;
    let v = x.acc_d - k1 * x.e_dot - k2 * sigma;
    let v = match design {
        Design::Backstepping => v - x.e,
        Design::SlidingMode => v,
    };
    (v, sigma)
}

/// A baseline's position channel with a switch:
///
/// ```text
/// v = q̈d − k1·ė − κ·e − k2·σ + a·q̇ − k_sw·sign(σ)
/// ```
///
/// ([`channel`]'s v, a the axis' drag per unit mass), the demanded
/// acceleration without g.
#[inline(always)]
pub fn switched_demand<T: Real>(
    e: &AxisError<T>,
    k1: T,
    k2: T,
    drag: T,
    k_sw: T,
    design: Design,
) -> Demand<T> {
    let (v, s) = channel(e, k1, k2, design);
    Demand {
        v: v + drag * e.rate - k_sw * sign(s),
        s,
    }
}

/// A baseline's attitude channel with a switch:
///
/// ```text
/// u = (q̈d − k1·ė − κ·e − k2·σ − w·r)/b − k_sw·sign(σ)
/// ```
///
/// ([`channel`]'s v through [`AttitudeModel::inverse`]).
#[inline(always)]
pub fn switched_input<T: Real>(
    e: &AxisError<T>,
    r: &Vector3<T>,
    k1: T,
    k2: T,
    model: &AttitudeModel<T>,
    k_sw: T,
    design: Design,
) -> Demand<T> {
    let (v, s) = channel(e, k1, k2, design);
    Demand {
        v: model.inverse(v, r) - k_sw * sign(s),
        s,
    }
}

/// An attitude axis' nominal model, q̈ = w·r + b·u (r its regressors):
/// w = (a1, −a2, −a3), b = b1 for roll; (a4, −a5, −a6), b2 for pitch;
/// (a7, 0, −a8), b3 for yaw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeModel<T: Real> {
    /// w.
    pub w: Vector3<T>,
    /// 1/b, so the step multiplies.
    pub inv_b: T,
}

impl<T: Real> AttitudeModel<T> {
    /// The roll, pitch and yaw models of `params`.
    pub fn of(params: &Params<T>) -> [Self; 3] {
        let c = params.coeffs();
        let model = |a_couple: T, a_gyro: T, a_drag: T, b: T| Self {
            w: Vector3::new(a_couple, -a_gyro, -a_drag),
            inv_b: T::one() / b,
        };
        [
            model(c.a1, c.a2, c.a3, c.b1),
            model(c.a4, c.a5, c.a6, c.b2),
            model(c.a7, T::zero(), c.a8, c.b3),
        ]
    }

    /// The input that makes the axis accelerate at `v`, cancelling the
    /// nominal coupling, gyroscopic and drag terms w·r:
    /// u = (v − w·r)/b, computed as (v − w·r)·(1/b).
    #[inline(always)]
    pub fn inverse(&self, v: T, r: &Vector3<T>) -> T {
        (v - self.w.dot(r)) * self.inv_b
    }
}

/// [a9, a10, a11] of `params`, the drag per unit mass of each position
/// axis (1/s).
pub fn position_drag<T: Real>(params: &Params<T>) -> [T; 3] {
    let c = params.coeffs();
    [c.a9, c.a10, c.a11]
}
