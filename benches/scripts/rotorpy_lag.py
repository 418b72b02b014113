"""The sliding-mode family and the geometric controller on RotorPy's x500
with slower motors and on RotorPy's own Crazyflie (72 ms motors), through
RotorPy's own mixer (each rotor clipped on its own, nothing reported), the
table of issue 31 and docs/vehicles.md:

    .venv/bin/python benches/scripts/rotorpy_lag.py [--duration 20] [--markdown] [--no-desaturate]

Each controller is built from the case's scenario (``x500-helix``,
``crazyflie-helix``) as the library builds it (its gain rule, the preset's
motors in the rule); RotorPy's SE3Control keeps its own default gains. A flight is lost when its position error
passes 5 m or its tilt 90°. RMS is the position error's after 5 s.
``--no-desaturate`` builds the library's controllers without their own
desaturation (``[controller] desaturate = false``; the vehicle rule turns
it on), as they flew before issue 31; SE3 and PX4 ignore it.
"""

from __future__ import annotations

import argparse
import time

import quadsmc
import quadsmc.rotorpy as qr

CONTROLLERS = {
    "SE3 (RotorPy)": None,
    "PC": quadsmc.ProposedController,
    "SBC": quadsmc.Sbc,
    "ASMC": quadsmc.Asmc,
    "BSMC": quadsmc.Bsmc,
    "SE3 (quadsmc)": quadsmc.Se3,
    "PX4": quadsmc.Px4,
}

CASES = {
    "x500-helix, motors 12.5 ms (the preset's spin-up)":
        ("x500-helix", lambda: qr.x500_params(tau_m=0.0125)),
    "x500-helix, motors 25 ms (the preset's spin-down, both ways)":
        ("x500-helix", lambda: qr.x500_params(tau_m=0.025)),
    "x500-helix, motors 25 ms, rotors to 1500 rad/s":
        ("x500-helix", lambda: qr.x500_params(tau_m=0.025, rotor_speed_max=1500.0)),
    "crazyflie-helix, RotorPy's Crazyflie (72 ms motors)":
        ("crazyflie-helix", qr.crazyflie_params),
}


def build(name: str, scenario: str, params: dict, no_desaturate: bool):
    cls = CONTROLLERS[name]
    if cls is None:
        from rotorpy.controllers.quadrotor_control import SE3Control

        return SE3Control(params)
    if no_desaturate:
        return cls(scenario=scenario, controller={"desaturate": False})
    return cls(scenario=scenario)


def cell(run: qr.RotorPyRun) -> str:
    if run.lost_at is not None:
        return f"lost at {run.lost_at:.1f} s"
    return f"{run.rms_error(after=5.0) * 1e3:.1f} mm"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--markdown", action="store_true")
    parser.add_argument("--only", nargs="*", default=None, help="controller names to fly")
    parser.add_argument("--case", nargs="*", default=None, help="case names to fly")
    parser.add_argument("--no-desaturate", action="store_true",
                        help="the library's controllers without their own desaturation")
    args = parser.parse_args()
    names = [n for n in CONTROLLERS if args.only is None or n in args.only]
    rows = []
    start = time.perf_counter()
    for case, (scenario, make_params) in CASES.items():
        if args.case is not None and case not in args.case:
            continue
        params = make_params()
        cells = []
        for name in names:
            controller = build(name, scenario, params, args.no_desaturate)
            run = qr.fly(controller, scenario, quad_params=params,
                         duration=args.duration, lost_error=5.0)
            cells.append(cell(run))
            print(f"{case:64} {name:14} {cells[-1]}", flush=True)
        rows.append((case, cells))
    print(f"wall time {time.perf_counter() - start:.0f} s")
    if args.markdown:
        print("| RotorPy flight | " + " | ".join(names) + " |")
        print("|---|" + "---|" * len(names))
        for case, cells in rows:
            print(f"| {case} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
