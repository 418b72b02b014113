//! Every input the fuzzer (`fuzz/`, `make fuzz`) found to break a property
//! of the core, kept as a test, and the edge of the fix.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

mod common;
use common::{reference_of, state_of};
use quadsmc_core::control::inputs::{MAX_DT, MAX_INPUT_MAGNITUDE, MIN_DT};
use quadsmc_core::{
    Asmc, Bsmc, ControlOutput, Controller, Measurement, Mode, Params, ProposedController, Real,
    Reference, Sbc, State,
};

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// The 28 numbers of the artifacts below, as the fuzz target read them
/// when they were found: state (12), reference (15: position, velocity,
/// acceleration, jerk, yaw, yaw rate, yaw acceleration), dt. The reference
/// has no jerk any more (no law read it): those three numbers are dropped.
fn split_artifact<T: Real>(v: &[f64; 28]) -> (State<T>, Reference<T>, T) {
    let (state, rest) = v.split_first_chunk::<12>().unwrap();
    let (pva, rest) = rest.split_first_chunk::<9>().unwrap();
    let (_jerk, rest) = rest.split_first_chunk::<3>().unwrap();
    let (yaw, dt) = rest.split_first_chunk::<3>().unwrap();
    let mut reference = [0.0; 12];
    reference[..9].copy_from_slice(pva);
    reference[9..].copy_from_slice(yaw);
    (state_of(state), reference_of(&reference), c(dt[0]))
}

/// fuzz/artifacts/controller_update/crash-b51bfb38…: ASMC in f32 with
/// finite components near −1.36·10²³ gave NaN u1..u3 (e² overflows f32).
/// Fixed by bounding usable inputs at `MAX_INPUT_MAGNITUDE`: the safe
/// output now, with the controller unchanged.
#[test]
fn huge_finite_state_gives_the_safe_output_in_f32() {
    let big = -1.357_078_412_698_828_7e23;
    let tiny = -5.060_286_218_930_274e-35;
    let v = [
        big,
        big,
        big,
        big,
        big,
        5.408_929_395_684_399e-39,
        big,
        big,
        -7.481_712_172_156_178e-35,
        -9.334_580_482_032_616e-16,
        tiny,
        tiny,
        tiny,
        tiny,
        1.400_934_126_724_092_6e-40,
        big,
        big,
        -5.074_299_741_672_133e-35,
        tiny,
        tiny,
        tiny,
        tiny,
        -3.778_068_826_681_184e22,
        big,
        big,
        -5.060_340_746_256_118e-35,
        tiny,
        8.643_621_738_658_524e-30,
    ];
    let p = Params::<f32>::paper();
    let (s, r, dt) = split_artifact::<f32>(&v);
    let mut asmc = Asmc::paper(&p).unwrap();
    let before = asmc;
    let out = asmc.step(&Measurement::from_state(&s), &r, dt);
    assert!(out.limits.invalid_input);
    assert_eq!(out, ControlOutput::safe(p.mass * p.g));
    assert_eq!(asmc, before);
    assert_eq!(asmc.estimates(), before.estimates());
}

/// fuzz/artifacts/controller_update/crash-218b00c4…: PC in f32 with a
/// subnormal dt = 9.2·10⁻⁴¹ s gave NaN u1..u3. μ̂'s rate was computed as
/// (μ̂⁺ − μ̂)·(1/dt), and 1/dt overflows f32 to ∞, so 0·∞ = NaN; it was
/// made (μ̂⁺ − μ̂)/dt again, and since issue 28 a dt below `MIN_DT` is
/// refused outright (a quotient by so small a period overflows f32 all
/// the same): the safe output, the state kept.
#[test]
fn subnormal_dt_is_refused_in_f32() {
    let v = [
        2.9226248683516835e-38,
        0.0,
        1.291725244562808e-20,
        2.8580645257630034e-39,
        0.0,
        0.6681544184684753,
        3.3695302418749884e-20,
        3.3695302418749884e-20,
        3.3695302418749884e-20,
        3.3695302418749884e-20,
        3.3695302418749884e-20,
        3.3695302418749884e-20,
        3.369527656935574e-20,
        8.423825604687471e-21,
        2.8580645257630034e-39,
        0.0,
        7.476050206219084e-27,
        7.476050206219084e-27,
        7.476050206219084e-27,
        7.476050206219084e-27,
        7.476050206219084e-27,
        2.802596928649634e-44,
        3.3695302418749884e-20,
        5.141495120048505e-25,
        3.3695302418749884e-20,
        2.9042342273058846e-38,
        0.0,
        9.183549615799121e-41,
    ];
    let p = Params::<f32>::paper();
    let (s, r, dt) = split_artifact::<f32>(&v);
    assert!(dt < MIN_DT as f32);
    let mut pc = ProposedController::paper(&p, Mode::Robust).unwrap();
    let before = pc;
    for _ in 0..3 {
        let out = pc.step(&Measurement::from_state(&s), &r, dt);
        assert_eq!(out, ControlOutput::safe(p.weight()));
    }
    assert_eq!(pc, before);
    // At MIN_DT the same input is usable, and the output finite.
    for _ in 0..3 {
        let out = pc.step(&Measurement::from_state(&s), &r, MIN_DT as f32);
        assert!(!out.limits.invalid_input, "the input is usable");
        assert!(out.is_finite(), "{out:?}");
    }
}

/// Every controller, in f32 and f64, at the edge of the usable range
/// (every component ±`MAX_INPUT_MAGNITUDE`, in every sign pattern drawn
/// below, and dt from `MAX_DT` down to `MIN_DT`): usable, and finite
/// output; below `MIN_DT`, down to the smallest positive value of the
/// precision, refused with the safe output.
fn edge<T: Real>() {
    let p = Params::<T>::paper();
    let m = MAX_INPUT_MAGNITUDE;
    for pattern in 0u32..64 {
        let mut state = [0.0; 12];
        let mut reference = [0.0; 12];
        for (i, slot) in state.iter_mut().chain(reference.iter_mut()).enumerate() {
            let bit = (pattern.wrapping_mul(2_654_435_761) >> (i % 31)) & 1;
            *slot = if bit == 1 { m } else { -m };
        }
        let smallest = if core::mem::size_of::<T>() == 4 {
            f64::from(f32::from_bits(1))
        } else {
            f64::from_bits(1)
        };
        for dt in [MAX_DT, 1e-3, MIN_DT, 1e-9, 1e-40, smallest] {
            let usable = dt >= MIN_DT;
            let s = Measurement::from_state(&state_of::<T>(&state));
            let r = reference_of::<T>(&reference);
            let dt = c::<T>(dt);
            let mut pc = ProposedController::paper(&p, Mode::Robust).unwrap();
            let mut sbc = Sbc::paper(&p).unwrap();
            let mut bsmc = Bsmc::paper(&p).unwrap();
            let mut asmc = Asmc::paper(&p).unwrap();
            for _ in 0..3 {
                let outs = [
                    pc.step(&s, &r, dt),
                    sbc.step(&s, &r, dt),
                    bsmc.step(&s, &r, dt),
                    asmc.step(&s, &r, dt),
                ];
                for (k, out) in outs.iter().enumerate() {
                    assert_eq!(
                        out.limits.invalid_input, !usable,
                        "controller {k}, pattern {pattern}, dt {dt:?}"
                    );
                    assert!(
                        out.is_finite(),
                        "controller {k}, pattern {pattern}: {out:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_edge_of_the_usable_range_gives_finite_output_f32() {
    edge::<f32>();
}

#[test]
fn the_edge_of_the_usable_range_gives_finite_output_f64() {
    edge::<f64>();
}
