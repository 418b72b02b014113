//! Property tests of the four controllers and the plant, in f64 and f32:
//! finite input gives finite output; NaN or infinite input gives the
//! documented safe output and leaves the controller unchanged; PC's
//! estimates never leave their boxes; the plant's derivative is finite.
//!
//! Case counts are modest (the file runs in a few seconds in release);
//! raise them locally with `PROPTEST_CASES=5000`.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

use nalgebra::Vector4;
use proptest::prelude::*;

mod common;
use common::{reference_of, state_of};
use quadsmc_core::{
    Asmc, Bsmc, ControlOutput, Controller, Leakage, Limits, Lumped, Params, PcBounds, PcGains,
    PcMode, Plant, ProposedController, Real, Reference, Sbc, State,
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

/// Reference as 15 numbers: pos, vel, acc, jerk, yaw, yaw rate, yaw acc.
fn reference15() -> impl Strategy<Value = [f64; 15]> {
    (vec3(20.0), vec3(5.0), vec3(5.0), vec3(5.0), vec3(3.0)).prop_map(|(p, v, a, j, y)| {
        [
            p[0], p[1], p[2], v[0], v[1], v[2], a[0], a[1], a[2], j[0], j[1], j[2], y[0], y[1],
            y[2],
        ]
    })
}

/// dt in (0, 0.1] s.
fn dt() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 1e-5..=0.1f64,
        1 => 1e-9..1e-5f64,
        1 => Just(0.1),
    ]
}

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

fn output_finite<T: Real>(out: &ControlOutput<T>) -> bool {
    out.is_finite() && !out.limits.invalid_input
}

/// The four controllers of the crate, boxed behind one enum so that the
/// properties run over all of them.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Any<T: Real> {
    Pc(ProposedController<T>),
    Sbc(Sbc<T>),
    Bsmc(Bsmc<T>),
    Asmc(Asmc<T>),
}

impl<T: Real> Any<T> {
    fn all(p: &Params<T>) -> [Self; 4] {
        [
            Self::Pc(ProposedController::paper(p, PcMode::Robust)),
            Self::Sbc(Sbc::paper(p)),
            Self::Bsmc(Bsmc::paper(p)),
            Self::Asmc(Asmc::paper(p)),
        ]
    }

    fn update(&mut self, s: &State<T>, r: &Reference<T>, dt: T) -> ControlOutput<T> {
        let t = T::zero();
        match self {
            Self::Pc(x) => x.update(t, s, r, dt),
            Self::Sbc(x) => x.update(t, s, r, dt),
            Self::Bsmc(x) => x.update(t, s, r, dt),
            Self::Asmc(x) => x.update(t, s, r, dt),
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
    steps: &[([f64; 12], [f64; 15], f64)],
) -> Result<(), TestCaseError> {
    let p = Params::<T>::paper();
    for mut ctrl in Any::all(&p) {
        for (s, r, dt) in steps {
            let out = ctrl.update(&state_of(s), &reference_of(r), c(*dt));
            prop_assert!(output_finite(&out), "{ctrl:?} gave {out:?}");
        }
    }
    Ok(())
}

/// Unusable input (one NaN/∞/huge component of the state, the reference
/// or dt, dt ≤ 0 or dt > 1 s) gives the safe output and leaves the
/// controller as it was.
fn bad_input_is_safe<T: Real>(
    warm: &[([f64; 12], [f64; 15], f64)],
    bad: ([f64; 12], [f64; 15], f64),
    which: usize,
    kind: u8,
) -> Result<(), TestCaseError> {
    let p = Params::<T>::paper();
    let (mut s, mut r, mut dt) = bad;
    match which {
        0..=11 => s[which] = poison(s[which], kind),
        12..=26 => r[which - 12] = poison(r[which - 12], kind),
        27 if kind % 4 == 3 => dt = 1.5, // > MAX_DT
        27 => dt = poison(dt, kind),
        _ => dt = -dt * f64::from(kind % 2), // dt ≤ 0
    }
    let weight = p.mass * p.g;
    for mut ctrl in Any::all(&p) {
        for (s, r, dt) in warm {
            ctrl.update(&state_of(s), &reference_of(r), c(*dt));
        }
        let before = ctrl;
        let estimates = ctrl.update(&state_of(&warm[0].0), &reference_of(&warm[0].1), c(0.0));
        prop_assert!(estimates.limits.invalid_input);
        prop_assert_eq!(ctrl, before);
        let out = ctrl.update(&state_of(&s), &reference_of(&r), c(dt));
        prop_assert_eq!(out, ControlOutput::safe(weight, estimates.estimates));
        prop_assert_eq!(
            out.inputs,
            Vector4::new(weight, T::zero(), T::zero(), T::zero())
        );
        prop_assert!(out.limits.invalid_input);
        prop_assert_eq!(ctrl, before, "the controller changed on bad input");
    }
    Ok(())
}

/// PC's estimates stay inside `estimate_bounds()` over any sequence, with
/// or without leakage and a dead zone.
fn pc_estimates_bounded<T: Real>(
    steps: &[([f64; 12], [f64; 15], f64)],
    sigma: f64,
    dead_zone: f64,
) -> Result<(), TestCaseError> {
    let p = Params::<T>::paper();
    let bounds = PcBounds {
        leakage: if sigma > 0.0 {
            Leakage::Sigma(c(sigma))
        } else {
            Leakage::None
        },
        dead_zone: c(dead_zone),
        ..PcBounds::default()
    };
    let mut pc = ProposedController::new(
        &p,
        PcGains::paper(),
        bounds,
        Limits::for_params(&p),
        PcMode::Robust,
    );
    let boxes = pc.estimate_bounds();
    for (s, r, dt) in steps {
        let out = pc.update(T::zero(), &state_of(s), &reference_of(r), c(*dt));
        prop_assert!(output_finite(&out));
        for (i, (e, (lo, hi))) in out.estimates.iter().zip(boxes).enumerate() {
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

fn steps(max: usize) -> impl Strategy<Value = Vec<([f64; 12], [f64; 15], f64)>> {
    prop::collection::vec((state12(), reference15(), dt()), 1..max)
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
        warm in steps(4), bad in (state12(), reference15(), dt()), which in 0usize..29, kind in 0u8..8
    ) {
        bad_input_is_safe::<f64>(&warm, bad, which, kind)?;
    }

    #[test]
    fn bad_input_gives_the_safe_output_f32(
        warm in steps(4), bad in (state12(), reference15(), dt()), which in 0usize..29, kind in 0u8..8
    ) {
        bad_input_is_safe::<f32>(&warm, bad, which, kind)?;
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
