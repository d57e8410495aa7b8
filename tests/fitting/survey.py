"""Synthetic surveys of known alignments: irregular stations, Gaussian noise across the route, a few gross outliers.

``family`` is a fit's family name (:data:`easement.fitting.model.FIT_FAMILIES`): a curvature law, or a graph
family, whose transitions are the :class:`TransitionSegment` of :data:`~easement.fitting.model.GRAPH_FAMILIES`
(``"polynomial-d"``: ``family="polynomial", case="d", form="bezier"``; ``"polynomial-d-bspline"``: ``form="bspline"``).
"""

import numpy as np

from easement.alignment import HorizontalAlignment
from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.fitting.model import GRAPH_FAMILIES


def transition(family, length, start_radius=np.inf, end_radius=np.inf):
    """The :class:`TransitionSegment` of the fit family ``family``."""
    graph = GRAPH_FAMILIES.get(family)
    name, options = (family, {}) if graph is None else (graph.family, graph.options)
    return TransitionSegment(name, length, start_radius=start_radius, end_radius=end_radius, **options)


def curve(family="clothoid", radius=600.0, transition=120.0, arc=250.0, tangent=300.0, bearing=70.0, turn=1):
    """Line, transition, arc, transition, line."""
    r = turn * radius
    return HorizontalAlignment.from_elements((431000.0, 5402000.0), bearing, [
        LineSegment(tangent), _transition(family, transition, end_radius=r), ArcSegment(r, arc),
        _transition(family, transition, start_radius=r), LineSegment(tangent)])


_transition = transition


def reverse_curve(family="clothoid", radii=(500.0, -700.0), transitions=(100.0, 120.0), arcs=(200.0, 180.0),
                  tangent=250.0, bearing=20.0):
    """Line, transition, arc, two transitions meeting at κ = 0 (no line between: an S), arc, transition, line."""
    (r1, r2), (t1, t2), (a1, a2) = radii, transitions, arcs
    return HorizontalAlignment.from_elements((431000.0, 5402000.0), bearing, [
        LineSegment(tangent), _transition(family, t1, end_radius=r1), ArcSegment(r1, a1),
        _transition(family, t1, start_radius=r1), _transition(family, t2, end_radius=r2), ArcSegment(r2, a2),
        _transition(family, t2, start_radius=r2), LineSegment(tangent)])


def random_route(rng, family="clothoid", curves=3):
    """Line, then ``curves`` transition-arc-transition curves (radii 150 m-5 km, transitions 30-300 m), lines between."""
    segments = [LineSegment(float(rng.uniform(200, 500)))]
    for _ in range(curves):
        radius = float(np.exp(rng.uniform(np.log(150.0), np.log(5000.0)))) * rng.choice([-1, 1])
        length = float(rng.uniform(30.0, 300.0))
        arc = float(rng.uniform(100.0, 400.0))
        segments += [_transition(family, length, end_radius=radius), ArcSegment(radius, arc),
                     _transition(family, length, start_radius=radius), LineSegment(float(rng.uniform(200, 500)))]
    return HorizontalAlignment.from_elements((500000.0, 4000000.0), float(rng.uniform(0, 360)), segments)


def survey(alignment, rng, spacing=0.5, noise=0.01, outliers=0, jitter=0.8):
    """``(points, stations)``: irregular stations about ``spacing`` apart, noise ``noise`` m across the route."""
    count = int(alignment.length / spacing)
    steps = spacing * (1.0 + jitter * rng.uniform(-1, 1, count))
    stations = np.concatenate([[0.0], np.cumsum(steps)])
    stations = stations[stations <= alignment.length]
    points = alignment.point(stations)
    direction = np.radians(90.0 - alignment.bearing(stations))
    normal = np.column_stack([-np.sin(direction), np.cos(direction)])
    points = points + normal * rng.normal(0.0, noise, len(stations))[:, None]
    if outliers:
        where = rng.choice(np.arange(10, len(points) - 10), outliers, replace=False)
        points[where] += normal[where] * rng.choice([-1, 1], outliers)[:, None] * rng.uniform(1.0, 5.0, outliers)[:, None]
    return points, stations
