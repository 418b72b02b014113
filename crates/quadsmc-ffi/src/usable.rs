//! The rule every number a step reads must keep (the core's): finite and
//! within ±`QS_MAX_INPUT_MAGNITUDE`, and a period dt in [`QS_MIN_DT`,
//! `QS_MAX_DT`];
//! checked here field by field so that a refusal names the field.

use core::ffi::CStr;

use quadsmc_core::control::inputs::{MAX_DT, MAX_INPUT_MAGNITUDE, MIN_DT};

use crate::error::Failure;
use crate::status::qs_status;

/// The largest magnitude of a usable measurement, reference or setpoint
/// number, 1e6 in SI units (m, m/s, m/s², rad, rad/s, N): far beyond any
/// flight, small enough that, with the ranges `qs_controller_init` holds
/// every configuration number to, the robust laws stay finite in f32 (a
/// property test flies the whole range through this ABI). An output that
/// is not finite all the same is never returned: see `QS_INVALID_INPUT`.
#[allow(clippy::unnecessary_cast)] // written so for cbindgen: `(float)1.0e6` in C
pub const QS_MAX_INPUT_MAGNITUDE: f32 = 1.0e6 as f32;

/// The longest usable control period dt (s).
#[allow(clippy::unnecessary_cast)] // written so for cbindgen: `(float)1.0` in C
pub const QS_MAX_DT: f32 = 1.0 as f32;

/// The shortest usable control period dt (s), a 1 MHz loop: the laws
/// divide by dt.
#[allow(clippy::unnecessary_cast)] // written so for cbindgen: `(float)1.0e-6` in C
pub const QS_MIN_DT: f32 = 1.0e-6 as f32;

const _: () = assert!(QS_MAX_INPUT_MAGNITUDE as f64 == MAX_INPUT_MAGNITUDE);
const _: () = assert!(QS_MAX_DT as f64 == MAX_DT);
const _: () = assert!(QS_MIN_DT == MIN_DT as f32);

/// Whether `x` is finite with |x| ≤ `QS_MAX_INPUT_MAGNITUDE` (false for NaN).
#[inline(always)]
pub fn in_range(x: f32) -> bool {
    x.abs() <= QS_MAX_INPUT_MAGNITUDE
}

/// Whether every value is [`in_range`]: each one tested (no early exit),
/// a branch-free pass for the steps' fast path.
#[inline(always)]
pub fn all(values: &[f32]) -> bool {
    values.iter().fold(true, |all, v| all & in_range(*v))
}

/// The message of a number out of range.
pub(crate) const OUT_OF_RANGE: &CStr = c"must be finite with magnitude <= QS_MAX_INPUT_MAGNITUDE";

/// Every component of the array field `argument.field` in range, or the
/// `QS_INVALID_INPUT` failure of the first that is not.
pub fn array(argument: &'static CStr, field: &'static CStr, values: &[f32]) -> Result<(), Failure> {
    match values.iter().position(|v| !in_range(*v)) {
        None => Ok(()),
        Some(i) => Err(Failure::field(
            qs_status::QS_INVALID_INPUT,
            argument,
            field,
            i32::try_from(i).unwrap_or(-1),
            values.get(i).copied().unwrap_or(f32::NAN),
            OUT_OF_RANGE,
        )),
    }
}

/// The scalar field `argument.field` in range.
pub fn scalar(argument: &'static CStr, field: &'static CStr, value: f32) -> Result<(), Failure> {
    if in_range(value) {
        Ok(())
    } else {
        Err(Failure::field(
            qs_status::QS_INVALID_INPUT,
            argument,
            field,
            -1,
            value,
            OUT_OF_RANGE,
        ))
    }
}

/// The period dt (s) in [`QS_MIN_DT`, `QS_MAX_DT`].
pub fn period(dt: f32) -> Result<(), Failure> {
    if (QS_MIN_DT..=QS_MAX_DT).contains(&dt) {
        Ok(())
    } else {
        Err(Failure::field(
            qs_status::QS_INVALID_INPUT,
            c"dt",
            c"",
            -1,
            dt,
            c"must be in [QS_MIN_DT, QS_MAX_DT] s",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_bad_component_is_named() {
        assert!(array(c"m", c"pos", &[0.0, 1.0, -2.0]).is_ok());
        let failure = array(c"m", c"pos", &[0.0, 2e6, f32::NAN]).err();
        assert_eq!(
            failure.map(|f| (f.detail.index, f.detail.value)),
            Some((1, 2e6))
        );
        assert!(scalar(c"r", c"yaw", f32::INFINITY).is_err());
        assert!(period(1e-3).is_ok() && period(1.0).is_ok());
        assert!(period(0.0).is_err() && period(-1e-3).is_err() && period(f32::NAN).is_err());
        assert!(period(1.5).is_err() && period(1e-7).is_err());
        assert!(period(QS_MIN_DT).is_ok());
        assert!(all(&[0.0, -1e6, 1e6]) && all(&[]));
        assert!(!all(&[0.0, f32::NAN]) && !all(&[2e6, 0.0]));
    }
}
