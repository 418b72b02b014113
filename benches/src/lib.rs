//! Inputs for the benchmarks: states and references drawn from a real run of
//! the paper's scenario, so the timed code sees the values it sees in flight.

use quadsmc_core::{Measurement, Real, Reference, State, Trajectory};
use quadsmc_sim::{simulate_traced, ControllerKind, Scenario};

/// One recorded control-step input.
#[derive(Clone, Copy, Debug)]
pub struct StepInput<T: Real> {
    /// The state of the paper's model.
    pub state: State<T>,
    /// The controller's exact measurement of it.
    pub measurement: Measurement<T>,
    /// Reference at `t`.
    pub reference: Reference<T>,
}

/// `count` inputs spread evenly over the paper scenario flown by PC
/// (deterministic: the scenario has no random part), converted to `T`.
pub fn paper_inputs<T: Real>(count: usize) -> Vec<StepInput<T>> {
    let Ok(scenario) = Scenario::load("paper") else {
        return Vec::new();
    };
    let Ok((_, trace)) = simulate_traced(&scenario, ControllerKind::Pc) else {
        return Vec::new();
    };
    let names = [
        "x",
        "y",
        "z",
        "phi",
        "theta",
        "psi",
        "vx",
        "vy",
        "vz",
        "phi_dot",
        "theta_dot",
        "psi_dot",
    ];
    let columns: Vec<Vec<f64>> = names.iter().filter_map(|n| trace.column(n)).collect();
    let times = trace.column("t").unwrap_or_default();
    let stride = (times.len() / count.max(1)).max(1);
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    (0..times.len())
        .step_by(stride)
        .take(count)
        .map(|row| {
            let v: Vec<T> = columns
                .iter()
                .map(|col| c(col.get(row).copied().unwrap_or(0.0)))
                .collect();
            let state = State::from_vector(&nalgebra::SVector::<T, 12>::from_iterator(v));
            let t = times.get(row).copied().unwrap_or(0.0);
            let r = scenario.trajectory.reference(t);
            let v3 = |v: nalgebra::Vector3<f64>| v.map(c);
            StepInput {
                state,
                measurement: Measurement::from_state(&state),
                reference: Reference {
                    pos: v3(r.pos),
                    vel: v3(r.vel),
                    acc: v3(r.acc),
                    jerk: v3(r.jerk),
                    snap: v3(r.snap),
                    yaw: c(r.yaw),
                    yaw_rate: c(r.yaw_rate),
                    yaw_acc: c(r.yaw_acc),
                },
            }
        })
        .collect()
}

/// `inputs` measured as a flight stack's estimator gives them: the
/// attitude's quaternion with its angles and the body rates
/// ([`Measurement::from_quaternion`]), so that each controller reads the
/// form it works in.
pub fn with_quaternion<T: Real>(inputs: &[StepInput<T>]) -> Vec<StepInput<T>> {
    inputs
        .iter()
        .map(|x| {
            let m = &x.measurement;
            let q = quadsmc_core::control::rotation::quaternion_from_euler(&m.att);
            StepInput {
                measurement: Measurement::from_quaternion(m.pos, m.vel, &q, m.body_rates),
                ..*x
            }
        })
        .collect()
}

/// A function that returns the items of `items` in turn, round and round,
/// without a division per call: a `k % len` per iteration cost more than a
/// third of the PC step it was timing. `None` only for an empty slice.
pub fn cycle<'a, T>(items: &'a [T]) -> impl FnMut() -> Option<&'a T> + 'a {
    let mut k = 0;
    move || {
        let item = items.get(k);
        k += 1;
        if k >= items.len() {
            k = 0;
        }
        item
    }
}

/// The profiling loops' round count: `QUADSMC_PROFILE_ROUNDS`, else `default`.
pub fn profile_rounds(default: usize) -> usize {
    std::env::var("QUADSMC_PROFILE_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// (fastest, median) of timing samples; NaN for none.
pub fn fastest_and_median(mut samples: Vec<f64>) -> (f64, f64) {
    samples.sort_by(f64::total_cmp);
    let fastest = samples.first().copied().unwrap_or(f64::NAN);
    let median = samples.get(samples.len() / 2).copied().unwrap_or(f64::NAN);
    (fastest, median)
}
