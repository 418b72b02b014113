//! The plants' equations for Python's own integrators: the paper's Euler
//! model ([`plant_derivative`]), the rigid body with its motors
//! ([`rigid_body_derivative`]), and the vehicles they fly
//! ([`paper_params`], [`preset_params`]).

use nalgebra::{Vector3, Vector4};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadsmc_core::frame::Frame;
use quadsmc_core::model::rigid_body::{MotorLag, RigidBody, RigidBodyState};
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::{Lumped, Params, Plant, State};

use crate::convert::{
    finite_number, finite_vector, input_error, number, optional, params_from_dict, params_to_dict,
    text, unit_quaternion,
};

/// Table 3's parameters (with the documented choices for what it omits).
#[pyfunction]
pub(crate) fn paper_params(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    params_to_dict(py, &Params::paper())
}

/// A vehicle preset (`"paper"`, `"crazyflie"`, `"x500"`, the scenario's
/// `[vehicle] preset`): its parameters as [`paper_params`] gives them, its
/// frame (`"plus"` or `"x"`) and its motors' time constants (`tau_up`,
/// `tau_down` in s, `None` for ideal rotors).
#[pyfunction]
pub(crate) fn preset_params<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    let vehicle = Vehicle::<f64>::preset(name).ok_or_else(|| {
        let names: Vec<&str> = Vehicle::<f64>::PRESETS.iter().map(|(n, _)| *n).collect();
        input_error(
            py,
            format!("preset: {name:?}: must be one of {}", names.join(", ")),
        )
    })?;
    let d = PyDict::new(py);
    d.set_item("params", params_to_dict(py, &vehicle.params)?)?;
    d.set_item(
        "frame",
        match vehicle.frame {
            Frame::Plus => "plus",
            Frame::X => "x",
        },
    )?;
    d.set_item("tau_up", vehicle.motors.map(|m| m.tau_up))?;
    d.set_item("tau_down", vehicle.motors.map(|m| m.tau_down))?;
    Ok(d)
}

/// The plant's state derivative (12,) for a state (12,), inputs (4,), the
/// residual rotor speed and Δ1..Δ6 (6,).
#[pyfunction]
#[pyo3(signature = (state, inputs, omega_r=None, disturbance=None, params=None))]
pub(crate) fn plant_derivative<'py>(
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
pub(crate) fn rigid_body_derivative<'py>(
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
