//! What a controller is built from: the vehicle's parameters
//! ([`qs_params`]), the gains ([`qs_gains`]: PC's, from which the
//! baselines' follow by the core's matching rule, and BSMC's switching
//! gains), the output limits ([`qs_limits`]), the kind and the mode; and
//! the functions that fill them with the paper's values.

use nalgebra::{Vector3, Vector4};
use quadsmc_core::config::MAX_MAGNITUDE;
use quadsmc_core::{CascadeOptions, Limits, Mode, Params, PcGains, SurfaceGains, SwitchingGains};

use crate::boundary::{self, run};
use crate::error::{qs_error, Failure};
use crate::status::qs_status;

/// Which controller `qs_controller_init` builds: one of `QS_KIND_*`.
#[allow(non_camel_case_types)]
pub type qs_kind = u32;
/// The proposed controller: adaptive sliding mode with prediction of
/// parameters and lumped disturbances (24 estimates).
pub const QS_KIND_PC: qs_kind = 0;
/// Standard backstepping, gains matched to PC's (no estimates).
pub const QS_KIND_SBC: qs_kind = 1;
/// Backstepping sliding mode: SBC plus −k_s·sign(z2) (no estimates).
pub const QS_KIND_BSMC: qs_kind = 2;
/// Adaptive sliding mode: PC's surfaces with an adaptive switching gain
/// (6 estimates).
pub const QS_KIND_ASMC: qs_kind = 3;
/// Geometric tracking on SE(3) (Lee, Leok & McClamroch 2010, in the form
/// of RotorPy's `SE3Control`), with its own gains (no estimates).
pub const QS_KIND_SE3: qs_kind = 4;
/// PX4's multicopter cascade: position P, velocity PID, quaternion
/// attitude P and body-rate PID, with PX4's default parameters (no
/// estimates).
pub const QS_KIND_PX4: qs_kind = 5;

/// What an unknown `kind` is told: the codes above, one per
/// [`quadsmc_core::ControllerKind`].
pub(crate) const KIND_CODES: &core::ffi::CStr =
    c"must be QS_KIND_PC, QS_KIND_SBC, QS_KIND_BSMC, QS_KIND_ASMC, QS_KIND_SE3 or QS_KIND_PX4";

/// How PC's attitude command is computed: one of `QS_MODE_*`.
#[allow(non_camel_case_types)]
pub type qs_mode = u32;
/// The default: the exact attitude inverse, tilt, thrust and torque
/// limits, every estimate projected into its box, adaptation paused while
/// an output is saturated. The only mode of SBC, BSMC and ASMC.
pub const QS_MODE_ROBUST: qs_mode = 0;
/// PC only: the paper's formulas as printed, without limits or bounds
/// (it diverges on the paper's scenario; for study, not for flight).
pub const QS_MODE_AS_PRINTED: qs_mode = 1;

/// The vehicle's physical parameters (SI units), the fields of the core's
/// `Params` under the scenario files' names. `qs_params_paper` gives
/// Table 3 of the paper and the documented values it omits.
/// `qs_controller_init` requires every field finite; jr, the six drags and
/// omega_min ≥ 0; every other field > 0; and omega_max > omega_min.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_params {
    /// Mass m (kg), > 0. Paper: 2.
    pub mass: f32,
    /// Arm length l, centre to rotor (m), > 0. Paper: 0.2. It converts the
    /// core's roll and pitch inputs to torques: τx = l·u2, τy = l·u3.
    pub arm_length: f32,
    /// Moment of inertia Ix (kg·m²), > 0. Paper: 1.25.
    pub ix: f32,
    /// Moment of inertia Iy (kg·m²), > 0. Paper: 1.25.
    pub iy: f32,
    /// Moment of inertia Iz (kg·m²), > 0. Paper: 2.5.
    pub iz: f32,
    /// Rotor inertia Jr (kg·m²), ≥ 0. Ours: 6e-5.
    pub jr: f32,
    /// Rotational drag kφ (N·m·s/rad), ≥ 0. Paper: 0.012.
    pub k_phi: f32,
    /// Rotational drag kθ (N·m·s/rad), ≥ 0. Paper: 0.012.
    pub k_theta: f32,
    /// Rotational drag kψ (N·m·s/rad), ≥ 0. Paper: 0.012.
    pub k_psi: f32,
    /// Translational drag kx (N·s/m), ≥ 0. Paper: 0.012.
    pub k_x: f32,
    /// Translational drag ky (N·s/m), ≥ 0. Paper: 0.012.
    pub k_y: f32,
    /// Translational drag kz (N·s/m), ≥ 0. Paper: 0.012.
    pub k_z: f32,
    /// Gravitational acceleration g (m/s²), > 0. Ours: 9.81.
    pub g: f32,
    /// Rotor thrust factor b: one rotor's thrust = b·Ω² (N·s²), > 0.
    /// Ours: 3.13e-5.
    pub thrust_factor: f32,
    /// Rotor drag factor d: one rotor's reaction torque = d·Ω² (N·m·s²),
    /// > 0. Ours: 7.5e-7.
    pub drag_factor: f32,
    /// Lowest rotor speed (rad/s), ≥ 0. Ours: 0.
    pub omega_min: f32,
    /// Highest rotor speed (rad/s), > omega_min. Ours: 700.
    pub omega_max: f32,
}

impl qs_params {
    /// The C struct of core parameters.
    pub fn from_core(p: &Params<f32>) -> Self {
        Self {
            mass: p.mass,
            arm_length: p.arm_length,
            ix: p.ix,
            iy: p.iy,
            iz: p.iz,
            jr: p.jr,
            k_phi: p.k_phi,
            k_theta: p.k_theta,
            k_psi: p.k_psi,
            k_x: p.k_x,
            k_y: p.k_y,
            k_z: p.k_z,
            g: p.g,
            thrust_factor: p.thrust_factor,
            drag_factor: p.drag_factor,
            omega_min: p.omega_min,
            omega_max: p.omega_max,
        }
    }

    /// The core's parameters (not yet validated).
    pub fn to_core(&self) -> Params<f32> {
        Params {
            mass: self.mass,
            arm_length: self.arm_length,
            ix: self.ix,
            iy: self.iy,
            iz: self.iz,
            jr: self.jr,
            k_phi: self.k_phi,
            k_theta: self.k_theta,
            k_psi: self.k_psi,
            k_x: self.k_x,
            k_y: self.k_y,
            k_z: self.k_z,
            g: self.g,
            thrust_factor: self.thrust_factor,
            drag_factor: self.drag_factor,
            omega_min: self.omega_min,
            omega_max: self.omega_max,
        }
    }
}

/// The gains of the four controllers: PC's (Table 3's c, γ, β, η and our
/// λ and filter bandwidth), from which SBC's, BSMC's and ASMC's follow by
/// the rule the simulator uses ("gains matched": SBC k1 = λ, k2 = c; ASMC
/// the same c and λ, γ_k = β and η3), and BSMC's switching gains.
/// Arrays are [roll, pitch, yaw] or [x, y, z]. `qs_controller_init`
/// requires every PC gain finite and > 0, and (BSMC only) every k_s
/// finite and ≥ 0.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_gains {
    /// [c_φ, c_θ, c_ψ] (1/s), the rate of ṡ = −c·s. Paper: [15, 18, 10].
    pub c_att: [f32; 3],
    /// [c_x, c_y, c_z] (1/s). Paper: [20, 40, 10].
    pub c_pos: [f32; 3],
    /// [λ_φ, λ_θ, λ_ψ] (1/s), the slope of s = ė + λ·e. Ours: 10.
    pub lambda_att: [f32; 3],
    /// [λ_x, λ_y, λ_z] (1/s). Ours: 1.
    pub lambda_pos: [f32; 3],
    /// [γ1, γ2, γ3, γ4], the adaptation rates of d̂1..d̂4. Paper: 2.
    pub gamma: [f32; 4],
    /// [β1, β2, β3], the rates of the disturbance estimates Δ̂1..Δ̂3.
    /// Paper: [10, 10, 12].
    pub beta: [f32; 3],
    /// [η1, η2, η3], the rates of μ̂, â9..â11 and Δ̂4..Δ̂6. Paper: 3.
    pub eta: [f32; 3],
    /// Natural frequency of the roll/pitch command filter (rad/s). Ours: 50.
    pub filter_omega: f32,
    /// BSMC only: [k_s,φ, k_s,θ, k_s,ψ] (N, N, N·m, in the units of the
    /// core's u2, u3, u4), ≥ 0. Ours: 1.5.
    pub k_s_att: [f32; 3],
    /// BSMC only: [k_s,x, k_s,y, k_s,z] (m/s²), ≥ 0. Ours: 1.5.
    pub k_s_pos: [f32; 3],
}

impl qs_gains {
    /// The C struct of PC's gains, the command filter's ω and BSMC's
    /// switching gains.
    pub fn from_core(pc: &PcGains<f32>, filter_omega: f32, k_s: &SwitchingGains<f32>) -> Self {
        let s = &pc.surfaces;
        Self {
            c_att: s.c_att.into(),
            c_pos: s.c_pos.into(),
            lambda_att: s.lambda_att.into(),
            lambda_pos: s.lambda_pos.into(),
            gamma: pc.gamma.into(),
            beta: pc.beta.into(),
            eta: pc.eta.into(),
            filter_omega,
            k_s_att: k_s.k_s_att.into(),
            k_s_pos: k_s.k_s_pos.into(),
        }
    }

    /// PC's gains (not yet validated).
    pub fn pc(&self) -> PcGains<f32> {
        PcGains {
            surfaces: SurfaceGains {
                c_att: Vector3::from(self.c_att),
                c_pos: Vector3::from(self.c_pos),
                lambda_att: Vector3::from(self.lambda_att),
                lambda_pos: Vector3::from(self.lambda_pos),
            },
            gamma: Vector4::from(self.gamma),
            beta: Vector3::from(self.beta),
            eta: Vector3::from(self.eta),
        }
    }

    /// BSMC's switching gains (not yet validated).
    pub fn switching(&self) -> SwitchingGains<f32> {
        SwitchingGains {
            k_s_att: Vector3::from(self.k_s_att),
            k_s_pos: Vector3::from(self.k_s_pos),
        }
    }
}

/// The output limits, the same for every controller. `qs_limits_for_params`
/// gives the defaults. `qs_controller_init` requires 0 < tilt_max < π/2,
/// thrust_min ≥ 0, thrust_max > thrust_min and every torque_max > 0, all
/// finite. The controllers hold these limits in robust mode only.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct qs_limits {
    /// Largest tilt of the thrust axis from vertical (rad). Default 35°.
    pub tilt_max: f32,
    /// Smallest collective thrust (N). Default 0.1·m·g.
    pub thrust_min: f32,
    /// Largest collective thrust (N). Default 2·m·g.
    pub thrust_max: f32,
    /// Largest |τx|, |τy|, |τz|, body torques (N·m). Default: in effect
    /// unlimited (l·10⁶, l·10⁶, 10⁶), as the paper's ideal actuators; set
    /// them to what the rotors can give when flying through a limited
    /// mixer.
    pub torque_max: [f32; 3],
}

impl qs_limits {
    /// The C struct of core limits for the arm length `arm_length` (m):
    /// the core's u2, u3 limits are forces, the C API's torques.
    pub fn from_core(limits: &Limits<f32>, arm_length: f32) -> Self {
        let u = limits.torque_max;
        Self {
            tilt_max: limits.tilt_max,
            thrust_min: limits.thrust_min,
            thrust_max: limits.thrust_max,
            torque_max: [u.x * arm_length, u.y * arm_length, u.z],
        }
    }

    /// The core's limits for the arm length `arm_length` (m, > 0), checked;
    /// an error names the C field and its value (a torque, not the core's
    /// force).
    pub fn to_core(&self, arm_length: f32) -> Result<Limits<f32>, Failure> {
        // The core bounds its u2, u3 (forces) by MAX_MAGNITUDE: as torques
        // that is MAX_MAGNITUDE·l, checked here on the given value, so that
        // a torque whose force would overflow is named as too large.
        let most = MAX_MAGNITUDE as f32;
        for (i, (torque, bound)) in self
            .torque_max
            .iter()
            .zip([most * arm_length, most * arm_length, most])
            .enumerate()
        {
            if torque.is_finite() && *torque > bound {
                let mut failure = Failure::field(
                    qs_status::QS_INVALID_ARGUMENT,
                    c"limits",
                    c"torque_max",
                    i32::try_from(i).unwrap_or(-1),
                    *torque,
                    c"must be <=",
                );
                failure.detail.bound = f64::from(bound);
                return Err(failure);
            }
        }
        let [tx, ty, tz] = self.torque_max;
        let limits = Limits {
            tilt_max: self.tilt_max,
            thrust_min: self.thrust_min,
            thrust_max: self.thrust_max,
            torque_max: Vector3::new(tx / arm_length, ty / arm_length, tz),
        };
        limits.validate().map_err(|e| {
            let mut failure = Failure::config(&e);
            if let Some(i) = e.index.filter(|_| e.field == "torque_max") {
                if let Some(torque) = self.torque_max.get(usize::from(i)) {
                    failure.detail.value = *torque;
                }
            }
            failure
        })?;
        Ok(limits)
    }
}

/// PC's mode of a `qs_mode`.
pub fn mode(mode: qs_mode) -> Result<Mode, Failure> {
    match mode {
        QS_MODE_ROBUST => Ok(Mode::Robust),
        QS_MODE_AS_PRINTED => Ok(Mode::AsPrinted),
        other => Err(Failure::field(
            qs_status::QS_INVALID_ARGUMENT,
            c"mode",
            c"",
            -1,
            other as f32,
            c"must be QS_MODE_ROBUST or QS_MODE_AS_PRINTED",
        )),
    }
}

/// Fills `*out` with the paper's parameters: Table 3 (m = 2 kg, l = 0.2 m,
/// Ix = Iy = 1.25 kg·m², Iz = 2.5 kg·m², every drag 0.012) and the values
/// it omits (g = 9.81 m/s², Jr = 6e-5 kg·m², b = 3.13e-5 N·s²,
/// d = 7.5e-7 N·m·s², Ω in [0, 700] rad/s).
///
/// Returns `QS_OK`, or `QS_NULL_POINTER` / `QS_MISALIGNED` for `out`.
///
/// # Safety
/// `out` must be NULL or point to memory writable as a `qs_params`.
#[no_mangle]
pub unsafe extern "C" fn qs_params_paper(out: *mut qs_params) -> qs_status {
    // SAFETY: no error report; `out` is checked before it is written.
    unsafe {
        run(core::ptr::null_mut(), || {
            let out = boundary::out(out, c"out")?;
            out.write(qs_params::from_core(&Params::paper()));
            Ok(())
        })
    }
}

/// Fills `*out` with the paper's gains: PC's Table 3 gains with our λ
/// (10 on attitude, 1 on position) and filter bandwidth (50 rad/s), and
/// BSMC's k_s = 1.5 on every channel.
///
/// Returns `QS_OK`, or `QS_NULL_POINTER` / `QS_MISALIGNED` for `out`.
///
/// # Safety
/// `out` must be NULL or point to memory writable as a `qs_gains`.
#[no_mangle]
pub unsafe extern "C" fn qs_gains_paper(out: *mut qs_gains) -> qs_status {
    // SAFETY: no error report; `out` is checked before it is written.
    unsafe {
        run(core::ptr::null_mut(), || {
            let out = boundary::out(out, c"out")?;
            let filter_omega = CascadeOptions::<f32>::FILTER_OMEGA as f32;
            out.write(qs_gains::from_core(
                &PcGains::paper(),
                filter_omega,
                &SwitchingGains::paper(),
            ));
            Ok(())
        })
    }
}

/// Fills `*out` with the default limits of the vehicle `*params`: tilt
/// ≤ 35°, thrust in [0.1, 2]·m·g, torques in effect unlimited (see
/// `qs_limits.torque_max`).
///
/// Returns `QS_OK`; `QS_NULL_POINTER` / `QS_MISALIGNED` for `params` or
/// `out`; `QS_INVALID_ARGUMENT` when `*params` is refused (as by
/// `qs_controller_init`; `*error` names the field), `*out` then unwritten.
///
/// # Safety
/// `params` must be NULL or point to a readable `qs_params`; `out` NULL or
/// writable as a `qs_limits`; `error` NULL or writable as a `qs_error`.
#[no_mangle]
pub unsafe extern "C" fn qs_limits_for_params(
    params: *const qs_params,
    out: *mut qs_limits,
    error: *mut qs_error,
) -> qs_status {
    // SAFETY: every pointer is checked before it is read or written.
    unsafe {
        run(error, || {
            let params = boundary::read(params, c"params")?.to_core();
            let out = boundary::out(out, c"out")?;
            params.validate().map_err(|e| Failure::config(&e))?;
            out.write(qs_limits::from_core(
                &Limits::for_params(&params),
                params.arm_length,
            ));
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_c_structs_round_trip_the_core_values() {
        let p = Params::<f32>::paper();
        assert_eq!(qs_params::from_core(&p).to_core(), p);
        let gains = qs_gains::from_core(&PcGains::paper(), 50.0, &SwitchingGains::paper());
        assert_eq!(gains.pc(), PcGains::paper());
        assert_eq!(gains.filter_omega, 50.0);
        let limits = Limits::for_params(&p);
        let c = qs_limits::from_core(&limits, p.arm_length);
        assert_eq!(c.torque_max[0], 0.2 * 1e6);
        let back = c.to_core(p.arm_length).map_err(|f| f.status);
        assert!(back.is_ok_and(|l| (l.torque_max.x - 1e6).abs() <= 1e6 * f32::EPSILON));
    }

    #[test]
    fn a_bad_torque_limit_is_reported_in_newton_metres() {
        let p = Params::<f32>::paper();
        let mut c = qs_limits::from_core(&Limits::for_params(&p), p.arm_length);
        c.torque_max[1] = -0.5;
        let failure = c.to_core(p.arm_length).err();
        assert_eq!(
            failure.map(|f| (f.detail.index, f.detail.value)),
            Some((1, -0.5))
        );
    }

    #[test]
    fn every_kind_has_its_code_and_is_named_in_the_message() {
        use quadsmc_core::ControllerKind;
        let codes = [
            QS_KIND_PC,
            QS_KIND_SBC,
            QS_KIND_BSMC,
            QS_KIND_ASMC,
            QS_KIND_SE3,
            QS_KIND_PX4,
        ];
        assert_eq!(codes.len(), ControllerKind::ALL.len());
        let message = KIND_CODES.to_str().unwrap_or("");
        for kind in ControllerKind::ALL {
            assert!(codes.contains(&(kind as qs_kind)), "{kind} has no QS_KIND_");
            let name = format!("QS_KIND_{}", kind.name().to_uppercase());
            assert!(message.contains(&name), "{name} is not in {message:?}");
        }
    }
}
