//! Gain files (`[controller.gains]`): a controller's gains in their own
//! file, read from the scenario's directory, between the rule's and the
//! scenario's own tables; every mistake refused with its field named.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use quadsmc_sim::controllers::ControllerKind;
use quadsmc_sim::runner::simulate;
use quadsmc_sim::scenario::Scenario;

const X500_HELIX: &str = include_str!("../../../scenarios/x500-helix.toml");

const PC_GAINS: &str = r#"
controller = "pc"
vehicle = "x500"
filter_omega = 25.0
[study]
seed = 7
note = "written by hand for the test"
[pc]
c_att = [8.0, 8.0, 8.0]
lambda_pos = [0.8, 0.8, 0.8]
[bounds]
mu_max = 0.5
"#;

/// A fresh directory holding `files` (name, text).
fn dir_with(tag: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadsmc-gains-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    dir
}

fn load_in(dir: &Path, scenario: &str) -> Result<Scenario, quadsmc_sim::scenario::ScenarioError> {
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    Scenario::load(path.to_str().unwrap())
}

#[test]
fn a_gain_file_gives_its_controller_the_files_gains_under_the_scenarios_own() {
    let dir = dir_with("apply", &[("pc.toml", PC_GAINS)]);
    let rule = Scenario::from_toml(X500_HELIX).unwrap();
    // The file's path relative to the scenario's directory; the
    // scenario's own [controller.pc] has the last word on c_pos.
    let text = format!(
        "{X500_HELIX}\n[controller.gains]\npc = \"pc.toml\"\n[controller.pc]\nc_pos = [5.0, 5.0, 5.0]\n"
    );
    let s = load_in(&dir, &text).unwrap();
    assert_eq!(s.own_gains.len(), 1);
    let own = &s.own_gains[0];
    assert_eq!(
        (own.controller, own.path.as_str()),
        (ControllerKind::Pc, "pc.toml")
    );
    let g = &own.tuning.pc.surfaces;
    assert_eq!(g.c_att, nalgebra::Vector3::repeat(8.0));
    assert_eq!(g.lambda_pos, nalgebra::Vector3::repeat(0.8));
    assert_eq!(g.c_pos, nalgebra::Vector3::repeat(5.0));
    // What the file leaves out is the rule's.
    assert_eq!(g.lambda_att, rule.tuning.pc.surfaces.lambda_att);
    assert_eq!(own.tuning.pc.beta, rule.tuning.pc.beta);
    assert_eq!(own.tuning.bounds.mu_max, 0.5);
    assert_eq!(own.filter_omega, 25.0);
    let study = own.study.as_ref().unwrap();
    assert_eq!(study["seed"].as_integer(), Some(7));
    // The other controllers keep the scenario's gains (the rule's, with the
    // scenario's own c_pos).
    assert_eq!(s.tuning.pc.surfaces.c_att, rule.tuning.pc.surfaces.c_att);
    assert_eq!(s.tuning.pc.surfaces.c_pos, nalgebra::Vector3::repeat(5.0));
    // And the flights say so: PC flies differently, SBC to the bit alike.
    let mut short = s.clone();
    short.set_duration(6.0).unwrap();
    let mut plain = Scenario::from_toml(&format!(
        "{}\n[controller.pc]\nc_pos = [5.0, 5.0, 5.0]\n",
        X500_HELIX
    ))
    .unwrap();
    plain.set_duration(6.0).unwrap();
    let rms = |s: &Scenario, k| {
        simulate(s, k)
            .unwrap()
            .summary
            .rms_position_error_m
            .unwrap()
    };
    assert_ne!(
        rms(&short, ControllerKind::Pc),
        rms(&plain, ControllerKind::Pc)
    );
    assert_eq!(
        rms(&short, ControllerKind::Sbc),
        rms(&plain, ControllerKind::Sbc)
    );
}

#[test]
fn every_mistake_in_a_gain_file_is_named() {
    let bad_key = PC_GAINS.replace("mu_max = 0.5", "mu_maxx = 0.5");
    let other_vehicle = PC_GAINS.replace("vehicle = \"x500\"", "vehicle = \"crazyflie\"");
    let bad_filter = PC_GAINS.replace("filter_omega = 25.0", "filter_omega = -1.0");
    let bad_gain = PC_GAINS.replace("c_att = [8.0, 8.0, 8.0]", "c_att = [8.0, -8.0, 8.0]");
    let dir = dir_with(
        "errors",
        &[
            ("pc.toml", PC_GAINS),
            ("bad_key.toml", &bad_key),
            ("other_vehicle.toml", &other_vehicle),
            ("bad_filter.toml", &bad_filter),
            ("bad_gain.toml", &bad_gain),
        ],
    );
    let cases = [
        (
            "[controller.gains]\npcc = \"pc.toml\"",
            "field `controller.gains` = \"pcc\": must name a controller, one of",
        ),
        (
            "[controller.gains]\nsbc = \"pc.toml\"",
            "field `controller.gains.sbc (\"pc.toml\") controller` = \"pc\": must be \"sbc\", the controller the scenario gives the file to",
        ),
        (
            "[controller.gains]\npc = \"missing.toml\"",
            "field `controller.gains.pc` = \"missing.toml\": cannot be read:",
        ),
        (
            "[controller.gains]\npc = \"/dev/zero\"",
            "field `controller.gains.pc` = \"/dev/zero\": cannot be read: longer than 1048576 bytes",
        ),
        (
            "[controller.gains]\npc = \"other_vehicle.toml\"",
            "field `controller.gains.pc (\"other_vehicle.toml\") vehicle` = \"crazyflie\": must be \"x500\", the scenario's vehicle preset",
        ),
        (
            "[controller.gains]\npc = \"bad_key.toml\"",
            "field `controller.gains.pc (\"bad_key.toml\") bounds.mu_maxx`: unknown field `mu_maxx`",
        ),
        (
            "[controller.gains]\npc = \"bad_filter.toml\"",
            "field `controller.gains.pc (\"bad_filter.toml\") filter_omega` = -1: must be > 0",
        ),
        (
            "[controller.gains]\npc = \"bad_gain.toml\"",
            "field `controller.pc.c_att[1] (controller.gains.pc \"bad_gain.toml\")` = -8: must be > 0",
        ),
    ];
    for (extra, want) in cases {
        // The gains table after every other key of [controller].
        let text = format!("{X500_HELIX}\n{extra}\n");
        let err = load_in(&dir, &text).unwrap_err().to_string();
        assert!(err.starts_with(want), "{err}\nwanted: {want}");
    }
}
