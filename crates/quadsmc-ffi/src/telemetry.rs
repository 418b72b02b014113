//! What a flight log reads of a controller: its estimates, by index, with
//! their names as static C strings (PC: 24, ASMC: 6, SBC and BSMC: none).

use quadsmc_core::control::{asmc, pc};
use quadsmc_core::ControllerKind;

use crate::boundary::{self, run};

use crate::error::{qs_error, Failure};
use crate::names::c_names;
use crate::status::qs_status;
use crate::storage::{self, qs_controller};

c_names!(
    /// PC's estimate names, in the core's order.
    PC_NAMES = pc::ESTIMATE_NAMES
);

c_names!(
    /// ASMC's estimate names, in the core's order.
    ASMC_NAMES = asmc::ESTIMATE_NAMES
);

/// Writes to `*count` how many estimates the controller has: 24 for PC
/// (d̂1..d̂4 of each attitude axis, Δ̂1..Δ̂6, â9..â11, μ̂x..μ̂z), 6 for
/// ASMC (k̂ of x, y, z, φ, θ, ψ), 0 for SBC and BSMC.
///
/// Returns `QS_OK`; `QS_NULL_POINTER` / `QS_MISALIGNED` for `controller`
/// or `count`; `QS_NOT_INITIALISED`.
///
/// # Safety
/// `controller` must be NULL or point to a readable `qs_controller`;
/// `count` NULL or writable as a `uint32_t`.
#[no_mangle]
pub unsafe extern "C" fn qs_estimate_count(
    controller: *const qs_controller,
    count: *mut u32,
) -> qs_status {
    // SAFETY: every pointer is checked before it is read or written.
    unsafe {
        run(core::ptr::null_mut(), || {
            let count = boundary::out(count, c"count")?;
            let slot = storage::slot_ref(controller)?;
            let c = slot.view();
            let n = c.estimate_names().len();
            count.write(u32::try_from(n).unwrap_or(u32::MAX));
            Ok(())
        })
    }
}

/// Writes the estimate number `index` (0 ≤ index < `qs_estimate_count`)
/// to `*value` and its name to `*name`: a static string such as "d1_phi",
/// "delta4_hat" or "k_x_hat" (the names of the simulator's CSV columns and
/// of the Python API), never to be freed.
///
/// Returns `QS_OK`; `QS_NULL_POINTER` / `QS_MISALIGNED` for `controller`,
/// `value`, `name` (or `error`); `QS_NOT_INITIALISED`;
/// `QS_INVALID_ARGUMENT` for an index past the last estimate (nothing
/// written).
///
/// # Safety
/// `controller` must be NULL or point to a readable `qs_controller`;
/// `value`, `name` and `error` NULL or writable as their types.
#[no_mangle]
pub unsafe extern "C" fn qs_estimate(
    controller: *const qs_controller,
    index: u32,
    value: *mut f32,
    name: *mut *const core::ffi::c_char,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: every pointer is checked before it is read or written.
    unsafe {
        run(error, || {
            let value = boundary::out(value, c"value")?;
            let name = boundary::out(name, c"name")?;
            let slot = storage::slot_ref(controller)?;
            let kind = slot.kind();
            let c = slot.view();
            let estimates = c.estimates();
            let i = usize::try_from(index).unwrap_or(usize::MAX);
            let names = match kind {
                ControllerKind::Pc => PC_NAMES.get(i),
                ControllerKind::Asmc => ASMC_NAMES.get(i),
                _ => None,
            };
            match (estimates.as_slice().get(i), names) {
                (Some(v), Some(n)) => {
                    value.write(*v);
                    name.write(n.as_ptr());
                    Ok(())
                }
                _ => Err(Failure::field(
                    qs_status::QS_INVALID_ARGUMENT,
                    c"index",
                    c"",
                    -1,
                    index as f32,
                    c"must be below qs_estimate_count",
                )),
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_c_names_are_the_cores() {
        for (i, name) in pc::ESTIMATE_NAMES.iter().enumerate() {
            assert_eq!(PC_NAMES.get(i).map(|c| c.to_bytes()), Some(name.as_bytes()));
        }
        for (i, name) in asmc::ESTIMATE_NAMES.iter().enumerate() {
            assert_eq!(
                ASMC_NAMES.get(i).map(|c| c.to_bytes()),
                Some(name.as_bytes())
            );
        }
    }
}
