//! A rigid-body quadrotor beside the paper's Euler-angle model: Newton–Euler
//! dynamics with a unit quaternion and body rates, four rotors whose thrust
//! and drag torque go as Ω², rotor-speed limits, first-order motor lag with
//! separate spin-up and spin-down time constants, linear drag, the rotors'
//! gyroscopic torque and the paper's lumped disturbances Δ1..Δ6.
//!
//! ```text
//! ṗ = v
//! m·v̇ = R(q)·(0, 0, Σ b·Ωᵢ²) − k_lin ∘ v − m·g·e3 + m·(Δ4, Δ5, Δ6)
//! q̇ = ½·q ⊗ (0, ω)
//! J·ω̇ = τ_rotors + (l·Δ1, l·Δ2, Δ3) − ω × J·ω − ω × (0, 0, Jr·Ω) − k_rot ∘ ω
//! Ω̇ᵢ = (Ωᵢ,cmd − Ωᵢ)/τ,  τ = τ_up if Ωᵢ,cmd > Ωᵢ else τ_down,  Ωᵢ,cmd ∈ [Ω_min, Ω_max]
//! ```
//!
//! with τ_rotors = Σ (yᵢ·b·Ωᵢ², −xᵢ·b·Ωᵢ², sᵢ·d·Ωᵢ²) for rotor i at (xᵢ, yᵢ)
//! whose reaction torque about +z has the sign sᵢ, and the residual
//! Ω = −Σ sᵢ·Ωᵢ (a rotor spins against its reaction torque): the paper's
//! Ω1 − Ω2 + Ω3 − Ω4 in the plus frame, its negative in the X frame, whose
//! rotor 1 turns the other way. At small angles and
//! rates this is the paper's model term by term (k_lin = (kx, ky, kz),
//! k_rot = (kφ, kθ, kψ), J = diag(Ix, Iy, Iz)); away from them it keeps the
//! coupling the Euler-rate model drops. The state is
//! [`RigidBodyState`]; [`RigidBody::step`] integrates it by RK4.
//!
//! Actuator faults ([`RigidBody::set_faults`]) scale a rotor's b·Ωᵢ² and
//! d·Ωᵢ² by its remaining effectiveness kᵢ, hold a stuck rotor at its
//! speed (Ω̇ᵢ = 0 from there), and add a bias to the collective thrust.

use nalgebra::{Matrix4, Quaternion, SVector, UnitQuaternion, Vector3, Vector4};

use crate::config::{Check, ConfigError, Section};
use crate::frame::Frame;
use crate::model::disturbance::Disturbance;
use crate::model::faults::RotorFaults;
use crate::model::integrator::rk4;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;
use crate::state::Lumped;

/// First-order motor dynamics: the time constants (s) of spinning up and
/// down, each > 0.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MotorLag<T: Real> {
    /// τ_up (s), when the command is above the speed.
    pub tau_up: T,
    /// τ_down (s), when it is below.
    pub tau_down: T,
}

impl<T: Real> MotorLag<T> {
    /// The lag of the time constants given: one alone sets both, none
    /// gives `None` (motors that follow their command at once). Not
    /// checked here; [`RigidBody::new`] checks them.
    pub fn from_given(tau_up: Option<T>, tau_down: Option<T>) -> Option<Self> {
        let (up, down) = (tau_up.or(tau_down)?, tau_down.or(tau_up)?);
        Some(Self {
            tau_up: up,
            tau_down: down,
        })
    }

    /// The longest time constant a motor may have (s): one that needs a
    /// second to follow its command cannot hold a quadrotor up.
    pub const TAU_MAX: f64 = 1.0;

    /// Checks that both time constants are finite, > 0 and at most
    /// [`MotorLag::TAU_MAX`].
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        let check = Check(Section::Params);
        for (field, tau) in [("tau_up", self.tau_up), ("tau_down", self.tau_down)] {
            check.positive(field, tau)?;
            check.at_most(field, tau, Self::TAU_MAX)?;
        }
        Ok(())
    }
}

/// The state of the rigid-body plant (SI units, inertial frame z up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBodyState<T: Real> {
    /// Position (m).
    pub pos: Vector3<T>,
    /// Velocity, inertial (m/s).
    pub vel: Vector3<T>,
    /// Attitude, body to inertial.
    pub att: UnitQuaternion<T>,
    /// Body rates ω = (p, q, r) (rad/s).
    pub rate: Vector3<T>,
    /// Rotor speeds Ω1..Ω4 (rad/s).
    pub rotors: Vector4<T>,
}

impl<T: Real> RigidBodyState<T> {
    /// At rest at `pos`, level, rotors at `rotors`.
    pub fn at_rest(pos: Vector3<T>, rotors: Vector4<T>) -> Self {
        Self {
            pos,
            vel: Vector3::zeros(),
            att: UnitQuaternion::identity(),
            rate: Vector3::zeros(),
            rotors,
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        to_vector(self).iter().all(|c| c.is_finite())
    }
}

/// The derivative of a [`RigidBodyState`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBodyDerivative<T: Real> {
    /// ṗ (m/s).
    pub pos: Vector3<T>,
    /// v̇ (m/s²).
    pub vel: Vector3<T>,
    /// q̇ (1/s).
    pub att: Quaternion<T>,
    /// ω̇ (rad/s²).
    pub rate: Vector3<T>,
    /// Ω̇1..Ω̇4 (rad/s²).
    pub rotors: Vector4<T>,
}

/// The rigid-body plant of one vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody<T: Real> {
    mass: T,
    g: T,
    inertia: Vector3<T>,
    arm_length: T,
    jr: T,
    drag_lin: Vector3<T>,
    drag_rot: Vector3<T>,
    omega_min: T,
    omega_max: T,
    /// (T, τ) = B·(Ω1², …, Ω4²).
    effectiveness: Matrix4<T>,
    yaw_signs: Vector4<T>,
    motors: Option<MotorLag<T>>,
    faults: RotorFaults<T>,
}

impl<T: Real> RigidBody<T> {
    /// The plant of the vehicle `params` with its rotors in `frame`; motors
    /// follow their commands at once when `motors` is `None`. Checks
    /// `params` and the motors ([`MotorLag::validate`]).
    pub fn new(
        params: &Params<T>,
        frame: Frame,
        motors: Option<MotorLag<T>>,
    ) -> Result<Self, ConfigError<T>> {
        params.validate()?;
        if let Some(lag) = &motors {
            lag.validate()?;
        }
        Ok(Self {
            mass: params.mass,
            g: params.g,
            inertia: Vector3::new(params.ix, params.iy, params.iz),
            arm_length: params.arm_length,
            jr: params.jr,
            drag_lin: Vector3::new(params.k_x, params.k_y, params.k_z),
            drag_rot: Vector3::new(params.k_phi, params.k_theta, params.k_psi),
            omega_min: params.omega_min,
            omega_max: params.omega_max,
            effectiveness: frame.effectiveness(
                params.arm_length,
                params.thrust_factor,
                params.drag_factor,
            ),
            yaw_signs: frame.yaw_signs(),
            motors,
            faults: RotorFaults::none(),
        })
    }

    /// The faults acting from now on (healthy rotors after [`RigidBody::new`]).
    pub fn set_faults(&mut self, faults: RotorFaults<T>) {
        self.faults = faults;
    }

    /// The rotor speeds with every stuck rotor at its speed.
    fn with_stuck(&self, rotors: &Vector4<T>) -> Vector4<T> {
        let mut out = *rotors;
        for (o, stuck) in out.iter_mut().zip(self.faults.stuck) {
            if let Some(speed) = stuck {
                *o = speed;
            }
        }
        out
    }

    /// The rotor speed each motor is driven toward for the command
    /// `commanded`: held in [Ω_min, Ω_max] (a NaN command gives Ω_min).
    pub fn held(&self, commanded: &Vector4<T>) -> Vector4<T> {
        commanded.map(|w| select::clamp(w, self.omega_min, self.omega_max))
    }

    /// Collective thrust Σ kᵢ·b·Ωᵢ² (+ bias) (N) and body torque τ_rotors
    /// (N·m) of the rotor speeds `rotors`, kᵢ the faults' effectiveness (1
    /// when healthy).
    pub fn wrench(&self, rotors: &Vector4<T>) -> (T, Vector3<T>) {
        let squared = rotors.component_mul(rotors);
        let w = self.effectiveness * squared.component_mul(&self.faults.effectiveness);
        (w.x + self.faults.thrust_bias, Vector3::new(w.y, w.z, w.w))
    }

    /// The residual rotor speed Ω = −Σ sᵢ·Ωᵢ of the gyroscopic torque
    /// (Ω1 − Ω2 + Ω3 − Ω4 in the plus frame, its negative in the X frame).
    pub fn residual(&self, rotors: &Vector4<T>) -> T {
        -self.yaw_signs.dot(rotors)
    }

    /// The state derivative (equations in the module documentation) with
    /// the motors commanded to `commanded` and the disturbance `delta`.
    pub fn derivative(
        &self,
        s: &RigidBodyState<T>,
        commanded: &Vector4<T>,
        delta: &Lumped<T>,
    ) -> RigidBodyDerivative<T> {
        let (thrust, torque) = self.wrench(&s.rotors);
        let up = s.att * Vector3::z();
        let vel = (up * thrust - self.drag_lin.component_mul(&s.vel)) / self.mass
            - Vector3::z() * self.g
            + delta.pos;
        let att = s.att.quaternion() * Quaternion::from_imag(s.rate) * lit::<T>(0.5);
        let w = s.rate;
        let momentum = self.inertia.component_mul(&w);
        let rotor_momentum = Vector3::z() * (self.jr * self.residual(&s.rotors));
        let disturbance = Vector3::new(
            self.arm_length * delta.att.x,
            self.arm_length * delta.att.y,
            delta.att.z,
        );
        let net = torque + disturbance
            - w.cross(&momentum)
            - w.cross(&rotor_momentum)
            - self.drag_rot.component_mul(&w);
        let rate = net.component_div(&self.inertia);
        let rotors = match &self.motors {
            Some(lag) => {
                // A stuck rotor's target is where it is: Ω̇ = 0.
                let target = self.with_stuck(&self.held(commanded));
                target.zip_map(&s.rotors, |c, o| {
                    let tau = if c > o { lag.tau_up } else { lag.tau_down };
                    (c - o) / tau
                })
            }
            None => Vector4::zeros(),
        };
        RigidBodyDerivative {
            pos: s.vel,
            vel,
            att,
            rate,
            rotors,
        }
    }

    /// Advances `state` by `period` in `substeps` RK4 steps (0 taken as 1)
    /// with the motor command `commanded` held, the disturbance varying with
    /// time; the quaternion is renormalised after each step. Motors without
    /// lag start the period at the held command; a stuck rotor starts it at
    /// its stuck speed.
    pub fn step<D: Disturbance<T> + ?Sized>(
        &self,
        disturbance: &D,
        commanded: &Vector4<T>,
        t: T,
        state: &RigidBodyState<T>,
        period: T,
        substeps: u32,
    ) -> RigidBodyState<T> {
        let n = substeps.max(1);
        let h = period / lit(f64::from(n));
        let mut s = *state;
        if self.motors.is_none() {
            s.rotors = self.held(commanded);
        }
        s.rotors = self.with_stuck(&s.rotors);
        let mut time = t;
        for _ in 0..n {
            let x = rk4(
                |tau, xi| {
                    let d = self.derivative(&from_vector(xi), commanded, &disturbance.delta(tau));
                    derivative_vector(&d)
                },
                time,
                &to_vector(&s),
                h,
            );
            s = from_vector(&x);
            time += h;
        }
        s
    }
}

/// The state as `[p, v, q (w, i, j, k), ω, Ω1..Ω4]`.
fn to_vector<T: Real>(s: &RigidBodyState<T>) -> SVector<T, 17> {
    let q = s.att.quaternion();
    let mut x = SVector::<T, 17>::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&s.pos);
    x.fixed_rows_mut::<3>(3).copy_from(&s.vel);
    x.fixed_rows_mut::<4>(6)
        .copy_from(&Vector4::new(q.w, q.i, q.j, q.k));
    x.fixed_rows_mut::<3>(10).copy_from(&s.rate);
    x.fixed_rows_mut::<4>(13).copy_from(&s.rotors);
    x
}

/// The inverse of [`to_vector`], the quaternion normalised.
fn from_vector<T: Real>(x: &SVector<T, 17>) -> RigidBodyState<T> {
    // Rows 6..10 hold (w, i, j, k): the view's x, y, z, w are w, i, j, k.
    let q = x.fixed_rows::<4>(6);
    RigidBodyState {
        pos: x.fixed_rows::<3>(0).into_owned(),
        vel: x.fixed_rows::<3>(3).into_owned(),
        att: UnitQuaternion::from_quaternion(Quaternion::new(q.x, q.y, q.z, q.w)),
        rate: x.fixed_rows::<3>(10).into_owned(),
        rotors: x.fixed_rows::<4>(13).into_owned(),
    }
}

/// A derivative in the order of [`to_vector`].
fn derivative_vector<T: Real>(d: &RigidBodyDerivative<T>) -> SVector<T, 17> {
    let mut x = SVector::<T, 17>::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&d.pos);
    x.fixed_rows_mut::<3>(3).copy_from(&d.vel);
    x.fixed_rows_mut::<4>(6)
        .copy_from(&Vector4::new(d.att.w, d.att.i, d.att.j, d.att.k));
    x.fixed_rows_mut::<3>(10).copy_from(&d.rate);
    x.fixed_rows_mut::<4>(13).copy_from(&d.rotors);
    x
}
