//! The backstepping sliding-mode controller (BSMC), the paper's second
//! baseline: SBC's backstepping plus a discontinuous switching term on
//! every channel, with no adaptation and no disturbance estimate.
//!
//! The switch is sign(z2) exactly, without a boundary layer, so the
//! chattering the paper attributes to sliding mode shows in the inputs.

use nalgebra::Vector3;

use crate::attitude_command::Limits;
use crate::controller::{inputs_usable, ControlOutput, Controller, MAX_ESTIMATES};
use crate::nominal::{Design, NominalCascade};
use crate::params::Params;
use crate::sbc::SbcGains;
use crate::state::{Reference, State};
use crate::{lit, Real};

/// Gains of BSMC: SBC's matched gains and the switching gains.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BsmcGains<T: Real> {
    /// k1, k2 and the command filter, as SBC's ([`SbcGains::paper`]).
    pub backstepping: SbcGains<T>,
    /// [k_s,φ, k_s,θ, k_s,ψ] (N, N, N·m), in the units of u2, u3, u4 where
    /// Δ1..Δ3 enter; = 1.5 (typical: 1..3 times the bound on |Δ|).
    pub k_s_att: Vector3<T>,
    /// [k_s,x, k_s,y, k_s,z] (m/s²), in the units of Δ4..Δ6; = 1.5.
    pub k_s_pos: Vector3<T>,
}

impl<T: Real> BsmcGains<T> {
    /// SBC's matched gains and k_s = 1.5 on every channel.
    ///
    /// The paper's disturbances are bounded by |Δ1..3| ≤ 1 (N, N, N·m)
    /// and |Δ4..6| ≤ 1 m/s². With ż2 = −z1 − k2·z2 + b(Δ − k_s·sign(z2))
    /// (b = b1..b3 on attitude, 1 on position) and V = ½z1² + ½z2²,
    ///
    /// ```text
    /// V̇ = −k1·z1² − k2·z2² + b·z2·(Δ − k_s·sign(z2))
    ///   ≤ −k1·z1² − k2·z2² − b(k_s − |Δ|)·|z2|
    /// ```
    ///
    /// so k_s > |Δ| dominates the disturbance; k_s = 1.5 is a 50 % margin,
    /// giving the reaching rate b·0.5 and room for Δ to exceed its bound
    /// by half.
    pub fn paper() -> Self {
        Self {
            backstepping: SbcGains::paper(),
            k_s_att: Vector3::repeat(lit(1.5)),
            k_s_pos: Vector3::repeat(lit(1.5)),
        }
    }
}

impl<T: Real> Default for BsmcGains<T> {
    fn default() -> Self {
        Self::paper()
    }
}

/// The backstepping sliding-mode controller. On every channel q, with the
/// nominal model q̈ = f + b·u and SBC's z1, α, z2:
///
/// ```text
/// z1 = q − q_d,  z2 = ė + k1·z1
/// u  = (q̈_d − k1·ė − z1 − k2·z2 − f)/b − k_s·sign(z2)      (attitude)
/// uₓ = m·(ẍ_d − k1·ė − z1 − k2·z2 + a9·ẋ − k_s·sign(z2))   (position)
/// ```
///
/// (u_z carries + m·g), so that ż2 = −z1 − k2·z2 + b(Δ − k_s·sign(z2))
/// (b = b1..b3 on attitude, 1 on position): z2 reaches zero in finite time
/// and slides while k_s > |Δ|, switching at the control rate. Where the
/// switch acts through the cascade (x, y through the tilt, the command
/// filter and the attitude loop) the lag turns it into a limit cycle that
/// rocks roll and pitch by about ±k_s·m/u1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bsmc<T: Real> {
    gains: BsmcGains<T>,
    cascade: NominalCascade<T>,
}

impl<T: Real> Bsmc<T> {
    /// BSMC for the controller's model `params` (which may differ from the
    /// plant's).
    pub fn new(params: &Params<T>, gains: BsmcGains<T>, limits: Limits<T>) -> Self {
        Self {
            gains,
            cascade: NominalCascade::new(params, limits, gains.backstepping.filter_omega),
        }
    }

    /// BSMC with [`BsmcGains::paper`] and the default limits.
    pub fn paper(params: &Params<T>) -> Self {
        Self::new(params, BsmcGains::paper(), Limits::for_params(params))
    }

    /// The gains.
    pub fn gains(&self) -> &BsmcGains<T> {
        &self.gains
    }

    /// The output limits.
    pub fn limits(&self) -> &Limits<T> {
        self.cascade.limits()
    }
}

impl<T: Real> Controller<T> for Bsmc<T> {
    fn update(
        &mut self,
        _t: T,
        state: &State<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> ControlOutput<T> {
        if !inputs_usable(state, reference, dt) {
            return ControlOutput::safe(self.cascade.weight(), [T::zero(); MAX_ESTIMATES]);
        }
        let g = &self.gains;
        let gains = g.backstepping.cascade(g.k_s_pos, g.k_s_att);
        self.cascade
            .step(state, reference, dt, Design::Backstepping, &gains)
            .output
    }

    fn reset(&mut self) {
        self.cascade.reset();
    }

    fn estimate_names(&self) -> &'static [&'static str] {
        &[]
    }
}
