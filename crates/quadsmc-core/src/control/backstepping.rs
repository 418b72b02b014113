//! The backstepping axes of SBC and BSMC (BSMC's with the switch
//! −k_s·sign(z2), SBC's with k_s = 0) and the cascade both build from them.

use nalgebra::Vector3;

use crate::config::ConfigError;
use crate::control::adaptation::AdaptStep;
use crate::control::cascade::{
    AttitudeLaw, Cascade, CascadeOptions, Demand, Laws, Mode, PositionLaw,
};
use crate::control::nominal::{
    position_drag, switched_demand, switched_input, AttitudeModel, Design,
};
use crate::control::tracking::AxisError;
use crate::params::Params;
use crate::real::Real;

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
        let (k1, k2) = (self.k1, self.k2);
        switched_demand(e, k1, k2, self.drag, self.k_s, Design::Backstepping)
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
        let (k1, k2, model) = (self.k1, self.k2, &self.model);
        switched_input(e, r, k1, k2, model, self.k_s, Design::Backstepping)
    }
}

/// The backstepping cascade of SBC and BSMC for per-loop gains k1, k2 and
/// switching gains k_s (position [x, y, z], attitude [φ, θ, ψ]; k_s = 0
/// for SBC), holding `laws` (the gains as the user gave them).
///
/// Both run the robust attitude command: the as-printed mode is PC's
/// ([`Mode::AsPrinted`]), so `options.mode` is not read.
pub fn backstepping_cascade<T, L>(
    params: &Params<T>,
    options: CascadeOptions<T>,
    laws: L,
    pos: [Vector3<T>; 3],
    att: [Vector3<T>; 3],
) -> Result<Cascade<T, L>, ConfigError<T>>
where
    T: Real,
    L: Laws<T, Position = BacksteppingPosition<T>, Attitude = BacksteppingAttitude<T>>,
{
    let [k1p, k2p, ksp] = pos;
    let [k1a, k2a, ksa] = att;
    let [dx, dy, dz] = position_drag(params);
    let [m_phi, m_theta, m_psi] = AttitudeModel::of(params);
    let p = |k1, k2, k_s, drag| BacksteppingPosition { k1, k2, k_s, drag };
    let a = |k1, k2, k_s, model| BacksteppingAttitude { k1, k2, k_s, model };
    let position = [
        p(k1p.x, k2p.x, ksp.x, dx),
        p(k1p.y, k2p.y, ksp.y, dy),
        p(k1p.z, k2p.z, ksp.z, dz),
    ];
    let attitude = [
        a(k1a.x, k2a.x, ksa.x, m_phi),
        a(k1a.y, k2a.y, ksa.y, m_theta),
        a(k1a.z, k2a.z, ksa.z, m_psi),
    ];
    let options = CascadeOptions {
        mode: Mode::Robust,
        ..options
    };
    Cascade::from_laws(params, options, laws, position, attitude)
}
