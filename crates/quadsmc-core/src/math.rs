//! The elementary functions the core calls, per precision.
//!
//! * **f64** calls nalgebra's `RealField` methods (std or the `libm` crate):
//!   host results in double precision are exactly those of the platform.
//! * **f32** uses the f32-native minimax polynomials below (Cephes' `sinf`,
//!   `cosf`, `tanf`, `atanf`, `asinf`, `expf` coefficients with Cody–Waite
//!   range reduction), on every target. The `libm` crate's f32 kernels
//!   compute in f64 internally, which on a Cortex-M4F (single-precision FPU
//!   only) means soft-float `__aeabi_d*` calls: slow, and code the firmware
//!   budget forbids. Using the same f32 code on the host makes a host f32
//!   run a faithful model of the firmware.
//!
//! Accuracy of the f32 functions against f64 references, checked by a
//! dense sweep in `tests/math.rs` (absolute error; ulp(1) = 1.19e-7):
//!
//! | function | domain | bound |
//! |---|---|---|
//! | `sin`, `cos`, `sin_cos` | \|x\| ≤ 8192 | 2.0e-7 |
//! | `sin`, `cos`, `sin_cos` | \|x\| ≤ 1e5 | 4e-6 (argument reduction in f32) |
//! | `tan` | \|x\| ≤ 8192 | 2.0e-7 · (1 + tan²x) (relative to the slope) |
//! | `atan` | all x | 2.5e-7 |
//! | `atan2` | all (y, x) | 4.8e-7 |
//! | `asin` | \[−1, 1\] | 2.5e-7 |
//! | `exp` | \[−87, 88\] | 3e-7 · eˣ (relative) |
//!
//! Outside those domains the functions stay total (no panic): NaN in, NaN
//! out; `asin` of \|x\| > 1 is NaN; `exp` saturates to +∞ / 0.
//! `sqrt` is not listed: the f32 square root is native everywhere (the FPU's
//! `vsqrt.f32` / `libm::sqrtf` works in f32).

/// The elementary functions used by the core, with an implementation per
/// precision (see the module documentation). Implemented for `f32` and
/// `f64`; [`crate::Real`] requires it.
pub trait Elementary: Sized + Copy {
    /// (sin x, cos x).
    fn el_sin_cos(self) -> (Self, Self);
    /// tan x.
    fn el_tan(self) -> Self;
    /// atan x.
    fn el_atan(self) -> Self;
    /// atan2(self, x), the angle of (x, self).
    fn el_atan2(self, x: Self) -> Self;
    /// asin x.
    fn el_asin(self) -> Self;
    /// eˣ.
    fn el_exp(self) -> Self;
}

impl Elementary for f64 {
    #[inline]
    fn el_sin_cos(self) -> (Self, Self) {
        nalgebra::ComplexField::sin_cos(self)
    }
    #[inline]
    fn el_tan(self) -> Self {
        nalgebra::ComplexField::tan(self)
    }
    #[inline]
    fn el_atan(self) -> Self {
        nalgebra::ComplexField::atan(self)
    }
    #[inline]
    fn el_atan2(self, x: Self) -> Self {
        nalgebra::RealField::atan2(self, x)
    }
    #[inline]
    fn el_asin(self) -> Self {
        nalgebra::ComplexField::asin(self)
    }
    #[inline]
    fn el_exp(self) -> Self {
        nalgebra::ComplexField::exp(self)
    }
}

impl Elementary for f32 {
    #[inline]
    fn el_sin_cos(self) -> (Self, Self) {
        f32_native::sin_cos(self)
    }
    #[inline]
    fn el_tan(self) -> Self {
        f32_native::tan(self)
    }
    #[inline]
    fn el_atan(self) -> Self {
        f32_native::atan(self)
    }
    #[inline]
    fn el_atan2(self, x: Self) -> Self {
        f32_native::atan2(self, x)
    }
    #[inline]
    fn el_asin(self) -> Self {
        f32_native::asin(self)
    }
    #[inline]
    fn el_exp(self) -> Self {
        f32_native::exp(self)
    }
}

/// (sin x, cos x) in the working precision.
#[inline]
pub fn sin_cos<T: Elementary>(x: T) -> (T, T) {
    x.el_sin_cos()
}
/// sin x in the working precision.
#[inline]
pub fn sin<T: Elementary>(x: T) -> T {
    x.el_sin_cos().0
}
/// cos x in the working precision.
#[inline]
pub fn cos<T: Elementary>(x: T) -> T {
    x.el_sin_cos().1
}
/// tan x in the working precision.
#[inline]
pub fn tan<T: Elementary>(x: T) -> T {
    x.el_tan()
}
/// atan x in the working precision.
#[inline]
pub fn atan<T: Elementary>(x: T) -> T {
    x.el_atan()
}
/// atan2(y, x) in the working precision.
#[inline]
pub fn atan2<T: Elementary>(y: T, x: T) -> T {
    y.el_atan2(x)
}
/// asin x in the working precision.
#[inline]
pub fn asin<T: Elementary>(x: T) -> T {
    x.el_asin()
}
/// eˣ in the working precision.
#[inline]
pub fn exp<T: Elementary>(x: T) -> T {
    x.el_exp()
}

/// The f32-native kernels: f32 arithmetic only (no f64, no table), so
/// they compile to single-precision FPU instructions on a Cortex-M4F.
#[allow(clippy::excessive_precision)]
pub mod f32_native {
    use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    /// π/2 in three parts (Cephes' DP1..DP3 × 2): the first has 8
    /// significant bits, so `k · PIO2_1` is exact for |k| < 2¹⁶.
    const PIO2_1: f32 = 1.570_312_5;
    const PIO2_2: f32 = 4.837_512_969_970_703e-4;
    const PIO2_3: f32 = 7.549_789_954_891_882e-8;
    const TWO_OVER_PI: f32 = core::f32::consts::FRAC_2_PI;

    /// Nearest integer of `v` (ties away from zero), for |v| < 2³¹.
    #[inline(always)]
    fn round_i32(v: f32) -> i32 {
        if v >= 0.0 {
            (v + 0.5) as i32
        } else {
            -((-v + 0.5) as i32)
        }
    }

    /// x = k·π/2 + r with |r| ≤ π/4 (slightly more for huge x).
    #[inline(always)]
    fn reduce_pio2(x: f32) -> (i32, f32) {
        let k = round_i32(x * TWO_OVER_PI);
        let kf = k as f32;
        let r = ((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3;
        (k, r)
    }

    /// sin r on |r| ≤ π/4 (Cephes `sinf` polynomial).
    #[inline(always)]
    fn sin_kernel(r: f32) -> f32 {
        let z = r * r;
        ((-1.951_529_589_1e-4 * z + 8.332_160_873_6e-3) * z - 1.666_665_461_1e-1) * z * r + r
    }

    /// cos r on |r| ≤ π/4 (Cephes `cosf` polynomial).
    #[inline(always)]
    fn cos_kernel(r: f32) -> f32 {
        let z = r * r;
        ((2.443_315_711_809_948e-5 * z - 1.388_731_625_493_765e-3) * z + 4.166_664_568_298_827e-2)
            * z
            * z
            - 0.5 * z
            + 1.0
    }

    /// (sin x, cos x).
    pub fn sin_cos(x: f32) -> (f32, f32) {
        if !x.is_finite() {
            return (f32::NAN, f32::NAN);
        }
        let (k, r) = reduce_pio2(x);
        let (s, c) = (sin_kernel(r), cos_kernel(r));
        match k & 3 {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }

    /// tan x.
    pub fn tan(x: f32) -> f32 {
        if !x.is_finite() {
            return f32::NAN;
        }
        let (k, r) = reduce_pio2(x);
        let z = r * r;
        // Cephes `tanf` polynomial on |r| ≤ π/4.
        let t = (((((9.385_401_855_43e-3 * z + 3.119_922_326_97e-3) * z + 2.443_013_545_25e-2)
            * z
            + 5.341_128_070_05e-2)
            * z
            + 1.333_879_940_85e-1)
            * z
            + 3.333_315_685_48e-1)
            * z
            * r
            + r;
        if k & 1 == 0 {
            t
        } else {
            -1.0 / t
        }
    }

    /// atan x.
    pub fn atan(x: f32) -> f32 {
        if x.is_nan() {
            return x;
        }
        let a = x.abs();
        // tan(3π/8) and tan(π/8).
        let (base, t) = if a > 2.414_213_562_373_095 {
            (FRAC_PI_2, -1.0 / a)
        } else if a > 0.414_213_562_373_095 {
            (FRAC_PI_4, (a - 1.0) / (a + 1.0))
        } else {
            (0.0, a)
        };
        let z = t * t;
        // Cephes `atanf` polynomial on |t| ≤ tan(π/8).
        let p = (((8.053_744_495_38e-2 * z - 1.387_768_560_32e-1) * z + 1.997_771_064_78e-1) * z
            - 3.333_294_915_39e-1)
            * z
            * t
            + t;
        let y = base + p;
        if x < 0.0 {
            -y
        } else {
            y
        }
    }

    /// atan2(y, x), the angle of the point (x, y) in [−π, π].
    pub fn atan2(y: f32, x: f32) -> f32 {
        if x.is_nan() || y.is_nan() {
            return f32::NAN;
        }
        let neg_y = y.is_sign_negative();
        let signed = |v: f32| if neg_y { -v } else { v };
        if y == 0.0 {
            // ±0 for x > +0 or x = +0, ±π for x < 0 or x = −0.
            return if x.is_sign_negative() { signed(PI) } else { y };
        }
        if x == 0.0 {
            return signed(FRAC_PI_2);
        }
        if x.is_infinite() {
            let v = match (y.is_infinite(), x > 0.0) {
                (true, true) => FRAC_PI_4,
                (true, false) => 3.0 * FRAC_PI_4,
                (false, true) => 0.0,
                (false, false) => PI,
            };
            return signed(v);
        }
        if y.is_infinite() {
            return signed(FRAC_PI_2);
        }
        // Keep the atan argument in [−1, 1] so y/x neither overflows nor
        // loses the small angle to underflow more than needed.
        let (ay, ax) = (y.abs(), x.abs());
        let first = if ay <= ax {
            atan(ay / ax)
        } else {
            FRAC_PI_2 - atan(ax / ay)
        };
        let angle = if x > 0.0 { first } else { PI - first };
        signed(angle)
    }

    /// asin x (NaN outside [−1, 1]).
    pub fn asin(x: f32) -> f32 {
        let a = x.abs();
        // NaN fails both comparisons.
        if a.is_nan() || a > 1.0 {
            return f32::NAN;
        }
        let (t, z, large) = if a > 0.5 {
            let z = 0.5 * (1.0 - a);
            (nalgebra::ComplexField::sqrt(z), z, true)
        } else {
            (a, a * a, false)
        };
        // Cephes `asinf` polynomial.
        let p = ((((4.216_319_904_8e-2 * z + 2.418_131_104_9e-2) * z + 4.547_002_599_8e-2) * z
            + 7.495_300_268_6e-2)
            * z
            + 1.666_675_242_2e-1)
            * z
            * t
            + t;
        let y = if large { FRAC_PI_2 - (p + p) } else { p };
        if x < 0.0 {
            -y
        } else {
            y
        }
    }

    /// 2ⁿ · v for any n (two steps when 2ⁿ is not a normal f32).
    #[inline(always)]
    fn scale(v: f32, n: i32) -> f32 {
        let pow2 = |e: i32| f32::from_bits(((e + 127) as u32) << 23);
        if n > 127 {
            v * pow2(127) * pow2((n - 127).min(127))
        } else if n < -126 {
            v * pow2(-126) * pow2((n + 126).max(-126))
        } else {
            v * pow2(n)
        }
    }

    /// eˣ.
    pub fn exp(x: f32) -> f32 {
        if x.is_nan() {
            return x;
        }
        if x > 88.8 {
            return f32::INFINITY;
        }
        if x < -104.0 {
            return 0.0;
        }
        let n = round_i32(x * core::f32::consts::LOG2_E);
        let nf = n as f32;
        // ln 2 in two parts (Cephes C1, C2).
        let r = (x - nf * 0.693_359_375) + nf * 2.121_944_4e-4;
        let z = r * r;
        // Cephes `expf` polynomial on |r| ≤ ln2/2.
        let p = (((((1.987_569_15e-4 * r + 1.398_199_950_7e-3) * r + 8.333_451_907_3e-3) * r
            + 4.166_579_589_4e-2)
            * r
            + 1.666_666_545_9e-1)
            * r
            + 5.000_000_120_1e-1)
            * z
            + r
            + 1.0;
        scale(p, n)
    }
}
