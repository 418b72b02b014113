//! How the baselines' gains follow from PC's: one rule, applied by the
//! registry ([`crate::AnyController::new`]) wherever a controller is built
//! (simulator, Python, C ABI), so that a controller built from the same PC
//! gains is the same controller everywhere.
//!
//! - SBC and BSMC: k1 = λ and k2 = c on each channel (every controller
//!   shares the command filter of its [`crate::CascadeOptions`]). PC's
//!   nominal error dynamics are (s + λ)(s + c); SBC's are
//!   s² + (k1 + k2)s + (1 + k1·k2), whose roots are −λ and −c moved by the
//!   backstepping cross term −z1, by about 1/(c − λ) when |c − λ| > 2
//!   (φ: −10.2, −14.8 instead of −10, −15; x: −1.05, −19.95 instead of
//!   −1, −20) and to −10 ± 1i for ψ, where c = λ. BSMC adds its own
//!   switching gains k_s ([`BsmcGains::paper`]'s k_s = 1.5 unless the
//!   caller says otherwise).
//! - ASMC: the same c and λ (so its nominal error dynamics
//!   are PC's); k̂ plays the part of PC's |Δ̂|, so it adapts at PC's
//!   disturbance rates (γ_k = β for attitude, η3 for position) inside PC's
//!   disturbance box [0, Δ_max].
//!
//! With Table 3's gains ([`PcGains::paper`]) the rule gives the core's
//! default gains of each baseline (a test checks it).

use nalgebra::Vector3;

use crate::control::asmc::AsmcGains;
use crate::control::bsmc::{BsmcGains, SwitchingGains};
use crate::control::pc::{PcBounds, PcGains};
use crate::control::sbc::SbcGains;
use crate::real::Real;

/// SBC's gains matched to PC's.
pub fn sbc<T: Real>(pc: &PcGains<T>) -> SbcGains<T> {
    let s = &pc.surfaces;
    SbcGains {
        k1_att: s.lambda_att,
        k2_att: s.c_att,
        k1_pos: s.lambda_pos,
        k2_pos: s.c_pos,
    }
}

/// BSMC's gains: SBC's matched gains and the switching gains k_s.
pub fn bsmc<T: Real>(pc: &PcGains<T>, switching: SwitchingGains<T>) -> BsmcGains<T> {
    BsmcGains {
        backstepping: sbc(pc),
        switching,
    }
}

/// ASMC's gains matched to PC's gains and estimate boxes.
pub fn asmc<T: Real>(pc: &PcGains<T>, bounds: &PcBounds<T>) -> AsmcGains<T> {
    AsmcGains {
        surfaces: pc.surfaces,
        gamma_att: pc.beta,
        gamma_pos: Vector3::repeat(pc.eta.z),
        k_max_att: bounds.delta_att_max,
        k_max_pos: Vector3::repeat(bounds.delta_pos_max),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::model::vehicle::Vehicle;
    use crate::tuning::scaling::Scaling;

    #[test]
    fn the_rule_on_table_3_gives_the_core_defaults() {
        let pc = PcGains::<f64>::paper();
        assert_eq!(sbc(&pc), SbcGains::paper());
        assert_eq!(bsmc(&pc, SwitchingGains::paper()), BsmcGains::paper());
        assert_eq!(asmc(&pc, &PcBounds::default()), AsmcGains::paper());
        // The same in the firmware's precision.
        let pc = PcGains::<f32>::paper();
        assert_eq!(sbc(&pc), SbcGains::paper());
        assert_eq!(asmc(&pc, &PcBounds::default()), AsmcGains::paper());
    }

    /// Scaling PC's gains and then matching the baselines to them gives
    /// the baselines' own gains scaled: the two rules commute.
    #[test]
    fn matching_commutes_with_the_vehicle_gain_rule() {
        for vehicle in [Vehicle::<f64>::crazyflie(), Vehicle::x500()] {
            let scaling = Scaling::new(&vehicle, 100.0, 500.0).unwrap();
            let pc = scaling.pc_gains(&PcGains::paper());
            let bounds = scaling.pc_bounds(&PcBounds::default());
            let k_s = scaling.switching_gains(&SwitchingGains::paper());
            assert_eq!(sbc(&pc), scaling.sbc_gains(&SbcGains::paper()));
            assert_eq!(bsmc(&pc, k_s), scaling.bsmc_gains(&BsmcGains::paper()));
            let (a, b) = (asmc(&pc, &bounds), scaling.asmc_gains(&AsmcGains::paper()));
            // β·r_b·σ² against γ_k·r_b·σ²: the same product in another order.
            for (x, y) in a.gamma_att.iter().zip(b.gamma_att.iter()) {
                assert!((x - y).abs() <= 1e-15 * y.abs());
            }
            assert_eq!(
                AsmcGains {
                    gamma_att: b.gamma_att,
                    ..a
                },
                b
            );
        }
    }

    #[test]
    fn a_change_of_pc_gains_moves_every_baseline() {
        let mut pc = PcGains::<f64>::paper();
        pc.surfaces.c_pos.y = 25.0;
        pc.beta.x = 4.0;
        assert_eq!(sbc(&pc).k2_pos.y, 25.0);
        let k_s = SwitchingGains::paper();
        assert_eq!(bsmc(&pc, k_s).backstepping.k2_pos.y, 25.0);
        assert_eq!(asmc(&pc, &PcBounds::default()).gamma_att.x, 4.0);
    }
}
