//! The gain rule: identity on the paper's vehicle, the documented factors
//! on the real presets, and exact errors on bad rates and vehicles.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)]

use approx::assert_relative_eq;
use nalgebra::Vector3;
use quadsmc_core::frame::Frame;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::tuning::scaling::{Authority, Scaling};
use quadsmc_core::{
    AsmcGains, BsmcGains, CascadeOptions, Limits, PcBounds, PcGains, Problem, SbcGains, Section,
};

#[test]
fn on_the_papers_vehicle_at_1_khz_the_rule_gives_the_papers_values() {
    let s = Scaling::<f64>::new(&Vehicle::paper(), 1000.0, 1000.0).unwrap();
    assert_eq!((s.bandwidths.attitude, s.bandwidths.position), (1.0, 1.0));
    assert_eq!(s.input_gain_ratio, Vector3::repeat(1.0));
    assert_eq!(s.authority_ratio, Vector3::repeat(1.0));
    assert_eq!(s.climb_ratio, 1.0);
    assert_eq!(s.pc_gains(&PcGains::paper()), PcGains::paper());
    assert_eq!(s.pc_bounds(&PcBounds::default()), PcBounds::default());
    assert_eq!(s.sbc_gains(&SbcGains::paper()), SbcGains::paper());
    assert_eq!(s.bsmc_gains(&BsmcGains::paper()), BsmcGains::paper());
    assert_eq!(s.asmc_gains(&AsmcGains::paper()), AsmcGains::paper());
}

#[test]
fn authority_is_half_the_span_of_each_input() {
    // Plus frame: u2 = b(Ω4² − Ω2²) spans ±b·Ω_max²; u4 = d(−w1 + w2 − w3 + w4)
    // spans ±2d·Ω_max².
    let p = Vehicle::<f64>::paper().params;
    let a = Authority::new(&p, Frame::Plus).unwrap();
    let w = p.omega_max * p.omega_max;
    assert_relative_eq!(a.torque.x, p.thrust_factor * w, max_relative = 1e-12);
    assert_relative_eq!(a.torque.z, 2.0 * p.drag_factor * w, max_relative = 1e-12);
    assert_relative_eq!(a.thrust.1, 4.0 * p.thrust_factor * w, max_relative = 1e-12);
    assert_relative_eq!(a.climb, a.thrust.1 / p.mass - p.g, max_relative = 1e-12);
    // X frame: each rotor sits l/√2 off both axes, so u2 spans ±√2·b·Ω_max².
    let x = Vehicle::<f64>::x500().params;
    let a = Authority::new(&x, Frame::X).unwrap();
    let w = x.omega_max * x.omega_max;
    assert_relative_eq!(
        a.torque.x,
        2f64.sqrt() * x.thrust_factor * w,
        max_relative = 1e-12
    );
    assert_relative_eq!(a.torque.y, a.torque.x, max_relative = 1e-12);
}

#[test]
fn the_motors_and_the_loop_rates_set_each_loops_bandwidth() {
    // Crazyflie: 72 ms motors. The attitude loop is clipped where its
    // motor lag and hold cost 30° at its crossover: c = λ = ω_att on every
    // axis (ω_att < λ* = 10), crossover ω_att·√(2 + √5).
    let cf = Scaling::<f64>::new(&Vehicle::crazyflie(), 100.0, 500.0).unwrap();
    let w_att = cf.bandwidths.attitude_limit();
    let crossover = w_att * (2.0 + 5f64.sqrt()).sqrt();
    let lag = (crossover * 0.072).atan() + crossover / 1000.0;
    assert_relative_eq!(lag, std::f64::consts::FRAC_PI_6, max_relative = 1e-9);
    assert_relative_eq!(w_att, 18.0 * cf.bandwidths.attitude, max_relative = 1e-12);
    // Both loops slower than the paper's, the position loop's more (its
    // command filter slows with the attitude loop), neither to nothing.
    let x500 = Scaling::<f64>::new(&Vehicle::x500(), 100.0, 500.0).unwrap();
    for s in [&cf, &x500] {
        let b = s.bandwidths;
        assert!(b.position < b.attitude && b.attitude < 1.0, "{b:?}");
    }
    // The x500's 25 ms spin-down leaves it faster loops than the
    // Crazyflie's 72 ms.
    assert!(x500.bandwidths.attitude > 2.0 * cf.bandwidths.attitude);
    assert!(x500.bandwidths.position > 2.0 * cf.bandwidths.position);
    // Ideal motors: a slow position loop clips the position loop alone; a
    // slow attitude loop (its hold) clips both.
    let paper = Vehicle::<f64>::paper();
    let slow_position = Scaling::new(&paper, 20.0, 1000.0).unwrap().bandwidths;
    assert_eq!(slow_position.attitude, 1.0);
    assert!(slow_position.position < 1.0);
    let slow_attitude = Scaling::new(&paper, 1000.0, 20.0).unwrap().bandwidths;
    assert!(slow_attitude.attitude < 1.0 && slow_attitude.position < 1.0);
}

#[test]
fn each_gain_moves_by_its_own_factor() {
    let s = Scaling::<f64>::new(&Vehicle::crazyflie(), 100.0, 500.0).unwrap();
    let cf = Vehicle::<f64>::crazyflie().params;
    let (a, p) = (s.bandwidths.attitude, s.bandwidths.position);
    let (a2, p2) = (a * a, p * p);
    // r_b = b*/b with b = l/Ix: 0.16 against 0.043/1.43e-5.
    let r = 0.2 / 1.25 / (cf.arm_length / cf.ix);
    assert_relative_eq!(s.input_gain_ratio.x, r, max_relative = 1e-12);
    let paper = PcGains::paper();
    let g = s.pc_gains(&paper);
    // Each loop's rates clipped at its level: the fast ones moved, the
    // slow ones kept (λ_pos = 1 is below the position loop's level).
    let (w_att, w_pos) = (18.0 * a, 40.0 * p);
    assert!(w_pos > 1.0 && w_att < 10.0);
    assert_eq!(g.surfaces.c_att, Vector3::repeat(w_att));
    assert_eq!(g.surfaces.lambda_att, Vector3::repeat(w_att));
    assert_eq!(g.surfaces.c_pos, Vector3::repeat(w_pos));
    assert_eq!(g.surfaces.lambda_pos, paper.surfaces.lambda_pos);
    let o = s.options(&CascadeOptions::for_params(&cf));
    assert_relative_eq!(o.filter_omega, 50.0 * a, max_relative = 1e-12);
    assert_eq!(o.limits, s.limits);
    assert_relative_eq!(g.beta.x, 10.0 * r * a2, max_relative = 1e-12);
    assert_relative_eq!(g.gamma.x, 2.0 * r / a2, max_relative = 1e-12);
    assert_relative_eq!(g.gamma.y, 2.0 * r / a, max_relative = 1e-12);
    assert_relative_eq!(g.eta.y, 3.0 / p, max_relative = 1e-12);
    assert_relative_eq!(g.eta.z, 3.0 * p2, max_relative = 1e-12);
    let b = s.pc_bounds(&PcBounds::default());
    assert_relative_eq!(
        b.mu_max,
        PcBounds::<f64>::default().mu_max * p,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        b.delta_att_max.z,
        5.0 * s.authority_ratio.z,
        max_relative = 1e-12
    );
    assert_relative_eq!(b.delta_pos_max, 5.0 * s.climb_ratio, max_relative = 1e-12);
    assert_eq!(
        (b.param_rel, b.d4_ratio),
        (1.0, PcBounds::default().d4_ratio)
    );
    // Every box and switching gain stays the paper's share of the rotors'
    // authority: Δ_att,max / authority is the same on both vehicles.
    let own = Authority::new(&cf, Frame::X).unwrap();
    let paper = Authority::new(&Vehicle::<f64>::paper().params, Frame::Plus).unwrap();
    for i in 0..3 {
        assert_relative_eq!(
            b.delta_att_max[i] / own.torque[i],
            5.0 / paper.torque[i],
            max_relative = 1e-12
        );
    }
}

#[test]
fn the_limits_are_the_rotors() {
    let s = Scaling::<f64>::new(&Vehicle::x500(), 100.0, 500.0).unwrap();
    let x = Vehicle::<f64>::x500().params;
    let a = Authority::new(&x, Frame::X).unwrap();
    // The x500's rotors give 34.2 N, less than 2·m·g = 39.2 N.
    assert_relative_eq!(s.limits.thrust_max, a.thrust.1, max_relative = 1e-12);
    assert!(s.limits.thrust_max < 2.0 * x.weight());
    assert_eq!(s.limits.torque_max, a.torque);
    assert_eq!(s.limits.tilt_max, Limits::for_params(&x).tilt_max);
}

#[test]
fn bad_rates_and_a_vehicle_that_cannot_lift_are_named() {
    let err = Scaling::<f64>::new(&Vehicle::paper(), f64::NAN, 500.0).unwrap_err();
    assert_eq!((err.section, err.field), (Section::Rates, "position_rate"));
    assert_eq!(err.problem, Problem::NotFinite);
    let err = Scaling::<f64>::new(&Vehicle::paper(), 100.0, 0.0).unwrap_err();
    assert_eq!((err.section, err.field), (Section::Rates, "attitude_rate"));
    let mut heavy = Vehicle::<f64>::crazyflie();
    heavy.params.mass = 0.1; // 4·b·Ω_max² = 0.575 N < 0.98 N
    let err = Scaling::new(&heavy, 100.0, 500.0).unwrap_err();
    assert_eq!((err.section, err.field), (Section::Params, "omega_max"));
    assert_eq!(
        err.to_string(),
        "params.omega_max = 2500: must exceed `hover_speed`"
    );
}
