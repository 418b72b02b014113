"""Monte Carlo campaigns on a Dask cluster.

``quadsmc.montecarlo(..., client=client)`` lands in :func:`campaign`: the
runs ``0..N`` are cut into chunks of consecutive run indices, each chunk is
one Dask task flying ``_quadsmc._montecarlo(..., first=start)`` on one
thread, and the chunks are gathered back in run order. Run ``i`` draws from
stream ``i`` of the batch seed whichever task flies it, so the rows and the
summary are those of the local batch, bit for bit, for any chunk size and
any number of workers. See docs/distributed.md.

Dask is optional: this module imports ``distributed`` only when a campaign
starts. ``python -m quadsmc.distributed --help`` runs a campaign from the
command line (:mod:`quadsmc.distributed_cli`).
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
import warnings
from contextlib import contextmanager
from itertools import chain
from typing import Any, Callable

import numpy as np

from . import _MAX_RUNS, _integer, _output, _quadsmc
from .errors import InputError, InputTypeError, Interrupted, QuadsmcError

__all__ = ["campaign", "default_chunk", "MissingDependency"]

# Dask's cost per task (scheduling, round trips, pickling a chunk): about
# 1 ms with the scheduler on a core of its own; on the 2-core benchmark
# machine, where it shares the cores with the workers, 2.5 to 3.6 ms at 5
# runs per task and 10 to 12 ms at 1 (docs/distributed.md). Budgeting
# 10 ms, a task of at least 20 times that keeps the cost under 5 %.
TASK_OVERHEAD_S = 10e-3
MIN_TASK_S = 20 * TASK_OVERHEAD_S
# At most a minute of flying per chunk: a lost worker costs at most that,
# and workers that join a running campaign still find chunks to take.
MAX_TASK_S = 60.0
# Chunks per worker thread: the last wave then idles a thread for a small
# share of the campaign, however the chunks' times scatter.
CHUNKS_PER_THREAD = 8
# Chunks submitted but not yet taken, per worker thread: enough to keep
# every thread busy while the oldest chunk is gathered, few enough to bound
# the memory held by out-of-order chunks.
WINDOW_PER_THREAD = 4
# How often the gathering loop looks for completed chunks and Ctrl-C.
POLL_S = 0.02
# The local batch's limit (quadsmc_sim::montecarlo::MAX_ROWS_IN_MEMORY).
MAX_ROWS_IN_MEMORY = _quadsmc.MAX_ROWS_IN_MEMORY
SUFFIXES = (".parquet", ".csv")
INSTALL = 'pip install "quadsmc[dask]"'


class MissingDependency(QuadsmcError, ImportError):
    """A Dask campaign needs a package that is not installed; the message
    says what to install."""


def _require(module: str, feature: str):
    """Imports ``module`` or raises MissingDependency naming the extra."""
    try:
        return __import__(module)
    except ImportError:
        raise MissingDependency(f"{feature} needs {module}, which is not installed: {INSTALL}") from None


def _fly_chunk(spec: tuple, start: int, size: int) -> dict[str, Any]:
    """The task: runs ``start..start + size`` of the batch ``spec`` =
    (source, is_json, controller, vary, seed, duration), flown on one
    thread; the columns without the chunk's own summary. Pure: the same
    arguments give the same rows, so Dask may rerun it anywhere."""
    source, is_json, controller, vary, seed, duration = spec
    columns = _quadsmc._montecarlo(source, is_json, size, controller, vary, seed, 1, duration, start)
    del columns["summary"]
    if len(columns["run"]) != size:
        raise QuadsmcError(f"chunk {start}..{start + size}: flew {len(columns['run'])} of {size} runs "
                           "(the worker was interrupted)")
    return columns


def default_chunk(runs: int, threads: int, seconds_per_run: float) -> int:
    """Runs per chunk: enough chunks to give every worker thread
    CHUNKS_PER_THREAD of them, but each at least MIN_TASK_S of flying (so
    Dask's overhead stays under 5 %) and at most MAX_TASK_S."""
    per_run = max(seconds_per_run, 1e-9)
    lower = math.ceil(MIN_TASK_S / per_run)
    upper = math.ceil(MAX_TASK_S / per_run)
    spread = math.ceil(runs / (CHUNKS_PER_THREAD * max(threads, 1)))
    return max(1, min(runs, max(lower, min(spread, upper))))


def _check_options(runs: int, out, force, progress, force_hint: str = "force=True") -> None:
    """Refuses a bad output, force or progress flag, or too many rows for
    memory, naming the argument and its value (the output by
    :func:`_check_out`)."""
    for name, flag in (("force", force), ("progress", progress)):
        if not isinstance(flag, bool):
            raise InputTypeError(f"{name}: {flag!r} is not a bool")
    if out is None and runs > MAX_ROWS_IN_MEMORY:
        raise InputError(f"runs = {runs}: more than the {MAX_ROWS_IN_MEMORY} rows a campaign may return "
                         "in memory; give out= (.parquet or .csv) to stream them to a file")
    if out is not None:
        _check_out(out, force, force_hint)


def _check_out(out, force: bool, force_hint: str) -> None:
    """An output path must end in a known suffix and pass the output
    rules' checks (:func:`quadsmc._output.check`: no directory or block
    device, an existing path only with ``force``, the message naming
    ``force_hint``)."""
    if not isinstance(out, (str, os.PathLike)):
        raise InputTypeError(f"out: {out!r} is not a path (a str or os.PathLike ending in .parquet or .csv)")
    path = os.fspath(out)
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in SUFFIXES:
        raise InputError(f"out = {path!r}: must end in .parquet or .csv")
    _output.check(path, force, force_hint)
    if suffix == ".parquet":
        _require("pyarrow", "out= ending in .parquet")


def _portable(source: str, is_json: bool) -> tuple[str, bool]:
    """The scenario as the workers can load it: a built-in name or JSON as
    is, a scenario file read here and sent as JSON (a worker on another
    machine has no such file)."""
    if is_json or _quadsmc._builtin_scenario(source) is not None:
        return source, is_json
    from . import _scenario_table, _to_json

    return _to_json(_scenario_table(source)), True


def _probe(spec: tuple) -> tuple[dict[str, Any], float]:
    """Flies run 0 here, before any task is sent: it checks that the
    campaign flies at all, gives the columns' names and types, and times a
    run for the chunk rule. Ctrl-C during it gives no row."""
    start = time.perf_counter()
    source, is_json, controller, vary, seed, duration = spec
    columns = _quadsmc._montecarlo(source, is_json, 1, controller, vary, seed, 1, duration, 0)
    seconds = time.perf_counter() - start
    columns.pop("summary")
    return columns, seconds


def _empty_like(columns: dict[str, Any]) -> dict[str, Any]:
    """The same columns with no row: what a local batch stopped before its first run returns."""
    return {name: list(v[:0]) if isinstance(v, list) else v[:0] for name, v in columns.items()}


class _Rows:
    """Keeps the gathered chunks in memory; returns the local batch's form."""

    def __init__(self, template: dict[str, Any]):
        self.chunks = [template]

    def take(self, columns: dict[str, Any]) -> None:
        """Keeps the next chunk (in run order)."""
        self.chunks.append(columns)

    def result(self, summary: dict) -> dict[str, Any]:
        """One numpy array per column, then ``summary``."""
        out: dict[str, Any] = {}
        for name, first in self.chunks[0].items():
            parts = [c[name] for c in self.chunks]
            out[name] = np.asarray(list(chain.from_iterable(parts))) if isinstance(first, list) \
                else np.concatenate(parts)
        out["summary"] = summary
        return out

    def discard(self) -> None:
        """Nothing to remove: the rows gathered so far are the interrupted result."""


class _File:
    """Writes the chunks in run order to ``path`` by the output rules
    (:class:`quadsmc._output.Output`: a temporary file renamed onto the
    target by ``result``, removed by ``discard``; a FIFO or a character
    device written in place). ``binary`` and ``options`` are ``open``'s."""

    def __init__(self, path: str, binary: bool, **options):
        self.path = path
        self.output = _output.Output(path, binary, **options)
        self.file = self.output.file

    def result(self, summary: dict) -> dict[str, Any]:
        """Ends the format's writer and puts the file in place."""
        try:
            self.end()
        except BaseException:
            self.output.discard()
            raise
        self.output.commit()
        return {"summary": summary, "out": self.path}

    def discard(self) -> None:
        """Leaves the target as it was (a temporary file removed)."""
        try:
            self.end()
        finally:
            self.output.discard()

    def end(self) -> None:
        """Ends the format's writer (a footer, say); the file stays open."""


class _Csv(_File):
    """CSV as the CLI's montecarlo.csv writes it, each chunk's text made by
    the extension (``_quadsmc._csv_rows``, the sim crate's fields): the
    header line, then one line per run; numbers in the shortest form that
    reads back to the same float, written out without an exponent; an
    empty field where a run has no value."""

    def __init__(self, path: str):
        super().__init__(path, False, encoding="utf-8", newline="")
        self.header = False

    def take(self, columns: dict[str, Any]) -> None:
        """Writes the next chunk's rows (after the header, the first time)."""
        self.file.write(_quadsmc._csv_rows(columns, not self.header))
        self.header = True


class _Parquet(_File):
    """Parquet written with pyarrow, one row group per chunk, in run order."""

    def __init__(self, path: str):
        self.pa = _require("pyarrow", "out= ending in .parquet")
        import pyarrow.parquet

        self.parquet = pyarrow.parquet
        self.writer: Any = None  # a ParquetWriter once the first chunk gives the schema
        super().__init__(path, True)

    def take(self, columns: dict[str, Any]) -> None:
        """Writes the next chunk as one row group."""
        if self.writer is None:
            table = self.pa.table(columns)
            self.writer = self.parquet.ParquetWriter(self.file, table.schema)
        else:
            table = self.pa.table(columns, schema=self.writer.schema)
        self.writer.write_table(table, row_group_size=table.num_rows)

    def end(self) -> None:
        """Writes the footer (the file stays open)."""
        if self.writer is not None:
            self.writer.close()
            self.writer = None


def _sink(out, template: dict[str, Any]):
    """Where the rows go: memory, or the file ``out`` by its suffix."""
    if out is None:
        return _Rows(template)
    path = os.fspath(out)
    return _Parquet(path) if path.lower().endswith(".parquet") else _Csv(path)


class _NoBar:
    """The progress bar when none is asked for."""

    def update(self, n: int) -> None:
        """Nothing to show."""

    def close(self) -> None:
        """Nothing to close."""


def _bar(progress: bool, runs: int):
    """A tqdm bar over the runs of the completed chunks; without tqdm, a
    warning and no bar (the campaign goes on)."""
    if not progress:
        return _NoBar()
    try:
        from tqdm.auto import tqdm
    except ImportError:
        warnings.warn("progress=True needs tqdm, which is not installed (pip install tqdm); "
                      "the campaign runs without a bar", stacklevel=3)
        return _NoBar()
    return tqdm(total=runs, unit="run", desc="quadsmc campaign")


class _Window:
    """How many chunks may be submitted and not yet taken:
    WINDOW_PER_THREAD per worker thread in the cluster, counted again at
    most once a second (workers may join or leave)."""

    def __init__(self, client):
        self.client = client
        self.read_at = -math.inf
        self.value = WINDOW_PER_THREAD

    def size(self) -> int:
        """The current window, at least WINDOW_PER_THREAD."""
        now = time.monotonic()
        if now - self.read_at >= 1.0:
            self.read_at = now
            self.value = WINDOW_PER_THREAD * max(1, _threads(self.client))
        return self.value


def _threads(client) -> int:
    """Worker threads in the cluster now."""
    return sum(client.nthreads().values())


def _chunk_key(spec: tuple, start: int, size: int) -> str:
    """A task key that names its chunk and the batch it belongs to: the
    same chunk of the same batch has the same key, which Dask may reuse."""
    from dask.base import tokenize

    return f"quadsmc-chunk-{tokenize(spec, size)}-{start}"


#: The stop of the campaign the main thread gathers now (from
#: :func:`_ctrl_c`), which the command line's SIGTERM handler
#: (:mod:`quadsmc.distributed_cli`) sets; None between campaigns.
_gathering: threading.Event | None = None


@contextmanager
def _ctrl_c():
    """An event that Ctrl-C (SIGINT) sets while the block runs, instead of
    KeyboardInterrupt being raised wherever the main thread happens to be
    (inside a finalizer, Python drops it; inside a write, the file would
    end in a partial chunk). The first Ctrl-C puts Python's default
    handler back, so a second one interrupts at once. Off the main
    thread, or under a handler of the caller's own, Ctrl-C is left alone
    (the event then never sets). On the main thread the event is
    :data:`_gathering` while the block runs."""
    global _gathering
    stop = threading.Event()
    on_main = threading.current_thread() is threading.main_thread()
    ours = on_main and signal.getsignal(signal.SIGINT) is signal.default_int_handler

    def handle(signum, frame) -> None:
        stop.set()
        signal.signal(signal.SIGINT, signal.default_int_handler)

    if ours:
        signal.signal(signal.SIGINT, handle)
    if on_main:
        _gathering = stop
    try:
        yield stop
    finally:
        if on_main:
            _gathering = None
        if ours:
            signal.signal(signal.SIGINT, signal.default_int_handler)


def _gather(client, distributed, spec: tuple, runs: int, size: int,
            take: Callable[[dict], None], bar) -> None:
    """Submits the chunks of runs ``0..runs`` a window at a time and
    passes each to ``take`` in run order as it and every chunk before it
    have arrived. Any exception (Ctrl-C included) cancels the chunks still
    out before it propagates."""
    starts = iter(range(0, runs, size))
    window = _Window(client)
    pending: dict[Any, int] = {}
    arrived: dict[int, dict] = {}
    # Results are fetched here, not by as_completed in the background:
    # a fetch that fails then raises instead of leaving its chunk waited for.
    completed = distributed.as_completed()
    next_start = 0

    def submit() -> None:
        while len(pending) + len(arrived) < window.size():
            start = next(starts, None)
            if start is None:
                return
            n = min(size, runs - start)
            future = client.submit(_fly_chunk, spec, start, n, key=_chunk_key(spec, start, n))
            pending[future] = start
            completed.add(future)

    try:
        with _ctrl_c() as stop:
            submit()
            while not completed.is_empty():
                if stop.is_set():
                    raise KeyboardInterrupt
                batch = completed.next_batch(block=False)
                if not batch:
                    stop.wait(POLL_S)
                    continue
                for future, columns in zip(batch, client.gather(batch)):
                    arrived[pending.pop(future)] = columns
                    bar.update(len(columns["run"]))
                while next_start in arrived:
                    chunk = arrived.pop(next_start)
                    take(chunk)
                    next_start += len(chunk["run"])
                submit()
    except BaseException:
        if pending:
            client.cancel(list(pending))
        raise


def campaign(client, source: str, is_json: bool, *, runs: int, controller: str | None = None,
             vary: str = "", seed: int | None = None, duration: float | None = None,
             chunk: int | None = None, out: str | os.PathLike | None = None, force: bool = False,
             progress: bool = False) -> dict[str, Any]:
    """A Monte Carlo batch flown on the Dask cluster of ``client`` (a
    ``dask.distributed.Client``), with the rows and summary of the local
    ``quadsmc.montecarlo`` for the same arguments, bit for bit.
    ``quadsmc.montecarlo(..., client=...)`` calls it with the scenario as
    ``(source, is_json)``.

    ``chunk`` runs per task (default: :func:`default_chunk` from the time
    of run 0, flown here first as a check). Without ``out`` returns the
    local form: one numpy array per column and ``"summary"``. With ``out``
    (``.parquet``: one row group per chunk; ``.csv``: as the CLI's
    montecarlo.csv) the rows go to that file, written whole or not at
    all, and the return is ``{"summary": ..., "out": path}``. ``out``
    follows the CLI's output rules: a directory is refused, an existing
    path too unless ``force``; a file (or a symlink's target) is replaced
    atomically, a FIFO or a character device (``/dev/null``) written in
    place, a block device refused.

    Every argument and the scenario are checked before a task is sent
    (``InputError``, ``ScenarioError``). Ctrl-C cancels the tasks still
    out and raises ``quadsmc.Interrupted`` whose ``.result`` holds runs
    0..n-1 as gathered; with ``out``, the file holds their rows, whole,
    and ``.result`` is ``{"summary": ..., "out": path}`` (``"out": None``
    and no file when n is 0)."""
    distributed = _require("distributed", "a Dask campaign (client=)")
    runs = _integer("runs", runs, 1, _MAX_RUNS)
    chunk = None if chunk is None else _integer("chunk", chunk, 1)
    if not isinstance(client, distributed.Client):
        raise InputTypeError(f"client: {client!r} is not a dask.distributed.Client")
    _check_options(runs, out, force, progress)
    statistics = _quadsmc.BatchStatistics(source, is_json, runs, controller, vary, seed, duration)
    source, is_json = _portable(source, is_json)
    spec = (source, is_json, controller, vary, seed, duration)
    probe, seconds = _probe(spec)
    size = chunk if chunk is not None else default_chunk(runs, _threads(client), seconds)
    sink = _sink(out, _empty_like(probe))

    def interrupted() -> Interrupted:
        """Interrupted with the runs taken, worded as the local batch's;
        with ``out``, their rows in the file, whole (no file for no run)."""
        summary = statistics.distribution()
        if out is not None and summary["runs"] == 0:
            sink.discard()
            result = {"summary": summary, "out": None}
        else:
            result = sink.result(summary)
        return Interrupted(f"interrupted: {summary['runs']} of {summary['requested']} runs flown", result)

    if len(probe["run"]) == 0:
        raise interrupted()

    def take(columns: dict) -> None:
        statistics.add(columns)
        sink.take(columns)

    stopped = False
    bar = _NoBar()
    try:
        bar = _bar(progress, runs)
        _gather(client, distributed, spec, runs, size, take, bar)
    except KeyboardInterrupt:
        stopped = True
    except BaseException:
        sink.discard()
        raise
    finally:
        bar.close()
    if stopped:
        # Raised here, out of the except clause, so that the exception does
        # not keep the gathering loop's frame (and its futures) alive.
        raise interrupted()
    return sink.result(statistics.distribution())


if __name__ == "__main__":
    # The command line (quadsmc.distributed_cli) drives the imported
    # quadsmc.distributed, not this `__main__` copy: the state of the
    # campaign gathering (`_gathering`) lives there.
    from quadsmc.distributed_cli import main

    raise SystemExit(main())
