//! The trace's columns, each defined once: its header (with units) next to
//! the value it takes from a logged step. The header row and every data
//! row are made from the same table, so the two cannot fall out of step.

use quadsmc_core::{ControlOutput, Lumped, Reference, State};

use crate::body::Rotors;

/// Everything one logged control step shows.
pub struct Logged<'a> {
    /// Time (s).
    pub t: f64,
    /// The true state.
    pub state: &'a State<f64>,
    /// The trajectory's reference.
    pub reference: &'a Reference<f64>,
    /// The controller's output held over the step.
    pub out: &'a ControlOutput<f64>,
    /// What the rotors did with it.
    pub rotors: &'a Rotors,
    /// The lumped disturbance acting at t, wind included.
    pub delta: Lumped<f64>,
}

/// 1.0 for true, 0.0 for false (flags in a numeric table).
fn flag(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

/// One column: its header and its value in a logged step.
pub type Column = (&'static str, fn(&Logged) -> f64);

/// The fixed columns, in file order; the controller's estimates follow
/// them (see [`headers`]).
pub const COLUMNS: [Column; 53] = [
    ("t [s]", |l| l.t),
    ("x [m]", |l| l.state.pos.x),
    ("y [m]", |l| l.state.pos.y),
    ("z [m]", |l| l.state.pos.z),
    ("phi [rad]", |l| l.state.att.x),
    ("theta [rad]", |l| l.state.att.y),
    ("psi [rad]", |l| l.state.att.z),
    ("vx [m/s]", |l| l.state.vel.x),
    ("vy [m/s]", |l| l.state.vel.y),
    ("vz [m/s]", |l| l.state.vel.z),
    ("phi_dot [rad/s]", |l| l.state.rate.x),
    ("theta_dot [rad/s]", |l| l.state.rate.y),
    ("psi_dot [rad/s]", |l| l.state.rate.z),
    ("x_d [m]", |l| l.reference.pos.x),
    ("y_d [m]", |l| l.reference.pos.y),
    ("z_d [m]", |l| l.reference.pos.z),
    ("phi_d [rad]", |l| l.out.attitude_ref.x),
    ("theta_d [rad]", |l| l.out.attitude_ref.y),
    ("psi_d [rad]", |l| l.out.attitude_ref.z),
    ("vx_d [m/s]", |l| l.reference.vel.x),
    ("vy_d [m/s]", |l| l.reference.vel.y),
    ("vz_d [m/s]", |l| l.reference.vel.z),
    ("phi_dot_d [rad/s]", |l| l.out.attitude_rate_ref.x),
    ("theta_dot_d [rad/s]", |l| l.out.attitude_rate_ref.y),
    ("psi_dot_d [rad/s]", |l| l.out.attitude_rate_ref.z),
    ("u1 [N]", |l| l.out.inputs.x),
    ("u2 [N]", |l| l.out.inputs.y),
    ("u3 [N]", |l| l.out.inputs.z),
    ("u4 [N m]", |l| l.out.inputs.w),
    ("omega1 [rad/s]", |l| l.rotors.speeds.x),
    ("omega2 [rad/s]", |l| l.rotors.speeds.y),
    ("omega3 [rad/s]", |l| l.rotors.speeds.z),
    ("omega4 [rad/s]", |l| l.rotors.speeds.w),
    ("omega_r [rad/s]", |l| l.rotors.omega_r),
    ("s_x [m/s]", |l| l.out.s_pos.x),
    ("s_y [m/s]", |l| l.out.s_pos.y),
    ("s_z [m/s]", |l| l.out.s_pos.z),
    ("s_phi [rad/s]", |l| l.out.s_att.x),
    ("s_theta [rad/s]", |l| l.out.s_att.y),
    ("s_psi [rad/s]", |l| l.out.s_att.z),
    ("delta1 [N]", |l| l.delta.att.x),
    ("delta2 [N]", |l| l.delta.att.y),
    ("delta3 [N m]", |l| l.delta.att.z),
    ("delta4 [m/s2]", |l| l.delta.pos.x),
    ("delta5 [m/s2]", |l| l.delta.pos.y),
    ("delta6 [m/s2]", |l| l.delta.pos.z),
    ("tilt_limited [-]", |l| flag(l.out.limits.tilt)),
    ("thrust_limited [-]", |l| flag(l.out.limits.thrust)),
    ("adaptation_frozen [-]", |l| {
        flag(l.out.limits.adaptation_frozen)
    }),
    ("invalid_input [-]", |l| flag(l.out.limits.invalid_input)),
    ("rotor_limited [-]", |l| flag(l.rotors.limited)),
    ("roll_pitch_delivered [-]", |l| l.rotors.delivered.0),
    ("yaw_delivered [-]", |l| l.rotors.delivered.1),
];

/// The trace's headers for a controller with the given estimate names:
/// [`COLUMNS`], then one `name [-]` per estimate.
pub fn headers(estimates: &[&str]) -> Vec<String> {
    COLUMNS
        .iter()
        .map(|(h, _)| h.to_string())
        .chain(estimates.iter().map(|e| format!("{e} [-]")))
        .collect()
}

/// Writes the row of `logged` into `row` (cleared first): [`COLUMNS`],
/// then the `estimates`.
pub fn fill_row(row: &mut Vec<f64>, logged: &Logged, estimates: &[f64]) {
    row.clear();
    row.extend(COLUMNS.iter().map(|(_, value)| value(logged)));
    row.extend_from_slice(estimates);
}
