//! # quadsmc-ffi
//!
//! The C ABI of `quadsmc-core` in single precision: the four controllers
//! (PC, SBC, BSMC, ASMC) for C and C++ flight stacks, with the header
//! `include/quadsmc.h` generated from this crate by cbindgen.
//!
//! - **The caller owns the memory.** A controller lives in a
//!   [`qs_controller`], a fixed-size, 8-aligned block the caller declares
//!   (static, on the stack, in a struct); [`qs_controller_init`] writes the
//!   chosen controller into it. Nothing is allocated, here or in the core.
//! - **Every function returns a [`qs_status`].** NULL and misaligned
//!   pointers, storage that was never initialised, and bad configurations
//!   are refused with a code (and, through an optional [`qs_error`], the
//!   argument, field and value), never dereferenced.
//! - **Unusable numbers fly safe.** A step whose measurement, reference,
//!   setpoint or period is unusable writes the controller's documented
//!   safe output (hover thrust, zero torque), sets
//!   [`QS_LIMIT_INVALID_INPUT`], returns `QS_INVALID_INPUT` and leaves the
//!   controller's state as it was.
//! - **No panic crosses the boundary.** The core does not panic; on the
//!   host every entry point is guarded all the same and a caught panic
//!   becomes `QS_INTERNAL_ERROR`. On a bare-metal target (`target_os =
//!   "none"`) the crate is `no_std` and, with the default `panic-handler`
//!   feature, a panic traps into the firmware's fault handler.
//!
//! Units are SI; frames are the core's: inertial with z up, body rates
//! from the gyro, Euler angles roll-pitch-yaw with R = R_z(ψ)·R_y(θ)·R_x(φ).
//! The torques out are body torques in N·m: the core's u2, u3 (forces that
//! enter the model as l/I·u) times the arm length l, and its u4.
//!
//! The modules, one concept each: [`status`] and [`error`] (what went
//! wrong), [`config`] (parameters, gains, limits, kinds and modes),
//! [`storage`] (the caller's block and what lives in it), [`init`],
//! [`measurement`], [`setpoint`] (the reference and the two-rate
//! setpoint), [`output`], [`step`], [`feedback`] (actuator saturation and
//! reset), [`telemetry`] (the estimates), [`vehicle`] (a vehicle, its
//! presets, and a controller for it by the gain rule), over [`boundary`] (pointer checks
//! and the panic guard), [`usable`] (the range every number of a step must
//! keep) and [`names`] (static C strings).
#![cfg_attr(target_os = "none", no_std)]
// The C boundary is raw pointers: every `unsafe` block below dereferences
// one only after `boundary` has checked it is not NULL and is aligned for
// its type, or reads the one union field that the storage's checked kind
// says is live. The workspace denies `unsafe_code` everywhere else.
#![allow(unsafe_code)]

pub mod boundary;
pub mod config;
pub mod error;
pub mod feedback;
pub mod init;
pub mod measurement;
pub mod names;
pub mod output;
pub mod own_gains;
pub mod setpoint;
pub mod status;
pub mod step;
pub mod storage;
pub mod telemetry;
pub mod usable;
pub mod vehicle;

pub use config::{
    qs_gains, qs_gains_paper, qs_kind, qs_limits, qs_limits_for_params, qs_mode, qs_params,
    qs_params_paper, QS_KIND_ASMC, QS_KIND_BSMC, QS_KIND_PC, QS_KIND_PX4, QS_KIND_SBC, QS_KIND_SE3,
    QS_MODE_AS_PRINTED, QS_MODE_ROBUST,
};
pub use error::qs_error;
pub use feedback::{
    qs_reset, qs_set_actuator_saturation, QS_SATURATION_PITCH, QS_SATURATION_ROLL,
    QS_SATURATION_THRUST, QS_SATURATION_YAW,
};
pub use init::qs_controller_init;
pub use measurement::{
    qs_attitude, qs_measurement, QS_ATTITUDE_EULER, QS_ATTITUDE_QUATERNION, QS_QUATERNION_TOLERANCE,
};
pub use output::{
    qs_output, QS_LIMIT_ADAPTATION_FROZEN, QS_LIMIT_INVALID_INPUT, QS_LIMIT_THRUST, QS_LIMIT_TILT,
    QS_LIMIT_TORQUE_PITCH, QS_LIMIT_TORQUE_ROLL, QS_LIMIT_TORQUE_YAW,
};
pub use own_gains::qs_controller_set_gain;
pub use setpoint::{qs_attitude_setpoint, qs_reference};
pub use status::{qs_status, qs_status_name};
pub use step::{qs_attitude_step, qs_position_step, qs_step};
pub use storage::{
    qs_controller, qs_controller_align, qs_controller_size, QS_CONTROLLER_ALIGN, QS_CONTROLLER_SIZE,
};
pub use telemetry::{qs_estimate, qs_estimate_count};
pub use usable::{QS_MAX_DT, QS_MAX_INPUT_MAGNITUDE};
pub use vehicle::{
    qs_controller_init_for_vehicle, qs_frame, qs_vehicle, qs_vehicle_crazyflie, qs_vehicle_paper,
    qs_vehicle_x500, QS_FRAME_PLUS, QS_FRAME_X,
};

/// On a bare-metal target a panic (which the core does not raise) traps
/// with `udf`, so that the firmware's HardFault handler decides what
/// follows; on other bare-metal architectures it spins.
#[cfg(all(target_os = "none", feature = "panic-handler"))]
#[panic_handler]
fn panic(_info: &core::panic::PanicInfo) -> ! {
    loop {
        #[cfg(target_arch = "arm")]
        // SAFETY: `udf` raises a UsageFault (escalated to HardFault); it
        // touches no memory.
        unsafe {
            core::arch::asm!("udf #0", options(nomem, nostack));
        }
        core::hint::spin_loop();
    }
}
