//! The contract every controller of the crate keeps: the [`Controller`]
//! trait, with a position step, an attitude step and the two in one, what
//! each returns (what it accepts is [`crate::control::inputs`]).

use nalgebra::{Vector3, Vector4};

use crate::control::inputs::in_range;
use crate::control::measurement::Measurement;
use crate::real::Real;
use crate::state::Reference;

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
    /// The measurement, reference, setpoint or dt was not usable (NaN,
    /// infinite, a component or dt outside the ranges of
    /// [`crate::control::inputs`], a setpoint thrust not > 0 or a setpoint
    /// s_pos not finite): the step gave its documented safe output and the state of
    /// the loop that refused did not change. Or the laws' output for
    /// usable input was not finite (the as-printed formulas' NaN; in the
    /// robust mode never seen by the property tests): the step gave the
    /// safe output and the controller started again from its constructed
    /// state ([`Controller::reset`]). In two-rate use an attitude output
    /// carries the flag of its setpoint too: it then flew the position
    /// loop's safe setpoint (hover thrust, level, yaw held), and the
    /// attitude loop itself advanced.
    pub invalid_input: bool,
}

/// What the actuators could not deliver of a controller's last output,
/// fed back for anti-windup ([`Controller::set_actuator_saturation`]; PX4's
/// rate controller takes the allocator's saturation the same way). From
/// [`crate::control::allocation::Allocated::saturation`] on a vehicle
/// with an allocation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ActuatorSaturation {
    /// The roll, pitch and yaw torques the actuators cut.
    pub torque: [bool; 3],
    /// Whether they changed the collective thrust.
    pub thrust: bool,
}

impl ActuatorSaturation {
    /// What either `self` or `other` cut.
    pub fn or(self, other: Self) -> Self {
        let [a, b, c] = self.torque;
        let [x, y, z] = other.torque;
        Self {
            torque: [a || x, b || y, c || z],
            thrust: self.thrust || other.thrust,
        }
    }
}

/// What the position loop hands the attitude loop: the thrust and the
/// attitude to hold, with the yaw reference's derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeSetpoint<T: Real> {
    /// u1, the total thrust (N).
    pub thrust: T,
    /// [φd, θd, ψd] (rad), before the command filter.
    pub attitude: Vector3<T>,
    /// ψ̇d (rad/s).
    pub yaw_rate: T,
    /// ψ̈d (rad/s²).
    pub yaw_acc: T,
    /// Position sliding surfaces (or backstepping errors) [s_x, s_y, s_z].
    pub s_pos: Vector3<T>,
    /// Which limits were active (`torque` is always clear here).
    pub limits: LimitFlags,
}

impl<T: Real> AttitudeSetpoint<T> {
    /// Whether every number of the setpoint is finite (a sum's test, as
    /// [`ControlOutput::is_finite`]).
    #[inline(always)]
    pub fn is_finite(&self) -> bool {
        let sum =
            self.thrust + self.attitude.sum() + self.yaw_rate + self.yaw_acc + self.s_pos.sum();
        sum.is_finite()
    }

    /// The safe setpoint for unusable input: hover thrust `weight` = m·g,
    /// level, the given yaw held (rate 0), `invalid_input` set.
    pub fn safe(weight: T, yaw: T) -> Self {
        Self {
            thrust: weight,
            attitude: Vector3::new(T::zero(), T::zero(), yaw),
            yaw_rate: T::zero(),
            yaw_acc: T::zero(),
            s_pos: Vector3::zeros(),
            limits: LimitFlags {
                invalid_input: true,
                ..LimitFlags::default()
            },
        }
    }

    /// [`AttitudeSetpoint::safe`] holding the measured yaw `yaw` when it is
    /// in the input range, else 0: what a position loop gives for input it
    /// cannot use.
    pub fn safe_holding(weight: T, yaw: T) -> Self {
        Self::safe(weight, if in_range(yaw) { yaw } else { T::zero() })
    }
}

/// A controller's output for one tick: the inputs and what a flight log
/// records every tick. Estimates are read from the controller when wanted
/// ([`Controller::estimates`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlOutput<T: Real> {
    /// [u1, u2, u3, u4]: thrust (N), roll and pitch inputs (N), yaw torque (N·m).
    pub inputs: Vector4<T>,
    /// The attitude the inner loop tracks, [φd, θd, ψd] (rad).
    pub attitude_ref: Vector3<T>,
    /// Its rates [φ̇d, θ̇d, ψ̇d] (rad/s): the command filter's for roll and
    /// pitch, the trajectory's for yaw.
    pub attitude_rate_ref: Vector3<T>,
    /// Position sliding surfaces (or backstepping errors) [s_x, s_y, s_z],
    /// from the last position step.
    pub s_pos: Vector3<T>,
    /// Attitude sliding surfaces (or backstepping errors) [s_φ, s_θ, s_ψ].
    pub s_att: Vector3<T>,
    /// Which limits were active.
    pub limits: LimitFlags,
}

impl<T: Real> ControlOutput<T> {
    /// The documented safe output for unusable input: the hover thrust
    /// `weight` = m·g, zero attitude inputs, level attitude reference, and
    /// `invalid_input` set.
    pub fn safe(weight: T) -> Self {
        Self {
            inputs: Vector4::new(weight, T::zero(), T::zero(), T::zero()),
            attitude_ref: Vector3::zeros(),
            attitude_rate_ref: Vector3::zeros(),
            s_pos: Vector3::zeros(),
            s_att: Vector3::zeros(),
            limits: LimitFlags {
                invalid_input: true,
                ..LimitFlags::default()
            },
        }
    }

    /// Whether every number of the output (inputs, references, surfaces)
    /// is finite, tested as the finiteness of their sum: NaN and ±∞ carry
    /// through a sum, and one test of it is cheaper on the step's path
    /// than sixteen. A sum of finite numbers that overflows (numbers near
    /// the type's largest, which the constructors' bounds keep the laws
    /// far from) counts as not finite too.
    #[inline(always)]
    pub fn is_finite(&self) -> bool {
        let sum = self.inputs.sum()
            + self.attitude_ref.sum()
            + self.attitude_rate_ref.sum()
            + self.s_pos.sum()
            + self.s_att.sum();
        sum.is_finite()
    }
}

/// A controller's estimates at one instant, in the order of
/// [`Controller::estimate_names`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimates<T: Real> {
    values: [T; MAX_ESTIMATES],
    len: usize,
}

impl<T: Real> Estimates<T> {
    /// No estimates (a controller that adapts nothing).
    pub fn none() -> Self {
        Self {
            values: [T::zero(); MAX_ESTIMATES],
            len: 0,
        }
    }

    /// The first `N` ≤ [`MAX_ESTIMATES`] values of `values` (all of them
    /// when `N` is larger).
    pub fn from_array<const N: usize>(values: [T; N]) -> Self {
        let mut out = Self::none();
        for (slot, v) in out.values.iter_mut().zip(values) {
            *slot = v;
        }
        out.len = N.min(MAX_ESTIMATES);
        out
    }

    /// The values.
    pub fn as_slice(&self) -> &[T] {
        self.values.get(..self.len).unwrap_or(&[])
    }
}

/// A trajectory-tracking controller in two loops: the position loop
/// (reference → thrust and attitude command) and the attitude loop
/// (command → torques), callable at their own rates, or together at one.
///
/// No step panics: unusable input gives the documented safe output, sets
/// [`LimitFlags::invalid_input`] and leaves the controller's state
/// unchanged.
///
/// Two loops at two rates, as a flight stack runs them (position at
/// 100 Hz, attitude at 500 Hz, the Crazyflie's split), with the setpoint
/// held between position steps:
///
/// ```
/// use nalgebra::Vector3;
/// use quadsmc_core::{Controller, Hover, Measurement, Params, Sbc, State, Trajectory};
///
/// let params = Params::<f32>::paper();
/// let mut sbc = Sbc::paper(&params).expect("the paper's parameters are valid");
/// let hover = Hover { pos: Vector3::new(0.0, 0.0, 1.0), yaw: 0.0 }.reference(0.0);
/// let m = Measurement::from_state(&State::zero());
/// let mut setpoint = sbc.position_step(&m, &hover, 0.01);
/// for tick in 0..10 {
///     if tick % 5 == 0 {
///         setpoint = sbc.position_step(&m, &hover, 0.01); // 100 Hz
///     }
///     let out = sbc.attitude_step(&m, &setpoint, 0.002); // 500 Hz
///     assert!(out.inputs.x > params.weight() && !out.limits.invalid_input);
/// }
/// // A NaN in the measurement: the documented safe output, state kept.
/// let mut bad = m;
/// bad.pos.x = f32::NAN;
/// assert!(sbc.step(&bad, &hover, 0.002).limits.invalid_input);
/// ```
pub trait Controller<T: Real> {
    /// One position step of period `dt` (s): the thrust and attitude that
    /// track `reference` from measurement `m`. Unusable input gives
    /// [`AttitudeSetpoint::safe`] with the measured yaw (0 if it is not
    /// usable either).
    fn position_step(
        &mut self,
        m: &Measurement<T>,
        reference: &Reference<T>,
        dt: T,
    ) -> AttitudeSetpoint<T>;

    /// One attitude step of period `dt` (s): the torques that hold
    /// `setpoint` (the last position step's, held between position steps).
    /// Unusable input gives [`ControlOutput::safe`].
    fn attitude_step(
        &mut self,
        m: &Measurement<T>,
        setpoint: &AttitudeSetpoint<T>,
        dt: T,
    ) -> ControlOutput<T>;

    /// Both loops at one rate: [`Controller::position_step`] then
    /// [`Controller::attitude_step`] with the same `dt`, the input checked
    /// once. Unusable input gives [`ControlOutput::safe`].
    fn step(&mut self, m: &Measurement<T>, reference: &Reference<T>, dt: T) -> ControlOutput<T>;

    /// Which parts of the last output the actuators could not deliver: the
    /// adaptation of those channels pauses, as under the controller's own
    /// limits, from the next step until a later call clears it (the
    /// default after construction and [`Controller::reset`]: nothing
    /// saturated). A controller that adapts nothing ignores it.
    fn set_actuator_saturation(&mut self, saturation: ActuatorSaturation);

    /// Back to the state right after construction.
    fn reset(&mut self);

    /// The current estimates, named by [`Controller::estimate_names`].
    fn estimates(&self) -> Estimates<T>;

    /// The names of the estimates, in order.
    fn estimate_names(&self) -> &'static [&'static str];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_finite_checks_every_number_of_the_output() {
        let safe = ControlOutput::safe(19.62);
        assert!(safe.is_finite());
        let mut infinite_surface = safe;
        infinite_surface.s_att.z = f64::INFINITY;
        assert!(!infinite_surface.is_finite());
        let mut nan_input = safe;
        nan_input.inputs.w = f64::NAN;
        assert!(!nan_input.is_finite());
    }

    #[test]
    fn estimates_keep_their_count() {
        let e = Estimates::from_array([1.0, 2.0, 3.0]);
        assert_eq!(e.as_slice(), &[1.0, 2.0, 3.0]);
        assert!(Estimates::<f32>::none().as_slice().is_empty());
    }
}
