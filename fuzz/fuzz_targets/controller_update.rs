//! Bytes → a controller (PC robust / SBC / BSMC / ASMC, f32 or f64, PC with
//! or without leakage and a dead zone) and a sequence of updates (state,
//! reference, dt). Asserts: no panic; usable input (all finite, dt > 0)
//! gives finite output, unusable input gives `ControlOutput::safe` and
//! leaves the controller unchanged; PC's estimates stay in their boxes.
//!
//! Layout: byte 0 picks the controller (bits 0–1), the precision (bit 2),
//! the value decoding (bit 3: raw f32 bit patterns, else fixed point
//! i32/2¹⁶, ±32768, and dt = (u32 mod 10⁵ + 1)·10⁻⁶ s ∈ (0, 0.1]), PC's
//! options (bits 4–5); then 28 values of 4 bytes per update (12 state,
//! 15 reference, dt).
#![no_main]

use libfuzzer_sys::fuzz_target;
use nalgebra::{SVector, Vector3};
use quadsmc_core::controller::inputs_usable;
use quadsmc_core::{
    Asmc, Bsmc, ControlOutput, Controller, Leakage, Limits, Params, PcBounds, PcGains, PcMode,
    ProposedController, Real, Reference, Sbc, State,
};

const VALUES: usize = 28;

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
    boxes: Option<[(T, T); 24]>,
    values: &[[f64; VALUES]],
) {
    for v in values {
        let state: State<T> = State::from_vector(&SVector::<T, 12>::from_fn(|i, _| c(v[i])));
        let r = |i: usize| Vector3::new(c(v[i]), c(v[i + 1]), c(v[i + 2]));
        let reference = Reference {
            pos: r(12),
            vel: r(15),
            acc: r(18),
            jerk: r(21),
            yaw: c(v[24]),
            yaw_rate: c(v[25]),
            yaw_acc: c(v[26]),
        };
        let dt: T = c(v[27]);
        let before = ctrl;
        let out = ctrl.update(T::zero(), &state, &reference, dt);
        if inputs_usable(&state, &reference, dt) {
            assert!(out.is_finite(), "non-finite output {out:?} for {v:?}");
            assert!(!out.limits.invalid_input);
        } else {
            assert!(out.limits.invalid_input);
            assert_eq!(out, ControlOutput::safe(weight, out.estimates));
            assert_eq!(ctrl, before);
        }
        if let Some(boxes) = boxes {
            for (e, (lo, hi)) in out.estimates.iter().zip(boxes) {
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
    match selector & 3 {
        0 => {
            let bounds = PcBounds {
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
                ..PcBounds::default()
            };
            let pc = ProposedController::new(
                &p,
                PcGains::paper(),
                bounds,
                Limits::for_params(&p),
                PcMode::Robust,
            );
            run(pc, weight, Some(pc.estimate_bounds()), values);
        }
        1 => run(Sbc::paper(&p), weight, None, values),
        2 => run(Bsmc::paper(&p), weight, None, values),
        _ => run(Asmc::paper(&p), weight, None, values),
    }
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
                let ticks = (v[27] * 65536.0) as i64;
                v[27] = (ticks.rem_euclid(100_000) + 1) as f64 * 1e-6;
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
