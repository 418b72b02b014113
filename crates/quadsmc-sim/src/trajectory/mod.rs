//! The trajectories that need the heap or a solve at load, flown as
//! piecewise polynomials: minimum-snap segments through timed waypoints
//! ([`min_snap`](mod@min_snap)) and a trajectory read from a CSV file ([`recorded`]),
//! both evaluated by [`piecewise`]. The analytic ones (helix, hover,
//! circle, figure-eight) are the core's (`quadsmc_core::model::trajectory`).
//! docs/trajectories.md gives every kind's equations and keys.

pub mod min_snap;
pub mod piecewise;
pub mod recorded;

pub use min_snap::{min_snap, MinSnapError, Waypoint, MAX_WAYPOINTS};
pub use piecewise::Piecewise;

pub use recorded::{RecordedError, MAX_CSV_BYTES, MAX_CSV_ROWS};
