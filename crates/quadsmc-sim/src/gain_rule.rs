//! How the comparison chooses the baselines' gains: from PC's, by one rule
//! applied to every scenario alike (an experiment-design choice, so it
//! lives here, not in the controllers).
//!
//! - SBC and BSMC: k1 = λ and k2 = c on each channel, and PC's command
//!   filter. PC's nominal error dynamics are (s + λ)(s + c); SBC's are
//!   s² + (k1 + k2)s + (1 + k1·k2), whose roots are −λ and −c moved by the
//!   backstepping cross term −z1, by about 1/(c − λ) when |c − λ| > 2
//!   (φ: −10.2, −14.8 instead of −10, −15; x: −1.05, −19.95 instead of
//!   −1, −20) and to −10 ± 1i for ψ, where c = λ. BSMC adds its own
//!   switching gains ([`BsmcGains::paper`]'s k_s = 1.5).
//! - ASMC: the same c, λ and command filter (so its nominal error dynamics
//!   are PC's); k̂ plays the part of PC's |Δ̂|, so it adapts at PC's
//!   disturbance rates (γ_k = β for attitude, η3 for position) inside PC's
//!   disturbance box [0, Δ_max], with PC's adaptation options.
//!
//! With Table 3's gains ([`PcGains::paper`]) the rule gives the core's
//! default gains of each baseline (a test checks it).

use nalgebra::Vector3;
use quadsmc_core::{AsmcGains, BsmcGains, PcBounds, PcGains, SbcGains};

/// SBC's gains matched to PC's.
pub fn sbc(pc: &PcGains<f64>) -> SbcGains<f64> {
    SbcGains {
        k1_att: pc.lambda_att,
        k2_att: pc.c_att,
        k1_pos: pc.lambda_pos,
        k2_pos: pc.c_pos,
        filter_omega: pc.filter_omega,
    }
}

/// BSMC's gains: SBC's matched gains and the default switching gains.
pub fn bsmc(pc: &PcGains<f64>) -> BsmcGains<f64> {
    BsmcGains {
        backstepping: sbc(pc),
        ..BsmcGains::paper()
    }
}

/// ASMC's gains matched to PC's gains and estimate boxes.
pub fn asmc(pc: &PcGains<f64>, bounds: &PcBounds<f64>) -> AsmcGains<f64> {
    AsmcGains {
        c_att: pc.c_att,
        c_pos: pc.c_pos,
        lambda_att: pc.lambda_att,
        lambda_pos: pc.lambda_pos,
        gamma_att: pc.beta,
        gamma_pos: Vector3::repeat(pc.eta.z),
        k_max_att: Vector3::repeat(bounds.delta_att_max),
        k_max_pos: Vector3::repeat(bounds.delta_pos_max),
        filter_omega: pc.filter_omega,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_on_table_3_gives_the_core_defaults() {
        let pc = PcGains::paper();
        assert_eq!(sbc(&pc), SbcGains::paper());
        assert_eq!(bsmc(&pc), BsmcGains::paper());
        assert_eq!(asmc(&pc, &PcBounds::default()), AsmcGains::paper());
    }

    #[test]
    fn a_change_of_pc_gains_moves_every_baseline() {
        let mut pc = PcGains::paper();
        pc.c_pos.y = 25.0;
        pc.beta.x = 4.0;
        assert_eq!(sbc(&pc).k2_pos.y, 25.0);
        assert_eq!(bsmc(&pc).backstepping.k2_pos.y, 25.0);
        assert_eq!(asmc(&pc, &PcBounds::default()).gamma_att.x, 4.0);
    }
}
