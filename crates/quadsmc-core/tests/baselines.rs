//! The paper's three baselines (SBC, BSMC, ASMC) in closed loop on the
//! paper's scenario and on analytic cases. Every bound below was measured
//! first; the comment next to it gives the measurement and why the figure
//! is what it is.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

mod common;

use common::{fly, paper_initial_state, Sample};
use nalgebra::{Vector3, Vector4};
use quadsmc_core::control::asmc::ESTIMATE_NAMES;
use quadsmc_core::{
    Asmc, AsmcGains, Bsmc, Controller, Helix, Hover, Measurement, Mode, NoDisturbance,
    PaperSinusoids, Params, ProposedController, Real, Sbc, SbcGains, State, Trajectory,
};

const DT: f64 = 1e-3;
const STEPS: usize = 20_000;
/// Start of the steady state: the second half of the paper's 20 s.
const LATE: f64 = 10.0;

fn to64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

/// What a run on the paper's scenario shows from [`LATE`] on.
struct PaperRun {
    /// Steps flown (the loop stops early on a non-finite state).
    steps: usize,
    /// max ‖ξ − ξ_d‖ (m).
    late_error: f64,
    /// Sign changes of s_φ = z2_φ, i.e. of BSMC's roll switching term.
    roll_switches: usize,
    /// Total variation Σ|u2(k) − u2(k−1)| (N).
    u2_variation: f64,
}

/// The paper scenario (Helix::paper, PaperSinusoids::paper, Table 3's
/// initial state, dt = 1 ms, 20 000 steps, ideal actuator), calling
/// `visit` after each step.
fn paper_run<T: Real, C: Controller<T>>(
    controller: &mut C,
    mut visit: impl FnMut(&Sample<T>),
) -> PaperRun {
    let params = Params::<T>::paper();
    let mut run = PaperRun {
        steps: 0,
        late_error: 0.0,
        roll_switches: 0,
        u2_variation: 0.0,
    };
    let mut previous: Option<(f64, f64)> = None;
    fly(
        &params,
        controller,
        &Helix::paper(),
        &PaperSinusoids::paper(),
        paper_initial_state(),
        nalgebra::convert(DT),
        STEPS,
        |s| {
            run.steps += 1;
            assert!(!s.output.limits.invalid_input, "at t = {:?}", s.t);
            let (s_phi, u2) = (to64(s.output.s_att.x), to64(s.output.inputs.y));
            if to64(s.t) >= LATE {
                run.late_error = run.late_error.max(to64(s.pos_error));
                if let Some((s_prev, u2_prev)) = previous {
                    run.roll_switches += usize::from(s_phi * s_prev < 0.0);
                    run.u2_variation += (u2 - u2_prev).abs();
                }
            }
            previous = Some((s_phi, u2));
            visit(s);
        },
    );
    run
}

/// Flies the paper scenario and checks that it neither diverges nor
/// leaves `bound` after 10 s.
fn assert_tracks<T: Real, C: Controller<T>>(mut controller: C, bound: f64) {
    let run = paper_run(&mut controller, |_| {});
    assert_eq!(run.steps, STEPS, "diverged");
    assert!(
        run.late_error < bound,
        "{}: max position error after 10 s: {} m",
        core::any::type_name::<C>(),
        run.late_error
    );
}

/// SBC compensates no Δ, so after the transient what is left is the
/// nominal error dynamics driven by Δ4..6 = sin(t + 0.1):
/// e = Δ/(s² + (k1 + k2)s + 1 + k1·k2) at s = i, i.e. |e| = 1/|k1·k2 + i(k1 + k2)|
/// = 0.035 m (x), 0.018 m (y), 0.067 m (z), 0.077 m together (the three
/// are in phase). Measured: 0.078 m (f64), 0.078 m (f32), per axis 0.036,
/// 0.018, 0.067 m — the prediction. 0.1 m is that with margin for the
/// cascade lag.
const SBC_LATE_BOUND: f64 = 0.1;

#[test]
fn sbc_tracks_the_paper_helix_within_its_uncompensated_disturbance_response() {
    assert_tracks(Sbc::<f64>::paper(&Params::paper()).unwrap(), SBC_LATE_BOUND);
    assert_tracks(Sbc::<f32>::paper(&Params::paper()).unwrap(), SBC_LATE_BOUND);
}

/// BSMC's switch (k_s = 1.5 > |Δ| = 1) acts on u1 directly, so z slides
/// and keeps 3.4 mm; on x and y it acts through the tilt, the command
/// filter and the attitude loop, and that lag turns it into a relay limit
/// cycle that rejects Δ4,5 only in part (12 mm per axis). Measured: 0.016 m
/// (f64 and f32). 0.04 m (2.5×) bounds it; the limit cycle makes the exact
/// figure sensitive to rounding.
const BSMC_LATE_BOUND: f64 = 0.04;

#[test]
fn bsmc_tracks_the_paper_helix() {
    assert_tracks(
        Bsmc::<f64>::paper(&Params::paper()).unwrap(),
        BSMC_LATE_BOUND,
    );
    assert_tracks(
        Bsmc::<f32>::paper(&Params::paper()).unwrap(),
        BSMC_LATE_BOUND,
    );
}

/// ASMC's position gains k̂ₓ, k̂_y, k̂_z end at 0.6..0.9 m/s², still below
/// |Δ4..6| ≤ 1, so the switch does not dominate Δ everywhere yet: the error
/// sits between BSMC's and SBC's, 11..14 mm per axis. Measured: 0.020 m
/// (f64 and f32). 0.05 m is 2.5 times that.
const ASMC_LATE_BOUND: f64 = 0.05;

#[test]
fn asmc_tracks_the_paper_helix() {
    assert_tracks(
        Asmc::<f64>::paper(&Params::paper()).unwrap(),
        ASMC_LATE_BOUND,
    );
    assert_tracks(
        Asmc::<f32>::paper(&Params::paper()).unwrap(),
        ASMC_LATE_BOUND,
    );
}

/// Hover at (0, 0, 1) without disturbance from an offset, tilted, moving
/// start; returns the worst position error over the last 10 s and the final
/// state.
fn hover_run<C: Controller<f64>>(controller: &mut C) -> (f64, State<f64>) {
    let target = Vector3::new(0.0, 0.0, 1.0);
    let start = State {
        pos: Vector3::new(0.4, -0.3, 0.6),
        att: Vector3::new(0.05, -0.03, 0.1),
        vel: Vector3::new(0.1, 0.0, -0.1),
        rate: Vector3::zeros(),
    };
    let mut late = 0.0_f64;
    let end = fly(
        &Params::paper(),
        controller,
        &Hover {
            pos: target,
            yaw: 0.0,
        },
        &NoDisturbance,
        start,
        DT,
        STEPS,
        |s| {
            if s.t >= LATE {
                late = late.max((s.state.pos - target).norm());
            }
        },
    );
    (late, end)
}

/// The controller's model is the plant, so V = ½z1² + ½z2² decays on
/// every channel and the error goes to zero at the slowest closed-loop
/// pole, ≈ −1.03 (y: s² + 41s + 41 has −1.025, x −1.053): from 0.5 m,
/// 0.5·e^{−1.03·20} ≈ 6·10⁻¹⁰ m after 20 s. Measured: 5.9·10⁻¹⁰ m.
#[test]
fn sbc_converges_to_a_hover_target_without_disturbance() {
    let mut sbc = Sbc::paper(&Params::paper()).unwrap();
    let (_, end) = hover_run(&mut sbc);
    let error = (end.pos - Vector3::new(0.0, 0.0, 1.0)).norm();
    assert!(error < 1e-8, "SBC hover error after 20 s: {error} m");
    assert!(end.att.norm() < 1e-8 && end.vel.norm() < 1e-8);
}

/// Pure altitude: level, at rest, 0.5 m below the target. Nothing excites
/// roll, pitch or yaw (u2 = u3 = u4 = 0, Ω = 0, u1 = u_z within the
/// thrust limits), so e_z obeys ë + (k1 + k2)ė + (1 + k1·k2)e = 0 exactly
/// but for the zero-order hold: e(t) = A·e^{r1·t} + B·e^{r2·t} with r1,2
/// the roots (−1.11, −9.89 for k1 = 1, k2 = 10), e(0) = −0.5, ė(0) = 0.
/// The hold delays the input by about dt/2, an O(dt) change of the poles.
/// Measured largest gap over 5 s: 2.1·10⁻⁴ m (4·10⁻⁴ of e(0)); 1 mm bounds
/// it.
#[test]
fn sbc_altitude_error_follows_its_nominal_poles() {
    let params = Params::<f64>::paper();
    let gains = SbcGains::<f64>::paper();
    let (k1, k2) = (gains.k1_pos.z, gains.k2_pos.z);
    let (b, c) = (k1 + k2, 1.0 + k1 * k2);
    let root = (b * b - 4.0 * c).sqrt();
    let (r1, r2) = ((-b + root) / 2.0, (-b - root) / 2.0);
    let e0 = -0.5;
    let (a, bb) = (e0 * r2 / (r2 - r1), -e0 * r1 / (r2 - r1));
    let target = Vector3::new(0.0, 0.0, 1.0);
    let mut sbc = Sbc::paper(&params).unwrap();
    let mut worst = 0.0_f64;
    fly(
        &params,
        &mut sbc,
        &Hover {
            pos: target,
            yaw: 0.0,
        },
        &NoDisturbance,
        State {
            pos: Vector3::new(0.0, 0.0, 1.0 + e0),
            ..State::zero()
        },
        DT,
        5_000,
        |s| {
            let exact = a * (r1 * s.t).exp() + bb * (r2 * s.t).exp();
            worst = worst.max((s.state.pos.z - target.z - exact).abs());
            assert_eq!(s.state.att, Vector3::zeros());
            assert_eq!(s.state.pos.x, 0.0);
            assert!(!s.output.limits.thrust);
        },
    );
    assert!(
        worst < 1e-3,
        "altitude departs from the nominal poles by {worst} m"
    );
}

/// Without Δ BSMC's switch has nothing to reject and keeps switching: z
/// slides at the control rate (micrometres), while on x and y the relay
/// through the cascade's lag settles into a limit cycle that rocks roll and
/// pitch by about ±k_s·m/u1 ≈ ±0.15 rad and keeps the position within
/// about a millimetre. Measured: 1.1·10⁻³ m over the last 10 s; 5 mm
/// bounds it. ASMC's k̂ stopped growing once the transient was over
/// (they grow with |s| only), so its switch is small: 4.7·10⁻⁵ m measured,
/// 5·10⁻⁴ m bound.
#[test]
fn sliding_baselines_hold_a_hover_target_within_their_chattering() {
    let params = Params::<f64>::paper();
    let (bsmc_late, bsmc_end) = hover_run(&mut Bsmc::paper(&params).unwrap());
    assert!(bsmc_late < 5e-3, "BSMC hover error: {bsmc_late} m");
    assert!(bsmc_end.att.x.abs() < 0.3 && bsmc_end.att.z.abs() < 1e-3);
    let (asmc_late, _) = hover_run(&mut Asmc::paper(&params).unwrap());
    assert!(asmc_late < 5e-4, "ASMC hover error: {asmc_late} m");
}

#[test]
fn unusable_input_gives_the_safe_output_and_changes_nothing() {
    fn check<C: Controller<f64> + Clone + PartialEq + core::fmt::Debug>(mut controller: C) {
        let params = Params::<f64>::paper();
        // Move the controller off its constructed state first.
        fly(
            &params,
            &mut controller,
            &Helix::paper(),
            &PaperSinusoids::paper(),
            paper_initial_state(),
            DT,
            200,
            |_| {},
        );
        let before = controller.clone();
        let reference = Helix::paper().reference(0.2);
        let mut bad = paper_initial_state::<f64>();
        bad.rate.x = f64::NAN;
        let mut nan_ref = reference;
        nan_ref.pos.y = f64::NAN;
        for (state, reference, dt) in [
            (bad, reference, DT),
            (paper_initial_state(), nan_ref, DT),
            (paper_initial_state(), reference, 0.0),
            (paper_initial_state(), reference, f64::INFINITY),
        ] {
            let out = controller.step(&Measurement::from_state(&state), &reference, dt);
            assert!(out.limits.invalid_input);
            assert_eq!(out.inputs, Vector4::new(params.weight(), 0.0, 0.0, 0.0));
            assert_eq!(out.attitude_ref, Vector3::zeros());
            assert_eq!(controller, before);
        }
    }
    let params = Params::<f64>::paper();
    check(Sbc::paper(&params).unwrap());
    check(Bsmc::paper(&params).unwrap());
    check(Asmc::paper(&params).unwrap());
    // ASMC's estimates (grown over the paper run) survive unusable input.
    let mut asmc = Asmc::paper(&params).unwrap();
    paper_run(&mut asmc, |_| {});
    let before = asmc.estimates();
    let mut bad = paper_initial_state::<f64>();
    bad.att.y = f64::NAN;
    let m = Measurement::from_state(&bad);
    let out = asmc.step(&m, &Helix::paper().reference(0.0), DT);
    assert!(out.limits.invalid_input);
    assert_eq!(asmc.estimates(), before);
    assert!(before.as_slice()[0] > 0.0);
}

/// The chattering of Table 4, counted over the second 10 s.
///
/// BSMC's roll switch −k_s·sign(z2_φ) changes sign 1381 times (138 per
/// second; PC's s_φ: 33 times). The total variation of u2 is 6.7·10⁶ N for
/// BSMC against 46 N for PC: the roll switch alone accounts for
/// 2·k_s·1381 ≈ 4·10³ N; the rest is the z switch (±m·k_s = ±3 N on u1,
/// every other step) and the x, y relay reaching φd, θd through the
/// attitude command and entering u2 through the command filter's φ̈d, which
/// passes jumps of its input straight through (ω² = 2500 s⁻²), divided by
/// b1 = 0.16. ASMC's total variation is 7.9·10⁵ N (its k̂ are smaller than
/// k_s on x, y, z) and SBC's 5.7 N. Bounds: ≥ 50 switches per second, and
/// BSMC ≥ 1000 × PC and > ASMC > 100 × PC.
#[test]
fn bsmc_chatters_and_pc_does_not() {
    let params = Params::<f64>::paper();
    let bsmc = paper_run(&mut Bsmc::paper(&params).unwrap(), |_| {});
    let asmc = paper_run(&mut Asmc::paper(&params).unwrap(), |_| {});
    let pc = paper_run(
        &mut ProposedController::paper(&params, Mode::Robust).unwrap(),
        |_| {},
    );
    let per_second = bsmc.roll_switches as f64 / (STEPS as f64 * DT - LATE);
    assert!(
        per_second >= 50.0,
        "BSMC's roll switch changed sign {per_second} times per second"
    );
    assert!(bsmc.roll_switches > 10 * pc.roll_switches);
    let (b, a, p) = (bsmc.u2_variation, asmc.u2_variation, pc.u2_variation);
    assert!(
        b > 1000.0 * p,
        "total variation of u2: BSMC {b} N, PC {p} N"
    );
    assert!(b > a && a > 100.0 * p, "BSMC {b} N, ASMC {a} N, PC {p} N");
}

/// k̂̇ = γ_k·|s| ≥ 0 with projection: from 0, never decreasing, inside
/// [0, k_max], unchanged on an axis whose output is saturated, and grown on
/// every axis by the end. Measured at 10 s: k̂ₓ, k̂_y, k̂_z = 0.54, 0.34,
/// 0.75 m/s², k̂_φ, k̂_θ = 2.2, 2.8 N, k̂_ψ = 0.90 N·m; at 20 s: 0.84, 0.61,
/// 0.89 m/s², k̂_φ = k̂_θ = 5 N = k_max (reached at 19.1 s and 16.2 s,
/// driven by the chattering of s_φ, s_θ that the position switch feeds into
/// the attitude references), k̂_ψ = 0.97 N·m; f32 agrees to 10⁻³.
#[test]
fn asmc_switching_gains_grow_from_zero_and_stay_in_their_box() {
    fn check<T: Real>() {
        let params = Params::<T>::paper();
        let mut asmc = Asmc::<T>::paper(&params).unwrap();
        assert_eq!(asmc.estimates().as_slice(), &[T::zero(); 6]);
        assert_eq!(asmc.estimate_names(), &ESTIMATE_NAMES);
        let g: AsmcGains<T> = *asmc.gains();
        let k_max: Vec<f64> = g
            .k_max_pos
            .iter()
            .chain(g.k_max_att.iter())
            .map(|k| to64(*k))
            .collect();
        let mut previous = [0.0_f64; 6];
        paper_run(&mut asmc, |s| {
            let k: Vec<f64> = s.estimates.as_slice().iter().map(|k| to64(*k)).collect();
            assert_eq!(k.len(), ESTIMATE_NAMES.len());
            for i in 0..6 {
                assert!(
                    k[i] >= previous[i] && k[i] <= k_max[i],
                    "{} = {} (was {}) at t = {:?}",
                    ESTIMATE_NAMES[i],
                    k[i],
                    previous[i],
                    s.t
                );
            }
            if s.output.limits.tilt {
                assert_eq!(k[..2], previous[..2], "k̂ₓ, k̂_y moved under the tilt limit");
            }
            previous.copy_from_slice(&k);
        });
        for (name, k) in ESTIMATE_NAMES.iter().zip(previous) {
            assert!(k > 0.1, "{name} = {k} did not grow");
        }
    }
    check::<f64>();
    check::<f32>();
}

/// At rest on the target with Δ = 0 every surface is exactly zero, so
/// sign(s) = 0, k̂ stays 0 and nothing moves: the growth above is the
/// disturbance's and the transient's doing.
#[test]
fn asmc_switching_gains_stay_zero_at_rest_on_target() {
    let params = Params::<f64>::paper();
    let target = Vector3::new(1.0, -2.0, 3.0);
    let start = State {
        pos: target,
        ..State::zero()
    };
    let mut asmc = Asmc::paper(&params).unwrap();
    let end = fly(
        &params,
        &mut asmc,
        &Hover {
            pos: target,
            yaw: 0.0,
        },
        &NoDisturbance,
        start,
        DT,
        2_000,
        |_| {},
    );
    assert_eq!(asmc.estimates().as_slice(), &[0.0; 6]);
    assert_eq!(end, start);
}

#[test]
fn reset_returns_to_the_constructed_controller() {
    fn check<C: Controller<f64> + Copy + PartialEq + core::fmt::Debug>(fresh: C) {
        let mut controller = fresh;
        paper_run(&mut controller, |_| {});
        assert_ne!(controller, fresh);
        controller.reset();
        assert_eq!(controller, fresh);
    }
    let params = Params::<f64>::paper();
    check(Sbc::paper(&params).unwrap());
    check(Bsmc::paper(&params).unwrap());
    check(Asmc::paper(&params).unwrap());
    assert!(Sbc::paper(&params).unwrap().estimate_names().is_empty());
    assert!(Bsmc::paper(&params).unwrap().estimate_names().is_empty());
    assert!(Sbc::paper(&params)
        .unwrap()
        .estimates()
        .as_slice()
        .is_empty());
}
