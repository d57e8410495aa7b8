"""Read one B-spline curve from an exchange file, whichever format its suffix names.

============================  ==========================================================
suffix                        reader
============================  ==========================================================
``.dxf``                      :func:`easement.io.dxf.read_dxf` (SPLINE entity; ``handle``
                              or ``layer`` picks one when there are several)
``.step``, ``.stp``           :func:`easement.io.step.read_step`
``.iges``, ``.igs``           :func:`easement.io.iges.read_iges`
``.xml``                      :func:`easement.io.landxml.read_landxml` (a single
                              transition or a route; ``name`` picks one)
``.json``                     :func:`easement.io.design_json.read_design_json`
``.ifc``                      :func:`easement.io.ifc.read_ifc` (a single transition or a
                              route; ``name`` picks one; needs ``easement[ifc]``)
============================  ==========================================================

Suffixes are matched without regard to case.  The readers are imported only
when needed (the DXF one needs the optional ezdxf: ``pip install
'easement[dxf]'``).  Every reader returns a :class:`~easement.nurbs.SplineData`
in metres.

Every reader takes ``limits`` (:class:`~easement.limits.Limits`, default
:data:`~easement.limits.LIMITS`) and keeps to them: it reads regular files
only, no larger than ``max_file_bytes`` (:func:`easement.io.files.read_bytes`:
a FIFO or ``/dev/zero`` is refused at once), and counts the control points
(``max_control_points``), the knots with their multiplicities (``max_knots``)
and, for STEP and IGES, the entities of the file (``max_entities``) before it
builds any array from them.  :func:`dataclasses.replace` makes limits that
let a larger file through::

    read_spline("big.step", limits=replace(LIMITS, max_control_points=10**6, max_knots=10**6 + 4))
"""

from __future__ import annotations

import importlib
import os
from pathlib import Path

from ..errors import FormatError
from ..limits import LIMITS, Limits
from ..nurbs import SplineData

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
    ".ifc": ("ifc", "read_ifc"),
}

#: The suffixes whose files may hold several named curves (``name=``).
NAMED = (".xml", ".ifc")


def read_spline(path: str | os.PathLike, *, handle: str | None = None, layer: str | None = None,
                name: str | None = None, limits: Limits = LIMITS) -> SplineData:
    """Read the B-spline curve in ``path``, dispatching on its suffix.

    Parameters
    ----------
    path : str or path-like
        A ``.dxf``, ``.step``/``.stp``, ``.iges``/``.igs``, ``.xml`` (LandXML),
        ``.json`` (easement design) or ``.ifc`` (IFC 4.3) file.
    handle, layer : str, optional
        DXF only: the handle of the SPLINE entity, or the layer to take it
        from.  Given for another format they are an error.
    name : str, optional
        LandXML and IFC only: which transition to read when the file holds
        several (a route): the alignment's name for a single transition,
        the route element's (``"element 3"``) for one of a route.  Without
        it the first is read, and ``source`` says how many there are.
    limits : Limits
        The bounds on the file's size (bytes), entities, control points,
        knots and degree the reader keeps to.

    Returns
    -------
    SplineData
        Control points in metres.

    Raises
    ------
    FormatError
        Unknown suffix (the message lists the valid ones), a missing file, a
        ``handle``/``layer`` for a format other than DXF (``name`` for one
        other than LandXML and IFC), a path that is not a
        regular file, a file or a curve beyond ``limits``, or whatever the
        reader finds wrong with the file.

    >>> read_spline("alignment.dwg")
    Traceback (most recent call last):
    ...
    easement.errors.FormatError: 'alignment.dwg' has suffix '.dwg'; valid suffixes: .dxf, .step, .stp, .iges, .igs, .xml, .json, .ifc
    """
    curve_name = name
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
    if curve_name is not None and suffix not in NAMED:
        raise FormatError(f"name = {curve_name!r} applies to LandXML and IFC files only, not to {suffix} file "
                          f"{name!r}")
    if not path.exists():
        raise FormatError(f"{name!r} does not exist")
    if path.is_dir():
        raise FormatError(f"{name!r} is a folder, not a file")
    module, function = READERS[suffix]
    reader = getattr(importlib.import_module(f"{__package__}.{module}"), function)
    options = {"handle": handle, "layer": layer} if dxf else {"name": curve_name} if suffix in NAMED else {}
    spline = reader(path, limits=limits, **options)
    if not isinstance(spline, SplineData):  # a reader's contract, not user input
        raise TypeError(f"{module}.{function} returned {type(spline).__name__}, not SplineData")
    return spline
