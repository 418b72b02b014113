"""The largest motor lag each controller survives, per vehicle and mixer
(issue 31, docs/vehicles.md "Slower motors"):

    .venv/bin/python benches/scripts/motor_lag_sweep.py [--markdown] [--no-desaturate]

The helix of each vehicle (``crazyflie-helix``, ``x500-helix``) flown with
the plant's motor time constants scaled by a factor f (``[model_mismatch]
motor_lag``; the controllers and the gain rule keep the preset's), f on a
geometric grid from the one that puts the spin-up time constant at 5 ms to
2.5, through the priority allocation and through the clipping mixer. A
flight survives when it completes (not lost, not diverged). Reported: the
largest f survived with every smaller f survived too, as the spin-up time
constant it gives, and the RMS error after 5 s at f = 2.
"""

from __future__ import annotations

import argparse
import copy
import time
import tomllib
from pathlib import Path

import numpy as np

import quadsmc

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"

VEHICLES = {"crazyflie-helix": 0.072, "x500-helix": 0.0125}  # the presets' spin-up τ (s)
CONTROLLERS = ["sbc", "bsmc", "asmc", "pc", "se3", "px4"]
MIXERS = ["allocation", "mixer"]
STEPS = 12


def factors(tau_up: float) -> np.ndarray:
    """From τ_up = 5 ms to 2.5 times the preset's, geometric, with 1 and 2 in it."""
    grid = np.geomspace(0.005 / tau_up, 2.5, STEPS)
    return np.unique(np.concatenate([grid, [1.0, 2.0]]))


def flies(table: dict, controller: str, mixer: str, factor: float, desaturate: bool):
    """(completed, RMS after the transient) of one flight of the scenario
    ``table`` with the mixer, the plant's motors scaled by ``factor`` and
    the controllers' own desaturation on or off."""
    flown = copy.deepcopy(table)
    flown["actuator"] = {"kind": mixer}
    flown["model_mismatch"] = {"motor_lag": float(factor)}
    flown["controller"]["desaturate"] = desaturate
    run = quadsmc.simulate(flown, controller)
    return run.status == "completed", run.metrics.get("rms_position_error_m")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markdown", action="store_true")
    parser.add_argument("--no-desaturate", action="store_true",
                        help="the sliding-mode controllers without their own desaturation "
                             "(the vehicle rule turns it on)")
    args = parser.parse_args()
    start = time.perf_counter()
    rows = []
    for scenario, tau_up in VEHICLES.items():
        table = tomllib.loads((SCENARIOS / f"{scenario}.toml").read_text())
        grid = factors(tau_up)
        for mixer in MIXERS:
            cells = []
            for controller in CONTROLLERS:
                survived, at_two = None, None
                for f in grid:
                    ok, rms = flies(table, controller, mixer, f, not args.no_desaturate)
                    if f == 2.0:
                        at_two = rms if ok else None
                    if not ok:
                        break
                    survived = f
                cells.append((survived, at_two))
                print(f"{scenario:16} {mixer:10} {controller:5} largest f {survived} "
                      f"(τ_up {None if survived is None else survived * tau_up * 1e3} ms), "
                      f"RMS at f = 2: {at_two}", flush=True)
            rows.append((scenario, mixer, tau_up, cells))
    print(f"wall time {time.perf_counter() - start:.0f} s")
    if args.markdown:
        print("| helix, mixer | " + " | ".join(c.upper() for c in CONTROLLERS) + " |")
        print("|---|" + "---|" * len(CONTROLLERS))
        for scenario, mixer, tau_up, cells in rows:
            text = []
            for survived, at_two in cells:
                if survived is None:
                    text.append("none")
                    continue
                rms = "lost" if at_two is None else f"{at_two * 1e3:.1f} mm"
                text.append(f"{survived:.2g}× ({survived * tau_up * 1e3:.0f} ms); f = 2: {rms}")
            print(f"| {scenario}, {mixer} | " + " | ".join(text) + " |")


if __name__ == "__main__":
    main()
