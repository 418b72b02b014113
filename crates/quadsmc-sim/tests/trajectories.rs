//! The `[trajectory]` kinds of a scenario: each read as docs/trajectories.md
//! says, a CSV path read from the scenario file's directory, and every bad
//! value refused naming its key and the value.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use quadsmc_core::{CircleYaw, Trajectory};
use quadsmc_sim::scenario::TrajectorySpec;
use quadsmc_sim::{simulate, ControllerKind, Scenario};

/// A 10 s scenario flying the `[trajectory]` table `table`.
fn with(table: &str) -> String {
    format!("duration = 10.0\ncontrol_rate = 1000.0\n\n[trajectory]\n{table}\n")
}

fn error_of(table: &str) -> String {
    Scenario::from_toml(&with(table))
        .expect_err("must be refused")
        .to_string()
}

const WAYPOINTS: &str = r#"kind = "min-snap"
waypoints = [
  { t = 0.0, position = [0.0, 0.0, 1.0] },
  { t = 3.0, position = [2.0, 1.0, 1.5], yaw = 0.5 },
  { t = 5.0, position = [3.0, -1.0, 2.0], yaw = 1.0 },
  { t = 8.0, position = [0.0, 0.0, 1.0] },
]"#;

#[test]
fn each_kind_reads_its_keys() {
    let s = Scenario::from_toml(&with(
        "kind = \"circle\"\ncenter = [1.0, 2.0]\nradius = 0.5\nperiod = 4.0\nheight = 1.5\nheading = \"tangent\"",
    ))
    .unwrap();
    let TrajectorySpec::Circle(c) = s.trajectory else {
        panic!("{:?}", s.trajectory)
    };
    assert_eq!((c.center, c.radius, c.height), ([1.0, 2.0], 0.5, 1.5));
    assert!((c.omega - std::f64::consts::TAU / 4.0).abs() < 1e-15);
    assert_eq!((c.phase, c.yaw), (0.0, CircleYaw::Tangent));

    let s = Scenario::from_toml(&with(
        "kind = \"lemniscate\"\namplitude = 1.2\nomega = 0.7\nheight = 1.0\nyaw = 0.3",
    ))
    .unwrap();
    let TrajectorySpec::Lemniscate(l) = s.trajectory else {
        panic!("{:?}", s.trajectory)
    };
    assert_eq!(
        (l.center, l.amplitude, l.omega, l.yaw),
        ([0.0, 0.0], 1.2, 0.7, 0.3)
    );

    let s = Scenario::from_toml(&with(WAYPOINTS)).unwrap();
    let r = s.trajectory.reference(5.0);
    assert!((r.pos - nalgebra::Vector3::new(3.0, -1.0, 2.0)).norm() < 1e-10);
    assert!((r.yaw - 1.0).abs() < 1e-10);
}

#[test]
fn a_csv_path_is_read_from_the_scenario_file_s_directory() {
    let dir = std::env::temp_dir().join(format!("quadsmc-csv-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    std::fs::write(
        dir.join("runs/line.csv"),
        "t,x,y,z,yaw\n0,0,0,1,0\n2,1,0,1,0\n4,2,0,1,0.2\n",
    )
    .unwrap();
    let scenario = dir.join("line.toml");
    std::fs::write(&scenario, with("kind = \"csv\"\npath = \"runs/line.csv\"")).unwrap();
    let s = Scenario::load(scenario.to_str().unwrap()).unwrap();
    let r = s.trajectory.reference(2.0);
    assert!((r.pos.x - 1.0).abs() < 1e-12 && (r.pos.z - 1.0).abs() < 1e-12);
    // Held at rest after the last sample.
    let end = s.trajectory.reference(9.0);
    assert!((end.pos.x - 2.0).abs() < 1e-12 && (end.yaw - 0.2).abs() < 1e-12);
    assert_eq!((end.vel.x, end.yaw_rate), (0.0, 0.0));
    // The same text given from elsewhere reads from the current directory.
    let e = Scenario::from_toml(&with("kind = \"csv\"\npath = \"runs/line.csv\""))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("field `trajectory.path` = \"runs/line.csv\": cannot read it: "),
        "{e}"
    );
    std::fs::write(
        dir.join("runs/bad.csv"),
        "t,x,y,z,yaw\n0,0,0,1,0\n0,1,0,1,0\n",
    )
    .unwrap();
    std::fs::write(&scenario, with("kind = \"csv\"\npath = \"runs/bad.csv\"")).unwrap();
    assert_eq!(
        Scenario::load(scenario.to_str().unwrap()).unwrap_err().to_string(),
        "field `trajectory.path` = \"runs/bad.csv\": line 3: `t` = 0: must be greater than the previous sample's 0"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_trajectories_name_the_key_and_the_value() {
    let cases = [
        (
            "kind = \"circle\"\nradius = 0.0\nomega = 1.0\nheight = 1.0",
            "field `trajectory.radius` = 0: must be > 0",
        ),
        (
            "kind = \"circle\"\nradius = 1.0\nheight = 1.0",
            "field `trajectory.kind` = \"circle\": needs trajectory.omega (rad/s) or trajectory.period (s)",
        ),
        (
            "kind = \"circle\"\nradius = 1.0\nomega = 1.0\nperiod = 6.0\nheight = 1.0",
            "field `trajectory.period` = 6: give either trajectory.omega or trajectory.period, not both",
        ),
        (
            "kind = \"circle\"\nradius = 1.0\nperiod = -2.0\nheight = 1.0",
            "field `trajectory.period` = -2: must be > 0",
        ),
        (
            "kind = \"circle\"\nradius = 1.0\nomega = 1.0\nheight = 1.0\nheading = \"north\"",
            "field `trajectory.heading` = \"north\": must be \"fixed\" or \"tangent\"",
        ),
        (
            "kind = \"circle\"\nradius = 1.0\nomega = 1.0\nheight = 1.0\nheading = \"tangent\"\nyaw = 0.2",
            "field `trajectory.yaw` = 0.2: must be left out with heading = \"tangent\" (the heading follows the velocity)",
        ),
        (
            "kind = \"circle\"\nradius = 1.0\nomega = 1.0\nheight = nan",
            "field `trajectory.height` = NaN: must be finite",
        ),
        (
            "kind = \"lemniscate\"\namplitude = -1.0\nperiod = 8.0\nheight = 1.0",
            "field `trajectory.amplitude` = -1: must be > 0",
        ),
        (
            "kind = \"lemniscate\"\namplitude = 1.0\nperiod = 8.0\nheight = 1.0\ncenter = [0.0, inf]",
            "field `trajectory.center` = inf: must be finite",
        ),
        (
            // R·ω⁴ = 10⁴·10⁴ = 10⁸ m/s⁴, past the range a controller takes.
            "kind = \"circle\"\nradius = 1e4\nomega = 10.0\nheight = 1.0",
            "field `trajectory` = 1e8: is the largest position, velocity, acceleration, jerk, snap or yaw (rate) component the reference reaches over the 10 s run: it must be finite and within ±1e6, the range a controller takes",
        ),
        (
            "kind = \"min-snap\"\nwaypoints = [{ t = 0.0, position = [0.0, 0.0, 1.0] }]",
            "field `trajectory.waypoints` = 1: must hold at least 2 waypoints",
        ),
        (
            "kind = \"min-snap\"\nwaypoints = [{ t = 0.0, position = [0.0, 0.0, 1.0] }, { t = 0.0, position = [1.0, 0.0, 1.0] }]",
            "field `trajectory.waypoints[1].t` = 0: must be greater than trajectory.waypoints[0].t (0)",
        ),
        (
            "kind = \"min-snap\"\nwaypoints = [{ t = 0.0, position = [0.0, 0.0, 1.0] }, { t = 1.0, position = [1.0, nan, 1.0] }]",
            "field `trajectory.waypoints[1].position` = NaN: must be finite",
        ),
        (
            "kind = \"min-snap\"\nwaypoints = [{ t = 0.0, position = [0.0, 0.0, 1.0] }, { t = 1.0, position = [1.0, 0.0, 1.0], yaw = inf }]",
            "field `trajectory.waypoints[1].yaw` = inf: must be finite",
        ),
        (
            "kind = \"min-snap\"\nwaypoints = [{ t = 0.0, position = [0.0, 0.0, 1.0] }, { t = 1.0, position = [1.0, 0.0, 1.0], yaw = 0.0, speed = 2.0 }]",
            "field `trajectory`: unknown field `speed`, expected one of `t`, `position`, `yaw`",
        ),
        (
            // Gaps of 10⁻⁴ s against seconds.
            "kind = \"min-snap\"\nwaypoints = [{ t = 0.0, position = [0.0, 0.0, 1.0] }, { t = 2.0, position = [1.0, 0.0, 1.0] }, { t = 2.0001, position = [1.0, 0.0, 1.0] }, { t = 5.0, position = [0.0, 0.0, 1.0] }]",
            "field `trajectory.waypoints` = CONDITION: is the condition number of the minimum-snap system these waypoint times give: must be at most 1e12 (make the gaps between the times closer to one another)",
        ),
        (
            "kind = \"spiral\"",
            "field `trajectory.kind`: unknown variant `spiral`, expected one of `helix`, `hover`, `circle`, `lemniscate`, `min-snap`, `csv`",
        ),
    ];
    for (table, expected) in cases {
        let e = error_of(table);
        if let Some(prefix) = expected.split_once("CONDITION") {
            assert!(e.starts_with(prefix.0) && e.ends_with(prefix.1), "{e}");
        } else {
            assert_eq!(e, expected);
        }
    }
    // Too many waypoints, refused by their count before any solve.
    let many: Vec<String> = (0..65)
        .map(|k| format!("{{ t = {k}.0, position = [0.0, 0.0, 1.0] }}"))
        .collect();
    assert_eq!(
        error_of(&format!("kind = \"min-snap\"\nwaypoints = [{}]", many.join(", "))),
        "field `trajectory.waypoints` = 65: must hold at most 64 waypoints (a longer route can be a CSV trajectory)"
    );
}

#[test]
fn the_controllers_fly_a_figure_eight_and_waypoints() {
    let eight = with("kind = \"lemniscate\"\namplitude = 1.5\nperiod = 10.0\nheight = 1.0");
    for text in [eight, with(WAYPOINTS)] {
        let mut s = Scenario::from_toml(&text).unwrap();
        s.initial.pos = s.trajectory.reference(0.0).pos;
        // On the paper's vehicle, these scenarios' default, PX4's defaults
        // diverge (docs/controllers.md); it flies both kinds of trajectory
        // on the real vehicles (crazyflie-lemniscate, x500-waypoints).
        for kind in ControllerKind::ALL {
            let run = simulate(&s, kind).unwrap();
            if kind == ControllerKind::Px4 {
                assert!(run.summary.diverged, "{kind:?}");
                continue;
            }
            assert_eq!(run.status, quadsmc_sim::Status::Completed, "{kind:?}");
            let rms = run.summary.rms_position_error_m.unwrap();
            assert!(rms < 0.1, "{kind:?}: {rms}");
        }
    }
}
