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
//! Where each equation of the paper lives:
//!
//! | paper | code |
//! |---|---|
//! | restructured model φ̈ … z̈, aᵢ, bᵢ | [`plant::Plant::derivative`], [`params::Coeffs`] |
//! | uₓ, u_y from u1 and attitude | [`plant::lateral_forces`] |
//! | Ω = Ω1 − Ω2 + Ω3 − Ω4 | [`mixer::residual`] |
//! | s_φ, u2, d̂̇1..d̂̇4, Δ̂̇1 | [`pc::AttitudeChannel`] |
//! | s_z, u1 (uₓ, u_y), μ̂̇, â̇11, Δ̂̇6 | [`pc::PositionChannel`] |
//! | φd, θd | [`attitude_command`] |
//! | SBC: z1, α, z2, ż2 = −z1 − k2·z2 | [`sbc::Sbc`] |
//! | BSMC: SBC − k_s·sign(z2) | [`bsmc::Bsmc`] |
//! | ASMC: s, −c·s − k̂·sign(s), k̂̇ = γ_k·\|s\| | [`asmc::Asmc`] |
//! | σ-modification θ̂̇ = ρ − σ(θ̂ − θ̂₀), dead zone \|s\| < δ (not in the paper) | [`adaptation`] |
//! | helix x_d, y_d, z_d, ψ_d | [`trajectory::Helix`] |
//! | Δ1..3 = cos(0.5t+0.1), Δ4..6 = sin(t+0.1) | [`disturbance::PaperSinusoids`] |
#![no_std]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("quadsmc-core needs float math: enable the `std` (default) or the `libm` feature");

#[cfg(feature = "std")]
extern crate std;

pub mod adaptation;
pub mod asmc;
pub mod attitude_command;
mod axes;
pub mod bsmc;
pub mod command_filter;
pub mod controller;
pub mod disturbance;
pub mod faults;
pub mod integrator;
pub mod math;
pub mod mixer;
mod nominal;
pub mod params;
pub mod pc;
pub mod plant;
pub mod sbc;
pub mod select;
pub mod state;
pub mod trajectory;
pub mod wind;

pub use adaptation::Leakage;
pub use asmc::{Asmc, AsmcGains};
pub use attitude_command::Limits;
pub use bsmc::{Bsmc, BsmcGains};
pub use controller::{ControlOutput, Controller, LimitFlags, MAX_ESTIMATES};
pub use disturbance::{Constant, Disturbance, NoDisturbance, PaperSinusoids, Step};
pub use faults::{Fault, Faults};
pub use mixer::{Actuation, Actuator, Mixer};
pub use params::{Coeffs, ParamError, Params};
pub use pc::{PcBounds, PcGains, PcMode, ProposedController};
pub use plant::Plant;
pub use sbc::{Sbc, SbcGains};
pub use state::{Lumped, Reference, State};
pub use trajectory::{Helix, Hover, Trajectory};
pub use wind::{Dryden, Gust, Pcg32, Wind};

/// The scalar bound every type of the crate is generic over: f32 or f64
/// (the elementary functions come from [`math::Elementary`], f32-native for
/// f32).
pub trait Real: nalgebra::RealField + Copy + math::Elementary {}
impl<T: nalgebra::RealField + Copy + math::Elementary> Real for T {}

/// A literal of the paper (written in f64) in the working precision `T`.
#[inline(always)]
pub(crate) fn lit<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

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
