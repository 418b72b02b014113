//! The paper scenario flown by PC `QUADSMC_PROFILE_ROUNDS` times (default
//! 20), for profilers; prints the fastest and the median run time.

use std::time::Instant;

use quadsmc_benches::{fastest_and_median, profile_rounds};
use quadsmc_sim::{simulate, ControllerKind, Scenario};

fn main() {
    let rounds = profile_rounds(20);
    let Ok(scenario) = Scenario::load("paper") else {
        eprintln!("the built-in paper scenario did not load");
        std::process::exit(1);
    };
    let mut times = Vec::with_capacity(rounds);
    let mut rows = 0;
    for _ in 0..rounds {
        let start = Instant::now();
        let Ok(run) = simulate(&scenario, ControllerKind::Pc) else {
            eprintln!("PC did not build");
            std::process::exit(1);
        };
        times.push(start.elapsed().as_secs_f64() * 1e3);
        rows += run.summary.samples;
    }
    let (fastest, median) = fastest_and_median(times);
    println!(
        "paper scenario, PC: fastest {fastest:.2} ms, median {median:.2} ms over {rounds} runs ({rows} control steps)"
    );
}
