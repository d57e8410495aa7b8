r"""``easement fit``: survey points → the fitted alignment's spec, summary (text, JSON), exports, offsets and figure.

:func:`element_mapping` writes a :class:`~easement.fitting.FitResult` as an
element-wise alignment spec (:mod:`easement.app.element_spec`: ``[start]``
with its bearing, ``[[element]]`` tables), which ``easement alignment``
loads; :func:`spec_text` as TOML (or JSON by the target's suffix).
:func:`fit_summary` is the JSON document of ``easement fit --json``:

* ``elements``: per element ``kind``, ``family`` (transitions; ``None``
  otherwise), ``start_station``, ``length``, ``start_radius``,
  ``end_radius`` (signed m, + left; ``"inf"`` on a straight),
  ``start_easting``, ``start_northing``, ``bearing`` (at its start, degrees);
* ``residuals``: ``rms``, ``max`` (m, of the signed offsets) and ``elements``
  (per element ``index``, ``points``, ``rms``, ``max``); ``outliers``, the
  count beyond 6 robust σ;
* ``points``, ``noise`` (σ estimated, m), ``window`` (the smoothing window, m),
  ``family``, ``notes`` and ``spec`` (the mapping of :func:`element_mapping`).

:func:`format_fit` prints the same as text; :func:`write_offsets` writes each
point's station and signed offset as CSV.  :func:`run` is the command.

Several POINTS files are a network, one route each (:func:`route_names`:
the files' stems, made distinct): they are fitted together by
:func:`~easement.fitting.fit_routes` (the windows of all routes in one pool,
on Dask as for one route), ``--json`` prints a list of summaries in file
order, and every ``--spec``, ``--offsets``, ``--plot`` target and every
``--export`` other than IFC and LandXML (which hold several alignments in one
file) is written once per route as
:func:`~easement.io.alignment_export.alignment_path` names it:
``fitted.toml`` → ``fitted-<name>.toml``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..errors import EasementError
from ..fitting import FAMILY_CHOICES, MAX_POINTS, FitResult, FitSettings
from ..fitting.windows import WINDOW_LENGTH, WINDOW_OVERLAP

__all__ = ["element_mapping", "spec_text", "fit_summary", "format_fit", "write_offsets", "add_arguments", "run",
           "route_names", "route_targets", "SPEC_SUFFIXES"]

#: Suffixes ``--spec`` writes.
SPEC_SUFFIXES = (".toml", ".json")


def _radius(k) -> float:
    return math.inf if k == 0 or math.isinf(k) else float(k)


def element_mapping(result: FitResult, name: str = "fitted alignment") -> dict:
    """The element-wise alignment spec of a fit (infinite radii as ``"inf"``)."""
    from ..alignment.chain import ArcSegment, LineSegment

    elements = []
    for segment in result.segments:
        if isinstance(segment, LineSegment):
            elements.append({"type": "line", "length": segment.length})
        elif isinstance(segment, ArcSegment):
            elements.append({"type": "arc", "radius": segment.radius, "length": segment.length})
        else:
            table = {"type": "transition", "family": segment.family, "length": segment.length}
            if segment.family == "polynomial":  # the paper's: its case (the fit's "polynomial" a, "polynomial-d" d)
                table["case"] = segment.case
                if segment.form != "bezier":  # and its form where it is not the default ("polynomial-d-bspline")
                    table["form"] = segment.form
            for key in ("start_radius", "end_radius"):
                value = getattr(segment, key)
                if not math.isinf(value):
                    table[key] = value
            elements.append(table)
    return {"name": name, "start": {"easting": result.start[0], "northing": result.start[1],
                                    "bearing": result.bearing}, "element": elements}


def _toml_value(value) -> str:
    if isinstance(value, str):
        return json.dumps(value)
    return repr(float(value))


def spec_text(mapping: dict, suffix: str = ".toml") -> str:
    """The spec as TOML (``.toml``) or JSON (``.json``) text; it reads back as the same mapping."""
    if suffix == ".json":
        return json.dumps(mapping, indent=2, allow_nan=False) + "\n"
    lines = ["# easement fit: the fitted alignment by elements (easement alignment loads it)",
             f"name = {_toml_value(mapping['name'])}", "", "[start]"]
    lines += [f"{k} = {_toml_value(v)}" for k, v in mapping["start"].items()]
    for element in mapping["element"]:
        lines += ["", "[[element]]"] + [f"{k} = {_toml_value(v)}" for k, v in element.items()]
    return "\n".join(lines) + "\n"


def _json_radius(value: float):
    return "inf" if math.isinf(value) else value


def fit_summary(result: FitResult, name: str = "fitted alignment") -> dict:
    """The JSON document of ``easement fit --json`` (see the module's text)."""
    from ..alignment.chain import ArcSegment, LineSegment

    alignment = result.alignment()
    elements = []
    for segment, element in zip(result.segments, alignment.elements):
        geometry = element.geometry
        if isinstance(segment, LineSegment):
            radii = (math.inf, math.inf)
        elif isinstance(segment, ArcSegment):
            radii = (segment.radius, segment.radius)
        else:
            radii = (segment.start_radius, segment.end_radius)
        start = geometry.start_point
        elements.append({"kind": element.kind, "family": getattr(segment, "family", None),
                         "start_station": element.start_station, "length": element.length,
                         "start_radius": _json_radius(radii[0]), "end_radius": _json_radius(radii[1]),
                         "start_easting": float(start[0]), "start_northing": float(start[1]),
                         "bearing": float(geometry.start_bearing)})
    return {"name": name, "points": int(len(result.points)), "family": result.family, "noise": result.noise,
            "window": result.window, "elements": elements,
            "residuals": {"rms": result.rms, "max": result.max_offset, "outliers": int(result.outliers().sum()),
                          "elements": result.element_residuals()},
            "notes": list(result.notes), "spec": element_mapping(result, name)}


def format_fit(summary: dict) -> str:
    """The summary as text: the elements, the residuals, the notes."""
    from ..alignment.stationing import format_station

    def radius(value):
        return "inf" if value == "inf" else f"{value:.3f}"

    out = [f"Fit: {summary['name']}", f"  points        {summary['points']}",
           f"  noise (m)     {summary['noise']:.4f} (estimated; smoothing window {summary['window']:.1f} m)",
           f"  family        {summary['family']}", f"  elements      {len(summary['elements'])}",
           f"  RMS (m)       {summary['residuals']['rms']:.4f}", f"  max (m)       {summary['residuals']['max']:.4f}",
           f"  outliers      {summary['residuals']['outliers']} (beyond 6 robust sigma)", "", "Elements",
           f"  {'#':>3}  {'kind':<11}{'family':<15}{'start':>12}{'length (m)':>13}{'R start (m)':>14}"
           f"{'R end (m)':>14}{'points':>8}{'RMS (m)':>9}{'max (m)':>9}"]
    for i, (e, r) in enumerate(zip(summary["elements"], summary["residuals"]["elements"])):
        rms = "-" if r["rms"] is None else f"{r['rms']:.4f}"
        big = "-" if r["max"] is None else f"{r['max']:.4f}"
        out.append(f"  {i:>3}  {e['kind']:<11}{e['family'] or '-':<15}{format_station(e['start_station']):>12}"
                   f"{e['length']:>13.3f}{radius(e['start_radius']):>14}{radius(e['end_radius']):>14}"
                   f"{r['points']:>8}{rms:>9}{big:>9}")
    if summary["notes"]:
        out += ["", "Notes"] + [f"  {note}" for note in summary["notes"]]
    return "\n".join(out)


def write_offsets(path, result: FitResult) -> None:
    """Each point (in route order) as CSV: ``easting,northing,station,offset,element`` (m; + left), atomically."""
    from ..io.atomic import atomic_path

    rows = np.column_stack([result.points, result.station, result.offset])
    text = "easting,northing,station,offset,element\n" + "".join(
        f"{e:.4f},{n:.4f},{s:.4f},{o:.5f},{int(k)}\n" for (e, n, s, o), k in zip(rows, result.element))
    with atomic_path(Path(path)) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def _columns(text: str | None) -> dict | None:
    """``--columns easting=E,northing=N,station=3`` → a mapping (names or 1-based positions)."""
    if not text:
        return None
    out = {}
    for part in text.split(","):
        key, sep, value = part.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise EasementError(f"--columns {text!r}: give NAME=COLUMN pairs separated by commas "
                                "(easting=E,northing=N,elevation=Z,station=CH; a column by header name or 1-based "
                                "position)", field="columns", value=text)
        out[key.strip()] = value.strip()
    return out


_DEFAULT = FitSettings()
#: The positive-number options of ``easement fit``: flag, default (FitSettings' and the windows'), help.
_NUMBERS = (
    ("--min-radius", _DEFAULT.min_radius, "smallest radius allowed, m"),
    ("--min-transition-length", _DEFAULT.min_transition_length, "shortest transition allowed, m"),
    ("--penalty", _DEFAULT.penalty, "price of an element: larger gives fewer elements"),
    ("--window", None, "smoothing window of the curvature diagram, m (default: from the noise)"),
    ("--window-length", WINDOW_LENGTH, "long routes are fitted in windows of M m"),
    ("--window-overlap", WINDOW_OVERLAP, "overlap of the windows, m"),
)


def add_arguments(parser, positive, whole) -> None:
    """The options of ``easement fit`` (``positive``, ``whole``: the command line's number types)."""
    parser.add_argument("points", metavar="POINTS", nargs="+", help="survey points: .csv/.txt/.xyz (easting, "
                        "northing [, elevation, station]), .dxf (LWPOLYLINE, POLYLINE, POINT) or .xml (LandXML "
                        "CgPoints, IrregularLine); projected coordinates in metres; several files are several "
                        "routes (a network), each fitted and written on its own (out.toml -> out-<name>.toml)")
    parser.add_argument("--columns", metavar="MAP", help="text: which columns, e.g. easting=E,northing=N,station=CH "
                        "(header names or 1-based positions; default: by header name, else columns 1, 2 [, 3])")
    parser.add_argument("--layer", metavar="L", help="DXF: read this layer only")
    parser.add_argument("--order", choices=("auto", "input", "station", "route"), default="auto",
                        help="how to order the points: by station, as given, along the route (default: auto)")
    parser.add_argument("--family", choices=FAMILY_CHOICES, default=_DEFAULT.family,
                        help="the transitions' family, or best (by residual; default: %(default)s)")
    for flag, default, help_ in _NUMBERS:
        parser.add_argument(flag, type=positive, default=default, metavar="M",
                            help=help_ + ("" if default is None else " (default: %(default)g)"))
    parser.add_argument("--loss", choices=("soft_l1", "huber", "cauchy", "arctan", "linear"), default=_DEFAULT.loss,
                        help="least-squares loss; linear is plain least squares (default: %(default)s)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="Dask scheduler for the windows (tcp://HOST:PORT), or serial; default: a local "
                        "cluster on this machine's cores when Dask is installed and there are several windows")
    parser.add_argument("--max-points", type=whole(3, 100_000_000, " (points)"), default=MAX_POINTS, metavar="N",
                        help="most points read (default: %(default)s)")
    parser.add_argument("--max-file-bytes", type=whole(1, 1 << 40, " (bytes)"), metavar="B",
                        help="largest input file, bytes (default: 64 MiB)")
    parser.add_argument("--name", metavar="NAME", help="the alignment's name (default: the file's stem; one "
                        "POINTS file only)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--spec", metavar="FILE", action="append", default=[],
                        help="write the fitted alignment as an element-wise spec (.toml or .json)")
    parser.add_argument("--export", metavar="PATH", action="append", default=[],
                        help="write the fitted alignment to PATH: .dxf, .ifc, .xml (LandXML), .csv (setting out)")
    parser.add_argument("--offsets", metavar="FILE", help="write each point's station and signed offset (CSV)")
    parser.add_argument("--plot", metavar="FILE", action="append", default=[],
                        help="write the figure (plan with residuals exaggerated, curvature, residuals) to FILE "
                        "(.svg, .png or .pdf)")


def route_names(paths, name: str | None = None) -> list[str]:
    """The routes' names: ``name`` for one file, else each file's stem (a repeated stem gets ``-2``, ``-3``, …).

    >>> route_names(["a/north.csv", "b/north.csv", "south.dxf"])
    ['north', 'north-2', 'south']
    >>> route_names(["p.csv"], "Main line")
    ['Main line']
    """
    if name is not None:
        if len(paths) != 1:
            raise EasementError(f"--name {name!r} names one route, and {len(paths)} POINTS files were given: drop "
                                "--name (each route is named by its file's stem)", field="name", value=name)
        return [name]
    out, seen = [], set()
    for path in paths:
        stem, n = Path(path).stem, 1
        candidate = stem
        while candidate.lower() in seen:
            n += 1
            candidate = f"{stem}-{n}"
        seen.add(candidate.lower())
        out.append(candidate)
    return out


def route_targets(path, names: list[str]) -> list[Path]:
    """One target per route: ``path`` itself for one route, else :func:`~easement.io.alignment_export.alignment_path`.

    >>> [p.name for p in route_targets("out/fit.toml", ["north", "south"])]
    ['fit-north.toml', 'fit-south.toml']
    """
    if len(names) == 1:
        return [Path(path)]
    from ..io.alignment_export import alignment_path

    taken: set = set()
    return [alignment_path(path, name, taken) for name in names]


def _check_targets(args, names: list[str]) -> None:
    """Every output target checked before the fit (suffix, folder, not an input, not twice; one per route)."""
    import os

    from ..io.export import check_target, claim_target, suffix_of

    seen: dict = {}
    protect = {os.path.realpath(p) for p in args.points}
    for path in args.spec:
        if Path(path).suffix.lower() not in SPEC_SUFFIXES:
            raise EasementError(f"--spec {path}: suffix must be one of {', '.join(SPEC_SUFFIXES)}", field="spec",
                                value=path)
    for path in args.spec + ([args.offsets] if args.offsets else []):
        for target in route_targets(path, names):
            check_target(target)
            claim_target(target, seen, protect)
    if args.plot:
        from .. import plot

        for path in args.plot:
            suffix_of(path, plot.FORMATS, "plot")
            for target in route_targets(path, names):
                check_target(target)
                claim_target(target, seen, protect)
        plot.require_matplotlib()
    if args.export:
        from ..io.alignment_export import alignment_targets, check_alignment_exports

        targets = [t for t, _ in alignment_targets(args.export, names)]
        check_alignment_exports(targets, protect=[*args.points, *seen], profile=False)


def run(args, stdout, progress=None) -> int:
    """``easement fit``: read, fit, write the targets, print the summary; 0 on success (errors raise).

    ``args.points`` is a list of files (a single path is one); several are
    several routes (see the module's text).
    """
    from dataclasses import replace

    from ..fitting import fit_points, fit_routes, read_points
    from ..limits import LIMITS

    paths = [args.points] if isinstance(args.points, (str, Path)) else list(args.points)
    args.points = paths
    names = route_names(paths, args.name)
    _check_targets(args, names)
    limits = LIMITS if args.max_file_bytes is None else replace(LIMITS, max_file_bytes=args.max_file_bytes)
    surveys = [read_points(path, columns=_columns(args.columns), layer=args.layer, limits=limits,
                           max_points=args.max_points) for path in paths]
    settings = FitSettings(family=args.family, min_radius=args.min_radius,
                           min_transition_length=args.min_transition_length, penalty=args.penalty, loss=args.loss,
                           window=args.window)
    options = dict(order=args.order, window_length=args.window_length, window_overlap=args.window_overlap,
                   scheduler=args.scheduler, progress=progress)
    if len(surveys) == 1:
        results = [fit_points(surveys[0], settings, **options)]
    else:
        results = fit_routes(surveys, settings, **options)
    summaries = [fit_summary(result, name) for result, name in zip(results, names)]
    from ..io.atomic import atomic_path

    for path in args.spec:
        for target, summary in zip(route_targets(path, names), summaries):
            with atomic_path(target) as tmp:
                Path(tmp).write_text(spec_text(summary["spec"], target.suffix.lower()), encoding="utf-8")
    if args.offsets:
        for target, result in zip(route_targets(args.offsets, names), results):
            write_offsets(target, result)
    if args.export:
        from ..alignment.route import Route
        from ..io.alignment_export import export_alignment

        routes = [Route(result.alignment(), None, name) for result, name in zip(results, names)]
        export_alignment(args.export, routes[0] if len(routes) == 1 else routes)
    if args.plot:
        from .. import plot
        from ..fit_figure import fit_figure

        for k, (result, name) in enumerate(zip(results, names)):
            figure = fit_figure(result, title=name)
            for path in args.plot:
                plot.save(figure, route_targets(path, names)[k])
    if len(summaries) == 1:
        text = json.dumps(summaries[0], indent=2, allow_nan=False) if args.json else format_fit(summaries[0])
    else:  # several: a JSON list in file order, or the summaries one after another
        text = (json.dumps(summaries, indent=2, allow_nan=False) if args.json
                else "\n\n".join(format_fit(summary) for summary in summaries))
    stdout.write(text + "\n")
    return 0
