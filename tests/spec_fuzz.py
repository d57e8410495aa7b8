"""The check every spec fuzz makes through the command line, in-process: exit 0, or exit 2 with one line naming the
field that the same error carries through the API (shared by the [superelevation] and [cant] fuzz tests)."""

import contextlib
import io
import re
from pathlib import Path

import pytest

from easement.cli import main
from easement.errors import EasementError


def run_alignment(path: Path) -> tuple[int, str, str]:
    """``easement alignment PATH`` in-process: (exit status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["alignment", str(path)])
    return code, out.getvalue(), err.getvalue()


def check_exits_naming_the_field(path: Path, api) -> None:
    """Exit 0 (stderr empty or warnings), or exit 2 with one line ``easement: error: ...`` in which the field of
    the EasementError that ``api(path)`` raises appears (whole, or its last key)."""
    code, out, err = run_alignment(path)
    assert code in (0, 2), (code, err)
    if code == 0:
        assert err == "" or "warning" in err.lower()
        return
    assert out == "" and err.startswith("easement: error: ") and err.count("\n") == 1, err
    try:
        api(path)
    except EasementError as error:
        assert error.field, err
        leaf = re.sub(r"\[\d+\]$", "", error.field.split(".")[-1])
        assert error.field in err or leaf in err, (error.field, err)
    else:
        pytest.fail(f"the CLI failed but the API did not: {err}")
