//! A minimal closed loop for the core's tests (the simulator crate has the
//! full runner).
#![allow(dead_code)]

use nalgebra::{SVector, Vector3};
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::{
    Actuator, ControlOutput, Controller, Disturbance, Estimates, Measurement, Mixer, Params, Plant,
    Real, Reference, State, Trajectory,
};

/// Table 3's initial state.
pub fn paper_initial_state<T: Real>() -> State<T> {
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    State {
        pos: Vector3::new(c(0.5), c(0.5), c(0.0)),
        att: Vector3::repeat(c(0.05)),
        vel: Vector3::new(c(0.0), c(0.0), c(0.01)),
        rate: Vector3::zeros(),
    }
}

/// One sample of a closed-loop run.
pub struct Sample<T: Real> {
    pub t: T,
    pub state: State<T>,
    pub pos_error: T,
    pub output: ControlOutput<T>,
    /// The controller's estimates after the step.
    pub estimates: Estimates<T>,
}

/// Flies `controller` for `steps` control periods of `dt` with the ideal
/// actuator and one RK4 step per period, calling `visit` after each step.
/// The controller measures the state exactly ([`Measurement::from_state`]).
#[allow(clippy::too_many_arguments)]
pub fn fly<T: Real, C: Controller<T>>(
    params: &Params<T>,
    controller: &mut C,
    trajectory: &impl Trajectory<T>,
    disturbance: &impl Disturbance<T>,
    initial: State<T>,
    dt: T,
    steps: usize,
    mut visit: impl FnMut(&Sample<T>),
) -> State<T> {
    let plant = Plant::new(params);
    let actuator = Actuator::Ideal(Mixer::new(params));
    let mut state = initial;
    let mut t = T::zero();
    for _ in 0..steps {
        let reference = trajectory.reference(t);
        let output = controller.step(&Measurement::from_state(&state), &reference, dt);
        let act = actuator.apply(&output.inputs);
        state = step_plant(&plant, disturbance, &act, t, &state, dt, 1);
        t += dt;
        let pos_error = (state.pos - trajectory.reference(t).pos).norm();
        visit(&Sample {
            t,
            state,
            pos_error,
            output,
            estimates: controller.estimates(),
        });
        if !state.is_finite() {
            break;
        }
    }
    state
}

/// A state from its 12 components in the order of `State::to_vector`.
pub fn state_of<T: Real>(x: &[f64; 12]) -> State<T> {
    State::from_vector(&SVector::<T, 12>::from_fn(|i, _| {
        nalgebra::convert(x.get(i).copied().unwrap_or(0.0))
    }))
}

/// A reference from 12 numbers: position, velocity, acceleration, then
/// yaw, its rate and its acceleration.
pub fn reference_of<T: Real>(x: &[f64; 12]) -> Reference<T> {
    let c = |i: usize| nalgebra::convert::<f64, T>(x.get(i).copied().unwrap_or(0.0));
    let v = |i: usize| Vector3::new(c(i), c(i + 1), c(i + 2));
    Reference {
        pos: v(0),
        vel: v(3),
        acc: v(6),
        jerk: Vector3::zeros(),
        snap: Vector3::zeros(),
        yaw: c(9),
        yaw_rate: c(10),
        yaw_acc: c(11),
    }
}

/// `x` in f64 (NaN if it does not convert).
pub fn to64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}
