"""The field readers of the route spec files: a key checked, a table, a number, a choice or a station of a file.

One rule for each kind of field, shared by the readers of an alignment spec
(:mod:`easement.app.alignment_spec`), its ``[[element]]`` tables
(:mod:`easement.app.element_spec`), its ``[superelevation]``
(:mod:`easement.app.superelevation_spec`) and its ``[cant]`` segments
(:mod:`easement.app.cant_spec`).  Each reader takes the value as the file
gives it (TOML or JSON: a number is an integer or a float, never a boolean)
and the spec path of the field (``pi[2].entry.length``); a value it refuses
is a :class:`~easement.errors.SpecError` whose ``field`` is that path and
whose ``value`` is the value, with a one-line message that shows the value
in the file's spelling and says what would be valid.

>>> read_number(110, "pi[0].entry.length", "m", positive=True)
110.0
>>> read_station("1+234.5", "start_station")
1234.5
>>> read_choice("clothiod", "pi[0].entry.family", ("polynomial", "clothoid"))
Traceback (most recent call last):
...
easement.errors.SpecError: pi[0].entry.family = "clothiod" is not known; valid: "polynomial", "clothoid"; did you mean "clothoid"?
"""

from __future__ import annotations

import difflib
import json
import math
from collections.abc import Mapping

from .. import validate
from ..alignment.stationing import parse_station
from ..errors import EasementError, SpecError
from ..io.mapping import is_number, kind, show

__all__ = ["check_keys", "read_table", "require", "read_number", "read_choice", "read_station"]


def check_keys(table: Mapping, known, where: str, path: str = "") -> None:
    """Refuse a key of ``table`` that is not in ``known``, suggesting the closest known key.

    Parameters
    ----------
    table : Mapping
        A table of the file.
    known : sequence of str
        The keys it may hold.
    where : str
        Where the table is, for the message (``"in pi[0]"``, ``"at top level"``).
    path : str, optional
        The table's spec path; the field of an unknown key is ``path.key`` (the key alone at the top level).

    Raises
    ------
    SpecError
        For the first unknown key: ``did you mean ...?`` with the closest known key, else the valid keys.

    >>> check_keys({"raduis": 5}, ("radius", "easting"), "in pi[0]", "pi[0]")
    Traceback (most recent call last):
    ...
    easement.errors.SpecError: unknown key 'raduis' in pi[0]; did you mean 'radius'?
    """
    for key in table:
        if key in known:
            continue
        close = difflib.get_close_matches(str(key), known, n=1)
        hint = f"did you mean {close[0]!r}?" if close else f"valid keys: {', '.join(known)}"
        raise SpecError(f"unknown key {str(key)!r} {where}; {hint}", field=f"{path}.{key}" if path else str(key),
                        value=table[key])


def read_table(value, field: str, what: str) -> Mapping:
    """``value`` if it is a table (a mapping), else a SpecError at ``field`` asking for a table of ``what``.

    >>> read_table([1], "start", "easting and northing (m)")
    Traceback (most recent call last):
    ...
    easement.errors.SpecError: start = [1] is a list; give a table of easting and northing (m)
    """
    if not isinstance(value, Mapping):
        raise SpecError(f"{field} = {show(value)} is {kind(value)}; give a table of {what}", field=field, value=value)
    return value


def require(table: Mapping, key: str, path: str, where: str, what: str):
    """``table[key]``; a missing key is a SpecError naming ``where`` and ``what`` it holds, its field ``path.key``.

    >>> require({"northing": 0.0}, "easting", "start", "[start]", "m")
    Traceback (most recent call last):
    ...
    easement.errors.SpecError: missing key 'easting' in [start] (m)
    """
    if key not in table:
        raise SpecError(f"missing key {key!r} in {where} ({what})", field=f"{path}.{key}")
    return table[key]


def read_number(value, field: str, unit: str, *, positive: bool = False) -> float:
    """A finite number of the file in ``unit`` (> 0 with ``positive``), as a float.

    A value that is no number (a string, a boolean, a table) is a SpecError
    saying what the file gives instead; a number is then checked by
    :func:`easement.validate.finite` (or :func:`~easement.validate.positive`),
    the value shown in the file's spelling.

    >>> read_number(2, "e_max", "(a fraction)")
    2.0
    >>> read_number("100", "pi[0].radius", "m", positive=True)
    Traceback (most recent call last):
    ...
    easement.errors.SpecError: pi[0].radius = "100" is a string; give a number in m
    """
    if type(value) is float and (0.0 if positive else -math.inf) < value < math.inf:
        return value  # what the checks below return for a finite float (> 0)
    if not is_number(value):
        raise SpecError(f"{field} = {show(value)} is {kind(value)}; give a number in {unit}", field=field, value=value)
    return (validate.positive if positive else validate.finite)(field, value, unit, SpecError, show=show)


def read_choice(value, field: str, valid) -> str:
    """``value`` if it is one of the strings ``valid``, else a SpecError listing them (and the closest one).

    >>> read_choice(1, "pi[0].type", ("arc", "transition"))
    Traceback (most recent call last):
    ...
    easement.errors.SpecError: pi[0].type = 1 is an integer; valid: "arc", "transition"
    """
    if isinstance(value, str) and value in valid:  # the common case: no message to build
        return value
    options = ", ".join(json.dumps(v) for v in valid)
    if not isinstance(value, str):
        raise SpecError(f"{field} = {show(value)} is {kind(value)}; valid: {options}", field=field, value=value)
    if value not in valid:
        close = difflib.get_close_matches(value, valid, n=1)
        hint = f"; did you mean {json.dumps(close[0])}?" if close else ""
        raise SpecError(f"{field} = {show(value)} is not known; valid: {options}{hint}", field=field, value=value)
    return value


def read_station(value, field: str) -> float:
    """A station of the file in m: a finite number of metres, or text ``km+mmm.mmm``
    (:func:`~easement.alignment.stationing.parse_station`).

    >>> read_station(-12, "profile.vpi[0].station")
    -12.0
    >>> read_station("1+23", "start_station")
    Traceback (most recent call last):
    ...
    easement.errors.SpecError: start_station = "1+23" is not a station; write a number of metres or "km+mmm.mmm" (three digits after '+', e.g. "1+234.567")
    """
    if isinstance(value, str):
        try:
            return parse_station(value)
        except EasementError:
            raise SpecError(
                f"{field} = {show(value)} is not a station; write a number of metres or "
                "\"km+mmm.mmm\" (three digits after '+', e.g. \"1+234.567\")", field=field, value=value
            ) from None
    if not is_number(value):
        raise SpecError(
            f"{field} = {show(value)} is {kind(value)}; give a station: a number of metres or \"km+mmm.mmm\"",
            field=field, value=value
        )
    return validate.finite(field, value, "m", SpecError, show=show)
