//! The metrics of [`crate::record`] computed online: each accumulator
//! takes the samples one at a time, in time order, with state that does
//! not grow with the run, and gives the same number, bit for bit, as its
//! slice function on the whole record (same operations in the same order);
//! and [`Lost`], the test that calls a flight lost. The chattering index
//! has its own module, [`crate::chattering`].

/// [`crate::record::rms_between`] over the samples with t0 ≤ t ≤ t1.
#[derive(Clone, Copy, Debug)]
pub struct Rms {
    t0: f64,
    t1: f64,
    sum_of_squares: f64,
    count: usize,
}

impl Rms {
    /// The RMS over t0 ≤ t ≤ t1 (t1 = ∞ for [`crate::record::rms_after`]).
    pub fn between(t0: f64, t1: f64) -> Self {
        Self {
            t0,
            t1,
            sum_of_squares: 0.0,
            count: 0,
        }
    }

    /// Takes the sample x at t.
    pub fn push(&mut self, t: f64, x: f64) {
        if self.t0 <= t && t <= self.t1 {
            self.sum_of_squares += x * x;
            self.count += 1;
        }
    }

    /// √(Σx²/n), or `None` when no sample fell in the window.
    pub fn value(&self) -> Option<f64> {
        (self.count > 0).then(|| (self.sum_of_squares / self.count as f64).sqrt())
    }
}

/// [`crate::record::max_abs_after`]: the largest |x| over t ≥ t0.
#[derive(Clone, Copy, Debug)]
pub struct MaxAbs {
    t0: f64,
    most: Option<f64>,
}

impl MaxAbs {
    /// The largest |x| over t ≥ t0.
    pub fn after(t0: f64) -> Self {
        Self { t0, most: None }
    }

    /// Takes the sample x at t.
    pub fn push(&mut self, t: f64, x: f64) {
        if t >= self.t0 {
            self.most = Some(self.most.map_or(x.abs(), |m| m.max(x.abs())));
        }
    }

    /// The maximum, or `None` when no sample fell in the window.
    pub fn value(&self) -> Option<f64> {
        self.most
    }
}

/// [`crate::record::settling_time`] and its relative form: the time of the
/// first sample after the last one outside the band.
#[derive(Clone, Copy, Debug)]
pub struct Settling {
    band: Band,
    /// The first sample time of the current stretch inside the band.
    entered: Option<f64>,
}

/// The band of a [`Settling`].
#[derive(Clone, Copy, Debug)]
enum Band {
    /// |e| ≤ this.
    Absolute(f64),
    /// |e| ≤ this fraction of |e\[0\]|, fixed at the first sample.
    Relative(f64),
}

impl Settling {
    /// Settling into |e| ≤ `band`.
    pub fn within(band: f64) -> Self {
        Self {
            band: Band::Absolute(band),
            entered: None,
        }
    }

    /// Settling into |e| ≤ `fraction`·|e\[0\]|.
    pub fn within_fraction(fraction: f64) -> Self {
        Self {
            band: Band::Relative(fraction),
            entered: None,
        }
    }

    /// Takes the sample e at t. A NaN is outside the band.
    pub fn push(&mut self, t: f64, e: f64) {
        let band = match self.band {
            Band::Absolute(b) => b,
            Band::Relative(fraction) => {
                let b = fraction * e.abs();
                self.band = Band::Absolute(b);
                b
            }
        };
        if e.abs() <= band {
            self.entered.get_or_insert(t);
        } else {
            self.entered = None;
        }
    }

    /// The settling time, or `None` when the last sample is outside the
    /// band (or there was none).
    pub fn value(&self) -> Option<f64> {
        self.entered
    }
}

/// [`crate::record::overshoot`]: the largest excursion past zero, opposite
/// to the sign of the first non-zero sample, from the first crossing on.
#[derive(Clone, Copy, Debug, Default)]
pub struct Overshoot {
    /// The initial sign (0 until a non-zero sample).
    sign: f64,
    crossed: bool,
    most: f64,
}

impl Overshoot {
    /// Takes the next sample.
    pub fn push(&mut self, x: f64) {
        if self.sign == 0.0 && x != 0.0 {
            self.sign = x.signum();
        }
        if !self.crossed && self.sign * x < 0.0 {
            self.crossed = true;
        }
        if self.crossed {
            self.most = self.most.max(-self.sign * x);
        }
    }

    /// The overshoot (0.0 without a crossing).
    pub fn value(&self) -> f64 {
        self.most
    }
}

/// [`crate::record::total_variation_rate`] over the samples with t ≥ t0:
/// Σ|u\[k+1\] − u\[k\]| over the time between the first and the last.
#[derive(Clone, Copy, Debug)]
pub struct TotalVariation {
    t0: f64,
    /// The first sample time in the window and the last sample.
    first_t: Option<f64>,
    last: (f64, f64),
    variation: f64,
}

impl TotalVariation {
    /// The rate over t ≥ t0.
    pub fn after(t0: f64) -> Self {
        Self {
            t0,
            first_t: None,
            last: (f64::NAN, f64::NAN),
            variation: 0.0,
        }
    }

    /// Takes the sample u at t.
    pub fn push(&mut self, t: f64, u: f64) {
        if t < self.t0 {
            return;
        }
        if self.first_t.is_none() {
            self.first_t = Some(t);
        } else {
            self.variation += (u - self.last.1).abs();
        }
        self.last = (t, u);
    }

    /// The rate, or `None` for fewer than 2 samples or no time between them.
    pub fn value(&self) -> Option<f64> {
        let duration = self.last.0 - self.first_t?;
        (duration > 0.0).then(|| self.variation / duration)
    }
}

/// [`crate::record::integral_of_square`]: ∫ u² dt by the trapezoid rule.
#[derive(Clone, Copy, Debug, Default)]
pub struct IntegralOfSquare {
    last: Option<(f64, f64)>,
    integral: f64,
}

impl IntegralOfSquare {
    /// Takes the sample u at t.
    pub fn push(&mut self, t: f64, u: f64) {
        if let Some((t_before, u_before)) = self.last {
            self.integral += (t - t_before) * (u_before * u_before + u * u) / 2.0;
        }
        self.last = Some((t, u));
    }

    /// The integral (0.0 for fewer than 2 samples).
    pub fn value(&self) -> f64 {
        self.integral
    }
}

/// When a flight is lost: the first t ≥ t0 at which x has stayed above
/// `bound` for `hold` seconds without a break (x the position error, a
/// break a sample at or below the bound, or NaN).
#[derive(Clone, Copy, Debug)]
pub struct Lost {
    t0: f64,
    bound: f64,
    hold: f64,
    /// When the current stretch above the bound began.
    above_since: Option<f64>,
    at: Option<f64>,
}

impl Lost {
    /// Lost once x stays above `bound` for `hold` s after `t0`.
    pub fn after(t0: f64, bound: f64, hold: f64) -> Self {
        Self {
            t0,
            bound,
            hold,
            above_since: None,
            at: None,
        }
    }

    /// Takes the sample x at t.
    pub fn push(&mut self, t: f64, x: f64) {
        if self.at.is_some() || t < self.t0 {
            return;
        }
        if x > self.bound {
            let since = *self.above_since.get_or_insert(t);
            if t - since >= self.hold {
                self.at = Some(t);
            }
        } else {
            self.above_since = None;
        }
    }

    /// When the flight was lost, if it was.
    pub fn value(&self) -> Option<f64> {
        self.at
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::record;

    #[test]
    fn lost_needs_the_whole_hold_above_the_bound_after_t0() {
        let run = |samples: &[(f64, f64)]| {
            let mut lost = Lost::after(5.0, 2.0, 1.0);
            for (t, x) in samples {
                lost.push(*t, *x);
            }
            lost.value()
        };
        // Far off before t0 only: not lost.
        let early: Vec<(f64, f64)> = (0..50).map(|k| (k as f64 * 0.1, 9.0)).collect();
        assert_eq!(run(&early), None);
        // Above from 6 s on: lost at 7 s.
        let away: Vec<(f64, f64)> = (0..100)
            .map(|k| (k as f64 * 0.1, if k >= 60 { 3.0 } else { 1.0 }))
            .collect();
        assert!(run(&away).is_some_and(|t| (t - 7.0).abs() < 1e-9));
        // Back below for one sample each 0.5 s: never lost.
        let back: Vec<(f64, f64)> = (0..200)
            .map(|k| (k as f64 * 0.1, if k % 5 == 0 { 1.0 } else { 3.0 }))
            .collect();
        assert_eq!(run(&back), None);
    }

    /// A signal with a transient, zero crossings, a late excursion past
    /// the band and a NaN-free tail, on non-uniform times.
    fn record() -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..3000)
            .map(|k| k as f64 * 0.01 + (k as f64).sqrt() * 1e-4)
            .collect();
        let x = t
            .iter()
            .map(|tk| {
                let late_kick = if (18.0..18.3).contains(tk) { 0.3 } else { 0.0 };
                2.0 * (-tk / 3.0).exp() * (2.0 * tk).cos() + late_kick
            })
            .collect();
        (t, x)
    }

    #[test]
    fn online_equals_the_slice_definitions_bit_for_bit() {
        let (t, x) = record();
        let mut rms = Rms::between(5.0, f64::INFINITY);
        let mut window = Rms::between(2.0, 9.0);
        let mut max = MaxAbs::after(5.0);
        let mut settle = Settling::within(0.05);
        let mut settle_relative = Settling::within_fraction(0.05);
        let mut overshoot = Overshoot::default();
        let mut tv = TotalVariation::after(5.0);
        let mut energy = IntegralOfSquare::default();
        for (tk, xk) in t.iter().zip(&x) {
            rms.push(*tk, *xk);
            window.push(*tk, *xk);
            max.push(*tk, *xk);
            settle.push(*tk, *xk);
            settle_relative.push(*tk, *xk);
            overshoot.push(*xk);
            tv.push(*tk, *xk);
            energy.push(*tk, *xk);
        }
        let k0 = t.partition_point(|v| *v < 5.0);
        assert_eq!(rms.value(), record::rms_after(&t, &x, 5.0));
        assert_eq!(window.value(), record::rms_between(&t, &x, 2.0, 9.0));
        assert_eq!(max.value(), record::max_abs_after(&t, &x, 5.0));
        assert_eq!(settle.value(), record::settling_time(&t, &x, 0.05));
        assert!(settle.value().is_some_and(|s| s > 18.0));
        assert_eq!(
            settle_relative.value(),
            record::settling_time_relative(&t, &x, 0.05)
        );
        assert_eq!(overshoot.value(), record::overshoot(&x));
        assert!(overshoot.value() > 0.1);
        assert_eq!(tv.value(), record::total_variation_rate(&t[k0..], &x[k0..]));
        assert_eq!(energy.value(), record::integral_of_square(&t, &x));
    }

    #[test]
    fn empty_windows_are_none_and_unsettled_ends_are_none() {
        let mut rms = Rms::between(5.0, f64::INFINITY);
        let mut max = MaxAbs::after(5.0);
        let mut tv = TotalVariation::after(5.0);
        let mut settle = Settling::within(0.05);
        for (t, x) in [(0.0, 1.0), (1.0, 0.0), (2.0, 1.0)] {
            rms.push(t, x);
            max.push(t, x);
            tv.push(t, x);
            settle.push(t, x);
        }
        assert_eq!(rms.value(), None);
        assert_eq!(max.value(), None);
        assert_eq!(tv.value(), None);
        assert_eq!(settle.value(), None);
        let mut one = TotalVariation::after(0.0);
        one.push(0.0, 1.0);
        assert_eq!(one.value(), None);
        settle.push(3.0, f64::NAN);
        assert_eq!(settle.value(), None);
        settle.push(4.0, 0.0);
        assert_eq!(settle.value(), Some(4.0));
    }
}
