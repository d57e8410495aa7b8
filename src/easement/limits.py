r"""The documented bounds on what easement accepts: one definition for the Python API, the command line and the web.

Every number of a spec file or a web request is either 0 or of a magnitude
between :attr:`Limits.min_magnitude` and :attr:`Limits.max_magnitude` (1e-12
to 1e9); :class:`~easement.conditions.Conditions` applies the upper bound to
every value and the lower one to Δ, which it divides by (a computed angle of
1e-15 degrees is harmless there):
metres, degrees, km/h, 1/m and 1/m² of real roads and railways lie well
inside, and double precision computes the designs there with room to spare
(beyond it, Δ² or v³ overflow and tan θ loses its digits).  Counts and sizes
are bounded so that no input costs unbounded time or memory: the degree and
knots of a design, the PIs and VPIs of a route, the rows of a setting-out
table, the samples a view draws, and, for the readers, the size of a file and
the control points and knots of the curve in it.

:data:`LIMITS` is what :func:`easement.design`, the spec readers, the file
readers, ``easement`` on the command line and ``easement serve`` use unless
given others; :func:`dataclasses.replace` makes a :class:`Limits` with other
values (the readers and the web application take ``limits=``).

>>> LIMITS.max_magnitude, LIMITS.max_pis
(1000000000.0, 20000)
>>> check_magnitude("delta", 1e-300)
Traceback (most recent call last):
...
easement.errors.EasementError: delta = 1e-300 is outside easement's range of numbers: give 0 or a magnitude from 1e-12 to 1e+09
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass, fields

from .errors import EasementError

__all__ = ["Limits", "LIMITS", "check_magnitude", "check_magnitudes", "shown", "over_limit", "MAX_DEPTH",
           "MAX_TRANSITION_LENGTH", "MAX_TURNING", "MAX_CROSS_SLOPE_PERCENT", "MAX_HALF_WIDTH"]

#: Deepest nesting of tables and lists in a spec or design file (a real spec nests 3 levels).
MAX_DEPTH = 32

#: The longest transition of a family (m), whatever the spec: its positions are a quadrature of panels of at most
#: 50 m (:data:`easement.kernels.spiral.PANEL_WIDTH`), so its cost is bounded (:class:`easement.families.Spiral`).
MAX_TRANSITION_LENGTH = 100_000.0
#: The largest max |κ| · L of a family's curvature law (rad): far past any real transition (1 km at R = 50 m, the
#: edge of what the families are accurate for, is 20), it bounds the quadrature's panels, which are no wider than
#: 1/max |κ|, at about 100 (the Viennese bend's cant term on a very short bend would otherwise ask for any number).
MAX_TURNING = 100.0
#: The steepest cross slope (superelevation, crown) a spec may give, percent: above the Green Book's largest
#: e_max of 12 % with room, and far from the 100 % at which a slope is no road's (issue 13, [superelevation]).
MAX_CROSS_SLOPE_PERCENT = 20.0
#: The widest half carriageway of a spec's [superelevation] (centreline to edge), m: ten lanes of 5 m.
MAX_HALF_WIDTH = 50.0


@dataclass(frozen=True)
class Limits:
    """Bounds on one input, so that none can exhaust the machine.

    Parameters
    ----------
    max_magnitude, min_magnitude : float
        Every number of a spec, of :class:`~easement.conditions.Conditions`
        and of an alignment is 0 or has a magnitude in [min_magnitude,
        max_magnitude] (1e-12 to 1e9).
    max_degree : int
        Largest polynomial degree of a transition (the paper's cases need ≤ 7),
        and of a curve read from a file.
    max_interior_knots : int
        Most B-spline interior knots of a design.
    max_samples : int
        Most sample points of one curve drawn or evaluated by a view.
    max_points : int
        Most abscissae or stations in one analysis request.
    max_pis : int
        Most PIs in one alignment (a 1000 km railway has a few thousand).
    max_vpis : int
        Most VPIs in one profile.
    max_rows : int
        Most rows of a setting-out table (CSV export, ``--interval``): 200 km at 1 m.
    max_file_bytes : int
        Largest file a reader takes, bytes (64 MiB).
    max_control_points : int
        Most control points of a curve read from a file (10,000: ``easement
        analyze`` of a parametric curve costs about a millisecond of CPU per
        control point; a transition has tens).
    max_knots : int
        Most knots (with their multiplicities) of a curve read from a file.
    max_entities : int
        Most entity instances of a STEP file and Directory Entries of an
        IGES file read (a CAD model of 64 MiB has about a million).
    max_approximation_spans : int
        Most knot spans of the lower-degree spline approximations in one
        drawing (``--dxf-max-degree``: a cubic in place of a quintic, for
        CAD programs limited to cubic splines); a tolerance that needs more is
        refused as too tight.  Below ``max_control_points``, so that the
        drawing reads back.
    max_body_bytes : int
        Web only: largest request body, bytes (a spec file is a few kB).
    max_request_seconds : float
        Web only: seconds one request may compute (wall-clock, in its own
        worker process) or wait for a free worker before it is answered 503.
    max_drawing_points : int
        Web only: most points of one drawing answer (the alignment view's
        samples over all its elements), so that an answer stays a few MB.
    """

    max_magnitude: float = 1e9
    min_magnitude: float = 1e-12
    max_degree: int = 20
    max_interior_knots: int = 32
    max_samples: int = 2000
    max_points: int = 10_000
    max_pis: int = 20_000
    max_vpis: int = 20_000
    max_rows: int = 200_000
    max_file_bytes: int = 64 * 1024 * 1024
    max_control_points: int = 10_000
    max_knots: int = 10_200
    max_entities: int = 1_000_000
    max_approximation_spans: int = 9_000
    max_body_bytes: int = 1024 * 1024
    max_request_seconds: float = 10.0
    max_drawing_points: int = 200_000

    def as_dict(self) -> dict:
        """The limits by name, JSON-ready (what ``GET /api/limits`` answers)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


#: The limits easement uses unless given others.
LIMITS = Limits()


def shown(value, width: int = 40) -> str:
    """A number or text for a message, never longer than about ``width`` characters.

    A long input (a 200,000-digit integer, a megabyte string) is quoted by its
    first characters and its size, so that a message stays one short line.

    >>> shown(10**50)
    'an integer of 51 digits'
    >>> shown("x" * 100)
    "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxx…' (100 characters)"
    >>> shown(0.1)
    '0.1'
    """
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, int):
        if abs(value) >= 10**18:
            return f"an integer of {_digits(value)} digits"
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}" if abs(value) >= 1e9 or (value != 0 and abs(value) < 1e-6) else repr(value)
    text = value if isinstance(value, str) else repr(value)
    if len(text) > width:
        return f"{text[:30]!r}"[:-1] + f"…' ({len(text)} characters)"
    return repr(value) if isinstance(value, str) else text


def _digits(value: int) -> int:
    # len(str(n)) is quadratic in the digits (and refused beyond 4300 by Python): count from the bits.
    size = abs(value)
    digits = max(1, int(size.bit_length() * 0.30102999566398120))
    while size >= 10**digits:
        digits += 1
    while digits > 1 and size < 10 ** (digits - 1):
        digits -= 1
    return digits


def check_magnitude(field: str, value, limits: Limits = LIMITS, error: type[EasementError] = EasementError,
                    *, prefix: str = "", lower: bool = True) -> None:
    """Refuse a real number that is neither 0 nor of a magnitude in [min_magnitude, max_magnitude].

    With ``lower=False`` only the upper bound applies: the core takes a
    computed angle or offset of 1e-15 (harmless: nothing divides by it), and
    applies the lower bound to the lengths it divides by (Δ).  Spec files and
    the web apply both bounds to every number.

    Non-numbers, NaN and the infinities (a radius may be ``inf``) are left to
    the caller's type and finiteness checks; an integer beyond the float range
    is refused.  The message names ``field`` (with ``prefix``, a file name,
    before it), and so does the error's ``field`` (without the prefix).
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return
    try:
        size = abs(float(value))
    except OverflowError:  # an integer beyond the float range
        size = math.inf
    else:
        if not math.isfinite(size):
            return
    if size != 0 and not ((limits.min_magnitude <= size or not lower) and size <= limits.max_magnitude):
        raise error(f"{prefix}{field} = {shown(value)} is outside easement's range of numbers: give 0 or a "
                    f"magnitude from {limits.min_magnitude:g} to {limits.max_magnitude:g}", field=field, value=value)


def check_magnitudes(value, limits: Limits = LIMITS, error: type[EasementError] = EasementError, *,
                     prefix: str = "", path: str = "", skip=()) -> None:
    """:func:`check_magnitude` for every number in a parsed spec (tables and lists, iteratively).

    Also refuses nesting deeper than :data:`MAX_DEPTH`.  ``skip`` names
    top-level keys whose numbers are not spec quantities (none by default).
    Paths in messages use the spec's spelling: ``start.angle``, ``pi[2].radius``.
    """
    stack = [(value, path, 0)]
    while stack:
        item, where, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise error(f"{prefix}{where or 'the spec'} is nested more than {MAX_DEPTH} levels deep; "
                        "a spec holds tables of numbers, not deeper structures")
        if isinstance(item, Mapping):
            for key, child in item.items():
                if depth == 0 and key in skip:
                    continue
                stack.append((child, f"{where}.{key}" if where else str(key), depth + 1))
        elif isinstance(item, list):
            for i, child in enumerate(item):
                stack.append((child, f"{where}[{i}]", depth + 1))
        else:
            check_magnitude(where or "value", item, limits, error, prefix=prefix)


def over_limit(field: str, limits: Limits, unit: str = "") -> str:
    """The end of a message that refuses a count: which limit, its value, how to raise it.

    >>> over_limit("max_control_points", LIMITS)
    'more than the limit max_control_points = 10000 (a reader reads more with limits=dataclasses.replace(easement.limits.LIMITS, max_control_points=...))'
    """
    value = getattr(limits, field)
    return (f"more than the limit {field} = {value}{unit} (a reader reads more with "
            f"limits=dataclasses.replace(easement.limits.LIMITS, {field}=...))")
