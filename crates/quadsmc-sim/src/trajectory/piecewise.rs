//! A trajectory made of polynomial segments between knots.

use nalgebra::Vector3;
use quadsmc_core::{Reference, Trajectory};

/// The coefficients a segment's polynomial may have: degree 7 at most.
pub const COEFFICIENTS: usize = 8;

/// One segment's polynomials in the normalised time s = (t − t_i)/h_i ∈
/// [0, 1], h_i = t_{i+1} − t_i: `coeffs[channel][k]` multiplies sᵏ, the
/// channels being x, y, z (m) and ψ (rad).
pub type Segment = [[f64; COEFFICIENTS]; 4];

/// Position and yaw as polynomials of degree ≤ 7 on the knots t₀ < t₁ <
/// … < t_n:
///
/// ```text
/// p(t) = Σₖ cₖ·sᵏ,   s = (t − t_i)/h_i   for t ∈ [t_i, t_{i+1}]
/// dᵈp/dtᵈ = h_i⁻ᵈ · Σ_{k≥d} k!/(k−d)! · cₖ · sᵏ⁻ᵈ
/// ```
///
/// Outside [t₀, t_n] it holds the end point at rest: before t₀ the start
/// of the first segment, after t_n the end of the last, every derivative
/// zero. At t₀ and t_n themselves it is the polynomial's (whose
/// derivatives there are the end segment's).
#[derive(Clone, Debug, PartialEq)]
pub struct Piecewise {
    knots: Vec<f64>,
    segments: Vec<Segment>,
    peak: f64,
}

impl Piecewise {
    /// The trajectory of `segments` between `knots` (one more knot than
    /// segments, strictly increasing and finite: the callers check them).
    /// Returns `None` when the counts do not match or there is no segment.
    pub fn new(knots: Vec<f64>, segments: Vec<Segment>) -> Option<Self> {
        if segments.is_empty() || knots.len() != segments.len() + 1 {
            return None;
        }
        let mut peak: f64 = 0.0;
        for (segment, h) in segments.iter().zip(knots.windows(2).map(|w| w[1] - w[0])) {
            for (channel, coeffs) in segment.iter().enumerate() {
                // Position to snap; yaw to its second derivative.
                let orders = if channel < 3 { 4 } else { 2 };
                for d in 0..=orders {
                    let bound = derivative_bound(coeffs, d) / h.powi(d as i32);
                    if !bound.is_finite() {
                        peak = f64::INFINITY;
                    }
                    peak = peak.max(bound);
                }
            }
        }
        Some(Self {
            knots,
            segments,
            peak,
        })
    }

    /// The knots t₀ … t_n (s).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The segments' coefficients.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }
}

/// Σ_{k≥d} k!/(k−d)!·|cₖ|, a bound of |dᵈp/dsᵈ| over s ∈ [0, 1].
fn derivative_bound(coeffs: &[f64; COEFFICIENTS], d: usize) -> f64 {
    coeffs
        .iter()
        .enumerate()
        .skip(d)
        .map(|(k, c)| falling(k, d) * c.abs())
        .sum()
}

/// k!/(k−d)! = k·(k−1)·…·(k−d+1), as a float.
fn falling(k: usize, d: usize) -> f64 {
    (0..d).map(|j| (k - j) as f64).product()
}

/// The value and first `N − 1` derivatives with respect to s of Σ cₖ·sᵏ.
fn derivatives<const N: usize>(coeffs: &[f64; COEFFICIENTS], s: f64) -> [f64; N] {
    let mut out = [0.0; N];
    for (d, slot) in out.iter_mut().enumerate() {
        // Horner on the d-th derivative's coefficients k!/(k−d)!·cₖ.
        let mut acc = 0.0;
        for k in (d..COEFFICIENTS).rev() {
            acc = acc * s + falling(k, d) * coeffs[k];
        }
        *slot = acc;
    }
    out
}

impl Trajectory<f64> for Piecewise {
    fn reference(&self, t: f64) -> Reference<f64> {
        let n = self.segments.len();
        let (first, last) = (self.knots[0], self.knots[n]);
        if !(t >= first && t <= last) {
            // At rest on the start (before t₀, and for a NaN t) or the end.
            let (segment, s) = if t > last {
                (&self.segments[n - 1], 1.0)
            } else {
                (&self.segments[0], 0.0)
            };
            let at = |c: usize| derivatives::<1>(&segment[c], s)[0];
            return Reference::hold(Vector3::new(at(0), at(1), at(2)), at(3));
        }
        // The segment i with t_i ≤ t < t_{i+1}.
        let i = self.knots.partition_point(|&k| k <= t).clamp(1, n) - 1;
        let (t0, h) = (self.knots[i], self.knots[i + 1] - self.knots[i]);
        let s = (t - t0) / h;
        let segment = &self.segments[i];
        let [x, y, z]: [[f64; 5]; 3] = [0, 1, 2].map(|c| derivatives::<5>(&segment[c], s));
        let yaw = derivatives::<3>(&segment[3], s);
        let scale = |d: usize| h.powi(-(d as i32));
        let row = |d: usize| Vector3::new(x[d], y[d], z[d]) * scale(d);
        Reference {
            pos: row(0),
            vel: row(1),
            acc: row(2),
            jerk: row(3),
            snap: row(4),
            yaw: yaw[0],
            yaw_rate: yaw[1] * scale(1),
            yaw_acc: yaw[2] * scale(2),
        }
    }

    /// Found at construction: the largest over the segments of
    /// h_i⁻ᵈ·Σ_{k≥d} k!/(k−d)!·|cₖ| for each channel and derivative order d
    /// (up to snap for x, y, z, up to ψ̈ for yaw), which bounds |dᵈp/dtᵈ|
    /// on the segment since |s| ≤ 1. It covers the whole trajectory,
    /// whatever `until`.
    fn peak(&self, _until: f64) -> f64 {
        self.peak
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// p(t) = t³ on [0, 1] and [1, 3] (x), 2 − t (yaw), written per
    /// segment in its s.
    fn cubic() -> Piecewise {
        // Segment 0: h = 1, t = s. Segment 1: h = 2, t = 1 + 2s:
        // t³ = 1 + 6s + 12s² + 8s³; 2 − t = 1 − 2s.
        let mut a = [[0.0; COEFFICIENTS]; 4];
        a[0][3] = 1.0;
        a[3][0] = 2.0;
        a[3][1] = -1.0;
        let mut b = [[0.0; COEFFICIENTS]; 4];
        b[0][..4].copy_from_slice(&[1.0, 6.0, 12.0, 8.0]);
        b[3][..2].copy_from_slice(&[1.0, -2.0]);
        Piecewise::new(vec![0.0, 1.0, 3.0], vec![a, b]).unwrap()
    }

    #[test]
    fn evaluates_each_segment_in_its_own_time() {
        let p = cubic();
        for t in [0.25, 0.999, 1.0, 1.5, 2.9] {
            let r = p.reference(t);
            assert!((r.pos.x - t * t * t).abs() < 1e-12, "{t}");
            assert!((r.vel.x - 3.0 * t * t).abs() < 1e-12, "{t}");
            assert!((r.acc.x - 6.0 * t).abs() < 1e-12, "{t}");
            assert!((r.jerk.x - 6.0).abs() < 1e-12, "{t}");
            assert_eq!(r.snap.x, 0.0);
            assert!((r.yaw - (2.0 - t)).abs() < 1e-12);
            assert!((r.yaw_rate + 1.0).abs() < 1e-12);
        }
        // At rest on the ends outside the knots.
        assert_eq!(p.reference(-1.0), Reference::hold(Vector3::zeros(), 2.0));
        let end = p.reference(7.0);
        assert!((end.pos.x - 27.0).abs() < 1e-12 && end.vel.x == 0.0);
        assert!((end.yaw + 1.0).abs() < 1e-12 && end.yaw_rate == 0.0);
        assert_eq!(p.reference(f64::NAN).pos.x, 0.0);
    }

    #[test]
    fn peak_bounds_every_derivative() {
        // |x| ≤ 27, |ẋ| ≤ 27, |ẍ| ≤ 18 on [0, 3]: the bound of the second
        // segment is 1 + 6 + 12 + 8 = 27 (value) and (6 + 24 + 24)/2 = 27.
        assert_eq!(cubic().peak(3.0), 27.0);
        let mut wild = cubic().segments;
        wild[1][2][5] = f64::INFINITY;
        let wild = Piecewise::new(vec![0.0, 1.0, 3.0], wild).unwrap();
        assert_eq!(wild.peak(3.0), f64::INFINITY);
        assert!(Piecewise::new(vec![0.0], vec![]).is_none());
    }
}
