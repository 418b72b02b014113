//! The step-level controllers for custom loops ([`StepController`], its
//! two-rate [`Setpoint`]) and what their steps take: a measurement from a
//! state, the reference of a scenario ([`reference()`]), the Euler state of
//! a rigid body's ([`euler_state`]), the gains of a `gains` dict.

use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadsmc_core::{
    ActuatorSaturation, AttitudeSetpoint, CascadeOptions, Measurement, Mode, State, Trajectory,
};
use quadsmc_sim::controllers::{AnyController, Tuning};
use quadsmc_sim::ControllerKind;

use crate::convert::{
    dict, entries, finite_number, finite_vector, flag, input_error, load, number, numbers,
    optional, output_to_dict, params_from_dict, reference_from_dict, reference_to_dict,
    scenario_error, text, type_error, unit_quaternion, vector, Field,
};

/// The reference of a scenario's trajectory at time `t`, as a dict for
/// `step()`.
#[pyfunction]
#[pyo3(signature = (t, scenario=None))]
pub(crate) fn reference<'py>(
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
pub(crate) struct Setpoint(AttitudeSetpoint<f64>);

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
pub(crate) fn euler_state<'py>(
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
/// `ProposedController`, `Sbc`, `Bsmc`, `Asmc` and `Px4` choose the kind.
#[pyclass(module = "quadsmc._quadsmc", subclass)]
pub(crate) struct StepController {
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
