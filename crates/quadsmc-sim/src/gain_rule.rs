//! How the comparison chooses the baselines' gains: from PC's, by one rule
//! applied to every scenario alike. The rule is the core's
//! ([`quadsmc_core::control::gain_matching`], where its reasoning and its
//! tests are), so that the C ABI (`quadsmc-ffi`) builds the baselines
//! exactly as the simulator does; it is re-exported here, where the
//! comparison is designed.

pub use quadsmc_core::control::gain_matching::{asmc, bsmc, sbc};
