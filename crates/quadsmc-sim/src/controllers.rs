//! The four controllers of the comparison, by name.

use std::fmt;
use std::str::FromStr;

use nalgebra::Vector3;
use quadsmc_core::control::scaling::Scaling;
use quadsmc_core::frame::Frame;
use quadsmc_core::{
    AdaptationOptions, Asmc, Bsmc, BsmcGains, ConfigError, Controller, Limits, Params, PcBounds,
    PcGains, PcMode, ProposedController, Sbc,
};

use crate::gain_rule;

/// Which controller flies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ControllerKind {
    /// Standard backstepping.
    Sbc,
    /// Backstepping sliding mode.
    Bsmc,
    /// Adaptive sliding mode.
    Asmc,
    /// The proposed dual-prediction adaptive sliding mode.
    Pc,
}

impl ControllerKind {
    /// All four, in the paper's column order.
    pub const ALL: [ControllerKind; 4] = [Self::Sbc, Self::Bsmc, Self::Asmc, Self::Pc];

    /// The short name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sbc => "sbc",
            Self::Bsmc => "bsmc",
            Self::Asmc => "asmc",
            Self::Pc => "pc",
        }
    }
}

impl fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown controller name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown controller `{0}`: must be one of pc, sbc, bsmc, asmc")]
pub struct UnknownController(pub String);

impl FromStr for ControllerKind {
    type Err = UnknownController;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownController(s.to_string()))
    }
}

/// Where a scenario's gains start from (`controller.gain_rule`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainRule {
    /// Table 3 and our documented choices, as they are (the default).
    Paper,
    /// The same by the vehicle's similarity with the paper's
    /// ([`quadsmc_core::control::scaling`]), with its rotors' limits.
    Scaled,
}

/// Everything the four controllers are built from besides the vehicle,
/// the mode and the limits: PC's gains, boxes and adaptation options and
/// BSMC's switching gains. The baselines' other gains follow from PC's by
/// the matching rule ([`crate::gain_rule`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tuning {
    /// PC's gains.
    pub pc: PcGains<f64>,
    /// PC's estimate boxes (and ASMC's ceilings).
    pub bounds: PcBounds<f64>,
    /// The adaptation options of PC and ASMC.
    pub adaptation: AdaptationOptions<f64>,
    /// BSMC's attitude switching gains (N, N, N·m).
    pub k_s_att: Vector3<f64>,
    /// BSMC's position switching gains (m/s²).
    pub k_s_pos: Vector3<f64>,
}

impl Tuning {
    /// Table 3's gains, the default boxes and options, k_s = 1.5.
    pub fn paper() -> Self {
        let bsmc = BsmcGains::paper();
        Self {
            pc: PcGains::paper(),
            bounds: PcBounds::default(),
            adaptation: AdaptationOptions::default(),
            k_s_att: bsmc.k_s_att,
            k_s_pos: bsmc.k_s_pos,
        }
    }

    /// [`Tuning::paper`] by the gain rule for a vehicle.
    pub fn scaled(scaling: &Scaling<f64>) -> Self {
        let paper = Self::paper();
        let bsmc = scaling.bsmc_gains(&BsmcGains::paper());
        Self {
            pc: scaling.pc_gains(&paper.pc),
            bounds: scaling.pc_bounds(&paper.bounds),
            k_s_att: bsmc.k_s_att,
            k_s_pos: bsmc.k_s_pos,
            ..paper
        }
    }
}

impl Default for Tuning {
    fn default() -> Self {
        Self::paper()
    }
}

/// One of the four controllers, built for a scenario.
#[allow(clippy::large_enum_variant)] // held by value, one per run
#[derive(Clone, Debug)]
pub enum AnyController {
    /// The proposed controller.
    Pc(ProposedController<f64>),
    /// Standard backstepping.
    Sbc(Sbc<f64>),
    /// Backstepping sliding mode.
    Bsmc(Bsmc<f64>),
    /// Adaptive sliding mode.
    Asmc(Asmc<f64>),
}

impl AnyController {
    /// The controller `kind` for the model `params` with its rotors on
    /// `frame`, the tuning, PC's mode and the limits; the baselines' gains
    /// come from PC's by the comparison's rule ([`crate::gain_rule`]), so a
    /// change of PC's gains moves all four together. The core's
    /// constructors check every number.
    pub fn new(
        kind: ControllerKind,
        params: &Params<f64>,
        frame: Frame,
        tuning: &Tuning,
        mode: PcMode,
        limits: Limits<f64>,
    ) -> Result<Self, ConfigError<f64>> {
        // Every controller's gains derive from PC's: a bad one is reported
        // under PC's name, not under the baseline gain it would become.
        let Tuning {
            pc,
            bounds,
            adaptation,
            k_s_att,
            k_s_pos,
        } = *tuning;
        pc.validate()?;
        bounds.validate()?;
        Ok(match kind {
            ControllerKind::Pc => Self::Pc(
                ProposedController::new(params, pc, bounds, adaptation, limits, mode)?
                    .on_frame(frame),
            ),
            ControllerKind::Sbc => {
                Self::Sbc(Sbc::new(params, gain_rule::sbc(&pc), limits)?.on_frame(frame))
            }
            ControllerKind::Bsmc => Self::Bsmc(
                Bsmc::new(params, gain_rule::bsmc(&pc, k_s_att, k_s_pos), limits)?.on_frame(frame),
            ),
            ControllerKind::Asmc => Self::Asmc(
                Asmc::new(params, gain_rule::asmc(&pc, &bounds), adaptation, limits)?
                    .on_frame(frame),
            ),
        })
    }

    /// Which of the four it is.
    pub fn kind(&self) -> ControllerKind {
        match self {
            Self::Pc(_) => ControllerKind::Pc,
            Self::Sbc(_) => ControllerKind::Sbc,
            Self::Bsmc(_) => ControllerKind::Bsmc,
            Self::Asmc(_) => ControllerKind::Asmc,
        }
    }

    /// The controller behind the enum, for step-by-step use.
    pub fn as_controller(&mut self) -> &mut dyn Controller<f64> {
        match self {
            Self::Pc(c) => c,
            Self::Sbc(c) => c,
            Self::Bsmc(c) => c,
            Self::Asmc(c) => c,
        }
    }
}
