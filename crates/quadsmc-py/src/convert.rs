//! Arguments from Python as numpy reads them: any array-like that
//! `numpy.asarray(x, dtype=float)` converts (lists, tuples, int or float32
//! arrays, big-endian or strided views), numpy scalars wherever a number
//! goes. What cannot convert raises `quadsmc.InputTypeError` (a
//! `TypeError`), a wrong shape `quadsmc.InputError` (a `ValueError`) with
//! the expected and the received shape; each names the argument.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple};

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
