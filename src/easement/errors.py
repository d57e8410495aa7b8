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
    "ConvergenceWarning",
]


class EasementError(ValueError):
    """Base class of every error easement raises on bad input.

    ``field`` is the path of the input at fault where it is known, in the
    spelling of the spec file (``"start.angle"``, ``"pi[2].entry.length"``,
    ``"profile.vpi[1].length"``), and ``value`` the value found there; both are
    ``None`` otherwise.  The web API returns ``field`` in its error body, so that
    the page can put the message next to its input.

    >>> error = EasementError("angle = 120 deg must lie in (-90, 90) deg", field="angle", value=120.0)
    >>> error.at("start").field, error.value, str(error)
    ('start.angle', 120.0, 'angle = 120 deg must lie in (-90, 90) deg')
    >>> EasementError("radius = 0 m ...", field="[2].radius").at("pi").field
    'pi[2].radius'
    """

    def __init__(self, message: str, *, field: str | None = None, value=None):
        super().__init__(message)
        self.field = field
        self.value = value

    def at(self, prefix: str) -> "EasementError":
        """The same error, of the same class and message, with ``prefix`` put in front of its ``field``.

        A parser that knows where it is (``pi[2]``) calls this on an error
        raised by a lower layer that knew only the key (``entry.length``).
        """
        if not self.field:
            field = prefix
        elif self.field.startswith("["):
            field = prefix + self.field
        else:
            field = f"{prefix}.{self.field}"
        error = type(self).__new__(type(self))
        EasementError.__init__(error, str(self), field=field, value=self.value)
        error.__cause__, error.__context__ = self.__cause__, self.__context__
        return error

    def with_field(self, field: str | None) -> "EasementError":
        """The same error, of the same class, message and value, naming ``field`` in place of its own.

        For an error of a lower layer whose own key means nothing to the
        user: the design of a curve whose conditions a layout computed names
        ``start.angle``, no key of a spec; the PI or VPI is (None: no field).

        >>> error = EasementError("angle = 120 deg must lie in (-90, 90) deg", field="start.angle", value=120.0)
        >>> renamed = error.with_field("profile.vpi[2]")
        >>> type(renamed).__name__, renamed.field, renamed.value, str(renamed) == str(error)
        ('EasementError', 'profile.vpi[2]', 120.0, True)
        >>> SpecError("...", field="end.y").with_field(None).field is None
        True
        """
        out = type(self).__new__(type(self))
        EasementError.__init__(out, str(self), field=field, value=self.value)
        return out

    def __reduce__(self):  # keep field and value across processes (the web's workers)
        return _rebuild, (type(self), str(self), self.field, self.value)


def _rebuild(cls, message, field, value):
    error = cls.__new__(cls)
    EasementError.__init__(error, message, field=field, value=value)
    return error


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


class ConvergenceWarning(UserWarning):
    """An iteration stopped at its limit before meeting its tolerance; the best estimate is returned.

    Raised as a warning (not an error) by the quadratures and inversions of
    :mod:`easement.kernels`; for transition curves of easement's range of
    numbers it does not happen.  ``warnings.simplefilter("error", ConvergenceWarning)``
    turns it into an exception.
    """
