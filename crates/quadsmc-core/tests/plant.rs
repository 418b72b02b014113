//! The plant against the paper's physical model and a hover case.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

mod common;

use approx::assert_relative_eq;
use nalgebra::{Vector3, Vector4};
use quadsmc_core::model::plant::lateral_forces;
use quadsmc_core::{Lumped, Params, Plant, Real, State};

/// A small deterministic generator for test states (xorshift64*).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * x
    }
    fn vector(&mut self, r: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(-r, r),
            self.uniform(-r, r),
            self.uniform(-r, r),
        )
    }
}

fn hover_is_equilibrium<T: Real>() {
    let params = Params::<T>::paper();
    let plant = Plant::new(&params);
    let u = Vector4::new(params.weight(), T::zero(), T::zero(), T::zero());
    let d = plant.derivative(&State::zero(), &u, T::zero(), &Lumped::zero());
    assert!(d.iter().all(|c| c.abs() < nalgebra::convert(1e-6)), "{d:?}");
}

#[test]
fn hover_thrust_level_gives_zero_acceleration_f64() {
    hover_is_equilibrium::<f64>();
}

#[test]
fn hover_thrust_level_gives_zero_acceleration_f32() {
    hover_is_equilibrium::<f32>();
}

/// The paper's first (physical) model, written from its symbols directly.
fn physical_model(
    p: &Params<f64>,
    s: &State<f64>,
    u: &Vector4<f64>,
    om: f64,
    d: &Lumped<f64>,
) -> [f64; 6] {
    let (dp, dq, dr) = (s.rate.x, s.rate.y, s.rate.z);
    let (phi, theta) = (s.att.x, s.att.y);
    let lat = lateral_forces(&s.att, u.x);
    [
        dq * dr * (p.iy - p.iz) / p.ix - p.jr / p.ix * dq * om
            + p.arm_length / p.ix * (u.y + d.att.x)
            - p.k_phi / p.ix * dp,
        dp * dr * (p.iz - p.ix) / p.iy
            + p.jr / p.iy * dp * om
            + p.arm_length / p.iy * (u.z + d.att.y)
            - p.k_theta / p.iy * dq,
        dp * dq * (p.ix - p.iy) / p.iz + (u.w + d.att.z) / p.iz - p.k_psi / p.iz * dr,
        lat.x / p.mass - p.k_x / p.mass * s.vel.x + d.pos.x,
        lat.y / p.mass - p.k_y / p.mass * s.vel.y + d.pos.y,
        phi.cos() * theta.cos() / p.mass * u.x - p.g - p.k_z / p.mass * s.vel.z + d.pos.z,
    ]
}

#[test]
fn restructured_model_equals_physical_model_on_random_states() {
    // Unequal inertias so every coupling coefficient a1, a4, a7 is non-zero.
    let params = Params {
        ix: 0.9,
        iy: 1.4,
        iz: 2.1,
        jr: 3e-3,
        ..Params::paper()
    };
    let plant = Plant::new(&params);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..1000 {
        let state = State {
            pos: rng.vector(10.0),
            att: rng.vector(1.2),
            vel: rng.vector(5.0),
            rate: rng.vector(3.0),
        };
        let u = Vector4::new(
            rng.uniform(0.0, 40.0),
            rng.uniform(-5.0, 5.0),
            rng.uniform(-5.0, 5.0),
            rng.uniform(-1.0, 1.0),
        );
        let om = rng.uniform(-800.0, 800.0);
        let delta = Lumped {
            att: rng.vector(1.0),
            pos: rng.vector(1.0),
        };
        let d = plant.derivative(&state, &u, om, &delta);
        let expected = physical_model(&params, &state, &u, om, &delta);
        let [x_dot, y_dot, z_dot, phi_dot, theta_dot, psi_dot, ..]: [f64; 12] = d.into();
        assert_eq!(
            [x_dot, y_dot, z_dot],
            [state.vel.x, state.vel.y, state.vel.z]
        );
        assert_eq!(
            [phi_dot, theta_dot, psi_dot],
            [state.rate.x, state.rate.y, state.rate.z]
        );
        let accelerations = [d[9], d[10], d[11], d[6], d[7], d[8]];
        for (got, want) in accelerations.iter().zip(expected) {
            assert_relative_eq!(*got, want, epsilon = 1e-12, max_relative = 1e-12);
        }
    }
}

#[test]
fn a5_carries_the_sign_of_the_physical_gyroscopic_term() {
    let c = Params::<f64>::paper().coeffs();
    assert!(c.a2 > 0.0 && c.a5 < 0.0);
    assert_relative_eq!(c.a2, -c.a5);
}

#[test]
fn validate_names_the_bad_parameter() {
    let bad = Params {
        mass: -1.0,
        ..Params::<f64>::paper()
    };
    let err = bad.validate().unwrap_err();
    assert_eq!(err.field, "mass");
    assert_eq!(err.to_string(), "params.mass = -1: must be > 0");
    let nan = Params {
        k_z: f64::NAN,
        ..Params::<f64>::paper()
    };
    assert_eq!(nan.validate().unwrap_err().field, "k_z");
    let empty = Params {
        omega_min: 800.0,
        ..Params::<f64>::paper()
    };
    assert_eq!(empty.validate().unwrap_err().field, "omega_max");
    assert!(Params::<f64>::paper().validate().is_ok());
}

#[test]
fn parameters_are_reachable_by_field_name() {
    let mut p = Params::<f64>::paper();
    assert_eq!(p.get("mass"), Some(2.0));
    assert_eq!(p.get("omega_max"), Some(700.0));
    assert_eq!(p.get("nope"), None);
    for (name, slot) in p.fields_mut() {
        if name == "iz" {
            *slot = 3.0;
        }
    }
    assert_eq!(p.iz, 3.0);
    assert!(p.fields().iter().all(|(n, v)| p.get(n) == Some(*v)));
}
