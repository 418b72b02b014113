//! A vehicle for the gain rule (`quadsmc_core::tuning::scaling`): its
//! parameters, where its rotors sit and how fast its motors follow, and
//! the published presets. `qs_controller_init_for_vehicle` builds a
//! controller with the rule's gains, estimate boxes and rotor limits for
//! such a vehicle at its loop rates, as the simulator's
//! `gain_rule = "scaled"` does: Table 3's gains are one closed loop on the
//! paper's 2 kg vehicle and diverge on a Crazyflie.

use quadsmc_core::frame::Frame;
use quadsmc_core::model::rigid_body::MotorLag;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::tuning::scaling::Scaling;
use quadsmc_core::{CascadeOptions, Fields, Tuning};

use crate::boundary::{self, run};
use crate::config::{qs_kind, qs_mode, qs_params};
use crate::error::{qs_error, Failure};
use crate::init;
use crate::status::qs_status;
use crate::storage::{self, qs_controller, Slot};

/// Where the rotors sit: one of `QS_FRAME_*`.
#[allow(non_camel_case_types)]
pub type qs_frame = u32;
/// Rotors on the body axes, front rotor 1 on +x (the paper's).
pub const QS_FRAME_PLUS: qs_frame = 0;
/// Rotors on the diagonals (the Crazyflie's and PX4's x500 layout).
pub const QS_FRAME_X: qs_frame = 1;

/// A vehicle for the gain rule. `qs_vehicle_crazyflie`, `qs_vehicle_x500`
/// and `qs_vehicle_paper` fill one from published values.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_vehicle {
    /// Mass, inertia, arm, rotor thrust and drag factors, rotor speed
    /// limits, drags (see `qs_params`).
    pub params: qs_params,
    /// `QS_FRAME_PLUS` or `QS_FRAME_X`.
    pub frame: qs_frame,
    /// The motors' time constant when speeding up (s), in [0, 1]; 0 with
    /// `tau_down` 0: motors that follow their command at once; 0 alone:
    /// `tau_down`'s value.
    pub tau_up: f32,
    /// The time constant when slowing down (s), in [0, 1]; 0 alone:
    /// `tau_up`'s.
    pub tau_down: f32,
}

impl qs_vehicle {
    /// The C struct of a core vehicle.
    fn from_core(v: &Vehicle<f32>) -> Self {
        let (tau_up, tau_down) = v.motors.map_or((0.0, 0.0), |m| (m.tau_up, m.tau_down));
        Self {
            params: qs_params::from_core(&v.params),
            frame: match v.frame {
                Frame::Plus => QS_FRAME_PLUS,
                Frame::X => QS_FRAME_X,
            },
            tau_up,
            tau_down,
        }
    }

    /// The core vehicle, the frame and the time constants checked (the
    /// parameters are checked by the rule).
    fn to_core(self) -> Result<Vehicle<f32>, Failure> {
        let frame = match self.frame {
            QS_FRAME_PLUS => Frame::Plus,
            QS_FRAME_X => Frame::X,
            other => {
                return Err(Failure::field(
                    qs_status::QS_INVALID_ARGUMENT,
                    c"vehicle",
                    c"frame",
                    -1,
                    other as f32,
                    c"must be QS_FRAME_PLUS or QS_FRAME_X",
                ))
            }
        };
        let tau = |field, value: f32| {
            // `!(value >= 0)` so that NaN is refused too.
            if !(value >= 0.0 && value <= MotorLag::<f32>::TAU_MAX as f32) {
                let mut failure = Failure::field(
                    qs_status::QS_INVALID_ARGUMENT,
                    c"vehicle",
                    field,
                    -1,
                    value,
                    c"must be finite, >= 0 s (0: ideal motors) and <= the bound",
                );
                failure.detail.bound = MotorLag::<f32>::TAU_MAX;
                return Err(failure);
            }
            Ok((value > 0.0).then_some(value))
        };
        let (up, down) = (
            tau(c"tau_up", self.tau_up)?,
            tau(c"tau_down", self.tau_down)?,
        );
        Ok(Vehicle {
            params: self.params.to_core(),
            frame,
            motors: MotorLag::from_given(up, down),
        })
    }
}

/// Writes the preset `vehicle` to `out`.
///
/// # Safety
/// `out` must be NULL or point to memory writable as a `qs_vehicle`.
unsafe fn preset(out: *mut qs_vehicle, vehicle: Vehicle<f32>) -> qs_status {
    // SAFETY: no error report; `out` is checked before it is written.
    unsafe {
        run(core::ptr::null_mut(), || {
            let out = boundary::out(out, c"out")?;
            out.write(qs_vehicle::from_core(&vehicle));
            Ok(())
        })
    }
}

/// Fills `*out` with a Crazyflie 2.x (0.03 kg, x frame, rotors 4.3 cm
/// from the centre, 0–2 500 rad/s, 72 ms motors): the core's
/// `Vehicle::crazyflie`, RotorPy's parameter set after Förster's system
/// identification (ETH Zürich, 2015), cited in its doc comment.
///
/// Returns `QS_OK`, or `QS_NULL_POINTER` / `QS_MISALIGNED` for `out`.
///
/// # Safety
/// `out` must be NULL or point to memory writable as a `qs_vehicle`.
#[no_mangle]
pub unsafe extern "C" fn qs_vehicle_crazyflie(out: *mut qs_vehicle) -> qs_status {
    // SAFETY: forwarded contract.
    unsafe { preset(out, Vehicle::crazyflie()) }
}

/// Fills `*out` with PX4's x500 reference airframe (2 kg, x frame, rotors
/// 0.246 m from the centre, 0–1 000 rad/s, motors 12.5 ms up and 25 ms
/// down): the core's `Vehicle::x500`, from the Gazebo model PX4 simulates
/// it with, cited in its doc comment.
///
/// Returns as `qs_vehicle_crazyflie`.
///
/// # Safety
/// As `qs_vehicle_crazyflie`.
#[no_mangle]
pub unsafe extern "C" fn qs_vehicle_x500(out: *mut qs_vehicle) -> qs_status {
    // SAFETY: forwarded contract.
    unsafe { preset(out, Vehicle::x500()) }
}

/// Fills `*out` with the paper's vehicle (`qs_params_paper`, plus frame,
/// ideal motors): the one vehicle on which the rule gives Table 3's gains
/// (at 1 kHz).
///
/// Returns as `qs_vehicle_crazyflie`.
///
/// # Safety
/// As `qs_vehicle_crazyflie`.
#[no_mangle]
pub unsafe extern "C" fn qs_vehicle_paper(out: *mut qs_vehicle) -> qs_status {
    // SAFETY: forwarded contract.
    unsafe { preset(out, Vehicle::paper()) }
}

/// Builds the controller `kind` for `*vehicle` flown with its position
/// loop at `position_rate_hz` and its attitude loop at `attitude_rate_hz`
/// (the rates of `qs_position_step` and `qs_attitude_step`; both the
/// control rate for `qs_step`), with the gain rule's gains: Table 3's
/// slowed by σ ≤ 1 where the motors or the rates cannot carry the
/// paper's speed, estimate boxes and switching gains scaled to the
/// rotors' authority, thrust and torque limits from the rotors' speed
/// range (docs/vehicles.md), and the residual rotor speed of its
/// gyroscopic terms from the speeds of the vehicle's own frame. The
/// baselines' gains are matched to PC's as by `qs_controller_init`.
/// Replaces whatever the storage held.
///
/// Returns `QS_OK`, or the first failure of:
/// - `QS_NULL_POINTER` / `QS_MISALIGNED`: `controller`, `vehicle` (or
///   `error`, which may be NULL);
/// - `QS_INVALID_ARGUMENT`: `kind`, `mode` as for `qs_controller_init`;
///   `vehicle->frame` not a `QS_FRAME_*`; a time constant not in
///   [0, 1] s; a rate not finite or outside [1, 1e6] Hz; a field of
///   `vehicle->params` out of its range (argument "vehicle.params"), or
///   rotors that cannot lift the vehicle (`omega_max`); a gain or box
///   the rule derives out of its range (argument "vehicle (by the gain
///   rule)"). `*error` names the argument, field and value.
///
/// On any failure the storage is not written.
///
/// # Safety
/// `controller` must be NULL or point to memory writable as a
/// `qs_controller`; `vehicle` NULL or readable as a `qs_vehicle`; `error`
/// NULL or writable as a `qs_error`.
#[no_mangle]
pub unsafe extern "C" fn qs_controller_init_for_vehicle(
    controller: *mut qs_controller,
    kind: qs_kind,
    mode: qs_mode,
    vehicle: *const qs_vehicle,
    position_rate_hz: f32,
    attitude_rate_hz: f32,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: every pointer is checked before it is read or written.
    unsafe {
        run(error, || {
            let storage = storage::slot_out(controller)?;
            let vehicle = boundary::read(vehicle, c"vehicle")?;
            let slot = build(kind, mode, &vehicle, position_rate_hz, attitude_rate_hz)?;
            storage.write(slot);
            Ok(())
        })
    }
}

/// The slot of the controller `kind` for `vehicle` by the gain rule.
fn build(
    kind: qs_kind,
    mode: qs_mode,
    vehicle: &qs_vehicle,
    position_rate: f32,
    attitude_rate: f32,
) -> Result<Slot, Failure> {
    let (kind, mode) = init::kind_and_mode(kind, mode)?;
    let vehicle = vehicle.to_core()?;
    let derived = |e| Failure::for_vehicle(&e);
    let scaling = Scaling::new(&vehicle, position_rate, attitude_rate).map_err(derived)?;
    let tuning = Tuning::scaled(&scaling);
    // What the rule derived is checked as the core checks any gain; a
    // refusal names the vehicle the rule was given.
    tuning.validate().map_err(derived)?;
    tuning.switching.check().map_err(derived)?;
    let options = CascadeOptions {
        mode,
        ..scaling.options(&CascadeOptions::for_params(&vehicle.params))
    };
    init::slot(kind, &vehicle.params, &tuning, options)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use core::ffi::CStr;

    use super::*;
    use crate::config::{QS_KIND_PC, QS_KIND_SBC, QS_MODE_ROBUST};
    use crate::storage::QS_CONTROLLER_SIZE;
    use quadsmc_core::{Controller, Measurement, Mode, Reference};

    /// `qs_controller_init_for_vehicle` into fresh storage: its status, the
    /// storage and the error report's argument.field.
    fn init_for(
        vehicle: &qs_vehicle,
        kind: qs_kind,
        rates: (f32, f32),
    ) -> (qs_status, qs_controller, String) {
        let mut c = qs_controller {
            opaque: [0; QS_CONTROLLER_SIZE],
        };
        let mut e = qs_error {
            argument: core::ptr::null(),
            field: core::ptr::null(),
            index: 0,
            value: 0.0,
            message: core::ptr::null(),
            other: core::ptr::null(),
            bound: 0.0,
        };
        // SAFETY: valid pointers to locals.
        let s = unsafe {
            qs_controller_init_for_vehicle(
                &mut c,
                kind,
                QS_MODE_ROBUST,
                vehicle,
                rates.0,
                rates.1,
                &mut e,
            )
        };
        let text = |p: *const core::ffi::c_char| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: the report's strings are static C strings.
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        (s, c, format!("{}.{}", text(e.argument), text(e.field)))
    }

    type Preset = unsafe extern "C" fn(*mut qs_vehicle) -> qs_status;

    fn preset_of(f: Preset) -> qs_vehicle {
        let mut v = qs_vehicle::from_core(&Vehicle::paper());
        // SAFETY: a valid pointer to a local.
        assert_eq!(unsafe { f(&mut v) }, qs_status::QS_OK);
        v
    }

    #[test]
    fn the_presets_are_the_cores_vehicles() {
        let presets: [(Preset, Vehicle<f32>); 3] = [
            (qs_vehicle_crazyflie, Vehicle::crazyflie()),
            (qs_vehicle_x500, Vehicle::x500()),
            (qs_vehicle_paper, Vehicle::paper()),
        ];
        for (f, core) in presets {
            assert_eq!(preset_of(f).to_core().ok(), Some(core));
        }
    }

    #[test]
    fn the_x500_pc_is_the_rules_as_the_firmware_builds_it() {
        let vehicle = Vehicle::<f32>::x500();
        let mut rust = Scaling::new(&vehicle, 100.0, 500.0)
            .and_then(|s| s.proposed_controller(&vehicle.params, Mode::Robust))
            .unwrap();
        let (status, mut c, _) =
            init_for(&qs_vehicle::from_core(&vehicle), QS_KIND_PC, (100.0, 500.0));
        assert_eq!(status, qs_status::QS_OK);
        let m = Measurement::from_body_rates(
            [0.3, -0.2, 0.1].into(),
            [0.0, 0.1, 0.0].into(),
            [0.05, -0.02, 0.1].into(),
            [0.1, 0.2, -0.1].into(),
        );
        let r = Reference::hold([1.0, 0.0, 1.0].into(), 0.2);
        // SAFETY: `c` was initialised above.
        let ours = unsafe { crate::storage::slot(&mut c) }
            .unwrap()
            .controller();
        let setpoint = ours.position_step(&m, &r, 0.01);
        assert_eq!(setpoint, rust.position_step(&m, &r, 0.01));
        assert_eq!(
            ours.attitude_step(&m, &setpoint, 0.002),
            rust.attitude_step(&m, &setpoint, 0.002)
        );
        assert_eq!(ours.estimates(), rust.estimates());
    }

    #[test]
    fn bad_vehicles_and_rates_name_the_field() {
        let cf = preset_of(qs_vehicle_crazyflie);
        let field = |v: &qs_vehicle, rates| {
            let (s, _, field) = init_for(v, QS_KIND_SBC, rates);
            (s, field)
        };
        assert_eq!(field(&cf, (100.0, 500.0)).0, qs_status::QS_OK);
        let refused = |name: &str| (qs_status::QS_INVALID_ARGUMENT, name.to_string());
        assert_eq!(
            field(&qs_vehicle { frame: 7, ..cf }, (100.0, 500.0)),
            refused("vehicle.frame")
        );
        assert_eq!(
            field(
                &qs_vehicle {
                    tau_up: f32::NAN,
                    ..cf
                },
                (100.0, 500.0)
            ),
            refused("vehicle.tau_up")
        );
        assert_eq!(field(&cf, (0.0, 500.0)), refused("position_rate_hz."));
        let weak = qs_vehicle {
            params: qs_params {
                omega_max: cf.params.omega_max / 4.0,
                ..cf.params
            },
            ..cf
        };
        assert_eq!(
            field(&weak, (100.0, 500.0)),
            refused("vehicle.params.omega_max")
        );
    }
}
