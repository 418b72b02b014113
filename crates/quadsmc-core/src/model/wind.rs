//! Wind: a mean wind, a discrete gust and Dryden turbulence, and the lumped
//! disturbance they cause through the plant's drag.
//!
//! The plant's translational drag is `−(k/m)·v` (`ẍ = −a9·ẋ + …`, a9 = kx/m).
//! In a moving air mass the drag acts on the air-relative velocity,
//! `−(k/m)(v − v_wind)`, so the wind adds, per axis,
//!
//! ```text
//! Δ4 = (kx/m)·v_wind,x,  Δ5 = (ky/m)·v_wind,y,  Δ6 = (kz/m)·v_wind,z
//! ```
//!
//! ([`drag_disturbance`]). Turbulence is stateful: [`Wind::step`] advances it
//! once per control period and returns the wind velocity for that period,
//! which the simulator holds constant over the period (zero-order hold, like
//! the actuation). Nothing is pre-generated and nothing is allocated.
//!
//! Random numbers come from [`Pcg32`].

use nalgebra::Vector3;

use crate::model::rng::Pcg32;
use crate::params::Params;
use crate::real::{lit, Real};
use crate::state::Lumped;

/// Dryden turbulence, one shaping filter per inertial axis: the first-order
/// (longitudinal) Dryden spectrum `Φ(ω) = σ²·(2L/πV)/(1 + (Lω/V)²)`, i.e. the
/// filter `H(s) = σ·√(2L/(πV)) / (1 + (L/V)·s)` driven by unit white noise.
/// It is discretised exactly for a period `dt` (a Gauss–Markov process):
///
/// ```text
/// wₖ₊₁ = a·wₖ + σ·√(1 − a²)·nₖ,   a = exp(−V·dt/L),  nₖ ~ N(0, 1)
/// ```
///
/// so the stationary variance is σ² at every control rate. (MIL-F-8785C's
/// lateral and vertical spectra are second order; this keeps their σ and L
/// with the first-order shape.)
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dryden<T: Real> {
    /// Turbulence intensities σ per axis (m/s).
    pub sigma: Vector3<T>,
    /// Scale lengths L per axis (m), > 0.
    pub length: Vector3<T>,
    /// The airspeed V of the frozen-turbulence hypothesis (m/s), > 0.
    pub airspeed: T,
}

impl<T: Real> Dryden<T> {
    /// The low-altitude model of MIL-F-8785C for a turbulence level W20
    /// (wind speed at 20 ft, `w20_knots` = 15, 30, 45 kt for light,
    /// moderate, severe) at `altitude` m (h in feet, at least 10 ft), seen
    /// at `airspeed` m/s:
    ///
    /// ```text
    /// σ_w = 0.1·W20,  σ_u = σ_v = σ_w / (0.177 + 0.000823·h)^0.4,
    /// L_w = h,        L_u = L_v = h / (0.177 + 0.000823·h)^1.2
    /// ```
    ///
    /// per inertial axis (x, y horizontal, z vertical), in m/s and m.
    pub fn low_altitude(w20_knots: T, altitude: T, airspeed: T) -> Self {
        let foot: T = lit(0.3048);
        let knot: T = lit(0.514_444);
        let h = (altitude / foot).max(lit(10.0));
        let sigma_w = lit::<T>(0.1) * w20_knots * knot;
        let q = lit::<T>(0.177) + lit::<T>(0.000823) * h;
        let sigma_uv = sigma_w / q.powf(lit(0.4));
        let l_uv = h / q.powf(lit(1.2)) * foot;
        Self {
            sigma: Vector3::new(sigma_uv, sigma_uv, sigma_w),
            length: Vector3::new(l_uv, l_uv, h * foot),
            airspeed,
        }
    }

    /// The pole a = exp(−V·dt/L) of each axis for a period `dt`.
    pub fn poles(&self, dt: T) -> Vector3<T> {
        self.length.map(|l| {
            if l > T::zero() && self.airspeed > T::zero() {
                (-(self.airspeed * dt / l)).el_exp()
            } else {
                T::zero()
            }
        })
    }
}

/// A discrete gust, added to the mean wind: zero before `start`, rising as
/// `½(1 − cos(π(t − start)/rise))` over `rise` seconds (a step when
/// `rise` = 0), held at `velocity` until `start + duration`, zero after.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Gust<T: Real> {
    /// Start time (s).
    pub start: T,
    /// Rise time of the 1 − cos shape (s); 0 for a step.
    pub rise: T,
    /// How long the gust lasts from `start` (s); infinite for a step that stays.
    pub duration: T,
    /// The gust's full velocity (m/s).
    pub velocity: Vector3<T>,
}

impl<T: Real> Gust<T> {
    /// The gust velocity at `t`.
    pub fn velocity(&self, t: T) -> Vector3<T> {
        let since = t - self.start;
        if since < T::zero() || since >= self.duration {
            return Vector3::zeros();
        }
        if since < self.rise {
            let (_, c) = (T::pi() * since / self.rise).el_sin_cos();
            self.velocity * (lit::<T>(0.5) * (T::one() - c))
        } else {
            self.velocity
        }
    }
}

/// The wind of a flight: `v_wind(t) = mean + gust(t) + turbulence(t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wind<T: Real> {
    /// The mean wind (m/s), inertial frame.
    pub mean: Vector3<T>,
    /// An optional discrete gust.
    pub gust: Option<Gust<T>>,
    /// Optional Dryden turbulence.
    pub turbulence: Option<Dryden<T>>,
    state: Vector3<T>,
    rng: Pcg32,
    t: T,
}

impl<T: Real> Wind<T> {
    /// A wind starting at t = 0; the turbulence state starts from its
    /// stationary distribution (σ·n per axis), so it is stationary from the
    /// first step. `seed` seeds its generator.
    pub fn new(
        mean: Vector3<T>,
        gust: Option<Gust<T>>,
        turbulence: Option<Dryden<T>>,
        seed: u64,
    ) -> Self {
        let mut rng = Pcg32::new(seed, 0x5749_4e44); // "WIND"
        let state = match &turbulence {
            Some(d) => Vector3::new(
                d.sigma.x * rng.gaussian::<T>(),
                d.sigma.y * rng.gaussian::<T>(),
                d.sigma.z * rng.gaussian::<T>(),
            ),
            None => Vector3::zeros(),
        };
        Self {
            mean,
            gust,
            turbulence,
            state,
            rng,
            t: T::zero(),
        }
    }

    /// The current turbulence component (m/s).
    pub fn turbulence_velocity(&self) -> Vector3<T> {
        self.state
    }

    /// The wind velocity for the period starting now (to be held over it),
    /// then advances time and the turbulence filters by `dt`.
    pub fn step(&mut self, dt: T) -> Vector3<T> {
        let gust = match &self.gust {
            Some(g) => g.velocity(self.t),
            None => Vector3::zeros(),
        };
        let v = self.mean + gust + self.state;
        if let Some(d) = &self.turbulence {
            let a = d.poles(dt);
            let n = Vector3::new(
                self.rng.gaussian::<T>(),
                self.rng.gaussian::<T>(),
                self.rng.gaussian::<T>(),
            );
            for i in 0..3 {
                let (Some(ai), Some(si), Some(ni), Some(wi)) =
                    (a.get(i), d.sigma.get(i), n.get(i), self.state.get_mut(i))
                else {
                    continue;
                };
                let b = *si * (T::one() - *ai * *ai).max(T::zero()).sqrt();
                *wi = *ai * *wi + b * *ni;
            }
        }
        self.t += dt;
        v
    }
}

/// The lumped disturbance of a wind velocity through the drag model:
/// Δ1..3 = 0, Δ4..6 = (kx/m, ky/m, kz/m) ⊙ v_wind.
pub fn drag_disturbance<T: Real>(params: &Params<T>, v_wind: &Vector3<T>) -> Lumped<T> {
    Lumped {
        att: Vector3::zeros(),
        pos: Vector3::new(
            params.k_x / params.mass * v_wind.x,
            params.k_y / params.mass * v_wind.y,
            params.k_z / params.mass * v_wind.z,
        ),
    }
}
