//! A built controller's own gains changed by name: SE3's and PX4's, which
//! `qs_gains` (PC's, from which the paper's four take theirs) does not
//! hold. The names are the scenario tables' (`[controller.se3]`,
//! `[controller.px4]`), one list in the core (`Fields`).

use core::ffi::{c_char, CStr};

use quadsmc_core::{OwnGainError, SetError};

use crate::boundary::{self, run};
use crate::error::{qs_error, Failure};
use crate::status::qs_status;
use crate::storage::{self, qs_controller};

/// Sets the gain `name` of a `QS_KIND_SE3` or `QS_KIND_PX4` controller to
/// `values[0..count]`: `count` = 3 for a gain per axis (SE3's `kp_pos`,
/// `kd_pos`, `k_r`, `k_omega`), 1 for a scalar (SE3's `k_ff`, each of
/// PX4's parameters, by its name in lower case: `mc_rollrate_p`,
/// `mpc_xy_p`, …; docs/scenarios.md lists them with their units and
/// ranges). The controller is rebuilt on the same vehicle and limits and
/// starts again, as after `qs_reset`.
///
/// Returns `QS_OK`; `QS_NULL_POINTER` / `QS_MISALIGNED` for `controller`,
/// `name` or `values`; `QS_NOT_INITIALISED`; `QS_INVALID_ARGUMENT` for a
/// controller of the paper's four (argument "controller": they take their
/// gains from `qs_gains` at init), a name that is not one of the kind's
/// gains ("name"), a `count` that is not the gain's ("count"), or a value
/// out of the gain's range ("gains", the field and index named). On any
/// failure the controller is unchanged.
///
/// # Safety
/// `controller` must be NULL or point to a readable and writable
/// `qs_controller`; `name` NULL or a NUL-terminated string; `values` NULL
/// or readable as `count` floats (at most 3 are read); `error` NULL or
/// writable as a `qs_error`.
#[no_mangle]
pub unsafe extern "C" fn qs_controller_set_gain(
    controller: *mut qs_controller,
    name: *const c_char,
    values: *const f32,
    count: u32,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: every pointer is checked before it is read or written.
    unsafe {
        run(error, || {
            let slot = storage::slot(controller)?;
            boundary::check(name, c"name")?;
            boundary::check(values, c"values")?;
            let len = match count {
                1 | 3 => count as usize,
                _ => return Err(count_failure(count)),
            };
            // SAFETY: checked non-NULL; NUL-terminated by the contract.
            let name = CStr::from_ptr(name).to_str().map_err(|_| unknown_name())?;
            let mut numbers = [0.0_f32; 3];
            for (i, x) in numbers.iter_mut().take(len).enumerate() {
                // SAFETY: checked non-NULL and aligned; `count` floats
                // readable by the contract, `i < count`.
                *x = values.add(i).read();
            }
            let rebuilt = slot
                .any()
                .with_own_gain(name, &numbers[..len], len == 3)
                .map_err(|e| match e {
                    OwnGainError::NotOwn => Failure::field(
                        qs_status::QS_INVALID_ARGUMENT,
                        c"controller",
                        c"",
                        -1,
                        slot.kind() as u32 as f32,
                        c"has no gains of its own: QS_KIND_PC, _SBC, _BSMC and _ASMC take theirs from qs_gains at init",
                    ),
                    OwnGainError::Set(SetError::Unknown) => unknown_name(),
                    OwnGainError::Set(SetError::Shape(_)) => count_failure(count),
                    OwnGainError::Config(e) => Failure::config(&e),
                })?;
            slot.replace(rebuilt);
            Ok(())
        })
    }
}

/// A name that is not one of the kind's gains.
fn unknown_name() -> Failure {
    Failure::field(
        qs_status::QS_INVALID_ARGUMENT,
        c"name",
        c"",
        -1,
        f32::NAN,
        c"is not one of this kind's gains (SE3: kp_pos, kd_pos, k_r, k_omega, k_ff; PX4: its parameters in lower case, e.g. mc_rollrate_p)",
    )
}

/// A `count` that is not the gain's.
fn count_failure(count: u32) -> Failure {
    Failure::field(
        qs_status::QS_INVALID_ARGUMENT,
        c"count",
        c"",
        -1,
        count as f32,
        c"must be 3 for a gain per axis, 1 for a scalar one",
    )
}
