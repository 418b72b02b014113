//! The backstepping sliding-mode controller (BSMC), the paper's second
//! baseline: SBC's backstepping plus a discontinuous switching term on
//! every channel, with no adaptation and no disturbance estimate.
//!
//! The switch is sign(z2) exactly, without a boundary layer, so the
//! chattering the paper attributes to sliding mode shows in the inputs.

use nalgebra::Vector3;

use crate::config::{ConfigError, Field, Fields, Section, Sign};
use crate::control::backstepping::{
    backstepping_cascade, BacksteppingAttitude, BacksteppingPosition,
};
use crate::control::cascade::{Cascade, CascadeOptions, Laws};
use crate::control::sbc::SbcGains;
use crate::params::Params;
use crate::real::{lit, Real};

/// BSMC's switching gains k_s, on top of SBC's backstepping.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SwitchingGains<T: Real> {
    /// [k_s,φ, k_s,θ, k_s,ψ] ≥ 0 (N, N, N·m), in the units of u2, u3, u4
    /// where Δ1..Δ3 enter; default 1.5 (typical: 1..3 times the bound on
    /// |Δ|).
    pub k_s_att: Vector3<T>,
    /// [k_s,x, k_s,y, k_s,z] ≥ 0 (m/s²), in the units of Δ4..Δ6; default 1.5.
    pub k_s_pos: Vector3<T>,
}

impl<T: Real> SwitchingGains<T> {
    /// k_s = 1.5 on every channel.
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
            k_s_att: Vector3::repeat(lit(1.5)),
            k_s_pos: Vector3::repeat(lit(1.5)),
        }
    }
}

impl<T: Real> Default for SwitchingGains<T> {
    fn default() -> Self {
        Self::paper()
    }
}

impl<T: Real> Fields<T> for SwitchingGains<T> {
    const SECTION: Section = Section::Gains;

    /// Every k_s ≥ 0.
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        f(Field::vector(
            "k_s_att",
            Sign::NonNegative,
            &mut self.k_s_att,
        ));
        f(Field::vector(
            "k_s_pos",
            Sign::NonNegative,
            &mut self.k_s_pos,
        ));
    }
}

/// Gains of BSMC: SBC's gains and the switching gains.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BsmcGains<T: Real> {
    /// k1 and k2, as SBC's ([`SbcGains::paper`]).
    pub backstepping: SbcGains<T>,
    /// k_s ([`SwitchingGains::paper`]).
    pub switching: SwitchingGains<T>,
}

impl<T: Real> BsmcGains<T> {
    /// SBC's default gains and k_s = 1.5 on every channel.
    pub fn paper() -> Self {
        Self {
            backstepping: SbcGains::paper(),
            switching: SwitchingGains::paper(),
        }
    }

    /// Checks SBC's gains and that every k_s is finite and ≥ 0.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        self.backstepping.validate()?;
        self.switching.check()
    }
}

impl<T: Real> Default for BsmcGains<T> {
    fn default() -> Self {
        Self::paper()
    }
}

/// BSMC's laws: backstepping with the switch −k_s·sign(z2) on every channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsmcLaws<T: Real> {
    /// The gains.
    pub gains: BsmcGains<T>,
}

impl<T: Real> Laws<T> for BsmcLaws<T> {
    type Position = BacksteppingPosition<T>;
    type Attitude = BacksteppingAttitude<T>;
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
pub type Bsmc<T> = Cascade<T, BsmcLaws<T>>;

impl<T: Real> Cascade<T, BsmcLaws<T>> {
    /// BSMC for the controller's model `params` (which may differ from the
    /// plant's); checks the parameters, gains and options. It runs the
    /// robust command (`options.mode` is not read, as for [`crate::Sbc`]).
    ///
    /// ```
    /// use quadsmc_core::{Bsmc, BsmcGains, CascadeOptions, Params};
    ///
    /// let p = Params::<f64>::paper();
    /// assert!(Bsmc::new(&p, BsmcGains::paper(), CascadeOptions::for_params(&p)).is_ok());
    /// ```
    pub fn new(
        params: &Params<T>,
        gains: BsmcGains<T>,
        options: CascadeOptions<T>,
    ) -> Result<Self, ConfigError<T>> {
        gains.validate()?;
        let (b, k_s) = (&gains.backstepping, &gains.switching);
        let pos = [b.k1_pos, b.k2_pos, k_s.k_s_pos];
        let att = [b.k1_att, b.k2_att, k_s.k_s_att];
        backstepping_cascade(params, options, BsmcLaws { gains }, pos, att)
    }

    /// BSMC with [`BsmcGains::paper`] and the default options.
    pub fn paper(params: &Params<T>) -> Result<Self, ConfigError<T>> {
        Self::new(
            params,
            BsmcGains::paper(),
            CascadeOptions::for_params(params),
        )
    }

    /// The gains.
    pub fn gains(&self) -> &BsmcGains<T> {
        &self.laws().gains
    }
}
