"""The page's one reader of typed values (``static/fields.js``), run in the browser and checked against easement.

Stations must be read as :func:`easement.alignment.stationing.parse_station` reads them (after the page's
normalisation: a decimal comma is a point, U+2212 is a minus), on listed cases and on 3,000 random strings
of the characters a station is made of.  Numbers are read as both views read them: with ``,`` as the decimal
mark and U+2212 as the minus sign.
"""

from __future__ import annotations

import math
import random

import pytest

from easement.alignment.stationing import parse_station
from easement.errors import EasementError

pytestmark = pytest.mark.filterwarnings("ignore::ResourceWarning")

_FIELDS = "const f = await import('/static/fields.js');"


def _normalised(text: str) -> str:
    """The page's normalisation (fields.normalise), written again here."""
    return text.strip().replace("\u2212", "-").replace(",", ".", 1)


def _python_station(text: str) -> float | None:
    try:
        return parse_station(_normalised(text))
    except EasementError:
        return None


def _page_stations(page, texts: list[str]) -> list[float | None]:
    return page.evaluate(f"""async (texts) => {{ {_FIELDS}
        return texts.map((t) => {{ const v = f.stationMetres(t); return Number.isNaN(v) ? null : v; }}); }}""", texts)


LISTED = ["12+000", " 0+005.25 ", "1500.5", "-0+012.5", "+1+234.567", "\u22122+000.5", "1+000,25", "0+000.",
          "1+23", "1+2345", "1++000", "+", "", "abc", "1e3", ".5", "5.", "-.5", "1+000.5.5", "12 +000"]


def test_stations_are_read_as_parse_station_reads_them(page):
    page.goto("/")
    got = _page_stations(page, LISTED)
    assert got == [_python_station(t) for t in LISTED]
    assert got[:7] == [12000.0, 5.25, 1500.5, -12.5, 1234.567, -2000.5, 1000.25]


def test_random_strings_are_stations_exactly_where_parse_station_says_so(page):
    rng = random.Random(20261217)
    alphabet = "0123456789++--..,e \u2212"
    texts = ["".join(rng.choice(alphabet) for _ in range(rng.randint(0, 9))) for _ in range(3000)]
    texts += [f"{rng.randint(0, 99)}+{rng.randint(0, 999):03d}.{rng.randint(0, 999)}" for _ in range(200)]
    page.goto("/")
    got = _page_stations(page, texts)
    want = [_python_station(t) for t in texts]
    wrong = [(t, g, w) for t, g, w in zip(texts, got, want)
             if not (g is None and w is None or g is not None and w is not None and math.isclose(g, w, rel_tol=1e-15))]
    assert wrong == []
    assert sum(w is not None for w in want) > 500  # the random strings hold stations, not only refusals


@pytest.mark.parametrize("text, options, value", [
    ("12,5", {}, 12.5), ("\u2212995", {}, -995), ("  1e-3 ", {}, 0.001), (".25", {}, 0.25), ("5.", {}, 5),
    ("", {}, None), ("   ", {}, None),
    ("0x10", {}, "0x10"), ("1,000.5", {}, "1,000.5"), ("12 m", {}, "12 m"), ("Infinity", {}, "Infinity"),
    ("inf", {"radius": True}, "inf"), ("\u2212\u221e", {"radius": True}, "-inf"), ("-Infinity", {"radius": True}, "-inf"),
    ("3", {"whole": True}, 3), ("3,5", {"whole": True}, "3,5"),
])
def test_numbers_are_read_with_a_decimal_comma_and_a_true_minus(page, text, options, value):
    page.goto("/")
    got = page.evaluate(f"""async ([text, options]) => {{ {_FIELDS}
        const v = f.parseNumber(text, options); return v === undefined ? null : v; }}""", [text, options])
    assert got == value and type(got) is type(value)


def test_typed_stations_are_sent_as_the_spec_files_write_them(page):
    page.goto("/")
    got = page.evaluate(f"""async (texts) => {{ {_FIELDS}
        return texts.map((t) => {{ const v = f.parseStation(t); return v === undefined ? null : v; }}); }}""",
                        ["2+450,5", "\u22120+012.5", "1500", "1500,25", "1+23", ""])
    assert got == ["2+450.5", "-0+012.5", 1500, 1500.25, "1+23", None]
