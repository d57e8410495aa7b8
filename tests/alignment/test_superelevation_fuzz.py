"""Fuzz the [superelevation] table through the command line, in-process: exit 0, or exit 2 with one line naming the
field (hypothesis).  The spec is the worked example's (examples/road_superelevation.toml) with a random table."""

import json
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.app.alignment_spec import load_alignment_spec
from easement.app.superelevation_spec import CURVE_KEYS, SUPERELEVATION_KEYS
from easement.alignment.checks import check_alignment

from ..spec_fuzz import check_exits_naming_the_field

ROOT = Path(__file__).resolve().parents[2]
BASE = tomllib.loads((ROOT / "examples" / "road_superelevation.toml").read_text(encoding="utf-8"))

_numbers = st.one_of(
    st.floats(-1.0, 30.0), st.floats(allow_nan=False, allow_infinity=False), st.integers(-5, 200),
    st.sampled_from([0, 0.5, 1.5, 2.0, 3.5, 6.0, 8.0, 12.0, 20.0, 1e6, -1.0]),
)
_junk = st.one_of(st.booleans(), st.text(max_size=6), st.lists(st.integers(0, 3), max_size=2),
                  st.just({"x": 1}))
_values = {
    "rules": st.one_of(st.sampled_from(["AASHTO-2018", "aashto", ""]), _junk),
    "axis": st.one_of(st.sampled_from(["centreline", "left_edge", "right_edge", "centre"]), _junk),
    "runoff_on_tangent": st.one_of(st.floats(-0.5, 1.5), _junk),
    "f_max": st.one_of(st.floats(-0.5, 1.5), _junk),
}
_curve = st.dictionaries(
    st.sampled_from(CURVE_KEYS + ("e", "length")),
    st.one_of(_numbers, _junk, st.integers(0, 2)), max_size=4,
)
_table = st.fixed_dictionaries({}, optional={
    key: _values.get(key, st.one_of(_numbers, _numbers, _junk)) for key in SUPERELEVATION_KEYS if key != "curve"
} | {"curve": st.one_of(st.lists(_curve, max_size=3), _junk), "lane": _numbers})
_top = st.fixed_dictionaries({}, optional={"speed_kmh": st.sampled_from([30, 60, 100, 125, 140]),
                                           "e_max": st.sampled_from([0.02, 0.06, 0.1, 0.5]),
                                           "radius": st.sampled_from([120.0, 400.0, 500.0, 3000.0])})


def _api(path: Path) -> None:
    spec = load_alignment_spec(path)
    check_alignment(spec.route(), spec.criteria)


def _check(path: Path) -> None:
    check_exits_naming_the_field(path, _api)


def _write(tmp_path: Path, table, top) -> Path:
    mapping = json.loads(json.dumps(BASE))
    mapping["superelevation"] = table
    for key in ("speed_kmh", "e_max"):
        if key in top:
            mapping[key] = top[key]
    if "radius" in top:
        mapping["pi"][0]["radius"] = top["radius"]
    path = tmp_path / "fuzz.json"
    path.write_text(json.dumps(mapping), encoding="utf-8")
    return path


@pytest.mark.slow  # 60 runs of the command line: about 10 s of CPU
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(table=_table, top=_top)
def test_the_cli_exits_0_or_2_naming_the_field(tmp_path, table, top):
    _check(_write(tmp_path, table, top))


@pytest.mark.parametrize("table", [
    {},
    {"e_max_percent": 8, "curve": [{"pi": 0, "runoff_length": 30}]},
    {"curve": [{"pi": 0, "runout_length": 1e6}]},
    {"curve": [{"pi": 0, "runoff_length": 1e6}]},
    {"axis": "left_edge", "max_relative_gradient_percent": 0.1},
    {"lane_width": True},
    {"curve": [{"pi": 7}]},
])
def test_a_few_tables_through_the_cli(tmp_path, table):
    _check(_write(tmp_path, table, {}))
