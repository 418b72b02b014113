"""The command line of Dask campaigns: ``python -m quadsmc.distributed``
(which runs :func:`main`) flies :func:`quadsmc.distributed.campaign` on
a running scheduler or a LocalCluster started for it, and prints the
summary as ``quadsmc montecarlo`` does. See docs/distributed.md."""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import threading
from contextlib import contextmanager
from typing import Callable

from . import _KINDS, _MAX_RUNS, _MAX_SEED, _bound, _quadsmc, _source, montecarlo
from . import distributed as campaigns
from .distributed import MissingDependency, _check_options, _require
from .errors import InputError, Interrupted, ScenarioError

__all__ = ["main"]

# How long the command line waits for --scheduler to answer, by default (s).
TIMEOUT_S = 5.0


def _whole(low: int, high: int | None = None, why: str = "") -> Callable[[str], int]:
    """argparse type: an integer in low..=high (no ``high``: no upper
    bound), refused with the bound as quadsmc's arguments word it."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        bound = _bound(value, low, high, why)
        if bound is not None:
            raise argparse.ArgumentTypeError(f"{value} must be {bound}")
        return value
    return parse


def _seconds(text: str) -> float:
    """argparse type: a positive, finite number of seconds."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text} must be a positive number of seconds")
    return value


class _Parser(argparse.ArgumentParser):
    """argparse with a bad argument told in one line, exit 2."""

    def error(self, message: str):
        self.exit(2, f"quadsmc.distributed: {message} (--help for the usage)\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="python -m quadsmc.distributed",
        description="A quadsmc Monte Carlo campaign on a Dask cluster: the rows of "
                    "`quadsmc montecarlo`, bit for bit, flown in chunks by Dask workers.")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", metavar="ADDRESS", help="a running scheduler, e.g. tcp://10.0.0.5:8786")
    most = _quadsmc._max_threads()
    where.add_argument("--local", metavar="N", type=_whole(1, most, "the worker processes this machine runs at once"),
                       help=f"start a LocalCluster of N single-thread worker processes here, N in 1..={most} "
                            "(the threads this machine runs at once)")
    parser.add_argument("scenario", help="a built-in scenario name or a scenario TOML file")
    parser.add_argument("--runs", type=_whole(1, _MAX_RUNS), default=100)
    parser.add_argument("--controller", default=None, help=f"{_KINDS} (default: the scenario's)")
    parser.add_argument("--vary", default="", help="comma-separated variations, e.g. 'mass=±20%%,disturbance_scale=0..2'")
    parser.add_argument("--seed", type=_whole(0, _MAX_SEED), default=None)
    parser.add_argument("--duration", type=float, default=None, help="seconds per run (default: the scenario's)")
    parser.add_argument("--chunk", type=_whole(1), default=None, help="runs per task (default: the chunk rule)")
    parser.add_argument("--out", metavar="FILE", default=None,
                        help="write the rows to FILE (.parquet or .csv); an existing FILE needs --force")
    parser.add_argument("--force", action="store_true", help="replace (or write into) an existing --out")
    parser.add_argument("--timeout", metavar="SECONDS", type=_seconds, default=TIMEOUT_S,
                        help=f"how long to wait for --scheduler to answer (default {TIMEOUT_S:g})")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--progress", action="store_true", help="show a progress bar (needs tqdm)")
    return parser


def _connect(args, distributed):
    """The client (and the LocalCluster it owns, or None) the arguments ask for."""
    if args.local is not None:
        import logging

        cluster = distributed.LocalCluster(n_workers=args.local, threads_per_worker=1, processes=True,
                                           dashboard_address=":0", silence_logs=logging.ERROR)
        try:
            return distributed.Client(cluster), cluster
        except BaseException:  # Ctrl-C or SIGTERM included: the cluster shut down
            cluster.close()
            raise
    try:
        return distributed.Client(args.scheduler, timeout=args.timeout), None
    except (OSError, ValueError) as e:
        raise InputError(f"--scheduler {args.scheduler!r}: cannot connect ({e}; --timeout {args.timeout:g} s)") from None


@contextmanager
def _stop_as_ctrl_c():
    """For the command line, which owns its process: while the block runs,
    SIGTERM (``kill``, a batch scheduler at a job's time limit) stops the
    campaign as Ctrl-C does, whatever SIGINT's handler (also ignored, as
    in a shell's background job): while the campaign gathers it sets its
    stop (:data:`quadsmc.distributed._gathering`), before that it raises
    ``KeyboardInterrupt``. A second SIGTERM ends the process at once, with
    143, without waiting for the cluster to shut down. Yields the list of
    the SIGTERMs received, for the exit status. Off the main thread, or
    with SIGTERM not at its default, SIGTERM is left alone."""
    received: list[int] = []

    def handle(signum, frame) -> None:
        if received:
            os._exit(128 + signum)
        received.append(signum)
        gathering = campaigns._gathering
        if gathering is None:
            raise KeyboardInterrupt
        gathering.set()

    ours = threading.current_thread() is threading.main_thread() and \
        signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    if ours:
        signal.signal(signal.SIGTERM, handle)
    try:
        yield received
    finally:
        if ours:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _stopped(message, received: list[int]) -> int:
    """Prints why the campaign stopped and returns the exit status: 143
    (128 + SIGTERM) when a SIGTERM arrived, else 130 (128 + SIGINT)."""
    print(f"quadsmc.distributed: {message}", file=sys.stderr)
    return 128 + (received[0] if received else signal.SIGINT)


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status: 0, 1 when a run
    diverged or was lost (as `quadsmc montecarlo`), 2 on bad input, 130 when Ctrl-C
    stopped it, 143 when SIGTERM did."""
    args = _parser().parse_args(argv)
    with _stop_as_ctrl_c() as received:
        return _campaign(args, received)


def _campaign(args, received: list[int]) -> int:
    """The command line's campaign, once its arguments are parsed."""
    options = dict(runs=args.runs, controller=args.controller, vary=args.vary, seed=args.seed,
                   duration=args.duration, chunk=args.chunk, out=args.out, force=args.force,
                   progress=args.progress)
    try:
        # The scenario, variations and output checked before any cluster starts.
        source, is_json = _source(args.scenario, {})
        _quadsmc.BatchStatistics(source, is_json, args.runs, args.controller, args.vary, args.seed, args.duration)
        _check_options(args.runs, args.out, args.force, args.progress, "--force")
        distributed = _require("distributed", "python -m quadsmc.distributed")
        client, cluster = _connect(args, distributed)
    except (InputError, ScenarioError, MissingDependency) as e:
        print(f"quadsmc.distributed: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return _stopped("interrupted before the campaign started", received)
    try:
        result = montecarlo(args.scenario, client=client, **options)
    except Interrupted as e:
        written = e.result.get("out") if args.out is not None else None
        kept = f"; their rows written to {written}" if written is not None else ""
        return _stopped(f"{e}{kept}", received)
    except KeyboardInterrupt:
        return _stopped("interrupted before the first run", received)
    except (InputError, ScenarioError) as e:
        print(f"quadsmc.distributed: {e}", file=sys.stderr)
        return 2
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    summary = result["summary"]
    if args.json:
        print(json.dumps(summary, indent=2, ensure_ascii=False))
    else:
        print(_quadsmc._summary_table(summary), end="")
    if args.out is not None:
        print(f"wrote {result['out']}", file=sys.stderr)
    return 1 if summary["diverged"] or summary["lost"] else 0
