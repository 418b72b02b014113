//! The controllers and what they need: the [`controller::Controller`]
//! contract and its [`measurement::Measurement`], the shared
//! [`cascade::Cascade`], the attitude command and its limits, the command
//! filter, the adaptation options, the allocation to a rotor frame, and
//! the four controllers of the paper (PC, SBC, BSMC, ASMC) as sets of
//! per-axis laws, the geometric tracking controller on SE(3) with its
//! rotations, and PX4's multicopter cascade ([`px4`]) with its own loops.
//! This is what firmware links; it depends on nothing in [`crate::model`].

pub mod adaptation;
pub mod allocation;
pub mod asmc;
pub mod attitude_command;
pub mod backstepping;
pub mod bsmc;
pub mod cascade;
pub mod command_filter;
pub mod controller;
pub mod inputs;
pub mod measurement;
pub mod nominal;
pub mod pc;
pub mod px4;
pub mod rotation;
pub mod sbc;
pub mod se3;
pub mod surface;
pub mod tracking;
