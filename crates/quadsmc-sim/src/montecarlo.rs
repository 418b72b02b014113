//! Monte Carlo batches: N copies of a scenario, each with the vehicle,
//! the disturbance and the initial position drawn at random, flown in
//! parallel, summarised run by run and as a distribution per metric.
//!
//! # Variations
//!
//! A variation is written `NAME=RANGE`; a batch takes a comma-separated
//! list of them, each name at most once.
//!
//! | name | ranges | what is drawn |
//! |---|---|---|
//! | a vehicle parameter (`mass`, `ix`, `k_x`, …, any field of [`Params`]) | `±P%` or `A..B` | `±P%`: nominal·(1 + P/100·v) with v uniform in [−1, 1); `A..B`: uniform in [A, B) |
//! | `disturbance_scale` | `A..B` | a factor k uniform in [A, B) that multiplies every disturbance term |
//! | `initial_position` | `±D` | an offset uniform in [−D, D) m added to each axis of the initial position |
//!
//! `+-` may be written for `±`. A drawn vehicle must stay valid
//! ([`Params::validate`]) at both ends of every range, which is checked
//! before anything flies.
//!
//! # Model mismatch
//!
//! Only the plant flies the drawn vehicle ([`Scenario::plant_params`]);
//! the controller keeps the scenario's nominal model, limits and gains,
//! which is what a robustness study asks: how does a controller tuned for
//! one vehicle cope with another.
//!
//! # Determinism
//!
//! Run `i` draws its values from ChaCha8 seeded with the batch seed, on
//! stream `i`, so a run's draws depend on `(seed, i)` only and a batch
//! gives the same rows whatever the number of threads.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::str::FromStr;

use quadsmc_core::{Lumped, Params};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::controllers::{AnyController, ControllerKind};
use crate::runner::fly_any;
use crate::scenario::{DisturbanceSpec, DisturbanceSum, Scenario};
use crate::sink::Discard;
use crate::summary::Summary;

/// The most runs of one batch: each run's row (its draws and metrics,
/// a few hundred bytes) is kept in memory for the CSV and the statistics,
/// so 10⁶ runs stay within a few hundred MB.
pub const MAX_RUNS: usize = 1_000_000;

/// Why a batch cannot be set up or run. Errors about a variation name the
/// variation as written and the part of it that is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MonteCarloError {
    /// The scenario's controller cannot be built (a scenario changed after
    /// its validation).
    #[error("{0}")]
    Controller(quadsmc_core::ConfigError<f64>),
    /// A variation without `=`.
    #[error("variation `{spec}`: expected NAME=RANGE, e.g. mass=±20% or disturbance_scale=0..2")]
    NoEquals {
        /// The variation as written.
        spec: String,
    },
    /// An empty item in a comma-separated list.
    #[error("variation list `{list}`: has an empty item")]
    EmptyItem {
        /// The list as written.
        list: String,
    },
    /// A name that is neither a vehicle parameter nor one of the two others.
    #[error(
        "variation `{spec}`: unknown name `{name}`: must be disturbance_scale, initial_position \
         or a vehicle parameter ({})",
        parameter_names()
    )]
    UnknownName {
        /// The variation as written.
        spec: String,
        /// The name before `=`.
        name: String,
    },
    /// A range that does not parse or does not suit its name.
    #[error("variation `{spec}`: range `{range}`: {reason}")]
    BadRange {
        /// The variation as written.
        spec: String,
        /// The part after `=`.
        range: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The same name twice in one batch.
    #[error("variation `{spec}`: `{name}` is already varied")]
    Duplicate {
        /// The second variation of the name, as written.
        spec: String,
        /// The name.
        name: String,
    },
    /// A range whose end makes the vehicle invalid.
    #[error("variation `{spec}`: would draw {name} = {value}: {reason}")]
    OutOfDomain {
        /// The variation as written.
        spec: String,
        /// The parameter.
        name: String,
        /// The end of the range that is out of the domain.
        value: f64,
        /// What the parameter must be.
        reason: String,
    },
    /// Two ranges that together can make the vehicle invalid.
    #[error("variations `{spec}` and `{other}` can draw an invalid vehicle: {reason}")]
    Conflict {
        /// One variation, as written.
        spec: String,
        /// The other one.
        other: String,
        /// What the vehicle must satisfy.
        reason: String,
    },
    /// A batch of no runs, or of more than [`MAX_RUNS`].
    #[error("runs = {0}: must be in 1..={MAX_RUNS} (every row of a batch is kept in memory)")]
    Runs(usize),
    /// A pool of no threads, or of more than the machine runs at once.
    #[error("threads = {0}: must be in 1..={1}, the threads this machine runs at once")]
    Threads(usize, usize),
    /// The thread pool could not be started.
    #[error("cannot start the thread pool: {0}")]
    Pool(String),
}

/// The vehicle parameters' names, comma-separated, for messages.
fn parameter_names() -> String {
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

    /// Parses one `NAME=RANGE` (see the [module documentation](self)).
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
fn param_slot<'a>(p: &'a mut Params<f64>, name: &str) -> Option<&'a mut f64> {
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
fn scale_disturbance(d: &mut DisturbanceSum, k: f64) {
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
fn check_domain(nominal: &Params<f64>, variations: &[Variation]) -> Result<(), MonteCarloError> {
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

/// A metric of the batch table: its name (the [`Summary`] key) and how to
/// read it from a summary (`None` when the run has no value).
pub type Metric = (&'static str, fn(&Summary) -> Option<f64>);

/// The metrics of each row and of the distribution, in column order.
pub const METRICS: [Metric; 11] = [
    ("settling_time_s", |s| s.settling_time_s),
    ("settling_time_band_s", |s| s.settling_time_band_s),
    ("rms_position_error_m", |s| s.rms_position_error_m),
    ("max_position_error_m", |s| s.max_position_error_m),
    ("attitude_overshoot_rad", |s| Some(s.attitude_overshoot_rad)),
    ("attitude_error_peak_rad", |s| {
        Some(s.attitude_error_peak_rad)
    }),
    ("chattering_index", |s| s.chattering_index),
    ("u2_total_variation", |s| s.input_total_variation[1]),
    ("disturbance_rejection_rms_m", |s| {
        s.disturbance_rejection_rms_m
    }),
    ("control_effort", |s| Some(s.control_effort)),
    ("final_position_error_m", |s| Some(s.final_position_error_m)),
];

/// A batch, set up and checked, ready to fly.
#[derive(Clone, Debug)]
pub struct MonteCarlo {
    scenario: Scenario,
    controller: AnyController,
    variations: Vec<Variation>,
    runs: usize,
    seed: u64,
}

impl MonteCarlo {
    /// `runs` copies of `scenario` flown by `controller`, drawn with
    /// `variations` from `seed`. Fails when `runs` is 0 or when a range
    /// can draw an invalid vehicle.
    pub fn new(
        scenario: &Scenario,
        controller: ControllerKind,
        variations: Vec<Variation>,
        runs: usize,
        seed: u64,
    ) -> Result<Self, MonteCarloError> {
        if runs == 0 || runs > MAX_RUNS {
            return Err(MonteCarloError::Runs(runs));
        }
        check_domain(&scenario.params, &variations)?;
        let controller = scenario
            .controller_for(controller)
            .map_err(MonteCarloError::Controller)?;
        let scenario = scenario.clone();
        Ok(Self {
            scenario,
            controller,
            variations,
            runs,
            seed,
        })
    }

    /// The names of the drawn values, in row order (see [`Variation::columns`]).
    pub fn drawn_names(&self) -> Vec<&'static str> {
        self.variations
            .iter()
            .flat_map(Variation::columns)
            .collect()
    }

    /// Run `index`'s drawn values and the scenario it flies: the drawn
    /// vehicle as the plant's (the controller's model stays nominal), the
    /// disturbance scaled, the initial position offset.
    pub fn draw(&self, index: usize) -> (Vec<f64>, Scenario) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index as u64);
        let mut scenario = self.scenario.clone();
        let mut plant = scenario.params;
        let mut drawn = Vec::new();
        for v in &self.variations {
            match v.target {
                Target::Param(name) => {
                    if let Some(slot) = param_slot(&mut plant, name) {
                        *slot = v.range.sample(*slot, rng.random());
                        drawn.push(*slot);
                    }
                }
                Target::DisturbanceScale => {
                    let k = v.range.sample(1.0, rng.random());
                    scale_disturbance(&mut scenario.disturbance, k);
                    drawn.push(k);
                }
                Target::InitialPosition => {
                    for axis in scenario.initial.pos.iter_mut() {
                        let offset = v.range.sample(0.0, rng.random());
                        *axis += offset;
                        drawn.push(offset);
                    }
                }
            }
        }
        scenario.plant_params = Some(plant);
        (drawn, scenario)
    }

    /// Flies run `index` and summarises it.
    pub fn fly(&self, index: usize) -> Row {
        let (drawn, scenario) = self.draw(index);
        let Ok(run) = fly_any(&scenario, self.controller.clone(), &mut Discard);
        Row {
            run: index,
            drawn,
            summary: run.summary,
        }
    }

    /// Flies every run on a pool of `threads` threads (`None`: one per
    /// core), calling `on_done` after each run (from the worker threads),
    /// and returns the rows in run order.
    pub fn run(
        &self,
        threads: Option<usize>,
        on_done: &(dyn Fn() + Sync),
    ) -> Result<Batch, MonteCarloError> {
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(t) = threads {
            let most = std::thread::available_parallelism().map_or(1, usize::from);
            if t == 0 || t > most {
                return Err(MonteCarloError::Threads(t, most));
            }
            builder = builder.num_threads(t);
        }
        let pool = builder
            .build()
            .map_err(|e| MonteCarloError::Pool(e.to_string()))?;
        let rows = pool.install(|| {
            (0..self.runs)
                .into_par_iter()
                .map(|i| {
                    let row = self.fly(i);
                    on_done();
                    row
                })
                .collect()
        });
        Ok(Batch {
            scenario: self.scenario.name.clone(),
            controller: self.controller.kind(),
            seed: self.seed,
            variations: self.variations.iter().map(|v| v.spec.clone()).collect(),
            drawn_names: self.drawn_names(),
            rows,
        })
    }
}

/// One run of a batch.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The run's index, 0-based.
    pub run: usize,
    /// The drawn values, in the order of [`Batch::drawn_names`].
    pub drawn: Vec<f64>,
    /// Status and metrics.
    pub summary: Summary,
}

/// A flown batch.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    /// The scenario's name.
    pub scenario: String,
    /// Who flew.
    pub controller: ControllerKind,
    /// The batch seed.
    pub seed: u64,
    /// The variations as written.
    pub variations: Vec<String>,
    /// The names of the drawn values.
    pub drawn_names: Vec<&'static str>,
    /// One row per run, in run order.
    pub rows: Vec<Row>,
}

/// One column of a batch's table.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Run indices.
    Index(Vec<u64>),
    /// Numbers; NaN where a run has no value (an empty CSV field).
    Number(Vec<f64>),
    /// Words (`status`, `divergence_reason`; empty when there is none).
    Text(Vec<&'static str>),
}

impl Column {
    /// Row `i` as a CSV field.
    fn cell(&self, i: usize) -> String {
        match self {
            Column::Index(v) => v.get(i).map(u64::to_string).unwrap_or_default(),
            Column::Number(v) => match v.get(i) {
                Some(x) if !x.is_nan() => x.to_string(),
                _ => String::new(),
            },
            Column::Text(v) => v.get(i).map(|s| s.to_string()).unwrap_or_default(),
        }
    }
}

impl Batch {
    /// The table of the batch, column by column: `run`, the drawn values,
    /// `status`, `divergence_reason`, `diverged_at_s`, then [`METRICS`].
    pub fn columns(&self) -> Vec<(String, Column)> {
        let rows = &self.rows;
        let numbers = |f: &dyn Fn(&Row) -> Option<f64>| {
            Column::Number(rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect())
        };
        let mut out = vec![(
            "run".to_string(),
            Column::Index(rows.iter().map(|r| r.run as u64).collect()),
        )];
        for (j, name) in self.drawn_names.iter().enumerate() {
            out.push((name.to_string(), numbers(&|r| r.drawn.get(j).copied())));
        }
        out.push((
            "status".to_string(),
            Column::Text(rows.iter().map(|r| r.summary.status).collect()),
        ));
        out.push((
            "divergence_reason".to_string(),
            Column::Text(
                rows.iter()
                    .map(|r| r.summary.divergence_reason.unwrap_or(""))
                    .collect(),
            ),
        ));
        out.push((
            "diverged_at_s".to_string(),
            numbers(&|r| r.summary.diverged_at_s),
        ));
        for (name, get) in METRICS {
            out.push((name.to_string(), numbers(&|r| get(&r.summary))));
        }
        out
    }

    /// Writes the table as CSV, a header line then one line per run.
    pub fn write_csv<W: std::io::Write>(&self, writer: W) -> Result<(), csv::Error> {
        let columns = self.columns();
        let mut w = csv::Writer::from_writer(writer);
        w.write_record(columns.iter().map(|(name, _)| name.as_str()))?;
        for i in 0..self.rows.len() {
            w.write_record(columns.iter().map(|(_, c)| c.cell(i)))?;
        }
        w.flush()?;
        Ok(())
    }

    /// The distribution of each metric over the completed runs.
    pub fn distribution(&self) -> Distribution {
        let completed: Vec<&Summary> = self
            .rows
            .iter()
            .map(|r| &r.summary)
            .filter(|s| !s.diverged)
            .collect();
        let metrics = METRICS
            .iter()
            .map(|(name, get)| {
                let values: Vec<f64> = completed
                    .iter()
                    .filter_map(|s| get(s))
                    .filter(|x| x.is_finite())
                    .collect();
                (*name, Spread::of(&values))
            })
            .collect();
        Distribution {
            scenario: self.scenario.clone(),
            controller: self.controller.name(),
            seed: self.seed,
            variations: self.variations.clone(),
            runs: self.rows.len(),
            completed: completed.len(),
            diverged: self.rows.len() - completed.len(),
            metrics,
        }
    }
}

/// The `q`-quantile (q in [0, 1]) of `values` with linear interpolation
/// between closest ranks: with the values sorted, x₍ₖ₎ + (h − k)·(x₍ₖ₊₁₎ − x₍ₖ₎)
/// where h = (n − 1)·q and k = ⌊h⌋ (numpy's default). `None` for no values.
pub fn percentile(values: &[f64], q: f64) -> Option<f64> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let last = sorted.len().checked_sub(1)?;
    let h = last as f64 * q.clamp(0.0, 1.0);
    let k = h.floor() as usize;
    let low = *sorted.get(k)?;
    let high = sorted.get(k + 1).copied().unwrap_or(low);
    Some(low + (h - k as f64) * (high - low))
}

/// Median and 5th and 95th percentiles of one metric (see [`percentile`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// The 50th percentile.
    pub median: Option<f64>,
    /// The 5th percentile.
    pub p5: Option<f64>,
    /// The 95th percentile.
    pub p95: Option<f64>,
    /// How many completed runs have a value (a run that never settles has
    /// no settling time).
    pub count: usize,
}

impl Spread {
    /// The spread of `values`.
    pub fn of(values: &[f64]) -> Self {
        Self {
            median: percentile(values, 0.5),
            p5: percentile(values, 0.05),
            p95: percentile(values, 0.95),
            count: values.len(),
        }
    }
}

/// What a batch measured, as printed by [`table`] and by
/// `quadsmc montecarlo --json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Distribution {
    /// The scenario's name.
    pub scenario: String,
    /// Who flew.
    pub controller: &'static str,
    /// The batch seed.
    pub seed: u64,
    /// The variations as written.
    pub variations: Vec<String>,
    /// Runs flown.
    pub runs: usize,
    /// Runs that flew the whole duration.
    pub completed: usize,
    /// Runs that diverged.
    pub diverged: usize,
    /// The spread of each of [`METRICS`] over the completed runs.
    pub metrics: BTreeMap<&'static str, Spread>,
}

/// A number for the table: 4 decimals, or 4 significant digits in
/// scientific notation when very large or very small.
fn cell(x: Option<f64>) -> String {
    match x {
        None => "-".to_string(),
        Some(v) if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) => format!("{v:.3e}"),
        Some(v) => format!("{v:.4}"),
    }
}

/// The distribution as a text table, metrics in [`METRICS`] order.
pub fn table(d: &Distribution) -> String {
    let mut s = String::new();
    let varied = if d.variations.is_empty() {
        "nothing".to_string()
    } else {
        d.variations.join(", ")
    };
    let _ = writeln!(
        s,
        "Monte Carlo, scenario `{}`, controller {}: {} runs, seed {}, varied: {varied}",
        d.scenario, d.controller, d.runs, d.seed
    );
    let _ = writeln!(s, "completed {}, diverged {}", d.completed, d.diverged);
    let _ = writeln!(
        s,
        "{:<30}{:>12}{:>12}{:>12}{:>7}",
        "metric (completed runs)", "median", "5 %", "95 %", "n"
    );
    for (name, _) in METRICS {
        if let Some(m) = d.metrics.get(name) {
            let _ = writeln!(
                s,
                "{name:<30}{:>12}{:>12}{:>12}{:>7}",
                cell(m.median),
                cell(m.p5),
                cell(m.p95),
                m.count
            );
        }
    }
    s
}
