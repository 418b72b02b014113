//! The yaw error across the ±180° seam: every controller turns the short
//! way, with the torque of the same error away from the seam.
//!
//! The yaw model is ψ̈ = a7·φ̇θ̇ − a8·ψ̇ + b3·(u4 + Δ3) with b3 = 1/Iz > 0,
//! so at rest ψ̈ has the sign of u4. From ψ = −179° the short way to
//! ψd = +179° is 2° down, through −180° ≡ +180°: u4 < 0. Unwrapped, the
//! error ψ − ψd = −358° would ask for u4 > 0 and a turn of 358°.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

mod common;

use common::{fly, to64};
use nalgebra::Vector3;
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::{
    Actuator, Asmc, Bsmc, Controller, Hover, Measurement, Mixer, Mode, NoDisturbance, Params,
    Plant, ProposedController, Real, Sbc, State, Trajectory,
};

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Level, at rest, on the reference position (1, −2, 3), heading `psi`.
fn at_heading<T: Real>(psi_deg: f64) -> State<T> {
    State {
        pos: Vector3::new(c(1.0), c(-2.0), c(3.0)),
        att: Vector3::new(T::zero(), T::zero(), c(psi_deg.to_radians())),
        ..State::zero()
    }
}

fn hover<T: Real>(psi_deg: f64) -> Hover<T> {
    Hover {
        pos: Vector3::new(c(1.0), c(-2.0), c(3.0)),
        yaw: c(psi_deg.to_radians()),
    }
}

/// The first output of a fresh controller for heading `psi` and yaw
/// reference `psi_d` (degrees): (u1, u2, u3, u4).
fn first_inputs<T: Real, C: Controller<T>>(
    make: &impl Fn() -> C,
    psi: f64,
    psi_d: f64,
) -> [f64; 4] {
    let mut controller = make();
    let m = Measurement::from_state(&at_heading::<T>(psi));
    let out = controller.step(&m, &hover::<T>(psi_d).reference(T::zero()), c(1e-3));
    assert!(!out.limits.invalid_input);
    let u = out.inputs.map(to64);
    [u.x, u.y, u.z, u.w]
}

/// The seam against the same error away from it, for one controller:
/// returns the seam's u4.
fn check_seam<T: Real, C: Controller<T>>(name: &str, make: impl Fn() -> C, rel: f64) -> f64 {
    let b3 = to64(Params::<T>::paper().coeffs().b3);
    assert!(b3 > 0.0);
    // −179° toward +179°: the short way is down.
    let seam = first_inputs(&make, -179.0, 179.0);
    let u4 = seam[3];
    assert!(
        u4 * b3 < 0.0,
        "{name}: u4 = {u4} turns ψ up, the long way (358°)"
    );
    // The same error, ψ − ψd = +2°, away from the seam: the same torque.
    let plain = first_inputs(&make, 3.0, 1.0);
    assert!(
        (u4 - plain[3]).abs() <= rel * plain[3].abs(),
        "{name}: seam u4 = {u4}, plain +2° error u4 = {}",
        plain[3]
    );
    // A −2° error (ψ = 1°, ψd = 3°): the same magnitude, turning up.
    let mirror = first_inputs(&make, 1.0, 3.0);
    assert!(
        (u4.abs() - mirror[3].abs()).abs() <= rel * mirror[3].abs() && mirror[3] > 0.0,
        "{name}: seam u4 = {u4}, −2° error u4 = {}",
        mirror[3]
    );
    // And across the seam the other way: +179° toward −179° is up.
    let other = first_inputs(&make, 179.0, -179.0);
    assert!(
        (other[3] - mirror[3]).abs() <= rel * mirror[3].abs(),
        "{name}: +179° → −179° u4 = {}, −2° error u4 = {}",
        other[3],
        mirror[3]
    );
    println!(
        "{name}: u4 = {u4:e}, relative gaps {:e} (plain), {:e} (mirror), {:e} (other seam)",
        (u4 - plain[3]).abs() / plain[3].abs(),
        (u4.abs() - mirror[3].abs()).abs() / mirror[3].abs(),
        (other[3] - mirror[3]).abs() / mirror[3].abs()
    );
    // Nothing else is asked for: hover thrust, no roll or pitch input.
    assert_eq!(seam[1..3], [0.0, 0.0], "{name}");
    assert_eq!(seam[0], plain[0], "{name}");
    u4
}

/// The wrapped error is ψ − ψd + 360° computed in floating point: 2° to
/// a few 10⁻¹⁶ rad in f64 (measured: u4 agrees to 1.1·10⁻¹⁴ relative,
/// bound 10⁻⁹) and to about one ulp of 2π (4.8·10⁻⁷ rad, 1.4·10⁻⁵ of 2°)
/// in f32 (measured: 7.9·10⁻⁶ relative, bound 3·10⁻⁵).
#[test]
fn every_controller_turns_the_short_way_across_the_seam_f64() {
    let p = Params::<f64>::paper();
    let u4 = [
        check_seam(
            "PC",
            || ProposedController::paper(&p, Mode::Robust).unwrap(),
            1e-9,
        ),
        check_seam(
            "PC as printed",
            || ProposedController::paper(&p, Mode::AsPrinted).unwrap(),
            1e-9,
        ),
        check_seam("SBC", || Sbc::paper(&p).unwrap(), 1e-9),
        check_seam("BSMC", || Bsmc::paper(&p).unwrap(), 1e-9),
        check_seam("ASMC", || Asmc::paper(&p).unwrap(), 1e-9),
    ];
    // PC's yaw law at rest: u4 = −d̂4·c_ψ·λ_ψ·e with d̂4 = 1/b3 = Iz,
    // c_ψ = λ_ψ = 10 and e = 2°.
    let e = 2.0_f64.to_radians();
    assert!(
        (u4[0] - (-p.iz * 10.0 * 10.0 * e)).abs() < 1e-12,
        "{}",
        u4[0]
    );
}

/// See the f64 test for the bound.
#[test]
fn every_controller_turns_the_short_way_across_the_seam_f32() {
    let p = Params::<f32>::paper();
    check_seam(
        "PC",
        || ProposedController::paper(&p, Mode::Robust).unwrap(),
        3e-5,
    );
    check_seam("SBC", || Sbc::paper(&p).unwrap(), 3e-5);
    check_seam("BSMC", || Bsmc::paper(&p).unwrap(), 3e-5);
    check_seam("ASMC", || Asmc::paper(&p).unwrap(), 3e-5);
}

/// One plant step with the seam's output turns the vehicle down, toward
/// −180°.
#[test]
fn the_plant_turns_the_short_way_with_that_torque() {
    let p = Params::<f64>::paper();
    let plant = Plant::new(&p);
    let actuator = Actuator::Ideal(Mixer::new(&p));
    let start = at_heading::<f64>(-179.0);
    let mut pc = ProposedController::paper(&p, Mode::Robust).unwrap();
    let out = pc.step(
        &Measurement::from_state(&start),
        &hover(179.0).reference(0.0),
        1e-3,
    );
    let next = step_plant(
        &plant,
        &NoDisturbance,
        &actuator.apply(&out.inputs),
        0.0,
        &start,
        1e-3,
        1,
    );
    assert!(next.rate.z < 0.0 && next.att.z < start.att.z, "{next:?}");
}

/// Closed loop: from −179° every controller settles on +179° through the
/// seam. The plant's ψ is not wrapped, so the short way ends at
/// 179° − 360° = −181°, and ψ never rises above its start (the long way
/// would sweep it up through 0°). Along the way the yaw error is that of
/// the same +2° error away from the seam (ψ from 3° to 1°) at every step.
///
/// Measured after 5 s: |ψ + 181°| = 1.6·10⁻¹⁴ (SBC), 1.2·10⁻¹³ (BSMC),
/// 7.5·10⁻¹⁴ rad (ASMC), bound 10⁻⁹; PC 1.7·10⁻⁴ rad, bound 5·10⁻⁴: its
/// Δ̂3 integrates β·s, which puts a slow pole in the yaw loop, s² + c·s +
/// b3·β = 0 with c = 10, b3·β = 0.4·12, i.e. −0.51 (and −9.5): the error
/// shrinks by e^{−0.49} a second (measured), as it does away from the
/// seam. Seam and plain runs agree to [`SEAM_GAP`] at every step (measured:
/// 1.6·10⁻¹⁴ rad at most).
#[test]
fn every_controller_settles_through_the_seam() {
    /// The yaw errors ψ − target after each step of 5 s from `psi0` to `psi_d`.
    fn yaw_errors<C: Controller<f64>>(
        mut controller: C,
        psi0: f64,
        psi_d: f64,
        target: f64,
    ) -> Vec<f64> {
        let mut errors = Vec::new();
        fly(
            &Params::paper(),
            &mut controller,
            &hover(psi_d),
            &NoDisturbance,
            at_heading(psi0),
            1e-3,
            5_000,
            |s| errors.push(s.state.att.z - target.to_radians()),
        );
        errors
    }
    fn settle<C: Controller<f64> + Copy>(name: &str, fresh: C, bound: f64) {
        let seam = yaw_errors(fresh, -179.0, 179.0, -181.0);
        let plain = yaw_errors(fresh, 3.0, 1.0, 1.0);
        assert_eq!(seam.len(), 5_000);
        let start = 2.0_f64.to_radians();
        let highest = seam.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let gap = seam
            .iter()
            .zip(&plain)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let last = seam[seam.len() - 1];
        println!(
            "{name}: |ψ − (−181°)| = {:e} rad, gap {gap:e}, highest {highest}",
            last.abs()
        );
        assert!(
            highest <= start,
            "{name}: ψ rose by {} (the long way)",
            highest - start
        );
        assert!(
            gap < SEAM_GAP,
            "{name}: seam and plain runs differ by {gap} rad"
        );
        assert!(
            last.abs() < bound,
            "{name}: ψ is {last} rad from −181° after 5 s"
        );
    }
    let p = Params::<f64>::paper();
    settle(
        "PC",
        ProposedController::paper(&p, Mode::Robust).unwrap(),
        5e-4,
    );
    settle("SBC", Sbc::paper(&p).unwrap(), 1e-9);
    settle("BSMC", Bsmc::paper(&p).unwrap(), 1e-9);
    settle("ASMC", Asmc::paper(&p).unwrap(), 1e-9);
}

/// The largest gap between the seam's and the plain run's yaw errors.
const SEAM_GAP: f64 = 1e-12;
