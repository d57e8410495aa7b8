"""A long route in overlapping windows, fitted serially and on a Dask LocalCluster, and joined into one chain."""

import numpy as np
import pytest

from easement.fitting import FitError, FitSettings, fit_points, fit_routes

from .survey import random_route, survey


def _route(seed, curves):
    rng = np.random.default_rng(seed)
    truth = random_route(rng, curves=curves)
    points, stations = survey(truth, rng, spacing=2.0, noise=0.01, outliers=2)
    return truth, points, stations


@pytest.mark.slow
def test_windows_join_into_the_route():
    truth, points, stations = _route(4, 6)
    fit = fit_points(points, window_length=2000.0, scheduler="serial")
    assert any("windows fitted and joined" in n for n in fit.notes)
    alignment = fit.alignment()
    assert [e.kind for e in alignment.elements] == [e.kind for e in truth.elements]
    ends = np.array([e.end_station for e in alignment.elements][:-1]) + stations[0]
    assert np.max(np.abs(ends - [e.end_station for e in truth.elements][:-1])) < 2.0
    for mine, true in zip(alignment.elements, truth.elements):
        if true.kind == "arc":
            assert mine.radius == pytest.approx(true.radius, rel=2e-3)
    assert max(j.gap for j in alignment.joints) < 1e-9  # one chain: no gap at the joins
    good = ~fit.outliers()
    assert np.sqrt(np.mean(fit.offset[good] ** 2)) == pytest.approx(0.01, rel=0.25)


@pytest.mark.slow
def test_the_dask_path_gives_the_serial_result():
    pytest.importorskip("dask.distributed")
    from dask.distributed import LocalCluster

    routes = [_route(5, 3)[1], _route(6, 3)[1]]
    serial = fit_routes(routes, window_length=1500.0, window_overlap=600.0, scheduler="serial")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        dask = fit_routes(routes, window_length=1500.0, window_overlap=600.0, scheduler=cluster.scheduler_address)
    for a, b in zip(serial, dask):
        assert a.segments == b.segments
        assert np.array_equal(a.offset, b.offset)


def test_options_are_checked():
    points = np.column_stack([np.linspace(0, 500, 200), np.zeros(200)])
    for kwargs, field in (({"window_overlap": 2000.0}, "window_overlap"), ({"order": "sideways"}, "order")):
        with pytest.raises(FitError) as error:
            fit_points(points, **kwargs)
        assert error.value.field == field
    with pytest.raises(FitError) as error:
        fit_points(points, FitSettings(family="spline"))
    assert error.value.field == "family"


def test_run_all_serially_reports_progress():
    from easement.fitting.parallel import run_all

    seen = []
    assert run_all(abs, [-1, -2, 3], "serial", lambda done, total, what: seen.append((done, total))) == [1, 2, 3]
    assert seen == [(0, 3), (1, 3), (2, 3), (3, 3)]
    assert run_all(abs, [-4], None) == [4]  # one job: no cluster


def test_a_scheduler_without_dask_is_refused(monkeypatch):
    import builtins

    from easement.errors import EasementError
    from easement.fitting import parallel

    real = builtins.__import__

    def blocked(name, *args, **kwargs):
        if name.startswith("dask"):
            raise ModuleNotFoundError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", blocked)
    assert not parallel.dask_available()
    assert parallel.run_all(abs, [-1, -2], None) == [1, 2]  # without Dask: serially
    with pytest.raises(EasementError) as error:
        parallel.run_all(abs, [-1, -2], "tcp://127.0.0.1:1")
    assert error.value.field == "scheduler" and "easement[scale]" in str(error.value)
