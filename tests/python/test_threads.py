"""Controllers are not tied to the thread that made them (issue 18,
item 2): one made in the main thread steps in a worker thread, and one
made in a worker steps here, exactly as a controller used in one thread,
with no PanicException."""

import threading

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
