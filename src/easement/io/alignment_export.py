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
"""

from __future__ import annotations

import inspect
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import MappingProxyType

from ..errors import EasementError
from .export import check_options, check_target, claim_target, write_staged
from .formats import ExportFormat, format_of, formats, suffixes

__all__ = ["ALIGNMENT_FORMATS", "ALIGNMENT_FORMAT_NAMES", "check_alignment_exports", "export_alignment",
           "route_parts", "targets_of"]

#: File suffix (lower case, with the dot) → its route :class:`~easement.io.formats.ExportFormat`, the
#: exchange formats (read-only; :data:`easement.io.formats.FORMATS` is the registry, with the reports).
ALIGNMENT_FORMATS = MappingProxyType(suffixes("route", reports=False))
#: Exchange format names, the keys of ``options``.
ALIGNMENT_FORMAT_NAMES = tuple(f.name for f in formats("route", reports=False))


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


def export_alignment(paths: Sequence, route, *, options: Mapping | None = None, checks=None) -> list[Path]:
    """Write a route to every path in the format of its suffix, all-or-nothing; return the files written.

    All targets and options are checked first (:func:`check_alignment_exports`),
    then every file is written into a staging folder beside its target and
    renamed into place only when all have succeeded
    (:func:`easement.io.export.write_staged`); if any writer fails, no target
    is touched and no file is left behind.

    Parameters
    ----------
    paths : sequence of path-like
    route : Route
    options : mapping, optional
        Format name → keyword arguments of its writer.
    checks : DesignCheckReport, optional
        The route's design checks (:func:`~easement.alignment.checks.check_alignment`):
        with them, the reports are valid targets too — ``.json`` (the
        ``easement alignment --json`` summary) and the ``.svg``, ``.png``,
        ``.pdf`` figure — and are written from them.

    Returns
    -------
    list of Path
        Every file written, in the order of ``paths`` (a ``.dxf`` target
        followed by its profile drawing).
    """
    _, profile, _ = route_parts(route)
    reports = checks is not None
    options = check_options(options, _names(reports), "alignment format")
    targets = [Path(p) for p in paths]
    found = check_alignment_exports(targets, options, profile=profile is not None, reports=reports)
    jobs = []
    for target, fmt in zip(targets, found):
        given = fmt.given(options)
        writer = fmt.writer()
        if "checks" in inspect.signature(writer).parameters:
            given["checks"] = checks

        def job(staged, writer=writer, given=given):
            writer(staged[0], route, **given)

        jobs.append((targets_of(target, fmt, profile is not None, given), job, fmt.label))
    return write_staged(jobs)
