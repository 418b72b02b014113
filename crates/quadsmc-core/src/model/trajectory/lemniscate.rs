//! A horizontal figure-eight: the lemniscate of Gerono.

use nalgebra::Vector3;

use crate::math;
use crate::real::{lit, Real};
use crate::state::Reference;

use super::{largest, Trajectory};

/// The lemniscate of Gerono of half-width A about (c_x, c_y) at height h,
/// at a fixed heading:
///
/// ```text
/// θ(t) = ωt + φ₀
/// x_d = c_x + A·sin θ,   y_d = c_y + (A/2)·sin 2θ,   z_d = h,   ψ_d = ψ₀
/// x_d⁽ᵏ⁾ = A·ωᵏ·sin(θ + kπ/2),   y_d⁽ᵏ⁾ = (A/2)·(2ω)ᵏ·sin(2θ + kπ/2)
/// ```
///
/// One lap (the two lobes, crossing the centre twice) takes 2π/|ω|: it
/// spans 2A along x and A along y, and crosses the centre at 45° with a
/// speed of √2·|A·ω|. The lateral axis runs at twice the frequency, so
/// its snap is 8·A·ω⁴, eight times the longitudinal one.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Lemniscate<T: Real> {
    /// (c_x, c_y) (m), the crossing point.
    pub center: [T; 2],
    /// A (m): half the extent along x.
    pub amplitude: T,
    /// ω (rad/s); a period P gives ω = 2π/P.
    pub omega: T,
    /// φ₀ (rad).
    pub phase: T,
    /// h (m).
    pub height: T,
    /// ψ₀ (rad).
    pub yaw: T,
}

impl<T: Real> Trajectory<T> for Lemniscate<T> {
    fn reference(&self, t: T) -> Reference<T> {
        let (a, w) = (self.amplitude, self.omega);
        let theta = w * t + self.phase;
        let (s1, c1) = math::sin_cos(theta);
        let (s2, c2) = math::sin_cos(theta + theta);
        let [cx, cy] = self.center;
        let zero = T::zero();
        let (w2, w3, w4) = (w * w, w * w * w, w * w * w * w);
        let (two, four, eight) = (lit::<T>(2.0), lit::<T>(4.0), lit::<T>(8.0));
        Reference {
            pos: Vector3::new(cx + a * s1, cy + a * s2 / two, self.height),
            vel: Vector3::new(a * w * c1, a * w * c2, zero),
            acc: Vector3::new(-a * w2 * s1, -two * a * w2 * s2, zero),
            jerk: Vector3::new(-a * w3 * c1, -four * a * w3 * c2, zero),
            snap: Vector3::new(a * w4 * s1, eight * a * w4 * s2, zero),
            yaw: self.yaw,
            yaw_rate: zero,
            yaw_acc: zero,
        }
    }

    /// The largest of |c_x| + |A|, |c_y| + |A|/2, |h|, |ψ₀| and the
    /// derivatives' amplitudes |A·ωᵏ| and |(A/2)·(2ω)ᵏ| (k = 1..4).
    fn peak(&self, _until: T) -> T {
        let (a, w) = (self.amplitude.abs(), self.omega.abs());
        let [cx, cy] = self.center;
        let two: T = lit(2.0);
        let w2 = w * w;
        largest([
            cx.abs() + a,
            cy.abs() + a / two,
            self.height,
            self.yaw,
            a * w,
            two * a * w2,
            lit::<T>(4.0) * a * w2 * w,
            lit::<T>(8.0) * a * w2 * w2,
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{check_derivatives, largest_component};
    use super::*;

    fn eight(omega: f64) -> Lemniscate<f64> {
        Lemniscate {
            center: [1.0, -0.5],
            amplitude: 2.0,
            omega,
            phase: 0.2,
            height: 1.5,
            yaw: 0.4,
        }
    }

    #[test]
    fn lemniscate_derivatives_match_finite_differences() {
        for omega in [0.6, -1.1] {
            check_derivatives(&eight(omega), &[0.0, 1.7, 5.3, 13.0]);
        }
    }

    #[test]
    fn lemniscate_is_gerono_s_figure_eight() {
        // Gerono's implicit form about the centre, with X = x − c_x = A·sin θ
        // and Y = y − c_y = A·sin θ·cos θ: A²·Y² = X²·(A² − X²).
        let e = eight(0.9);
        let a = 2.0;
        for k in 0..300 {
            let r = e.reference(k as f64 * 0.037);
            let (x, y) = (r.pos.x - 1.0, r.pos.y + 0.5);
            assert!((a * a * y * y - x * x * (a * a - x * x)).abs() < 1e-12);
            assert_eq!((r.pos.z, r.yaw), (1.5, 0.4));
        }
        // It crosses the centre at 45° with speed √2·A·ω.
        let r = e.reference(-0.2 / 0.9);
        assert!((r.pos.x - 1.0).abs() < 1e-12 && (r.pos.y + 0.5).abs() < 1e-12);
        assert!((r.vel.x - r.vel.y).abs() < 1e-12);
        assert!((r.vel.norm() - 2f64.sqrt() * a * 0.9).abs() < 1e-12);
    }

    #[test]
    fn lemniscate_peak_bounds_the_reference() {
        let e = eight(1.7);
        let peak = e.peak(20.0);
        let seen = largest_component(&e, 20.0);
        assert!(seen <= peak && peak - seen < 1e-1, "{seen} vs {peak}");
        let wild = Lemniscate {
            amplitude: f64::NAN,
            ..e
        };
        assert!(wild.peak(20.0).is_nan());
    }
}
