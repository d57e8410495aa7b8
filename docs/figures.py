r"""Draw the README's figures from real easement designs: ``python docs/figures.py [OUT_DIR]``.

Writes two PNG files (default folder ``docs/figures/``), each drawn from curves
that easement designs here through its public API:

``transition.png``
    The tutorial's curve (``examples/tutorial.toml``: a 45° left-hand bend, an
    arc of R = 500 m between two 80 m transitions of the paper's case a, at
    100 km/h) in plan with its curvature comb, and below it the curvature
    diagram κ (1/m) over the station (m): 0 on the tangents, rising through
    the entry transition to 1/R on the arc and back to 0 through the exit.
``conventions.png``
    The sign conventions.  Top: a reverse curve of the paper's case c (G2
    at both ends: Δ = 500 m, θ0 = 50°, R0 = −500 m, yn = 0, θn = −20°,
    Rn = 300 m) in its local frame — x along the chord from the start to
    x = Δ, y up, the tangent angle θ counter-clockwise from +x (θn < 0 is
    clockwise), κ < 0 (R < 0) where the graph is concave and turns right,
    κ > 0 (R > 0) where it is convex and turns left, the inflection between,
    with the curvature comb.  Bottom: the same curve placed on the map with
    a spec's ``[place]`` (easting, northing of the start, bearing β of local
    +x clockwise from grid north), its stations (arc length from the start)
    and the sign of an offset (left positive).

Needs matplotlib (``pip install -e '.[plot]'``).  Each file is written to a
hidden temporary name and renamed, so a failed run leaves no half-written
figure.  The figures are small (< 150 kB each) so that they can be committed;
``tests/test_readme.py`` checks the curvature, comb and labels they draw and
that every image the README links exists.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
if (ROOT / "src").is_dir():
    sys.path.insert(0, str(ROOT / "src"))

from easement import EndCondition, design, preset  # noqa: E402
from easement.alignment import format_station, load_alignment_spec  # noqa: E402
from easement.placement import Placement  # noqa: E402

__all__ = ["TUTORIAL", "transition_figure", "conventions_figure", "reverse_curve", "main"]

#: The tutorial's alignment spec, drawn by :func:`transition_figure`.
TUTORIAL = ROOT / "examples" / "tutorial.toml"

#: Dots per inch of the PNG files.
DPI = 100

#: Where :func:`conventions_figure` places the reverse curve: start (E, N) in m and bearing of local +x in degrees.
PLACE = Placement(easting=5000.0, northing=3000.0, bearing=70.0)

#: Station (m from the start) where :func:`conventions_figure` shows the sign of an offset.
OFFSET_STATION = 250.0

_COLOURS = {"line": "0.35", "transition": "tab:blue", "arc": "tab:red"}


def _figure(width_in: float, height_in: float):
    from matplotlib.figure import Figure

    return Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")


def reverse_curve():
    """The curve of the conventions figure: a reverse curve of the paper's case c, as a Bézier quintic.

    Returns
    -------
    TransitionCurve
        Δ = 500 m; start y0 = 0 m, θ0 = 50°, R0 = −500 m (turning right);
        end yn = 0 m (so x runs along the chord), θn = −20°, Rn = 300 m
        (turning left).
    """
    return design(preset("c", 500.0, EndCondition.make(angle=50.0, radius=-500.0),
                         EndCondition.make(y=0.0, angle=-20.0, radius=300.0)), "bezier")


def transition_figure(spec_path=TUTORIAL, *, comb_length_m: float = 60.0, step_m: float = 1.0):
    """The plan of an alignment's first curve with its curvature comb, over its curvature diagram.

    Parameters
    ----------
    spec_path : path
        An alignment spec with at least one PI (default: the tutorial's).
    comb_length_m : float
        Length in m of the comb's longest tooth (drawn on the outside of the bend).
    step_m : float
        Station step in m of the sampled plan, comb and diagram.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the plan (easting, northing in m, equal scale) and κ (1/m) over
        the station (m), both from the route's own ``point`` and ``curvature``.
    """
    route = load_alignment_spec(spec_path).route()
    h = route.horizontal
    keys = [k for k in h.key_points if k.pi == 0]
    first, last = keys[0].station, keys[-1].station
    margin = 0.35 * (last - first)
    lo, hi = max(h.start_station, first - margin), min(h.end_station, last + margin)
    kmax = 1.0 / min(abs(e.radius) for e in h.elements)  # the arc's curvature, 1/m
    scale = comb_length_m / kmax  # m of tooth per 1/m of curvature

    figure = _figure(8.0, 6.4)
    plan, diagram = figure.subplots(2, 1, height_ratios=[1.6, 1.0])
    seen: set[str] = set()
    for element in h.elements:
        a, b = max(lo, element.start_station), min(hi, element.end_station)
        if b <= a:
            continue
        s = np.linspace(a, b, max(2, int((b - a) / step_m) + 1))
        p = h.point(s)
        colour = _COLOURS[element.kind]
        label = {"line": "tangent", "transition": "transition (case a, Bézier quartic)", "arc": "circular arc"}
        plan.plot(p[:, 0], p[:, 1], color=colour, lw=2.2, label=label[element.kind] if element.kind not in seen else None)
        seen.add(element.kind)
        k = h.curvature(s)
        diagram.plot(s, k, color=colour, lw=2.0)
        if element.kind != "line":
            phi = h.direction(s)
            normal = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)  # left of the direction of travel
            tips = p - normal * (scale * k)[:, None]                  # outside of the bend
            every = max(1, int(4.0 / step_m))
            plan.plot(np.stack([p[::every, 0], tips[::every, 0]]), np.stack([p[::every, 1], tips[::every, 1]]),
                      color=colour, lw=0.5, alpha=0.55)
            plan.plot(tips[:, 0], tips[:, 1], color=colour, lw=0.8, alpha=0.8)
    for key in keys:
        point = h.point(key.station)
        plan.plot(*point, "ko", ms=4)
        plan.annotate(key.label, point, xytext=(6, 6), textcoords="offset points", fontsize=9)
        diagram.axvline(key.station, color="0.6", lw=0.7, ls=":")
        diagram.annotate(f"{key.label}\n{format_station(key.station)}", (key.station, 0.0),
                         xytext=(3, 4), textcoords="offset points", fontsize=7.5, color="0.25")
    pi = h.pis[0]
    plan.plot(pi.easting, pi.northing, "k^", ms=6)
    plan.annotate("PI", (pi.easting, pi.northing), xytext=(6, -12), textcoords="offset points", fontsize=9)
    plan.set_aspect("equal", adjustable="datalim")
    plan.set_xlabel("easting (m)")
    plan.set_ylabel("northing (m)")
    plan.ticklabel_format(useOffset=False, style="plain")
    plan.legend(loc="upper left", fontsize=8, frameon=False)
    plan.set_title(f"{h.elements[2].radius:.0f} m arc between two transitions, with the curvature comb "
                   f"(longest tooth {comb_length_m:.0f} m = 1/R)", fontsize=10)
    curvature = 1.0 / h.elements[2].radius
    diagram.axhline(curvature, color="tab:red", lw=0.6, ls="--")
    diagram.annotate(f"1/R = {curvature:.4f} 1/m", (lo, curvature), xytext=(4, -12), textcoords="offset points",
                     fontsize=8, color="tab:red")
    diagram.set_xlim(lo, hi)
    diagram.set_ylim(-0.12 * curvature, 1.25 * curvature)
    diagram.set_xlabel("station (m)")
    diagram.set_ylabel("curvature κ (1/m)")
    diagram.set_title("curvature diagram: 0 on the tangents, 1/R on the arc, continuous through the transitions", fontsize=10)
    return figure


def _arc(axes, centre, radius, start_deg, end_deg, **style):
    """Draw a circular arc between two angles in degrees counter-clockwise from +x (axes coordinates of data)."""
    t = np.radians(np.linspace(start_deg, end_deg, 60))
    axes.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), **style)


def conventions_figure():
    """The sign conventions, drawn on :func:`reverse_curve`.

    Returns
    -------
    matplotlib.figure.Figure
        Top: the local frame (x, y in m) with θ, the signed curvature and radius,
        the inflection and Δ.  Bottom: the curve placed with :data:`PLACE` in map
        coordinates (E, N in m) with the bearing, stations and offset sign.
    """
    curve = reverse_curve()
    delta = curve.delta
    x = np.linspace(0.0, delta, 401)
    y = curve.y(x)
    k = curve.curvature(x)
    (inflection,) = curve.inflections()

    figure = _figure(9.0, 7.8)
    local, plan = figure.subplots(2, 1, height_ratios=[1.0, 1.25])

    # ---- local frame
    scale = 45.0 / float(np.abs(k).max())  # the longest comb tooth is 45 m
    for mask, colour, text, where in ((x <= inflection, "tab:orange", "κ < 0, R < 0: concave,\nturns right (clockwise)",
                                       (20.0, 185.0)),
                                      (x >= inflection, "tab:green", "κ > 0, R > 0:\nconvex, turns left",
                                       (515.0, 95.0))):
        local.plot(x[mask], y[mask], color=colour, lw=2.4)
        base, tips = curve.comb(x[mask][::6], scale=scale)
        local.plot(np.stack([base[:, 0], tips[:, 0]]), np.stack([base[:, 1], tips[:, 1]]), color=colour, lw=0.6)
        local.text(*where, text, fontsize=8.5, color=colour)
    local.plot(inflection, curve.y(inflection), "ko", ms=4)
    local.annotate(f"inflection, κ = 0\n(x = {inflection:.1f} m)", (inflection, curve.y(inflection)),
                   xytext=(10, 4), textcoords="offset points", fontsize=8.5, ha="left")
    local.annotate("", (delta * 1.3, 0), (0, 0), arrowprops={"arrowstyle": "->", "lw": 1.2})
    local.annotate("", (0, 235.0), (0, 0), arrowprops={"arrowstyle": "->", "lw": 1.2})
    local.text(delta * 1.3, 8, "+x", ha="right", va="bottom", fontsize=10)
    local.text(10, 235.0, "+y", va="top", fontsize=10)
    local.annotate("", (delta, -75), (0, -75), arrowprops={"arrowstyle": "<->", "lw": 0.8, "color": "0.3"})
    local.plot([delta, delta], [-85, 0], color="0.6", lw=0.7, ls=":")
    local.text(delta / 2, -82, f"Δ = {delta:.0f} m along the chord (y0 = yn = 0)", ha="center", va="top",
               fontsize=8.5)
    theta0 = float(curve.angle(0.0))
    local.plot([0, 120 * math.cos(math.radians(theta0))], [0, 120 * math.sin(math.radians(theta0))],
               color="0.3", lw=0.8, ls="--")
    _arc(local, (0, 0), 70, 0, theta0, color="0.2", lw=1.0)
    local.text(80, 6, f"θ0 = {theta0:.0f}° (tangent angle,\ncounter-clockwise from +x)", fontsize=8)
    thetan = float(curve.angle(delta))
    end = (delta, float(y[-1]))
    local.plot([end[0], end[0] + 110 * math.cos(math.radians(thetan))],
               [end[1], end[1] + 110 * math.sin(math.radians(thetan))], color="0.3", lw=0.8, ls="--")
    _arc(local, end, 80, thetan, 0, color="0.2", lw=1.0)
    local.text(end[0] + 88, end[1] - 22, f"θn = {thetan:.0f}°\n(clockwise)", fontsize=8, va="top")
    local.set_aspect("equal")
    local.set_xlim(-30, delta * 1.34)
    local.set_ylim(-110, 250)
    local.set_xlabel("x (m)")
    local.set_ylabel("y (m)")
    local.set_title(f"local frame: the graph y(x) (case c, Bézier degree {curve.degree})", fontsize=10)

    # ---- map
    p = PLACE.to_map(np.stack([x, y], axis=-1))
    plan.plot(p[:, 0], p[:, 1], color="tab:blue", lw=2.4)
    axes = PLACE.axes
    origin = np.array([PLACE.easting, PLACE.northing])
    for vector, label in ((axes[0], "local +x"), (axes[1], "local +y")):
        tip = origin + 150.0 * vector
        plan.annotate("", tip, origin, arrowprops={"arrowstyle": "->", "lw": 1.2})
        plan.text(*(tip + 30.0 * vector), label, fontsize=8.5, ha="center", va="center")
    north = origin + np.array([0.0, 230.0])
    plan.annotate("", north, origin, arrowprops={"arrowstyle": "->", "lw": 1.0, "color": "0.4"})
    plan.text(north[0], north[1] + 10, "grid north", ha="center", fontsize=8.5, color="0.3")
    _arc(plan, origin, 110, 90, 90 - PLACE.bearing, color="0.2", lw=1.0)
    middle = math.radians(PLACE.bearing / 2)
    plan.text(*(origin + 122.0 * np.array([math.sin(middle), math.cos(middle)])), f"β = {PLACE.bearing:.0f}°",
              fontsize=8.5)
    plan.text(0.98, 0.04, "β: the bearing of local +x, clockwise from grid north\n"
              "local +y: 90° counter-clockwise from +x", transform=plan.transAxes, ha="right", va="bottom",
              fontsize=8.5)
    plan.plot(*origin, "ko", ms=4)
    plan.annotate(f"start: easting {PLACE.easting:.0f}, northing {PLACE.northing:.0f}", origin, xytext=(10, -4),
                  textcoords="offset points", fontsize=8, va="top")
    length = float(curve.length())
    for station in np.arange(100.0, length, 100.0):
        xs = float(curve.x_at_station(station))
        point = PLACE.to_map(curve.point(xs))
        across = _left(PLACE.bearing - float(curve.angle(xs)))
        plan.plot(*np.stack([point - 12.0 * across, point + 12.0 * across]).T, color="k", lw=1.2)
        plan.annotate(format_station(station), point - 14.0 * across, fontsize=7.5, ha="left", va="top")
    xs = float(curve.x_at_station(OFFSET_STATION))
    foot = PLACE.to_map(curve.point(xs))
    left = _left(PLACE.bearing - float(curve.angle(xs)))   # the local angle is counter-clockwise, bearings clockwise
    for sign, text in ((1.0, "offset > 0 (left)"), (-1.0, "offset < 0 (right)")):
        tip = foot + sign * 75.0 * left
        plan.annotate("", tip, foot, arrowprops={"arrowstyle": "->", "lw": 1.0, "color": "tab:purple"})
        plan.text(*(tip + sign * 12.0 * left), text, fontsize=8, color="tab:purple",
                  ha="right" if sign > 0 else "left", va="center")
    stop = PLACE.to_map(curve.point(delta))
    plan.annotate(f"end: station = arc length\n= {format_station(length)}", stop, xytext=(8, -10),
                  textcoords="offset points", fontsize=8, va="top")
    every = np.concatenate([p, [origin + 230.0 * np.array([0.0, 1.0]), origin + 180.0 * axes[1]]])
    (e0, n0), (e1, n1) = every.min(axis=0), every.max(axis=0)
    plan.set_xlim(e0 - 120.0, e1 + 160.0)
    plan.set_ylim(n0 - 60.0, n1 + 90.0)
    plan.set_aspect("equal", adjustable="box")
    plan.ticklabel_format(useOffset=False, style="plain")
    plan.set_xlabel("easting (m)")
    plan.set_ylabel("northing (m)")
    plan.set_title("on the map: [place] easting, northing, bearing", fontsize=10)
    return figure


def _left(bearing_deg: float) -> np.ndarray:
    """Unit (E, N) vector 90° to the left of the direction of travel at a bearing in degrees clockwise from north."""
    b = math.radians(bearing_deg)
    return np.array([-math.cos(b), math.sin(b)])


def main(argv=None) -> int:
    """Write ``transition.png`` and ``conventions.png`` to ``argv[0]`` (default ``docs/figures``); return 0."""
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else HERE / "figures"
    out.mkdir(parents=True, exist_ok=True)
    for name, make in (("transition.png", transition_figure), ("conventions.png", conventions_figure)):
        target = out / name
        partial = target.with_name(f".{target.stem}.part.png")  # then renamed: never a half-written figure
        try:
            make().savefig(partial, dpi=DPI)
            partial.replace(target)
        finally:
            partial.unlink(missing_ok=True)
        print(f"{target}: {target.stat().st_size / 1000:.0f} kB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
