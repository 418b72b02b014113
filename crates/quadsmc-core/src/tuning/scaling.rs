//! The gain rule: every controller's gains, switching gains, estimate boxes
//! and adaptation rates for a vehicle, from the paper's values (Table 3 and
//! our documented choices) by dynamic similarity with the paper's vehicle.
//!
//! The paper's gains are one closed loop on one vehicle (ideal rotors, a
//! 1 kHz loop). The rule gives every other vehicle the same loops, each
//! clipped to the bandwidth its motors and its loop rate carry
//! ([`crate::tuning::bandwidth`]: at each loop's crossover the motor lag,
//! the holds and the slower command filter cost at most 30° of phase),
//! with every quantity in the vehicle's own input units:
//!
//! ```text
//! σ_att, σ_pos ∈ (0, 1]                 each loop's clip level over its fastest paper rate (18, 40 1/s)
//! attitude rates c_att, λ_att           min(r*, 18·σ_att);  command filter ω_f × σ_att
//! position rates c_pos, λ_pos           min(r*, 40·σ_pos);  μ_max × σ_pos
//! disturbance estimates' rates          β × r_b·σ_att²,  η3 × σ_pos²,  η1 × σ_pos²
//! parameter estimates' rates            γ1, γ4 × r_b/σ_att²,  γ2, γ3 × r_b/σ_att,  η2 × 1/σ_pos
//! disturbance boxes, switching gains    Δ_att,max, k_s,att × ρ_u;  Δ_pos,max, k_s,pos × ρ_a
//! limits                                the rotors': thrust in [max(0.1mg, 4bΩ_min²), min(2mg, 4bΩ_max²)],
//!                                       |u2|, |u3|, |u4| ≤ the axis' authority
//! ```
//!
//! - Clipping a loop's rates at a level, rather than scaling them all by
//!   one factor, keeps the slow rates that already fit: on a Crazyflie
//!   (72 ms motors) λ_pos stays 1 1/s where the former rule (one σ for
//!   every rate of both loops, σ = min(1, 1/(2τω_f*), f_att/(10ω_f*),
//!   f_pos/(2c_pos*))) made it 0.14 1/s and PC tracked its helix at
//!   97 mm (docs/vehicles.md). On the paper's vehicle at 1 kHz nothing is
//!   clipped and σ_att = σ_pos = 1.
//! - Each loop's estimates keep the time dimension of its signals with
//!   the loop's σ: surfaces s ∝ σ, accelerations and the disturbance
//!   estimates Δ̂ ∝ σ², slopes μ̂ ∝ σ. A disturbance estimate's rate is set
//!   so it keeps up (Δ̂̇ = β·s ∝ σ³ needs β ∝ σ²). A parameter estimate
//!   (d̂, â) keeps its physical value and adapts σ times as fast, so its
//!   rate divides by what its regressor loses: γ1, γ4 by σ_att² (regressors
//!   θ̇ψ̇ and the acceleration demand, ∝ σ², times s ∝ σ), γ2, γ3 by σ_att
//!   and η2 by σ_pos (regressors θ̇·Ω, φ̇ and ẋ).
//! - r_b = b*/b, the paper's input gain over the vehicle's (b = l/Ix,
//!   l/Iy, 1/Iz): attitude estimates and their rates are in input units
//!   (N, N·m), where an acceleration costs 1/b. The three γ are shared by
//!   the three axes, so they take the roll axis' r_b (on a Crazyflie yaw's
//!   is 4.6 times smaller, and its d̂ adapt 4.6 times faster relative to
//!   their value than roll's; the boxes hold them).
//! - ρ_u = authority/authority* per axis, authority = Σᵢ|Bᵢ|·(Ω_max² −
//!   Ω_min²)/2 in u2, u3 (N) and u4 (N·m) units, B the frame's torque row:
//!   each box and switching gain stays the same share of what the rotors
//!   give (the paper's 5 N is a third of its rotors' 15.3 N of u2).
//!   ρ_a is the same for the vertical acceleration reserve 4bΩ_max²/m − g.
//!
//! The rule changes no law; the matching rule of the comparison (SBC, BSMC
//! and ASMC from PC's gains) commutes with it. Every result may still be
//! overridden field by field (scenario files, Python).

use nalgebra::{Vector3, Vector4};

use crate::config::{Check, ConfigError, Problem, Section, MAX_MAGNITUDE};
use crate::control::asmc::AsmcGains;
use crate::control::attitude_command::Limits;
use crate::control::bsmc::{BsmcGains, SwitchingGains};
use crate::control::cascade::{CascadeOptions, Mode};
use crate::control::pc::{PcBounds, PcGains, ProposedController};
use crate::control::sbc::SbcGains;
use crate::control::surface::SurfaceGains;
use crate::frame::Frame;
use crate::model::vehicle::Vehicle;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::select;
use crate::tuning::bandwidth::Bandwidths;

/// The slowest loop the rule scales for (Hz): with it and motors of at
/// most [`crate::model::rigid_body::MotorLag::TAU_MAX`] each loop's σ
/// stays well above zero, so that the rule's σ⁻² stays finite.
pub const RATE_MIN: f64 = 1.0;

/// What the rotors of a vehicle can do, in the controllers' input units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Authority<T: Real> {
    /// Half the span of u2, u3 (N) and u4 (N·m) the rotors cover.
    pub torque: Vector3<T>,
    /// The vertical acceleration reserve at full thrust, 4bΩ_max²/m − g
    /// (m/s²).
    pub climb: T,
    /// The thrust range of the rotors, [4bΩ_min², 4bΩ_max²] (N).
    pub thrust: (T, T),
}

impl<T: Real> Authority<T> {
    /// The authority of `params`' rotors on `frame`; a vehicle whose
    /// rotors cannot lift it is refused (`params.omega_max`).
    pub fn new(params: &Params<T>, frame: Frame) -> Result<Self, ConfigError<T>> {
        params.validate()?;
        let l = params.arm_length;
        let b = frame.effectiveness(l, params.thrust_factor, params.drag_factor);
        let (w_min, w_max) = (
            params.omega_min * params.omega_min,
            params.omega_max * params.omega_max,
        );
        let half_span = (w_max - w_min) * lit(0.5);
        let row = |r: usize| b.row(r).iter().fold(T::zero(), |acc, x| acc + x.abs()) * half_span;
        let per_l = T::one() / l;
        let torque = Vector3::new(row(1) * per_l, row(2) * per_l, row(3));
        let thrust_of = |w: T| b.row(0).sum() * w;
        let thrust = (thrust_of(w_min), thrust_of(w_max));
        if thrust.1 <= params.weight() {
            return Err(ConfigError {
                section: Section::Params,
                field: "omega_max",
                index: None,
                value: params.omega_max,
                problem: Problem::NotAbove("hover_speed"),
            });
        }
        Ok(Self {
            torque,
            climb: thrust.1 / params.mass - params.g,
            thrust,
        })
    }
}

/// The rule's factors for one vehicle at its loop rates; see the module
/// documentation for what each multiplies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scaling<T: Real> {
    /// σ_att and σ_pos ∈ (0, 1]: each loop's clip level over its fastest
    /// paper rate ([`crate::tuning::bandwidth`]).
    pub bandwidths: Bandwidths<T>,
    /// r_b = b*/b per attitude axis (φ, θ, ψ).
    pub input_gain_ratio: Vector3<T>,
    /// ρ_u per attitude axis: the rotors' authority over the paper's.
    pub authority_ratio: Vector3<T>,
    /// ρ_a: the climb reserve over the paper's.
    pub climb_ratio: T,
    /// The output limits of the vehicle's rotors.
    pub limits: Limits<T>,
    /// Where the vehicle's rotors sit, for the controllers' Ω
    /// ([`CascadeOptions::frame`]).
    pub frame: Frame,
}

impl<T: Real> Scaling<T> {
    /// The rule's factors for `vehicle` with its position loop at
    /// `position_rate` and its attitude loop at `attitude_rate` (Hz, each
    /// finite, in [[`RATE_MIN`], 10⁶]), its motors checked
    /// ([`crate::model::rigid_body::MotorLag::validate`]). On the paper's
    /// vehicle at 1 kHz every factor is 1.
    ///
    /// ```
    /// use quadsmc_core::tuning::scaling::Scaling;
    /// use quadsmc_core::model::vehicle::Vehicle;
    /// use quadsmc_core::PcGains;
    ///
    /// let paper = Scaling::<f64>::new(&Vehicle::paper(), 1000.0, 1000.0).unwrap();
    /// assert_eq!(paper.pc_gains(&PcGains::paper()), PcGains::paper());
    /// let cf = Scaling::<f64>::new(&Vehicle::crazyflie(), 100.0, 500.0).unwrap();
    /// let gains = cf.pc_gains(&PcGains::paper()); // its 72 ms motors
    /// assert!(gains.surfaces.c_att.y < 4.0 && gains.surfaces.lambda_pos.y == 1.0);
    /// ```
    pub fn new(
        vehicle: &Vehicle<T>,
        position_rate: T,
        attitude_rate: T,
    ) -> Result<Self, ConfigError<T>> {
        let check = Check(Section::Rates);
        check.within("position_rate", position_rate, RATE_MIN, MAX_MAGNITUDE)?;
        check.within("attitude_rate", attitude_rate, RATE_MIN, MAX_MAGNITUDE)?;
        if let Some(lag) = &vehicle.motors {
            lag.validate()?;
        }
        let params = &vehicle.params;
        let own = Authority::new(params, vehicle.frame)?;
        let paper_vehicle = Vehicle::<T>::paper();
        let paper = Authority::new(&paper_vehicle.params, paper_vehicle.frame)?;
        let tau = vehicle
            .motors
            .map_or(T::zero(), |lag| select::max(lag.tau_up, lag.tau_down));
        let bandwidths = Bandwidths::new(tau, attitude_rate, position_rate);
        let gain = |p: &Params<T>| {
            let c = p.coeffs();
            Vector3::new(c.b1, c.b2, c.b3)
        };
        let (b_paper, b) = (gain(&paper_vehicle.params), gain(params));
        let weight = params.weight();
        let limits = Limits {
            thrust_min: select::max(weight * lit(0.1), own.thrust.0),
            thrust_max: select::min(weight * lit(2.0), own.thrust.1),
            torque_max: own.torque,
            ..Limits::for_params(params)
        };
        limits.validate()?;
        Ok(Self {
            bandwidths,
            input_gain_ratio: b_paper.component_div(&b),
            authority_ratio: own.torque.component_div(&paper.torque),
            climb_ratio: own.climb / paper.climb,
            limits,
            frame: vehicle.frame,
        })
    }

    /// The attitude rates clipped at the attitude loop's level.
    fn attitude_rates(&self, paper: &Vector3<T>) -> Vector3<T> {
        clip(paper, self.bandwidths.attitude_limit())
    }

    /// The position rates clipped at the position loop's level.
    fn position_rates(&self, paper: &Vector3<T>) -> Vector3<T> {
        clip(paper, self.bandwidths.position_limit())
    }

    /// c and λ by the rule: each loop's rates clipped at its level.
    pub fn surface_gains(&self, paper: &SurfaceGains<T>) -> SurfaceGains<T> {
        SurfaceGains {
            c_att: self.attitude_rates(&paper.c_att),
            c_pos: self.position_rates(&paper.c_pos),
            lambda_att: self.attitude_rates(&paper.lambda_att),
            lambda_pos: self.position_rates(&paper.lambda_pos),
        }
    }

    /// PC's gains by the rule.
    pub fn pc_gains(&self, paper: &PcGains<T>) -> PcGains<T> {
        let (a, p) = (self.bandwidths.attitude, self.bandwidths.position);
        let (a2, p2) = (a * a, p * p);
        let r = self.input_gain_ratio.x;
        PcGains {
            surfaces: self.surface_gains(&paper.surfaces),
            gamma: paper
                .gamma
                .component_mul(&Vector4::new(r / a2, r / a, r / a, r / a2)),
            beta: paper.beta.component_mul(&self.input_gain_ratio) * a2,
            eta: paper.eta.component_mul(&Vector3::new(p2, T::one() / p, p2)),
        }
    }

    /// The options every controller shares, by the rule: the command
    /// filter's ω × σ_att, the rotors' limits and the vehicle's frame, the
    /// sliding-mode controllers' own desaturation on (a real vehicle's
    /// mixer may clip each rotor and report nothing: docs/vehicles.md,
    /// "Slower motors"), the rest of `paper` as it is.
    pub fn options(&self, paper: &CascadeOptions<T>) -> CascadeOptions<T> {
        CascadeOptions {
            limits: self.limits,
            filter_omega: paper.filter_omega * self.bandwidths.attitude,
            frame: self.frame,
            desaturate: true,
            ..*paper
        }
    }

    /// PC for `params` (the vehicle the rule was made for) with the rule's
    /// gains, boxes and options (limits, filter, frame), no adaptation
    /// options, in `mode`: what the simulator flies in a
    /// `gain_rule = "scaled"` scenario that sets nothing by hand.
    pub fn proposed_controller(
        &self,
        params: &Params<T>,
        mode: Mode,
    ) -> Result<ProposedController<T>, ConfigError<T>> {
        let options = CascadeOptions {
            mode,
            ..self.options(&CascadeOptions::for_params(params))
        };
        ProposedController::new(
            params,
            self.pc_gains(&PcGains::paper()),
            self.pc_bounds(&PcBounds::default()),
            options,
        )
    }

    /// PC's estimate boxes by the rule.
    pub fn pc_bounds(&self, paper: &PcBounds<T>) -> PcBounds<T> {
        PcBounds {
            delta_att_max: paper.delta_att_max.component_mul(&self.authority_ratio),
            delta_pos_max: paper.delta_pos_max * self.climb_ratio,
            mu_max: paper.mu_max * self.bandwidths.position,
            ..*paper
        }
    }

    /// SBC's gains by the rule: each loop's rates clipped at its level.
    pub fn sbc_gains(&self, paper: &SbcGains<T>) -> SbcGains<T> {
        SbcGains {
            k1_att: self.attitude_rates(&paper.k1_att),
            k2_att: self.attitude_rates(&paper.k2_att),
            k1_pos: self.position_rates(&paper.k1_pos),
            k2_pos: self.position_rates(&paper.k2_pos),
        }
    }

    /// BSMC's switching gains by the rule: as the disturbance boxes.
    pub fn switching_gains(&self, paper: &SwitchingGains<T>) -> SwitchingGains<T> {
        SwitchingGains {
            k_s_att: paper.k_s_att.component_mul(&self.authority_ratio),
            k_s_pos: paper.k_s_pos * self.climb_ratio,
        }
    }

    /// BSMC's gains by the rule: SBC's and the switching gains'.
    pub fn bsmc_gains(&self, paper: &BsmcGains<T>) -> BsmcGains<T> {
        BsmcGains {
            backstepping: self.sbc_gains(&paper.backstepping),
            switching: self.switching_gains(&paper.switching),
        }
    }

    /// ASMC's gains by the rule: the surfaces as PC's, k̂'s rates as PC's
    /// Δ̂'s, its ceilings as PC's boxes.
    pub fn asmc_gains(&self, paper: &AsmcGains<T>) -> AsmcGains<T> {
        let (a, p) = (self.bandwidths.attitude, self.bandwidths.position);
        AsmcGains {
            surfaces: self.surface_gains(&paper.surfaces),
            gamma_att: paper.gamma_att.component_mul(&self.input_gain_ratio) * (a * a),
            gamma_pos: paper.gamma_pos * (p * p),
            k_max_att: paper.k_max_att.component_mul(&self.authority_ratio),
            k_max_pos: paper.k_max_pos * self.climb_ratio,
        }
    }
}

/// Each rate of `paper` clipped at `limit`.
fn clip<T: Real>(paper: &Vector3<T>, limit: T) -> Vector3<T> {
    paper.map(|r| select::min(r, limit))
}
