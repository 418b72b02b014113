//! The low-passed derivative PX4 feeds its D terms with: the velocity
//! controller's D acts on the estimator's acceleration (`_vel_dot`,
//! the velocity's derivative low-passed at `MPC_VELD_LP`, 5 Hz by
//! default), the rate controller's on the angular acceleration (the gyro's
//! derivative low-passed at `IMU_DGYRO_CUTOFF`, 30 Hz by default). Our
//! measurement carries neither, so the controller forms them the same way
//! from the velocity and the body rates it is given.

use nalgebra::Vector3;

use crate::math;
use crate::real::{lit, Real};

/// ẏ of a sampled vector y, low-passed to the cutoff f_c (Hz):
///
/// ```text
/// d_k = (y_k − y_{k−1})/dt,   α = 1 − e^{−2π·f_c·dt},   ẏ_k = ẏ_{k−1} + α·(d_k − ẏ_{k−1})
/// ```
///
/// (f_c = 0 leaves the difference unfiltered, as PX4's "0 disables the
/// filter"). The first sample after construction or a reset gives 0; α
/// and 1/dt are computed again only when dt changes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derivative<T: Real> {
    cutoff_hz: T,
    /// The dt that `alpha` and `inv_dt` are of (0: none yet).
    dt: T,
    alpha: T,
    inv_dt: T,
    last: Vector3<T>,
    value: Vector3<T>,
    started: bool,
}

impl<T: Real> Derivative<T> {
    /// A derivative low-passed at `cutoff_hz` ≥ 0.
    pub fn new(cutoff_hz: T) -> Self {
        Self {
            cutoff_hz,
            dt: T::zero(),
            alpha: T::one(),
            inv_dt: T::zero(),
            last: Vector3::zeros(),
            value: Vector3::zeros(),
            started: false,
        }
    }

    /// The derivative after the sample `y` taken `dt` (s, > 0) after the
    /// last one.
    pub fn update(&mut self, y: &Vector3<T>, dt: T) -> Vector3<T> {
        if dt != self.dt {
            self.dt = dt;
            self.inv_dt = T::one() / dt;
            self.alpha = if self.cutoff_hz > T::zero() {
                T::one() - math::exp(-(lit::<T>(core::f64::consts::TAU) * self.cutoff_hz * dt))
            } else {
                T::one()
            };
        }
        if self.started {
            let raw = (y - self.last) * self.inv_dt;
            self.value += (raw - self.value) * self.alpha;
        }
        self.last = *y;
        self.started = true;
        self.value
    }

    /// The last derivative.
    pub fn value(&self) -> Vector3<T> {
        self.value
    }

    /// Back to the constructed state.
    pub fn reset(&mut self) {
        *self = Self::new(self.cutoff_hz);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_converges_to_its_slope() {
        let mut d = Derivative::new(5.0);
        let dt = 1e-3;
        let mut out = Vector3::zeros();
        for k in 0..5000 {
            let t = k as f64 * dt;
            out = d.update(&Vector3::new(2.0 * t, -t, 0.0), dt);
        }
        assert!((out.x - 2.0).abs() < 1e-9 && (out.y + 1.0).abs() < 1e-9);
        d.reset();
        assert_eq!(d.update(&Vector3::new(5.0, 5.0, 5.0), dt), Vector3::zeros());
    }
}
