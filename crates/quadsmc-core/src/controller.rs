//! What every controller of the crate shares: the [`Controller`] trait and
//! the [`ControlOutput`] that shows the inputs together with the internals.

use nalgebra::{Vector3, Vector4};

use crate::state::{Reference, State};
use crate::{lit, Real};

/// Room for the estimates of any controller of the crate (PC has 24).
pub const MAX_ESTIMATES: usize = 24;

/// Which limits shaped an output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LimitFlags {
    /// The thrust vector was tilted back to the tilt limit.
    pub tilt: bool,
    /// The thrust was held at a thrust limit.
    pub thrust: bool,
    /// u2, u3, u4 held at their limits.
    pub torque: [bool; 3],
    /// Some adaptation was paused because its output was saturated.
    pub adaptation_frozen: bool,
    /// The state, reference or dt was not usable (see [`inputs_usable`]:
    /// NaN, infinite, a component beyond [`MAX_INPUT_MAGNITUDE`], dt ≤ 0
    /// or dt > [`MAX_DT`]): the output is the safe one of
    /// [`ControlOutput::safe`].
    pub invalid_input: bool,
}

/// A controller's output: the inputs and everything needed to log and
/// measure how they were made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlOutput<T: Real> {
    /// [u1, u2, u3, u4]: thrust (N), roll and pitch inputs (N), yaw torque (N·m).
    pub inputs: Vector4<T>,
    /// The attitude the inner loop tracks, [φd, θd, ψd] (rad).
    pub attitude_ref: Vector3<T>,
    /// Its rates [φ̇d, θ̇d, ψ̇d] (rad/s): the command filter's for roll and
    /// pitch, the trajectory's for yaw.
    pub attitude_rate_ref: Vector3<T>,
    /// Position sliding surfaces (or backstepping errors) [s_x, s_y, s_z].
    pub s_pos: Vector3<T>,
    /// Attitude sliding surfaces (or backstepping errors) [s_φ, s_θ, s_ψ].
    pub s_att: Vector3<T>,
    /// The controller's estimates, named by [`Controller::estimate_names`];
    /// entries past the names' count are zero.
    pub estimates: [T; MAX_ESTIMATES],
    /// Which limits were active.
    pub limits: LimitFlags,
}

impl<T: Real> ControlOutput<T> {
    /// The documented safe output for unusable input: the hover thrust
    /// `weight` = m·g, zero attitude inputs, level attitude reference, the
    /// given estimates (unchanged), and `invalid_input` set.
    pub fn safe(weight: T, estimates: [T; MAX_ESTIMATES]) -> Self {
        Self {
            inputs: Vector4::new(weight, T::zero(), T::zero(), T::zero()),
            attitude_ref: Vector3::zeros(),
            attitude_rate_ref: Vector3::zeros(),
            s_pos: Vector3::zeros(),
            s_att: Vector3::zeros(),
            estimates,
            limits: LimitFlags {
                invalid_input: true,
                ..LimitFlags::default()
            },
        }
    }

    /// Whether every number of the output (inputs, references, surfaces,
    /// estimates) is finite.
    pub fn is_finite(&self) -> bool {
        let vectors = [
            &self.attitude_ref,
            &self.attitude_rate_ref,
            &self.s_pos,
            &self.s_att,
        ];
        self.inputs.iter().all(|v| v.is_finite())
            && vectors.iter().flat_map(|v| v.iter()).all(|v| v.is_finite())
            && self.estimates.iter().all(|v| v.is_finite())
    }
}

/// A trajectory-tracking controller run at a fixed rate.
pub trait Controller<T: Real> {
    /// One control step at time `t` (s) with the measured `state`, the
    /// `reference` and the control period `dt` (s) over which adaptation
    /// states are integrated. Never panics: unusable input gives
    /// [`ControlOutput::safe`] and leaves the controller's state unchanged.
    fn update(
        &mut self,
        t: T,
        state: &State<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> ControlOutput<T>;

    /// Back to the state right after construction.
    fn reset(&mut self);

    /// The names of the entries of [`ControlOutput::estimates`], in order.
    fn estimate_names(&self) -> &'static [&'static str];
}

/// The largest magnitude of a usable state or reference component, 10⁶
/// in SI units (m, rad, m/s, rad/s, m/s², …): far beyond any flight, and
/// small enough that no product of the laws overflows f32 (fuzzing found
/// NaN outputs of f32 controllers for finite states near 10²³).
pub const MAX_INPUT_MAGNITUDE: f64 = 1e6;

/// The longest usable control period dt (s).
pub const MAX_DT: f64 = 1.0;

/// True when the controller can use the inputs of one step: every
/// component of `state` and `reference` is finite with magnitude at most
/// [`MAX_INPUT_MAGNITUDE`], and 0 < dt ≤ [`MAX_DT`]. Otherwise every
/// controller returns [`ControlOutput::safe`] and keeps its state.
pub fn inputs_usable<T: Real>(state: &State<T>, reference: &Reference<T>, dt: T) -> bool {
    let max: T = lit(MAX_INPUT_MAGNITUDE);
    let (r, s) = (reference, state);
    let vectors = [
        &s.pos, &s.att, &s.vel, &s.rate, &r.pos, &r.vel, &r.acc, &r.jerk,
    ];
    // `|x| ≤ max` is false for NaN and ±∞, so it checks finiteness too.
    // Every component is tested (no early exit): a branch-free pass the
    // compiler vectorises, cheaper than 27 predicted branches. The array
    // holds references: an array of the vectors themselves cost a copy of
    // all 24 components per step.
    let small = |x: T| x.abs() <= max;
    let mut in_range = small(r.yaw) & small(r.yaw_rate) & small(r.yaw_acc);
    for v in vectors {
        in_range &= small(v.x) & small(v.y) & small(v.z);
    }
    in_range && dt > T::zero() && dt <= lit(MAX_DT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_finite_checks_every_number_of_the_output() {
        let safe = ControlOutput::safe(19.62, [0.5; MAX_ESTIMATES]);
        assert!(safe.is_finite());
        let mut nan_estimate = safe;
        nan_estimate.estimates[MAX_ESTIMATES - 1] = f64::NAN;
        assert!(!nan_estimate.is_finite());
        let mut infinite_surface = safe;
        infinite_surface.s_att.z = f64::INFINITY;
        assert!(!infinite_surface.is_finite());
    }
}
