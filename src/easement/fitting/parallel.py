r"""Running fits serially or on a Dask cluster: tasks that may take each other's results.

A :func:`session` takes tasks — a picklable module-level function and its
arguments, some of them the handles of earlier tasks — and runs them when
:meth:`Serial.gather` (or :meth:`Cluster.gather`) asks for their results.
``scheduler``:

* ``"serial"``: in this process, one after the other in the order they were
  submitted;
* ``None`` (the default): a ``dask.distributed.LocalCluster`` with one
  single-threaded worker process per CPU of this machine, if Dask is installed
  (the extra ``scale``) and there are at least two tasks to run; otherwise serially;
* ``"tcp://HOST:PORT"`` (or any address ``dask.distributed.Client`` takes):
  that running cluster; Dask must be installed.

On a cluster a task starts as soon as the tasks it takes are done, on any
worker: the windows of a long route are fitted side by side, each route's
joins follow its windows one by one, and the joins of one route run beside the
windows and joins of the others (:func:`easement.fitting.windows.fit_routes`).
:meth:`~Serial.share` sends a large argument (a route's points) to the cluster
once, as data, for all the tasks that take it.  :func:`run_all` maps one
function over jobs, in a session of its own.

Each task is a pure function of its arguments, so the results do not depend
on where they ran: the Dask path returns the serial path's numbers, and
raises the serial path's error (that of the first task, in the order of
submission, that failed).  ``progress(done, total, what)`` is called as
results arrive, ``what`` the task's own label.

Every task runs with the BLAS libraries of its process on one thread
(:func:`one_blas_thread`, through threadpoolctl, part of the extra ``scale``):
a fit's least squares takes the SVD of a tall, thin Jacobian (4,000 × 30)
every iteration, for which OpenBLAS's threads cost far more CPU than they save
(measured: 0.16 against 0.011 CPU-s a call on the 2-core machine of
docs/fitting.md), and a Dask worker runs one task per core anyway.
"""

from __future__ import annotations

import contextlib
import logging
import os
from dataclasses import dataclass

from ..errors import EasementError

__all__ = ["run_all", "session", "Serial", "Cluster", "Handle", "dask_available", "one_blas_thread", "blas_threads"]

_controllers: list = []  # the process's threadpoolctl controller, made once (it looks the libraries up: 4 ms)


def one_blas_thread():
    """A context in which every BLAS library of this process runs on one thread, their counts restored after.

    threadpoolctl (the extra ``scale``) limits them: numpy's and scipy's
    OpenBLAS, looked up once per process (scipy's is loaded first, so that the
    lookup finds it; entering the context then costs some 20 µs).  Without
    threadpoolctl the context changes nothing (the fit is the same, its SVDs
    take more CPU).
    """
    if not _controllers:
        try:
            from threadpoolctl import ThreadpoolController
        except ModuleNotFoundError:
            return contextlib.nullcontext()
        import scipy.linalg  # noqa: F401  (scipy's own OpenBLAS, loaded before the lookup)

        _controllers.append(ThreadpoolController())
    return _controllers[0].limit(limits=1, user_api="blas")


def blas_threads() -> list[int]:
    """The thread count of each BLAS library this process has loaded ([] without threadpoolctl)."""
    try:
        from threadpoolctl import threadpool_info
    except ModuleNotFoundError:
        return []
    return [int(info["num_threads"]) for info in threadpool_info() if info.get("user_api") == "blas"]


def _on_one_blas_thread(function, *args):
    """``function(*args)`` with one BLAS thread (the task a session sends: module-level, so it pickles)."""
    with one_blas_thread():
        return function(*args)


def dask_available() -> bool:
    """Whether ``dask.distributed`` can be imported."""
    try:
        import dask.distributed  # noqa: F401
    except ModuleNotFoundError:
        return False
    return True


def _client(scheduler):
    try:
        from dask.distributed import Client, LocalCluster
    except ModuleNotFoundError:
        raise EasementError(f"--scheduler {scheduler} needs dask.distributed, which is not installed: "
                            "pip install 'easement[scale]'", field="scheduler", value=scheduler) from None
    if scheduler is None:  # the dashboard on a free port: ":8787" (and None, which means it) may be taken
        # Its workers' logs stay quiet below CRITICAL: a task that fails logs "Compute Failed" and its traceback on
        # the worker, and the error is raised here anyway (the command line's one line, never a traceback).
        try:
            cluster = LocalCluster(n_workers=max(os.cpu_count() or 1, 1), threads_per_worker=1, processes=True,
                                   dashboard_address=":0", silence_logs=logging.CRITICAL)
        except RuntimeError as error:  # its worker processes start by importing the caller's __main__ afresh
            raise EasementError(f"a local Dask cluster did not start ({error}); a script that fits on one "
                                "starts its work under `if __name__ == '__main__':` (valid: that, or "
                                "scheduler='serial', or the address of a running cluster)", field="scheduler",
                                value=scheduler) from None
        return Client(cluster), cluster
    try:
        return Client(scheduler, timeout="20s"), None
    except (OSError, TimeoutError, ValueError) as error:
        raise EasementError(f"--scheduler {scheduler}: cannot reach a Dask scheduler there ({error})",
                            field="scheduler", value=scheduler) from None


@dataclass(frozen=True)
class Handle:
    """A submitted task's place in its session (an argument of later tasks, a key of :meth:`Serial.gather`)."""

    index: int


class Serial:
    """A session that runs its tasks in this process, in the order they were submitted, when they are gathered."""

    def __init__(self):
        self._tasks: list = []  # (function, args, what)
        self._values: dict = {}

    def share(self, value):
        """``value`` itself (a cluster sends it to the workers once)."""
        return value

    def submit(self, function, *args, what: str = "fitting") -> Handle:
        """Schedule ``function(*args)`` (handles among ``args`` stand for those tasks' results)."""
        self._tasks.append((function, args, what))
        return Handle(len(self._tasks) - 1)

    def gather(self, handles, progress=None) -> list:
        """The results of ``handles``, running every task not run yet, in order."""
        total = len(self._tasks)
        for k in range(len(self._values), total):
            function, args, what = self._tasks[k]
            if progress:
                progress(k, total, what)
            self._values[k] = _on_one_blas_thread(function, *(self._values[a.index] if isinstance(a, Handle) else a
                                                             for a in args))
        if progress and total:
            progress(total, total, self._tasks[-1][2])
        return [self._values[h.index] for h in handles]


class Cluster:
    """A session on a ``dask.distributed.Client``: each task is a future, started as soon as its inputs are ready."""

    def __init__(self, client):
        self._client = client
        self._futures: list = []  # in the order of submission
        self._what: dict = {}

    def share(self, value):
        """``value`` sent to the cluster once, as data (Dask warns of a task graph of more than a few MiB)."""
        future, = self._client.scatter([value], hash=False)
        return future

    def submit(self, function, *args, what: str = "fitting") -> Handle:
        """Start ``function(*args)`` once the tasks among ``args`` are done."""
        args = [self._futures[a.index] if isinstance(a, Handle) else a for a in args]
        future = self._client.submit(_on_one_blas_thread, function, *args, pure=False)
        self._what[future.key] = what
        self._futures.append(future)
        return Handle(len(self._futures) - 1)

    def gather(self, handles, progress=None) -> list:
        """The results of ``handles``, once every task has ended; the error of the first task that failed, in the
        order of submission (that of the serial session)."""
        from dask.distributed import as_completed

        total, done = len(self._futures), 0
        if progress:
            progress(0, total, self._what[self._futures[0].key] if total else "")
        for future in as_completed(self._futures):
            done += 1
            if progress:
                progress(done, total, self._what[future.key])
        for future in self._futures:
            if future.status == "error":
                future.result()  # raises the task's own exception
        return [self._futures[h.index].result() for h in handles]


@contextlib.contextmanager
def session(scheduler=None, tasks: int = 2):
    """A :class:`Serial` or :class:`Cluster` session for about ``tasks`` tasks (see the module's text)."""
    if scheduler == "serial" or (scheduler is None and (tasks < 2 or not dask_available())):
        yield Serial()
        return
    client, cluster = _client(scheduler)
    try:
        yield Cluster(client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_all(function, jobs, scheduler=None, progress=None, what: str = "fitting windows") -> list:
    """``[function(job) for job in jobs]``, serially or on Dask (see the module's text); each job is shared, so large
    ones go to the workers as data."""
    jobs = list(jobs)
    with session(scheduler, len(jobs)) as run:
        handles = [run.submit(function, run.share(job), what=what) for job in jobs]
        return run.gather(handles, progress)
