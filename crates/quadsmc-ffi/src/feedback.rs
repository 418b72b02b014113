//! What the caller tells a controller between steps: which outputs the
//! actuators could not deliver (for the anti-windup of the adaptation),
//! and a reset.

use quadsmc_core::ActuatorSaturation;

use crate::boundary::run;
use crate::error::{qs_error, Failure};
use crate::status::qs_status;
use crate::storage::{self, qs_controller};

/// The mixer or allocator cut the roll torque.
pub const QS_SATURATION_ROLL: u32 = 1u32 << 0;
/// The mixer or allocator cut the pitch torque.
pub const QS_SATURATION_PITCH: u32 = 1u32 << 1;
/// The mixer or allocator cut the yaw torque.
pub const QS_SATURATION_YAW: u32 = 1u32 << 2;
/// The mixer or allocator changed the collective thrust.
pub const QS_SATURATION_THRUST: u32 = 1u32 << 3;

/// Every `QS_SATURATION_*` bit.
const QS_SATURATION_ALL: u32 = (1 << 4) - 1;

/// Tells the controller which parts of its last output the actuators could
/// not deliver, as `QS_SATURATION_*` bits (0: everything delivered). The
/// adaptation of those channels pauses from the next step on, as under the
/// controller's own limits, until a later call clears the bits (the state
/// after `qs_controller_init` and `qs_reset`: nothing saturated). SBC and
/// BSMC adapt nothing and ignore it.
///
/// Returns `QS_OK`; `QS_NULL_POINTER` / `QS_MISALIGNED` for `controller`
/// (or `error`); `QS_NOT_INITIALISED`; `QS_INVALID_ARGUMENT` for bits that
/// are not `QS_SATURATION_*` (nothing changed).
///
/// # Safety
/// `controller` must be NULL or point to a readable and writable
/// `qs_controller`; `error` NULL or writable as a `qs_error`.
#[no_mangle]
pub unsafe extern "C" fn qs_set_actuator_saturation(
    controller: *mut qs_controller,
    saturation: u32,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: the storage pointer is checked by `storage::slot`.
    unsafe {
        run(error, || {
            let slot = storage::slot(controller)?;
            if saturation & !QS_SATURATION_ALL != 0 {
                return Err(Failure::field(
                    qs_status::QS_INVALID_ARGUMENT,
                    c"saturation",
                    c"",
                    -1,
                    saturation as f32,
                    c"holds bits that are not QS_SATURATION_* flags",
                ));
            }
            let set = |bit: u32| saturation & bit != 0;
            let cut = ActuatorSaturation {
                torque: [
                    set(QS_SATURATION_ROLL),
                    set(QS_SATURATION_PITCH),
                    set(QS_SATURATION_YAW),
                ],
                thrust: set(QS_SATURATION_THRUST),
            };
            let c = slot.controller();
            c.set_actuator_saturation(cut);
            Ok(())
        })
    }
}

/// Puts the controller back in the state right after its
/// `qs_controller_init`: estimates, command filters and the actuator
/// saturation, with the same configuration.
///
/// Returns `QS_OK`; `QS_NULL_POINTER` / `QS_MISALIGNED` for `controller`;
/// `QS_NOT_INITIALISED`.
///
/// # Safety
/// `controller` must be NULL or point to a readable and writable
/// `qs_controller`.
#[no_mangle]
pub unsafe extern "C" fn qs_reset(controller: *mut qs_controller) -> qs_status {
    // SAFETY: the storage pointer is checked by `storage::slot`.
    unsafe {
        run(core::ptr::null_mut(), || {
            let slot = storage::slot(controller)?;
            let c = slot.controller();
            c.reset();
            Ok(())
        })
    }
}
