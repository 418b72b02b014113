//! The four controllers of the comparison, by name.

use std::fmt;
use std::str::FromStr;

use quadsmc_core::{
    Asmc, AsmcGains, Bsmc, BsmcGains, Controller, PcBounds, ProposedController, Sbc, SbcGains,
};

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
    /// The controller `kind` with the scenario's vehicle (as the
    /// controller's model), gains and limits. The baselines' gains are
    /// matched to the scenario's PC gains (k1 = λ, k2 = c, ASMC's rates =
    /// PC's disturbance rates; see `SbcGains::matched`), so a change of PC's
    /// gains moves all four together.
    pub fn build(kind: ControllerKind, scenario: &Scenario) -> Self {
        let (p, limits, pc_gains) = (&scenario.params, scenario.limits, scenario.pc_gains);
        let bounds = PcBounds::default();
        let matched = SbcGains::matched(&pc_gains);
        match kind {
            ControllerKind::Pc => Self::Pc(ProposedController::new(
                p,
                pc_gains,
                bounds,
                limits,
                scenario.mode,
            )),
            ControllerKind::Sbc => Self::Sbc(Sbc::new(p, matched, limits)),
            ControllerKind::Bsmc => Self::Bsmc(Bsmc::new(
                p,
                BsmcGains {
                    backstepping: matched,
                    ..BsmcGains::paper()
                },
                limits,
            )),
            ControllerKind::Asmc => {
                Self::Asmc(Asmc::new(p, AsmcGains::matched(&pc_gains, &bounds), limits))
            }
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

/// Flies `scenario` with the controller `kind` (see [`AnyController::build`]);
/// the loop is monomorphised per controller, with no dispatch per step.
pub fn simulate(scenario: &Scenario, kind: ControllerKind) -> Run {
    match AnyController::build(kind, scenario) {
        AnyController::Pc(c) => fly(scenario, kind, c),
        AnyController::Sbc(c) => fly(scenario, kind, c),
        AnyController::Bsmc(c) => fly(scenario, kind, c),
        AnyController::Asmc(c) => fly(scenario, kind, c),
    }
}
