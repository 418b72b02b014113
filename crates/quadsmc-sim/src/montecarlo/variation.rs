//! Variations: `NAME=RANGE` parsed and checked, and how each draws.

use std::str::FromStr;

use quadsmc_core::{Lumped, Params};

use super::MonteCarloError;
use crate::scenario::{DisturbanceSpec, DisturbanceSum};

/// The vehicle parameters' names, comma-separated, for messages.
pub(super) fn parameter_names() -> String {
    Params::<f64>::paper()
        .fields()
        .iter()
        .map(|(name, _)| *name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// What a variation changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// One vehicle parameter of the plant, by its [`Params`] field name.
    Param(&'static str),
    /// A factor on every disturbance term.
    DisturbanceScale,
    /// An offset on each axis of the initial position (m).
    InitialPosition,
}

/// How a variation draws, from one number v uniform in [0, 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// `±P%`: nominal·(1 + f·(2v − 1)) with f = P/100.
    Relative(f64),
    /// `A..B`: low + (high − low)·v.
    Uniform {
        /// A.
        low: f64,
        /// B (≥ A).
        high: f64,
    },
    /// `±D`: D·(2v − 1).
    Symmetric(f64),
}

impl Range {
    /// The value drawn for `v` in [0, 1), around `nominal` for a relative range.
    pub fn sample(self, nominal: f64, v: f64) -> f64 {
        match self {
            Range::Relative(f) => nominal * (1.0 + f * (2.0 * v - 1.0)),
            Range::Uniform { low, high } => low + (high - low) * v,
            Range::Symmetric(d) => d * (2.0 * v - 1.0),
        }
    }

    /// The lowest and highest value the range can draw around `nominal`.
    pub fn bounds(self, nominal: f64) -> (f64, f64) {
        let (a, b) = (self.sample(nominal, 0.0), self.sample(nominal, 1.0));
        (a.min(b), a.max(b))
    }
}

/// One variation of a batch: what it changes and how it draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Variation {
    /// The variation as written (trimmed), e.g. `mass=±20%`.
    pub spec: String,
    /// What it changes.
    pub target: Target,
    /// How it draws.
    pub range: Range,
}

/// A number of a range, finite.
fn number(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{}` is not a number", text.trim()))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("`{}` is not finite", text.trim()))
    }
}

/// `±P%`, `±D` or `A..B`, whatever the name.
fn parse_range(text: &str) -> Result<Range, String> {
    let symmetric = text.strip_prefix('±').or_else(|| text.strip_prefix("+-"));
    if let Some(rest) = symmetric {
        let (value, percent) = match rest.strip_suffix('%') {
            Some(p) => (number(p)?, true),
            None => (number(rest)?, false),
        };
        if value < 0.0 {
            return Err(format!("the width {value} must be >= 0"));
        }
        Ok(if percent {
            Range::Relative(value / 100.0)
        } else {
            Range::Symmetric(value)
        })
    } else if let Some((a, b)) = text.split_once("..") {
        let (low, high) = (number(a)?, number(b)?);
        if low > high {
            return Err(format!("the low end {low} exceeds the high end {high}"));
        }
        Ok(Range::Uniform { low, high })
    } else {
        Err("expected ±P%, A..B or ±D".to_string())
    }
}

impl FromStr for Variation {
    type Err = MonteCarloError;

    /// Parses one `NAME=RANGE` (see the [module documentation](crate::montecarlo)).
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let spec = text.trim().to_string();
        let Some((name, range_text)) = spec.split_once('=') else {
            return Err(MonteCarloError::NoEquals { spec });
        };
        let (name, range_text) = (name.trim(), range_text.trim());
        let target = match name {
            "disturbance_scale" => Target::DisturbanceScale,
            "initial_position" => Target::InitialPosition,
            _ => match Params::<f64>::paper()
                .fields()
                .into_iter()
                .find(|(field, _)| *field == name)
            {
                Some((field, _)) => Target::Param(field),
                None => {
                    return Err(MonteCarloError::UnknownName {
                        name: name.to_string(),
                        spec,
                    })
                }
            },
        };
        let bad = |reason: String| MonteCarloError::BadRange {
            spec: spec.clone(),
            range: range_text.to_string(),
            reason,
        };
        let range = parse_range(range_text).map_err(bad)?;
        let suits = match (target, range) {
            (Target::Param(_), Range::Relative(_) | Range::Uniform { .. }) => Ok(()),
            (Target::Param(_), Range::Symmetric(_)) => Err("a vehicle parameter takes ±P% or A..B"),
            (Target::DisturbanceScale, Range::Uniform { .. }) => Ok(()),
            (Target::DisturbanceScale, _) => Err("disturbance_scale takes A..B"),
            (Target::InitialPosition, Range::Symmetric(_)) => Ok(()),
            (Target::InitialPosition, _) => Err("initial_position takes ±D (m on each axis)"),
        };
        suits.map_err(|reason| bad(reason.to_string()))?;
        Ok(Self {
            target,
            range,
            spec,
        })
    }
}

impl Variation {
    /// The name of the varied quantity as written before `=`.
    pub fn name(&self) -> &'static str {
        match self.target {
            Target::Param(name) => name,
            Target::DisturbanceScale => "disturbance_scale",
            Target::InitialPosition => "initial_position",
        }
    }

    /// The names of the values it draws, as CSV columns: the parameter's
    /// name, `disturbance_scale`, or `initial_dx_m`, `initial_dy_m`,
    /// `initial_dz_m`.
    pub fn columns(&self) -> Vec<&'static str> {
        match self.target {
            Target::InitialPosition => vec!["initial_dx_m", "initial_dy_m", "initial_dz_m"],
            _ => vec![self.name()],
        }
    }
}

/// Parses a comma-separated list of variations (an empty or blank list is
/// no variation); a name may appear once.
pub fn parse_list(list: &str) -> Result<Vec<Variation>, MonteCarloError> {
    if list.trim().is_empty() {
        return Ok(Vec::new());
    }
    let mut out: Vec<Variation> = Vec::new();
    for item in list.split(',') {
        if item.trim().is_empty() {
            return Err(MonteCarloError::EmptyItem {
                list: list.to_string(),
            });
        }
        let v: Variation = item.parse()?;
        if out.iter().any(|seen| seen.target == v.target) {
            return Err(MonteCarloError::Duplicate {
                name: v.name().to_string(),
                spec: v.spec,
            });
        }
        out.push(v);
    }
    Ok(out)
}

/// The slot of a parameter by field name.
pub(super) fn param_slot<'a>(p: &'a mut Params<f64>, name: &str) -> Option<&'a mut f64> {
    p.fields_mut()
        .into_iter()
        .find(|(field, _)| *field == name)
        .map(|(_, slot)| slot)
}

fn scale_lumped(d: &mut Lumped<f64>, k: f64) {
    d.att *= k;
    d.pos *= k;
}

/// Multiplies every term of a disturbance by `k`.
pub(super) fn scale_disturbance(d: &mut DisturbanceSum, k: f64) {
    for term in &mut d.0 {
        match term {
            DisturbanceSpec::PaperSinusoids(p) => p.scale *= k,
            DisturbanceSpec::Constant(c) => scale_lumped(c, k),
            DisturbanceSpec::Step(s) => scale_lumped(&mut s.value, k),
        }
    }
}

/// Checks that every draw gives a valid vehicle: each range end alone,
/// then all ranges at their ends together (the only joint constraint of
/// [`Params::validate`] is `omega_max > omega_min`).
pub(super) fn check_domain(
    nominal: &Params<f64>,
    variations: &[Variation],
) -> Result<(), MonteCarloError> {
    let params: Vec<(&Variation, &'static str)> = variations
        .iter()
        .filter_map(|v| match v.target {
            Target::Param(name) => Some((v, name)),
            _ => None,
        })
        .collect();
    let mut worst = *nominal;
    for (v, name) in &params {
        let (low, high) = v.range.bounds(nominal.get(name).unwrap_or(f64::NAN));
        for value in [low, high] {
            let mut p = *nominal;
            if let Some(slot) = param_slot(&mut p, name) {
                *slot = value;
            }
            p.validate().map_err(|e| MonteCarloError::OutOfDomain {
                spec: v.spec.clone(),
                name: name.to_string(),
                value,
                reason: e.problem.to_string(),
            })?;
        }
        if let Some(slot) = param_slot(&mut worst, name) {
            *slot = if *name == "omega_min" { high } else { low };
        }
    }
    if let Err(e) = worst.validate() {
        let spec_of = |n: &str| {
            params
                .iter()
                .find(|(_, name)| *name == n)
                .map(|(v, _)| v.spec.clone())
                .unwrap_or_default()
        };
        return Err(MonteCarloError::Conflict {
            spec: spec_of("omega_min"),
            other: spec_of("omega_max"),
            reason: format!("`{}` {}", e.path(), e.problem),
        });
    }
    Ok(())
}
