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
