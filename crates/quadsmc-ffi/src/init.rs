//! Building a controller into the caller's storage: the checks in a fixed
//! order (pointers, kind, mode, parameters, gains, limits), then the
//! core's constructor of the kind, with the baselines' gains matched to
//! PC's as the simulator matches them.

use nalgebra::Vector3;
use quadsmc_core::control::gain_matching;
use quadsmc_core::frame::Frame;
use quadsmc_core::{
    AdaptationOptions, Asmc, Bsmc, BsmcGains, Limits, Params, PcBounds, PcGains, PcMode,
    ProposedController, Sbc,
};

use crate::boundary::{self, run};
use crate::config::{
    self, qs_gains, qs_kind, qs_limits, qs_mode, qs_params, QS_KIND_ASMC, QS_KIND_BSMC, QS_KIND_PC,
    QS_KIND_SBC,
};
use crate::error::{qs_error, Failure};
use crate::status::qs_status;
use crate::storage::{self, qs_controller, Body, Slot};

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
    let mode = kind_and_mode(kind, mode)?;
    let config_error = |e| Failure::config(&e);
    let params: Params<f32> = params.to_core();
    params.validate().map_err(config_error)?;
    let pc = gains.pc();
    pc.validate().map_err(config_error)?;
    let k_s = BsmcGains {
        k_s_att: gains.k_s_att.into(),
        k_s_pos: gains.k_s_pos.into(),
        ..BsmcGains::paper()
    };
    if kind == QS_KIND_BSMC {
        k_s.validate().map_err(config_error)?;
    }
    let tuning = Tuning {
        pc,
        bounds: PcBounds::default(),
        k_s_att: k_s.k_s_att,
        k_s_pos: k_s.k_s_pos,
        limits: limits.to_core(params.arm_length)?,
        frame: Frame::Plus,
    };
    slot(kind, mode, &params, &tuning)
}

/// PC's mode for the controller `kind` (`QS_INVALID_ARGUMENT` for an
/// unknown kind or mode, or the as-printed mode for a baseline).
pub(crate) fn kind_and_mode(kind: qs_kind, mode: qs_mode) -> Result<PcMode, Failure> {
    let known = matches!(kind, QS_KIND_PC | QS_KIND_SBC | QS_KIND_BSMC | QS_KIND_ASMC);
    if !known {
        return Err(Failure::field(
            qs_status::QS_INVALID_ARGUMENT,
            c"kind",
            c"",
            -1,
            kind as f32,
            c"must be QS_KIND_PC, QS_KIND_SBC, QS_KIND_BSMC or QS_KIND_ASMC",
        ));
    }
    let pc_mode = config::mode(mode)?;
    if kind != QS_KIND_PC && pc_mode != PcMode::Robust {
        return Err(Failure::field(
            qs_status::QS_INVALID_ARGUMENT,
            c"mode",
            c"",
            -1,
            mode as f32,
            c"QS_MODE_AS_PRINTED is PC's only: the baselines run the robust command",
        ));
    }
    Ok(pc_mode)
}

/// What a controller is built from besides the vehicle's parameters: PC's
/// gains and estimate boxes (the baselines' are matched to them), BSMC's
/// switching gains, the output limits, where the rotors sit.
pub(crate) struct Tuning {
    /// PC's gains.
    pub pc: PcGains<f32>,
    /// PC's estimate boxes (ASMC's k̂ ceilings).
    pub bounds: PcBounds<f32>,
    /// BSMC's attitude switching gains (N, N, N·m).
    pub k_s_att: Vector3<f32>,
    /// BSMC's position switching gains (m/s²).
    pub k_s_pos: Vector3<f32>,
    /// The output limits.
    pub limits: Limits<f32>,
    /// The rotor frame, for the controllers' Ω.
    pub frame: Frame,
}

/// The slot of the controller `kind` (known, `mode` checked) for `params`
/// with `tuning`, the baselines' gains matched to PC's.
pub(crate) fn slot(
    kind: qs_kind,
    mode: PcMode,
    params: &Params<f32>,
    tuning: &Tuning,
) -> Result<Slot, Failure> {
    let config_error = |e| Failure::config(&e);
    let (pc, bounds, limits, frame) = (tuning.pc, tuning.bounds, tuning.limits, tuning.frame);
    let adaptation = AdaptationOptions::default();
    let body = if kind == QS_KIND_PC {
        let pc = ProposedController::new(params, pc, bounds, adaptation, limits, mode);
        Body {
            pc: pc.map_err(config_error)?.on_frame(frame),
        }
    } else if kind == QS_KIND_SBC {
        let sbc = Sbc::new(params, gain_matching::sbc(&pc), limits);
        Body {
            sbc: sbc.map_err(config_error)?.on_frame(frame),
        }
    } else if kind == QS_KIND_BSMC {
        let matched = gain_matching::bsmc(&pc, tuning.k_s_att, tuning.k_s_pos);
        let bsmc = Bsmc::new(params, matched, limits).map_err(config_error)?;
        Body {
            bsmc: bsmc.on_frame(frame),
        }
    } else {
        let matched = gain_matching::asmc(&pc, &bounds);
        let asmc = Asmc::new(params, matched, adaptation, limits).map_err(config_error)?;
        Body {
            asmc: asmc.on_frame(frame),
        }
    };
    Ok(Slot::new(params.arm_length, params.weight(), kind, body))
}
