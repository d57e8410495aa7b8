"""The ``--json`` output of every example is the one recorded in ``tests/data/examples/``, digit for digit.

The restructuring to come (one engine for the single curve and the batch, one
setting-out table) must not change what a user gets: ``easement design --json``
for each transition spec in ``examples/`` and ``easement alignment --json``
for each alignment spec are compared with their recorded JSON, every float to
the last bit (JSON's shortest round-trip spelling).  The record was made from
the code as of issue 10, whose tests check those numbers against the paper's
tables, scipy, OpenCascade, IfcOpenShell and ezdxf.  A change that is meant
to change an output records it again, deliberately::

    EASEMENT_RECORD_EXAMPLES=1 .venv/bin/python -m pytest tests/test_example_outputs.py

and says so in its commit.
"""

from __future__ import annotations

import io
import json
import os
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from easement.cli import main
from easement.io.mapping import read_mapping, spec_kind

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))
RECORDED = Path(__file__).resolve().parent / "data" / "examples"
RECORD = os.environ.get("EASEMENT_RECORD_EXAMPLES") == "1"


def _command(path: Path) -> str:
    mapping, _ = read_mapping(path)
    return "alignment" if spec_kind(mapping) == "alignment" else "design"


def _output(path: Path) -> tuple[str, dict]:
    command = _command(path)
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main([command, str(path), "--json"])
    assert code == 0 and err.getvalue() == "", err.getvalue()
    return command, json.loads(out.getvalue())


def test_every_example_has_a_record():
    assert EXAMPLES, "no examples found"
    if not RECORD:
        missing = [p.name for p in EXAMPLES if not (RECORDED / f"{p.stem}.json").exists()]
        assert not missing, f"no recorded output for {missing}; record with EASEMENT_RECORD_EXAMPLES=1"


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_json_output_is_the_recorded_one(path):
    command, output = _output(path)
    record = RECORDED / f"{path.stem}.json"
    if RECORD:
        RECORDED.mkdir(parents=True, exist_ok=True)
        record.write_text(json.dumps({"command": command, "output": output}, indent=1, allow_nan=False) + "\n")
    recorded = json.loads(record.read_text())
    assert recorded["command"] == command
    assert output == recorded["output"]  # floats compared exactly: the shortest repr round-trips bit for bit


def test_a_changed_number_is_noticed(tmp_path):
    # The comparison can fail: one ordinate off by one unit in the last place is a difference.
    command, output = _output(ROOT / "examples" / "case_c.toml")
    recorded = json.loads((RECORDED / "case_c.json").read_text())["output"]
    x, y = recorded["control_points"][2]
    bumped = json.loads(json.dumps(recorded))
    bumped["control_points"][2] = [x, float.__add__(y, y * 2.0**-52)]
    assert output == recorded and output != bumped
