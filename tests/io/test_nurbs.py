"""SplineData is a core value (easement.nurbs); easement.io.nurbs keeps it by its former name."""

from __future__ import annotations

import numpy as np
import pytest

import easement.io.nurbs
import easement.nurbs
from easement import parametric, recognize
from easement.errors import EasementError
from easement.io.read import read_spline


def test_one_class_by_both_names():
    assert easement.io.nurbs.SplineData is easement.nurbs.SplineData
    assert recognize.SplineData is parametric.SplineData is easement.nurbs.SplineData


def test_readers_return_the_core_value(tmp_path):
    from easement.io.export import export
    from easement.io.spec import parse_spec

    spec = parse_spec({"delta": 100.0, "start": {"y": 0, "angle": 3}, "end": {"y": 1, "angle": 0}})
    export(tmp_path / "t.json", spec.placed(), spec=spec)
    data = read_spline(tmp_path / "t.json")
    assert type(data) is easement.nurbs.SplineData
    curve = spec.design()
    assert data.degree == curve.degree and np.array_equal(data.knots, curve.knots)


def test_checks_its_shape():
    with pytest.raises(EasementError, match="3 control points of 2 or 3 coordinates expected"):
        easement.nurbs.SplineData(2, [0, 0, 0, 1, 1, 1], [[0, 0], [1, 1]])
