//! The four controllers of the comparison, by name.

use std::fmt;
use std::str::FromStr;

use quadsmc_core::{Asmc, AsmcGains, Bsmc, BsmcGains, PcBounds, ProposedController, Sbc, SbcGains};

use crate::runner::{fly, Run};
use crate::scenario::Scenario;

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

/// Flies `scenario` with the controller `kind`, built from the scenario's
/// vehicle (as the controller's model), gains and limits. The baselines'
/// gains are matched to the scenario's PC gains (k1 = λ, k2 = c, ASMC's
/// rates = PC's disturbance rates; see `SbcGains::matched`), so a change of
/// PC's gains moves all four together.
pub fn simulate(scenario: &Scenario, kind: ControllerKind) -> Run {
    let p = &scenario.params;
    let limits = scenario.limits;
    let pc_gains = scenario.pc_gains;
    let bounds = PcBounds::default();
    match kind {
        ControllerKind::Pc => {
            let pc = ProposedController::new(p, pc_gains, bounds, limits, scenario.mode);
            fly(scenario, kind, pc)
        }
        ControllerKind::Sbc => fly(
            scenario,
            kind,
            Sbc::new(p, SbcGains::matched(&pc_gains), limits),
        ),
        ControllerKind::Bsmc => {
            let gains = BsmcGains {
                backstepping: SbcGains::matched(&pc_gains),
                ..BsmcGains::paper()
            };
            fly(scenario, kind, Bsmc::new(p, gains, limits))
        }
        ControllerKind::Asmc => fly(
            scenario,
            kind,
            Asmc::new(p, AsmcGains::matched(&pc_gains, &bounds), limits),
        ),
    }
}
