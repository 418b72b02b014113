//! The rotor frames: where a quadrotor's four rotors sit and which way
//! their reaction torques turn it, for the rigid-body plant
//! ([`crate::model::rigid_body`]) and the allocation
//! ([`crate::control::allocation`]).

use nalgebra::{Vector2, Vector4};

use crate::real::{lit, Real};

/// Where the four rotors sit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// The paper's plus frame, the geometry its mixer implies (z up): rotor
    /// 1 at (−l, 0), 2 at (0, −l), 3 at (l, 0), 4 at (0, l), reaction torque
    /// signs (−, +, −, +), so that l·b(Ω4² − Ω2²), l·b(Ω1² − Ω3²) and
    /// d(−Ω1² + Ω2² − Ω3² + Ω4²) are the roll, pitch and yaw torques of
    /// [`crate::Mixer`].
    Plus,
    /// An X frame in RotorPy's order: rotors at l/√2·(1, 1), (1, −1),
    /// (−1, −1), (−1, 1), reaction torque signs (+, −, +, −).
    X,
}

impl Frame {
    /// The rotors' positions (xᵢ, yᵢ) for arm length `l`, and the signs sᵢ
    /// of their reaction torques about +z.
    pub(crate) fn geometry<T: Real>(self, l: T) -> ([Vector2<T>; 4], Vector4<T>) {
        let one = T::one();
        match self {
            Frame::Plus => (
                [
                    Vector2::new(-l, T::zero()),
                    Vector2::new(T::zero(), -l),
                    Vector2::new(l, T::zero()),
                    Vector2::new(T::zero(), l),
                ],
                Vector4::new(-one, one, -one, one),
            ),
            Frame::X => {
                let a = l * lit(core::f64::consts::FRAC_1_SQRT_2);
                (
                    [
                        Vector2::new(a, a),
                        Vector2::new(a, -a),
                        Vector2::new(-a, -a),
                        Vector2::new(-a, a),
                    ],
                    Vector4::new(one, -one, one, -one),
                )
            }
        }
    }
}
