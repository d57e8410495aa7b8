r"""The layout of a horizontal alignment from its PIs: the curve at each PI, the tangents between, the element table.

:func:`lay_out` is what :meth:`HorizontalAlignment.from_pis
<easement.alignment.horizontal.HorizontalAlignment.from_pis>` computes: it
checks the points, finds each PI's deflection and turn, plans the curve there
(an arc, a transition–arc–transition or a general transition: its tangent
lengths and the elements it builds), checks that the curves fit between the
PIs (an impossible layout is a :class:`~easement.errors.LayoutError` naming
the PI and the key to change), and assembles the elements in the direction of
travel with their table (:class:`AlignmentElement`), joints (:class:`Joint`)
and key points (:class:`KeyPoint`).  The transitions themselves are designed
in their local frame by :mod:`~easement.alignment.transition`.

Tangent lengths of a transition–arc–transition curve
----------------------------------------------------
With the entry's (k₁, d₁) and the exit's (k₂, d₂) from
:func:`~easement.alignment.transition.transition_geometry` (k the abscissa of
the shifted centre, d = R + p its distance from the line) and the deflection I
(unsigned), the centre lies d₁ from the back tangent and d₂ from the forward
tangent, which gives the tangent lengths from the PI

.. math::
   T_1 = k_1 + \frac{d_2 - d_1\cos I}{\sin I}, \qquad
   T_2 = k_2 + \frac{d_1 - d_2\cos I}{\sin I}

(:math:`T = k + (R + p)\tan(I/2)` when both are alike) and the arc's angle
:math:`\alpha = I - \tau_1 - \tau_2`, which must be positive.  The exit
transition is the same kind of curve designed from the forward tangent
backwards and travelled in reverse
(:class:`~easement.alignment.elements.Transition` with ``reverse=True``).

A transition of a family (:class:`~easement.alignment.specs.FamilyTransitionSpec`:
clothoid, Bloss, …) takes the same formulas with its (k, d) from
:func:`~easement.alignment.transition.family_geometry`, the actual end points
and directions of the spiral (so every family is exact, and an entry and an
exit of different families or lengths give the unsymmetric construction); it
is placed as a :class:`~easement.alignment.elements.FamilyTransition` in the
direction of travel: the entry from TS on the back tangent, the exit ending
at ST on the forward tangent, the arc from the end of the entry.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..curves import TransitionCurve
from ..errors import EasementError, LayoutError
from ..placement import PlacedCurve, Placement
from ..validate import finite, positive
from ..values import readonly
from .elements import CircularArc, Element, FamilyTransition, Line, Transition, share_ends, sharing_ends
from .specs import PI, ArcSpec, FamilyTransitionSpec, GeneralTransitionSpec, TransitionArcTransitionSpec, TransitionSpec
from .transition import (analyse_curves, design_transition, family_geometry, family_transition, preset_curve,
                         preset_curves, transition_geometry)

__all__ = ["AlignmentElement", "KeyPoint", "Joint", "lay_out", "CONTINUITY", "Piece", "Plan", "plan_general",
           "as_point", "assemble"]

#: The key, in a layout's ``designs``, of the memo of the transitions' ends in their frames (elements.sharing_ends).
_ENDS = "transition ends"
#: The geometric continuity (the n of Gn) each kind of curve end promises its neighbour, by the paper's
#: case letter of a transition (``"a"``, ``"d"``, ``"e"``), ``"arc"`` and ``"line"``: a joint is
#: G(the smaller of its two ends' values) (:attr:`Joint.continuity`).
CONTINUITY = {"a": 2, "d": 3, "e": 3, "arc": 1, "line": 3}


# -------------------------------------------------------------- records
class AlignmentElement(NamedTuple):
    """One row of the element table.

    Attributes
    ----------
    index : int
        Position along the alignment, from 0.
    kind : str
        ``'line'``, ``'arc'`` or ``'transition'``.
    start_station, end_station, length : float
        m.
    radius : float
        Signed radius, m (positive: turning left): ``inf`` for a line; the arc's
        radius for an arc and for the transitions next to it; the smallest
        radius along a general transition.
    pi : int or None
        Index into ``pis`` of the PI the element belongs to (``None`` for lines).
    start_label, end_label : str
        Key point names at its ends (``POB``, ``TS``, ``SC``, ``CS``, ``ST``,
        ``PC``, ``PT``, ``POE``).
    geometry : Element
        The element itself (:class:`~easement.alignment.elements.Line`,
        :class:`~easement.alignment.elements.CircularArc` or
        :class:`~easement.alignment.elements.Transition`).
    """

    index: int
    kind: str
    start_station: float
    end_station: float
    length: float
    radius: float
    pi: int | None
    start_label: str
    end_label: str
    geometry: Element


class KeyPoint(NamedTuple):
    """A named point of the alignment: label, station (m), map point ``(2,)`` (m), PI index or ``None``."""

    label: str
    station: float
    point: np.ndarray
    pi: int | None


class Joint(NamedTuple):
    """Where element ``index`` ends and element ``index + 1`` begins.

    Attributes
    ----------
    index : int
    station : float
        m.
    label : str
        Key point name(s) there (``'TS'``, ``'ST/TS'`` where two curves meet
        without a tangent between them).
    continuity : str
        The geometric continuity the layout promises: ``'G1'`` (point and
        tangent), ``'G2'`` (and curvature) or ``'G3'`` (and curvature rate).
    gap : float
        Distance between the end of one element and the start of the next, m.
    direction_jump, curvature_jump, curvature_rate_jump : float
        Next minus previous: radians (in (−π, π]), 1/m, 1/m².
    """

    index: int
    station: float
    label: str
    continuity: str
    gap: float
    direction_jump: float
    curvature_jump: float
    curvature_rate_jump: float


def _angle(u: np.ndarray) -> float:
    return math.atan2(u[1], u[0])


def _bearing(u: np.ndarray) -> float:
    """Bearing in degrees clockwise from north of a map direction vector."""
    return math.degrees(math.atan2(u[0], u[1]))


def _wrap(a: float) -> float:
    return math.pi - math.fmod(math.pi - a + 4.0 * math.pi, 2.0 * math.pi)


class Piece(NamedTuple):
    """One element of a layout as a plan builds it, before :func:`assemble` gives it its stations and labels.

    ``geometry`` is the placed element; ``kind`` ``"line"``, ``"arc"`` or
    ``"transition"``; ``radius`` its signed radius in m (inf on a line);
    ``start_label`` and ``end_label`` its key points (``"TS"``, ``"SC"``, ...;
    ``""`` on a tangent: it takes its neighbours'); ``orders`` the continuity
    its two ends promise (:data:`CONTINUITY`); ``extra`` its interior key
    points, ``((label, s), ...)`` with s in m along it.
    """

    geometry: Element
    kind: str
    radius: float
    start_label: str
    end_label: str
    orders: tuple[int, int]
    extra: tuple  # ((label, local s), …) interior key points


class Plan(NamedTuple):
    """The curve planned at one PI: its tangent lengths and how to build its elements.

    ``t_in`` and ``t_out`` are the tangent lengths in m from the PI back and
    on; ``build()`` returns the curve's :class:`Piece` list, placed; ``hint``
    says what to change when the tangents do not fit between the PIs, and
    ``scalable`` (with its value ``scale_value``) names the parameter T is
    proportional to, for the largest value that would fit (None if there is none).
    """

    t_in: float
    t_out: float
    build: object  # callable () -> list[Piece]
    hint: str  # what to change if the tangents do not fit
    scalable: str | None  # name of the parameter T is proportional to (for the largest value that fits)
    scale_value: float
    ends: tuple = ()  # ((curve, reverse), …): the polynomial transitions that build() places


def _where(i: int, pi: PI) -> str:
    return f"pi[{i}] (E {pi.easting:.3f} m, N {pi.northing:.3f} m)"


def _plan_arc(spec: ArcSpec, where, pi_xy, u_in, u_out, turn, deflection) -> Plan:
    r = spec.radius
    t = r * math.tan(0.5 * deflection)

    def build():
        pc = pi_xy - t * u_in
        arc = CircularArc(pc, _angle(u_in), turn / r, r * deflection)
        return [Piece(arc, "arc", turn * r, "PC", "PT", (CONTINUITY["arc"], CONTINUITY["arc"]), ())]

    return Plan(t, t, build, f"use a smaller radius than {r:g} m", "radius", r)


def _designed(designs: dict, spec: TransitionSpec, radius: float, turn: int, shape_tolerance: float, where: str):
    """``(curve, geometry)`` of a transition, designed once per layout for each set of parameters.

    Long routes repeat their transitions (standard radii and lengths): the
    curve, immutable, is shared by every element that has the same spec,
    radius and turn, and so are the analyses it caches.
    """
    key = (spec, radius, turn, shape_tolerance)
    if key not in designs:
        curve = design_transition(spec, radius, turn, shape_tolerance=shape_tolerance, where=where)
        designs[key] = (curve, transition_geometry(curve, radius))
    return designs[key]


def _start_angle(designs: dict, curve: TransitionCurve) -> float:
    """The tangent angle (degrees) at x = 0 of a designed transition, once per layout and curve."""
    key = ("start angle", id(curve))
    if key not in designs:
        designs[key] = math.degrees(float(curve.theta(0.0)))
    return designs[key]


def _designed_family(designs: dict, spec: FamilyTransitionSpec, radius: float, turn: int, exit: bool, where: str):
    """``(spiral, geometry)`` of a family transition in its local frame (:func:`family_transition`), once per layout."""
    key = ("family", spec, radius, turn, exit)
    if key not in designs:
        spiral = family_transition(spec, radius, turn, exit=exit, where=where)
        designs[key] = (spiral, family_geometry(spiral, radius, exit=exit))
    return designs[key]


def _orders(spec) -> tuple[int, int]:
    """The continuity a transition promises at its line end and at its arc end."""
    if isinstance(spec, TransitionSpec):
        return (CONTINUITY[spec.case],) * 2
    from ..families import FAMILIES, GraphLaw

    # A cubic parabola ends with a curvature below 1/R (it reaches 1/R only to first order): G1 at the arc.
    return (2, 1) if isinstance(FAMILIES[spec.family], GraphLaw) else (2, 2)


def _placed_entry(spiral, ts, u_in) -> FamilyTransition:
    """The entry spiral (local frame: origin, heading east) starting at TS along the back tangent ``u_in``."""
    import dataclasses

    return FamilyTransition(dataclasses.replace(spiral, start=(float(ts[0]), float(ts[1])),
                                                start_bearing=_bearing(u_in)))


def _placed_exit(spiral, st, u_out) -> FamilyTransition:
    """The exit spiral (local frame: origin, heading east) turned and moved so that it ends at ST along ``u_out``."""
    import dataclasses

    end = spiral.end
    direction = _angle(u_out) - (float(spiral.direction(spiral.length)) - spiral.start_direction)
    c, s = math.cos(direction), math.sin(direction)
    start = (float(st[0] - (c * end[0] - s * end[1])), float(st[1] - (s * end[0] + c * end[1])))
    return FamilyTransition(dataclasses.replace(spiral, start=start, start_bearing=90.0 - math.degrees(direction)))


def _plan_tat(spec: TransitionArcTransitionSpec, where, pi_xy, u_in, u_out, turn, deflection, shape_tolerance,
              designs: dict) -> Plan:
    r = spec.radius
    try:
        if isinstance(spec.entry, TransitionSpec):
            entry, g1 = _designed(designs, spec.entry, r, turn, shape_tolerance, f"{where} entry transition")
        else:
            entry, g1 = _designed_family(designs, spec.entry, r, turn, False, f"{where} entry transition")
    except EasementError as error:
        raise error.at("entry") from None
    try:
        if isinstance(spec.exit, TransitionSpec):
            exit_, g2 = _designed(designs, spec.exit, r, -turn, shape_tolerance, f"{where} exit transition")
        else:
            exit_, g2 = _designed_family(designs, spec.exit, r, turn, True, f"{where} exit transition")
    except EasementError as error:  # an exit left out is the entry's: the spec's key is the entry's then
        raise error.at("exit" if spec.exit is not spec.entry else "entry") from None
    arc_angle = deflection - g1.angle - g2.angle
    if arc_angle <= 0 and isinstance(spec.entry, TransitionSpec) and isinstance(spec.exit, TransitionSpec):
        raise LayoutError(
            f"{where}: the transitions turn {math.degrees(g1.angle):.6g} + {math.degrees(g2.angle):.6g} degrees "
            f"but the deflection is only {math.degrees(deflection):.6g} degrees: the arc angle would be "
            f"{math.degrees(arc_angle):.6g} degrees; use shorter transitions, a larger radius, or a general "
            f"transition (no arc)"
        )
    if arc_angle <= 0:
        exit_key = "exit" if spec.exit is not spec.entry else "entry"
        raise LayoutError(
            f"{where}: the transitions turn {math.degrees(g1.angle):.6g} degrees (the {spec.entry.family} of "
            f"entry.length = {spec.entry.length:.6g} m) + {math.degrees(g2.angle):.6g} degrees (the "
            f"{spec.exit.family} of {exit_key}.length = {spec.exit.length:.6g} m) but the deflection is only "
            f"{math.degrees(deflection):.6g} degrees: the arc angle would be {math.degrees(arc_angle):.6g} degrees; "
            f"use shorter transitions (entry.length, exit.length), a larger radius, or a general transition (no arc)"
        )
    d1, d2 = r + g1.shift, r + g2.shift
    sin_i, cos_i = math.sin(deflection), math.cos(deflection)
    # With a positive arc angle the curve TS–ST turns one way by less than 180 degrees, so the
    # tangents at its ends meet ahead of TS and behind ST: both tangent lengths are positive.
    t1 = g1.centre_abscissa + (d2 - d1 * cos_i) / sin_i
    t2 = g2.centre_abscissa + (d1 - d2 * cos_i) / sin_i

    def build():
        ts = pi_xy - t1 * u_in
        st = pi_xy + t2 * u_out
        ends = designs.setdefault(_ENDS, {})
        if isinstance(spec.entry, TransitionSpec):
            p_in = Placement(float(ts[0]), float(ts[1]), _bearing(u_in) + _start_angle(designs, entry))
            first = sharing_ends(Transition(PlacedCurve(entry, p_in, "entry transition"), False), ends)
        else:
            first = _placed_entry(entry, ts, u_in)
        if isinstance(spec.exit, TransitionSpec):
            p_out = Placement(float(st[0]), float(st[1]), _bearing(-u_out) + _start_angle(designs, exit_))
            last = sharing_ends(Transition(PlacedCurve(exit_, p_out, "exit transition"), True), ends)
        else:
            last = _placed_exit(exit_, st, u_out)
        arc = CircularArc(first.end_point, first.end_direction, turn / r, r * arc_angle)
        (o0, o1), (o3, o2) = _orders(spec.entry), _orders(spec.exit)
        return [
            Piece(first, "transition", turn * r, "TS", "SC", (o0, o1), ()),
            Piece(arc, "arc", turn * r, "SC", "CS", (o1, o2), ()),
            Piece(last, "transition", turn * r, "CS", "ST", (o2, o3), ()),
        ]

    ends = ((entry, False),) * isinstance(spec.entry, TransitionSpec) + ((exit_, True),) * isinstance(spec.exit,
                                                                                                     TransitionSpec)
    return Plan(t1, t2, build, f"use a smaller radius than {r:g} m or shorter transitions", None, 0.0, ends)


def _general_conditions(theta0: float, theta_n: float) -> tuple[dict, dict]:
    """The :class:`~easement.conditions.EndCondition` keywords of a general transition's ends (case e, chord frame)."""
    return {"angle": math.degrees(theta0)}, {"y": 0.0, "angle": math.degrees(theta_n)}


def _general_curve(form: str, delta: float, theta0: float, theta_n: float) -> TransitionCurve:
    return preset_curve("e", form, delta, *_general_conditions(theta0, theta_n))


def _unit_angles(turn: int, deflection: float) -> tuple[float, float]:
    """θ0, θn of the symmetric general transition in its chord frame: −σI/2, σI/2."""
    return -turn * 0.5 * deflection, turn * 0.5 * deflection


def _unit_peak(spec: GeneralTransitionSpec, turn: int, deflection: float) -> float:
    """max|κ| (1/m) of the symmetric general transition of ``spec`` over a chord of Δ = 1 m."""
    unit = _general_curve(spec.form, 1.0, *_unit_angles(turn, deflection))
    return abs(unit.max_abs_curvature()[1])


class _General(NamedTuple):
    """A general transition's curve and its analysis, found before the plans (:func:`_general_prefill`)."""

    peak: float  # max|κ| of the unit curve (1/m), for a min_radius spec; else 0
    curve: TransitionCurve
    analysis: object  # transition.CurveAnalysis of ``curve``


def _general_frame(spec: GeneralTransitionSpec, where, u_in, u_out, turn, deflection, peak):
    """``(t1, t2, hint, scalable, value, chord, θ0, θn, Δ)`` of a general transition; ``peak``: :func:`_unit_peak`."""
    if spec.min_radius is not None:
        # Symmetric: in the chord frame θ0 = −σI/2, θn = σI/2, and the curve is homothetic in Δ
        # (every ordinate is proportional to Δ), so its curvature is κ̂/Δ with κ̂ that of Δ = 1 m.
        delta = spec.min_radius * peak
        t1 = t2 = delta / (2.0 * math.cos(0.5 * deflection))
        hint, scalable, value = f"use a smaller min_radius than {spec.min_radius:g} m", "min_radius", spec.min_radius
    else:
        t1, t2 = spec.t1, spec.t2
        hint, scalable, value = "use shorter tangent lengths t1, t2", None, 0.0
    chord = t1 * u_in + t2 * u_out
    psi = _angle(chord)
    theta0 = _wrap(_angle(u_in) - psi)
    theta_n = _wrap(_angle(u_out) - psi)
    for name, angle in (("TS", theta0), ("ST", theta_n)):
        if not abs(angle) < 0.5 * math.pi:
            raise LayoutError(
                f"{where}: with t1 = {t1:.6g} m and t2 = {t2:.6g} m the tangent at {name} makes "
                f"{math.degrees(abs(angle)):.6g} degrees with the chord TS-ST; a transition y(x) over the chord "
                f"needs both angles below 90 degrees: make t1 and t2 more alike"
            )
    delta = math.hypot(chord[0], chord[1])
    return t1, t2, hint, scalable, value, chord, theta0, theta_n, delta


def plan_general(spec: GeneralTransitionSpec, where, pi_xy, u_in, u_out, turn, deflection,
                  designs: dict | None = None, pre: _General | None = None) -> Plan:
    """The :class:`Plan` of Kobryń's general transition (case e) at a PI: its tangent lengths and its one piece.

    Parameters
    ----------
    spec : GeneralTransitionSpec
        Its tangent lengths ``t1``, ``t2`` or its ``min_radius`` (then t1 = t2), and its form.
    where : str
        The PI, for messages (``"pi[2] (E ..., N ...)"``).
    pi_xy, u_in, u_out : array (2,)
        The PI (m, map coordinates) and the unit directions of the back and forward tangents.
    turn : int
        +1 for a left turn, -1 for a right turn.
    deflection : float
        The deflection angle, radians, > 0.
    designs : dict, optional
        The layout's memo of designed curves and their ends (one is made if not given).
    pre : optional
        The PI's curve designed and analysed beforehand, in a batch (``_general_prefill``).

    The element-wise layout (:func:`easement.alignment.chain.chain`) lays its
    case-e transitions out here too, so both give the same curve.
    """
    designs = {} if designs is None else designs
    if pre is not None:
        peak = pre.peak
    else:
        peak = _unit_peak(spec, turn, deflection) if spec.min_radius is not None else 0.0
    t1, t2, hint, scalable, value, chord, theta0, theta_n, delta = _general_frame(spec, where, u_in, u_out, turn,
                                                                                  deflection, peak)
    curve = pre.curve if pre is not None else _general_curve(spec.form, delta, theta0, theta_n)

    def build():
        ts = pi_xy - t1 * u_in
        placed = PlacedCurve(curve, Placement(float(ts[0]), float(ts[1]), _bearing(chord)), "general transition")
        element = sharing_ends(Transition(placed, False), designs.setdefault(_ENDS, {}))
        if pre is not None:
            extrema, inflections, (_, peak) = pre.analysis.extrema, pre.analysis.inflections, \
                pre.analysis.max_abs_curvature
        else:
            extrema, inflections = [e.x for e in curve.curvature_extrema()], curve.inflections()
            peak = curve.max_abs_curvature()[1]
        extra = [("E", float(curve.station(x))) for x in extrema]
        extra += [("I", float(curve.station(x))) for x in inflections]
        extra.sort(key=lambda item: item[1])
        return [Piece(element, "transition", 1.0 / peak, "TS", "ST", (CONTINUITY["e"],) * 2, tuple(extra))]

    return Plan(t1, t2, build, hint, scalable, value, ((curve, False),))


def _general_prefill(pis, legs, atol: float) -> dict:
    """``{i: _General}`` for every PI ``i`` with a general transition: designed and analysed in batches.

    The unit curves of the ``min_radius`` specs, then every curve, are
    designed by :func:`~easement.alignment.transition.preset_curves` and
    analysed by :func:`~easement.alignment.transition.analyse_curves`, per
    form, bit for bit the curves and figures that :func:`plan_general`
    finds PI by PI.  Anything the plans would refuse (a deflection of 0 or
    180 degrees, a tangent angle past 90 degrees, a refused design) gives
    ``{}``: the plans, PI by PI, then raise the first error, in PI order.
    """
    general = [(i, pi.curve) for i, pi in enumerate(pis) if isinstance(pi.curve, GeneralTransitionSpec)]
    if not general:
        return {}
    turns = {}
    for i, _ in general:
        signed = _signed_deflection(legs[i], legs[i + 1])
        if not atol < abs(signed) < math.pi - atol:
            return {}
        turns[i] = (1 if signed > 0 else -1, abs(signed))
    peaks = {i: 0.0 for i, _ in general}
    units = _by_form([(i, spec.form, (1.0, *_general_conditions(*_unit_angles(*turns[i])))) for i, spec in general
                      if spec.min_radius is not None])
    if units is None:
        return {}
    for i, curve, found in units:
        peaks[i] = abs(found.max_abs_curvature[1])
    rows = []
    for i, spec in general:
        try:
            _, _, _, _, _, _, theta0, theta_n, delta = _general_frame(spec, "", legs[i], legs[i + 1], *turns[i],
                                                                      peaks[i])
        except EasementError:
            return {}
        rows.append((i, spec.form, (delta, *_general_conditions(theta0, theta_n))))
    curves = _by_form(rows)
    if curves is None:
        return {}
    return {i: _General(peaks[i], curve, found) for i, curve, found in curves}


def _by_form(rows) -> list | None:
    """``[(i, curve, analysis)]`` of the case e curves of ``rows`` = ``[(i, form, (Δ, start, end))]``, or ``None``
    if a design is refused (:func:`~easement.alignment.transition.preset_curves` per form)."""
    out = []
    for form in sorted({form for _, form, _ in rows}):
        mine = [(i, row) for i, f, row in rows if f == form]
        curves = preset_curves("e", form, [row for _, row in mine])
        if curves is None:
            return None
        out += [(i, curve, found) for (i, _), curve, found in zip(mine, curves, analyse_curves(curves))]
    return out


def _as_pi(i: int, item) -> PI:
    if isinstance(item, PI):
        pi = item
    else:
        try:
            e, n, curve = item
        except (TypeError, ValueError):
            raise EasementError(
                f"pi[{i}] = {item!r} must be a PI(easting, northing, curve) or an (easting, northing, curve) triple",
                field=f"pi[{i}]"
            ) from None
        pi = PI(e, n, curve)
    e = finite(f"pi[{i}].easting", pi.easting, "m")
    n = finite(f"pi[{i}].northing", pi.northing, "m")
    if not isinstance(pi.curve, (ArcSpec, TransitionArcTransitionSpec, GeneralTransitionSpec)):
        raise EasementError(
            f"pi[{i}].curve is a {type(pi.curve).__name__}; give an ArcSpec, a TransitionArcTransitionSpec "
            f"or a GeneralTransitionSpec", field=f"pi[{i}]"
        )
    return PI(e, n, pi.curve)


def as_point(name: str, value) -> np.ndarray:
    """``value``, an (easting, northing) pair of finite numbers in m, as an array ``(2,)``.

    >>> as_point("start", (1000, 2000.5)).tolist()
    [1000.0, 2000.5]
    >>> as_point("end", 5)
    Traceback (most recent call last):
    ...
    easement.errors.EasementError: end = 5 must be an (easting, northing) pair in m
    """
    try:
        e, n = value
    except (TypeError, ValueError):
        raise EasementError(f"{name} = {value!r} must be an (easting, northing) pair in m", field=name) from None
    return np.array([finite(f"{name} easting", e, "m", field=f"{name}.easting"),
                     finite(f"{name} northing", n, "m", field=f"{name}.northing")])


def _largest(plan: Plan, available: float, t: float) -> str:
    if plan.scalable is None or t <= 0:
        return ""
    return f" (the largest {plan.scalable} that fits is {plan.scale_value * available / t:.6g} m)"


def lay_out(start, pis, end, start_station: float = 0.0, *, tolerance: float = 1e-9,
            angle_tolerance: float = 1e-10, shape_tolerance: float = 1e-9) -> dict:
    """The layout of :meth:`HorizontalAlignment.from_pis <easement.alignment.horizontal.HorizontalAlignment.from_pis>`.

    Same parameters, same errors; see there.  Returns the fields of the
    :class:`~easement.alignment.horizontal.HorizontalAlignment`, by name:
    ``geometry`` (the elements in the direction of travel), ``start_station``
    (m), ``start`` and ``end`` (read-only ``(2,)``, m), the validated ``pis``,
    and the ``elements``, ``joints`` and ``key_points`` tables.
    """
    tol = positive("tolerance", tolerance, "m")
    atol = positive("angle_tolerance", angle_tolerance, "rad")
    stol = finite("shape_tolerance", shape_tolerance, "(dimensionless C)")
    p0 = as_point("start", start)
    p1 = as_point("end", end)
    try:
        items = list(pis)
    except TypeError:
        raise EasementError(f"pis = {pis!r} must be a sequence of PIs", field="pi") from None
    pis = tuple(_as_pi(i, item) for i, item in enumerate(items))
    points = [p0] + [np.array([pi.easting, pi.northing]) for pi in pis] + [p1]
    names = ["the start point"] + [_where(i, pi) for i, pi in enumerate(pis)] + ["the end point"]
    fields = ["start"] + [f"pi[{i}]" for i in range(len(pis))] + ["end"]  # the same points, as spec paths

    legs, lengths = _legs(points, names, fields, tol)
    plans, designs = [], {}
    general = _general_prefill(pis, legs, atol)
    for i, pi in enumerate(pis):
        plans.append(_plan(pi.curve, names[i + 1], fields[i + 1], points[i + 1], legs[i], legs[i + 1], atol, stol,
                           designs, general.get(i)))
    runs = _runs(lengths, plans, pis, names, fields, tol)
    # The ends of every polynomial transition in its frame, in one evaluation per group of curves.
    share_ends(designs.setdefault(_ENDS, {}), [pair for plan in plans for pair in plan[0].ends])

    # Assemble the pieces in the direction of travel.
    pieces: list[tuple[Piece, int | None]] = []
    for j, run in enumerate(runs):
        if run > tol:
            t_out = plans[j - 1][0].t_out if j >= 1 else 0.0
            line = Line(points[j] + t_out * legs[j], _angle(legs[j]), run)
            pieces.append((Piece(line, "line", math.inf, "", "", (CONTINUITY["line"],) * 2, ()), None))
        if j < len(plans):
            pieces += [(piece, j) for piece in plans[j][0].build()]
    return assemble(pieces, p0, p1, pis, start_station)


def _legs(points, names, fields, tol: float) -> tuple[list, list]:
    """The unit vectors and lengths of the tangents between consecutive points; coincident points are an error."""
    legs, lengths = [], []
    for j in range(len(points) - 1):
        v = points[j + 1] - points[j]
        length = math.hypot(v[0], v[1])
        if length <= tol:
            raise LayoutError(
                f"{names[j]} and {names[j + 1]} coincide ({length:.3g} m apart); consecutive points must be "
                f"more than {tol:g} m apart", field=fields[j + 1] if j == 0 else fields[j]
            )
        legs.append(v / length)
        lengths.append(length)
    return legs, lengths


def _signed_deflection(u_in, u_out) -> float:
    """The angle (rad, in (−π, π], positive turning left) from the tangent ``u_in`` to ``u_out``."""
    cross = u_in[0] * u_out[1] - u_in[1] * u_out[0]
    dot = u_in[0] * u_out[0] + u_in[1] * u_out[1]
    return math.atan2(cross, dot)


def _plan(spec, where: str, field: str, xy, u_in, u_out, atol: float, stol: float, designs: dict,
          general: _General | None = None):
    """``(plan, turn, deflection)`` of the curve ``spec`` at the PI ``xy`` between the tangents ``u_in``, ``u_out``.

    ``general``: the curve of a general transition and its analysis, if :func:`_general_prefill` found them.
    """
    signed = _signed_deflection(u_in, u_out)
    deflection = abs(signed)
    if deflection <= atol:
        raise LayoutError(
            f"{where}: the deflection is 0 degrees (the tangents are in line); leave out this PI or move it",
            field=field
        )
    if math.pi - deflection <= atol:
        raise LayoutError(
            f"{where}: the deflection is 180 degrees (the route turns back on itself); a curve needs a "
            f"deflection strictly between 0 and 180 degrees", field=field
        )
    turn = 1 if signed > 0 else -1
    try:  # the plans name the key of the curve at fault (entry.shape), or none: the PI's
        if isinstance(spec, ArcSpec):
            plan = _plan_arc(spec, where, xy, u_in, u_out, turn, deflection)
        elif isinstance(spec, TransitionArcTransitionSpec):
            plan = _plan_tat(spec, where, xy, u_in, u_out, turn, deflection, stol, designs)
        else:
            plan = plan_general(spec, where, xy, u_in, u_out, turn, deflection, designs, general)
    except EasementError as error:
        raise error.at(field) from None
    return plan, turn, deflection


def _runs(lengths, plans, pis, names, fields, tol: float) -> list:
    """The length of straight line left on each tangent once the curves take their tangent lengths (m).

    A curve that does not fit is an error naming the PI and the key to change.
    """
    runs = []
    for j, length in enumerate(lengths):
        before = plans[j - 1][0] if j >= 1 else None
        after = plans[j][0] if j < len(plans) else None
        t_out = before.t_out if before else 0.0
        t_in = after.t_in if after else 0.0
        run = length - t_out - t_in
        if run < -tol:
            if before and after:
                raise LayoutError(
                    f"{names[j]} and {names[j + 1]}: the curves overlap: tangent lengths {t_out:.6g} m + "
                    f"{t_in:.6g} m = {t_out + t_in:.6g} m exceed the {length:.6g} m between the PIs; "
                    f"{before.hint} at pi[{j - 1}] or {after.hint} at pi[{j}]", field=fields[j]
                )
            # Only one PI on this leg: the first (from the start point) or the last (to the end point).
            plan, t, side = (after, t_in, "start point") if after else (before, t_out, "end point")
            i = j if after else j - 1
            kind = "radius" if isinstance(pis[i].curve, ArcSpec) else "curve"
            # The key to change: the radius (min_radius), else the tangent length on this side (t1 or t2).
            key = plan.scalable or ("radius" if not isinstance(pis[i].curve, GeneralTransitionSpec)
                                    else "t1" if after else "t2")
            raise LayoutError(
                f"{names[i + 1]}: the {kind} is too large for the deflection "
                f"{math.degrees(plans[i][2]):.6g} degrees: its tangent length {t:.6g} m exceeds the "
                f"{length:.6g} m to the {side}; {plan.hint}{_largest(plan, length, t)}",
                field=f"{fields[i + 1]}.{key}"
            )
        runs.append(run)
    return runs


def assemble(pieces, p0, p1, pis, start_station) -> dict:
    """The fields of a horizontal alignment from its pieces in the direction of travel.

    Parameters
    ----------
    pieces : list of (Piece, int or None)
        Each element with the index of its PI (None on a tangent or where there is no PI).
    p0, p1 : array (2,)
        The start and end points, m.
    pis : sequence of PI
        The PIs (empty for a layout by elements).
    start_station : float
        The station of ``p0``, m (finite).

    Returns
    -------
    dict
        ``geometry``, ``start_station``, ``start``, ``end``, ``pis``,
        ``elements`` (:class:`AlignmentElement`), ``joints`` (:class:`Joint`:
        gap, kink and jumps where each two elements meet) and ``key_points``
        (:class:`KeyPoint`, POB to POE): what
        :class:`~easement.alignment.horizontal.HorizontalAlignment` keeps,
        for the layout from PIs (:func:`lay_out`) and by elements alike.
    """
    start_station = finite("start_station", start_station, "m")
    geometry = tuple(piece.geometry for piece, _ in pieces)
    stations = start_station + np.concatenate([[0.0], np.cumsum([g.length for g in geometry])])
    n = len(pieces)
    labels = []
    for k, (piece, _) in enumerate(pieces):
        start_label = piece.start_label or (pieces[k - 1][0].end_label if k else "POB")
        end_label = piece.end_label or (pieces[k + 1][0].start_label if k + 1 < n else "POE")
        labels.append((start_label, end_label))
    at = stations.tolist()  # the same doubles, as floats
    elements = tuple(
        AlignmentElement(k, piece.kind, at[k], at[k + 1], piece.geometry.length,
                         float(piece.radius), pi, labels[k][0], labels[k][1], piece.geometry)
        for k, (piece, pi) in enumerate(pieces)
    )
    # The gaps at every joint in one call (elementwise: each the hypot of its own two differences).
    if n > 1:
        step = np.array([g.start_point for g in geometry[1:]]) - np.array([g.end_point for g in geometry[:-1]])
        gaps = np.hypot(step[:, 0], step[:, 1]).tolist()
    joints = []
    for k in range(n - 1):
        a, b = pieces[k][0], pieces[k + 1][0]
        ga, gb = a.geometry, b.geometry
        # "TS" after a line; "ST/TS" where two curves meet without a tangent between them.
        label = "/".join(dict.fromkeys([labels[k][1], labels[k + 1][0]]))
        joints.append(Joint(
            k, at[k + 1], label, f"G{min(a.orders[1], b.orders[0])}", gaps[k],
            _wrap(gb.start_direction - ga.end_direction),
            gb.start_curvature - ga.end_curvature,
            gb.start_curvature_rate - ga.end_curvature_rate,
        ))
    key = [KeyPoint("POB", at[0], readonly(geometry[0].start_point), None)]
    for k, (piece, pi) in enumerate(pieces):
        if piece.kind == "line":
            continue
        g = piece.geometry
        if not key or key[-1].label != piece.start_label or key[-1].pi != pi:
            key.append(KeyPoint(piece.start_label, at[k], readonly(g.start_point), pi))
        for label, s in piece.extra:
            key.append(KeyPoint(label, float(stations[k] + s), readonly(g.point(s)), pi))
        key.append(KeyPoint(piece.end_label, at[k + 1], readonly(g.end_point), pi))
    key.append(KeyPoint("POE", at[-1], readonly(geometry[-1].end_point), None))
    return {"geometry": geometry, "start_station": start_station, "start": readonly(p0), "end": readonly(p1),
            "pis": tuple(pis), "elements": elements, "joints": tuple(joints), "key_points": tuple(key)}
