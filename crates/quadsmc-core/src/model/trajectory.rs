//! Reference trajectories, each with analytic derivatives: the trait, the
//! paper's helix and a hover here, a circle and a figure-eight in their
//! own modules.

mod circle;
mod lemniscate;

use nalgebra::Vector3;

use crate::math;
use crate::real::{lit, Real};
use crate::state::Reference;

pub use circle::{Circle, CircleYaw};
pub use lemniscate::Lemniscate;

/// A desired trajectory: position with its first four derivatives (up to
/// snap) and yaw with its first two.
pub trait Trajectory<T: Real> {
    /// The reference at time `t` (s).
    fn reference(&self, t: T) -> Reference<T>;

    /// An upper bound of the magnitude of every component of the
    /// reference (position, velocity, acceleration, jerk, snap, yaw and its
    /// rates) over
    /// t ∈ [0, `until`]: what a simulator checks against the range a
    /// controller takes before it flies. Not finite when the reference is
    /// not.
    fn peak(&self, until: T) -> T;
}

/// A helix with a sinusoidal yaw (the paper's simulation):
///
/// ```text
/// x_d = R·sin(ωt + φ₀),  y_d = R·cos(ωt + φ₀),  z_d = z₀ + v_z·t,
/// ψ_d = A·sin(ω_ψ·t)
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Helix<T: Real> {
    /// R (m).
    pub radius: T,
    /// ω (rad/s).
    pub omega: T,
    /// φ₀ (rad).
    pub phase: T,
    /// z₀ (m).
    pub z0: T,
    /// v_z (m/s).
    pub climb_rate: T,
    /// A (rad).
    pub yaw_amplitude: T,
    /// ω_ψ (rad/s).
    pub yaw_omega: T,
}

impl<T: Real> Helix<T> {
    /// The paper's helix: x_d = 5 sin(0.5t + 4), y_d = 5 cos(0.5t + 4),
    /// z_d = 0.2t + 1, ψ_d = 0.01 sin t.
    pub fn paper() -> Self {
        Self {
            radius: lit(5.0),
            omega: lit(0.5),
            phase: lit(4.0),
            z0: lit(1.0),
            climb_rate: lit(0.2),
            yaw_amplitude: lit(0.01),
            yaw_omega: lit(1.0),
        }
    }
}

impl<T: Real> Trajectory<T> for Helix<T> {
    fn reference(&self, t: T) -> Reference<T> {
        let (r, w) = (self.radius, self.omega);
        let (s, c) = math::sin_cos(w * t + self.phase);
        let (sy, cy) = math::sin_cos(self.yaw_omega * t);
        let (a, wy) = (self.yaw_amplitude, self.yaw_omega);
        Reference {
            pos: Vector3::new(r * s, r * c, self.z0 + self.climb_rate * t),
            vel: Vector3::new(r * w * c, -r * w * s, self.climb_rate),
            acc: Vector3::new(-r * w * w * s, -r * w * w * c, T::zero()),
            jerk: Vector3::new(-r * w * w * w * c, r * w * w * w * s, T::zero()),
            snap: Vector3::new(r * w * w * w * w * s, r * w * w * w * w * c, T::zero()),
            yaw: a * sy,
            yaw_rate: a * wy * cy,
            yaw_acc: -a * wy * wy * sy,
        }
    }

    /// The largest of |R| (x, y), |z₀| + |v_z|·t, |R·ω| … |R·ω⁴| (the
    /// horizontal derivatives), |A|, |A·ω_ψ|, |A·ω_ψ²| (yaw and its rates).
    fn peak(&self, until: T) -> T {
        let (r, w) = (self.radius.abs(), self.omega.abs());
        let (a, wy) = (self.yaw_amplitude.abs(), self.yaw_omega.abs());
        let climb = self.climb_rate.abs();
        largest([
            r,
            self.z0.abs() + climb * until.abs(),
            climb,
            r * w,
            r * w * w,
            r * w * w * w,
            r * w * w * w * w,
            a,
            a * wy,
            a * wy * wy,
        ])
    }
}

/// Hold a position and a heading.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Hover<T: Real> {
    /// The position to hold (m).
    pub pos: Vector3<T>,
    /// The heading to hold (rad).
    pub yaw: T,
}

impl<T: Real> Trajectory<T> for Hover<T> {
    fn reference(&self, _t: T) -> Reference<T> {
        Reference::hold(self.pos, self.yaw)
    }

    fn peak(&self, _until: T) -> T {
        largest([self.pos.x, self.pos.y, self.pos.z, self.yaw])
    }
}

/// The largest |x| of `values`, or the first that is not finite.
fn largest<T: Real, const N: usize>(values: [T; N]) -> T {
    let mut peak = T::zero();
    for x in values {
        if !x.is_finite() {
            return x;
        }
        peak = peak.max(x.abs());
    }
    peak
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checks each derivative of `trajectory` against the central
    /// difference of the one below it at `times`: pos → vel → acc → jerk
    /// → snap, yaw → yaw rate → yaw acceleration.
    pub(super) fn check_derivatives(trajectory: &impl Trajectory<f64>, times: &[f64]) {
        let h = 1e-5;
        for &t in times {
            let (a, b, m) = (
                trajectory.reference(t - h),
                trajectory.reference(t + h),
                trajectory.reference(t),
            );
            let pairs = [
                ("vel", (b.pos - a.pos) / (2.0 * h), m.vel),
                ("acc", (b.vel - a.vel) / (2.0 * h), m.acc),
                ("jerk", (b.acc - a.acc) / (2.0 * h), m.jerk),
                ("snap", (b.jerk - a.jerk) / (2.0 * h), m.snap),
            ];
            for (name, difference, analytic) in pairs {
                let gap = (difference - analytic).norm();
                assert!(
                    gap < 1e-7 * (1.0 + analytic.norm()),
                    "{name} at t = {t}: {analytic:?} vs {difference:?}"
                );
            }
            let yaw = [
                ("yaw_rate", (b.yaw - a.yaw) / (2.0 * h), m.yaw_rate),
                ("yaw_acc", (b.yaw_rate - a.yaw_rate) / (2.0 * h), m.yaw_acc),
            ];
            for (name, difference, analytic) in yaw {
                assert!(
                    (difference - analytic).abs() < 1e-7 * (1.0 + analytic.abs()),
                    "{name} at t = {t}: {analytic} vs {difference}"
                );
            }
        }
    }

    /// The largest |component| of the reference sampled every 10 ms over
    /// [0, `until`].
    pub(super) fn largest_component(trajectory: &impl Trajectory<f64>, until: f64) -> f64 {
        let steps = (until / 0.01).round() as usize;
        (0..=steps)
            .map(|k| trajectory.reference(k as f64 * 0.01))
            .map(|r| {
                let yaw = [r.yaw, r.yaw_rate, r.yaw_acc];
                r.pos
                    .iter()
                    .chain(&r.vel)
                    .chain(&r.acc)
                    .chain(&r.jerk)
                    .chain(&r.snap)
                    .chain(&yaw)
                    .fold(0.0, |m: f64, x| m.max(x.abs()))
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn helix_derivatives_match_finite_differences() {
        let helix = Helix::<f64>::paper();
        let h = 1e-5;
        for t in [0.0, 1.3, 7.7, 19.0] {
            let (a, b, m) = (
                helix.reference(t - h),
                helix.reference(t + h),
                helix.reference(t),
            );
            let d = |x: f64, y: f64| (y - x) / (2.0 * h);
            assert!(((b.pos - a.pos) / (2.0 * h) - m.vel).norm() < 1e-8);
            assert!(((b.vel - a.vel) / (2.0 * h) - m.acc).norm() < 1e-8);
            assert!(((b.acc - a.acc) / (2.0 * h) - m.jerk).norm() < 1e-8);
            assert!(((b.jerk - a.jerk) / (2.0 * h) - m.snap).norm() < 1e-8);
            assert!((d(a.yaw, b.yaw) - m.yaw_rate).abs() < 1e-8);
            assert!((d(a.yaw_rate, b.yaw_rate) - m.yaw_acc).abs() < 1e-8);
        }
        // The peak bounds every component over the run, and is reached.
        let peak = helix.peak(20.0);
        let largest = (0..=2000)
            .map(|k| helix.reference(k as f64 * 0.01))
            .map(|r| {
                let yaw = [r.yaw, r.yaw_rate, r.yaw_acc];
                r.pos
                    .iter()
                    .chain(&r.vel)
                    .chain(&r.acc)
                    .chain(&r.jerk)
                    .chain(&r.snap)
                    .chain(&yaw)
                    .fold(0.0, |m: f64, x| m.max(x.abs()))
            })
            .fold(0.0, f64::max);
        assert!(
            largest <= peak && peak - largest < 1e-9,
            "{largest} vs {peak}"
        );
        let wild = Helix {
            omega: 1e200,
            ..helix
        };
        assert!(!wild.peak(20.0).is_finite() || wild.peak(20.0) > 1e300);
        let r0 = helix.reference(0.0);
        assert!((r0.pos.x - 5.0 * 4.0f64.sin()).abs() < 1e-15);
        assert!((r0.pos.y - 5.0 * 4.0f64.cos()).abs() < 1e-15);
        assert_eq!(r0.pos.z, 1.0);
    }
}
