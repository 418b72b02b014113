//! The cascade the three baselines (SBC, BSMC, ASMC) share: per-channel
//! laws that invert the controller's nominal model, behind PC's attitude
//! command, command filter, limits and Ω, so that only the laws differ.
//!
//! Position loop → force demand (uₓ, u_y, u_z) → u1, φd, θd
//! ([`attitude_command::robust`]) → command filter (φd, φ̇d, φ̈d) → attitude
//! loop → u2, u3, u4.

use nalgebra::{Vector3, Vector4};

use crate::attitude_command::{Limits, PreparedLimits};
use crate::axes::{attitude_errors, attitude_regressors, position_errors, AxisError};
use crate::command_filter::CommandFilter;
use crate::controller::{ControlOutput, LimitFlags, MAX_ESTIMATES};
use crate::mixer::{residual, Mixer};
use crate::params::Params;
use crate::select;
use crate::state::{Reference, State};
use crate::Real;

/// The error dynamics a baseline's channel law imposes (see [`channel`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Design {
    /// Backstepping: z1 = e, z2 = ė + k1·e, ż2 = −z1 − k2·z2.
    Backstepping,
    /// Sliding mode: s = ė + λ·e, ṡ = −c·s.
    SlidingMode,
}

/// The gains of one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
struct AxisGains<T: Real> {
    k1: T,
    k2: T,
    k_sw: T,
}

/// The gains of one loop (position or attitude), per axis [x, y, z] or
/// [φ, θ, ψ].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LoopGains<T: Real> {
    /// k1 = λ, the slope of the error on the surface (1/s).
    pub(crate) k1: Vector3<T>,
    /// k2 = c, the rate of the surface (1/s).
    pub(crate) k2: Vector3<T>,
    /// k_sw ≥ 0, the switching gain, in the units of the axis' Δ: N, N,
    /// N·m for attitude, m/s² for position.
    pub(crate) k_sw: Vector3<T>,
}

impl<T: Real> LoopGains<T> {
    fn axes(&self) -> [AxisGains<T>; 3] {
        let (k1, k2, k_sw) = (self.k1, self.k2, self.k_sw);
        [
            AxisGains {
                k1: k1.x,
                k2: k2.x,
                k_sw: k_sw.x,
            },
            AxisGains {
                k1: k1.y,
                k2: k2.y,
                k_sw: k_sw.y,
            },
            AxisGains {
                k1: k1.z,
                k2: k2.z,
                k_sw: k_sw.z,
            },
        ]
    }
}

/// The gains of both loops for one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CascadeGains<T: Real> {
    /// Position loop.
    pub(crate) pos: LoopGains<T>,
    /// Attitude loop.
    pub(crate) att: LoopGains<T>,
}

/// The switch of sliding mode, sign(σ) ∈ {−1, 0, 1}, exactly (no boundary
/// layer).
fn sign<T: Real>(x: T) -> T {
    if x > T::zero() {
        T::one()
    } else if x < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

/// The surface σ and the desired acceleration v of one channel:
///
/// ```text
/// σ = ė + k1·e
/// v = q̈d − k1·ė − κ·e − k2·σ
/// ```
///
/// so that on the nominal model σ̇ = q̈ − q̈d + k1·ė = −κ·e − k2·σ: κ = 1
/// for backstepping (z1 = e, z2 = σ, ż2 = −z1 − k2·z2), κ = 0 for sliding
/// mode (ṡ = −c·s).
fn channel<T: Real>(x: &AxisError<T>, g: &AxisGains<T>, design: Design) -> (T, T) {
    let sigma = x.e_dot + g.k1 * x.e;
    let v = x.acc_d - g.k1 * x.e_dot - g.k2 * sigma;
    let v = match design {
        Design::Backstepping => v - x.e,
        Design::SlidingMode => v,
    };
    (v, sigma)
}

/// An attitude axis' nominal model, q̈ = w·r + b·u (r its regressors):
/// w = (a1, −a2, −a3), b = b1 for roll; (a4, −a5, −a6), b2 for pitch;
/// (a7, 0, −a8), b3 for yaw.
#[derive(Clone, Copy, Debug, PartialEq)]
struct AttitudeModel<T: Real> {
    w: Vector3<T>,
    /// 1/b, so the step multiplies.
    inv_b: T,
}

/// One attitude input, held at ±`limit`; returns (u, σ, saturated):
///
/// ```text
/// u = (v − w·r)/b − k_sw·sign(σ)      (as (v − w·r)·(1/b))
/// ```
///
/// which cancels the nominal coupling, gyroscopic and drag terms w·r.
fn attitude_input<T: Real>(
    model: &AttitudeModel<T>,
    x: &AxisError<T>,
    r: &Vector3<T>,
    g: &AxisGains<T>,
    design: Design,
    limit: T,
) -> (T, T, bool) {
    let (v, sigma) = channel(x, g, design);
    let u = (v - model.w.dot(r)) * model.inv_b - g.k_sw * sign(sigma);
    let saturated = u.abs() > limit;
    (select::clamp(u, -limit, limit), sigma, saturated)
}

/// One step of the cascade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CascadeStep<T: Real> {
    /// The output, with zero estimates and `adaptation_frozen` unset.
    pub(crate) output: ControlOutput<T>,
    /// Whether the output of each position axis [x, y, z] was saturated:
    /// x and y by the tilt or thrust limit, z by the thrust limit.
    pub(crate) pos_saturated: [bool; 3],
}

/// The nominal-model cascade. Its state is the command filters and Ω of
/// the last command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NominalCascade<T: Real> {
    mass: T,
    g: T,
    /// [a9, a10, a11], drag per unit mass (1/s).
    drag: Vector3<T>,
    /// Roll, pitch and yaw models.
    att: [AttitudeModel<T>; 3],
    mixer: Mixer<T>,
    limits: PreparedLimits<T>,
    roll_filter: CommandFilter<T>,
    pitch_filter: CommandFilter<T>,
    /// Ω of the last command, from the controller's own mixer model.
    omega_r: T,
}

impl<T: Real> NominalCascade<T> {
    /// The cascade for the controller's model `params`, with command
    /// filters of natural frequency `filter_omega` (rad/s).
    pub(crate) fn new(params: &Params<T>, limits: Limits<T>, filter_omega: T) -> Self {
        let c = params.coeffs();
        let model = |a_couple: T, a_gyro: T, a_drag: T, b: T| AttitudeModel {
            w: Vector3::new(a_couple, -a_gyro, -a_drag),
            inv_b: T::one() / b,
        };
        Self {
            mass: params.mass,
            g: params.g,
            drag: Vector3::new(c.a9, c.a10, c.a11),
            att: [
                model(c.a1, c.a2, c.a3, c.b1),
                model(c.a4, c.a5, c.a6, c.b2),
                model(c.a7, T::zero(), c.a8, c.b3),
            ],
            mixer: Mixer::new(params),
            limits: PreparedLimits::new(limits),
            roll_filter: CommandFilter::new(filter_omega),
            pitch_filter: CommandFilter::new(filter_omega),
            omega_r: T::zero(),
        }
    }

    /// The weight m·g of the model (N), the thrust of the safe output.
    pub(crate) fn weight(&self) -> T {
        self.mass * self.g
    }

    /// The output limits.
    pub(crate) fn limits(&self) -> &Limits<T> {
        self.limits.limits()
    }

    /// Back to the constructed state (filters restart, Ω = 0).
    pub(crate) fn reset(&mut self) {
        self.roll_filter.reset();
        self.pitch_filter.reset();
        self.omega_r = T::zero();
    }

    /// One step for usable input. Position axes give the force demand
    ///
    /// ```text
    /// uₓ = m·(v_x + a9·ẋ − k_sw·sign(σ_x))
    /// u_y = m·(v_y + a10·ẏ − k_sw·sign(σ_y))
    /// u_z = m·(v_z + a11·ż + g − k_sw·sign(σ_z))
    /// ```
    ///
    /// (v, σ of [`channel`]), turned into u1, φd, θd by
    /// [`attitude_command::robust`]; the attitude axes track the filtered
    /// φd, θd and ψd through [`attitude_input`].
    ///
    /// Always inlined. Called out of line (as LLVM chose in the criterion
    /// bench's build), with its 330-byte [`CascadeStep`] returned through
    /// memory, an SBC step took 925 instructions instead of 661 and 127 ns
    /// instead of 60 (BSMC 127 → 65 ns, ASMC 111 → 78 ns).
    #[inline(always)]
    pub(crate) fn step(
        &mut self,
        state: &State<T>,
        reference: &Reference<T>,
        dt: T,
        design: Design,
        gains: &CascadeGains<T>,
    ) -> CascadeStep<T> {
        let [ex, ey, ez] = position_errors(state, reference);
        let [gx, gy, gz] = gains.pos.axes();
        let demand = |x: &AxisError<T>, g: &AxisGains<T>, drag: T| {
            let (v, sigma) = channel(x, g, design);
            (v + drag * x.rate - g.k_sw * sign(sigma), sigma)
        };
        let d = self.drag;
        let (vx, sx) = demand(&ex, &gx, d.x);
        let (vy, sy) = demand(&ey, &gy, d.y);
        let (vz, sz) = demand(&ez, &gz, d.z);
        let force = Vector3::new(vx, vy, vz + self.g) * self.mass;
        let cmd = self.limits.robust(&force, reference.yaw);

        let phi_d = self.roll_filter.update(cmd.roll, dt);
        let theta_d = self.pitch_filter.update(cmd.pitch, dt);
        let [e_phi, e_theta, e_psi] = attitude_errors(state, &phi_d, &theta_d, reference);
        let [r_phi, r_theta, r_psi] = attitude_regressors(&state.rate, self.omega_r);
        let [m_phi, m_theta, m_psi] = &self.att;
        let [g_phi, g_theta, g_psi] = gains.att.axes();
        let tm = self.limits.limits().torque_max;
        let (u2, s_phi, sat_phi) = attitude_input(m_phi, &e_phi, &r_phi, &g_phi, design, tm.x);
        let (u3, s_theta, sat_theta) =
            attitude_input(m_theta, &e_theta, &r_theta, &g_theta, design, tm.y);
        let (u4, s_psi, sat_psi) = attitude_input(m_psi, &e_psi, &r_psi, &g_psi, design, tm.z);

        let inputs = Vector4::new(cmd.thrust, u2, u3, u4);
        self.omega_r = residual(&self.mixer.unlimited_speeds(&inputs));
        let lateral = cmd.tilt_limited || cmd.thrust_limited;
        CascadeStep {
            output: ControlOutput {
                inputs,
                attitude_ref: Vector3::new(phi_d.value, theta_d.value, reference.yaw),
                attitude_rate_ref: Vector3::new(phi_d.rate, theta_d.rate, reference.yaw_rate),
                s_pos: Vector3::new(sx, sy, sz),
                s_att: Vector3::new(s_phi, s_theta, s_psi),
                estimates: [T::zero(); MAX_ESTIMATES],
                limits: LimitFlags {
                    tilt: cmd.tilt_limited,
                    thrust: cmd.thrust_limited,
                    torque: [sat_phi, sat_theta, sat_psi],
                    adaptation_frozen: false,
                    invalid_input: false,
                },
            },
            pos_saturated: [lateral, lateral, cmd.thrust_limited],
        }
    }
}
