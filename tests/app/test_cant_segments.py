"""Explicit cant and superelevation layouts in the spec: ``[[cant.segment]]`` and ``[[superelevation.segment]]``
tables, with ``[[pi]]`` and with ``[[element]]`` (app/cant_spec.py, app/superelevation_spec.py); the fields of their
errors; and a fuzz of the tables through the command line, in-process (exit 0, or exit 2 naming the field)."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.alignment.cant_checks import check_cant
from easement.app.alignment_spec import load_alignment_spec, parse_alignment_spec
from easement.app.cant_spec import SEGMENT_KEYS
from easement.app.superelevation_spec import SEGMENT_KEYS as SE_KEYS
from easement.errors import EasementError, SpecError

from ..spec_fuzz import check_exits_naming_the_field

ROOT = Path(__file__).resolve().parents[2]
RAILWAY = tomllib.loads((ROOT / "examples" / "railway_cant.toml").read_text(encoding="utf-8"))
ELEMENTS = tomllib.loads((ROOT / "examples" / "elements_clothoid.toml").read_text(encoding="utf-8"))
DESIGN_KEYS = ("speed_kmh", "speed", "e_max", "f_max", "comfort_limit", "g")


def _copy(mapping):
    return json.loads(json.dumps(mapping))


def _segments(layout):
    return [{"start_station": s.start_station, "length": s.length, "start_cant": s.start_cant,
             "end_cant": s.end_cant, "shape": s.shape} for s in layout.segments]


def _by_segments(mapping, segments):
    mapping = _copy(mapping)
    for pi in mapping.get("pi", []):
        for key in ("cant", "cant_shape", "cant_ramp", "cant_exit_ramp"):
            pi.pop(key, None)
    mapping["cant"] = {**mapping.get("cant", {}), "segment": segments}
    return mapping


# A line 0-150, a clothoid 150-260 to R -650 (right), an arc to 560, a clothoid to 670, a line 670-870, a clothoid
# to R 800 (left) 870-990, an arc to 1190, a clothoid to 1310, a line to 1460.
RAMPED = [{"start_station": 0.0, "length": 150.0, "start_cant": 0.0},
          {"start_station": 150.0, "length": 110.0, "start_cant": 0.0, "end_cant": -0.1},
          {"start_station": 260.0, "length": 300.0, "start_cant": -0.1},
          {"start_station": 560.0, "length": 110.0, "start_cant": -0.1, "end_cant": 0.0, "shape": "bloss"},
          {"start_station": 670.0, "length": 790.0, "start_cant": 0.0}]


def test_the_pis_layout_given_as_segments_is_the_same_layout():
    designed = parse_alignment_spec(RAILWAY, None).route()
    given_ = parse_alignment_spec(_by_segments(RAILWAY, _segments(designed.cant)), None).route()
    assert given_.cant.segments == designed.cant.segments
    s = np.linspace(designed.horizontal.start_station, designed.horizontal.end_station, 501)
    assert np.array_equal(given_.cant.cant(s), designed.cant.cant(s))


def test_segments_of_an_alignment_by_elements_and_their_values():
    spec = parse_alignment_spec({**ELEMENTS, "cant": {"rail_distance": 1.435, "axis": "inner_rail",
                                                      "segment": RAMPED}}, None)
    layout = spec.route().cant
    assert (layout.rail_distance, layout.axis) == (1.435, "inner_rail")
    assert [s.shape for s in layout.segments] == ["constant", "clothoid", "constant", "bloss", "constant"]
    # linear half way up the first ramp, constant on the arc, Bloss's 3t^2 - 2t^3 at t = 1/4 on the way down
    assert layout.cant([205.0, 400.0]) == pytest.approx([-0.05, -0.1], abs=1e-15)
    assert float(layout.cant(587.5)) == pytest.approx(-0.1 * (1 - (3 / 16 - 2 / 64)), abs=1e-15)
    assert float(layout.cant_gradient(205.0)) == pytest.approx(-0.1 / 110.0)
    left, right = layout.rail_heights(400.0)  # inner rail (the right one in a right turn) kept at the profile
    assert (float(left), float(right)) == pytest.approx((0.1, 0.0))
    check_cant(spec.route(), spec.cant.criteria, spec.criteria.speed)  # the checks run on it


def test_a_curvature_segment_follows_the_transition_under_it():
    segments = _copy(RAMPED)
    segments[1]["shape"] = "curvature"
    layout = parse_alignment_spec({**ELEMENTS, "cant": {"segment": segments}}, None).route().cant
    assert float(layout.cant(205.0)) == pytest.approx(-0.05, abs=1e-12)  # a clothoid's kappa is linear
    segments[1]["length"], segments[2]["start_station"], segments[2]["length"] = 100.0, 250.0, 310.0
    with pytest.raises(SpecError) as caught:
        parse_alignment_spec({**ELEMENTS, "cant": {"segment": segments}}, None).route()
    assert caught.value.field == "cant.segment[1].shape"


def _error(mapping) -> EasementError:
    with pytest.raises(EasementError) as caught:
        parse_alignment_spec(mapping, "spec.toml").route()
    assert "\n" not in str(caught.value) and str(caught.value).startswith("spec.toml: ")
    return caught.value


@pytest.mark.parametrize("index, change, field", [
    (1, {"length": None}, "cant.segment[1].length"),
    (1, {"length": -1.0}, "cant.segment[1].length"),
    (0, {"start_cant": None}, "cant.segment[0].start_cant"),
    (1, {"end_cant": 1.5}, "cant.segment[1].end_cant"),
    (2, {"end_cant": -0.05, "shape": "constant"}, "cant.segment[2].end_cant"),  # constant with two cants
    (2, {"start_station": 261.0}, "cant.segment[2].start_station"),  # a gap
    (4, {"length": 700.0}, "cant.segment"),  # short of the end: the cover
    (3, {"shape": "parabola"}, "cant.segment[3].shape"),
    (3, {"speed": 3}, "cant.segment[3].speed"),
    (0, {"start_station": "0+00"}, "cant.segment[0].start_station"),
])
def test_segment_errors_name_the_field(index, change, field):
    segments = _copy(RAMPED)
    for key, value in change.items():
        if value is None:
            segments[index].pop(key)
        else:
            segments[index][key] = value
    assert _error({**ELEMENTS, "cant": {"segment": segments}}).field == field


def test_segments_and_the_pis_cant_keys_are_not_both_given():
    mapping = _by_segments(RAILWAY, _segments(parse_alignment_spec(RAILWAY, None).route().cant))
    mapping["pi"][1]["cant_ramp"] = 100.0
    assert _error(mapping).field == "pi[1].cant_ramp"
    assert _error({**ELEMENTS, "cant": {"segment": 3}}).field == "cant.segment"


def test_a_cant_table_without_segments_by_elements_is_zero_cant():
    layout = parse_alignment_spec({**ELEMENTS, "cant": {}}, None).route().cant
    assert len(layout.segments) == 1 and float(np.abs(layout.cant(np.linspace(0, 1460, 9))).max()) == 0.0


# ------------------------------------------------------------------ superelevation
CROWNED = [{"start_station": 0.0, "length": 150.0, "start_left_percent": -2.0, "start_right_percent": -2.0},
           {"start_station": 150.0, "length": 110.0, "start_left_percent": -2.0, "end_left_percent": 6.0,
            "start_right_percent": -2.0, "end_right_percent": -6.0},
           {"start_station": 260.0, "length": 1200.0, "start_left_percent": 6.0, "start_right_percent": -6.0}]


def test_superelevation_segments_by_elements_without_design_keys():
    mapping = {k: v for k, v in ELEMENTS.items() if k not in DESIGN_KEYS}
    layout = parse_alignment_spec({**mapping, "superelevation": {"half_width": 3.0, "segment": CROWNED}},
                                  None).route().superelevation
    assert [s.shape for s in layout.segments] == ["constant", "clothoid", "constant"]
    assert layout.left_slope([75.0, 205.0, 400.0]) == pytest.approx([-0.02, 0.02, 0.06])
    assert layout.right_slope(205.0) == pytest.approx(-0.04)
    assert layout.e(400.0) == pytest.approx(-0.06)  # (right - left) / 2: the left edge raised, a right turn
    assert layout.half_width == 3.0


@pytest.mark.parametrize("change, field", [
    ({"segment": [{**CROWNED[0], "start_left_percent": 25.0}]}, "superelevation.segment[0].start_left_percent"),
    ({"segment": [CROWNED[0], {**CROWNED[2], "start_station": 151.0}]}, "superelevation.segment[1].start_station"),
    ({"segment": CROWNED, "curve": []}, "superelevation.curve"),
    ({"segment": CROWNED, "e_max_percent": 6.0}, "superelevation.e_max_percent"),
    ({"segment": [{**CROWNED[1], "shape": "constant"}]}, "superelevation.segment[0].shape"),
    ({"segment": []}, "superelevation.segment"),
    ({"segment": CROWNED[:2]}, "superelevation.segment"),  # short of the end: the cover
    ({"segment": [{k: v for k, v in CROWNED[0].items() if k != "length"}]}, "superelevation.segment[0].length"),
])
def test_superelevation_segment_errors_name_the_field(change, field):
    assert _error({**ELEMENTS, "superelevation": change}).field == field


def test_designing_without_design_keys_names_the_segments():
    mapping = {k: v for k, v in ELEMENTS.items() if k not in DESIGN_KEYS}
    assert _error({**mapping, "superelevation": {}}).field == "superelevation.segment"


# ------------------------------------------------------------------ fuzz through the command line
_numbers = st.one_of(st.floats(allow_nan=False, allow_infinity=False), st.floats(-20.0, 1500.0),
                     st.sampled_from([0, 0.1, -0.1, 1.5, 110.0, 150.0, 260.0, 1e-13, 1e10, -1.0]))
_junk = st.one_of(st.booleans(), st.text(max_size=5), st.lists(st.integers(0, 2), max_size=2), st.just({"x": 1}))
_shapes = st.sampled_from(["constant", "clothoid", "bloss", "curvature", "cubic-parabola", "sine"])


def _mutated(base, keys):
    return st.lists(st.tuples(st.integers(0, len(base) - 1), st.sampled_from(keys + ("extra",)),
                              st.one_of(_numbers, _junk, _shapes, st.none())), max_size=3)


def _api(path: Path) -> None:
    spec = load_alignment_spec(path)
    route = spec.route()
    if spec.cant is not None:
        check_cant(route, spec.cant.criteria, spec.criteria.speed)


def _apply(base, changes):
    segments = _copy(base)
    for index, key, value in changes:
        if value is None:
            segments[index].pop(key, None)
        else:
            segments[index][key] = value
    return segments


FUZZ = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.mark.slow
@FUZZ
@given(changes=_mutated(RAMPED, SEGMENT_KEYS), drop=st.booleans(), pis=st.booleans())
def test_fuzz_cant_segments_through_the_command_line(tmp_path, changes, drop, pis):
    segments = _apply(RAMPED, changes)[: -1 if drop else None]
    mapping = {**ELEMENTS, "cant": {"segment": segments}}
    if pis:  # on the PI spec (its stations are others: mostly a cover error, named)
        mapping = _by_segments(RAILWAY, segments)
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(mapping))
    check_exits_naming_the_field(path, _api)


@pytest.mark.slow
@FUZZ
@given(changes=_mutated(CROWNED, SE_KEYS), design=st.booleans())
def test_fuzz_superelevation_segments_through_the_command_line(tmp_path, changes, design):
    mapping = ELEMENTS if design else {k: v for k, v in ELEMENTS.items() if k not in DESIGN_KEYS}
    path = tmp_path / "spec.json"
    path.write_text(json.dumps({**mapping, "superelevation": {"segment": _apply(CROWNED, changes)}}))
    check_exits_naming_the_field(path, _api)
