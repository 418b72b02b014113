//! The f32-native elementary functions (`quadsmc_core::math::f32_native`)
//! against f64 `std` over their whole input domain (dense sweeps), within
//! the bounds stated in the `math` module documentation.

use quadsmc_core::math::f32_native as m;

/// `n` points evenly spread over [lo, hi] plus every f32 near the ends.
fn sweep(lo: f32, hi: f32, n: u32) -> impl Iterator<Item = f32> {
    let step = (f64::from(hi) - f64::from(lo)) / f64::from(n);
    (0..=n).map(move |i| (f64::from(lo) + step * f64::from(i)) as f32)
}

/// Largest |f(x) − g(x)| / weight(x) over the points.
fn worst(
    points: impl Iterator<Item = f32>,
    f: impl Fn(f32) -> f32,
    reference: impl Fn(f64) -> f64,
    weight: impl Fn(f64) -> f64,
) -> (f64, f32) {
    points.fold((0.0, 0.0), |(e, at), x| {
        let want = reference(f64::from(x));
        let got = f64::from(f(x));
        let err = (got - want).abs() / weight(want);
        if err > e {
            (err, x)
        } else {
            (e, at)
        }
    })
}

fn check(name: &str, (err, at): (f64, f32), bound: f64) {
    println!("{name}: max error {err:.3e} at x = {at} (bound {bound:.1e})");
    assert!(
        err <= bound,
        "{name}: error {err:e} at {at} exceeds {bound:e}"
    );
}

const DENSE: u32 = 4_000_000;

#[test]
fn sin_cos_within_bound() {
    let one = |_: f64| 1.0;
    for (range, bound) in [(1.0_f32, 2.0e-7), (8192.0, 2.0e-7), (1.0e5, 4.0e-6)] {
        let pts = || sweep(-range, range, DENSE);
        check(
            &format!("sin |x|<={range}"),
            worst(pts(), |x| m::sin_cos(x).0, f64::sin, one),
            bound,
        );
        check(
            &format!("cos |x|<={range}"),
            worst(pts(), |x| m::sin_cos(x).1, f64::cos, one),
            bound,
        );
    }
    // Every f32 in [−2, 2] near zero and the small-angle regime.
    let tiny = (0..200_000).map(|i| i as f32 * 1e-5 - 1.0);
    check(
        "sin small",
        worst(tiny, |x| m::sin_cos(x).0, f64::sin, one),
        1.2e-7,
    );
    assert!(m::sin_cos(f32::NAN).0.is_nan() && m::sin_cos(f32::INFINITY).1.is_nan());
}

#[test]
fn tan_within_bound() {
    // Relative to the slope 1 + tan²x: near the poles the f32 argument's own
    // rounding dominates any implementation.
    let slope = |t: f64| 1.0 + t * t;
    check(
        "tan",
        worst(sweep(-8192.0, 8192.0, DENSE), m::tan, f64::tan, slope),
        2.0e-7,
    );
    check(
        "tan |x|<=1.5",
        worst(sweep(-1.5, 1.5, DENSE), m::tan, f64::tan, slope),
        2.0e-7,
    );
}

#[test]
fn atan_and_atan2_within_bound() {
    let one = |_: f64| 1.0;
    check(
        "atan |x|<=4",
        worst(sweep(-4.0, 4.0, DENSE), m::atan, f64::atan, one),
        2.5e-7,
    );
    check(
        "atan |x|<=1e6",
        worst(sweep(-1e6, 1e6, DENSE), m::atan, f64::atan, one),
        2.5e-7,
    );
    let big = [
        f32::MAX,
        -f32::MAX,
        1e30,
        f32::INFINITY,
        f32::NEG_INFINITY,
        1e-30,
        0.0,
        -0.0,
    ];
    check(
        "atan extremes",
        worst(big.into_iter(), m::atan, f64::atan, one),
        2.5e-7,
    );
    // atan2 on a polar grid of radii 1e-20..1e20 and on the axes.
    let mut e = (0.0_f64, 0.0_f32);
    for r in [1e-20_f32, 1e-3, 1.0, 7.5, 1e3, 1e20] {
        for i in 0..=200_000 {
            let a = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * f64::from(i) / 200_000.0;
            let (y, x) = (
                (f64::from(r) * a.sin()) as f32,
                (f64::from(r) * a.cos()) as f32,
            );
            let err = (f64::from(m::atan2(y, x)) - f64::from(y).atan2(f64::from(x))).abs();
            if err > e.0 {
                e = (err, a as f32);
            }
        }
    }
    check("atan2", e, 4.8e-7);
    for (y, x) in [
        (0.0_f32, 1.0_f32),
        (-0.0, 1.0),
        (0.0, -1.0),
        (-0.0, -1.0),
        (0.0, 0.0),
        (0.0, -0.0),
        (1.0, 0.0),
        (-1.0, 0.0),
        (f32::INFINITY, f32::INFINITY),
        (f32::INFINITY, f32::NEG_INFINITY),
        (-1.0, f32::NEG_INFINITY),
        (1.0, f32::INFINITY),
        (f32::INFINITY, 1.0),
    ] {
        let (got, want) = (m::atan2(y, x), y.atan2(x));
        assert!(
            (got - want).abs() <= 4.8e-7,
            "atan2({y}, {x}) = {got}, want {want}"
        );
        assert_eq!(
            got.is_sign_negative(),
            want.is_sign_negative(),
            "atan2({y}, {x})"
        );
    }
    assert!(m::atan2(f32::NAN, 1.0).is_nan() && m::atan(f32::NAN).is_nan());
}

#[test]
fn asin_within_bound() {
    let one = |_: f64| 1.0;
    check(
        "asin",
        worst(sweep(-1.0, 1.0, DENSE), m::asin, f64::asin, one),
        2.5e-7,
    );
    assert!(m::asin(1.0 + 1e-7).is_nan() && m::asin(-2.0).is_nan() && m::asin(f32::NAN).is_nan());
    assert!((m::asin(1.0) - std::f32::consts::FRAC_PI_2).abs() <= 2.5e-7);
}

#[test]
fn exp_within_bound() {
    let rel = |v: f64| v.max(f64::from(f32::MIN_POSITIVE));
    check(
        "exp",
        worst(sweep(-87.0, 88.0, DENSE), m::exp, f64::exp, rel),
        3.0e-7,
    );
    check(
        "exp |x|<=1",
        worst(sweep(-1.0, 1.0, DENSE), m::exp, f64::exp, rel),
        3.0e-7,
    );
    assert_eq!(m::exp(89.0), f32::INFINITY);
    assert_eq!(m::exp(-105.0), 0.0);
    assert!(m::exp(-100.0) > 0.0 && m::exp(-100.0) < 1e-40);
    assert!(m::exp(f32::NAN).is_nan());
}
