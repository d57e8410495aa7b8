"""Synthetic surveys of known alignments: irregular stations, Gaussian noise across the route, a few gross outliers."""

import numpy as np

from easement.alignment import HorizontalAlignment
from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment


def curve(family="clothoid", radius=600.0, transition=120.0, arc=250.0, tangent=300.0, bearing=70.0, turn=1):
    """Line, transition, arc, transition, line."""
    r = turn * radius
    return HorizontalAlignment.from_elements((431000.0, 5402000.0), bearing, [
        LineSegment(tangent), TransitionSegment(family, transition, end_radius=r), ArcSegment(r, arc),
        TransitionSegment(family, transition, start_radius=r), LineSegment(tangent)])


def random_route(rng, family="clothoid", curves=3):
    """Line, then ``curves`` transition-arc-transition curves (radii 150 m-5 km, transitions 30-300 m), lines between."""
    segments = [LineSegment(float(rng.uniform(200, 500)))]
    for _ in range(curves):
        radius = float(np.exp(rng.uniform(np.log(150.0), np.log(5000.0)))) * rng.choice([-1, 1])
        length = float(rng.uniform(30.0, 300.0))
        arc = float(rng.uniform(100.0, 400.0))
        segments += [TransitionSegment(family, length, end_radius=radius), ArcSegment(radius, arc),
                     TransitionSegment(family, length, start_radius=radius), LineSegment(float(rng.uniform(200, 500)))]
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
