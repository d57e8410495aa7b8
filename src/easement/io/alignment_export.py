r"""Exports of a whole route: the writer follows the file's suffix, all files or none.

* ``.dxf`` (``dxf``): :func:`easement.io.alignment_dxf.write_alignment_dxf` — the
  plan, and the profile in ``<stem>_profile.dxf`` beside it when the route has
  one; needs ``easement[dxf]`` (ezdxf);
* ``.ifc`` (``ifc``): :func:`easement.io.alignment_ifc.write_alignment_ifc` —
  IFC 4.3 ``IfcAlignment`` with horizontal and vertical layouts; needs
  ``easement[ifc]`` (IfcOpenShell);
* ``.xml`` (``landxml``): :func:`easement.io.alignment_landxml.write_alignment_landxml` —
  LandXML 1.2 ``Alignment`` with ``CoordGeom`` and ``Profile``;
* ``.csv`` (``csv``): :func:`easement.io.alignment_csv.write_alignment_csv` —
  the setting-out table;
* with the route's design checks (``export_alignment(..., checks=...)``, as the
  web gives them), also its reports: ``.json`` (``json``):
  :func:`easement.io.design_json.write_route_json`, the ``easement alignment
  --json`` summary, and ``.svg``, ``.png``, ``.pdf`` (``svg``, ``png``, ``pdf``):
  :func:`easement.io.figure.write_route_figure`, needs ``easement[plot]``.

The formats are the ``kind="route"`` entries of the registry
:data:`easement.io.formats.FORMATS`.  Suffixes are case-insensitive.  ``options`` maps a format name to the keyword
arguments of its writer, for example ``{"csv": {"interval": 20.0, "offsets":
(-3.5, 3.5)}, "dxf": {"vertical_exaggeration": 10.0}}``.

:func:`check_alignment_exports` checks everything that can be checked before
any work (the suffix, the folder — it exists, is a folder and is writable —,
that no target is a folder, is given twice or is an input file, that the
writer and its optional library are installed, that the options are ones the
writer takes), and :func:`export_alignment` writes all-or-nothing through
the staging of :func:`easement.io.export.write_staged`: every file is written
into a hidden folder beside its target, and only when all have succeeded
are they renamed into place.  The profile drawing of a ``.dxf`` export is one
of those files: it is checked, staged and renamed with its plan.

Several routes (the alignments of another tool's file, ``easement alignment
FILE.ifc`` without ``--name``) go into one IFC or LandXML file
(:data:`SEVERAL_ROUTES`: their files hold several alignments) and into one
file per route for the other formats, named by :func:`alignment_path`
(``road.csv`` → ``road-<name>.csv``); :func:`alignment_targets` lists them.
"""

from __future__ import annotations

import inspect
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import MappingProxyType

from ..errors import EasementError
from .export import check_options, check_target, claim_target, write_staged
from .formats import ExportFormat, format_of, formats, suffixes

__all__ = ["ALIGNMENT_FORMATS", "ALIGNMENT_FORMAT_NAMES", "SEVERAL_ROUTES", "alignment_path", "alignment_targets",
           "check_alignment_exports", "export_alignment", "route_parts", "routes_of", "targets_of"]

#: File suffix (lower case, with the dot) → its route :class:`~easement.io.formats.ExportFormat`, the
#: exchange formats (read-only; :data:`easement.io.formats.FORMATS` is the registry, with the reports).
ALIGNMENT_FORMATS = MappingProxyType(suffixes("route", reports=False))
#: Exchange format names, the keys of ``options``.
ALIGNMENT_FORMAT_NAMES = tuple(f.name for f in formats("route", reports=False))
#: The formats whose one file holds several alignments (their writers take a list of routes); every
#: other format gets one file per alignment (:func:`alignment_targets`).
SEVERAL_ROUTES = ("ifc", "landxml")


def route_parts(route):
    """``(horizontal, profile, name)`` of a :class:`~easement.alignment.route.Route`.

    A :class:`~easement.alignment.route.Route` checks its parts when it is
    made (a :class:`~easement.alignment.horizontal.HorizontalAlignment`, a
    :class:`~easement.alignment.vertical.VerticalProfile` or ``None``, a
    non-empty name); anything else is an :class:`EasementError`.
    """
    from ..alignment.route import Route

    if not isinstance(route, Route):
        raise EasementError(f"route = {route!r} is a {type(route).__name__}, not a route; give an "
                            "easement.alignment.route.Route")
    return route.horizontal, route.profile, route.name


def routes_of(route) -> tuple:
    """``route`` as a tuple of routes: a :class:`~easement.alignment.route.Route` alone, or a non-empty
    list or tuple of them (the writers of :data:`SEVERAL_ROUTES` put each in one file).

    Anything else is an :class:`EasementError` whose ``field`` is ``route`` (``route[2]`` for a bad item).
    """
    from ..alignment.route import Route

    if isinstance(route, Route):
        return (route,)
    if isinstance(route, (list, tuple)) and route:
        for i, item in enumerate(route):
            if not isinstance(item, Route):
                raise EasementError(f"route[{i}] = {item!r} is a {type(item).__name__}, not a route; give "
                                    "easement.alignment.route.Route objects", field=f"route[{i}]", value=item)
        return tuple(route)
    raise EasementError(f"route = {route!r} is a {type(route).__name__}, not a route; give an "
                        "easement.alignment.route.Route or a non-empty list of them", field="route", value=route)


def targets_of(path, fmt: ExportFormat, profile: bool, options: Mapping | None = None) -> tuple[Path, ...]:
    """The files one export produces: the target, and for DXF with a profile its ``<stem>_profile.dxf``."""
    target = Path(path)
    if fmt.name == "dxf" and profile and (options or {}).get("profile", True) is not False:
        from .dxf.route import profile_drawing_path

        return target, profile_drawing_path(target)
    return (target,)


def _names(reports: bool) -> tuple[str, ...]:
    names = tuple(f.name for f in formats("route", reports=reports))
    return names + ("figure",) if reports else names


def check_alignment_exports(paths: Sequence, options: Mapping | None = None, *, protect: Sequence = (),
                            profile: bool = True, reports: bool = False) -> list[ExportFormat]:
    """Check alignment export targets and their options before any work; return their formats.

    Parameters
    ----------
    paths : sequence of path-like
        Targets ending in ``.dxf``, ``.ifc``, ``.xml`` or ``.csv`` (any case);
        with ``reports`` also ``.json``, ``.svg``, ``.png`` or ``.pdf``.
    options : mapping, optional
        Format name (``dxf``, ``ifc``, ``landxml``, ``csv``) → keyword
        arguments of its writer; an unknown name or keyword is an error.
    protect : sequence of path-like
        Files that must not be overwritten (the spec being read).
    profile : bool
        Whether the route has a profile: then a ``.dxf`` target also writes
        ``<stem>_profile.dxf``, which is checked too.  The default, ``True``,
        checks it whenever the route is not known yet (a check before the
        spec is laid out); :func:`export_alignment` passes the route's.
    reports : bool
        Whether the route's reports (summary JSON, figures: the
        ``report`` formats of :mod:`easement.io.formats`) are valid targets,
        as they are when :func:`export_alignment` is given the design checks.

    Raises
    ------
    EasementError
        One line naming the path (or option) and what is wrong: unknown
        suffix (the valid ones are listed), missing or unwritable folder, a
        target that is a folder, a file given twice (also the profile drawing
        of a ``.dxf`` coinciding with another target), an input file, a
        missing optional library (with the pip extra), a bad option.
    """
    options = check_options(options, _names(reports), "alignment format")
    found, seen = [], {}
    protected = {os.path.realpath(p) for p in protect}
    for path in paths:
        target = Path(path)
        fmt = format_of(target, "route", reports=reports)
        for file in targets_of(target, fmt, profile, fmt.given(options)):
            check_target(file)
            claim_target(file, seen, protected)
        fmt.writer()
        found.append(fmt)
    for fmt in {f.name: f for f in found}.values():
        fmt.check_options(fmt.given(options))
    return found


def alignment_path(path, name: str, taken: set | None = None) -> Path:
    """The file of one alignment of several: ``road.csv`` and ``Main road`` → ``road-Main_road.csv``.

    The name's characters other than ASCII letters, digits, ``.``, ``_`` and
    ``-`` become ``_`` (runs of them one ``_``), leading and trailing ``.``,
    ``_`` and ``-`` are dropped (an empty result is ``alignment``).  ``taken`` (the
    lower-case names already given, updated) makes the names distinct:
    ``-2``, ``-3``, … after the name.

    >>> alignment_path("out/road.csv", "Main road / B-12").as_posix()
    'out/road-Main_road_B-12.csv'
    >>> taken = set(); [alignment_path("r.dxf", n, taken).name for n in ("A 1", "A:1", "")]
    ['r-A_1.dxf', 'r-A_1-2.dxf', 'r-alignment.dxf']
    """
    target = Path(path)
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", str(name)).strip("._-") or "alignment"
    candidate, n = stem, 1
    while taken is not None and f"{target.stem}-{candidate}{target.suffix}".lower() in taken:
        n += 1
        candidate = f"{stem}-{n}"
    file = target.with_name(f"{target.stem}-{candidate}{target.suffix}")
    if taken is not None:
        taken.add(file.name.lower())
    return file


def alignment_targets(paths: Sequence, names: Sequence[str], *, reports: bool = False) -> list[tuple]:
    """What exporting several alignments to ``paths`` writes: ``(target, alignments)`` pairs, in order.

    One alignment (``len(names) == 1``): every path as it is, ``alignments``
    ``(0,)``.  Several: a format of :data:`SEVERAL_ROUTES` (IFC, LandXML,
    whose files hold several alignments) is one file with all of them
    (``alignments`` ``(0, 1, …)``); any other (DXF, CSV, the reports) is one
    file per alignment, :func:`alignment_path` of its name (``road.csv`` →
    ``road-<name>.csv``), ``alignments`` ``(i,)``.  A bad suffix is an
    :class:`EasementError` naming the path (:func:`~easement.io.formats.format_of`).
    """
    if len(names) <= 1:
        return [(Path(p), (0,)) for p in paths]
    found = []
    for path in paths:
        fmt = format_of(Path(path), "route", reports=reports)
        if fmt.name in SEVERAL_ROUTES:
            found.append((Path(path), tuple(range(len(names)))))
        else:
            taken: set = set()
            found.extend((alignment_path(path, name, taken), (i,)) for i, name in enumerate(names))
    return found


def export_alignment(paths: Sequence, route, *, options: Mapping | None = None, checks=None) -> list[Path]:
    """Write a route (or several) to every path in the format of its suffix, all-or-nothing; return the files written.

    All targets and options are checked first (:func:`check_alignment_exports`),
    then every file is written into a staging folder beside its target and
    renamed into place only when all have succeeded
    (:func:`easement.io.export.write_staged`); if any writer fails, no target
    is touched and no file is left behind.

    Parameters
    ----------
    paths : sequence of path-like
    route : Route or sequence of Route
        Several routes (a list or tuple, ``easement alignment FILE`` of a file
        with several alignments): an IFC or LandXML path gets them all in one
        file, any other path one file per route (:func:`alignment_targets`).
    options : mapping, optional
        Format name → keyword arguments of its writer.
    checks : DesignCheckReport or sequence of them, optional
        The route's design checks (:func:`~easement.alignment.checks.check_alignment`),
        one per route for several:
        with them, the reports are valid targets too — ``.json`` (the
        ``easement alignment --json`` summary) and the ``.svg``, ``.png``,
        ``.pdf`` figure — and are written from them.

    Returns
    -------
    list of Path
        Every file written, in the order of ``paths`` (a ``.dxf`` target
        followed by its profile drawing; one alignment's files after another's).
    """
    routes = routes_of(route)
    parts = [route_parts(one) for one in routes]
    reports = checks is not None
    if len(routes) == 1:
        checks = (checks,)
    elif reports and (not isinstance(checks, (list, tuple)) or len(checks) != len(routes)):
        raise EasementError(f"checks must be a list of {len(routes)} design check reports, one per route",
                            field="checks")
    options = check_options(options, _names(reports), "alignment format")
    plan = alignment_targets(paths, [name for _, _, name in parts], reports=reports)
    profiles = [any(parts[i][1] is not None for i in which) for _, which in plan]
    found = check_alignment_exports([t for t, _ in plan], options, profile=any(profiles), reports=reports)
    jobs = []
    for (target, which), fmt, profile in zip(plan, found, profiles):
        given = fmt.given(options)
        writer = fmt.writer()
        if "checks" in inspect.signature(writer).parameters:
            given["checks"] = checks[which[0]]
        thing = routes[which[0]] if len(which) == 1 else tuple(routes[i] for i in which)

        def job(staged, writer=writer, given=given, thing=thing):
            writer(staged[0], thing, **given)

        jobs.append((targets_of(target, fmt, profile, given), job, fmt.label))
    return write_staged(jobs)
