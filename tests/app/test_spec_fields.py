"""The field readers the route spec files share (easement.app.spec_fields): real values read as the file gives
them, and any value a TOML or JSON file can hold (hypothesis) read or refused with a SpecError that names the
field and carries the value."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from easement.app import alignment_spec, cant_spec, element_spec, spec_fields, superelevation_spec
from easement.app.spec_fields import check_keys, read_choice, read_number, read_station, read_table, require
from easement.errors import SpecError

FUZZ = settings(max_examples=80, deadline=None)
#: What a TOML or JSON file can give for one key: scalars of every kind (infinities and NaN too, and numbers at
#: the ends of the doubles), strings a station might be, lists and tables of them.
SCALARS = (st.none() | st.booleans() | st.integers(min_value=-2**63, max_value=2**63 - 1)
           | st.floats(allow_nan=True, allow_infinity=True)
           | st.from_regex(r"-?\d{0,4}\+\d{0,4}(\.\d{0,4})?", fullmatch=True) | st.text(max_size=12))
VALUES = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=3)
                      | st.dictionaries(st.text(max_size=6), inner, max_size=3), max_leaves=6)
FIELD = "pi[3].entry.length"


def _refused(call, value) -> SpecError:
    with pytest.raises(SpecError) as caught:
        call(value)
    error = caught.value
    assert error.field == FIELD and str(error).startswith(f"{FIELD} = ")
    assert error.value is value
    return error


def test_the_spec_readers_share_these_readers():
    # One rule each: the readers of every route spec call these, and keep no private copy of their own.
    for module in (alignment_spec, element_spec, superelevation_spec, cant_spec):
        names = vars(module)
        shared = [n for n in spec_fields.__all__ if names.get(n) is getattr(spec_fields, n)]
        assert shared, module.__name__
        assert not {"_check_keys", "_table", "_require", "_station", "_profile"} & set(names), module.__name__
    assert alignment_spec.read_station is cant_spec.read_station is element_spec.read_station


def test_numbers_are_read_as_floats_in_the_files_spelling():
    assert read_number(110, FIELD, "m", positive=True) == 110.0 and type(read_number(110, FIELD, "m")) is float
    assert read_number(-0.5, FIELD, "m") == -0.5
    assert str(_refused(lambda v: read_number(v, FIELD, "m"), True)) == \
        f"{FIELD} = true is a boolean; give a number in m"
    assert str(_refused(lambda v: read_number(v, FIELD, "m", positive=True), 0)).startswith(f"{FIELD} = 0 must be")
    assert "nan" in str(_refused(lambda v: read_number(v, FIELD, "m"), math.nan))


def test_stations_are_metres_or_km_plus_metres():
    assert read_station("1+234.567", FIELD) == 1234.567 and read_station(12, FIELD) == 12.0
    assert read_station("-0+050", FIELD) == -50.0
    assert "three digits after '+'" in str(_refused(lambda v: read_station(v, FIELD), "1+2"))
    assert str(_refused(lambda v: read_station(v, FIELD), [1])) == \
        f"{FIELD} = [1] is a list; give a station: a number of metres or \"km+mmm.mmm\""


def test_choices_keys_tables_and_required_keys():
    assert read_choice("arc", FIELD, ("arc", "transition")) == "arc"
    assert str(_refused(lambda v: read_choice(v, FIELD, ("arc", "transition")), "ark")) == \
        f'{FIELD} = "ark" is not known; valid: "arc", "transition"; did you mean "arc"?'
    table = {"length": 1.0}
    assert read_table(table, FIELD, "keys") is table and require(table, "length", "pi[3]", "pi[3]", "m") == 1.0
    with pytest.raises(SpecError) as caught:
        require(table, "case", "pi[3].entry", "[pi.entry]", "a or d")
    assert caught.value.field == "pi[3].entry.case" and str(caught.value) == "missing key 'case' in [pi.entry] (a or d)"
    check_keys(table, ("length", "case"), "in [pi.entry]", "pi[3].entry")
    for path, field in (("pi[3].entry", "pi[3].entry.lenght"), ("", "lenght")):
        with pytest.raises(SpecError) as caught:
            check_keys({"lenght": 5}, ("length", "case"), "in [pi.entry]", path)
        assert caught.value.field == field and caught.value.value == 5
        assert str(caught.value) == "unknown key 'lenght' in [pi.entry]; did you mean 'length'?"


@FUZZ
@given(value=VALUES, positive=st.booleans())
def test_any_value_is_a_number_or_refused_naming_the_field(value, positive):
    try:
        number = read_number(value, FIELD, "m", positive=positive)
    except SpecError as error:
        assert error.field == FIELD and error.value is value and str(error).startswith(f"{FIELD} = ")
    else:
        assert type(number) is float and math.isfinite(number) and (number > 0 or not positive)
        assert type(value) in (int, float) and number == float(value)


@FUZZ
@given(value=VALUES)
def test_any_value_is_a_station_or_refused_naming_the_field(value):
    try:
        station = read_station(value, FIELD)
    except SpecError as error:
        assert error.field == FIELD and error.value is value and str(error).startswith(f"{FIELD} = ")
    else:
        assert type(station) is float and math.isfinite(station)
        assert isinstance(value, str) or station == float(value)


@FUZZ
@given(value=VALUES, valid=st.lists(st.text(min_size=1, max_size=6), min_size=1, max_size=4, unique=True))
def test_any_value_is_a_choice_or_refused_naming_the_field(value, valid):
    try:
        choice = read_choice(value, FIELD, tuple(valid))
    except SpecError as error:
        assert error.field == FIELD and error.value is value and "valid: " in str(error)
    else:
        assert choice is value and choice in valid


@FUZZ
@given(table=st.dictionaries(st.text(max_size=8), VALUES, max_size=5),
       known=st.lists(st.text(min_size=1, max_size=8), max_size=4, unique=True))
def test_any_table_has_known_keys_or_names_the_first_unknown_one(table, known):
    known = tuple(known)
    unknown = [key for key in table if key not in known]
    try:
        check_keys(read_table(table, FIELD, "keys"), known, "in [pi.entry]", FIELD)
    except SpecError as error:
        assert unknown and error.field == f"{FIELD}.{unknown[0]}" and error.value is table[unknown[0]]
    else:
        assert not unknown
