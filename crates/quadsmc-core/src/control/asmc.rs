//! The adaptive sliding-mode controller (ASMC), the paper's third baseline:
//! PC's surfaces and nominal equivalent control with a switching term whose
//! gain adapts online; no parameter and no disturbance estimation.
//!
//! The switch is sign(s) exactly (no boundary layer). Like PC, each
//! adaptive gain is projected into a box and pauses while its axis' output
//! is saturated.

use nalgebra::Vector3;

use crate::config::{ConfigError, Field, Fields, Section, Sign};
use crate::control::adaptation::AdaptStep;
use crate::control::cascade::{
    AttitudeLaw, Cascade, CascadeOptions, Demand, Laws, Mode, PositionLaw,
};
use crate::control::controller::Estimates;
use crate::control::nominal::{
    position_drag, switched_demand, switched_input, AttitudeModel, Design,
};
use crate::control::surface::SurfaceGains;
use crate::control::tracking::AxisError;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;

/// Gains of ASMC. The defaults equal PC's (Table 3's c, our λ, the
/// disturbance rates and boxes), as the gain-matching rule
/// ([`crate::tuning::matching`]) sets them.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AsmcGains<T: Real> {
    /// c and λ of every channel, PC's ([`SurfaceGains::paper`]).
    pub surfaces: SurfaceGains<T>,
    /// [γ_k,φ, γ_k,θ, γ_k,ψ] ≥ 0, rates of k̂̇ = γ_k·|s| (N per rad for
    /// roll and pitch, N·m per rad for yaw); default [10, 10, 12].
    pub gamma_att: Vector3<T>,
    /// [γ_k,x, γ_k,y, γ_k,z] ≥ 0 (1/s²); default 3.
    pub gamma_pos: Vector3<T>,
    /// Ceiling ≥ 0 of k̂_φ, k̂_θ, k̂_ψ (N, N, N·m); default 5.
    pub k_max_att: Vector3<T>,
    /// Ceiling ≥ 0 of k̂_x, k̂_y, k̂_z (m/s²); default 5.
    pub k_max_pos: Vector3<T>,
}

impl<T: Real> AsmcGains<T> {
    /// The defaults above.
    pub fn paper() -> Self {
        Self {
            surfaces: SurfaceGains::paper(),
            gamma_att: Vector3::new(lit(10.0), lit(10.0), lit(12.0)),
            gamma_pos: Vector3::repeat(lit(3.0)),
            k_max_att: Vector3::repeat(lit(5.0)),
            k_max_pos: Vector3::repeat(lit(5.0)),
        }
    }

    /// Checks that c and λ are finite and > 0 and that the rates and
    /// ceilings are finite and ≥ 0.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        self.check()
    }
}

impl<T: Real> Fields<T> for AsmcGains<T> {
    const SECTION: Section = Section::Gains;

    /// c and λ (> 0), then the rates and ceilings (≥ 0).
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        self.surfaces.visit(f);
        f(Field::vector(
            "gamma_att",
            Sign::NonNegative,
            &mut self.gamma_att,
        ));
        f(Field::vector(
            "gamma_pos",
            Sign::NonNegative,
            &mut self.gamma_pos,
        ));
        f(Field::vector(
            "k_max_att",
            Sign::NonNegative,
            &mut self.k_max_att,
        ));
        f(Field::vector(
            "k_max_pos",
            Sign::NonNegative,
            &mut self.k_max_pos,
        ));
    }
}

impl<T: Real> Default for AsmcGains<T> {
    fn default() -> Self {
        Self::paper()
    }
}

/// Names of ASMC's estimates, in the order of [`Laws::estimates`].
pub const ESTIMATE_NAMES: [&str; 6] = [
    "k_x_hat",
    "k_y_hat",
    "k_z_hat",
    "k_phi_hat",
    "k_theta_hat",
    "k_psi_hat",
];

/// The adaptive switching gain of one axis:
///
/// ```text
/// k̂̇ = γ_k·|s|,  k̂ ∈ [0, k_max],  k̂(0) = 0
/// ```
///
/// one Euler step with the leakage (toward k̂₀ = 0) and dead zone of
/// `step`; an axis whose output was saturated, or whose |s| is inside the
/// dead zone, keeps its k̂.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwitchGain<T: Real> {
    /// k̂.
    pub k_hat: T,
    /// γ_k.
    pub gamma: T,
    /// k_max.
    pub k_max: T,
}

impl<T: Real> SwitchGain<T> {
    #[inline(always)]
    fn adapt<const LEAKY: bool>(&mut self, s: T, saturated: bool, step: &AdaptStep<T, LEAKY>) {
        if saturated || !step.active(s) {
            return;
        }
        let k = step.advance(self.k_hat, self.gamma * s.abs(), T::zero());
        self.k_hat = select::clamp(k, T::zero(), self.k_max);
    }
}

/// An ASMC position axis:
///
/// ```text
/// s  = ė + λ·e
/// uₓ = m·(ẍ_d − λ·ė − c·s + a9·ẋ − k̂ₓ·sign(s))
/// ```
///
/// (u_z carries + m·g).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AsmcPosition<T: Real> {
    /// λ (1/s).
    pub lambda: T,
    /// c (1/s).
    pub c: T,
    /// a9, a10 or a11 of the controller's model (1/s).
    pub drag: T,
    /// The adaptive switching gain (m/s²).
    pub switch: SwitchGain<T>,
}

impl<T: Real> PositionLaw<T> for AsmcPosition<T> {
    #[inline(always)]
    fn demand<const LEAKY: bool>(
        &mut self,
        e: &AxisError<T>,
        _step: &AdaptStep<T, LEAKY>,
    ) -> Demand<T> {
        let k_hat = self.switch.k_hat;
        switched_demand(
            e,
            self.lambda,
            self.c,
            self.drag,
            k_hat,
            Design::SlidingMode,
        )
    }

    #[inline(always)]
    fn adapt<const LEAKY: bool>(
        &mut self,
        _e: &AxisError<T>,
        s: T,
        saturated: bool,
        step: &AdaptStep<T, LEAKY>,
    ) {
        self.switch.adapt(s, saturated, step);
    }

    fn reset(&mut self) {
        self.switch.k_hat = T::zero();
    }
}

/// An ASMC attitude axis:
///
/// ```text
/// s = ė + λ·e
/// u = (q̈_d − λ·ė − c·s − w·r)/b − k̂·sign(s)
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AsmcAttitude<T: Real> {
    /// λ (1/s).
    pub lambda: T,
    /// c (1/s).
    pub c: T,
    /// The axis' nominal model.
    pub model: AttitudeModel<T>,
    /// The adaptive switching gain (N, N, N·m).
    pub switch: SwitchGain<T>,
}

impl<T: Real> AttitudeLaw<T> for AsmcAttitude<T> {
    #[inline(always)]
    fn input(&self, e: &AxisError<T>, r: &Vector3<T>) -> Demand<T> {
        let (k_hat, model) = (self.switch.k_hat, &self.model);
        switched_input(e, r, self.lambda, self.c, model, k_hat, Design::SlidingMode)
    }

    #[inline(always)]
    fn adapt<const LEAKY: bool>(
        &mut self,
        _e: &AxisError<T>,
        _r: &Vector3<T>,
        s: T,
        saturated: bool,
        step: &AdaptStep<T, LEAKY>,
    ) {
        self.switch.adapt(s, saturated, step);
    }

    fn reset(&mut self) {
        self.switch.k_hat = T::zero();
    }
}

/// ASMC's laws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AsmcLaws<T: Real> {
    /// The gains.
    pub gains: AsmcGains<T>,
}

impl<T: Real> Laws<T> for AsmcLaws<T> {
    type Position = AsmcPosition<T>;
    type Attitude = AsmcAttitude<T>;
    const ADAPTS: bool = true;

    fn estimate_names(&self) -> &'static [&'static str] {
        &ESTIMATE_NAMES
    }

    fn estimates(&self, pos: &[AsmcPosition<T>; 3], att: &[AsmcAttitude<T>; 3]) -> Estimates<T> {
        let [x, y, z] = pos.map(|a| a.switch.k_hat);
        let [phi, theta, psi] = att.map(|a| a.switch.k_hat);
        Estimates::from_array([x, y, z, phi, theta, psi])
    }
}

/// The adaptive sliding-mode controller. On every channel q, with the
/// nominal model q̈ = f + b·u: the laws of [`AsmcPosition`] and
/// [`AsmcAttitude`] with the gain of [`SwitchGain`], optionally with
/// leakage k̂̇ = γ_k·|s| − σ·k̂ and a dead zone |s| < δ
/// ([`crate::AdaptationOptions`]).
///
/// PC's law at its initial estimates, with k̂·sign(s) in place of Δ̂.
/// With ṡ = −c·s + b(Δ − k̂·sign(s)) and any k* ≥ |Δ|,
/// V = ½s² + (b/2γ_k)(k̂ − k*)² gives V̇ = −c·s² + b(s·Δ − k*·|s|) ≤ −c·s²
/// (b = b1..b3 for attitude, 1 for position). k̂ only grows: in discrete
/// time s never stays at 0, so k̂ creeps up to k_max (the known drawback
/// of this adaptation law).
pub type Asmc<T> = Cascade<T, AsmcLaws<T>>;

impl<T: Real> Cascade<T, AsmcLaws<T>> {
    /// ASMC for the controller's model `params` (which may differ from the
    /// plant's), with every k̂ = 0; checks the parameters, gains and
    /// options (its adaptation options among them). It runs the robust
    /// command (`options.mode` is not read, as for [`crate::Sbc`]).
    ///
    /// ```
    /// use quadsmc_core::{AdaptationOptions, Asmc, AsmcGains, CascadeOptions, Leakage, Params};
    ///
    /// let p = Params::<f64>::paper();
    /// let leaky = CascadeOptions {
    ///     adaptation: AdaptationOptions { leakage: Leakage::Sigma(0.05), dead_zone: 0.0 },
    ///     ..CascadeOptions::for_params(&p)
    /// };
    /// assert!(Asmc::new(&p, AsmcGains::paper(), leaky).is_ok());
    /// ```
    pub fn new(
        params: &Params<T>,
        gains: AsmcGains<T>,
        options: CascadeOptions<T>,
    ) -> Result<Self, ConfigError<T>> {
        gains.validate()?;
        let g = &gains;
        let switch = |gamma, k_max| SwitchGain {
            k_hat: T::zero(),
            gamma,
            k_max,
        };
        let [dx, dy, dz] = position_drag(params);
        let p = |lambda, c, drag, gamma, k_max| AsmcPosition {
            lambda,
            c,
            drag,
            switch: switch(gamma, k_max),
        };
        let (l, c, gm, km) = (
            g.surfaces.lambda_pos,
            g.surfaces.c_pos,
            g.gamma_pos,
            g.k_max_pos,
        );
        let pos = [
            p(l.x, c.x, dx, gm.x, km.x),
            p(l.y, c.y, dy, gm.y, km.y),
            p(l.z, c.z, dz, gm.z, km.z),
        ];
        let [m_phi, m_theta, m_psi] = AttitudeModel::of(params);
        let a = |lambda, c, model, gamma, k_max| AsmcAttitude {
            lambda,
            c,
            model,
            switch: switch(gamma, k_max),
        };
        let (l, c, gm, km) = (
            g.surfaces.lambda_att,
            g.surfaces.c_att,
            g.gamma_att,
            g.k_max_att,
        );
        let att = [
            a(l.x, c.x, m_phi, gm.x, km.x),
            a(l.y, c.y, m_theta, gm.y, km.y),
            a(l.z, c.z, m_psi, gm.z, km.z),
        ];
        let options = CascadeOptions {
            mode: Mode::Robust,
            ..options
        };
        Cascade::from_laws(params, options, AsmcLaws { gains }, pos, att)
    }

    /// ASMC with the default gains and options.
    pub fn paper(params: &Params<T>) -> Result<Self, ConfigError<T>> {
        Self::new(
            params,
            AsmcGains::paper(),
            CascadeOptions::for_params(params),
        )
    }

    /// The gains.
    pub fn gains(&self) -> &AsmcGains<T> {
        &self.laws().gains
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::indexing_slicing)]
mod tests {
    use super::*;
    use crate::control::adaptation::AdaptationOptions;
    use crate::control::adaptation::Leakage;
    use crate::control::controller::{ControlOutput, Controller};
    use crate::control::measurement::Measurement;
    use crate::model::trajectory::{Hover, Trajectory};
    use crate::state::{Reference, State};

    fn asmc_with(leakage: Leakage<f64>, dead_zone: f64) -> Asmc<f64> {
        let params = Params::<f64>::paper();
        let options = CascadeOptions {
            adaptation: AdaptationOptions { leakage, dead_zone },
            ..CascadeOptions::for_params(&params)
        };
        Asmc::new(&params, AsmcGains::paper(), options).unwrap()
    }

    fn hover(state: &State<f64>) -> Reference<f64> {
        Hover {
            pos: state.pos,
            yaw: 0.0,
        }
        .reference(0.0)
    }

    /// One step of `asmc` on the exact measurement of `state`.
    fn step(
        asmc: &mut Asmc<f64>,
        state: &State<f64>,
        reference: &Reference<f64>,
        dt: f64,
    ) -> ControlOutput<f64> {
        asmc.step(&Measurement::from_state(state), reference, dt)
    }

    /// Sets k̂ of the position axes [x, y, z] and the attitude axes [φ, θ, ψ].
    fn set_k_hat(asmc: &mut Asmc<f64>, pos: Vector3<f64>, att: Vector3<f64>) {
        let (p, a) = asmc.laws_mut();
        for (axis, k) in p.iter_mut().zip(pos.iter()) {
            axis.switch.k_hat = *k;
        }
        for (axis, k) in a.iter_mut().zip(att.iter()) {
            axis.switch.k_hat = *k;
        }
    }

    #[test]
    fn sigma_modification_decays_k_hat_to_zero_at_rate_sigma() {
        let (sigma, dt) = (0.5, 1e-3);
        let mut asmc = asmc_with(Leakage::Sigma(sigma), 0.0);
        set_k_hat(
            &mut asmc,
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(0.5, 0.25, 4.0),
        );
        let start = asmc.estimates();
        assert_eq!(start.as_slice(), &[1.0, 2.0, 3.0, 0.5, 0.25, 4.0]);
        let state = State::zero();
        let reference = hover(&state);
        for k in 1..=2000 {
            let out = step(&mut asmc, &state, &reference, dt);
            assert_eq!(out.s_pos, Vector3::zeros());
            assert_eq!(out.s_att, Vector3::zeros());
            let decay = (-sigma * dt * k as f64).exp();
            for (now, k0) in asmc.estimates().as_slice().iter().zip(start.as_slice()) {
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
        set_k_hat(&mut frozen, Vector3::repeat(0.5), Vector3::zeros());
        let start = frozen.estimates();
        let mut plain = asmc_with(Leakage::None, 0.0);
        for _ in 0..100 {
            step(&mut frozen, &state, &reference, 1e-3);
            step(&mut plain, &state, &reference, 1e-3);
        }
        assert_eq!(frozen.estimates(), start);
        assert!(plain
            .estimates()
            .as_slice()
            .iter()
            .take(6)
            .any(|k| *k > 0.0));
    }

    #[test]
    fn options_off_give_the_default_controller_bit_for_bit() {
        let params = Params::<f64>::paper();
        let mut default = Asmc::paper(&params).unwrap();
        let mut off = asmc_with(Leakage::None, 0.0);
        let mut state = State::zero();
        state.pos = Vector3::new(0.5, -0.3, 0.2);
        for k in 0..2000 {
            let t = k as f64 * 1e-3;
            let reference = Reference {
                pos: Vector3::new(t.sin(), t.cos(), 0.1 * t),
                ..hover(&state)
            };
            let a = step(&mut default, &state, &reference, 1e-3);
            assert_eq!(a, step(&mut off, &state, &reference, 1e-3), "step {k}");
            state.pos += (reference.pos - state.pos) * 1e-3;
            state.att = a.attitude_ref;
        }
        assert_eq!(default.estimates(), off.estimates());
    }
}
