"""The held-out benchmark (issue 32, docs/benchmark.md): every controller
on each preset with the rule's gains and with its tuned gains
(``gains/<vehicle>/<controller>.toml``, ``quadsmc.tune``), on flights none
of them was tuned on, each over ``RUNS`` Monte Carlo seeds:

    python -m quadsmc.benchmark [--runs 32] [--markdown] [--figures DIR] [--only FLIGHT ...]

Reported per cell: the share of flights completed, the median and 90th
percentile of the RMS error after the transient, the median largest tilt,
rotor-limit share and chattering index, each over the completed flights
("—" when none completed).
"""

from __future__ import annotations

import argparse
import copy
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import _scenario_table, montecarlo
from .errors import InputError
from .tune import SEARCH, TRAINING

CONTROLLERS = tuple(SEARCH)
RUNS = 32
#: The seeds' spread: the start ±0.2 m per axis (the wind's turbulence and
#: the sensors' noise are each flight's own seeded realization, the same in
#: every run). The vehicle is left as each flight states it.
VARY = "initial_position=±0.2"
#: Seeds of the benchmark, apart from the tuner's (0, 1, ...).
SEED = 1000


def _helix_with(preset: str, **tables: Any) -> dict[str, Any]:
    """The preset's helix scenario with ``tables`` merged in."""
    table = copy.deepcopy(_scenario_table(f"{preset}-helix"))
    for key, value in tables.items():
        table[key] = dict(table.get(key, {}), **value) if isinstance(value, dict) else value
    return table


def _offset_start(vehicle: str, offset: float) -> dict[str, Any]:
    table = _helix_with(vehicle)
    x, y, z = table["initial"]["position"]
    table["initial"] = dict(table["initial"], position=[x + offset, y, z])
    return table


def _crazyflie_waypoints() -> dict[str, Any]:
    """x500-waypoints' square at a quarter of its size on the Crazyflie."""
    table = copy.deepcopy(_scenario_table("x500-waypoints"))
    table["name"] = "crazyflie-waypoints"
    table["vehicle"] = {"preset": "crazyflie"}
    for w in table["trajectory"]["waypoints"]:
        x, y, z = w["position"]
        w["position"] = [x / 4, y / 4, 1.0 + (z - 2.0) / 4]
    table["initial"] = {"position": table["trajectory"]["waypoints"][0]["position"]}
    return table


def _x500_lemniscate() -> dict[str, Any]:
    """crazyflie-lemniscate's figure-eight at four times its size on the x500."""
    table = copy.deepcopy(_scenario_table("crazyflie-lemniscate"))
    table["name"] = "x500-lemniscate"
    table["vehicle"] = {"preset": "x500"}
    traj = table["trajectory"]
    traj["amplitude"] = 4 * traj["amplitude"]
    traj["height"] = 2.0
    x, y, _ = table["initial"]["position"]
    table["initial"] = dict(table["initial"], position=[4 * x, 4 * y, 2.0])
    return table


def flights(vehicle: str) -> dict[str, dict[str, Any]]:
    """The held-out flights of ``vehicle``, each a scenario table."""
    fault = [{"kind": "loss-of-effectiveness", "motor": 1, "t": 10.0, "fraction": 0.3}]
    sensors = {"position_std": 0.005, "attitude_std": 0.005, "velocity_std": 0.02,
               "rates_std": 0.02, "delay_steps": 5}
    own = {
        "crazyflie": {
            "lemniscate": _scenario_table("crazyflie-lemniscate"),
            "waypoints": _crazyflie_waypoints(),
            # x500-wind's drag per unit mass (0.125 1/s), plant and model
            # alike, a lighter wind and a 1 m/s gust at 8 s.
            "gusty wind": _helix_with("crazyflie", vehicle={
                "k_x": 0.00375, "k_y": 0.00375, "k_z": 0.00375}, wind={
                "mean": [0.5, 0.5, 0.0], "turbulence": "light",
                "gust": {"t": 8.0, "velocity": [1.0, 0.0, 0.0], "rise": 0.5, "duration": 2.0}}),
        },
        "x500": {
            "lemniscate": _x500_lemniscate(),
            "waypoints": _scenario_table("x500-waypoints"),
            "gusty wind": _scenario_table("x500-wind"),
        },
    }[vehicle]
    return own | {
        "heavier (+30 % mass and inertia)": _helix_with(
            vehicle, model_mismatch={"mass": 1.3, "inertia": 1.3}),
        "rotor 1 loses 30 % at 10 s": _helix_with(vehicle, fault=fault),
        "motors 2× slower, clipping mixer": _scenario_table(f"{vehicle}-slow-motors-mixer"),
        "sensor noise and 5 ms delay": _helix_with(vehicle, sensors=sensors),
        "start 2 m off the path": _offset_start(vehicle, 2.0),
    }


@dataclass
class Cell:
    """One controller, one gain set, one flight, over the seeds."""

    completed: float
    rms: np.ndarray
    """The completed flights' RMS errors (m), by seed."""
    rms_median: float
    rms_p90: float
    tilt_median: float
    rotor_limit_median: float
    chattering_median: float


def cell(table: dict[str, Any], controller: str, gains: Path | None, runs: int,
         threads: int | None = None, client: Any = None) -> Cell:
    """``controller`` on the flight ``table`` with the rule's gains
    (``gains`` None) or the gain file ``gains``, over ``runs`` seeds."""
    flown = copy.deepcopy(table)
    if gains is not None:
        flown["controller"] = dict(flown.get("controller", {}), gains={controller: str(gains)})
    b = montecarlo(flown, runs=runs, controller=controller, vary=VARY, seed=SEED,
                   threads=threads, client=client)
    done = b["status"] == "completed"
    rms = b["rms_position_error_m"][done]

    def median(name: str) -> float:
        v = b[name][done]
        return float(np.median(v)) if v.size else float("nan")

    return Cell(completed=float(np.mean(done)), rms=rms,
                rms_median=float(np.median(rms)) if rms.size else float("nan"),
                rms_p90=float(np.percentile(rms, 90)) if rms.size else float("nan"),
                tilt_median=median("max_tilt_deg"), rotor_limit_median=median("rotor_limit_share"),
                chattering_median=median("chattering_index"))


def gain_file(root: Path, vehicle: str, controller: str) -> Path:
    path = root / vehicle / f"{controller}.toml"
    if not path.exists():
        raise InputError(f"gains: {str(path)!r} does not exist; make tune writes it")
    return path.resolve()


def benchmark(runs: int = RUNS, gains_root: str | Path = "gains", vehicles=tuple(TRAINING),
              controllers=CONTROLLERS, threads: int | None = None, client: Any = None,
              only: tuple[str, ...] | None = None) -> dict[tuple[str, str, str, str], Cell]:
    """Every cell: (vehicle, flight, controller, "rule" | "tuned") → Cell.
    ``only`` keeps the flights of those names. Every gain file is checked
    before any flight."""
    if not isinstance(runs, int) or isinstance(runs, bool) or not 1 <= runs <= 10_000:
        raise InputError(f"runs: {runs!r}: must be an integer in [1, 10000]")
    root = Path(gains_root)
    files = {(v, c): gain_file(root, v, c) for v in vehicles for c in controllers}
    out = {}
    for v in vehicles:
        for name, table in flights(v).items():
            if only is not None and name not in only:
                continue
            for c in controllers:
                out[(v, name, c, "rule")] = cell(table, c, None, runs, threads, client)
                out[(v, name, c, "tuned")] = cell(table, c, files[(v, c)], runs, threads, client)
    return out


def markdown(cells: dict[tuple[str, str, str, str], Cell], vehicle: str) -> str:
    """The vehicle's table: a row per flight and controller, rule | tuned."""
    names = list(dict.fromkeys(k[1] for k in cells if k[0] == vehicle))
    controllers = list(dict.fromkeys(k[2] for k in cells if k[0] == vehicle))
    lines = [f"| {vehicle} flight | controller | completed rule / tuned | RMS median rule / tuned [m] "
             "| RMS p90 rule / tuned [m] | max tilt [deg] | rotors at a limit [%] | chattering |",
             "|---|---|---|---|---|---|---|---|"]

    def pair(a: float, b: float, fmt: str) -> str:
        def one(x: float) -> str:
            return "—" if np.isnan(x) else f"{x:{fmt}}"

        return f"{one(a)} / {one(b)}"

    for name in names:
        for c in controllers:
            r, t = cells[(vehicle, name, c, "rule")], cells[(vehicle, name, c, "tuned")]
            lines.append(
                f"| {name} | {c} | {pair(100 * r.completed, 100 * t.completed, '.0f')} % "
                f"| {pair(r.rms_median, t.rms_median, '.4f')} | {pair(r.rms_p90, t.rms_p90, '.4f')} "
                f"| {pair(r.tilt_median, t.tilt_median, '.1f')} "
                f"| {pair(100 * r.rotor_limit_median, 100 * t.rotor_limit_median, '.1f')} "
                f"| {pair(r.chattering_median, t.chattering_median, '.3f')} |")
    return "\n".join(lines)


def figure(cells: dict[tuple[str, str, str, str], Cell], vehicle: str, path: Path) -> None:
    """Box plots of the RMS error per controller, rule's and tuned gains
    side by side, one panel per flight, written to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(k[1] for k in cells if k[0] == vehicle))
    controllers = list(dict.fromkeys(k[2] for k in cells if k[0] == vehicle))
    cols = 4
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.2 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        data, labels, colors = [], [], []
        for c in controllers:
            for gains, color in (("rule", "#999999"), ("tuned", "#1f77b4")):
                data.append(cells[(vehicle, name, c, gains)].rms)
                labels.append(c if gains == "rule" else "")
                colors.append(color)
        box = ax.boxplot([d if d.size else [np.nan] for d in data], patch_artist=True, widths=0.6)
        for patch, color in zip(box["boxes"], colors):
            patch.set_facecolor(color)
        ax.set_xticks(range(1, len(labels) + 1), labels, fontsize=7)
        ax.set_yscale("log")
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("RMS error [m]", fontsize=8)
    for ax in axes.flat[len(names):]:
        ax.set_visible(False)
    fig.suptitle(f"{vehicle}: held-out flights, rule (grey) and tuned (blue) gains")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(path)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m quadsmc.benchmark",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=RUNS)
    parser.add_argument("--gains", default="gains", help="the directory of the tuned gain files")
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--only", nargs="*", default=None, help="flight names to fly")
    parser.add_argument("--markdown", action="store_true")
    parser.add_argument("--figures", default=None, help="write benchmark_<vehicle>.png here")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    try:
        cells = benchmark(runs=args.runs, gains_root=args.gains, threads=args.threads,
                          only=None if args.only is None else tuple(args.only))
    except InputError as e:
        raise SystemExit(f"quadsmc.benchmark: {e}") from None
    wall = time.perf_counter() - start
    for v in TRAINING:
        if any(k[0] == v for k in cells):
            print(markdown(cells, v) if args.markdown else f"{v}: {len([k for k in cells if k[0] == v])} cells")
            print()
            if args.figures is not None:
                figure(cells, v, Path(args.figures) / f"benchmark_{v}.png")
    print(f"wall time {wall:.0f} s, {args.runs} seeds per cell")


if __name__ == "__main__":
    main()
