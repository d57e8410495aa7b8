r"""The one registry of export formats, for one transition (``kind="curve"``) and for a route (``kind="route"``).

Every export of easement — ``easement design --export``, ``easement
alignment --export``, :func:`easement.io.export.export_all`,
:func:`easement.io.alignment_export.export_alignment` and the web's
``POST /api/export/design|alignment`` and ``GET /api/formats`` — reads its
formats from :data:`FORMATS`, one :class:`ExportFormat` per ``(name, kind)``:

=========  ===============  ====================  ======================================  ===============
name       curve            route                 media type                              needs
=========  ===============  ====================  ======================================  ===============
dxf        ``.dxf``         ``.dxf`` (+ profile)  ``image/vnd.dxf``                       ``easement[dxf]``
step       ``.step .stp``   —                     ``model/step``
iges       ``.iges .igs``   —                     ``model/iges``
ifc        ``.ifc``         ``.ifc``              ``application/x-step``                  ``easement[ifc]``
landxml    ``.xml``         ``.xml``              ``application/xml``
csv        ``.csv``         ``.csv``              ``text/csv``
json       ``.json``        ``.json`` (report)    ``application/json``
svg        ``.svg``         ``.svg`` (report)     ``image/svg+xml``                       ``easement[plot]``
png        ``.png``         ``.png`` (report)     ``image/png``                           ``easement[plot]``
pdf        ``.pdf``         ``.pdf`` (report)     ``application/pdf``                     ``easement[plot]``
=========  ===============  ====================  ======================================  ===============

The route's ``json`` (the ``easement alignment --json`` summary) and figures
are *reports* of a checked route: their writers take the route's design
checks (``checks=``), so :func:`~easement.io.alignment_export.export_alignment`
writes them only when it is given ``checks`` (the web does; the command line
writes them through ``--json`` and ``--plot``).

Writers are imported lazily (:meth:`ExportFormat.writer`), so that a missing
optional library is an :class:`~easement.errors.EasementError` naming the pip
extra, not an import error at start-up; :meth:`ExportFormat.available` says,
without importing it, whether the library is installed.

>>> [f.name for f in formats("route")]
['dxf', 'ifc', 'landxml', 'csv', 'json', 'svg', 'png', 'pdf']
>>> format_of("road.STP", "curve").name
'step'
>>> format_of("road.step", "route")
Traceback (most recent call last):
...
easement.errors.EasementError: cannot export 'road.step': unknown suffix '.step' for an alignment; valid suffixes: .dxf, .ifc, .xml, .csv
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from ..errors import EasementError

__all__ = ["ExportFormat", "FORMATS", "KINDS", "FIGURE_FORMATS", "formats", "format_of", "find", "suffix_of",
           "suffixes", "installed"]

#: The two kinds of exported thing: one placed transition, a whole route.
KINDS = ("curve", "route")
#: The figure formats (matplotlib's); ``options["figure"]`` applies to all three.
FIGURE_FORMATS = ("svg", "png", "pdf")


def installed(module: str) -> bool:
    """True if ``module`` can be imported (found without importing it, except its parent packages).

    A ``None`` in :data:`sys.modules` (an import blocked on purpose) is not installed.
    """
    if module in sys.modules and sys.modules[module] is None:
        return False
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


@dataclass(frozen=True)
class ExportFormat:
    """One export format of one kind of thing.

    Parameters
    ----------
    name : str
        The format's name (``"dxf"``, …, ``"svg"``): the key of its writer's
        options and the web's ``format``.
    kind : str
        ``"curve"`` (the writer takes a :class:`~easement.placement.PlacedCurve`)
        or ``"route"`` (a :class:`~easement.alignment.route.Route`).
    suffixes : tuple of str
        Lower-case file suffixes, with the dot; the first is the one the web gives.
    media_type : str
        The download's media type.
    label : str
        The format named for a person (``"setting-out CSV"``), in messages and buttons.
    module, function : str
        Where the writer ``function(path, thing, **options)`` lives (imported lazily).
    requires : str or None
        Top-level module of the third-party library the writer needs.
    extra : str or None
        The pip extra that installs it (``"easement[dxf]"``).
    report : bool
        A report of a checked route (its writer takes ``checks=``), not an
        exchange file of its geometry.
    """

    name: str
    kind: str
    suffixes: tuple[str, ...]
    media_type: str
    label: str
    module: str
    function: str
    requires: str | None = None
    extra: str | None = None
    report: bool = False

    @property
    def description(self) -> str:
        """The :attr:`label` (the name this field had before the registry was one)."""
        return self.label

    @property
    def suffix(self) -> str:
        """The first suffix, the one a download is given."""
        return self.suffixes[0]

    def available(self) -> bool:
        """Whether the optional library is installed here (looked up, not imported)."""
        return self.requires is None or installed(self.requires)

    def writer(self):
        """The writer function; :class:`EasementError` naming the pip extra if its library is not installed."""
        if not self.available():
            raise EasementError(f"{self.label} export needs {self.requires}, which is not installed: "
                                f"pip install '{self.extra}'")
        try:
            module = importlib.import_module(self.module)
        except ModuleNotFoundError as error:
            if error.name and (self.module + ".").startswith(error.name + "."):
                raise  # easement's own module: a defect of this installation, not a missing extra
            hint = f": pip install '{self.extra}'" if self.extra else ""
            raise EasementError(f"{self.label} export needs {error.name}, which is not installed{hint}") from None
        return getattr(module, self.function)

    def given(self, options: Mapping | None) -> dict:
        """This format's keyword arguments out of ``options`` (format name → keyword arguments).

        For a figure, ``options["figure"]`` (all figures) comes first, then
        ``options["svg"]`` (say).
        """
        options = options or {}
        out: dict = {}
        if self.name in FIGURE_FORMATS:
            out.update(options.get("figure") or {})
        out.update(options.get(self.name) or {})
        return out

    def options(self, spec, given: Mapping | None) -> dict:
        """A curve writer's keyword arguments: defaults from ``spec`` (a DesignSpec or ``None``), then ``given``."""
        out: dict = {}
        if self.kind == "curve":
            if self.name == "csv" and spec is not None:
                out["speed"] = spec.speed
            elif self.name == "json":
                out["spec"] = spec
            elif self.name in FIGURE_FORMATS:
                out["speed"], out["comfort_limit"] = _spec_speed(spec)
        out.update(given or {})
        return out

    def check_options(self, given: Mapping | None) -> None:
        """Raise :class:`EasementError` if ``given`` has a keyword the writer does not take."""
        writer = self.writer()
        try:
            signature = inspect.signature(writer)
        except (TypeError, ValueError):  # pragma: no cover - builtins only
            return
        keywords = self.options(None, given)
        if "checks" in signature.parameters:  # a route report: export_alignment gives the checks
            keywords = {"checks": None, **keywords}
        try:
            signature.bind("path", "thing", **keywords)
        except TypeError as error:
            valid = [p.name for p in list(signature.parameters.values())[2:]
                     if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD) and p.name != "checks"]
            raise EasementError(f"{self.name} export options {sorted(given or {})}: {error}; "
                                f"valid options: {', '.join(valid) or 'none'}") from None

    def as_dict(self) -> dict:
        """The JSON-ready entry of ``GET /api/formats``."""
        return {"name": self.name, "kind": self.kind, "suffixes": list(self.suffixes), "media_type": self.media_type,
                "label": self.label, "extra": self.extra, "available": self.available()}


def _spec_speed(spec) -> tuple[float, float]:
    from ..units import DEFAULT_COMFORT_LIMIT, DEFAULT_SPEED_KMH, kmh_to_ms

    if spec is None:
        return kmh_to_ms(DEFAULT_SPEED_KMH), DEFAULT_COMFORT_LIMIT
    return spec.speed, spec.comfort_limit


def _figures(kind: str, module: str, function: str) -> tuple[ExportFormat, ...]:
    media = {"svg": "image/svg+xml", "png": "image/png", "pdf": "application/pdf"}
    return tuple(ExportFormat(name, kind, (f".{name}",), media[name], f"{name.upper()} figure", module, function,
                              "matplotlib", "easement[plot]", report=kind == "route") for name in FIGURE_FORMATS)


#: Every export format, curve formats first, each kind in the order the web lists them.
FORMATS: tuple[ExportFormat, ...] = (
    ExportFormat("dxf", "curve", (".dxf",), "image/vnd.dxf", "DXF", "easement.io.dxf.curve", "write_dxf",
                 "ezdxf", "easement[dxf]"),
    ExportFormat("step", "curve", (".step", ".stp"), "model/step", "STEP", "easement.io.step", "write_step"),
    ExportFormat("iges", "curve", (".iges", ".igs"), "model/iges", "IGES", "easement.io.iges", "write_iges"),
    ExportFormat("ifc", "curve", (".ifc",), "application/x-step", "IFC", "easement.io.ifc.curve", "write_ifc",
                 "ifcopenshell", "easement[ifc]"),
    ExportFormat("landxml", "curve", (".xml",), "application/xml", "LandXML", "easement.io.landxml.curve",
                 "write_landxml"),
    ExportFormat("csv", "curve", (".csv",), "text/csv", "setting-out CSV", "easement.io.csv.curve", "write_csv"),
    ExportFormat("json", "curve", (".json",), "application/json", "design JSON", "easement.io.design_json",
                 "write_design_json"),
    *_figures("curve", "easement.io.figure", "write_figure"),
    ExportFormat("dxf", "route", (".dxf",), "image/vnd.dxf", "DXF", "easement.io.dxf.route",
                 "write_alignment_dxf", "ezdxf", "easement[dxf]"),
    ExportFormat("ifc", "route", (".ifc",), "application/x-step", "IFC", "easement.io.ifc.route",
                 "write_alignment_ifc", "ifcopenshell", "easement[ifc]"),
    ExportFormat("landxml", "route", (".xml",), "application/xml", "LandXML", "easement.io.landxml.route",
                 "write_alignment_landxml"),
    ExportFormat("csv", "route", (".csv",), "text/csv", "setting-out CSV", "easement.io.csv.route",
                 "write_alignment_csv"),
    ExportFormat("json", "route", (".json",), "application/json", "route summary JSON", "easement.io.design_json",
                 "write_route_json", report=True),
    *_figures("route", "easement.io.figure", "write_route_figure"),
)


def _kind(kind: str) -> str:
    if kind not in KINDS:
        raise EasementError(f"kind = {kind!r} is not an export kind; valid: {', '.join(map(repr, KINDS))}")
    return kind


def formats(kind: str, *, reports: bool = True) -> tuple[ExportFormat, ...]:
    """The formats of ``kind`` (``"curve"`` or ``"route"``), in order; without the route reports if not ``reports``."""
    _kind(kind)
    return tuple(f for f in FORMATS if f.kind == kind and (reports or not f.report))


def find(name: str, kind: str) -> ExportFormat:
    """The format called ``name`` for ``kind``; :class:`EasementError` listing the valid names otherwise."""
    for fmt in formats(kind):
        if fmt.name == name:
            return fmt
    names = ", ".join(f.name for f in formats(kind))
    raise EasementError(f"format = {name!r} is not known for a {kind}; valid formats: {names}")


def suffixes(kind: str, *, reports: bool = True) -> dict[str, ExportFormat]:
    """File suffix (lower case, with the dot) → its format, for ``kind``."""
    return {suffix: f for f in formats(kind, reports=reports) for suffix in f.suffixes}


def suffix_of(path, valid, what: str = "export", of: str = "") -> str:
    """The lower-case suffix of ``path`` if it is one of ``valid``, else one line saying what would be valid.

    A folder is named as a folder (not as a file without a suffix), so that
    ``--export somefolder`` and ``--plot somefolder`` read alike; ``of``
    (``" for an alignment"``) follows the unknown suffix in the message.
    """
    path = Path(path)
    if path.is_dir():
        raise EasementError(f"cannot {what} {str(path)!r}: it is a folder; give a file name in it, "
                            f"with one of the suffixes {', '.join(valid)}")
    suffix = path.suffix.lower()
    if suffix not in valid:
        raise EasementError(f"cannot {what} {str(path)!r}: unknown suffix {path.suffix or '(none)'!r}{of}; "
                            f"valid suffixes: {', '.join(valid)}")
    return suffix


def format_of(path, kind: str, *, reports: bool = False) -> ExportFormat:
    """The format of ``kind`` that ``path``'s suffix (any case) names; :class:`EasementError` listing the valid ones.

    The route reports (JSON, figures) are among the valid ones only with ``reports``.
    """
    valid = suffixes(kind, reports=reports)
    return valid[suffix_of(path, valid, of=" for an alignment" if kind == "route" else "")]
