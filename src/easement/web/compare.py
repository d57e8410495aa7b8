r"""The polynomial twins on the web page: one transition, or every transition of a route, beside its twin.

``POST /api/compare`` takes a compare spec (the keys of ``easement compare
SPEC``, :mod:`easement.app.compare`) and answers
:func:`~easement.app.compare.comparison_summary` with ``samples`` for the
page's chart (:func:`compare_view`); ``POST /api/compare/alignment`` takes an
alignment spec (by elements or by PIs, as ``POST /api/alignment`` does) and
answers :func:`~easement.app.compare.alignment_summary`, each transition with
its samples, and with ``replace`` the element-wise spec whose family
transitions are replaced by their twins (:func:`alignment_compare_view`, as
``easement compare ALIGNMENT --replace FILE.toml``).  Both run in the workers
(:mod:`easement.web.workers`, job ``compare``) under the time limit; their
errors are the API's one shape, ``field`` the spec path (``length``,
``element[3].family``) or the request's own field (``samples``, ``case``,
``form``), located at the body's top level.

>>> view = compare_view({"family": "clothoid", "length": 100, "end_radius": 300}, samples=5)
>>> round(view["distance"]["value"], 4), view["samples"]["station"]
(0.01, [0.0, 25.0, 50.0, 75.0, 100.0])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict, Field

from ..app.compare import (
    DEFAULT_COMPARE_SPEED_KMH,
    alignment_summary,
    comparison_samples,
    comparison_summary,
    parse_compare_spec,
    replaced_mapping,
)
from ..errors import EasementError, SpecError
from ..limits import LIMITS, Limits
from ..units import kmh_to_ms
from ..validate import whole
from .limits import within
from .views import strict_json

__all__ = ["compare_view", "alignment_compare_view", "compare_job", "add_compare_routes", "REQUEST_FIELDS",
           "DEFAULT_SAMPLES", "CompareRequest", "AlignmentCompareRequest"]

#: The request fields beside ``spec``: an error naming one of them is located at the body's top level (a compare
#: spec has its own ``case`` and ``form``: under ``POST /api/compare`` only ``samples`` is the request's).
REQUEST_FIELDS = ("samples", "case", "form", "replace")
#: Stations sampled along each transition for the chart, by default.
DEFAULT_SAMPLES = 101


def _samples(samples, limits: Limits) -> int:
    return whole("samples", samples, 2, limits.max_samples, SpecError)


def compare_view(spec: Mapping, *, samples: int = DEFAULT_SAMPLES, limits: Limits = LIMITS) -> dict:
    """One transition of a family beside its twin: the compare spec ``spec`` (:mod:`easement.app.compare`).

    Returns :func:`~easement.app.compare.comparison_summary` plus ``samples``
    (:func:`~easement.app.compare.comparison_samples` at ``samples`` stations,
    2 to ``limits.max_samples``), JSON-ready (infinite radii as ``"inf"``).
    """
    samples = _samples(samples, limits)
    mapping = within(spec, "a compare spec", limits, [])
    parsed = parse_compare_spec(mapping, None)
    comparison = parsed.compare()
    return strict_json({**comparison_summary(comparison, tolerance=parsed.tolerance),
                        "samples": comparison_samples(comparison, samples)})


def alignment_compare_view(spec: Mapping, *, case: str = "a", form: str = "bezier", samples: int = DEFAULT_SAMPLES,
                           replace: bool = False, limits: Limits = LIMITS) -> dict:
    """Every family transition of the alignment spec ``spec`` beside its twin (case ``case``, form ``form``).

    The design speed is the spec's (``speed_kmh``), else 100 km/h.  Returns
    :func:`~easement.app.compare.alignment_summary`, each transition with
    ``samples`` (its stations from the route's, :func:`~easement.app.compare.comparison_samples`);
    the samples of all transitions together are at most ``limits.max_drawing_points``.
    With ``replace``, also ``replaced``: ``{"spec", "replaced", "kept"}``, the
    spec with each family transition between a straight and an arc replaced by
    its twin (:func:`easement.twin.twin_segments`; the other keys and elements
    as given) and the indices of the elements replaced and kept (arc to arc).
    A spec by PIs has no elements to write: ``replace`` is refused for it.
    """
    from ..alignment.elements import FamilyTransition
    from ..app.alignment_spec import parse_alignment_spec
    from ..app.compare import check_twin_choice
    from ..twin import compare_alignment, twin_segments

    samples = _samples(samples, limits)
    check_twin_choice(case, form)
    if not isinstance(replace, bool):
        raise SpecError(f"replace = {replace!r} is not true or false", field="replace", value=replace)
    mapping = within(spec, "an alignment spec", limits,
                     [("pi", limits.max_pis, "PIs"), ("element", limits.max_pis, "elements"),
                      ("profile.vpi", limits.max_vpis, "VPIs")])
    parsed = parse_alignment_spec(mapping, None, name=str(mapping.get("name", "route")))
    route = parsed.route()
    if replace and not route.horizontal.segments:
        raise SpecError("replace writes an alignment by elements ([[element]] tables); this spec is a PI layout",
                        field="replace", value=replace)
    criteria = getattr(parsed, "criteria", None)
    speed = criteria.speed if criteria is not None else kmh_to_ms(DEFAULT_COMPARE_SPEED_KMH)
    count = sum(isinstance(e.geometry, FamilyTransition) for e in route.horizontal.elements)  # compare_alignment's
    if count * samples > limits.max_drawing_points:  # refused before any twin is designed
        raise SpecError(f"samples = {samples} gives {count * samples} points for this route's {count} transitions, "
                        f"above this server's limit of {limits.max_drawing_points}; give fewer samples",
                        field="samples", value=samples)
    comparisons = compare_alignment(route.horizontal, speed, case, form)
    summary = alignment_summary(route.name, comparisons, speed, case, form)
    for row, c in zip(summary["transitions"], comparisons):
        row["samples"] = comparison_samples(c.comparison, samples, c.start_station)
    if replace:
        new, replaced, kept = twin_segments(route.horizontal.segments, case, form)
        summary["replaced"] = {"spec": replaced_mapping(mapping, new, replaced), "replaced": list(replaced),
                               "kept": list(kept)}
    return strict_json(summary)


def compare_job(limits: Limits, spec, samples=DEFAULT_SAMPLES, alignment=False, case="a", form="bezier",
                replace=False):
    """The worker's job ``compare``: :func:`compare_view` or (``alignment``) :func:`alignment_compare_view` as an
    :class:`~easement.web.workers.Answer`; an error naming a request field is located at the body's top level."""
    from .workers import field_loc, json_answer, problem

    try:
        if alignment:
            return json_answer(alignment_compare_view(spec, case=case, form=form, samples=samples, replace=replace,
                                                      limits=limits))
        return json_answer(compare_view(spec, samples=samples, limits=limits))
    except EasementError as error:
        field = error.field
        ours = REQUEST_FIELDS if alignment else REQUEST_FIELDS[:1]
        loc = ["body", field] if field in ours else field_loc(field)
        return problem(422, " ".join(str(error).split()), loc, field)


class CompareRequest(BaseModel):
    """One transition of a family beside its polynomial twin."""

    model_config = ConfigDict(extra="forbid")
    spec: dict[str, Any] = Field(description="A compare spec: the keys of an `easement compare` spec file "
                                             "(family, length, start_radius, end_radius, speed_kmh, case, form, "
                                             "easting, northing, bearing, tolerance, cant, rail_head_distance, "
                                             "centre_of_gravity_height)",
                                 examples=[{"family": "clothoid", "length": 100.0, "end_radius": 300.0}])
    samples: int = Field(DEFAULT_SAMPLES, description="stations sampled along the transition for the chart")

class AlignmentCompareRequest(BaseModel):
    """Every family transition of a route beside its polynomial twin."""

    model_config = ConfigDict(extra="forbid")
    spec: dict[str, Any] = Field(description="An alignment spec, as POST /api/alignment takes it")
    case: Literal["a", "d"] = Field("a", description="the twins' case: a (G2) or d (G3)")
    form: Literal["bezier", "bspline"] = Field("bezier", description="the twins' form")
    samples: int = Field(DEFAULT_SAMPLES, description="stations sampled along each transition for the chart")
    replace: bool = Field(False, description="also the spec with the transitions replaced by their twins")


def add_compare_routes(app, pool, respond, errors) -> None:
    """Register ``POST /api/compare`` and ``POST /api/compare/alignment`` on the FastAPI ``app``.

    ``pool`` is its :class:`~easement.web.workers.WorkerPool`, ``respond`` the
    function that turns a worker's answer into a response, ``errors`` the
    documented error answers (:mod:`easement.web.app`).
    """

    @app.post("/api/compare", summary="One transition of a family beside its polynomial twin",
              response_class=JSONResponse, responses=errors)
    async def post_compare(request: CompareRequest):
        """The `easement compare SPEC --json` summary of a compare spec, with `samples` for the chart:
        `station` (m), `offset` (m, the twin's to the nearest point, + left), `curvature` and `twin_curvature`
        (1/m), `z` and `twin_z` (m/s³ at the design speed)."""
        return respond(await pool.run("compare", spec=request.spec, samples=request.samples))

    @app.post("/api/compare/alignment", summary="Every family transition of a route beside its polynomial twin",
              response_class=JSONResponse, responses=errors)
    async def post_compare_alignment(request: AlignmentCompareRequest):
        """The `easement compare ALIGNMENT --json` summary, each transition with `samples` (stations along the
        route); with `replace`, `replaced`: the spec with the transitions replaced by their twins (`spec`) and the
        indices of the elements `replaced` and `kept` (arc to arc)."""
        return respond(await pool.run("compare", spec=request.spec, samples=request.samples, alignment=True,
                                      case=request.case, form=request.form, replace=request.replace))
