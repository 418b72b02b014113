//! A batch's distribution: median and percentiles of each metric over the
//! runs that flew the whole duration (completed or lost), from state
//! whose size is capped whatever the batch's.
//!
//! Up to [`EXACT_CAP`] values per metric the percentiles are exact (every
//! value is kept). Beyond it they are estimated from a uniform random
//! sample of [`EXACT_CAP`] of the values, kept by reservoir sampling
//! (Vitter's Algorithm R, seeded from the batch seed; the rows come in run
//! order, so the sample and the estimate are the same for any number of
//! threads). The distribution says which ([`Distribution::percentiles`]);
//! counts are always exact.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::rows::{Batch, Row};
use crate::controllers::ControllerKind;
use crate::status::Outcome;
use crate::summary::BATCH_METRICS;

/// The values kept per metric: exact percentiles up to this many, a
/// uniform sample of this many beyond (0.8 MB per metric).
pub const EXACT_CAP: usize = 100_000;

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
    /// How many runs flown whole have a value (a run that never settles
    /// has no settling time).
    pub count: usize,
}

impl Spread {
    /// The spread of `values`: all `count` values of the metric, or a
    /// uniform sample of them.
    fn of_sample(values: &[f64], count: usize) -> Self {
        Self {
            median: percentile(values, 0.5),
            p5: percentile(values, 0.05),
            p95: percentile(values, 0.95),
            count,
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
    /// Runs asked for.
    pub requested: usize,
    /// Runs flown (fewer than asked when interrupted).
    pub runs: usize,
    /// Whether the batch was stopped before its last run.
    pub interrupted: bool,
    /// `exact`, or how the percentiles were estimated.
    pub percentiles: String,
    /// Runs that flew the whole duration and kept the reference.
    pub completed: usize,
    /// Runs that flew the whole duration but lost the reference.
    pub lost: usize,
    /// Runs that diverged.
    pub diverged: usize,
    /// The spread of each of [`BATCH_METRICS`] over the runs flown whole
    /// (completed or lost).
    pub metrics: BTreeMap<&'static str, Spread>,
}

/// The values of one metric: all of them up to [`EXACT_CAP`], then a
/// uniform sample of that many.
#[derive(Clone, Debug)]
struct Reservoir {
    kept: Vec<f64>,
    seen: usize,
}

impl Reservoir {
    /// Takes `x`: kept while there is room, then in place of a kept value
    /// with probability EXACT_CAP / seen (Algorithm R).
    fn add(&mut self, x: f64, rng: &mut ChaCha8Rng) {
        self.seen += 1;
        if self.kept.len() < EXACT_CAP {
            self.kept.push(x);
        } else {
            let j = rng.random_range(0..self.seen);
            if let Some(slot) = self.kept.get_mut(j) {
                *slot = x;
            }
        }
    }
}

/// The distribution of a batch, fed one row at a time in run order.
#[derive(Clone, Debug)]
pub struct Statistics {
    scenario: String,
    controller: ControllerKind,
    seed: u64,
    variations: Vec<String>,
    requested: usize,
    runs: usize,
    completed: usize,
    lost: usize,
    values: Vec<Reservoir>,
    rng: ChaCha8Rng,
}

impl Statistics {
    /// No row yet, for a batch of `requested` runs of `scenario` flown by
    /// `controller` with `variations` drawn from `seed`.
    pub fn new(
        scenario: &str,
        controller: ControllerKind,
        seed: u64,
        variations: Vec<String>,
        requested: usize,
    ) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // Not a run's stream: runs draw from streams 0..runs.
        rng.set_stream(u64::MAX);
        Self {
            scenario: scenario.to_string(),
            controller,
            seed,
            variations,
            requested,
            runs: 0,
            completed: 0,
            lost: 0,
            values: BATCH_METRICS
                .iter()
                .map(|_| Reservoir {
                    kept: Vec::new(),
                    seen: 0,
                })
                .collect(),
            rng,
        }
    }

    /// Takes the next row.
    pub fn add(&mut self, row: &Row) {
        let s = &row.summary;
        self.add_values(s.outcome(), BATCH_METRICS.map(|m| (m.value)(s)));
    }

    /// Takes the next run by its values alone: how it ended and each of
    /// [`BATCH_METRICS`] (`None` or NaN where it has none), as a campaign
    /// gathered from its table's columns has them (Dask's). A lost run's
    /// metrics count: it flew the whole duration.
    pub fn add_values(&mut self, outcome: Outcome, values: [Option<f64>; BATCH_METRICS.len()]) {
        self.runs += 1;
        match outcome {
            Outcome::Diverged => return,
            Outcome::Lost => self.lost += 1,
            Outcome::Completed => self.completed += 1,
        }
        for (reservoir, value) in self.values.iter_mut().zip(values) {
            if let Some(x) = value.filter(|x| x.is_finite()) {
                reservoir.add(x, &mut self.rng);
            }
        }
    }

    /// The distribution of the rows taken.
    pub fn distribution(&self) -> Distribution {
        let sampled = self.values.iter().any(|r| r.seen > r.kept.len());
        Distribution {
            scenario: self.scenario.clone(),
            controller: self.controller.name(),
            seed: self.seed,
            variations: self.variations.clone(),
            requested: self.requested,
            runs: self.runs,
            interrupted: self.runs < self.requested,
            percentiles: if sampled {
                format!("estimated from a uniform sample of {EXACT_CAP} values per metric")
            } else {
                "exact".to_string()
            },
            completed: self.completed,
            lost: self.lost,
            diverged: self.runs - self.completed - self.lost,
            metrics: BATCH_METRICS
                .iter()
                .zip(&self.values)
                .map(|(m, r)| (m.key, Spread::of_sample(&r.kept, r.seen)))
                .collect(),
        }
    }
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

/// The distribution as a text table, metrics in [`BATCH_METRICS`] order.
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
    if d.interrupted {
        let _ = writeln!(s, "interrupted: {} of {} runs flown", d.runs, d.requested);
    }
    let _ = writeln!(
        s,
        "completed {}, lost {}, diverged {}",
        d.completed, d.lost, d.diverged
    );
    if d.percentiles != "exact" {
        let _ = writeln!(s, "percentiles {}", d.percentiles);
    }
    let _ = writeln!(
        s,
        "{:<30}{:>12}{:>12}{:>12}{:>7}",
        "metric (runs flown whole)", "median", "5 %", "95 %", "n"
    );
    for name in BATCH_METRICS.map(|m| m.key) {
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

impl Batch {
    /// The distribution of the batch's metrics (see [`Statistics`]).
    pub fn distribution(&self) -> Distribution {
        let mut statistics = Statistics::new(
            &self.scenario,
            self.controller,
            self.seed,
            self.variations.clone(),
            self.rows.len(),
        );
        for row in &self.rows {
            statistics.add(row);
        }
        statistics.distribution()
    }
}
