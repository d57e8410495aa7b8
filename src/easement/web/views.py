r"""What the page draws: a transition, its values at given points, a route, and the paper's cases as presets.

:func:`design_view`, :func:`analysis_view` and :func:`alignment_view` take the
command line's spec mappings, hold them to this server's limits
(:mod:`easement.web.limits`) and return JSON-ready dicts (:func:`strict_json`;
an infinite radius is the string ``"inf"``); :func:`case_specs` gives the
designer's presets.

>>> view = design_view({"case": "c", "delta": 559.0,
...                     "start": {"angle": 18.43494882292201, "radius": -995.0},
...                     "end": {"y": 0.0, "angle": 0.0, "radius": 497.5}}, samples=50)
>>> [round(y, 3) for _, y in view["designs"][0]["control_points"]]
[0.0, 37.267, 56.142, 31.405, 0.0, 0.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from .. import analysis
from ..kernels import geometry
from ..errors import EasementError, SpecError
from ..limits import LIMITS, Limits
from ..units import DEFAULT_COMFORT_LIMIT, DEFAULT_SPEED_KMH
from ..validate import whole
from .crossfall import crossfall_keys
from .limits import analysis_points, design_spec, route_spec, rows_interval

__all__ = ["design_view", "design_views", "analysis_view", "alignment_view", "case_specs", "strict_json"]


# --------------------------------------------------------------- JSON-ready
def _inf(value: float):
    """A JSON-ready number: ±inf as the strings "inf" / "-inf"."""
    value = float(value)
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def _floats(values) -> list:
    return np.asarray(values, dtype=float).reshape(-1).tolist()


def _pairs(points) -> list:
    return np.asarray(points, dtype=float).reshape(-1, 2).tolist()


def strict_json(value):
    """``value`` with the non-finite floats TOML and Python's JSON reader accept (nan, inf) as text, for strict JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {key: strict_json(item) for key, item in value.items()}
    if isinstance(value, list):
        return [strict_json(item) for item in value]
    return value


# ------------------------------------------------------------------ samples
def _span_samples(curve, samples: int):
    """Abscissae spread over the spans (every knot included), and for each the side of its one-sided limit."""
    breaks = np.asarray(curve.breakpoints, dtype=float)
    spans = breaks.size - 1
    per_span = max(2, math.ceil((samples - 1) / spans) + 1)
    xs, sides = [], []
    for s in range(spans):
        x = np.linspace(breaks[s], breaks[s + 1], per_span)
        xs.append(x)
        side = np.zeros(per_span, dtype=bool)  # False: right limit; True: left limit (the span's end)
        side[-1] = s < spans - 1
        sides.append(side)
    return np.concatenate(xs), np.concatenate(sides)


def _derivatives(curve, x, left, rows=None):
    """y and its first three derivatives at ``x`` (m), in one de Casteljau pass per side.

    :func:`easement.piecewise.evaluate_orders` is bit for bit
    :meth:`~easement.curves.TransitionCurve.derivative` order by order; y is
    taken from the right, the derivatives from the left where ``left`` is True
    (a span's end) and from the right elsewhere.
    """
    from ..piecewise import evaluate_orders

    pieces = getattr(curve, "pieces", curve)
    rows = np.zeros(x.size, dtype=np.intp) if rows is None else rows
    d = evaluate_orders(pieces, rows, x, (0, 1, 2, 3), "right")
    if np.any(left):
        at = evaluate_orders(pieces, rows[left], x[left], (1, 2, 3), "left")
        for order in (1, 2, 3):
            d[order] = d[order].copy()
            d[order][left] = at[order]
    return d[0], d[1], d[2], d[3]


def _sampled(curve, x, left, speed, pieces=None, rows=None):
    """``(x, y, κ, dκ/dl, z, comb)`` at the abscissae ``x`` of :func:`_span_samples` (``left``: their sides).

    With ``pieces`` (curves stacked, :func:`_sampled_together`) and ``rows``
    (each point's curve), every array is of all their points, ``speed`` one per point.
    """
    y, d1, d2, d3 = _derivatives(curve if pieces is None else pieces, x, left, rows)
    # y and its first three derivatives once, each with its one-sided limit at the knots; κ, dκ/dl and z
    # from them with the formulas the curve's own methods use (easement.analysis, Eq. 16): elementwise
    # arithmetic, so a point's values are the same bits whether its curve is alone or stacked with others.
    kappa = analysis.curvature(d1, d2)
    rate = analysis.curvature_rate(d1, d2, d3)
    if pieces is None:
        z = analysis.z(d1, d2, d3, speed)
    else:
        z = geometry.z_from_rate(rate, speed)  # analysis.z's own product, v³ one per point
    points = np.column_stack([x, y])
    # Comb teeth per unit scale, from the one-sided κ (a tooth is scale · |κ| m long, on the convex side).
    comb = analysis.comb_tips(points, d1, kappa, 1.0) - points
    return x, y, kappa, rate, z, comb


def _sampled_together(jobs) -> dict:
    """:func:`_sampled` of many ``(spec, curve, samples)`` at once: ``{index in jobs: sampled}``.

    The curves of one degree, span count and number of samples are stacked
    (:func:`easement.curves.stack_pieces`) and evaluated in one pass; a curve
    alone in its group, or in a group whose evaluation fails, is left out (its view samples it alone).
    """
    from ..curves import stack_pieces
    groups: dict = {}
    for k, (spec, curve, samples) in enumerate(jobs):
        try:
            v3 = float(spec.speed) ** 3  # analysis.z's v³
            x, left = _span_samples(curve, samples)
        except Exception:  # its own view meets its own error
            continue
        groups.setdefault((curve.degree, curve.breakpoints.size, x.size), []).append((k, curve, x, left, v3))
    out = {}
    for members in groups.values():
        if len(members) < 2:
            continue
        try:
            size = members[0][2].size
            rows = np.repeat(np.arange(len(members), dtype=np.intp), size)
            v3 = np.repeat([m[4] for m in members], size)
            found = _sampled(None, np.concatenate([m[2] for m in members]), np.concatenate([m[3] for m in members]),
                             v3, pieces=stack_pieces([m[1] for m in members]), rows=rows)
        except Exception:
            continue
        for row, member in enumerate(members):
            cut = slice(row * size, (row + 1) * size)
            out[member[0]] = tuple(a[cut] for a in found)
    return out


def _curve_view(spec, curve, samples: int, sampled=None) -> dict:
    """One designed transition as the page draws it: summary, samples, comb, handles and marks.

    ``sampled`` is ``(x, y, κ, dκ/dl, z, comb)`` at the samples, found with other curves'
    (:func:`_sampled_together`); None: found here.
    """
    from ..app.design_report import summarize

    summary = summarize(curve, spec.speed, spec.comfort_limit)
    if sampled is None:
        sampled = _sampled(curve, *_span_samples(curve, samples), spec.speed)
    x, y, kappa, rate, z, comb = sampled
    z_x = summary["max_abs_z"]["x"]
    # Every other ordinate and station in one evaluation each: the ends, the marks, the largest |z|.
    flex = summary["inflections"]
    extrema = summary["curvature_extrema"]
    marked = np.array([0.0, curve.delta, *flex, *(e["x"] for e in extrema), z_x], dtype=float)
    marked_y = np.asarray(curve.y(marked), dtype=float).tolist()
    end_angle = np.asarray(curve.angle(marked[:2]), dtype=float)
    stations = np.asarray(curve.station(np.append(x, z_x)), dtype=float)
    extrema_y = marked_y[2 + len(flex):-1]
    return {
        **summary,
        "samples": {
            "x": _floats(x),
            "y": _floats(y),
            "station": _floats(stations[:-1]),
            "curvature": _floats(kappa),
            "curvature_rate": _floats(rate),
            "z": _floats(z),
            # Tooth of the comb per unit curvature scale (m per m²): tip = point + scale · comb.
            "comb": _pairs(comb),
        },
        "ends": [
            {"x": float(marked[i]), "y": marked_y[i], "angle": float(end_angle[i])} for i in range(2)
        ],
        "marks": {
            "inflections": [{"x": v, "y": marked_y[2 + i]} for i, v in enumerate(flex)],
            "curvature_extrema": [{**e, "y": extrema_y[i]} for i, e in enumerate(extrema)],
            "max_abs_z": {"x": z_x, "y": marked_y[-1], "station": float(stations[-1]),
                          "z": summary["max_abs_z"]["z"]},
        },
        "breakpoints": _floats(curve.breakpoints),
    }


def _other_form(mapping: Mapping) -> dict:
    """The same conditions in the other form, at its minimal degree and default knots."""
    other = {k: v for k, v in mapping.items() if k not in ("degree", "interior_knots")}
    other["form"] = "bspline" if mapping.get("form", "bezier") == "bezier" else "bezier"
    return other


# -------------------------------------------------------------------- views
def design_view(spec: Mapping, *, samples: int = 200, compare: bool = False, limits: Limits = LIMITS) -> dict:
    """Design the transition of a spec mapping and describe it for drawing.

    Parameters
    ----------
    spec : Mapping
        A design spec (:mod:`easement.app.design_spec`).
    samples : int
        About how many points to sample along the curve (2 to ``limits.max_samples``);
        every knot is a sample, with both one-sided values of κ, dκ/dl and z.
    compare : bool
        Also design the same conditions in the other form (Bézier ↔ B-spline) at
        its minimal degree; if that design is impossible its error is reported in
        ``compare_error`` instead.

    Returns
    -------
    dict
        ``designs``: one or two dicts, each :func:`easement.app.design_report.summarize`
        plus ``samples`` (``x``, ``y``, ``station`` in m; ``curvature`` 1/m;
        ``curvature_rate`` 1/m²; ``z`` m/s³; ``comb`` tooth vectors per unit
        scale), ``ends`` (``x``, ``y`` m, ``angle`` degrees), ``marks``
        (inflections, curvature extrema, max |z|, with their ordinates) and
        ``breakpoints``; ``spec``: the spec as the server understood it
        (:func:`easement.app.design_spec.spec_to_dict`); ``compare_error`` or None.
    """
    return _view(*_designed(spec, samples, compare, limits))


def _designed(spec: Mapping, samples, compare: bool, limits: Limits, first=None):
    """``(designed, samples, compare_error)`` of :func:`design_view`: ``designed`` the ``(spec, curve)`` pairs.

    ``first``: the ``(spec, curve)`` of ``spec``, designed with others' (:func:`_designs_together`), or None.
    """
    samples = whole("samples", samples, 2, limits.max_samples, SpecError)
    designed, error = [design_spec(spec, limits) if first is None else first], None
    if compare:
        try:
            designed.append(design_spec(_other_form(spec), limits))
        except EasementError as problem:  # the message as the API's 422 answers give it
            error = " ".join(str(problem).split())
    return designed, samples, error


def _designs_together(mappings, limits: Limits) -> dict:
    """:func:`~easement.web.limits.design_spec` of many spec mappings at once: ``{index: (spec, curve)}``.

    Each spec is parsed alone; those whose plan (:func:`easement.construct.plan`, one per
    pattern of conditions and options) takes the paper's closed forms at both ends
    are designed in one :func:`easement.construct.design_rows` call per plan,
    whose arithmetic is row by row, each curve then made as
    :func:`easement.construct.design` makes it: bit for bit the curve designed
    alone.  A spec that fails to parse, needs the general solver (whose
    factored matrix may round the last bit otherwise), is alone in its plan or
    is refused by a rule is left out: it is designed alone, and meets its own error there.
    """
    from ..conditions import Refusals
    from ..construct import design_group, plan
    from .limits import designed_within, parse_design_spec

    groups: dict = {}
    for k, mapping in enumerate(mappings):
        try:
            spec = parse_design_spec(mapping, limits)
            recipe = plan(spec.conditions, spec.form, spec.degree, spec.interior_knots, "auto")
        except Exception:  # its own design meets its own error
            continue
        if recipe.route == "closed":
            groups.setdefault(id(recipe), (recipe, []))[1].append((k, spec))
    out = {}
    for recipe, members in groups.values():
        if len(members) < 2:
            continue
        try:
            curves = design_group(recipe, members[0][1].form, [spec.conditions for _, spec in members],
                                  Refusals(len(members)))
            for (k, spec), curve in zip(members, curves):
                if curve is not None:
                    out[k] = designed_within(spec, curve, limits)
        except Exception:
            continue
    return out


def _view(designed, samples: int, error, sampled=None) -> dict:
    """:func:`design_view` of what :func:`_designed` gave; ``sampled``: each curve's samples found together, or None."""
    from ..app.design_spec import spec_to_dict

    sampled = sampled or [None] * len(designed)
    return {"designs": [_curve_view(parsed, curve, samples, found) for (parsed, curve), found in zip(designed, sampled)],
            "spec": spec_to_dict(designed[0][0]), "compare_error": error}


def design_views(requests, limits: Limits = LIMITS) -> list:
    """:func:`design_view` of each of ``requests`` (mappings of its keyword arguments but ``limits``), at once.

    The curves' shapes, max |κ| and max |z| are found in one batched search
    (:func:`easement.app.design_report.analyse_together`), and their samples in one
    evaluation per degree, span count and number of samples (:func:`_sampled_together`), so that every view is
    bit for bit the one :func:`design_view` gives alone (``tests/web/test_service.py``), for
    a fraction of the time.  Each entry is that view, or the exception it raises.
    """
    from ..app.design_report import analyse_together

    first = _designs_together([request.get("spec") if isinstance(request, Mapping) else None
                               for request in requests], limits)
    designed = []
    for k, request in enumerate(requests):
        try:
            designed.append(_designed(request["spec"], request.get("samples", 200), request.get("compare", False),
                                      limits, first.get(k)))
        except Exception as error:  # each request has its own answer
            designed.append(error)
    pairs = [pair for d in designed if not isinstance(d, Exception) for pair in d[0]]
    analyse_together([curve for _, curve in pairs], [parsed.speed for parsed, _ in pairs])
    jobs = [(parsed, curve, d[1]) for d in designed if not isinstance(d, Exception) for parsed, curve in d[0]]
    together = _sampled_together(jobs)
    out, k = [], 0
    for d in designed:
        if isinstance(d, Exception):
            out.append(d)
            continue
        sampled = [together.get(k + i) for i in range(len(d[0]))]
        k += len(d[0])
        try:
            out.append(_view(*d, sampled))
        except Exception as error:
            out.append(error)
    return out




def analysis_view(spec: Mapping, *, x=None, stations=None, limits: Limits = LIMITS) -> dict:
    """Evaluate the designed transition at given abscissae ``x`` (m) or arc-length ``stations`` (m).

    Exactly one of ``x`` and ``stations`` is a list of numbers (at most
    ``limits.max_points``); abscissae lie in [0, Δ], stations in [0, length].
    Returns ``x``, ``station``, ``y`` (m), ``slope`` (dy/dx), ``angle`` (degrees),
    ``curvature`` (1/m), ``radius`` (m or "inf"/"-inf"), ``curvature_rate`` (1/m²)
    and ``z`` (m/s³ at the spec's speed), one entry per point, plus the summary
    of :func:`easement.app.design_report.summarize` under ``summary``.
    """
    from ..app.design_report import summarize

    field, values = analysis_points(x, stations, limits)
    parsed, curve = design_spec(spec, limits)
    if field == "x":
        bad = (values < 0) | (values > curve.delta)
        if np.any(bad):
            raise SpecError(f"x = {values[bad][0]:g} m is outside the curve; abscissae lie in [0, {curve.delta:g}] m",
                            field="x", value=float(values[bad][0]))
        xs = values
        st = np.asarray(curve.station(xs), dtype=float)
    else:
        length = curve.length()
        bad = (values < 0) | (values > length)
        if np.any(bad):
            raise SpecError(f"stations = {values[bad][0]:g} m is outside the curve; stations lie in "
                            f"[0, {length:.6f}] m", field="stations", value=float(values[bad][0]))
        xs = np.asarray(curve.x_at_station(values), dtype=float).reshape(-1)
        st = values
    return {
        "x": _floats(xs), "station": _floats(st), "y": _floats(curve.y(xs)),
        "slope": _floats(curve.derivative(xs, 1)), "angle": _floats(curve.angle(xs)),
        "curvature": _floats(curve.curvature(xs)), "radius": [_inf(r) for r in np.reshape(curve.radius(xs), -1)],
        "curvature_rate": _floats(curve.curvature_rate(xs)), "z": _floats(curve.z(xs, parsed.speed)),
        "summary": summarize(curve, parsed.speed, parsed.comfort_limit),
    }



def alignment_view(spec: Mapping, *, samples: int = 48, interval=None, limits: Limits = LIMITS) -> dict:
    """Lay out the route of an alignment spec mapping, check it and describe it for drawing.

    Parameters
    ----------
    spec : Mapping
        An alignment spec (:mod:`easement.app.alignment_spec`).
    samples : int
        Points per polynomial span of a transition (2 to 200); arcs get one per
        degree turned.
    interval : float, optional
        Also the setting-out rows every ``interval`` m plus the key points.

    Returns
    -------
    dict
        :func:`easement.app.alignment_report.route_summary` plus ``drawing``:
        per element its ``kind`` (``line``, ``arc``, ``transition``,
        ``general transition``), ``stations`` (m), ``points`` (easting,
        northing in m), ``curvature`` (1/m, + left) and ``z`` (m/s³); the PIs
        with the start and end points (``pis``); and, with a profile,
        ``profile`` samples (station, elevation in m).
    """
    from ..alignment.sampling import element_samples
    from ..app.alignment_report import route_summary

    samples = whole("samples", samples, 2, 200, SpecError)
    parsed, route, checks = route_spec(spec, limits)
    summary = route_summary(route, checks, interval=rows_interval(interval, route.length, limits),
                            cant=None if getattr(parsed, "cant", None) is None else parsed.cant.criteria)
    speed = checks.criteria.speed
    elements = []
    drawn = 0
    for e in route.horizontal.elements:
        s, points, kappa, z = element_samples(e.geometry, e.start_station, speed, samples)
        drawn += s.size
        if drawn > limits.max_drawing_points:  # refused before the answer grows past the bound
            raise SpecError(f"samples = {samples} gives more than {limits.max_drawing_points} points to draw for "
                            f"this route's {len(route.horizontal.elements)} elements, above this server's limit "
                            f"of {limits.max_drawing_points}; give fewer samples per span, or a shorter route",
                            field="samples", value=samples)
        kind = e.kind
        placed = getattr(e.geometry, "placed", None)  # a family transition has none
        if kind == "transition" and placed is not None and placed.name == "general transition":
            kind = "general transition"
        elements.append({"index": e.index, "kind": kind, "pi": e.pi, "stations": _floats(s),
                         "points": _pairs(points), "curvature": _floats(kappa), "z": _floats(z)})
    pis = [list(map(float, parsed.start))] + [[float(p.easting), float(p.northing)] for p in parsed.pis] + [
        list(map(float, parsed.end))]
    drawing = {"elements": elements, "pis": pis}
    if route.profile is not None:
        st = np.linspace(route.start_station, route.end_station, 400)
        drawing["profile"] = {"stations": _floats(st), "elevations": _floats(route.elevation(st))}
    answer = {**summary, "drawing": drawing}
    # the cant's or superelevation's card, and a route with both the superelevation's as crossfall_superelevation
    answer.update(crossfall_keys(parsed, route, checks, drawn=drawn, limits=limits, samples=samples))
    return answer


# ------------------------------------------------------------------ presets
_FIELD_OF = {"curvature": "radius", "curvature_rate": "smooth"}


def _imposed(name: str, value):
    """What a case fixes, as the page's fields show it (None: the user gives it)."""
    from ..conditions import REQUIRED

    if value is REQUIRED:
        return None
    if name == "curvature":
        return "inf" if value == 0 else 1.0 / value
    if name == "curvature_rate":
        return True if value == 0 else value
    return float(value)


def case_specs() -> dict:
    """A design spec for each of the paper's cases a–e, with its title.

    Cases b, c and e are the paper's worked examples (Table 3); a and d, which
    have none, are a line-to-arc transition of Δ = 100 m to R = 500 m with
    Kobryń's C = 1/2 (tan θ0 = C Δ / R).  Each spec gives only the quantities
    its case imposes (curvatures as signed radii in m), at 120 km/h.
    ``imposes`` lists, per end, what the case fixes: ``null`` for a value the
    user gives, else the fixed value (``"inf"`` for a zero curvature's radius,
    ``true`` for smooth curvature).

    >>> specs = case_specs()
    >>> specs["c"]["spec"]["end"]
    {'y': 0.0, 'angle': 0.0, 'radius': 497.5}
    >>> specs["e"]["imposes"]["start"]
    {'y': 0.0, 'angle': None, 'radius': 'inf', 'smooth': True}
    >>> design_view(specs["a"]["spec"], samples=2)["designs"][0]["degree"]
    4
    """
    from ..conditions import CASES, REQUIRED
    from ..reference import load

    examples = load()["examples"]
    out = {}
    for case in sorted(CASES):
        if case in examples:
            data = examples[case]
            delta, title, given = data["delta"], data["title"], (data["start"], data["end"])
        else:
            delta, title = 100.0, f"Case {case}: {CASES[case][2]}"
            given = ({"angle": math.degrees(math.atan(0.5 * delta / 500.0))}, {"radius": 500.0})
        spec = {"case": case, "form": "bezier", "delta": float(delta)}
        for label, values, imposed in (("start", given[0], CASES[case][0]), ("end", given[1], CASES[case][1])):
            table = {}
            for name, value in imposed.items():
                if value is not REQUIRED:
                    continue
                if name == "angle" and "angle_tan" in values:  # the paper's arctangent angles (atan 1/2)
                    table["angle"] = math.degrees(math.atan(values["angle_tan"]))
                elif name == "curvature":
                    table["radius"] = float(values["radius"])
                else:
                    table[name] = float(values[name])
            spec[label] = table
        imposes = {label: {_FIELD_OF.get(name, name): _imposed(name, value) for name, value in table.items()}
                   for label, table in (("start", CASES[case][0]), ("end", CASES[case][1]))}
        out[case] = {"title": title,
                     "spec": {**spec, "speed_kmh": DEFAULT_SPEED_KMH, "comfort_limit": DEFAULT_COMFORT_LIMIT},
                     "imposes": imposes}
    return out
