//! The three steps: the position loop, the attitude loop (for two-rate
//! use, e.g. position at 100 Hz and attitude at 500 Hz) and both at one
//! rate. Each checks its pointers, then its numbers, then runs the core;
//! the three differ only in what they track and give (`Loop`).

use core::ffi::CStr;

use quadsmc_core::{AttitudeSetpoint, ControlOutput, Controller, Measurement, Reference};

use crate::boundary::{self, run};
use crate::error::{qs_error, Failure};
use crate::measurement::qs_measurement;
use crate::output::qs_output;
use crate::setpoint::{qs_attitude_setpoint, qs_reference};
use crate::status::qs_status;
use crate::storage::{self, qs_controller};
use crate::usable;

/// What distinguishes the three steps.
trait Loop {
    /// The C struct the step tracks.
    type Target: Copy;
    /// Its core form.
    type CoreTarget;
    /// The core's output of the step.
    type CoreOut;
    /// The C struct the step writes.
    type Out;
    /// The name of the target's parameter.
    const TARGET: &'static CStr;
    /// The checked core target.
    fn target(target: &Self::Target) -> Result<Self::CoreTarget, Failure>;
    /// The core's step.
    fn step(
        c: &mut dyn Controller<f32>,
        m: &Measurement<f32>,
        target: &Self::CoreTarget,
        dt: f32,
    ) -> Self::CoreOut;
    /// The safe output for unusable input.
    fn safe(weight: f32, m: &qs_measurement) -> Self::CoreOut;
    /// The C output of a core output, torques by the arm length `arm` (m).
    fn out(out: &Self::CoreOut, arm: f32) -> Self::Out;
}

/// `qs_step`.
struct OneRate;
/// `qs_position_step`.
struct Position;
/// `qs_attitude_step`.
struct Attitude;

impl Loop for OneRate {
    type Target = qs_reference;
    type CoreTarget = Reference<f32>;
    type CoreOut = ControlOutput<f32>;
    type Out = qs_output;
    const TARGET: &'static CStr = c"reference";
    fn target(target: &qs_reference) -> Result<Reference<f32>, Failure> {
        target.to_core()
    }
    fn step(
        c: &mut dyn Controller<f32>,
        m: &Measurement<f32>,
        r: &Reference<f32>,
        dt: f32,
    ) -> ControlOutput<f32> {
        c.step(m, r, dt)
    }
    fn safe(weight: f32, _m: &qs_measurement) -> ControlOutput<f32> {
        ControlOutput::safe(weight)
    }
    // Inlined, so that the step builds the caller's `qs_output` in place.
    #[inline(always)]
    fn out(out: &ControlOutput<f32>, arm: f32) -> qs_output {
        qs_output::from_core(out, arm)
    }
}

impl Loop for Position {
    type Target = qs_reference;
    type CoreTarget = Reference<f32>;
    type CoreOut = AttitudeSetpoint<f32>;
    type Out = qs_attitude_setpoint;
    const TARGET: &'static CStr = c"reference";
    fn target(target: &qs_reference) -> Result<Reference<f32>, Failure> {
        target.to_core()
    }
    fn step(
        c: &mut dyn Controller<f32>,
        m: &Measurement<f32>,
        r: &Reference<f32>,
        dt: f32,
    ) -> AttitudeSetpoint<f32> {
        c.position_step(m, r, dt)
    }
    fn safe(weight: f32, m: &qs_measurement) -> AttitudeSetpoint<f32> {
        AttitudeSetpoint::safe(weight, m.yaw())
    }
    fn out(out: &AttitudeSetpoint<f32>, _arm: f32) -> qs_attitude_setpoint {
        qs_attitude_setpoint::from_core(out)
    }
}

impl Loop for Attitude {
    type Target = qs_attitude_setpoint;
    type CoreTarget = AttitudeSetpoint<f32>;
    type CoreOut = ControlOutput<f32>;
    type Out = qs_output;
    const TARGET: &'static CStr = c"setpoint";
    fn target(target: &qs_attitude_setpoint) -> Result<AttitudeSetpoint<f32>, Failure> {
        target.to_core()
    }
    fn step(
        c: &mut dyn Controller<f32>,
        m: &Measurement<f32>,
        sp: &AttitudeSetpoint<f32>,
        dt: f32,
    ) -> ControlOutput<f32> {
        c.attitude_step(m, sp, dt)
    }
    fn safe(weight: f32, _m: &qs_measurement) -> ControlOutput<f32> {
        ControlOutput::safe(weight)
    }
    // Inlined, so that the step builds the caller's `qs_output` in place.
    #[inline(always)]
    fn out(out: &ControlOutput<f32>, arm: f32) -> qs_output {
        qs_output::from_core(out, arm)
    }
}

/// The failure to report of a step's checked inputs: a refused argument
/// (`QS_INVALID_ARGUMENT`, nothing is written) before unusable numbers
/// (`QS_INVALID_INPUT`, the safe output is written), each in argument
/// order.
fn first_failure(checks: [Option<Failure>; 3]) -> Option<Failure> {
    let refused = checks
        .iter()
        .flatten()
        .find(|f| f.status != qs_status::QS_INVALID_INPUT);
    refused.or_else(|| checks.iter().flatten().next()).copied()
}

/// One step of the loop `L`: the pointers checked in argument order, the
/// storage's marker, then the numbers; the core's step, or the safe
/// output for unusable numbers. A panic caught on the host clears the
/// storage.
///
/// # Safety
/// Each pointer must be NULL or point to memory valid for its type:
/// `controller` readable and writable, `measurement` and `target`
/// readable, `out` and `error` writable.
unsafe fn fly<L: Loop>(
    controller: *mut qs_controller,
    measurement: *const qs_measurement,
    target: *const L::Target,
    dt: f32,
    out: *mut L::Out,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: every pointer is checked before it is read or written; the
    // inputs are copied before the storage is borrowed, and the output is
    // written after, so that no borrow overlaps an aliasing pointer.
    unsafe {
        let status = run(error, || {
            boundary::check(controller.cast_const(), c"controller")?;
            boundary::check(measurement, c"measurement")?;
            boundary::check(target, L::TARGET)?;
            let out = boundary::out(out, c"out")?;
            // Read once every pointer check passed: `boundary::read`, which
            // moves the value through a `Result`, cost byte-wise copies.
            let (measurement, target) = (measurement.read(), target.read());
            let slot = storage::slot(controller)?;
            let (arm, weight) = (slot.arm_length, slot.weight);
            let (m, t, d) = (
                measurement.to_core(),
                L::target(&target),
                usable::period(dt),
            );
            // The core's output goes straight into the caller's struct:
            // moved through a `Result` with the failure (the step's former
            // shape) it cost a Cortex-M4F about 500 instructions a step in
            // byte-wise copies (examples/firmware-c-cortex-m4).
            match (m, t, d) {
                (Ok(m), Ok(t), Ok(())) => {
                    let c = slot.controller().ok_or_else(storage::not_initialised)?;
                    out.write(L::out(&L::step(c, &m, &t, dt), arm));
                    Ok(())
                }
                (m, t, d) => {
                    let failure = first_failure([m.err(), t.err(), d.err()])
                        .unwrap_or_else(storage::not_initialised);
                    if failure.status == qs_status::QS_INVALID_INPUT {
                        out.write(L::out(&L::safe(weight, &measurement), arm));
                    }
                    Err(failure)
                }
            }
        });
        if status == qs_status::QS_INTERNAL_ERROR {
            storage::invalidate(controller);
        }
        status
    }
}

/// Both loops at one rate, period `dt` (s): the thrust and torques that
/// track `*reference` from `*measurement`, written to `*out`.
///
/// Returns `QS_OK`, or:
/// - `QS_NULL_POINTER` / `QS_MISALIGNED`: `controller`, `measurement`,
///   `reference`, `out` (or `error`, which may be NULL);
/// - `QS_NOT_INITIALISED`: `*controller` holds no controller;
/// - `QS_INVALID_ARGUMENT`: `measurement->attitude` is not a
///   `QS_ATTITUDE_*` (nothing written);
/// - `QS_INVALID_INPUT`: a number of `*measurement` or `*reference`, or
///   `dt`, is unusable (see `qs_status`): `*out` is the safe output (hover
///   thrust m·g, zero torques, level references, `QS_LIMIT_INVALID_INPUT`)
///   and the controller's state did not change;
/// - `QS_INTERNAL_ERROR` (host only): nothing written, the storage
///   cleared.
///
/// `*error`, when given, names the first refused argument or field.
///
/// # Safety
/// Each pointer must be NULL or point to memory valid for its type:
/// `controller` readable and writable, `measurement` and `reference`
/// readable, `out` and `error` writable.
#[no_mangle]
pub unsafe extern "C" fn qs_step(
    controller: *mut qs_controller,
    measurement: *const qs_measurement,
    reference: *const qs_reference,
    dt: f32,
    out: *mut qs_output,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: forwarded contract.
    unsafe { fly::<OneRate>(controller, measurement, reference, dt, out, error) }
}

/// The position loop, period `dt` (s) (e.g. 0.01 at 100 Hz): the
/// collective thrust and the attitude that track `*reference` from
/// `*measurement`, written to `*out` for the attitude steps that follow.
///
/// Returns as `qs_step` (every field of `*measurement` is checked, the
/// attitude and body rates too); on `QS_INVALID_INPUT` `*out` is the safe
/// setpoint: hover thrust m·g, level, the measured yaw held (0 if the
/// attitude is unusable too), rates 0, `QS_LIMIT_INVALID_INPUT` set; the
/// position loop's state did not change.
///
/// # Safety
/// As `qs_step`, with `out` writable as a `qs_attitude_setpoint`.
#[no_mangle]
pub unsafe extern "C" fn qs_position_step(
    controller: *mut qs_controller,
    measurement: *const qs_measurement,
    reference: *const qs_reference,
    dt: f32,
    out: *mut qs_attitude_setpoint,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: forwarded contract.
    unsafe { fly::<Position>(controller, measurement, reference, dt, out, error) }
}

/// The attitude loop, period `dt` (s) (e.g. 0.002 at 500 Hz): the
/// torques that hold `*setpoint` (the last `qs_position_step`'s output,
/// held between position steps) from `*measurement`, with the setpoint's
/// thrust, written to `*out`.
///
/// Returns as `qs_step`, with `setpoint` in place of `reference`;
/// `QS_INVALID_ARGUMENT` also for `setpoint->limits` bits that are not
/// `QS_LIMIT_*`. An output whose setpoint carried
/// `QS_LIMIT_INVALID_INPUT` carries it too, with `QS_OK`: the attitude
/// loop flew the position loop's safe setpoint.
///
/// # Safety
/// As `qs_step`, with `setpoint` readable as a `qs_attitude_setpoint`.
#[no_mangle]
pub unsafe extern "C" fn qs_attitude_step(
    controller: *mut qs_controller,
    measurement: *const qs_measurement,
    setpoint: *const qs_attitude_setpoint,
    dt: f32,
    out: *mut qs_output,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: forwarded contract.
    unsafe { fly::<Attitude>(controller, measurement, setpoint, dt, out, error) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refused_argument_comes_before_unusable_numbers() {
        let input = Failure::argument(qs_status::QS_INVALID_INPUT, c"dt", c"x");
        let arg = Failure::argument(qs_status::QS_INVALID_ARGUMENT, c"setpoint", c"y");
        let status = |checks| first_failure(checks).map(|f| f.status);
        assert_eq!(
            status([Some(input), Some(arg), None]),
            Some(qs_status::QS_INVALID_ARGUMENT)
        );
        assert_eq!(
            status([None, Some(input), None]),
            Some(qs_status::QS_INVALID_INPUT)
        );
        assert_eq!(status([None, None, None]), None);
    }
}
