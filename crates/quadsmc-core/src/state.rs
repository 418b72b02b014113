//! The vehicle state, the reference a trajectory gives, and the lumped
//! disturbance vector Δ1..Δ6.

use nalgebra::{SVector, Vector3};

use crate::real::{lit, Real};

/// The 12-dimensional state `[x, y, z, φ, θ, ψ, ẋ, ẏ, ż, φ̇, θ̇, ψ̇]`
/// (SI units, inertial frame with z up, Euler angles roll-pitch-yaw).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct State<T: Real> {
    /// Position ξ = [x, y, z] (m).
    pub pos: Vector3<T>,
    /// Euler angles Θ = [φ, θ, ψ] (rad).
    pub att: Vector3<T>,
    /// Velocity [ẋ, ẏ, ż] (m/s).
    pub vel: Vector3<T>,
    /// Euler-angle rates [φ̇, θ̇, ψ̇] (rad/s).
    pub rate: Vector3<T>,
}

impl<T: Real> State<T> {
    /// The state at rest at the origin, level.
    pub fn zero() -> Self {
        Self {
            pos: Vector3::zeros(),
            att: Vector3::zeros(),
            vel: Vector3::zeros(),
            rate: Vector3::zeros(),
        }
    }

    /// Table 3's initial state: position [0.5, 0.5, 0] m, angles [0.05,
    /// 0.05, 0.05] rad, velocity [0, 0, 0.01] m/s, at rest in rotation.
    pub fn paper() -> Self {
        Self {
            pos: Vector3::new(lit(0.5), lit(0.5), T::zero()),
            att: Vector3::repeat(lit(0.05)),
            vel: Vector3::new(T::zero(), T::zero(), lit(0.01)),
            rate: Vector3::zeros(),
        }
    }

    /// The state in the project's order `[x, y, z, φ, θ, ψ, ẋ, ẏ, ż, φ̇, θ̇, ψ̇]`.
    pub fn to_vector(&self) -> SVector<T, 12> {
        let (p, a, v, w) = (self.pos, self.att, self.vel, self.rate);
        SVector::from([p.x, p.y, p.z, a.x, a.y, a.z, v.x, v.y, v.z, w.x, w.y, w.z])
    }

    /// The inverse of [`State::to_vector`].
    pub fn from_vector(v: &SVector<T, 12>) -> Self {
        let [x, y, z, phi, theta, psi, vx, vy, vz, p, q, r]: [T; 12] = (*v).into();
        Self {
            pos: Vector3::new(x, y, z),
            att: Vector3::new(phi, theta, psi),
            vel: Vector3::new(vx, vy, vz),
            rate: Vector3::new(p, q, r),
        }
    }

    /// True when every component is finite (no NaN, no infinity).
    pub fn is_finite(&self) -> bool {
        self.to_vector().iter().all(|c| c.is_finite())
    }
}

/// What a trajectory asks for at one instant: position and its first four
/// derivatives, and yaw ψ_d with its first two. The sliding-mode laws read
/// position to acceleration and the yaw terms; jerk and snap are the
/// feedforward of a geometric controller's body rates and accelerations
/// (zero where a trajectory does not give them).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Reference<T: Real> {
    /// ξ_d (m).
    pub pos: Vector3<T>,
    /// ξ̇_d (m/s).
    pub vel: Vector3<T>,
    /// ξ̈_d (m/s²).
    pub acc: Vector3<T>,
    /// ξ⃛_d, the jerk (m/s³).
    pub jerk: Vector3<T>,
    /// ξ⁗_d, the snap (m/s⁴).
    pub snap: Vector3<T>,
    /// ψ_d (rad).
    pub yaw: T,
    /// ψ̇_d (rad/s).
    pub yaw_rate: T,
    /// ψ̈_d (rad/s²).
    pub yaw_acc: T,
}

impl<T: Real> Reference<T> {
    /// Hold `pos` at heading `yaw`: every derivative zero.
    pub fn hold(pos: Vector3<T>, yaw: T) -> Self {
        Self {
            pos,
            vel: Vector3::zeros(),
            acc: Vector3::zeros(),
            jerk: Vector3::zeros(),
            snap: Vector3::zeros(),
            yaw,
            yaw_rate: T::zero(),
            yaw_acc: T::zero(),
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        let vectors = [self.pos, self.vel, self.acc, self.jerk, self.snap];
        vectors.iter().all(|v| v.iter().all(|c| c.is_finite()))
            && self.yaw.is_finite()
            && self.yaw_rate.is_finite()
            && self.yaw_acc.is_finite()
    }
}

/// The lumped disturbance and fault terms of the restructured model:
/// Δ1..Δ3 add to the attitude inputs (`b1(u2 + Δ1)`, …; N, N, N·m) and
/// Δ4..Δ6 add to the translational accelerations (`ẍ = … + Δ4`; m/s²).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Lumped<T: Real> {
    /// [Δ1, Δ2, Δ3].
    pub att: Vector3<T>,
    /// [Δ4, Δ5, Δ6].
    pub pos: Vector3<T>,
}

impl<T: Real> Lumped<T> {
    /// No disturbance.
    pub fn zero() -> Self {
        Self {
            att: Vector3::zeros(),
            pos: Vector3::zeros(),
        }
    }

    /// [Δ1, …, Δ6].
    pub fn to_array(&self) -> [T; 6] {
        [
            self.att.x, self.att.y, self.att.z, self.pos.x, self.pos.y, self.pos.z,
        ]
    }

    /// From [Δ1, …, Δ6].
    pub fn from_array([d1, d2, d3, d4, d5, d6]: [T; 6]) -> Self {
        Self {
            att: Vector3::new(d1, d2, d3),
            pos: Vector3::new(d4, d5, d6),
        }
    }
}
