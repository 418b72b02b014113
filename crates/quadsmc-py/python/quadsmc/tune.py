"""Fair tuning: one optimizer, one objective and one budget for every
controller (issue 32, docs/tuning.md).

    from quadsmc.tune import tune
    result = tune("pc", "x500", trials=300, seed=1, out="gains/x500/pc.toml")

or ``python -m quadsmc.tune pc x500 --trials 300 --out gains/x500/pc.toml``.

- **Optimizer**: Optuna's CMA-ES sampler (the ``cmaes`` package), seeded,
  over every searched gain in log scale within ``factor`` of the value the
  scenario's gain rule gives it (``SEARCH`` lists them per controller), so
  CMA-ES starts from the rule (the centre of each log range). The rule's
  own gains are the first trial, so the study's best is never worse than
  the rule on the training flights.
- **Objective** (``objective``, the same for every controller): over a
  fixed Monte Carlo set on the vehicle's training scenarios (``TRAINING``;
  ``VARY``, ``RUNS`` runs each, seeds from the study's), the median over all
  runs of a run's cost: its RMS position error after the transient, plus
  ``LOST_COST`` when it is lost or diverges, plus ``ROTOR_COST`` × its share
  of steps with a rotor at a limit, plus ``TILT_COST`` when it reaches the
  tilt limit.
- **Storage**: an Optuna study in SQLite (``storage``, by default next to
  ``out``) or any database URL Optuna takes; a study stopped by Ctrl-C or
  SIGTERM keeps its finished trials, and a resumed one runs only the
  trials left of its budget.
- **Result**: a gain file (``[controller.gains]``, docs/scenarios.md)
  written whole or not at all.

The held-out flights (``HELD_OUT``) are never training scenarios.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import threading
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from . import _quadsmc, _scenario_table, _source, montecarlo
from .errors import InputError

#: Every gain the optimizer moves, per controller, by the scenario tables'
#: names (``"eta[2]"``: one component of a vector). SBC's, BSMC's and
#: ASMC's own gains are PC's tables through the matching rule, so each
#: searches only the fields its laws read.
SURFACES = (("pc", "c_att"), ("pc", "c_pos"), ("pc", "lambda_att"), ("pc", "lambda_pos"))
SEARCH: dict[str, tuple[tuple[str, str], ...]] = {
    "pc": SURFACES + (("pc", "gamma"), ("pc", "beta"), ("pc", "eta"),
                      ("bounds", "delta_att_max"), ("bounds", "delta_pos_max"),
                      ("bounds", "mu_max"), ("", "filter_omega")),
    "sbc": SURFACES + (("", "filter_omega"),),
    "bsmc": SURFACES + (("bsmc", "k_s_att"), ("bsmc", "k_s_pos"), ("", "filter_omega")),
    "asmc": SURFACES + (("pc", "beta"), ("pc", "eta[2]"), ("bounds", "delta_att_max"),
                        ("bounds", "delta_pos_max"), ("", "filter_omega")),
    "se3": (("se3", "kp_pos"), ("se3", "kd_pos"), ("se3", "k_r"), ("se3", "k_omega")),
    "px4": tuple(("px4", name) for name in (
        "mpc_xy_p", "mpc_z_p", "mpc_xy_vel_p_acc", "mpc_xy_vel_i_acc", "mpc_xy_vel_d_acc",
        "mpc_z_vel_p_acc", "mpc_z_vel_i_acc", "mc_roll_p", "mc_pitch_p", "mc_yaw_p",
        "mc_rollrate_p", "mc_rollrate_i", "mc_rollrate_d", "mc_pitchrate_p", "mc_pitchrate_i",
        "mc_pitchrate_d", "mc_yawrate_p", "mc_yawrate_i")),
}

#: The flights a vehicle's gains are tuned on.
TRAINING = {"crazyflie": ("crazyflie-helix", "crazyflie-step"), "x500": ("x500-helix", "x500-step")}
#: The flights kept for the held-out benchmark: never tuned on.
HELD_OUT = ("crazyflie-lemniscate", "crazyflie-slow-motors", "crazyflie-slow-motors-mixer",
            "x500-waypoints", "x500-wind", "x500-heavy", "x500-motor-fault", "x500-slow-motors",
            "x500-slow-motors-mixer")
#: The Monte Carlo spread of the training set: the plant's mass and
#: inertia ±10 % against the controller's model, the start ±0.2 m.
VARY = "mass=±10%,ix=±10%,iy=±10%,iz=±10%,initial_position=±0.2"
RUNS = 8
#: Costs added to a run's RMS error (m).
LOST_COST = 10.0
ROTOR_COST = 0.1
TILT_COST = 0.05

_BUDGET_MAX = 100_000
_FACTOR_MAX = 100.0


@dataclass
class TuneResult:
    """A finished study: the best gains, their objective and the rule's."""

    controller: str
    vehicle: str
    gains: dict[str, Any]
    """The best trial's gains by table, as a gain file holds them."""
    best: float
    """The objective of ``gains`` (m)."""
    rule: float
    """The objective of the rule's gains, the study's first trial (m)."""
    trials: int
    """Finished trials in the study."""
    out: Path | None
    """The gain file written, if any."""


def objective(gains: Mapping[str, Any], controller: str, scenarios: tuple[str, ...], seed: int,
              runs: int = RUNS, threads: int | None = None, client: Any = None,
              duration: float | None = None) -> float:
    """The tuning objective of ``gains`` (by table, as ``rule_gains``
    returns them) for ``controller``: the median, over ``runs`` Monte Carlo
    runs of each of ``scenarios`` (drawn by ``VARY`` from ``seed``), of each
    run's cost (module documentation). The same number for any ``threads``
    and with or without a Dask ``client``."""
    costs = []
    for i, name in enumerate(scenarios):
        batch = montecarlo(_with_gains(name, gains), runs=runs, controller=controller, vary=VARY,
                           seed=seed + i, threads=threads, client=client, duration=duration)
        tilt_max = _tilt_limit_deg(name)
        for status, rms, rotor, tilt in zip(batch["status"], batch["rms_position_error_m"],
                                            batch["rotor_limit_share"], batch["max_tilt_deg"]):
            if status != "completed" or not np.isfinite(rms):
                costs.append(LOST_COST)
                continue
            costs.append(float(rms) + ROTOR_COST * float(rotor)
                         + (TILT_COST if tilt >= tilt_max - 0.1 else 0.0))
    return float(np.median(costs))


def rule_gains(scenario: str | Mapping[str, Any], controller: str) -> dict[str, Any]:
    """The gains ``scenario`` builds ``controller`` from (its gain rule and
    tables), by table: ``{"pc": {...}, "bounds": {...}, "bsmc": {...},
    "se3": {...}, "px4": {...}, "filter_omega": ω}``."""
    source, is_json = _source(scenario, {})
    return _quadsmc._scenario_gains(source, is_json, controller)


def space(controller: str, rule: Mapping[str, Any], factor: float) -> dict[str, tuple[float, float, float]]:
    """The search space of ``controller``: every component of its
    ``SEARCH`` fields, named ``table.field[i]``, as (low, high, rule value)
    with low = value/factor, high = value·factor. A rule value that is not
    > 0 cannot be searched in log scale and is refused."""
    if controller not in SEARCH:
        raise InputError(f"controller: {controller!r}: must be one of {', '.join(SEARCH)}")
    out = {}
    for table, spec in SEARCH[controller]:
        field, index = _field(spec)
        value = rule[field] if table == "" else rule[table][field]
        values = list(value) if isinstance(value, list) else [value]
        picked = range(len(values)) if index is None else [index]
        for i in picked:
            v = float(values[i])
            name = _param_name(table, field, i if isinstance(value, list) else None)
            if not (math.isfinite(v) and v > 0.0):
                raise InputError(f"search space: {name} = {v} in the rule's gains: must be > 0 "
                                 "to be searched in log scale")
            out[name] = (v / factor, v * factor, v)
    return out


def tune(controller: str, vehicle: str, trials: int = 300, seed: int = 0, factor: float = 4.0,
         runs: int = RUNS, storage: str | None = None, study_name: str | None = None,
         out: str | os.PathLike | None = None, force: bool = False, threads: int | None = None,
         client: Any = None, duration: float | None = None,
         scenarios: tuple[str, ...] | None = None) -> TuneResult:
    """Tune ``controller`` on ``vehicle`` ("crazyflie" or "x500") with
    ``trials`` trials of the objective (the rule's gains the first), CMA-ES
    seeded by ``seed``, each gain within ``factor`` of the rule's value; the
    study kept in ``storage`` (default: SQLite beside ``out``, or in memory
    without it) under ``study_name`` (default ``{vehicle}-{controller}``),
    resumed if it exists. ``scenarios`` replaces the vehicle's ``TRAINING``
    set (never one of ``HELD_OUT``); ``duration`` shortens each flight.
    Writes the best gains to ``out`` (refused if it exists unless
    ``force``). Every argument is checked before any flight."""
    optuna = _optuna()
    if controller not in SEARCH:
        raise InputError(f"controller: {controller!r}: must be one of {', '.join(SEARCH)}")
    if vehicle not in TRAINING:
        raise InputError(f"vehicle: {vehicle!r}: must be one of {', '.join(TRAINING)}")
    if not isinstance(trials, int) or isinstance(trials, bool) or not 1 <= trials <= _BUDGET_MAX:
        raise InputError(f"trials: {trials!r}: must be an integer in [1, {_BUDGET_MAX}]")
    if not isinstance(runs, int) or isinstance(runs, bool) or not 1 <= runs <= 10_000:
        raise InputError(f"runs: {runs!r}: must be an integer in [1, 10000]")
    if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2**32:
        raise InputError(f"seed: {seed!r}: must be an integer in [0, 2^32)")
    if not (isinstance(factor, (int, float)) and 1.0 < factor <= _FACTOR_MAX):
        raise InputError(f"factor: {factor!r}: must be a number in (1, {_FACTOR_MAX:g}]")
    training = TRAINING[vehicle] if scenarios is None else tuple(scenarios)
    for name in training:
        if name in HELD_OUT:
            raise InputError(f"scenarios: {name!r} is a held-out flight of the benchmark, "
                             "never a training one")
        if _scenario_table(name).get("vehicle", {}).get("preset") != vehicle:
            raise InputError(f"scenarios: {name!r} does not fly the {vehicle} preset")
    out_path = None if out is None else Path(out)
    if out_path is not None and out_path.exists() and not force:
        raise InputError(f"out: {str(out_path)!r} exists; force=True replaces it")
    rule = rule_gains(training[0], controller)
    bounds = space(controller, rule, float(factor))
    if storage is None and out_path is not None:
        out_path.parent.mkdir(parents=True, exist_ok=True)
        storage = f"sqlite:///{out_path.with_suffix('.db')}"
    name = study_name or f"{vehicle}-{controller}"
    try:
        study = optuna.create_study(
            study_name=name, storage=storage, direction="minimize", load_if_exists=True,
            sampler=optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False))
    except Exception as e:  # Optuna's own errors name the URL
        raise InputError(f"storage: {storage!r} cannot be opened: {e}") from e
    finished = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if not finished and not any(t.state == optuna.trial.TrialState.WAITING for t in study.trials):
        study.enqueue_trial({k: v for k, (_, _, v) in bounds.items()})

    def evaluate(trial) -> float:
        picked = {k: trial.suggest_float(k, lo, hi, log=True) for k, (lo, hi, _) in bounds.items()}
        return objective(_apply(rule, picked), controller, training, seed, runs, threads, client,
                         duration)

    left = trials - len(finished)
    if left > 0:
        # SIGTERM stops the study as Ctrl-C does (a handler can only be set
        # from the main thread; elsewhere the caller's stays).
        main = threading.current_thread() is threading.main_thread()
        previous = signal.getsignal(signal.SIGTERM) if main else None
        if main:
            signal.signal(signal.SIGTERM, _raise_interrupt)
        try:
            study.optimize(evaluate, n_trials=left, catch=())
        finally:
            if main:
                signal.signal(signal.SIGTERM, previous)
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    best = min(complete, key=lambda t: t.value)
    gains = _apply(rule, best.params)
    # The rule's trial is the enqueued one (its parameters fixed).
    rule_trial = next(t for t in complete if "fixed_params" in t.system_attrs)
    result = TuneResult(controller=controller, vehicle=vehicle, gains=gains, best=float(best.value),
                        rule=float(rule_trial.value), trials=len(complete), out=out_path)
    if out_path is not None:
        study_info = {"seed": seed, "trials": len(complete), "factor": float(factor), "runs": runs,
                      "vary": VARY, "training": list(training), "objective_m": result.best,
                      "rule_objective_m": result.rule, "sampler": "optuna CmaEsSampler",
                      "commit": _commit()}
        if duration is not None:
            study_info["duration"] = float(duration)
        _write_gain_file(out_path, controller, vehicle, gains, bounds, study_info)
    return result


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def _optuna():
    try:
        import optuna
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError('quadsmc.tune needs Optuna: pip install "quadsmc[tune]"') from e
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def _field(spec: str) -> tuple[str, int | None]:
    if spec.endswith("]"):
        field, index = spec[:-1].split("[")
        return field, int(index)
    return spec, None


def _param_name(table: str, field: str, index: int | None) -> str:
    base = field if table == "" else f"{table}.{field}"
    return base if index is None else f"{base}[{index}]"


def _apply(rule: Mapping[str, Any], params: Mapping[str, float]) -> dict[str, Any]:
    """The rule's gains with the searched values in place."""
    gains = {k: (dict(v) if isinstance(v, dict) else v) for k, v in rule.items()}
    for name, value in params.items():
        path, _, index = name.partition("[")
        table, _, field = path.rpartition(".")
        holder = gains if table == "" else gains[table]
        if index:
            values = list(holder[field])
            values[int(index[:-1])] = float(value)
            holder[field] = values
        else:
            holder[field] = float(value)
    return gains


def _with_gains(scenario: str, gains: Mapping[str, Any]) -> dict[str, Any]:
    """The scenario's table with ``gains`` as its ``[controller.*]`` tables."""
    table = _scenario_table(scenario)
    controller = dict(table.get("controller", {}))
    for key, value in gains.items():
        if key == "filter_omega":
            controller[key] = value
        else:
            controller[key] = dict(controller.get(key, {}), **value)
    return dict(table, controller=controller)


def _tilt_limit_deg(scenario: str) -> float:
    return float(_scenario_table(scenario).get("limits", {}).get("tilt_max_deg", 35.0))


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              check=True, cwd=Path(__file__).parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"no TOML form for {v!r}")


def _write_gain_file(path: Path, controller: str, vehicle: str, gains: Mapping[str, Any],
                     bounds: Mapping[str, Any], study: Mapping[str, Any]) -> None:
    """The searched fields of ``gains`` (each whole, a vector with all its
    components) as a gain file, written to a temporary file and renamed
    over ``path`` (whole or not at all). What was not searched is left to
    the rule of the scenario that loads the file."""
    searched: dict[str, list[str]] = {}
    for name in bounds:
        table, _, field = name.partition("[")[0].rpartition(".")
        if field not in searched.setdefault(table, []):
            searched[table].append(field)
    lines = ["# quadsmc gain file, written by quadsmc.tune (docs/tuning.md)",
             f"controller = {_toml_value(controller)}", f"vehicle = {_toml_value(vehicle)}"]
    if "" in searched:
        lines.append(f"filter_omega = {_toml_value(float(gains['filter_omega']))}")
    lines += ["", "[study]"] + [f"{k} = {_toml_value(v)}" for k, v in study.items()]
    for table in ("pc", "bounds", "bsmc", "se3", "px4"):
        if table in searched:
            lines += ["", f"[{table}]"] + [f"{k} = {_toml_value(gains[table][k])}" for k in searched[table]]
    text = "\n".join(lines) + "\n"
    tomllib.loads(text)  # what is written reads back
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m quadsmc.tune", description=__doc__.splitlines()[0])
    parser.add_argument("controller", choices=sorted(SEARCH))
    parser.add_argument("vehicle", choices=sorted(TRAINING))
    parser.add_argument("--trials", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--factor", type=float, default=4.0)
    parser.add_argument("--runs", type=int, default=RUNS)
    parser.add_argument("--duration", type=float, default=None)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--storage", default=None, help="an Optuna storage URL (default: SQLite beside --out)")
    parser.add_argument("--out", default=None, help="the gain file to write")
    parser.add_argument("--force", action="store_true")
    args = parser.parse_args(argv)
    try:
        r = tune(args.controller, args.vehicle, trials=args.trials, seed=args.seed, factor=args.factor,
                 runs=args.runs, storage=args.storage, out=args.out, force=args.force,
                 threads=args.threads, duration=args.duration)
    except InputError as e:
        raise SystemExit(f"quadsmc.tune: {e}") from None
    except KeyboardInterrupt:
        raise SystemExit("quadsmc.tune: stopped; the finished trials are kept in the study") from None
    print(f"{r.controller} on {r.vehicle}: objective {r.best:.6g} m (rule {r.rule:.6g} m) "
          f"after {r.trials} trials" + (f", written to {r.out}" if r.out else ""))


if __name__ == "__main__":
    main()
