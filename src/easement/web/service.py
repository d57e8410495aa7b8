r"""What the web application computes, as plain functions: spec mappings in, JSON-ready dicts out.

Every function here takes the same spec mappings as the command line
(:mod:`easement.app.design_spec` for one transition, :mod:`easement.app.alignment_spec`
for a route), checks the limits of :mod:`easement.limits` and returns dicts of
Python floats, ints, strings and lists that :func:`json.dumps` writes with
``allow_nan=False`` (an infinite radius is the string ``"inf"``, as in
:func:`easement.app.design_report.summarize`).  Bad input raises
:class:`~easement.errors.EasementError` (or a subclass) with the message the
command line would print, without a file name in front (the web's specs are no
files), and its ``field``: the spec or request field at fault
(``"start.angle"``, ``"pi[2].entry.length"``, ``"samples"``) or ``None``, so
that the page can show it next to that field.  Nothing here imports FastAPI:
:mod:`easement.web.app` wraps these functions in HTTP.

>>> view = design_view({"case": "c", "delta": 559.0,
...                     "start": {"angle": 18.43494882292201, "radius": -995.0},
...                     "end": {"y": 0.0, "angle": 0.0, "radius": 497.5}}, samples=50)
>>> [round(y, 3) for _, y in view["designs"][0]["control_points"]]
[0.0, 37.267, 56.142, 31.405, 0.0, 0.0]
>>> try:
...     design_view({"delta": 100.0, "start": {"y": 0.0, "angle": 10.0}, "end": {"raduis": 5}})
... except SpecError as error:
...     print(error.field, "|", error)
end.raduis | unknown key 'raduis' in [end]; did you mean 'radius'?
"""

from __future__ import annotations

import io
import json
import math
import re
import tempfile
import tomllib
import zipfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .. import analysis
from ..errors import EasementError, SpecError
from ..limits import LIMITS, Limits, check_magnitudes
from ..units import DEFAULT_COMFORT_LIMIT, DEFAULT_SPEED_KMH
from ..validate import positive, whole

__all__ = [
    "DESIGN_EXPORTS", "ALIGNMENT_EXPORTS", "design_view", "analysis_view",
    "alignment_view", "export_design", "export_route", "parse_spec_text", "spec_text", "spec_kind", "case_specs",
    "media_type", "file_stem", "strict_json", "check_format", "export_format", "export_formats", "FormatUnavailable",
]


class FormatUnavailable(EasementError):
    """An export format whose optional library is not installed on this server."""


#: The web's two kinds of export and the registry's (:mod:`easement.io.formats`): design → curve, alignment → route.
_KINDS = {"design": "curve", "alignment": "route"}


def _exports(kind: str) -> dict:
    from ..io.formats import formats

    return {f.name: (f.suffix, f.media_type) for f in formats(_KINDS[kind])}


#: Download formats of one transition: name → (file suffix, media type), from :data:`easement.io.formats.FORMATS`.
DESIGN_EXPORTS = _exports("design")
#: Download formats of a whole route: name → (file suffix, media type); STEP and IGES are for single curves.
ALIGNMENT_EXPORTS = _exports("alignment")

# ------------------------------------------------------------------ helpers
def _inf(value: float):
    """A JSON-ready number: ±inf as the strings "inf" / "-inf"."""
    value = float(value)
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def _floats(values) -> list:
    return np.asarray(values, dtype=float).reshape(-1).tolist()


def _pairs(points) -> list:
    return np.asarray(points, dtype=float).reshape(-1, 2).tolist()


def strict_json(value):
    """``value`` with the non-finite floats TOML and Python's JSON reader accept (nan, inf) as text, for strict JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {key: strict_json(item) for key, item in value.items()}
    if isinstance(value, list):
        return [strict_json(item) for item in value]
    return value


def _mapping(spec, what: str) -> Mapping:
    if not isinstance(spec, Mapping):
        raise SpecError(f"{what} is a table of keys (a JSON object), not {type(spec).__name__}", field="spec")
    return spec


def _within(mapping, what: str, limits: Limits, lists) -> Mapping:
    """A spec mapping held to this server's ``limits`` before it is parsed (the parsers apply easement's own).

    Every number's magnitude, and the length of each list named in ``lists``:
    ``(path, limit, what its items are)`` with ``path`` a top-level key or
    ``"table.key"``; a list longer than its limit is refused naming ``path``.
    """
    mapping = _mapping(mapping, what)
    check_magnitudes(mapping, limits, SpecError)
    for path, limit, items in lists:
        table, _, key = path.rpartition(".")
        holder = mapping.get(table) if table else mapping
        values = holder.get(key) if isinstance(holder, Mapping) else None
        if isinstance(values, list) and len(values) > limit:
            raise SpecError(f"{path} has {len(values)} {items}, above this server's limit of {limit}", field=path)
    return mapping


def _design_spec(mapping, limits: Limits):
    """Parse a design spec mapping with the command line's rules, then apply the web limits."""
    from ..app.design_spec import parse_spec

    mapping = _within(mapping, "a design spec", limits, [("interior_knots", limits.max_interior_knots, "knots")])
    degree = mapping.get("degree")
    if isinstance(degree, int) and not isinstance(degree, bool) and degree > limits.max_degree:
        raise SpecError(f"degree = {degree} is above this server's limit; give a degree <= {limits.max_degree}",
                        field="degree", value=degree)
    spec = parse_spec(mapping, None)
    curve = spec.design()  # the solver's errors name a field where the core knows one (None otherwise)
    if curve.degree > limits.max_degree:  # a minimal degree can exceed it only with many conditions
        raise SpecError(f"the conditions need degree {curve.degree}, above this server's limit of "
                        f"{limits.max_degree}")
    return spec, curve


def _span_samples(curve, samples: int):
    """Abscissae spread over the spans (every knot included), and for each the side of its one-sided limit."""
    breaks = np.asarray(curve.breakpoints, dtype=float)
    spans = breaks.size - 1
    per_span = max(2, math.ceil((samples - 1) / spans) + 1)
    xs, sides = [], []
    for s in range(spans):
        x = np.linspace(breaks[s], breaks[s + 1], per_span)
        xs.append(x)
        side = np.zeros(per_span, dtype=bool)  # False: right limit; True: left limit (the span's end)
        side[-1] = s < spans - 1
        sides.append(side)
    return np.concatenate(xs), np.concatenate(sides)


def _one_sided(curve, x, left, order: int):
    """d^order y/dx^order at ``x`` (m): the left limit where ``left`` is True, the right one elsewhere."""
    values = np.asarray(curve.derivative(x, order, "right"), dtype=float)
    if np.any(left):
        values = values.copy()
        values[left] = curve.derivative(x[left], order, "left")
    return values


def _curve_view(spec, curve, samples: int) -> dict:
    """One designed transition as the page draws it: summary, samples, comb, handles and marks."""
    from ..app.design_report import summarize

    summary = summarize(curve, spec.speed, spec.comfort_limit)
    x, left = _span_samples(curve, samples)
    # y and its first three derivatives once, each with its one-sided limit at the knots; κ, dκ/dl and z
    # from them with the formulas the curve's own methods use (easement.analysis, Eq. 16).
    y = np.asarray(curve.derivative(x, 0), dtype=float)
    d1, d2, d3 = (_one_sided(curve, x, left, order) for order in (1, 2, 3))
    kappa = analysis.curvature(d1, d2)
    rate = analysis.curvature_rate(d1, d2, d3)
    z = analysis.z(d1, d2, d3, spec.speed)
    points = np.column_stack([x, y])
    # Comb teeth per unit scale, from the one-sided κ (a tooth is scale · |κ| m long, on the convex side).
    comb = analysis.comb_tips(points, d1, kappa, 1.0) - points
    end_x = np.array([0.0, curve.delta])
    end_y = np.asarray(curve.y(end_x), dtype=float)
    end_angle = np.asarray(curve.angle(end_x), dtype=float)
    z_x = summary["max_abs_z"]["x"]
    return {
        **summary,
        "samples": {
            "x": _floats(x),
            "y": _floats(y),
            "station": _floats(curve.station(x)),
            "curvature": _floats(kappa),
            "curvature_rate": _floats(rate),
            "z": _floats(z),
            # Tooth of the comb per unit curvature scale (m per m²): tip = point + scale · comb.
            "comb": _pairs(comb),
        },
        "ends": [
            {"x": float(end_x[i]), "y": float(end_y[i]), "angle": float(end_angle[i])} for i in range(2)
        ],
        "marks": {
            "inflections": [{"x": v, "y": float(curve.y(v))} for v in summary["inflections"]],
            "curvature_extrema": [{**e, "y": float(curve.y(e["x"]))} for e in summary["curvature_extrema"]],
            "max_abs_z": {"x": z_x, "y": float(curve.y(z_x)), "station": float(curve.station(z_x)),
                          "z": summary["max_abs_z"]["z"]},
        },
        "breakpoints": _floats(curve.breakpoints),
    }


def _other_form(mapping: Mapping) -> dict:
    """The same conditions in the other form, at its minimal degree and default knots."""
    other = {k: v for k, v in mapping.items() if k not in ("degree", "interior_knots")}
    other["form"] = "bspline" if mapping.get("form", "bezier") == "bezier" else "bezier"
    return other


# ------------------------------------------------------------------- public
def design_view(spec: Mapping, *, samples: int = 200, compare: bool = False, limits: Limits = LIMITS) -> dict:
    """Design the transition of a spec mapping and describe it for drawing.

    Parameters
    ----------
    spec : Mapping
        A design spec (:mod:`easement.app.design_spec`).
    samples : int
        About how many points to sample along the curve (2 to ``limits.max_samples``);
        every knot is a sample, with both one-sided values of κ, dκ/dl and z.
    compare : bool
        Also design the same conditions in the other form (Bézier ↔ B-spline) at
        its minimal degree; if that design is impossible its error is reported in
        ``compare_error`` instead.

    Returns
    -------
    dict
        ``designs``: one or two dicts, each :func:`easement.app.design_report.summarize`
        plus ``samples`` (``x``, ``y``, ``station`` in m; ``curvature`` 1/m;
        ``curvature_rate`` 1/m²; ``z`` m/s³; ``comb`` tooth vectors per unit
        scale), ``ends`` (``x``, ``y`` m, ``angle`` degrees), ``marks``
        (inflections, curvature extrema, max |z|, with their ordinates) and
        ``breakpoints``; ``spec``: the spec as the server understood it
        (:func:`easement.app.design_spec.spec_to_dict`); ``compare_error`` or None.
    """
    from ..app.design_spec import spec_to_dict

    samples = whole("samples", samples, 2, limits.max_samples, SpecError)
    parsed, curve = _design_spec(spec, limits)
    designs = [_curve_view(parsed, curve, samples)]
    error = None
    if compare:
        try:
            other, other_curve = _design_spec(_other_form(spec), limits)
            designs.append(_curve_view(other, other_curve, samples))
        except EasementError as problem:  # the message as the API's 422 answers give it
            error = " ".join(str(problem).split())
    return {"designs": designs, "spec": spec_to_dict(parsed), "compare_error": error}


def analysis_view(spec: Mapping, *, x=None, stations=None, limits: Limits = LIMITS) -> dict:
    """Evaluate the designed transition at given abscissae ``x`` (m) or arc-length ``stations`` (m).

    Exactly one of ``x`` and ``stations`` is a list of numbers (at most
    ``limits.max_points``); abscissae lie in [0, Δ], stations in [0, length].
    Returns ``x``, ``station``, ``y`` (m), ``slope`` (dy/dx), ``angle`` (degrees),
    ``curvature`` (1/m), ``radius`` (m or "inf"/"-inf"), ``curvature_rate`` (1/m²)
    and ``z`` (m/s³ at the spec's speed), one entry per point, plus the summary
    of :func:`easement.app.design_report.summarize` under ``summary``.
    """
    from ..app.design_report import summarize

    if (x is None) == (stations is None):
        raise SpecError("give exactly one of x (abscissae, m) and stations (arc lengths, m)", field="x")
    field, values = ("x", x) if x is not None else ("stations", stations)
    if not isinstance(values, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                               for v in values):
        raise SpecError(f"{field} must be a list of numbers in m", field=field)
    if not 1 <= len(values) <= limits.max_points:
        raise SpecError(f"{field} has {len(values)} points; give 1 to {limits.max_points}", field=field)
    parsed, curve = _design_spec(spec, limits)
    values = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(values)):
        raise SpecError(f"{field} must hold finite numbers in m", field=field)
    if field == "x":
        bad = (values < 0) | (values > curve.delta)
        if np.any(bad):
            raise SpecError(f"x = {values[bad][0]:g} m is outside the curve; abscissae lie in [0, {curve.delta:g}] m",
                            field="x", value=float(values[bad][0]))
        xs = values
        st = np.asarray(curve.station(xs), dtype=float)
    else:
        length = curve.length()
        bad = (values < 0) | (values > length)
        if np.any(bad):
            raise SpecError(f"stations = {values[bad][0]:g} m is outside the curve; stations lie in "
                            f"[0, {length:.6f}] m", field="stations", value=float(values[bad][0]))
        xs = np.asarray(curve.x_at_station(values), dtype=float).reshape(-1)
        st = values
    return {
        "x": _floats(xs), "station": _floats(st), "y": _floats(curve.y(xs)),
        "slope": _floats(curve.derivative(xs, 1)), "angle": _floats(curve.angle(xs)),
        "curvature": _floats(curve.curvature(xs)), "radius": [_inf(r) for r in np.reshape(curve.radius(xs), -1)],
        "curvature_rate": _floats(curve.curvature_rate(xs)), "z": _floats(curve.z(xs, parsed.speed)),
        "summary": summarize(curve, parsed.speed, parsed.comfort_limit),
    }


def _alignment_spec(mapping, limits: Limits):
    from ..app.alignment_spec import parse_alignment_spec

    mapping = _within(mapping, "an alignment spec", limits,
                      [("pi", limits.max_pis, "PIs"), ("profile.vpi", limits.max_vpis, "VPIs")])
    return parse_alignment_spec(mapping, None, name=str(mapping.get("name", "route")))


def _route(mapping, limits: Limits):
    from ..alignment.checks import check_alignment

    spec = _alignment_spec(mapping, limits)
    route = spec.route()
    return spec, route, check_alignment(route, spec.criteria)


def _interval(interval, route, limits: Limits, field: str = "interval") -> float | None:
    if interval is None:
        return None
    interval = positive(field, interval, "m", SpecError)
    rows = route.length / interval
    if rows > limits.max_rows:
        raise SpecError(f"{field} = {interval:g} m gives {math.ceil(rows)} rows on {route.length:.1f} m, above "
                        f"this server's limit of {limits.max_rows}; give interval >= "
                        f"{route.length / limits.max_rows:.3f} m", field=field, value=interval)
    return interval


def alignment_view(spec: Mapping, *, samples: int = 48, interval=None, limits: Limits = LIMITS) -> dict:
    """Lay out the route of an alignment spec mapping, check it and describe it for drawing.

    Parameters
    ----------
    spec : Mapping
        An alignment spec (:mod:`easement.app.alignment_spec`).
    samples : int
        Points per polynomial span of a transition (2 to 200); arcs get one per
        degree turned.
    interval : float, optional
        Also the setting-out rows every ``interval`` m plus the key points.

    Returns
    -------
    dict
        :func:`easement.app.alignment_report.route_summary` plus ``drawing``:
        per element its ``kind`` (``line``, ``arc``, ``transition``,
        ``general transition``), ``stations`` (m), ``points`` (easting,
        northing in m), ``curvature`` (1/m, + left) and ``z`` (m/s³); the PIs
        with the start and end points (``pis``); and, with a profile,
        ``profile`` samples (station, elevation in m).
    """
    from ..alignment.sampling import element_samples
    from ..app.alignment_report import route_summary

    samples = whole("samples", samples, 2, 200, SpecError)
    parsed, route, checks = _route(spec, limits)
    summary = route_summary(route, checks, interval=_interval(interval, route, limits))
    speed = checks.criteria.speed
    elements = []
    drawn = 0
    for e in route.horizontal.elements:
        s, points, kappa, z = element_samples(e.geometry, e.start_station, speed, samples)
        drawn += s.size
        if drawn > limits.max_drawing_points:  # refused before the answer grows past the bound
            raise SpecError(f"samples = {samples} gives more than {limits.max_drawing_points} points to draw for "
                            f"this route's {len(route.horizontal.elements)} elements, above this server's limit "
                            f"of {limits.max_drawing_points}; give fewer samples per span, or a shorter route",
                            field="samples", value=samples)
        kind = e.kind
        if kind == "transition" and e.geometry.placed.name == "general transition":
            kind = "general transition"
        elements.append({"index": e.index, "kind": kind, "pi": e.pi, "stations": _floats(s),
                         "points": _pairs(points), "curvature": _floats(kappa), "z": _floats(z)})
    pis = [list(map(float, parsed.start))] + [[float(p.easting), float(p.northing)] for p in parsed.pis] + [
        list(map(float, parsed.end))]
    drawing = {"elements": elements, "pis": pis}
    if route.profile is not None:
        st = np.linspace(route.start_station, route.end_station, 400)
        drawing["profile"] = {"stations": _floats(st), "elevations": _floats(route.elevation(st))}
    return {**summary, "drawing": drawing}


def media_type(name: str, default: str) -> str:
    """The media type of a download called ``name``: a zip of several files, or the format's own."""
    return "application/zip" if name.endswith(".zip") else default


def export_format(kind: str, fmt: str):
    """The :class:`~easement.io.formats.ExportFormat` of download format ``fmt`` of a ``kind`` (``"design"`` or
    ``"alignment"``); an unknown format is :class:`~easement.errors.SpecError`."""
    from ..io.formats import formats

    for entry in formats(_KINDS[kind]):
        if entry.name == fmt:
            return entry
    raise SpecError(f"format = {fmt!r} is not known for a {kind}; valid formats: "
                    f"{', '.join(f.name for f in formats(_KINDS[kind]))}")


def check_format(kind: str, fmt: str) -> str:
    """The file suffix of download format ``fmt`` of a ``kind`` (``"design"`` or ``"alignment"``).

    An unknown format is :class:`~easement.errors.SpecError`; one whose
    optional library is not installed here is :class:`FormatUnavailable`
    (checked without importing the library).
    """
    entry = export_format(kind, fmt)
    if not entry.available():
        raise FormatUnavailable(f"{fmt} export needs {entry.requires}, which is not installed on this server: "
                                f"pip install '{entry.extra}'")
    return entry.suffix


def export_formats() -> list[dict]:
    """Every export format, as ``GET /api/formats`` gives it (:meth:`easement.io.formats.ExportFormat.as_dict`)."""
    from ..io.formats import FORMATS

    return [f.as_dict() for f in FORMATS]


def _write_one(kind: str, fmt: str, write, stem: str) -> tuple[str, bytes]:
    """Run ``write(paths)`` in a private temporary folder; the file (or a zip of several) as bytes."""
    suffix = check_format(kind, fmt)
    with tempfile.TemporaryDirectory(prefix="easement-web-") as folder:
        target = Path(folder) / f"{stem}{suffix}"
        write(target)
        files = sorted(p for p in Path(folder).iterdir() if p.is_file())
        if len(files) == 1:
            return files[0].name, files[0].read_bytes()
        buffer = io.BytesIO()
        with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
            for p in files:
                archive.write(p, p.name)
        return f"{stem}{suffix}.zip", buffer.getvalue()


def file_stem(name, default: str) -> str:
    """``name`` made safe as a file name's stem (letters, digits, ``._-``; at most 64 characters)."""
    text = re.sub(r"[^A-Za-z0-9._-]+", "_", str(name or default)).strip("._") or default
    return text[:64]


def export_design(spec: Mapping, fmt: str, *, name: str = "transition", options: Mapping | None = None,
                  limits: Limits = LIMITS) -> tuple[str, bytes]:
    """One transition written by the command line's writer for ``fmt`` (a key of :data:`DESIGN_EXPORTS`).

    ``options`` are the writer's keyword arguments, as ``easement design``
    takes them (for example ``{"interval": 5.0}`` for CSV).  Returns
    ``(file name, bytes)``.
    """
    from ..io.export import export

    parsed, curve = _design_spec(spec, limits)
    options = dict(options or {})
    if fmt == "csv" and "interval" in options:
        interval = positive("options.interval", options["interval"], "m", SpecError)
        if curve.length() / interval > limits.max_rows:
            raise SpecError(f"options.interval = {interval:g} m gives more than {limits.max_rows} rows; "
                            f"give interval >= {curve.length() / limits.max_rows:.3f} m", field="options.interval",
                            value=interval)
    stem = file_stem(name, "transition")

    def write(target: Path) -> None:
        from ..placement import PlacedCurve

        entry = export_format("design", fmt)
        entry.check_options(options)
        export(target, PlacedCurve(curve, parsed.placement, stem), spec=parsed, options={entry.name: options})

    return _write_one("design", fmt, write, stem)


def export_route(spec: Mapping, fmt: str, *, options: Mapping | None = None,
                 limits: Limits = LIMITS) -> tuple[str, bytes]:
    """A whole route written by the command line's writer for ``fmt`` (a key of :data:`ALIGNMENT_EXPORTS`).

    DXF with a profile gives a zip of the plan and the profile drawing;
    ``json`` is the ``easement alignment --json`` summary; ``svg``/``png``/``pdf``
    the ``--plot`` figure (the reports of :mod:`easement.io.formats`, written
    with the route's design checks).  Returns ``(file name, bytes)``.
    """
    parsed, route, checks = _route(spec, limits)
    options = dict(options or {})
    if fmt == "csv" and "interval" in options:
        options["interval"] = _interval(options["interval"], route, limits, "options.interval")
    stem = file_stem(parsed.name, "route")

    def write(target: Path) -> None:
        from ..io.alignment_export import export_alignment

        export_alignment([target], route, options={fmt: options} if options else None, checks=checks)

    return _write_one("alignment", fmt, write, stem)


def parse_spec_text(text: str, syntax: str = "toml") -> dict:
    """A spec file's text (``syntax`` ``"toml"`` or ``"json"``) as a mapping, with the command line's errors.

    The messages name no file (the text is none): ``invalid TOML: ... (at line 2, column 7)``.
    """
    from ..io.mapping import parse_mapping

    mapping = parse_mapping(text, syntax, "")
    if not isinstance(mapping, dict):
        raise SpecError(f"a spec is a table of keys (a JSON object), not {type(mapping).__name__}")
    return mapping


def spec_text(spec: Mapping, syntax: str = "toml") -> str:
    """A spec mapping as file text (TOML or JSON) that :func:`parse_spec_text` reads back to the same mapping."""
    spec = _mapping(spec, "a spec")
    if syntax == "json":
        try:
            return json.dumps(spec, indent=2, allow_nan=False) + "\n"
        except ValueError:
            raise SpecError("spec holds a number that is not finite (NaN or infinity), which JSON cannot hold; "
                            "give finite numbers (radius = \"inf\" as text for zero curvature)") from None
    if syntax != "toml":
        raise SpecError(f"syntax = {syntax!r} is not known; valid: 'toml', 'json'", field="syntax", value=syntax)
    try:
        import tomli_w
    except ModuleNotFoundError:
        raise EasementError("saving TOML needs tomli-w, which is not installed: pip install 'easement[web]'") from None
    try:
        text = tomli_w.dumps(_toml_ready(spec))
    except (TypeError, ValueError) as problem:
        raise SpecError(f"spec cannot be written as TOML: {problem}") from None
    tomllib.loads(text)  # what we write must read back
    return text


def _toml_ready(value):
    """TOML has no null: drop None values (a key left out means the same)."""
    if isinstance(value, Mapping):
        return {str(k): _toml_ready(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_toml_ready(v) for v in value]
    return value


def spec_kind(spec: Mapping) -> str:
    """``"alignment"`` for a mapping with alignment keys (``pi``, ``e_max``, ``f_max``, ``profile``), else ``"design"``."""
    return "alignment" if any(k in spec for k in ("pi", "e_max", "f_max", "profile")) else "design"


_FIELD_OF = {"curvature": "radius", "curvature_rate": "smooth"}


def _imposed(name: str, value):
    """What a case fixes, as the page's fields show it (None: the user gives it)."""
    from ..conditions import REQUIRED

    if value is REQUIRED:
        return None
    if name == "curvature":
        return "inf" if value == 0 else 1.0 / value
    if name == "curvature_rate":
        return True if value == 0 else value
    return float(value)


def case_specs() -> dict:
    """A design spec for each of the paper's cases a–e, with its title.

    Cases b, c and e are the paper's worked examples (Table 3); a and d, which
    have none, are a line-to-arc transition of Δ = 100 m to R = 500 m with
    Kobryń's C = 1/2 (tan θ0 = C Δ / R).  Each spec gives only the quantities
    its case imposes (curvatures as signed radii in m), at 120 km/h.
    ``imposes`` lists, per end, what the case fixes: ``null`` for a value the
    user gives, else the fixed value (``"inf"`` for a zero curvature's radius,
    ``true`` for smooth curvature).

    >>> specs = case_specs()
    >>> specs["c"]["spec"]["end"]
    {'y': 0.0, 'angle': 0.0, 'radius': 497.5}
    >>> specs["e"]["imposes"]["start"]
    {'y': 0.0, 'angle': None, 'radius': 'inf', 'smooth': True}
    >>> design_view(specs["a"]["spec"], samples=2)["designs"][0]["degree"]
    4
    """
    from ..conditions import CASES, REQUIRED
    from ..reference import load

    examples = load()["examples"]
    out = {}
    for case in sorted(CASES):
        if case in examples:
            data = examples[case]
            delta, title, given = data["delta"], data["title"], (data["start"], data["end"])
        else:
            delta, title = 100.0, f"Case {case}: {CASES[case][2]}"
            given = ({"angle": math.degrees(math.atan(0.5 * delta / 500.0))}, {"radius": 500.0})
        spec = {"case": case, "form": "bezier", "delta": float(delta)}
        for label, values, imposed in (("start", given[0], CASES[case][0]), ("end", given[1], CASES[case][1])):
            table = {}
            for name, value in imposed.items():
                if value is not REQUIRED:
                    continue
                if name == "angle" and "angle_tan" in values:  # the paper's arctangent angles (atan 1/2)
                    table["angle"] = math.degrees(math.atan(values["angle_tan"]))
                elif name == "curvature":
                    table["radius"] = float(values["radius"])
                else:
                    table[name] = float(values[name])
            spec[label] = table
        imposes = {label: {_FIELD_OF.get(name, name): _imposed(name, value) for name, value in table.items()}
                   for label, table in (("start", CASES[case][0]), ("end", CASES[case][1]))}
        out[case] = {"title": title,
                     "spec": {**spec, "speed_kmh": DEFAULT_SPEED_KMH, "comfort_limit": DEFAULT_COMFORT_LIMIT},
                     "imposes": imposes}
    return out
