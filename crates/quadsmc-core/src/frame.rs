//! The rotor frames: where a quadrotor's four rotors sit and which way
//! their reaction torques turn it, for the rigid-body plant
//! ([`crate::model::rigid_body`]) and the allocation
//! ([`crate::control::allocation`]).

use nalgebra::{Matrix4, Vector2, Vector4};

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
    fn geometry<T: Real>(self, l: T) -> ([Vector2<T>; 4], Vector4<T>) {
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

    /// The effectiveness B of the frame for arm length `l`, thrust factor
    /// `b` and drag factor `d`: (T, τx, τy, τz) = B·(Ω1², …, Ω4²), column i
    /// (b, yᵢ·b, −xᵢ·b, sᵢ·d) for rotor i at (xᵢ, yᵢ) with reaction torque
    /// sign sᵢ.
    pub fn effectiveness<T: Real>(self, l: T, b: T, d: T) -> Matrix4<T> {
        let (positions, signs) = self.geometry(l);
        let mut m = Matrix4::zeros();
        for (i, (r, s)) in positions.iter().zip(signs.iter()).enumerate() {
            m.set_column(i, &Vector4::new(b, r.y * b, -r.x * b, *s * d));
        }
        m
    }

    /// The signs sᵢ of the rotors' reaction torques about +z.
    pub fn yaw_signs<T: Real>(self) -> Vector4<T> {
        self.geometry(T::one()).1
    }
}
