//! A loop for instruction-level profilers (callgrind, perf): PC's f64
//! control step over the recorded paper inputs, `QUADSMC_PROFILE_ROUNDS`
//! times (default 100). Prints the fastest and the median time per step
//! over the rounds, a quick A/B figure on a noisy machine.

use std::hint::black_box;
use std::time::Instant;

use quadsmc_benches::{fastest_and_median, paper_inputs, profile_rounds};
use quadsmc_core::{Controller, Mode, Params, ProposedController};

fn main() {
    let rounds = profile_rounds(100);
    let inputs = paper_inputs::<f64>(1024);
    let Ok(mut pc) = ProposedController::paper(&Params::paper(), Mode::Robust) else {
        eprintln!("PC did not build");
        std::process::exit(1);
    };
    let mut per_step = Vec::with_capacity(rounds);
    let mut sum = 0.0;
    for _ in 0..rounds {
        let start = Instant::now();
        for x in &inputs {
            let out = pc.step(
                black_box(&x.measurement),
                black_box(&x.reference),
                black_box(1e-3),
            );
            sum += black_box(&out).inputs.x;
        }
        per_step.push(start.elapsed().as_secs_f64() * 1e9 / inputs.len() as f64);
    }
    let (fastest, median) = fastest_and_median(per_step);
    println!(
        "PC f64 step: fastest {fastest:.1} ns, median {median:.1} ns over {rounds} rounds (checksum {sum:.3})"
    );
}
