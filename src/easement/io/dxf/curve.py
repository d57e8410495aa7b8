r"""DXF drawings of placed transition curves, and SPLINEs read back from DXF files (:mod:`easement.io.dxf`).

:func:`write_dxf` draws a :class:`~easement.placement.PlacedCurve` as an
**exact** DXF ``SPLINE`` in map coordinates (easting, northing, metres), with
optional companion layers; :func:`read_dxf` reads a SPLINE from any DXF file
into a :class:`~easement.nurbs.SplineData`, in metres.  Both use ezdxf, an
optional dependency (``pip install 'easement[dxf]'``), imported only when a
DXF file is written or read.

What :func:`write_dxf` writes
-----------------------------
* DXF **R2013** (``AC1027``), ezdxf's default version.  SPLINE, LINE and
  LWPOLYLINE have the same definition in R2013 and R2018, so the newer
  version would add nothing for these entities, while R2013 files open in more
  of the CAD programs and libraries still in use (AutoCAD 2013 and later, and
  the free readers, which lag behind the newest version).
* Units declared as metres: ``$INSUNITS = 6``, ``$MEASUREMENT = 1`` (metric),
  ``$LUNITS = 2`` (decimal).  ``$EXTMIN``/``$EXTMAX`` and the model-space view
  are set to the drawing's extents, so the curve is on screen when the file
  opens, however large its map coordinates.
* Layer ``TRANSITION`` (red): one SPLINE with the curve's degree, its full
  clamped knot vector, its control points in map coordinates (z = 0) and no
  fit points; flags = 8 (planar; not closed, not periodic, not rational: no
  weights are written, so they are all 1); extrusion (0, 0, 1), which ezdxf
  leaves out of the file because it is the DXF default.
* **Knot domain [0, Δ]**: the knots are Δ times the curve's knots on [0, 1],
  so the SPLINE parameter *is* the local abscissa x in metres; the point at
  parameter u is ``placed.point(u)`` and its station is ``curve.station(u)``.
  CAD programs expect a parameter measured in drawing units, close to arc
  length (here :math:`x \le s \le x \sec\theta_{max}`), and compare knots with
  an absolute knot tolerance (DXF group 42, default 1e-10): on [0, Δ] that is
  1e-10 m, while on [0, 1] it would be 1e-10 Δ.  ezdxf, for one, rounds knots
  to that tolerance before it evaluates a SPLINE: on [0, 1] this moves the
  points of the paper's case c cubic spline (Δ = 559 m, knots 1/3 and 2/3) by
  4e-9 m, on [0, Δ] by 7e-12 m.
* Optional layer ``TRANSITION_CONTROL`` (grey): the control polygon, an
  LWPOLYLINE.
* Optional layer ``TRANSITION_COMB`` (green): the curvature comb of
  :meth:`~easement.curves.TransitionCurve.comb`, each tooth a LINE from the
  curve to its tip (``comb_scale · |κ|`` metres long, on the convex side; teeth
  of zero length, where κ = 0 exactly, are left out) and the envelope through
  the tips an LWPOLYLINE.
* Optional layer ``TRANSITION_POLYLINE`` (blue): an LWPOLYLINE through points
  of the curve whose chords are nowhere farther than ``polyline_tolerance``
  metres from the curve (:func:`easement.polyline.polyline_abscissae`).

For CAD programs limited to cubic splines
-----------------------------------------
LibreCAD, and other programs that draw SPLINEs of degree 3 at most, silently
leave out a SPLINE of degree 4 to 7.  With ``max_degree`` (``easement design
--dxf-max-degree 3``) a curve of a higher degree is written instead as the
nonparametric B-spline of that degree of
:func:`easement.approximation.approximate`: within ``spline_tolerance``
metres of the design everywhere (default 1e-4 m, 0.1 mm), with the design's
position, tangent and (from degree 3) curvature at both ends, knots on
[0, Δ] as above, so that the file still reads back as a curve y(x)
(``easement analyze`` then analyses the approximation).  Its deviation — the
maximum vertical gap, found exactly, which bounds the distance between the
two curves — is stated in the file three times:

* **XDATA** of application ``EASEMENT`` (:data:`XDATA_APPID`) on the SPLINE:
  ``(1000, "approximation")``, ``(1070, design degree)``, ``(1040, tolerance
  in m)``, ``(1040, deviation in m)``, ``(1040, x of the deviation in m)``;
* **custom header properties** (``$CUSTOMPROPERTY``, :data:`NOTE_PROPERTIES`):
  ``easement_spline_max_degree``, ``easement_spline_tolerance`` and
  ``easement_spline_deviation`` (m, ``repr`` of the float) and
  ``easement_spline_note``, the sentence :func:`approximation_note` returns;
* a **TEXT** with that sentence on layer ``TRANSITION_NOTE`` (white), Δ/100
  high, below the lower left corner of the drawing.

A curve of degree ``max_degree`` or lower is written exactly as always; the
header properties then say so (deviation 0) and no TEXT is added.  The
control polygon drawn is the one of the SPLINE written; the comb and the
polyline are those of the design.

The file is written atomically (:func:`~easement.io.atomic.atomic_path`): on
any error the target is untouched and no temporary file is left.
"""

from __future__ import annotations

import math

import numpy as np

from ...approximation import Approximation, approximate
from ...checks import positive
from ...errors import EasementError, FormatError
from ...polyline import polyline_abscissae
from ...placement import PlacedCurve, as_placed
from ..atomic import file_path
from ...nurbs import SplineData
from .drawing import (PARSE_ERRORS, add_spline, approximation_options, flag, mark_approximation, new_drawing,
                      require_ezdxf, save_drawing, state_approximations)

__all__ = ["write_dxf", "read_dxf", "LAYERS", "INSUNITS"]

#: Layer names and their AutoCAD Color Index (1 red, 8 grey, 3 green, 5 blue).
LAYERS = {
    "TRANSITION": 1,
    "TRANSITION_CONTROL": 8,
    "TRANSITION_COMB": 3,
    "TRANSITION_POLYLINE": 5,
    "TRANSITION_NOTE": 7,
}

#: ``$INSUNITS`` code → (name, metres per unit).  Exact definitions: the
#: international inch is 0.0254 m, the US survey foot 1200/3937 m.
INSUNITS = {
    0: ("unitless", 1.0),
    1: ("inches", 0.0254),
    2: ("feet", 0.3048),
    3: ("miles", 1609.344),
    4: ("millimetres", 0.001),
    5: ("centimetres", 0.01),
    6: ("metres", 1.0),
    7: ("kilometres", 1000.0),
    8: ("microinches", 0.0254e-6),
    9: ("mils", 0.0254e-3),
    10: ("yards", 0.9144),
    11: ("ångströms", 1e-10),
    12: ("nanometres", 1e-9),
    13: ("micrometres", 1e-6),
    14: ("decimetres", 0.1),
    15: ("decametres", 10.0),
    16: ("hectometres", 100.0),
    17: ("gigametres", 1e9),
    18: ("astronomical units", 149597870700.0),
    19: ("light years", 9460730472580800.0),
    20: ("parsecs", 149597870700.0 * 648000.0 / math.pi),
    21: ("US survey feet", 1200.0 / 3937.0),
    22: ("US survey inches", 100.0 / 3937.0),
    23: ("US survey yards", 3600.0 / 3937.0),
    24: ("US survey miles", 6336000.0 / 3937.0),
}


# -------------------------------------------------------------------- write
def write_dxf(
    path,
    placed: PlacedCurve,
    *,
    control_polygon: bool = True,
    comb: bool = False,
    comb_scale: float | None = None,
    comb_count: int = 100,
    polyline_tolerance: float | None = None,
    max_degree: int | None = None,
    spline_tolerance: float | None = None,
) -> Approximation | None:
    """Write a placed transition curve to a DXF file as an exact SPLINE, in metres.

    See the module documentation for what the file holds.  The SPLINE's
    knots are ``Δ · curve.knots`` (domain [0, Δ]): its parameter is the local
    abscissa x in metres.

    Parameters
    ----------
    path : str or os.PathLike
        The DXF file to write (replaced if it exists).
    placed : PlacedCurve or TransitionCurve
        The curve and its map placement; a bare curve is drawn with the
        default :class:`~easement.placement.Placement` (start at the origin,
        local +x east).
    control_polygon : bool
        Draw the control polygon on layer ``TRANSITION_CONTROL``.
    comb : bool
        Draw the curvature comb on layer ``TRANSITION_COMB``.
    comb_scale : float, optional
        Tooth length per unit curvature, m² (a tooth is ``comb_scale · |κ|``
        metres long).  Default: the longest tooth is Δ/5.
    comb_count : int
        Number of teeth, evenly spaced in x from 0 to Δ, >= 2.
    polyline_tolerance : float, optional
        If given, also draw on layer ``TRANSITION_POLYLINE`` a polyline through
        points of the curve with chord error at most this many metres
        (:func:`easement.polyline.polyline_abscissae`).
    max_degree : int, optional
        1 to 7: write a curve of a higher degree as its approximation of this
        degree (3 for CAD programs limited to cubic splines); see the module
        documentation.  Default: the exact curve, whatever its degree.
    spline_tolerance : float, optional
        m, > 0: the largest deviation of that approximation from the design
        (default 1e-4 m); only with ``max_degree``.

    Returns
    -------
    Approximation or None
        With ``max_degree``: what was written in place of the design and its
        certified deviation (:meth:`~easement.approximation.Approximation.describe`
        is the note of the file); otherwise ``None``.

    Raises
    ------
    EasementError
        Bad arguments, a ``spline_tolerance`` too tight to reach, ezdxf
        missing, or the file cannot be written; the target is then untouched.
    """
    name = file_path(path)
    placed = as_placed(placed)
    control_polygon = flag("control_polygon", control_polygon)
    comb = flag("comb", comb)
    if comb_scale is not None:
        comb_scale = positive("comb_scale", comb_scale, "m²")
    if isinstance(comb_count, bool) or not isinstance(comb_count, (int, np.integer)) or comb_count < 2:
        raise EasementError(f"comb_count = {comb_count!r} must be a whole number >= 2")
    if polyline_tolerance is not None:
        polyline_tolerance = positive("polyline_tolerance", polyline_tolerance, "m")
    max_degree, spline_tolerance = approximation_options(max_degree, spline_tolerance)
    ezdxf = require_ezdxf()

    curve, placement = placed.curve, placed.placement
    approximation = None
    if max_degree is not None:
        approximation = approximate(curve, max_degree, spline_tolerance, name="spline_tolerance")
    written = placed if approximation is None else PlacedCurve(approximation.curve, placement, placed.name)
    nurbs = written.nurbs()

    doc = new_drawing(ezdxf)
    msp = doc.modelspace()

    def layer(name: str) -> dict:
        if name not in doc.layers:
            doc.layers.add(name, color=LAYERS[name])
        return {"layer": name}

    spline = add_spline(msp, nurbs.degree, curve.delta * nurbs.knots, nurbs.control_points, layer("TRANSITION"))
    if approximation is not None and not approximation.exact:
        mark_approximation(doc, spline, approximation)

    if control_polygon:
        msp.add_lwpolyline(nurbs.control_points.tolist(), format="xy", dxfattribs=layer("TRANSITION_CONTROL"))
    if comb:
        x = np.linspace(0.0, curve.delta, int(comb_count))
        base, tips = curve.comb(x, scale=comb_scale)
        base, tips = placement.to_map(base), placement.to_map(tips)
        attribs = layer("TRANSITION_COMB")
        for b, t in zip(base, tips):
            if not np.array_equal(b, t):
                msp.add_line(tuple(b), tuple(t), dxfattribs=attribs)
        msp.add_lwpolyline(tips.tolist(), format="xy", dxfattribs=attribs)
    if polyline_tolerance is not None:
        x = polyline_abscissae(curve, polyline_tolerance, name="polyline_tolerance")
        msp.add_lwpolyline(placed.point(x).tolist(), format="xy", dxfattribs=layer("TRANSITION_POLYLINE"))
    if approximation is not None:
        state_approximations(doc, [approximation], max_degree, spline_tolerance, approximation.describe(),
                             curve.delta / 100.0, "TRANSITION_NOTE", LAYERS["TRANSITION_NOTE"])

    save_drawing(ezdxf, doc, name)
    return approximation


# --------------------------------------------------------------------- read
def read_dxf(path, *, handle: str | None = None, layer: str | None = None, limits=None) -> SplineData:
    """Read a SPLINE from a DXF file, in metres.

    Parameters
    ----------
    path : str or os.PathLike
        The DXF file (ASCII or binary, any version ezdxf reads).
    handle : str, optional
        The SPLINE's entity handle (hexadecimal, as CAD programs show it).
    layer : str, optional
        Take the first SPLINE on this layer (layer names are compared without
        regard to case, as in CAD programs).  With ``handle`` too, the
        SPLINE must be on this layer.
    limits : Limits, optional
        Bounds on the file's size (a regular file of at most
        ``max_file_bytes``, read by :func:`easement.io.files.read_bytes`) and
        on the SPLINE's control points, fit points and knots, checked before
        any array is built; :data:`easement.limits.LIMITS` by default.

    Without ``handle`` or ``layer``, the first SPLINE in model space is read.
    Only model-space SPLINEs are read (block definitions and paper space have
    their own coordinate systems).

    Returns
    -------
    SplineData
        Degree, full knot vector (on the file's own parameter domain),
        control points ``(N + 1, 2)`` in metres, or ``(N + 1, 3)`` if any z is
        non-zero, weights (``None`` if the file has none) and ``source``:
        the file, handle, layer and units.

    Notes
    -----
    Coordinates are converted to metres with the file's ``$INSUNITS``
    (:data:`INSUNITS`); a unitless file (``$INSUNITS`` = 0 or missing) is read
    as metres, and ``source`` says so.  A SPLINE defined by fit points only
    gets its control points from ezdxf's emulation of the cubic interpolation
    CAD programs use (chord-length parameters, the file's end tangents if it
    has them); it passes through the fit points, but its control points are
    computed, not read, and ``source`` says so too.

    Raises
    ------
    FormatError
        If the file is missing or not a readable DXF file, has no such SPLINE
        (the message lists what model space holds), uses unknown units, or
        the SPLINE's data are not a valid clamped B-spline.
    """
    name = file_path(path)
    ezdxf = require_ezdxf()
    import io

    from ezdxf.entities import Spline
    from ezdxf.filemanagement import dxf_stream_info
    from ezdxf.lldxf.validator import is_dxf_stream

    from ...limits import LIMITS
    from ..files import over_limit, read_bytes

    limits = LIMITS if limits is None else limits
    data = read_bytes(name, what="DXF file", limits=limits)  # a regular file of bounded size, never a FIFO
    try:  # as ezdxf.readfile does, from the bytes read
        if data.startswith(b"AutoCAD Binary DXF\r\n\x1a\x00"):
            from ezdxf.document import Drawing
            from ezdxf.lldxf.tagger import binary_tags_loader

            doc = Drawing.load(binary_tags_loader(data))
        else:
            if not is_dxf_stream(io.TextIOWrapper(io.BytesIO(data), encoding="utf-8", errors="ignore")):
                raise OSError(f"File {name!r} is not a DXF file.")
            info = dxf_stream_info(io.TextIOWrapper(io.BytesIO(data), encoding="utf-8", errors="ignore"))
            doc = ezdxf.read(io.TextIOWrapper(io.BytesIO(data), encoding=info.encoding, errors="surrogateescape"))
        doc.filename = name
    except (ezdxf.DXFError, *PARSE_ERRORS) as err:
        detail = str(err).strip() or type(err).__name__
        raise FormatError(f"{name!r} is not a readable DXF file: {detail}") from None
    msp = doc.modelspace()
    entity = _select(doc, msp, name, handle, layer)
    where = f"{name!r}, SPLINE #{entity.dxf.handle} on layer {entity.dxf.layer!r}"

    code = doc.header.get("$INSUNITS", 0)
    if code not in INSUNITS:
        raise FormatError(
            f"{name!r}: $INSUNITS = {code!r} is not a known unit code; valid codes: 0-{max(INSUNITS)}"
        )
    unit, factor = INSUNITS[code]
    if code == 0:
        note = "unitless ($INSUNITS = 0), read as metres"
    else:
        note = unit if factor == 1.0 else f"{unit}, converted to metres"

    for what, count, bound in (("control points", len(entity.control_points), "max_control_points"),
                               ("fit points", len(entity.fit_points), "max_control_points"),
                               ("knots", len(entity.knots), "max_knots")):
        if count > getattr(limits, bound):
            raise FormatError(f"{where} has {count} {what}, " + over_limit(bound, limits))
    try:
        degree = int(entity.dxf.degree)
        points = np.array([tuple(p) for p in entity.control_points], dtype=float).reshape(-1, 3)
        knots = np.array(entity.knots, dtype=float)
        weights = np.array(entity.weights, dtype=float)
        fit = np.array([tuple(p) for p in entity.fit_points], dtype=float).reshape(-1, 3)
        periodic = bool(entity.dxf.flags & Spline.PERIODIC)
        if points.size == 0 and fit.size:
            tool = entity.construction_tool()
            degree = tool.degree
            points = np.array([tuple(p) for p in tool.control_points], dtype=float)
            knots = np.array(tool.knots(), dtype=float)
            weights = np.array([])
            note += f"; control points interpolated by ezdxf from {len(fit)} fit points (not stored in the file)"
    except (ezdxf.DXFError, *PARSE_ERRORS) as err:
        raise FormatError(f"{where}: cannot read the SPLINE's data: {err}") from None
    if points.size == 0:
        raise FormatError(f"{where} has neither control points nor fit points")
    if knots.size == 0:
        raise FormatError(f"{where} has control points but no knots")
    if periodic and not _clamped(knots, degree):
        raise FormatError(
            f"{where} is a periodic SPLINE with unclamped knots {knots.tolist()}; only clamped "
            "(open) SPLINEs are read"
        )
    points = points * factor
    if not np.any(points[:, 2]):
        points = points[:, :2]
    source = f"{where} ({note})"
    try:
        return SplineData(degree, knots, points, weights if weights.size else None, source, limits=limits)
    except EasementError as err:
        if source in str(err):
            raise
        raise type(err)(f"{source}: {err}") from None


def _clamped(knots: np.ndarray, degree: int) -> bool:
    ends = degree + 1
    return knots.size >= 2 * ends and np.all(knots[:ends] == knots[0]) and np.all(knots[-ends:] == knots[-1])


def _select(doc, msp, name: str, handle, layer):
    """The SPLINE entity that ``handle`` / ``layer`` pick in model space, or a clear error."""
    if handle is not None:
        key = str(handle).strip().upper()
        entity = doc.entitydb.get(key)
        if entity is None or not entity.is_alive:
            raise FormatError(f"{name!r} has no entity with handle {handle!r}")
        if entity.dxftype() != "SPLINE":
            raise FormatError(f"{name!r}: entity #{key} is a {entity.dxftype()}, not a SPLINE")
        if entity.dxf.owner != msp.layout_key:
            raise FormatError(f"{name!r}: SPLINE #{key} is not in model space (only model-space SPLINEs are read)")
        if layer is not None and entity.dxf.layer.casefold() != str(layer).casefold():
            raise FormatError(
                f"{name!r}: SPLINE #{key} is on layer {entity.dxf.layer!r}, not on layer {layer!r}"
            )
        return entity
    splines = [e for e in msp if e.dxftype() == "SPLINE"]
    if layer is not None:
        on_layer = [e for e in splines if e.dxf.layer.casefold() == str(layer).casefold()]
        if not on_layer:
            found = sorted({e.dxf.layer for e in splines})
            where = f"SPLINEs are on layers {', '.join(map(repr, found))}" if found else "there is no SPLINE at all"
            raise FormatError(f"{name!r} has no SPLINE on layer {layer!r} in model space; {where}")
        return on_layer[0]
    if not splines:
        counts: dict[str, int] = {}
        for e in msp:
            counts[e.dxftype()] = counts.get(e.dxftype(), 0) + 1
        found = ", ".join(f"{n} {t}" for t, n in sorted(counts.items())) or "nothing (it is empty)"
        raise FormatError(f"{name!r} has no SPLINE in model space; it holds {found}")
    return splines[0]
