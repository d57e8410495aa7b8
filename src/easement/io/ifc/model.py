r"""What the IFC writers of one transition (:mod:`.curve`) and of a route (:mod:`.route`) share.

The package's internal API: ifcopenshell imported with the install hint
(:func:`require_ifcopenshell`), the checks of the arguments both writers take
(:func:`writer_names`: ``project_name``, ``alignment_name``, ``crs_name``;
:func:`check_tolerance`: ``curvature_tolerance``; :func:`ifc_target`: the
path) and the build-and-write tail (:func:`write_model`: the model built,
written as text, atomically, with ifcopenshell's errors wrapped).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from ...errors import EasementError
from ..atomic import atomic_path

__all__ = ["require_ifcopenshell", "check_tolerance", "check_name", "writer_names", "ifc_target", "write_model"]


def require_ifcopenshell():
    """Import ifcopenshell; :class:`EasementError` with the install hint if it is missing."""
    try:
        import ifcopenshell
        import ifcopenshell.guid  # noqa: F401
    except ImportError:
        raise EasementError("IFC files need ifcopenshell: pip install 'easement[ifc]'") from None
    return ifcopenshell


def check_tolerance(value) -> float:
    """``curvature_tolerance`` checked: a finite number of 1/m, >= 0."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise EasementError(f"curvature_tolerance = {value!r} must be a number in 1/m") from None
    if not (math.isfinite(number) and number >= 0):
        raise EasementError(f"curvature_tolerance = {value!r} 1/m must be a finite number >= 0")
    return number


def check_name(field: str, value, *, optional: bool = False) -> str | None:
    """``value`` if it is a non-empty string (or, if ``optional``, None); else :class:`EasementError` naming ``field``."""
    if value is None and optional:
        return None
    if not isinstance(value, str) or not value.strip():
        valid = "a non-empty string or None" if optional else "a non-empty string"
        raise EasementError(f"{field} = {value!r} must be {valid}")
    return value


def writer_names(project_name, alignment_name, crs_name, default: tuple[str, str]) -> tuple[str, str, str | None]:
    """The writers' ``(project_name, alignment_name, crs_name)``, checked; ``alignment_name`` defaults to
    ``default = (field, value)``, the name of what is written (``("placed.name", ...)``, ``("route.name", ...)``)."""
    project_name = check_name("project_name", project_name)
    alignment_name = check_name("alignment_name", alignment_name, optional=True) or check_name(*default)
    return project_name, alignment_name, check_name("crs_name", crs_name, optional=True)


def ifc_target(path) -> Path:
    """``path`` as a :class:`~pathlib.Path`, which must end in ``.ifc``."""
    target = Path(os.fspath(path))
    if target.suffix.lower() != ".ifc":
        raise EasementError(f"path = {os.fspath(path)!r} must end in .ifc (an IFC-SPF file)")
    return target


def write_model(path, target: Path, build) -> None:
    """Build the model (``build(ifcopenshell)``) and write it to ``target`` atomically, as IFC-SPF text.

    ifcopenshell's own errors while building, and an :class:`OSError` while
    writing, become an :class:`EasementError` naming ``path``; the target is
    then untouched.
    """
    ifcopenshell = require_ifcopenshell()
    try:
        text = build(ifcopenshell).to_string()
    except (RuntimeError, ValueError, TypeError) as err:  # ifcopenshell's own errors, wrapped
        raise EasementError(f"cannot build the IFC model for {os.fspath(path)!r}: {err}") from None
    try:
        with atomic_path(target) as tmp:
            tmp.write_text(text, encoding="utf-8")
    except OSError as err:
        raise EasementError(f"cannot write IFC file {os.fspath(path)!r}: {err.strerror or err}") from None
