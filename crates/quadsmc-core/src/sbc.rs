//! The standard backstepping controller (SBC), the paper's first baseline:
//! classical per-channel backstepping on the controller's nominal model,
//! with no sliding term, no adaptation and no disturbance estimate.
//!
//! It runs the cascade of PC (same attitude command, limits and command
//! filter); only the channel laws differ.

use nalgebra::Vector3;

use crate::attitude_command::Limits;
use crate::controller::{inputs_usable, ControlOutput, Controller, MAX_ESTIMATES};
use crate::nominal::{CascadeGains, Design, LoopGains, NominalCascade};
use crate::params::Params;
use crate::pc::PcGains;
use crate::state::{Reference, State};
use crate::Real;

/// Gains of SBC, matched to PC's (see [`SbcGains::matched`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SbcGains<T: Real> {
    /// [k1_φ, k1_θ, k1_ψ] (1/s), the rate of the virtual law α = q̇d − k1·z1;
    /// = λ_att = 10 (typical 2..20).
    pub k1_att: Vector3<T>,
    /// [k2_φ, k2_θ, k2_ψ] (1/s), the damping of z2; = c_att = [15, 18, 10]
    /// (typical 5..50).
    pub k2_att: Vector3<T>,
    /// [k1_x, k1_y, k1_z] (1/s); = λ_pos = 1 (typical 0.5..5).
    pub k1_pos: Vector3<T>,
    /// [k2_x, k2_y, k2_z] (1/s); = c_pos = [20, 40, 10] (typical 2..50).
    pub k2_pos: Vector3<T>,
    /// Natural frequency of the roll/pitch command filter (rad/s); = PC's 50.
    pub filter_omega: T,
}

impl<T: Real> SbcGains<T> {
    /// The gains matched to PC's, the procedure every baseline follows:
    /// k1 = λ and k2 = c on each channel, and the same command filter.
    ///
    /// PC's nominal error dynamics are (s + λ)(s + c); SBC's are
    /// s² + (k1 + k2)s + (1 + k1·k2), whose roots are −λ and −c moved by
    /// the backstepping cross term −z1, by about 1/(c − λ) when |c − λ| > 2
    /// (φ: −10.2, −14.8 instead of −10, −15; x: −1.05, −19.95 instead of
    /// −1, −20) and to −10 ± 1i for ψ, where c = λ.
    pub fn matched(pc: &PcGains<T>) -> Self {
        Self {
            k1_att: pc.lambda_att,
            k2_att: pc.c_att,
            k1_pos: pc.lambda_pos,
            k2_pos: pc.c_pos,
            filter_omega: pc.filter_omega,
        }
    }

    /// The gains matched to [`PcGains::paper`] (Table 3's c, PC's λ).
    pub fn paper() -> Self {
        Self::matched(&PcGains::paper())
    }

    /// The cascade's gains with switching gains `k_sw_pos` (m/s²) and
    /// `k_sw_att` (N, N, N·m).
    pub(crate) fn cascade(&self, k_sw_pos: Vector3<T>, k_sw_att: Vector3<T>) -> CascadeGains<T> {
        CascadeGains {
            pos: LoopGains {
                k1: self.k1_pos,
                k2: self.k2_pos,
                k_sw: k_sw_pos,
            },
            att: LoopGains {
                k1: self.k1_att,
                k2: self.k2_att,
                k_sw: k_sw_att,
            },
        }
    }
}

impl<T: Real> Default for SbcGains<T> {
    fn default() -> Self {
        Self::paper()
    }
}

/// The standard backstepping controller. On every channel q (x, y, z, φ,
/// θ, ψ), with the nominal model q̈ = f + b·u:
///
/// ```text
/// z1 = q − q_d,  α = q̇_d − k1·z1,  z2 = q̇ − α = ė + k1·z1
/// u  = (q̈_d − k1·ė − z1 − k2·z2 − f)/b       ⇒  ż2 = −z1 − k2·z2
/// ```
///
/// With V = ½z1² + ½z2², V̇ = −k1·z1² − k2·z2² on the nominal model. For
/// position f = −a·q̇ and b = 1/m (u_z carries + m·g); for roll
/// f = a1·θ̇ψ̇ − a2·θ̇Ω − a3·φ̇, b = b1, and pitch and yaw alike. The
/// disturbances Δ are not compensated: a sinusoidal Δ leaves a sinusoidal
/// error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sbc<T: Real> {
    gains: SbcGains<T>,
    cascade: NominalCascade<T>,
}

impl<T: Real> Sbc<T> {
    /// SBC for the controller's model `params` (which may differ from the
    /// plant's).
    pub fn new(params: &Params<T>, gains: SbcGains<T>, limits: Limits<T>) -> Self {
        Self {
            gains,
            cascade: NominalCascade::new(params, limits, gains.filter_omega),
        }
    }

    /// SBC with the matched gains and the default limits.
    pub fn paper(params: &Params<T>) -> Self {
        Self::new(params, SbcGains::paper(), Limits::for_params(params))
    }

    /// The gains.
    pub fn gains(&self) -> &SbcGains<T> {
        &self.gains
    }

    /// The output limits.
    pub fn limits(&self) -> &Limits<T> {
        self.cascade.limits()
    }
}

impl<T: Real> Controller<T> for Sbc<T> {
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
        let gains = self.gains.cascade(Vector3::zeros(), Vector3::zeros());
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
