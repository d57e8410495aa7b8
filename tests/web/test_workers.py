"""The worker pool of the web server (easement.web.workers): time limit, replacement, memory bound, answers.

Each test drives a real :class:`~easement.web.workers.WorkerPool` (forked
processes) from asyncio.  References: the curve the core designs in this
process (:func:`easement.io.spec.parse_spec`), the exit status a SIGKILLed
process has on POSIX (−9), and the statuses of RFC 9110.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import gc
import json
import signal
import time
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from easement.errors import EasementError, SpecError
from easement.io.spec import parse_spec
from easement.limits import LIMITS
from easement.web import service
from easement.web.workers import JOBS, WorkerPool, error_answer, json_answer, run_job

CASE_C = service.case_specs()["c"]["spec"]


def run(coroutine):
    """Run ``coroutine`` on an event loop of its own, in a thread: the browser tests' Playwright keeps a loop
    running in the main thread, where asyncio.run() is refused."""
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        return pool.submit(asyncio.run, coroutine).result()


def test_a_design_in_a_worker_is_the_cores():
    async def go():
        pool = WorkerPool(1)
        try:
            return await pool.run("design", spec=CASE_C, samples=20, compare=False)
        finally:
            pool.close()

    answer = run(go())
    assert answer.status == 200 and answer.media_type == "application/json"
    view = json.loads(answer.body)
    curve = parse_spec(CASE_C).design()
    assert view["designs"][0]["control_points"] == curve.control_points.tolist()
    assert view["designs"][0]["length"] == curve.length()


def test_a_stuck_job_is_killed_at_the_limit_and_its_worker_replaced():
    async def go():
        pool = WorkerPool(1, replace(LIMITS, max_request_seconds=0.5))
        try:
            await pool.start()
            (first,) = pool._all
            t0 = time.monotonic()
            stuck = await pool.run("sleep", seconds=60)  # a C call (time.sleep) that would hold a thread
            waited = time.monotonic() - t0
            # The replacement answers: a job of no CPU, so that it is within the 0.5 s on a loaded machine too (a
            # fresh worker's first design took 0.04-0.12 s at load 7).
            after = await pool.run("sleep", seconds=0)
            return stuck, waited, after, first.process.exitcode, pool.replaced
        finally:
            pool.close()

    stuck, waited, after, exitcode, replaced = run(go())
    assert stuck.status == 503 and dict(stuck.headers)["retry-after"] == "1"
    assert json.loads(stuck.body)["message"].startswith("the request took longer than this server's limit of 0.5 s")
    assert 0.4 < waited < 10
    assert exitcode == -signal.SIGKILL and replaced == 1
    assert after.status == 200


def test_waiting_for_a_busy_worker_is_bounded_too():
    async def go():
        pool = WorkerPool(1, replace(LIMITS, max_request_seconds=0.5))
        try:
            await pool.run("sleep", seconds=0)
            busy = await pool._idle.get()  # the only worker, taken as a long job would take it
            t0 = time.monotonic()
            answer = await pool.run("sleep", seconds=0)
            waited = time.monotonic() - t0
            pool._idle.put_nowait(busy)
            return answer, waited, await pool.run("sleep", seconds=0)
        finally:
            pool.close()

    answer, waited, after = run(go())
    assert answer.status == 503 and 0.4 < waited < 5
    assert json.loads(answer.body)["message"] == ("the server is busy: no worker was free within its limit of "
                                                  "0.5 s; try again")
    assert after.status == 200


def test_a_worker_that_dies_is_503_and_replaced():
    async def go():
        pool = WorkerPool(1)
        try:
            await pool.run("sleep", seconds=0)
            (worker,) = pool._all
            job = asyncio.ensure_future(pool.run("sleep", seconds=30))
            await asyncio.sleep(0.3)
            worker.process.kill()  # as the kernel's out-of-memory killer would
            answer = await job
            return answer, pool.replaced, await pool.run("sleep", seconds=0)
        finally:
            pool.close()

    answer, replaced, after = run(go())
    assert answer.status == 503 and json.loads(answer.body)["message"].startswith("the worker computing this")
    assert replaced == 1 and after.status == 200


def test_a_worker_above_the_memory_bound_is_replaced_after_its_answer():
    async def go():
        pool = WorkerPool(1, max_worker_bytes=1)  # every worker is above 1 byte: each retires after one job
        try:
            # three different requests: the same one again would be answered by the cache, without a worker
            answers = [await pool.run("design", spec=CASE_C, samples=n, compare=False) for n in (2, 3, 4)]
            deadline = time.monotonic() + 60  # the last replacement runs in the background: generous, under load
            while pool.replaced < 3 and time.monotonic() < deadline:
                await asyncio.sleep(0.05)
            return answers, pool.replaced
        finally:
            pool.close()

    answers, replaced = run(go())
    assert [a.status for a in answers] == [200, 200, 200] and replaced == 3


def test_a_nesting_too_deep_to_send_is_422():
    deep = []
    for _ in range(5000):
        deep = [deep]

    async def go():
        pool = WorkerPool(1)
        try:
            return await pool.run("design", spec={"delta": deep}, samples=2, compare=False)
        finally:
            pool.close()

    answer = run(go())
    assert answer.status == 422 and "nested too deeply" in json.loads(answer.body)["message"]


@pytest.mark.parametrize("error, status, message, field, loc", [
    (SpecError("start.angle = 95 degrees is not a tangent angle", field="start.angle", value=95), 422,
     "start.angle = 95 degrees is not a tangent angle", "start.angle", ["body", "spec", "start", "angle"]),
    (SpecError("samples = 1 is out of range", field="samples"), 422, "samples = 1 is out of range", "samples",
     ["body", "samples"]),
    (SpecError("pi[2] (E 5 m, N 1 m): the radius is too large", field="pi[2].radius"), 422,
     "pi[2] (E 5 m, N 1 m): the radius is too large", "pi[2].radius", ["body", "spec", "pi", "2", "radius"]),
    (SpecError("the field is in the error, not in its words: start.angle = 95", field=None), 422,
     "the field is in the error, not in its words: start.angle = 95", None, ["body", "spec"]),
    (service.FormatUnavailable("ifc export needs ifcopenshell"), 501, "ifc export needs ifcopenshell", "format",
     ["body", "format"]),
    (OverflowError("(34, 'Numerical result out of range')"), 422,
     "the input's numbers are beyond what double precision can compute (OverflowError); give values of a real "
     "road or railway", None, ["body"]),
    (RecursionError("maximum recursion depth exceeded"), 422,
     "the input is nested too deeply; a spec holds tables of numbers, not deeper structures", None, ["body"]),
    (MemoryError(), 503, "the server ran out of memory for this request; try a smaller one", None, ["body"]),
    (KeyError("/home/secret"), 500, "internal error (KeyError); the server's log has the details", None, ["body"]),
])
def test_error_answers(error, status, message, field, loc):
    answer = error_answer(error)
    body = json.loads(answer.body)
    assert answer.status == status and body == {"detail": [{"loc": loc, "msg": message, "type": body["detail"][0]["type"]}],
                                                "message": message, "field": field}


def test_run_job_answers_bad_input_in_the_shape():
    answer = run_job("design", {"spec": {**CASE_C, "delta": -1}, "samples": 2, "compare": False}, LIMITS)
    body = json.loads(answer.body)
    assert answer.status == 422 and body["field"] == "delta"
    assert set(JOBS) >= {"design", "analysis", "alignment", "export_design", "export_route", "spec_parse",
                         "spec_text"}


def test_workers_must_be_a_positive_whole_number():
    for bad in (0, -1, 1.5, True, "2"):
        with pytest.raises(EasementError, match="workers = .* must be a whole number >= 1"):
            WorkerPool(bad)


def test_a_cancelled_request_lets_its_worker_finish_and_keeps_it():
    async def go():
        pool = WorkerPool(1, replace(LIMITS, max_request_seconds=60.0))  # the job is not stopped, even under load
        try:
            await pool.run("sleep", seconds=0)
            (worker,) = pool._all
            job = asyncio.ensure_future(pool.run("sleep", seconds=0.5))
            await asyncio.sleep(0.1)
            job.cancel()
            with pytest.raises(asyncio.CancelledError):
                await job
            answer = await pool.run("sleep", seconds=0)  # waits for the worker to finish the cancelled job
            return answer, pool.replaced, pool._all == {worker}
        finally:
            pool.close()

    answer, replaced, same = run(go())
    assert answer.status == 200 and replaced == 0 and same


# ------------------------------------------------------------------ the answer cache
def test_a_request_asked_again_is_answered_from_the_cache_without_a_worker():
    async def go():
        pool = WorkerPool(1)
        try:
            first = await pool.run("design", spec=CASE_C, samples=20, compare=False)
            computed = pool._compute

            async def no_worker(job, kwargs):  # a second computation would be a defect of the cache
                raise AssertionError(f"{job} computed again")

            pool._compute = no_worker
            again = await pool.run("design", compare=False, samples=20, spec=dict(reversed(list(CASE_C.items()))))
            pool._compute = computed
            other = await pool.run("design", spec=CASE_C, samples=21, compare=False)
            return first, again, other, pool.cache.hits, pool.cache.misses
        finally:
            pool.close()

    first, again, other, hits, misses = run(go())
    assert first.body == again.body and first.status == again.status == 200
    assert dict(first.headers)["x-easement-cache"] == "miss" and dict(again.headers)["x-easement-cache"] == "hit"
    assert other.body != first.body and dict(other.headers)["x-easement-cache"] == "miss"
    assert (hits, misses) == (1, 2)
    # the answer is the one computed in this process
    assert json.loads(again.body) == json.loads(run_job("design", dict(spec=CASE_C, samples=20, compare=False),
                                                        LIMITS).body)


def test_errors_and_jobs_that_are_not_deterministic_requests_are_not_kept():
    async def go():
        pool = WorkerPool(1)
        try:
            bad = [await pool.run("design", spec={"delta": -1.0}, samples=20, compare=False) for _ in range(2)]
            parsed = await pool.run("spec_parse", text="delta = 1.0", syntax="toml")
            return bad, parsed, pool.cache.hits, len(pool.cache._answers)
        finally:
            pool.close()

    bad, parsed, hits, kept = run(go())
    assert [a.status for a in bad] == [422, 422] and hits == 0 and kept == 0
    assert parsed.status == 200 and "x-easement-cache" not in dict(parsed.headers)


def test_the_cache_is_bounded_in_bytes_least_recently_used_first_out():
    from easement.web.workers import AnswerCache

    cache = AnswerCache(4000)
    keys = [cache.key("design", {"samples": n}) for n in range(10)]
    for k in keys[:3]:
        cache.put(k, json_answer(list(range(150))))  # 600 bytes each with its key
    assert cache.get(keys[0]) is not None  # now the most recently used
    for k in keys[3:8]:
        cache.put(k, json_answer(list(range(150))))
    assert cache.size_bytes <= 4000
    assert cache.get(keys[1]) is None and cache.get(keys[0]) is not None and cache.get(keys[7]) is not None
    cache.put(keys[9], json_answer(list(range(1000))))  # above a quarter of the bound: not kept
    assert cache.get(keys[9]) is None
    assert AnswerCache(0).key("design", {}) is None  # a cache of 0 bytes keeps nothing
    assert cache.key("sleep", {"seconds": 1}) is None
    deep = []
    for _ in range(5000):
        deep = [deep]
    assert cache.key("design", {"spec": deep}) is None  # computed (and refused there), never walked here
    with pytest.raises(EasementError, match="cache_bytes"):
        AnswerCache(-1)


_JSON = st.recursive(st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=5),
                     lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=4), inner, max_size=4),
                     max_leaves=10)


@settings(max_examples=60, deadline=None)
@given(request=st.dictionaries(st.sampled_from(["spec", "samples", "x", "stations", "compare"]), _JSON),
       bound=st.integers(-3, 10_000) | st.floats(allow_nan=False) | st.text(max_size=3))
def test_any_request_gives_a_key_or_none_and_a_bad_bound_names_cache_bytes(request, bound):
    from easement.web.workers import AnswerCache

    try:
        cache = AnswerCache(bound)
    except EasementError as error:
        assert error.field == "cache_bytes" or "cache_bytes" in str(error)
        return
    key = cache.key("design", request)
    assert key is None or (isinstance(key, bytes) and key == cache.key("design", dict(reversed(request.items()))))
    if key is not None:
        cache.put(key, json_answer({"n": 1}))
        assert cache.size_bytes <= cache.max_bytes


# ------------------------------------------------------------------ batches of designs
def _designs(count: int, seed: int = 3) -> list[dict]:
    """``count`` design requests: case c of random Δ, angles and radii, both forms, some with ``compare``."""
    import random

    rng = random.Random(seed)
    out = []
    for k in range(count):
        spec = {"case": "c", "form": rng.choice(["bezier", "bspline"]), "delta": round(rng.uniform(150, 900), 3),
                "start": {"angle": round(rng.uniform(2, 25), 6), "radius": -round(rng.uniform(600, 3000), 3)},
                "end": {"y": 0.0, "angle": round(rng.uniform(-3, 3), 6), "radius": round(rng.uniform(300, 3000), 3)}}
        out.append({"spec": spec, "samples": rng.choice([20, 200]), "compare": k % 5 == 0})
    return out


async def _together(requests, prepare=None, cancel=None):
    """Post the design ``requests`` to a pool of one worker while its worker is taken, so that they wait together.

    ``prepare(pool)`` runs first (once the pool is up); then the only worker is taken (as a long job would take
    it), the requests are posted, and it is given back once they all wait (not after a time: a loaded machine
    may pause this process longer than any job).  ``cancel`` is the index of a request cancelled while it waits.
    Returns the answers (or the CancelledError) and the pool's batch sizes.
    """
    pool = WorkerPool(1, cache_bytes=0)
    try:
        await pool.start()
        if prepare is not None:
            await prepare(pool)
        busy = await pool._idle.get()
        jobs = [asyncio.ensure_future(pool.run("design", **r)) for r in requests]
        for _ in range(1000):  # loop iterations, not time: each runs every request that is ready
            if len(pool._waiting.get("design", ())) == len(requests):
                break
            await asyncio.sleep(0)
        else:
            raise AssertionError(f"{len(pool._waiting.get('design', ()))} of {len(requests)} requests wait")
        if cancel is not None:
            jobs[cancel].cancel()
        pool._idle.put_nowait(busy)
        answers = await asyncio.gather(*jobs, return_exceptions=True)
        return answers, pool.batches, pool.replaced
    finally:
        pool.close()


def test_a_worker_keeps_what_it_holds_at_its_start_out_of_the_collectors_sight():
    # A full collection of the worker's preloaded objects cost 15-20 ms a time, on about one designs job in 50.
    from easement.web.workers import _work

    class Closed:
        def recv(self):
            raise EOFError

    gc.unfreeze()
    try:
        _work(Closed(), 1 << 30)
        assert gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()
        signal.signal(signal.SIGINT, signal.default_int_handler)


def test_the_server_keeps_what_it_holds_at_its_start_out_of_the_collectors_sight_while_it_serves():
    from fastapi.testclient import TestClient

    from easement.web.app import create_app

    gc.unfreeze()
    with TestClient(create_app(workers=1)) as client:
        assert gc.get_freeze_count() > 0
        assert client.get("/api/limits").status_code == 200
    assert gc.get_freeze_count() == 0  # given back to the collector at the end


def test_designs_that_wait_together_are_one_job_and_each_answer_is_its_own_bit_for_bit():
    requests = _designs(14) + [{"spec": {"delta": -1.0}, "samples": 20, "compare": False},
                               {"spec": CASE_C, "samples": 1, "compare": False}]
    answers, batches, _ = run(_together(requests))
    assert batches == {len(requests): 1}  # one job for all of them
    for request, answer in zip(requests, answers):
        alone = run_job("design", request, LIMITS)  # computed alone, in this process
        assert (answer.status, answer.media_type, answer.body) == (alone.status, alone.media_type, alone.body)
    assert [a.status for a in answers[-2:]] == [422, 422]
    assert json.loads(answers[-1].body)["field"] == "samples"


def test_a_batch_holds_at_most_max_batch_and_a_request_alone_goes_at_once():
    from easement.web.workers import MAX_BATCH

    alone = []

    async def first(pool):
        alone.append(await pool.run("design", **_designs(1)[0]))

    answers, batches, _ = run(_together(_designs(MAX_BATCH + 3, seed=4), first))
    assert alone[0].status == 200 and {a.status for a in answers} == {200}
    assert batches == {1: 1, MAX_BATCH: 1, 3: 1}


def test_a_batch_not_answered_is_computed_request_by_request():
    """A batch stopped at the time limit (or whose worker died) is 503 for none but a request that is so alone."""
    from easement.web.workers import _unavailable

    jobs = []

    async def stopping(pool):
        exchange = pool._exchange

        async def stopped(worker, job, kwargs):  # the batch is stopped, as at the time limit
            jobs.append(job)
            if job == "designs":
                pool._idle.put_nowait(worker)
                return _unavailable("stopped")
            return await exchange(worker, job, kwargs)

        pool._exchange = stopped

    answers, _, _ = run(_together(_designs(4), stopping))
    assert jobs == ["designs", "design", "design", "design", "design"]
    for request, answer in zip(_designs(4), answers):
        assert answer.body == run_job("design", request, LIMITS).body


def test_a_request_cancelled_while_it_waits_leaves_its_batch():
    done, batches, _ = run(_together(_designs(5), cancel=2))
    assert isinstance(done[2], asyncio.CancelledError) and batches == {4: 1}
    assert [a.status for i, a in enumerate(done) if i != 2] == [200] * 4


def test_answers_larger_than_a_pipe_buffer_come_whole_under_uvloop():
    """uvloop makes the descriptors it watches non-blocking: a batch's answer (about 0.5 MB) is read whole anyway."""
    uvloop = pytest.importorskip("uvloop")
    requests = [dict(r, samples=200) for r in _designs(12)]
    with concurrent.futures.ThreadPoolExecutor(1) as thread:
        answers, batches, replaced = thread.submit(uvloop.run, _together(requests)).result()
    assert {a.status for a in answers} == {200} and replaced == 0 and batches == {12: 1}
    assert sum(len(a.body) for a in answers) > 1 << 16


def test_a_comparison_asked_again_is_answered_from_the_cache():
    request = {"spec": {"family": "clothoid", "length": 100, "end_radius": 300}, "samples": 5}

    async def go():
        pool = WorkerPool(1)
        try:
            return [await pool.run("compare", **request) for _ in range(2)]
        finally:
            pool.close()

    first, again = run(go())
    assert first.status == 200 and first.body == again.body
    assert [dict(a.headers)["x-easement-cache"] for a in (first, again)] == ["miss", "hit"]
    assert json.loads(first.body)["samples"]["station"] == [0.0, 25.0, 50.0, 75.0, 100.0]


def test_the_forkserver_preloads_the_compare_page():
    from easement.web.workers import PRELOAD

    assert "easement.web.compare" in PRELOAD
