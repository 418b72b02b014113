//! The closed loop: a fixed-rate controller with zero-order hold, the
//! actuator model, and RK4 plant sub-steps. Each control step feeds the
//! online metrics; each logged step's row goes to a [`Sink`] as it is
//! made. Nothing the loop keeps grows with the run's length.

use std::cell::Cell;
use std::convert::Infallible;
use std::f64::consts::FRAC_PI_2;
use std::io;
use std::sync::atomic::AtomicBool;

use quadsmc_core::model::wind::drag_disturbance;
use quadsmc_core::{
    AttitudeSetpoint, ConfigError, ControlOutput, Controller, ControllerTask, Disturbance, Lumped,
    Measurement, Trajectory, Wind,
};

use crate::body::Body;
use crate::columns::{fill_row, headers, Logged};
use crate::controllers::{AnyController, ControllerKind};
use crate::output::{Output, OutputError, Staged};
use crate::scenario::{Scenario, ScenarioError};
use crate::sensors::Sensors;
use crate::sink::{CsvSink, Discard, Sink, Stoppable, Stopped, PROCEED_EVERY};
use crate::status::{DivergenceReason, Status};
use crate::summary::{Metrics, Sample, Summary};
use crate::trace::Trace;

/// One flown scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Who flew.
    pub controller: ControllerKind,
    /// How it ended.
    pub status: Status,
    /// Its metrics (the keys of `quadsmc run --json`).
    pub summary: Summary,
    /// The controller's estimate names and final values.
    pub final_estimates: Vec<(&'static str, f64)>,
    /// Rows handed to the sink.
    pub rows: usize,
}

/// Why a scenario could not be flown as asked.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The scenario's controller cannot be built (a scenario changed after
    /// its validation).
    #[error("{0}")]
    Controller(ConfigError<f64>),
    /// The run was asked for something its limits refuse (an in-memory
    /// trace too long).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The sink failed (writing a trace).
    #[error("writing the trace: {0}")]
    Sink(#[from] io::Error),
    /// The trace's file could not be written whole.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Its stop flag ended the run ([`crate::sink::Until`]).
    #[error("the run was stopped")]
    Stopped(#[from] Stopped),
}

impl From<Infallible> for SimError {
    fn from(never: Infallible) -> Self {
        match never {}
    }
}

impl From<ConfigError<f64>> for SimError {
    fn from(e: ConfigError<f64>) -> Self {
        Self::Controller(e)
    }
}

/// Flies `scenario` with the controller `kind` (see
/// [`Scenario::controller_for`]) for its summary only: no row is kept.
pub fn simulate(scenario: &Scenario, kind: ControllerKind) -> Result<Run, SimError> {
    simulate_into(scenario, kind, &mut Discard)
}

/// Flies `scenario` with the controller `kind`, its rows handed to `sink`.
pub fn simulate_into<S: Sink>(
    scenario: &Scenario,
    kind: ControllerKind,
    sink: &mut S,
) -> Result<Run, SimError>
where
    SimError: From<S::Error>,
{
    let controller = scenario.controller_for(kind)?;
    Ok(fly_any(scenario, controller, sink)?)
}

/// Flies `scenario` with the controller `kind` and keeps its trace in
/// memory, after checking the trace fits [`Scenario::check_trace_in_memory`].
pub fn simulate_traced(
    scenario: &Scenario,
    kind: ControllerKind,
) -> Result<(Run, Trace), SimError> {
    let rows = scenario.check_trace_in_memory()?;
    let mut trace = Trace::with_capacity(rows);
    let run = simulate_into(scenario, kind, &mut trace)?;
    Ok((run, trace))
}

/// Flies `scenario` with the controller `kind`, streaming its trace to the
/// CSV file `out` (whole or not at all, see [`Output::write`]). Setting
/// `stop` ends the run at its next logged row, and no file is written.
pub fn simulate_to_file(
    scenario: &Scenario,
    kind: ControllerKind,
    out: &Output,
    stop: &AtomicBool,
) -> Result<Run, SimError> {
    let (run, staged) = simulate_staged(scenario, kind, out, stop)?;
    staged.commit()?;
    Ok(run)
}

/// [`simulate_to_file`] with the file staged, not yet in place
/// ([`Output::stage`]), for a command that writes several.
pub fn simulate_staged(
    scenario: &Scenario,
    kind: ControllerKind,
    out: &Output,
    stop: &AtomicBool,
) -> Result<(Run, Staged), SimError> {
    let controller = scenario.controller_for(kind)?;
    Ok(out.stage(|w| {
        let mut sink = Stoppable {
            inner: CsvSink::new(w),
            stop,
        };
        fly_any(scenario, controller, &mut sink)
    })?)
}

/// Flies `scenario` with a controller already built; the loop is
/// monomorphised per controller, with no dispatch per step.
pub fn fly_any<S: Sink>(
    scenario: &Scenario,
    controller: AnyController,
    sink: &mut S,
) -> Result<Run, S::Error> {
    controller.run(Flight { scenario, sink })
}

/// A flight of `scenario` into `sink`, waiting for its controller.
struct Flight<'a, S> {
    scenario: &'a Scenario,
    sink: &'a mut S,
}

impl<S: Sink> ControllerTask<f64> for Flight<'_, S> {
    type Output = Result<Run, S::Error>;
    fn run<C: Controller<f64>>(self, kind: ControllerKind, controller: C) -> Self::Output {
        fly(self.scenario, kind, controller, self.sink)
    }
}

/// The scenario's disturbance, remembering the last value it gave. The
/// runner asks for Δ(t) at each step's start, for the trace, and the first
/// RK4 stage asks again; the last stage's Δ(t + h) is the next step's
/// Δ(t) whenever t + h and the next (k + 1)·dt are the same number (68 %
/// of the steps at 1 kHz). The values are the ones evaluated, bit for bit.
pub struct Remembered<'a, D> {
    base: &'a D,
    /// The time of the last value (NaN before the first).
    when: Cell<f64>,
    value: Cell<Lumped<f64>>,
}

impl<'a, D: Disturbance<f64>> Remembered<'a, D> {
    /// `base`, remembering nothing yet.
    pub fn new(base: &'a D) -> Self {
        Self {
            base,
            when: Cell::new(f64::NAN),
            value: Cell::new(Lumped::zero()),
        }
    }
}

impl<D: Disturbance<f64>> Disturbance<f64> for Remembered<'_, D> {
    fn delta(&self, t: f64) -> Lumped<f64> {
        if t == self.when.get() {
            return self.value.get();
        }
        let value = self.base.delta(t);
        self.when.set(t);
        self.value.set(value);
        value
    }
}

/// The scenario's disturbance plus a wind term held over the control period.
struct WithWind<'a, D> {
    base: &'a D,
    wind: Lumped<f64>,
}

impl<D: Disturbance<f64>> Disturbance<f64> for WithWind<'_, D> {
    fn delta(&self, t: f64) -> Lumped<f64> {
        let d = self.base.delta(t);
        Lumped {
            att: d.att + self.wind.att,
            pos: d.pos + self.wind.pos,
        }
    }
}

/// When the two loops run: the position step every `position_every` ticks
/// of the control period, the attitude step every `attitude_every` ticks,
/// each with its own period, their outputs held in between (zero-order
/// hold). Both every tick is the one-rate [`Controller::step`].
struct Loops {
    position_every: usize,
    attitude_every: usize,
    dt_position: f64,
    dt_attitude: f64,
    /// Ticks until the next position and attitude steps.
    position_in: usize,
    attitude_in: usize,
    setpoint: AttitudeSetpoint<f64>,
    output: ControlOutput<f64>,
}

impl Loops {
    /// The schedule of `scenario` for a control period `dt`.
    fn new(scenario: &Scenario, dt: f64) -> Self {
        let weight = scenario.vehicle.params.weight();
        Self {
            position_every: scenario.position_every,
            attitude_every: scenario.attitude_every,
            dt_position: dt * scenario.position_every as f64,
            dt_attitude: dt * scenario.attitude_every as f64,
            position_in: 0,
            attitude_in: 0,
            setpoint: AttitudeSetpoint::safe(weight, 0.0),
            output: ControlOutput::safe(weight),
        }
    }

    /// The output for this tick.
    #[inline(always)]
    fn tick<C: Controller<f64>>(
        &mut self,
        controller: &mut C,
        m: &Measurement<f64>,
        reference: &quadsmc_core::Reference<f64>,
        dt: f64,
    ) -> ControlOutput<f64> {
        if self.position_every == 1 && self.attitude_every == 1 {
            return controller.step(m, reference, dt);
        }
        if self.position_in == 0 {
            self.setpoint = controller.position_step(m, reference, self.dt_position);
            self.position_in = self.position_every;
        }
        if self.attitude_in == 0 {
            self.output = controller.attitude_step(m, &self.setpoint, self.dt_attitude);
            self.attitude_in = self.attitude_every;
        }
        self.position_in -= 1;
        self.attitude_in -= 1;
        self.output
    }
}

/// Flies `scenario` with `controller`: every control step feeds the
/// metrics, every `log_every`-th step's row goes to `sink` (none are made
/// when it wants none), and every [`PROCEED_EVERY`] steps the sink is asked
/// whether to go on. A sink error stops the run and is returned.
pub fn fly<C: Controller<f64>, S: Sink>(
    scenario: &Scenario,
    kind: ControllerKind,
    mut controller: C,
    sink: &mut S,
) -> Result<Run, S::Error> {
    let dt = 1.0 / scenario.control_rate;
    let steps = (scenario.duration * scenario.control_rate).round() as usize;
    let mut loops = Loops::new(scenario, dt);
    let names = controller.estimate_names();
    let logging = sink.wants_rows();
    // The logged steps are counted rather than found by k % log_every: a
    // 64-bit division per step (and a panic for a log_every of 0).
    let log_every = scenario.log_every.max(1);
    let mut next_log = 0;
    let headers = headers(names);
    let mut row = Vec::with_capacity(headers.len());
    let mut rows = 0;
    sink.begin(&headers)?;
    let mut metrics = Metrics::new(
        &scenario.metrics,
        scenario.plant().weight(),
        scenario.control_rate,
    );
    let mut status = Status::Completed;
    let mut end = None;
    // A validated scenario always has a body (see `Body::new`).
    let Some(mut body) = Body::new(scenario) else {
        sink.finish()?;
        let status = Status::Diverged {
            t: 0.0,
            reason: DivergenceReason::NotFinite,
        };
        return Ok(Run {
            controller: kind,
            status,
            summary: metrics.finish(status, None, &[]),
            final_estimates: Vec::new(),
            rows,
        });
    };
    let mut wind = scenario
        .wind
        .map(|w| Wind::new(w.mean, w.gust, w.turbulence, scenario.seed));
    let mut sensors = scenario.sensors.map(|s| Sensors::new(s, scenario.seed));
    let disturbance = Remembered::new(&scenario.disturbance);

    for k in 0..=steps {
        if k % PROCEED_EVERY == 0 {
            sink.proceed()?;
        }
        let t = k as f64 * dt;
        let reference = scenario.trajectory.reference(t);
        let state = body.euler_state();
        let pos_error = (state.pos - reference.pos).norm();
        if let Some(reason) = divergence(&state, pos_error, scenario.position_error_max) {
            status = Status::Diverged { t, reason };
            break;
        }
        let measured = match sensors.as_mut() {
            Some(sensors) => Measurement::from_state(&sensors.measure(&state)),
            None => Measurement::from_state(&state),
        };
        let out = loops.tick(&mut controller, &measured, &reference, dt);
        body.actuate(&scenario.faults, t, &out.inputs);
        if let Some(saturation) = body.saturation() {
            controller.set_actuator_saturation(saturation);
        }
        let rotors = body.rotors();
        let wind_delta = wind
            .as_mut()
            .map(|w| drag_disturbance(scenario.plant(), &w.step(dt)));
        let delta_t = disturbance.delta(t);

        let cos_tilt = state.att.x.cos() * state.att.y.cos();
        metrics.sample(&Sample {
            t,
            pos_error,
            att_error: (state.att - out.attitude_ref).into(),
            inputs: out.inputs.into(),
            tilt: cos_tilt.clamp(-1.0, 1.0).acos(),
            rotor_limited: rotors.limited,
            safe_output: out.limits.invalid_input,
        });
        end = Some(t);
        if logging && k == next_log {
            next_log = next_log.saturating_add(log_every);
            let mut delta = delta_t;
            if let Some(w) = &wind_delta {
                delta.att += w.att;
                delta.pos += w.pos;
            }
            let logged = Logged {
                t,
                state: &state,
                reference: &reference,
                out: &out,
                rotors: &rotors,
                delta,
            };
            fill_row(&mut row, &logged, controller.estimates().as_slice());
            sink.row(&row)?;
            rows += 1;
        }
        if k == steps {
            break;
        }
        match wind_delta {
            Some(wind) => body.advance(
                &WithWind {
                    base: &disturbance,
                    wind,
                },
                t,
                dt,
                scenario.substeps,
            ),
            None => body.advance(&disturbance, t, dt, scenario.substeps),
        }
    }
    sink.finish()?;
    let final_estimates: Vec<(&'static str, f64)> = names
        .iter()
        .copied()
        .zip(controller.estimates().as_slice().iter().copied())
        .collect();
    Ok(Run {
        controller: kind,
        status,
        summary: metrics.finish(status, end, &final_estimates),
        final_estimates,
        rows,
    })
}

/// Whether the state, at position error ‖ξ − ξ_d‖ = `pos_error`, has left
/// the domain where the run means anything.
fn divergence(
    state: &quadsmc_core::State<f64>,
    pos_error: f64,
    error_max: f64,
) -> Option<DivergenceReason> {
    if !state.is_finite() {
        Some(DivergenceReason::NotFinite)
    } else if state.att.x.abs() >= FRAC_PI_2 || state.att.y.abs() >= FRAC_PI_2 {
        Some(DivergenceReason::AttitudePast90)
    } else if pos_error > error_max {
        Some(DivergenceReason::PositionErrorBound)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts its evaluations; Δ = t on every channel.
    struct Counting(Cell<usize>);

    impl Disturbance<f64> for Counting {
        fn delta(&self, t: f64) -> Lumped<f64> {
            self.0.set(self.0.get() + 1);
            Lumped {
                att: nalgebra::Vector3::repeat(t),
                pos: nalgebra::Vector3::repeat(t),
            }
        }
    }

    #[test]
    fn remembered_evaluates_each_new_time_once_and_returns_its_value() {
        let base = Counting(Cell::new(0));
        let d = Remembered::new(&base);
        for t in [0.0, 0.0, 0.5, 0.5, 1.0, 1.0, 0.0] {
            assert_eq!(d.delta(t).pos.x, t);
        }
        assert_eq!(base.0.get(), 4);
    }
}
