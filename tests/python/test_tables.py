"""Results as tables (issue 18, item 6): a run's trace and a Monte Carlo
batch as pandas and polars DataFrames, column for column the arrays they
come from; without the library, an ImportError that says what to install."""

import sys

import numpy as np
import pandas as pd
import polars as pl
import pytest

import quadsmc


@pytest.fixture(scope="module")
def run():
    return quadsmc.simulate("paper", "asmc", 0.3)


@pytest.fixture(scope="module")
def batch():
    return quadsmc.montecarlo(runs=3, vary="mass=±10%", duration=0.2, seed=5, threads=1)


def test_trace_as_pandas_and_polars(run):
    df = run.to_pandas()
    assert df.index.name == "t" and len(df) == len(run.t)
    np.testing.assert_array_equal(df.index.to_numpy(), run.t)
    np.testing.assert_array_equal(df["theta"].to_numpy(), run.state[:, 4])
    np.testing.assert_array_equal(df["z_d"].to_numpy(), run.reference[:, 2])
    np.testing.assert_array_equal(df["omega3"].to_numpy(), run.rotor_speeds[:, 2])
    np.testing.assert_array_equal(df["delta6"].to_numpy(), run.disturbance[:, 5])
    for name, values in {**run.sliding, **run.estimates}.items():
        np.testing.assert_array_equal(df[name].to_numpy(), values)
    pf = run.to_polars()
    assert pf.columns[0] == "t" and pf.columns[1:] == list(df.columns)
    np.testing.assert_array_equal(pf.to_numpy()[:, 1:], df.to_numpy())


def test_batch_as_pandas_and_polars(batch):
    assert isinstance(batch, quadsmc.Batch) and isinstance(batch, dict)
    df = batch.to_pandas()
    assert df.index.name == "run" and list(df.index) == [0, 1, 2]
    assert list(df.columns) == [k for k in batch if k not in ("run", "summary")]
    np.testing.assert_array_equal(df["mass"].to_numpy(), batch["mass"])
    assert list(df["status"]) == list(batch["status"])
    pf = batch.to_polars()
    assert pf.columns == [k for k in batch if k != "summary"]
    assert pf["run"].dtype == pl.Int64 and pf["status"].dtype == pl.String
    np.testing.assert_array_equal(pf["control_effort"].to_numpy(), batch["control_effort"])


def test_missing_library_says_what_to_install(run, batch, monkeypatch):
    monkeypatch.setitem(sys.modules, "polars", None)
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match=r'pip install "quadsmc\[polars\]"'):
        run.to_polars()
    with pytest.raises(ImportError, match=r'pip install "quadsmc\[pandas\]"'):
        batch.to_pandas()
    assert isinstance(pd.DataFrame, type)  # the module itself is untouched
