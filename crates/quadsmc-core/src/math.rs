//! The elementary functions the core calls, per precision.
//!
//! * **f64** uses this crate's kernels for `sin`, `cos`, `sin_cos`, `atan`
//!   and `atan2` ([`f64_native`]: polynomials fitted by
//!   `scripts/fit_f64_kernels.py`, Cody–Waite reduction, Estrin
//!   evaluation), and nalgebra's `RealField` methods (std or the `libm`
//!   crate) for `tan`, `asin`, `exp` and for sin/cos of |x| > 10⁵. The
//!   kernels are within one ulp of glibc's correctly rounded functions
//!   (table below) at about half their instructions; sin/cos and
//!   atan2 were 40 % of a PC step and most of the plant's derivative.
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
//! The f64 kernels against glibc's `std` functions, by dense and random
//! sweeps in `tests/math_f64.rs` (measured maxima equal the bounds):
//!
//! | function | domain | bound |
//! |---|---|---|
//! | `sin`, `cos`, `sin_cos` | \|x\| ≤ π/4 | 1 ulp |
//! | `sin`, `cos`, `sin_cos` | \|x\| ≤ 10⁵ | 1.1e-16 absolute (one ulp of values in [½, 1)) |
//! | `sin`, `cos`, `sin_cos` | \|x\| > 10⁵, ±∞, NaN | the platform's, bit for bit |
//! | `atan` | all x | 1 ulp |
//! | `atan2` | all (y, x), IEEE signed zeros and infinities | 1 ulp |
//!
//! Outside those domains the functions stay total (no panic): NaN in, NaN
//! out; `asin` of \|x\| > 1 is NaN; `exp` saturates to +∞ / 0.
//! `sqrt` is not listed: it is correctly rounded in both precisions, on a
//! hard-float ARM target (Cortex-M4F and up) by the FPU's `vsqrt.f32`
//! ([`f32_native::sqrt`]), elsewhere by nalgebra's (std's or libm's).

/// The elementary functions used by the core, with an implementation per
/// precision (see the module documentation). Implemented for `f32` and
/// `f64`; [`crate::Real`] requires it.
pub trait Elementary: Sized + Copy {
    /// (sin x, cos x).
    fn el_sin_cos(self) -> (Self, Self);
    /// sin x (by default the first of [`Elementary::el_sin_cos`]).
    #[inline]
    fn el_sin(self) -> Self {
        self.el_sin_cos().0
    }
    /// cos x (by default the second of [`Elementary::el_sin_cos`]).
    #[inline]
    fn el_cos(self) -> Self {
        self.el_sin_cos().1
    }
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
    /// √x, correctly rounded; NaN for x < 0.
    fn el_sqrt(self) -> Self;
}

impl Elementary for f64 {
    #[inline]
    fn el_sin_cos(self) -> (Self, Self) {
        f64_native::sin_cos(self)
    }
    #[inline]
    fn el_sin(self) -> Self {
        f64_native::sin(self)
    }
    #[inline]
    fn el_cos(self) -> Self {
        f64_native::cos(self)
    }
    #[inline]
    fn el_tan(self) -> Self {
        nalgebra::ComplexField::tan(self)
    }
    #[inline]
    fn el_atan(self) -> Self {
        f64_native::atan(self)
    }
    #[inline(always)]
    fn el_atan2(self, x: Self) -> Self {
        f64_native::atan2(self, x)
    }
    #[inline]
    fn el_asin(self) -> Self {
        nalgebra::ComplexField::asin(self)
    }
    #[inline]
    fn el_exp(self) -> Self {
        nalgebra::ComplexField::exp(self)
    }
    #[inline(always)]
    fn el_sqrt(self) -> Self {
        nalgebra::ComplexField::sqrt(self)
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
    #[inline(always)]
    fn el_sqrt(self) -> Self {
        f32_native::sqrt(self)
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
    x.el_sin()
}
/// cos x in the working precision.
#[inline]
pub fn cos<T: Elementary>(x: T) -> T {
    x.el_cos()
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
/// √x in the working precision, correctly rounded.
#[inline(always)]
pub fn sqrt<T: Elementary>(x: T) -> T {
    x.el_sqrt()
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

    /// √x, correctly rounded (IEEE 754), NaN for x < 0: on a hard-float
    /// ARM target the FPU's `vsqrt.f32` (five instructions with the moves
    /// in and out), where nalgebra without `std` calls `libm::sqrtf`, a
    /// software routine of about 55; both round correctly, so the results
    /// are the same bits
    /// (a firmware run prints the host's errors, `tests/firmware.rs`).
    #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
    #[inline(always)]
    #[allow(unsafe_code)]
    pub fn sqrt(x: f32) -> f32 {
        let bits: u32;
        // SAFETY: the three instructions move x into s15, take its square
        // root there and move the result out; s15 is declared clobbered.
        // They touch no memory, no stack and no condition flags (only the
        // FPSCR's cumulative exception bits, which nothing here reads), and
        // every hard-float ARM target has them (VFPv2 and later). The value
        // passes through a core register because Rust's `sreg` operands
        // require the `vfp2` target feature, which thumbv7em-none-eabihf
        // (the Cortex-M4F's single-precision FPU) does not enable.
        unsafe {
            core::arch::asm!(
                "vmov s15, {x}",
                "vsqrt.f32 s15, s15",
                "vmov {y}, s15",
                x = in(reg) x.to_bits(),
                y = lateout(reg) bits,
                out("s15") _,
                options(pure, nomem, nostack, preserves_flags),
            );
        }
        f32::from_bits(bits)
    }

    /// √x, correctly rounded (IEEE 754), NaN for x < 0.
    #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
    #[inline(always)]
    pub fn sqrt(x: f32) -> f32 {
        nalgebra::ComplexField::sqrt(x)
    }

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
            (sqrt(z), z, true)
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

/// The f64 kernels: polynomials fitted for this crate
/// (`scripts/fit_f64_kernels.py` prints the constants below) with
/// Cody–Waite argument reduction. About half the instructions of glibc's
/// correctly rounded `sincos` and `atan2`, within 1 ulp of them (bounds in
/// the module documentation); no table, and no branch on data except the
/// range reduction.
// The π parts the script prints equal core's consts; written out beside
// their remainders they show the split.
#[allow(
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::approx_constant
)]
pub mod f64_native {
    /// S(z), lowest degree first: sin r = r + r·z·S(z) on |r| ≤ π/4.
    const SIN: [f64; 7] = [
        -0.16666666666666666,
        0.008333333333333331,
        -0.00019841269841265065,
        2.7557319219339167e-06,
        -2.5052106232447578e-08,
        1.6058531618986147e-10,
        -7.586697117706918e-13,
    ];

    /// C(z), lowest degree first: cos r = 1 − z/2 + z²·C(z) on |r| ≤ π/4.
    const COS: [f64; 6] = [
        0.041666666666666664,
        -0.0013888888888887398,
        2.480158729876569e-05,
        -2.7557317271729793e-07,
        2.08761462684032e-09,
        -1.1382632425521717e-11,
    ];

    /// A(z), lowest degree first: atan t = t + t·z·A(z) on |t| ≤ 7/16.
    const ATAN: [f64; 12] = [
        -0.3333333333333333,
        0.1999999999999941,
        -0.14285714285566806,
        0.11111111096645038,
        -0.09090908355602592,
        0.07692285554889286,
        -0.06666241923359964,
        0.05876946456755061,
        -0.05216679739313656,
        0.04492259293193656,
        -0.033128134256069586,
        0.014773184616983806,
    ];

    /// π/2 = PIO2_1 + PIO2_2 + PIO2_3 (33, 33 and 53 significant bits).
    const PIO2_1: f64 = 1.5707963267341256;
    const PIO2_2: f64 = 6.077100506303966e-11;
    const PIO2_3: f64 = 2.0222662487959506e-21;

    /// atan(1/2) = ATAN_HALF_HI + ATAN_HALF_LO.
    const ATAN_HALF_HI: f64 = 0.4636476090008061;
    const ATAN_HALF_LO: f64 = 2.2698777452961687e-17;

    /// π/4 = PIO4_HI + PIO4_LO.
    const PIO4_HI: f64 = 0.7853981633974483;
    const PIO4_LO: f64 = 3.061616997868383e-17;

    /// atan(3/2) = ATAN_THREE_HALVES_HI + ATAN_THREE_HALVES_LO.
    const ATAN_THREE_HALVES_HI: f64 = 0.982793723247329;
    const ATAN_THREE_HALVES_LO: f64 = 1.3903311031230998e-17;

    /// π/2 = PIO2_HI + PIO2_LO.
    const PIO2_HI: f64 = 1.5707963267948966;
    const PIO2_LO: f64 = 6.123233995736766e-17;

    /// π = PI_HI + PI_LO.
    const PI_HI: f64 = 3.141592653589793;
    const PI_LO: f64 = 1.2246467991473532e-16;

    /// Above this |x| sin and cos fall back to the platform's functions
    /// (the three-part π/2 is exact for multiples up to 2²⁰).
    const REDUCTION_LIMIT: f64 = 1.0e5;
    /// 1.5·2⁵²: adding and subtracting it rounds a |v| < 2⁵¹ to an integer.
    const ROUNDER: f64 = 6_755_399_441_055_744.0;

    // The polynomials are evaluated by Estrin's scheme: pairs c_i + c_{i+1}·z
    // combined with z², z⁴, z⁸. The chains are a third as long as Horner's
    // rule, and the control step, one long dependency chain, waits on them.

    /// sin r on |r| ≤ π/4 (plus the reduction's slack): r + r·z·S(z).
    #[inline(always)]
    fn sin_kernel(r: f64, z: f64) -> f64 {
        let [c0, c1, c2, c3, c4, c5, c6] = SIN;
        let (z2, z4) = (z * z, z * z * (z * z));
        let s = (c0 + c1 * z) + z2 * (c2 + c3 * z) + z4 * ((c4 + c5 * z) + z2 * c6);
        r + r * z * s
    }

    /// cos r on |r| ≤ π/4: 1 − z/2 rounded, plus what that rounding lost,
    /// plus z²·C(z).
    #[inline(always)]
    fn cos_kernel(z: f64) -> f64 {
        let [c0, c1, c2, c3, c4, c5] = COS;
        let (z2, z4) = (z * z, z * z * (z * z));
        let c = (c0 + c1 * z) + z2 * (c2 + c3 * z) + z4 * (c4 + c5 * z);
        let hz = 0.5 * z;
        let w = 1.0 - hz;
        w + (((1.0 - w) - hz) + z2 * c)
    }

    /// A(z) of atan t = t + t·z·A(z) on |t| ≤ 7/16.
    #[inline(always)]
    fn atan_poly(z: f64) -> f64 {
        let [c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11] = ATAN;
        let z2 = z * z;
        let z4 = z2 * z2;
        let z8 = z4 * z4;
        let low = (c0 + c1 * z) + z2 * (c2 + c3 * z);
        let mid = (c4 + c5 * z) + z2 * (c6 + c7 * z);
        let high = (c8 + c9 * z) + z2 * (c10 + c11 * z);
        (low + z4 * mid) + z8 * high
    }

    /// The platform's functions for the arguments the kernels leave out.
    /// Kept out of line and cold: LLVM takes its `sin`/`cos` intrinsics
    /// for cheap and, inlined, computed them on every call beside the
    /// kernel (measured: libm's `sin` and `cos` ran for every Δ(t)).
    mod platform {
        #[cold]
        #[inline(never)]
        pub(super) fn sin_cos(x: f64) -> (f64, f64) {
            nalgebra::ComplexField::sin_cos(x)
        }
        #[cold]
        #[inline(never)]
        pub(super) fn sin(x: f64) -> f64 {
            nalgebra::ComplexField::sin(x)
        }
        #[cold]
        #[inline(never)]
        pub(super) fn cos(x: f64) -> f64 {
            nalgebra::ComplexField::cos(x)
        }
    }

    /// Whether |x| ≤ [`REDUCTION_LIMIT`] (false for NaN and ±∞).
    #[inline(always)]
    fn reducible(x: f64) -> bool {
        x.abs() <= REDUCTION_LIMIT
    }

    /// x = k·π/2 + r with |r| ≤ π/4, for |x| ≤ [`REDUCTION_LIMIT`]; on the
    /// primary range k = 0 and r = x exactly, without the reduction.
    #[inline(always)]
    fn reduce(x: f64) -> (i64, f64) {
        if x.abs() <= core::f64::consts::FRAC_PI_4 {
            return (0, x);
        }
        let k = (x * core::f64::consts::FRAC_2_PI + ROUNDER) - ROUNDER;
        // k is an integer of magnitude below 2¹⁷: the cast is exact.
        (k as i64, ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3)
    }

    /// (sin x, cos x).
    #[inline]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        if !reducible(x) {
            return platform::sin_cos(x);
        }
        let (k, r) = reduce(x);
        let z = r * r;
        let (s, c) = (sin_kernel(r, z), cos_kernel(z));
        match k & 3 {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }

    /// sin x: the one kernel its quadrant needs; equal to `sin_cos(x).0`.
    #[inline]
    pub fn sin(x: f64) -> f64 {
        if !reducible(x) {
            return platform::sin(x);
        }
        let (k, r) = reduce(x);
        let z = r * r;
        let v = if k & 1 == 0 {
            sin_kernel(r, z)
        } else {
            cos_kernel(z)
        };
        if k & 2 == 0 {
            v
        } else {
            -v
        }
    }

    /// cos x: the one kernel its quadrant needs; equal to `sin_cos(x).1`.
    #[inline]
    pub fn cos(x: f64) -> f64 {
        if !reducible(x) {
            return platform::cos(x);
        }
        let (k, r) = reduce(x);
        let z = r * r;
        let v = if k & 1 == 0 {
            cos_kernel(z)
        } else {
            sin_kernel(r, z)
        };
        if (k + 1) & 2 == 0 {
            v
        } else {
            -v
        }
    }

    /// atan a for a ≥ 0 (or +∞), reduced to |t| ≤ 7/16 by
    /// atan a = atan c + atan((a − c)/(1 + a·c)) with c = 1/2, 1 or 3/2
    /// (the numerator is exact on each interval), or
    /// atan a = π/2 − atan(1/a) above 39/16.
    #[inline(always)]
    fn atan_non_negative(a: f64) -> f64 {
        let (hi, lo, t) = if a < 0.4375 {
            (0.0, 0.0, a)
        } else if a < 0.6875 {
            (ATAN_HALF_HI, ATAN_HALF_LO, (2.0 * a - 1.0) / (2.0 + a))
        } else if a < 1.1875 {
            (PIO4_HI, PIO4_LO, (a - 1.0) / (a + 1.0))
        } else if a < 2.4375 {
            (
                ATAN_THREE_HALVES_HI,
                ATAN_THREE_HALVES_LO,
                (a - 1.5) / (1.0 + 1.5 * a),
            )
        } else {
            (PIO2_HI, PIO2_LO, -1.0 / a)
        };
        let z = t * t;
        hi + (lo + (t + t * z * atan_poly(z)))
    }

    /// atan x.
    #[inline]
    pub fn atan(x: f64) -> f64 {
        if x.is_nan() {
            return x;
        }
        let y = atan_non_negative(x.abs());
        if x.is_sign_negative() {
            -y
        } else {
            y
        }
    }

    /// atan2(y, x), the angle of the point (x, y) in [−π, π], with the
    /// IEEE special cases of signed zeros and infinities.
    #[inline(always)]
    pub fn atan2(y: f64, x: f64) -> f64 {
        if x.is_nan() || y.is_nan() {
            return f64::NAN;
        }
        let neg_y = y.is_sign_negative();
        let signed = |v: f64| if neg_y { -v } else { v };
        if y == 0.0 {
            // ±0 for x > +0 or x = +0, ±π for x < 0 or x = −0.
            return if x.is_sign_negative() {
                signed(PI_HI)
            } else {
                y
            };
        }
        if x == 0.0 || (y.is_infinite() && x.is_finite()) {
            return signed(PIO2_HI);
        }
        if x.is_infinite() {
            let v = match (y.is_infinite(), x > 0.0) {
                (true, true) => PIO4_HI,
                (true, false) => 3.0 * PIO4_HI,
                (false, true) => 0.0,
                (false, false) => PI_HI,
            };
            return signed(v);
        }
        let first = atan_non_negative(y.abs() / x.abs());
        let angle = if x > 0.0 {
            first
        } else {
            (PI_HI - first) + PI_LO
        };
        signed(angle)
    }
}
