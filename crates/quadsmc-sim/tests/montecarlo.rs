//! Monte Carlo batches: the variation grammar and its messages, draws that
//! stay in their ranges and do not depend on the thread count, the plant
//! flying the drawn vehicle while the controller keeps the nominal one.
//! (`quadsmc montecarlo` itself: crates/quadsmc-cli/tests/montecarlo.rs.)
#![allow(clippy::unwrap_used, clippy::expect_used)]

use quadsmc_sim::montecarlo::{parse_list, percentile, Column, Range, Target};
use quadsmc_sim::scenario::DisturbanceSum;
use quadsmc_sim::summary::BATCH_METRICS;
use quadsmc_sim::{simulate, ControllerKind, MonteCarlo, Scenario, Variation};

/// The paper's scenario, shortened.
fn paper(duration: f64) -> Scenario {
    let mut s = Scenario::load("paper").unwrap();
    s.duration = duration;
    s
}

fn batch(vary: &str, runs: usize, seed: u64) -> MonteCarlo {
    MonteCarlo::new(
        &paper(1.0),
        ControllerKind::Pc,
        parse_list(vary).unwrap(),
        runs,
        seed,
    )
    .unwrap()
}

#[test]
fn good_variations_parse() {
    let cases = [
        ("mass=±20%", Target::Param("mass"), Range::Relative(0.2)),
        ("ix=+-10%", Target::Param("ix"), Range::Relative(0.1)),
        (
            " drag_factor = 5e-7..1e-6 ",
            Target::Param("drag_factor"),
            Range::Uniform {
                low: 5e-7,
                high: 1e-6,
            },
        ),
        (
            "disturbance_scale=0..2",
            Target::DisturbanceScale,
            Range::Uniform {
                low: 0.0,
                high: 2.0,
            },
        ),
        (
            "k_x=-0..0.5",
            Target::Param("k_x"),
            Range::Uniform {
                low: 0.0,
                high: 0.5,
            },
        ),
        (
            "initial_position=±0.5",
            Target::InitialPosition,
            Range::Symmetric(0.5),
        ),
    ];
    for (text, target, range) in cases {
        let v: Variation = text.parse().unwrap();
        assert_eq!((v.target, v.range), (target, range), "{text}");
        assert_eq!(v.spec, text.trim());
    }
    let list = parse_list("mass=±20%,ix=±10%,disturbance_scale=0..2,initial_position=±1").unwrap();
    assert_eq!(list.len(), 4);
    assert!(parse_list("").unwrap().is_empty());
    assert!(parse_list("  ").unwrap().is_empty());
}

#[test]
fn each_bad_variation_names_the_spec_and_the_bad_part() {
    let cases = [
        (
            "mass",
            "variation `mass`: expected NAME=RANGE, e.g. mass=±20% or disturbance_scale=0..2",
        ),
        (
            "weight=±20%",
            "variation `weight=±20%`: unknown name `weight`: must be disturbance_scale, \
             initial_position or a vehicle parameter (mass, arm_length, ix, iy, iz, jr, k_phi, \
             k_theta, k_psi, k_x, k_y, k_z, g, thrust_factor, drag_factor, omega_min, omega_max)",
        ),
        (
            "mass=±x%",
            "variation `mass=±x%`: range `±x%`: `x` is not a number",
        ),
        (
            "mass=±-5%",
            "variation `mass=±-5%`: range `±-5%`: the width -5 must be >= 0",
        ),
        (
            "mass=1..NaN",
            "variation `mass=1..NaN`: range `1..NaN`: `NaN` is not finite",
        ),
        (
            "mass=3..1",
            "variation `mass=3..1`: range `3..1`: the low end 3 exceeds the high end 1",
        ),
        (
            "mass=2.5",
            "variation `mass=2.5`: range `2.5`: expected ±P%, A..B or ±D",
        ),
        (
            "mass=±0.5",
            "variation `mass=±0.5`: range `±0.5`: a vehicle parameter takes ±P% or A..B",
        ),
        (
            "disturbance_scale=±50%",
            "variation `disturbance_scale=±50%`: range `±50%`: disturbance_scale takes A..B",
        ),
        (
            "initial_position=0..1",
            "variation `initial_position=0..1`: range `0..1`: initial_position takes ±D (m on each axis)",
        ),
        (
            "mass=±10%,mass=1..2",
            "variation `mass=1..2`: `mass` is already varied",
        ),
        (
            "mass=±10%,,ix=±5%",
            "variation list `mass=±10%,,ix=±5%`: has an empty item",
        ),
        (
            "mass=±10%,",
            "variation list `mass=±10%,`: has an empty item",
        ),
    ];
    for (text, message) in cases {
        let e = parse_list(text).unwrap_err();
        assert_eq!(e.to_string(), message);
    }
}

#[test]
fn ranges_that_can_draw_an_invalid_vehicle_are_refused_before_flying() {
    let new = |vary: &str| {
        MonteCarlo::new(
            &paper(1.0),
            ControllerKind::Pc,
            parse_list(vary).unwrap(),
            4,
            0,
        )
        .map(|_| ())
        .map_err(|e| e.to_string())
    };
    assert_eq!(
        new("mass=±100%"),
        Err("variation `mass=±100%`: would draw mass = 0: must be > 0".into())
    );
    assert_eq!(
        new("k_x=-1..1"),
        Err("variation `k_x=-1..1`: would draw k_x = -1: must be >= 0".into())
    );
    assert_eq!(
        new("omega_min=0..500,omega_max=400..800"),
        Err(
            "variations `omega_min=0..500` and `omega_max=400..800` can draw an invalid \
             vehicle: `omega_max` must exceed `omega_min`"
                .into()
        )
    );
    assert_eq!(new("mass=±99%,omega_min=0..300,omega_max=400..800"), Ok(()));
    let zero = MonteCarlo::new(&paper(1.0), ControllerKind::Pc, Vec::new(), 0, 0);
    assert_eq!(
        zero.map(|_| ()).map_err(|e| e.to_string()),
        Err("runs = 0: must be in 1..=1000000000".into())
    );
    let many = MonteCarlo::new(
        &paper(1.0),
        ControllerKind::Pc,
        Vec::new(),
        1_000_000_001,
        0,
    );
    assert!(
        many.is_err(),
        "more than MAX_RUNS must be refused before anything runs"
    );
    // Any batch streams; only one returned in memory is held to 10⁶ rows,
    // refused before a run flies.
    let big = MonteCarlo::new(&paper(1.0), ControllerKind::Pc, Vec::new(), 1_000_001, 0).unwrap();
    assert_eq!(
        big.run(Some(1), &|| ())
            .map(|_| ())
            .map_err(|e| e.to_string()),
        Err(
            "runs = 1000001: more than the 1000000 rows a batch may return in memory; \
             stream larger batches to a file (`quadsmc montecarlo --out DIR`)"
                .into()
        )
    );
    let b = batch("", 1, 0);
    let most = std::thread::available_parallelism().map_or(1, usize::from);
    for threads in [0, most + 1, 100_000] {
        assert_eq!(
            b.run(Some(threads), &|| ())
                .map(|_| ())
                .map_err(|e| e.to_string()),
            Err(format!(
                "threads = {threads}: must be in 1..={most}, the threads this machine runs at once"
            ))
        );
    }
}

#[test]
fn same_seed_gives_identical_rows_on_one_and_two_threads() {
    let b = batch("mass=±20%,ix=±10%,disturbance_scale=0..2,k_x=±50%", 6, 7);
    let one = b.run(Some(1), &|| ()).unwrap();
    let two = b.run(Some(2), &|| ()).unwrap();
    assert_eq!(one, two);
    assert_eq!(
        one.rows.iter().map(|r| r.run).collect::<Vec<_>>(),
        (0..6).collect::<Vec<_>>()
    );
    let mut csv_one = Vec::new();
    let mut csv_two = Vec::new();
    one.write_csv(&mut csv_one).unwrap();
    two.write_csv(&mut csv_two).unwrap();
    assert_eq!(csv_one, csv_two);
    // Run i depends on (seed, i) only: a bigger batch starts with the same rows.
    let longer = batch("mass=±20%,ix=±10%,disturbance_scale=0..2,k_x=±50%", 8, 7)
        .run(Some(2), &|| ())
        .unwrap();
    assert_eq!(longer.rows[..6], one.rows[..]);
    let other_seed = batch("mass=±20%", 2, 8).draw(0).0;
    assert_ne!(other_seed, batch("mass=±20%", 2, 7).draw(0).0);
}

#[test]
fn drawn_values_lie_in_their_ranges() {
    let b = batch(
        "mass=±20%,ix=1..1.5,disturbance_scale=0..2,initial_position=±0.5",
        200,
        3,
    );
    assert_eq!(
        b.drawn_names(),
        [
            "mass",
            "ix",
            "disturbance_scale",
            "initial_dx_m",
            "initial_dy_m",
            "initial_dz_m"
        ]
    );
    let bounds = [
        (1.6, 2.4),
        (1.0, 1.5),
        (0.0, 2.0),
        (-0.5, 0.5),
        (-0.5, 0.5),
        (-0.5, 0.5),
    ];
    let nominal = paper(1.0);
    let mut low_seen = [f64::INFINITY; 6];
    let mut high_seen = [f64::NEG_INFINITY; 6];
    for i in 0..200 {
        let (drawn, s) = b.draw(i);
        for (j, (x, (lo, hi))) in drawn.iter().zip(bounds).enumerate() {
            assert!((lo..hi).contains(x), "run {i}: value {j} = {x}");
            low_seen[j] = low_seen[j].min(*x);
            high_seen[j] = high_seen[j].max(*x);
        }
        let plant = s.plant_params.unwrap();
        assert_eq!((plant.mass, plant.ix), (drawn[0], drawn[1]));
        assert_eq!(
            s.vehicle.params, nominal.vehicle.params,
            "the controller's model stays nominal"
        );
        assert_eq!(s.initial.pos.x, nominal.initial.pos.x + drawn[3]);
        assert_eq!(s.initial.pos.z, nominal.initial.pos.z + drawn[5]);
    }
    // 200 uniform draws cover most of each range.
    for (j, (lo, hi)) in bounds.iter().enumerate() {
        let width = hi - lo;
        assert!(low_seen[j] < lo + 0.05 * width && high_seen[j] > hi - 0.05 * width);
    }
}

#[test]
fn with_no_variation_every_run_is_the_plain_simulation() {
    let s = paper(1.0);
    let plain = simulate(&s, ControllerKind::Sbc).unwrap().summary;
    let b = MonteCarlo::new(&s, ControllerKind::Sbc, Vec::new(), 3, 0).unwrap();
    let result = b.run(Some(2), &|| ()).unwrap();
    assert!(result.drawn_names.is_empty());
    for row in &result.rows {
        assert!(row.drawn.is_empty());
        assert_eq!(row.summary, plain);
    }
}

/// A scenario whose plant differs from the model (`[model_mismatch]`, the
/// heavier plant of paper-heavy) keeps it in a batch: every run without a
/// parameter drawn is that plain simulation, and a drawn parameter is
/// drawn about the plant's value, not the model's (it was the model's
/// before issue 32: a batch of x500-heavy flew a nominal vehicle).
#[test]
fn a_batch_keeps_the_scenarios_plant_mismatch() {
    let mut s = Scenario::load("paper-heavy").unwrap();
    s.set_duration(1.0).unwrap();
    let plant_mass = s.plant().mass;
    assert!(plant_mass > s.vehicle.params.mass);
    let plain = simulate(&s, ControllerKind::Pc).unwrap().summary;
    let b = MonteCarlo::new(&s, ControllerKind::Pc, Vec::new(), 1, 0).unwrap();
    assert_eq!(b.fly(0).summary, plain);
    let vary = quadsmc_sim::montecarlo::parse_list("ix=±10%").unwrap();
    let drawn = MonteCarlo::new(&s, ControllerKind::Pc, vary, 1, 0)
        .unwrap()
        .draw(0)
        .1;
    assert_eq!(drawn.plant().mass, plant_mass);
    assert!((drawn.plant().ix / s.plant().ix - 1.0).abs() <= 0.1);
}

#[test]
fn the_plant_flies_the_drawn_vehicle_and_the_controller_the_nominal_one() {
    let s = paper(1.0);
    let row = batch("mass=2.6..2.6", 1, 0).fly(0);
    let mismatched = Scenario {
        plant_params: Some(quadsmc_core::Params {
            mass: 2.6,
            ..s.vehicle.params
        }),
        ..s.clone()
    };
    let mut known = s.clone();
    known.vehicle.params.mass = 2.6;
    let summary = |sc: &Scenario| simulate(sc, ControllerKind::Pc).unwrap().summary;
    assert_eq!(row.drawn, [2.6]);
    assert_eq!(row.summary, summary(&mismatched));
    assert_ne!(row.summary, summary(&known));
    assert_ne!(row.summary, summary(&s));
}

#[test]
fn disturbance_scale_multiplies_every_term() {
    let s = paper(1.0);
    let row = batch("disturbance_scale=0..0", 1, 0).fly(0);
    let calm = Scenario {
        disturbance: DisturbanceSum(Vec::new()),
        ..s.clone()
    };
    assert_eq!(
        row.summary,
        simulate(&calm, ControllerKind::Pc).unwrap().summary
    );
}

#[test]
fn a_small_batch_completes_and_is_summarised() {
    let s = paper(2.0);
    let vary =
        parse_list("mass=±20%,ix=±10%,disturbance_scale=0..2,initial_position=±0.3").unwrap();
    let b = MonteCarlo::new(&s, ControllerKind::Pc, vary, 8, 0).unwrap();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let result = b
        .run(Some(2), &|| {
            done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
    assert_eq!(done.into_inner(), 8);
    assert_eq!(result.rows.len(), 8);
    let d = result.distribution();
    assert_eq!((d.runs, d.completed, d.diverged), (8, 8, 0));
    assert_eq!(d.metrics.len(), BATCH_METRICS.len());
    let final_error = d.metrics["final_position_error_m"];
    assert_eq!(final_error.count, 8);
    let (p5, median, p95) = (
        final_error.p5.unwrap(),
        final_error.median.unwrap(),
        final_error.p95.unwrap(),
    );
    assert!(p5 <= median && median <= p95);
    let table = quadsmc_sim::montecarlo::table(&d);
    assert!(table.contains("completed 8, lost 0, diverged 0"));
    assert!(table.contains("final_position_error_m"));

    let columns = result.columns();
    let names: Vec<&str> = columns.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names[..12],
        [
            "run",
            "mass",
            "ix",
            "disturbance_scale",
            "initial_dx_m",
            "initial_dy_m",
            "initial_dz_m",
            "status",
            "divergence_reason",
            "diverged_at_s",
            "settling_time_s",
            "settling_time_band_s"
        ]
    );
    assert_eq!(names.len(), 10 + BATCH_METRICS.len());
    assert!(matches!(&columns[7].1, Column::Text(v) if v.iter().all(|s| *s == "completed")));
    let mut csv = Vec::new();
    result.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    assert_eq!(text.lines().count(), 9);
    assert!(text.starts_with("run,mass,ix,disturbance_scale,initial_dx_m,"));
    assert!(text.lines().nth(1).unwrap().starts_with("0,"));
    assert!(text.lines().nth(1).unwrap().contains(",completed,,,"));
}

#[test]
fn diverged_runs_are_counted_and_left_out_of_the_distribution() {
    // A tight error bound stops every run whose initial position is drawn
    // far from the path.
    let mut s = paper(0.5);
    s.position_error_max = 6.0;
    let vary = parse_list("initial_position=±3").unwrap();
    let result = MonteCarlo::new(&s, ControllerKind::Pc, vary, 16, 1)
        .unwrap()
        .run(None, &|| ())
        .unwrap();
    let d = result.distribution();
    let diverged = result.rows.iter().filter(|r| r.summary.diverged).count();
    assert!(diverged > 0 && diverged < 16, "{diverged} of 16 diverged");
    assert_eq!((d.diverged, d.completed), (diverged, 16 - diverged));
    assert_eq!(d.metrics["final_position_error_m"].count, 16 - diverged);
}

#[test]
fn percentiles_interpolate_between_closest_ranks() {
    let x = [4.0, 1.0, 3.0, 2.0];
    assert_eq!(percentile(&x, 0.5), Some(2.5));
    assert_eq!(percentile(&x, 0.0), Some(1.0));
    assert_eq!(percentile(&x, 1.0), Some(4.0));
    assert!((percentile(&x, 0.05).unwrap() - 1.15).abs() < 1e-12);
    assert!((percentile(&x, 0.95).unwrap() - 3.85).abs() < 1e-12);
    assert_eq!(percentile(&[7.0], 0.95), Some(7.0));
    assert_eq!(percentile(&[], 0.5), None);
}

/// Rows come in run order whatever finishes first; a stop drops the runs
/// in flight, so the rows taken are always runs 0..flown.
#[test]
fn a_stopped_stream_hands_over_runs_0_to_flown_in_order() {
    use quadsmc_sim::montecarlo::Row;
    use std::sync::atomic::{AtomicBool, Ordering};
    let b = batch("mass=±10%", 40, 3);
    let all = b.run(Some(2), &|| ()).unwrap();
    let stop = AtomicBool::new(false);
    let mut taken = Vec::new();
    let mut take = |row: &Row| {
        taken.push(row.clone());
        if taken.len() == 5 {
            stop.store(true, Ordering::Relaxed);
        }
        Ok(())
    };
    let streamed = b.stream(Some(2), &stop, &mut take, &mut || ()).unwrap();
    assert!(streamed.interrupted);
    assert!((5..40).contains(&streamed.flown), "{}", streamed.flown);
    assert_eq!(taken.len(), streamed.flown);
    assert_eq!(taken[..], all.rows[..streamed.flown]);
    // An error from the taker stops the batch and names the run.
    let mut take = |row: &Row| {
        if row.run == 2 {
            Err("disk full".into())
        } else {
            Ok(())
        }
    };
    let failed = b.stream(Some(2), &AtomicBool::new(false), &mut take, &mut || ());
    assert_eq!(
        failed.map_err(|e| e.to_string()),
        Err("run 2: disk full".into())
    );
}

/// The statistics keep at most EXACT_CAP values per metric: exact up to
/// it, a uniform sample beyond, with exact counts either way.
#[test]
fn statistics_are_exact_up_to_the_cap_and_sampled_beyond() {
    use quadsmc_sim::montecarlo::{Row, Statistics, EXACT_CAP};
    let row = batch("", 1, 0).fly(0);
    let mut exact = Statistics::new("paper", ControllerKind::Pc, 0, Vec::new(), 10);
    let mut big = Statistics::new("paper", ControllerKind::Pc, 0, Vec::new(), 3 * EXACT_CAP);
    for i in 0..3 * EXACT_CAP {
        let mut r: Row = row.clone();
        r.run = i;
        // final_position_error_m = i / N, uniform on [0, 1).
        r.summary.final_position_error_m = i as f64 / (3 * EXACT_CAP) as f64;
        if i < 10 {
            exact.add(&r);
        }
        big.add(&r);
    }
    let d = exact.distribution();
    assert_eq!(d.percentiles, "exact");
    let median = d.metrics["final_position_error_m"].median.unwrap();
    assert!((median - 4.5 / (3 * EXACT_CAP) as f64).abs() < 1e-15);
    let d = big.distribution();
    assert_eq!(
        d.percentiles,
        format!("estimated from a uniform sample of {EXACT_CAP} values per metric")
    );
    let spread = d.metrics["final_position_error_m"];
    assert_eq!(spread.count, 3 * EXACT_CAP);
    // A sample of 10⁵ from U[0, 1): each quantile within 0.01 of q.
    for (q, v) in [(0.05, spread.p5), (0.5, spread.median), (0.95, spread.p95)] {
        assert!((v.unwrap() - q).abs() < 0.01, "q = {q}: {v:?}");
    }
}

/// A panic while taking a row (or in a run) ends every thread and is
/// passed on, even with the other threads waiting on the window, rather
/// than leaving the batch waiting for a row that will not come.
#[test]
#[allow(clippy::panic)]
fn a_panic_in_the_batch_is_passed_on_not_waited_for() {
    use std::sync::atomic::AtomicBool;
    let mut s = paper(0.001);
    s.log_every = 1;
    let b = MonteCarlo::new(&s, ControllerKind::Sbc, Vec::new(), 20_000, 0).unwrap();
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut take = |row: &quadsmc_sim::montecarlo::Row| {
            std::thread::sleep(std::time::Duration::from_micros(200));
            if row.run == 100 {
                panic!("taker fails at run 100");
            }
            Ok(())
        };
        b.stream(Some(2), &AtomicBool::new(false), &mut take, &mut || ())
    }));
    assert!(outcome.is_err());
}

#[test]
fn chunks_gathered_in_order_are_the_whole_batch_bit_for_bit() {
    let vary = "mass=±20%,disturbance_scale=0..2,initial_position=±0.3";
    let whole = batch(vary, 7, 11).run(Some(2), &|| ()).unwrap();
    let mut gathered = Vec::new();
    for (first, runs) in [(0, 3), (3, 1), (4, 3)] {
        let chunk = batch(vary, runs, 11).starting_at(first).unwrap();
        let rows = chunk.run(Some(1), &|| ()).unwrap().rows;
        assert_eq!(
            rows.iter().map(|r| r.run).collect::<Vec<_>>(),
            (first..first + runs).collect::<Vec<_>>()
        );
        gathered.extend(rows);
    }
    assert_eq!(gathered.len(), whole.rows.len());
    for (a, b) in gathered.iter().zip(&whole.rows) {
        assert_eq!(a.run, b.run);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.drawn), bits(&b.drawn));
        assert_eq!(
            serde_json::to_string(&a.summary).unwrap(),
            serde_json::to_string(&b.summary).unwrap()
        );
    }
    assert_eq!(
        batch("", 2, 0)
            .starting_at(999_999_999)
            .map(|_| ())
            .map_err(|e| e.to_string()),
        Err("first = 999999999: runs 999999999..1000000001 go past the 1000000000 runs a batch may have".into())
    );
}
