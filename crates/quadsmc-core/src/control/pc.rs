//! The proposed controller (PC): adaptive sliding mode with dual prediction
//! of parameters (d̂ᵢ, âᵢ, μ̂) and lumped disturbances (Δ̂ᵢ).
//!
//! Position loop → force demand (uₓ, u_y, u_z) → u1, φd, θd
//! ([`crate::control::attitude_command`]) → command filter (φd, φ̇d, φ̈d) → attitude loop →
//! u2, u3, u4.
//!
//! Two modes ([`Mode`]): `AsPrinted` runs the paper's formulas verbatim,
//! without any bound, so their failures can be seen; `Robust` (the default)
//! uses the exact inverse `θd = atan2(…)`, `u1 = ‖(uₓ, u_y, u_z)‖`, tilt,
//! thrust and torque limits, projection of every estimate into a box, and
//! pauses a channel's adaptation while its output is saturated.

use nalgebra::{Vector2, Vector3, Vector4};

use crate::config::{Check, ConfigError, Field, Fields, Section, Sign};
use crate::control::adaptation::AdaptStep;
use crate::control::cascade::{
    AttitudeLaw, Cascade, CascadeOptions, Demand, Laws, Mode, PositionLaw,
};
use crate::control::controller::{Estimates, MAX_ESTIMATES};
use crate::control::surface::SurfaceGains;
use crate::control::tracking::AxisError;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;

/// Gains of PC: the surfaces' c and λ ([`SurfaceGains`]) and the rates of
/// its estimates (Table 3's γ, β, η); the command filter's bandwidth,
/// which every controller shares, is [`CascadeOptions::filter_omega`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PcGains<T: Real> {
    /// c and λ of every channel.
    pub surfaces: SurfaceGains<T>,
    /// [γ1, γ2, γ3, γ4] = 2 (Table 3), the rates of d̂1..d̂4 (all three axes).
    pub gamma: Vector4<T>,
    /// [β1, β2, β3] = [10, 10, 12] (Table 3), the rates of Δ̂1..Δ̂3.
    pub beta: Vector3<T>,
    /// [η1, η2, η3] = 3 (Table 3), the rates of μ̂, â9..â11 and Δ̂4..Δ̂6.
    pub eta: Vector3<T>,
}

impl<T: Real> PcGains<T> {
    /// Table 3's gains with our λ.
    pub fn paper() -> Self {
        Self {
            surfaces: SurfaceGains::paper(),
            gamma: Vector4::repeat(lit(2.0)),
            beta: Vector3::new(lit(10.0), lit(10.0), lit(12.0)),
            eta: Vector3::repeat(lit(3.0)),
        }
    }

    /// Checks that every gain is finite and > 0.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        self.check()
    }
}

impl<T: Real> Fields<T> for PcGains<T> {
    const SECTION: Section = Section::Gains;

    /// The surfaces' c and λ, then γ, β, η: every gain > 0.
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        self.surfaces.visit(f);
        f(Field::vector("gamma", Sign::Positive, &mut self.gamma));
        f(Field::vector("beta", Sign::Positive, &mut self.beta));
        f(Field::vector("eta", Sign::Positive, &mut self.eta));
    }
}

impl<T: Real> Default for PcGains<T> {
    fn default() -> Self {
        Self::paper()
    }
}

/// The boxes the robust mode projects the estimates into. Parameter boxes
/// are centred on the nominal values of the controller's model.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PcBounds<T: Real> {
    /// d̂1..d̂3 of each axis stay within `nominal ± param_rel·(|nominal| + floor)`,
    /// param_rel ≥ 0: ±100 % of the model by default. The floor gives room
    /// to coefficients whose nominal value is 0 or tiny (a7, Jr/l) and is
    /// sized by what the term can add to the input: 0.01/b (b the axis'
    /// input gain) for d̂1 and d̂3, whose regressors are rates, and
    /// 0.01/(b·Ω_max) for the gyroscopic d̂2, whose regressor θ̇·Ω carries a
    /// rotor speed of up to Ω_max. A floor of 0.01/b on d̂2 let d̂2·θ̇·Ω
    /// reach 8·10³ N on the paper's run, the run's largest input, and made
    /// the flight depend on rounding (docs/reproduction.md).
    pub param_rel: T,
    /// d̂4 ≈ 1/b stays within [lo, hi]·(1/b_nominal) = [0.5, 2], 0 < lo < hi:
    /// it must keep its sign, or the input gain flips.
    pub d4_ratio: Vector2<T>,
    /// [|Δ̂1|, |Δ̂2|, |Δ̂3|] ≤ [5 N, 5 N, 5 N·m] (each ≥ 0): five times the
    /// paper's disturbance. One per axis, in the axis' input units, so a
    /// vehicle whose yaw authority is a small share of its roll authority
    /// (every real one) gets a box to match ([`crate::tuning::scaling`]).
    pub delta_att_max: Vector3<T>,
    /// |Δ̂4..6| ≤ 5 m/s² (≥ 0).
    pub delta_pos_max: T,
    /// â9..â11 ∈ [0, 1] 1/s (a_pos_max ≥ 0; nominal k/m = 0.006).
    pub a_pos_max: T,
    /// μ̂ ∈ [0, 2] 1/s (mu_max ≥ 0): μ̂̇ = η1·e² only grows, so it needs a
    /// ceiling.
    pub mu_max: T,
}

impl<T: Real> Default for PcBounds<T> {
    fn default() -> Self {
        Self {
            param_rel: T::one(),
            d4_ratio: Vector2::new(lit(0.5), lit(2.0)),
            delta_att_max: Vector3::repeat(lit(5.0)),
            delta_pos_max: lit(5.0),
            a_pos_max: T::one(),
            mu_max: lit(2.0),
        }
    }
}

impl<T: Real> PcBounds<T> {
    /// Checks that every bound is finite and ≥ 0, and 0 < `d4_ratio[0]` <
    /// `d4_ratio[1]`.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        self.check()?;
        Check(Section::Bounds).above(
            "d4_ratio",
            Some(1),
            self.d4_ratio.y,
            "d4_ratio[0]",
            self.d4_ratio.x,
        )
    }
}

impl<T: Real> Fields<T> for PcBounds<T> {
    const SECTION: Section = Section::Bounds;

    /// Every bound ≥ 0 but the d4 ratios, > 0 (and ordered: see
    /// [`PcBounds::validate`]).
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        f(Field::scalar(
            "param_rel",
            Sign::NonNegative,
            &mut self.param_rel,
        ));
        f(Field::vector(
            "d4_ratio",
            Sign::Positive,
            &mut self.d4_ratio,
        ));
        f(Field::vector(
            "delta_att_max",
            Sign::NonNegative,
            &mut self.delta_att_max,
        ));
        f(Field::scalar(
            "delta_pos_max",
            Sign::NonNegative,
            &mut self.delta_pos_max,
        ));
        f(Field::scalar(
            "a_pos_max",
            Sign::NonNegative,
            &mut self.a_pos_max,
        ));
        f(Field::scalar("mu_max", Sign::NonNegative, &mut self.mu_max));
    }
}

/// PC's estimates on one attitude axis, roll shown, pitch and yaw alike.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeChannel<T: Real> {
    /// [d̂1, d̂2, d̂3, d̂4] ≈ [a1/b1, a2/b1, a3/b1, 1/b1] for roll.
    pub d_hat: Vector4<T>,
    /// Δ̂ of the axis.
    pub delta_hat: T,
}

/// The projection box of one attitude axis.
#[derive(Clone, Copy, Debug, PartialEq)]
struct AxisBounds<T: Real> {
    lo: Vector4<T>,
    hi: Vector4<T>,
    delta_max: T,
}

/// One attitude axis of PC: roll shown, pitch and yaw alike.
///
/// ```text
/// s_φ = ė_φ + λ_φ·e_φ
/// u2  = −d̂1·θ̇ψ̇ + d̂2·θ̇Ω + d̂3·φ̇ − d̂4·(−φ̈d + λ_φ·ė_φ + c_φ·s_φ) − Δ̂1
/// ```
///
/// with regressors r = (r1, r2, r3) = (θ̇ψ̇, θ̇Ω, φ̇) for roll, (φ̇ψ̇, φ̇Ω, θ̇)
/// for pitch and (φ̇θ̇, 0, ψ̇) for yaw (yaw has no gyroscopic term, so its
/// d̂2 never moves), and the adaptation laws
///
/// ```text
/// d̂̇1 = γ1·s·r1,  d̂̇2 = −γ2·s·r2,  d̂̇3 = −γ3·s·r3,
/// d̂̇4 = γ4·s·(−φ̈d + λ·ė + c·s),  Δ̂̇ = β·s
/// ```
///
/// one Euler step with the leakage and dead zone of the step (relative to
/// the initial estimates, see [`crate::control::adaptation`]); in the
/// robust mode each estimate is then projected (clamped) into its box, and
/// nothing adapts while the input is held at its limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PcAttitude<T: Real> {
    /// The estimates.
    pub estimate: AttitudeChannel<T>,
    initial: AttitudeChannel<T>,
    lambda: T,
    c: T,
    gamma: Vector4<T>,
    beta: T,
    robust: bool,
    bounds: AxisBounds<T>,
}

impl<T: Real> PcAttitude<T> {
    /// w = −φ̈d + λ·ė + c·s, the term d̂4 multiplies.
    #[inline(always)]
    fn w(&self, e: &AxisError<T>, s: T) -> T {
        -e.acc_d + self.lambda * e.e_dot + self.c * s
    }
}

impl<T: Real> AttitudeLaw<T> for PcAttitude<T> {
    #[inline(always)]
    fn input(&self, e: &AxisError<T>, r: &Vector3<T>) -> Demand<T> {
        let s = e.e_dot + self.lambda * e.e;
        let w = self.w(e, s);
        let d = &self.estimate.d_hat;
        let u = -d.x * r.x + d.y * r.y + d.z * r.z - d.w * w - self.estimate.delta_hat;
        Demand { v: u, s }
    }

    #[inline(always)]
    fn adapt<const LEAKY: bool>(
        &mut self,
        e: &AxisError<T>,
        r: &Vector3<T>,
        s: T,
        saturated: bool,
        step: &AdaptStep<T, LEAKY>,
    ) {
        if saturated || !step.active(s) {
            return;
        }
        let g = &self.gamma;
        let rates = Vector4::new(
            g.x * s * r.x,
            -g.y * s * r.y,
            -g.z * s * r.z,
            g.w * s * self.w(e, s),
        );
        let (ch, init) = (&mut self.estimate, &self.initial);
        ch.d_hat = step.advance(ch.d_hat, rates, init.d_hat);
        ch.delta_hat = step.advance(ch.delta_hat, self.beta * s, init.delta_hat);
        if self.robust {
            let b = &self.bounds;
            ch.d_hat = select::clamp_each(&ch.d_hat, &b.lo, &b.hi);
            ch.delta_hat = select::clamp(ch.delta_hat, -b.delta_max, b.delta_max);
        }
    }

    fn reset(&mut self) {
        self.estimate = self.initial;
    }
}

/// PC's estimates on one position axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionChannel<T: Real> {
    /// â (a9, a10 or a11), the drag per unit mass.
    pub a_hat: T,
    /// μ̂, the adaptive slope.
    pub mu_hat: T,
    /// Δ̂ (Δ4, Δ5 or Δ6).
    pub delta_hat: T,
}

/// One position axis of PC: z shown, x and y alike (without g).
///
/// μ̂ enters as an adaptive slope of the surface — the paper defines the
/// virtual velocity ż_d^vir = −μ̂_z·e_z + ż_d but never uses it in u1; we
/// read the surface as s_z = ż − ż_d^vir + λ_z·e_z:
///
/// ```text
/// s_z = ė_z + (λ_z + μ̂_z)·e_z
/// u1·cosφcosθ = u_z = m·(â11·ż + g − Δ̂6 + z̈d − (λ_z + μ̂_z)·ė_z − μ̂̇_z·e_z − c_z·s_z)
/// uₓ = m·(â9·ẋ − Δ̂4 + ẍd − (λₓ + μ̂ₓ)·ėₓ − μ̂̇ₓ·eₓ − cₓ·sₓ)
/// ```
///
/// With μ̂ = 0 this is the paper's law; the μ̂̇·e term keeps ṡ = −c·s exact
/// while μ̂ moves. The adaptation laws
///
/// ```text
/// μ̂̇ = η1·e²,  â̇ = −η2·ẋ·s,  Δ̂̇ = η3·s
/// ```
///
/// step by Euler with the leakage and dead zone of the step: μ̂ before the
/// demand (its dead zone on the surface at the previous μ̂), â and Δ̂ after
/// the thrust command, paused while it limits the axis. In the robust mode
/// μ̂ ∈ [0, μ_max], â ∈ [0, a_max], |Δ̂| ≤ Δ_max.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PcPosition<T: Real> {
    /// The estimates.
    pub estimate: PositionChannel<T>,
    initial: PositionChannel<T>,
    lambda: T,
    c: T,
    /// [η1, η2, η3].
    eta: Vector3<T>,
    robust: bool,
    mu_max: T,
    a_max: T,
    delta_max: T,
}

impl<T: Real> PositionLaw<T> for PcPosition<T> {
    #[inline(always)]
    fn demand<const LEAKY: bool>(
        &mut self,
        x: &AxisError<T>,
        step: &AdaptStep<T, LEAKY>,
    ) -> Demand<T> {
        let (ch, init) = (&mut self.estimate, &self.initial);
        let s_prev = x.e_dot + (self.lambda + ch.mu_hat) * x.e;
        let mut mu = if step.active(s_prev) {
            step.advance(ch.mu_hat, self.eta.x * x.e * x.e, init.mu_hat)
        } else {
            ch.mu_hat
        };
        if self.robust {
            mu = select::clamp(mu, T::zero(), self.mu_max);
        }
        let mu_rate = step.rate(mu - ch.mu_hat);
        ch.mu_hat = mu;
        let slope = self.lambda + mu;
        let s = x.e_dot + slope * x.e;
        let v = ch.a_hat * x.rate - ch.delta_hat + x.acc_d
            - slope * x.e_dot
            - mu_rate * x.e
            - self.c * s;
        Demand { v, s }
    }

    #[inline(always)]
    fn adapt<const LEAKY: bool>(
        &mut self,
        x: &AxisError<T>,
        s: T,
        saturated: bool,
        step: &AdaptStep<T, LEAKY>,
    ) {
        // `saturated` is only ever set in the robust mode (the as-printed
        // command has no limits).
        if saturated || !step.active(s) {
            return;
        }
        let (ch, init) = (&mut self.estimate, &self.initial);
        ch.a_hat = step.advance(ch.a_hat, -(self.eta.y * x.rate * s), init.a_hat);
        ch.delta_hat = step.advance(ch.delta_hat, self.eta.z * s, init.delta_hat);
        if self.robust {
            ch.a_hat = select::clamp(ch.a_hat, T::zero(), self.a_max);
            ch.delta_hat = select::clamp(ch.delta_hat, -self.delta_max, self.delta_max);
        }
    }

    fn reset(&mut self) {
        self.estimate = self.initial;
    }
}

/// Names of PC's estimates, in the order of [`Laws::estimates`].
pub const ESTIMATE_NAMES: [&str; MAX_ESTIMATES] = [
    "d1_phi",
    "d2_phi",
    "d3_phi",
    "d4_phi",
    "d1_theta",
    "d2_theta",
    "d3_theta",
    "d4_theta",
    "d1_psi",
    "d2_psi",
    "d3_psi",
    "d4_psi",
    "delta1_hat",
    "delta2_hat",
    "delta3_hat",
    "delta4_hat",
    "delta5_hat",
    "delta6_hat",
    "a9_hat",
    "a10_hat",
    "a11_hat",
    "mu_x_hat",
    "mu_y_hat",
    "mu_z_hat",
];

/// PC's laws and what they were built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PcLaws<T: Real> {
    /// The gains.
    pub gains: PcGains<T>,
    /// The estimate boxes.
    pub bounds: PcBounds<T>,
    /// The mode.
    pub mode: Mode,
}

impl<T: Real> Laws<T> for PcLaws<T> {
    type Position = PcPosition<T>;
    type Attitude = PcAttitude<T>;
    const ADAPTS: bool = true;

    fn estimate_names(&self) -> &'static [&'static str] {
        &ESTIMATE_NAMES
    }

    fn estimates(&self, pos: &[PcPosition<T>; 3], att: &[PcAttitude<T>; 3]) -> Estimates<T> {
        let [roll, pitch, yaw] = att.map(|a| a.estimate);
        let [x, y, z] = pos.map(|p| p.estimate);
        let [a, b, c] = [roll.d_hat, pitch.d_hat, yaw.d_hat];
        Estimates::from_array([
            a.x,
            a.y,
            a.z,
            a.w,
            b.x,
            b.y,
            b.z,
            b.w,
            c.x,
            c.y,
            c.z,
            c.w,
            roll.delta_hat,
            pitch.delta_hat,
            yaw.delta_hat,
            x.delta_hat,
            y.delta_hat,
            z.delta_hat,
            x.a_hat,
            y.a_hat,
            z.a_hat,
            x.mu_hat,
            y.mu_hat,
            z.mu_hat,
        ])
    }
}

/// The proposed controller: the shared [`Cascade`] with PC's laws
/// ([`PcPosition`], [`PcAttitude`]). See the module documentation.
pub type ProposedController<T> = Cascade<T, PcLaws<T>>;

impl<T: Real> Cascade<T, PcLaws<T>> {
    /// PC for the controller's model `params` (which may differ from the
    /// plant's), checking the parameters, gains, bounds and the options
    /// (limits, filter, adaptation). Initial estimates come from that
    /// model: d̂ = (a/b, …, 1/b), â = k/m, Δ̂ = 0, μ̂ = 0.
    ///
    /// ```
    /// use quadsmc_core::{CascadeOptions, Params, PcBounds, PcGains, ProposedController};
    ///
    /// let p = Params::<f32>::paper();
    /// let options = CascadeOptions::for_params(&p);
    /// let pc = ProposedController::new(&p, PcGains::paper(), PcBounds::default(), options);
    /// assert!(pc.is_ok());
    /// let mut gains = PcGains::paper();
    /// gains.beta.z = f32::NAN;
    /// let err = ProposedController::new(&p, gains, PcBounds::default(), options).unwrap_err();
    /// assert_eq!(err.to_string(), "gains.beta[2] = NaN: must be finite");
    /// ```
    pub fn new(
        params: &Params<T>,
        gains: PcGains<T>,
        bounds: PcBounds<T>,
        options: CascadeOptions<T>,
    ) -> Result<Self, ConfigError<T>> {
        params.validate()?;
        gains.validate()?;
        bounds.validate()?;
        let mode = options.mode;
        let robust = mode == Mode::Robust;
        let c = params.coeffs();
        let channel = |a_couple: T, a_gyro: T, a_drag: T, b: T| AttitudeChannel {
            d_hat: Vector4::new(a_couple / b, a_gyro / b, a_drag / b, T::one() / b),
            delta_hat: T::zero(),
        };
        let box_of = |ch: &AttitudeChannel<T>, delta_max: T| {
            let inv_b = ch.d_hat.w;
            let scale = Vector4::new(T::one(), params.omega_max, T::one(), T::one());
            let floor = scale.map(|r| inv_b * lit(0.01) / r);
            let width = ch
                .d_hat
                .zip_map(&floor, |d, f| bounds.param_rel * (d.abs() + f));
            let mut lo = ch.d_hat - width;
            let mut hi = ch.d_hat + width;
            lo.w = inv_b * bounds.d4_ratio.x;
            hi.w = inv_b * bounds.d4_ratio.y;
            AxisBounds { lo, hi, delta_max }
        };
        let axis = |ch: AttitudeChannel<T>, lambda, c, beta, delta_max| PcAttitude {
            estimate: ch,
            initial: ch,
            lambda,
            c,
            gamma: gains.gamma,
            beta,
            robust,
            bounds: box_of(&ch, delta_max),
        };
        let (la, ca, be) = (gains.surfaces.lambda_att, gains.surfaces.c_att, gains.beta);
        let dm = bounds.delta_att_max;
        let att = [
            axis(channel(c.a1, c.a2, c.a3, c.b1), la.x, ca.x, be.x, dm.x),
            axis(channel(c.a4, c.a5, c.a6, c.b2), la.y, ca.y, be.y, dm.y),
            axis(channel(c.a7, T::zero(), c.a8, c.b3), la.z, ca.z, be.z, dm.z),
        ];
        let position = |a_hat, lambda, c| {
            let ch = PositionChannel {
                a_hat,
                mu_hat: T::zero(),
                delta_hat: T::zero(),
            };
            PcPosition {
                estimate: ch,
                initial: ch,
                lambda,
                c,
                eta: gains.eta,
                robust,
                mu_max: bounds.mu_max,
                a_max: bounds.a_pos_max,
                delta_max: bounds.delta_pos_max,
            }
        };
        let (lp, cp) = (gains.surfaces.lambda_pos, gains.surfaces.c_pos);
        let pos = [
            position(c.a9, lp.x, cp.x),
            position(c.a10, lp.y, cp.y),
            position(c.a11, lp.z, cp.z),
        ];
        let laws = PcLaws {
            gains,
            bounds,
            mode,
        };
        Cascade::from_laws(params, options, laws, pos, att)
    }

    /// PC with the paper's gains, default bounds, limits and options, in
    /// `mode`.
    pub fn paper(params: &Params<T>, mode: Mode) -> Result<Self, ConfigError<T>> {
        let options = CascadeOptions {
            mode,
            ..CascadeOptions::for_params(params)
        };
        Self::new(params, PcGains::paper(), PcBounds::default(), options)
    }

    /// The mode the controller runs in.
    pub fn mode(&self) -> Mode {
        self.laws().mode
    }

    /// The gains.
    pub fn gains(&self) -> &PcGains<T> {
        &self.laws().gains
    }

    /// The projection box `(lo, hi)` of each estimate, in the order of
    /// [`ESTIMATE_NAMES`]; the robust mode keeps every estimate inside.
    pub fn estimate_bounds(&self) -> [(T, T); MAX_ESTIMATES] {
        let [a, b, c] = self.attitude_laws().map(|axis| axis.bounds);
        let d = |ab: &AxisBounds<T>| {
            [
                (ab.lo.x, ab.hi.x),
                (ab.lo.y, ab.hi.y),
                (ab.lo.z, ab.hi.z),
                (ab.lo.w, ab.hi.w),
            ]
        };
        let [a1, a2, a3, a4] = d(&a);
        let [b1, b2, b3, b4] = d(&b);
        let [c1, c2, c3, c4] = d(&c);
        let bounds = &self.laws().bounds;
        let dm = bounds.delta_att_max;
        let [da1, da2, da3] = [dm.x, dm.y, dm.z].map(|d| (-d, d));
        let dp = (-bounds.delta_pos_max, bounds.delta_pos_max);
        let ap = (T::zero(), bounds.a_pos_max);
        let mu = (T::zero(), bounds.mu_max);
        [
            a1, a2, a3, a4, b1, b2, b3, b4, c1, c2, c3, c4, da1, da2, da3, dp, dp, dp, ap, ap, ap,
            mu, mu, mu,
        ]
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::indexing_slicing)]
mod tests {
    use super::*;
    use crate::control::adaptation::{AdaptationOptions, Leakage};
    use crate::control::controller::Controller;
    use crate::control::measurement::Measurement;
    use crate::model::trajectory::{Hover, Trajectory};
    use crate::state::{Reference, State};

    /// The roll axis alone: φ̈ = a1·qr − a2·qΩ − a3·p + b1(u2 + Δ1) with
    /// given q(t), r(t), Ω, Δ1 = 0, φd = 0.2·sin 2t, and estimates started
    /// away from the truth. Returns V_φ along the run and ∫c·s² dt.
    ///
    /// V is the paper's V_φ except for the Δ term, weighted b1/(2β) instead
    /// of 1/(2β): with the printed law Δ̂̇1 = β·s the cross term of 1/(2β)
    /// leaves (b1 − 1)·s·Δ̃ in V̇; with b1/(2β) it cancels and V̇ = −c·s².
    fn roll_lyapunov_run(dt: f64, seconds: f64) -> (f64, f64, f64) {
        let c = Params::<f64>::paper().coeffs();
        let truth = Vector4::new(c.a1 / c.b1, c.a2 / c.b1, c.a3 / c.b1, 1.0 / c.b1);
        let start = AttitudeChannel {
            d_hat: truth + Vector4::new(2.0, 0.5, 0.3, -2.0),
            delta_hat: 0.3,
        };
        let (lambda, c_phi, beta) = (10.0, 15.0, 10.0);
        let gamma = Vector4::repeat(2.0);
        // The roll law without projection (the box would clamp d̂2 here).
        let mut axis = PcAttitude {
            estimate: start,
            initial: start,
            lambda,
            c: c_phi,
            gamma,
            beta,
            robust: false,
            bounds: AxisBounds {
                lo: Vector4::repeat(f64::NEG_INFINITY),
                hi: Vector4::repeat(f64::INFINITY),
                delta_max: f64::INFINITY,
            },
        };
        let omega_r = 100.0;
        let lyapunov = |ch: &AttitudeChannel<f64>, s: f64| {
            let d = truth - ch.d_hat;
            let params: f64 = d
                .iter()
                .zip(gamma.iter())
                .map(|(e, g)| c.b1 / (2.0 * g) * e * e)
                .sum();
            0.5 * s * s + params + c.b1 / (2.0 * beta) * ch.delta_hat * ch.delta_hat
        };
        let (mut phi, mut p) = (0.1, 0.0);
        let steps = (seconds / dt).round() as usize;
        let mut v0 = None;
        let mut worst_rise = f64::NEG_INFINITY;
        let mut dissipated = 0.0;
        let mut v_prev = 0.0;
        for k in 0..=steps {
            let t = k as f64 * dt;
            let (q, r) = (0.3 * t.sin(), 0.2 * t.cos());
            let (phi_d, rate_d, acc_d) = (
                0.2 * (2.0 * t).sin(),
                0.4 * (2.0 * t).cos(),
                -0.8 * (2.0 * t).sin(),
            );
            let s = (p - rate_d) + lambda * (phi - phi_d);
            let v = lyapunov(&axis.estimate, s);
            match v0 {
                Some(_) => worst_rise = worst_rise.max(v - v_prev),
                None => v0 = Some(v),
            }
            v_prev = v;
            if k == steps {
                break;
            }
            let regressors = Vector3::new(q * r, q * omega_r, p);
            let error = AxisError {
                e: phi - phi_d,
                e_dot: p - rate_d,
                rate: p,
                acc_d,
            };
            let law = axis.input(&error, &regressors);
            assert_eq!(law.s, s);
            dissipated += c_phi * law.s * law.s * dt;
            let step = AdaptStep::plain(0.0, dt);
            axis.adapt(&error, &regressors, law.s, false, &step);
            // Plant with u held over the period, fine Euler sub-steps.
            let sub = 20;
            let h = dt / sub as f64;
            for i in 0..sub {
                let tau = t + i as f64 * h;
                let (q, r) = (0.3 * tau.sin(), 0.2 * tau.cos());
                let acc = c.a1 * q * r - c.a2 * q * omega_r - c.a3 * p + c.b1 * law.v;
                phi += p * h;
                p += acc * h;
            }
        }
        (v0.unwrap_or(0.0) - v_prev, dissipated, worst_rise)
    }

    #[test]
    fn roll_lyapunov_function_decreases_at_the_rate_c_s_squared() {
        let (drop, dissipated, worst_rise) = roll_lyapunov_run(1e-4, 5.0);
        assert!(drop > 0.0);
        // V(0) − V(T) = ∫ c·s² dt up to the discretisation (measured: 0.07 %).
        assert!(
            (drop - dissipated).abs() < 5e-3 * dissipated,
            "{drop} vs {dissipated}"
        );
        // Never rises by more than the O(dt²) of a step (measured: 2·10⁻¹⁰).
        assert!(worst_rise < 1e-8, "V rose by {worst_rise}");
    }

    /// At rest exactly on a hover reference every surface is 0 (the
    /// position offsets of Δ̂4, Δ̂5 are kept at 0 so that no tilt is
    /// demanded).
    fn at_rest() -> (State<f64>, Reference<f64>) {
        let state = State {
            pos: Vector3::new(1.0, -2.0, 3.0),
            ..State::zero()
        };
        let reference = Hover {
            pos: state.pos,
            yaw: 0.0,
        }
        .reference(0.0);
        (state, reference)
    }

    fn pc_with(leakage: Leakage<f64>, dead_zone: f64) -> ProposedController<f64> {
        let params = Params::<f64>::paper();
        let options = CascadeOptions {
            adaptation: AdaptationOptions { leakage, dead_zone },
            ..CascadeOptions::for_params(&params)
        };
        ProposedController::new(&params, PcGains::paper(), PcBounds::default(), options).unwrap()
    }

    /// One step of `pc` on the exact measurement of `state`.
    fn step(
        pc: &mut ProposedController<f64>,
        state: &State<f64>,
        reference: &Reference<f64>,
        dt: f64,
    ) -> crate::control::controller::ControlOutput<f64> {
        pc.step(&Measurement::from_state(state), reference, dt)
    }

    /// Moves every estimate except Δ̂4, Δ̂5 off its initial value, inside
    /// its box.
    fn offset_estimates(pc: &mut ProposedController<f64>) {
        let (pos, att) = pc.laws_mut();
        for axis in att.iter_mut() {
            let ch = &mut axis.estimate;
            ch.d_hat += ch.d_hat.map(|d| 0.3 * d.abs());
            ch.delta_hat = 0.2;
        }
        for axis in pos.iter_mut() {
            axis.estimate.a_hat += 0.05;
            axis.estimate.mu_hat = 0.4;
        }
        pos[2].estimate.delta_hat = -0.5;
    }

    #[test]
    fn sigma_modification_decays_every_estimate_to_its_initial_value_at_rate_sigma() {
        let sigma = 2.0;
        let dt = 1e-3;
        let mut pc = pc_with(Leakage::Sigma(sigma), 0.0);
        let initial = pc.estimates();
        offset_estimates(&mut pc);
        let start = pc.estimates();
        assert_ne!(start, initial);
        let (state, reference) = at_rest();
        for k in 1..=1500 {
            let out = step(&mut pc, &state, &reference, dt);
            assert_eq!(out.s_pos, Vector3::zeros());
            assert_eq!(out.s_att, Vector3::zeros());
            let decay = (-sigma * dt * k as f64).exp();
            let now = pc.estimates();
            assert_eq!(now.as_slice().len(), MAX_ESTIMATES);
            for ((now, x0), x_start) in now
                .as_slice()
                .iter()
                .zip(initial.as_slice())
                .zip(start.as_slice())
            {
                let expected = x0 + (x_start - x0) * decay;
                assert!(
                    (now - expected).abs() <= 1e-12 * (1.0 + x_start.abs()),
                    "step {k}: {now} vs {expected}"
                );
            }
        }
        // 1.5 s at σ = 2: e^{−3} ≈ 5 % of the offset is left.
        let left = (pc.position_laws()[2].estimate.delta_hat / -0.5).abs();
        assert!((left - (-3.0f64).exp()).abs() < 1e-12, "{left}");
    }

    #[test]
    fn without_leakage_estimates_hold_on_the_surface() {
        let mut pc = pc_with(Leakage::None, 0.0);
        offset_estimates(&mut pc);
        let start = pc.estimates();
        let (state, reference) = at_rest();
        for _ in 0..100 {
            step(&mut pc, &state, &reference, 1e-3);
        }
        assert_eq!(pc.estimates(), start);
    }

    /// Off the reference, at rest, tilted and spinning: every surface is
    /// non-zero but below 10³.
    fn off_reference() -> (State<f64>, Reference<f64>) {
        let (mut state, reference) = at_rest();
        state.pos += Vector3::new(0.3, -0.2, 0.1);
        state.vel = Vector3::new(0.1, 0.5, 0.4);
        state.att = Vector3::new(0.05, -0.04, 0.1);
        state.rate = Vector3::new(0.3, -0.2, 0.1);
        (state, reference)
    }

    #[test]
    fn inside_the_dead_zone_no_estimate_moves() {
        let (state, reference) = off_reference();
        let mut pc = pc_with(Leakage::Sigma(5.0), 1e3);
        offset_estimates(&mut pc);
        let start = pc.estimates();
        for _ in 0..200 {
            let out = step(&mut pc, &state, &reference, 1e-3);
            assert!(out
                .s_pos
                .iter()
                .chain(out.s_att.iter())
                .all(|s| s.abs() < 1e3));
        }
        assert_eq!(pc.estimates(), start);
        // Without the dead zone the same steps move them.
        let mut moving = pc_with(Leakage::None, 0.0);
        let before = moving.estimates();
        for _ in 0..200 {
            step(&mut moving, &state, &reference, 1e-3);
        }
        let moved = moving
            .estimates()
            .as_slice()
            .iter()
            .zip(before.as_slice())
            .filter(|(a, b)| a != b)
            .count();
        assert!(moved >= 12, "only {moved} estimates moved");
    }

    #[test]
    fn a_dead_zone_stops_only_the_channels_inside_it() {
        let (state, reference) = off_reference();
        let mut pc = pc_with(Leakage::None, 1e-9);
        let before = pc.estimates();
        let out = step(&mut pc, &state, &reference, 1e-3);
        // Every |s| here is far above 10⁻⁹: the same step as without it.
        let mut plain = pc_with(Leakage::None, 0.0);
        assert_eq!(step(&mut plain, &state, &reference, 1e-3), out);
        assert_eq!(plain.estimates(), pc.estimates());
        assert_ne!(pc.estimates(), before);
    }

    #[test]
    fn options_off_give_the_default_controller_bit_for_bit() {
        use crate::model::trajectory::Helix;
        let params = Params::<f64>::paper();
        let helix = Helix::<f64>::paper();
        let mut default = ProposedController::paper(&params, Mode::Robust).unwrap();
        let mut off = pc_with(Leakage::None, 0.0);
        let mut leaky = pc_with(Leakage::Sigma(1e-3), 0.0);
        let (mut state, _) = off_reference();
        let mut differs = false;
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            let r = helix.reference(t);
            let a = step(&mut default, &state, &r, 1e-3);
            let b = step(&mut off, &state, &r, 1e-3);
            assert_eq!(a, b, "step {k}");
            differs |= step(&mut leaky, &state, &r, 1e-3) != a;
            // A crude moving state: follow the reference loosely.
            state.pos += (r.pos - state.pos) * 1e-3;
            state.att = a.attitude_ref;
        }
        assert_eq!(default, off);
        assert!(differs, "σ = 10⁻³ should change the run");
    }
}
