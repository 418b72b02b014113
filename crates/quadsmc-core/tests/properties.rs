//! Property tests of the five controllers and the plant, in f64 and f32:
//! finite input gives finite output; NaN or infinite input gives the
//! documented safe output and leaves the controller unchanged; PC's
//! estimates never leave their boxes; the plant's derivative is finite.
//!
//! Case counts are modest (the file runs in a few seconds in release);
//! raise them locally with `PROPTEST_CASES=5000`.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

use nalgebra::Vector4;
use proptest::prelude::*;
use quadsmc_core::control::inputs::{MAX_INPUT_MAGNITUDE, MIN_DT};

mod common;
use common::{reference_of, state_of};
use quadsmc_core::{
    AdaptationOptions, Asmc, AttitudeSetpoint, Bsmc, CascadeOptions, ControlOutput, Controller,
    Leakage, Limits, Lumped, Measurement, Mode, Params, PcBounds, PcGains, Plant,
    ProposedController, Px4, Px4Gains, Real, Reference, Sbc, Se3, Se3Gains, State,
};

/// A finite value: mostly flight-sized, sometimes large.
fn finite(scale: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -scale..scale,
        1 => -1e3 * scale..1e3 * scale,
        1 => -1e6..1e6f64,
    ]
}

fn vec3(scale: f64) -> impl Strategy<Value = [f64; 3]> {
    [finite(scale), finite(scale), finite(scale)]
}

/// State as 12 numbers: position (m), attitude (rad), velocities, rates.
fn state12() -> impl Strategy<Value = [f64; 12]> {
    (vec3(20.0), vec3(1.5), vec3(10.0), vec3(10.0)).prop_map(|(p, a, v, r)| {
        [
            p[0], p[1], p[2], a[0], a[1], a[2], v[0], v[1], v[2], r[0], r[1], r[2],
        ]
    })
}

/// Reference as 12 numbers: pos, vel, acc, yaw, yaw rate, yaw acc.
fn reference12() -> impl Strategy<Value = [f64; 12]> {
    (vec3(20.0), vec3(5.0), vec3(5.0), vec3(3.0)).prop_map(|(p, v, a, y)| {
        [
            p[0], p[1], p[2], v[0], v[1], v[2], a[0], a[1], a[2], y[0], y[1], y[2],
        ]
    })
}

/// dt in [`MIN_DT`, 0.1] s.
fn dt() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 1e-5..=0.1f64,
        1 => MIN_DT..1e-5f64,
        1 => Just(0.1),
    ]
}

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

fn output_finite<T: Real>(out: &ControlOutput<T>) -> bool {
    out.is_finite() && !out.limits.invalid_input
}

/// The six controllers of the crate (PX4's cascade with its defaults),
/// boxed behind one enum so that the
/// properties run over all of them.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Any<T: Real> {
    Pc(ProposedController<T>),
    Sbc(Sbc<T>),
    Bsmc(Bsmc<T>),
    Asmc(Asmc<T>),
    Se3(Se3<T>),
    Px4(Px4<T>),
}

impl<T: Real> Any<T> {
    fn all(p: &Params<T>) -> [Self; 6] {
        [
            Self::Pc(ProposedController::paper(p, Mode::Robust).unwrap()),
            Self::Sbc(Sbc::paper(p).unwrap()),
            Self::Bsmc(Bsmc::paper(p).unwrap()),
            Self::Asmc(Asmc::paper(p).unwrap()),
            Self::Se3(Se3::new(p, Se3Gains::rotorpy(), CascadeOptions::for_params(p)).unwrap()),
            Self::Px4(Px4::new(p, Px4Gains::default(), CascadeOptions::for_params(p)).unwrap()),
        ]
    }

    /// One step from the exact measurement of `s`.
    fn update(&mut self, s: &State<T>, r: &Reference<T>, dt: T) -> ControlOutput<T> {
        let m = Measurement::from_state(s);
        match self {
            Self::Pc(x) => x.step(&m, r, dt),
            Self::Sbc(x) => x.step(&m, r, dt),
            Self::Bsmc(x) => x.step(&m, r, dt),
            Self::Asmc(x) => x.step(&m, r, dt),
            Self::Se3(x) => x.step(&m, r, dt),
            Self::Px4(x) => x.step(&m, r, dt),
        }
    }
}

/// NaN, ±∞, or a finite value beyond `MAX_INPUT_MAGNITUDE`.
fn poison(x: f64, kind: u8) -> f64 {
    match kind % 4 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => x.signum() * f64::NEG_INFINITY,
        _ => x.signum() * 1e7,
    }
}

/// One step with finite input is finite for every controller; a run of
/// steps stays finite too.
fn finite_in_finite_out<T: Real>(
    steps: &[([f64; 12], [f64; 12], f64)],
) -> Result<(), TestCaseError> {
    let p = Params::<T>::paper();
    for mut ctrl in Any::all(&p) {
        for (s, r, dt) in steps {
            let out = ctrl.update(&state_of(s), &reference_of(r), c(*dt));
            match (
                matches!(ctrl, Any::Se3(_) | Any::Px4(_)),
                body_rates_in_range(s),
            ) {
                (true, Some(false)) => prop_assert!(out.limits.invalid_input),
                (true, None) => {}
                _ => prop_assert!(output_finite(&out), "{ctrl:?} gave {out:?}"),
            }
        }
    }
    Ok(())
}

/// Whether the body rates of the state `s` (whose rates are Euler-angle
/// rates) are within [`MAX_INPUT_MAGNITUDE`]: SE3 and PX4 read the body rates,
/// which `Measurement::from_state` converts from the Euler rates, up to
/// twice their size (p = φ̇ − sinθ·ψ̇); beyond the range it refuses them,
/// as every controller refuses what it reads out of range. `None` within
/// 0.1 % of the bound, where the f32 conversion may fall either side.
fn body_rates_in_range(s: &[f64; 12]) -> Option<bool> {
    let largest = Measurement::from_state(&state_of::<f64>(s))
        .body_rates
        .amax();
    if largest <= MAX_INPUT_MAGNITUDE * 0.999 {
        Some(true)
    } else if largest > MAX_INPUT_MAGNITUDE * 1.001 {
        Some(false)
    } else {
        None
    }
}

/// Whether `ctrl` reads the body rates (SE3, PX4) and those of the state
/// `s` are not surely in range: such a loop refuses them, as every loop
/// refuses what it reads out of range.
fn reads_out_of_range_body_rates<T: Real>(ctrl: &Any<T>, s: &[f64; 12]) -> bool {
    matches!(ctrl, Any::Se3(_) | Any::Px4(_)) && body_rates_in_range(s) != Some(true)
}

/// Unusable input (one NaN/∞/huge component of the state, the reference
/// or dt, dt ≤ 0 or dt > 1 s) gives the safe output and leaves the
/// controller as it was.
fn bad_input_is_safe<T: Real>(
    warm: &[([f64; 12], [f64; 12], f64)],
    bad: ([f64; 12], [f64; 12], f64),
    which: usize,
    kind: u8,
) -> Result<(), TestCaseError> {
    let p = Params::<T>::paper();
    let (mut s, mut r, mut dt) = bad;
    match which {
        0..=11 => s[which] = poison(s[which], kind),
        12..=23 => r[which - 12] = poison(r[which - 12], kind),
        24 if kind % 4 == 3 => dt = 1.5, // > MAX_DT
        24 => dt = poison(dt, kind),
        _ => dt = -dt * f64::from(kind % 2), // dt ≤ 0
    }
    let weight = p.mass * p.g;
    for mut ctrl in Any::all(&p) {
        for (s, r, dt) in warm {
            ctrl.update(&state_of(s), &reference_of(r), c(*dt));
        }
        let before = ctrl;
        let zero_dt = ctrl.update(&state_of(&warm[0].0), &reference_of(&warm[0].1), c(0.0));
        prop_assert_eq!(zero_dt, ControlOutput::safe(weight));
        prop_assert_eq!(ctrl, before);
        let out = ctrl.update(&state_of(&s), &reference_of(&r), c(dt));
        prop_assert_eq!(out, ControlOutput::safe(weight));
        prop_assert_eq!(
            out.inputs,
            Vector4::new(weight, T::zero(), T::zero(), T::zero())
        );
        prop_assert!(out.limits.invalid_input);
        prop_assert_eq!(ctrl, before, "the controller changed on bad input");
    }
    Ok(())
}

impl<T: Real> Any<T> {
    fn position_step(
        &mut self,
        m: &Measurement<T>,
        r: &Reference<T>,
        dt: T,
    ) -> AttitudeSetpoint<T> {
        match self {
            Self::Pc(x) => x.position_step(m, r, dt),
            Self::Sbc(x) => x.position_step(m, r, dt),
            Self::Bsmc(x) => x.position_step(m, r, dt),
            Self::Asmc(x) => x.position_step(m, r, dt),
            Self::Se3(x) => x.position_step(m, r, dt),
            Self::Px4(x) => x.position_step(m, r, dt),
        }
    }

    fn attitude_step(
        &mut self,
        m: &Measurement<T>,
        sp: &AttitudeSetpoint<T>,
        dt: T,
    ) -> ControlOutput<T> {
        match self {
            Self::Pc(x) => x.attitude_step(m, sp, dt),
            Self::Sbc(x) => x.attitude_step(m, sp, dt),
            Self::Bsmc(x) => x.attitude_step(m, sp, dt),
            Self::Asmc(x) => x.attitude_step(m, sp, dt),
            Self::Se3(x) => x.attitude_step(m, sp, dt),
            Self::Px4(x) => x.attitude_step(m, sp, dt),
        }
    }
}

/// The two loops guard their own input: one poisoned number (`which` as
/// in [`bad_input_is_safe`], with 12..=23 poisoning the setpoint for the
/// attitude step) gives the position loop's safe setpoint (hover thrust,
/// level, the measured yaw held) when the position loop reads it
/// (position, velocity, reference, dt) and the attitude loop's safe output
/// when the attitude loop reads it (attitude, rates, setpoint, dt); either
/// way the controller is unchanged. A number a loop does not read leaves
/// that loop working.
fn two_loop_bad_input_is_safe<T: Real>(
    warm: &[([f64; 12], [f64; 12], f64)],
    bad: ([f64; 12], [f64; 12], f64),
    which: usize,
    kind: u8,
) -> Result<(), TestCaseError> {
    let p = Params::<T>::paper();
    let weight = p.mass * p.g;
    let (s, r, dt) = bad;
    let poisoned_dt = match which {
        24 if kind % 4 == 3 => 1.5,
        24 => poison(dt, kind),
        25 => -dt * f64::from(kind % 2),
        _ => dt,
    };
    let mut s_bad = s;
    if let Some(x) = s_bad.get_mut(which) {
        *x = poison(*x, kind);
    }
    let mut r_bad = r;
    if let Some(x) = which.checked_sub(12).and_then(|i| r_bad.get_mut(i)) {
        *x = poison(*x, kind);
    }
    let m_bad = Measurement::from_state(&state_of::<T>(&s_bad));
    let m_good = Measurement::from_state(&state_of::<T>(&s));
    for mut ctrl in Any::all(&p) {
        for (s, r, dt) in warm {
            ctrl.update(&state_of(s), &reference_of(r), c(*dt));
        }
        let before = ctrl;

        // The position loop reads position, velocity, the reference and dt.
        let reads = matches!(which, 0..=2 | 6..=8 | 12..=25);
        let sp = ctrl.position_step(&m_bad, &reference_of(&r_bad), c(poisoned_dt));
        if reads {
            // The measured yaw is held (it is in range: `which` is not 5).
            prop_assert_eq!(sp, AttitudeSetpoint::safe(weight, m_bad.att.z));
            prop_assert_eq!(ctrl, before, "the position loop changed on bad input");
        } else {
            prop_assert!(!sp.limits.invalid_input, "{which}: {sp:?}");
        }

        // The attitude loop reads attitude, rates, the setpoint and dt.
        let mut ctrl = before;
        let mut sp = ctrl.position_step(&m_good, &reference_of(&r), c(dt));
        prop_assert!(!sp.limits.invalid_input);
        // What the position loop hands on is in range whenever its input was
        // (s_pos may pass 10⁶, but the attitude loop only passes it through).
        let max: T = c(MAX_INPUT_MAGNITUDE);
        let sp_in_range = [sp.thrust, sp.yaw_rate, sp.yaw_acc]
            .iter()
            .chain(sp.attitude.iter())
            .all(|x| x.abs() <= max);
        let after_position = ctrl;
        if let Some(i) = which.checked_sub(12).filter(|i| *i < 12) {
            let x = match i % 9 {
                0 => &mut sp.thrust,
                k @ 1..=3 => &mut sp.attitude[k - 1],
                4 => &mut sp.yaw_rate,
                5 => &mut sp.yaw_acc,
                k => &mut sp.s_pos[k - 6],
            };
            *x = c(poison(
                nalgebra::try_convert::<T, f64>(*x).unwrap_or(0.0),
                kind,
            ));
        }
        // s_pos (which 18..=20) is passed on: refused when not finite.
        let s_pos_poisoned = matches!(which, 18..=20) && kind % 4 != 3;
        let reads = matches!(which, 3..=5 | 9..=17 | 21..=25) || s_pos_poisoned;
        let out = ctrl.attitude_step(&m_bad, &sp, c(poisoned_dt));
        if reads {
            prop_assert_eq!(out, ControlOutput::safe(weight));
            prop_assert_eq!(
                ctrl,
                after_position,
                "the attitude loop changed on bad input"
            );
        } else if sp_in_range && !reads_out_of_range_body_rates(&ctrl, &s_bad) {
            prop_assert!(!out.limits.invalid_input, "{which}: {out:?}");
        }
    }
    Ok(())
}

/// PC's estimates stay inside `estimate_bounds()` over any sequence, with
/// or without leakage and a dead zone.
fn pc_estimates_bounded<T: Real>(
    steps: &[([f64; 12], [f64; 12], f64)],
    sigma: f64,
    dead_zone: f64,
) -> Result<(), TestCaseError> {
    let p = Params::<T>::paper();
    let adaptation = AdaptationOptions {
        leakage: if sigma > 0.0 {
            Leakage::Sigma(c(sigma))
        } else {
            Leakage::None
        },
        dead_zone: c(dead_zone),
    };
    let mut pc = ProposedController::new(
        &p,
        PcGains::paper(),
        PcBounds::default(),
        CascadeOptions {
            adaptation,
            mode: Mode::Robust,
            ..CascadeOptions::new(Limits::for_params(&p))
        },
    )
    .unwrap();
    let boxes = pc.estimate_bounds();
    for (s, r, dt) in steps {
        let out = pc.step(
            &Measurement::from_state(&state_of(s)),
            &reference_of(r),
            c(*dt),
        );
        prop_assert!(output_finite(&out));
        let estimates = pc.estimates();
        prop_assert_eq!(estimates.as_slice().len(), boxes.len());
        for (i, (e, (lo, hi))) in estimates.as_slice().iter().zip(boxes).enumerate() {
            prop_assert!(
                lo <= *e && *e <= hi,
                "estimate {i} = {e:?} outside [{lo:?}, {hi:?}]"
            );
        }
    }
    Ok(())
}

fn plant_finite<T: Real>(s: &[f64; 12], u: [f64; 4], omega: f64, d: [f64; 6]) -> bool {
    let p = Params::<T>::paper();
    let plant = Plant::new(&p);
    let u = Vector4::new(c(u[0]), c(u[1]), c(u[2]), c(u[3]));
    let delta = Lumped::from_array(d.map(c));
    plant
        .derivative(&state_of(s), &u, c(omega), &delta)
        .iter()
        .all(|v| v.is_finite())
}

fn steps(max: usize) -> impl Strategy<Value = Vec<([f64; 12], [f64; 12], f64)>> {
    prop::collection::vec((state12(), reference12(), dt()), 1..max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn finite_input_gives_finite_output_f64(s in steps(8)) {
        finite_in_finite_out::<f64>(&s)?;
    }

    #[test]
    fn finite_input_gives_finite_output_f32(s in steps(8)) {
        finite_in_finite_out::<f32>(&s)?;
    }

    #[test]
    fn bad_input_gives_the_safe_output_f64(
        warm in steps(4), bad in (state12(), reference12(), dt()), which in 0usize..26, kind in 0u8..8
    ) {
        bad_input_is_safe::<f64>(&warm, bad, which, kind)?;
    }

    #[test]
    fn bad_input_gives_the_safe_output_f32(
        warm in steps(4), bad in (state12(), reference12(), dt()), which in 0usize..26, kind in 0u8..8
    ) {
        bad_input_is_safe::<f32>(&warm, bad, which, kind)?;
    }

    #[test]
    fn each_loop_guards_its_own_input_f64(
        warm in steps(4), bad in (state12(), reference12(), dt()), which in 0usize..26, kind in 0u8..8
    ) {
        two_loop_bad_input_is_safe::<f64>(&warm, bad, which, kind)?;
    }

    #[test]
    fn each_loop_guards_its_own_input_f32(
        warm in steps(4), bad in (state12(), reference12(), dt()), which in 0usize..26, kind in 0u8..8
    ) {
        two_loop_bad_input_is_safe::<f32>(&warm, bad, which, kind)?;
    }

    #[test]
    fn pc_estimates_stay_in_their_boxes_f64(
        s in steps(40), sigma in prop_oneof![Just(0.0), 0.0..10.0f64], dz in prop_oneof![Just(0.0), 0.0..2.0f64]
    ) {
        pc_estimates_bounded::<f64>(&s, sigma, dz)?;
    }

    #[test]
    fn pc_estimates_stay_in_their_boxes_f32(
        s in steps(40), sigma in prop_oneof![Just(0.0), 0.0..10.0f64], dz in prop_oneof![Just(0.0), 0.0..2.0f64]
    ) {
        pc_estimates_bounded::<f32>(&s, sigma, dz)?;
    }

    #[test]
    fn plant_derivative_is_finite(
        s in state12(),
        u in [finite(50.0), finite(10.0), finite(10.0), finite(5.0)],
        omega in finite(500.0),
        d in [finite(5.0), finite(5.0), finite(5.0), finite(5.0), finite(5.0), finite(5.0)],
    ) {
        prop_assert!(plant_finite::<f64>(&s, u, omega, d));
        prop_assert!(plant_finite::<f32>(&s, u, omega, d));
    }
}

/// SE3 reads the reference's jerk (its desired body rates) as well: finite
/// over the whole input range with a jerk too, one-rate and two-rate.
fn se3_finite_with_jerk<T: Real>(
    steps: &[([f64; 12], [f64; 12], f64)],
    jerk: [f64; 3],
) -> Result<(), TestCaseError> {
    let p = Params::<T>::paper();
    let mut se3 = Se3::new(&p, Se3Gains::rotorpy(), CascadeOptions::for_params(&p)).unwrap();
    for (s, r, dt) in steps {
        let mut r = reference_of::<T>(r);
        r.jerk = nalgebra::Vector3::new(c(jerk[0]), c(jerk[1]), c(jerk[2]));
        let m = Measurement::from_state(&state_of(s));
        let out = se3.step(&m, &r, c(*dt));
        match body_rates_in_range(s) {
            Some(true) => {}
            Some(false) => {
                prop_assert!(out.limits.invalid_input);
                continue;
            }
            None => continue,
        }
        prop_assert!(output_finite(&out), "{out:?}");
        let sp = se3.position_step(&m, &r, c(*dt));
        prop_assert!(sp.is_finite() && !sp.limits.invalid_input, "{sp:?}");
        let out = se3.attitude_step(&m, &sp, c(*dt));
        prop_assert!(output_finite(&out), "{out:?}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn se3_is_finite_with_any_jerk_f64(s in steps(8), jerk in vec3(50.0)) {
        se3_finite_with_jerk::<f64>(&s, jerk)?;
    }

    #[test]
    fn se3_is_finite_with_any_jerk_f32(s in steps(8), jerk in vec3(50.0)) {
        se3_finite_with_jerk::<f32>(&s, jerk)?;
    }
}
