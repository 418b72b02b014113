"""Tests of quadsmc.plot, the `python -m quadsmc.paper` script and the
paper notebook. Plots use short runs (2 s) so the module stays fast."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")  # before pyplot: headless

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import quadsmc  # noqa: E402
from quadsmc import plot  # noqa: E402

CONTROLLERS = ("sbc", "bsmc", "asmc", "pc")
PNGS = (
    "trajectory_3d.png",
    "position_errors.png",
    "velocity_errors.png",
    "attitude.png",
    "attitude_errors.png",
    "inputs.png",
    "estimates_pc.png",
)
NOTEBOOK = Path(__file__).resolve().parents[2] / "notebooks" / "paper.ipynb"

OVERLAY = [
    plot.trajectory_3d,
    plot.position_errors,
    plot.velocity_errors,
    plot.attitude,
    plot.attitude_errors,
    plot.inputs,
]


@pytest.fixture(scope="module")
def results():
    return [quadsmc.simulate("paper", c, duration=2.0) for c in CONTROLLERS]


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _n_lines(fig: Figure) -> int:
    return sum(len(a.get_lines()) for a in fig.axes)


@pytest.mark.parametrize("func", OVERLAY, ids=lambda f: f.__name__)
def test_one_result(func, results):
    fig = func(results[-1])
    assert isinstance(fig, Figure)
    assert _n_lines(fig) > 0


@pytest.mark.parametrize("func", OVERLAY, ids=lambda f: f.__name__)
def test_several_results_overlay_with_controller_legend(func, results):
    one = _n_lines(func(results[0]))
    fig = func(results)
    assert isinstance(fig, Figure)
    assert _n_lines(fig) > one
    labels = set()
    for a in fig.axes:
        legend = a.get_legend()
        if legend is not None:
            labels |= {t.get_text() for t in legend.get_texts()}
    assert set(CONTROLLERS) <= labels


def test_time_axes_have_units(results):
    for func in OVERLAY[1:]:
        fig = func(results)
        for a in fig.axes:
            assert "[" in a.get_ylabel() and "]" in a.get_ylabel(), (func.__name__, a.get_ylabel())
        assert fig.axes[-1].get_xlabel() == "t [s]"


def test_panel_counts(results):
    assert len(plot.position_errors(results).axes) == 3
    assert len(plot.velocity_errors(results).axes) == 3
    assert len(plot.attitude(results).axes) == 3
    assert len(plot.attitude_errors(results).axes) == 3
    assert len(plot.inputs(results).axes) == 4


def test_errors_are_actual_minus_desired(results):
    r = results[-1]
    fig = plot.position_errors(r)
    y = fig.axes[0].get_lines()[0].get_ydata()
    assert y[0] == pytest.approx(r.state[0, 0] - r.reference[0, 0])


def test_draws_into_given_axes_and_figure(results):
    fig = plt.figure()
    axes = fig.subplots(3, 1)
    assert plot.position_errors(results, ax=axes) is fig
    assert all(len(a.get_lines()) > 0 for a in axes)

    fig2 = plt.figure()
    assert plot.inputs(results, fig=fig2) is fig2
    assert len(fig2.axes) == 4

    fig3 = plt.figure()
    ax3 = fig3.add_subplot(projection="3d")
    assert plot.trajectory_3d(results, ax=ax3) is fig3

    with pytest.raises(ValueError):
        plot.attitude(results, ax=axes[:2])
    with pytest.raises(ValueError):
        plot.trajectory_3d(results, ax=plt.figure().add_subplot())


def test_empty_input_is_rejected():
    with pytest.raises(ValueError):
        plot.position_errors([])


def test_estimates_pc(results):
    pc = results[-1]
    assert pc.controller == "pc"
    fig = plot.estimates(pc)
    assert isinstance(fig, Figure)
    # Δ̂1..6 each with the injected Δ, then â and μ̂ (and d̂ per attitude axis).
    assert len(fig.axes) >= 8
    for a in fig.axes[:6]:
        assert len(a.get_lines()) == 2
    # The injected Δ drawn is result.disturbance.
    injected = fig.axes[3].get_lines()[0].get_ydata()
    assert injected == pytest.approx(pc.disturbance[:, 3])
    # Given all four, it picks PC.
    assert len(plot.estimates(results).axes) == len(fig.axes)


def test_estimates_asmc_and_none(results):
    assert isinstance(plot.estimates(results[2]), Figure)  # ASMC: its k̂
    with pytest.raises(ValueError):
        plot.estimates(results[0])  # SBC estimates nothing


def test_save_all(results, tmp_path):
    paths = plot.save_all(results, tmp_path / "figs")
    assert [p.name for p in paths] == list(PNGS)
    for p in paths:
        data = p.read_bytes()
        assert len(data) > 1000
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert plt.get_fignums() == []  # save_all closes what it opens


def test_save_all_without_pc_skips_estimates(results, tmp_path):
    paths = plot.save_all(results[:2], tmp_path)
    assert [p.name for p in paths] == list(PNGS[:-1])


def test_paper_script(tmp_path):
    out = tmp_path / "paper"
    proc = subprocess.run([sys.executable, "-m", "quadsmc.paper", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    for name in PNGS:
        assert (out / name).stat().st_size > 0
        assert str(out / name) in proc.stdout


def test_paper_script_fails_loudly(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "quadsmc.paper", str(tmp_path),
         "--scenario", str(tmp_path / "no-such-scenario.toml")],
        capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1
    assert "error" in proc.stderr
    proc = subprocess.run([sys.executable, "-m", "quadsmc.paper"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2


def test_notebook_is_stored_without_outputs():
    nbformat = pytest.importorskip("nbformat")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None


def test_notebook_executes(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3",
        resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    images = sum(1 for c in nb.cells if c.cell_type == "code"
                 for o in c.get("outputs", []) if "image/png" in o.get("data", {}))
    assert images >= 7


def test_import_picks_no_backend():
    code = ("import sys, quadsmc.plot, quadsmc.paper; "
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
