//! Scenario files: the built-in paper scenario is Table 3, and every
//! malformed file fails with the field path and the value.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use quadsmc_sim::scenario::{ActuatorKind, TrajectorySpec};
use quadsmc_sim::{ControllerKind, Scenario};

const PAPER: &str = include_str!("../../../scenarios/paper.toml");

#[test]
fn built_in_paper_scenario_is_table_3() {
    let s = Scenario::load("paper").expect("built-in");
    assert_eq!(s, Scenario::from_toml(PAPER).expect("file"));
    assert_eq!(
        (s.duration, s.control_rate, s.substeps, s.log_every),
        (20.0, 1000.0, 1, 1)
    );
    assert_eq!(s.vehicle.params, quadsmc_core::Params::paper());
    assert_eq!(s.initial.pos, nalgebra::Vector3::new(0.5, 0.5, 0.0));
    assert_eq!(s.initial.att, nalgebra::Vector3::repeat(0.05));
    assert_eq!(s.initial.vel, nalgebra::Vector3::new(0.0, 0.0, 0.01));
    let table_3 = quadsmc_core::State::<f64>::paper();
    assert_eq!(
        (s.initial.pos, s.initial.att, s.initial.vel),
        (table_3.pos, table_3.att, table_3.vel)
    );
    assert_eq!(
        s.trajectory,
        TrajectorySpec::Helix(quadsmc_core::Helix::paper())
    );
    assert_eq!(s.controller, ControllerKind::Pc);
    assert_eq!(s.actuator, ActuatorKind::Ideal);
    assert_eq!(s.tuning, quadsmc_sim::controllers::Tuning::paper());
}

/// A duration set after loading (the CLI's `--duration`, Python's
/// `duration=`) is refused as the file's would be.
#[test]
fn a_later_duration_is_checked_as_the_files() {
    let mut s = Scenario::from_toml(PAPER).unwrap();
    let err = s.set_duration(1e9).unwrap_err().to_string();
    assert!(
        err.starts_with("field `duration` = 1e9: makes 1e12"),
        "{err}"
    );
    assert_eq!(
        s.duration, 20.0,
        "a refused duration leaves the scenario as it was"
    );
    assert_eq!(
        s.set_duration(f64::NAN).unwrap_err().to_string(),
        "field `duration` = NaN: must be finite"
    );
    s.set_duration(1999.9).unwrap();
    assert_eq!(s.duration, 1999.9);
}

/// `gain_rule = "scaled"` gives the rule's gains and the rotors' limits;
/// a file's own values replace the rule's, one field at a time.
#[test]
fn the_scaled_gain_rule_and_its_overrides() {
    use quadsmc_core::model::vehicle::Vehicle;
    use quadsmc_core::tuning::scaling::Scaling;
    use quadsmc_sim::controllers::{GainRule, Tuning};
    let text = PAPER
        .replace("preset = \"paper\"", "preset = \"x500\"")
        .replace(
            "mode = \"robust\"",
            "mode = \"robust\"\ngain_rule = \"scaled\"",
        );
    let s = Scenario::from_toml(&text).unwrap();
    let scaling = Scaling::new(&Vehicle::x500(), 1000.0, 1000.0).unwrap();
    assert_eq!(s.gain_rule, GainRule::Scaled);
    assert_eq!(s.tuning, Tuning::scaled(&scaling));
    assert_eq!(s.options.limits, scaling.limits);
    assert_eq!(s.options.filter_omega, 50.0 * scaling.bandwidths.attitude);
    let overridden = format!(
        "{text}\n[controller.pc]\nbeta = [1.0, 2.0, 3.0]\n[controller.bounds]\nmu_max = 0.5\n\
         [controller.adaptation]\ndead_zone = 0.01\n[controller.bsmc]\nk_s_att = [0.1, 0.2, 0.3]\n\
         [limits]\nthrust_max = 30.0\n"
    );
    let o = Scenario::from_toml(&overridden).unwrap();
    let mut want = Tuning::scaled(&scaling);
    want.pc.beta = nalgebra::Vector3::new(1.0, 2.0, 3.0);
    want.bounds.mu_max = 0.5;
    want.switching.k_s_att = nalgebra::Vector3::new(0.1, 0.2, 0.3);
    assert_eq!(o.tuning, want);
    assert_eq!(o.options.adaptation.dead_zone, 0.01);
    assert_eq!(o.options.limits.thrust_max, 30.0);
    assert_eq!(o.options.limits.torque_max, scaling.limits.torque_max);
    // Each loop's σ set by hand: the rule's gains for those bandwidths.
    let by_hand = text.replace(
        "gain_rule = \"scaled\"",
        "gain_rule = \"scaled\"\nsigma_att = 0.5\nsigma_pos = 0.25",
    );
    let h = Scenario::from_toml(&by_hand).unwrap();
    let mut slower = scaling;
    slower.bandwidths.attitude = 0.5;
    slower.bandwidths.position = 0.25;
    assert_eq!(h.tuning, Tuning::scaled(&slower));
    assert_eq!(h.options.filter_omega, 25.0);
    assert_eq!(h.tuning.pc.surfaces.c_att.y, 9.0);
    assert_eq!(h.tuning.pc.surfaces.c_pos.y, 10.0);
}

/// The command filter is every controller's, so its ω is a key of
/// `[controller]`, read into the shared options; `[controller.pc]` no
/// longer has it.
#[test]
fn the_filter_frequency_is_the_controllers_option() {
    let s = Scenario::from_toml(&edited(
        "mode = \"robust\"",
        "mode = \"robust\"\nfilter_omega = 80.0",
    ))
    .unwrap();
    assert_eq!(s.options.filter_omega, 80.0);
    let old_place = error_of(&edited("", "[controller.pc]\nfilter_omega = 80.0"));
    assert!(
        old_place.starts_with("field `controller.pc.filter_omega`: unknown field `filter_omega`"),
        "{old_place}"
    );
    let bad = error_of(&edited(
        "mode = \"robust\"",
        "mode = \"robust\"\nfilter_omega = 0.0",
    ));
    assert_eq!(bad, "field `controller.filter_omega` = 0: must be > 0");
}

/// The paper scenario with one line replaced (or appended when `old` is empty).
fn edited(old: &str, new: &str) -> String {
    if old.is_empty() {
        format!("{PAPER}\n{new}\n")
    } else {
        assert!(PAPER.contains(old), "{old}");
        PAPER.replacen(old, new, 1)
    }
}

fn error_of(text: &str) -> String {
    Scenario::from_toml(text)
        .expect_err("must be rejected")
        .to_string()
}

#[test]
fn malformed_scenarios_name_the_field_and_the_value() {
    let cases = [
        (
            edited("duration = 20.0", "duration = -1.0"),
            "field `duration` = -1: must be > 0",
        ),
        (
            edited("duration = 20.0", "duration = 0.0"),
            "field `duration` = 0: must be > 0",
        ),
        (
            edited("duration = 20.0", "duration = nan"),
            "field `duration` = NaN: must be finite",
        ),
        (
            edited("control_rate = 1000.0", "control_rate = 0.0"),
            "field `control_rate` = 0: must be > 0",
        ),
        (
            edited("physics_rate = 1000.0", "physics_rate = 1500.0"),
            "field `physics_rate` = 1500: must be control_rate times a whole number in 1..=1000",
        ),
        (
            edited("log_every = 1 ", "log_every = 0 "),
            "field `log_every` = 0: must be >= 1",
        ),
        (
            edited("preset = \"paper\"", "preset = \"paper\"\nmass = -2.0"),
            "field `vehicle.mass` = -2: must be > 0",
        ),
        (
            edited("preset = \"paper\"", "preset = \"hummingbird\""),
            "field `vehicle.preset` = \"hummingbird\": must be \"paper\", \"crazyflie\" or \"x500\"",
        ),
        (
            edited("preset = \"paper\"", "preset = \"paper\"\nframe = \"h\""),
            "field `vehicle.frame` = \"h\": must be \"plus\" or \"x\"",
        ),
        (
            edited("preset = \"paper\"", "preset = \"paper\"\ntau_up = 0.0"),
            "field `vehicle.tau_up` = 0: must be > 0",
        ),
        (
            edited("seed = 0", "seed = 0\nplant = \"rigid-body\"")
                .replace("[actuator]\nkind = \"ideal\"", "")
                .replace("preset = \"paper\"", "preset = \"paper\"\ntau_up = 1e-4"),
            "field `vehicle.tau_up` = 0.0001: must be at least the physics step 1/physics_rate",
        ),
        (
            edited("seed = 0", "seed = 0\nplant = \"euler\""),
            "field `plant` = \"euler\": must be \"paper\" or \"rigid-body\"",
        ),
        (
            edited("seed = 0", "seed = 0\nplant = \"rigid-body\""),
            "field `actuator.kind` = \"ideal\": must be \"allocation\" or \"mixer\" with plant = \"rigid-body\"",
        ),
        (
            edited("name = \"pc\"", "name = \"pid\""),
            "field `controller.name` = \"pid\": must be one of pc, sbc, bsmc, asmc, se3, px4",
        ),
        (
            edited("mode = \"robust\"", "mode = \"fast\""),
            "field `controller.mode` = \"fast\": must be \"robust\" or \"as-printed\"",
        ),
        (
            edited("kind = \"ideal\"", "kind = \"perfect\""),
            "field `actuator.kind` = \"perfect\": must be \"ideal\" or \"mixer\" on the paper's plant",
        ),
        (
            edited("scale = 1.0", "scale = inf"),
            "field `disturbance[0].scale` = inf: must be finite",
        ),
        (
            edited("", "[limits]\ntilt_max_deg = 95.0"),
            "field `limits.tilt_max_deg` = 95: must be < 90",
        ),
        (
            edited("", "[limits]\ntilt_max_deg = 120.0"),
            "field `limits.tilt_max_deg` = 120: must be < 90",
        ),
        (
            edited("", "[controller.pc]\nc_att = [15.0, -1.0, 10.0]"),
            "field `controller.pc.c_att[1]` = -1: must be > 0",
        ),
        (
            edited("mode = \"robust\"", "mode = \"robust\"\ngain_rule = \"tuned\""),
            "field `controller.gain_rule` = \"tuned\": must be \"paper\" or \"scaled\"",
        ),
        (
            edited("", "[controller.bounds]\ndelta_att_max = [5.0, 5.0, -1.0]"),
            "field `controller.bounds.delta_att_max[2]` = -1: must be >= 0",
        ),
        (
            edited("", "[controller.bounds]\nd4_ratio = [2.0, 0.5]"),
            "field `controller.bounds.d4_ratio[1]` = 0.5: must exceed `d4_ratio[0]`",
        ),
        (
            edited("", "[controller.adaptation]\nleakage = 0.0"),
            "field `controller.adaptation.leakage` = 0: must be > 0",
        ),
        (
            edited("", "[controller.bsmc]\nk_s_pos = [1.0, nan, 1.0]"),
            "field `controller.bsmc.k_s_pos[1]` = NaN: must be finite",
        ),
        (
            edited("mode = \"robust\"", "mode = \"robust\"\ngain_rule = \"scaled\"\nsigma_att = 1.5"),
            "field `controller.sigma_att` = 1.5: must be in (0, 1]",
        ),
        (
            edited("mode = \"robust\"", "mode = \"robust\"\ngain_rule = \"scaled\"\nsigma_pos = 0.0"),
            "field `controller.sigma_pos` = 0: must be in (0, 1]",
        ),
        (
            edited("mode = \"robust\"", "mode = \"robust\"\nsigma_pos = 0.5"),
            "field `controller.sigma_pos` = 0.5: needs gain_rule = \"scaled\"",
        ),
        (
            edited("mode = \"robust\"", "mode = \"robust\"\ngain_rule = \"scaled\"\nsigma = 0.5"),
            "field `controller.sigma` = 0.5: the rule has one time scale per loop since issue 31: give controller.sigma_att and controller.sigma_pos",
        ),
        (
            edited("duration = 20.0", "duration = 1e9"),
            "field `duration` = 1e9: makes 1e12 control steps at 1000 Hz, more than the 1e9 one run may take",
        ),
        (
            edited("duration = 20.0", "duration = 1e8")
                .replace("control_rate = 1000.0", "control_rate = 100.0")
                .replace("physics_rate = 1000.0", "physics_rate = 100.0")
                .replace("log_every = 1 ", "log_every = 4611686018427387904 "),
            "field `duration` = 1e8: makes 1e10 control steps at 100 Hz, more than the 1e9 one run may take",
        ),
        (
            edited("", "[metrics]\nchattering_segment_s = 1000.0"),
            "field `metrics.chattering_segment_s` = 1000: makes segments of 1e6 samples at 1000 Hz: must be 4 to 262144",
        ),
        (
            edited("", "[metrics]\nchattering_segment_s = 0.001"),
            "field `metrics.chattering_segment_s` = 0.001: makes segments of 1e0 samples at 1000 Hz: must be 4 to 262144",
        ),
        (
            // The rule needs rotors that lift the vehicle.
            edited("mode = \"robust\"", "mode = \"robust\"\ngain_rule = \"scaled\"")
                .replace("preset = \"paper\"", "preset = \"paper\"\nomega_max = 300.0"),
            "field `vehicle.omega_max` = 300: must exceed `hover_speed`",
        ),
    ];
    for (text, want) in cases {
        assert_eq!(error_of(&text), want);
    }
}

#[test]
fn schema_errors_name_the_field_path() {
    let unknown = error_of(&edited(
        "preset = \"paper\"",
        "preset = \"paper\"\nmasss = 2.0",
    ));
    assert!(
        unknown.starts_with("field `vehicle.masss`: unknown field `masss`"),
        "{unknown}"
    );
    let wrong_type = error_of(&edited("duration = 20.0", "duration = \"long\""));
    assert!(
        wrong_type.starts_with("field `duration`: invalid type: string \"long\""),
        "{wrong_type}"
    );
    let short = error_of(&edited(
        "position = [0.5, 0.5, 0.0]",
        "position = [0.5, 0.5]",
    ));
    assert!(short.starts_with("field `initial.position`"), "{short}");
    let top = error_of(&edited("", "colour = \"red\""));
    assert!(top.contains("unknown field `colour`"), "{top}");
    let not_toml = error_of("duration = = 3");
    assert!(not_toml.starts_with("field `.`"), "{not_toml}");
}

#[test]
fn unknown_names_and_missing_files_are_errors() {
    let e = Scenario::load("no-such-scenario").unwrap_err().to_string();
    assert_eq!(
        e,
        "unknown scenario `no-such-scenario`: not a built-in (paper, paper-wind, paper-motor-fault, paper-heavy, paper-noisy, hover-gust, crazyflie-hover, crazyflie-helix, crazyflie-step, crazyflie-lemniscate, x500-helix, x500-step, x500-wind, x500-motor-fault, x500-heavy, x500-waypoints, crazyflie-slow-motors, crazyflie-slow-motors-mixer, x500-slow-motors, x500-slow-motors-mixer) nor a file"
    );
}

const X500_HELIX: &str = include_str!("../../../scenarios/x500-helix.toml");

/// The rigid body's mixer and its motors' mismatch: each refusal names
/// the field and the value.
#[test]
fn the_rigid_bodys_mixer_and_motor_lag_are_checked() {
    let with = |extra: &str| format!("{X500_HELIX}\n{extra}\n");
    let cases = [
        (
            with("[actuator]\nkind = \"ideal\""),
            "field `actuator.kind` = \"ideal\": must be \"allocation\" or \"mixer\" with plant = \"rigid-body\"",
        ),
        (
            with("[model_mismatch]\nmotor_lag = 0.0"),
            "field `model_mismatch.motor_lag` = 0: must be > 0",
        ),
        (
            with("[model_mismatch]\nmotor_lag = 0.01"),
            "field `model_mismatch.motor_lag` = 0.01: must keep the motors' time constants (0.000125 s) at least the physics step 1/physics_rate",
        ),
        (
            with("[model_mismatch]\nmotor_lag = 2.0").replace("plant = \"rigid-body\"", ""),
            "field `model_mismatch.motor_lag` = 2: must be left out with the paper's plant, which has no motors",
        ),
        (
            edited("", "[model_mismatch]\nmotor_lag = 2.0"),
            "field `model_mismatch.motor_lag` = 2: needs motors with a lag (a preset's, or vehicle.tau_up/tau_down)",
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(error_of(&text), expected);
    }
    let s = Scenario::from_toml(&with(
        "[actuator]\nkind = \"mixer\"\n[model_mismatch]\nmotor_lag = 2.0",
    ))
    .unwrap();
    assert_eq!(s.actuator, ActuatorKind::Mixer);
    let lag = s.plant_motors().unwrap();
    let model = s.vehicle.motors.unwrap();
    assert_eq!(
        (lag.tau_up, lag.tau_down),
        (2.0 * model.tau_up, 2.0 * model.tau_down)
    );
    // The vehicle rule desaturates; the file can say otherwise; the
    // paper's rule does not.
    assert!(s.options.desaturate);
    let off = X500_HELIX.replace(
        "gain_rule = \"scaled\"",
        "gain_rule = \"scaled\"\ndesaturate = false",
    );
    assert!(!Scenario::from_toml(&off).unwrap().options.desaturate);
    assert!(!Scenario::from_toml(PAPER).unwrap().options.desaturate);
    let default = Scenario::from_toml(X500_HELIX).unwrap();
    assert_eq!(default.actuator, ActuatorKind::Allocation);
    assert_eq!(default.plant_motors(), default.vehicle.motors);
}
