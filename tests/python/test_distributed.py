"""Monte Carlo campaigns on Dask (quadsmc.distributed, issue 18 part 2):
the local batch's rows bit for bit for any chunk size and worker count,
bounded submission, Parquet and CSV written whole or not at all, a killed
worker costing only its chunk, Ctrl-C, bad arguments refused before any
task, Dask optional, and the command line."""

import csv
import glob
import json
import logging
import math
import os
import re
import signal
import stat
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import quadsmc
from quadsmc import _output
from quadsmc import distributed as qd
from quadsmc import distributed_cli

distributed = pytest.importorskip("distributed")
pq = pytest.importorskip("pyarrow.parquet")

# Some runs diverge (error-bound) and some complete: both kinds of row.
VARY = ["mass=±20%", "disturbance_scale=0..500", "initial_position=±0.3"]
ARGS = dict(runs=20, vary=VARY, seed=5, duration=1.0)
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="module")
def local():
    """The local batch every campaign here must reproduce."""
    return quadsmc.montecarlo("paper", threads=1, **ARGS)


@pytest.fixture(scope="module")
def cluster():
    """Two single-thread worker processes, each with a nanny that restarts it."""
    logging.getLogger("distributed").setLevel(logging.CRITICAL)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0", silence_logs=logging.CRITICAL) as c:
        with distributed.Client(c) as client:
            yield client


@pytest.fixture(scope="module")
def inproc():
    """One worker thread in this process: the fastest cluster to start."""
    logging.getLogger("distributed").setLevel(logging.CRITICAL)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1,
                            dashboard_address=":0") as client:
        yield client


def assert_same_rows(got: dict, want: dict) -> None:
    """Same columns in the same order, same dtypes, same values bit for bit."""
    assert list(got) == list(want)
    for key in want:
        if key == "summary":
            continue
        assert got[key].dtype == want[key].dtype, key
        if want[key].dtype == np.float64:
            np.testing.assert_array_equal(got[key].view(np.int64), want[key].view(np.int64), err_msg=key)
        else:
            np.testing.assert_array_equal(got[key], want[key], err_msg=key)


def no_submit(client, monkeypatch):
    """Makes any task submission fail the test."""
    def refuse(*args, **kwargs):
        raise AssertionError("a task was submitted")
    monkeypatch.setattr(client, "submit", refuse)


def nothing_flies(client, monkeypatch):
    """Makes any run, here (the probe) or on a worker, fail the test."""
    def refuse(*args, **kwargs):
        raise AssertionError("a run was flown")
    monkeypatch.setattr(qd, "_probe", refuse)
    no_submit(client, monkeypatch)


def test_the_local_batch_has_both_kinds_of_row(local):
    assert 0 < local["summary"]["diverged"] < 20


@pytest.mark.parametrize("which", ["inproc", "cluster"])
@pytest.mark.parametrize("chunk", [1, 7, None])
def test_rows_are_the_local_batch_bit_for_bit(request, local, which, chunk):
    client = request.getfixturevalue(which)
    got = quadsmc.montecarlo("paper", client=client, chunk=chunk, **ARGS)
    assert_same_rows(got, local)
    assert got["summary"] == local["summary"]


def test_a_scenario_file_flies_on_workers_without_the_file(inproc):
    path = os.path.join(REPO, "scenarios", "paper-wind.toml")
    want = quadsmc.montecarlo(path, runs=6, vary="mass=±10%", seed=2, threads=1, duration=0.5)
    got = quadsmc.montecarlo(path, runs=6, vary="mass=±10%", seed=2, duration=0.5, client=inproc, chunk=4)
    assert_same_rows(got, want)
    assert got["summary"] == want["summary"]


def test_default_chunk_rule():
    # 2 000 runs of 10 ms on 2 threads: 8 chunks per thread.
    assert qd.default_chunk(2000, 2, 0.01) == 125
    # Many threads, quick runs: each task still flies at least 0.2 s.
    assert qd.default_chunk(1000, 64, 1e-3) == 200
    # A huge campaign: a chunk flies at most a minute.
    assert qd.default_chunk(10**9, 1, 0.01) == 6000
    # Never more than the campaign, never less than 1; no thread counts as one.
    assert qd.default_chunk(3, 2, 1e-4) == 3
    assert qd.default_chunk(10, 0, 10.0) == 2


def test_at_most_a_window_of_chunks_is_out(inproc, local, monkeypatch):
    monkeypatch.setattr(qd, "WINDOW_PER_THREAD", 2)  # one thread: a window of 2
    submitted, taken, outstanding = [0], [0], []
    real_submit, real_take = inproc.submit, qd._Rows.take

    def submit(*args, **kwargs):
        submitted[0] += 1
        outstanding.append(submitted[0] - taken[0])
        return real_submit(*args, **kwargs)

    def take(self, columns):
        taken[0] += 1
        real_take(self, columns)

    monkeypatch.setattr(inproc, "submit", submit)
    monkeypatch.setattr(qd._Rows, "take", take)
    got = quadsmc.montecarlo("paper", client=inproc, chunk=1, **ARGS)
    assert submitted[0] == 20
    assert max(outstanding) == 2
    assert_same_rows(got, local)


def test_a_killed_worker_costs_only_its_chunk(cluster, monkeypatch):
    args = dict(runs=600, vary="mass=±20%", seed=9, duration=5.0)
    want = quadsmc.montecarlo("paper", threads=2, **args)
    before = cluster.run(os.getpid)
    first_taken, finished, killed = threading.Event(), threading.Event(), {}
    real_take = qd._Rows.take

    def take(self, columns):
        real_take(self, columns)
        first_taken.set()

    def kill_a_busy_worker():
        """Once a chunk is gathered, SIGKILL a worker flying another one."""
        first_taken.wait()
        while not finished.is_set():
            busy = [w for w, keys in cluster.processing().items()
                    if any("quadsmc-chunk" in str(k) for k in keys)]
            if busy:
                os.kill(before[busy[0]], signal.SIGKILL)
                killed["worker"] = busy[0]
                return
            time.sleep(0.01)

    monkeypatch.setattr(qd._Rows, "take", take)
    killer = threading.Thread(target=kill_a_busy_worker)
    killer.start()
    try:
        got = quadsmc.montecarlo("paper", client=cluster, chunk=2, **args)
    finally:
        finished.set()
        first_taken.set()
        killer.join()
    assert "worker" in killed, "no worker was killed during the campaign"
    np.testing.assert_array_equal(got["run"], np.arange(600))
    assert_same_rows(got, want)
    assert got["summary"] == want["summary"]
    cluster.wait_for_workers(2, timeout=60)
    assert set(cluster.run(os.getpid).values()) != set(before.values())


def _interrupt_after(seconds: float) -> threading.Timer:
    """Sends this process SIGINT (what Ctrl-C does) after `seconds`."""
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def _quadsmc_tasks(client) -> list:
    """The campaign's tasks the scheduler still knows."""
    return client.run_on_scheduler(lambda dask_scheduler: [k for k in dask_scheduler.tasks
                                                           if "quadsmc-chunk" in str(k)])


def _wait_until_no_task(client) -> list:
    deadline = time.monotonic() + 5
    while _quadsmc_tasks(client) and time.monotonic() < deadline:
        time.sleep(0.05)
    return _quadsmc_tasks(client)


LONG = dict(runs=2000, vary="mass=±10%", seed=3, duration=2.0)


def test_ctrl_c_cancels_and_hands_back_the_runs_gathered(inproc):
    timer = _interrupt_after(0.5)
    start = time.perf_counter()
    with pytest.raises(quadsmc.Interrupted) as caught:
        quadsmc.montecarlo("paper", client=inproc, chunk=10, **LONG)
    elapsed = time.perf_counter() - start
    timer.join()
    print(f"campaign: Interrupted {elapsed - 0.5:.3f} s after SIGINT")
    assert elapsed < 0.5 + 0.5, f"the campaign went on for {elapsed:.2f} s"
    result = caught.value.result
    assert isinstance(result, quadsmc.Batch)
    n = len(result["run"])
    assert 0 < n < 2000 and n % 10 == 0
    summary = result["summary"]
    assert summary["interrupted"] is True
    assert (summary["runs"], summary["requested"]) == (n, 2000)
    assert str(caught.value) == f"interrupted: {n} of 2000 runs flown"
    assert _wait_until_no_task(inproc) == []
    want = quadsmc.montecarlo("paper", threads=2, **{**LONG, "runs": n})
    assert_same_rows(result, want)
    assert {k: v for k, v in summary.items() if k not in ("requested", "runs", "interrupted")} == \
        {k: v for k, v in want["summary"].items() if k not in ("requested", "runs", "interrupted")}


def _interrupt_the_probe(client, monkeypatch) -> None:
    """Run 0, flown here first, comes back empty as after Ctrl-C; no task
    may be sent."""
    real = qd._probe

    def interrupted_probe(spec):
        columns, seconds = real(spec)
        return {name: v[:0] for name, v in columns.items()}, seconds

    monkeypatch.setattr(qd, "_probe", interrupted_probe)
    no_submit(client, monkeypatch)


def _parquet_columns(table) -> dict:
    """A Parquet table's columns as the local batch's numpy arrays."""
    return {name: np.asarray(table.column(name).to_pylist() if name in ("status", "divergence_reason")
                             else table.column(name).to_numpy()) for name in table.column_names}


def test_ctrl_c_before_the_first_run_gives_no_row(inproc, local, monkeypatch):
    _interrupt_the_probe(inproc, monkeypatch)
    with pytest.raises(quadsmc.Interrupted, match="interrupted: 0 of 20 runs flown") as caught:
        quadsmc.montecarlo("paper", client=inproc, **ARGS)
    result = caught.value.result
    assert list(result) == list(local)
    assert all(len(result[k]) == 0 for k in result if k != "summary")
    assert result["run"].dtype == np.int64 and result["mass"].dtype == np.float64
    assert (result["summary"]["runs"], result["summary"]["interrupted"]) == (0, True)


def test_ctrl_c_keeps_the_rows_gathered_in_the_output_file(inproc, tmp_path):
    # As `quadsmc montecarlo --out` keeps its finished runs: the file holds
    # runs 0..n-1, whole (a readable Parquet file, its footer written), the
    # local batch's rows bit for bit; no temporary file is left.
    path = tmp_path / "rows.parquet"
    timer = _interrupt_after(0.5)
    with pytest.raises(quadsmc.Interrupted) as caught:
        quadsmc.montecarlo("paper", client=inproc, chunk=10, out=path, **LONG)
    timer.join()
    result = caught.value.result
    n = result["summary"]["runs"]
    assert result == {"summary": result["summary"], "out": os.fspath(path)}
    assert result["summary"]["interrupted"] is True and 0 < n < 2000
    assert os.listdir(tmp_path) == ["rows.parquet"]
    want = quadsmc.montecarlo("paper", threads=2, **{**LONG, "runs": n})
    assert_same_rows({**_parquet_columns(pq.read_table(path)), "summary": None}, want)
    assert _wait_until_no_task(inproc) == []


def test_ctrl_c_before_the_first_row_writes_no_file(inproc, tmp_path, monkeypatch):
    _interrupt_the_probe(inproc, monkeypatch)
    with pytest.raises(quadsmc.Interrupted, match="interrupted: 0 of 20 runs flown") as caught:
        quadsmc.montecarlo("paper", client=inproc, out=tmp_path / "rows.csv", **ARGS)
    assert caught.value.result["out"] is None
    assert os.listdir(tmp_path) == []


def test_parquet_one_row_group_per_chunk(cluster, local, tmp_path):
    path = tmp_path / "rows.parquet"
    got = quadsmc.montecarlo("paper", client=cluster, chunk=7, out=path, **ARGS)
    assert got == {"summary": local["summary"], "out": os.fspath(path)}
    assert os.listdir(tmp_path) == ["rows.parquet"]
    f = pq.ParquetFile(path)
    assert [f.metadata.row_group(i).num_rows for i in range(f.num_row_groups)] == [7, 7, 6]
    assert_same_rows({**_parquet_columns(f.read()), "summary": None}, local)


def _csv_number(field: str) -> float:
    return math.nan if field == "" else float(field)


def test_csv_in_run_order_numbers_exact(inproc, local, tmp_path):
    path = tmp_path / "rows.csv"
    got = quadsmc.montecarlo("paper", client=inproc, chunk=3, out=os.fspath(path), **ARGS)
    assert got == {"summary": local["summary"], "out": os.fspath(path)}
    assert os.listdir(tmp_path) == ["rows.csv"]
    with open(path, newline="", encoding="utf-8") as f:
        assert "\r" not in f.read()
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    names = [k for k in local if k != "summary"]
    assert rows[0] == names and len(rows) == 21
    columns = dict(zip(names, zip(*rows[1:])))
    for name in names:
        want = local[name]
        if want.dtype.kind == "U":
            assert list(columns[name]) == list(want), name
            continue
        assert not any("e" in x or x in ("nan", "NaN") for x in columns[name]), name
        back = np.array([_csv_number(x) for x in columns[name]], dtype=want.dtype)
        np.testing.assert_array_equal(back.view(np.int64), want.view(np.int64), err_msg=name)


@pytest.mark.skipif(not os.path.exists(os.path.join(REPO, "target", "release", "quadsmc")),
                    reason="no release build of the quadsmc CLI")
def test_csv_has_the_bytes_of_the_cli_montecarlo_csv(inproc, tmp_path):
    cli = os.path.join(REPO, "target", "release", "quadsmc")
    subprocess.run([cli, "montecarlo", "paper", "--runs", "20", "--vary", ",".join(VARY), "--seed", "5",
                    "--duration", "1.0", "--threads", "1", "--out", os.fspath(tmp_path / "cli")],
                   capture_output=True, check=False, timeout=60)
    ours = tmp_path / "rows.csv"
    quadsmc.montecarlo("paper", client=inproc, chunk=6, out=ours, **ARGS)
    assert ours.read_bytes() == (tmp_path / "cli" / "montecarlo.csv").read_bytes()


def test_a_failing_chunk_removes_the_temporary_file(inproc, tmp_path, monkeypatch):
    real = qd._fly_chunk

    def fail_late(spec, start, size):
        if start == 7:
            raise quadsmc.QuadsmcError(f"chunk {start} failed")
        return real(spec, start, size)

    monkeypatch.setattr(qd, "_fly_chunk", fail_late)
    with pytest.raises(quadsmc.QuadsmcError, match="chunk 7 failed"):
        quadsmc.montecarlo("paper", client=inproc, chunk=7, out=tmp_path / "rows.csv", **ARGS)
    assert os.listdir(tmp_path) == []


SHORT = dict(runs=4, vary="mass=±20%", seed=1, duration=0.5)


@pytest.fixture(scope="module")
def short_csv(inproc, tmp_path_factory):
    """The bytes of the SHORT campaign's CSV, written to a new file."""
    path = tmp_path_factory.mktemp("short") / "rows.csv"
    quadsmc.montecarlo("paper", client=inproc, out=path, **SHORT)
    return path.read_bytes()


def test_an_existing_out_is_refused_without_force(inproc, tmp_path, monkeypatch):
    # Before the probe flies or a task goes out; the file is left as it was.
    path = tmp_path / "keep.csv"
    path.write_text("keep me\n")
    nothing_flies(inproc, monkeypatch)
    with pytest.raises(quadsmc.InputError, match=r"^out = '.*keep.csv': exists; pass force=True to replace it$"):
        quadsmc.montecarlo("paper", client=inproc, out=path, **SHORT)
    assert path.read_text() == "keep me\n"
    assert os.listdir(tmp_path) == ["keep.csv"]


def test_force_replaces_an_existing_out(inproc, short_csv, tmp_path):
    path = tmp_path / "keep.csv"
    path.write_text("old\n")
    got = quadsmc.montecarlo("paper", client=inproc, out=path, force=True, **SHORT)
    assert got["out"] == os.fspath(path)
    assert path.read_bytes() == short_csv
    assert os.listdir(tmp_path) == ["keep.csv"]


def test_a_symlinked_out_replaces_its_target_and_stays_a_link(inproc, short_csv, tmp_path):
    # The temporary file goes beside the target, in another directory than
    # the link's, and is renamed onto the target; a dangling link (nothing
    # to replace, so no force needed) gets its target made the same way.
    data = tmp_path / "data"
    data.mkdir()
    (data / "rows.csv").write_text("old\n")
    links = tmp_path / "links"
    links.mkdir()
    (links / "rows.csv").symlink_to(data / "rows.csv")
    (links / "new.csv").symlink_to("../data/new.csv")
    quadsmc.montecarlo("paper", client=inproc, out=links / "rows.csv", force=True, **SHORT)
    quadsmc.montecarlo("paper", client=inproc, out=links / "new.csv", **SHORT)
    assert os.readlink(links / "rows.csv") == os.fspath(data / "rows.csv")
    assert os.readlink(links / "new.csv") == "../data/new.csv"
    assert (data / "rows.csv").read_bytes() == (data / "new.csv").read_bytes() == short_csv
    assert sorted(os.listdir(data)) == ["new.csv", "rows.csv"]
    assert sorted(os.listdir(links)) == ["new.csv", "rows.csv"]


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="POSIX FIFOs")
def test_a_fifo_out_is_written_in_place(inproc, short_csv, tmp_path):
    fifo = tmp_path / "rows.csv"
    os.mkfifo(fifo)
    read = {}

    def reader() -> None:
        with open(fifo, "rb") as f:
            read["bytes"] = f.read()

    thread = threading.Thread(target=reader, daemon=True)
    thread.start()
    got = quadsmc.montecarlo("paper", client=inproc, out=fifo, force=True, **SHORT)
    thread.join(timeout=30)
    assert got["out"] == os.fspath(fifo)
    assert read["bytes"] == short_csv
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert os.listdir(tmp_path) == ["rows.csv"]


def test_dev_null_out_stays_a_character_device(inproc, tmp_path):
    # Through a link, for the .csv suffix; and the shared writer on the path itself.
    link = tmp_path / "null.csv"
    link.symlink_to(os.devnull)
    with pytest.raises(quadsmc.InputError, match=r"exists; pass force=True"):
        quadsmc.montecarlo("paper", client=inproc, out=link, **SHORT)
    quadsmc.montecarlo("paper", client=inproc, out=link, force=True, **SHORT)
    _output.check(os.devnull, True)
    output = _output.Output(os.devnull)
    output.file.write("rows\n")
    output.commit()
    assert os.path.islink(link) and os.readlink(link) == os.devnull
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)
    assert os.listdir(tmp_path) == ["null.csv"]


def test_a_directory_out_is_refused(inproc, tmp_path, monkeypatch):
    nothing_flies(inproc, monkeypatch)
    (tmp_path / "rows.csv").mkdir()
    (tmp_path / "link.parquet").symlink_to(tmp_path / "rows.csv")
    for name in ("rows.csv", "link.parquet"):
        path = tmp_path / name
        with pytest.raises(quadsmc.InputError, match=rf"^out = '{re.escape(os.fspath(path))}': is a directory"):
            quadsmc.montecarlo("paper", client=inproc, out=path, force=True, **SHORT)


@pytest.mark.skipif(not glob.glob("/dev/loop[0-9]*"), reason="no block device to point at")
def test_a_block_device_out_is_refused(tmp_path):
    # The check only: nothing is ever opened.
    link = tmp_path / "disk.csv"
    link.symlink_to(sorted(glob.glob("/dev/loop[0-9]*"))[-1])
    with pytest.raises(quadsmc.InputError, match=r"is a block device"):
        qd._check_out(link, True, "force=True")


def test_a_campaign_flies_the_scenarios_controller(inproc, asmc_toml):
    got = quadsmc.montecarlo(asmc_toml, client=inproc, runs=2, duration=0.2)
    assert got["summary"]["controller"] == "asmc"
    assert got["summary"] == quadsmc.montecarlo(asmc_toml, runs=2, duration=0.2, threads=1)["summary"]


@pytest.mark.parametrize("runs, message", [
    (0, r"runs = 0: must be in 1..=9223372036854775807"),
    (-3, r"runs = -3: must be in 1..=9223372036854775807"),
    (2**70, r"runs = 1180591620717411303424: must be in 1..=9223372036854775807"),
    (2.5, r"runs: 2.5 is not an integer"),
    (2_000_000, r"runs = 2000000: more than the 1000000 rows .* give out="),
])
def test_bad_runs_are_refused_before_any_task(inproc, monkeypatch, runs, message):
    no_submit(inproc, monkeypatch)
    with pytest.raises(quadsmc.InputError, match=message):
        qd.campaign(inproc, "paper", False, runs=runs, duration=1.0)


@pytest.mark.parametrize("change, message", [
    (dict(chunk=0), r"chunk = 0: must be at least 1"),
    (dict(chunk="x"), r"chunk: 'x' is not an integer"),
    (dict(chunk=True), r"chunk: True is not an integer"),
    (dict(out="rows.txt"), r"out = 'rows.txt': must end in .parquet or .csv"),
    (dict(out="/proc/quadsmc-none/rows.csv"),
     r"out = '/proc/quadsmc-none/rows.csv': cannot make the directory '/proc/quadsmc-none'"),
    (dict(progress="yes"), r"progress: 'yes' is not a bool"),
    (dict(out=3), r"out: 3 is not a path"),
])
def test_bad_arguments_are_refused_before_any_task(inproc, monkeypatch, change, message):
    no_submit(inproc, monkeypatch)
    with pytest.raises(quadsmc.InputError, match=message):
        quadsmc.montecarlo("paper", client=inproc, **{**ARGS, **change})


def test_a_bad_client_is_named():
    with pytest.raises(quadsmc.InputError, match=r"client: 'not a client' is not a dask.distributed.Client"):
        quadsmc.montecarlo("paper", client="not a client", **ARGS)


def test_a_bad_scenario_is_refused_before_any_task(inproc, monkeypatch):
    no_submit(inproc, monkeypatch)
    with pytest.raises(quadsmc.ScenarioError, match=r"variation `mass=±x%`"):
        quadsmc.montecarlo("paper", client=inproc, runs=4, vary="mass=±x%")
    with pytest.raises(quadsmc.InputError, match="controller|pid"):
        quadsmc.montecarlo("paper", client=inproc, runs=4, controller="pid")


def test_without_dask_the_message_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ImportError, match=r'pip install "quadsmc\[dask\]"') as caught:
        quadsmc.montecarlo("paper", client=object(), **ARGS)
    assert isinstance(caught.value, quadsmc.QuadsmcError)


def test_importing_quadsmc_does_not_import_dask():
    code = "import sys, quadsmc, quadsmc.distributed; print('distributed' in sys.modules, 'dask' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_progress_bar_and_its_absence(inproc, local, capsys, monkeypatch):
    got = quadsmc.montecarlo("paper", client=inproc, chunk=5, progress=True, **ARGS)
    assert "quadsmc campaign" in capsys.readouterr().err
    assert_same_rows(got, local)
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    with pytest.warns(UserWarning, match="needs tqdm"):
        got = quadsmc.montecarlo("paper", client=inproc, chunk=5, progress=True, **ARGS)
    assert_same_rows(got, local)


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "quadsmc.distributed", *args],
                          capture_output=True, text=True, timeout=120)


def test_cli_on_a_local_cluster(tmp_path):
    want = quadsmc.montecarlo("paper", runs=4, vary="mass=±20%", seed=1, duration=0.5, threads=1)
    out = tmp_path / "rows.csv"
    done = _cli("--local", "1", "paper", "--runs", "4", "--vary", "mass=±20%", "--seed", "1",
                "--duration", "0.5", "--chunk", "3", "--out", os.fspath(out), "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == want["summary"]
    with open(out, newline="", encoding="utf-8") as f:
        assert [int(r["run"]) for r in csv.DictReader(f)] == [0, 1, 2, 3]


@pytest.mark.skipif(not os.path.exists(os.path.join(REPO, "target", "release", "quadsmc")),
                    reason="no release build of the quadsmc CLI")
def test_cli_prints_the_table_of_quadsmc_montecarlo(local):
    args = ["paper", "--runs", "20", "--vary", ",".join(VARY), "--seed", "5", "--duration", "1.0"]
    done = _cli("--local", "1", *args)
    assert done.returncode == 1, done.stderr  # some runs diverge, as for quadsmc montecarlo
    rust = subprocess.run([os.path.join(REPO, "target", "release", "quadsmc"), "montecarlo", *args],
                          capture_output=True, text=True, check=False, timeout=60)
    assert rust.returncode == 1, rust.stderr
    # The CLI's table, then its timing line.
    assert rust.stdout.startswith(done.stdout)
    assert re.match(r"20 runs in ", rust.stdout[len(done.stdout):])
    assert done.stdout == quadsmc._quadsmc._summary_table(local["summary"])


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals")
@pytest.mark.parametrize("sigint", [signal.SIG_DFL, signal.SIG_IGN], ids=["default", "ignored"])
def test_cli_sigterm_stops_the_campaign_as_ctrl_c_does(tmp_path, sigint):
    # A batch scheduler's SIGTERM at a job's time limit, once the first
    # chunk is in (the progress bar past 0; one single-thread worker flies
    # the chunks in order): the runs flown said, the cluster shut down,
    # exit 143 (128 + SIGTERM), no traceback, the rows gathered in `out`;
    # also with SIGINT ignored, as in a shell's background job.
    out = tmp_path / "rows.csv"
    child = subprocess.Popen([sys.executable, "-m", "quadsmc.distributed", "--local", "1", "paper",
                              "--runs", "100000", "--duration", "1", "--progress", "--out", os.fspath(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, sigint))
    seen = bytearray()

    def read_stderr() -> None:
        while chunk := child.stderr.read1(4096):
            seen.extend(chunk)

    reader = threading.Thread(target=read_stderr, daemon=True)
    reader.start()
    progressed = re.compile(rb"\| *[1-9][0-9]*/100000 ")
    deadline = time.monotonic() + 60.0
    while not progressed.search(seen) and child.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert progressed.search(seen), seen.decode()
    child.send_signal(signal.SIGTERM)
    child.wait(timeout=120)
    reader.join(timeout=10)
    stderr = seen.decode()
    assert child.returncode == 143, stderr
    assert "Traceback" not in stderr
    flown = re.search(r"quadsmc.distributed: interrupted: (\d+) of 100000 runs flown", stderr)
    assert flown, stderr
    n = int(flown.group(1))
    assert 0 < n < 100000
    assert f"; their rows written to {out}" in stderr
    assert list(tmp_path.iterdir()) == [out]
    with open(out, newline="", encoding="utf-8") as f:
        assert [int(r["run"]) for r in csv.DictReader(f)] == list(range(n))


MOST = quadsmc._quadsmc._max_threads()


@pytest.mark.parametrize("args, message", [
    (["--local", "1", "paper", "--runs", "0"], "argument --runs: 0 must be in 1..=9223372036854775807"),
    (["--local", "1", "paper", "--runs", "99999999999999999999"],
     "argument --runs: 99999999999999999999 must be in 1..=9223372036854775807"),
    (["--local", "0", "paper"], f"argument --local: 0 must be in 1..={MOST}, the worker processes"),
    (["--local", "1000", "paper"],
     f"argument --local: 1000 must be in 1..={MOST}, the worker processes this machine runs at once"),
    (["--local", "1", "paper", "--seed", "-1"], "argument --seed: -1 must be in 0..=18446744073709551615"),
    (["--local", "1", "paper", "--seed", str(2**64)], f"argument --seed: {2**64} must be in 0..=18446744073709551615"),
    (["--local", "1", "paper", "--timeout", "0"], "argument --timeout: 0 must be a positive number of seconds"),
    (["--local", "1", "paper", "--runs", "2000000"], "runs = 2000000: more than the 1000000 rows"),
    (["paper", "--runs", "2"], "one of the arguments --scheduler --local is required"),
    (["--scheduler", "nowhere", "paper"], "--scheduler 'nowhere': cannot connect"),
    (["--local", "1", "paper", "--vary", "mass=±x%"], "variation `mass=±x%`"),
    (["--local", "1", "paper", "--out", "rows.txt"], "out = 'rows.txt': must end in .parquet or .csv"),
])
def test_cli_bad_arguments_exit_2_naming_them(args, message):
    # One line, no traceback, before any cluster starts.
    done = _cli(*args)
    assert done.returncode == 2
    assert message in done.stderr
    assert "Traceback" not in done.stderr
    assert len(done.stderr.splitlines()) == 1, done.stderr


def test_cli_an_unreachable_scheduler_fails_within_the_timeout():
    start = time.monotonic()
    done = _cli("--scheduler", "tcp://127.0.0.1:1", "paper")
    elapsed = time.monotonic() - start
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert done.stderr.startswith("quadsmc.distributed: --scheduler 'tcp://127.0.0.1:1': cannot connect")
    assert f"--timeout {distributed_cli.TIMEOUT_S:g} s" in done.stderr
    assert elapsed < distributed_cli.TIMEOUT_S + 10, elapsed


def test_cli_refuses_an_existing_out_unless_force(tmp_path):
    out = tmp_path / "keep.csv"
    out.write_text("keep me\n")
    args = ["--local", "1", "paper", "--runs", "2", "--duration", "0.2", "--out", os.fspath(out)]
    done = _cli(*args)
    assert done.returncode == 2
    assert done.stderr == f"quadsmc.distributed: out = {os.fspath(out)!r}: exists; pass --force to replace it\n"
    assert out.read_text() == "keep me\n"
    done = _cli(*args, "--force")
    assert done.returncode == 0, done.stderr
    with open(out, newline="", encoding="utf-8") as f:
        assert [int(r["run"]) for r in csv.DictReader(f)] == [0, 1]
    assert os.listdir(tmp_path) == ["keep.csv"]


def test_cli_flies_the_scenarios_controller(asmc_toml):
    done = _cli("--local", "1", os.fspath(asmc_toml), "--runs", "2", "--duration", "0.2", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["controller"] == "asmc"


def test_a_tuning_study_on_dask_is_the_local_study(inproc):
    """Issue 32: a study's trials, objective values and best gains do not
    depend on whether its Monte Carlo batches ran on Dask."""
    pytest.importorskip("optuna")
    from quadsmc.tune import tune

    tiny = dict(trials=3, seed=5, runs=2, duration=6.0, scenarios=("x500-step",))
    here = tune("asmc", "x500", threads=1, **tiny)
    there = tune("asmc", "x500", client=inproc, **tiny)
    assert there.gains == here.gains and there.best == here.best and there.rule == here.rule
