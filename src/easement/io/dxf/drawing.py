r"""What the DXF writers of one transition (:mod:`.curve`) and of a route (:mod:`.route`) share.

The package's internal API: the DXF version, a new drawing in metres
(:func:`new_drawing`), an exact SPLINE (:func:`add_spline`), the atomic save
with the opening view (:func:`save_drawing`), the approximation of curves of
high degree for CAD programs limited to cubics (:func:`approximation_options`,
:func:`mark_approximation`, :func:`state_approximations`,
:func:`approximation_note`), the report of a drawing's approximating SPLINEs
(:func:`spline_report`) and the checks of the writers' arguments.
"""

from __future__ import annotations

import numpy as np

from ...approximation import DEFAULT_TOLERANCE, Approximation, check_max_degree, check_tolerance
from ...errors import EasementError, FormatError
from ..atomic import atomic_path, file_path

__all__ = ["DXF_VERSION", "XDATA_APPID", "NOTE_PROPERTIES", "PARSE_ERRORS", "require_ezdxf", "flag",
           "approximation_options", "mark_approximation", "state_approximations", "approximation_note",
           "spline_report", "new_drawing", "add_spline", "save_drawing", "xyz"]

#: The DXF version written: R2013 (``AC1027``).
DXF_VERSION = "R2013"

#: Application name of the XDATA on an approximating SPLINE.
XDATA_APPID = "EASEMENT"
#: Custom header properties stating the approximation of a drawing: (max degree, tolerance m, deviation m, note).
NOTE_PROPERTIES = ("easement_spline_max_degree", "easement_spline_tolerance", "easement_spline_deviation",
                   "easement_spline_note")

# What ezdxf's parser raises on a malformed file: DXFStructureError and the other
# DXFError subclasses, OSError ("not a DXF file"), and plain Python errors from
# deep inside the tag loader (StopIteration on a file cut short, ValueError, ...).
#: What ezdxf raises on a damaged or hostile file besides its own DXFError (found by tests/test_analyze_fuzz.py:
#: an "inf" group value is an OverflowError, a mutated $DWGCODEPAGE a LookupError, ...).
PARSE_ERRORS = (OSError, StopIteration, ValueError, TypeError, LookupError, AttributeError, ArithmeticError,
                 IndexError, RecursionError, UnicodeError)


def require_ezdxf():
    """Import ezdxf; :class:`EasementError` with the install hint if it is missing."""
    try:
        import ezdxf
        import ezdxf.appsettings  # noqa: F401
        import ezdxf.zoom  # noqa: F401
    except ImportError:
        raise EasementError("DXF files need ezdxf: pip install 'easement[dxf]'") from None
    return ezdxf



def flag(name: str, value) -> bool:
    """``value`` if it is a bool (numpy's too), else :class:`EasementError` naming ``name``."""
    if not isinstance(value, (bool, np.bool_)):
        raise EasementError(f"{name} = {value!r} must be True or False")
    return bool(value)


def approximation_options(max_degree, spline_tolerance, *, families: bool = False) -> tuple[int | None, float | None]:
    """Checked ``max_degree`` and ``spline_tolerance`` of a DXF writer: ``(None, None)`` or ``(degree, m)``.

    ``spline_tolerance`` defaults to :data:`~easement.approximation.DEFAULT_TOLERANCE`.
    It governs the curves written in place of those above ``max_degree`` and,
    when the drawing has ``families`` (transitions of a non-polynomial family,
    always written as certified B-splines), those B-splines: without
    ``max_degree`` it is then ``(None, m)``; with neither it is an error (it
    would do nothing).
    """
    if max_degree is None:
        if spline_tolerance is None:
            return None, None
        if not families:
            raise EasementError(f"spline_tolerance = {spline_tolerance!r} m applies only with max_degree "
                                "(--dxf-max-degree), which is not given, or to the B-splines of family transitions "
                                "(clothoid, bloss, ...), which the drawing has none of", field="spline_tolerance",
                                value=spline_tolerance)
        return None, check_tolerance(spline_tolerance, "spline_tolerance")
    degree = check_max_degree(max_degree, "max_degree")
    tolerance = DEFAULT_TOLERANCE if spline_tolerance is None else check_tolerance(spline_tolerance,
                                                                                   "spline_tolerance")
    return degree, tolerance


def mark_approximation(doc, spline, approximation: Approximation) -> None:
    """Attach the XDATA of :data:`XDATA_APPID` to an approximating SPLINE (see the module documentation)."""
    if XDATA_APPID not in doc.appids:
        doc.appids.new(XDATA_APPID)
    spline.set_xdata(XDATA_APPID, [
        (1000, "approximation"),
        (1070, int(approximation.design_degree)),
        (1040, float(approximation.tolerance)),
        (1040, float(approximation.deviation)),
        (1040, float(approximation.x)),
    ])


def state_approximations(doc, approximations, max_degree: int, tolerance: float, note: str, height: float,
                         layer: str, colour: int) -> None:
    """State the approximations of a drawing in its header properties and, if any, in a TEXT note.

    The custom header properties :data:`NOTE_PROPERTIES` get ``max_degree``,
    ``tolerance`` (m), the largest deviation (m, 0 if every curve is exact)
    and ``note``; when a curve was approximated, ``note`` is also written as
    a TEXT ``height`` m high on ``layer`` (colour ``colour``), below the lower
    left corner of what the drawing holds so far.
    """
    import ezdxf.bbox

    deviation = max((a.deviation for a in approximations), default=0.0)
    for key, value in zip(NOTE_PROPERTIES, (str(max_degree), repr(float(tolerance)), repr(float(deviation)), note)):
        doc.header.custom_vars.append(key, value)
    if not any(not a.exact for a in approximations):
        return
    msp = doc.modelspace()
    box = ezdxf.bbox.extents(msp)
    if layer not in doc.layers:
        doc.layers.add(layer, color=colour)
    text = msp.add_text(note, height=height, dxfattribs={"layer": layer})
    text.set_placement((box.extmin.x, box.extmin.y - 2.0 * height, 0.0))


def approximation_note(path) -> str | None:
    """The approximation note of a DXF file easement wrote (``easement_spline_note``), or ``None``.

    What ``easement design`` and ``easement alignment`` print for a ``.dxf``
    export with ``--dxf-max-degree``.
    """
    return _read_drawing(path).header.custom_vars.get(NOTE_PROPERTIES[3])


def _read_drawing(path):
    """The ezdxf document of a DXF file; :class:`FormatError` naming it if it cannot be read."""
    ezdxf = require_ezdxf()
    name = file_path(path)
    try:
        return ezdxf.readfile(name)
    except (ezdxf.DXFError, *PARSE_ERRORS) as err:
        raise FormatError(f"{name!r} is not a readable DXF file: {str(err).strip() or type(err).__name__}") from None


def spline_report(path) -> str | None:
    """One line on the SPLINEs of a DXF file easement wrote that approximate the design, or ``None`` if none does.

    Counted from each SPLINE's XDATA of :data:`XDATA_APPID`: ``approximation``
    (a curve above ``max_degree``) and ``family`` (a family transition's
    certified B-spline: every family but the cubic parabolas, which are
    polynomials and written exactly); the largest certified deviation is the
    largest of their XDATA.  ``easement alignment --export road.dxf`` prints it
    for each drawing.
    """
    from ...approximation import metres
    from ...families import FAMILIES, GraphLaw

    splines = list(_read_drawing(path).modelspace().query("SPLINE"))
    found = {"approximation": [], "family": []}
    for spline in splines:
        if not spline.has_xdata(XDATA_APPID):
            continue
        tags = spline.get_xdata(XDATA_APPID)
        kind = tags[0].value
        if kind == "family" and isinstance(FAMILIES.get(tags[1].value), GraphLaw):
            continue  # a cubic parabola: its polynomial, exactly
        if kind in found:
            found[kind].append((float(tags[2].value), float(tags[3].value)))  # (tolerance, deviation)
    approximated = found["approximation"] + found["family"]
    if not approximated:
        return None
    parts = [f"{len(v)} {what}" for v, what in ((found["family"], "family transitions (certified B-splines)"),
                                                (found["approximation"], "above the maximum degree")) if v]
    tolerance = max(t for t, _ in approximated)
    return (f"{len(approximated)} of {len(splines)} SPLINEs are approximations ({', '.join(parts)}), certified max "
            f"deviation {metres(max(d for _, d in approximated))} m (tolerance {tolerance:g} m)")


def new_drawing(ezdxf):
    """A new DXF document as easement writes them: R2013, metres, metric, decimal units.

    ``$INSUNITS = 6`` (metres), ``$MEASUREMENT = 1`` (metric), ``$LUNITS = 2``
    (decimal).  Shared by :func:`write_dxf` and :mod:`easement.io.alignment_dxf`.
    """
    doc = ezdxf.new(DXF_VERSION, units=6)  # $INSUNITS = 6 (metres), $MEASUREMENT = 1
    doc.header["$MEASUREMENT"] = 1
    doc.header["$LUNITS"] = 2  # decimal
    return doc


def add_spline(msp, degree: int, knots, control_points, dxfattribs: dict):
    """Add an exact planar SPLINE: ``degree``, the full knot vector as given, control points ``(n, 2)`` (z = 0).

    No weights (a polynomial spline), no fit points, flags = 8 (planar),
    extrusion (0, 0, 1).  Returns the entity.
    """
    from ezdxf.entities import Spline

    spline = msp.add_spline(dxfattribs=dxfattribs)
    spline.dxf.degree = int(degree)
    spline.knots = np.asarray(knots, dtype=float).tolist()
    spline.control_points = xyz(np.asarray(control_points, dtype=float))
    spline.dxf.flags = Spline.PLANAR
    spline.dxf.extrusion = (0.0, 0.0, 1.0)
    return spline


def save_drawing(ezdxf, doc, name: str) -> None:
    """Set the extents and the opening view to the drawing, and write it atomically to ``name``.

    ``$EXTMIN``/``$EXTMAX`` and the model-space view are the drawing's
    extents (so the drawing is on screen when it opens, however large its map
    coordinates); an :class:`OSError` becomes an :class:`EasementError`
    naming the file.
    """
    extents = ezdxf.appsettings.update_extents(doc)  # $EXTMIN, $EXTMAX
    ezdxf.zoom.center(doc.modelspace(), extents.center, 1.1 * extents.size)  # the view that opens
    try:
        with atomic_path(name) as tmp:
            with open(tmp, "w", encoding=doc.output_encoding, errors="dxfreplace") as stream:
                doc.write(stream)
    except OSError as err:
        raise EasementError(f"cannot write DXF file {name!r}: {err.strerror or err}") from None


def xyz(points: np.ndarray) -> list[tuple[float, float, float]]:
    """Plan points ``(n, 2)`` as DXF points with z = 0."""
    return [(float(e), float(n), 0.0) for e, n in points]
