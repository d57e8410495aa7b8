"""Fuzz the [cant] table and the PIs' cant keys through the command line, in-process (hypothesis): exit 0, or exit 2
with one line naming the field.  The spec is the worked example's (examples/railway_cant.toml) with random cant."""

import json
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.app.alignment_spec import load_alignment_spec
from easement.app.cant_spec import CANT_KEYS, PI_CANT_KEYS, TRAIN_KEYS
from easement.alignment.cant_checks import check_cant
from ..spec_fuzz import check_exits_naming_the_field, run_alignment as _run

ROOT = Path(__file__).resolve().parents[2]
BASE = tomllib.loads((ROOT / "examples" / "railway_cant.toml").read_text(encoding="utf-8"))

_numbers = st.one_of(
    st.floats(-0.5, 2.0), st.floats(allow_nan=False, allow_infinity=False), st.integers(-5, 400),
    st.sampled_from([0, 0.001, 0.05, 0.12, 0.15, 0.2, 1.5, 60.0, 150.0, 400.0, 1e6, -1.0]),
)
_junk = st.one_of(st.booleans(), st.text(max_size=6), st.lists(st.integers(0, 3), max_size=2), st.just({"x": 1}))
_train = st.dictionaries(
    st.sampled_from(TRAIN_KEYS + ("speed",)),
    st.one_of(_numbers, _junk, st.sampled_from(["fast", "slow", "design", ""]),
              st.lists(st.lists(_numbers, min_size=1, max_size=3), max_size=3)), max_size=3)
_values = {
    "rules": st.one_of(st.sampled_from(["en13803", "en13803-max", "fra-arema", "none", "uic"]), _junk),
    "axis": st.one_of(st.sampled_from(["centreline", "inner_rail", "outer"]), _junk),
    "train": st.one_of(st.lists(_train, max_size=3), _junk),
}
_table = st.fixed_dictionaries({}, optional={key: _values.get(key, st.one_of(_numbers, _numbers, _junk))
                                             for key in CANT_KEYS} | {"gauge": _numbers})
_pi = st.fixed_dictionaries({}, optional={
    "cant": st.one_of(_numbers, _junk),
    "cant_shape": st.one_of(st.sampled_from(["clothoid", "bloss", "curvature", "constant", "cubic-parabola"]), _junk),
    "cant_ramp": st.one_of(_numbers, _junk), "cant_exit_ramp": st.one_of(_numbers, _junk)})


def _api(path: Path) -> None:
    """What the command line does, through the API: load, lay out, run the cant checks."""
    spec = load_alignment_spec(path)
    route = spec.route()
    if spec.cant is not None:
        check_cant(route, spec.cant.criteria, spec.criteria.speed)


def _check(path: Path) -> None:
    check_exits_naming_the_field(path, _api)


def _write(tmp_path: Path, table, pis) -> Path:
    mapping = json.loads(json.dumps(BASE))
    if table is not None:
        mapping["cant"] = table
    for pi, keys in zip(mapping["pi"], pis):
        for key in PI_CANT_KEYS:
            pi.pop(key, None)
        pi.update(keys)
    path = tmp_path / "fuzz.json"
    path.write_text(json.dumps(mapping), encoding="utf-8")
    return path


@pytest.mark.slow  # 60 runs of the command line: about 10 s of CPU
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(table=st.one_of(st.none(), _table, _junk), pis=st.lists(_pi, min_size=2, max_size=2))
def test_the_cli_exits_0_or_2_naming_the_field(tmp_path, table, pis):
    _check(_write(tmp_path, table, pis))


@pytest.mark.parametrize("table, pis", [
    ({}, [{"cant": 0.15}, {"cant": 0.12}]),
    (None, [{"cant": 0.15}, {}]),
    ({"rules": "uic"}, [{}, {}]),
    ({"train": [{"name": "a", "speed_kmh": 80}, {"name": "a", "speed_kmh": 60}]}, [{}, {}]),
    ({"train": [{"name": "a", "speed_kmh": 80, "speed_profile": [[0, 80], [0, 60]]}]}, [{}, {}]),
    ({"max_cant": 0}, [{}, {}]),
    ({"rail_distance": 0.1}, [{"cant": 0.15}, {}]),
    ({}, [{"cant": 0.15, "cant_ramp": 900.0}, {}]),
    ({}, [{"cant": 0.15, "cant_shape": "curvature", "cant_ramp": 100.0}, {}]),
    ({}, [{"cant_ramp": 100.0}, {}]),
    ({}, [{"cant": -0.1}, {}]),
    ({"gauge": 1.435}, [{}, {}]),
])
def test_a_few_tables_through_the_cli(tmp_path, table, pis):
    _check(_write(tmp_path, table, pis))


def test_named_fields(tmp_path):
    for table, pis, field in (({"rules": "uic"}, [{}, {}], "cant.rules"),
                              ({}, [{"cant": 0.15, "cant_ramp": 900.0}, {}], "pi[0].cant_ramp"),
                              ({"train": [{"speed_kmh": -1}]}, [{}, {}], "cant.train[0].speed_kmh"),
                              ({"rail_distance": 0.1}, [{"cant": 0.15}, {}], "pi[0].cant")):
        code, _, err = _run(_write(tmp_path, table, pis))
        assert code == 2 and field in err, err


def test_the_viennese_bend_takes_the_pi_cant_through_the_spec(tmp_path):
    mapping = json.loads(json.dumps(BASE))
    mapping["pi"][0]["entry"] = {"family": "viennese-bend", "length": 150.0, "centre_of_gravity_height": 1.8}
    path = tmp_path / "vienna.json"
    path.write_text(json.dumps(mapping), encoding="utf-8")
    route = load_alignment_spec(path).route()
    entry = route.horizontal.elements[1].geometry
    assert entry.spiral.cant == (0.0, 0.15) and entry.spiral.cant_term != 0.0
    assert route.cant.segments[1].shape == "viennese-bend"
    mapping["pi"][0]["entry"]["cant"] = 0.1  # typed by hand, and not the layout's
    path.write_text(json.dumps(mapping), encoding="utf-8")
    code, _, err = _run(path)
    assert code == 2 and "pi[0].entry.cant" in err, err
