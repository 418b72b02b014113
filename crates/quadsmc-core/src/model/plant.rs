//! The paper's nonlinear quadrotor model with lumped disturbances.

use nalgebra::{SVector, Vector2, Vector3, Vector4};

use crate::math;
use crate::params::{Coeffs, Params};
use crate::real::Real;
use crate::state::{Lumped, State};

/// The plant: the restructured model of the paper, with its coefficients
/// precomputed from [`Params`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant<T: Real> {
    /// The coefficients aᵢ, bᵢ.
    pub coeffs: Coeffs<T>,
    /// Mass m (kg).
    pub mass: T,
    /// Gravity g (m/s²).
    pub g: T,
}

/// The lateral forces of the thrust u1 tilted by the attitude (paper, after
/// the physical model):
///
/// ```text
/// uₓ = (cosφ sinθ cosψ + sinφ sinψ)·u1
/// u_y = (cosφ sinθ sinψ − sinφ cosψ)·u1
/// ```
pub fn lateral_forces<T: Real>(att: &Vector3<T>, u1: T) -> Vector2<T> {
    thrust_forces(att, u1).xy()
}

/// [`lateral_forces`] and the vertical force cosφ·cosθ·u1, from one
/// sin/cos of each angle.
fn thrust_forces<T: Real>(att: &Vector3<T>, u1: T) -> Vector3<T> {
    let (s_phi, c_phi) = math::sin_cos(att.x);
    let (s_theta, c_theta) = math::sin_cos(att.y);
    let (s_psi, c_psi) = math::sin_cos(att.z);
    Vector3::new(
        (c_phi * s_theta * c_psi + s_phi * s_psi) * u1,
        (c_phi * s_theta * s_psi - s_phi * c_psi) * u1,
        c_phi * c_theta * u1,
    )
}

impl<T: Real> Plant<T> {
    /// The plant of a parameter set.
    pub fn new(params: &Params<T>) -> Self {
        Self {
            coeffs: params.coeffs(),
            mass: params.mass,
            g: params.g,
        }
    }

    /// The state derivative of the restructured model, inputs
    /// `u = [u1, u2, u3, u4]`, residual rotor speed Ω and disturbance Δ:
    ///
    /// ```text
    /// φ̈ = a1·θ̇ψ̇ − a2·θ̇Ω − a3·φ̇ + b1(u2 + Δ1)
    /// θ̈ = a4·φ̇ψ̇ − a5·φ̇Ω − a6·θ̇ + b2(u3 + Δ2)
    /// ψ̈ = a7·φ̇θ̇ − a8·ψ̇ + b3(u4 + Δ3)
    /// ẍ = −a9·ẋ + uₓ/m + Δ4
    /// ÿ = −a10·ẏ + u_y/m + Δ5
    /// z̈ = −a11·ż + (cosφ cosθ/m)·u1 − g + Δ6
    /// ```
    /// returned in the state order `[ẋ, ẏ, ż, φ̇, θ̇, ψ̇, ẍ, ÿ, z̈, φ̈, θ̈, ψ̈]`.
    pub fn derivative(
        &self,
        state: &State<T>,
        u: &Vector4<T>,
        omega_r: T,
        delta: &Lumped<T>,
    ) -> SVector<T, 12> {
        let c = &self.coeffs;
        let (p, q, r) = (state.rate.x, state.rate.y, state.rate.z);
        let v = state.vel;
        let phi_dd = c.a1 * q * r - c.a2 * q * omega_r - c.a3 * p + c.b1 * (u.y + delta.att.x);
        let theta_dd = c.a4 * p * r - c.a5 * p * omega_r - c.a6 * q + c.b2 * (u.z + delta.att.y);
        let psi_dd = c.a7 * p * q - c.a8 * r + c.b3 * (u.w + delta.att.z);

        let f = thrust_forces(&state.att, u.x);
        let x_dd = -c.a9 * v.x + f.x / self.mass + delta.pos.x;
        let y_dd = -c.a10 * v.y + f.y / self.mass + delta.pos.y;
        let z_dd = -c.a11 * v.z + f.z / self.mass - self.g + delta.pos.z;

        SVector::from([
            v.x, v.y, v.z, p, q, r, x_dd, y_dd, z_dd, phi_dd, theta_dd, psi_dd,
        ])
    }
}
