r"""One entry point for every file format: the writer follows the file's suffix.

* ``.dxf`` (``dxf``): :func:`easement.io.dxf.write_dxf`, needs ``easement[dxf]`` (ezdxf);
* ``.step``, ``.stp`` (``step``): :func:`easement.io.step.write_step`;
* ``.iges``, ``.igs`` (``iges``): :func:`easement.io.iges.write_iges`;
* ``.ifc`` (``ifc``): :func:`easement.io.ifc.write_ifc`, needs ``easement[ifc]`` (IfcOpenShell);
* ``.xml`` (``landxml``): :func:`easement.io.landxml.write_landxml`;
* ``.csv`` (``csv``): :func:`easement.io.setting_out.write_csv`;
* ``.json`` (``json``): :func:`easement.io.design_json.write_design_json`;
* ``.svg``, ``.png``, ``.pdf`` (``figure``): :func:`write_figure`
  (:func:`easement.plot.transition_figure` and :func:`easement.plot.save`), needs
  ``easement[plot]`` (matplotlib).

Suffixes are case-insensitive.  ``options`` maps a format name to the keyword
arguments of its writer, for example ``{"csv": {"interval": 20.0},
"landxml": {"chord_tolerance": 0.0005}, "dxf": {...}}``.  With a ``spec``, the
CSV's ``z`` column and the figure use the spec's speed and comfort limit,
and the design file stores the spec.

:func:`check_export_path` (one file) and :func:`check_exports` (several, with
their options) check everything that can be checked before any work — the
suffix, the folder (it exists, is a folder and is writable), that the target
is not a folder, that the writer and its optional library are installed, and
that the options are ones the writer takes — so that a bad target fails
before anything is designed or written.  :func:`export` writes one file;
:func:`export_all` writes several all-or-nothing: each is written (itself
atomically) into a hidden staging folder beside its target and only when
every one has succeeded are they renamed into place (:func:`write_staged`,
which the alignment exports of :mod:`easement.io.alignment_export` use too;
:func:`check_target` is the folder check they share).  A staging folder is
locked by its process, and every export first removes the ones no live
process owns (:mod:`easement.io.atomic`), so that an export killed half-way
(``kill -9``) leaves neither a partial target nor, after the next export, its
staging folder.

Writers are imported lazily, so an optional library that is missing is an
:class:`~easement.errors.EasementError` naming the extra to install, raised by
the check, not an import error at start-up.
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import inspect
import os
import secrets
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import EasementError
from ..placement import PlacedCurve
from .atomic import staging_folder

__all__ = ["ExportFormat", "FORMATS", "FORMAT_NAMES", "check_export_path", "check_target", "claim_target",
           "check_exports", "export", "export_all", "write_staged", "write_figure"]


def _installed(module: str) -> bool:
    """True if ``module`` can be imported (without importing it, except its parent packages)."""
    if module in sys.modules:
        return sys.modules[module] is not None
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def _spec_speed(spec) -> tuple[float, float]:
    from .spec import DEFAULT_COMFORT_LIMIT, DEFAULT_SPEED_KMH

    if spec is None:
        return DEFAULT_SPEED_KMH / 3.6, DEFAULT_COMFORT_LIMIT
    return spec.speed, spec.comfort_limit


def write_figure(path, placed: PlacedCurve, *, speed: float, comfort_limit: float, title: str | None = None,
                 comb_scale: float | None = None) -> None:
    """The figure of :func:`easement.plot.transition_figure` for ``placed.curve``, saved by suffix.

    ``speed`` in m/s and ``comfort_limit`` in m/s³ for the z panel; ``title``
    defaults to ``"<name>: <form>, degree <n>"``.
    """
    from .. import plot

    curve = placed.curve
    if title is None:
        title = f"{placed.name}: {curve.form}, degree {curve.degree}"
    figure = plot.transition_figure([curve], speed=speed, comfort_limit=comfort_limit, title=title,
                                    comb_scale=comb_scale)
    plot.save(figure, path)


@dataclass(frozen=True)
class ExportFormat:
    """One export format of the registry.

    Parameters
    ----------
    name : str
        The format's name, the key of its options.
    suffixes : tuple of str
        Lower-case file suffixes, with the dot.
    description : str
    module, function : str
        Where the writer ``function(path, placed, **options)`` lives (imported lazily).
    requires : str or None
        Top-level module of the optional library the writer needs.
    extra : str or None
        The pip extra that installs it.
    """

    name: str
    suffixes: tuple[str, ...]
    description: str
    module: str
    function: str
    requires: str | None = None
    extra: str | None = None

    def writer(self):
        """The writer function; :class:`EasementError` if it or its library is not installed."""
        if self.requires is not None and not _installed(self.requires):
            raise EasementError(f"{self.description} export needs {self.requires}, which is not installed: "
                                f"pip install '{self.extra}'")
        if not _installed(self.module):
            raise EasementError(f"{self.description} export is not available in this installation "
                                f"(module {self.module} is missing)")
        try:
            module = importlib.import_module(self.module)
        except ModuleNotFoundError as error:
            hint = f": pip install '{self.extra}'" if self.extra else ""
            raise EasementError(f"{self.description} export needs {error.name}, which is not installed{hint}") from None
        return getattr(module, self.function)

    def options(self, spec, given: Mapping | None) -> dict:
        """The keyword arguments for the writer: defaults from ``spec`` (or ``None``), then ``given``."""
        out: dict = {}
        if self.name == "csv" and spec is not None:
            out["speed"] = spec.speed
        elif self.name == "json":
            out["spec"] = spec
        elif self.name == "figure":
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
        try:
            signature.bind("path", "placed", **self.options(None, given))
        except TypeError as error:
            valid = [p.name for p in list(signature.parameters.values())[2:]
                     if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)]
            raise EasementError(f"{self.name} export options {sorted(given or {})}: {error}; "
                                f"valid options: {', '.join(valid) or 'none'}") from None


_REGISTRY = (
    ExportFormat("dxf", (".dxf",), "DXF", "easement.io.dxf", "write_dxf", "ezdxf", "easement[dxf]"),
    ExportFormat("step", (".step", ".stp"), "STEP", "easement.io.step", "write_step"),
    ExportFormat("iges", (".iges", ".igs"), "IGES", "easement.io.iges", "write_iges"),
    ExportFormat("ifc", (".ifc",), "IFC", "easement.io.ifc", "write_ifc", "ifcopenshell", "easement[ifc]"),
    ExportFormat("landxml", (".xml",), "LandXML", "easement.io.landxml", "write_landxml"),
    ExportFormat("csv", (".csv",), "setting-out CSV", "easement.io.setting_out", "write_csv"),
    ExportFormat("json", (".json",), "design JSON", "easement.io.design_json", "write_design_json"),
    ExportFormat("figure", (".svg", ".png", ".pdf"), "figure", "easement.io.export", "write_figure",
                 "matplotlib", "easement[plot]"),
)

#: File suffix (lower case, with the dot) → its :class:`ExportFormat`.
FORMATS: dict[str, ExportFormat] = {suffix: f for f in _REGISTRY for suffix in f.suffixes}
#: Format names, the keys of ``options``.
FORMAT_NAMES = tuple(f.name for f in _REGISTRY)


def suffix_of(path, valid, what: str = "export") -> str:
    """The lower-case suffix of ``path`` if it is one of ``valid``, else one line saying what would be valid.

    A folder is named as a folder (not as a file without a suffix), so that
    ``--export somefolder`` and ``--plot somefolder`` read alike.
    """
    path = Path(path)
    if path.is_dir():
        raise EasementError(f"cannot {what} {str(path)!r}: it is a folder; give a file name in it, "
                            f"with one of the suffixes {', '.join(valid)}")
    suffix = path.suffix.lower()
    if suffix not in valid:
        raise EasementError(f"cannot {what} {str(path)!r}: unknown suffix {path.suffix or '(none)'!r}; "
                            f"valid suffixes: {', '.join(valid)}")
    return suffix


def _format_of(path: Path) -> ExportFormat:
    return FORMATS[suffix_of(path, FORMATS)]


def _folder(path: Path) -> Path:
    return path.parent if str(path.parent) else Path(".")


def check_export_path(path: str | os.PathLike) -> ExportFormat:
    """Check that ``path`` can be exported to, before any work; return its format.

    Checks the suffix (case-insensitive, one of :data:`FORMATS`), that the
    folder exists, is a folder and is writable (by creating and removing a
    probe file), that the target is not a folder, and that the writer and its
    optional library are installed.

    Raises
    ------
    EasementError
        With a one-line message naming the path and what is wrong.
    """
    target = Path(path)
    fmt = _format_of(target)
    check_target(target)
    fmt.writer()
    return fmt


def check_target(path: str | os.PathLike) -> Path:
    """Check, before any work, that a file can be written at ``path``; return it as a :class:`~pathlib.Path`.

    The folder must exist, be a folder and be writable (a probe file is
    created and removed), and the target must not be a folder.  The suffix
    is not looked at: :func:`check_export_path` and the alignment exports
    (:mod:`easement.io.alignment_export`) check their own.

    Raises
    ------
    EasementError
        With a one-line message naming the path and what is wrong.
    """
    target = Path(path)
    folder = _folder(target)
    if not folder.exists():
        raise EasementError(f"cannot export {str(target)!r}: folder {str(folder)!r} does not exist")
    if not folder.is_dir():
        raise EasementError(f"cannot export {str(target)!r}: {str(folder)!r} is not a folder")
    if target.is_dir():
        raise EasementError(f"cannot export {str(target)!r}: it is a folder")
    probe = folder / f".{target.name}.{secrets.token_hex(6)}.probe"
    try:
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
    except OSError as error:
        raise EasementError(f"cannot export {str(target)!r}: folder {str(folder)!r} is not writable "
                            f"({error.strerror or error})") from None
    else:
        probe.unlink()
    return target


def claim_target(path, seen: dict, protected: set) -> None:
    """Record ``path`` among the targets of one export (``seen``: real path → path as given).

    A file given twice, or one of the ``protected`` real paths (the input files),
    is an :class:`EasementError`.
    """
    real = os.path.realpath(path)
    if real in seen:
        raise EasementError(f"cannot export {str(path)!r}: the same file is given twice "
                            f"(also as {str(seen[real])!r})")
    if real in protected:
        raise EasementError(f"cannot export {str(path)!r}: it would overwrite an input file")
    seen[real] = path


def check_options(options: Mapping | None, names=None, kind: str = "format") -> dict:
    """Validate ``options``: format name (one of ``names``) → keyword arguments of its writer.

    ``kind`` names the formats in messages (e.g. "alignment format").
    """
    names = FORMAT_NAMES if names is None else names
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise EasementError(f"options must map format names to keyword arguments, got {type(options).__name__}")
    for name, given in options.items():
        if name not in names:
            raise EasementError(f"options: unknown {kind} {name!r}; valid formats: {', '.join(names)}")
        if not isinstance(given, Mapping):
            raise EasementError(f"options[{name!r}] must be a mapping of keyword arguments, got {given!r}")
    return dict(options)


def check_exports(paths: Sequence, options: Mapping | None = None, *, protect: Sequence = ()) -> list[ExportFormat]:
    """Check several export targets and the options before any work; return their formats.

    Every path is checked by :func:`check_export_path`; the same file may not
    be given twice, nor be one of ``protect`` (for example the spec file
    being read).  Options are checked against the writers of the formats
    (an unknown keyword is an error).
    """
    options = check_options(options)
    formats, seen = [], {}
    protected = {os.path.realpath(p) for p in protect}
    for path in paths:
        fmt = check_export_path(path)
        claim_target(path, seen, protected)
        formats.append(fmt)
    for fmt in {f.name: f for f in formats}.values():
        fmt.check_options(options.get(fmt.name))
    return formats


def export(path: str | os.PathLike, placed: PlacedCurve, *, spec=None, options: Mapping | None = None) -> Path:
    """Write ``placed`` to ``path`` in the format of its suffix, atomically; return the path.

    Parameters
    ----------
    path : path-like
    placed : PlacedCurve
    spec : DesignSpec, optional
        Gives the speed and comfort limit (CSV ``z``, figure) and is stored in
        the design JSON.
    options : mapping, optional
        Format name → keyword arguments of that format's writer.
    """
    return export_all([path], placed, spec=spec, options=options)[0]


def export_all(paths: Sequence, placed: PlacedCurve, *, spec=None, options: Mapping | None = None) -> list[Path]:
    """Write ``placed`` to every path, all-or-nothing; return the paths.

    All targets and options are checked first (:func:`check_exports`).  Each
    file is then written into a hidden staging folder beside its target; if
    any writer fails, every staged file is removed and no target is touched.
    Only after all have succeeded are they renamed onto their targets.
    """
    if not isinstance(placed, PlacedCurve):
        raise EasementError(f"placed is a {type(placed).__name__}, not a PlacedCurve")
    options = check_options(options)
    targets = [Path(p) for p in paths]
    formats = check_exports(targets, options)
    jobs = []
    for target, fmt in zip(targets, formats):
        def job(tmp, fmt=fmt):
            fmt.writer()(tmp[0], placed, **fmt.options(spec, options.get(fmt.name)))
        jobs.append(((target,), job, fmt.description))
    write_staged(jobs)
    return targets


def write_staged(jobs: Sequence) -> list[Path]:
    """Run writers all-or-nothing: each into a hidden staging folder beside its targets, then rename.

    Parameters
    ----------
    jobs : sequence of ``(targets, write, description)``
        ``targets`` is a tuple of paths the job produces (one file, or a few
        that belong together, such as a drawing and its profile drawing),
        all in one folder; ``write(staged)`` gets the tuple of staged paths,
        one per target in the same order, and must write each of them;
        ``description`` names the format in messages.

    Returns
    -------
    list of Path
        Every target, in order.

    Each folder that holds a target gets one staging folder
    (``.easement-export-<pid>-*``, :func:`easement.io.atomic.staging_folder`),
    which is removed in every case; staging folders that earlier exports
    killed half-way left there, and that no live process owns, are removed
    first (:func:`easement.io.atomic.remove_stale`).  If any writer fails, or
    does not write a file it should, nothing is renamed and no target is
    touched; only after every job has succeeded are the staged files renamed
    onto their targets (``os.replace``, atomic per file).
    """
    staging: dict[Path, Path] = {}
    staged = []
    with contextlib.ExitStack() as folders_in_use:
        for targets, write, description in jobs:
            targets = tuple(Path(t) for t in targets)
            folders = {_folder(t) for t in targets}
            if len(folders) != 1:
                raise EasementError(f"{description} files {[str(t) for t in targets]} must be in one folder")
            (folder,) = folders
            if folder not in staging:
                staging[folder] = folders_in_use.enter_context(staging_folder(folder))
            tmp = [staging[folder] / t.name for t in targets]
            write(tuple(tmp))
            for path, target in zip(tmp, targets):
                if not path.is_file():
                    raise EasementError(f"{description} writer did not write {str(target)!r}")
                staged.append((path, target))
        for tmp, target in staged:
            os.replace(tmp, target)
    return [target for _, target in staged]
