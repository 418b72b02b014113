//! Analytic checks of the wind and actuator-fault models.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)] // tests: a failure is the point

use nalgebra::{Vector3, Vector4};
use quadsmc_core::model::wind::drag_disturbance;
use quadsmc_core::{Actuator, Dryden, Fault, Faults, Gust, Mixer, Params, Pcg32, Wind};

fn hover_inputs(p: &Params<f64>) -> Vector4<f64> {
    Vector4::new(p.mass * p.g, 0.1, -0.2, 0.01)
}

#[test]
fn loss_of_effectiveness_scales_that_rotors_thrust_by_one_minus_f() {
    let p = Params::<f64>::paper();
    let mixer = Mixer::new(&p);
    let u = hover_inputs(&p);
    for actuator in [Actuator::Ideal(mixer), Actuator::Limited(mixer)] {
        let healthy = actuator.apply(&u);
        let mut faults = Faults::none();
        faults
            .push(Fault::LossOfEffectiveness {
                motor: 0,
                fraction: 0.3,
                t0: 10.0,
            })
            .unwrap();
        assert_eq!(faults.apply(9.999, &mixer, &healthy), healthy);
        let faulty = faults.apply(10.0, &mixer, &healthy);
        let w = mixer.squared_speeds(&healthy.inputs);
        let lost = 0.3 * p.thrust_factor * w.x;
        // Rotor 1 sits on +x: it contributes +b·w1 to u1 and u3, −d·w1 to u4.
        approx::assert_relative_eq!(faulty.inputs.x, healthy.inputs.x - lost, epsilon = 1e-9);
        approx::assert_relative_eq!(faulty.inputs.y, healthy.inputs.y, epsilon = 1e-9);
        approx::assert_relative_eq!(faulty.inputs.z, healthy.inputs.z - lost, epsilon = 1e-9);
        approx::assert_relative_eq!(
            faulty.inputs.w,
            healthy.inputs.w + 0.3 * p.drag_factor * w.x,
            epsilon = 1e-12
        );
        assert_eq!(faulty.rotor_speeds, healthy.rotor_speeds);
    }
}

#[test]
fn a_stuck_motor_runs_at_its_speed_and_a_bias_adds_to_u1() {
    let p = Params::<f64>::paper();
    let mixer = Mixer::new(&p);
    let healthy = Actuator::Limited(mixer).apply(&hover_inputs(&p));
    let mut faults = Faults::none();
    faults
        .push(Fault::Stuck {
            motor: 2,
            speed: 300.0,
            t0: 0.0,
        })
        .unwrap();
    let f = faults.apply(1.0, &mixer, &healthy);
    assert_eq!(f.rotor_speeds.z, 300.0);
    let mut expected = healthy.rotor_speeds;
    expected.z = 300.0;
    let want = mixer.inputs(&expected);
    for i in 0..4 {
        approx::assert_relative_eq!(f.inputs[i], want[i], epsilon = 1e-9);
    }
    approx::assert_relative_eq!(
        f.omega_r,
        expected.x - expected.y + expected.z - expected.w,
        epsilon = 1e-9
    );

    let mut bias = Faults::none();
    bias.push(Fault::ThrustBias {
        bias: -1.5,
        t0: 2.0,
    })
    .unwrap();
    assert_eq!(bias.apply(1.0, &mixer, &healthy), healthy);
    let b = bias.apply(2.0, &mixer, &healthy);
    approx::assert_relative_eq!(b.inputs.x, healthy.inputs.x - 1.5, epsilon = 1e-9);
    approx::assert_relative_eq!(b.inputs.z, healthy.inputs.z, epsilon = 1e-9);
}

#[test]
fn the_set_is_bounded_and_bad_motors_are_ignored() {
    let mut faults = Faults::<f64>::none();
    for _ in 0..quadsmc_core::model::faults::MAX_FAULTS {
        faults
            .push(Fault::ThrustBias { bias: 0.0, t0: 0.0 })
            .unwrap();
    }
    assert!(faults
        .push(Fault::ThrustBias { bias: 0.0, t0: 0.0 })
        .is_err());
    let p = Params::<f64>::paper();
    let mixer = Mixer::new(&p);
    let healthy = Actuator::Ideal(mixer).apply(&hover_inputs(&p));
    let mut odd = Faults::none();
    odd.push(Fault::Stuck {
        motor: 9,
        speed: 1.0,
        t0: 0.0,
    })
    .unwrap();
    let out = odd.apply(1.0, &mixer, &healthy);
    approx::assert_relative_eq!(out.inputs.x, healthy.inputs.x, epsilon = 1e-9);
}

#[test]
fn dryden_output_variance_is_sigma_squared_at_any_rate() {
    let sigma = Vector3::new(1.5, 1.0, 0.5);
    let d = Dryden {
        sigma,
        length: Vector3::new(30.0, 30.0, 5.0),
        airspeed: 5.0,
    };
    for dt in [1e-3, 1e-2] {
        let mut wind = Wind::new(Vector3::zeros(), None, Some(d), 3);
        let n = 2_000_000;
        let mut sum = Vector3::zeros();
        let mut sq = Vector3::zeros();
        for _ in 0..n {
            let v = wind.step(dt);
            sum += v;
            sq += v.component_mul(&v);
        }
        let mean = sum / n as f64;
        let var = sq / n as f64 - mean.component_mul(&mean);
        for i in 0..3 {
            let rel = var[i] / (sigma[i] * sigma[i]);
            assert!(
                (rel - 1.0).abs() < 0.15,
                "dt {dt}, axis {i}: var/σ² = {rel}"
            );
        }
    }
}

#[test]
fn the_gaussian_has_unit_variance_and_the_wind_is_seeded() {
    let mut rng = Pcg32::new(1, 2);
    let n = 200_000;
    let xs: Vec<f64> = (0..n).map(|_| rng.gaussian()).collect();
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
    assert!(
        mean.abs() < 0.01 && (var - 1.0).abs() < 0.02,
        "{mean} {var}"
    );
    let d = Dryden {
        sigma: Vector3::repeat(1.0),
        length: Vector3::repeat(10.0),
        airspeed: 5.0,
    };
    let mut a = Wind::new(Vector3::zeros(), None, Some(d), 9);
    let mut b = Wind::new(Vector3::zeros(), None, Some(d), 9);
    let mut c = Wind::new(Vector3::zeros(), None, Some(d), 10);
    let (va, vb, vc) = (a.step(0.01), b.step(0.01), c.step(0.01));
    assert_eq!(va, vb);
    assert_ne!(va, vc);
    // f32 runs the same model natively.
    let mut w32 = Wind::<f32>::new(
        Vector3::zeros(),
        None,
        Some(Dryden {
            sigma: Vector3::repeat(1.0),
            length: Vector3::repeat(10.0),
            airspeed: 5.0,
        }),
        9,
    );
    assert!(w32.step(0.01).iter().all(|x| x.is_finite()));
}

#[test]
fn mean_wind_and_gust_through_the_drag_model() {
    let p = Params::<f64>::paper();
    let gust = Gust {
        start: 1.0,
        rise: 1.0,
        duration: 3.0,
        velocity: Vector3::new(10.0, 0.0, 0.0),
    };
    let mut wind = Wind::new(Vector3::new(1.0, 2.0, 3.0), Some(gust), None, 0);
    assert_eq!(wind.step(0.5), Vector3::new(1.0, 2.0, 3.0));
    assert_eq!(
        gust.velocity(1.5).x,
        5.0 * (1.0 - (std::f64::consts::PI * 0.5).cos())
    );
    assert_eq!(gust.velocity(2.5).x, 10.0);
    assert_eq!(gust.velocity(4.0).x, 0.0);
    let delta = drag_disturbance(&p, &Vector3::new(1.0, 2.0, 3.0));
    assert_eq!(delta.att, Vector3::zeros());
    approx::assert_relative_eq!(delta.pos.x, p.k_x / p.mass);
    approx::assert_relative_eq!(delta.pos.y, 2.0 * p.k_y / p.mass);
    approx::assert_relative_eq!(delta.pos.z, 3.0 * p.k_z / p.mass);
}

/// MIL-F-8785C's low-altitude model at h = 1000 ft, where its
/// 0.177 + 0.000823·h is 1: σ_u = σ_v = σ_w = 0.1·W20 and L_u = L_v = L_w
/// = h; and at the 10 ft floor for anything lower.
#[test]
fn dryden_low_altitude_at_1000_ft_has_equal_axes() {
    let moderate = Dryden::<f64>::low_altitude(30.0, 304.8, 5.0);
    let sigma = 3.0 * 0.514_444;
    for i in 0..3 {
        assert!(
            (moderate.sigma[i] - sigma).abs() < 1e-12,
            "{:?}",
            moderate.sigma
        );
        assert!(
            (moderate.length[i] - 304.8).abs() < 1e-9,
            "{:?}",
            moderate.length
        );
    }
    assert_eq!(moderate.airspeed, 5.0);
    assert_eq!(
        Dryden::<f64>::low_altitude(30.0, 0.0, 5.0),
        Dryden::<f64>::low_altitude(30.0, 3.048, 5.0)
    );
    let low = Dryden::<f64>::low_altitude(30.0, 3.048, 5.0);
    assert!(low.sigma.x > low.sigma.z && low.length.x > low.length.z);
}
