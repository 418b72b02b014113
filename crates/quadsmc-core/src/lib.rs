//! # quadsmc-core
//!
//! The equations of *Adaptive Trajectory Tracking Control for Quadrotor Drones
//! via Sliding Mode with Parameter Prediction and Disturbance Rejection*:
//! the nonlinear plant with drag, gyroscopic effect and lumped disturbances
//! Δ1..Δ6, a plus-configuration mixer, trajectories, disturbance models, a
//! fixed-step RK4 integrator, the proposed dual-prediction adaptive
//! sliding-mode controller (PC) and the paper's three baselines (SBC, BSMC,
//! ASMC).
//!
//! `#![no_std]`, no heap, no panics; every type is generic over
//! `T: RealField + Copy` with fixed-size nalgebra vectors, and the f32/f64
//! aliases below name the common instantiations.
//!
//! The crate has two halves: [`control`] (what firmware links: the
//! controller contract, the shared cascade and the four controllers) and
//! [`model`] (what a simulator needs: plant, actuators, integrator,
//! trajectories, disturbances, wind, faults), over a few shared leaves
//! ([`real`], [`math`], [`select`], [`params`], [`state`], [`config`]).
//!
//! Where each equation of the paper lives:
//!
//! | paper | code |
//! |---|---|
//! | restructured model φ̈ … z̈, aᵢ, bᵢ | [`model::plant::Plant::derivative`], [`params::Coeffs`] |
//! | uₓ, u_y from u1 and attitude | [`model::plant::lateral_forces`] |
//! | Ω = Ω1 − Ω2 + Ω3 − Ω4 | [`mixer::residual`] |
//! | Θ̇ = W(φ, θ)·ω (body rates to Euler rates, not in the paper) | [`control::measurement::euler_rates`] |
//! | s_φ, u2, d̂̇1..d̂̇4, Δ̂̇1 | [`control::pc::PcAttitude`] |
//! | s_z, u1 (uₓ, u_y), μ̂̇, â̇11, Δ̂̇6 | [`control::pc::PcPosition`] |
//! | φd, θd | [`control::attitude_command`] |
//! | the cascade every controller shares | [`control::cascade`] |
//! | SBC: z1, α, z2, ż2 = −z1 − k2·z2 | [`control::backstepping::BacksteppingPosition`], [`control::sbc`] |
//! | BSMC: SBC − k_s·sign(z2) | [`control::bsmc`] |
//! | ASMC: s, −c·s − k̂·sign(s), k̂̇ = γ_k·\|s\| | [`control::asmc::SwitchGain`] |
//! | σ-modification θ̂̇ = ρ − σ(θ̂ − θ̂₀), dead zone \|s\| < δ (not in the paper) | [`control::adaptation`] |
//! | helix x_d, y_d, z_d, ψ_d | [`model::trajectory::Helix`] |
//! | circle x_d = c_x + R·cos(ωt + φ₀), …, ψ_d fixed or tangent | [`model::trajectory::Circle`] |
//! | figure-eight x_d = c_x + A·sin θ, y_d = c_y + (A/2)·sin 2θ | [`model::trajectory::Lemniscate`] |
//! | Δ1..3 = cos(0.5t+0.1), Δ4..6 = sin(t+0.1) | [`model::disturbance::PaperSinusoids`] |
#![no_std]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("quadsmc-core needs float math: enable the `std` (default) or the `libm` feature");

#[cfg(feature = "std")]
extern crate std;

pub mod config;
pub mod control;
pub mod frame;
pub mod math;
pub mod mixer;
pub mod model;
pub mod params;
pub mod real;
pub mod registry;
pub mod select;
pub mod state;
pub mod tuning;

pub use config::{ConfigError, Field, Fields, Problem, Section, SetError, Shape, Sign};
pub use control::adaptation::{AdaptStep, AdaptationOptions, Leakage};
pub use control::asmc::{Asmc, AsmcGains, AsmcLaws};
pub use control::attitude_command::Limits;
pub use control::bsmc::{Bsmc, BsmcGains, BsmcLaws, SwitchingGains};
pub use control::cascade::{AttitudeLaw, Cascade, CascadeOptions, Demand, Laws, Mode, PositionLaw};
pub use control::controller::{
    ActuatorSaturation, AttitudeSetpoint, ControlOutput, Controller, Estimates, LimitFlags,
    MAX_ESTIMATES,
};
pub use control::measurement::Measurement;
pub use control::pc::{PcBounds, PcGains, PcLaws, ProposedController};
pub use control::px4::{Normalization, Px4, Px4Gains};
pub use control::sbc::{Sbc, SbcGains, SbcLaws};
pub use control::se3::{Se3, Se3Gains};
pub use control::surface::SurfaceGains;
pub use control::tracking::AxisError;
pub use mixer::Mixer;
pub use model::actuator::{Actuation, Actuator};
pub use model::disturbance::{Constant, Disturbance, NoDisturbance, PaperSinusoids, Step};
pub use model::faults::{Fault, Faults};
pub use model::plant::Plant;
pub use model::rng::Pcg32;
pub use model::trajectory::{Circle, CircleYaw, Helix, Hover, Lemniscate, Trajectory};
pub use model::wind::{Dryden, Gust, Wind};
pub use params::{Coeffs, Params};
pub use real::Real;
pub use registry::{AnyController, ControllerKind, ControllerTask, OwnGainError, Tuning};
pub use state::{Lumped, Reference, State};

/// The README's Rust quick start, compiled and run as a doctest so that it
/// cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

/// Single-precision proposed controller, as flown on a microcontroller.
pub type ProposedController32 = ProposedController<f32>;
/// Double-precision proposed controller, as used by the simulator.
pub type ProposedController64 = ProposedController<f64>;
/// Single-precision standard backstepping controller.
pub type Sbc32 = Sbc<f32>;
/// Double-precision standard backstepping controller.
pub type Sbc64 = Sbc<f64>;
/// Single-precision backstepping sliding-mode controller.
pub type Bsmc32 = Bsmc<f32>;
/// Double-precision backstepping sliding-mode controller.
pub type Bsmc64 = Bsmc<f64>;
/// Single-precision adaptive sliding-mode controller.
pub type Asmc32 = Asmc<f32>;
/// Double-precision adaptive sliding-mode controller.
pub type Asmc64 = Asmc<f64>;
/// Single-precision state.
pub type State32 = State<f32>;
/// Double-precision state.
pub type State64 = State<f64>;
/// Single-precision physical parameters.
pub type Params32 = Params<f32>;
/// Double-precision physical parameters.
pub type Params64 = Params<f64>;
