"""Regenerates BENCHMARKS.md: runs the criterion benches, the Python
overhead script, a Monte Carlo scaling run and the long-run memory
measurements, and writes every median with the machine it was measured on.
`make bench-report` runs it.

    .venv/bin/python benches/scripts/report.py [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from dask_scaling import markdown as dask_markdown  # noqa: E402  (the table, written once)
CRITERION = ROOT / "target" / "criterion"
QUADSMC = ROOT / "target" / "release" / "quadsmc"
STEPS = 20_001  # control steps of the 20 s paper scenario at 1 kHz
HOUR_STEPS = 3_600_001  # and of one hour

# Peak resident memory limits of issue 17 (MB), by command.
RSS_LIMITS_MB = {"run": 50.0, "montecarlo": 100.0}

# The budgets of the performance issue, by criterion id (ns).
TARGETS = {"control_step/pc/f64": 60.0, "scenario/paper/pc": 5e6}

# The hand-written analysis of the measurements, emitted before the history.
ANALYSIS = """\
This section and the history below are kept in `benches/scripts/report.py`
and written back unchanged by every report; the tables above are measured
anew. `make bench` runs the criterion benches (`benches/`);
`make bench-report` regenerates this file with the machine, every median,
the Python overhead (`benches/scripts/python_overhead.py`) and the Monte
Carlo scaling.

Medians from one report on this 2-core machine (the report committed in
07600f8). Its speed drifts by up to 20 % between sittings: the same build
measured 6.2 and 8.0 ms for the paper run an hour apart, so compare numbers
from one report only; in the eleven reports of the last sitting the paper
run read 6.0–7.3 ms, the PC step 88–133 ns and the 1 → 2 thread speed-up
1.47–1.93×, as other tenants came and went; in quiet minutes the PC step is
88 ns and the run 6.0–6.2 ms.

| what | median | target |
|---|---|---|
| PC control step, f64 | 94 ns | ≤ 60 ns: missed |
| PC control step, f32 | 82 ns (0.88 × f64) | ≤ f64: met |
| SBC / BSMC / ASMC step, f64 | 59 / 65 / 78 ns (127 / 127 / 198 before two fixes: see below) | |
| plant derivative / one RK4 step | 20 / 116 ns | |
| paper scenario, 20 s at 1 kHz, RK4, trace at every step, PC (before issue 17) | 6.2 ms (3.2 M steps/s) | ≤ 5 ms: missed |
| the same flight as a bare loop: reference, PC, actuator, RK4, nothing else (`bare_loop/paper/pc`) | 5.0 ms | |
| its metrics (`summarize`, before issue 17; now online, inside the run) | 2.2 ms | |
| `quadsmc.simulate("paper")` from Python | 9.1 ms; 1.00 × the same work in Rust alone, timed call for call in one process | ≤ 1.1 ×: met |
| `ProposedController.step()` from Python | 4.2 µs per call | |
| Monte Carlo, 64 paper runs, 1 → 2 threads | 111 → 203 runs/s, 1.83 × | ≥ 1.8 ×: met |

The loop allocates nothing per step (`crates/quadsmc-sim/tests/allocations.rs`
counts the allocations of a 2 s and a 4 s run: equal). From Python nothing
is copied on the way out: every `Result` array is a view into the one trace
array the runner filled. The Python ratio is measured against
`_quadsmc._rust_run_seconds` (the same load, run and metrics, timed in
Rust) alternately in one process: against criterion medians from other
minutes of the same report the ratio read 0.85×, 1.04× and 1.12× for
unchanged bindings.

### What the profile found and what changed

perf and callgrind on `benches/examples/profile_step.rs` and
`profile_scenario.rs`, which loop PC's step over the recorded paper inputs
and fly the paper run; the history below has the figure for each change:

- glibc's correctly rounded `atan2` and `sincos` were 40 % of the PC step
  and most of the plant's derivative. f64 now uses the crate's own kernels
  for sin, cos, sin_cos, atan and atan2 (`quadsmc_core::math::f64_native`):
  polynomials fitted by `crates/quadsmc-core/scripts/fit_f64_kernels.py`
  (a test checks that `math.rs` holds what it prints), Cody–Waite
  reduction, Estrin evaluation, within 1 ulp of glibc over dense and random
  sweeps (`crates/quadsmc-core/tests/math_f64.rs`), at about half the
  instructions. Table 4 did not move in any printed digit.
- With the kernels inlined, LLVM took its `sin`/`cos` intrinsics of the
  |x| > 10⁵ fallback for cheap and called libm's on every Δ(t) beside the
  kernel (seen in the disassembly); the fallback is now a cold, out-of-line
  call.
- The limit test of the attitude command compares squares (no square root
  on the common path), the input check is one branch-free pass, the
  mixer's 1/b and 1/d are taken once per step (1/dt was too, until the
  fuzzer showed that it overflows f32 for a subnormal dt and gives
  0·∞ = NaN), and the command, atan2 and the attitude adaptation are
  inlined into the step; the release profile has one codegen unit, so the
  step's parts are optimised together.
- The runner writes each trace row in place and evaluates Δ(t) once per
  step, for the trace and the first RK4 stage.
- The step benches had a `k % len` per iteration, a 64-bit division that
  cost a third of the step it was timing; they now time their own loop
  (`iter_custom`) over the recorded inputs.
- A performance cliff: with the leak factor an `Option`, LLVM computed the
  leaky arm of every estimate's step speculatively and multiplied the
  `None`'s uninitialised payload. In one build that was a stack address,
  which read as an f64 is subnormal: a microcode assist per estimate and a
  PC step of 186–432 ns instead of 89 (found by setting FTZ/DAZ, located by
  an underflow trap). The adaptation is now monomorphised with and without
  leakage (`adaptation::Prepared`), so the step without leakage has no leak
  arithmetic at all; clamps are single compare-and-selects
  (`quadsmc_core::select`, `maxsd`/`minsd` on x86); the runner reuses the
  last RK4 stage's Δ(t + h) as the next step's Δ(t) when the times are the
  same number, and counts logged steps instead of taking `k % log_every`.
  Traces are bit-identical.

Instructions (callgrind, deterministic): a PC step 1 739 → 1 306 → 1 182;
one paper run 113.5 M → 90.3 M, 4 490 → 4 203 per closed-loop step in the
last round; the firmware's f32 step 2 145 → 1 786 → 1 575 (its controller
flash 10 840 → 16 440 B: the step is compiled with and without leakage; see
[examples/firmware-cortex-m4/README.md](examples/firmware-cortex-m4/README.md)).

### Two cliffs in the baselines' steps, found and removed

Criterion measured the ASMC step at 198 ns and SBC and BSMC at 127 ns,
while a plain loop over the same inputs (`profile_step.rs` switched to the
controller) measured 105 and 58 ns. Callgrind's call counts in the
criterion binary showed why: there LLVM had kept two pieces out of line.
nalgebra's `Zip::next` in ASMC's adaptation cost 323 instructions for three
axes; it is now written axis by axis (de9a7a5). The shared cascade step
(`NominalCascade::step`, since issue 14 the `position` and `attitude`
loops of `control::cascade::Cascade`), out of line with its 330-byte
output returned through memory, took an SBC step to 925 instead of 661
instructions and twice the time. It is now always inlined (5caacf6). The steps now measure
59, 65 and 79 ns, and the traces are bit-identical.

### Why the targets are missed, and why issue 5 is marked blocked

The PC step has no hot spot left. Its work runs in one chain: position laws
→ force → tilt and thrust limits → √ → two atan2 (a division and a 12-term
polynomial each) → command filter → three attitude laws and their
adaptation → mixer → four √ for Ω. In `profile_step.rs` the step is 1 182
instructions (callgrind) in 85 ns, 4.0 per cycle at the 3.5 GHz the clock
measures. At 60 ns it would need 5.6 per cycle on this 6-wide core, or a
third fewer instructions. Two measurements bound what is left:

- 553 of the 1 182 instructions are arithmetic, compares, logic and
  shuffles on xmm registers. This core issues those on three ports, so they
  alone take 184 cycles, 53 ns: 60 ns would keep the three ports 88 % busy
  from the first instruction of the step to the last.
- Deleting, for measurement only, the two atan2 (their quotients kept), the
  copy of the estimates into the output and μ̂'s division by dt, all at
  once, gives 68 ns in `profile_step.rs` (85 ns with them). No remaining
  part is larger than those.

The paper run is a bare closed loop plus the runner's bookkeeping. The
bench `bare_loop/paper/pc` flies the same flight, bit for bit, from the
core's parts alone (reference, PC, ideal actuator, RK4, Δ(t) remembered as
the runner does; no trace, metric signals or checks): 4.97–5.02 ms against
6.0–6.2 ms for the paper run, the two binaries alternated. So the bare loop
alone uses the whole 5 ms budget. Inside it PC's 20 001 steps are 1.8 ms and
the rest (the RK4 step is 115 ns, four derivatives and twelve sin/cos)
about 3.2 ms. Taken apart, the runner's 1.0–1.2 ms is mostly the trace
(0.5 ms: 0.3 for writing 73 numbers a step, 0.24 for moving 11.7 MB through
memory) and the metric signals (0.2 ms). Writing the plant's sin/cos at the
RK4 stages 2–4 by angle addition took 5.6 % of the instructions out of each
step and no time.

Neither target is within reach on the portable x86-64 baseline the
published builds use. Even with the atan2 gone, which no trade of the
kernels' 1-ulp accuracy would buy, the step stays above 60 ns. Even with
PC's step at its 60 ns target the run would take about 5.5 ms: with the
trace on, 5 ms needs the bare loop at about 3.9 ms, a fifth faster than it
is, and the plant's share of it did not get faster with fewer instructions.
So issue 5 is marked blocked on these two targets rather than left open;
its other targets (the f32 step, the Python overhead, the Monte Carlo
speed-up) are met.

- Removing one part at a time measured where the 88 ns go: the two atan2
  16 ns beyond their divisions, the attitude adaptation (15 estimates)
  23 ns, the input check 5 ns, sin/cos of ψd 4 ns.
- The step is throughput-bound. Two PC steps on independent controllers,
  interleaved, take twice the time of one (178 against 88 ns), so the
  chain's latency is not what it waits on. llvm-mca counts about 1 500 µops,
  250 cycles at six per cycle. Shortening the chain from the atan2 to the
  attitude laws by about 20 cycles (the command filter as an affine map of
  its input) measured slower, 87.7 against 85.1 ns.
- Other instruction sets: AVX2 and FMA (`-C target-cpu=x86-64-v3`,
  bit-identical) measured 84 ns; AVX-512 (`native`) measured 120 ns.
- Tried and dropped because they were no faster (each one in the history
  below):
  - atan2 with one division;
  - fat LTO;
  - the two atan2 or the plant's three sin/cos written as lanes for the
    autovectoriser;
  - sin/cos of two angles in the two lanes of one SSE2 register
    (`wide::f64x2`, bit-identical to two calls). It took 4.4 % fewer
    instructions per closed-loop step but was slower, RK4 119 → 135 ns.
"""

HISTORY = """\
Issue 17 (streaming runs, online metrics, Monte Carlo in bounded memory),
one sitting, the binaries of 5ba05cc (before) and 17dbe24 (after)
alternated 30 times, `quadsmc run paper --controller pc --json` as a whole
process (load, fly, metrics, JSON): 29.9 → 14.6 ms (median ratio 0.46).
Before, the run kept its trace (11.7 MB) and eleven full-rate signals and
then took one 15 001-point FFT per input; now no row is built unless a sink
wants it, the metrics are accumulators updated each step, and the
chattering index is 29 FFTs of 1 000 points. One hour of flight (`--duration
3600 --json`): 10.2 s and 2.95 GB before, 3.0 s and 5 MB after; ten hours
4.9 MB. `montecarlo paper --runs 1000000 --duration 0.01`: 2.7 GB before,
16 MB and 20 s after (52 s in a first version that planned an FFT and
filled a Hann window for every run, even one ending before the metric
window; they are now made at the first sample in the window).

Each change measured by `cargo bench -p quadsmc-benches` before and after, in
one sitting (medians):

| change | scenario/paper/pc | control_step/pc/f64 |
|---|---|---|
| first runner: one `Vec` per trace column, 71 pushes per step | 13.7 ms | 126 ns |
| trace stored row after row, one copy per logged step | 9.8 ms | 126 ns |
| one sin/cos per angle in the plant, tan(tilt_max) once per controller, the filter's e^(−ωh) cached, Δ once per RK4 stage time | 9.3 ms | 127 ns |
| metric signals preallocated, Δ for the trace only on logged steps | 8.6 ms | 127 ns |
| Python: the trace handed to numpy without a copy (`simulate` 26 → 13.6 ms) | — | — |
| every `Result` array a view into the one trace array (Python `simulate` 13.0 → 11.1 ms: 1.23× → 1.04× the Rust run plus metrics) | — | — |
| f32-native math for the firmware, and the input range check the fuzzer asked for (PC f32 89 → 103 ns) | 8.5 ms | 131 ns |

The second round of issue 5 (commits e253f0c … 2a5883f). Between sittings
this machine's speed moved by up to 20 % (the same binary measured 7.5 and
9.1 ms), so each figure below is compared only with others of its own
sitting; callgrind's instruction counts (deterministic) back them.

Sitting 1, the benches as they were then (`k % len` per iteration):

| commit, change | scenario/paper/pc | control_step/pc/f64 |
|---|---|---|
| fa03d29, before | 9.06 ms | 136 ns |
| e253f0c: own f64 sin/cos/atan2 kernels (within 1 ulp of glibc), the limit test in squares, a branch-free input check, 1/dt once (undone in 22781e4: the fuzzer found 1/dt overflowing f32) | 7.88 ms | 171 ns: slower, because LLVM, taking its `sin`/`cos` intrinsics for cheap, called libm's beside the kernel for the \|x\| > 10⁵ fallback |
| e190a4a: trace rows by slices, Δ(t) once per step for the trace and the first RK4 stage | 8.9 ms (noisy: 8.1–9.8) | 173 ns |
| cb03f26: the fallback cold and out of line; one codegen unit | 7.46 ms | 115 ns |

Sitting 2, the step benches timing their own loop (`iter_custom`, no `%`,
which had cost a third of the step), the scenario bench unchanged:

| commit, change | scenario/paper/pc | control_step/pc/f64 |
|---|---|---|
| fa03d29, before | 7.49–7.81 ms | 174–192 ns (this harness inlines the old step worse) |
| 2a5883f: reciprocals in the mixer and the baselines' 1/b, the robust command, atan2 and the attitude adaptation inlined | 6.77 ms | 90.4–91.7 ns |

Instructions (callgrind, `benches/examples/profile_step.rs` and
`profile_scenario.rs`): a PC step 1 739 → 1 306; one paper run (load and
fly) 113.5 M → 90.3 M, of which the trace rows written in place (d3c7477,
`Trace::push_with`) saved 1.8 M. The firmware's f32 PC step 2 145 → 1 786.

Sitting 3 (commits cf86a59 … d4b9f7d), `benches/examples/profile_step.rs`
(median of 100 rounds of 1 024 steps) for the step, callgrind for the run:

| commit, change | PC f64 step | instructions per PC step | instructions per closed-loop step of the paper run |
|---|---|---|---|
| 11ae086, before | 87.8–88.0 ns | 1 305 | 4 490 |
| cf86a59: the leak factor no longer an `Option` (a build whose speculated leak arm read a stack address as a subnormal ran 186–432 ns; FTZ/DAZ and an underflow trap found it) | 88.1 ns | 1 305 | — |
| 0aaee70: the input check through references, no copy of the 24 components | 87.5 ns | 1 316 | — |
| 4ab8e5c: branch-free clamps (`select`), and the adaptation monomorphised with and without leakage instead of both arms computed and selected | 85.0 ns | 1 182 | 4 338 |
| 78c09ed, d4b9f7d: the logged steps counted (no `k % log_every`); Δ(t + h) of the last RK4 stage reused as the next step's Δ(t) when the times are equal | — | — | 4 203 |

Where the 88 ns went, by removing one part at a time (same sitting, not
kept): the two atan2 16 ns beyond their divisions, the attitude adaptation
(15 estimates) 23 ns, the input check 5 ns, sin/cos of ψd 4 ns, copying the
estimates into the output 2 ns. Tried and dropped, because they measured
slower: the two atan2 as one two-lane computation (88 ns against 85: the
selects cost the primary interval a second division), the plant's three
sin/cos in lanes (+148 instructions per step), `-C target-cpu=native`
(AVX-512: 120 ns against 88). `-C target-cpu=x86-64-v3` (AVX2, FMA; the
numbers are bit-identical, Rust does not contract to FMA) gave 84.0 ns
against 87.8; the published builds stay at the portable x86-64 baseline.

Sitting 4 (commits de9a7a5, 5caacf6): the baselines' steps, criterion medians
of one run each before and after:

| commit, change | SBC / BSMC / ASMC step, f64 | ASMC step, f32 |
|---|---|---|
| 8ba6d2b, before | 127 / 127 / 198 ns | 183 ns |
| de9a7a5: ASMC's k̂ adapted axis by axis; through a chain of `zip`s LLVM had left nalgebra's `Zip::next` out of line in the bench's build, 323 instructions for three axes | 127 / 127 / 111 ns | 106 ns |
| 5caacf6: the shared cascade step (`NominalCascade::step`) always inlined; out of line, with its 330-byte output returned through memory, an SBC step took 925 instead of 661 instructions and twice the time | 60 / 65 / 78 ns | — |

Both were found by comparing criterion with a plain loop over the same
inputs (`profile_step.rs` switched to the controller: ASMC 105 ns, SBC 58 ns)
and reading callgrind's call counts in the criterion binary. Paper traces are
bit-identical after each.

Tried in the same sitting and dropped, because they did not measure faster:
atan2 with one division instead of two (t from y and x directly, as accurate:
PC step 85.6 against 85.0 ns); the plant's u1/m once instead of three
divisions (RK4 step 115.7 against 116.5 ns, noise); fat LTO (PC step 85.0
both, paper run unchanged); sin/cos of two angles in the two lanes of one
SSE2 register (`wide::f64x2`, bit-identical to two calls), used for the plant's
angles, the helix and the disturbance: 4.4 % fewer instructions per
closed-loop step, but the RK4 step 119 → 135 ns, and with roll and pitch as
the pair their 16-byte load straddled two stores of the stage state, 7.3 ms
per paper run against 5.9; the plant's derivative always inlined (6.5 ms
against 6.0). Two PC steps interleaved on independent
controllers take twice the time of one (88 → 178 ns per pair), so the step is
throughput-bound, not waiting on its dependency chain; writing no trace
(`log_every` = 100 000) saves 3 % of the paper run.

Sitting 5, the reach of what is left (`profile_step.rs`, median of 100
rounds; baseline 85.1 ns; none of it kept):

| change, for measurement only | PC f64 step |
|---|---|
| the estimates not copied into the output | 82.7 ns |
| μ̂'s rate taken as η1·e² instead of (μ̂⁺ − μ̂)/dt (no division) | 82.8 ns |
| both, and the two atan2 replaced by their quotients alone | 68.0 ns |
| the command filter written as an affine map of its input, x⁺ = (1 − A)·u + (A·x + B·v), to shorten the chain from the atan2 to the attitude laws | 87.7 ns |
| `-C target-cpu=x86-64-v3` (no change to the paper run: 6.0 ms both) | 81.0 ns |

Even with the atan2 deleted outright the step is over 60 ns. Callgrind
counts 553 arithmetic, compare, logic and shuffle instructions on xmm
registers in the step's 1 182; this core issues those on three ports, so
they alone take 184 cycles, 53 ns at the 3.5 GHz the clock measures. The
affine filter shortened the longest chain by about 20 cycles and measured
slower, which agrees with the interleaving figure above: the step is limited
by how much it computes, not by how long its chain is.

The paper run, taken apart in the same sitting (`profile_scenario.rs`,
median of 20 runs, the binaries alternated; none of it kept):

| change, for measurement only | paper run, PC |
|---|---|
| as it is | 6.09–6.20 ms |
| no trace rows | 5.59–5.65 ms |
| the same trace rows written over one row that stays in cache | 5.87–5.94 ms |
| no metric signals | 5.96–6.09 ms (base 6.16–6.35 in that pair) |
| the plant's sin/cos at RK4 stages 2–4 by angle addition from stage 1 (235 fewer instructions per step, 5.6 %) | 6.11–6.13 ms (base 6.09–6.23 in that pair) |

So the trace costs 0.5 ms, 0.3 for writing 73 numbers a step and 0.24 for
moving 11.7 MB through memory; sitting 4's 3 % (`log_every` = 100 000)
did not hold up when the two builds were alternated. Fewer instructions in
the plant did not make the run faster. `bare_loop/paper/pc` (added here)
flies the same flight, bit for bit, from the core's parts alone, Δ(t)
remembered as the runner does: with no trace, metric signals or checks it
measured 4.97–5.02 ms against 6.0–6.2 ms for the paper run (the binaries
alternated), so the bare loop alone uses the whole 5 ms budget. Its first
version evaluated Δ(t) three times a step instead of the runner's two and
measured 5.05–5.14 ms. Placed in the scenario bench's binary, it made
`scenario/paper/pc` measure slower (6.34–6.84 against 6.15–6.36 ms, the two
binaries alternated), so it has a binary of its own.

Sitting 6 (issue 15: d̂2's projection box, Ω from the held rotor speeds,
the FPU's square root on the M4F). The PC f64 step, criterion, six
alternated pairs of 6f14b4e and this build on a busy machine: median
ratio new/old 1.00 (medians 88–183 ns old, 90–108 ns new); callgrind on
`profile_step.rs`, per step (11 rounds less 1, over 10 240 steps): 916 →
907 instructions. On the Cortex-M4F the held speeds' four clamps cost
10 instructions a step once 1/b, 1/d and the squared limits were prepared
at construction (`InverseMixer`; 63 before), and the FPU's `vsqrt.f32` in
place of `libm::sqrtf` (about 55 instructions, six calls a step) took the
step from 1 570 to 1 288 instructions.
"""


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    print("+", " ".join(cmd), file=sys.stderr)
    return subprocess.run(cmd, cwd=ROOT, check=True, text=True, **kw)


def criterion_medians() -> dict[str, float]:
    out = {}
    for bench in CRITERION.glob("**/new/benchmark.json"):
        full_id = json.loads(bench.read_text())["full_id"]
        est = json.loads((bench.parent / "estimates.json").read_text())
        out[full_id] = est["median"]["point_estimate"]
    return out


def fmt_ns(ns: float) -> str:
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.2f} µs"
    return f"{ns:.1f} ns"


def machine() -> str:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    rustc = subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip()
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, {rustc}, Python {platform.python_version()}"


def montecarlo_scaling(runs: int, repeats: int = 5) -> list[tuple[int, float]]:
    """Median wall time of `quadsmc montecarlo` per thread count (1, 2), the
    two counts alternated so that the machine's drift falls on both."""
    samples: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(repeats):
        for threads in samples:
            start = time.perf_counter()
            run([str(QUADSMC), "montecarlo", "paper", "--runs", str(runs), "--threads", str(threads),
                 "--vary", "mass=±20%,disturbance_scale=0..2", "--out", str(ROOT / "target" / "mc-bench"), "--force"],
                stdout=subprocess.DEVNULL)
            samples[threads].append(time.perf_counter() - start)
    return [(threads, statistics.median(times)) for threads, times in samples.items()]


GNU_TIME = Path("/usr/bin/time")


def peak_rss(args: list[str]) -> tuple[float, float]:
    """(wall seconds, peak resident MB) of one `quadsmc` process, its output
    discarded. Linux records a process's peak from before its exec too, so a
    child spawned from this interpreter would report at least the
    interpreter's own RSS (about 14 MB): GNU time (`/usr/bin/time`, a small
    C program) launches it when present; else the kernel's accounting of the
    child (wait4) is used and the floor stays in the figure."""
    print("+ quadsmc", " ".join(args), file=sys.stderr)
    command = [str(QUADSMC), *args]
    if GNU_TIME.exists():
        command = [str(GNU_TIME), "-f", "%M", *command]
    start = time.perf_counter()
    child = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    err = child.stderr.read() if child.stderr else ""
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 1):
        raise SystemExit(f"quadsmc {' '.join(args)} exited {code}: {err}")
    if GNU_TIME.exists():
        return wall, float(err.strip().splitlines()[-1]) / 1024.0  # KiB
    return wall, usage.ru_maxrss / 1024.0  # ru_maxrss is in KiB on Linux


def long_runs() -> list[tuple[str, float, float, float]]:
    """(command, wall s, peak MB, limit MB) of the long runs of issue 17."""
    trace = ROOT / "target" / "soak-bench.csv"
    cases = [
        ("run paper --controller pc --duration 20 --json", None, "run"),
        ("run paper --controller pc --duration 3600 --json", None, "run"),
        ("run paper --controller pc --duration 36000 --json", None, "run"),
        (f"run paper --controller pc --duration 3600 --json --out {trace} --force", trace, "run"),
        ("montecarlo paper --runs 1000000 --duration 0.01 --json", None, "montecarlo"),
    ]
    rows = []
    for command, output, kind in cases:
        wall, mb = peak_rss(command.split())
        if output is not None:
            output.unlink(missing_ok=True)  # 4.6 GB
        rows.append((command.replace(str(ROOT) + "/", ""), wall, mb, RSS_LIMITS_MB[kind]))
    return rows


def dask_default(m: dict, threads: int) -> dict:
    """The Dask row with the default chunk on `threads` workers."""
    return next(r for r in m["rows"] if r["default"] and r["threads"] == threads)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter criterion runs")
    args = parser.parse_args()
    timing = ["--warm-up-time", "1", "--measurement-time", "3"] if args.quick else []
    run(["cargo", "bench", "-p", "quadsmc-benches", "--", *timing])
    run(["cargo", "build", "--release", "-p", "quadsmc-cli"])
    medians = criterion_medians()
    py = json.loads(run([sys.executable, "benches/scripts/python_overhead.py"], capture_output=True).stdout)
    traced = medians.get("scenario/paper-trace/pc/memory")
    mc_runs = 64
    mc = montecarlo_scaling(mc_runs)
    long = long_runs()
    dask = json.loads(run([sys.executable, "benches/scripts/dask_scaling.py", "--json"], capture_output=True).stdout)

    lines = ["# Benchmarks", "", "Regenerate with `make bench-report` (about 20 minutes). Machine:", "", f"    {machine()}", "",
             "Medians of criterion runs (`cargo bench -p quadsmc-benches`); these", "machines are shared, so compare numbers from one run only.", "",
             "| benchmark | median | target |", "|---|---|---|"]
    for full_id in sorted(medians):
        target = TARGETS.get(full_id)
        verdict = "" if target is None else (f"≤ {fmt_ns(target)}: " + ("met" if medians[full_id] <= target else "missed"))
        lines.append(f"| `{full_id}` | {fmt_ns(medians[full_id])} | {verdict} |")
    paper = medians.get("scenario/paper/pc")
    lines += [""]
    if paper:
        lines += [f"Closed-loop steps per second (PC, paper scenario, RK4, metrics online, no trace kept): "
                  f"{STEPS / (paper / 1e9) / 1e6:.2f} million.", ""]
    hour = medians.get("scenario/paper-3600s/pc")
    if paper and hour:
        ratio = (hour / HOUR_STEPS) / (paper / STEPS)
        lines += [f"Per-step cost of one hour (`scenario/paper-3600s/pc`, {fmt_ns(hour / HOUR_STEPS)} a step) "
                  f"against the 20 s run ({fmt_ns(paper / STEPS)} a step): {ratio:.2f}× "
                  f"(target ≤ 1.2×: {'met' if ratio <= 1.2 else 'missed'}).", ""]
    bare = medians.get("bare_loop/paper/pc")
    if paper and bare:
        lines += [f"The same flight as a bare loop of the core's parts (`bare_loop/paper/pc`: reference, PC, "
                  f"ideal actuator, RK4; no trace, metric signals or checks) takes {fmt_ns(bare)}, against "
                  f"{fmt_ns(paper)} for the paper run.", ""]
    pc32, pc64 = medians.get("control_step/pc/f32"), medians.get("control_step/pc/f64")
    if pc32 and pc64:
        lines += [f"PC step f32/f64 time ratio: {pc32 / pc64:.2f} (target: ≤ 1).", ""]
    lines += ["## Python", "",
              f"- `quadsmc.simulate(\"paper\")`: {py['python_simulate_paper_ms']:.2f} ms (median of 30), which includes the run and its metrics.",
              f"- Against the same work done by Rust alone (load, fly with the trace in memory; `_quadsmc._rust_run_seconds`), "
              f"timed call for call in the same process so the machine's drift cancels: "
              f"{py['python_over_rust_same_process']:.2f}× (median of 30 ratios; target: ≤ 1.10×).",
              f"- For reference, the criterion median of the same run in Rust (`scenario/paper-trace/pc/memory`, "
              f"{fmt_ns(traced or float('nan'))}) comes from other minutes of the report: "
              f"{py['python_simulate_paper_ms'] / ((traced or float('nan')) / 1e6):.2f}×.",
              f"- `ProposedController.step()` from Python: {py['python_update_us']:.2f} µs per call, against {fmt_ns(pc64 or float('nan'))} in Rust: the call, argument checks and dict building dominate.",
              "", "## Monte Carlo", "",
              f"`quadsmc montecarlo paper --runs {mc_runs} --vary mass=±20%,disturbance_scale=0..2` (20 s runs; "
              "whole process, median of 5, 1 and 2 threads alternated):", "",
              "| threads | time | runs/s |", "|---|---|---|"]
    for threads, secs in mc:
        lines.append(f"| {threads} | {secs:.2f} s | {mc_runs / secs:.1f} |")
    if len(mc) == 2:
        lines += ["", f"Speed-up 1 → 2 threads: {mc[0][1] / mc[1][1]:.2f}× (target ≥ 1.8×)."]
    lines += ["", "## Monte Carlo on Dask", "",
              "`benches/scripts/dask_scaling.py` (docs/distributed.md): the same batch (paper, 20 s runs, "
              "`mass=±20%,disturbance_scale=0..2`) flown locally and as a Dask campaign on a LocalCluster of "
              "single-thread worker processes, configurations in turns, medians:", "",
              dask_markdown(dask), "",
              f"Targets: 2 workers ≥ 1.7× the runs/s of 1 worker: {dask['speedup_2_vs_1_worker']:.2f}× "
              f"({'met' if dask['speedup_2_vs_1_worker'] >= 1.7 else 'missed'}); 2 workers within 15 % of the "
              f"local batch on 2 threads: {dask_default(dask, 2)['vs_local_2_threads']:.2f}× "
              f"({'met' if dask_default(dask, 2)['vs_local_2_threads'] >= 0.85 else 'missed'}); Dask's cost "
              f"at the default chunk under 5 %: {dask_default(dask, 1)['overhead_pct']:+.1f} % on 1 worker, "
              f"{dask_default(dask, 2)['overhead_pct']:+.1f} % on 2."]
    lines += ["", "## Long runs in bounded memory", "",
              "Each command one process; peak resident memory measured by "
              + ("GNU time" if GNU_TIME.exists() else "the kernel's accounting of the child (wait4), which includes the "
                 "launching interpreter's RSS as a floor")
              + ", with the limits of issue 17:", "",
              "| command | wall | peak RSS | limit |", "|---|---|---|---|"]
    for command, wall, mb, limit in long:
        verdict = "met" if mb <= limit else "missed"
        lines.append(f"| `quadsmc {command}` | {wall:.2f} s | {mb:.1f} MB | ≤ {limit:.0f} MB: {verdict} |")
    lines += ["", "## Analysis", "", ANALYSIS, "## History", "", HISTORY]
    (ROOT / "BENCHMARKS.md").write_text("\n".join(lines))
    print("wrote BENCHMARKS.md", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
