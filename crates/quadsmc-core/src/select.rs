//! Branch-free `max`, `min` and `clamp` for the control step.
//!
//! Each is one select of the form `if a > b { a } else { b }`. On x86 that
//! is exactly `maxsd`/`minsd` (one instruction, and the components of a
//! vector go two or four at a time); on a Cortex-M4F a compare and a
//! conditional move. `f64::max` must also return the other operand when
//! one is NaN (IEEE maxNum), which costs a compare and a blend more, and
//! simba's `clamp` compiles to two compares and two blends. Measured on
//! the PC step: the projection of the attitude estimates alone was 79 of
//! its 1,305 instructions.
//!
//! NaN: `max(NaN, b) = b`, `min(NaN, b) = b`, and `clamp(NaN, lo, hi) = lo`,
//! so a projection never keeps a NaN estimate.

use nalgebra::SVector;

use crate::real::Real;

/// The larger of `a` and `b`; `b` when either is NaN.
#[inline(always)]
pub fn max<T: Real>(a: T, b: T) -> T {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of `a` and `b`; `b` when either is NaN.
#[inline(always)]
pub fn min<T: Real>(a: T, b: T) -> T {
    if a < b {
        a
    } else {
        b
    }
}

/// `x` held in `[lo, hi]` (for `lo ≤ hi`); `lo` for a NaN `x`.
#[inline(always)]
pub fn clamp<T: Real>(x: T, lo: T, hi: T) -> T {
    min(max(x, lo), hi)
}

/// [`clamp`] of each component of `x` into `[lo_i, hi_i]`.
#[inline(always)]
pub fn clamp_each<T: Real, const N: usize>(
    x: &SVector<T, N>,
    lo: &SVector<T, N>,
    hi: &SVector<T, N>,
) -> SVector<T, N> {
    x.zip_zip_map(lo, hi, clamp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector4;

    #[test]
    fn clamp_agrees_with_the_definition_on_ordered_bounds() {
        for (x, lo, hi, want) in [
            (0.5, 0.0, 1.0, 0.5),
            (-2.0, -1.0, 1.0, -1.0),
            (3.0, -1.0, 1.0, 1.0),
            (1.0, 1.0, 1.0, 1.0),
            (f64::INFINITY, 0.0, 2.0, 2.0),
            (f64::NEG_INFINITY, 0.0, 2.0, 0.0),
        ] {
            assert_eq!(clamp(x, lo, hi), want, "clamp({x}, {lo}, {hi})");
            assert_eq!(clamp(x as f32, lo as f32, hi as f32), want as f32);
        }
    }

    #[test]
    fn nan_never_survives_a_clamp_or_a_max_with_a_number() {
        assert_eq!(clamp(f64::NAN, -1.0, 2.0), -1.0);
        assert_eq!(clamp(f32::NAN, 0.5, 2.0), 0.5);
        assert_eq!(max(f64::NAN, 0.0), 0.0);
        assert_eq!(min(f64::NAN, 3.0), 3.0);
    }

    #[test]
    fn clamp_each_holds_every_component_in_its_own_box() {
        let x = Vector4::new(-5.0, 0.25, 9.0, f64::NAN);
        let lo = Vector4::new(-1.0, 0.0, 0.0, -2.0);
        let hi = Vector4::new(1.0, 1.0, 3.0, 2.0);
        assert_eq!(
            clamp_each(&x, &lo, &hi),
            Vector4::new(-1.0, 0.25, 3.0, -2.0)
        );
    }
}
