//! Python bindings of quadsmc: thin wrappers over `quadsmc-core` and
//! `quadsmc-sim`, with no numerics of their own. The pure-Python side
//! (`python/quadsmc/`) builds the public API on these functions.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};
mod convert;

use convert::{
    dict, entries, finite_number, finite_vector, flag, input_error, number, numbers,
    scenario_error, text, type_error, vector, Field,
};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quadsmc_core::frame::Frame;
use quadsmc_core::model::rigid_body::{MotorLag, RigidBody, RigidBodyState};
use quadsmc_core::{
    ActuatorSaturation, AttitudeSetpoint, CascadeOptions, ControlOutput, Controller, Lumped,
    Measurement, Mode, Params, Plant, Reference, State, Trajectory,
};
use quadsmc_sim::compare::{comparison, run_all};
use quadsmc_sim::controllers::{AnyController, Tuning};
use quadsmc_sim::montecarlo::{
    parse_list, Column, Distribution, MonteCarlo, MonteCarloError, Statistics,
};
use quadsmc_sim::runner::fly_any;
use quadsmc_sim::scenario::BUILT_IN;
use quadsmc_sim::sink::{Sink, Stopped};
use quadsmc_sim::status::Outcome;
use quadsmc_sim::summary::{BATCH_METRICS, METRICS};
use quadsmc_sim::trace::Trace;
use quadsmc_sim::{simulate_traced, ControllerKind, Run, Scenario};

/// A scenario from a built-in name, a file path, or JSON text (`is_json`).
fn load(py: Python<'_>, source: &str, is_json: bool, duration: Option<f64>) -> PyResult<Scenario> {
    let mut s = if is_json {
        Scenario::from_json(source)
    } else {
        Scenario::load(source)
    }
    .map_err(|e| scenario_error(py, e))?;
    if let Some(d) = duration {
        s.set_duration(d).map_err(|e| scenario_error(py, e))?;
    }
    Ok(s)
}

fn kind(py: Python<'_>, name: Option<&str>, default: ControllerKind) -> PyResult<ControllerKind> {
    match name {
        None => Ok(default),
        Some(n) => n.parse().map_err(|e| input_error(py, e)),
    }
}

fn json_to_py<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// The run for `quadsmc.Result`: the trace as one (N, W) array (moved,
/// not copied) with its column names (units stripped), and the metrics
/// (same keys as the CLI's JSON, through the same serialiser). The Python
/// side slices the columns into named arrays.
fn run_to_dict<'py>(py: Python<'py>, run: Run, trace: Trace) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let text = serde_json::to_string(&run.summary).map_err(|e| input_error(py, e))?;
    d.set_item("metrics", json_to_py(py, &text)?)?;
    d.set_item("status", run.summary.status)?;
    d.set_item("controller", run.controller.name())?;
    let names: Vec<&str> = run.final_estimates.iter().map(|(n, _)| *n).collect();
    d.set_item("estimate_names", names)?;
    let rows = trace.len();
    let (headers, data) = trace.into_parts();
    let width = headers.len();
    let names: Vec<&str> = headers
        .iter()
        .map(|h| h.split(' ').next().unwrap_or(h))
        .collect();
    d.set_item("columns", names)?;
    d.set_item(
        "trace",
        PyArray1::from_vec(py, data).reshape([rows, width])?,
    )?;
    Ok(d)
}

/// How often a long call, flying without the GIL, takes it back for a
/// moment to let Python handle its signals (Ctrl-C).
const SIGNAL_CHECK: std::time::Duration = std::time::Duration::from_millis(50);

/// Python's pending signals, checked at most every [`SIGNAL_CHECK`] with
/// the GIL taken for the check only; the error a handler raised
/// (`KeyboardInterrupt`) is kept for the caller to raise.
struct Signals {
    checked: std::time::Instant,
    raised: Option<PyErr>,
}

impl Signals {
    fn new() -> Self {
        Self {
            checked: std::time::Instant::now(),
            raised: None,
        }
    }

    /// False once a signal handler raised (now or before).
    fn go_on(&mut self) -> bool {
        if self.raised.is_none() && self.checked.elapsed() >= SIGNAL_CHECK {
            self.checked = std::time::Instant::now();
            self.raised = Python::attach(|py| py.check_signals()).err();
        }
        self.raised.is_none()
    }
}

/// The in-memory trace of a run that Ctrl-C can stop.
struct Interruptible {
    trace: Trace,
    signals: Signals,
}

impl Sink for Interruptible {
    type Error = Stopped;
    fn begin(&mut self, headers: &[String]) -> Result<(), Stopped> {
        let Ok(()) = self.trace.begin(headers);
        Ok(())
    }
    fn row(&mut self, row: &[f64]) -> Result<(), Stopped> {
        let Ok(()) = self.trace.row(row);
        Ok(())
    }
    fn finish(&mut self) -> Result<(), Stopped> {
        Ok(())
    }
    fn proceed(&mut self) -> Result<(), Stopped> {
        if self.signals.go_on() {
            Ok(())
        } else {
            Err(Stopped)
        }
    }
}

/// Flies a scenario; returns a dict of arrays (wrapped by `quadsmc.Result`).
/// Ctrl-C stops the run within [`SIGNAL_CHECK`] and raises
/// `KeyboardInterrupt`; what was flown is dropped.
#[pyfunction]
#[pyo3(signature = (source, is_json, controller=None, duration=None))]
fn _simulate<'py>(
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

/// For `benches/scripts/python_overhead.py`: the seconds the same work as
/// `_simulate` takes in Rust alone (load, fly with the trace in memory), so the overhead
/// of the bindings can be measured in the same process, call for call.
#[pyfunction]
#[pyo3(signature = (source, is_json, controller=None))]
fn _rust_run_seconds(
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
fn _compare(py: Python<'_>, source: &str, is_json: bool) -> PyResult<String> {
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

/// Runs `work` on a thread of its own, without the GIL, while this thread
/// checks Python's signals every [`SIGNAL_CHECK`] and sets `stop` once a
/// handler raised (`work` is to watch it); returns what `work` returned
/// and the handler's error.
fn watching_signals<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> (T, Option<PyErr>) {
    py.detach(|| {
        let mut signals = Signals::new();
        let caller = std::thread::current();
        std::thread::scope(|scope| {
            let worker = scope.spawn(move || {
                let done = work();
                caller.unpark();
                done
            });
            while !worker.is_finished() {
                std::thread::park_timeout(SIGNAL_CHECK);
                if !signals.go_on() {
                    stop.store(true, Ordering::Relaxed);
                }
            }
            match worker.join() {
                Ok(done) => (done, signals.raised),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        })
    })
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
fn _montecarlo<'py>(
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
    let d = PyDict::new(py);
    for (name, column) in columns {
        match column {
            // numpy's usual integer type; an index is far below 2⁶³.
            Column::Index(v) => {
                let v: Vec<i64> = v.into_iter().map(|i| i as i64).collect();
                d.set_item(name, PyArray1::from_vec(py, v))?
            }
            Column::Number(v) => d.set_item(name, PyArray1::from_vec(py, v))?,
            Column::Text(v) => d.set_item(name, PyList::new(py, v)?)?,
        }
    }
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

fn distribution_to_py<'py>(
    py: Python<'py>,
    distribution: &Distribution,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(distribution).map_err(|e| input_error(py, e))?;
    json_to_py(py, &text)
}

/// The distribution of a campaign gathered chunk by chunk (Dask's), the
/// same as a local batch's for the same rows: `add` takes a chunk's
/// columns (those `_montecarlo` returns), in run order.
#[pyclass(module = "quadsmc._quadsmc")]
struct BatchStatistics(Statistics);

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

/// The most threads a batch flies on here, the bound of `threads` (the
/// same as `quadsmc montecarlo --threads`'s: the threads this machine
/// runs at once).
#[pyfunction]
fn _max_threads() -> usize {
    MonteCarlo::threads(None).unwrap_or(1)
}

/// The metrics of a run, in the comparison's order: each a dict of `key`
/// (the name in `Result.metrics`, JSON and Monte Carlo columns), `label`,
/// `unit`, `definition`, `window` (`run`, `transient`, `steady-state`: a
/// windowed metric is NaN when the run ends before its window) and
/// `batch` (a column of Monte Carlo batches).
#[pyfunction]
fn metrics(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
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

/// The TOML text of a built-in scenario, or None.
#[pyfunction]
fn _builtin_scenario(name: &str) -> Option<&'static str> {
    BUILT_IN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The built-in scenario names.
#[pyfunction]
fn scenarios() -> Vec<&'static str> {
    BUILT_IN.iter().map(|(n, _)| *n).collect()
}

fn params_to_dict<'py>(py: Python<'py>, p: &Params<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (field, value) in p.fields() {
        d.set_item(field, value)?;
    }
    Ok(d)
}

/// Table 3's parameters (with the documented choices for what it omits).
#[pyfunction]
fn paper_params(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    params_to_dict(py, &Params::paper())
}

/// Parameters from a dict like `paper_params()`, keyed by the scenario's
/// `[vehicle]` names (missing keys keep the paper's values), validated.
fn params_from_dict(py: Python<'_>, d: Option<&Bound<'_, PyAny>>) -> PyResult<Params<f64>> {
    let mut p = Params::paper();
    let Some(d) = dict(py, "params", d)? else {
        return Ok(p);
    };
    for (key, value) in entries(py, "params", &d)? {
        let v = number(py, Field("params", &key), &value)?;
        let names: Vec<&str> = p.fields().iter().map(|(field, _)| *field).collect();
        let slot = p
            .fields_mut()
            .into_iter()
            .find(|(field, _)| *field == key)
            .map(|(_, slot)| slot)
            .ok_or_else(|| {
                input_error(
                    py,
                    format!(
                        "params: unknown key {key:?}: must be one of {}",
                        names.join(", ")
                    ),
                )
            })?;
        *slot = v;
    }
    p.validate().map_err(|e| input_error(py, e))?;
    Ok(p)
}

/// The plant's state derivative (12,) for a state (12,), inputs (4,), the
/// residual rotor speed and Δ1..Δ6 (6,).
#[pyfunction]
#[pyo3(signature = (state, inputs, omega_r=None, disturbance=None, params=None))]
fn plant_derivative<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyAny>,
    inputs: &Bound<'py, PyAny>,
    omega_r: Option<&Bound<'py, PyAny>>,
    disturbance: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = State::from_vector(&finite_vector::<12>(py, "state", state)?.into());
    let u = Vector4::from(finite_vector::<4>(py, "inputs", inputs)?);
    let omega_r = optional(omega_r)
        .map(|w| finite_number(py, "omega_r", w))
        .transpose()?
        .unwrap_or(0.0);
    let delta = lumped(py, disturbance)?;
    let plant = Plant::new(&params_from_dict(py, params)?);
    let d = plant.derivative(&x, &u, omega_r, &delta);
    Ok(PyArray1::from_vec(py, d.iter().copied().collect()))
}

/// Δ1..Δ6 from a (6,) array-like; none when `None`.
fn lumped(py: Python<'_>, disturbance: Option<&Bound<'_, PyAny>>) -> PyResult<Lumped<f64>> {
    Ok(match optional(disturbance) {
        Some(d) => Lumped::from_array(finite_vector::<6>(py, "disturbance", d)?),
        None => Lumped::zero(),
    })
}

/// An optional argument, `None` given or left out alike.
fn optional<'a, 'py>(value: Option<&'a Bound<'py, PyAny>>) -> Option<&'a Bound<'py, PyAny>> {
    value.filter(|v| !v.is_none())
}

/// The attitude of a state's `[qx, qy, qz, qw]` (scalar last), refused
/// unless it is a unit quaternion (to 10⁻⁶).
fn unit_quaternion(py: Python<'_>, [x, y, z, w]: [f64; 4]) -> PyResult<UnitQuaternion<f64>> {
    let q = Quaternion::new(w, x, y, z);
    if (q.norm() - 1.0).abs() > 1e-6 {
        return Err(input_error(
            py,
            format!("state: quaternion norm {}, must be 1", q.norm()),
        ));
    }
    Ok(UnitQuaternion::new_unchecked(q))
}

/// The rigid-body plant's state derivative (17,) for a state (17,)
/// `[x, y, z, vx, vy, vz, qx, qy, qz, qw, p, q, r, Ω1, Ω2, Ω3, Ω4]`
/// (quaternion body to inertial, scalar last as in SciPy and RotorPy; body
/// rates), motor commands (4,) and Δ1..Δ6 (6,), in the same layout.
/// `frame` is "x" (RotorPy's rotor order) or "plus" (the paper's);
/// `tau_up`, `tau_down` are the motor time constants (s), one alone sets
/// both, none makes the motors follow their commands at once.
#[pyfunction]
#[pyo3(signature = (state, commanded, disturbance=None, params=None, frame=None, tau_up=None, tau_down=None))]
#[allow(clippy::too_many_arguments)] // one per keyword of quadsmc.rigid_body_derivative
fn rigid_body_derivative<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyAny>,
    commanded: &Bound<'py, PyAny>,
    disturbance: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    frame: Option<&Bound<'py, PyAny>>,
    tau_up: Option<&Bound<'py, PyAny>>,
    tau_down: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = finite_vector::<17>(py, "state", state)?;
    let cmd = Vector4::from(finite_vector::<4>(py, "commanded", commanded)?);
    let delta = lumped(py, disturbance)?;
    let tau = |name: &str, v: Option<&Bound<'py, PyAny>>| {
        optional(v).map(|v| number(py, name, v)).transpose()
    };
    let (tau_up, tau_down) = (tau("tau_up", tau_up)?, tau("tau_down", tau_down)?);
    let frame = match optional(frame)
        .map(|f| text(py, "frame", f))
        .transpose()?
        .as_deref()
        .unwrap_or("x")
    {
        "x" => Frame::X,
        "plus" => Frame::Plus,
        other => {
            return Err(input_error(
                py,
                format!("frame: {other:?}, must be \"x\" or \"plus\""),
            ))
        }
    };
    let motors = MotorLag::from_given(tau_up, tau_down);
    let body = RigidBody::new(&params_from_dict(py, params)?, frame, motors)
        .map_err(|e| input_error(py, e))?;
    let [px, py_, pz, vx, vy, vz, qx, qy, qz, qw, p, q, r, w1, w2, w3, w4] = x;
    let att = unit_quaternion(py, [qx, qy, qz, qw])?;
    let s = RigidBodyState {
        pos: Vector3::new(px, py_, pz),
        vel: Vector3::new(vx, vy, vz),
        att,
        rate: Vector3::new(p, q, r),
        rotors: Vector4::new(w1, w2, w3, w4),
    };
    let d = body.derivative(&s, &cmd, &delta);
    let mut out = Vec::with_capacity(17);
    out.extend_from_slice(d.pos.as_slice());
    out.extend_from_slice(d.vel.as_slice());
    out.extend_from_slice(&[d.att.i, d.att.j, d.att.k, d.att.w]);
    out.extend_from_slice(d.rate.as_slice());
    out.extend_from_slice(d.rotors.as_slice());
    Ok(PyArray1::from_vec(py, out))
}

fn vec3(py: Python<'_>, d: &Bound<'_, PyDict>, key: &str) -> PyResult<Vector3<f64>> {
    match d.get_item(key)? {
        Some(v) => Ok(Vector3::from(vector::<3>(py, Field("reference", key), &v)?)),
        None => Err(input_error(py, format!("reference: missing key {key:?}"))),
    }
}

fn scalar(py: Python<'_>, d: &Bound<'_, PyDict>, key: &str) -> PyResult<f64> {
    match d.get_item(key)? {
        Some(v) => number(py, Field("reference", key), &v),
        None => Ok(0.0),
    }
}

/// A reference from a dict with keys pos, vel, acc (3 numbers each), and
/// optional yaw, yaw_rate, yaw_acc.
fn reference_from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Reference<f64>> {
    let Some(d) = dict(py, "reference", Some(d))? else {
        return Err(type_error(py, "reference: None is not a dict"));
    };
    let d = &d;
    for (k, _) in entries(py, "reference", d)? {
        if !["pos", "vel", "acc", "yaw", "yaw_rate", "yaw_acc"].contains(&k.as_str()) {
            return Err(input_error(py, format!("reference: unknown key {k:?}")));
        }
    }
    Ok(Reference {
        pos: vec3(py, d, "pos")?,
        vel: vec3(py, d, "vel")?,
        acc: vec3(py, d, "acc")?,
        yaw: scalar(py, d, "yaw")?,
        yaw_rate: scalar(py, d, "yaw_rate")?,
        yaw_acc: scalar(py, d, "yaw_acc")?,
    })
}

fn reference_to_dict<'py>(py: Python<'py>, r: &Reference<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let v = |x: &Vector3<f64>| vec![x.x, x.y, x.z];
    d.set_item("pos", v(&r.pos))?;
    d.set_item("vel", v(&r.vel))?;
    d.set_item("acc", v(&r.acc))?;
    d.set_item("yaw", r.yaw)?;
    d.set_item("yaw_rate", r.yaw_rate)?;
    d.set_item("yaw_acc", r.yaw_acc)?;
    Ok(d)
}

/// The reference of a scenario's trajectory at time `t`, as a dict for
/// `step()`.
#[pyfunction]
#[pyo3(signature = (t, scenario=None))]
fn reference<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let t = finite_number(py, "t", t)?;
    let name = optional(scenario)
        .map(|s| text(py, "scenario", s))
        .transpose()?;
    let s = load(py, name.as_deref().unwrap_or("paper"), false, None)?;
    reference_to_dict(py, &s.trajectory.reference(t))
}

/// A step's output as a dict, with the controller's estimates after it.
fn output_to_dict<'py>(
    py: Python<'py>,
    out: &ControlOutput<f64>,
    controller: &dyn Controller<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let estimates = controller.estimates();
    let (names, estimates) = (controller.estimate_names(), estimates.as_slice());
    let d = PyDict::new(py);
    d.set_item(
        "inputs",
        PyArray1::from_vec(py, out.inputs.iter().copied().collect()),
    )?;
    d.set_item(
        "attitude_rate_ref",
        PyArray1::from_vec(py, out.attitude_rate_ref.iter().copied().collect()),
    )?;
    d.set_item(
        "attitude_ref",
        PyArray1::from_vec(py, out.attitude_ref.iter().copied().collect()),
    )?;
    d.set_item(
        "s_pos",
        PyArray1::from_vec(py, out.s_pos.iter().copied().collect()),
    )?;
    d.set_item(
        "s_att",
        PyArray1::from_vec(py, out.s_att.iter().copied().collect()),
    )?;
    let est = PyDict::new(py);
    for (name, value) in names.iter().zip(estimates) {
        est.set_item(*name, value)?;
    }
    d.set_item("estimates", est)?;
    let l = PyDict::new(py);
    l.set_item("tilt", out.limits.tilt)?;
    l.set_item("thrust", out.limits.thrust)?;
    l.set_item("torque", PyList::new(py, out.limits.torque)?)?;
    l.set_item("adaptation_frozen", out.limits.adaptation_frozen)?;
    l.set_item("invalid_input", out.limits.invalid_input)?;
    d.set_item("limits", l)?;
    Ok(d)
}

/// The tuning from a `gains` dict: any field of PC's gains, its estimate
/// boxes and BSMC's switching gains by its core name ([`Tuning::visit`]),
/// the paper's value where a key is left out; and the command filter's ω
/// of its `filter_omega` (which every controller shares through its
/// options), if it has one. The core's constructors check the values.
fn tuning_from_dict(
    py: Python<'_>,
    d: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Tuning, Option<f64>)> {
    let mut t = Tuning::paper();
    let mut filter_omega = None;
    let Some(d) = dict(py, "gains", d)? else {
        return Ok((t, filter_omega));
    };
    for (key, value) in entries(py, "gains", &d)? {
        let name = Field("gains", &key);
        if key == "filter_omega" {
            filter_omega = Some(number(py, name, &value)?);
            continue;
        }
        let Some(shape) = t.shape(&key) else {
            let mut names = Vec::new();
            t.visit(&mut |f| names.push(f.name));
            names.push("filter_omega");
            return Err(input_error(
                py,
                format!(
                    "gains: unknown key {key:?}: must be one of {}",
                    names.join(", ")
                ),
            ));
        };
        let given = if shape.vector {
            numbers(py, name, &value, shape.len)?
        } else {
            vec![number(py, name, &value)?]
        };
        t.set(&key, &given, shape.vector)
            .map_err(|e| input_error(py, format!("{name}: {e:?}")))?;
    }
    Ok((t, filter_omega))
}

/// A measurement from a (12,) state: Euler angles with their rates, or
/// with the gyro's body rates when `body_rates`. Non-finite values pass:
/// the controller answers them with its documented safe output.
fn measurement(
    py: Python<'_>,
    state: &Bound<'_, PyAny>,
    body_rates: Option<&Bound<'_, PyAny>>,
) -> PyResult<Measurement<f64>> {
    let x = State::from_vector(&vector::<12>(py, "state", state)?.into());
    let body_rates = optional(body_rates)
        .map(|b| flag(py, "body_rates", b))
        .transpose()?;
    Ok(if body_rates.unwrap_or(false) {
        Measurement::from_body_rates(x.pos, x.vel, x.att, x.rate)
    } else {
        Measurement::from_state(&x)
    })
}

/// What the position loop hands the attitude loop (`position_step`'s
/// result, `attitude_step`'s argument): thrust, attitude and yaw-rate
/// command, read-only.
#[pyclass(module = "quadsmc._quadsmc", frozen)]
struct Setpoint(AttitudeSetpoint<f64>);

#[pymethods]
impl Setpoint {
    /// u1, the total thrust (N).
    #[getter]
    fn thrust(&self) -> f64 {
        self.0.thrust
    }

    /// [φd, θd, ψd] (rad), before the command filter.
    #[getter]
    fn attitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.0.attitude.iter().copied().collect())
    }

    /// ψ̇d (rad/s).
    #[getter]
    fn yaw_rate(&self) -> f64 {
        self.0.yaw_rate
    }

    /// Whether the position step refused its input and gave the safe
    /// setpoint (hover thrust, level, yaw held).
    #[getter]
    fn invalid_input(&self) -> bool {
        self.0.limits.invalid_input
    }

    fn __repr__(&self) -> String {
        let a = self.0.attitude;
        format!(
            "Setpoint(thrust={}, attitude=[{}, {}, {}], yaw_rate={})",
            self.0.thrust, a.x, a.y, a.z, self.0.yaw_rate
        )
    }
}

/// The state of a rigid body `[x, y, z, vx, vy, vz, qx, qy, qz, qw, p, q,
/// r]` (13,) (quaternion body to inertial, scalar last; body rates) as the
/// (12,) Euler state the controllers and `plant_derivative` take: ZYX
/// angles and their rates, by the core's conversions
/// (`Measurement::from_quaternion`), the ones the simulator's rigid-body
/// runs use.
#[pyfunction]
fn euler_state<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let [px, py_, pz, vx, vy, vz, qx, qy, qz, qw, p, q, r] =
        finite_vector::<13>(py, "state", state)?;
    let att = unit_quaternion(py, [qx, qy, qz, qw])?;
    let m = Measurement::from_quaternion(
        Vector3::new(px, py_, pz),
        Vector3::new(vx, vy, vz),
        &att,
        Vector3::new(p, q, r),
    );
    let x = State {
        pos: m.pos,
        att: m.att,
        vel: m.vel,
        rate: m.euler_rates,
    };
    Ok(PyArray1::from_vec(
        py,
        x.to_vector().iter().copied().collect(),
    ))
}

/// A step-level controller for custom loops; the Python classes
/// `ProposedController`, `Sbc`, `Bsmc` and `Asmc` choose the kind.
#[pyclass(module = "quadsmc._quadsmc", subclass)]
struct StepController {
    inner: AnyController,
}

#[pymethods]
impl StepController {
    #[new]
    #[pyo3(signature = (kind, params=None, gains=None, mode=None, scenario=None, is_json=false))]
    fn new(
        py: Python<'_>,
        kind: &str,
        params: Option<&Bound<'_, PyAny>>,
        gains: Option<&Bound<'_, PyAny>>,
        mode: Option<&Bound<'_, PyAny>>,
        scenario: Option<&str>,
        is_json: bool,
    ) -> PyResult<Self> {
        let kind: ControllerKind = kind.parse().map_err(|e| input_error(py, e))?;
        if let Some(source) = scenario {
            // The controller the simulator would fly in that scenario: its
            // vehicle, gain rule, `[controller.*]` tables, mode and limits.
            let scenario = load(py, source, is_json, None)?;
            let inner = scenario
                .controller_for(kind)
                .map_err(|e| scenario_error(py, e))?;
            return Ok(Self { inner });
        }
        let mode = optional(mode).map(|m| text(py, "mode", m)).transpose()?;
        let mode = mode.as_deref().unwrap_or("robust");
        let mode = Mode::from_name(mode).ok_or_else(|| {
            input_error(
                py,
                format!("mode {mode:?}: must be \"robust\" or \"as-printed\""),
            )
        })?;
        let params = params_from_dict(py, params)?;
        let (tuning, filter_omega) = tuning_from_dict(py, gains)?;
        let paper = CascadeOptions::for_params(&params);
        let options = CascadeOptions {
            mode,
            filter_omega: filter_omega.unwrap_or(paper.filter_omega),
            ..paper
        };
        let inner =
            AnyController::new(kind, &params, &tuning, options).map_err(|e| input_error(py, e))?;
        Ok(Self { inner })
    }

    /// One control step at one rate: `state` (12,) in the project's order
    /// (the last three Euler-angle rates, or the gyro's body rates [p, q, r]
    /// with `body_rates=True`), `reference` dict (see `quadsmc.reference`),
    /// period `dt` (s); returns the inputs and internals, with the
    /// estimates after the step.
    #[pyo3(signature = (state, reference, dt, body_rates=None))]
    fn step(
        &mut self,
        py: Python<'_>,
        state: &Bound<'_, PyAny>,
        reference: &Bound<'_, PyAny>,
        dt: &Bound<'_, PyAny>,
        body_rates: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyDict>> {
        let m = measurement(py, state, body_rates)?;
        let r = reference_from_dict(py, reference)?;
        let dt = number(py, "dt", dt)?;
        let c = self.inner.as_controller();
        let out = c.step(&m, &r, dt);
        Ok(output_to_dict(py, &out, c)?.unbind())
    }

    /// The position loop alone, for two-rate use (a flight stack's 100 Hz
    /// position and 500 Hz attitude): the setpoint the attitude loop holds
    /// until the next position step. Arguments as for `step`.
    #[pyo3(signature = (state, reference, dt, body_rates=None))]
    fn position_step(
        &mut self,
        py: Python<'_>,
        state: &Bound<'_, PyAny>,
        reference: &Bound<'_, PyAny>,
        dt: &Bound<'_, PyAny>,
        body_rates: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Setpoint> {
        let m = measurement(py, state, body_rates)?;
        let r = reference_from_dict(py, reference)?;
        let dt = number(py, "dt", dt)?;
        Ok(Setpoint(
            self.inner.as_controller().position_step(&m, &r, dt),
        ))
    }

    /// The attitude loop alone: the inputs that hold `setpoint` (the last
    /// `position_step`'s), returned as by `step`.
    #[pyo3(signature = (state, setpoint, dt, body_rates=None))]
    fn attitude_step(
        &mut self,
        py: Python<'_>,
        state: &Bound<'_, PyAny>,
        setpoint: &Bound<'_, PyAny>,
        dt: &Bound<'_, PyAny>,
        body_rates: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyDict>> {
        let m = measurement(py, state, body_rates)?;
        let setpoint = setpoint.cast::<Setpoint>().map_err(|_| {
            type_error(
                py,
                "setpoint: must be the Setpoint a position_step returned",
            )
        })?;
        let dt = number(py, "dt", dt)?;
        let c = self.inner.as_controller();
        let out = c.attitude_step(&m, &setpoint.get().0, dt);
        Ok(output_to_dict(py, &out, c)?.unbind())
    }

    /// What the actuators could not deliver of the last output, for the
    /// anti-windup: `torque` the roll, pitch and yaw torques they cut,
    /// `thrust` whether they changed the collective thrust. The adaptation
    /// of those channels pauses until a later call clears it.
    #[pyo3(signature = (torque=None, thrust=None))]
    fn set_actuator_saturation(
        &mut self,
        py: Python<'_>,
        torque: Option<&Bound<'_, PyAny>>,
        thrust: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let torque = match optional(torque) {
            Some(t) => t
                .extract::<[bool; 3]>()
                .map_err(|_| type_error(py, "torque: must be 3 bools (roll, pitch, yaw cut)"))?,
            None => [false; 3],
        };
        let thrust = optional(thrust)
            .map(|t| flag(py, "thrust", t))
            .transpose()?
            .unwrap_or(false);
        self.inner
            .as_controller()
            .set_actuator_saturation(ActuatorSaturation { torque, thrust });
        Ok(())
    }

    /// Back to the constructed state.
    fn reset(&mut self) {
        self.inner.as_controller().reset();
    }

    /// Names of the estimates in `step()["estimates"]`.
    #[getter]
    fn estimate_names(&mut self) -> Vec<&'static str> {
        self.inner.as_controller().estimate_names().to_vec()
    }
}

#[pymodule]
fn _quadsmc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(_rust_run_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(_compare, m)?)?;
    m.add_function(wrap_pyfunction!(_montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(_builtin_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(_max_threads, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(metrics, m)?)?;
    m.add_function(wrap_pyfunction!(paper_params, m)?)?;
    m.add_function(wrap_pyfunction!(plant_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(rigid_body_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(reference, m)?)?;
    m.add_function(wrap_pyfunction!(euler_state, m)?)?;
    m.add_class::<StepController>()?;
    m.add_class::<Setpoint>()?;
    m.add_class::<BatchStatistics>()?;
    // The most rows a batch returns in memory, for the Dask campaign's
    // check of the same limit.
    m.add(
        "MAX_ROWS_IN_MEMORY",
        quadsmc_sim::montecarlo::MAX_ROWS_IN_MEMORY,
    )?;
    Ok(())
}
