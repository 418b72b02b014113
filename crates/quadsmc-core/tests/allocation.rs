//! The allocation to a rotor frame: exact where the rotors reach, and
//! where they do not, thrust and roll/pitch kept and yaw given up first.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

use nalgebra::Vector4;
use quadsmc_core::control::allocation::Allocation;
use quadsmc_core::frame::Frame;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::{Mixer, Params};

fn inside(v: &Vehicle<f64>, speeds: &Vector4<f64>) -> bool {
    let p = &v.params;
    speeds
        .iter()
        .all(|&s| s >= p.omega_min - 1e-9 && s <= p.omega_max + 1e-9)
}

/// Reachable inputs come back exactly from the speeds, for every preset;
/// in the plus frame they are the paper mixer's speeds.
#[test]
fn reachable_inputs_are_allocated_exactly() {
    for (name, _) in Vehicle::<f64>::PRESETS {
        let v = Vehicle::<f64>::preset(name).unwrap();
        let alloc = Allocation::new(&v.params, v.frame).unwrap();
        let w = v.params.weight();
        let torque = v.params.thrust_factor * v.params.hover_speed().powi(2) * 0.05;
        let u = Vector4::new(w, torque, -0.5 * torque, 0.02 * torque);
        let a = alloc.allocate(&u);
        assert!(!a.saturated(), "{name}: {a:?}");
        let back = alloc.inputs(&a.speeds);
        assert!((back - u).amax() < 1e-9 * w, "{name}: {back:?} {u:?}");
        assert!(inside(&v, &a.speeds));
    }
    let p = Params::<f64>::paper();
    let alloc = Allocation::new(&p, Frame::Plus).unwrap();
    let u = Vector4::new(22.0, 1.0, -2.0, 0.1);
    let mixer = Mixer::new(&p).rotor_speeds(&u).speeds;
    assert!((alloc.allocate(&u).speeds - mixer).amax() < 1e-9);
}

/// A yaw demand past the rotors keeps thrust and roll/pitch exactly and
/// delivers only the yaw that fits.
#[test]
fn yaw_is_given_up_first() {
    let v = Vehicle::<f64>::x500();
    let alloc = Allocation::new(&v.params, v.frame).unwrap();
    let w = v.params.weight();
    let u = Vector4::new(w, 0.5, -0.3, 5.0);
    let a = alloc.allocate(&u);
    assert!(a.yaw > 0.0 && a.yaw < 1.0, "{a:?}");
    assert_eq!((a.roll_pitch, a.thrust_shift), (1.0, 0.0));
    let back = alloc.inputs(&a.speeds);
    assert!((back.x - u.x).abs() < 1e-9 && (back.y - u.y).abs() < 1e-9);
    assert!((back.z - u.z).abs() < 1e-9, "{back:?}");
    assert!((back.w - a.yaw * u.w).abs() < 1e-9, "{back:?}");
    assert!(inside(&v, &a.speeds));
    let cut = a.saturation();
    assert_eq!((cut.torque, cut.thrust), ([false, false, true], false));
}

/// Roll and pitch past the rotors' spread are scaled together, direction
/// kept; the thrust is lowered only as far as it helps them (to the level
/// where both limits bind), and yaw gets what room is left.
#[test]
fn roll_and_pitch_keep_their_direction_and_thrust_shifts_least() {
    let v = Vehicle::<f64>::crazyflie();
    let alloc = Allocation::new(&v.params, v.frame).unwrap();
    let w = v.params.weight();
    let u = Vector4::new(w, 1.0, 0.5, 0.001);
    let a = alloc.allocate(&u);
    assert!(a.roll_pitch < 1.0 && a.roll_pitch > 0.0, "{a:?}");
    let back = alloc.inputs(&a.speeds);
    assert!((back.y / back.z - 2.0).abs() < 1e-9, "{back:?}");
    assert!((back.x - (w + a.thrust_shift)).abs() < 1e-9 * w);
    assert!(a.yaw < 1e-12, "{a:?}");
    assert!(inside(&v, &a.speeds));
    let cut = a.saturation();
    assert_eq!((cut.torque, cut.thrust), ([true, true, true], true));
    // Hover is above mid-range for this vehicle: the level comes down to
    // the middle, where the largest and the smallest rotor both touch.
    assert!(a.thrust_shift < 0.0, "{a:?}");
    let (lo, hi) = (v.params.omega_min.powi(2), v.params.omega_max.powi(2));
    let w2 = a.speeds.map(|s| s * s);
    assert!(
        (w2.max() - hi).abs() < 1e-6 * hi && (w2.min() - lo).abs() < 1e-6 * hi,
        "{w2:?}"
    );
}

/// At low thrust the allocation does not climb to make room: roll and
/// pitch are cut to what the rotors give at the asked thrust (airmode
/// off), which a first-step paper command on its own vehicle needs.
#[test]
fn thrust_is_never_raised_to_make_room() {
    let p = Params::<f64>::paper();
    let alloc = Allocation::new(&p, Frame::Plus).unwrap();
    let u = Vector4::new(0.5 * p.weight(), -47.0, -56.0, -12.0);
    let a = alloc.allocate(&u);
    assert_eq!(a.thrust_shift, 0.0, "{a:?}");
    assert!(a.roll_pitch > 0.0 && a.roll_pitch < 1.0, "{a:?}");
    let back = alloc.inputs(&a.speeds);
    assert!((back.x - u.x).abs() < 1e-9, "{back:?}");
    assert!((back.y * u.z - back.z * u.y).abs() < 1e-9, "{back:?}");
}

/// Thrust past the rotors' total is cut to what they give, torques kept.
#[test]
fn thrust_past_the_rotors_is_cut_to_their_total() {
    let v = Vehicle::<f64>::x500();
    let alloc = Allocation::new(&v.params, v.frame).unwrap();
    let full = 4.0 * v.params.thrust_factor * v.params.omega_max.powi(2);
    let a = alloc.allocate(&Vector4::new(2.0 * full, 0.0, 0.0, 0.0));
    assert!((a.thrust_shift + full).abs() < 1e-9 * full, "{a:?}");
    assert!(a
        .speeds
        .iter()
        .all(|&s| (s - v.params.omega_max).abs() < 1e-9));
    for bad in [f64::NAN, f64::INFINITY] {
        let a = alloc.allocate(&Vector4::new(1.0, bad, 0.0, 0.0));
        assert!(a.speeds.iter().all(|&s| s == v.params.omega_min), "{a:?}");
        assert_eq!((a.roll_pitch, a.yaw), (0.0, 0.0));
    }
}

/// The clipping mixer: where the rotors reach, the allocation's speeds and
/// full shares; past them each rotor is clipped on its own (RotorPy's
/// `cmd_ctbm`: Ωᵢ = clip(√(A·(T, τ))ᵢ, Ω_min, Ω_max)), so a roll demand
/// past one rotor's range also costs thrust and yaw, and the shares and
/// the thrust change say what the clipped rotors delivered.
#[test]
fn the_clipping_mixer_clips_each_rotor_on_its_own() {
    let v = Vehicle::<f64>::x500();
    let alloc = Allocation::new(&v.params, v.frame).unwrap();
    let w = v.params.weight();
    let small = Vector4::new(w, 0.5, -0.3, 0.05);
    let a = alloc.clip(&small);
    assert_eq!((a.roll_pitch, a.yaw, a.thrust_shift), (1.0, 1.0, 0.0));
    assert!((a.speeds - alloc.allocate(&small).speeds).amax() < 1e-9);

    let hard_roll = Vector4::new(w, 40.0, 0.0, 0.0);
    let clipped = alloc.clip(&hard_roll);
    let back = alloc.inputs(&clipped.speeds);
    let (lo, hi) = (v.params.omega_min, v.params.omega_max);
    let l = v.params.arm_length;
    let b = v
        .frame
        .effectiveness(l, v.params.thrust_factor, v.params.drag_factor);
    let raw = b.try_inverse().unwrap() * Vector4::new(w, l * 40.0, 0.0, 0.0);
    for (speed, wi) in clipped.speeds.iter().zip(raw.iter()) {
        let theirs = wi.max(0.0).sqrt().clamp(lo, hi);
        assert!((speed - theirs).abs() < 1e-9, "{speed} vs {theirs}");
    }
    assert!(
        clipped.speeds.iter().any(|&s| s == hi || s == lo),
        "{clipped:?}"
    );
    assert!(
        clipped.roll_pitch < 1.0 && clipped.roll_pitch > 0.0,
        "{clipped:?}"
    );
    assert!(
        (back.x - (w + clipped.thrust_shift)).abs() < 1e-9,
        "{back:?}"
    );
    assert!(
        (back.y - clipped.roll_pitch * 40.0).abs() < 1e-9,
        "{back:?}"
    );
    // The priority allocation keeps the thrust and delivers more roll.
    let priority = alloc.allocate(&hard_roll);
    assert!(
        priority.roll_pitch >= clipped.roll_pitch,
        "{priority:?} {clipped:?}"
    );
}
