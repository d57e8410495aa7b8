r"""One entry point for every file format of one transition: the writer follows the file's suffix.

The formats are the ``kind="curve"`` entries of the registry
:data:`easement.io.formats.FORMATS` (:data:`FORMATS` here maps their
suffixes):

* ``.dxf`` (``dxf``): :func:`easement.io.dxf.write_dxf`, needs ``easement[dxf]`` (ezdxf);
* ``.step``, ``.stp`` (``step``): :func:`easement.io.step.write_step`;
* ``.iges``, ``.igs`` (``iges``): :func:`easement.io.iges.write_iges`;
* ``.ifc`` (``ifc``): :func:`easement.io.ifc.write_ifc`, needs ``easement[ifc]`` (IfcOpenShell);
* ``.xml`` (``landxml``): :func:`easement.io.landxml.write_landxml`;
* ``.csv`` (``csv``): :func:`easement.io.setting_out.write_csv`;
* ``.json`` (``json``): :func:`easement.io.design_json.write_design_json`;
* ``.svg``, ``.png``, ``.pdf`` (``svg``, ``png``, ``pdf``):
  :func:`easement.io.figure.write_figure` (:func:`easement.plot.transition_figure`
  and :func:`easement.plot.save`), needs ``easement[plot]`` (matplotlib).

Suffixes are case-insensitive.  ``options`` maps a format name to the keyword
arguments of its writer, for example ``{"csv": {"interval": 20.0},
"landxml": {"chord_tolerance": 0.0005}, "dxf": {...}}``; ``"figure"`` gives
the options of all three figure formats (``"svg"`` those of one).  With a ``spec``, the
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
import os
import secrets
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import MappingProxyType

from ..errors import EasementError
from ..placement import PlacedCurve
from .atomic import staging_folder
from .figure import write_figure
from .formats import ExportFormat, format_of, formats, suffix_of, suffixes

__all__ = ["ExportFormat", "FORMATS", "FORMAT_NAMES", "check_export_path", "check_target", "claim_target",
           "check_exports", "export", "export_all", "write_staged", "write_figure", "suffix_of"]

#: File suffix (lower case, with the dot) → its curve :class:`~easement.io.formats.ExportFormat`
#: (read-only; :data:`easement.io.formats.FORMATS` is the registry).
FORMATS = MappingProxyType(suffixes("curve"))
#: Curve format names, the keys of ``options`` (``"figure"`` is also one: it applies to svg, png and pdf).
FORMAT_NAMES = tuple(f.name for f in formats("curve"))
_OPTION_NAMES = FORMAT_NAMES + ("figure",)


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
    fmt = format_of(target, "curve")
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
    names = _OPTION_NAMES if names is None else names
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
    found, seen = [], {}
    protected = {os.path.realpath(p) for p in protect}
    for path in paths:
        fmt = check_export_path(path)
        claim_target(path, seen, protected)
        found.append(fmt)
    for fmt in {f.name: f for f in found}.values():
        fmt.check_options(fmt.given(options))
    return found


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
    found = check_exports(targets, options)
    jobs = []
    for target, fmt in zip(targets, found):
        def job(tmp, fmt=fmt):
            fmt.writer()(tmp[0], placed, **fmt.options(spec, fmt.given(options)))
        jobs.append(((target,), job, fmt.label))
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
