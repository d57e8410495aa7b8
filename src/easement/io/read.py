"""Read one B-spline curve from an exchange file, whichever format its suffix names.

============================  ==========================================================
suffix                        reader
============================  ==========================================================
``.dxf``                      :func:`easement.io.dxf.read_dxf` (SPLINE entity; ``handle``
                              or ``layer`` picks one when there are several)
``.step``, ``.stp``           :func:`easement.io.step.read_step`
``.iges``, ``.igs``           :func:`easement.io.iges.read_iges`
``.xml``                      :func:`easement.io.landxml.read_landxml`
``.json``                     :func:`easement.io.design_json.read_design_json`
============================  ==========================================================

Suffixes are matched without regard to case.  The readers are imported only
when needed (the DXF one needs the optional ezdxf: ``pip install
'easement[dxf]'``).  Every reader returns a :class:`~easement.io.nurbs.SplineData`
in metres.
"""

from __future__ import annotations

import importlib
import os
from pathlib import Path

from ..errors import FormatError
from .nurbs import SplineData

__all__ = ["READERS", "read_spline"]

#: suffix → (module under easement.io, function)
READERS = {
    ".dxf": ("dxf", "read_dxf"),
    ".step": ("step", "read_step"),
    ".stp": ("step", "read_step"),
    ".iges": ("iges", "read_iges"),
    ".igs": ("iges", "read_iges"),
    ".xml": ("landxml", "read_landxml"),
    ".json": ("design_json", "read_design_json"),
}


def read_spline(path: str | os.PathLike, *, handle: str | None = None, layer: str | None = None) -> SplineData:
    """Read the B-spline curve in ``path``, dispatching on its suffix.

    Parameters
    ----------
    path : str or path-like
        A ``.dxf``, ``.step``/``.stp``, ``.iges``/``.igs``, ``.xml`` (LandXML)
        or ``.json`` (easement design) file.
    handle, layer : str, optional
        DXF only: the handle of the SPLINE entity, or the layer to take it
        from.  Given for another format they are an error.

    Returns
    -------
    SplineData
        Control points in metres.

    Raises
    ------
    FormatError
        Unknown suffix (the message lists the valid ones), a missing file, a
        ``handle``/``layer`` for a format other than DXF, or whatever the
        reader finds wrong with the file.

    >>> read_spline("alignment.dwg")
    Traceback (most recent call last):
    ...
    easement.errors.FormatError: 'alignment.dwg' has suffix '.dwg'; valid suffixes: .dxf, .step, .stp, .iges, .igs, .xml, .json
    """
    path = Path(path)
    name = str(path)
    suffix = path.suffix.lower()
    if suffix not in READERS:
        raise FormatError(
            f"{name!r} has suffix {path.suffix or '(none)'!r}; valid suffixes: {', '.join(READERS)}"
        )
    dxf = suffix == ".dxf"
    for option, value in (("handle", handle), ("layer", layer)):
        if value is not None and not dxf:
            raise FormatError(f"{option} = {value!r} applies to DXF files only, not to {suffix} file {name!r}")
    if not path.exists():
        raise FormatError(f"{name!r} does not exist")
    if path.is_dir():
        raise FormatError(f"{name!r} is a folder, not a file")
    module, function = READERS[suffix]
    reader = getattr(importlib.import_module(f"{__package__}.{module}"), function)
    spline = reader(path, handle=handle, layer=layer) if dxf else reader(path)
    if not isinstance(spline, SplineData):  # a reader's contract, not user input
        raise TypeError(f"{module}.{function} returned {type(spline).__name__}, not SplineData")
    return spline
