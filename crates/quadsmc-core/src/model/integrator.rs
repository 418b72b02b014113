//! Fixed-step fourth-order Runge–Kutta integration, and the closed-loop
//! physics step that holds the inputs over one control period.

use nalgebra::SVector;

use crate::model::actuator::Actuation;
use crate::model::disturbance::Disturbance;
use crate::model::plant::Plant;
use crate::real::{lit, Real};
use crate::state::{Lumped, State};

/// One classical RK4 step of `ẋ = f(t, x)` from `(t, x)` with step `h`:
///
/// ```text
/// k1 = f(t, x),            k2 = f(t + h/2, x + h/2·k1)
/// k3 = f(t + h/2, x + h/2·k2),  k4 = f(t + h, x + h·k3)
/// x⁺ = x + h/6·(k1 + 2k2 + 2k3 + k4)
/// ```
pub fn rk4<T: Real, const N: usize>(
    mut f: impl FnMut(T, &SVector<T, N>) -> SVector<T, N>,
    t: T,
    x: &SVector<T, N>,
    h: T,
) -> SVector<T, N> {
    let half: T = h * lit(0.5);
    let two: T = lit(2.0);
    let sixth: T = h / lit(6.0);
    let k1 = f(t, x);
    let k2 = f(t + half, &(x + k1 * half));
    let k3 = f(t + half, &(x + k2 * half));
    let k4 = f(t + h, &(x + k3 * h));
    x + (k1 + (k2 + k3) * two + k4) * sixth
}

/// Advances the plant over one control period `period` in `substeps` RK4
/// steps, holding the actuation (inputs and Ω) constant — the zero-order
/// hold of a digital controller — while the disturbance varies with time.
/// `substeps = 0` is taken as 1.
pub fn step_plant<T: Real, D: Disturbance<T> + ?Sized>(
    plant: &Plant<T>,
    disturbance: &D,
    actuation: &Actuation<T>,
    t: T,
    state: &State<T>,
    period: T,
    substeps: u32,
) -> State<T> {
    let n = substeps.max(1);
    let h = period / lit(f64::from(n));
    let mut x = state.to_vector();
    let mut time = t;
    for _ in 0..n {
        // RK4 asks for Δ twice at the mid-point: evaluate it once per time.
        let mut memo: Option<(T, Lumped<T>)> = None;
        x = rk4(
            |tau, xi| {
                let delta = match memo {
                    Some((when, d)) if when == tau => d,
                    _ => {
                        let d = disturbance.delta(tau);
                        memo = Some((tau, d));
                        d
                    }
                };
                plant.derivative(
                    &State::from_vector(xi),
                    &actuation.inputs,
                    actuation.omega_r,
                    &delta,
                )
            },
            time,
            &x,
            h,
        );
        time += h;
    }
    State::from_vector(&x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    fn decay_error(h: f64) -> f64 {
        let mut x = Vector1::new(1.0);
        let n = (1.0 / h).round() as usize;
        for k in 0..n {
            x = rk4(|_, x| -x, k as f64 * h, &x, h);
        }
        (x.x - (-1.0f64).exp()).abs()
    }

    #[test]
    fn rk4_is_fourth_order_on_exponential_decay() {
        let (coarse, fine) = (decay_error(0.1), decay_error(0.05));
        assert!(coarse < 1e-6);
        let order = (coarse / fine).log2();
        assert!((order - 4.0).abs() < 0.1, "observed order {order}");
    }

    #[test]
    fn rk4_integrates_time_dependent_fields_exactly_for_cubics() {
        // ẋ = 3t², exact for RK4 (Simpson's rule).
        let x = rk4(
            |t, _| Vector1::new(3.0 * t * t),
            1.0,
            &Vector1::new(1.0),
            0.5,
        );
        assert!((x.x - 1.5f64.powi(3)).abs() < 1e-14);
    }
}
