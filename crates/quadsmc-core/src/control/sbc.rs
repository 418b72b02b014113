//! The standard backstepping controller (SBC), the paper's first baseline:
//! classical per-channel backstepping on the controller's nominal model,
//! with no sliding term, no adaptation and no disturbance estimate.
//!
//! It runs the shared [`Cascade`] (same attitude command, limits and
//! command filter as PC); only the channel laws differ
//! ([`BacksteppingPosition`], [`BacksteppingAttitude`] with k_s = 0).

use nalgebra::Vector3;

use crate::config::{ConfigError, Field, Fields, Section, Sign};
use crate::control::backstepping::{
    backstepping_cascade, BacksteppingAttitude, BacksteppingPosition,
};
use crate::control::cascade::{Cascade, CascadeOptions, Laws};
use crate::params::Params;
use crate::real::{lit, Real};

/// Gains of SBC. The defaults equal PC's λ and Table 3's c, as the
/// gain-matching rule ([`crate::tuning::matching`]) sets them.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SbcGains<T: Real> {
    /// [k1_φ, k1_θ, k1_ψ] > 0 (1/s), the rate of the virtual law
    /// α = q̇d − k1·z1; default 10 (typical 2..20).
    pub k1_att: Vector3<T>,
    /// [k2_φ, k2_θ, k2_ψ] > 0 (1/s), the damping of z2; default
    /// [15, 18, 10] (typical 5..50).
    pub k2_att: Vector3<T>,
    /// [k1_x, k1_y, k1_z] > 0 (1/s); default 1 (typical 0.5..5).
    pub k1_pos: Vector3<T>,
    /// [k2_x, k2_y, k2_z] > 0 (1/s); default [20, 40, 10] (typical 2..50).
    pub k2_pos: Vector3<T>,
}

impl<T: Real> SbcGains<T> {
    /// The defaults above: PC's λ and Table 3's c on each channel.
    pub fn paper() -> Self {
        Self {
            k1_att: Vector3::repeat(lit(10.0)),
            k2_att: Vector3::new(lit(15.0), lit(18.0), lit(10.0)),
            k1_pos: Vector3::repeat(lit(1.0)),
            k2_pos: Vector3::new(lit(20.0), lit(40.0), lit(10.0)),
        }
    }

    /// Checks that every gain is finite and > 0.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        self.check()
    }
}

impl<T: Real> Fields<T> for SbcGains<T> {
    const SECTION: Section = Section::Gains;

    /// Every k1 and k2 > 0.
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        f(Field::vector("k1_att", Sign::Positive, &mut self.k1_att));
        f(Field::vector("k2_att", Sign::Positive, &mut self.k2_att));
        f(Field::vector("k1_pos", Sign::Positive, &mut self.k1_pos));
        f(Field::vector("k2_pos", Sign::Positive, &mut self.k2_pos));
    }
}

impl<T: Real> Default for SbcGains<T> {
    fn default() -> Self {
        Self::paper()
    }
}

/// SBC's laws: backstepping on every channel without a switch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SbcLaws<T: Real> {
    /// The gains.
    pub gains: SbcGains<T>,
}

impl<T: Real> Laws<T> for SbcLaws<T> {
    type Position = BacksteppingPosition<T>;
    type Attitude = BacksteppingAttitude<T>;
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
pub type Sbc<T> = Cascade<T, SbcLaws<T>>;

impl<T: Real> Cascade<T, SbcLaws<T>> {
    /// SBC for the controller's model `params` (which may differ from the
    /// plant's); checks the parameters, gains and options. It runs the
    /// robust command (the as-printed mode is PC's, [`crate::Mode::AsPrinted`]):
    /// `options.mode` is not read.
    ///
    /// ```
    /// use quadsmc_core::{CascadeOptions, Params, Sbc, SbcGains};
    ///
    /// let p = Params::<f32>::paper();
    /// let sbc = Sbc::new(&p, SbcGains::paper(), CascadeOptions::for_params(&p)).unwrap();
    /// let mut bad = SbcGains::paper();
    /// bad.k2_pos.y = -1.0;
    /// let err = Sbc::new(&p, bad, CascadeOptions::for_params(&p)).unwrap_err();
    /// assert_eq!(err.to_string(), "gains.k2_pos[1] = -1: must be > 0");
    /// # let _ = sbc;
    /// ```
    pub fn new(
        params: &Params<T>,
        gains: SbcGains<T>,
        options: CascadeOptions<T>,
    ) -> Result<Self, ConfigError<T>> {
        gains.validate()?;
        let zero = Vector3::zeros();
        let pos = [gains.k1_pos, gains.k2_pos, zero];
        let att = [gains.k1_att, gains.k2_att, zero];
        backstepping_cascade(params, options, SbcLaws { gains }, pos, att)
    }

    /// SBC with the default gains and options.
    pub fn paper(params: &Params<T>) -> Result<Self, ConfigError<T>> {
        Self::new(
            params,
            SbcGains::paper(),
            CascadeOptions::for_params(params),
        )
    }

    /// The gains.
    pub fn gains(&self) -> &SbcGains<T> {
        &self.laws().gains
    }
}
