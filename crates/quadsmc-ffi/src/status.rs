//! What every function of the C API returns.

use core::ffi::{c_char, c_int, CStr};

/// The result of a call. Only `QS_OK` and `QS_INVALID_INPUT` write the
/// function's outputs; every other status leaves the outputs and the
/// controller as they were.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum qs_status {
    /// Done.
    QS_OK = 0,
    /// A required pointer argument is NULL (`qs_error.argument` names it).
    QS_NULL_POINTER = 1,
    /// A pointer argument is not aligned for its type (the controller
    /// storage needs `QS_CONTROLLER_ALIGN`, the other structs 4).
    QS_MISALIGNED = 2,
    /// A configuration or argument was refused: a parameter, gain or
    /// limit out of its range, an unknown kind, mode, attitude form,
    /// flag bit, or estimate index. `qs_error` names the argument, the
    /// field and its index, the value and what it must be.
    QS_INVALID_ARGUMENT = 3,
    /// The controller storage holds no controller: it was never passed to
    /// `qs_controller_init` successfully (or a caught internal error
    /// cleared it).
    QS_NOT_INITIALISED = 4,
    /// A step's numbers were unusable: NaN, infinite or beyond
    /// `QS_MAX_INPUT_MAGNITUDE`, a quaternion off unit norm by more than
    /// `QS_QUATERNION_TOLERANCE`, Euler-angle rates out of range (pitch
    /// near ±90°, or body rates near the bound), a setpoint thrust of 0
    /// or less, or dt outside [`QS_MIN_DT`, `QS_MAX_DT`]. The safe output was
    /// written (hover thrust, zero torques, level, `QS_LIMIT_INVALID_INPUT`
    /// set) and the controller's state did not change; `qs_error` names
    /// the first unusable field. Or every number was usable but the laws'
    /// output was not (the as-printed mode's NaN; never seen in the robust
    /// mode over the whole input range): the safe output was written and
    /// the controller reset to its constructed state; `qs_error` names
    /// the argument "controller". No step returns `QS_OK` with a number
    /// that is not finite.
    QS_INVALID_INPUT = 5,
    /// A panic was caught at the boundary (host builds only; the core does
    /// not panic). Nothing was written, and the controller storage
    /// involved reads as uninitialised until `qs_controller_init` again.
    QS_INTERNAL_ERROR = 6,
}

/// Every status, in the order of their codes.
const STATUSES: [qs_status; 7] = [
    qs_status::QS_OK,
    qs_status::QS_NULL_POINTER,
    qs_status::QS_MISALIGNED,
    qs_status::QS_INVALID_ARGUMENT,
    qs_status::QS_NOT_INITIALISED,
    qs_status::QS_INVALID_INPUT,
    qs_status::QS_INTERNAL_ERROR,
];

impl qs_status {
    /// The name of the status, as spelt in C.
    pub fn name(self) -> &'static CStr {
        match self {
            Self::QS_OK => c"QS_OK",
            Self::QS_NULL_POINTER => c"QS_NULL_POINTER",
            Self::QS_MISALIGNED => c"QS_MISALIGNED",
            Self::QS_INVALID_ARGUMENT => c"QS_INVALID_ARGUMENT",
            Self::QS_NOT_INITIALISED => c"QS_NOT_INITIALISED",
            Self::QS_INVALID_INPUT => c"QS_INVALID_INPUT",
            Self::QS_INTERNAL_ERROR => c"QS_INTERNAL_ERROR",
        }
    }
}

/// The name of a status code ("QS_OK", "QS_NULL_POINTER", ...), a static
/// string, or "QS_UNKNOWN_STATUS" for a code that is not one. Takes the
/// code as an int so that any value is safe to pass.
#[no_mangle]
pub extern "C" fn qs_status_name(status: c_int) -> *const c_char {
    STATUSES
        .into_iter()
        .find(|s| *s as c_int == status)
        .map_or(c"QS_UNKNOWN_STATUS", qs_status::name)
        .as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_code_has_its_name() {
        for (code, status) in STATUSES.into_iter().enumerate() {
            assert_eq!(status as usize, code);
            // SAFETY: qs_status_name returns a static NUL-terminated string.
            let name = unsafe { CStr::from_ptr(qs_status_name(status as c_int)) };
            assert_eq!(name, status.name());
        }
        // SAFETY: as above.
        let unknown = unsafe { CStr::from_ptr(qs_status_name(-1)) };
        assert_eq!(unknown, c"QS_UNKNOWN_STATUS");
    }
}
