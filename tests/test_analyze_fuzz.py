"""Mutated files through ``easement analyze``, in-process: a correct answer or one line, never a traceback.

The files are the ones easement writes for the paper's case c (DXF, STEP,
IGES, LandXML, design JSON, IFC), mutated the way damaged or hand-edited
files are: bytes flipped, a stretch deleted or repeated, the file cut short,
a number replaced by a huge, tiny, negative or non-numeric one.  Every run of
``easement analyze FILE --json`` must end with exit 0 and a JSON summary, or
with exit 2, nothing on stdout and one line ``easement: error: …`` naming the
file.  ``EASEMENT_FUZZ_EXAMPLES`` sets the examples per format (default 60).
"""

from __future__ import annotations

import io
import json
import math
import os
import re
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.cli import main
from easement.io.export import export
from easement.io.spec import parse_spec

EXAMPLES = int(os.environ.get("EASEMENT_FUZZ_EXAMPLES", "60"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
SPEC_C = {"delta": 559.0, "start": {"y": 0, "angle": 18.434948822922010, "radius": -995.0},
          "end": {"y": 0, "angle": 0, "radius": 497.5}}
SUFFIXES = [".dxf", ".step", ".iges", ".xml", ".json", ".ifc"]
NUMBER = re.compile(rb"-?\d+\.\d+(?:[eE][-+]?\d+)?|-?\d+")
REPLACEMENTS = [b"1e308", b"-1e308", b"1e-320", b"0", b"-0.0", b"nan", b"inf", b"9" * 400, b"x", b"", b"1000000000"]


@pytest.fixture(scope="module")
def originals(tmp_path_factory) -> dict[str, bytes]:
    folder = tmp_path_factory.mktemp("written")
    spec = parse_spec(SPEC_C, "c")
    out = {}
    for suffix in SUFFIXES:
        path = folder / f"c{suffix}"
        export(path, spec.placed("c"), spec=spec)
        out[suffix] = path.read_bytes()
    return out


@st.composite
def mutation(draw, size: int):
    how = draw(st.sampled_from(["flip", "delete", "repeat", "cut", "number", "number", "number"]))
    a = draw(st.integers(0, max(size - 1, 0)))
    b = min(size, a + draw(st.integers(1, 400)))
    return how, a, b, draw(st.integers(0, 255)), draw(st.sampled_from(REPLACEMENTS)), draw(st.integers(0, 10**6))


def _mutate(data: bytes, how, a, b, byte, replacement, pick) -> bytes:
    if how == "flip":
        return data[:a] + bytes([byte]) + data[a + 1:]
    if how == "delete":
        return data[:a] + data[b:]
    if how == "repeat":
        return data[:b] + data[a:b] * 3 + data[b:]
    if how == "cut":
        return data[:a]
    numbers = list(NUMBER.finditer(data))
    if not numbers:
        return data
    m = numbers[pick % len(numbers)]
    return data[:m.start()] + replacement + data[m.end():]


def _run(path: Path) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(["analyze", str(path), "--json"])
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_the_written_files_are_analysed(tmp_path, originals, suffix):
    path = tmp_path / f"c{suffix}"
    path.write_bytes(originals[suffix])
    code, out, err = _run(path)
    assert code == 0 and err == "", err
    summary = json.loads(out)
    assert summary["kind"] and math.isfinite(summary["length"])


@pytest.mark.slow  # 6 formats: about 4 s of CPU
@pytest.mark.parametrize("suffix", SUFFIXES)
def test_mutated_files_are_a_summary_or_one_line(tmp_path_factory, originals, suffix):
    data = originals[suffix]

    @FUZZ
    @given(change=mutation(len(data)))
    def check(change):
        path = tmp_path_factory.mktemp("m") / f"m{suffix}"
        path.write_bytes(_mutate(data, *change))
        code, out, err = _run(path)
        if code == 0:
            assert err == ""
            summary = json.loads(out)  # strict JSON: no NaN, no infinity
            assert math.isfinite(summary["length"]) and summary["length"] > 0
        else:
            assert code == 2 and out == "", (code, err)
            assert err.startswith("easement: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
            assert "m" + suffix in err, err  # names the file
            assert len(err) < 2000, err  # a long input is quoted by a short prefix

    check()
