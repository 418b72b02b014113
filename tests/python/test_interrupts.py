"""Ctrl-C during a long call raises KeyboardInterrupt within a fraction of
a second, never a PanicException, and a Monte Carlo batch hands back the
runs that finished (issue 18, item 1)."""

import os
import signal
import threading
import time

import pytest

import quadsmc


def _interrupt_after(seconds: float) -> threading.Timer:
    """Sends this process SIGINT (what Ctrl-C does) after `seconds`."""
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


@pytest.mark.parametrize("call", [quadsmc.simulate, quadsmc.compare], ids=["simulate", "compare"])
def test_ctrl_c_stops_a_long_run_at_once(call):
    # 6000 s of flight take seconds to compute; the interrupt comes at 0.3 s.
    timer = _interrupt_after(0.3)
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt) as caught:
        call("paper", duration=6000.0, log_every=1000)
    elapsed = time.perf_counter() - start
    timer.join()
    assert type(caught.value) is KeyboardInterrupt
    print(f"{call.__name__}: KeyboardInterrupt {elapsed - 0.3:.3f} s after SIGINT")
    assert elapsed < 0.3 + 1.0, f"the run went on for {elapsed:.2f} s"


def test_ctrl_c_stops_a_montecarlo_batch_with_the_runs_that_finished():
    timer = _interrupt_after(0.5)
    start = time.perf_counter()
    with pytest.raises(quadsmc.Interrupted) as caught:
        quadsmc.montecarlo("paper", runs=4000, threads=2, duration=5.0, vary="mass=±10%")
    elapsed = time.perf_counter() - start
    timer.join()
    assert isinstance(caught.value, KeyboardInterrupt)
    result = caught.value.result
    n = len(result["run"])
    assert 0 < n < 4000
    assert list(result["run"]) == list(range(n))
    assert len(result["mass"]) == len(result["status"]) == n
    summary = result["summary"]
    assert summary["interrupted"] is True
    assert (summary["runs"], summary["requested"]) == (n, 4000)
    assert str(caught.value) == f"interrupted: {n} of 4000 runs flown"
    print(f"montecarlo: Interrupted {elapsed - 0.5:.3f} s after SIGINT, {n} runs kept")
    assert elapsed < 0.5 + 1.0, f"the batch went on for {elapsed:.2f} s"
    # The same seed flies the same runs: the kept rows are the batch's first.
    again = quadsmc.montecarlo("paper", runs=n, threads=1, duration=5.0, vary="mass=±10%")
    assert list(again["mass"]) == list(result["mass"])
    assert again["summary"]["interrupted"] is False
