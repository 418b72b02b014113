//! The f64 kernels (`quadsmc_core::math::f64_native`) against the
//! platform's `std` functions (glibc's, correctly rounded or within one
//! ulp of it) by dense and random sweeps, within the bounds of the `math`
//! module documentation.

use std::f64::consts::{FRAC_PI_4, PI};

use quadsmc_core::math::f64_native as m;

/// The spacing of doubles at |v| (the ulp of v).
fn ulp(v: f64) -> f64 {
    let a = v.abs().max(f64::MIN_POSITIVE);
    f64::from_bits(a.to_bits() + 1) - a
}

/// Deterministic points: `n` evenly spread over [lo, hi] and `n` from a
/// 64-bit LCG over the same range.
fn points(lo: f64, hi: f64, n: u32) -> impl Iterator<Item = f64> {
    let step = (hi - lo) / f64::from(n);
    let even = (0..=n).map(move |i| lo + step * f64::from(i));
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    let random = (0..n).map(move |_| {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
    });
    even.chain(random)
}

/// Largest |f(x) − reference(x)| in units of `unit(reference(x))`, and where.
fn worst(
    xs: impl Iterator<Item = f64>,
    f: impl Fn(f64) -> f64,
    reference: impl Fn(f64) -> f64,
    unit: impl Fn(f64) -> f64,
) -> (f64, f64) {
    xs.fold((0.0, 0.0), |(e, at), x| {
        let want = reference(x);
        let err = (f(x) - want).abs() / unit(want);
        if err > e {
            (err, x)
        } else {
            (e, at)
        }
    })
}

fn check(name: &str, (err, at): (f64, f64), bound: f64) {
    println!("{name}: max error {err:.3} at x = {at:e} (bound {bound})");
    assert!(err <= bound, "{name}: {err} at {at:e} exceeds {bound}");
}

const DENSE: u32 = 2_000_000;

/// Half an ulp of 1, the absolute unit for results of magnitude up to 1.
const HALF_ULP_ONE: f64 = f64::EPSILON / 2.0;

#[test]
fn sin_and_cos_within_one_ulp_on_the_primary_range() {
    let sin = |x| m::sin_cos(x).0;
    let cos = |x| m::sin_cos(x).1;
    let xs = || points(-FRAC_PI_4, FRAC_PI_4, DENSE);
    check("sin |x|<=pi/4 (ulp)", worst(xs(), sin, f64::sin, ulp), 1.0);
    check("cos |x|<=pi/4 (ulp)", worst(xs(), cos, f64::cos, ulp), 1.0);
    // Tiny arguments: sin x = x, cos x = 1.
    for x in [1e-300, -1e-20, 1e-9, f64::MIN_POSITIVE, -0.0] {
        assert_eq!(m::sin_cos(x), x.sin_cos(), "{x:e}");
    }
}

#[test]
fn sin_and_cos_within_bound_after_reduction() {
    let sin = |x| m::sin_cos(x).0;
    let cos = |x| m::sin_cos(x).1;
    let abs = |_| HALF_ULP_ONE;
    for range in [10.0, 1e3, 1e5] {
        let xs = || points(-range, range, DENSE);
        check(
            &format!("sin |x|<={range:e} (abs, half-ulp(1))"),
            worst(xs(), sin, f64::sin, abs),
            1.0,
        );
        check(
            &format!("cos |x|<={range:e} (abs, half-ulp(1))"),
            worst(xs(), cos, f64::cos, abs),
            1.0,
        );
    }
    // Beyond the reduction limit, and off the finite numbers, it is std.
    for x in [1.0e5 + 1.0, -3.0e8, 1e300, f64::INFINITY, f64::NAN] {
        let (got, want) = (m::sin_cos(x), x.sin_cos());
        assert!(got.0.to_bits() == want.0.to_bits() || got.0.is_nan() && want.0.is_nan());
        assert!(got.1.to_bits() == want.1.to_bits() || got.1.is_nan() && want.1.is_nan());
    }
}

#[test]
fn atan_within_one_ulp_over_every_magnitude() {
    let mut e = (0.0_f64, 0.0_f64);
    for decade in -20..20 {
        let lo = 10f64.powi(decade);
        let w = worst(points(lo, 10.0 * lo, DENSE / 20), m::atan, f64::atan, ulp);
        if w.0 > e.0 {
            e = w;
        }
    }
    check("atan (ulp)", e, 1.0);
    check(
        "atan -x (ulp)",
        worst(points(-4.0, 0.0, DENSE), m::atan, f64::atan, ulp),
        1.0,
    );
    for x in [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        0.0,
        -0.0,
        1e-310,
    ] {
        assert_eq!(m::atan(x).to_bits(), x.atan().to_bits(), "atan({x:e})");
    }
    assert!(m::atan(f64::NAN).is_nan());
}

#[test]
fn atan2_within_bound_around_the_circle() {
    // A polar grid of radii 1e-200..1e200 with angles over (−π, π].
    let mut e = (0.0_f64, 0.0_f64);
    for r in [1e-200, 1e-3, 1.0, 7.5, 1e3, 1e200] {
        let angles = points(-PI, PI, DENSE / 6);
        let w = worst(
            angles,
            |a| m::atan2(r * a.sin(), r * a.cos()),
            |a| (r * a.sin()).atan2(r * a.cos()),
            ulp,
        );
        if w.0 > e.0 {
            e = w;
        }
    }
    check("atan2 (ulp)", e, 1.0);
    let specials = [0.0, -0.0, 1.0, -1.0, 3.5, f64::INFINITY, f64::NEG_INFINITY];
    for y in specials {
        for x in specials {
            let (got, want) = (m::atan2(y, x), y.atan2(x));
            assert!(
                (got - want).abs() <= ulp(want)
                    && got.is_sign_negative() == want.is_sign_negative(),
                "atan2({y}, {x}) = {got}, want {want}"
            );
        }
    }
    assert!(m::atan2(f64::NAN, 1.0).is_nan() && m::atan2(1.0, f64::NAN).is_nan());
}

/// The remaining f64 functions are the platform's: bit-identical to std.
#[test]
fn other_f64_functions_are_the_platform_math() {
    use quadsmc_core::math;
    for x in [-3.7_f64, -0.2, 0.0, 0.4, 1.3, 12.0] {
        assert_eq!(math::tan(x), x.tan());
        assert_eq!(math::exp(x), x.exp());
        assert_eq!(math::asin(x / 13.0), (x / 13.0).asin());
    }
}

#[test]
fn sin_and_cos_alone_equal_sin_cos_bit_for_bit() {
    for x in points(-1.0e5, 1.0e5, DENSE).chain(points(-4.0, 4.0, DENSE)) {
        let (s, c) = m::sin_cos(x);
        assert_eq!(m::sin(x).to_bits(), s.to_bits(), "sin({x:e})");
        assert_eq!(m::cos(x).to_bits(), c.to_bits(), "cos({x:e})");
    }
    for x in [2.0e5, -1e300, f64::INFINITY] {
        assert_eq!(m::sin(x).to_bits(), x.sin().to_bits());
        assert_eq!(m::cos(x).to_bits(), x.cos().to_bits());
    }
    assert!(m::sin(f64::NAN).is_nan() && m::cos(f64::NAN).is_nan());
}
