//! The metrics of [`crate::summary::METRICS`] as functions of whole
//! records: the reference definitions. The simulator computes them online,
//! sample by sample ([`crate::online`], bit for bit the same numbers), and
//! the chattering index by Welch's method ([`crate::chattering`]); these
//! functions are what the online ones are tested against, and what a user
//! measures a recorded trace with.
//!
//! Every metric is a pure function over sampled signals given as `&[f64]`
//! slices. Time vectors `t` are in seconds and strictly increasing; they may
//! be uniform or not unless a function says otherwise. A signal passed with a
//! time vector must have the same length as it. No function panics: empty,
//! too short or mismatched input gives `None` or `0.0`, as each function
//! documents.

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// Settling time of `err` into the absolute band `band`.
///
/// Definition: the earliest sample time tₖ such that |err\[j\]| ≤ band for
/// every j ≥ k.
///
/// - If every sample is inside the band, the result is t\[0\].
/// - `None` if the last sample is outside the band (the signal has not
///   settled by the end of the record), if the input is empty, or if `t`
///   and `err` have different lengths.
///
/// A NaN sample counts as outside the band.
pub fn settling_time(t: &[f64], err: &[f64], band: f64) -> Option<f64> {
    if t.is_empty() || t.len() != err.len() {
        return None;
    }
    match err.iter().rposition(|e| !within_band(*e, band)) {
        None => t.first().copied(),
        Some(last_outside) => t.get(last_outside + 1).copied(),
    }
}

/// Settling time of `err` into a band relative to its initial value.
///
/// Definition: `settling_time(t, err, band)` with band = fraction·|err\[0\]|.
/// With fraction = 0.05 this is the time to settle "to within 5 % of the
/// initial error".
///
/// `None` on empty or mismatched input, and whenever `settling_time` is.
pub fn settling_time_relative(t: &[f64], err: &[f64], fraction: f64) -> Option<f64> {
    let initial = err.first()?;
    settling_time(t, err, fraction * initial.abs())
}

/// Root mean square of `x` over the samples taken at or after `t0`.
///
/// Definition: with S = { k : t\[k\] ≥ t0 } and |S| its size,
/// rms = √( (1/|S|)·Σ_{k∈S} x\[k\]² ).
///
/// Every sample weighs the same, whatever the spacing of `t`.
/// `None` when S is empty or `t` and `x` have different lengths.
pub fn rms_after(t: &[f64], x: &[f64], t0: f64) -> Option<f64> {
    rms_between(t, x, t0, f64::INFINITY)
}

/// Root mean square of `x` over the samples taken between `t0` and `t1`.
///
/// Definition: with S = { k : t0 ≤ t\[k\] ≤ t1 } and |S| its size,
/// rms = √( (1/|S|)·Σ_{k∈S} x\[k\]² ).
///
/// Every sample weighs the same, whatever the spacing of `t`.
/// `None` when S is empty or `t` and `x` have different lengths.
pub fn rms_between(t: &[f64], x: &[f64], t0: f64, t1: f64) -> Option<f64> {
    if t.len() != x.len() {
        return None;
    }
    let mut sum_of_squares = 0.0;
    let mut count = 0_usize;
    for (tk, xk) in t.iter().zip(x) {
        if t0 <= *tk && *tk <= t1 {
            sum_of_squares += xk * xk;
            count += 1;
        }
    }
    (count > 0).then(|| (sum_of_squares / count as f64).sqrt())
}

/// Largest magnitude of `x` over the samples taken at or after `t0`.
///
/// Definition: max_{k : t\[k\] ≥ t0} |x\[k\]|.
///
/// `None` when no sample has t\[k\] ≥ t0 or `t` and `x` have different
/// lengths.
pub fn max_abs_after(t: &[f64], x: &[f64], t0: f64) -> Option<f64> {
    if t.len() != x.len() {
        return None;
    }
    t.iter()
        .zip(x)
        .filter(|(tk, _)| **tk >= t0)
        .map(|(_, xk)| xk.abs())
        .reduce(f64::max)
}

/// Overshoot of an error signal that should decay to zero.
///
/// Definition: let s = sign of the first non-zero sample (the initial sign)
/// and c = the first index with s·x\[c\] < 0 (the first zero crossing). Then
/// overshoot = max(0, max_{k ≥ c} (−s·x\[k\])), that is, the largest excursion
/// on the side of zero opposite to the initial sign. For x\[0\] > 0 this is
/// max(0, −min_{k ≥ c} x\[k\]).
///
/// 0.0 if `x` is empty, all zero, or never crosses zero.
pub fn overshoot(x: &[f64]) -> f64 {
    let Some(first_non_zero) = x.iter().find(|v| **v != 0.0) else {
        return 0.0;
    };
    let sign = first_non_zero.signum();
    let Some(crossing) = x.iter().position(|v| sign * v < 0.0) else {
        return 0.0;
    };
    x.iter()
        .skip(crossing)
        .map(|v| -sign * v)
        .fold(0.0, f64::max)
}

/// Total variation of `u` per unit time, a measure of chattering.
///
/// Definition: TV rate = Σ_{k=0}^{N−2} |u\[k+1\] − u\[k\]| / (t\[N−1\] − t\[0\]),
/// in units of `u` per second.
///
/// `None` for fewer than 2 samples, a non-positive duration, or `t` and
/// `u` of different lengths.
pub fn total_variation_rate(t: &[f64], u: &[f64]) -> Option<f64> {
    if t.len() != u.len() || t.len() < 2 {
        return None;
    }
    let duration = t.last()? - t.first()?;
    if duration <= 0.0 {
        return None;
    }
    let variation: f64 = u
        .iter()
        .zip(u.iter().skip(1))
        .map(|(now, next)| (next - now).abs())
        .sum();
    Some(variation / duration)
}

/// Share of the power of `u` at frequencies above `cutoff_hz`, from one
/// FFT of the whole record with no taper: the chattering index's definition
/// before [`crate::chattering`]. The record's untapered edges leak power
/// above the cut-off when a slow input does not end where it began.
///
/// `u` must be sampled uniformly at `sample_rate_hz` (fₛ). Definition, with
/// N = number of samples and ū = mean of u:
///
/// - X = DFT of (u − ū) over the whole record, Xₖ = Σₙ (u\[n\] − ū)·e^{−2πi·kn/N};
/// - Pₖ = |Xₖ|² on the one-sided bins k = 1, …, ⌊N/2⌋, at fₖ = k·fₛ/N;
/// - share = Σ_{fₖ > cutoff} Pₖ / Σₖ Pₖ, a number in [0, 1].
///
/// `None` for fewer than 4 samples (no spectrum to speak of); 0.0 for a
/// constant signal (all samples equal) or zero total power, which have no
/// chatter.
pub fn high_frequency_share(u: &[f64], sample_rate_hz: f64, cutoff_hz: f64) -> Option<f64> {
    let n = u.len();
    if n < 4 {
        return None;
    }
    if u.iter().all(|v| Some(v) == u.first()) {
        return Some(0.0);
    }
    let mean = u.iter().sum::<f64>() / n as f64;
    let mut spectrum: Vec<Complex<f64>> = u.iter().map(|v| Complex::new(v - mean, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut spectrum);

    let mut total = 0.0;
    let mut above = 0.0;
    for (k, bin) in spectrum.iter().enumerate().take(n / 2 + 1).skip(1) {
        let power = bin.norm_sqr();
        total += power;
        if k as f64 * sample_rate_hz / n as f64 > cutoff_hz {
            above += power;
        }
    }
    if total == 0.0 {
        return Some(0.0);
    }
    Some(above / total)
}

/// Integral of the square of `u` over time, by the trapezoid rule.
///
/// Definition: ∫ u² dt ≈ Σ_{k=0}^{N−2} (t\[k+1\] − t\[k\])·(u\[k\]² + u\[k+1\]²)/2.
///
/// 0.0 for fewer than 2 samples or `t` and `u` of different lengths.
pub fn integral_of_square(t: &[f64], u: &[f64]) -> f64 {
    if t.len() != u.len() {
        return 0.0;
    }
    let steps = t.iter().zip(t.iter().skip(1));
    let values = u.iter().zip(u.iter().skip(1));
    steps
        .zip(values)
        .map(|((t_now, t_next), (u_now, u_next))| {
            (t_next - t_now) * (u_now * u_now + u_next * u_next) / 2.0
        })
        .sum()
}

/// True when |e| ≤ band (false for NaN).
fn within_band(e: f64, band: f64) -> bool {
    e.abs() <= band
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// `n` sample times t[k] = k / rate, k = 0, …, n − 1.
    fn times(n: usize, rate_hz: f64) -> Vec<f64> {
        (0..n).map(|k| k as f64 / rate_hz).collect()
    }

    #[test]
    fn settling_of_exponential_decay_is_ln_20() {
        let t = times(5001, 1000.0);
        let err: Vec<f64> = t.iter().map(|tk| (-tk).exp()).collect();
        let settled = settling_time(&t, &err, 0.05);
        let expected = 20.0_f64.ln();
        assert!(settled.is_some_and(|s| s >= expected && s - expected < 1e-3));
    }

    #[test]
    fn relative_settling_of_exponential_decay_is_ln_20() {
        let t = times(5001, 1000.0);
        let expected = 20.0_f64.ln();
        for scale in [2.0, -3.0] {
            let err: Vec<f64> = t.iter().map(|tk| scale * (-tk).exp()).collect();
            let settled = settling_time_relative(&t, &err, 0.05);
            assert!(settled.is_some_and(|s| s >= expected && s - expected < 1e-3));
        }
    }

    #[test]
    fn settling_waits_for_the_last_entry_into_the_band() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let err = [1.0, 0.04, 0.2, 0.03, -0.01];
        assert_eq!(settling_time(&t, &err, 0.05), Some(3.0));
    }

    #[test]
    fn settling_is_none_when_the_last_sample_is_outside() {
        let t = [0.0, 1.0, 2.0];
        let err = [0.01, 0.02, 0.2];
        assert_eq!(settling_time(&t, &err, 0.05), None);
    }

    #[test]
    fn settling_is_first_time_when_always_inside() {
        let t = [0.5, 1.0, 2.0];
        let err = [0.01, -0.02, 0.0];
        assert_eq!(settling_time(&t, &err, 0.05), Some(0.5));
    }

    #[test]
    fn settling_is_none_on_empty_or_mismatched_input() {
        assert_eq!(settling_time(&[], &[], 0.05), None);
        assert_eq!(settling_time(&[0.0, 1.0], &[0.0], 0.05), None);
        assert_eq!(settling_time_relative(&[], &[], 0.05), None);
        assert_eq!(settling_time_relative(&[0.0], &[1.0, 0.0], 0.05), None);
    }

    #[test]
    fn rms_of_sine_over_whole_periods_is_amplitude_over_root_two() {
        let amplitude = 3.0;
        let t = times(2000, 1000.0);
        let x: Vec<f64> = t
            .iter()
            .map(|tk| amplitude * (2.0 * PI * 5.0 * tk).sin())
            .collect();
        let expected = amplitude / 2.0_f64.sqrt();
        assert!((rms_after(&t, &x, 0.0).unwrap() - expected).abs() < 1e-9);
        assert!((rms_after(&t, &x, 1.0).unwrap() - expected).abs() < 1e-9);
    }

    #[test]
    fn rms_after_is_none_when_no_sample_qualifies() {
        assert_eq!(rms_after(&[0.0, 1.0], &[2.0, 2.0], 5.0), None);
        assert_eq!(rms_after(&[], &[], 0.0), None);
        assert_eq!(rms_after(&[0.0, 1.0], &[2.0], 0.0), None);
    }

    #[test]
    fn rms_between_uses_only_the_window() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let x = [10.0, 3.0, -3.0, 3.0, 10.0];
        assert!((rms_between(&t, &x, 1.0, 3.0).unwrap() - 3.0).abs() < 1e-12);
        assert_eq!(rms_between(&t, &x, 1.2, 1.8), None);
    }

    #[test]
    fn max_abs_after_ignores_earlier_samples() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let x = [5.0, -3.0, 2.0, -1.0];
        assert_eq!(max_abs_after(&t, &x, 1.0), Some(3.0));
        assert_eq!(max_abs_after(&t, &x, 10.0), None);
        assert_eq!(max_abs_after(&t, &x[..2], 0.0), None);
    }

    #[test]
    fn overshoot_of_known_samples() {
        assert!((overshoot(&[1.0, -0.3, 0.1, 0.0]) - 0.3).abs() < 1e-15);
        assert!((overshoot(&[-2.0, 0.5, -0.1, 0.2]) - 0.5).abs() < 1e-15);
        assert!((overshoot(&[0.0, 0.0, 1.0, -0.4, 0.2]) - 0.4).abs() < 1e-15);
    }

    #[test]
    fn overshoot_of_damped_cosine_is_its_first_negative_peak() {
        // x = e^{−t}·cos(3t) has x' = 0 where tan(3t) = −1/3; its first
        // negative peak is at t* = (π − atan(1/3))/3, where
        // x(t*) = −e^{−t*}·3/√10. Later negative peaks are smaller.
        let t = times(10_001, 1000.0);
        let x: Vec<f64> = t.iter().map(|tk| (-tk).exp() * (3.0 * tk).cos()).collect();
        let t_peak = (PI - (1.0_f64 / 3.0).atan()) / 3.0;
        let expected = (-t_peak).exp() * 3.0 / 10.0_f64.sqrt();
        assert!((overshoot(&x) - expected).abs() < 1e-5);
    }

    #[test]
    fn overshoot_is_zero_without_crossing() {
        let t = times(1000, 100.0);
        let decay: Vec<f64> = t.iter().map(|tk| (-tk).exp()).collect();
        assert!(overshoot(&decay).abs() < 1e-15);
        assert!(overshoot(&[]).abs() < 1e-15);
        assert!(overshoot(&[0.0, 0.0]).abs() < 1e-15);
    }

    #[test]
    fn total_variation_rate_of_square_wave() {
        // ±1 switching every 10 ms, sampled at 1 kHz over [0, 1] s:
        // switches at k = 10, 20, …, 1000, i.e. 100 jumps of size 2.
        let t = times(1001, 1000.0);
        let u: Vec<f64> = (0..1001_usize)
            .map(|k| if (k / 10) % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        assert!((total_variation_rate(&t, &u).unwrap() - 200.0).abs() < 1e-9);
    }

    #[test]
    fn total_variation_rate_on_non_uniform_times_and_degenerate_input() {
        assert_eq!(
            total_variation_rate(&[0.0, 1.0, 3.0], &[0.0, 2.0, 1.0]),
            Some(1.0)
        );
        assert_eq!(total_variation_rate(&[0.0], &[1.0]), None);
        assert_eq!(total_variation_rate(&[1.0, 1.0], &[0.0, 1.0]), None);
        assert_eq!(total_variation_rate(&[0.0, 1.0], &[0.0]), None);
    }

    #[test]
    fn high_frequency_share_of_two_tones() {
        // Powers are proportional to the squared amplitudes: 0.25 / 1.25.
        let t = times(10_000, 1000.0);
        let u: Vec<f64> = t
            .iter()
            .map(|tk| (2.0 * PI * 2.0 * tk).sin() + 0.5 * (2.0 * PI * 100.0 * tk).sin())
            .collect();
        assert!((high_frequency_share(&u, 1000.0, 20.0).unwrap() - 0.2).abs() < 1e-6);
    }

    #[test]
    fn high_frequency_share_of_single_tones_is_zero_or_one() {
        let t = times(1000, 1000.0);
        let low: Vec<f64> = t.iter().map(|tk| (2.0 * PI * 5.0 * tk).cos()).collect();
        let high: Vec<f64> = t.iter().map(|tk| (2.0 * PI * 200.0 * tk).cos()).collect();
        assert!(high_frequency_share(&low, 1000.0, 20.0).unwrap().abs() < 1e-9);
        assert!((high_frequency_share(&high, 1000.0, 20.0).unwrap() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn high_frequency_share_of_constant_is_zero_and_of_short_signal_none() {
        assert_eq!(high_frequency_share(&[0.1; 1000], 1000.0, 20.0), Some(0.0));
        assert_eq!(high_frequency_share(&[1.0, -1.0, 1.0], 1000.0, 20.0), None);
        assert_eq!(high_frequency_share(&[], 1000.0, 20.0), None);
    }

    #[test]
    fn integral_of_square_of_sine_over_one_period_is_half_the_period() {
        let period = 0.5;
        let steps = 1000_usize;
        let t: Vec<f64> = (0..=steps)
            .map(|k| k as f64 * period / steps as f64)
            .collect();
        let u: Vec<f64> = t.iter().map(|tk| (2.0 * PI * tk / period).sin()).collect();
        assert!((integral_of_square(&t, &u) - 0.5 * period).abs() < 1e-6);
    }

    #[test]
    fn integral_of_square_on_non_uniform_times_and_degenerate_input() {
        assert!((integral_of_square(&[0.0, 0.5, 2.0], &[2.0, 2.0, 2.0]) - 8.0).abs() < 1e-12);
        assert!(integral_of_square(&[0.0], &[3.0]).abs() < 1e-15);
        assert!(integral_of_square(&[0.0, 1.0], &[3.0]).abs() < 1e-15);
    }
}
