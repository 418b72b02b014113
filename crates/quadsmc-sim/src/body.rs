//! What the runner flies: the paper's Euler-angle plant behind the
//! scenario's actuator and faults, or the rigid-body plant behind the
//! allocation to its rotors, the faults acting on them. Both show the
//! runner the same Euler-angle state (for the metrics, the trace and the
//! sensors) and take the controller's inputs held over one control period.

use nalgebra::{UnitQuaternion, Vector4};
use quadsmc_core::control::allocation::{Allocated, Allocation};
use quadsmc_core::control::measurement::{body_rates, euler_angles, euler_rates};
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::model::rigid_body::{RigidBody, RigidBodyState};
use quadsmc_core::{Actuator, ActuatorSaturation, Disturbance, Faults, Mixer, Plant, State};

#[cfg(doc)]
use quadsmc_core::Measurement;

use crate::scenario::{ActuatorKind, PlantModel, Scenario};

/// The rotors as the trace reports them for one control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotors {
    /// Ω1..Ω4 (rad/s).
    pub speeds: Vector4<f64>,
    /// The residual Ω of the gyroscopic terms (rad/s).
    pub omega_r: f64,
    /// Whether the rotors could not deliver the commanded inputs: a rotor
    /// clipped by the `mixer` actuator, or the allocation desaturated.
    pub limited: bool,
    /// The shares of the roll/pitch and the yaw torque the allocation
    /// delivered (1 and 1 on the paper's plant).
    pub delivered: (f64, f64),
}

/// The flown vehicle and its state.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // one per run, on the stack: boxing would add an allocation
pub enum Body {
    /// The paper's model.
    Paper {
        /// The plant.
        plant: Plant<f64>,
        /// Between the controller and the plant.
        actuator: Actuator<f64>,
        /// The plant's mixer, for the faults.
        mixer: Mixer<f64>,
        /// The state.
        state: State<f64>,
        /// What the actuator delivers over the period (set by `actuate`).
        actuation: quadsmc_core::Actuation<f64>,
    },
    /// The rigid body.
    Rigid {
        /// The plant.
        body: RigidBody<f64>,
        /// From the controller's inputs to rotor commands.
        allocation: Allocation<f64>,
        /// Each rotor clipped on its own, nothing reported
        /// ([`Allocation::clip`]), rather than the priority allocation
        /// ([`Allocation::allocate`]).
        clip: bool,
        /// The state.
        state: RigidBodyState<f64>,
        /// The allocation of the held command, with the rotor command.
        allocated: Allocated<f64>,
    },
}

impl Body {
    /// The body of `scenario` at its initial state. A rigid body starts
    /// with the Euler state's attitude and rates and its rotors at the
    /// hover speed. `None` when the rigid body's parameters or allocation
    /// are not valid (a validated scenario's are).
    pub fn new(scenario: &Scenario) -> Option<Self> {
        let p = scenario.plant();
        let s = scenario.initial;
        Some(match scenario.plant {
            PlantModel::Paper => {
                let mixer = Mixer::new(p);
                let actuator = match scenario.actuator {
                    ActuatorKind::Mixer => Actuator::Limited(mixer),
                    ActuatorKind::Ideal | ActuatorKind::Allocation => Actuator::Ideal(mixer),
                };
                Body::Paper {
                    plant: Plant::new(p),
                    actuation: actuator.apply(&Vector4::new(p.weight(), 0.0, 0.0, 0.0)),
                    actuator,
                    mixer,
                    state: s,
                }
            }
            PlantModel::RigidBody => {
                let (frame, motors) = (scenario.vehicle.frame, scenario.plant_motors());
                let body = RigidBody::new(p, frame, motors).ok()?;
                let hover = p.hover_speed();
                let state = RigidBodyState {
                    pos: s.pos,
                    vel: s.vel,
                    att: UnitQuaternion::from_euler_angles(s.att.x, s.att.y, s.att.z),
                    rate: body_rates(&s.att, &s.rate),
                    rotors: Vector4::repeat(hover),
                };
                Body::Rigid {
                    body,
                    allocation: Allocation::new(p, frame)?,
                    clip: scenario.actuator == ActuatorKind::Mixer,
                    state,
                    allocated: Allocated {
                        speeds: Vector4::repeat(hover),
                        roll_pitch: 1.0,
                        thrust_shift: 0.0,
                        yaw: 1.0,
                    },
                }
            }
        })
    }

    /// The state in the paper's form: Euler angles (ZYX) and their rates;
    /// the rigid body's through its quaternion and body rates, the
    /// conversion of [`Measurement::from_quaternion`], so that a controller
    /// fed [`Measurement::from_state`] of it sees what a flight stack's
    /// attitude estimate and gyro give.
    pub fn euler_state(&self) -> State<f64> {
        match self {
            Body::Paper { state, .. } => *state,
            Body::Rigid { state, .. } => {
                let att = euler_angles(&state.att);
                State {
                    pos: state.pos,
                    att,
                    vel: state.vel,
                    rate: euler_rates(&att, &state.rate),
                }
            }
        }
    }

    /// Holds the controller's inputs `u` over the period starting at `t`:
    /// through the actuator and faults, or the allocation with the faults
    /// acting on the rigid body's rotors.
    pub fn actuate(&mut self, faults: &Faults<f64>, t: f64, u: &Vector4<f64>) {
        match self {
            Body::Paper {
                actuator,
                mixer,
                actuation,
                ..
            } => *actuation = faults.apply(t, mixer, &actuator.apply(u)),
            Body::Rigid {
                body,
                allocation,
                clip,
                allocated,
                ..
            } => {
                body.set_faults(faults.rotor_faults(t));
                *allocated = if *clip {
                    allocation.clip(u)
                } else {
                    allocation.allocate(u)
                };
            }
        }
    }

    /// What the allocation could not deliver of the held inputs, for the
    /// controller's anti-windup; `None` on the paper's plant and behind
    /// the clipping mixer, whose rotors clipped one by one say nothing per
    /// axis.
    pub fn saturation(&self) -> Option<ActuatorSaturation> {
        match self {
            Body::Paper { .. } | Body::Rigid { clip: true, .. } => None,
            Body::Rigid { allocated, .. } => Some(allocated.saturation()),
        }
    }

    /// The rotors over this period: the actuator's speeds, or the rigid
    /// body's at the start of the period.
    pub fn rotors(&self) -> Rotors {
        match self {
            Body::Paper { actuation, .. } => Rotors {
                speeds: actuation.rotor_speeds,
                omega_r: actuation.omega_r,
                limited: actuation.clipped,
                delivered: (1.0, 1.0),
            },
            Body::Rigid {
                body,
                state,
                allocated,
                ..
            } => Rotors {
                speeds: state.rotors,
                omega_r: body.residual(&state.rotors),
                limited: allocated.saturated(),
                delivered: (allocated.roll_pitch, allocated.yaw),
            },
        }
    }

    /// Advances by `period` in `substeps` RK4 steps under `disturbance`.
    pub fn advance<D: Disturbance<f64> + ?Sized>(
        &mut self,
        disturbance: &D,
        t: f64,
        period: f64,
        substeps: u32,
    ) {
        match self {
            Body::Paper {
                plant,
                state,
                actuation,
                ..
            } => *state = step_plant(plant, disturbance, actuation, t, state, period, substeps),
            Body::Rigid {
                body,
                state,
                allocated,
                ..
            } => *state = body.step(disturbance, &allocated.speeds, t, state, period, substeps),
        }
    }
}
