"""Files of keys and values (TOML, JSON): reading them, and showing their values in messages.

Shared by every file easement reads as a mapping — design specs
(:mod:`easement.io.spec`), alignment specs (:mod:`easement.alignment.spec`),
design JSON (:mod:`easement.io.design_json`) — and by the web API, which
receives the same text without a file.  A problem is the caller's error class
with a one-line message that starts with the file's name.

>>> parse_mapping('delta = 559.0\\n[start]\\nangle = 18.4', "toml", "case_c.toml")
{'delta': 559.0, 'start': {'angle': 18.4}}
>>> parse_mapping('{"delta": 1, "delta": 2}', "json", "spec.json")
Traceback (most recent call last):
...
easement.errors.SpecError: spec.json: invalid JSON: key 'delta' is given twice
>>> show("bezier"), show(1.5), kind([1]), is_number(True)
('"bezier"', '1.5', 'a list', False)
"""

from __future__ import annotations

import json
import os
import tomllib
from collections.abc import Mapping
from pathlib import Path

from ..errors import EasementError, SpecError

__all__ = ["SYNTAXES", "parse_mapping", "read_mapping", "show", "kind", "is_number"]

#: File syntaxes and the suffix of each.
SYNTAXES = {"toml": ".toml", "json": ".json"}


def show(value) -> str:
    """A value as the user wrote it (TOML/JSON spelling for strings and booleans)."""
    if isinstance(value, (bool, str)):
        return json.dumps(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, Mapping):
        return "a table"
    try:
        return json.dumps(value)
    except (TypeError, ValueError):
        return str(value)


def kind(value) -> str:
    """What a value is, in words ("a string", "a table", ...), for messages."""
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a float"
    return f"a {type(value).__name__}"


def is_number(value) -> bool:
    """True for an int or float that is not a boolean."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


class _DuplicateKey(Exception):
    pass


def _unique_keys(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(key)
        out[key] = value
    return out


def _huge_integer(value, path: str = ""):
    """``(path, digits)`` of the first integer beyond 64 bits in a parsed file (JSON has no bound), or None."""
    if isinstance(value, dict):
        for key, item in value.items():
            found = _huge_integer(item, f"{path}.{key}" if path else str(key))
            if found:
                return found
    elif isinstance(value, list):
        for i, item in enumerate(value):
            found = _huge_integer(item, f"{path}[{i}]")
            if found:
                return found
    elif isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 2**63:
        return path, len(str(abs(value)))
    return None


def parse_mapping(data: bytes | str, syntax: str, name: str, *, error: type[EasementError] = SpecError):
    """The keys and values of a file's contents (``syntax`` ``"toml"`` or ``"json"``), called ``name`` in messages.

    Text that is not UTF-8, a syntax error (with its line and column), a JSON
    key given twice, nesting too deep and an integer beyond 64 bits are
    ``error``; the caller checks what the mapping holds.
    """
    if syntax not in SYNTAXES:
        raise error(f"syntax = {syntax!r} is not known; valid: {', '.join(map(repr, SYNTAXES))}")
    if isinstance(data, bytes):
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as problem:
            raise error(f"{name}: not UTF-8 text (byte {problem.start}); save the file as UTF-8") from None
    else:
        text = data.removeprefix("\ufeff")
    if syntax == "toml":
        try:
            mapping = tomllib.loads(text)
        except tomllib.TOMLDecodeError as problem:
            raise error(f"{name}: invalid TOML: {' '.join(str(problem).split())}") from None
    else:
        try:
            mapping = json.loads(text, object_pairs_hook=_unique_keys)
        except json.JSONDecodeError as problem:
            raise error(f"{name}: invalid JSON: {problem.msg} (at line {problem.lineno}, column {problem.colno})") from None
        except _DuplicateKey as problem:
            raise error(f"{name}: invalid JSON: key {problem.args[0]!r} is given twice") from None
        except RecursionError:
            raise error(f"{name}: invalid JSON: nested too deeply") from None
    where = _huge_integer(mapping)
    if where is not None:
        raise error(f"{name}: {where[0]} = an integer of {where[1]} digits is too large for a number of this file; "
                    "numbers here are 64-bit (integers up to 2^63, floats up to 1.8e308)")
    return mapping


def read_mapping(path: str | os.PathLike, *, what: str = "spec file", suffixes=tuple(SYNTAXES.values()),
                 error: type[EasementError] = SpecError) -> tuple[dict, str]:
    """Read a TOML or JSON file (by suffix) into a mapping: ``(mapping, name)``.

    A missing or unreadable file and a suffix not in ``suffixes`` are ``error``
    with a one-line message that calls the file ``what``; the contents are
    parsed by :func:`parse_mapping`.
    """
    path = Path(path)
    name = str(path)
    suffix = path.suffix.lower()
    if suffix not in suffixes:
        raise error(f"{what} {name!r} has suffix {path.suffix or '(none)'!r}; valid suffixes: {', '.join(suffixes)}")
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise error(f"{what} {name!r} does not exist") from None
    except IsADirectoryError:
        raise error(f"{what} {name!r} is a folder, not a file") from None
    except OSError as problem:
        raise error(f"cannot read {what} {name!r}: {problem.strerror or problem}") from None
    syntax = "toml" if suffix == ".toml" else "json"
    return parse_mapping(data, syntax, name, error=error), name
