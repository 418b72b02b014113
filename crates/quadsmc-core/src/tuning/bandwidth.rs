//! How fast each loop of the cascade may be made on a vehicle: the
//! attitude loop's and the position loop's bandwidths, from the motors'
//! lag and the loops' rates, by one stated phase criterion.
//!
//! A channel with the rates (c, λ) has the nominal loop (PC's surface and
//! reaching law, SBC's k1 = λ, k2 = c)
//!
//! ```text
//! L(s) = C(s)/s²,  C(s) = (c + λ)·s + c·λ,   crossover ω_c² = (k1² + √(k1⁴ + 4·k0²))/2
//! ```
//!
//! (k1 = c + λ, k0 = c·λ). The paper's loops are ideal: rotors without
//! lag, the command filter F(s) = ω_f*²/(s + ω_f*)² the only lag of the
//! position loop. A vehicle adds a motor lag M(s) = 1/(1 + τs) (τ the
//! slower of its two time constants) and a zero-order hold per loop,
//! D(s) = e^{−s·h}, h = 1/(2f) at the loop's rate f. The criterion:
//!
//! ```text
//! at each loop's nominal crossover, what the vehicle adds costs at most φ_max = 30° of phase:
//! attitude        atan(ω_c·τ) + ω_c·h_att                               ≤ φ_max
//! position x, y   −arg[ F(jω_c)/F*(jω_c) · T_att(jω_c) · D_pos(jω_c) ]  ≤ φ_max
//! position z      atan(ω_c·τ) + ω_c·h_pos                               ≤ φ_max
//! T_att(s) = M·D_att·(s² + C_att) / (s² + M·D_att·C_att)
//! ```
//!
//! T_att is the attitude loop closed with its feedforward of the filtered
//! command (1 without lag); F the command filter at the vehicle's ω_f
//! against the paper's F*; z's thrust meets the motors directly. Each
//! loop's rates are clipped, r ← min(r*, ω), at the largest level ω ≤ the
//! loop's fastest paper rate that meets the criterion (bisection: every
//! added lag grows with ω_c, and ω_c with ω). Clipping, not scaling,
//! keeps the slow poles that already fit (λ_pos = 1 1/s stays on a
//! Crazyflie, where one factor for every rate made it 0.14 1/s). On the
//! paper's vehicle at 1 kHz each loop adds at most 1.3° and nothing is
//! clipped.
//!
//! 30° is what a first-order lag costs at 0.58 of its corner frequency
//! (the former rule held the command filter's ω_f to half the motor
//! bandwidth, 27°): what is left of each loop's margin is the paper's less
//! 30°.

use nalgebra::Complex;

use crate::control::surface::SurfaceGains;
use crate::real::{lit, Real};
use crate::select;

/// φ_max (rad): the phase the vehicle may cost a loop at its crossover.
pub const PHASE_BUDGET: f64 = core::f64::consts::FRAC_PI_6;
/// ω_f*: the paper's command filter (rad/s).
pub const FILTER_PAPER: f64 = 50.0;
/// Bisection steps: the clip level to 2⁻⁶⁰ of its range.
const STEPS: usize = 60;

/// Each loop's clip level as a share of its fastest paper rate
/// ([`SurfaceGains::paper`]): σ_att = ω_att/18 (c_θ), σ_pos = ω_pos/40
/// (c_y), each in (0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bandwidths<T: Real> {
    /// σ_att: the attitude loop's rates are clipped at 18·σ_att (1/s).
    pub attitude: T,
    /// σ_pos: the position loop's rates are clipped at 40·σ_pos (1/s).
    pub position: T,
}

/// The lags a vehicle adds to the paper's loops.
struct Lags<T: Real> {
    /// The paper's rates.
    paper: SurfaceGains<T>,
    /// τ (s), 0 for ideal rotors.
    tau: T,
    /// h_att (s): half a period of the attitude loop.
    hold_att: T,
    /// h_pos (s): half a period of the position loop.
    hold_pos: T,
}

impl<T: Real> Bandwidths<T> {
    /// The bandwidths for motors of time constant `tau` (s, ≥ 0) and the
    /// loops at `attitude_rate` and `position_rate` (Hz, > 0), by the
    /// module's criterion. The caller checks the numbers
    /// ([`crate::tuning::scaling::Scaling::new`]).
    pub fn new(tau: T, attitude_rate: T, position_rate: T) -> Self {
        let half = lit::<T>(0.5);
        let lags = Lags {
            paper: SurfaceGains::paper(),
            tau,
            hold_att: half / attitude_rate,
            hold_pos: half / position_rate,
        };
        let budget = lit::<T>(PHASE_BUDGET);
        let attitude = largest_within(|a| lags.attitude_lag(a) <= budget);
        let position = largest_within(|p| lags.position_lag(attitude, p) <= budget);
        Self { attitude, position }
    }

    /// The attitude loop's clip level ω_att = 18·σ_att (1/s).
    pub fn attitude_limit(&self) -> T {
        attitude_level(&SurfaceGains::paper(), self.attitude)
    }

    /// The position loop's clip level ω_pos = 40·σ_pos (1/s).
    pub fn position_limit(&self) -> T {
        position_level(&SurfaceGains::paper(), self.position)
    }
}

/// The attitude loop's clip level at σ: σ × its fastest paper rate.
fn attitude_level<T: Real>(paper: &SurfaceGains<T>, sigma: T) -> T {
    sigma * select::max(paper.c_att.max(), paper.lambda_att.max())
}

/// The position loop's clip level at σ: σ × its fastest paper rate.
fn position_level<T: Real>(paper: &SurfaceGains<T>, sigma: T) -> T {
    sigma * select::max(paper.c_pos.max(), paper.lambda_pos.max())
}

/// The largest σ ∈ (0, 1] for which `fits` holds, assuming it holds below
/// some σ and fails above it (1 when it holds at 1).
fn largest_within<T: Real>(fits: impl Fn(T) -> bool) -> T {
    if fits(T::one()) {
        return T::one();
    }
    let (mut lo, mut hi) = (T::zero(), T::one());
    for _ in 0..STEPS {
        let mid = (lo + hi) * lit(0.5);
        if fits(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The crossover of C(s)/s² with C(s) = k1·s + k0: |C(jω)| = ω².
pub fn crossover<T: Real>(k1: T, k0: T) -> T {
    let k1_2 = k1 * k1;
    ((k1_2 + (k1_2 * k1_2 + k0 * k0 * lit(4.0)).el_sqrt()) * lit(0.5)).el_sqrt()
}

/// A channel's (k1, k0) = (c + λ, c·λ) with both rates clipped at `limit`.
fn clipped<T: Real>(c: T, lambda: T, limit: T) -> (T, T) {
    let (c, l) = (select::min(c, limit), select::min(lambda, limit));
    (c + l, c * l)
}

/// The phase of z (rad).
fn arg<T: Real>(z: Complex<T>) -> T {
    z.im.el_atan2(z.re)
}

/// e^{−jωh}.
fn delay<T: Real>(omega: T, hold: T) -> Complex<T> {
    let (sin, cos) = (omega * hold).el_sin_cos();
    Complex::new(cos, -sin)
}

impl<T: Real> Lags<T> {
    /// What the motors cost: atan(ωτ).
    fn motor_lag(&self, omega: T) -> T {
        (omega * self.tau).el_atan()
    }

    /// The worst axis' added attitude lag with the attitude rates clipped
    /// at 18·σ.
    fn attitude_lag(&self, sigma: T) -> T {
        let limit = attitude_level(&self.paper, sigma);
        let p = &self.paper;
        p.c_att
            .iter()
            .zip(p.lambda_att.iter())
            .fold(T::zero(), |worst, (&c, &lambda)| {
                let (k1, k0) = clipped(c, lambda, limit);
                let w = crossover(k1, k0);
                select::max(worst, self.motor_lag(w) + w * self.hold_att)
            })
    }

    /// The worst axis' added position lag with the position rates clipped
    /// at 40·σ, the attitude's at 18·σ_att and the command filter at
    /// 50·σ_att (x flies by pitch, y by roll, z by the thrust).
    fn position_lag(&self, sigma_att: T, sigma: T) -> T {
        let p = &self.paper;
        let limit = position_level(p, sigma);
        let att_limit = attitude_level(p, sigma_att);
        let filter = sigma_att * lit(FILTER_PAPER);
        let crossover_at = |c: T, lambda: T| {
            let (k1, k0) = clipped(c, lambda, limit);
            crossover(k1, k0)
        };
        let by_tilt = |w: T, c_att: T, lambda_att: T| {
            let (a1, a0) = clipped(c_att, lambda_att, att_limit);
            let added = self.filter_ratio(w, filter)
                * self.attitude_closed(w, a1, a0)
                * delay(w, self.hold_pos);
            -arg(added)
        };
        let x = by_tilt(
            crossover_at(p.c_pos.x, p.lambda_pos.x),
            p.c_att.y,
            p.lambda_att.y,
        );
        let y = by_tilt(
            crossover_at(p.c_pos.y, p.lambda_pos.y),
            p.c_att.x,
            p.lambda_att.x,
        );
        let w_z = crossover_at(p.c_pos.z, p.lambda_pos.z);
        let z = self.motor_lag(w_z) + w_z * self.hold_pos;
        select::max(select::max(x, y), z)
    }

    /// F(jω)/F*(jω) = ((jω + ω_f*)/(jω + ω_f))²·(ω_f/ω_f*)².
    fn filter_ratio(&self, omega: T, filter: T) -> Complex<T> {
        let paper: T = lit(FILTER_PAPER);
        let r = Complex::new(paper, omega) / Complex::new(filter, omega) * (filter / paper);
        r * r
    }

    /// T_att(jω) = M·D·(s² + C)/(s² + M·D·C), C = k1·s + k0.
    fn attitude_closed(&self, omega: T, k1: T, k0: T) -> Complex<T> {
        let s2 = Complex::new(-omega * omega, T::zero());
        let c = Complex::new(k0, k1 * omega);
        let md = delay(omega, self.hold_att) / Complex::new(T::one(), omega * self.tau);
        md * (s2 + c) / (s2 + md * c)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_crossover_solves_the_magnitude_equation() {
        for (k1, k0) in [(28.0, 180.0), (2.0, 1.0), (41.0, 40.0), (0.5, 30.0)] {
            let w: f64 = crossover(k1, k0);
            let c = Complex::new(k0, k1 * w);
            assert!((c.norm() - w * w).abs() < 1e-9 * w * w, "{k1} {k0}");
        }
        // c = λ = ω: ω_c = ω·√(2 + √5).
        let w: f64 = crossover(2.0 * 3.0, 9.0);
        assert!((w - 3.0 * (2.0 + 5f64.sqrt()).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn the_paper_vehicle_at_1_khz_is_not_clipped() {
        let b = Bandwidths::<f64>::new(0.0, 1000.0, 1000.0);
        assert_eq!(
            b,
            Bandwidths {
                attitude: 1.0,
                position: 1.0
            }
        );
    }

    #[test]
    fn a_motor_lag_clips_the_attitude_loop_where_it_costs_30_degrees() {
        let tau = 0.072;
        let b = Bandwidths::<f64>::new(tau, 500.0, 100.0);
        assert!(b.attitude < 1.0 && b.position < 1.0);
        // Every attitude rate clipped to ω = 18·σ: c = λ = ω on the binding
        // axes, crossover ω·√(2 + √5), and the lag there exactly the budget.
        let w = b.attitude_limit() * (2.0 + 5f64.sqrt()).sqrt();
        let lag = (w * tau).atan() + w * 0.5 / 500.0;
        assert!((lag - PHASE_BUDGET).abs() < 1e-9, "{lag}");
        // The same by the closed form: atan(ωτ) + ωh = 30° for the crossover.
        assert!(b.attitude_limit() > 3.7 && b.attitude_limit() < 4.0);
    }

    #[test]
    fn a_slower_motor_gives_slower_loops() {
        let mut last = Bandwidths::<f64>::new(0.0, 500.0, 100.0);
        for tau in [0.005, 0.0125, 0.025, 0.05, 0.1, 0.2] {
            let b = Bandwidths::new(tau, 500.0, 100.0);
            assert!(b.attitude <= last.attitude && b.position <= last.position);
            assert!(b.position < 1.0 || tau < 0.01, "{tau}");
            assert!(b.attitude < 1.0 || tau < 0.02, "{tau}");
            last = b;
        }
        // A slow position loop alone clips only the position loop.
        let b = Bandwidths::<f64>::new(0.0, 1000.0, 20.0);
        assert_eq!(b.attitude, 1.0);
        assert!(b.position < 1.0);
    }

    #[test]
    fn without_lag_the_closed_attitude_loop_passes_its_command() {
        let lags = Lags {
            paper: SurfaceGains::paper(),
            tau: 0.0,
            hold_att: 0.0,
            hold_pos: 0.0,
        };
        let t = lags.attitude_closed(7.0f64, 28.0, 180.0);
        assert!((t - Complex::new(1.0, 0.0)).norm() < 1e-12);
        assert!((lags.filter_ratio(7.0f64, FILTER_PAPER) - Complex::new(1.0, 0.0)).norm() < 1e-12);
    }
}
