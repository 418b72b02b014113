//! The proposed controller (PC): adaptive sliding mode with dual prediction
//! of parameters (d̂ᵢ, âᵢ, μ̂) and lumped disturbances (Δ̂ᵢ).
//!
//! Position loop → force demand (uₓ, u_y, u_z) → u1, φd, θd
//! ([`attitude_command`]) → command filter (φd, φ̇d, φ̈d) → attitude loop →
//! u2, u3, u4.
//!
//! Two modes ([`PcMode`]): `AsPrinted` runs the paper's formulas verbatim,
//! without any bound, so their failures can be seen; `Robust` (the default)
//! uses the exact inverse `θd = atan2(…)`, `u1 = ‖(uₓ, u_y, u_z)‖`, tilt,
//! thrust and torque limits, projection of every estimate into a box, and
//! pauses a channel's adaptation while its output is saturated.

use nalgebra::{Vector2, Vector3, Vector4};

use crate::adaptation::{AdaptStep, Leakage, Prepared};
use crate::attitude_command::{self, Limits, PreparedLimits};
use crate::axes::{attitude_errors, attitude_regressors, position_errors, AxisError};
use crate::command_filter::CommandFilter;
use crate::controller::{inputs_usable, ControlOutput, Controller, LimitFlags, MAX_ESTIMATES};
use crate::mixer::{residual, Mixer};
use crate::params::Params;
use crate::select;
use crate::state::{Reference, State};
use crate::{lit, Real};

/// Which version of the laws runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum PcMode {
    /// Exact attitude inverse, limits, projection, adaptation paused under
    /// saturation.
    #[default]
    Robust,
    /// The paper's formulas as printed, no limits and no bounds.
    AsPrinted,
}

/// Gains of PC. Table 3 gives c, γ, β and η; λ and the filter bandwidth
/// are ours (see each field).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PcGains<T: Real> {
    /// [c_φ, c_θ, c_ψ] = [15, 18, 10] (Table 3), rate of ṡ = −c·s (1/s).
    pub c_att: Vector3<T>,
    /// [c_x, c_y, c_z] = [20, 40, 10] (Table 3) (1/s).
    pub c_pos: Vector3<T>,
    /// [λ_φ, λ_θ, λ_ψ] (1/s), not in Table 3. We take 10: on s = 0 the angle
    /// error decays as e^{−λt}, and 10 rad/s keeps the attitude loop ten
    /// times faster than the position slope λ_pos, the usual separation of
    /// a cascade.
    pub lambda_att: Vector3<T>,
    /// [λ_x, λ_y, λ_z] (1/s), not in Table 3. We take 1: a 1 s position
    /// time constant on the surface, a tenth of the attitude slope.
    pub lambda_pos: Vector3<T>,
    /// [γ1, γ2, γ3, γ4] = 2 (Table 3), the rates of d̂1..d̂4 (all three axes).
    pub gamma: Vector4<T>,
    /// [β1, β2, β3] = [10, 10, 12] (Table 3), the rates of Δ̂1..Δ̂3.
    pub beta: Vector3<T>,
    /// [η1, η2, η3] = 3 (Table 3), the rates of μ̂, â9..â11 and Δ̂4..Δ̂6.
    pub eta: Vector3<T>,
    /// Natural frequency ω of the roll/pitch command filter (rad/s), not in
    /// the paper. We take 50: five times the attitude slope λ_att, so the
    /// filter adds little lag, and ω·h = 0.05 at 1 kHz.
    pub filter_omega: T,
}

impl<T: Real> PcGains<T> {
    /// Table 3's gains with our λ and filter bandwidth.
    pub fn paper() -> Self {
        Self {
            c_att: Vector3::new(lit(15.0), lit(18.0), lit(10.0)),
            c_pos: Vector3::new(lit(20.0), lit(40.0), lit(10.0)),
            lambda_att: Vector3::repeat(lit(10.0)),
            lambda_pos: Vector3::repeat(lit(1.0)),
            gamma: Vector4::repeat(lit(2.0)),
            beta: Vector3::new(lit(10.0), lit(10.0), lit(12.0)),
            eta: Vector3::repeat(lit(3.0)),
            filter_omega: lit(50.0),
        }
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
    /// d̂1..d̂3 of each axis stay within `nominal ± param_rel·(|nominal| + 0.01/b)`
    /// (b the axis' input gain): ±100 % of the model by default, with a
    /// floor for coefficients whose nominal value is 0 or tiny (a7, Jr/l).
    pub param_rel: T,
    /// d̂4 ≈ 1/b stays within [lo, hi]·(1/b_nominal) = [0.5, 2]: it must keep
    /// its sign, or the input gain flips.
    pub d4_ratio: Vector2<T>,
    /// |Δ̂1|, |Δ̂2| ≤ 5 N, |Δ̂3| ≤ 5 N·m: five times the paper's disturbance.
    pub delta_att_max: T,
    /// |Δ̂4..6| ≤ 5 m/s².
    pub delta_pos_max: T,
    /// â9..â11 ∈ [0, 1] 1/s (nominal k/m = 0.006).
    pub a_pos_max: T,
    /// μ̂ ∈ [0, 2] 1/s: μ̂̇ = η1·e² only grows, so it needs a ceiling.
    pub mu_max: T,
    /// Leakage of every law (d̂, Δ̂, â, μ̂) toward its initial value (the
    /// controller's model, Δ̂ = 0, μ̂ = 0): θ̂̇ = law − σ·(θ̂ − θ̂₀); see
    /// [`crate::adaptation`]. Default [`Leakage::None`]; a σ of 0.01 to
    /// 0.1 1/s is a typical start.
    #[cfg_attr(feature = "serde", serde(default))]
    pub leakage: Leakage<T>,
    /// Dead zone δ: a channel's laws stop while its surface |s| < δ (rad/s
    /// for attitude, m/s for position; μ̂ uses the surface before its
    /// step). 0 (the default) is off. Pick δ above the noise level of s.
    #[cfg_attr(feature = "serde", serde(default = "crate::adaptation::zero"))]
    pub dead_zone: T,
}

impl<T: Real> Default for PcBounds<T> {
    fn default() -> Self {
        Self {
            param_rel: T::one(),
            d4_ratio: Vector2::new(lit(0.5), lit(2.0)),
            delta_att_max: lit(5.0),
            delta_pos_max: lit(5.0),
            a_pos_max: T::one(),
            mu_max: lit(2.0),
            leakage: Leakage::None,
            dead_zone: T::zero(),
        }
    }
}

/// One attitude axis: roll shown, pitch and yaw alike.
///
/// ```text
/// s_φ = ė_φ + λ_φ·e_φ
/// u2  = −d̂1·θ̇ψ̇ + d̂2·θ̇Ω + d̂3·φ̇ − d̂4·(−φ̈d + λ_φ·ė_φ + c_φ·s_φ) − Δ̂1
/// ```
///
/// with regressors r = (r1, r2, r3) = (θ̇ψ̇, θ̇Ω, φ̇) for roll, (φ̇ψ̇, φ̇Ω, θ̇)
/// for pitch and (φ̇θ̇, 0, ψ̇) for yaw (yaw has no gyroscopic term, so its
/// d̂2 never moves).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeChannel<T: Real> {
    /// [d̂1, d̂2, d̂3, d̂4] ≈ [a1/b1, a2/b1, a3/b1, 1/b1] for roll.
    pub d_hat: Vector4<T>,
    /// Δ̂ of the axis.
    pub delta_hat: T,
}

/// An attitude axis' surface and input.
struct AttitudeLaw<T: Real> {
    s: T,
    /// w = −φ̈d + λ·ė + c·s, the term d̂4 multiplies.
    w: T,
    u: T,
}

impl<T: Real> AttitudeChannel<T> {
    /// The surface and the input `u` above, for error `e`, its rate `e_dot`,
    /// the reference's acceleration `acc_d` and regressors `r`.
    fn control(&self, e: T, e_dot: T, acc_d: T, r: &Vector3<T>, lambda: T, c: T) -> AttitudeLaw<T> {
        let s = e_dot + lambda * e;
        let w = -acc_d + lambda * e_dot + c * s;
        let d = &self.d_hat;
        let u = -d.x * r.x + d.y * r.y + d.z * r.z - d.w * w - self.delta_hat;
        AttitudeLaw { s, w, u }
    }

    /// The adaptation laws, one Euler step of `dt`:
    ///
    /// ```text
    /// d̂̇1 = γ1·s·r1,  d̂̇2 = −γ2·s·r2,  d̂̇3 = −γ3·s·r3,
    /// d̂̇4 = γ4·s·(−φ̈d + λ·ė + c·s),  Δ̂̇ = β·s
    /// ```
    ///
    /// with the leakage and dead zone of `step` (relative to `initial`, see
    /// [`crate::adaptation`]). With `bounds = Some((lo, hi, Δ_max))` each
    /// estimate is projected (clamped) into its box.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn adapt<const LEAKY: bool>(
        &mut self,
        law: &AttitudeLaw<T>,
        r: &Vector3<T>,
        gamma: &Vector4<T>,
        beta: T,
        step: &AdaptStep<T, LEAKY>,
        initial: &AttitudeChannel<T>,
        bounds: Option<&AxisBounds<T>>,
    ) {
        let s = law.s;
        if !step.active(s) {
            return;
        }
        let rates = Vector4::new(
            gamma.x * s * r.x,
            -gamma.y * s * r.y,
            -gamma.z * s * r.z,
            gamma.w * s * law.w,
        );
        self.d_hat = step.advance(self.d_hat, rates, initial.d_hat);
        self.delta_hat = step.advance(self.delta_hat, beta * s, initial.delta_hat);
        if let Some(b) = bounds {
            self.d_hat = select::clamp_each(&self.d_hat, &b.lo, &b.hi);
            self.delta_hat = select::clamp(self.delta_hat, -b.delta_max, b.delta_max);
        }
    }
}

/// The projection box of one attitude axis.
#[derive(Clone, Copy, Debug, PartialEq)]
struct AxisBounds<T: Real> {
    lo: Vector4<T>,
    hi: Vector4<T>,
    delta_max: T,
}

/// One position axis: z shown, x and y alike (without g).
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
/// while μ̂ moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionChannel<T: Real> {
    /// â (a9, a10 or a11), the drag per unit mass.
    pub a_hat: T,
    /// μ̂, the adaptive slope.
    pub mu_hat: T,
    /// Δ̂ (Δ4, Δ5 or Δ6).
    pub delta_hat: T,
}

impl<T: Real> PositionChannel<T> {
    /// μ̂̇ = η1·e² (one Euler step with the leakage and dead zone of `step`,
    /// the dead zone on the surface at the previous μ̂; clamped to
    /// [0, μ_max] when `mu_max` is given), then the surface s and the
    /// demanded acceleration v, the bracket of the law above without g:
    /// u = m·v (+ m·g on z).
    #[allow(clippy::too_many_arguments)]
    fn demand<const LEAKY: bool>(
        &mut self,
        x: &AxisError<T>,
        lambda: T,
        c: T,
        eta1: T,
        step: &AdaptStep<T, LEAKY>,
        initial: &PositionChannel<T>,
        mu_max: Option<T>,
    ) -> (T, T) {
        let s_prev = x.e_dot + (lambda + self.mu_hat) * x.e;
        let mut mu = if step.active(s_prev) {
            step.advance(self.mu_hat, eta1 * x.e * x.e, initial.mu_hat)
        } else {
            self.mu_hat
        };
        if let Some(max) = mu_max {
            mu = select::clamp(mu, T::zero(), max);
        }
        let mu_rate = step.rate(mu - self.mu_hat);
        self.mu_hat = mu;
        let slope = lambda + mu;
        let s = x.e_dot + slope * x.e;
        let v = self.a_hat * x.rate - self.delta_hat + x.acc_d
            - slope * x.e_dot
            - mu_rate * x.e
            - c * s;
        (v, s)
    }

    /// â̇ = −η2·ẋ·s, Δ̂̇ = η3·s (one Euler step with the leakage and dead
    /// zone of `step`), clamped to `[0, a_max]` and `[−Δ_max, Δ_max]` when
    /// `bounds` is given.
    #[allow(clippy::too_many_arguments)]
    fn adapt<const LEAKY: bool>(
        &mut self,
        s: T,
        vel: T,
        eta2: T,
        eta3: T,
        step: &AdaptStep<T, LEAKY>,
        initial: &PositionChannel<T>,
        bounds: Option<(T, T)>,
    ) {
        if !step.active(s) {
            return;
        }
        self.a_hat = step.advance(self.a_hat, -(eta2 * vel * s), initial.a_hat);
        self.delta_hat = step.advance(self.delta_hat, eta3 * s, initial.delta_hat);
        if let Some((a_max, delta_max)) = bounds {
            self.a_hat = select::clamp(self.a_hat, T::zero(), a_max);
            self.delta_hat = select::clamp(self.delta_hat, -delta_max, delta_max);
        }
    }
}

/// Names of PC's estimates, in the order of [`ControlOutput::estimates`].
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

/// The proposed controller. See the module documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProposedController<T: Real> {
    mass: T,
    g: T,
    mixer: Mixer<T>,
    gains: PcGains<T>,
    bounds: PcBounds<T>,
    limits: PreparedLimits<T>,
    mode: PcMode,
    /// Estimates at construction (the nominal model, Δ̂ = 0, μ̂ = 0).
    initial_att: [AttitudeChannel<T>; 3],
    initial_pos: [PositionChannel<T>; 3],
    axis_bounds: [AxisBounds<T>; 3],
    roll: AttitudeChannel<T>,
    pitch: AttitudeChannel<T>,
    yaw: AttitudeChannel<T>,
    x: PositionChannel<T>,
    y: PositionChannel<T>,
    z: PositionChannel<T>,
    roll_filter: CommandFilter<T>,
    pitch_filter: CommandFilter<T>,
    /// Ω of the last command, from the controller's own mixer model (a
    /// flight controller knows the rotor speeds it commands).
    omega_r: T,
}

impl<T: Real> ProposedController<T> {
    /// PC for the controller's model `params` (which may differ from the
    /// plant's). Initial estimates come from that model: d̂ = (a/b, …, 1/b),
    /// â = k/m, Δ̂ = 0, μ̂ = 0.
    pub fn new(
        params: &Params<T>,
        gains: PcGains<T>,
        bounds: PcBounds<T>,
        limits: Limits<T>,
        mode: PcMode,
    ) -> Self {
        let c = params.coeffs();
        let axis = |a_couple: T, a_gyro: T, a_drag: T, b: T| AttitudeChannel {
            d_hat: Vector4::new(a_couple / b, a_gyro / b, a_drag / b, T::one() / b),
            delta_hat: T::zero(),
        };
        let att = [
            axis(c.a1, c.a2, c.a3, c.b1),
            axis(c.a4, c.a5, c.a6, c.b2),
            axis(c.a7, T::zero(), c.a8, c.b3),
        ];
        let drag = |a_hat| PositionChannel {
            a_hat,
            mu_hat: T::zero(),
            delta_hat: T::zero(),
        };
        let pos = [drag(c.a9), drag(c.a10), drag(c.a11)];
        let box_of = |ch: &AttitudeChannel<T>| {
            let inv_b = ch.d_hat.w;
            let floor = inv_b * lit(0.01);
            let width = ch.d_hat.map(|d| bounds.param_rel * (d.abs() + floor));
            let mut lo = ch.d_hat - width;
            let mut hi = ch.d_hat + width;
            lo.w = inv_b * bounds.d4_ratio.x;
            hi.w = inv_b * bounds.d4_ratio.y;
            AxisBounds {
                lo,
                hi,
                delta_max: bounds.delta_att_max,
            }
        };
        let [roll, pitch, yaw] = att;
        let [x, y, z] = pos;
        Self {
            mass: params.mass,
            g: params.g,
            mixer: Mixer::new(params),
            gains,
            bounds,
            limits: PreparedLimits::new(limits),
            mode,
            initial_att: att,
            initial_pos: pos,
            axis_bounds: [box_of(&roll), box_of(&pitch), box_of(&yaw)],
            roll,
            pitch,
            yaw,
            x,
            y,
            z,
            roll_filter: CommandFilter::new(gains.filter_omega),
            pitch_filter: CommandFilter::new(gains.filter_omega),
            omega_r: T::zero(),
        }
    }

    /// PC with the paper's gains, default bounds and limits, in `mode`.
    pub fn paper(params: &Params<T>, mode: PcMode) -> Self {
        Self::new(
            params,
            PcGains::paper(),
            PcBounds::default(),
            Limits::for_params(params),
            mode,
        )
    }

    /// The mode the controller runs in.
    pub fn mode(&self) -> PcMode {
        self.mode
    }

    /// The gains.
    pub fn gains(&self) -> &PcGains<T> {
        &self.gains
    }

    /// The output limits.
    pub fn limits(&self) -> &Limits<T> {
        self.limits.limits()
    }

    /// The current estimates in the order of [`ESTIMATE_NAMES`].
    pub fn estimates(&self) -> [T; MAX_ESTIMATES] {
        let [a, b, c] = [self.roll, self.pitch, self.yaw].map(|ch| ch.d_hat);
        let (x, y, z) = (self.x, self.y, self.z);
        [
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
            self.roll.delta_hat,
            self.pitch.delta_hat,
            self.yaw.delta_hat,
            x.delta_hat,
            y.delta_hat,
            z.delta_hat,
            x.a_hat,
            y.a_hat,
            z.a_hat,
            x.mu_hat,
            y.mu_hat,
            z.mu_hat,
        ]
    }

    /// The projection box `(lo, hi)` of each estimate, in the order of
    /// [`ESTIMATE_NAMES`]; the robust mode keeps every estimate inside.
    pub fn estimate_bounds(&self) -> [(T, T); MAX_ESTIMATES] {
        let [a, b, c] = self.axis_bounds;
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
        let da = (-self.bounds.delta_att_max, self.bounds.delta_att_max);
        let dp = (-self.bounds.delta_pos_max, self.bounds.delta_pos_max);
        let ap = (T::zero(), self.bounds.a_pos_max);
        let mu = (T::zero(), self.bounds.mu_max);
        [
            a1, a2, a3, a4, b1, b2, b3, b4, c1, c2, c3, c4, da, da, da, dp, dp, dp, ap, ap, ap, mu,
            mu, mu,
        ]
    }
}

/// One attitude axis' inputs for a step.
struct AxisStep<T: Real> {
    /// e = angle − reference, ė and the reference's second derivative.
    err: AxisError<T>,
    /// Regressors (r1, r2, r3).
    r: Vector3<T>,
    lambda: T,
    c: T,
    beta: T,
    /// |u| limit.
    limit: T,
}

/// Control and adaptation of one attitude axis; returns (u, s, saturated).
/// With `bounds` (robust mode) the input is held at ±limit and adaptation
/// pauses while it is.
#[inline(always)]
fn attitude_axis<T: Real, const LEAKY: bool>(
    ch: &mut AttitudeChannel<T>,
    initial: &AttitudeChannel<T>,
    x: &AxisStep<T>,
    gamma: &Vector4<T>,
    step: &AdaptStep<T, LEAKY>,
    bounds: Option<&AxisBounds<T>>,
) -> (T, T, bool) {
    let err = &x.err;
    let law = ch.control(err.e, err.e_dot, err.acc_d, &x.r, x.lambda, x.c);
    let saturated = bounds.is_some() && law.u.abs() > x.limit;
    if saturated {
        return (select::clamp(law.u, -x.limit, x.limit), law.s, true);
    }
    ch.adapt(&law, &x.r, gamma, x.beta, step, initial, bounds);
    (law.u, law.s, false)
}

impl<T: Real> ProposedController<T> {
    /// One control step on usable inputs, with the adaptation options
    /// `step` (monomorphised with and without leakage, see [`AdaptStep`]).
    #[inline(always)]
    fn step<const LEAKY: bool>(
        &mut self,
        state: &State<T>,
        reference: &Reference<T>,
        dt: T,
        step: &AdaptStep<T, LEAKY>,
    ) -> ControlOutput<T> {
        let robust = self.mode == PcMode::Robust;
        let g = &self.gains;
        let [init_x, init_y, init_z] = &self.initial_pos;
        let [init_roll, init_pitch, init_yaw] = &self.initial_att;

        // Position loop: the force demand f = (uₓ, u_y, u_z).
        let [ex, ey, ez] = position_errors(state, reference);
        let mu_max = robust.then_some(self.bounds.mu_max);
        let (lp, cp, eta) = (g.lambda_pos, g.c_pos, g.eta);
        let (vx, sx) = self.x.demand(&ex, lp.x, cp.x, eta.x, step, init_x, mu_max);
        let (vy, sy) = self.y.demand(&ey, lp.y, cp.y, eta.x, step, init_y, mu_max);
        let (vz, sz) = self.z.demand(&ez, lp.z, cp.z, eta.x, step, init_z, mu_max);
        let force = Vector3::new(vx, vy, vz + self.g) * self.mass;
        let cmd = if robust {
            self.limits.robust(&force, reference.yaw)
        } else {
            attitude_command::as_printed(&force, reference.yaw, state.att.x, state.att.y)
        };

        // Position adaptation, paused on an axis whose output is saturated.
        let pos_bounds = robust.then_some((self.bounds.a_pos_max, self.bounds.delta_pos_max));
        let lateral_saturated = robust && (cmd.tilt_limited || cmd.thrust_limited);
        let vertical_saturated = robust && cmd.thrust_limited;
        if !lateral_saturated {
            self.x
                .adapt(sx, ex.rate, eta.y, eta.z, step, init_x, pos_bounds);
            self.y
                .adapt(sy, ey.rate, eta.y, eta.z, step, init_y, pos_bounds);
        }
        if !vertical_saturated {
            self.z
                .adapt(sz, ez.rate, eta.y, eta.z, step, init_z, pos_bounds);
        }

        // Attitude loop on the filtered roll/pitch commands and ψd.
        let phi_d = self.roll_filter.update(cmd.roll, dt);
        let theta_d = self.pitch_filter.update(cmd.pitch, dt);
        let [e_phi, e_theta, e_psi] = attitude_errors(state, &phi_d, &theta_d, reference);
        let [r_phi, r_theta, r_psi] = attitude_regressors(&state.rate, self.omega_r);
        let (la, ca, tm) = (g.lambda_att, g.c_att, self.limits.limits().torque_max);
        let roll = AxisStep {
            err: e_phi,
            r: r_phi,
            lambda: la.x,
            c: ca.x,
            beta: g.beta.x,
            limit: tm.x,
        };
        let pitch = AxisStep {
            err: e_theta,
            r: r_theta,
            lambda: la.y,
            c: ca.y,
            beta: g.beta.y,
            limit: tm.y,
        };
        let yaw = AxisStep {
            err: e_psi,
            r: r_psi,
            lambda: la.z,
            c: ca.z,
            beta: g.beta.z,
            limit: tm.z,
        };
        let [roll_box, pitch_box, yaw_box] = &self.axis_bounds;
        let (u2, s_phi, sat_phi) = attitude_axis(
            &mut self.roll,
            init_roll,
            &roll,
            &g.gamma,
            step,
            robust.then_some(roll_box),
        );
        let (u3, s_theta, sat_theta) = attitude_axis(
            &mut self.pitch,
            init_pitch,
            &pitch,
            &g.gamma,
            step,
            robust.then_some(pitch_box),
        );
        let (u4, s_psi, sat_psi) = attitude_axis(
            &mut self.yaw,
            init_yaw,
            &yaw,
            &g.gamma,
            step,
            robust.then_some(yaw_box),
        );

        let inputs = Vector4::new(cmd.thrust, u2, u3, u4);
        self.omega_r = residual(&self.mixer.unlimited_speeds(&inputs));
        let torque = [sat_phi, sat_theta, sat_psi];
        ControlOutput {
            inputs,
            attitude_ref: Vector3::new(phi_d.value, theta_d.value, reference.yaw),
            attitude_rate_ref: Vector3::new(phi_d.rate, theta_d.rate, reference.yaw_rate),
            s_pos: Vector3::new(sx, sy, sz),
            s_att: Vector3::new(s_phi, s_theta, s_psi),
            estimates: self.estimates(),
            limits: LimitFlags {
                tilt: cmd.tilt_limited,
                thrust: cmd.thrust_limited,
                torque,
                adaptation_frozen: lateral_saturated
                    || vertical_saturated
                    || torque.contains(&true),
                invalid_input: false,
            },
        }
    }
}

impl<T: Real> Controller<T> for ProposedController<T> {
    fn update(
        &mut self,
        _t: T,
        state: &State<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> ControlOutput<T> {
        if !inputs_usable(state, reference, dt) {
            return ControlOutput::safe(self.mass * self.g, self.estimates());
        }
        match Prepared::new(self.bounds.leakage, self.bounds.dead_zone, dt) {
            Prepared::Plain(step) => self.step(state, reference, dt, &step),
            Prepared::Leaky(step) => self.step(state, reference, dt, &step),
        }
    }

    fn reset(&mut self) {
        let [roll, pitch, yaw] = self.initial_att;
        let [x, y, z] = self.initial_pos;
        self.roll = roll;
        self.pitch = pitch;
        self.yaw = yaw;
        self.x = x;
        self.y = y;
        self.z = z;
        self.roll_filter.reset();
        self.pitch_filter.reset();
        self.omega_r = T::zero();
    }

    fn estimate_names(&self) -> &'static [&'static str] {
        &ESTIMATE_NAMES
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::{Hover, Trajectory};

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
        let mut ch = AttitudeChannel {
            d_hat: truth + Vector4::new(2.0, 0.5, 0.3, -2.0),
            delta_hat: 0.3,
        };
        let (lambda, c_phi, beta) = (10.0, 15.0, 10.0);
        let gamma = Vector4::repeat(2.0);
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
            let v = lyapunov(&ch, s);
            match v0 {
                Some(_) => worst_rise = worst_rise.max(v - v_prev),
                None => v0 = Some(v),
            }
            v_prev = v;
            if k == steps {
                break;
            }
            let regressors = Vector3::new(q * r, q * omega_r, p);
            let law = ch.control(phi - phi_d, p - rate_d, acc_d, &regressors, lambda, c_phi);
            dissipated += c_phi * law.s * law.s * dt;
            let initial = ch;
            let step = AdaptStep::plain(0.0, dt);
            ch.adapt(&law, &regressors, &gamma, beta, &step, &initial, None);
            // Plant with u held over the period, fine Euler sub-steps.
            let sub = 20;
            let h = dt / sub as f64;
            for i in 0..sub {
                let tau = t + i as f64 * h;
                let (q, r) = (0.3 * tau.sin(), 0.2 * tau.cos());
                let acc = c.a1 * q * r - c.a2 * q * omega_r - c.a3 * p + c.b1 * law.u;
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
        let bounds = PcBounds {
            leakage,
            dead_zone,
            ..PcBounds::default()
        };
        ProposedController::new(
            &params,
            PcGains::paper(),
            bounds,
            Limits::for_params(&params),
            PcMode::Robust,
        )
    }

    /// Moves every estimate except Δ̂4, Δ̂5 off its initial value, inside
    /// its box.
    fn offset_estimates(pc: &mut ProposedController<f64>) {
        for ch in [&mut pc.roll, &mut pc.pitch, &mut pc.yaw] {
            ch.d_hat += ch.d_hat.map(|d| 0.3 * d.abs());
            ch.delta_hat = 0.2;
        }
        for ch in [&mut pc.x, &mut pc.y, &mut pc.z] {
            ch.a_hat += 0.05;
            ch.mu_hat = 0.4;
        }
        pc.z.delta_hat = -0.5;
    }

    #[test]
    fn sigma_modification_decays_every_estimate_to_its_initial_value_at_rate_sigma() {
        let sigma = 2.0;
        let dt = 1e-3;
        let mut pc = pc_with(Leakage::Sigma(sigma), 0.0);
        let initial = pc.estimates();
        offset_estimates(&mut pc);
        let start = pc.estimates();
        let (state, reference) = at_rest();
        for k in 1..=1500 {
            let out = pc.update(0.0, &state, &reference, dt);
            assert_eq!(out.s_pos, Vector3::zeros());
            assert_eq!(out.s_att, Vector3::zeros());
            let decay = (-sigma * dt * k as f64).exp();
            for ((now, x0), x_start) in out.estimates.iter().zip(initial).zip(start) {
                let expected = x0 + (x_start - x0) * decay;
                assert!(
                    (now - expected).abs() <= 1e-12 * (1.0 + x_start.abs()),
                    "step {k}: {now} vs {expected}"
                );
            }
        }
        // 1.5 s at σ = 2: e^{−3} ≈ 5 % of the offset is left.
        let left = (pc.z.delta_hat / -0.5).abs();
        assert!((left - (-3.0f64).exp()).abs() < 1e-12, "{left}");
    }

    #[test]
    fn without_leakage_estimates_hold_on_the_surface() {
        let mut pc = pc_with(Leakage::None, 0.0);
        offset_estimates(&mut pc);
        let start = pc.estimates();
        let (state, reference) = at_rest();
        for _ in 0..100 {
            pc.update(0.0, &state, &reference, 1e-3);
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
            let out = pc.update(0.0, &state, &reference, 1e-3);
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
            moving.update(0.0, &state, &reference, 1e-3);
        }
        let moved = moving
            .estimates()
            .iter()
            .zip(before)
            .filter(|(a, b)| *a != b)
            .count();
        assert!(moved >= 12, "only {moved} estimates moved");
    }

    #[test]
    fn a_dead_zone_stops_only_the_channels_inside_it() {
        let (state, reference) = off_reference();
        let mut pc = pc_with(Leakage::None, 1e-9);
        let before = pc.estimates();
        let out = pc.update(0.0, &state, &reference, 1e-3);
        // Every |s| here is far above 10⁻⁹: the same step as without it.
        let mut plain = pc_with(Leakage::None, 0.0);
        assert_eq!(plain.update(0.0, &state, &reference, 1e-3), out);
        assert_ne!(pc.estimates(), before);
    }

    #[test]
    fn options_off_give_the_default_controller_bit_for_bit() {
        use crate::trajectory::{Helix, Trajectory};
        let params = Params::<f64>::paper();
        let helix = Helix::<f64>::paper();
        let mut default = ProposedController::paper(&params, PcMode::Robust);
        let mut off = pc_with(Leakage::None, 0.0);
        let mut leaky = pc_with(Leakage::Sigma(1e-3), 0.0);
        let (mut state, _) = off_reference();
        let mut differs = false;
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            let r = helix.reference(t);
            let a = default.update(t, &state, &r, 1e-3);
            let b = off.update(t, &state, &r, 1e-3);
            assert_eq!(a, b, "step {k}");
            differs |= leaky.update(t, &state, &r, 1e-3) != a;
            // A crude moving state: follow the reference loosely.
            state.pos += (r.pos - state.pos) * 1e-3;
            state.att = a.attitude_ref;
        }
        assert!(differs, "σ = 10⁻³ should change the run");
    }
}
