"""Endpoint conditions: validation, conversion to derivatives, the paper's presets."""

import math

import pytest

from easement.conditions import CASES, Conditions, EndCondition, preset
from easement.errors import ConditionError, EasementError


def test_errors_are_value_errors():
    assert issubclass(ConditionError, EasementError)
    assert issubclass(EasementError, ValueError)


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        ({"angle": 90}, r"start\.angle = 90 degrees .*between -90 and 90"),
        ({"angle": -95.5}, r"start\.angle = -95\.5 degrees"),
        ({"radius": 0}, r"start\.radius = 0 is not valid"),
        ({"radius": 100, "curvature": 0.01}, r"both radius = 100 and curvature = 0\.01"),
        ({"y": float("nan")}, r"start\.y = nan must be a finite number in m"),
        ({"angle": float("inf")}, r"start\.angle = inf must be a finite number in degrees"),
        ({"curvature": "abc"}, r"start\.curvature = 'abc' is not a number"),
        ({"radius": "wide"}, r"start\.radius = 'wide' is not a number"),
        ({"angle": 10, "smooth": True}, r"smooth = true needs start\.curvature"),
        ({"curvature": 0.0, "smooth": True}, r"smooth = true needs start\.angle"),
        ({"curvature": 0.002}, r"start\.curvature = 0\.002 1/m needs start\.angle"),
        ({"angle": 1, "radius": 50, "smooth": True, "curvature_rate": 1e-4}, r"smooth = true means curvature_rate = 0"),
        ({"smooth": "yes"}, r"start\.smooth = 'yes' must be true or false"),
    ],
)
def test_bad_end_conditions(kwargs, pattern):
    with pytest.raises(ConditionError, match=pattern):
        EndCondition.make(label="start", **kwargs)


def test_radius_forms():
    assert EndCondition.make(radius="inf").curvature == 0.0
    assert EndCondition.make(radius=float("-inf")).curvature == 0.0
    c = EndCondition.make(angle=0, radius=-250.0)
    assert c.curvature == -1 / 250.0 and c.radius == -250.0
    assert EndCondition(curvature=0.0).radius == math.inf
    assert EndCondition.make(angle=3, curvature=0, smooth=True).smooth


def test_delta_and_position():
    start = EndCondition(y=0.0, angle=10.0)
    with pytest.raises(ConditionError, match=r"delta = 0 m must be > 0"):
        Conditions(0, start, EndCondition(y=1.0))
    with pytest.raises(ConditionError, match=r"delta = -5\.0 m must be > 0"):
        Conditions(-5.0, start, EndCondition(y=1.0))
    with pytest.raises(ConditionError, match=r"delta = nan must be a finite number"):
        Conditions(float("nan"), start, EndCondition(y=1.0))
    with pytest.raises(ConditionError, match="no position is given"):
        Conditions(100.0, EndCondition(angle=1.0), EndCondition(angle=2.0))
    with pytest.raises(ConditionError, match=r"^angle = 90 degrees") as info:  # refused by EndCondition itself
        Conditions(100.0, start, EndCondition(angle=90.0))
    assert info.value.field == "angle" and info.value.value == 90.0


def test_derivatives_closed_form():
    """y' = tan θ, y'' = κ (1 + y'^2)^{3/2}, y''' from Eq. 16 solved for it."""
    theta = math.radians(20.0)
    kappa, rate = 1 / 300.0, 2e-5
    d = EndCondition(y=1.5, angle=20.0, curvature=kappa, curvature_rate=rate).derivatives()
    p = math.tan(theta)
    q = kappa / math.cos(theta) ** 3
    assert d[0] == 1.5
    assert d[1] == pytest.approx(p, rel=1e-15)
    assert d[2] == pytest.approx(q, rel=1e-14)
    # Put y''' back into Eq. 16 and get the rate.
    w = 1 + p * p
    assert (d[3] * w - 3 * p * q * q) / w**3 == pytest.approx(rate, rel=1e-13)
    # Smooth curvature with non-zero tangent and curvature is not y''' = 0.
    smooth = EndCondition(angle=20.0, curvature=kappa, curvature_rate=0.0).derivatives()
    assert smooth[3] == pytest.approx(3 * p * q * q / w, rel=1e-14) and smooth[3] != 0


def test_mirrored_flips_angles_and_rates():
    c = Conditions(100.0, EndCondition(y=0.0, angle=5.0, curvature=0.01, curvature_rate=1e-4), EndCondition(y=2.0, angle=-3.0))
    m = c.mirrored()
    assert m.start == EndCondition(y=2.0, angle=3.0)
    assert m.end == EndCondition(y=0.0, angle=-5.0, curvature=0.01, curvature_rate=-1e-4)
    assert m.mirrored() == c


def test_presets_fill_fixed_values():
    a = preset("a", 100.0, EndCondition(angle=10.0), EndCondition(curvature=0.005))
    assert a.start == EndCondition(y=0.0, angle=10.0, curvature=0.0)
    assert a.end == EndCondition(angle=0.0, curvature=0.005)
    assert a.case == "a" and a.count() == 5
    e = preset("E", 1030.67, EndCondition(angle=25.0), EndCondition(y=0.0, angle=-30.0))
    assert e.start.smooth and e.end.smooth and e.count() == 8
    assert set(CASES) == set("abcde")


@pytest.mark.parametrize(
    "case, start, end, pattern",
    [
        ("f", EndCondition(), EndCondition(), r"case = 'f' is not one of the paper's cases; valid: a, b, c, d, e"),
        ("b", EndCondition(angle=45.0), EndCondition(y=1.0, angle=0.0), r"case b needs start\.curvature"),
        ("b", EndCondition(angle=4.0, curvature=0.1), EndCondition(y=1.0, angle=0.0, curvature=0.0), r"case b leaves end\.curvature free"),
        ("e", EndCondition(angle=4.0, curvature=0.1), EndCondition(y=0.0, angle=-3.0), r"case e fixes start\.curvature = 0, but 0\.1 is given"),
    ],
)
def test_preset_errors(case, start, end, pattern):
    with pytest.raises(ConditionError, match=pattern):
        preset(case, 100.0, start, end)


@pytest.mark.parametrize(
    "kwargs, field, value",
    [
        ({"angle": 120.0, "curvature": 0.5}, "angle", 120.0),
        ({"angle": -90.0}, "angle", -90.0),
        ({"y": float("inf")}, "y", math.inf),
        ({"y": float("nan")}, "y", None),
        ({"curvature": 2e9}, "curvature", 2e9),
        ({"curvature_rate": "fast"}, "curvature_rate", "fast"),
    ],
)
def test_end_condition_validates_at_construction(kwargs, field, value):
    """An invalid value cannot exist: EndCondition refuses it, with the field at fault and its value."""
    with pytest.raises(ConditionError) as info:
        EndCondition(**kwargs)
    assert info.value.field == field
    if value is not None:
        assert info.value.value == value
    else:
        assert math.isnan(info.value.value)


def test_what_an_end_needs_is_checked_by_conditions_with_its_label():
    """A partial end is allowed (preset fills what a case fixes); Conditions refuses it incomplete."""
    lonely = EndCondition(curvature=0.005)
    with pytest.raises(ConditionError, match=r"start\.curvature = 0\.005 1/m needs start\.angle") as info:
        Conditions(100.0, lonely, EndCondition(y=1.0))
    assert info.value.field == "start.curvature" and info.value.value == 0.005
    with pytest.raises(ConditionError, match=r"end: smooth = true needs end\.angle") as info:
        Conditions(100.0, EndCondition(y=0.0), EndCondition(curvature=0.0, curvature_rate=0.0))
    assert info.value.field == "end.smooth"


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"angle": 90}, "start.angle"),
        ({"radius": 0}, "start.radius"),
        ({"radius": 1e-13}, "start.radius"),
        ({"radius": -1e-320}, "start.radius"),
        ({"radius": 100, "curvature": 0.01}, "start.radius"),
        ({"y": float("nan")}, "start.y"),
        ({"curvature": 0.002}, "start.curvature"),
        ({"angle": 1, "radius": 50, "smooth": True, "curvature_rate": 1e-4}, "start.curvature_rate"),
        ({"smooth": "yes"}, "start.smooth"),
        ({"y": 2e9}, "start.y"),
    ],
)
def test_make_errors_carry_the_field_with_the_end(kwargs, field):
    with pytest.raises(ConditionError) as info:
        EndCondition.make(label="start", **kwargs)
    assert info.value.field == field


def test_a_radius_is_a_length_divided_by_so_both_bounds_apply():
    with pytest.raises(ConditionError, match=r"start\.radius = 1e-13 is outside easement's range"):
        EndCondition.make(angle=0, radius=1e-13, label="start")
    with pytest.raises(ConditionError, match=r"^end\.curvature = 1e\+12 is outside easement's range"):
        EndCondition.make(angle=0, radius=1e-12)  # in range, but its curvature is not
    assert EndCondition.make(angle=0, radius=1e9).curvature == 1e-9


def test_delta_and_whole_errors_carry_their_field():
    with pytest.raises(ConditionError) as info:
        Conditions(-5.0, EndCondition(y=0.0), EndCondition(y=1.0))
    assert info.value.field == "delta" and info.value.value == -5.0
    with pytest.raises(ConditionError) as info:
        Conditions(100.0, EndCondition(angle=1.0), EndCondition(angle=2.0))
    assert info.value.field == "start.y"
    with pytest.raises(ConditionError) as info:
        preset("b", 100.0, EndCondition(angle=45.0), EndCondition(y=1.0, angle=0.0))
    assert info.value.field == "start.curvature"
    with pytest.raises(ConditionError) as info:
        preset("q", 100.0)
    assert info.value.field == "case" and info.value.value == "q"


def test_cases_are_immutable():
    with pytest.raises(TypeError):
        CASES["a"] = CASES["b"]
    with pytest.raises(TypeError):
        CASES["a"][0]["angle"] = 3.0
    with pytest.raises(TypeError):
        del CASES["e"]
    assert isinstance(CASES["a"], tuple) and preset("a", 100.0, EndCondition(angle=10.0),
                                                     EndCondition(curvature=0.005)).count() == 5
    import easement

    assert easement.CASES is CASES


# ------------------------------------------------------------- the same rules over columns
import numpy as np  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from easement.conditions import ConditionsTable, conditions_of_row, end_derivatives, read_columns  # noqa: E402

CELLS = {
    "delta": st.sampled_from([100.0, -5.0, np.nan, 1e-300, 2e9]),
    "case": st.sampled_from(["a", "b", "c", "d", "e", None, "z"]),
    "start_y": st.sampled_from([0.0, 3.0, np.inf, np.nan, 2e9]),
    "start_angle": st.sampled_from([10.0, -89.9, 90.0, np.nan]),
    "start_radius": st.sampled_from([np.inf, 400.0, -1e-320, 0.0, np.nan]),
    "start_smooth": st.booleans(),
    "end_y": st.sampled_from([0.0, 1.5, np.nan]),
    "end_angle": st.sampled_from([0.0, -20.0, np.nan]),
    "end_curvature": st.sampled_from([0.0, 1 / 300, np.nan, np.inf]),
    "end_curvature_rate": st.sampled_from([0.0, 1e-6, np.nan]),
}


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.fixed_dictionaries({"delta": CELLS["delta"]}, optional={k: v for k, v in CELLS.items()
                                                                           if k != "delta"}),
                min_size=1, max_size=10))
def test_a_table_refuses_exactly_the_rows_their_own_rules_refuse(rows):
    """ConditionsTable.from_columns (columns) and conditions_of_row (one row): one set of rules."""
    keys = sorted({k for r in rows for k in r})
    columns = {}
    for k in keys:
        if k == "case":
            columns[k] = np.array([r.get(k) for r in rows], dtype=object)
        elif k.endswith("_smooth"):
            columns[k] = np.array([bool(r.get(k, False)) for r in rows])
        else:
            columns[k] = np.array([r.get(k, np.nan) for r in rows], dtype=float)
    table, ok = ConditionsTable.from_columns(columns)
    columns, _ = read_columns(columns)
    for i in range(len(rows)):
        try:
            want = conditions_of_row(columns, i)
        except ConditionError as error:
            assert not ok[i], str(error)
            assert error.field
            continue
        assert ok[i]
        assert table.conditions(i) == want and table.conditions(i).case == want.case
        for label in ("start", "end"):
            assert getattr(table.conditions(i), label).given_radius == getattr(want, label).given_radius


def test_a_row_is_what_the_scalar_constructors_build():
    columns = {"delta": [559.0, 100.0], "case": ["c", "a"], "start_angle": [18.43494882292201, 10.0],
               "start_radius": [-995.0, np.nan], "end_y": [0.0, np.nan], "end_angle": [0.0, np.nan],
               "end_radius": [497.5, 200.0]}
    table, ok = ConditionsTable.from_columns(columns)
    assert ok.all() and table.count().tolist() == [6, 5]
    c = preset("c", 559.0, EndCondition.make(angle=18.43494882292201, radius=-995.0, label="start"),
               EndCondition.make(y=0.0, angle=0.0, radius=497.5))
    assert table.conditions(0) == c and table.conditions(0).end.radius == 497.5
    a = preset("a", 100.0, EndCondition(angle=10.0), EndCondition(curvature=1 / 200.0))
    assert table.conditions(1) == a and table.conditions(1).case == "a"
    back = ConditionsTable.from_conditions([c, a])
    np.testing.assert_array_equal(back.delta, [559.0, 100.0])
    assert back.conditions(0) == c and back.conditions(1) == a
    assert back.take([1]).conditions(0) == a


def test_row_errors_name_the_rule_of_the_row():
    columns, _ = read_columns({"delta": [100.0, 100.0], "start_y": 0.0, "start_angle": [10.0, 95.0], "end_y": 1.0})
    with pytest.raises(ConditionError, match=r"^start\.angle = 95 degrees is not a tangent angle") as info:
        conditions_of_row(columns, 1)
    assert info.value.field == "start.angle" and info.value.value == 95.0
    with pytest.raises(ConditionError, match=r"unknown column 'start_raduis'; did you mean 'start_radius'") as info:
        read_columns({"delta": 1.0, "start_raduis": 3.0})
    assert info.value.field == "start_raduis"


def test_end_derivatives_over_columns_are_the_formulas_written_out():
    """y' = tan θ, y'' = κ (1 + y'²)^{3/2}, y''' = (κ' w³ + 3 y' y''²) / w for arrays, 0-d and floats alike."""
    angle = np.array([0.0, 20.0, -35.0, 60.0])
    kappa = np.array([0.0, 1 / 300, -1 / 800, 1 / 50])
    rate = np.array([0.0, 2e-5, 0.0, -1e-6])
    y, d1, d2, d3 = end_derivatives(1.5, angle, kappa, rate)
    for i in range(4):
        p = math.tan(math.radians(angle[i]))
        q = 0.0 if kappa[i] == 0 else kappa[i] * (1 + p * p) ** 1.5
        w = 1 + p * p
        assert d1[i] == p and d2[i] == q and d3[i] == (rate[i] * w**3 + 3 * p * q * q) / w
        one = EndCondition(y=1.5, angle=float(angle[i]), curvature=float(kappa[i]),
                           curvature_rate=float(rate[i])).derivatives()
        assert one == {0: 1.5, 1: d1[i], 2: d2[i], 3: d3[i]}
    assert y == 1.5


def test_a_table_is_read_only_and_checks_columns_it_did_not_read():
    table, ok = ConditionsTable.from_columns({"delta": np.array([100.0, 200.0]), "start_y": 0.0, "end_y": [1.0, 2.0]})
    assert ok.all()
    for array in (table.delta, *table.ends[0], *table.ends[1], table.case, table.take([1]).delta):
        assert not array.flags.writeable
    with pytest.raises(ConditionError, match="unknown column 'bogus'"):
        ConditionsTable.from_columns({"delta": np.array([1.0]), "bogus": np.array([1.0])})
