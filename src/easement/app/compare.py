r"""Compare specs: one transition of a family beside its polynomial twin, as a JSON-ready summary and a text report.

A compare spec (TOML, or the same keys in JSON) names one transition of a
family (:mod:`easement.families`) and the twin to design for it
(:func:`easement.twin.design_twin`):

.. code-block:: toml

   family = "clothoid"      # a key of easement.families.FAMILIES (required)
   length = 100.0           # arc length L, m > 0 (required)
   start_radius = "inf"     # signed radius at the start, m (positive turns left); "inf": a straight (default)
   end_radius = 300.0       # signed radius at the end, m; "inf": a straight (default "inf")
   speed_kmh = 100          # design speed, km/h > 0 (default 100)
   case = "a"               # the twin: "a" G2 at both ends (default), "d" G3
   form = "bezier"          # the twin: "bezier" (default) or "bspline"
   # easting = 0.0          # the start point, m (default 0, 0), and its bearing, degrees
   # northing = 0.0         # clockwise from grid north (default 90: east)
   # bearing = 90.0
   # tolerance = 1e-6       # m: the lateral distance's certification gap
   # cant = [0.0, 0.1]      # viennese-bend only: cant at start and end, m, with
   # rail_head_distance = 1.5      # m, and centre_of_gravity_height, m
   # centre_of_gravity_height = 1.8

Every problem is an :class:`~easement.errors.EasementError` with a one-line
message that starts with the file name and names the key (``field``).

:func:`comparison_summary` turns a :class:`~easement.twin.Comparison` into
plain floats, strings and dicts (infinite radii as ``"inf"``);
:func:`format_comparison` prints it as fixed-width text with units in the
headers; :func:`comparison_table` gives the Markdown table of
``docs/families.md`` (the families and their twins side by side).

>>> spec = parse_compare_spec({"family": "clothoid", "length": 100, "end_radius": 300})
>>> s = comparison_summary(spec.compare())
>>> s["twin"]["degree"], round(s["distance"]["value"], 4), s["spiral"]["start_radius"]
(4, 0.01, 'inf')
"""

from __future__ import annotations

import difflib
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass

from ..alignment.transition import shape_range
from ..construct import FORMS
from ..errors import EasementError, SpecError
from ..families import FAMILIES, Spiral
from ..io.mapping import is_number, kind, named, read_mapping, show
from ..twin import TWIN_CASES, Comparison, compare
from ..units import kmh_to_ms, ms_to_kmh
from ..validate import finite, nonnegative, positive

__all__ = ["CompareSpec", "parse_compare_spec", "load_compare_spec", "comparison_summary", "format_comparison",
           "comparison_table", "TOP_KEYS", "is_alignment_input", "alignment_summary", "format_alignment_comparison",
           "replaced_mapping", "write_spec", "run_alignment", "comparison_samples", "check_twin_choice"]

#: The keys of a compare spec.
TOP_KEYS = ("family", "length", "start_radius", "end_radius", "speed_kmh", "case", "form", "easting", "northing",
            "bearing", "tolerance", "cant", "rail_head_distance", "centre_of_gravity_height")
DEFAULT_COMPARE_SPEED_KMH = 100.0


@dataclass(frozen=True)
class CompareSpec:
    """A validated compare request: the spiral, the design speed (m/s), the twin's case and form, the tolerance (m)."""

    spiral: Spiral
    speed: float
    case: str = "a"
    form: str = "bezier"
    tolerance: float = 1e-6

    def compare(self) -> Comparison:
        """The spiral and its twin side by side (:func:`easement.twin.compare`)."""
        return compare(self.spiral, self.speed, self.case, self.form, tolerance=self.tolerance)


def _choice(mapping, key: str, choices, default: str, what: str) -> str:
    value = mapping.get(key, default)
    if not isinstance(value, str) or value not in choices:
        close = difflib.get_close_matches(value, choices, n=1) if isinstance(value, str) else []
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise SpecError(f"{key} = {show(value)} is not {what}; give one of {', '.join(map(repr, choices))}{hint}",
                        field=key, value=value)
    return value


def _number(mapping, key: str, unit: str, rule, default=None) -> float:
    value = mapping.get(key, default)
    if not is_number(value):
        raise SpecError(f"{key} = {show(value)} is {kind(value)}; give a number in {unit}", field=key, value=value)
    return rule(key, value, unit, SpecError, show=show)


def _curvature(mapping, key: str) -> float:
    """1/R of a signed radius (m) or of "inf" (a straight): 0."""
    value = mapping.get(key, "inf")
    if isinstance(value, str) and value.strip().lower() in ("inf", "+inf", "-inf", "infinity"):
        return 0.0
    if is_number(value) and math.isinf(value):
        return 0.0
    if not is_number(value):
        raise SpecError(f"{key} = {show(value)} is {kind(value)}; give a signed radius in m (positive turns left) "
                        f"or \"inf\" for a straight", field=key, value=value)
    radius = finite(key, value, "m", SpecError, show=show)
    if radius == 0.0:
        raise SpecError(f"{key} = {show(value)} m is not a radius; give a signed radius in m (positive turns left) "
                        f"or \"inf\" for a straight", field=key, value=value)
    return 1.0 / radius


def _field(error: EasementError, names: dict) -> EasementError:
    """A Spiral's error with its field renamed to the spec's key (``end_curvature`` → ``end_radius``)."""
    if error.field in names:
        return SpecError(str(error).replace(error.field, names[error.field], 1), field=names[error.field],
                         value=error.value)
    return error


def _parse(mapping) -> CompareSpec:
    if not isinstance(mapping, Mapping):
        raise SpecError(f"a compare spec is a table of keys (a JSON object), not {kind(mapping)}")
    for key in mapping:
        if key not in TOP_KEYS:
            close = difflib.get_close_matches(str(key), TOP_KEYS, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; valid keys: {', '.join(TOP_KEYS)}"
            raise SpecError(f"unknown key {key!r}{hint}", field=str(key))
    for key in ("family", "length"):
        if key not in mapping:
            raise SpecError(f"missing key {key!r} ({'a transition family' if key == 'family' else 'the arc length, m > 0'})",
                            field=key)
    family = _choice(mapping, "family", tuple(FAMILIES), "", "a transition family")
    length = _number(mapping, "length", "m", positive)
    k0, k1 = _curvature(mapping, "start_radius"), _curvature(mapping, "end_radius")
    speed_kmh = _number(mapping, "speed_kmh", "km/h", positive, DEFAULT_COMPARE_SPEED_KMH)
    case = _choice(mapping, "case", tuple(TWIN_CASES), "a", "a twin's case (a: G2, d: G3)")
    form = _choice(mapping, "form", FORMS, "bezier", "a form")
    start = (_number(mapping, "easting", "m", finite, 0.0), _number(mapping, "northing", "m", finite, 0.0))
    bearing = _number(mapping, "bearing", "degrees", finite, 90.0)
    tolerance = _number(mapping, "tolerance", "m", positive, 1e-6)
    extra = {}
    if "cant" in mapping:
        cant = mapping["cant"]
        if not isinstance(cant, list) or len(cant) != 2 or not all(is_number(c) for c in cant):
            raise SpecError(f"cant = {show(cant)} must be a list of two numbers in m (at the start and the end)",
                            field="cant", value=cant)
        extra["cant"] = tuple(finite(f"cant[{i}]", c, "m", SpecError, show=show) for i, c in enumerate(cant))
    if "rail_head_distance" in mapping:
        extra["rail_head_distance"] = _number(mapping, "rail_head_distance", "m", positive)
    if "centre_of_gravity_height" in mapping:
        extra["centre_of_gravity_height"] = _number(mapping, "centre_of_gravity_height", "m", nonnegative)
    names = {"start_curvature": "start_radius", "end_curvature": "end_radius"}
    try:
        spiral = Spiral(family, length, k0, k1, start=start, start_bearing=bearing, **extra)
    except EasementError as error:
        raise _field(error, names) from None
    if k0 == k1:
        raise SpecError(f"start_radius and end_radius are the same ({show(mapping.get('start_radius', 'inf'))}): "
                        f"a transition runs between two different curvatures", field="end_radius",
                        value=mapping.get("end_radius", "inf"))
    return CompareSpec(spiral, kmh_to_ms(speed_kmh), case, form, tolerance)


def parse_compare_spec(mapping: Mapping, source: str | None = "spec") -> CompareSpec:
    """Validate a compare spec mapping (a parsed TOML table or JSON object) into a :class:`CompareSpec`.

    Errors are :class:`~easement.errors.SpecError` (or the core's
    :class:`~easement.errors.EasementError`) with ``source`` in front and the key as ``field``.

    >>> try:
    ...     parse_compare_spec({"family": "clothoid", "length": -5}, "c.toml")
    ... except SpecError as error:
    ...     print(error.field, "|", error)
    length | c.toml: length = -5 must be a finite number > 0 in m
    """
    try:
        return _parse(mapping)
    except EasementError as error:
        raise named(error, source) from None


def load_compare_spec(path: str | os.PathLike) -> CompareSpec:
    """Read and validate a compare spec file (``.toml`` or ``.json``)."""
    mapping, name = read_mapping(path, what="compare spec")
    return parse_compare_spec(mapping, name)


# ------------------------------------------------------------------ summary and text
def _radius(curvature: float):
    return "inf" if curvature == 0.0 else 1.0 / curvature


def _finite(value):
    return "inf" if isinstance(value, float) and math.isinf(value) else value


def _distance(d) -> dict:
    return {"value": d.value, "bound": d.bound, "station": d.station, "foot": d.foot, "evaluations": d.evaluations}


def comparison_summary(comparison: Comparison, tolerance: float | None = None) -> dict:
    """The JSON-ready summary of ``comparison`` (m, degrees, 1/m, m/s³, m³/s⁶, m²/s⁵; radii ``"inf"`` where infinite).

    Keys: ``family``, ``length``, ``speed``, ``speed_kmh``, ``case``, ``continuity``
    (G2/G3), ``form``; ``spiral`` and ``twin`` (each: ``start_radius``,
    ``end_radius``, ``end`` [E, N], ``end_bearing``, ``shift``, ``centre_abscissa``
    (null unless straight ↔ arc), ``max_abs_z`` with ``max_abs_z_station``,
    ``z_squared_integral`` (∫z² ds, m³/s⁶) with its quadrature ``z_squared_integral_bound``,
    ``z_squared_time_integral`` (∫z² dt, m²/s⁵), ``min_radius`` with
    ``min_radius_station``; the twin also ``degree``, ``delta``, ``shape`` (C, null for
    arc to arc), ``monotone_curvature`` (C within the paper's range for a monotone
    curvature, :func:`~easement.alignment.transition.shape_range`; null for arc to arc),
    ``length``, ``length_error``, ``reversed``); ``distance`` (the largest
    lateral distance: ``value``, ``bound``, ``spiral_to_twin``, ``twin_to_spiral``,
    each ``{value, bound, station, foot, evaluations}``); ``end_distance`` (m) and
    ``end_bearing_difference`` (degrees, twin minus spiral).
    """
    spiral, twin = comparison.spiral, comparison.twin
    out = {
        "family": spiral.family, "length": spiral.length, "speed": comparison.speed,
        "speed_kmh": ms_to_kmh(comparison.speed), "case": twin.case, "continuity": TWIN_CASES[twin.case],
        "form": twin.form,
    }
    for name, curve in (("spiral", spiral), ("twin", twin)):
        figures = {key: _finite(value) for key, value in comparison.figures[name].items()}
        end = [float(v) for v in curve.end]
        k0, k1 = float(curve.curvature(0.0)), float(curve.curvature(spiral.length))
        out[name] = {"start_radius": _radius(k0), "end_radius": _radius(k1), "end": end,
                     "end_bearing": float(curve.bearing(curve.length)), **figures}
    shape = twin.shape
    monotone = None
    if shape is not None:  # the paper's range of C for a monotone curvature (alignment.transition.shape_range)
        radius = abs(1.0 / twin.curve.conditions.end.curvature)
        low, high = shape_range(twin.case, twin.form, twin.curve.delta / radius)
        monotone = bool(low - 1e-9 <= shape <= high + 1e-9)
    out["twin"].update({"degree": int(twin.curve.degree), "delta": twin.curve.delta, "shape": shape,
                        "monotone_curvature": monotone, "length": twin.length,
                        "length_error": twin.length - spiral.length, "reversed": twin.reversed})
    out["distance"] = {"value": comparison.distance, "bound": comparison.distance_bound,
                       "spiral_to_twin": _distance(comparison.spiral_to_twin),
                       "twin_to_spiral": _distance(comparison.twin_to_spiral)}
    if tolerance is not None:
        out["distance"]["tolerance"] = tolerance
    out["end_distance"] = comparison.end_distance
    out["end_bearing_difference"] = comparison.end_bearing_difference
    return out


def comparison_samples(comparison: Comparison, count: int = 401, start_station: float = 0.0) -> dict:
    """``count`` equally spaced stations along ``comparison``'s spiral, for a chart of the two side by side.

    Returns lists: ``station`` (m, ``start_station`` plus the arc length s from the
    spiral's start), ``offset`` (m, the twin's offset from the spiral to the nearest
    point, positive to the left: :func:`easement.twin.signed_offsets`),
    ``curvature`` and ``twin_curvature`` (1/m, + left), ``z`` and ``twin_z``
    (m/s³ at the comparison's speed). The figure of ``easement compare --plot``
    (:func:`easement.compare_figure.comparison_figure`) draws the same.

    >>> spec = parse_compare_spec({"family": "clothoid", "length": 100, "end_radius": 300})
    >>> s = comparison_samples(spec.compare(), 3)
    >>> s["station"], [round(k, 6) for k in s["curvature"]], round(s["offset"][-1], 4)
    ([0.0, 50.0, 100.0], [0.0, 0.001667, 0.003333], -0.01)
    """
    import numpy as np

    from ..twin import signed_offsets

    spiral, twin, v = comparison.spiral, comparison.twin, comparison.speed
    s = np.linspace(0.0, spiral.length, int(count))
    rows = {"station": start_station + s, "offset": signed_offsets(spiral, twin, s),
            "curvature": spiral.curvature(s), "twin_curvature": twin.curvature(s),
            "z": spiral.z(s, v), "twin_z": twin.z(s, v)}
    return {key: np.asarray(value, dtype=float).reshape(-1).tolist() for key, value in rows.items()}


def _m(value, digits: int = 3) -> str:
    return "inf" if value == "inf" else f"{value:.{digits}f}"


def _cell(value, fmt: str) -> str:
    if value is None:
        return "-"
    if value == "inf":
        return "inf"
    return format(value, fmt)


def format_comparison(summary: dict) -> str:
    """Fixed-width text report of a :func:`comparison_summary` (ASCII, units in the headers).

    >>> spec = parse_compare_spec({"family": "bloss", "length": 100, "end_radius": 300})
    >>> print(format_comparison(comparison_summary(spec.compare())).splitlines()[0])
    Comparison: bloss and its polynomial twin (case a, G2; bezier, degree 4)
    """
    s, sp, tw = summary, summary["spiral"], summary["twin"]
    d = s["distance"]
    lines = [
        f"Comparison: {s['family']} and its polynomial twin (case {s['case']}, {s['continuity']}; {s['form']}, "
        f"degree {tw['degree']})",
        f"  length (m)            {s['length']:14.4f}  from R = {_m(sp['start_radius'])} m to R = "
        f"{_m(sp['end_radius'])} m",
        f"  speed (m/s)           {s['speed']:14.4f}  ({s['speed_kmh']:.1f} km/h)",
        f"  twin delta (m)        {tw['delta']:14.4f}",
        f"  twin shape C          {_cell(tw['shape'], '14.6f'):>14}" + (
            "" if tw["monotone_curvature"] is None else "  (monotone curvature)" if tw["monotone_curvature"]
            else "  (outside the paper's range: the curvature is not monotone)"),
        f"  twin length error (m) {tw['length_error']:14.3e}",
        "",
        "Lateral distance (to the nearest point, certified: value <= max <= bound)",
        f"  {'':<16}  {'value (m)':>12}  {'bound (m)':>12}  {'at s (m)':>10}  {'foot (m)':>10}",
    ]
    for label, key in (("largest", None), ("spiral -> twin", "spiral_to_twin"), ("twin -> spiral", "twin_to_spiral")):
        if key is None:
            lines.append(f"  {label:<16}  {d['value']:12.6f}  {d['bound']:12.6f}")
        else:
            e = d[key]
            lines.append(f"  {label:<16}  {e['value']:12.6f}  {e['bound']:12.6f}  {e['station']:10.3f}  "
                         f"{e['foot']:10.3f}")
    lines += [
        f"  end points (m)      {s['end_distance']:14.6f}",
        f"  end bearings (deg)  {s['end_bearing_difference']:14.6f}  (twin - spiral)",
        "",
        f"  {'':<22}  {'spiral':>14}  {'twin':>14}  {'twin - spiral':>14}",
    ]
    rows = (
        ("shift (m)", "shift", ".6f"), ("x_M (m)", "centre_abscissa", ".6f"),
        ("max |z| (m/s^3)", "max_abs_z", ".6f"), ("  at s (m)", "max_abs_z_station", ".3f"),
        ("int z^2 ds (m^3/s^6)", "z_squared_integral", ".6f"),
        ("  quadrature bound", "z_squared_integral_bound", ".1e"),
        ("int z^2 dt (m^2/s^5)", "z_squared_time_integral", ".6f"),
        ("min R (m)", "min_radius", ".3f"), ("  at s (m)", "min_radius_station", ".3f"),
    )
    for label, key, fmt in rows:
        a, b = sp[key], tw[key]
        diff = None if a is None or b is None or "inf" in (a, b) or "station" in key or "bound" in key else b - a
        lines.append(f"  {label:<22}  {_cell(a, '14' + fmt):>14}  {_cell(b, '14' + fmt):>14}  "
                     f"{_cell(diff, '14' + fmt):>14}")
    return "\n".join(lines)


def comparison_table(radius: float = 300.0, length: float = 100.0, speed_kmh: float = 100.0,
                     cases=("a", "d"), form: str = "bezier") -> str:
    """The Markdown table of every family beside its twins, from a straight to an arc of ``radius`` m.

    One row per family and twin case: the largest lateral distance and the
    end-point distance (m), the shifts Δr (m), max |z| (m/s³) and ∫z² ds
    (m³/s⁶) of the family and of its twin at ``speed_kmh``.
    """
    v = kmh_to_ms(speed_kmh)
    head = ("| family | twin | largest distance (m) | end points (m) | Δr family (m) | Δr twin (m) | "
            "max \\|z\\| family (m/s³) | max \\|z\\| twin (m/s³) | ∫z² ds family (m³/s⁶) | ∫z² ds twin (m³/s⁶) |")
    lines = [head, "|" + "---|" * 10]
    for family in FAMILIES:
        for case in cases:
            c = compare(Spiral(family, length, 0.0, 1.0 / radius), v, case, form)
            f, t = c.figures["spiral"], c.figures["twin"]
            lines.append(f"| `{family}` | {case} ({TWIN_CASES[case]}, degree {c.twin.curve.degree}) | "
                         f"{c.distance:.4f} | {c.end_distance:.4f} | {f['shift']:.4f} | {t['shift']:.4f} | "
                         f"{f['max_abs_z']:.4f} | {t['max_abs_z']:.4f} | {f['z_squared_integral']:.3f} | "
                         f"{t['z_squared_integral']:.3f} |")
    return "\n".join(lines)


# ------------------------------------------------------------------ every transition of an alignment
def is_alignment_input(path) -> bool:
    """True for an alignment (another tool's ``.xml``/``.ifc`` file, or a spec with ``pi`` or ``element``),
    False for a compare spec; the file is read to know."""
    from pathlib import Path

    from .alignment_spec import FILE_READERS

    if Path(path).suffix.lower() in FILE_READERS:
        return True
    mapping, _ = read_mapping(path, what="compare spec")
    return isinstance(mapping, Mapping) and ("element" in mapping or "pi" in mapping)


def alignment_summary(name: str, comparisons, speed: float, case: str, form: str) -> dict:
    """The JSON-ready summary of :func:`easement.twin.compare_alignment`: ``transitions``, one
    :func:`comparison_summary` each with ``index`` (in the element table), ``start_station``,
    ``end_station`` (m), ``start_label`` and ``end_label``."""
    return {
        "name": name, "speed": speed, "speed_kmh": ms_to_kmh(speed), "case": case,
        "continuity": TWIN_CASES[case], "form": form,
        "transitions": [{"index": c.index, "start_station": c.start_station, "end_station": c.end_station,
                         "start_label": c.start_label, "end_label": c.end_label,
                         **comparison_summary(c.comparison)} for c in comparisons],
    }


def format_alignment_comparison(summary: dict) -> str:
    """Fixed-width text of an :func:`alignment_summary`: one row per transition (units in the headers)."""
    s = summary
    tail = []
    if "replaced" in s:
        tail = ["", f"  replaced by their twins: elements {', '.join(map(str, s['replaced'])) or 'none'}"
                + (f"; kept (arc to arc): {', '.join(map(str, s['kept']))}" if s["kept"] else ""),
                *(f"  wrote {p}" for p in s["written"])]
    lines = [f"Alignment: {s['name']}: every transition of a family beside its polynomial twin",
             f"  twin: case {s['case']} ({s['continuity']}), {s['form']}; at {s['speed']:.4f} m/s "
             f"({s['speed_kmh']:.1f} km/h)", ""]
    if not s["transitions"]:
        lines.append("  no transition of a family: nothing to compare")
        return "\n".join(lines + tail)
    lines.append(f"  {'#':>3}  {'family':<22}  {'start':>10}  {'L (m)':>8}  {'R0 (m)':>9}  {'R1 (m)':>9}  "
                 f"{'dist (m)':>9}  {'end (m)':>9}  {'dr (m)':>8}  {'dr twin':>8}  {'z (m/s^3)':>9}  "
                 f"{'z twin':>8}  {'int z^2 ds':>10}  {'twin':>10}")
    for t in s["transitions"]:
        sp, tw = t["spiral"], t["twin"]
        lines.append(
            f"  {t['index']:>3}  {t['family']:<22}  {t['start_station']:10.3f}  {t['length']:8.3f}  "
            f"{_m(sp['start_radius'], 1):>9}  {_m(sp['end_radius'], 1):>9}  {t['distance']['value']:9.4f}  "
            f"{t['end_distance']:9.4f}  {_cell(sp['shift'], '8.4f'):>8}  {_cell(tw['shift'], '8.4f'):>8}  "
            f"{sp['max_abs_z']:9.4f}  {tw['max_abs_z']:8.4f}  {sp['z_squared_integral']:10.3f}  "
            f"{tw['z_squared_integral']:10.3f}")
    lines += ["", "  dist: the largest lateral distance (nearest point, certified); end: the end points' distance; "
              "dr: the shift; z: max |z|; int z^2 ds in m^3/s^6"]
    return "\n".join(lines + tail)


def _element_table(segment) -> dict:
    """The ``[[element]]`` table of a paper's polynomial :class:`~easement.alignment.chain.TransitionSegment`."""
    table = {"type": "transition", "family": "polynomial", "length": segment.length}
    for key in ("start_radius", "end_radius"):
        value = getattr(segment, key)
        if not math.isinf(value):
            table[key] = value
    table.update({"case": segment.case, "form": segment.form, "shape": segment.shape})
    if segment.start is not None:
        table["start"] = {"easting": segment.start.easting, "northing": segment.start.northing,
                          "bearing": segment.start.bearing}
    return table


def replaced_mapping(mapping: Mapping, segments, replaced) -> dict:
    """An element-wise spec mapping with the tables of the ``replaced`` elements written from ``segments``."""
    out = dict(mapping)
    elements = list(out["element"])
    for k in replaced:
        elements[k] = _element_table(segments[k])
    out["element"] = elements
    return out


def write_spec(path, mapping: Mapping) -> None:
    """Write a spec mapping as TOML or JSON by the suffix of ``path``, atomically."""
    import json
    import tomllib
    from pathlib import Path

    from ..io.atomic import atomic_path

    suffix = Path(path).suffix.lower()
    if suffix == ".json":
        def ready(value):
            if isinstance(value, float) and math.isinf(value):
                return "inf" if value > 0 else "-inf"
            if isinstance(value, Mapping):
                return {k: ready(v) for k, v in value.items()}
            if isinstance(value, list):
                return [ready(v) for v in value]
            return value

        text = json.dumps(ready(mapping), indent=2, allow_nan=False) + "\n"
    else:
        try:
            import tomli_w
        except ModuleNotFoundError:
            raise EasementError("writing TOML needs tomli-w, which is not installed: pip install 'easement[web]'",
                                field="replace") from None
        text = tomli_w.dumps(mapping)
        tomllib.loads(text)
    with atomic_path(Path(path)) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def check_twin_choice(case, form) -> None:
    """Refuse a twins' ``case`` other than ``"a"``/``"d"`` or ``form`` other than ``"bezier"``/``"bspline"``
    (:class:`~easement.errors.SpecError` naming ``case`` or ``form``)."""
    _choice({"case": case}, "case", tuple(TWIN_CASES), "a", "a twin's case (a: G2, d: G3)")
    _choice({"form": form}, "form", FORMS, "bezier", "a form")


#: The suffixes ``--replace`` writes as an element-wise spec (the other ones go to the alignment exporters).
SPEC_SUFFIXES = (".toml", ".json")


def run_alignment(path, case: str = "a", form: str = "bezier", replace=(), name: str | None = None,
                  plot=()) -> dict:
    """Compare every family transition of the alignment at ``path`` with its twin; with ``replace``, write the
    alignment with those transitions replaced by their twins to each path (``.toml``/``.json``: the element-wise
    spec, the rest unchanged; ``.dxf``, ``.ifc``, ``.xml``, ``.csv``: the exporters'), all targets checked first.
    With ``plot``, also write the figure of every transition beside its twin, one row each
    (:func:`easement.compare_figure.alignment_comparison_figure`), to each path (``.svg``, ``.png``, ``.pdf``;
    the caller checks these targets before).

    The design speed is the spec's (its ``speed_kmh``), else 100 km/h (another tool's file has none).
    Returns :func:`alignment_summary`, with ``replaced`` and ``kept`` (element indices) and ``written``
    (paths) after a replacement.
    """
    import importlib
    from pathlib import Path

    from ..alignment.horizontal import HorizontalAlignment
    from ..alignment.route import Route
    from ..io.alignment_export import check_alignment_exports, export_alignment
    from ..twin import compare_alignment, twin_segments
    from .alignment_spec import FILE_READERS, load_alignment_spec

    check_twin_choice(case, form)
    replace = [Path(p) for p in replace]
    specs = [p for p in replace if p.suffix.lower() in SPEC_SUFFIXES]
    exports = [p for p in replace if p.suffix.lower() not in SPEC_SUFFIXES]
    source = Path(path)
    for target in specs:
        if target.exists() and os.path.realpath(target) == os.path.realpath(source):
            raise SpecError(f"--replace {str(target)!r} is the alignment being read; give another file",
                            field="replace", value=str(target))
    if exports:
        check_alignment_exports(exports, protect=[source])
    spec = load_alignment_spec(source, name)
    route = spec.route()
    speed = spec.criteria.speed if getattr(spec, "criteria", None) is not None else kmh_to_ms(
        DEFAULT_COMPARE_SPEED_KMH)
    comparisons = compare_alignment(route.horizontal, speed, case, form)
    summary = alignment_summary(route.name, comparisons, speed, case, form)
    if plot:
        from .. import plot as plotting
        from ..compare_figure import alignment_comparison_figure

        figure = alignment_comparison_figure(comparisons, route.name)
        for target in plot:
            plotting.save(figure, target)
    if not replace:
        return summary
    segments = route.horizontal.segments
    if not segments:
        raise SpecError(f"--replace writes an alignment by elements ([[element]] tables); {str(source)!r} is a PI "
                        f"layout", field="replace", value=str(source))
    try:
        new, replaced, kept = twin_segments(segments, case, form)
    except EasementError as error:
        raise named(error, str(source)) from None
    horizontal = HorizontalAlignment.from_elements(spec.start, spec.bearing, new, spec.start_station)
    written = [str(p) for p in export_alignment(exports, Route(horizontal, spec.profile, route.name))] \
        if exports else []
    if specs:
        reader = FILE_READERS.get(source.suffix.lower())
        if reader is None:
            mapping, _ = read_mapping(source, what="alignment spec file")
        else:
            mapping, _ = getattr(importlib.import_module(reader[0]), reader[1])(source, name)
        mapping = replaced_mapping(mapping, new, replaced)
        for target in specs:
            write_spec(target, mapping)
            written.append(str(target))
    summary.update({"replaced": list(replaced), "kept": list(kept), "written": written})
    return summary
