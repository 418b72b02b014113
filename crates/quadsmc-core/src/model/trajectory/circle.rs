//! A horizontal circle flown at a constant angular rate.

use nalgebra::Vector3;

use crate::math;
use crate::real::Real;
use crate::state::Reference;

use super::{largest, Trajectory};

/// Where a circle's heading points.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CircleYaw<T: Real> {
    /// A fixed heading ψ_d (rad).
    Fixed(T),
    /// Along the velocity: ψ_d = θ(t) + sgn(ω)·π/2, so ψ̇_d = ω and ψ̈_d = 0.
    /// The heading grows without wrapping (the controllers wrap the yaw
    /// error), so it stays smooth over many laps.
    Tangent,
}

/// A circle of radius R about (c_x, c_y) at height h:
///
/// ```text
/// θ(t) = ωt + φ₀
/// x_d = c_x + R·cos θ,   y_d = c_y + R·sin θ,   z_d = h
/// ξ_d⁽ᵏ⁾ = R·ωᵏ·(cos(θ + kπ/2), sin(θ + kπ/2), 0)   for k = 1..4
/// ψ_d = ψ₀ (fixed)  or  θ + sgn(ω)·π/2 (tangent)
/// ```
///
/// ω > 0 flies counter-clockwise seen from above (z up); the speed along
/// the path is |R·ω| and the acceleration toward the centre R·ω².
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Circle<T: Real> {
    /// (c_x, c_y) (m).
    pub center: [T; 2],
    /// R (m).
    pub radius: T,
    /// ω (rad/s); a period P gives ω = 2π/P.
    pub omega: T,
    /// φ₀ (rad): the angle of the start point about the centre.
    pub phase: T,
    /// h (m).
    pub height: T,
    /// The heading.
    pub yaw: CircleYaw<T>,
}

impl<T: Real> Trajectory<T> for Circle<T> {
    fn reference(&self, t: T) -> Reference<T> {
        let (r, w) = (self.radius, self.omega);
        let theta = w * t + self.phase;
        let (s, c) = math::sin_cos(theta);
        let [cx, cy] = self.center;
        let zero = T::zero();
        let (w2, w3) = (w * w, w * w * w);
        let (yaw, yaw_rate) = match self.yaw {
            CircleYaw::Fixed(psi) => (psi, zero),
            CircleYaw::Tangent => (theta + tangent_offset(w), w),
        };
        Reference {
            pos: Vector3::new(cx + r * c, cy + r * s, self.height),
            vel: Vector3::new(-r * w * s, r * w * c, zero),
            acc: Vector3::new(-r * w2 * c, -r * w2 * s, zero),
            jerk: Vector3::new(r * w3 * s, -r * w3 * c, zero),
            snap: Vector3::new(r * w2 * w2 * c, r * w2 * w2 * s, zero),
            yaw,
            yaw_rate,
            yaw_acc: zero,
        }
    }

    /// The largest of |c_x| + |R|, |c_y| + |R|, |h|, |R·ωᵏ| (k = 1..4) and
    /// the heading's: |ψ₀|, or |φ₀| + π/2 + |ω|·t and |ω| when tangent.
    fn peak(&self, until: T) -> T {
        let (r, w) = (self.radius.abs(), self.omega.abs());
        let [cx, cy] = self.center;
        let (yaw, yaw_rate) = match self.yaw {
            CircleYaw::Fixed(psi) => (psi, T::zero()),
            CircleYaw::Tangent => (self.phase.abs() + T::frac_pi_2() + w * until.abs(), w),
        };
        largest([
            cx.abs() + r,
            cy.abs() + r,
            self.height,
            r * w,
            r * w * w,
            r * w * w * w,
            r * w * w * w * w,
            yaw,
            yaw_rate,
        ])
    }
}

/// sgn(ω)·π/2: the velocity's direction leads the radius by a quarter
/// turn in the sense of flight (+π/2 at ω = 0, where there is none).
fn tangent_offset<T: Real>(omega: T) -> T {
    if omega < T::zero() {
        -T::frac_pi_2()
    } else {
        T::frac_pi_2()
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{check_derivatives, largest_component};
    use super::*;

    fn circle(yaw: CircleYaw<f64>, omega: f64) -> Circle<f64> {
        Circle {
            center: [0.4, -1.1],
            radius: 1.5,
            omega,
            phase: 0.3,
            height: 2.0,
            yaw,
        }
    }

    #[test]
    fn circle_derivatives_match_finite_differences() {
        for yaw in [CircleYaw::Fixed(0.7), CircleYaw::Tangent] {
            for omega in [0.8, -1.3] {
                check_derivatives(&circle(yaw, omega), &[0.0, 0.9, 4.2, 17.5]);
            }
        }
    }

    #[test]
    fn circle_stays_on_its_circle_and_faces_along_its_velocity() {
        let c = circle(CircleYaw::Tangent, -1.3);
        for k in 0..200 {
            let r = c.reference(k as f64 * 0.05);
            let d = (r.pos.x - 0.4).hypot(r.pos.y + 1.1);
            assert!((d - 1.5).abs() < 1e-12, "{d}");
            assert_eq!(r.pos.z, 2.0);
            // The heading is the velocity's direction (mod 2π).
            let heading = r.vel.y.atan2(r.vel.x);
            let gap = (r.yaw - heading).rem_euclid(std::f64::consts::TAU);
            assert!(gap < 1e-9 || std::f64::consts::TAU - gap < 1e-9, "{gap}");
            // Speed |R·ω|, acceleration R·ω² toward the centre.
            assert!((r.vel.norm() - 1.5 * 1.3).abs() < 1e-12);
            assert!((r.acc.norm() - 1.5 * 1.69).abs() < 1e-12);
        }
    }

    #[test]
    fn circle_peak_bounds_the_reference() {
        for yaw in [CircleYaw::Fixed(-0.7), CircleYaw::Tangent] {
            let c = circle(yaw, 2.1);
            let peak = c.peak(20.0);
            let seen = largest_component(&c, 20.0);
            assert!(seen <= peak && peak - seen < 1e-2, "{seen} vs {peak}");
        }
        let wild = Circle {
            omega: 1e200,
            ..circle(CircleYaw::Fixed(0.0), 1.0)
        };
        assert!(!wild.peak(20.0).is_finite() || wild.peak(20.0) > 1e300);
    }
}
