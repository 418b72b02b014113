//! Rotation matrices and the forms an attitude comes in: the matrix of
//! ZYX Euler angles and the angles of a matrix, and the vee map of a
//! skew-symmetric matrix. What the laws written on rotations (the
//! geometric controller, [`crate::control::se3`]) need of the attitude;
//! the paper's laws work on the angles themselves.
//!
//! Convention (the plant's, ../shared/DESIGN.md): R maps body to inertial
//! coordinates, R = R_z(ψ)·R_y(θ)·R_x(φ), its columns the body axes
//! b1, b2, b3 in the inertial frame (z up).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::math;
use crate::real::{lit, Real};

/// R = R_z(ψ)·R_y(θ)·R_x(φ) of `att` = [φ, θ, ψ]:
///
/// ```text
///     ⎡ cψcθ   cψsθsφ − sψcφ   cψsθcφ + sψsφ ⎤
/// R = ⎢ sψcθ   sψsθsφ + cψcφ   sψsθcφ − cψsφ ⎥
///     ⎣ −sθ        cθsφ            cθcφ      ⎦
/// ```
pub fn from_euler<T: Real>(att: &Vector3<T>) -> Matrix3<T> {
    let (sf, cf) = math::sin_cos(att.x);
    let (st, ct) = math::sin_cos(att.y);
    let (sp, cp) = math::sin_cos(att.z);
    Matrix3::new(
        cp * ct,
        cp * st * sf - sp * cf,
        cp * st * cf + sp * sf,
        sp * ct,
        sp * st * sf + cp * cf,
        sp * st * cf - cp * sf,
        -st,
        ct * sf,
        ct * cf,
    )
}

/// The ZYX angles [φ, θ, ψ] of a rotation matrix (the inverse of
/// [`from_euler`] for |θ| < 90°):
///
/// ```text
/// φ = atan2(R₃₂, R₃₃),  θ = atan2(−R₃₁, ‖(R₃₂, R₃₃)‖),  ψ = atan2(R₂₁, R₁₁)
/// ```
///
/// θ from atan2 keeps its digits near ±90°, as
/// [`crate::control::measurement::euler_angles`] does for a quaternion.
pub fn to_euler<T: Real>(r: &Matrix3<T>) -> Vector3<T> {
    let (r32, r33) = (r[(2, 1)], r[(2, 2)]);
    Vector3::new(
        math::atan2(r32, r33),
        math::atan2(-r[(2, 0)], math::sqrt(r32 * r32 + r33 * r33)),
        math::atan2(r[(1, 0)], r[(0, 0)]),
    )
}

/// The rotation matrix of a unit quaternion q = w + xi + yj + zk (body to
/// inertial):
///
/// ```text
///     ⎡ 1 − 2(y² + z²)   2(xy − wz)       2(xz + wy)     ⎤
/// R = ⎢ 2(xy + wz)       1 − 2(x² + z²)   2(yz − wx)     ⎥
///     ⎣ 2(xz − wy)       2(yz + wx)       1 − 2(x² + y²) ⎦
/// ```
pub fn from_quaternion<T: Real>(q: &UnitQuaternion<T>) -> Matrix3<T> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let one = T::one();
    let two = one + one;
    Matrix3::new(
        one - two * (y * y + z * z),
        two * (x * y - w * z),
        two * (x * z + w * y),
        two * (x * y + w * z),
        one - two * (x * x + z * z),
        two * (y * z - w * x),
        two * (x * z - w * y),
        two * (y * z + w * x),
        one - two * (x * x + y * y),
    )
}

/// The vector of the antisymmetric part of `m`, vee(½(m − mᵀ)) =
/// ½[m₃₂ − m₂₃, m₁₃ − m₃₁, m₂₁ − m₁₂]: for a skew-symmetric matrix
/// ŝ (ŝ·v = s × v) it is s.
pub fn vee_antisymmetric<T: Real>(m: &Matrix3<T>) -> Vector3<T> {
    let half = T::one() / (T::one() + T::one());
    Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * half
}

/// q = q_z(ψ)·q_y(θ)·q_x(φ) of Euler angles [φ, θ, ψ] (ZYX), from the
/// half angles by the crate's own sine and cosine (nalgebra's
/// `from_euler_angles` would reach libm's `sincosf`, which computes in
/// f64 on a Cortex-M4F); the inverse of [`crate::control::measurement::euler_angles`]:
/// w = c_φc_θc_ψ + s_φs_θs_ψ, x = s_φc_θc_ψ − c_φs_θs_ψ,
/// y = c_φs_θc_ψ + s_φc_θs_ψ, z = c_φc_θs_ψ − s_φs_θc_ψ (of the half angles).
pub fn quaternion_from_euler<T: Real>(att: &Vector3<T>) -> UnitQuaternion<T> {
    let half = lit::<T>(0.5);
    let (sr, cr) = math::sin_cos(att.x * half);
    let (sp, cp) = math::sin_cos(att.y * half);
    let (sy, cy) = math::sin_cos(att.z * half);
    UnitQuaternion::new_unchecked(Quaternion::new(
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trips_and_matches_nalgebra() {
        let att = Vector3::new(0.3, -0.7, 2.9);
        let r = from_euler(&att);
        let theirs = UnitQuaternion::from_euler_angles(att.x, att.y, att.z);
        assert!((r - theirs.to_rotation_matrix().into_inner()).norm() < 1e-15);
        assert!((r - from_quaternion(&theirs)).norm() < 1e-15);
        assert!((to_euler(&r) - att).norm() < 1e-14);
    }

    /// The half-angle quaternion is nalgebra's ZYX one (which the firmware
    /// cannot call without f64 code), to rounding.
    #[test]
    fn quaternion_from_euler_is_the_zyx_rotation() {
        for att in [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(0.3, -0.7, 2.9),
            Vector3::new(-1.2, 1.4, -3.1),
        ] {
            let (a, b) = (
                quaternion_from_euler::<f64>(&att).coords,
                UnitQuaternion::from_euler_angles(att.x, att.y, att.z).coords,
            );
            assert!((a - b).norm().min((a + b).norm()) < 1e-15, "{att:?}");
        }
    }

    #[test]
    fn vee_inverts_the_hat_map() {
        let s = Vector3::new(0.1, -2.0, 3.5);
        let hat = s.cross_matrix();
        assert_eq!(vee_antisymmetric(&hat), s);
        // The symmetric part is dropped.
        let sym = Matrix3::new(1.0, 2.0, 3.0, 2.0, 5.0, 6.0, 3.0, 6.0, 9.0);
        assert!((vee_antisymmetric(&(hat + sym)) - s).norm() < 1e-15);
    }
}
