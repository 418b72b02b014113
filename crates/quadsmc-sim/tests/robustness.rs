#![allow(clippy::unwrap_used, clippy::indexing_slicing)] // tests: a failure is the point
//! Sensors, the new scenario fields and their error messages, the built-in
//! robustness scenarios, and control rates from 100 Hz to 8 kHz.

use nalgebra::Vector3;
use quadsmc_core::State;
use quadsmc_sim::scenario::{SensorSpec, ROBUSTNESS};
use quadsmc_sim::sensors::Sensors;
use quadsmc_sim::{simulate, ControllerKind, Scenario, Status};

fn state(k: usize) -> State<f64> {
    let x = k as f64;
    State {
        pos: Vector3::new(x, 2.0 * x, 3.0 * x),
        att: Vector3::repeat(0.01 * x),
        vel: Vector3::repeat(-x),
        rate: Vector3::repeat(0.1 * x),
    }
}

#[test]
fn zero_noise_sensors_give_the_true_state() {
    let mut s = Sensors::new(SensorSpec::default(), 1);
    for k in 0..10 {
        assert_eq!(s.measure(&state(k)), state(k));
    }
}

#[test]
fn a_delay_of_k_gives_the_state_k_steps_old() {
    for delay in [1usize, 3] {
        let spec = SensorSpec {
            delay_steps: delay,
            ..SensorSpec::default()
        };
        let mut s = Sensors::new(spec, 1);
        for k in 0..20usize {
            let expected = state(k.saturating_sub(delay));
            assert_eq!(s.measure(&state(k)), expected, "delay {delay}, step {k}");
        }
    }
}

#[test]
fn noise_has_the_given_standard_deviation() {
    let spec = SensorSpec {
        position_std: 0.02,
        ..SensorSpec::default()
    };
    let mut s = Sensors::new(spec, 5);
    let n = 50_000;
    let var = (0..n)
        .map(|_| s.measure(&state(0)).pos.x.powi(2))
        .sum::<f64>()
        / n as f64;
    assert!((var.sqrt() / 0.02 - 1.0).abs() < 0.03, "{}", var.sqrt());
}

fn err(extra: &str) -> String {
    let text = format!("duration = 1.0\ncontrol_rate = 1000.0\n{extra}");
    Scenario::from_toml(&text).unwrap_err().to_string()
}

#[test]
fn each_new_field_fails_with_its_path_and_value() {
    let cases = [
        ("[wind]\nturbulence = \"gale\"", "field `wind.turbulence` = \"gale\": must be one of \"none\", \"light\", \"moderate\", \"severe\""),
        ("[wind]\nmean = [1.0, nan, 0.0]", "field `wind.mean` = NaN: must be finite"),
        ("[wind]\nsigma = [1.0, 1.0, 1.0]", "field `wind.sigma` = [1.0, 1.0, 1.0]: needs wind.length too"),
        ("[wind]\nturbulence = \"light\"\nsigma = [1.0, 1.0, 1.0]", "field `wind.sigma` = [1.0, 1.0, 1.0]: give either wind.turbulence or wind.sigma and wind.length, not both"),
        ("[wind]\nsigma = [1.0, 1.0, 1.0]\nlength = [1.0, 0.0, 1.0]", "field `wind.length` = 0: must be > 0"),
        ("[wind]\nairspeed = -1.0", "field `wind.airspeed` = -1: must be > 0"),
        ("[wind]\ngust = { t = 1.0, velocity = [1.0, 0.0, 0.0], rise = -1.0 }", "field `wind.gust.rise` = -1: must be >= 0"),
        ("[wind]\nspeed = 3.0", "field `wind.speed`: unknown field `speed`, expected one of `mean`, `turbulence`, `sigma`, `length`, `airspeed`, `altitude`, `gust`"),
        ("[[fault]]\nkind = \"loss-of-effectiveness\"\nmotor = 5\nt = 1.0\nfraction = 0.3", "field `fault[0].motor` = 5: must be 1, 2, 3 or 4"),
        ("[[fault]]\nkind = \"loss-of-effectiveness\"\nmotor = 1\nt = 1.0\nfraction = 1.5", "field `fault[0].fraction` = 1.5: must be within [0, 1]"),
        ("[[fault]]\nkind = \"stuck\"\nmotor = 2\nt = 1.0\nspeed = 900.0", "field `fault[0].speed` = 900: must be <= vehicle.omega_max (700)"),
        ("[[fault]]\nkind = \"thrust-bias\"\nt = -1.0\nbias = 1.0", "field `fault[0].t` = -1: must be >= 0"),
        ("[[fault]]\nkind = \"explode\"\nt = 1.0", "field `fault[0].kind`: unknown variant `explode`, expected one of `loss-of-effectiveness`, `stuck`, `thrust-bias`"),
        ("[model_mismatch]\nmass = 0.0", "field `model_mismatch.mass` = 0: must be > 0"),
        ("[model_mismatch]\ninertia = -2.0", "field `model_mismatch.inertia` = -2: must be > 0"),
        ("[model_mismatch]\ndrag = inf", "field `model_mismatch.drag` = inf: must be finite"),
        ("[sensors]\nposition_std = -0.1", "field `sensors.position_std` = -0.1: must be >= 0"),
        ("[sensors]\nrates_std = nan", "field `sensors.rates_std` = NaN: must be finite"),
        ("[sensors]\ndelay_steps = -1", "field `sensors.delay_steps` = -1: must be within 0..=10000"),
    ];
    let wrong: Vec<String> = cases
        .iter()
        .filter(|(toml, message)| err(toml) != *message)
        .map(|(toml, _)| format!("{toml:?} -> {:?}", err(toml)))
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn model_mismatch_scales_only_the_plant() {
    let s = Scenario::from_toml(
        "duration = 1.0\ncontrol_rate = 1000.0\n[model_mismatch]\nmass = 1.5\ninertia = 2.0\ndrag = 0.5",
    )
    .unwrap();
    let nominal = quadsmc_core::Params::<f64>::paper();
    assert_eq!(s.vehicle.params, nominal);
    let p = s.plant();
    assert_eq!(p.mass, 1.5 * nominal.mass);
    assert_eq!(p.iz, 2.0 * nominal.iz);
    assert_eq!(p.k_x, 0.5 * nominal.k_x);
}

#[test]
fn the_robustness_scenarios_are_built_in_and_fly() {
    for name in ROBUSTNESS {
        let mut s = Scenario::load(name).unwrap();
        assert_eq!(s.name, name);
        s.duration = 12.0;
        let run = simulate(&s, ControllerKind::Pc).unwrap();
        assert_eq!(run.status, Status::Completed, "{name}");
    }
}

/// Both controllers fly at every rate. PC at 100 and 125 Hz (with the
/// scenario's sensor noise) used to reach 1.4 rad of roll and complete or
/// diverge on a 1-ulp change of the arithmetic; since d̂2's projection box
/// and Ω were fixed (issue 15) it completes with max |φ| 0.67 and 0.64 rad,
/// and the same RMS (0.0438, 0.0426 m) with the initial roll moved by
/// 10⁻¹² or 10⁻⁹ rad.
#[test]
fn control_rates_from_100_hz_to_8_khz_work() {
    for rate in [100.0, 125.0, 150.0, 250.0, 1000.0, 8000.0] {
        let mut s = Scenario::load("paper-noisy").unwrap();
        s.control_rate = rate;
        s.duration = 8.0;
        for kind in [ControllerKind::Pc, ControllerKind::Sbc] {
            let run = simulate(&s, kind).unwrap();
            assert_eq!(run.status, Status::Completed, "{kind} at {rate} Hz");
            assert_eq!(run.summary.samples, (8.0 * rate) as usize + 1);
        }
    }
}
