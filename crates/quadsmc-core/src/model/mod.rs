//! The models a simulator needs around a controller: the paper's plant, a
//! rigid-body plant with rotors and motor lag, vehicle presets,
//! the actuator models, the RK4 integrator, trajectories, disturbances,
//! wind and turbulence (with their random numbers) and actuator faults.

pub mod actuator;
pub mod disturbance;
pub mod faults;
pub mod integrator;
pub mod plant;
pub mod rigid_body;
pub mod rng;
pub mod trajectory;
pub mod vehicle;
pub mod wind;
