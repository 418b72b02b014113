//! The batch entry points: a run (`_simulate`), the four-controller
//! comparison (`_compare`), Monte Carlo batches and the chunks of a Dask
//! campaign (`_montecarlo`, [`BatchStatistics`], the CSV rows and the
//! summary table of `quadsmc montecarlo`), and what they fly (the
//! built-in scenarios, the metrics, the threads).

use std::sync::atomic::{AtomicBool, Ordering};

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadsmc_core::{Fields, Trajectory};
use quadsmc_sim::compare::{comparison, run_all};
use quadsmc_sim::controllers::ControllerKind;
use quadsmc_sim::montecarlo::{parse_list, table, Cell, MonteCarlo, MonteCarloError, Statistics};
use quadsmc_sim::runner::fly_any;
use quadsmc_sim::scenario::{BUILT_IN, MAX_TRACE_ROWS};
use quadsmc_sim::simulate_traced;
use quadsmc_sim::sink::Stopped;
use quadsmc_sim::status::Outcome;
use quadsmc_sim::summary::{BATCH_METRICS, METRICS};
use quadsmc_sim::trace::Trace;

use crate::convert::{
    columns_to_dict, distribution_from_dict, distribution_to_py, entries, input_error, kind, load,
    run_to_dict, scenario_error, type_error,
};
use crate::signals::{watching_signals, Interruptible, Signals};
// Named by the docstrings below (rustdoc's links).
#[cfg(doc)]
use crate::signals::SIGNAL_CHECK;

/// Flies a scenario; returns a dict of arrays (wrapped by `quadsmc.Result`).
/// Ctrl-C stops the run within [`SIGNAL_CHECK`] and raises
/// `KeyboardInterrupt`; what was flown is dropped.
#[pyfunction]
#[pyo3(signature = (source, is_json, controller=None, duration=None))]
pub(crate) fn _simulate<'py>(
    py: Python<'py>,
    source: &str,
    is_json: bool,
    controller: Option<&str>,
    duration: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = load(py, source, is_json, duration)?;
    let kind = kind(py, controller, scenario.controller)?;
    let rows = scenario
        .check_trace_in_memory()
        .map_err(|e| scenario_error(py, e))?;
    let controller = scenario
        .controller_for(kind)
        .map_err(|e| scenario_error(py, e))?;
    let mut sink = Interruptible {
        trace: Trace::with_capacity(rows),
        signals: Signals::new(),
    };
    let flown = py.detach(|| fly_any(&scenario, controller, &mut sink));
    match (flown, sink.signals.raised) {
        (Ok(run), _) => run_to_dict(py, run, sink.trace),
        (Err(Stopped), Some(raised)) => Err(raised),
        (Err(Stopped), None) => Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "the run was stopped",
        )),
    }
}

/// The gains the scenario builds `controller` from (its gain file's when it
/// has one, else the rule's with the scenario's tables), by the scenario's
/// table names: `{"pc": {...}, "bounds": {...}, "bsmc": {...}, "se3":
/// {...}, "px4": {...}, "filter_omega": ω}`, each field a list (a vector)
/// or a float (a scalar), the keys the controllers' `gains=` takes.
#[pyfunction]
#[pyo3(signature = (source, is_json, controller=None))]
pub(crate) fn _scenario_gains<'py>(
    py: Python<'py>,
    source: &str,
    is_json: bool,
    controller: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = load(py, source, is_json, None)?;
    let kind = kind(py, controller, scenario.controller)?;
    let (mut t, options) = scenario.gains_for(kind);
    let d = PyDict::new(py);
    d.set_item("pc", gains_table(py, &mut t.pc)?)?;
    d.set_item("bounds", gains_table(py, &mut t.bounds)?)?;
    d.set_item("bsmc", gains_table(py, &mut t.switching)?)?;
    d.set_item("se3", gains_table(py, &mut t.se3)?)?;
    d.set_item("px4", gains_table(py, &mut t.px4)?)?;
    d.set_item("filter_omega", options.filter_omega)?;
    Ok(d)
}

/// One gains struct as a dict: a list per vector field, a float per scalar.
fn gains_table<'py, G: Fields<f64>>(py: Python<'py>, g: &mut G) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut given = Vec::new();
    g.visit(&mut |f| given.push((f.name, f.numbers.to_vec(), f.vector)));
    for (name, numbers, vector) in given {
        match (vector, numbers.first()) {
            (true, _) => d.set_item(name, numbers)?,
            (false, Some(x)) => d.set_item(name, *x)?,
            (false, None) => {}
        }
    }
    Ok(d)
}

/// For `benches/scripts/python_overhead.py`: the seconds the same work as
/// `_simulate` takes in Rust alone (load, fly with the trace in memory), so the overhead
/// of the bindings can be measured in the same process, call for call.
#[pyfunction]
#[pyo3(signature = (source, is_json, controller=None))]
pub(crate) fn _rust_run_seconds(
    py: Python<'_>,
    source: &str,
    is_json: bool,
    controller: Option<&str>,
) -> PyResult<f64> {
    let start = std::time::Instant::now();
    let scenario = load(py, source, is_json, None)?;
    let kind = kind(py, controller, scenario.controller)?;
    let run = simulate_traced(&scenario, kind).map_err(|e| scenario_error(py, e))?;
    drop(std::hint::black_box(run));
    Ok(start.elapsed().as_secs_f64())
}

/// The four-controller comparison as the JSON text of `quadsmc compare
/// --json`. Ctrl-C stops the runs within [`SIGNAL_CHECK`] and raises
/// `KeyboardInterrupt`.
#[pyfunction]
pub(crate) fn _compare(py: Python<'_>, source: &str, is_json: bool) -> PyResult<String> {
    let scenario = load(py, source, is_json, None)?;
    let stop = AtomicBool::new(false);
    let (flown, raised) = watching_signals(py, &stop, || {
        run_all(&scenario, None, &stop).map(|(runs, _)| runs)
    });
    if let Some(raised) = raised {
        return Err(raised);
    }
    let c = comparison(&scenario, &flown.map_err(|e| scenario_error(py, e))?);
    serde_json::to_string(&c).map_err(|e| input_error(py, e))
}

/// A Monte Carlo batch (see `quadsmc_sim::montecarlo`): a dict with one
/// entry per CSV column (numpy arrays; `status` and `divergence_reason` as
/// lists of str) and `summary`, the distribution as a dict. The runs fly
/// without the GIL. Ctrl-C stops the batch within [`SIGNAL_CHECK`]: the
/// dict then holds the runs that finished before the first one dropped and
/// `summary["interrupted"]` is true (`quadsmc.montecarlo` raises
/// `quadsmc.Interrupted` with it). `first` makes it the runs
/// `first..first + runs` of the batch (a chunk of a Dask campaign), the
/// summary then that of the chunk.
#[pyfunction]
#[pyo3(signature = (source, is_json, runs, controller=None, vary="", seed=None, threads=None, duration=None, first=0))]
#[allow(clippy::too_many_arguments)] // one per keyword of quadsmc.montecarlo
pub(crate) fn _montecarlo<'py>(
    py: Python<'py>,
    source: &str,
    is_json: bool,
    runs: i64,
    controller: Option<&str>,
    vary: &str,
    seed: Option<u64>,
    threads: Option<i64>,
    duration: Option<f64>,
    first: i64,
) -> PyResult<Bound<'py, PyDict>> {
    let batch = batch(py, source, is_json, runs, controller, vary, seed, duration)?;
    let first = usize::try_from(first)
        .map_err(|_| input_error(py, format!("first = {first}: must be at least 0")))?;
    let batch = batch.starting_at(first).map_err(|e| input_error(py, e))?;
    let threads = threads
        .map(|t| {
            usize::try_from(t)
                .map_err(|_| input_error(py, format!("threads = {t}: must be at least 1")))
        })
        .transpose()?;
    let stop = AtomicBool::new(false);
    let mut signals = Signals::new();
    let mut poll = || {
        if !signals.go_on() {
            stop.store(true, Ordering::Relaxed);
        }
    };
    // The rows, their columns and their statistics, all without the GIL.
    let (columns, distribution) = py
        .detach(|| {
            let (result, _) = batch.run_until(threads, &stop, &mut poll)?;
            let mut statistics = batch.statistics();
            for row in &result.rows {
                statistics.add(row);
            }
            Ok::<_, MonteCarloError>((result.columns(), statistics.distribution()))
        })
        .map_err(|e| input_error(py, e))?;
    let d = columns_to_dict(py, columns)?;
    d.set_item("summary", distribution_to_py(py, &distribution)?)?;
    Ok(d)
}

/// A batch set up from `quadsmc.montecarlo`'s arguments.
#[allow(clippy::too_many_arguments)] // one per keyword of quadsmc.montecarlo
fn batch(
    py: Python<'_>,
    source: &str,
    is_json: bool,
    runs: i64,
    controller: Option<&str>,
    vary: &str,
    seed: Option<u64>,
    duration: Option<f64>,
) -> PyResult<MonteCarlo> {
    let runs = usize::try_from(runs)
        .map_err(|_| input_error(py, format!("runs = {runs}: must be at least 1")))?;
    let scenario = load(py, source, is_json, duration)?;
    let kind = kind(py, controller, scenario.controller)?;
    let variations = parse_list(vary).map_err(|e| scenario_error(py, e))?;
    let seed = seed.unwrap_or(scenario.seed);
    MonteCarlo::new(&scenario, kind, variations, runs, seed).map_err(|e| match e {
        MonteCarloError::Runs(_) => input_error(py, e),
        other => scenario_error(py, other),
    })
}

/// The distribution of a campaign gathered chunk by chunk (Dask's), the
/// same as a local batch's for the same rows: `add` takes a chunk's
/// columns (those `_montecarlo` returns), in run order.
#[pyclass(module = "quadsmc._quadsmc")]
pub(crate) struct BatchStatistics(Statistics);

#[pymethods]
impl BatchStatistics {
    /// For the batch `_montecarlo` would fly with these arguments.
    #[new]
    #[pyo3(signature = (source, is_json, runs, controller=None, vary="", seed=None, duration=None))]
    #[allow(clippy::too_many_arguments)] // one per keyword of quadsmc.montecarlo
    fn new(
        py: Python<'_>,
        source: &str,
        is_json: bool,
        runs: i64,
        controller: Option<&str>,
        vary: &str,
        seed: Option<u64>,
        duration: Option<f64>,
    ) -> PyResult<Self> {
        let batch = batch(py, source, is_json, runs, controller, vary, seed, duration)?;
        Ok(Self(batch.statistics()))
    }

    /// Takes a chunk's rows: its `status` (list of str) and metric
    /// columns (NaN where a run has no value).
    fn add(&mut self, py: Python<'_>, columns: &Bound<'_, PyDict>) -> PyResult<()> {
        let column = |name: &str| -> PyResult<Vec<f64>> {
            let v = columns
                .get_item(name)?
                .ok_or_else(|| input_error(py, format!("rows: no column {name:?}")))?;
            v.extract()
                .map_err(|_| input_error(py, format!("rows[{name:?}]: must be numbers")))
        };
        let status: Vec<String> = columns
            .get_item("status")?
            .ok_or_else(|| input_error(py, "rows: no column \"status\""))?
            .extract()?;
        let metrics = BATCH_METRICS
            .iter()
            .map(|m| column(m.key))
            .collect::<PyResult<Vec<_>>>()?;
        if let Some((m, c)) = BATCH_METRICS
            .iter()
            .zip(&metrics)
            .find(|(_, c)| c.len() != status.len())
        {
            return Err(input_error(
                py,
                format!(
                    "rows[{:?}]: {} values for {} runs",
                    m.key,
                    c.len(),
                    status.len()
                ),
            ));
        }
        let outcomes = status
            .iter()
            .map(|s| {
                Outcome::from_name(s).ok_or_else(|| {
                    input_error(
                        py,
                        format!("rows[\"status\"]: {s:?} is not completed, lost or diverged"),
                    )
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        for (i, outcome) in outcomes.into_iter().enumerate() {
            let values = std::array::from_fn(|j| metrics.get(j).and_then(|c| c.get(i)).copied());
            self.0.add_values(outcome, values);
        }
        Ok(())
    }

    /// The distribution of the rows taken, as `_montecarlo`'s `summary`.
    fn distribution<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        distribution_to_py(py, &self.0.distribution())
    }
}

/// A chunk's rows (`columns` as `_montecarlo` returns them, without
/// `summary`) as CSV text, as `quadsmc montecarlo` writes its
/// montecarlo.csv (`quadsmc_sim::montecarlo::CsvRows`): the header line
/// first when `header`, then one line per run, each field the sim's
/// `Cell::text` (numbers in the shortest form that reads back to the same
/// float, without an exponent; an empty field for NaN).
#[pyfunction]
pub(crate) fn _csv_rows(
    py: Python<'_>,
    columns: &Bound<'_, PyDict>,
    header: bool,
) -> PyResult<String> {
    let mut names = Vec::new();
    let mut fields = Vec::new();
    for (name, column) in entries(py, "rows", columns)? {
        let column = csv_fields(py, &name, &column)?;
        if let Some(runs) = fields.first().map(Vec::len) {
            if column.len() != runs {
                return Err(input_error(
                    py,
                    format!("rows[{name:?}]: {} values for {runs} runs", column.len()),
                ));
            }
        }
        names.push(name);
        fields.push(column);
    }
    let runs = fields.first().map_or(0, Vec::len);
    let mut fields: Vec<_> = fields.into_iter().map(Vec::into_iter).collect();
    let mut text = String::new();
    let mut line = |cells: Vec<String>| {
        let cells: Vec<String> = cells.into_iter().map(quoted).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    };
    if header {
        line(names);
    }
    for _ in 0..runs {
        line(fields.iter_mut().filter_map(Iterator::next).collect());
    }
    Ok(text)
}

/// A chunk's column as the sim's [`Cell::text`] writes its fields: run
/// indices (an int64 array), numbers (a float64 array, NaN where a run
/// has none) or words (a list of str).
fn csv_fields(py: Python<'_>, name: &str, column: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    if let Ok(a) = column.cast::<PyArray1<i64>>() {
        a.readonly()
            .as_array()
            .iter()
            .map(|&i| {
                u64::try_from(i)
                    .map(|i| Cell::Index(i).text())
                    .map_err(|_| {
                        input_error(py, format!("rows[{name:?}]: run {i}, must be at least 0"))
                    })
            })
            .collect()
    } else if let Ok(a) = column.cast::<PyArray1<f64>>() {
        Ok(a.readonly()
            .as_array()
            .iter()
            .map(|&x| Cell::Number(Some(x)).text())
            .collect())
    } else {
        column.extract().map_err(|_| {
            type_error(
                py,
                format!("rows[{name:?}]: must be an int64 or float64 array or a list of str"),
            )
        })
    }
}

/// A CSV field as the sim's writer (the csv crate's, quoting only where
/// needed) writes it: in double quotes, its own doubled, when it holds a
/// comma, a double quote or a line break.
fn quoted(field: String) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field
    }
}

/// A batch's `summary` (`_montecarlo`'s, `BatchStatistics.distribution()`)
/// as the table `quadsmc montecarlo` prints
/// (`quadsmc_sim::montecarlo::table`), each line ending in a newline.
#[pyfunction]
pub(crate) fn _summary_table(py: Python<'_>, summary: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(table(&distribution_from_dict(py, summary)?))
}

/// The most threads a batch flies on here, the bound of `threads` (the
/// same as `quadsmc montecarlo --threads`'s: the threads this machine
/// runs at once).
#[pyfunction]
pub(crate) fn _max_threads() -> usize {
    MonteCarlo::threads(None).unwrap_or(1)
}

/// The metrics of a run, in the comparison's order: each a dict of `key`
/// (the name in `Result.metrics`, JSON and Monte Carlo columns), `label`,
/// `unit`, `definition`, `window` (`run`, `transient`, `steady-state`: a
/// windowed metric is NaN when the run ends before its window) and
/// `batch` (a column of Monte Carlo batches).
#[pyfunction]
pub(crate) fn metrics(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    METRICS
        .iter()
        .map(|m| {
            let d = PyDict::new(py);
            d.set_item("key", m.key)?;
            d.set_item("label", m.label)?;
            d.set_item("unit", m.unit)?;
            d.set_item("definition", m.definition)?;
            d.set_item("window", m.window.name())?;
            d.set_item("batch", BATCH_METRICS.iter().any(|b| b.key == m.key))?;
            Ok(d)
        })
        .collect()
}

/// The controllers of the registry, in the order a user reads them (PC,
/// then the paper's baselines): each a dict of `name` (what `controller=`
/// takes) and `description`.
#[pyfunction]
pub(crate) fn controllers(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    let mut kinds = ControllerKind::ALL;
    kinds.sort_unstable();
    kinds
        .iter()
        .map(|k| {
            let d = PyDict::new(py);
            d.set_item("name", k.name())?;
            d.set_item("description", k.description())?;
            Ok(d)
        })
        .collect()
}

/// The reference of a scenario's trajectory at each of `times` (s), as a
/// dict of arrays: `pos`, `vel`, `acc`, `jerk`, `snap` of shape (n, 3),
/// `yaw`, `yaw_rate`, `yaw_acc` of shape (n,). At most
/// [`MAX_TRACE_ROWS`] times, each finite.
#[pyfunction]
pub(crate) fn _trajectory_samples<'py>(
    py: Python<'py>,
    source: &str,
    is_json: bool,
    times: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if times.len() as f64 > MAX_TRACE_ROWS {
        return Err(input_error(
            py,
            format!("times: {} of them, at most {MAX_TRACE_ROWS:e}", times.len()),
        ));
    }
    if let Some((i, t)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
        return Err(input_error(py, format!("times[{i}] = {t}: must be finite")));
    }
    let scenario = load(py, source, is_json, None)?;
    let n = times.len();
    let (mut vectors, mut scalars) = (
        [(); 5].map(|_| Vec::with_capacity(3 * n)),
        [(); 3].map(|_| Vec::with_capacity(n)),
    );
    for &t in &times {
        let r = scenario.trajectory.reference(t);
        for (out, v) in vectors
            .iter_mut()
            .zip([r.pos, r.vel, r.acc, r.jerk, r.snap])
        {
            out.extend_from_slice(v.as_slice());
        }
        for (out, x) in scalars.iter_mut().zip([r.yaw, r.yaw_rate, r.yaw_acc]) {
            out.push(x);
        }
    }
    let d = PyDict::new(py);
    for (name, values) in ["pos", "vel", "acc", "jerk", "snap"]
        .into_iter()
        .zip(vectors)
    {
        d.set_item(name, PyArray1::from_vec(py, values).reshape([n, 3])?)?;
    }
    for (name, values) in ["yaw", "yaw_rate", "yaw_acc"].into_iter().zip(scalars) {
        d.set_item(name, PyArray1::from_vec(py, values))?;
    }
    Ok(d)
}

/// The TOML text of a built-in scenario, or None.
#[pyfunction]
pub(crate) fn _builtin_scenario(name: &str) -> Option<&'static str> {
    BUILT_IN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The built-in scenario names.
#[pyfunction]
pub(crate) fn scenarios() -> Vec<&'static str> {
    BUILT_IN.iter().map(|(n, _)| *n).collect()
}
