//! Building a controller into the caller's storage: the checks in a fixed
//! order (pointers, kind, mode, parameters, gains, limits), then the
//! core's constructor of the kind, with the baselines' gains matched to
//! PC's as the simulator matches them.

use quadsmc_core::{
    AnyController, CascadeOptions, ControllerKind, Fields, Limits, Mode, Params, Tuning,
};

use crate::boundary::{self, run};
use crate::config::{self, qs_gains, qs_kind, qs_limits, qs_mode, qs_params};
use crate::error::{qs_error, Failure};
use crate::status::qs_status;
use crate::storage::{self, qs_controller, Slot};

/// Builds the controller `kind` into `*controller`: PC with `*gains` and
/// `mode`, or a baseline with the gains the matching rule derives from
/// `*gains` (SBC, BSMC: k1 = λ, k2 = c; BSMC adds `k_s_att`, `k_s_pos`;
/// ASMC: PC's c, λ, γ_k = β and η3, k̂ within PC's default disturbance
/// boxes), for the vehicle `*params` with the output limits `*limits`.
/// PC's estimate boxes are the core's defaults and no adaptation leakage
/// or dead zone is used. Replaces whatever the storage held.
///
/// Checks, in this order, and returns the first failure:
/// - `QS_NULL_POINTER` / `QS_MISALIGNED`: `controller`, `params`, `gains`,
///   `limits` (or `error`, which may be NULL);
/// - `QS_INVALID_ARGUMENT`: `kind` not a `QS_KIND_*`; `mode` not a
///   `QS_MODE_*`, or `QS_MODE_AS_PRINTED` for a baseline; a field of
///   `*params`, then of `*gains` (PC's; k_s for BSMC), then of `*limits`
///   out of its range (see each struct). `*error` names the argument,
///   field, index and value.
///
/// On any failure the storage is not written.
///
/// # Safety
/// `controller` must be NULL or point to memory writable as a
/// `qs_controller`; `params`, `gains`, `limits` NULL or readable as their
/// types; `error` NULL or writable as a `qs_error`.
#[no_mangle]
pub unsafe extern "C" fn qs_controller_init(
    controller: *mut qs_controller,
    kind: qs_kind,
    mode: qs_mode,
    params: *const qs_params,
    gains: *const qs_gains,
    limits: *const qs_limits,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: every pointer is checked before it is read or written.
    unsafe {
        run(error, || {
            let storage = storage::slot_out(controller)?;
            let params = boundary::read(params, c"params")?;
            let gains = boundary::read(gains, c"gains")?;
            let limits = boundary::read(limits, c"limits")?;
            let slot = build(kind, mode, &params, &gains, &limits)?;
            storage.write(slot);
            Ok(())
        })
    }
}

/// The slot of the controller `kind`, every argument checked.
fn build(
    kind: qs_kind,
    mode: qs_mode,
    params: &qs_params,
    gains: &qs_gains,
    limits: &qs_limits,
) -> Result<Slot, Failure> {
    let (kind, mode) = kind_and_mode(kind, mode)?;
    let config_error = |e| Failure::config(&e);
    let params: Params<f32> = params.to_core();
    params.validate().map_err(config_error)?;
    let pc = gains.pc();
    pc.validate().map_err(config_error)?;
    let switching = gains.switching();
    if kind == ControllerKind::Bsmc {
        switching.check().map_err(config_error)?;
    }
    let tuning = Tuning {
        pc,
        switching,
        ..Tuning::paper()
    };
    // The filter's ω is named with the gains, before the limits.
    let options = CascadeOptions {
        mode,
        filter_omega: gains.filter_omega,
        ..CascadeOptions::new(Limits::for_params(&params))
    };
    options.validate().map_err(config_error)?;
    let options = CascadeOptions {
        limits: limits.to_core(params.arm_length)?,
        ..options
    };
    slot(kind, &params, &tuning, options)
}

/// The kind of a `qs_kind` and PC's mode for it (`QS_INVALID_ARGUMENT`
/// for an unknown kind or mode, or the as-printed mode for a baseline).
pub(crate) fn kind_and_mode(
    kind: qs_kind,
    mode: qs_mode,
) -> Result<(ControllerKind, Mode), Failure> {
    let Some(known) = ControllerKind::from_code(kind) else {
        return Err(Failure::field(
            qs_status::QS_INVALID_ARGUMENT,
            c"kind",
            c"",
            -1,
            kind as f32,
            config::KIND_CODES,
        ));
    };
    let mode_of = config::mode(mode)?;
    if !known.has_as_printed_mode() && mode_of != Mode::Robust {
        return Err(Failure::field(
            qs_status::QS_INVALID_ARGUMENT,
            c"mode",
            c"",
            -1,
            mode as f32,
            c"QS_MODE_AS_PRINTED is PC's only: the baselines run the robust command",
        ));
    }
    Ok((known, mode_of))
}

/// The slot of the controller `kind` for `params` with `tuning` and
/// `options`, built by the core's registry (the baselines' gains matched
/// to PC's).
pub(crate) fn slot(
    kind: ControllerKind,
    params: &Params<f32>,
    tuning: &Tuning<f32>,
    options: CascadeOptions<f32>,
) -> Result<Slot, Failure> {
    let controller =
        AnyController::new(kind, params, tuning, options).map_err(|e| Failure::config(&e))?;
    Ok(Slot::new(params.arm_length, params.weight(), controller))
}
