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
//! | a vehicle parameter (`mass`, `ix`, `k_x`, …, any field of [`Params`](quadsmc_core::Params)) | `±P%` or `A..B` | `±P%`: nominal·(1 + P/100·v) with v uniform in [−1, 1); `A..B`: uniform in [A, B) |
//! | `disturbance_scale` | `A..B` | a factor k uniform in [A, B) that multiplies every disturbance term |
//! | `initial_position` | `±D` | an offset uniform in [−D, D) m added to each axis of the initial position |
//!
//! `+-` may be written for `±`. A drawn vehicle must stay valid
//! ([`Params::validate`](quadsmc_core::Params::validate)) at both ends of every range, which is checked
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
//!
//! # Memory
//!
//! [`MonteCarlo::stream`] hands the rows over in run order as the runs
//! finish, holding at most [`WINDOW`] finished rows per thread while an
//! earlier run is still flying; the distribution comes from
//! [`Statistics`], whose memory is capped ([`stats::EXACT_CAP`]). A batch
//! of any size runs in bounded memory; only [`MonteCarlo::run`], which
//! returns every row (for Python), is held to [`MAX_ROWS_IN_MEMORY`].

mod rows;
mod stats;
mod variation;

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Condvar, Mutex};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::controllers::{AnyController, ControllerKind};
use crate::runner::fly_any;
use crate::scenario::Scenario;
use crate::sink::{Discard, Sink, Until};

pub use rows::{Batch, Cell, Column, CsvRows, Row};
pub use stats::{percentile, table, Distribution, Spread, Statistics, EXACT_CAP};
use variation::{check_domain, param_slot, parameter_names, scale_disturbance};
pub use variation::{parse_list, Range, Target, Variation};

/// The most runs of one batch. Rows are streamed, so this bounds time, not
/// memory: 10⁹ runs of even a 0.01 s flight take days.
pub const MAX_RUNS: usize = 1_000_000_000;

/// The most rows [`MonteCarlo::run`] returns in memory (a few hundred
/// bytes each, and Python's arrays of them): 10⁶. Larger batches stream
/// ([`MonteCarlo::stream`], `quadsmc montecarlo --out`).
pub const MAX_ROWS_IN_MEMORY: usize = 1_000_000;

/// How long [`MonteCarlo::stream`] waits for a row before it polls anyway.
pub const POLL: std::time::Duration = std::time::Duration::from_millis(50);

/// Finished rows each thread may hold while an earlier run still flies:
/// beyond it the thread waits, so a slow run never lets the others fill
/// memory.
pub const WINDOW: usize = 1024;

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
    #[error("runs = {0}: must be in 1..={MAX_RUNS}")]
    Runs(usize),
    /// A chunk of runs that ends past [`MAX_RUNS`].
    #[error("first = {first}: runs {first}..{} go past the {MAX_RUNS} runs a batch may have", first.saturating_add(*runs))]
    First {
        /// The chunk's first run index.
        first: usize,
        /// Its number of runs.
        runs: usize,
    },
    /// More rows than [`MAX_ROWS_IN_MEMORY`] asked for in memory.
    #[error(
        "runs = {0}: more than the {MAX_ROWS_IN_MEMORY} rows a batch may return in memory; \
         stream larger batches to a file (`quadsmc montecarlo --out DIR`)"
    )]
    TooManyInMemory(usize),
    /// A pool of no threads, or of more than the machine runs at once.
    #[error("threads = {0}: must be in 1..={1}, the threads this machine runs at once")]
    Threads(usize, usize),
    /// A row could not be taken (writing the CSV failed).
    #[error("run {run}: {message}")]
    Row {
        /// The run whose row it was.
        run: usize,
        /// What went wrong.
        message: String,
    },
}

/// A batch, set up and checked, ready to fly.
#[derive(Clone, Debug)]
pub struct MonteCarlo {
    scenario: Scenario,
    controller: AnyController,
    variations: Vec<Variation>,
    /// The first run's index: the batch flies runs `first..first + runs`.
    first: usize,
    runs: usize,
    seed: u64,
}

/// Ends a batch when the thread holding it unwinds (a run or the taker
/// panicked), so that no thread waits forever for a row that will not come.
struct HaltOnUnwind<'a> {
    halt: &'a AtomicBool,
    taken: &'a (Mutex<usize>, Condvar),
}

impl Drop for HaltOnUnwind<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.halt.store(true, Ordering::Relaxed);
            // Under the lock, so a thread about to wait sees the flag or
            // is woken.
            let (count, moved) = self.taken;
            let _count = count.lock().unwrap_or_else(|e| e.into_inner());
            moved.notify_all();
        }
    }
}

/// How a streamed batch ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Streamed {
    /// Runs flown and handed over: the first `flown` runs of the batch, all of them.
    pub flown: usize,
    /// Whether the stop flag ended the batch before its last run.
    pub interrupted: bool,
}

impl MonteCarlo {
    /// `runs` copies of `scenario` flown by `controller`, drawn with
    /// `variations` from `seed`. Fails when `runs` is 0 or above
    /// [`MAX_RUNS`], or when a range can draw an invalid vehicle.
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
        check_domain(&scenario.vehicle.params, &variations)?;
        let controller = scenario
            .controller_for(controller)
            .map_err(MonteCarloError::Controller)?;
        Ok(Self {
            scenario: scenario.clone(),
            controller,
            variations,
            first: 0,
            runs,
            seed,
        })
    }

    /// The same batch's runs `first..first + runs` instead of `0..runs`:
    /// a chunk of a larger campaign (Dask's tasks fly one each). Run `i`
    /// draws the same values whatever chunk flies it, so chunks gathered
    /// in order give the rows of the whole batch, bit for bit.
    pub fn starting_at(mut self, first: usize) -> Result<Self, MonteCarloError> {
        if first
            .checked_add(self.runs)
            .is_none_or(|end| end > MAX_RUNS)
        {
            return Err(MonteCarloError::First {
                first,
                runs: self.runs,
            });
        }
        self.first = first;
        Ok(self)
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
    /// disturbance scaled, the initial position offset. A parameter is
    /// drawn about the scenario's plant, its `[model_mismatch]` included.
    pub fn draw(&self, index: usize) -> (Vec<f64>, Scenario) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index as u64);
        let mut scenario = self.scenario.clone();
        let mut plant = *scenario.plant();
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
        let Ok(row) = self.fly_into(index, &mut Discard);
        row
    }

    /// Flies run `index` unless `stop` is set before it ends (checked every
    /// [`crate::sink::PROCEED_EVERY`] steps): `None` then.
    fn fly_until(&self, index: usize, stop: &AtomicBool) -> Option<Row> {
        self.fly_into(index, &mut Until { stop }).ok()
    }

    /// Run `index`'s row, flown with `sink` (which may stop it).
    fn fly_into<S: Sink>(&self, index: usize, sink: &mut S) -> Result<Row, S::Error> {
        let (drawn, scenario) = self.draw(index);
        let run = fly_any(&scenario, self.controller, sink)?;
        Ok(Row {
            run: index,
            drawn,
            summary: run.summary,
        })
    }

    /// The threads to fly on: `threads`, or one per core; more than the
    /// machine runs at once is refused (check it before anything runs).
    pub fn threads(threads: Option<usize>) -> Result<usize, MonteCarloError> {
        let most = std::thread::available_parallelism().map_or(1, usize::from);
        match threads {
            None => Ok(most),
            Some(t) if t == 0 || t > most => Err(MonteCarloError::Threads(t, most)),
            Some(t) => Ok(t),
        }
    }

    /// Flies the runs on `threads` threads (`None`: one per core) and hands
    /// each row to `take`, on the calling thread, in run order, as soon as
    /// it and every run before it have finished; `poll` is called on the
    /// calling thread after each row and at least every [`POLL`] (Python
    /// checks its signals there). Once `stop` is set no new run starts and
    /// the runs in flight stop within [`crate::sink::PROCEED_EVERY`] steps
    /// and are dropped: the rows taken are always the batch's first `flown` runs, the runs
    /// before the first one dropped. An error from `take` stops the batch
    /// and is returned; a panic in a run or in `take` ends every thread and
    /// is passed on.
    pub fn stream(
        &self,
        threads: Option<usize>,
        stop: &AtomicBool,
        take: &mut dyn FnMut(&Row) -> Result<(), String>,
        poll: &mut dyn FnMut(),
    ) -> Result<Streamed, MonteCarloError> {
        let threads = Self::threads(threads)?;
        let next = AtomicUsize::new(0);
        // How many rows were taken, for the workers' window.
        let taken = (Mutex::new(0_usize), Condvar::new());
        let halt = AtomicBool::new(false);
        let (send, receive) = mpsc::channel::<Row>();
        let mut failure = None;
        let mut flown = 0;
        std::thread::scope(|scope| {
            for _ in 0..threads {
                let send = send.clone();
                let (next, taken, halt) = (&next, &taken, &halt);
                scope.spawn(move || {
                    let _guard = HaltOnUnwind { halt, taken };
                    let ended = || stop.load(Ordering::Relaxed) || halt.load(Ordering::Relaxed);
                    loop {
                        if ended() {
                            return;
                        }
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= self.runs {
                            return;
                        }
                        {
                            let (count, moved) = taken;
                            let mut count = count.lock().unwrap_or_else(|e| e.into_inner());
                            while i >= *count + WINDOW * threads && !ended() {
                                count = moved.wait(count).unwrap_or_else(|e| e.into_inner());
                            }
                        }
                        if ended() {
                            return;
                        }
                        let Some(row) = self.fly_until(self.first + i, stop) else {
                            return;
                        };
                        if send.send(row).is_err() {
                            return;
                        }
                    }
                });
            }
            drop(send);
            let _guard = HaltOnUnwind {
                halt: &halt,
                taken: &taken,
            };
            let mut pending = BTreeMap::new();
            loop {
                match receive.recv_timeout(POLL) {
                    Ok(row) => {
                        pending.insert(row.run, row);
                    }
                    Err(mpsc::RecvTimeoutError::Timeout) => {}
                    Err(mpsc::RecvTimeoutError::Disconnected) => break,
                }
                while let Some(row) = pending.remove(&(self.first + flown)) {
                    if failure.is_none() {
                        if let Err(message) = take(&row) {
                            failure = Some(MonteCarloError::Row {
                                run: row.run,
                                message,
                            });
                            halt.store(true, Ordering::Relaxed);
                        }
                    }
                    flown += 1;
                    let (count, moved) = &taken;
                    *count.lock().unwrap_or_else(|e| e.into_inner()) = flown;
                    moved.notify_all();
                }
                poll();
            }
        });
        match failure {
            Some(e) => Err(e),
            None => Ok(Streamed {
                flown,
                interrupted: flown < self.runs,
            }),
        }
    }

    /// Flies every run (see [`MonteCarlo::stream`]) and returns all the
    /// rows in run order, for callers that want them in memory; refused
    /// above [`MAX_ROWS_IN_MEMORY`]. `on_done` is called after each row.
    pub fn run(
        &self,
        threads: Option<usize>,
        on_done: &(dyn Fn() + Sync),
    ) -> Result<Batch, MonteCarloError> {
        let rows = self.rows_in_memory()?;
        let never = AtomicBool::new(false);
        let mut rows = Vec::with_capacity(rows);
        let mut take = |row: &Row| {
            rows.push(row.clone());
            on_done();
            Ok(())
        };
        self.stream(threads, &never, &mut take, &mut || ())?;
        Ok(self.batch(rows))
    }

    /// [`MonteCarlo::run`] that `stop` can end (`poll` may set it, see
    /// [`MonteCarlo::stream`]): the rows of the first `flown` runs, and how the
    /// batch ended.
    pub fn run_until(
        &self,
        threads: Option<usize>,
        stop: &AtomicBool,
        poll: &mut dyn FnMut(),
    ) -> Result<(Batch, Streamed), MonteCarloError> {
        let rows = self.rows_in_memory()?;
        let mut rows = Vec::with_capacity(rows);
        let mut take = |row: &Row| {
            rows.push(row.clone());
            Ok(())
        };
        let streamed = self.stream(threads, stop, &mut take, poll)?;
        Ok((self.batch(rows), streamed))
    }

    /// The runs, when a batch of them may be held in memory.
    fn rows_in_memory(&self) -> Result<usize, MonteCarloError> {
        if self.runs > MAX_ROWS_IN_MEMORY {
            return Err(MonteCarloError::TooManyInMemory(self.runs));
        }
        Ok(self.runs)
    }

    /// The batch of `rows` (the batch's first `rows.len()` runs).
    fn batch(&self, rows: Vec<Row>) -> Batch {
        Batch {
            scenario: self.scenario.name.clone(),
            controller: self.controller.kind(),
            seed: self.seed,
            variations: self.variations.iter().map(|v| v.spec.clone()).collect(),
            drawn_names: self.drawn_names(),
            rows,
        }
    }

    /// Statistics for this batch's rows, to be fed as they come.
    pub fn statistics(&self) -> Statistics {
        Statistics::new(
            &self.scenario.name,
            self.controller.kind(),
            self.seed,
            self.variations.iter().map(|v| v.spec.clone()).collect(),
            self.runs,
        )
    }
}
