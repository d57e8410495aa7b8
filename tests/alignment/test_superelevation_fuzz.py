"""Fuzz the [superelevation] table through the command line, in-process: exit 0, or exit 2 with one line naming the
field (hypothesis).  The spec is the worked example's (examples/road_superelevation.toml) with a random table."""

import json
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.app.alignment_spec import load_alignment_spec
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


def _mostly(valid):
    """Mostly (9 in 10) a value a road has, else any number or not a number at all."""
    return st.integers(0, 19).flatmap(lambda i: _numbers if i == 18 else _junk if i == 19 else valid)


_VALID = {
    "rules": st.just("AASHTO-2018"), "e_max_percent": st.floats(2.0, 12.0), "normal_crown_percent": st.floats(0, 3),
    "lane_width": st.floats(2.5, 5.0),
    "axis": st.sampled_from(["centreline", "left_edge", "right_edge"]), "runoff_on_tangent": st.floats(0.5, 0.9),
    "f_max": st.floats(0.05, 0.3), "max_relative_gradient_percent": st.floats(0.2, 1.0),
}
_curve = st.fixed_dictionaries({"pi": _mostly(st.just(0))}, optional={
    "e_percent": _mostly(st.floats(0.0, 12.0)), "runoff_length": _mostly(st.floats(10.0, 200.0)),
    "runout_length": _mostly(st.floats(0.0, 100.0)), "length": _numbers})
_table = st.fixed_dictionaries({}, optional={
    **{key: _mostly(valid) for key, valid in _VALID.items()},
    "curve": _mostly(st.lists(_curve, max_size=2)),
}).flatmap(lambda table: st.integers(0, 9).flatmap(
    lambda i: _numbers.map(lambda n: {**table, "lane": n}) if i == 9 else
    st.just({**table, "half_width": 3.0}) if i == 8 else st.just(table)))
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


@pytest.mark.slow  # 60 runs of the command line, half of them laid out and checked: about 13 s of CPU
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
