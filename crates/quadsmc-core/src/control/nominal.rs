//! The nominal-model laws the three baselines share: the surface and
//! desired acceleration of backstepping or sliding mode on one channel, the
//! exact switch sign(σ), and the attitude model the laws invert.

use nalgebra::Vector3;

use crate::control::adaptation::AdaptStep;
use crate::control::cascade::{AttitudeLaw, Demand, PositionLaw};
use crate::control::errors::AxisError;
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

/// A backstepping position axis (SBC, and BSMC with its switch):
///
/// ```text
/// z1 = e,  z2 = ė + k1·z1
/// v  = q̈d − k1·ė − z1 − k2·z2 + a·q̇ − k_s·sign(z2)
/// ```
///
/// (a the axis' drag per unit mass, k_s = 0 for SBC), so that on the
/// nominal model ż2 = −z1 − k2·z2 − k_s·sign(z2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BacksteppingPosition<T: Real> {
    /// k1 (1/s).
    pub k1: T,
    /// k2 (1/s).
    pub k2: T,
    /// k_s (m/s²), 0 without a switch.
    pub k_s: T,
    /// a9, a10 or a11 of the controller's model (1/s).
    pub drag: T,
}

impl<T: Real> PositionLaw<T> for BacksteppingPosition<T> {
    #[inline(always)]
    fn demand<const LEAKY: bool>(
        &mut self,
        e: &AxisError<T>,
        _step: &AdaptStep<T, LEAKY>,
    ) -> Demand<T> {
        let (v, s) = channel(e, self.k1, self.k2, Design::Backstepping);
        Demand {
            v: v + self.drag * e.rate - self.k_s * sign(s),
            s,
        }
    }
}

/// A backstepping attitude axis (SBC, and BSMC with its switch):
///
/// ```text
/// u = (q̈d − k1·ė − z1 − k2·z2 − w·r)/b − k_s·sign(z2)
/// ```
///
/// which cancels the nominal coupling, gyroscopic and drag terms w·r
/// ([`AttitudeModel::inverse`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BacksteppingAttitude<T: Real> {
    /// k1 (1/s).
    pub k1: T,
    /// k2 (1/s).
    pub k2: T,
    /// k_s (N, N, N·m), 0 without a switch.
    pub k_s: T,
    /// The axis' nominal model.
    pub model: AttitudeModel<T>,
}

impl<T: Real> AttitudeLaw<T> for BacksteppingAttitude<T> {
    #[inline(always)]
    fn input(&self, e: &AxisError<T>, r: &Vector3<T>) -> Demand<T> {
        let (v, s) = channel(e, self.k1, self.k2, Design::Backstepping);
        Demand {
            v: self.model.inverse(v, r) - self.k_s * sign(s),
            s,
        }
    }
}

/// The backstepping axes of a vehicle for per-loop gains k1, k2 and
/// switching gains k_s (position [x, y, z], attitude [φ, θ, ψ]).
pub fn backstepping_axes<T: Real>(
    params: &Params<T>,
    pos: [Vector3<T>; 3],
    att: [Vector3<T>; 3],
) -> ([BacksteppingPosition<T>; 3], [BacksteppingAttitude<T>; 3]) {
    let [k1p, k2p, ksp] = pos;
    let [k1a, k2a, ksa] = att;
    let [dx, dy, dz] = position_drag(params);
    let [m_phi, m_theta, m_psi] = AttitudeModel::of(params);
    let p = |k1, k2, k_s, drag| BacksteppingPosition { k1, k2, k_s, drag };
    let a = |k1, k2, k_s, model| BacksteppingAttitude { k1, k2, k_s, model };
    (
        [
            p(k1p.x, k2p.x, ksp.x, dx),
            p(k1p.y, k2p.y, ksp.y, dy),
            p(k1p.z, k2p.z, ksp.z, dz),
        ],
        [
            a(k1a.x, k2a.x, ksa.x, m_phi),
            a(k1a.y, k2a.y, ksa.y, m_theta),
            a(k1a.z, k2a.z, ksa.z, m_psi),
        ],
    )
}
