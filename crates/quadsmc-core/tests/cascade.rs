//! The shared cascade: a fifth controller written only as per-axis laws,
//! the one-rate step against the two loops called in turn, and the two
//! loops at their own rates (position 100 Hz, attitude 500 Hz) on the
//! paper's scenario.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

mod common;

use common::{fly, paper_initial_state, to64};
use nalgebra::Vector3;
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::{
    Actuator, AdaptStep, AdaptationOptions, Asmc, AttitudeLaw, AxisError, Bsmc, Cascade,
    CascadeOptions, ConfigError, ControlOutput, Controller, Demand, Helix, Hover, Laws, Leakage,
    Limits, Measurement, Mixer, Mode, NoDisturbance, PaperSinusoids, Params, PcBounds, PcGains,
    Plant, PositionLaw, Problem, ProposedController, Real, Sbc, Section, State, Trajectory,
};

/// A PD law on one axis: v = q̈d − kp·e − kd·ė for position (m/s²), and
/// u = (q̈d − kp·e − kd·ė)/b for attitude (b the axis' input gain b1, b2 or
/// b3, so that q̈ ≈ q̈d − kp·e − kd·ė); the surface reported is
/// s = ė + (kp/kd)·e.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Pd<T: Real> {
    kp: T,
    kd: T,
    /// 1/b (1 for position).
    inv_b: T,
}

impl<T: Real> Pd<T> {
    fn law(&self, e: &AxisError<T>) -> Demand<T> {
        Demand {
            v: (e.acc_d - self.kp * e.e - self.kd * e.e_dot) * self.inv_b,
            s: e.e_dot + self.kp / self.kd * e.e,
        }
    }
}

impl<T: Real> PositionLaw<T> for Pd<T> {
    fn demand<const LEAKY: bool>(
        &mut self,
        e: &AxisError<T>,
        _step: &AdaptStep<T, LEAKY>,
    ) -> Demand<T> {
        self.law(e)
    }
}

impl<T: Real> AttitudeLaw<T> for Pd<T> {
    fn input(&self, e: &AxisError<T>, _r: &Vector3<T>) -> Demand<T> {
        self.law(e)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct PdLaws;

impl<T: Real> Laws<T> for PdLaws {
    type Position = Pd<T>;
    type Attitude = Pd<T>;
}

type PdController<T> = Cascade<T, PdLaws>;

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Position poles a double −2 rad/s (kp = 4, kd = 4), attitude a double
/// −20 rad/s (kp = 400, kd = 40): ten times faster, the usual cascade
/// separation; the command filter at 50 rad/s.
fn pd_with<T: Real>(
    params: &Params<T>,
    filter_omega: T,
) -> Result<PdController<T>, ConfigError<T>> {
    let k = params.coeffs();
    let pos = [Pd {
        kp: c(4.0),
        kd: c(4.0),
        inv_b: T::one(),
    }; 3];
    let att = [k.b1, k.b2, k.b3].map(|b| Pd {
        kp: c(400.0),
        kd: c(40.0),
        inv_b: T::one() / b,
    });
    let options = CascadeOptions {
        filter_omega,
        ..CascadeOptions::new(Limits::for_params(params))
    };
    Cascade::from_laws(params, options, PdLaws, pos, att)
}

fn pd<T: Real>(params: &Params<T>) -> PdController<T> {
    pd_with(params, c(50.0)).unwrap()
}

/// Nothing but PD on each axis, through the shared cascade, holds a hover
/// target: from 0.58 m away, at rest and level, the position error decays
/// as (1 + 2t)·e^{−2t} on the nominal model, 2.5·10⁻⁸ m after 10 s; the
/// lag of the attitude loop and the command filter slows it a little, and
/// the uncancelled drag and couplings are tiny. Measured: 1.2·10⁻⁷ m
/// (bound: 1 cm).
#[test]
fn a_pd_controller_written_as_axis_laws_flies_a_hover() {
    let params = Params::<f64>::paper();
    let target = Vector3::new(0.0, 0.0, 1.0);
    let start = State {
        pos: Vector3::new(0.3, -0.2, 0.6),
        ..State::zero()
    };
    let mut controller = pd(&params);
    assert!(controller.estimate_names().is_empty());
    let mut steps = 0;
    let end = fly(
        &params,
        &mut controller,
        &Hover {
            pos: target,
            yaw: 0.0,
        },
        &NoDisturbance,
        start,
        1e-3,
        10_000,
        |s| {
            steps += 1;
            assert!(s.output.is_finite(), "t = {}: {:?}", s.t, s.output);
            assert!(!s.output.limits.invalid_input);
            assert!(!s.output.limits.adaptation_frozen, "nothing adapts");
            assert!(s.estimates.as_slice().is_empty());
        },
    );
    assert_eq!(steps, 10_000);
    let error = (end.pos - target).norm();
    println!("PD hover error after 10 s: {error:e} m");
    assert!(error < 0.01, "PD hover error after 10 s: {error} m");
    assert!(end.att.norm() < 1e-3 && end.vel.norm() < 1e-3, "{end:?}");
}

/// The cascade checks what it is built from: the parameters, the limits,
/// the adaptation options and the filter frequency, named as for the
/// crate's controllers.
#[test]
fn from_laws_refuses_bad_options() {
    let params = Params::<f64>::paper();
    let err = pd_with(&params, 0.0).unwrap_err();
    assert_eq!(
        (err.section, err.field, err.index, err.problem),
        (Section::Gains, "filter_omega", None, Problem::NotPositive)
    );
    let bad = Params { iz: -2.5, ..params };
    assert_eq!(pd_with(&bad, 50.0).unwrap_err().field, "iz");
    let k = params.coeffs();
    let pos = [Pd {
        kp: 4.0,
        kd: 4.0,
        inv_b: 1.0,
    }; 3];
    let att = [Pd {
        kp: 400.0,
        kd: 40.0,
        inv_b: 1.0 / k.b1,
    }; 3];
    let mut options = CascadeOptions::new(Limits::for_params(&params));
    options.limits.torque_max.y = f64::NAN;
    let err = Cascade::from_laws(&params, options, PdLaws, pos, att).unwrap_err();
    assert_eq!(
        (err.section, err.field, err.index),
        (Section::Limits, "torque_max", Some(1))
    );
    let mut options = CascadeOptions::new(Limits::for_params(&params));
    options.adaptation.dead_zone = -1.0;
    let err = Cascade::from_laws(&params, options, PdLaws, pos, att).unwrap_err();
    assert_eq!((err.section, err.field), (Section::Adaptation, "dead_zone"));
}

/// Every number of an output, as the bits of its f64 value (f32 → f64 is
/// exact), and the limit flags.
fn bits<T: Real>(o: &ControlOutput<T>) -> (Vec<u64>, quadsmc_core::LimitFlags) {
    let numbers = o
        .inputs
        .iter()
        .chain(o.attitude_ref.iter())
        .chain(o.attitude_rate_ref.iter())
        .chain(o.s_pos.iter())
        .chain(o.s_att.iter())
        .map(|x| to64(*x).to_bits())
        .collect();
    (numbers, o.limits)
}

/// `step` against `position_step` then `attitude_step` with the same dt,
/// from the same state, over 2000 steps of the paper scenario flown by
/// `step`'s outputs: equal to the bit, and the two controllers equal after
/// every step.
fn step_is_the_two_loops<T: Real, C>(name: &str, fresh: C)
where
    C: Controller<T> + Copy + PartialEq + core::fmt::Debug,
{
    let params = Params::<T>::paper();
    let plant = Plant::new(&params);
    let actuator = Actuator::Ideal(Mixer::new(&params));
    let helix = Helix::paper();
    let disturbance = PaperSinusoids::paper();
    let dt: T = c(1e-3);
    let (mut one, mut two) = (fresh, fresh);
    let mut state = paper_initial_state::<T>();
    let mut t = T::zero();
    let mut limited = 0;
    for k in 0..2000 {
        let m = Measurement::from_state(&state);
        let reference = helix.reference(t);
        let out = one.step(&m, &reference, dt);
        let sp = two.position_step(&m, &reference, dt);
        let split = two.attitude_step(&m, &sp, dt);
        assert_eq!(bits(&out), bits(&split), "{name}, step {k}");
        assert_eq!(one, two, "{name}, step {k}: the controllers differ");
        assert_eq!(one.estimates(), two.estimates(), "{name}, step {k}");
        assert!(!out.limits.invalid_input, "{name}, step {k}");
        // The setpoint is what the output reports of the position loop.
        assert_eq!(sp.s_pos, out.s_pos, "{name}, step {k}");
        assert_eq!(sp.attitude.z, out.attitude_ref.z, "{name}, step {k}");
        assert_eq!(sp.yaw_rate, out.attitude_rate_ref.z, "{name}, step {k}");
        assert_eq!(sp.thrust, out.inputs.x, "{name}, step {k}");
        assert_eq!(
            (sp.limits.tilt, sp.limits.thrust),
            (out.limits.tilt, out.limits.thrust)
        );
        limited += usize::from(out.limits.tilt);
        state = step_plant(
            &plant,
            &disturbance,
            &actuator.apply(&out.inputs),
            t,
            &state,
            dt,
            1,
        );
        t += dt;
        assert!(state.is_finite(), "{name}: diverged at step {k}");
    }
    // The run covers the saturated transient too (tilt limit active).
    assert!(limited > 0, "{name}: the tilt limit never acted");
}

fn every_controller_step_is_the_two_loops<T: Real>() {
    let p = Params::<T>::paper();
    let leaky = AdaptationOptions {
        leakage: Leakage::Sigma(c(0.05)),
        dead_zone: c(1e-3),
    };
    let limits = Limits::for_params(&p);
    let pc_leaky = ProposedController::new(
        &p,
        PcGains::paper(),
        PcBounds::default(),
        CascadeOptions {
            adaptation: leaky,
            mode: Mode::Robust,
            ..CascadeOptions::new(limits)
        },
    )
    .unwrap();
    step_is_the_two_loops("PC", ProposedController::paper(&p, Mode::Robust).unwrap());
    step_is_the_two_loops("PC leaky", pc_leaky);
    step_is_the_two_loops("SBC", Sbc::paper(&p).unwrap());
    step_is_the_two_loops("BSMC", Bsmc::paper(&p).unwrap());
    step_is_the_two_loops("ASMC", Asmc::paper(&p).unwrap());
    let asmc_leaky = Asmc::new(
        &p,
        quadsmc_core::AsmcGains::paper(),
        CascadeOptions {
            adaptation: leaky,
            ..CascadeOptions::new(limits)
        },
    )
    .unwrap();
    step_is_the_two_loops("ASMC leaky", asmc_leaky);
    step_is_the_two_loops("PD", pd(&p));
}

#[test]
fn step_is_position_step_then_attitude_step_bit_for_bit_f64() {
    every_controller_step_is_the_two_loops::<f64>();
}

#[test]
fn step_is_position_step_then_attitude_step_bit_for_bit_f32() {
    every_controller_step_is_the_two_loops::<f32>();
}

/// What a two-rate run of the paper scenario reaches.
struct TwoRate {
    /// ‖ξ − ξ_d‖ at 20 s (m).
    final_error: f64,
    /// max ‖ξ − ξ_d‖ over the second 10 s (m).
    late_error: f64,
}

/// The paper scenario (Table 3 initial state, helix, PaperSinusoids, 20 s)
/// with the position loop at 100 Hz and the attitude loop at 500 Hz, each
/// given its own period; the setpoint is held between position steps and
/// the inputs between attitude steps, and the plant is stepped at 1 kHz
/// (one RK4 step each).
fn two_rate<T: Real, C: Controller<T>>(mut controller: C) -> TwoRate {
    let params = Params::<T>::paper();
    let plant = Plant::new(&params);
    let actuator = Actuator::Ideal(Mixer::new(&params));
    let helix = Helix::paper();
    let disturbance = PaperSinusoids::paper();
    let h: T = c(1e-3);
    let (dt_pos, dt_att): (T, T) = (c(1e-2), c(2e-3));
    let mut state = paper_initial_state::<T>();
    let mut setpoint = None;
    let mut inputs = None;
    let mut late_error = 0.0_f64;
    for k in 0..20_000u32 {
        let t = h * c(f64::from(k));
        let m = Measurement::from_state(&state);
        if k % 10 == 0 {
            let sp = controller.position_step(&m, &helix.reference(t), dt_pos);
            assert!(!sp.limits.invalid_input);
            setpoint = Some(sp);
        }
        if k % 2 == 0 {
            let out = controller.attitude_step(&m, setpoint.as_ref().unwrap(), dt_att);
            assert!(out.is_finite() && !out.limits.invalid_input, "{out:?}");
            inputs = Some(actuator.apply(&out.inputs));
        }
        state = step_plant(
            &plant,
            &disturbance,
            inputs.as_ref().unwrap(),
            t,
            &state,
            h,
            1,
        );
        assert!(state.is_finite(), "diverged at step {k}");
        let error = to64((state.pos - helix.reference(t + h).pos).norm());
        if k >= 10_000 {
            late_error = late_error.max(error);
        }
    }
    let end = helix.reference(c(20.0));
    TwoRate {
        final_error: to64((state.pos - end.pos).norm()),
        late_error,
    }
}

/// Flight-controller rates (position 100 Hz, attitude 500 Hz) fly the
/// paper scenario with every controller. Measured, the worst error over
/// the second 10 s and the error at 20 s (f64 and f32 agree to 10⁻⁴ m):
///
/// | controller | late max | at 20 s | bound | at 1 kHz (tests/baselines.rs, tests/pc.rs) |
/// |---|---|---|---|---|
/// | PC   | 0.045 m | 0.038 m | 0.1 m   | 0.041 m |
/// | SBC  | 0.078 m | 0.034 m | 0.2 m   | 0.078 m |
/// | BSMC | 0.027 m | 0.016 m | 0.065 m | 0.016 m |
/// | ASMC | 0.020 m | 0.010 m | 0.05 m  | 0.020 m |
///
/// The bounds are 2.2–2.6 times the late maxima, all within 0.2 m of the
/// reference: the slower loops cost PC, SBC and ASMC almost nothing, and
/// BSMC's relay limit cycle (slower here) 1.7 times its error.
#[test]
fn two_rate_loops_fly_the_paper_scenario() {
    fn check<T: Real>() {
        let p = Params::<T>::paper();
        for (name, run, bound) in [
            (
                "PC",
                two_rate(ProposedController::paper(&p, Mode::Robust).unwrap()),
                0.1,
            ),
            ("SBC", two_rate(Sbc::paper(&p).unwrap()), 0.2),
            ("BSMC", two_rate(Bsmc::paper(&p).unwrap()), 0.065),
            ("ASMC", two_rate(Asmc::paper(&p).unwrap()), 0.05),
        ] {
            println!(
                "{name} ({}): late max {:.4} m, at 20 s {:.4} m",
                core::any::type_name::<T>(),
                run.late_error,
                run.final_error
            );
            assert!(
                run.late_error < bound && run.final_error < bound,
                "{name}: late max {} m, at 20 s {} m (bound {bound} m)",
                run.late_error,
                run.final_error
            );
        }
    }
    check::<f64>();
    check::<f32>();
}

/// Every controller at the edge of the usable range: 1.5·10⁶ m from the
/// reference (both positions within `MAX_INPUT_MAGNITUDE`), so that the
/// position surface s = ė + slope·e is beyond 10⁶. `step` flies it; the
/// two loops called in turn give the same output (the attitude loop does
/// not check `s_pos`, which it only passes through).
#[test]
fn attitude_step_takes_any_setpoint_of_its_position_step() {
    fn check<C: Controller<f64> + Copy>(name: &str, fresh: C) {
        let state = State {
            pos: Vector3::new(7.5e5, 0.0, 0.0),
            ..State::zero()
        };
        let reference = Hover {
            pos: Vector3::new(-7.5e5, 0.0, 0.0),
            yaw: 0.0,
        }
        .reference(0.0);
        let m = Measurement::from_state(&state);
        let (mut one, mut two) = (fresh, fresh);
        let out = one.step(&m, &reference, 1e-3);
        assert!(!out.limits.invalid_input, "{name}: step refused it");
        let sp = two.position_step(&m, &reference, 1e-3);
        assert!(!sp.limits.invalid_input, "{name}: position_step refused it");
        let split = two.attitude_step(&m, &sp, 1e-3);
        assert_eq!(bits(&out), bits(&split), "{name}: s_pos = {}", sp.s_pos);
    }
    let p = Params::<f64>::paper();
    check("PC", ProposedController::paper(&p, Mode::Robust).unwrap());
    check("SBC", Sbc::paper(&p).unwrap());
    check("BSMC", Bsmc::paper(&p).unwrap());
    check("ASMC", Asmc::paper(&p).unwrap());
}

/// `position_step` documents the safe setpoint for unusable input as
/// holding the measured yaw (0 only if the yaw itself is unusable), also
/// when the refused part is dt.
#[test]
fn position_step_holds_the_measured_yaw_on_a_bad_dt() {
    let p = Params::<f64>::paper();
    let mut pc = ProposedController::paper(&p, Mode::Robust).unwrap();
    let state = State {
        att: Vector3::new(0.0, 0.0, 1.0),
        ..State::zero()
    };
    let reference = Hover {
        pos: Vector3::zeros(),
        yaw: 1.0,
    }
    .reference(0.0);
    let sp = pc.position_step(&Measurement::from_state(&state), &reference, 0.0);
    assert!(sp.limits.invalid_input);
    assert_eq!(sp.attitude, Vector3::new(0.0, 0.0, 1.0));
}

/// The actuators' saturation pauses exactly the channels it names, like
/// the controller's own limits, until it is cleared; `reset` clears it.
#[test]
fn actuator_saturation_pauses_the_channels_it_names() {
    use quadsmc_core::ActuatorSaturation;
    let p = Params::<f64>::paper();
    let state = State {
        pos: Vector3::new(0.3, -0.2, 0.8),
        att: Vector3::new(0.05, -0.04, 0.03),
        rate: Vector3::new(0.2, -0.1, 0.05),
        ..State::zero()
    };
    let m = Measurement::from_state(&state);
    let reference = Hover {
        pos: Vector3::new(0.0, 0.0, 1.0),
        yaw: 0.0,
    }
    .reference(0.0);
    let estimates = |pc: &ProposedController<f64>| pc.estimates().as_slice().to_vec();
    let fresh = ProposedController::paper(&p, Mode::Robust).unwrap();
    let initial = estimates(&fresh);
    // Names of the estimates: roll's d̂ are 0..4, Δ̂1..Δ̂3 12..15, the
    // position's Δ̂4..Δ̂6 15..18, â 18..21, μ̂ 21..24.
    let roll = [0, 1, 2, 3, 12];
    let pitch = [4, 5, 6, 7, 13];
    let z = [17, 20];

    let mut cut = fresh;
    cut.set_actuator_saturation(ActuatorSaturation {
        torque: [true, false, false],
        thrust: true,
    });
    let out = cut.step(&m, &reference, 1e-3);
    assert!(out.limits.adaptation_frozen);
    assert_eq!(
        out.limits.torque, [false; 3],
        "the controller's own limits did not act"
    );
    let after = estimates(&cut);
    for i in roll.iter().chain(&z) {
        assert_eq!(
            after[*i],
            initial[*i],
            "{} adapted under saturation",
            cut.estimate_names()[*i]
        );
    }
    assert!(
        pitch.iter().any(|&i| after[i] != initial[i]),
        "pitch must adapt"
    );

    // Cleared, roll adapts again; after reset nothing is held either.
    cut.set_actuator_saturation(ActuatorSaturation::default());
    cut.step(&m, &reference, 1e-3);
    assert!(roll.iter().any(|&i| estimates(&cut)[i] != after[i]));
    let mut reset = fresh;
    reset.set_actuator_saturation(ActuatorSaturation {
        torque: [true; 3],
        thrust: true,
    });
    reset.reset();
    let mut free = fresh;
    assert_eq!(
        bits(&reset.step(&m, &reference, 1e-3)),
        bits(&free.step(&m, &reference, 1e-3))
    );
}
