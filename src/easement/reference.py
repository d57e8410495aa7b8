"""The paper's worked examples (Tables 2–4) as data, with their source.

The numbers live in ``data/paper.json``.  :func:`example_conditions` builds the
:class:`~easement.conditions.Conditions` of Table 3 (corrected as docs/equations.md
says); :func:`parse_entry` reads a printed Table 4 entry.
"""

from __future__ import annotations

import json
import math
import re
from fractions import Fraction
from functools import lru_cache
from importlib import resources
from typing import NamedTuple

from .conditions import Conditions, EndCondition

__all__ = ["load", "example_conditions", "parse_entry", "Entry", "EXAMPLE_CASES"]

EXAMPLE_CASES = ("b", "c", "e")

_SQRT = re.compile(r"^(?:(\d+)\*)?sqrt\((\d+)\)/(\d+)$")


class Entry(NamedTuple):
    """A printed Table 4 entry: its value, and the unit of its last printed digit (0 if exact)."""

    text: str
    value: float
    truncation: float

    def agrees(self, value: float, rtol: float = 1e-12) -> bool:
        """True if ``value`` is what the paper printed: equal if exact, else within one unit of the last digit.

        Table 4 mostly truncates (0.0874 is printed 0.087) but sometimes rounds
        (case c's y1 = Δ/15 = 0.0667Δ is printed 0.067), so a printed decimal
        ``p`` with last-digit unit ``u`` admits ``|v - p| < u``.
        """
        if self.truncation == 0:
            return abs(value - self.value) <= rtol * max(abs(self.value), 1.0)
        return abs(value - self.value) < self.truncation


def parse_entry(text: str) -> Entry:
    """Parse ``'1/4'``, ``'2*sqrt(3)/21'`` (exact) or ``'0.382~'`` (truncated).

    >>> parse_entry("0.382~")
    Entry(text='0.382~', value=0.382, truncation=0.001)
    >>> round(parse_entry("sqrt(3)/7").value, 12)
    0.247435829653
    """
    if text.endswith("~"):
        digits = text[:-1]
        places = len(digits.split(".")[1]) if "." in digits else 0
        return Entry(text, float(digits), 10.0**-places)
    m = _SQRT.match(text)
    if m:
        k = int(m.group(1) or 1)
        return Entry(text, k * math.sqrt(int(m.group(2))) / int(m.group(3)), 0.0)
    return Entry(text, float(Fraction(text)), 0.0)


@lru_cache(maxsize=1)
def load() -> dict:
    """The parsed contents of ``data/paper.json``."""
    return json.loads(resources.files("easement").joinpath("data/paper.json").read_text("utf-8"))


def _end(values: dict, label: str) -> EndCondition:
    values = dict(values)
    if "angle_tan" in values:  # the paper gives these angles as arctangents (26.56 = atan 1/2)
        values["angle"] = math.degrees(math.atan(values.pop("angle_tan")))
    return EndCondition.make(label=label, **values)


def example_conditions(case: str) -> Conditions:
    """The conditions of the paper's worked example for case ``b``, ``c`` or ``e`` (Table 3)."""
    data = load()["examples"][case]
    return Conditions(data["delta"], _end(data["start"], "start"), _end(data["end"], "end"), case=case)
