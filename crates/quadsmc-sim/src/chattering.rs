//! The chattering index in bounded memory: the share of an input's power
//! above a cut-off frequency, the power above the cut-off estimated by
//! Welch's method and the total power as the variance (Parseval).
//!
//! Definition, for each input channel u sampled at fₛ, over the n samples
//! at or after t0, with segments of L samples that start every H = ⌊L/2⌋
//! samples (50 % overlap) and the periodic Hann window
//! w\[m\] = ½(1 − cos 2πm/L), U = (1/L)·Σ w\[m\]²:
//!
//! - for segment j, X⁽ʲ⁾ₖ = Σₘ w\[m\]·(u\[jH + m\] − ū⁽ʲ⁾)·e^{−2πi·km/L},
//!   ū⁽ʲ⁾ the segment's mean;
//! - its power above the cut-off, on the one-sided bins k = 1, …, ⌊L/2⌋ at
//!   fₖ = k·fₛ/L: P⁽ʲ⁾ = Σ_{fₖ > cutoff} cₖ·|X⁽ʲ⁾ₖ|² / (L²·U), cₖ = 1 for
//!   the Nyquist bin k = L/2 (L even), 2 for the others;
//! - share = mean of P⁽ʲ⁾ over the J segments / σ², σ² the variance of u
//!   over the n samples, clipped to \[0, 1\] (0 when u is constant).
//!
//! Samples after the last whole segment (fewer than H) count in σ² only, as
//! in Welch's method; a record shorter than one segment is the one
//! segment. Memory is L samples per channel whatever the run's length, and
//! one FFT plan serves every whole segment (a record shorter than one
//! segment plans its own length, once). The window keeps the edges of a slow
//! input's segments from leaking power above the cut-off: the whole-record
//! definition used before, [`crate::record::high_frequency_share`], has no
//! window, and its edges alone gave SBC and PC 3.7·10⁻⁴ on the paper's
//! scenario, where this estimate reads 7·10⁻¹¹ and 2·10⁻⁴. docs/metrics.md
//! compares the two.

use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

/// The windowed, segmented high-frequency share of `N` channels.
pub struct SegmentedShare<const N: usize> {
    t0: f64,
    sample_rate_hz: f64,
    cutoff_hz: f64,
    /// L: samples per segment.
    segment: usize,
    /// The FFT of length L, made with the buffers at the first sample in
    /// the window (a run that ends before t0 makes none).
    plan: Option<Arc<dyn Fft<f64>>>,
    /// The Hann window of length L.
    window: Vec<f64>,
    /// The current segment's samples per channel, `filled` of them so far.
    buffers: [Vec<f64>; N],
    filled: usize,
    segments: usize,
    spectrum: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    /// Σⱼ P⁽ʲ⁾ per channel.
    above: [f64; N],
    /// Samples, mean and sum of squared deviations per channel (Welford).
    count: usize,
    mean: [f64; N],
    m2: [f64; N],
}

/// The periodic Hann window of length `n`.
fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|m| 0.5 * (1.0 - (std::f64::consts::TAU * m as f64 / n as f64).cos()))
        .collect()
}

impl<const N: usize> SegmentedShare<N> {
    /// The share above `cutoff_hz` of channels sampled at `sample_rate_hz`,
    /// over t ≥ `t0`, in segments of `segment` samples (at least 4). All
    /// memory and the FFT plan are made once, at the first sample at or
    /// after t0.
    pub fn new(t0: f64, sample_rate_hz: f64, cutoff_hz: f64, segment: usize) -> Self {
        Self {
            t0,
            sample_rate_hz,
            cutoff_hz,
            segment: segment.max(4),
            plan: None,
            window: Vec::new(),
            buffers: std::array::from_fn(|_| Vec::new()),
            filled: 0,
            segments: 0,
            spectrum: Vec::new(),
            scratch: Vec::new(),
            above: [0.0; N],
            count: 0,
            mean: [0.0; N],
            m2: [0.0; N],
        }
    }

    /// The plan, the window and the buffers of one segment.
    fn prepare(&mut self) {
        let l = self.segment;
        let plan = FftPlanner::new().plan_fft_forward(l);
        self.scratch = vec![Complex::default(); plan.get_inplace_scratch_len()];
        self.window = hann(l);
        self.buffers = std::array::from_fn(|_| vec![0.0; l]);
        self.spectrum = vec![Complex::default(); l];
        self.plan = Some(plan);
    }

    /// Takes the channels' samples `u` at time t.
    pub fn push(&mut self, t: f64, u: &[f64; N]) {
        if t < self.t0 {
            return;
        }
        if self.plan.is_none() {
            self.prepare();
        }
        self.count += 1;
        let count = self.count as f64;
        for (((buffer, v), mean), m2) in self
            .buffers
            .iter_mut()
            .zip(u)
            .zip(self.mean.iter_mut())
            .zip(self.m2.iter_mut())
        {
            if let Some(slot) = buffer.get_mut(self.filled) {
                *slot = *v;
            }
            let delta = v - *mean;
            *mean += delta / count;
            *m2 += delta * (v - *mean);
        }
        self.filled += 1;
        if self.filled == self.segment {
            self.end_segment();
        }
    }

    /// Adds the whole segment just filled, and keeps its last L − H samples
    /// as the start of the next one, H samples on.
    fn end_segment(&mut self) {
        let Some(plan) = self.plan.clone() else {
            return;
        };
        let window = std::mem::take(&mut self.window);
        self.add_segment(plan.as_ref(), &window);
        self.window = window;
        self.segments += 1;
        let hop = self.segment / 2;
        for buffer in &mut self.buffers {
            buffer.copy_within(hop.., 0);
        }
        self.filled = self.segment - hop;
    }

    /// Adds the power above the cut-off of the first `filled` buffered
    /// samples of each channel as one segment, windowed by `window` and
    /// transformed by `plan` (both of that length).
    fn add_segment(&mut self, plan: &dyn Fft<f64>, window: &[f64]) {
        let n = self.filled;
        let (fs, cutoff) = (self.sample_rate_hz, self.cutoff_hz);
        if self.scratch.len() < plan.get_inplace_scratch_len() {
            self.scratch
                .resize(plan.get_inplace_scratch_len(), Complex::default());
        }
        let power = window.iter().map(|w| w * w).sum::<f64>() / n as f64;
        let scale = 1.0 / (n as f64 * n as f64 * power);
        for (buffer, above) in self.buffers.iter().zip(self.above.iter_mut()) {
            let samples = buffer.get(..n).unwrap_or(&[]);
            // A constant segment has no power (a mean by summing could
            // differ from it in the last bit and leave noise that would
            // read as chatter).
            if samples.iter().all(|v| Some(v) == samples.first()) {
                continue;
            }
            let mean = samples.iter().sum::<f64>() / n as f64;
            let spectrum = self.spectrum.get_mut(..n).unwrap_or(&mut []);
            for ((bin, v), w) in spectrum.iter_mut().zip(samples).zip(window) {
                *bin = Complex::new(w * (v - mean), 0.0);
            }
            plan.process_with_scratch(spectrum, &mut self.scratch);
            for (k, bin) in spectrum.iter().enumerate().take(n / 2 + 1).skip(1) {
                if k as f64 * fs / n as f64 > cutoff {
                    let c = if 2 * k == n { 1.0 } else { 2.0 };
                    *above += c * bin.norm_sqr() * scale;
                }
            }
        }
    }

    /// The share of each channel, or `None` for fewer than 4 samples in
    /// the window (no spectrum to speak of).
    pub fn finish(mut self) -> Option<[f64; N]> {
        if self.segments == 0 {
            if self.filled < 4 {
                return None;
            }
            // The record is shorter than a segment: it is the one segment.
            let plan = FftPlanner::new().plan_fft_forward(self.filled);
            self.add_segment(plan.as_ref(), &hann(self.filled));
            self.segments = 1;
        }
        let segments = self.segments as f64;
        let count = self.count as f64;
        Some(std::array::from_fn(|c| {
            let variance = self.m2[c] / count;
            if variance > 0.0 {
                (self.above[c] / segments / variance).clamp(0.0, 1.0)
            } else {
                0.0
            }
        }))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn share_of(u: &[f64], rate: f64, segment: usize) -> Option<f64> {
        let mut s = SegmentedShare::<1>::new(0.0, rate, 20.0, segment);
        for (k, v) in u.iter().enumerate() {
            s.push(k as f64 / rate, &[*v]);
        }
        s.finish().map(|[share]| share)
    }

    #[test]
    fn two_tones_give_their_power_ratio_in_any_segment_length() {
        // Powers are half the squared amplitudes: 0.125 / 0.625.
        let u: Vec<f64> = (0..10_000)
            .map(|k| {
                let t = k as f64 / 1000.0;
                (2.0 * PI * 2.0 * t).sin() + 0.5 * (2.0 * PI * 100.0 * t).sin()
            })
            .collect();
        for segment in [500, 1000, 2500, 10_000, 20_000] {
            let share = share_of(&u, 1000.0, segment).unwrap();
            assert!((share - 0.2).abs() < 1e-4, "L = {segment}: {share}");
        }
        assert_eq!(share_of(&u[..3], 1000.0, 5000), None);
    }

    #[test]
    fn switching_at_the_nyquist_rate_is_all_chatter() {
        let u: Vec<f64> = (0..4000)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        for segment in [1000, 4000, 8000] {
            let share = share_of(&u, 1000.0, segment).unwrap();
            assert!((share - 1.0).abs() < 1e-9, "L = {segment}: {share}");
        }
    }

    /// The variance of `u` (two passes).
    fn variance(u: &[f64]) -> f64 {
        let mean = u.iter().sum::<f64>() / u.len() as f64;
        u.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / u.len() as f64
    }

    #[test]
    fn a_slow_input_leaks_no_power_past_the_segment_edges() {
        // A 0.13 Hz swing (no whole period in a 5 s segment) and ±10⁻³
        // chatter: power above = 10⁻⁶.
        let u: Vec<f64> = (0..20_000)
            .map(|k| {
                let t = k as f64 / 1000.0;
                (2.0 * PI * 0.13 * t).sin() + if k % 2 == 0 { 1e-3 } else { -1e-3 }
            })
            .collect();
        let share = share_of(&u, 1000.0, 5000).unwrap();
        let expected = 1e-6 / variance(&u);
        assert!(
            (share / expected - 1.0).abs() < 0.01,
            "{share} against {expected}"
        );
    }

    #[test]
    fn the_tail_after_the_last_whole_segment_counts_in_the_variance_only() {
        // A 1 Hz swing and a 200 Hz burst of 400 samples: after the last
        // segment ([1500, 2500) of [0, 1000), [500, 1500), …) it is not
        // seen; inside the segments it is.
        let with_burst = |from: usize| -> Vec<f64> {
            (0..2900)
                .map(|k| {
                    let t = k as f64 / 1000.0;
                    let burst = (from..from + 400).contains(&k);
                    (2.0 * PI * t).sin()
                        + if burst {
                            (2.0 * PI * 200.0 * t).sin()
                        } else {
                            0.0
                        }
                })
                .collect()
        };
        assert!(share_of(&with_burst(2500), 1000.0, 1000).unwrap() < 1e-6);
        assert!(share_of(&with_burst(1200), 1000.0, 1000).unwrap() > 0.1);
    }

    #[test]
    fn white_noise_has_the_share_of_its_band_above_the_cut_off() {
        // Flat spectrum over 0..500 Hz: (500 − 20)/500 above 20 Hz.
        let mut rng = quadsmc_core::Pcg32::new(3, 0);
        let u: Vec<f64> = (0..60_000).map(|_| rng.gaussian::<f64>()).collect();
        for segment in [1000, 5000] {
            let share = share_of(&u, 1000.0, segment).unwrap();
            assert!((share - 0.96).abs() < 0.01, "L = {segment}: {share}");
        }
        // A record shorter than a segment is one segment.
        let short = share_of(&u[..4000], 1000.0, 5000).unwrap();
        assert!((short - 0.96).abs() < 0.02, "{short}");
    }

    #[test]
    fn samples_before_t0_and_constant_signals_carry_no_power() {
        let mut s = SegmentedShare::<2>::new(1.0, 100.0, 20.0, 100);
        for k in 0..400 {
            let t = k as f64 / 100.0;
            let early_chatter = if t < 1.0 { (-1.0_f64).powi(k) } else { 0.0 };
            s.push(t, &[0.3 + early_chatter, (2.0 * PI * 1.0 * t).cos()]);
        }
        let [constant, smooth] = s.finish().unwrap();
        assert_eq!(constant, 0.0);
        assert!(smooth < 1e-6);
    }
}
