"""quadsmc: quadrotor trajectory tracking with adaptive sliding-mode control.

Thin Python layer over the Rust core and simulator: every number comes from
the same code that runs in the CLI and on the microcontroller.
"""

from __future__ import annotations

import json
import math
import numbers
import os
import tomllib
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from . import _quadsmc
from .errors import InputError, InputTypeError, Interrupted, QuadsmcError, ScenarioError

__all__ = [
    "Result", "Batch", "simulate", "compare", "montecarlo", "paper_params", "preset_params",
    "plant_derivative",
    "rigid_body_derivative", "euler_state", "reference", "Setpoint",
    "scenarios", "metrics", "controllers", "ProposedController", "Sbc", "Bsmc", "Asmc", "Se3", "Px4",
    "QuadsmcError", "ScenarioError", "InputError", "InputTypeError", "Interrupted",
]

paper_params = _quadsmc.paper_params
preset_params = _quadsmc.preset_params
plant_derivative = _quadsmc.plant_derivative
rigid_body_derivative = _quadsmc.rigid_body_derivative
euler_state = _quadsmc.euler_state
Setpoint = _quadsmc.Setpoint
reference = _quadsmc.reference
scenarios = _quadsmc.scenarios
metrics = _quadsmc.metrics
controllers = _quadsmc.controllers
# The controller names, as error messages list them.
_KINDS = ", ".join(c["name"] for c in _quadsmc.controllers())


@dataclass(frozen=True)
class Result:
    """One flown scenario. Arrays follow the state order
    ``[x, y, z, phi, theta, psi, vx, vy, vz, phi_dot, theta_dot, psi_dot]``;
    ``reference`` holds the filtered phi_d, theta_d and their rates."""

    controller: str
    t: np.ndarray
    state: np.ndarray
    reference: np.ndarray
    inputs: np.ndarray
    rotor_speeds: np.ndarray
    omega_r: np.ndarray
    disturbance: np.ndarray
    estimates: dict[str, np.ndarray] = field(default_factory=dict)
    sliding: dict[str, np.ndarray] = field(default_factory=dict)
    metrics: dict[str, Any] = field(default_factory=dict)
    status: str = "completed"

    def columns(self) -> dict[str, np.ndarray]:
        """The trace by column, named as in the CSV trace (units dropped):
        ``t``, the state, ``x_d``…, ``u1``…, ``omega1``…, ``omega_r``,
        ``delta1``…, the sliding variables and the estimates. Views, not
        copies."""
        columns: dict[str, np.ndarray] = {"t": self.t}
        columns.update({n: self.state[:, i] for i, n in enumerate(_STATE)})
        columns.update({n: self.reference[:, i] for i, n in enumerate(_REFERENCE)})
        columns.update({f"u{i + 1}": self.inputs[:, i] for i in range(4)})
        columns.update({f"omega{i + 1}": self.rotor_speeds[:, i] for i in range(4)})
        columns["omega_r"] = self.omega_r
        columns.update({f"delta{i + 1}": self.disturbance[:, i] for i in range(6)})
        columns.update(self.sliding)
        columns.update(self.estimates)
        return columns

    def to_pandas(self):
        """The trace as a pandas DataFrame indexed by ``t`` (``pip install
        quadsmc[pandas]``)."""
        pd = _optional("pandas")
        columns = self.columns()
        t = columns.pop("t")
        return pd.DataFrame(columns, index=pd.Index(t, name="t"))

    def to_polars(self):
        """The trace as a polars DataFrame, ``t`` its first column (``pip
        install quadsmc[polars]``)."""
        return _optional("polars").DataFrame(self.columns())


class Batch(dict):
    """A Monte Carlo batch as ``montecarlo`` returns it: a dict of one
    numpy array per column (``run``, the drawn values, ``status``…, the
    metrics) and ``"summary"``, with the rows as a table on demand."""

    def rows(self) -> dict[str, np.ndarray]:
        """The columns alone, without the summary."""
        return {k: v for k, v in self.items() if k != "summary"}

    def to_pandas(self):
        """The rows as a pandas DataFrame indexed by ``run`` (``pip install
        quadsmc[pandas]``)."""
        pd = _optional("pandas")
        rows = self.rows()
        run = rows.pop("run")
        return pd.DataFrame(rows, index=pd.Index(run, name="run"))

    def to_polars(self):
        """The rows as a polars DataFrame (``pip install quadsmc[polars]``)."""
        return _optional("polars").DataFrame(self.rows())


def _optional(name: str):
    """An optional dependency, imported when first asked for."""
    import importlib

    try:
        return importlib.import_module(name)
    except ImportError:
        raise ImportError(f"this needs {name}: pip install \"quadsmc[{name}]\"") from None


def _merge(base: dict, overrides: Mapping) -> dict:
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


# How deep tables and lists may nest in a scenario given as a dict, the
# top-level table counted (a scenario needs at most 4: a list in
# [controller.pc]; serde_json, reading the JSON, stops at 128).
_MAX_DEPTH = 32


def _plain(v: Any, path: str, within: tuple = ()) -> Any:
    """A scenario value as JSON takes it: numpy scalars and arrays as
    Python numbers and lists, tuples as lists. JSON has no NaN or infinity,
    so a non-finite number is reported here, with its field path, as the
    Rust side words it; a TOML scenario has no None, nor tables or lists
    that contain themselves or nest more than _MAX_DEPTH deep, so those
    are reported too. ``within`` holds the ids of the tables and lists
    ``v`` is in."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    elif isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        shown = "NaN" if math.isnan(v) else ("inf" if v > 0 else "-inf")
        raise ScenarioError(f"field `{path}` = {shown}: must be finite")
    if v is None:
        raise ScenarioError(f"field `{path}` = None: a scenario has no None; leave the field out for its default")
    if isinstance(v, (Mapping, list, tuple)):
        if id(v) in within:
            raise ScenarioError(f"field `{path}`: refers back to a table or list it is in (a cycle)")
        if len(within) == _MAX_DEPTH:
            raise ScenarioError(f"field `{path}`: nested more than {_MAX_DEPTH} tables or lists deep")
        within = (*within, id(v))
    if isinstance(v, Mapping):
        return {str(k): _plain(item, f"{path}.{k}" if path else str(k), within) for k, item in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(item, f"{path}[{i}]", within) for i, item in enumerate(v)]
    if isinstance(v, (bool, int, float, str)):
        return v
    raise ScenarioError(f"field `{path}` = {v!r}: not a number, text, list or table")


def _to_json(value: Any) -> str:
    """JSON for the Rust side (see ``_plain``)."""
    return json.dumps(_plain(value, ""))


def _source(scenario: str | os.PathLike | Mapping, overrides: Mapping) -> tuple[str, bool]:
    """(text, is_json) for the Rust side: a built-in name or a path as is, a
    dict (or any scenario with overrides) as JSON. The dict and the
    overrides are checked (``_plain``) before they are merged."""
    if isinstance(scenario, Mapping):
        base = scenario
    elif not isinstance(scenario, (str, os.PathLike)):
        raise ScenarioError(f"scenario: {scenario!r} is not a name, a path or a dict")
    elif not overrides:
        return os.fspath(scenario), False
    else:
        base = _beside(_scenario_table(os.fspath(scenario)), os.fspath(scenario))
    return json.dumps(_merge(_plain(base, ""), _plain(overrides, ""))), True


def _beside(table: dict, name: str) -> dict:
    """A scenario file's table with its CSV trajectory's relative path
    taken from the file's directory, as the Rust side reads the file
    itself (JSON text has no directory of its own)."""
    trajectory = table.get("trajectory")
    if _quadsmc._builtin_scenario(name) is not None or not isinstance(trajectory, dict):
        return table
    path = trajectory.get("path")
    if trajectory.get("kind") != "csv" or not isinstance(path, str) or os.path.isabs(path):
        return table
    beside = os.path.join(os.path.dirname(os.path.abspath(name)), path)
    return {**table, "trajectory": {**trajectory, "path": beside}}


def _scenario_table(name: str) -> dict:
    """The TOML of a built-in scenario or a scenario file, parsed."""
    text = _quadsmc._builtin_scenario(name)
    if text is None:
        try:
            with open(name, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise ScenarioError(f"unknown scenario `{name}`: {e}") from None
        except UnicodeDecodeError as e:
            raise ScenarioError(f"scenario file `{name}`: not UTF-8 text ({e})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(f"field `.`: {e}") from None


def simulate(scenario: str | os.PathLike | Mapping = "paper", controller: str | None = None,
             duration: float | None = None, **overrides: Any) -> Result:
    """Fly a scenario (built-in name, TOML path, or a dict with the TOML
    schema) with one controller: ``controller`` (a name of ``controllers()``),
    by default the scenario's ``[controller] name`` (PC when it names
    none), as ``quadsmc run`` flies it. Keyword overrides replace top-level
    keys of the scenario (tables are merged), e.g. ``vehicle={"mass":
    2.5}``. Ctrl-C stops the run within 0.05 s and raises
    ``KeyboardInterrupt``."""
    duration = _duration(duration)
    _controller(controller)
    source, is_json = _source(scenario, overrides)
    return _result(_quadsmc._simulate(source, is_json, controller, duration))


def _scalar(name: str, value: Any) -> Any:
    """A 0-d numpy array as its numpy scalar (``np.array(5)`` as
    ``np.int64(5)``); any other array refused, naming the argument."""
    if isinstance(value, np.ndarray):
        if value.ndim != 0:
            raise InputTypeError(f"{name}: an array of shape {value.shape}, not a number")
        return value[()]
    return value


def _duration(duration: Any) -> float | None:
    """A duration override: any real number (numpy's and 0-d arrays too), or None."""
    duration = _scalar("duration", duration)
    if duration is None:
        return None
    if isinstance(duration, bool) or not isinstance(duration, numbers.Real):
        raise ScenarioError(f"field `duration` = {duration!r}: must be a number")
    return float(duration)


def _controller(controller: Any) -> None:
    """Refuses a controller name that is not text (the Rust side checks the name)."""
    if controller is not None and not isinstance(controller, str):
        raise InputTypeError(f"controller: {controller!r} is not a str (one of {_KINDS})")


# The most runs a batch takes (an i64 on the Rust side) and the largest seed (a u64).
_MAX_RUNS = 2**63 - 1
_MAX_SEED = 2**64 - 1
# Why `threads` has the bound it has, as quadsmc_sim::montecarlo words it.
_THREADS_BOUND = "the threads this machine runs at once"


def _bound(value: int, low: int, high: int | None = None, why: str = "") -> str | None:
    """What ``value`` must be when it is not in low..=high (no ``high``:
    no upper bound), as the messages say it (``in 1..=2, the threads this
    machine runs at once``); None when it is in."""
    if low <= value and (high is None or value <= high):
        return None
    bound = f"in {low}..={high}" if high is not None else f"at least {low}"
    return f"{bound}, {why}" if why else bound


def _integer(name: str, value: Any, low: int, high: int | None = None, why: str = "") -> int:
    """An integer argument (numpy's and 0-d arrays too) in low..=high."""
    value = _scalar(name, value)
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputTypeError(f"{name}: {value!r} is not an integer")
    value = int(value)
    bound = _bound(value, low, high, why)
    if bound is not None:
        raise InputError(f"{name} = {value}: must be {bound}")
    return value


_STATE = ["x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "phi_dot", "theta_dot", "psi_dot"]
_REFERENCE = ["x_d", "y_d", "z_d", "phi_d", "theta_d", "psi_d", "vx_d", "vy_d", "vz_d",
              "phi_dot_d", "theta_dot_d", "psi_dot_d"]
_SLIDING = ["s_x", "s_y", "s_z", "s_phi", "s_theta", "s_psi"]


# The metrics measured over a window of the run (after transient_s or
# steady_state_s): NaN, not None, when the run ends before the window.
_WINDOWED = tuple(m["key"] for m in _quadsmc.metrics() if m["window"] != "run")


def _metrics(m: dict) -> dict:
    out = dict(m)
    for key in _WINDOWED:
        if key in out and out[key] is None:
            out[key] = math.nan
    out["input_total_variation"] = [math.nan if v is None else v for v in out["input_total_variation"]]
    return out


def _result(d: dict) -> Result:
    """Named views (no copies) into the (N, W) trace the Rust side hands over."""
    trace: np.ndarray = d["trace"]
    index = {name: i for i, name in enumerate(d["columns"])}

    def block(names: list) -> np.ndarray:
        first = index[names[0]]
        if [index[n] for n in names] != list(range(first, first + len(names))):
            raise QuadsmcError(f"trace columns {names} are not adjacent")
        return trace[:, first:first + len(names)]

    return Result(
        controller=d["controller"],
        t=trace[:, index["t"]],
        state=block(_STATE),
        reference=block(_REFERENCE),
        inputs=block(["u1", "u2", "u3", "u4"]),
        rotor_speeds=block(["omega1", "omega2", "omega3", "omega4"]),
        omega_r=trace[:, index["omega_r"]],
        disturbance=block([f"delta{i}" for i in range(1, 7)]),
        estimates={n: trace[:, index[n]] for n in d["estimate_names"]},
        sliding={n: trace[:, index[n]] for n in _SLIDING},
        metrics=_metrics(d["metrics"]),
        status=d["status"],
    )


def compare(scenario: str | os.PathLike | Mapping = "paper", **overrides: Any) -> dict:
    """All four controllers on one scenario: the structure of
    ``quadsmc compare --json``."""
    source, is_json = _source(scenario, overrides)
    return json.loads(_quadsmc._compare(source, is_json))


def montecarlo(scenario: str | os.PathLike | Mapping = "paper", runs: int = 100,
               controller: str | None = None, vary: str | Sequence[str] | None = None,
               seed: int | None = None, threads: int | None = None,
               duration: float | None = None, *, client: Any = None, chunk: int | None = None,
               out: str | os.PathLike | None = None, force: bool = False, progress: bool = False,
               **overrides: Any) -> dict[str, Any]:
    """Fly ``runs`` randomised copies of a scenario in parallel, as
    ``quadsmc montecarlo``: the plant flies a drawn vehicle while the
    controller keeps the nominal model. ``controller`` defaults to the
    scenario's, as for ``simulate``. ``vary`` is a list of variations or
    a comma-separated string of them: ``"mass=±20%"`` or ``"mass=1.8..2.2"``
    for any vehicle parameter, ``"disturbance_scale=0..2"``,
    ``"initial_position=±0.5"`` (m per axis). ``seed`` defaults to the
    scenario's, ``threads`` to one per core (at most the threads this
    machine runs at once); the rows do not depend on it.

    Returns one numpy array per CSV column (``run``, the drawn values,
    ``status``, ``divergence_reason``, ``diverged_at_s``, the metrics; NaN
    where a run has no value) and ``"summary"``: median, 5th and 95th
    percentile of each metric over the completed runs and the divergence
    count. A bad variation raises ``ScenarioError``.

    Ctrl-C stops the batch within 0.05 s: no new run starts, the runs in
    flight are dropped, and ``quadsmc.Interrupted`` (a ``KeyboardInterrupt``)
    is raised with ``.result``, the runs 0..n-1 that finished, in the same
    form as the return value.

    With ``client`` (a ``dask.distributed.Client``) the campaign runs on
    that cluster in chunks of ``chunk`` runs, with the same rows bit for
    bit; ``out`` (``.parquet`` or ``.csv``) writes the rows there as the
    chunks complete instead of keeping them, ``progress`` shows a bar.
    An existing ``out`` is refused unless ``force=True``; it is then
    replaced whole (a symlink's target), or written in place when it is a
    FIFO or a character device. See ``quadsmc.distributed`` and
    docs/distributed.md."""
    if vary is None:
        vary = ""
    elif not isinstance(vary, str):
        if not isinstance(vary, (list, tuple)) or not all(isinstance(v, str) for v in vary):
            raise InputTypeError(f"vary: {vary!r} is not a str or a list of str")
        vary = ",".join(vary)
    _controller(controller)
    runs = _integer("runs", runs, 1, _MAX_RUNS)
    seed = None if seed is None else _integer("seed", seed, 0, _MAX_SEED)
    threads = None if threads is None else _integer("threads", threads, 1, _quadsmc._max_threads(), _THREADS_BOUND)
    duration = _duration(duration)
    source, is_json = _source(scenario, overrides)
    if client is not None:
        from . import distributed

        # With out=, the rows are in the file and only the summary returns.
        try:
            result = distributed.campaign(client, source, is_json, runs=runs, controller=controller,
                                          vary=vary, seed=seed, duration=duration, chunk=chunk, out=out,
                                          force=force, progress=progress)
        except Interrupted as e:
            if "run" in e.result:
                e.result = Batch(e.result)
            raise
        return Batch(result) if "run" in result else result
    if chunk is not None or out is not None or force or progress:
        raise InputError("chunk, out, force and progress are for a Dask campaign: give client= too")
    d = _quadsmc._montecarlo(source, is_json, runs, controller, vary, seed, threads, duration)
    result = Batch((k, v if k == "summary" else np.asarray(v)) for k, v in d.items())
    summary = result["summary"]
    if summary["interrupted"]:
        raise Interrupted(f"interrupted: {summary['runs']} of {summary['requested']} runs flown", result)
    return result


def _step_controller(cls, kind: str, params, gains, mode: str, scenario, overrides):
    """Builds a step controller from its own parameters and gains, or, with
    ``scenario``, exactly as the simulator builds it for that scenario."""
    if kind != "pc" and isinstance(mode, str) and mode == "as-printed":
        raise InputError(f"mode = 'as-printed': PC's only; {cls.__name__} runs the robust command")
    if scenario is None:
        if overrides:
            raise InputError(f"unknown arguments {sorted(overrides)} (scenario overrides need scenario=)")
        return _quadsmc.StepController.__new__(cls, kind, params, gains, mode)
    if params is not None or gains is not None or mode != "robust":
        raise InputError("params, gains and mode come from the scenario when scenario= is given; "
                         "set them in it (vehicle=..., controller=...)")
    source, is_json = _source(scenario, overrides)
    return _quadsmc.StepController.__new__(cls, kind, None, None, "robust", source, is_json)


class ProposedController(_quadsmc.StepController):
    """The proposed dual-prediction adaptive SMC, one step at a time.

    ``ProposedController(params, gains, mode)`` takes the paper's gains with
    the given ones in place (``gains``: the keys of ``quadsmc.types.Gains``,
    PC's gains, its boxes, BSMC's switching gains, ``filter_omega``); ``ProposedController(scenario="x500-helix",
    controller={"bounds": {...}})`` builds the controller the simulator flies
    in a scenario (its vehicle, gain rule, every ``[controller.*]`` table,
    mode and limits), with keyword overrides merged into the scenario.
    ``mode="as-printed"`` is PC's only: ``Sbc``, ``Bsmc`` and ``Asmc``
    refuse it (``InputError``), as the C ABI does."""

    def __new__(cls, params: Mapping | None = None, gains: Mapping | None = None, mode: str = "robust",
                *, scenario: str | os.PathLike | Mapping | None = None, **overrides: Any):
        return _step_controller(cls, "pc", params, gains, mode, scenario, overrides)


class Sbc(_quadsmc.StepController):
    """Standard backstepping. ``gains`` are PC's (``quadsmc.types.Gains``), from which
    its own follow by the matching rule; see ProposedController."""

    def __new__(cls, params: Mapping | None = None, gains: Mapping | None = None, mode: str = "robust",
                *, scenario: str | os.PathLike | Mapping | None = None, **overrides: Any):
        return _step_controller(cls, "sbc", params, gains, mode, scenario, overrides)


class Bsmc(_quadsmc.StepController):
    """Backstepping sliding mode. ``gains`` are PC's (``quadsmc.types.Gains``), from which
    its own follow by the matching rule; see ProposedController."""

    def __new__(cls, params: Mapping | None = None, gains: Mapping | None = None, mode: str = "robust",
                *, scenario: str | os.PathLike | Mapping | None = None, **overrides: Any):
        return _step_controller(cls, "bsmc", params, gains, mode, scenario, overrides)


class Asmc(_quadsmc.StepController):
    """Adaptive sliding mode. ``gains`` are PC's (``quadsmc.types.Gains``), from which
    its own follow by the matching rule; see ProposedController."""

    def __new__(cls, params: Mapping | None = None, gains: Mapping | None = None, mode: str = "robust",
                *, scenario: str | os.PathLike | Mapping | None = None, **overrides: Any):
        return _step_controller(cls, "asmc", params, gains, mode, scenario, overrides)


class Se3(_quadsmc.StepController):
    """Geometric tracking on SE(3) (Lee, Leok and McClamroch 2010, in the form
    of RotorPy's ``SE3Control``; docs/controllers.md). ``gains`` takes its
    own keys ``kp_pos``, ``kd_pos``, ``k_r``, ``k_omega`` and ``k_ff``
    (``quadsmc.types.Gains``), RotorPy's Crazyflie values for a missing
    key; see ProposedController for ``scenario=``. It runs its own law with
    the limits (``mode="as-printed"`` is refused)."""

    def __new__(cls, params: Mapping | None = None, gains: Mapping | None = None, mode: str = "robust",
                *, scenario: str | os.PathLike | Mapping | None = None, **overrides: Any):
        return _step_controller(cls, "se3", params, gains, mode, scenario, overrides)


class Px4(_quadsmc.StepController):
    """PX4's multicopter cascade (mc_pos_control, mc_att_control,
    mc_rate_control): position P, velocity PID, quaternion attitude P with
    the yaw weight, body-rate PID, its outputs mapped from PX4's
    normalized thrust and torques to the vehicle's (docs/controllers.md).
    ``gains`` takes PX4's parameters by their lower-case names
    (``mpc_xy_p``, ``mc_rollrate_p``, ..., ``quadsmc.types.Gains``), PX4's
    defaults for a missing key; see ProposedController for ``scenario=``.
    It runs the robust command only (``mode="as-printed"`` is refused)."""

    def __new__(cls, params: Mapping | None = None, gains: Mapping | None = None, mode: str = "robust",
                *, scenario: str | os.PathLike | Mapping | None = None, **overrides: Any):
        return _step_controller(cls, "px4", params, gains, mode, scenario, overrides)
