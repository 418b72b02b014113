//! PX4's body-rate controller (`mc_rate_control`, `RateControl::update`
//! and `RateControl::updateIntegral` in
//! `src/modules/mc_rate_control/RateControl/RateControl.cpp`):
//!
//! ```text
//! e_ω = ω_sp − ω
//! u = K_P ⊙ e_ω + i_ω − K_D ⊙ ω̇ + K_FF ⊙ ω_sp     (D on the measured angular acceleration)
//! integrator, per axis, after the output:
//!     e = min(e, 0) if the allocator saturated the axis positively last time,
//!         max(e, 0) if negatively
//!     f = max(0, 1 − (e/400°/s)²)                  (less I for large errors)
//!     i_ω ← clamp(i_ω + f·K_I·e·dt, ±MC_*_INT_LIM)
//! ```
//!
//! u is PX4's normalized torque setpoint; [`crate::control::px4`] maps it
//! to the vehicle's torques.

use nalgebra::Vector3;

use crate::control::px4::derivative::Derivative;
use crate::control::px4::gains::Px4Gains;
use crate::real::{lit, Real};
use crate::select;

/// The rate loop's gains, prepared once from [`Px4Gains`], each
/// (roll, pitch, yaw).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateGains<T: Real> {
    /// K_P = MC_*RATE_P.
    pub p: Vector3<T>,
    /// K_I = MC_*RATE_I.
    pub i: Vector3<T>,
    /// K_D = MC_*RATE_D.
    pub d: Vector3<T>,
    /// K_FF = MC_*RATE_FF.
    pub ff: Vector3<T>,
    /// MC_RR_INT_LIM, MC_PR_INT_LIM, MC_YR_INT_LIM.
    pub int_lim: Vector3<T>,
}

impl<T: Real> RateGains<T> {
    /// From PX4's parameters.
    pub fn new(g: &Px4Gains<T>) -> Self {
        Self {
            p: Vector3::new(g.mc_rollrate_p, g.mc_pitchrate_p, g.mc_yawrate_p),
            i: Vector3::new(g.mc_rollrate_i, g.mc_pitchrate_i, g.mc_yawrate_i),
            d: Vector3::new(g.mc_rollrate_d, g.mc_pitchrate_d, g.mc_yawrate_d),
            ff: Vector3::new(g.mc_rollrate_ff, g.mc_pitchrate_ff, g.mc_yawrate_ff),
            int_lim: Vector3::new(g.mc_rr_int_lim, g.mc_pr_int_lim, g.mc_yr_int_lim),
        }
    }
}

/// Which way the allocator saturated each axis of the last output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Saturation {
    /// It could give no more positive torque.
    pub positive: [bool; 3],
    /// It could give no more negative torque.
    pub negative: [bool; 3],
}

/// The rate controller's state: the integrator i_ω (normalized torque)
/// and the angular acceleration's filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateControl<T: Real> {
    int: Vector3<T>,
    acc: Derivative<T>,
}

impl<T: Real> RateControl<T> {
    /// A controller at rest, its angular acceleration low-passed at
    /// `dgyro_cutoff` (Hz).
    pub fn new(dgyro_cutoff: T) -> Self {
        Self {
            int: Vector3::zeros(),
            acc: Derivative::new(dgyro_cutoff),
        }
    }

    /// The integrator i_ω.
    pub fn integrator(&self) -> Vector3<T> {
        self.int
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.int = Vector3::zeros();
        self.acc.reset();
    }

    /// The normalized torque u for the body rates `rate` toward `rate_sp`
    /// (rad/s) in a step of `dt` (s); then the integrator, stopped in the
    /// directions `saturation` reports.
    pub fn update(
        &mut self,
        k: &RateGains<T>,
        rate: &Vector3<T>,
        rate_sp: &Vector3<T>,
        dt: T,
        saturation: &Saturation,
    ) -> Vector3<T> {
        let error = rate_sp - rate;
        let acc = self.acc.update(rate, dt);
        let u = k.p.component_mul(&error) + self.int - k.d.component_mul(&acc)
            + k.ff.component_mul(rate_sp);
        let [px, py, pz] = saturation.positive;
        let [nx, ny, nz] = saturation.negative;
        let i = &self.int;
        self.int = Vector3::new(
            integrate(i.x, error.x, px, nx, k.i.x, k.int_lim.x, dt),
            integrate(i.y, error.y, py, ny, k.i.y, k.int_lim.y, dt),
            integrate(i.z, error.z, pz, nz, k.i.z, k.int_lim.z, dt),
        );
        u
    }
}

/// One axis of the integrator: `int` after the error `e`, stopped in a
/// saturated direction, its gain `k_i` lowered for large errors, held to
/// ±`limit`; kept as it is when the result is not finite.
#[inline(always)]
fn integrate<T: Real>(int: T, e: T, positive: bool, negative: bool, k_i: T, limit: T, dt: T) -> T {
    let mut e = e;
    if positive {
        e = select::min(e, T::zero());
    }
    if negative {
        e = select::max(e, T::zero());
    }
    let x = e * lit::<T>(1.0 / 400.0_f64.to_radians());
    let factor = select::max(T::zero(), T::one() - x * x);
    let next = int + factor * k_i * e * dt;
    if next.is_finite() {
        select::clamp(next, -limit, limit)
    } else {
        int
    }
}
