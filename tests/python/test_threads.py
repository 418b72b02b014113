"""Controllers are not tied to the thread that made them (issue 18,
item 2): one made in the main thread steps in a worker thread, and one
made in a worker steps here, exactly as a controller used in one thread,
with no PanicException; and long calls leave the GIL to other threads
(item 3)."""

import threading
import time

import numpy as np

import quadsmc

STATE = np.array([0.5, 0.5, 0.0, 0.05, 0.05, 0.05, 0, 0, 0.01, 0, 0, 0])


def _three_steps(c) -> np.ndarray:
    ref = quadsmc.reference(0.0)
    return np.array([c.step(STATE, ref, 1e-3)["inputs"] for _ in range(3)])


def _in_a_thread(work):
    out = {}

    def run():
        try:
            out["value"] = work()
        except BaseException as e:  # the test reports whatever was raised
            out["error"] = e

    worker = threading.Thread(target=run)
    worker.start()
    worker.join()
    assert "error" not in out, repr(out.get("error"))
    return out["value"]


def test_a_controller_steps_in_any_thread_as_in_its_own():
    for cls in [quadsmc.ProposedController, quadsmc.Sbc, quadsmc.Bsmc, quadsmc.Asmc]:
        expected = _three_steps(cls())
        made_here = cls()
        np.testing.assert_array_equal(_in_a_thread(lambda: _three_steps(made_here)), expected)
        made_there = _in_a_thread(cls)
        np.testing.assert_array_equal(_three_steps(made_there), expected)


def _longest_stall(work) -> tuple[float, int]:
    """Runs `work` while another thread ticks every millisecond; returns
    the longest gap between its ticks during `work` (s) and their count."""
    ticks, done = [], threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    time.sleep(0.02)
    start = time.perf_counter()
    work()
    end = time.perf_counter()
    time.sleep(0.02)
    done.set()
    ticker.join()
    gaps = [b - a for a, b in zip(ticks, ticks[1:]) if b > start and a < end]
    return max(gaps), len(gaps)


def test_another_thread_runs_during_long_calls():
    # Flying, the metrics and the result (a 200 s trace of 200 001 rows,
    # handed to numpy without a copy) all run without the GIL: the ticker
    # never waits more than a few switch intervals (5 ms each).
    for work in [
        lambda: quadsmc.simulate(duration=200.0),
        lambda: quadsmc.montecarlo(runs=200, duration=1.0, threads=1),
        lambda: quadsmc.compare(duration=20.0),
    ]:
        stall, ticks = _longest_stall(work)
        assert stall < 0.1 and ticks >= 10, (stall, ticks)
