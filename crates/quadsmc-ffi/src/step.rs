//! The three steps: the position loop, the attitude loop (for two-rate
//! use, e.g. position at 100 Hz and attitude at 500 Hz) and both at one
//! rate. Each checks its pointers, then its numbers, then runs the core;
//! the three differ only in what they track and give (`Loop`).

use core::ffi::CStr;

use quadsmc_core::{AttitudeSetpoint, ControlOutput, Controller, Measurement, Reference};

use crate::boundary::{self, run};
use crate::error::{qs_error, Failure};
use crate::measurement::qs_measurement;
use crate::output::{qs_output, QS_LIMIT_INVALID_INPUT};
use crate::setpoint::{qs_attitude_setpoint, qs_reference};
use crate::status::qs_status;
use crate::storage::{self, qs_controller};
use crate::usable;

/// What a step tracks, as C gives it: `qs_reference` or
/// `qs_attitude_setpoint`.
trait Tracked: Copy {
    /// Its core form.
    type Core;
    /// The name of the step's parameter.
    const NAME: &'static CStr;
    /// The checked core form, or the failure of the first refused field.
    fn checked(&self) -> Result<Self::Core, Failure>;
    /// The core form, unchecked (the fast path).
    fn unchecked(&self) -> Self::Core;
    /// Whether it carries `QS_LIMIT_INVALID_INPUT` (a setpoint of a
    /// refused position step), which the attitude step passes on.
    fn carries_invalid(&self) -> bool;
}

impl Tracked for qs_reference {
    type Core = Reference<f32>;
    const NAME: &'static CStr = c"reference";
    fn checked(&self) -> Result<Reference<f32>, Failure> {
        self.to_core()
    }
    fn unchecked(&self) -> Reference<f32> {
        self.core()
    }
    fn carries_invalid(&self) -> bool {
        false
    }
}

impl Tracked for qs_attitude_setpoint {
    type Core = AttitudeSetpoint<f32>;
    const NAME: &'static CStr = c"setpoint";
    fn checked(&self) -> Result<AttitudeSetpoint<f32>, Failure> {
        self.to_core()
    }
    fn unchecked(&self) -> AttitudeSetpoint<f32> {
        self.core()
    }
    fn carries_invalid(&self) -> bool {
        self.limits & QS_LIMIT_INVALID_INPUT != 0
    }
}

/// What a step gives, in the core's form: `ControlOutput` or
/// `AttitudeSetpoint`.
trait Output {
    /// Its C struct.
    type C;
    /// Whether it carries `invalid_input`: the core refused the input, or
    /// (the attitude step) its setpoint carried the flag.
    fn flagged(&self) -> bool;
    /// The safe output for unusable input, of thrust `weight` (N).
    fn safe(weight: f32, m: &qs_measurement) -> Self;
    /// The C struct, torques by the arm length `arm` (m).
    fn to_c(&self, arm: f32) -> Self::C;
}

impl Output for ControlOutput<f32> {
    type C = qs_output;
    fn flagged(&self) -> bool {
        self.limits.invalid_input
    }
    fn safe(weight: f32, _m: &qs_measurement) -> Self {
        ControlOutput::safe(weight)
    }
    // Inlined, so that the step builds the caller's `qs_output` in place.
    #[inline(always)]
    fn to_c(&self, arm: f32) -> qs_output {
        qs_output::from_core(self, arm)
    }
}

impl Output for AttitudeSetpoint<f32> {
    type C = qs_attitude_setpoint;
    fn flagged(&self) -> bool {
        self.limits.invalid_input
    }
    fn safe(weight: f32, m: &qs_measurement) -> Self {
        AttitudeSetpoint::safe(weight, m.yaw())
    }
    fn to_c(&self, _arm: f32) -> qs_attitude_setpoint {
        qs_attitude_setpoint::from_core(self)
    }
}

/// What distinguishes the three steps.
trait Loop {
    /// What the step tracks.
    type Target: Tracked;
    /// The core's output of the step.
    type CoreOut: Output<C = Self::Out>;
    /// The C struct the step writes.
    type Out;
    /// Whether what this ABI checks and the core's step does not read
    /// passes: the numbers in range (a branch-free pass), the flags known.
    fn unread_usable(m: &Measurement<f32>, target: &Self::Target) -> bool;
    /// The core's step.
    fn step(
        c: &mut dyn Controller<f32>,
        m: &Measurement<f32>,
        target: &<Self::Target as Tracked>::Core,
        dt: f32,
    ) -> Self::CoreOut;
}

/// `qs_step`.
struct OneRate;
/// `qs_position_step`.
struct Position;
/// `qs_attitude_step`.
struct Attitude;

impl Loop for OneRate {
    type Target = qs_reference;
    type CoreOut = ControlOutput<f32>;
    type Out = qs_output;
    // The core's step reads every number of both, but for the jerk and
    // the snap, which only some kinds read.
    fn unread_usable(_m: &Measurement<f32>, r: &qs_reference) -> bool {
        usable::all(&r.jerk) & usable::all(&r.snap)
    }
    fn step(
        c: &mut dyn Controller<f32>,
        m: &Measurement<f32>,
        r: &Reference<f32>,
        dt: f32,
    ) -> ControlOutput<f32> {
        c.step(m, r, dt)
    }
}

impl Loop for Position {
    type Target = qs_reference;
    type CoreOut = AttitudeSetpoint<f32>;
    type Out = qs_attitude_setpoint;
    // The core's position loop reads no rates, nor (in the robust mode)
    // the attitude; the jerk and the snap only some kinds read.
    fn unread_usable(m: &Measurement<f32>, r: &qs_reference) -> bool {
        usable::all(m.att.as_slice())
            & usable::all(m.euler_rates.as_slice())
            & usable::all(&r.jerk)
            & usable::all(&r.snap)
    }
    fn step(
        c: &mut dyn Controller<f32>,
        m: &Measurement<f32>,
        r: &Reference<f32>,
        dt: f32,
    ) -> AttitudeSetpoint<f32> {
        c.position_step(m, r, dt)
    }
}

impl Loop for Attitude {
    type Target = qs_attitude_setpoint;
    type CoreOut = ControlOutput<f32>;
    type Out = qs_output;
    // The core's attitude loop reads neither the position nor the
    // velocity, only passes `s_pos` through, and takes any flags.
    fn unread_usable(m: &Measurement<f32>, sp: &qs_attitude_setpoint) -> bool {
        usable::all(m.pos.as_slice())
            & usable::all(m.vel.as_slice())
            & usable::all(&sp.s_pos)
            & sp.known_limits()
    }
    fn step(
        c: &mut dyn Controller<f32>,
        m: &Measurement<f32>,
        sp: &AttitudeSetpoint<f32>,
        dt: f32,
    ) -> ControlOutput<f32> {
        c.attitude_step(m, sp, dt)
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

/// One step of the loop `L`: the fast path, or, when one of its
/// preconditions fails, the checked path. A panic caught on the host
/// clears the storage.
///
/// # Safety
/// Each pointer must be NULL or point to memory valid for its type:
/// `controller` readable and writable, `measurement` and `target`
/// readable, `out` and `error` writable.
#[inline(always)]
unsafe fn fly<L: Loop>(
    controller: *mut qs_controller,
    measurement: *const qs_measurement,
    target: *const L::Target,
    dt: f32,
    out: *mut L::Out,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: forwarded contract.
    unsafe {
        let status = match boundary::guarded(|| {
            fast::<L>(controller, measurement, target, dt, out, error)
        }) {
            Some(Some(status)) => status,
            Some(None) => run(error, || {
                checked::<L>(controller, measurement, target, dt, out)
            }),
            None => boundary::report(error, boundary::internal()),
        };
        if status == qs_status::QS_INTERNAL_ERROR {
            storage::invalidate(controller);
        }
        status
    }
}

/// The step as flight code calls it, every check once: the pointers, the
/// storage and what the core cannot check (the attitude form, the
/// quaternion's norm, the body rates, the numbers the core's step does
/// not read) as branch-free tests, then the core's step, which checks
/// every number it reads and refuses unusable ones with its safe output.
/// Only when the core's output carries `invalid_input` are the inputs
/// checked field by field, to name the refused one (or to find none:
/// the attitude step's setpoint carried the flag, and the output is
/// `QS_OK`). `None`, with nothing run or written, when a precondition
/// fails: [`checked`] then names it.
///
/// # Safety
/// As [`fly`].
#[inline(always)]
unsafe fn fast<L: Loop>(
    controller: *mut qs_controller,
    measurement: *const qs_measurement,
    target: *const L::Target,
    dt: f32,
    out: *mut L::Out,
    error: *mut qs_error,
) -> Option<qs_status> {
    // `error` may be NULL, not misaligned.
    let faults = boundary::fault(controller.cast_const())
        | boundary::fault(measurement)
        | boundary::fault(target)
        | boundary::fault(out.cast_const())
        | (error.addr() & (core::mem::align_of::<qs_error>() - 1));
    if faults != 0 {
        return None;
    }
    // SAFETY: checked non-NULL and aligned (`error` NULL or aligned),
    // valid by the contract. The inputs are converted before the storage
    // is borrowed and read again only after its borrow ended, and the
    // output is written last, so no borrow overlaps an aliasing pointer.
    unsafe {
        let (given, target_given) = (&*measurement, &*target);
        let att = given.try_angles()?;
        let m = given.core(att);
        if !(usable::all(&given.body_rates) & L::unread_usable(&m, target_given)) {
            return None;
        }
        let t = target_given.unchecked();
        let slot = storage::marked_slot(controller)?;
        let (arm, weight) = (slot.arm_length, slot.weight);
        let core_out = L::step(slot.controller(), &m, &t, dt);
        if core_out.flagged() {
            if let Some(status) = refused::<L>(measurement, target, dt, out, error, weight, arm) {
                return Some(status);
            }
        }
        out.write(core_out.to_c(arm));
        Some(qs_status::QS_OK)
    }
}

/// After the core's output carried `invalid_input` on the fast path: the
/// status of the first unusable field, with its report written to
/// `*error` (unless NULL) and the safe output to `*out`; when every field
/// is usable, `None` if the attitude step's setpoint carried the flag, or
/// else the core's own refusal of an output that was not finite
/// ([`Failure::not_finite_output`]). When a field is unusable, it is one
/// the core reads (every other one passed the fast path's tests), so the
/// core refused it and its state did not change.
///
/// # Safety
/// The pointers checked (non-NULL and aligned; `error` NULL or aligned)
/// and valid as for [`fly`], and no borrow of the storage live.
#[cold]
#[inline(never)]
unsafe fn refused<L: Loop>(
    measurement: *const qs_measurement,
    target: *const L::Target,
    dt: f32,
    out: *mut L::Out,
    error: *mut qs_error,
    weight: f32,
    arm: f32,
) -> Option<qs_status> {
    // SAFETY: forwarded contract.
    unsafe {
        let (measurement, target) = (measurement.read(), target.read());
        let checks = [
            measurement.to_core().err(),
            target.checked().err(),
            usable::period(dt).err(),
        ];
        let failure = match first_failure(checks) {
            Some(failure) => failure,
            None if target.carries_invalid() => return None,
            None => Failure::not_finite_output(),
        };
        out.write(L::CoreOut::safe(weight, &measurement).to_c(arm));
        Some(boundary::report(error, failure))
    }
}

/// The step with every check named, in the documented order: the
/// pointers in argument order, the storage's marker, then the numbers;
/// the core's step, or the safe output for unusable numbers.
///
/// # Safety
/// As [`fly`].
#[cold]
#[inline(never)]
unsafe fn checked<L: Loop>(
    controller: *mut qs_controller,
    measurement: *const qs_measurement,
    target: *const L::Target,
    dt: f32,
    out: *mut L::Out,
) -> Result<(), Failure> {
    // SAFETY: every pointer is checked before it is read or written; the
    // inputs are copied before the storage is borrowed, and the output is
    // written after, so that no borrow overlaps an aliasing pointer.
    unsafe {
        boundary::check(controller.cast_const(), c"controller")?;
        boundary::check(measurement, c"measurement")?;
        boundary::check(target, L::Target::NAME)?;
        let out = boundary::out(out, c"out")?;
        // Read once every pointer check passed: `boundary::read`, which
        // moves the value through a `Result`, cost byte-wise copies.
        let (measurement, target) = (measurement.read(), target.read());
        let slot = storage::slot(controller)?;
        let (arm, weight) = (slot.arm_length, slot.weight);
        let (m, t, d) = (measurement.to_core(), target.checked(), usable::period(dt));
        match (m, t, d) {
            (Ok(m), Ok(t), Ok(())) => {
                let c = slot.controller();
                let core_out = L::step(c, &m, &t, dt);
                out.write(core_out.to_c(arm));
                if core_out.flagged() && !target.carries_invalid() {
                    // Every input usable: the laws' output was not finite.
                    return Err(Failure::not_finite_output());
                }
                Ok(())
            }
            (m, t, d) => {
                let failure = first_failure([m.err(), t.err(), d.err()])
                    .unwrap_or_else(storage::not_initialised);
                if failure.status == qs_status::QS_INVALID_INPUT {
                    out.write(L::CoreOut::safe(weight, &measurement).to_c(arm));
                }
                Err(failure)
            }
        }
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
    use crate::config::{
        qs_gains, qs_gains_paper, qs_limits, qs_limits_for_params, qs_params, qs_params_paper,
        QS_KIND_ASMC, QS_KIND_PC, QS_MODE_AS_PRINTED, QS_MODE_ROBUST,
    };
    use crate::init::qs_controller_init;
    use crate::measurement::{QS_ATTITUDE_EULER, QS_ATTITUDE_QUATERNION};
    use proptest::prelude::*;

    const QS_MIN_DT_F: f32 = crate::usable::QS_MIN_DT;

    /// Mostly flight-like numbers, now and then unusable or at the bound:
    /// a step's 30-odd numbers are then all usable in a third of the
    /// cases and one is not in another third.
    fn number() -> impl Strategy<Value = f32> {
        prop_oneof![
            120 => -2.0_f32..2.0,
            1 => Just(f32::NAN),
            1 => Just(f32::INFINITY),
            1 => Just(-2.0e6_f32),
            1 => Just(1.0e6_f32),
        ]
    }

    fn three() -> impl Strategy<Value = [f32; 3]> {
        [number(), number(), number()]
    }

    /// A measurement with either attitude form (or an unknown one), the
    /// quaternion often of unit norm.
    fn measurement() -> impl Strategy<Value = qs_measurement> {
        let form = prop_oneof![
            4 => Just(QS_ATTITUDE_EULER),
            4 => Just(QS_ATTITUDE_QUATERNION),
            1 => Just(7_u32),
        ];
        let unit = (-1.0_f32..1.0, -0.5_f32..0.5, -0.5_f32..0.5, -0.5_f32..0.5).prop_map(
            |(w, x, y, z)| {
                let n = (w * w + x * x + y * y + z * z).sqrt().max(1e-3);
                [w / n, x / n, y / n, z / n]
            },
        );
        let quaternion = prop_oneof![4 => unit, 1 => [number(), number(), number(), number()]];
        (three(), three(), form, quaternion, three(), three()).prop_map(
            |(pos, vel, attitude, quaternion, euler, body_rates)| qs_measurement {
                pos,
                vel,
                attitude,
                quaternion,
                euler,
                body_rates,
            },
        )
    }

    fn reference() -> impl Strategy<Value = qs_reference> {
        (
            (three(), three(), three(), three(), three()),
            (number(), number(), number()),
        )
            .prop_map(|((pos, vel, acc, jerk, snap), (yaw, yaw_rate, yaw_acc))| {
                qs_reference {
                    pos,
                    vel,
                    acc,
                    jerk,
                    snap,
                    yaw,
                    yaw_rate,
                    yaw_acc,
                }
            })
    }

    fn setpoint() -> impl Strategy<Value = qs_attitude_setpoint> {
        let limits = prop_oneof![4 => 0_u32..(1 << 7), 1 => Just(1_u32 << 20)];
        let thrust = prop_oneof![4 => 5.0_f32..40.0, 1 => number()];
        (thrust, three(), number(), number(), three(), limits).prop_map(
            |(thrust, attitude, yaw_rate, yaw_acc, s_pos, limits)| qs_attitude_setpoint {
                thrust,
                attitude,
                yaw_rate,
                yaw_acc,
                s_pos,
                limits,
            },
        )
    }

    fn period() -> impl Strategy<Value = f32> {
        prop_oneof![
            6 => Just(1e-3_f32),
            1 => Just(0.0_f32),
            1 => Just(-1e-3_f32),
            1 => Just(f32::NAN),
            1 => Just(2.0_f32),
        ]
    }

    /// A controller of `kind` and `mode` (PC, robust or as printed, or
    /// ASMC) on the paper's vehicle.
    fn controller(kind: u32, mode: u32) -> qs_controller {
        // SAFETY: plain numbers, for which zero is a value; each struct is
        // written by the call that follows before it is read.
        unsafe {
            let (mut p, mut g, mut l) = (
                core::mem::zeroed::<qs_params>(),
                core::mem::zeroed::<qs_gains>(),
                core::mem::zeroed::<qs_limits>(),
            );
            let mut c = qs_controller {
                opaque: [0; crate::storage::QS_CONTROLLER_SIZE],
            };
            let ok = qs_params_paper(&mut p) == qs_status::QS_OK
                && qs_gains_paper(&mut g) == qs_status::QS_OK
                && qs_limits_for_params(&p, &mut l, core::ptr::null_mut()) == qs_status::QS_OK
                && qs_controller_init(&mut c, kind, mode, &p, &g, &l, core::ptr::null_mut())
                    == qs_status::QS_OK;
            assert!(ok, "the paper's controller");
            c
        }
    }

    /// What one step left behind: its status, its report, its output's
    /// bytes and the controller's.
    type Trace = (qs_status, [u8; size_of::<qs_error>()], Vec<u8>, Vec<u8>);

    fn bytes<T>(value: &T) -> Vec<u8> {
        // SAFETY: `value` is a live `T` of plain numbers and pointers; the
        // padding bytes of the structs compared here are none.
        unsafe { core::slice::from_raw_parts((value as *const T).cast::<u8>(), size_of::<T>()) }
            .to_vec()
    }

    /// The step `L` through the C entry `entry` (the fast path) and through
    /// `checked` alone, on copies of one controller: the same trace.
    fn agree<L: Loop>(
        c: &qs_controller,
        m: &qs_measurement,
        t: &L::Target,
        dt: f32,
        entry: unsafe extern "C" fn(
            *mut qs_controller,
            *const qs_measurement,
            *const L::Target,
            f32,
            *mut L::Out,
            *mut qs_error,
        ) -> qs_status,
    ) -> Result<(), TestCaseError>
    where
        L::Out: Copy,
    {
        let run_one = |fast_path: bool| -> Trace {
            let mut c = *c;
            // SAFETY: plain numbers and null pointers, zero is a value.
            let (mut out, mut error) = unsafe {
                (
                    core::mem::zeroed::<L::Out>(),
                    core::mem::zeroed::<qs_error>(),
                )
            };
            // SAFETY: every pointer is to a live local of its type.
            let status = unsafe {
                if fast_path {
                    entry(&mut c, m, t, dt, &mut out, &mut error)
                } else {
                    run(&mut error, || checked::<L>(&mut c, m, t, dt, &mut out))
                }
            };
            let report = bytes(&error)
                .try_into()
                .unwrap_or([0; size_of::<qs_error>()]);
            (status, report, bytes(&out), bytes(&c))
        };
        let (fast_trace, checked_trace) = (run_one(true), run_one(false));
        prop_assert_eq!(fast_trace.0, checked_trace.0);
        if fast_trace.0 != qs_status::QS_OK {
            prop_assert_eq!(fast_trace.1, checked_trace.1, "the report");
        }
        prop_assert!(fast_trace.2 == checked_trace.2, "the output");
        prop_assert!(fast_trace.3 == checked_trace.3, "the controller");
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2048))]

        /// The fast path is the checked path made cheaper: for any input,
        /// usable or not, the same status, report, output and state.
        #[test]
        fn the_fast_path_and_the_checked_path_agree(
            kind in prop_oneof![Just((QS_KIND_PC, QS_MODE_ROBUST)),
                                Just((QS_KIND_PC, QS_MODE_AS_PRINTED)),
                                Just((QS_KIND_ASMC, QS_MODE_ROBUST))],
            m in measurement(),
            r in reference(),
            sp in setpoint(),
            dt in period(),
        ) {
            let c = controller(kind.0, kind.1);
            agree::<OneRate>(&c, &m, &r, dt, qs_step)?;
            agree::<Position>(&c, &m, &r, dt, qs_position_step)?;
            agree::<Attitude>(&c, &m, &sp, dt, qs_attitude_step)?;
        }
    }

    /// Any number of the documented range: flight-sized, at every scale up
    /// to the bound, or at the bound itself.
    fn anywhere() -> impl Strategy<Value = f32> {
        prop_oneof![
            3 => -10.0_f32..10.0,
            2 => (-6.0_f32..6.0, any::<bool>())
                .prop_map(|(e, neg)| if neg { -(10_f32.powf(e)) } else { 10_f32.powf(e) }),
            1 => prop_oneof![Just(1.0e6_f32), Just(-1.0e6_f32), Just(0.0_f32)],
        ]
    }

    fn anywhere3() -> impl Strategy<Value = [f32; 3]> {
        [anywhere(), anywhere(), anywhere()]
    }

    /// A controller of `kind` for a preset vehicle by the gain rule
    /// (`qs_controller_init_for_vehicle`) at 100/500 Hz.
    fn for_vehicle(
        kind: u32,
        preset: unsafe extern "C" fn(*mut crate::vehicle::qs_vehicle) -> qs_status,
    ) -> qs_controller {
        // SAFETY: plain numbers; each struct is written before it is read.
        unsafe {
            let mut v = core::mem::zeroed::<crate::vehicle::qs_vehicle>();
            let mut c = qs_controller {
                opaque: [0; crate::storage::QS_CONTROLLER_SIZE],
            };
            let ok = preset(&mut v) == qs_status::QS_OK
                && crate::vehicle::qs_controller_init_for_vehicle(
                    &mut c,
                    kind,
                    QS_MODE_ROBUST,
                    &v,
                    100.0,
                    500.0,
                    core::ptr::null_mut(),
                ) == qs_status::QS_OK;
            assert!(ok, "the preset's controller");
            c
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Issue 28, item 3, through the ABI: over the whole documented
        /// range (every number within ±QS_MAX_INPUT_MAGNITUDE, dt within
        /// [QS_MIN_DT, QS_MAX_DT]), on the paper's vehicle, the Crazyflie
        /// and the x500, for every kind (and PC as printed), no step returns
        /// QS_OK with a number that is not finite, and none returns
        /// anything but QS_OK or QS_INVALID_INPUT; in the robust mode a
        /// refusal names a field that was given, never the controller.
        #[test]
        fn no_step_returns_qs_ok_with_a_number_that_is_not_finite(
            pos in anywhere3(), vel in anywhere3(), euler in anywhere3(), rates in anywhere3(),
            r_pos in anywhere3(), r_vel in anywhere3(), r_acc in anywhere3(),
            yaw in anywhere3(),
            dt in prop_oneof![Just(QS_MIN_DT_F), Just(1.0_f32), 1e-4_f32..0.05],
        ) {
            let m = qs_measurement {
                pos, vel, attitude: QS_ATTITUDE_EULER, quaternion: [1.0, 0.0, 0.0, 0.0],
                euler, body_rates: rates,
            };
            let r = qs_reference { pos: r_pos, vel: r_vel, acc: r_acc, jerk: [0.0; 3], snap: [0.0; 3], yaw: yaw[0], yaw_rate: yaw[1], yaw_acc: yaw[2] };
            let mut all: Vec<(qs_controller, bool)> = [QS_KIND_PC, QS_KIND_ASMC, crate::config::QS_KIND_SBC, crate::config::QS_KIND_BSMC, crate::config::QS_KIND_SE3, crate::config::QS_KIND_PX4]
                .iter()
                .flat_map(|&kind| [
                    (controller(kind, QS_MODE_ROBUST), true),
                    (for_vehicle(kind, crate::vehicle::qs_vehicle_crazyflie), true),
                    (for_vehicle(kind, crate::vehicle::qs_vehicle_x500), true),
                ])
                .collect();
            all.push((controller(QS_KIND_PC, QS_MODE_AS_PRINTED), false));
            for (mut c, robust) in all {
                // SAFETY: plain numbers and pointers, zero is a value; every
                // pointer passed is to a live local of its type.
                unsafe {
                    let mut sp = core::mem::zeroed::<qs_attitude_setpoint>();
                    let mut out = core::mem::zeroed::<qs_output>();
                    let mut error = core::mem::zeroed::<qs_error>();
                    let position = qs_position_step(&mut c, &m, &r, dt, &mut sp, &mut error);
                    let attitude = qs_attitude_step(&mut c, &m, &sp, dt, &mut out, &mut error);
                    let finite_sp = [sp.thrust, sp.yaw_rate, sp.yaw_acc].iter().chain(&sp.attitude).chain(&sp.s_pos).all(|x| x.is_finite());
                    prop_assert!(finite_sp, "{sp:?}");
                    let one = qs_step(&mut c, &m, &r, dt, &mut out, &mut error);
                    let finite = [out.thrust]
                        .iter()
                        .chain(&out.torque)
                        .chain(&out.attitude_ref)
                        .chain(&out.attitude_rate_ref)
                        .chain(&out.s_pos)
                        .chain(&out.s_att)
                        .all(|x| x.is_finite());
                    prop_assert!(finite, "{out:?}");
                    for status in [position, attitude, one] {
                        prop_assert!(matches!(status, qs_status::QS_OK | qs_status::QS_INVALID_INPUT), "{status:?}");
                        if robust && status == qs_status::QS_INVALID_INPUT {
                            let argument = core::ffi::CStr::from_ptr(error.argument);
                            prop_assert!(argument != c"controller", "the robust laws gave a number that is not finite");
                        }
                    }
                }
            }
        }
    }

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
