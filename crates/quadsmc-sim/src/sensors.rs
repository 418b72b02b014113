//! The sensors' model: what the controller measures of the true state.

use quadsmc_core::{Pcg32, State};

use crate::scenario::SensorSpec;

/// What the controller measures: the true state plus Gaussian noise
/// (seeded, per component), delayed by `delay_steps` control periods
/// through a ring buffer allocated once, before the loop. Until `k`
/// samples exist the oldest available one (the first measurement) is
/// returned.
#[derive(Clone, Debug)]
pub struct Sensors {
    spec: SensorSpec,
    rng: Pcg32,
    ring: Vec<State<f64>>,
    head: usize,
    filled: usize,
}

impl Sensors {
    /// Sensors for `spec`, seeded by `seed`.
    pub fn new(spec: SensorSpec, seed: u64) -> Self {
        Self {
            spec,
            rng: Pcg32::new(seed, 0x5345_4e53), // "SENS"
            ring: vec![State::zero(); spec.delay_steps + 1],
            head: 0,
            filled: 0,
        }
    }

    /// Samples the true state now and returns the measurement the
    /// controller sees now (the sample of `delay_steps` calls ago).
    pub fn measure(&mut self, truth: &State<f64>) -> State<f64> {
        let s = self.spec;
        let rng = &mut self.rng;
        let mut noisy = |v: &nalgebra::Vector3<f64>, std: f64| {
            if std > 0.0 {
                v.map(|x| x + std * rng.gaussian::<f64>())
            } else {
                *v
            }
        };
        let sample = State {
            pos: noisy(&truth.pos, s.position_std),
            att: noisy(&truth.att, s.attitude_std),
            vel: noisy(&truth.vel, s.velocity_std),
            rate: noisy(&truth.rate, s.rates_std),
        };
        let n = self.ring.len();
        if self.filled == 0 {
            self.ring.iter_mut().for_each(|slot| *slot = sample);
        }
        if let Some(slot) = self.ring.get_mut(self.head) {
            *slot = sample;
        }
        self.filled = (self.filled + 1).min(n);
        self.head = (self.head + 1) % n;
        // The slot after the newest is the oldest: written n − 1 = k calls ago.
        self.ring.get(self.head % n).copied().unwrap_or(sample)
    }
}
