"""quadsmc.montecarlo: one array per CSV column, rows independent of the
thread count, bad variations raise ScenarioError."""

import numpy as np
import pytest

import quadsmc

VARY = ["mass=±20%", "ix=±10%", "disturbance_scale=0..2", "initial_position=±0.3"]


@pytest.fixture(scope="module")
def batch():
    return quadsmc.montecarlo("paper", runs=6, vary=VARY, seed=3, threads=1, duration=1.0)


def test_columns_shapes_and_summary(batch):
    drawn = ["mass", "ix", "disturbance_scale", "initial_dx_m", "initial_dy_m", "initial_dz_m"]
    keys = list(batch)
    assert keys[: 1 + len(drawn)] == ["run", *drawn]
    assert keys[-1] == "summary"
    for key in keys[:-1]:
        assert isinstance(batch[key], np.ndarray) and batch[key].shape == (6,), key
    np.testing.assert_array_equal(batch["run"], np.arange(6))
    assert batch["run"].dtype == np.int64 and batch["mass"].dtype == np.float64
    assert np.all((batch["mass"] >= 1.6) & (batch["mass"] < 2.4))
    assert np.all(np.abs(batch["initial_dz_m"]) <= 0.3)
    assert list(batch["status"]) == ["completed"] * 6
    assert np.all(np.isnan(batch["diverged_at_s"]))
    s = batch["summary"]
    assert (s["runs"], s["completed"], s["diverged"], s["seed"]) == (6, 6, 0, 3)
    assert s["variations"] == VARY
    m = s["metrics"]["final_position_error_m"]
    assert m["count"] == 6
    assert m["p5"] <= m["median"] <= m["p95"]
    assert m["median"] == pytest.approx(np.median(batch["final_position_error_m"]))


def test_same_seed_same_rows_whatever_the_threads(batch):
    again = quadsmc.montecarlo("paper", runs=6, vary=",".join(VARY), seed=3, threads=2, duration=1.0)
    for key in batch:
        if key != "summary":
            np.testing.assert_array_equal(again[key], batch[key], err_msg=key)
    assert again["summary"] == batch["summary"]
    other = quadsmc.montecarlo("paper", runs=6, vary=VARY, seed=4, threads=2, duration=1.0)
    assert not np.array_equal(other["mass"], batch["mass"])


def test_no_variation_matches_simulate():
    plain = quadsmc.simulate("paper", "bsmc", duration=0.5).metrics
    b = quadsmc.montecarlo(runs=2, controller="bsmc", duration=0.5)
    assert list(b)[:2] == ["run", "status"]
    assert list(b["control_effort"]) == [plain["control_effort"]] * 2


def test_errors():
    with pytest.raises(quadsmc.ScenarioError, match=r"variation `mass=±x%`: range `±x%`: `x` is not a number"):
        quadsmc.montecarlo(runs=2, vary="mass=±x%", duration=0.1)
    with pytest.raises(quadsmc.ScenarioError, match=r"`ix` is already varied"):
        quadsmc.montecarlo(runs=2, vary=["ix=±1%", "ix=1..2"], duration=0.1)
    with pytest.raises(quadsmc.ScenarioError, match=r"would draw mass = 0"):
        quadsmc.montecarlo(runs=2, vary=["mass=±100%"], duration=0.1)
    with pytest.raises(quadsmc.InputError, match=r"runs = 0"):
        quadsmc.montecarlo(runs=0, duration=0.1)
    with pytest.raises(quadsmc.InputError, match=r"threads = 0"):
        quadsmc.montecarlo(runs=1, threads=0, duration=0.1)


def test_the_metric_table_names_the_batch_columns_and_the_run_metrics(batch):
    """quadsmc.metrics() is the simulator's one metric table: its batch
    metrics are the batch's last columns, in order, and every other key is
    a metric of a run (u2_total_variation is the run's
    input_total_variation[1])."""
    table = quadsmc.metrics()
    assert {"key", "label", "unit", "definition", "window", "batch"} <= set(table[0])
    batch_keys = [m["key"] for m in table if m["batch"]]
    assert list(batch)[-1 - len(batch_keys):-1] == batch_keys
    assert set(batch["summary"]["metrics"]) == set(batch_keys)
    run = quadsmc.simulate("paper", "pc", duration=1.0).metrics
    for m in table:
        if m["key"] != "u2_total_variation":
            assert m["key"] in run, m["key"]
    assert {m["window"] for m in table} == {"run", "transient", "steady-state"}
