//! The paper scenario flown by PC `QUADSMC_PROFILE_ROUNDS` times (default
//! 20), for profilers; prints the fastest and the median run time.

use std::time::Instant;

use quadsmc_sim::{simulate, ControllerKind, Scenario};

fn main() {
    let rounds: usize = std::env::var("QUADSMC_PROFILE_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20);
    let Ok(scenario) = Scenario::load("paper") else {
        eprintln!("the built-in paper scenario did not load");
        std::process::exit(1);
    };
    let mut times = Vec::with_capacity(rounds);
    let mut rows = 0;
    for _ in 0..rounds {
        let start = Instant::now();
        let run = simulate(&scenario, ControllerKind::Pc);
        times.push(start.elapsed().as_secs_f64() * 1e3);
        rows += run.trace.len();
    }
    times.sort_by(f64::total_cmp);
    let at = |q: f64| {
        times
            .get((q * times.len() as f64) as usize)
            .copied()
            .unwrap_or(f64::NAN)
    };
    println!(
        "paper scenario, PC: fastest {:.2} ms, median {:.2} ms over {rounds} runs ({rows} rows)",
        at(0.0),
        at(0.5)
    );
}
