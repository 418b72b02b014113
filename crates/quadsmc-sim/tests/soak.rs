#![allow(clippy::unwrap_used, clippy::indexing_slicing)] // tests: a failure is the point
//! Soak: one simulated hour of a paper-like flight (the helix flattened to a
//! circle at 1 m, climb_rate = 0) with PC, the paper's persistent sinusoidal
//! disturbances, a mean wind with moderate Dryden turbulence and sensor
//! noise. No divergence, every estimate inside PC's bounds at every step,
//! and no drift: the RMS position error of the last ten minutes is at most
//! 1.2× that of the first ten minutes after the transient (t ∈ [60, 660]
//! s). The test reads the run as it streams, through a sink of its own,
//! every step, keeping nothing. Run in release mode (`cargo test
//! --release`); ignored in debug builds.

use std::convert::Infallible;

use quadsmc_core::ProposedController;
use quadsmc_sim::online::{MaxAbs, Rms};
use quadsmc_sim::sink::Sink;
use quadsmc_sim::{simulate_into, ControllerKind, Scenario, Status};

const SOAK: &str = r#"
name = "soak"
description = "one hour: circle at 1 m, paper sinusoids, wind, turbulence, sensor noise"
duration = 3600.0
control_rate = 1000.0
log_every = 1
seed = 7

[controller]
name = "pc"

[trajectory]
kind = "helix"
climb_rate = 0.0

[[disturbance]]
kind = "paper-sinusoids"

[initial]
position = [0.5, 0.5, 0.0]
attitude = [0.05, 0.05, 0.05]
velocity = [0.0, 0.0, 0.01]

[wind]
mean = [2.0, 2.0, 0.0]
turbulence = "moderate"

[sensors]
position_std = 0.02
attitude_std = 0.0087266
velocity_std = 0.05
rates_std = 0.0174533
"#;

/// Checks each row's estimates against PC's bounds and takes the position
/// error's windows, as the rows come.
struct Watch {
    columns: Option<Columns>,
    bounds: Vec<(&'static str, (f64, f64))>,
    rows: usize,
    outside: Option<String>,
    first: Rms,
    last: Rms,
    max_after: MaxAbs,
}

/// Where the watched values are in a row.
struct Columns {
    position: [usize; 3],
    reference: [usize; 3],
    first_estimate: usize,
}

impl Sink for Watch {
    type Error = Infallible;
    fn begin(&mut self, headers: &[String]) -> Result<(), Infallible> {
        let at = |name: &str| {
            headers
                .iter()
                .position(|h| h.split(' ').next() == Some(name))
                .unwrap()
        };
        self.columns = Some(Columns {
            position: ["x", "y", "z"].map(at),
            reference: ["x_d", "y_d", "z_d"].map(at),
            first_estimate: headers.len() - self.bounds.len(),
        });
        Ok(())
    }
    fn row(&mut self, row: &[f64]) -> Result<(), Infallible> {
        let c = self.columns.as_ref().unwrap();
        let t = row[0];
        self.rows += 1;
        for (i, (name, (lo, hi))) in self.bounds.iter().enumerate() {
            let v = row[c.first_estimate + i];
            if !(v >= *lo && v <= *hi) && self.outside.is_none() {
                self.outside = Some(format!("{name} = {v} outside [{lo}, {hi}] at t = {t}"));
            }
        }
        let e = (0..3)
            .map(|i| (row[c.position[i]] - row[c.reference[i]]).powi(2))
            .sum::<f64>()
            .sqrt();
        self.first.push(t, e);
        self.last.push(t, e);
        self.max_after.push(t, e);
        Ok(())
    }
    fn finish(&mut self) -> Result<(), Infallible> {
        Ok(())
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "release only: cargo test --release")]
fn one_hour_with_disturbances_wind_and_noise_neither_diverges_nor_drifts() {
    let start = std::time::Instant::now();
    let scenario = Scenario::from_toml(SOAK).unwrap();
    let pc = ProposedController::new(
        &scenario.vehicle.params,
        scenario.tuning.pc,
        scenario.tuning.bounds,
        scenario.options,
    )
    .unwrap();
    let names = quadsmc_core::Controller::<f64>::estimate_names(&pc);
    let mut watch = Watch {
        columns: None,
        bounds: names.iter().copied().zip(pc.estimate_bounds()).collect(),
        rows: 0,
        outside: None,
        first: Rms::between(60.0, 660.0),
        last: Rms::between(3000.0, 3600.0),
        max_after: MaxAbs::after(60.0),
    };
    let run = simulate_into(&scenario, ControllerKind::Pc, &mut watch).unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    assert_eq!(run.status, Status::Completed);
    assert_eq!(watch.outside, None);
    assert_eq!(watch.rows, 3_600_001);
    let (first, last) = (watch.first.value().unwrap(), watch.last.value().unwrap());
    let max_after = watch.max_after.value().unwrap();
    println!(
        "soak: {elapsed:.1} s wall; RMS position error first 10 min (60-660 s) = {first:.5} m, \
         last 10 min (3000-3600 s) = {last:.5} m, ratio {:.3}; max after 60 s = {max_after:.4} m",
        last / first
    );
    assert!(last <= 1.2 * first, "drift: {last} > 1.2 × {first}");
}
