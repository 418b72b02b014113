"""quadsmc.montecarlo: one array per CSV column, rows independent of the
thread count, bad variations raise ScenarioError; the extension's CSV
rows and summary table are the CLI's."""

import csv
import io
import subprocess
from pathlib import Path

import numpy as np
import pytest

import quadsmc
from quadsmc import _quadsmc

ROOT = Path(__file__).resolve().parents[2]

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


# Some runs diverge (error-bound) and some complete: both kinds of row.
MIXED = ["mass=±20%", "disturbance_scale=0..500", "initial_position=±0.3"]
CLI = ROOT / "target" / "release" / "quadsmc"


def _chunk(first: int, runs: int) -> dict:
    """Runs first..first + runs of a MIXED batch as a Dask task gets them."""
    columns = _quadsmc._montecarlo("paper", False, runs, None, ",".join(MIXED), 5, 1, 1.0, first)
    del columns["summary"]
    return columns


@pytest.mark.skipif(not CLI.exists(), reason="no release build of the quadsmc CLI")
def test_csv_rows_and_summary_table_are_the_cli_montecarlo_csv_and_table(tmp_path):
    """The extension writes a batch's CSV rows, chunk by chunk, and its
    summary table with the sim crate's own code: the bytes of `quadsmc
    montecarlo`'s montecarlo.csv and the table it prints."""
    args = ["montecarlo", "paper", "--runs", "12", "--vary", ",".join(MIXED), "--seed", "5",
            "--duration", "1.0", "--threads", "1", "--out", str(tmp_path / "cli")]
    done = subprocess.run([str(CLI), *args], capture_output=True, text=True, check=False, timeout=60)
    assert done.returncode == 1, done.stderr  # some runs diverged
    text = _quadsmc._csv_rows(_chunk(0, 5), True) + _quadsmc._csv_rows(_chunk(5, 7), False)
    assert text.encode() == (tmp_path / "cli" / "montecarlo.csv").read_bytes()
    assert {"completed", "diverged"} <= set(_chunk(0, 12)["status"])
    summary = quadsmc.montecarlo("paper", runs=12, vary=MIXED, seed=5, threads=1, duration=1.0)["summary"]
    table = _quadsmc._summary_table(summary)
    assert done.stdout.startswith(table) and done.stdout[len(table):].startswith("12 runs in ")


def test_csv_rows_quote_as_csv_writers_do_and_refuse_what_is_not_a_chunk():
    columns = {"run": np.arange(3), "x": np.array([0.1, np.nan, -0.0]), "word": ["a,b", 'q"z', "line\nbreak"]}
    want = io.StringIO()
    csv.writer(want, lineterminator="\n").writerows([list(columns), *zip("012", ["0.1", "", "-0"], columns["word"])])
    assert _quadsmc._csv_rows(columns, True) == want.getvalue()
    with pytest.raises(quadsmc.InputError, match=r'^rows\["x"\]: 2 values for 3 runs$'):
        _quadsmc._csv_rows({"run": np.arange(3), "x": np.zeros(2)}, False)
    with pytest.raises(quadsmc.InputError, match=r'^rows\["run"\]: run -1, must be at least 0$'):
        _quadsmc._csv_rows({"run": np.array([-1])}, False)
    with pytest.raises(quadsmc.InputTypeError, match=r'^rows\["run"\]: must be an int64 or float64 array'):
        _quadsmc._csv_rows({"run": np.arange(3, dtype=np.int32)}, False)
    with pytest.raises(quadsmc.InputError, match=r'^summary: missing key "controller"$'):
        _quadsmc._summary_table({})
