"""What Python costs on top of the Rust runner: `quadsmc.simulate("paper")`
against the criterion median of the same run in Rust and, call for call in
one process, against the same work done by Rust alone
(`_quadsmc._rust_run_seconds`); and the per-call cost of a step-level
controller's `step()`.

    .venv/bin/python benches/scripts/python_overhead.py [--criterion target/criterion]

Prints one JSON object. Not a test: timings are machine-dependent.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import quadsmc


def median_seconds(fn, repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def criterion_median_ns(root: Path, full_id: str) -> float | None:
    for bench in root.glob("**/new/benchmark.json"):
        if json.loads(bench.read_text()).get("full_id") == full_id:
            estimates = json.loads((bench.parent / "estimates.json").read_text())
            return estimates["median"]["point_estimate"]
    return None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--criterion", type=Path, default=Path("target/criterion"))
    parser.add_argument("--repeats", type=int, default=30)
    args = parser.parse_args()

    quadsmc.simulate("paper", "pc")  # warm caches
    py_run = median_seconds(lambda: quadsmc.simulate("paper", "pc"), args.repeats)
    rust_ns = criterion_median_ns(args.criterion, "scenario/paper/pc")
    # The same work in Rust alone, call for call in this process: the ratio
    # of the two medians does not drift with the machine's speed.
    ratios = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        quadsmc.simulate("paper", "pc")
        python = time.perf_counter() - start
        ratios.append(python / quadsmc._quadsmc._rust_run_seconds("paper", False, "pc"))

    pc = quadsmc.ProposedController()
    state = np.array([0.5, 0.5, 0.0, 0.05, 0.05, 0.05, 0, 0, 0.01, 0, 0, 0])
    ref = quadsmc.reference(0.0)
    calls = 20_000

    def loop():
        for _ in range(calls):
            pc.step(state, ref, 1e-3)

    per_update = median_seconds(loop, 5) / calls
    result = {
        "python_simulate_paper_ms": py_run * 1e3,
        "rust_runner_paper_ms": None if rust_ns is None else rust_ns / 1e6,
        "python_over_rust": None if rust_ns is None else py_run / (rust_ns / 1e9),
        "python_over_rust_same_process": statistics.median(ratios),
        "python_update_us": per_update * 1e6,
    }
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
