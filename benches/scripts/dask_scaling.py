"""How a Dask campaign scales against the local batch: the paper scenario
(20 s, PC, ``mass=±20%,disturbance_scale=0..2``, seed 1) flown by
``quadsmc.montecarlo`` on 1 and 2 local threads, on a LocalCluster of 1
single-thread worker process with the default chunk, and on one of 2 such
workers with the default chunk and a sweep of chunk sizes. The
configurations take turns, ``--repeats`` rounds of them, and each is
reported by its median wall time (the machine's speed drifts; turns spread
the drift over all of them). Every campaign's summary is checked against
the local batch's (the same rows, bit for bit).

    .venv/bin/python benches/scripts/dask_scaling.py [--runs 2000] [--repeats 3] [--json]

Prints a markdown table (or one JSON object with --json). Not a test:
timings are machine-dependent; run it on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import statistics
import sys
import time
from contextlib import ExitStack

import quadsmc
from quadsmc import _quadsmc
from quadsmc import distributed as qd

VARY = "mass=±20%,disturbance_scale=0..2"
SEED = 1
SWEEP = (1, 5, 20, 50)


def seconds_of(fn) -> tuple[float, dict]:
    """Wall seconds of one call, and what it returned."""
    start = time.perf_counter()
    result = fn()
    return time.perf_counter() - start, result


def rule_chunk(runs: int, threads: int) -> int:
    """The chunk the default rule gives here, from the median time of a
    few runs flown as a campaign's check run flies (one run, one thread)."""
    def run():
        return _quadsmc._montecarlo("paper", False, 1, "pc", VARY, SEED, 1, None, 0)

    return qd.default_chunk(runs, threads, statistics.median(seconds_of(run)[0] for _ in range(5)))


def start_client(stack: ExitStack, workers: int):
    """A client of a LocalCluster of ``workers`` single-thread processes
    that have imported quadsmc (their first task, outside the timings)."""
    from distributed import Client, LocalCluster

    cluster = stack.enter_context(LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                               dashboard_address=":0", silence_logs=logging.ERROR))
    client = stack.enter_context(Client(cluster))
    quadsmc.montecarlo("paper", runs=2 * workers, vary=VARY, seed=SEED, duration=0.1, client=client, chunk=1)
    return client


def configurations(stack: ExitStack, runs: int) -> list[dict]:
    """Each configuration: its name, thread count, chunk (None: local),
    whether the chunk is the rule's, and the call that flies it."""
    def local(threads):
        return lambda: quadsmc.montecarlo("paper", runs=runs, vary=VARY, seed=SEED, threads=threads)

    def dask(client, chunk):
        return lambda: quadsmc.montecarlo("paper", runs=runs, vary=VARY, seed=SEED, client=client, chunk=chunk)

    out = [{"config": "local batch, 2 threads", "threads": 2, "chunk": None, "default": False, "run": local(2)},
           {"config": "local batch, 1 thread", "threads": 1, "chunk": None, "default": False, "run": local(1)}]
    one, two = start_client(stack, 1), start_client(stack, 2)
    default1, default2 = rule_chunk(runs, 1), rule_chunk(runs, 2)
    out.append({"config": "Dask, 1 worker", "threads": 1, "chunk": default1, "default": True,
                "run": dask(one, default1)})
    for chunk in sorted({*SWEEP, default2}):
        out.append({"config": "Dask, 2 workers", "threads": 2, "chunk": chunk, "default": chunk == default2,
                    "run": dask(two, chunk)})
    return out


def measure(runs: int, repeats: int) -> dict:
    """Median wall time of every configuration over ``repeats`` rounds,
    and the ratios the targets are stated in."""
    with ExitStack() as stack:
        configs = configurations(stack, runs)
        times: list[list[float]] = [[] for _ in configs]
        reference = None
        for _ in range(repeats):
            for c, samples in zip(configs, times):
                seconds, result = seconds_of(c["run"])
                samples.append(seconds)
                reference = reference or result["summary"]
                if result["summary"] != reference:
                    raise SystemExit(f"{c['config']}, chunk {c['chunk']}: the summary differs from the local batch's")
    rows = []
    for c, samples in zip(configs, times):
        rows.append({k: v for k, v in c.items() if k != "run"} | {
            "tasks": None if c["chunk"] is None else math.ceil(runs / c["chunk"]),
            "seconds": statistics.median(samples), "min_s": min(samples), "max_s": max(samples)})
    local = {r["threads"]: r["seconds"] for r in rows if r["chunk"] is None}
    for r in rows:
        r["runs_per_s"] = runs / r["seconds"]
        r["vs_local_2_threads"] = local[2] / r["seconds"]
        # Dask's cost: the time over the local batch on as many threads,
        # as a share and per task.
        extra = None if r["chunk"] is None else r["seconds"] - local[r["threads"]]
        r["overhead_pct"] = None if extra is None else 100 * extra / local[r["threads"]]
        r["added_ms_per_task"] = None if extra is None else 1e3 * extra / r["tasks"]
    d1 = next(r for r in rows if r["default"] and r["threads"] == 1)
    d2 = next(r for r in rows if r["default"] and r["threads"] == 2)
    return {
        "runs": runs,
        "repeats": repeats,
        "rows": rows,
        "speedup_2_vs_1_worker": d1["seconds"] / d2["seconds"],
        "local_speedup_2_vs_1_thread": local[1] / local[2],
        "ms_per_run_1_thread": 1e3 * local[1] / runs,
    }


def markdown(m: dict) -> str:
    """The measurements as a markdown table and a few lines of ratios."""
    lines = ["| configuration | chunk | tasks | wall (s), median [min–max] | runs/s | × local 2 threads "
             "| overhead | added per task |",
             "|---|---|---|---|---|---|---|---|"]
    for r in m["rows"]:
        chunk = "" if r["chunk"] is None else f"{r['chunk']}{' (default)' if r['default'] else ''}"
        tasks = "" if r["tasks"] is None else str(r["tasks"])
        overhead = "" if r["overhead_pct"] is None else f"{r['overhead_pct']:+.1f} %"
        per_task = "" if r["added_ms_per_task"] is None else f"{r['added_ms_per_task']:+.1f} ms"
        lines.append(f"| {r['config']} | {chunk} | {tasks} | {r['seconds']:.2f} [{r['min_s']:.2f}–{r['max_s']:.2f}] "
                     f"| {r['runs_per_s']:.0f} | {r['vs_local_2_threads']:.2f} | {overhead} | {per_task} |")
    lines += ["",
              f"- {m['runs']} runs, {m['repeats']} rounds; a run takes {m['ms_per_run_1_thread']:.1f} ms on one thread.",
              f"- 2 workers over 1 worker, default chunks: {m['speedup_2_vs_1_worker']:.2f}× "
              f"(the local batch, 2 threads over 1: {m['local_speedup_2_vs_1_thread']:.2f}×).",
              "- overhead: the median wall time over the local batch's on as many threads; added per task: "
              "that time divided by the tasks."]
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    args = parser.parse_args()
    m = measure(args.runs, args.repeats)
    print(json.dumps(m) if args.json else markdown(m))
    return 0


if __name__ == "__main__":
    sys.exit(main())
