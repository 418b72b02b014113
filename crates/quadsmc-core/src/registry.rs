//! The controllers of the crate by kind, in one table: their names and
//! descriptions ([`ControllerKind`]), what all of them are built from
//! besides the vehicle ([`Tuning`]), and one of them built by one function
//! ([`AnyController::new`]). The simulator, the Python package and the C
//! ABI build their controllers here, so a controller is the same wherever
//! it is built; `AnyController` is `#[repr(C, u32)]` (its tag is the
//! kind's code) so that the C ABI's storage holds it as it is.
//!
//! A controller added later is its law file, a variant here (kind, name,
//! description, its arm of [`AnyController::new`] and of the dispatch),
//! and its gains in the rules of [`crate::tuning`].

use core::fmt;

use crate::config::{ConfigError, Field, Fields, SetError, Shape};
use crate::control::asmc::Asmc;
use crate::control::bsmc::{Bsmc, SwitchingGains};
use crate::control::cascade::CascadeOptions;
use crate::control::controller::{
    ActuatorSaturation, AttitudeSetpoint, ControlOutput, Controller, Estimates,
};
use crate::control::measurement::Measurement;
use crate::control::pc::{PcBounds, PcGains, ProposedController};
use crate::control::px4::{Px4, Px4Gains};
use crate::control::sbc::Sbc;
use crate::control::se3::{Se3, Se3Gains};
use crate::params::Params;
use crate::real::Real;
use crate::state::Reference;
use crate::tuning::matching;
use crate::tuning::scaling::Scaling;

/// Which controller: the paper's four, then the field's baselines (the
/// geometric controller, PX4's cascade). The discriminant is the kind's
/// code in the C ABI (`QS_KIND_*`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u32)]
pub enum ControllerKind {
    /// The proposed dual-prediction adaptive sliding mode.
    Pc = 0,
    /// Standard backstepping.
    Sbc = 1,
    /// Backstepping sliding mode.
    Bsmc = 2,
    /// Adaptive sliding mode.
    Asmc = 3,
    /// Geometric tracking on SE(3).
    Se3 = 4,
    /// PX4's multicopter cascade.
    Px4 = 5,
}

impl ControllerKind {
    /// The paper's four, in its column order (SBC, BSMC, ASMC, PC): the
    /// columns of its Table 4.
    pub const PAPER: [Self; 4] = [Self::Sbc, Self::Bsmc, Self::Asmc, Self::Pc];

    /// Every kind: the paper's four in its column order ([`Self::PAPER`]),
    /// then the field's baselines (SE3, PX4).
    pub const ALL: [Self; 6] = [
        Self::Sbc,
        Self::Bsmc,
        Self::Asmc,
        Self::Pc,
        Self::Se3,
        Self::Px4,
    ];

    /// The short name of the command line, files and Python.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sbc => "sbc",
            Self::Bsmc => "bsmc",
            Self::Asmc => "asmc",
            Self::Pc => "pc",
            Self::Se3 => "se3",
            Self::Px4 => "px4",
        }
    }

    /// One line on what it is.
    pub fn description(self) -> &'static str {
        match self {
            Self::Sbc => "standard backstepping (the paper's first baseline)",
            Self::Bsmc => "backstepping sliding mode (the paper's second baseline)",
            Self::Asmc => "adaptive sliding mode (the paper's third baseline)",
            Self::Pc => "the proposed dual-prediction adaptive sliding mode",
            Self::Se3 => "geometric tracking on SE(3) (Lee et al. 2010; RotorPy's SE3Control)",
            Self::Px4 => {
                "PX4's multicopter cascade (mc_pos_control, mc_att_control, mc_rate_control)"
            }
        }
    }

    /// The kind called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The kind of a C ABI code.
    pub fn from_code(code: u32) -> Option<Self> {
        Self::ALL.into_iter().find(|k| *k as u32 == code)
    }

    /// Whether the kind runs the paper's formulas as printed too
    /// ([`crate::Mode::AsPrinted`]): PC's only; the baselines run the
    /// robust command, SE3 its own law with the limits.
    pub fn has_as_printed_mode(self) -> bool {
        self == Self::Pc
    }
}

impl fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no [`ControllerKind`]'s.
#[cfg(feature = "std")]
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownController(pub std::string::String);

#[cfg(feature = "std")]
impl fmt::Display for UnknownController {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown controller `{}`: must be one of {KindNames}",
            self.0
        )
    }
}

#[cfg(feature = "std")]
impl core::error::Error for UnknownController {}

#[cfg(feature = "std")]
impl core::str::FromStr for ControllerKind {
    type Err = UnknownController;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_name(s).ok_or_else(|| UnknownController(s.into()))
    }
}

/// The names of [`ControllerKind::ALL`] in order, comma-separated: what an
/// error message or a help text lists.
#[derive(Clone, Copy, Debug)]
pub struct KindNames;

impl fmt::Display for KindNames {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The order a user reads them in: by code, PC first, then the
        // paper's baselines.
        let mut order = ControllerKind::ALL;
        order.sort_unstable();
        for (i, kind) in order.into_iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(kind.name())?;
        }
        Ok(())
    }
}

/// The gains the controllers are built from, besides the options they
/// share ([`CascadeOptions`]): PC's gains and boxes, BSMC's switching
/// gains, SE3's gains and PX4's parameters. The paper's baselines' other
/// gains follow from PC's by the matching rule
/// ([`crate::tuning::matching`]), so a change of PC's gains moves the
/// paper's four together; SE3's and PX4's are their own.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tuning<T: Real> {
    /// PC's gains.
    pub pc: PcGains<T>,
    /// PC's estimate boxes (and ASMC's ceilings).
    pub bounds: PcBounds<T>,
    /// BSMC's switching gains.
    pub switching: SwitchingGains<T>,
    /// SE3's gains.
    pub se3: Se3Gains<T>,
    /// PX4's parameters ([`Px4Gains`]): normalized by the vehicle's thrust
    /// and torque, so the same for every vehicle.
    pub px4: Px4Gains<T>,
}

impl<T: Real> Tuning<T> {
    /// Table 3's gains, the default boxes, k_s = 1.5; SE3's RotorPy gains
    /// ([`Se3Gains::rotorpy`]).
    pub fn paper() -> Self {
        Self {
            pc: PcGains::paper(),
            bounds: PcBounds::default(),
            switching: SwitchingGains::paper(),
            se3: Se3Gains::rotorpy(),
            px4: Px4Gains::px4_defaults(),
        }
    }

    /// [`Tuning::paper`] by the scaling rule for a vehicle. SE3's gains
    /// are accelerations per unit error (its law multiplies them by the
    /// vehicle's m and J), so the same gains give every vehicle the same
    /// natural frequencies and damping: they are kept (docs/vehicles.md).
    pub fn scaled(scaling: &Scaling<T>) -> Self {
        let paper = Self::paper();
        Self {
            pc: scaling.pc_gains(&paper.pc),
            bounds: scaling.pc_bounds(&paper.bounds),
            switching: scaling.switching_gains(&paper.switching),
            se3: paper.se3,
            px4: paper.px4,
        }
    }

    /// Calls `f` on every field of PC's gains, then its boxes, then BSMC's
    /// switching gains, then SE3's gains, then PX4's parameters: the keys of
    /// a Python `gains` dict (the scenario file has a table for each).
    pub fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        self.pc.visit(f);
        self.bounds.visit(f);
        self.switching.visit(f);
        self.se3.visit(f);
        self.px4.visit(f);
    }

    /// The shape of the field `name` of [`Tuning::visit`], if there is one.
    pub fn shape(&self, name: &str) -> Option<Shape> {
        [
            self.pc.shape(name),
            self.bounds.shape(name),
            self.switching.shape(name),
            self.se3.shape(name),
            self.px4.shape(name),
        ]
        .into_iter()
        .flatten()
        .next()
    }

    /// The field `name` of [`Tuning::visit`] set to `numbers` (see
    /// [`Fields::set`]).
    pub fn set(&mut self, name: &str, numbers: &[T], vector: bool) -> Result<(), SetError> {
        // Each table in turn, until one knows the name.
        let unknown = |r: &Result<(), SetError>| matches!(r, Err(SetError::Unknown));
        let mut r = self.pc.set(name, numbers, vector);
        if unknown(&r) {
            r = self.bounds.set(name, numbers, vector);
        }
        if unknown(&r) {
            r = self.switching.set(name, numbers, vector);
        }
        if unknown(&r) {
            r = self.se3.set(name, numbers, vector);
        }
        if unknown(&r) {
            r = self.px4.set(name, numbers, vector);
        }
        r
    }

    /// Checks PC's gains and boxes, which the paper's controllers' gains
    /// derive from: a bad one is reported under PC's name, not under the
    /// baseline gain it would become. (BSMC's k_s and SE3's gains are
    /// checked by their constructors.)
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        self.pc.validate()?;
        self.bounds.validate()
    }
}

impl<T: Real> Default for Tuning<T> {
    fn default() -> Self {
        Self::paper()
    }
}

/// Work done with a controller whatever its kind, generic over its type:
/// [`AnyController::run`] hands it the controller it holds.
pub trait ControllerTask<T: Real> {
    /// What the work gives.
    type Output;
    /// The work, on the controller `kind`.
    fn run<C: Controller<T>>(self, kind: ControllerKind, controller: C) -> Self::Output;
}

/// One of the crate's controllers, built for a vehicle. It is a
/// [`Controller`] (each call dispatched on the kind); match on it to run
/// one controller's loop monomorphised.
#[allow(clippy::large_enum_variant)] // held by value: one per flight
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, u32)]
pub enum AnyController<T: Real> {
    /// The proposed controller.
    Pc(ProposedController<T>) = ControllerKind::Pc as u32,
    /// Standard backstepping.
    Sbc(Sbc<T>) = ControllerKind::Sbc as u32,
    /// Backstepping sliding mode.
    Bsmc(Bsmc<T>) = ControllerKind::Bsmc as u32,
    /// Adaptive sliding mode.
    Asmc(Asmc<T>) = ControllerKind::Asmc as u32,
    /// Geometric tracking on SE(3).
    Se3(Se3<T>) = ControllerKind::Se3 as u32,
    /// PX4's multicopter cascade.
    Px4(Px4<T>) = ControllerKind::Px4 as u32,
}

impl<T: Real> AnyController<T> {
    /// The controller `kind` for the model `params` with `tuning` and
    /// the shared `options` (limits, command filter, adaptation, mode,
    /// rotor frame); the paper's baselines' gains come from PC's by the
    /// matching rule, and they run the robust command whatever
    /// `options.mode` (the as-printed mode is PC's:
    /// [`ControllerKind::has_as_printed_mode`]); SE3 is built from
    /// `tuning.se3` and the limits.
    /// Checks the tuning first (a bad gain is named as PC's), then the
    /// kind's own constructor checks every number.
    pub fn new(
        kind: ControllerKind,
        params: &Params<T>,
        tuning: &Tuning<T>,
        options: CascadeOptions<T>,
    ) -> Result<Self, ConfigError<T>> {
        tuning.validate()?;
        let Tuning {
            pc,
            bounds,
            switching,
            se3,
            px4,
        } = *tuning;
        Ok(match kind {
            ControllerKind::Pc => Self::Pc(ProposedController::new(params, pc, bounds, options)?),
            ControllerKind::Sbc => Self::Sbc(Sbc::new(params, matching::sbc(&pc), options)?),
            ControllerKind::Bsmc => {
                Self::Bsmc(Bsmc::new(params, matching::bsmc(&pc, switching), options)?)
            }
            ControllerKind::Asmc => {
                Self::Asmc(Asmc::new(params, matching::asmc(&pc, &bounds), options)?)
            }
            ControllerKind::Se3 => Self::Se3(Se3::new(params, se3, options)?),
            ControllerKind::Px4 => Self::Px4(Px4::new(params, px4, options)?),
        })
    }

    /// Which kind it is.
    pub fn kind(&self) -> ControllerKind {
        match self {
            Self::Pc(_) => ControllerKind::Pc,
            Self::Sbc(_) => ControllerKind::Sbc,
            Self::Bsmc(_) => ControllerKind::Bsmc,
            Self::Asmc(_) => ControllerKind::Asmc,
            Self::Se3(_) => ControllerKind::Se3,
            Self::Px4(_) => ControllerKind::Px4,
        }
    }

    /// `task` run with the controller held, by value, as its own type: a
    /// loop written once over [`Controller`] is compiled per kind, with no
    /// dispatch per step (the simulator's closed loop runs this way).
    pub fn run<R: ControllerTask<T>>(self, task: R) -> R::Output {
        let kind = self.kind();
        match self {
            Self::Pc(c) => task.run(kind, c),
            Self::Sbc(c) => task.run(kind, c),
            Self::Bsmc(c) => task.run(kind, c),
            Self::Asmc(c) => task.run(kind, c),
            Self::Se3(c) => task.run(kind, c),
            Self::Px4(c) => task.run(kind, c),
        }
    }

    /// The controller behind the kind, as the contract every kind keeps.
    #[inline(always)]
    pub fn as_controller(&mut self) -> &mut dyn Controller<T> {
        match self {
            Self::Pc(c) => c,
            Self::Sbc(c) => c,
            Self::Bsmc(c) => c,
            Self::Asmc(c) => c,
            Self::Se3(c) => c,
            Self::Px4(c) => c,
        }
    }

    /// The same, read only.
    #[inline(always)]
    pub fn as_view(&self) -> &dyn Controller<T> {
        match self {
            Self::Pc(c) => c,
            Self::Sbc(c) => c,
            Self::Bsmc(c) => c,
            Self::Asmc(c) => c,
            Self::Se3(c) => c,
            Self::Px4(c) => c,
        }
    }

    /// This controller with the field `name` of its own gains set to
    /// `numbers` (as [`Fields::set`]: a vector field takes all its
    /// components), checked and started again on the same vehicle: SE3's
    /// gains and PX4's parameters, by the names of their scenario tables.
    /// The paper's four take their gains from PC's when they are built
    /// ([`OwnGainError::NotOwn`]).
    pub fn with_own_gain(
        &self,
        name: &str,
        numbers: &[T],
        vector: bool,
    ) -> Result<Self, OwnGainError<T>> {
        match self {
            Self::Se3(c) => {
                own_gain_set(*c.gains(), name, numbers, vector, |g| c.with_gains(g)).map(Self::Se3)
            }
            Self::Px4(c) => {
                own_gain_set(*c.gains(), name, numbers, vector, |g| c.with_gains(g)).map(Self::Px4)
            }
            _ => Err(OwnGainError::NotOwn),
        }
    }
}

/// `gains` with the field `name` set to `numbers`, then `rebuild` of them.
fn own_gain_set<T: Real, G: Fields<T>, C>(
    mut gains: G,
    name: &str,
    numbers: &[T],
    vector: bool,
    rebuild: impl FnOnce(G) -> Result<C, ConfigError<T>>,
) -> Result<C, OwnGainError<T>> {
    gains
        .set(name, numbers, vector)
        .map_err(OwnGainError::Set)?;
    rebuild(gains).map_err(OwnGainError::Config)
}

/// Why [`AnyController::with_own_gain`] refused.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OwnGainError<T: Real> {
    /// The kind has no gains of its own (the paper's four).
    NotOwn,
    /// No such field, or not of that shape.
    Set(SetError),
    /// The value is out of the field's range.
    Config(ConfigError<T>),
}

impl<T: Real> Controller<T> for AnyController<T> {
    #[inline(always)]
    fn position_step(
        &mut self,
        m: &Measurement<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> AttitudeSetpoint<T> {
        self.as_controller().position_step(m, reference, dt)
    }

    #[inline(always)]
    fn attitude_step(
        &mut self,
        m: &Measurement<T>,
        setpoint: &AttitudeSetpoint<T>,
        dt: T,
    ) -> ControlOutput<T> {
        self.as_controller().attitude_step(m, setpoint, dt)
    }

    #[inline(always)]
    fn step(&mut self, m: &Measurement<T>, reference: &Reference<T>, dt: T) -> ControlOutput<T> {
        self.as_controller().step(m, reference, dt)
    }

    fn set_actuator_saturation(&mut self, saturation: ActuatorSaturation) {
        self.as_controller().set_actuator_saturation(saturation);
    }

    fn reset(&mut self) {
        self.as_controller().reset();
    }

    fn estimates(&self) -> Estimates<T> {
        self.as_view().estimates()
    }

    fn estimate_names(&self) -> &'static [&'static str] {
        self.as_view().estimate_names()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// SE3's and PX4's own gains are set by name on a built controller,
    /// checked as their constructors check them; the paper's four refuse.
    #[test]
    fn own_gains_are_set_by_name_and_checked() {
        let p = Params::<f64>::paper();
        let options = CascadeOptions::for_params(&p);
        let build = |kind| AnyController::new(kind, &p, &Tuning::paper(), options).unwrap();
        let se3 = build(ControllerKind::Se3);
        let soft = se3.with_own_gain("kp_pos", &[1.0, 2.0, 3.0], true);
        assert!(
            matches!(soft, Ok(AnyController::Se3(c)) if c.gains().kp_pos == nalgebra::Vector3::new(1.0, 2.0, 3.0)),
            "{soft:?}"
        );
        let px4 = build(ControllerKind::Px4).with_own_gain("mc_rollrate_p", &[0.2], false);
        assert!(
            matches!(px4, Ok(AnyController::Px4(c)) if c.gains().mc_rollrate_p == 0.2),
            "{px4:?}"
        );
        assert_eq!(
            se3.with_own_gain("mc_rollrate_p", &[0.2], false),
            Err(OwnGainError::Set(SetError::Unknown))
        );
        assert!(matches!(
            se3.with_own_gain("kp_pos", &[1.0], false),
            Err(OwnGainError::Set(SetError::Shape(_)))
        ));
        assert!(matches!(
            se3.with_own_gain("k_ff", &[2.0], false),
            Err(OwnGainError::Config(ConfigError { field: "k_ff", .. }))
        ));
        assert_eq!(
            build(ControllerKind::Pc).with_own_gain("kp_pos", &[1.0, 1.0, 1.0], true),
            Err(OwnGainError::NotOwn)
        );
    }

    #[test]
    fn kinds_round_trip_by_name_and_code() {
        for kind in ControllerKind::ALL {
            assert_eq!(ControllerKind::from_name(kind.name()), Some(kind));
            assert_eq!(ControllerKind::from_code(kind as u32), Some(kind));
        }
        assert_eq!(ControllerKind::from_name("pid"), None);
        assert_eq!(ControllerKind::from_code(6), None);
        // The paper's four lead ALL, in the paper's order.
        assert_eq!(ControllerKind::ALL[..4], ControllerKind::PAPER);
    }

    #[test]
    fn each_kind_builds_its_controller() {
        let p = Params::<f64>::paper();
        for kind in ControllerKind::ALL {
            let c = AnyController::new(kind, &p, &Tuning::paper(), CascadeOptions::for_params(&p))
                .unwrap();
            assert_eq!(c.kind(), kind);
        }
        let mut bad = Tuning::paper();
        bad.pc.beta.x = -1.0;
        let options = CascadeOptions::for_params(&p);
        let e = AnyController::new(ControllerKind::Sbc, &p, &bad, options).unwrap_err();
        assert_eq!(e.field, "beta", "named as PC's gain");
    }
}
