"""Reproduce the paper's comparison figures: ``python -m quadsmc.paper OUTDIR``.

Runs the paper's scenario (Table 3) with the four controllers SBC, BSMC,
ASMC and PC, the same runs as ``quadsmc compare paper``, and writes the
figures of :func:`quadsmc.plot.save_all` into OUTDIR as PNG files, printing
each path. Exits 0 on success, 1 if a run or a figure fails, 2 on bad usage.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import List, Optional, Sequence

CONTROLLERS = ("sbc", "bsmc", "asmc", "pc")


def run(outdir: Path, duration: Optional[float] = None,
        scenario: str = "paper") -> List[Path]:
    """Simulate the four controllers on ``scenario`` and save the figures."""
    import quadsmc
    from quadsmc import plot

    results = []
    for c in CONTROLLERS:
        r = quadsmc.simulate(scenario, c, duration=duration)
        status = str(getattr(r, "status", "completed"))
        if status != "completed":
            # A diverged run still has a trace worth plotting: say so, go on.
            print(f"warning: {c} on {scenario!r} finished with status {status!r}",
                  file=sys.stderr)
        results.append(r)
    return plot.save_all(results, outdir)


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m quadsmc.paper",
        description="Simulate SBC, BSMC, ASMC and PC on the paper's scenario "
                    "and write its comparison figures as PNG files.")
    parser.add_argument("outdir", type=Path, help="directory for the PNG files (created)")
    parser.add_argument("--duration", type=float, default=None,
                        help="simulated time in s (default: the scenario's own)")
    parser.add_argument("--scenario", default="paper",
                        help="built-in scenario name or TOML path (default: paper)")
    args = parser.parse_args(argv)
    if args.duration is not None and not args.duration > 0:
        parser.error(f"--duration must be positive, got {args.duration}")

    import matplotlib

    matplotlib.use("Agg")  # before pyplot is imported anywhere: no display needed

    try:
        paths = run(args.outdir, duration=args.duration, scenario=args.scenario)
    except Exception as exc:  # report, don't dump a traceback on the user
        print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
