"""quadsmc.tune end to end on a tiny budget (issue 32): a study writes a
gain file a scenario flies, resumes without repeating its trials, does not
depend on the thread count, and refuses bad input before any flight."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

import quadsmc
from quadsmc.tune import HELD_OUT, SEARCH, TRAINING, objective, rule_gains, space, tune

pytest.importorskip("optuna")

TINY = dict(runs=2, duration=6.0, scenarios=("x500-step",))


def test_a_study_writes_a_gain_file_the_scenario_flies(tmp_path):
    out = tmp_path / "sbc.toml"
    r = tune("sbc", "x500", trials=4, seed=3, out=out, **TINY)
    assert r.trials == 4 and r.best <= r.rule
    written = tomllib.loads(out.read_text())
    assert (written["controller"], written["vehicle"]) == ("sbc", "x500")
    assert written["study"]["trials"] == 4 and written["study"]["training"] == ["x500-step"]
    # The file's objective is the objective of the gains it holds.
    table = tomllib.loads((Path(__file__).resolve().parents[2] / "scenarios/x500-step.toml").read_text())
    tuned = dict(table, controller=dict(table["controller"], gains={"sbc": str(out)}))
    assert rule_gains(tuned, "sbc")["pc"] == r.gains["pc"]
    assert objective(r.gains, "sbc", ("x500-step",), 3, runs=2, duration=6.0) == r.best
    # Resumed with a larger budget: the finished trials are not flown again.
    import optuna

    again = tune("sbc", "x500", trials=6, seed=3, out=out, force=True, **TINY)
    study = optuna.load_study(study_name="x500-sbc", storage=f"sqlite:///{out.with_suffix('.db')}")
    assert again.trials == 6 and len(study.trials) == 6
    assert again.best <= r.best


def test_the_study_does_not_depend_on_the_thread_count(tmp_path):
    one = tune("asmc", "x500", trials=3, seed=5, threads=1, **TINY)
    two = tune("asmc", "x500", trials=3, seed=5, threads=2, **TINY)
    assert one.gains == two.gains and one.best == two.best


def test_every_controllers_space_is_the_rules_value_within_the_factor():
    rule = rule_gains("x500-helix", "pc")
    for controller in SEARCH:
        s = space(controller, rule_gains("x500-helix", controller), 4.0)
        for name, (lo, hi, v) in s.items():
            assert lo == v / 4.0 and hi == v * 4.0 and lo < v < hi, name
    pc = space("pc", rule, 2.0)
    assert pc["pc.c_att[1]"][2] == rule["pc"]["c_att"][1]
    assert "pc.eta[2]" in space("asmc", rule, 2.0) and "pc.eta[0]" not in space("asmc", rule, 2.0)
    assert np.isclose(pc["filter_omega"][2], rule["filter_omega"])


def test_bad_input_is_refused_before_any_flight(tmp_path):
    existing = tmp_path / "pc.toml"
    existing.write_text("")
    cases = [
        (dict(controller="pcc"), "controller: 'pcc': must be one of"),
        (dict(vehicle="paper"), "vehicle: 'paper': must be one of crazyflie, x500"),
        (dict(trials=0), r"trials: 0: must be an integer in \[1, 100000\]"),
        (dict(factor=1.0), r"factor: 1.0: must be a number in \(1, 100\]"),
        (dict(scenarios=(HELD_OUT[3],)), "is a held-out flight of the benchmark"),
        (dict(scenarios=("crazyflie-helix",)), "does not fly the x500 preset"),
        (dict(out=existing), "exists; force=True replaces it"),
        (dict(storage="sqlite:////nonexistent-dir/x/study.db"), "storage: .* cannot be opened"),
    ]
    for change, message in cases:
        args = dict(controller="pc", vehicle="x500", trials=2) | TINY | change
        with pytest.raises(quadsmc.InputError, match=message):
            tune(**args)
    assert set(TRAINING["x500"]).isdisjoint(HELD_OUT)


def test_the_benchmark_flies_one_cell_with_rule_and_tuned_gains(tmp_path):
    """The held-out benchmark on one cell: the rule's and a gain file's
    gains over the same seeds; a missing gain file is refused before any
    flight."""
    from quadsmc.benchmark import benchmark, cell, figure, flights, markdown

    x500 = flights("x500")
    assert set(x500).isdisjoint(TRAINING["x500"]) and "x500-waypoints" in HELD_OUT
    gains = tmp_path / "x500" / "pc.toml"
    gains.parent.mkdir()
    gains.write_text('controller = "pc"\nvehicle = "x500"\n[pc]\nc_pos = [5.0, 5.0, 5.0]\n')
    table = x500["waypoints"]
    rule = cell(table, "pc", None, runs=3)
    tuned = cell(table, "pc", gains, runs=3)
    assert rule.completed == tuned.completed == 1.0
    assert rule.rms_median != tuned.rms_median and rule.rms_p90 >= rule.rms_median
    text = markdown({("x500", "waypoints", "pc", "rule"): rule,
                     ("x500", "waypoints", "pc", "tuned"): tuned}, "x500")
    assert text.count("\n") == 2 and "| waypoints | pc | 100 / 100 % |" in text
    assert tuned.rms.shape == (3,)
    png = tmp_path / "fig" / "benchmark_x500.png"
    figure({("x500", "waypoints", "pc", "rule"): rule, ("x500", "waypoints", "pc", "tuned"): tuned},
           "x500", png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(quadsmc.InputError, match="sbc.toml' does not exist; make tune writes it"):
        benchmark(runs=2, gains_root=tmp_path, vehicles=("x500",), controllers=("pc", "sbc"))
