//! Where a controller's gains come from, above both [`crate::control`]
//! and [`crate::model`]: [`matching`], the rule that gives the baselines'
//! gains from PC's, and [`scaling`], the rule that gives every gain, box
//! and limit for a vehicle from the paper's by dynamic similarity.

pub mod bandwidth;
pub mod matching;
pub mod scaling;
