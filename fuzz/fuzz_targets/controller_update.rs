//! Bytes → a controller (PC robust / SBC / BSMC / ASMC / SE3, f32 or f64, PC
//! with or without leakage and a dead zone) and a sequence of steps
//! (measurement, reference, dt), one-rate or as a position step and an
//! attitude step. Asserts: no panic; usable input (every value within
//! ±MAX_INPUT_MAGNITUDE, MIN_DT ≤ dt ≤ MAX_DT) gives finite output, unusable
//! input gives `ControlOutput::safe` and leaves the controller unchanged;
//! PC's estimates stay in their boxes.
//!
//! Layout: byte 0 picks the controller (bits 0–1; bit 7: SE3), the precision (bit 2),
//! the value decoding (bit 3: raw f32 bit patterns, else fixed point
//! i32/2¹⁶, ±32768, and dt = (u32 mod 10⁵ + 1)·10⁻⁶ s ∈ (0, 0.1]), PC's
//! options (bits 4–5), two loops instead of one step (bit 6); then 25
//! values of 4 bytes per step (12 measurement, 12 reference, dt). SE3 reads
//! the body rates the measurement converts from the state's Euler rates:
//! for it the oracle's usable input asks them within the bound too.
#![no_main]

use libfuzzer_sys::fuzz_target;
use nalgebra::{SVector, Vector3};
use quadsmc_core::control::inputs::{MAX_DT, MAX_INPUT_MAGNITUDE, MIN_DT};
use quadsmc_core::{CascadeOptions, 
    AdaptationOptions, Asmc, Bsmc, ControlOutput, Controller, Leakage, Limits, Measurement,
    Params, PcBounds, PcGains, Mode, ProposedController, Real, Reference, Sbc, Se3, Se3Gains,
    State,
};

const VALUES: usize = 25;

/// The documented rule of usable input, as the test's oracle; `min_dt`
/// is `MIN_DT` in the working precision (1e-6 rounds below itself in f32).
fn usable(v: &[f64; VALUES], min_dt: f64) -> bool {
    let (values, dt) = v.split_at(VALUES - 1);
    values.iter().all(|x| x.abs() <= MAX_INPUT_MAGNITUDE)
        && dt.iter().all(|dt| *dt >= min_dt && *dt <= MAX_DT)
}

fn decode(chunk: &[u8], raw: bool) -> f64 {
    let mut b = [0u8; 4];
    b.copy_from_slice(chunk);
    if raw {
        f64::from(f32::from_le_bytes(b))
    } else {
        f64::from(i32::from_le_bytes(b)) / 65536.0
    }
}

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

fn run<T: Real, C: Controller<T> + Copy + PartialEq + core::fmt::Debug>(
    mut ctrl: C,
    weight: T,
    two_loops: bool,
    boxes: Option<[(T, T); 24]>,
    reads_body_rates: bool,
    values: &[[f64; VALUES]],
) {
    for v in values {
        let state: State<T> = State::from_vector(&SVector::<T, 12>::from_fn(|i, _| c(v[i])));
        let m = Measurement::from_state(&state);
        let r = |i: usize| Vector3::new(c(v[i]), c(v[i + 1]), c(v[i + 2]));
        let reference = Reference {
            pos: r(12),
            vel: r(15),
            acc: r(18),
            jerk: Vector3::zeros(),
            snap: Vector3::zeros(),
            yaw: c(v[21]),
            yaw_rate: c(v[22]),
            yaw_acc: c(v[23]),
        };
        let dt: T = c(v[24]);
        let before = ctrl;
        let out = if two_loops {
            let setpoint = ctrl.position_step(&m, &reference, dt);
            ctrl.attitude_step(&m, &setpoint, dt)
        } else {
            ctrl.step(&m, &reference, dt)
        };
        // The values as T: an f64 within the bound may round past it in f32.
        let as_t = v.map(|x| nalgebra::try_convert::<T, f64>(c(x)).unwrap_or(f64::NAN));
        let min_dt = nalgebra::try_convert::<T, f64>(c(MIN_DT)).unwrap_or(MIN_DT);
        let body_rates_usable = !reads_body_rates
            || m.body_rates.iter().all(|x| {
                nalgebra::try_convert::<T, f64>(*x).is_some_and(|x| x.abs() <= MAX_INPUT_MAGNITUDE)
            });
        if usable(&as_t, min_dt) && body_rates_usable {
            assert!(out.is_finite(), "non-finite output {out:?} for {v:?}");
            assert!(!out.limits.invalid_input);
        } else if !two_loops {
            assert_eq!(out, ControlOutput::safe(weight));
            assert_eq!(ctrl, before);
        } else {
            assert!(out.limits.invalid_input);
        }
        if let Some(boxes) = boxes {
            for (e, (lo, hi)) in ctrl.estimates().as_slice().iter().zip(boxes) {
                assert!(
                    lo <= *e && *e <= hi,
                    "estimate {e:?} outside [{lo:?}, {hi:?}]"
                );
            }
        }
    }
}

fn fly<T: Real>(selector: u8, values: &[[f64; VALUES]]) {
    let p = Params::<T>::paper();
    let weight = p.mass * p.g;
    let two_loops = selector & 64 != 0;
    if selector & 128 != 0 {
        let se3 = Se3::new(&p, Se3Gains::rotorpy(), CascadeOptions::for_params(&p));
        assert!(se3.is_ok(), "SE3 must build on the paper's vehicle");
        if let Ok(c) = se3 {
            run(c, weight, two_loops, None, true, values);
        }
        return;
    }
    let built = match selector & 3 {
        0 => {
            let adaptation = AdaptationOptions {
                leakage: if selector & 16 != 0 {
                    Leakage::Sigma(c(0.5))
                } else {
                    Leakage::None
                },
                dead_zone: if selector & 32 != 0 {
                    c(0.05)
                } else {
                    T::zero()
                },
            };
            ProposedController::new(&p, PcGains::paper(), PcBounds::default(), CascadeOptions { adaptation: adaptation, mode: Mode::Robust, ..CascadeOptions::new(Limits::for_params(&p)) })
            .map(|pc| run(pc, weight, two_loops, Some(pc.estimate_bounds()), false, values))
        }
        1 => Sbc::paper(&p).map(|c| run(c, weight, two_loops, None, false, values)),
        2 => Bsmc::paper(&p).map(|c| run(c, weight, two_loops, None, false, values)),
        _ => Asmc::paper(&p).map(|c| run(c, weight, two_loops, None, false, values)),
    };
    assert!(built.is_ok(), "the paper's controllers must build");
}

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let raw = selector & 8 != 0;
    let values: Vec<[f64; VALUES]> = rest
        .chunks_exact(4 * VALUES)
        .take(64)
        .map(|u| {
            let mut v = [0.0; VALUES];
            for (slot, chunk) in v.iter_mut().zip(u.chunks_exact(4)) {
                *slot = decode(chunk, raw);
            }
            if !raw {
                // A usable period most of the time.
                let ticks = (v[24] * 65536.0) as i64;
                v[24] = (ticks.rem_euclid(100_000) + 1) as f64 * 1e-6;
            }
            v
        })
        .collect();
    if selector & 4 != 0 {
        fly::<f32>(selector, &values);
    } else {
        fly::<f64>(selector, &values);
    }
});
