//! Python values to Rust values and back.
//!
//! Arguments from Python as numpy reads them: any array-like that
//! `numpy.asarray(x, dtype=float)` converts (lists, tuples, int or float32
//! arrays, big-endian or strided views), numpy scalars wherever a number
//! goes. What cannot convert raises `quadsmc.InputTypeError` (a
//! `TypeError`), a wrong shape `quadsmc.InputError` (a `ValueError`) with
//! the expected and the received shape; each names the argument.
//!
//! Then the values the API passes as dicts, read and written here: a
//! scenario argument, the vehicle's parameters, a reference, a step's
//! output, a run, a batch's columns and its distribution.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple};
use quadsmc_core::{ControlOutput, Controller, Params, Reference};
use quadsmc_sim::montecarlo::{Column, Distribution, Spread};
use quadsmc_sim::summary::BATCH_METRICS;
use quadsmc_sim::trace::Trace;
use quadsmc_sim::{ControllerKind, Run, Scenario};

/// Raises `quadsmc.errors.<name>` with `message`.
pub fn error(py: Python<'_>, name: &str, message: impl std::fmt::Display) -> PyErr {
    let class = py.import("quadsmc.errors").and_then(|m| m.getattr(name));
    match class {
        Ok(class) => PyErr::from_type(
            class
                .cast_into()
                .unwrap_or_else(|_| py.get_type::<PyException>()),
            message.to_string(),
        ),
        Err(e) => e,
    }
}

/// `quadsmc.ScenarioError`.
pub fn scenario_error(py: Python<'_>, e: impl std::fmt::Display) -> PyErr {
    error(py, "ScenarioError", e)
}

/// `quadsmc.InputError`: a value of the right type that is not allowed.
pub fn input_error(py: Python<'_>, e: impl std::fmt::Display) -> PyErr {
    error(py, "InputError", e)
}

/// `quadsmc.InputTypeError`: a value that is not of the type asked for.
pub fn type_error(py: Python<'_>, e: impl std::fmt::Display) -> PyErr {
    error(py, "InputTypeError", e)
}

/// A shape as numpy prints it: `(12,)`, `(12, 1)`, `()`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", dims.join(", "))
        }
    }
}

/// The short text of a value for a message: its repr, cut at 40 chars.
fn shown(value: &Bound<'_, PyAny>) -> String {
    let text = value
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into());
    match text.char_indices().nth(40) {
        Some((cut, _)) => format!("{}...", &text[..cut]),
        None => text,
    }
}

/// The name of a dict argument's entry, `reference.pos`, written out only
/// for an error message.
#[derive(Clone, Copy)]
pub struct Field<'a>(pub &'a str, pub &'a str);

impl std::fmt::Display for Field<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.0, self.1)
    }
}

/// `value` as N numbers: a contiguous float64 array of shape (N,) or a
/// list or tuple of N numbers is read directly (the common cases, a step's
/// state and reference, stay fast), anything else through
/// `numpy.asarray(value, dtype=float)`. Non-finite values pass; the
/// callers that refuse them say so.
pub fn vector<const N: usize>(
    py: Python<'_>,
    name: impl std::fmt::Display + Copy,
    value: &Bound<'_, PyAny>,
) -> PyResult<[f64; N]> {
    if let Ok(a) = value.cast::<PyArray1<f64>>() {
        if let Ok(v) = a.to_vec() {
            if let Ok(v) = <[f64; N]>::try_from(v) {
                return Ok(v);
            }
        }
    } else if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        if let Ok(v) = value.extract::<[f64; N]>() {
            return Ok(v);
        }
    }
    let np = py.import("numpy")?;
    let converted = np
        .call_method1("asarray", (value, np.getattr("float64")?))
        .map_err(|e| {
            type_error(
                py,
                format!("{name}: {} cannot be read as numbers ({e})", shown(value)),
            )
        })?;
    let a = converted
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| type_error(py, format!("{name}: {} is not an array", shown(value))))?;
    if a.shape() != [N] {
        return Err(input_error(
            py,
            format!(
                "{name}: shape {} given, ({N},) expected",
                shape_text(a.shape())
            ),
        ));
    }
    // `asarray` keeps a strided view as it is; its values are copied out.
    let mut out = [0.0; N];
    for (slot, x) in out.iter_mut().zip(a.readonly().as_array().iter()) {
        *slot = *x;
    }
    Ok(out)
}

/// `value` as `len` numbers, as [`vector`] reads them: a gains field,
/// whose vectors hold 2, 3 or 4.
pub fn numbers(
    py: Python<'_>,
    name: impl std::fmt::Display + Copy,
    value: &Bound<'_, PyAny>,
    len: usize,
) -> PyResult<Vec<f64>> {
    match len {
        2 => vector::<2>(py, name, value).map(|v| v.to_vec()),
        3 => vector::<3>(py, name, value).map(|v| v.to_vec()),
        4 => vector::<4>(py, name, value).map(|v| v.to_vec()),
        _ => Err(input_error(
            py,
            format!("{name}: a vector of {len} numbers is not read from Python"),
        )),
    }
}

/// [`vector`], every value finite.
pub fn finite_vector<const N: usize>(
    py: Python<'_>,
    name: impl std::fmt::Display + Copy,
    value: &Bound<'_, PyAny>,
) -> PyResult<[f64; N]> {
    let v = vector::<N>(py, name, value)?;
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(input_error(
            py,
            format!("{name}: contains {bad}, must be finite"),
        ));
    }
    Ok(v)
}

/// `value` as a number: a Python or numpy int or float, or anything with
/// `__float__` (a 0-d array).
pub fn number(
    py: Python<'_>,
    name: impl std::fmt::Display + Copy,
    value: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    if value.is_instance_of::<PyBool>() {
        return Err(type_error(
            py,
            format!("{name}: {} is not a number", shown(value)),
        ));
    }
    value
        .extract::<f64>()
        .map_err(|_| type_error(py, format!("{name}: {} is not a number", shown(value))))
}

/// [`number`], finite.
pub fn finite_number(py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let x = number(py, name, value)?;
    if !x.is_finite() {
        return Err(input_error(py, format!("{name}: {x}, must be finite")));
    }
    Ok(x)
}

/// `value` as a flag: a Python or numpy bool.
pub fn flag(py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<bool> {
    value
        .extract::<bool>()
        .map_err(|_| type_error(py, format!("{name}: {} is not a bool", shown(value))))
}

/// `value` as text: a `str`.
pub fn text(py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    value
        .extract::<String>()
        .map_err(|_| type_error(py, format!("{name}: {} is not a str", shown(value))))
}

/// `value` as a dict (`None` passes as no dict).
pub fn dict<'py>(
    py: Python<'py>,
    name: &str,
    value: Option<&Bound<'py, PyAny>>,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    match value {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => v
            .cast::<PyDict>()
            .map(|d| Some(d.clone()))
            .map_err(|_| type_error(py, format!("{name}: {} is not a dict", shown(v)))),
    }
}

/// The entries of a dict argument, with their keys as text.
pub fn entries<'py>(
    py: Python<'py>,
    name: &str,
    d: &Bound<'py, PyDict>,
) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
    d.iter()
        .map(|(k, v)| {
            let key = k
                .extract::<String>()
                .map_err(|_| type_error(py, format!("{name}: key {} is not a str", shown(&k))))?;
            Ok((key, v))
        })
        .collect()
}

/// An optional argument, `None` given or left out alike.
pub fn optional<'a, 'py>(value: Option<&'a Bound<'py, PyAny>>) -> Option<&'a Bound<'py, PyAny>> {
    value.filter(|v| !v.is_none())
}

/// The entry `key` of the dict argument `name`, of the type asked for.
fn item<'py, T>(py: Python<'py>, name: &str, d: &Bound<'py, PyDict>, key: &str) -> PyResult<T>
where
    T: for<'a> FromPyObject<'a, 'py>,
{
    let value = d
        .get_item(key)?
        .ok_or_else(|| input_error(py, format!("{name}: missing key {key:?}")))?;
    value.extract::<T>().map_err(|e| {
        let e: PyErr = e.into();
        type_error(py, format!("{}: {} ({e})", Field(name, key), shown(&value)))
    })
}

/// A scenario from a built-in name, a file path, or JSON text (`is_json`).
pub fn load(
    py: Python<'_>,
    source: &str,
    is_json: bool,
    duration: Option<f64>,
) -> PyResult<Scenario> {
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

/// The controller `name` names, `default` when none is given.
pub fn kind(
    py: Python<'_>,
    name: Option<&str>,
    default: ControllerKind,
) -> PyResult<ControllerKind> {
    match name {
        None => Ok(default),
        Some(n) => n.parse().map_err(|e| input_error(py, e)),
    }
}

/// The attitude of a state's `[qx, qy, qz, qw]` (scalar last), refused
/// unless it is a unit quaternion (to 10⁻⁶).
pub fn unit_quaternion(py: Python<'_>, [x, y, z, w]: [f64; 4]) -> PyResult<UnitQuaternion<f64>> {
    let q = Quaternion::new(w, x, y, z);
    if (q.norm() - 1.0).abs() > 1e-6 {
        return Err(input_error(
            py,
            format!("state: quaternion norm {}, must be 1", q.norm()),
        ));
    }
    Ok(UnitQuaternion::new_unchecked(q))
}

/// The parameters as a dict keyed by the scenario's `[vehicle]` names.
pub fn params_to_dict<'py>(py: Python<'py>, p: &Params<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (field, value) in p.fields() {
        d.set_item(field, value)?;
    }
    Ok(d)
}

/// Parameters from a dict like `paper_params()`, keyed by the scenario's
/// `[vehicle]` names (missing keys keep the paper's values), validated.
pub fn params_from_dict(py: Python<'_>, d: Option<&Bound<'_, PyAny>>) -> PyResult<Params<f64>> {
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

/// The reference's 3-vector `key`, which must be given.
fn vec3(py: Python<'_>, d: &Bound<'_, PyDict>, key: &str) -> PyResult<Vector3<f64>> {
    match d.get_item(key)? {
        Some(v) => Ok(Vector3::from(vector::<3>(py, Field("reference", key), &v)?)),
        None => Err(input_error(py, format!("reference: missing key {key:?}"))),
    }
}

/// The reference's vector `key`, zero when left out.
fn optional_vec3(py: Python<'_>, d: &Bound<'_, PyDict>, key: &str) -> PyResult<Vector3<f64>> {
    match d.get_item(key)? {
        Some(_) => vec3(py, d, key),
        None => Ok(Vector3::zeros()),
    }
}

/// The reference's number `key`, 0 when left out.
fn scalar(py: Python<'_>, d: &Bound<'_, PyDict>, key: &str) -> PyResult<f64> {
    match d.get_item(key)? {
        Some(v) => number(py, Field("reference", key), &v),
        None => Ok(0.0),
    }
}

/// A reference from a dict with keys pos, vel, acc (3 numbers each), and
/// optional yaw, yaw_rate, yaw_acc.
/// `jerk` and `snap` may be left out (zero: what the sliding-mode
/// controllers read is all there without them).
pub fn reference_from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Reference<f64>> {
    const KEYS: [&str; 8] = [
        "pos", "vel", "acc", "jerk", "snap", "yaw", "yaw_rate", "yaw_acc",
    ];
    let Some(d) = dict(py, "reference", Some(d))? else {
        return Err(type_error(py, "reference: None is not a dict"));
    };
    let d = &d;
    for (k, _) in entries(py, "reference", d)? {
        if !KEYS.contains(&k.as_str()) {
            return Err(input_error(py, format!("reference: unknown key {k:?}")));
        }
    }
    Ok(Reference {
        pos: vec3(py, d, "pos")?,
        vel: vec3(py, d, "vel")?,
        acc: vec3(py, d, "acc")?,
        jerk: optional_vec3(py, d, "jerk")?,
        snap: optional_vec3(py, d, "snap")?,
        yaw: scalar(py, d, "yaw")?,
        yaw_rate: scalar(py, d, "yaw_rate")?,
        yaw_acc: scalar(py, d, "yaw_acc")?,
    })
}

/// A reference as the dict [`reference_from_dict`] reads.
pub fn reference_to_dict<'py>(py: Python<'py>, r: &Reference<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let v = |x: &Vector3<f64>| vec![x.x, x.y, x.z];
    d.set_item("pos", v(&r.pos))?;
    d.set_item("vel", v(&r.vel))?;
    d.set_item("acc", v(&r.acc))?;
    d.set_item("jerk", v(&r.jerk))?;
    d.set_item("snap", v(&r.snap))?;
    d.set_item("yaw", r.yaw)?;
    d.set_item("yaw_rate", r.yaw_rate)?;
    d.set_item("yaw_acc", r.yaw_acc)?;
    Ok(d)
}

/// A step's output as a dict, with the controller's estimates after it.
pub fn output_to_dict<'py>(
    py: Python<'py>,
    out: &ControlOutput<f64>,
    controller: &dyn Controller<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let estimates = controller.estimates();
    let (names, estimates) = (controller.estimate_names(), estimates.as_slice());
    let d = PyDict::new(py);
    for (name, values) in [
        ("inputs", out.inputs.as_slice()),
        ("attitude_rate_ref", out.attitude_rate_ref.as_slice()),
        ("attitude_ref", out.attitude_ref.as_slice()),
        ("s_pos", out.s_pos.as_slice()),
        ("s_att", out.s_att.as_slice()),
    ] {
        d.set_item(name, PyArray1::from_slice(py, values))?;
    }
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

/// What the sim serialised (`serde_json::to_string`'s result) as the
/// Python objects `json.loads` makes of it: the keys and values of the
/// CLI's JSON, through the same serialiser.
fn json_to_py<'py>(
    py: Python<'py>,
    json: serde_json::Result<String>,
) -> PyResult<Bound<'py, PyAny>> {
    let text = json.map_err(|e| input_error(py, e))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The run for `quadsmc.Result`: the trace as one (N, W) array (moved,
/// not copied) with its column names (units stripped), and the metrics
/// (same keys as the CLI's JSON, through the same serialiser). The Python
/// side slices the columns into named arrays.
pub fn run_to_dict<'py>(py: Python<'py>, run: Run, trace: Trace) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "metrics",
        json_to_py(py, serde_json::to_string(&run.summary))?,
    )?;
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

/// A batch's columns (`Batch::columns`) as a dict of numpy arrays, the
/// text columns (`status`, `divergence_reason`) as lists of str.
pub fn columns_to_dict(
    py: Python<'_>,
    columns: Vec<(String, Column)>,
) -> PyResult<Bound<'_, PyDict>> {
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
    Ok(d)
}

/// A batch's distribution as a dict (the keys of `quadsmc montecarlo
/// --json`).
pub fn distribution_to_py<'py>(
    py: Python<'py>,
    distribution: &Distribution,
) -> PyResult<Bound<'py, PyAny>> {
    json_to_py(py, serde_json::to_string(distribution))
}

/// A distribution from the dict [`distribution_to_py`] makes (a batch's
/// `summary`).
pub fn distribution_from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Distribution> {
    let Some(d) = dict(py, "summary", Some(d))? else {
        return Err(type_error(py, "summary: None is not a dict"));
    };
    let controller: String = item(py, "summary", &d, "controller")?;
    let controller: ControllerKind = controller.parse().map_err(|e| input_error(py, e))?;
    let metrics: Bound<'_, PyDict> = item(py, "summary", &d, "metrics")?;
    let spread = |key: &str| -> PyResult<Spread> {
        let m: Bound<'_, PyDict> = item(py, "summary.metrics", &metrics, key)?;
        let name = format!("summary.metrics.{key}");
        Ok(Spread {
            median: item(py, &name, &m, "median")?,
            p5: item(py, &name, &m, "p5")?,
            p95: item(py, &name, &m, "p95")?,
            count: item(py, &name, &m, "count")?,
        })
    };
    Ok(Distribution {
        scenario: item(py, "summary", &d, "scenario")?,
        controller: controller.name(),
        seed: item(py, "summary", &d, "seed")?,
        variations: item(py, "summary", &d, "variations")?,
        requested: item(py, "summary", &d, "requested")?,
        runs: item(py, "summary", &d, "runs")?,
        interrupted: item(py, "summary", &d, "interrupted")?,
        percentiles: item(py, "summary", &d, "percentiles")?,
        completed: item(py, "summary", &d, "completed")?,
        lost: item(py, "summary", &d, "lost")?,
        diverged: item(py, "summary", &d, "diverged")?,
        metrics: BATCH_METRICS
            .iter()
            .map(|m| Ok((m.key, spread(m.key)?)))
            .collect::<PyResult<_>>()?,
    })
}
