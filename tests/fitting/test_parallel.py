"""Jobs run serially or on Dask, each with one BLAS thread (threadpoolctl): in the job and in its least squares."""

import os
import tempfile

import numpy as np
import pytest

from easement.alignment import HorizontalAlignment
from easement.alignment.chain import ArcSegment, LineSegment
from easement.fitting.parallel import blas_threads, one_blas_thread, run_all

pytest.importorskip("threadpoolctl")


def _points():
    road = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [LineSegment(100.0), ArcSegment(400.0, 80.0)])
    return road.point(np.linspace(0.0, road.length, 120))


def _fit_and_watch(points):
    """The least squares of a line and an arc through ``points``: the BLAS thread counts seen in each of its calls
    of ``scipy.optimize.least_squares`` and in the job."""
    import scipy.optimize

    from easement.fitting.parallel import blas_threads
    from easement.fitting.segment import Piece
    from easement.fitting.solve import FitSettings, initial, solve

    layout, x0, base, normal = initial([Piece("line", 0.0, 100.0, 0.0, 0.0), Piece("arc", 100.0, 180.0, 0.0024, 0.0024)],
                                       "clothoid", points[0], 0.0)
    seen, real = [], scipy.optimize.least_squares
    scipy.optimize.least_squares = lambda *a, **k: seen.append(blas_threads()) or real(*a, **k)
    try:
        chain = solve(layout, x0, base, normal, points, np.hypot(*(points - points[0]).T), 0.001, FitSettings())
    finally:
        scipy.optimize.least_squares = real
    assert abs(1.0 / chain.x[-1] - 400.0) < 1e-3
    return seen, blas_threads()


def test_one_blas_thread_limits_every_blas_and_restores_the_counts():
    before = blas_threads()
    assert before, "numpy and scipy load an OpenBLAS each"
    with one_blas_thread():
        assert blas_threads() == [1] * len(before)
    assert blas_threads() == before


def test_serial_jobs_and_their_least_squares_run_on_one_blas_thread():
    before = blas_threads()
    (seen, during), = run_all(_fit_and_watch, [_points()], scheduler="serial")
    assert seen and all(counts == [1] * len(counts) for counts in seen)
    assert during == [1] * len(during) and blas_threads() == before


@pytest.mark.slow
def test_dask_workers_run_one_blas_thread():
    pytest.importorskip("dask.distributed")
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        results = run_all(_fit_and_watch, [_points(), _points()[::2]], scheduler=cluster.scheduler_address)
    for seen, during in results:
        assert seen and all(counts == [1] * len(counts) for counts in seen)
        assert during == [1] * len(during) and len(during) >= 2  # numpy's OpenBLAS and scipy's


@pytest.mark.slow
def test_the_local_cluster_does_not_need_the_dashboards_usual_port():
    """``scheduler=None`` starts a LocalCluster whose dashboard takes a free port (with 8787 held by another
    program, Dask used to warn ("Port 8787 is already in use"), which the test settings (and a strict user's)
    turn into an error), and large jobs go to it without Dask's warning about a large task graph."""
    pytest.importorskip("dask.distributed")
    import socket

    holder = socket.socket()
    try:
        holder.bind(("", 8787))
        holder.listen()
    except OSError:
        pass  # somebody else holds it already: the same situation
    try:
        # 16 MiB of points per job: sent as data, not in the task graph (Dask warned "Sending large graph")
        results = run_all(np.sum, [np.full(2_000_000, 1.0), np.full(2_000_000, 2.0)], scheduler=None)
    finally:
        holder.close()
    assert results == [2e6, 4e6]


def _step(value, add):
    """A task that takes another's result: ``value + add``, refused for a negative ``add`` (after ``-add`` s)."""
    import time

    if add < 0:
        time.sleep(-add)
        raise ValueError(f"add = {add}")
    return value + add


def _chains(run):
    """Two chains of three steps each and one more step taking both ends: [3, 30, 33]."""
    a = b = None
    for k in range(3):
        a = run.submit(_step, 0 if a is None else a, 1, what="a")
        b = run.submit(_step, 0 if b is None else b, 10, what="b")
    return [a, b, run.submit(_step, a, 30, what="ends")]


def test_a_serial_session_runs_tasks_on_their_inputs_in_order():
    from easement.fitting.parallel import session

    seen = []
    with session("serial") as run:
        handles = _chains(run)
        assert not seen  # nothing runs before it is gathered
        assert run.gather(handles, lambda done, total, what: seen.append((done, total, what))) == [3, 30, 33]
    assert seen == [(k, 7, "ab"[k % 2] if k < 6 else "ends") for k in range(7)] + [(7, 7, "ends")]


@pytest.mark.slow
def test_a_cluster_session_gives_the_serial_results_and_the_serial_error():
    """The same tasks on two workers: the same results; and with two failing tasks, the error of the first one
    submitted, though it fails last (it sleeps 2 s first), as the serial session raises it; a task taking a failed
    task's result fails with it."""
    pytest.importorskip("dask.distributed")
    from dask.distributed import LocalCluster

    from easement.fitting.parallel import session

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        seen = []
        with session(cluster.scheduler_address) as run:
            handles = _chains(run)
            assert run.gather(handles, lambda done, total, what: seen.append(done)) == [3, 30, 33]
        assert seen == list(range(8))
        for where in ("serial", cluster.scheduler_address):
            with session(where) as run:
                ok = run.submit(_step, 1, 1)
                late = run.submit(_step, 1, -2.0)
                early = run.submit(_step, 1, -0.01)
                after = run.submit(_step, early, 1)
                with pytest.raises(ValueError, match=r"add = -2\.0"):
                    run.gather([ok, late, early, after])


@pytest.mark.slow
def test_a_failed_task_on_the_local_cluster_leaves_stderr_to_the_caller():
    """The LocalCluster's workers do not log a failed task ("Compute Failed" and its traceback, on the stderr they
    share with the command): the error is raised on the caller's side, and the command line prints it as one line."""
    pytest.importorskip("dask.distributed")
    import subprocess
    import sys

    script = ("import math\nfrom easement.fitting.parallel import run_all\nif __name__ == '__main__':\n"
              "    try:\n        run_all(math.sqrt, [-1.0, -2.0], scheduler=None)\n"
              "    except ValueError as error:\n        print('raised:', error)\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0 and done.stdout == "raised: math domain error\n"
    assert "Compute Failed" not in done.stderr and "Traceback" not in done.stderr, done.stderr


@pytest.mark.slow
def test_a_script_without_a_main_guard_is_told_why_the_local_cluster_did_not_start():
    """Dask's worker processes start by importing the caller's ``__main__`` afresh: a script that fits at its top
    level starts a cluster in each of them, which fails ("Nanny failed to start"); the caller is told what to do."""
    pytest.importorskip("dask.distributed")
    import subprocess
    import sys

    script = "import math\nfrom easement.fitting.parallel import run_all\nrun_all(math.sqrt, [1.0, 4.0], scheduler=None)\n"
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "fit_at_top_level.py")
        with open(path, "w") as file:
            file.write(script)
        done = subprocess.run([sys.executable, path], capture_output=True, text=True, timeout=600)
    last = done.stderr.strip().splitlines()[-1]
    assert done.returncode == 1
    assert last.startswith("easement.errors.EasementError: a local Dask cluster did not start")
    assert "if __name__ == '__main__':" in last and "scheduler='serial'" in last
