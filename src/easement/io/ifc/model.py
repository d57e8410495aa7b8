r"""What the IFC writers of one transition (:mod:`.curve`) and of a route (:mod:`.route`) share.

The package's internal API: ifcopenshell imported with the install hint
(:func:`require_ifcopenshell`), the checks of the arguments both writers take
(:func:`writer_names`: ``project_name``, ``alignment_name``, ``crs_name``;
:func:`check_tolerance`: ``curvature_tolerance``; :func:`ifc_target`: the
path), the build-and-write tail (:func:`write_model`: the model built,
written as text, atomically, with ifcopenshell's errors wrapped), and the
defaults and documentation of the keyword options both writers take
(:data:`PROJECT_NAME`, :data:`MAX_SEGMENT_LENGTH`, :data:`CURVATURE_TOLERANCE`,
:func:`writer_doc`); and for the reader (:mod:`.read`, :mod:`.cant`), what a read file's curve must be
before IfcOpenShell's evaluator may see it (:func:`unevaluable`).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from ...errors import EasementError
from ..atomic import atomic_path

__all__ = ["require_ifcopenshell", "unevaluable", "check_tolerance", "check_name", "writer_names", "ifc_target",
           "write_model",
           "PROJECT_NAME", "MAX_SEGMENT_LENGTH", "CURVATURE_TOLERANCE", "writer_doc"]

#: ``IfcProject.Name`` by default.
PROJECT_NAME = "easement"
#: Longest polynomial segment written by default, m of arc length (see :func:`.curve.horizontal_segments`).
MAX_SEGMENT_LENGTH = 200.0
#: Curvatures of magnitude at most this (1/m) count as zero by default: a radius of 10⁹ km.
CURVATURE_TOLERANCE = 1e-12

#: The parameters both writers take, documented once (numpydoc): the path, then the keyword options;
#: ``{thing}`` names what is written.
_WRITER_PARAMETERS = {
    "    {path}\n": """\
    path : str or os.PathLike
        The file to write, ending in ``.ifc`` (replaced if it exists).
""",
    "    {writer options}\n": """\
    project_name : str
        ``IfcProject.Name``.
    alignment_name : str, optional
        ``IfcAlignment.Name``; default ``{thing}.name``.
    crs_name : str, optional
        Name of the projected coordinate reference system of the map
        coordinates (for example ``"EPSG:25830"``).  If given, an
        ``IfcProjectedCRS`` and an identity ``IfcMapConversion`` are written.
    max_segment_length : float or None
        Longest polynomial segment, m of arc length: a longer span is written
        as equal pieces; ``None``: one segment per span
        (:func:`~easement.io.ifc.curve.horizontal_segments`).
    curvature_tolerance : float
        1/m: curvatures of magnitude at most this count as zero (the radius
        is written as 0, infinite).
""",
}


def writer_doc(thing: str):
    """Decorator: a writer's docstring gets the shared parameters' documentation at its lines ``{path}`` and
    ``{writer options}``.

    ``thing`` is the parameter whose ``.name`` is the default ``alignment_name``.

    >>> @writer_doc("route")
    ... def write(path, route, *, alignment_name=None):
    ...     '''Parameters
    ...     ----------
    ...     {path}
    ...     {writer options}
    ...     '''
    >>> "default ``route.name``" in write.__doc__ and "ending in ``.ifc``" in write.__doc__
    True
    """
    def decorate(function):
        doc = function.__doc__ or ""
        for marker, text in _WRITER_PARAMETERS.items():
            if marker not in doc:
                raise ValueError(f"{function.__name__}'s docstring has no line {marker.strip()!r}")
            doc = doc.replace(marker, text.format(thing=thing))
        function.__doc__ = doc
        return function

    return decorate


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


#: Attributes the schema leaves OPTIONAL that IfcOpenShell's evaluator reads all the same (it crashes without).
_EVALUATOR_NEEDS = {"IfcPolynomialCurve": ("CoefficientsX", "CoefficientsY")}


def unevaluable(item) -> str | None:
    """Why IfcOpenShell's geometry evaluator must not be given ``item`` (a curve of a read file), or None.

    IfcOpenShell's C++ mapping trusts the schema: an attribute of the wrong type
    (a reference pointed at another kind of entity, a nested list for a
    coordinate), a missing required attribute (or one of :data:`_EVALUATOR_NEEDS`,
    such as an ``IfcPolynomialCurve``'s ``CoefficientsY``), an abstract entity or a cycle
    of references crashes the process (a segmentation fault, an endless
    recursion) instead of raising.  Every instance ``item`` refers to,
    directly or not, is checked first against the file's schema
    (``ifcopenshell.validate.assert_valid``), and the references for a cycle;
    the message names the first offending entity and attribute.
    """
    import ifcopenshell
    import ifcopenshell.validate as validate
    from ifcopenshell import ifcopenshell_wrapper

    schema = ifcopenshell_wrapper.schema_by_name(item.file.schema_identifier)
    children = {}
    for inst in item.file.traverse(item):
        declaration = schema.declaration_by_name(inst.is_a())
        if not isinstance(declaration, ifcopenshell_wrapper.entity) or not inst.id():
            continue
        if declaration.is_abstract():
            return f"#{inst.id()} {inst.is_a()} is abstract"
        refs = []
        for i, (attribute, derived) in enumerate(zip(declaration.all_attributes(), declaration.derived())):
            try:
                value = inst[i]
            except Exception:  # noqa: BLE001 - ifcopenshell's own: a value it cannot read
                return f"#{inst.id()} {inst.is_a()}.{attribute.name()} cannot be read"
            if value is None:
                if (not attribute.optional() and not derived) or attribute.name() in _EVALUATOR_NEEDS.get(
                        inst.is_a(), ()):
                    return f"#{inst.id()} {inst.is_a()}.{attribute.name()} is missing"
                continue
            if not validate.assert_valid(attribute.type_of_attribute(), value, schema, no_throw=True):
                return f"#{inst.id()} {inst.is_a()}.{attribute.name()} is not of its type in the schema"
            stack = [value]
            while stack:
                v = stack.pop()
                if isinstance(v, tuple):
                    stack.extend(v)
                elif isinstance(v, ifcopenshell.entity_instance) and v.id():
                    refs.append(v.id())
        children[inst.id()] = refs
    state = {}  # DFS without recursion: 1 on the path, 2 done
    for root in children:
        if root in state:
            continue
        state[root], path = 1, [(root, iter(children[root]))]
        while path:
            node, it = path[-1]
            step = next(it, None)
            if step is None:
                state[node] = 2
                path.pop()
            elif state.get(step) == 1:
                return f"#{step} refers back to itself through its references (a cycle)"
            elif step not in state and step in children:
                state[step] = 1
                path.append((step, iter(children[step])))
    return None
