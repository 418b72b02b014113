//! What a controller measures: the gyro's body rates converted to the
//! Euler-angle rates of the paper's laws, and the attitude from a unit
//! quaternion, against an independent reference (finite differences of a
//! rotation built by nalgebra).
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

use core::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use quadsmc_core::control::measurement::{body_rates, euler_angles, euler_rates};
use quadsmc_core::model::plant::lateral_forces;
use quadsmc_core::real::wrap_angle;
use quadsmc_core::Measurement;

/// R_z(ψ)·R_y(θ)·R_x(φ) from elementary rotations.
fn zyx(phi: f64, theta: f64, psi: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), psi)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), theta)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), phi)
}

/// nalgebra's `from_euler_angles(φ, θ, ψ)` is R_z(ψ)·R_y(θ)·R_x(φ), body to
/// inertial, and its third column times u1 is the thrust the plant's
/// `lateral_forces` (and cosφ·cosθ·u1 vertically) uses: the finite
/// differences below are taken on the plant's convention.
#[test]
fn nalgebra_euler_angles_are_the_plants_convention() {
    for (phi, theta, psi) in [
        (0.3, -0.4, 1.1),
        (-1.2, 0.9, -2.8),
        (2.5, 1.1, 0.2),
        (0.0, 0.0, 3.0),
    ] {
        let r = Rotation3::from_euler_angles(phi, theta, psi);
        let diff = (r.matrix() - zyx(phi, theta, psi).matrix()).abs().max();
        assert!(diff < 1e-15, "({phi}, {theta}, {psi}): {diff}");
        let u1 = 17.0;
        let thrust = r * Vector3::z() * u1;
        let lateral = lateral_forces(&Vector3::new(phi, theta, psi), u1);
        assert!(
            (thrust.xy() - lateral).norm() < 1e-13,
            "{thrust} vs {lateral}"
        );
        assert!((thrust.z - phi.cos() * theta.cos() * u1).abs() < 1e-13);
    }
}

/// Smooth angle functions, |θ| ≤ 1.1 < 1.2 (away from the singularity of
/// W at ±90°), and their analytic derivatives.
fn angles(t: f64) -> Vector3<f64> {
    Vector3::new(
        0.8 * (1.3 * t).sin() + 0.2,
        1.1 * (0.7 * t + 0.3).sin(),
        2.5 * (0.9 * t).cos() + 0.4 * t,
    )
}

fn angle_rates(t: f64) -> Vector3<f64> {
    Vector3::new(
        0.8 * 1.3 * (1.3 * t).cos(),
        1.1 * 0.7 * (0.7 * t + 0.3).cos(),
        -2.5 * 0.9 * (0.9 * t).sin() + 0.4,
    )
}

fn rotation(t: f64) -> Matrix3<f64> {
    let a = angles(t);
    *Rotation3::from_euler_angles(a.x, a.y, a.z).matrix()
}

/// The body rates ω of the rotation at `t`: [ω]× = Rᵀ·Ṙ, Ṙ by central
/// differences with step `h`; ω from the skew part.
fn body_rates_by_differences(t: f64, h: f64) -> Vector3<f64> {
    let r_dot = (rotation(t + h) - rotation(t - h)) / (2.0 * h);
    let w = rotation(t).transpose() * r_dot;
    Vector3::new(
        0.5 * (w[(2, 1)] - w[(1, 2)]),
        0.5 * (w[(0, 2)] - w[(2, 0)]),
        0.5 * (w[(1, 0)] - w[(0, 1)]),
    )
}

/// Euler rates from the gyro's rates of a simulated rotation equal the
/// derivatives of its angles. The central difference errs by O(h²·|R⃛|)
/// ≈ 10⁻¹² and by rounding, a few ε/h ≈ 10⁻¹⁰ per entry, which 1/cosθ
/// (up to 2.2 at |θ| = 1.1) amplifies; measured worst error 5.1·10⁻⁹ rad/s
/// over the 2000 instants, against the 10⁻⁷ bound.
#[test]
fn euler_rates_of_gyro_rates_match_the_angle_derivatives() {
    let h = 1e-6;
    let mut worst = 0.0_f64;
    for k in 0..2000 {
        let t = k as f64 * 0.01;
        let att = angles(t);
        assert!(att.y.abs() < 1.2);
        let omega = body_rates_by_differences(t, h);
        let got = euler_rates(&att, &omega);
        let err = (got - angle_rates(t)).abs().max();
        worst = worst.max(err);
        assert!(err < 1e-7, "t = {t}: {got} vs {}", angle_rates(t));
    }
    println!("worst |Θ̇ − W·ω| = {worst:e} rad/s");
    // The test would notice a wrong convention: the body rates are not the
    // Euler rates (they differ by far more than the tolerance).
    let t = 1.0;
    let omega = body_rates_by_differences(t, h);
    assert!((omega - angle_rates(t)).abs().max() > 0.1);
}

/// The inverse of a random W, within `tol` relative to the rates' size.
fn assert_inverse(att: Vector3<f64>, rates: Vector3<f64>, tol: f64) {
    let scale = 1.0 + rates.abs().max();
    let back = euler_rates(&att, &body_rates(&att, &rates));
    assert!(
        (back - rates).abs().max() < tol * scale,
        "{back} vs {rates}"
    );
    let forth = body_rates(&att, &euler_rates(&att, &rates));
    let c = att.y.cos();
    assert!(
        (forth - rates).abs().max() < tol * scale / c,
        "{forth} vs {rates}"
    );
}

fn vec3(lo: f64, hi: f64) -> impl Strategy<Value = Vector3<f64>> {
    [lo..hi, lo..hi, lo..hi].prop_map(|[x, y, z]| Vector3::new(x, y, z))
}

/// Angles φ ∈ (−π, π], θ ∈ (−π/2 + 0.01, π/2 − 0.01), ψ ∈ (−π, π].
fn attitude() -> impl Strategy<Value = Vector3<f64>> {
    let theta_max = FRAC_PI_2 - 0.01;
    (-PI..=PI, -theta_max..theta_max, -PI..=PI).prop_map(|(phi, theta, psi): (f64, f64, f64)| {
        // (−π, π]: −π is the same angle as π.
        let open = |x: f64| if x == -PI { PI } else { x };
        Vector3::new(open(phi), theta, open(psi))
    })
}

/// |a − b| of two angles, as angles (mod 2π).
fn angle_gap(a: f64, b: f64) -> f64 {
    wrap_angle(a - b).abs()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Both ways, to 10⁻¹² of the rates (measured: 1.0·10⁻¹⁵).
    #[test]
    fn body_rates_inverts_euler_rates(
        att in (-PI..PI, -1.4..1.4f64, -PI..PI), rates in vec3(-10.0, 10.0)
    ) {
        assert_inverse(Vector3::new(att.0, att.1, att.2), rates, 1e-12);
    }

    /// f64: the angles back to 10⁻⁹. Near θ = ±(π/2 − 0.01) the atan2 of φ
    /// and ψ (whose arguments scale with cosθ ≈ 0.01) lose two digits;
    /// measured worst 5.9·10⁻¹⁴ (2·10⁶ random attitudes).
    #[test]
    fn quaternion_to_euler_round_trip_f64(att in attitude()) {
        let q = UnitQuaternion::from_euler_angles(att.x, att.y, att.z);
        let back = euler_angles(&q);
        prop_assert!(angle_gap(back.x, att.x) < 1e-9, "φ: {} vs {}", back.x, att.x);
        prop_assert!((back.y - att.y).abs() < 1e-9, "θ: {} vs {}", back.y, att.y);
        prop_assert!(angle_gap(back.z, att.z) < 1e-9, "ψ: {} vs {}", back.z, att.z);
        // Inside [−π, π] as atan2 gives them.
        prop_assert!(back.iter().all(|a| a.abs() <= PI));
    }

    /// f32, through the f32-native atan2: 10⁻⁵ rad while cosθ ≥ 0.1
    /// (|θ| ≤ 84°). Closer to the gimbal limit the errors of φ and ψ grow
    /// as 1/cosθ: the rounding of the f32 quaternion (~6·10⁻⁸) is divided
    /// by cosθ in their atan2s, whose arguments scale with cosθ (θ, from
    /// atan2 of sinθ and cosθ, keeps its accuracy). Measured with θ from
    /// asin, over 2·10⁶ random attitudes: error·cosθ ≤ 4.9·10⁻⁷ (worst
    /// 3.1·10⁻⁵ at cosθ = 0.01), so the bound is max(10⁻⁵, 10⁻⁶/cosθ).
    #[test]
    fn quaternion_to_euler_round_trip_f32(att in attitude()) {
        let a = att.map(|x| x as f32);
        let q = UnitQuaternion::from_euler_angles(a.x, a.y, a.z);
        let back = euler_angles(&q).map(f64::from);
        let a = a.map(f64::from);
        let tol = (1e-6 / a.y.cos()).max(1e-5);
        prop_assert!(angle_gap(back.x, a.x) < tol, "φ: {} vs {}", back.x, a.x);
        prop_assert!((back.y - a.y).abs() < tol, "θ: {} vs {}", back.y, a.y);
        prop_assert!(angle_gap(back.z, a.z) < tol, "ψ: {} vs {}", back.z, a.z);
    }

    /// A measurement from a quaternion is the one from the Euler angles it
    /// holds (exactly when built from `euler_angles(q)`, and within the
    /// round trip's error of the angles the quaternion was made from) with
    /// the quaternion kept: its rotation is the quaternion's, and the body
    /// rates are the gyro's as given.
    #[test]
    fn measurement_from_quaternion_is_from_body_rates_with_its_angles(
        att in attitude(), omega in vec3(-5.0, 5.0), pos in vec3(-50.0, 50.0), vel in vec3(-10.0, 10.0)
    ) {
        let q = UnitQuaternion::from_euler_angles(att.x, att.y, att.z);
        let m = Measurement::from_quaternion(pos, vel, &q, omega);
        let by_angles = Measurement::from_body_rates(pos, vel, euler_angles(&q), omega);
        prop_assert_eq!(m, Measurement { quaternion: Some(q), ..by_angles });
        prop_assert_eq!(by_angles.quaternion, None);
        prop_assert_eq!(m.body_rates, omega);
        let r = q.to_rotation_matrix().into_inner();
        prop_assert!((m.rotation() - r).abs().max() < 1e-15);
        prop_assert!((by_angles.rotation() - r).abs().max() < 1e-12);
        let direct = Measurement::from_body_rates(pos, vel, att, omega);
        prop_assert_eq!((m.pos, m.vel), (pos, vel));
        for i in 0..3 {
            prop_assert!(angle_gap(m.att[i], direct.att[i]) < 1e-9);
        }
        // W's derivative grows as 1/cos²θ near the limit: the rates'
        // tolerance with it (measured: error·cos²θ/(1 + |ω|) ≤ 3.8·10⁻¹⁴).
        let c = att.y.cos();
        let tol = 1e-9 * (1.0 + omega.abs().max()) / (c * c);
        prop_assert!((m.euler_rates - direct.euler_rates).abs().max() < tol,
            "{} vs {}", m.euler_rates, direct.euler_rates);
    }
}

/// A level vehicle's gyro rates are its Euler rates, and `from_state`
/// passes the state's rates through unchanged.
#[test]
fn level_rates_pass_through() {
    let att = Vector3::new(0.0, 0.0, 1.3);
    let omega = Vector3::new(0.1, -0.2, 0.3);
    assert_eq!(euler_rates(&att, &omega), omega);
    assert_eq!(body_rates(&att, &omega), omega);
    let state = quadsmc_core::State {
        pos: Vector3::new(1.0, 2.0, 3.0),
        att: Vector3::new(0.1, 0.2, 0.3),
        vel: Vector3::new(-1.0, 0.5, 0.0),
        rate: omega,
    };
    let m = Measurement::from_state(&state);
    assert_eq!(
        (m.pos, m.vel, m.att, m.euler_rates),
        (state.pos, state.vel, state.att, state.rate)
    );
    // Its body rates are the state's rates converted once, no quaternion.
    assert_eq!(m.body_rates, body_rates(&state.att, &state.rate));
    assert_eq!(m.quaternion, None);
}
