"""The error tree of easement: every problem a user can cause is an `EasementError`.

All errors subclass :class:`ValueError` too, so code that already catches
``ValueError`` keeps working.  Messages name the field, the value and what
would be valid; the command line prints them as one line.
"""

from __future__ import annotations

__all__ = [
    "EasementError",
    "ConditionError",
    "DegreeError",
    "KnotError",
    "SpecError",
    "DomainError",
    "LayoutError",
    "FormatError",
]


class EasementError(ValueError):
    """Base class of every error easement raises on bad input."""


class ConditionError(EasementError):
    """An endpoint condition is out of range, missing what it needs, or inconsistent."""


class DegreeError(EasementError):
    """A requested degree or knot count does not match the number of conditions."""


class KnotError(EasementError):
    """A knot vector is not a valid clamped knot vector."""


class SpecError(EasementError):
    """A spec file is missing, unreadable, or has an unknown or badly typed key."""


class DomainError(EasementError):
    """An abscissa, station or parameter lies outside the curve's domain."""


class LayoutError(EasementError):
    """An alignment cannot be laid out as specified (the message names the PI or VPI)."""


class FormatError(EasementError):
    """A file to read is missing or unreadable, or holds no curve or alignment easement can read.

    Raised by the readers (DXF, STEP, IGES, LandXML, design JSON); the message
    names the file, and the entity or element where the problem is.
    """
