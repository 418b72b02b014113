//! The adaptive sliding-mode controller (ASMC), the paper's third baseline:
//! PC's surfaces and nominal equivalent control with a switching term whose
//! gain adapts online; no parameter and no disturbance estimation.
//!
//! The switch is sign(s) exactly (no boundary layer). Like PC, each
//! adaptive gain is projected into a box and pauses while its axis' output
//! is saturated.

use nalgebra::Vector3;

use crate::adaptation::{AdaptStep, Leakage, Prepared};
use crate::attitude_command::Limits;
use crate::controller::{inputs_usable, ControlOutput, Controller, MAX_ESTIMATES};
use crate::nominal::{CascadeGains, Design, LoopGains, NominalCascade};
use crate::params::Params;
use crate::pc::{PcBounds, PcGains};
use crate::select;
use crate::state::{Reference, State};
use crate::Real;

/// Gains of ASMC, matched to PC's (see [`AsmcGains::matched`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AsmcGains<T: Real> {
    /// [c_φ, c_θ, c_ψ] (1/s), rate of ṡ = −c·s; = Table 3's [15, 18, 10].
    pub c_att: Vector3<T>,
    /// [c_x, c_y, c_z] (1/s); = Table 3's [20, 40, 10].
    pub c_pos: Vector3<T>,
    /// [λ_φ, λ_θ, λ_ψ] (1/s), slope of s = ė + λ·e; = PC's 10.
    pub lambda_att: Vector3<T>,
    /// [λ_x, λ_y, λ_z] (1/s); = PC's 1.
    pub lambda_pos: Vector3<T>,
    /// [γ_k,φ, γ_k,θ, γ_k,ψ], rates of k̂̇ = γ_k·|s| (N per rad for roll
    /// and pitch, N·m per rad for yaw); = PC's β = [10, 10, 12].
    pub gamma_att: Vector3<T>,
    /// [γ_k,x, γ_k,y, γ_k,z] (1/s²); = PC's η3 = 3.
    pub gamma_pos: Vector3<T>,
    /// Ceiling of k̂_φ, k̂_θ, k̂_ψ (N, N, N·m); = PC's |Δ̂1..3| ≤ 5.
    pub k_max_att: Vector3<T>,
    /// Ceiling of k̂_x, k̂_y, k̂_z (m/s²); = PC's |Δ̂4..6| ≤ 5.
    pub k_max_pos: Vector3<T>,
    /// Natural frequency of the roll/pitch command filter (rad/s); = PC's 50.
    pub filter_omega: T,
    /// Leakage of every k̂ toward its initial 0: k̂̇ = γ_k·|s| − σ·k̂ (see
    /// [`crate::adaptation`]); = PC's, default [`Leakage::None`]. It cures
    /// the creep of k̂ to k_max: k̂ settles where γ_k·|s| = σ·k̂.
    #[cfg_attr(feature = "serde", serde(default))]
    pub leakage: Leakage<T>,
    /// Dead zone δ: k̂ of a channel stops while |s| < δ (rad/s for
    /// attitude, m/s for position); = PC's, 0 (the default) is off.
    #[cfg_attr(feature = "serde", serde(default = "crate::adaptation::zero"))]
    pub dead_zone: T,
}

impl<T: Real> AsmcGains<T> {
    /// The gains matched to PC's, the procedure every baseline follows:
    /// the same c, λ and command filter (so the nominal error dynamics are
    /// PC's, (s + λ)(s + c)); k̂ plays the part of PC's |Δ̂|, so it adapts
    /// at PC's disturbance rates (γ_k = β for attitude, η3 for position)
    /// inside PC's disturbance box [0, Δ_max].
    pub fn matched(pc: &PcGains<T>, bounds: &PcBounds<T>) -> Self {
        Self {
            c_att: pc.c_att,
            c_pos: pc.c_pos,
            lambda_att: pc.lambda_att,
            lambda_pos: pc.lambda_pos,
            gamma_att: pc.beta,
            gamma_pos: Vector3::repeat(pc.eta.z),
            k_max_att: Vector3::repeat(bounds.delta_att_max),
            k_max_pos: Vector3::repeat(bounds.delta_pos_max),
            filter_omega: pc.filter_omega,
            leakage: bounds.leakage,
            dead_zone: bounds.dead_zone,
        }
    }

    /// The gains matched to [`PcGains::paper`] and [`PcBounds::default`].
    pub fn paper() -> Self {
        Self::matched(&PcGains::paper(), &PcBounds::default())
    }
}

impl<T: Real> Default for AsmcGains<T> {
    fn default() -> Self {
        Self::paper()
    }
}

/// Names of ASMC's estimates, in the order of [`ControlOutput::estimates`].
pub const ESTIMATE_NAMES: [&str; 6] = [
    "k_x_hat",
    "k_y_hat",
    "k_z_hat",
    "k_phi_hat",
    "k_theta_hat",
    "k_psi_hat",
];

/// k̂̇ = γ_k·|s| for one loop, one Euler step with the leakage (toward
/// k̂₀ = 0) and dead zone of `step`, projected into [0, k_max]; an axis
/// whose output was saturated, or whose |s| is inside the dead zone, keeps
/// its k̂.
fn adapt<T: Real, const LEAKY: bool>(
    k_hat: &mut Vector3<T>,
    s: &Vector3<T>,
    gamma: &Vector3<T>,
    k_max: &Vector3<T>,
    frozen: [bool; 3],
    step: &AdaptStep<T, LEAKY>,
) {
    // Axis by axis rather than through a chain of `zip`s: in the criterion
    // bench's build LLVM left nalgebra's `Zip::next` out of line, a call
    // and about 80 instructions per axis (ASMC step 198 → 111 ns).
    let axis = |k: T, s: T, gamma: T, k_max: T, frozen: bool| {
        if frozen || !step.active(s) {
            return k;
        }
        select::clamp(
            step.advance(k, gamma * s.abs(), T::zero()),
            T::zero(),
            k_max,
        )
    };
    let [fx, fy, fz] = frozen;
    *k_hat = Vector3::new(
        axis(k_hat.x, s.x, gamma.x, k_max.x, fx),
        axis(k_hat.y, s.y, gamma.y, k_max.y, fy),
        axis(k_hat.z, s.z, gamma.z, k_max.z, fz),
    );
}

/// The adaptive sliding-mode controller. On every channel q, with the
/// nominal model q̈ = f + b·u:
///
/// ```text
/// s  = ė + λ·e
/// u  = (q̈_d − λ·ė − c·s − f)/b − k̂·sign(s)          (attitude)
/// uₓ = m·(ẍ_d − λ·ė − c·s + a9·ẋ − k̂ₓ·sign(s))      (position)
/// k̂̇ = γ_k·|s|,  k̂ ∈ [0, k_max],  k̂(0) = 0
/// ```
///
/// Optionally k̂̇ = γ_k·|s| − σ·k̂ and a dead zone |s| < δ
/// ([`AsmcGains::leakage`], [`AsmcGains::dead_zone`]).
///
/// (u_z carries + m·g): PC's law at its initial estimates, with k̂·sign(s)
/// in place of Δ̂. With ṡ = −c·s + b(Δ − k̂·sign(s)) and any k* ≥ |Δ|,
/// V = ½s² + (b/2γ_k)(k̂ − k*)² gives V̇ = −c·s² + b(s·Δ − k*·|s|) ≤ −c·s²
/// (b = b1..b3 for attitude, 1 for position). k̂ only grows: in discrete
/// time s never stays at 0, so k̂ creeps up to k_max (the known drawback
/// of this adaptation law).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Asmc<T: Real> {
    gains: AsmcGains<T>,
    cascade: NominalCascade<T>,
    /// [k̂_x, k̂_y, k̂_z] (m/s²).
    k_pos_hat: Vector3<T>,
    /// [k̂_φ, k̂_θ, k̂_ψ] (N, N, N·m).
    k_att_hat: Vector3<T>,
}

impl<T: Real> Asmc<T> {
    /// ASMC for the controller's model `params` (which may differ from the
    /// plant's), with every k̂ = 0.
    pub fn new(params: &Params<T>, gains: AsmcGains<T>, limits: Limits<T>) -> Self {
        Self {
            gains,
            cascade: NominalCascade::new(params, limits, gains.filter_omega),
            k_pos_hat: Vector3::zeros(),
            k_att_hat: Vector3::zeros(),
        }
    }

    /// ASMC with the matched gains and the default limits.
    pub fn paper(params: &Params<T>) -> Self {
        Self::new(params, AsmcGains::paper(), Limits::for_params(params))
    }

    /// The gains.
    pub fn gains(&self) -> &AsmcGains<T> {
        &self.gains
    }

    /// The output limits.
    pub fn limits(&self) -> &Limits<T> {
        self.cascade.limits()
    }

    /// The current estimates in the order of [`ESTIMATE_NAMES`], zero
    /// beyond them.
    pub fn estimates(&self) -> [T; MAX_ESTIMATES] {
        let (p, a) = (self.k_pos_hat, self.k_att_hat);
        let mut out = [T::zero(); MAX_ESTIMATES];
        if let Some(head) = out.first_chunk_mut() {
            *head = [p.x, p.y, p.z, a.x, a.y, a.z];
        }
        out
    }

    /// Both loops' k̂ after the step that gave `out`; `frozen` holds the
    /// saturated axes (position, attitude).
    fn adapt_gains<const LEAKY: bool>(
        &mut self,
        out: &ControlOutput<T>,
        frozen: ([bool; 3], [bool; 3]),
        step: &AdaptStep<T, LEAKY>,
    ) {
        let g = &self.gains;
        adapt(
            &mut self.k_pos_hat,
            &out.s_pos,
            &g.gamma_pos,
            &g.k_max_pos,
            frozen.0,
            step,
        );
        adapt(
            &mut self.k_att_hat,
            &out.s_att,
            &g.gamma_att,
            &g.k_max_att,
            frozen.1,
            step,
        );
    }
}

impl<T: Real> Controller<T> for Asmc<T> {
    fn update(
        &mut self,
        _t: T,
        state: &State<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> ControlOutput<T> {
        if !inputs_usable(state, reference, dt) {
            return ControlOutput::safe(self.cascade.weight(), self.estimates());
        }
        let g = &self.gains;
        let gains = CascadeGains {
            pos: LoopGains {
                k1: g.lambda_pos,
                k2: g.c_pos,
                k_sw: self.k_pos_hat,
            },
            att: LoopGains {
                k1: g.lambda_att,
                k2: g.c_att,
                k_sw: self.k_att_hat,
            },
        };
        let step = self
            .cascade
            .step(state, reference, dt, Design::SlidingMode, &gains);
        let mut out = step.output;
        let torque = out.limits.torque;
        let frozen = (step.pos_saturated, torque);
        match Prepared::new(g.leakage, g.dead_zone, dt) {
            Prepared::Plain(adapt_step) => self.adapt_gains(&out, frozen, &adapt_step),
            Prepared::Leaky(adapt_step) => self.adapt_gains(&out, frozen, &adapt_step),
        }
        out.estimates = self.estimates();
        out.limits.adaptation_frozen = step.pos_saturated.contains(&true) || torque.contains(&true);
        out
    }

    fn reset(&mut self) {
        self.cascade.reset();
        self.k_pos_hat = Vector3::zeros();
        self.k_att_hat = Vector3::zeros();
    }

    fn estimate_names(&self) -> &'static [&'static str] {
        &ESTIMATE_NAMES
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::{Hover, Trajectory};

    fn asmc_with(leakage: Leakage<f64>, dead_zone: f64) -> Asmc<f64> {
        let params = Params::<f64>::paper();
        let gains = AsmcGains {
            leakage,
            dead_zone,
            ..AsmcGains::paper()
        };
        Asmc::new(&params, gains, Limits::for_params(&params))
    }

    fn hover(state: &State<f64>) -> Reference<f64> {
        Hover {
            pos: state.pos,
            yaw: 0.0,
        }
        .reference(0.0)
    }

    #[test]
    fn sigma_modification_decays_k_hat_to_zero_at_rate_sigma() {
        let (sigma, dt) = (0.5, 1e-3);
        let mut asmc = asmc_with(Leakage::Sigma(sigma), 0.0);
        asmc.k_pos_hat = Vector3::new(1.0, 2.0, 3.0);
        asmc.k_att_hat = Vector3::new(0.5, 0.25, 4.0);
        let start = asmc.estimates();
        let state = State::zero();
        let reference = hover(&state);
        for k in 1..=2000 {
            let out = asmc.update(0.0, &state, &reference, dt);
            assert_eq!(out.s_pos, Vector3::zeros());
            assert_eq!(out.s_att, Vector3::zeros());
            let decay = (-sigma * dt * k as f64).exp();
            for (now, k0) in out.estimates.iter().zip(start) {
                assert!((now - k0 * decay).abs() <= 1e-12 * (1.0 + k0), "{now}");
            }
        }
    }

    #[test]
    fn inside_the_dead_zone_k_hat_does_not_move() {
        let mut state = State::zero();
        let reference = hover(&state);
        state.pos = Vector3::new(0.2, -0.1, 0.3);
        state.rate = Vector3::new(0.1, 0.2, -0.3);
        let mut frozen = asmc_with(Leakage::Sigma(1.0), 1e3);
        frozen.k_pos_hat = Vector3::repeat(0.5);
        let start = frozen.estimates();
        let mut plain = asmc_with(Leakage::None, 0.0);
        for _ in 0..100 {
            frozen.update(0.0, &state, &reference, 1e-3);
            plain.update(0.0, &state, &reference, 1e-3);
        }
        assert_eq!(frozen.estimates(), start);
        assert!(plain.estimates().iter().take(6).any(|k| *k > 0.0));
    }

    #[test]
    fn options_off_give_the_default_controller_bit_for_bit() {
        let params = Params::<f64>::paper();
        let mut default = Asmc::paper(&params);
        let mut off = asmc_with(Leakage::None, 0.0);
        let mut state = State::zero();
        state.pos = Vector3::new(0.5, -0.3, 0.2);
        for k in 0..2000 {
            let t = k as f64 * 1e-3;
            let reference = Reference {
                pos: Vector3::new(t.sin(), t.cos(), 0.1 * t),
                ..hover(&state)
            };
            let a = default.update(t, &state, &reference, 1e-3);
            assert_eq!(a, off.update(t, &state, &reference, 1e-3), "step {k}");
            state.pos += (reference.pos - state.pos) * 1e-3;
            state.att = a.attitude_ref;
        }
    }
}
