//! What a controller accepts as input: every component of a measurement,
//! reference or setpoint finite and within [`MAX_INPUT_MAGNITUDE`], the
//! period dt within [[`MIN_DT`], [`MAX_DT`]]. A step given anything else
//! returns the safe output ([`crate::LimitFlags::invalid_input`]).

use nalgebra::Vector3;

use crate::real::{lit, Real};

/// The largest magnitude of a usable measurement, reference or setpoint
/// component, 10⁶ in SI units (m, rad, m/s, rad/s, m/s², N): far beyond
/// any flight, and small enough that, with the constructors' bounds
/// ([`crate::config::MAX_MAGNITUDE`], [`crate::Params::validate`]), the
/// robust laws' products stay finite in f32 (the property tests of
/// `tests/finite.rs` fly the whole range; fuzzing had found NaN outputs of
/// f32 controllers for finite states near 10²³). An output that is not
/// finite all the same is never returned ([`crate::LimitFlags::invalid_input`]).
pub const MAX_INPUT_MAGNITUDE: f64 = 1e6;

/// The longest usable control period dt (s).
pub const MAX_DT: f64 = 1.0;

/// The shortest usable control period dt (s), a 1 MHz loop: the laws
/// divide by dt (an estimate's rate of change), and a shorter period would
/// let that quotient overflow f32.
pub const MIN_DT: f64 = 1e-6;

/// Whether `x` is finite with magnitude at most [`MAX_INPUT_MAGNITUDE`]
/// (`|x| ≤ max` is false for NaN and ±∞).
#[inline(always)]
pub(crate) fn in_range<T: Real>(x: T) -> bool {
    x.abs() <= lit(MAX_INPUT_MAGNITUDE)
}

/// Whether every listed number is [`in_range`] and [`MIN_DT`] ≤ dt ≤
/// [`MAX_DT`].
///
/// Every component is tested (no early exit): a branch-free pass the
/// compiler vectorises, cheaper than a chain of predicted branches. The
/// arrays hold references: an array of the vectors themselves cost a copy
/// of every component per step.
#[inline(always)]
pub(crate) fn usable<T: Real>(vectors: &[&Vector3<T>], scalars: &[T], dt: T) -> bool {
    let mut all = true;
    for s in scalars {
        all &= in_range(*s);
    }
    for v in vectors {
        all &= in_range(v.x) & in_range(v.y) & in_range(v.z);
    }
    all && dt >= lit(MIN_DT) && dt <= lit(MAX_DT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn usable_refuses_nan_huge_and_bad_dt() {
        let v = Vector3::new(1.0, 2.0, 3.0);
        assert!(usable(&[&v], &[0.5], 1e-3));
        assert!(!usable(&[&Vector3::new(1.0, f64::NAN, 3.0)], &[0.5], 1e-3));
        assert!(!usable(&[&v], &[2e6], 1e-3));
        assert!(!usable(&[&v], &[0.5], 0.0));
        assert!(!usable(&[&v], &[0.5], 1.5));
        assert!(!usable(&[&v], &[0.5], 1e-7));
        assert!(usable(&[&v], &[0.5], MIN_DT));
    }
}
