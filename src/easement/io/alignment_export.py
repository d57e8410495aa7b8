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
  the setting-out table.

Suffixes are case-insensitive.  ``options`` maps a format name to the keyword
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

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from ..errors import EasementError
from .export import ExportFormat, check_options, check_target, claim_target, write_staged

__all__ = ["ALIGNMENT_FORMATS", "ALIGNMENT_FORMAT_NAMES", "check_alignment_exports", "export_alignment",
           "route_parts", "targets_of"]

_REGISTRY = (
    ExportFormat("dxf", (".dxf",), "DXF", "easement.io.alignment_dxf", "write_alignment_dxf", "ezdxf",
                 "easement[dxf]"),
    ExportFormat("ifc", (".ifc",), "IFC", "easement.io.alignment_ifc", "write_alignment_ifc", "ifcopenshell",
                 "easement[ifc]"),
    ExportFormat("landxml", (".xml",), "LandXML", "easement.io.alignment_landxml", "write_alignment_landxml"),
    ExportFormat("csv", (".csv",), "setting-out CSV", "easement.io.alignment_csv", "write_alignment_csv"),
)

#: File suffix (lower case, with the dot) → its :class:`~easement.io.export.ExportFormat`.
ALIGNMENT_FORMATS: dict[str, ExportFormat] = {suffix: f for f in _REGISTRY for suffix in f.suffixes}
#: Format names, the keys of ``options``.
ALIGNMENT_FORMAT_NAMES = tuple(f.name for f in _REGISTRY)


def route_parts(route):
    """``(horizontal, profile, name)`` of a route, checked by duck typing.

    A route is anything with ``.horizontal`` (a
    :class:`~easement.alignment.horizontal.HorizontalAlignment`: it needs
    ``elements``, ``joints`` and ``key_points``), ``.profile`` (a
    :class:`~easement.alignment.vertical.VerticalProfile` or ``None``) and
    ``.name`` (a non-empty string), such as
    :class:`~easement.alignment.route.Route`.
    """
    for attribute in ("horizontal", "profile", "name"):
        if not hasattr(route, attribute):
            raise EasementError(
                f"route = {route!r} is not a route: it has no .{attribute}; give an easement.alignment.route.Route"
            )
    horizontal = route.horizontal
    for attribute in ("elements", "joints", "key_points"):
        if not hasattr(horizontal, attribute):
            raise EasementError(f"route.horizontal is a {type(horizontal).__name__}, not a HorizontalAlignment")
    if route.profile is not None and not hasattr(route.profile, "elements"):
        raise EasementError(f"route.profile is a {type(route.profile).__name__}, not a VerticalProfile or None")
    if not isinstance(route.name, str) or not route.name.strip():
        raise EasementError(f"route.name = {route.name!r} must be a non-empty string")
    return horizontal, route.profile, route.name


def _format_of(path: Path) -> ExportFormat:
    suffix = path.suffix.lower()
    if suffix not in ALIGNMENT_FORMATS:
        raise EasementError(f"cannot export {str(path)!r}: unknown suffix {path.suffix or '(none)'!r} for an "
                            f"alignment; valid suffixes: {', '.join(ALIGNMENT_FORMATS)}")
    return ALIGNMENT_FORMATS[suffix]


def targets_of(path, fmt: ExportFormat, profile: bool, options: Mapping | None = None) -> tuple[Path, ...]:
    """The files one export produces: the target, and for DXF with a profile its ``<stem>_profile.dxf``."""
    target = Path(path)
    if fmt.name == "dxf" and profile and (options or {}).get("profile", True) is not False:
        from .alignment_dxf import profile_drawing_path

        return target, profile_drawing_path(target)
    return (target,)


def check_alignment_exports(paths: Sequence, options: Mapping | None = None, *, protect: Sequence = (),
                            profile: bool = True) -> list[ExportFormat]:
    """Check alignment export targets and their options before any work; return their formats.

    Parameters
    ----------
    paths : sequence of path-like
        Targets ending in ``.dxf``, ``.ifc``, ``.xml`` or ``.csv`` (any case).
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

    Raises
    ------
    EasementError
        One line naming the path (or option) and what is wrong: unknown
        suffix (the valid ones are listed), missing or unwritable folder, a
        target that is a folder, a file given twice (also the profile drawing
        of a ``.dxf`` coinciding with another target), an input file, a
        missing optional library (with the pip extra), a bad option.
    """
    options = check_options(options, ALIGNMENT_FORMAT_NAMES, "alignment format")
    formats, seen = [], {}
    protected = {os.path.realpath(p) for p in protect}
    for path in paths:
        target = Path(path)
        fmt = _format_of(target)
        for file in targets_of(target, fmt, profile, options.get(fmt.name)):
            check_target(file)
            claim_target(file, seen, protected)
        fmt.writer()
        formats.append(fmt)
    for fmt in {f.name: f for f in formats}.values():
        fmt.check_options(options.get(fmt.name))
    return formats


def export_alignment(paths: Sequence, route, *, options: Mapping | None = None) -> list[Path]:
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
        ``.horizontal``, ``.profile`` and ``.name`` (:func:`route_parts`).
    options : mapping, optional
        Format name → keyword arguments of its writer.

    Returns
    -------
    list of Path
        Every file written, in the order of ``paths`` (a ``.dxf`` target
        followed by its profile drawing).
    """
    _, profile, _ = route_parts(route)
    options = check_options(options, ALIGNMENT_FORMAT_NAMES, "alignment format")
    targets = [Path(p) for p in paths]
    formats = check_alignment_exports(targets, options, profile=profile is not None)
    jobs = []
    for target, fmt in zip(targets, formats):
        given = dict(options.get(fmt.name) or {})

        def job(staged, fmt=fmt, given=given):
            fmt.writer()(staged[0], route, **given)

        jobs.append((targets_of(target, fmt, profile is not None, given), job, fmt.description))
    return write_staged(jobs)
