"""Hypothesis strategies: random consistent endpoint-condition sets of every kind."""

from hypothesis import strategies as st

from easement.conditions import Conditions, EndCondition
from easement.limits import LIMITS


def _number(low: float, high: float):
    """Floats in [low, high] that easement takes: 0, or of a magnitude within LIMITS (1e-12 to 1e9)."""
    return st.floats(low, high).map(lambda v: 0.0 if abs(v) < LIMITS.min_magnitude else v)


#: Orders a random end imposes: a prefix {0..r}, or one without the position {1..r}.
PATTERNS = [(), (0,), (0, 1), (0, 1, 2), (0, 1, 2, 3), (1,), (1, 2), (1, 2, 3)]


@st.composite
def end_conditions(draw, orders):
    values = {}
    if 0 in orders:
        values["y"] = draw(_number(-50, 50))
    if 1 in orders:
        values["angle"] = draw(_number(-60, 60))
    if 2 in orders:
        straight = draw(st.booleans())
        values["curvature"] = 0.0 if straight else draw(st.sampled_from([1, -1])) / draw(st.floats(100, 5000))
    if 3 in orders:
        smooth = draw(st.booleans())
        values["curvature_rate"] = 0.0 if smooth else draw(_number(-2e-5, 2e-5))
    return EndCondition(**values)


@st.composite
def conditions(draw):
    """A random consistent condition set with at least two conditions and one position."""
    start_orders = draw(st.sampled_from(PATTERNS))
    end_orders = draw(st.sampled_from(PATTERNS))
    if 0 not in start_orders and 0 not in end_orders:
        start_orders = (0,) + start_orders  # the local frame's usual y0
    if len(start_orders) + len(end_orders) < 2:
        end_orders = (0, 1)
    delta = draw(st.floats(50, 1500))
    return Conditions(delta, draw(end_conditions(start_orders)), draw(end_conditions(end_orders)))
