r"""Figures of transition curves in the style of the paper's Figs. 5–7.

:func:`transition_figure` draws, for one design problem, each solution (Bézier,
B-spline, …) in its own panel — curve, control polygon, curvature comb,
inflection points *I*, curvature extrema *E* and internal knots — and below
them the lateral change of acceleration :math:`z(t)` of all solutions (Eq. 16)
against the comfort limit.  :func:`save` writes a figure atomically as SVG,
PNG or PDF.

matplotlib is optional (``pip install 'easement[plot]'``) and imported only
when a figure is made.  No pyplot and no global matplotlib state are used:
figures are plain :class:`matplotlib.figure.Figure` objects, rendered by the
non-interactive Agg/SVG/PDF backends.

Artists a program (or a test) may look up by ``gid``:

``curve``, ``control-polygon``, ``comb-teeth``, ``comb-envelope``,
``inflection``, ``curvature-extremum``, ``knots`` in panel *i* of the top row,
and in the bottom panel ``z-{i}-{s}`` (curve *i*, knot span *s*),
``comfort-limit`` and ``knot-lines``.
"""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple, Sequence

import numpy as np

from .alignment.sampling import span_abscissae
from .curves import TransitionCurve
from .errors import EasementError
from .io.atomic import atomic_path
from .units import ms_to_kmh
from .validate import nonnegative, positive

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["transition_figure", "save", "curve_label", "require_matplotlib", "FORMATS", "PNG_DPI"]

#: File suffixes :func:`save` writes, and the matplotlib format of each.
FORMATS = {".svg": "svg", ".png": "png", ".pdf": "pdf"}

#: Resolution of PNG output, dots per inch.
PNG_DPI = 150

# One colour and line style per solution, in order (colour-blind safe pair first).
_STYLES = (
    ("#1f5fa8", "-"),
    ("#e07b00", "--"),
    ("#2a9d5c", "-."),
    ("#8e5bb5", ":"),
)
_POLYGON = "#555555"
_LIMIT = "#6b0f1a"
_TITLE_SIZE = 13
_LABEL_SIZE = 11
_TICK_SIZE = 9.5
_NOTE_SIZE = 9


def require_matplotlib():
    """Import what the figures need; :class:`EasementError` with the install hint if matplotlib is missing."""
    try:
        import matplotlib  # noqa: F401
        from matplotlib.collections import LineCollection
        from matplotlib.figure import Figure
    except ImportError:
        raise EasementError("figures need matplotlib: pip install 'easement[plot]'") from None
    return Figure, LineCollection




def _fraction(u: float) -> str:
    return str(Fraction(float(u)).limit_denominator(1000))


def curve_label(curve: TransitionCurve) -> str:
    """Short name of a curve for legends: ``'Bézier n = 4'``, ``'B-spline n = 3, 2 knots'``.

    >>> from easement.kernels import bspline
    >>> c = TransitionCurve("bspline", 3, 100.0, bspline.clamped(3, [0.5]), [0, 1, 2, 3, 4])
    >>> curve_label(c)
    'B-spline n = 3, 1 knot'
    """
    if curve.form == "bezier":
        return f"Bézier n = {curve.degree}"
    count = curve.interior_knots.size
    return f"B-spline n = {curve.degree}, {count} knot{'' if count == 1 else 's'}"


def _point_name(curve: TransitionCurve, k: int) -> str:
    return f"$b_{{{k}}}$" if curve.form == "bezier" else f"$d_{{{k}}}$"


def _dense_x(curve: TransitionCurve, count: int) -> np.ndarray:
    """``count`` evenly spaced abscissae plus every span end, so cusps at knots are sampled."""
    return np.unique(np.concatenate([np.linspace(0.0, curve.delta, count), curve.breakpoints]))


def _max_curvature(curve: TransitionCurve) -> float:
    x = _dense_x(curve, 801)
    peak = float(np.max(np.abs(curve.curvature(x))))
    return max(peak, abs(curve.max_abs_curvature()[1]))


def _span_samples(curve: TransitionCurve, count: int) -> list[np.ndarray]:
    """Abscissae on each knot span; each span stops just short of its right end.

    At an interior knot :meth:`TransitionCurve.z` gives the span to the right, so
    the left limit is sampled a relative 1e-9 of Δ before the knot; the two
    spans are drawn as separate lines and no false vertical join appears.
    """
    widths = np.diff(curve.breakpoints)
    return span_abscissae(curve, [max(int(round(count * w / curve.delta)), 16) + 1 for w in widths])


class _Labeler:
    """Places point labels where they collide least with the drawing and with each other.

    Works in data units: the panels have equal aspect, so data distances are
    display distances up to one factor, ``points_per_unit``.
    """

    _DIRECTIONS = tuple(
        (math.cos(a), math.sin(a)) for a in np.radians([90, 270, 45, 135, 315, 225, 0, 180])
    )

    def __init__(self, ax, obstacles: np.ndarray, limits, points_per_unit: float):
        self.ax = ax
        self.obstacles = [np.asarray(obstacles, dtype=float).reshape(-1, 2)]
        self.limits = limits
        self.ppu = points_per_unit

    def add(self, text, xy, color, *, size=_LABEL_SIZE, weight="normal", radius=12.0):
        (x0, x1), (y0, y1) = self.limits
        r = radius / self.ppu
        pad = 7.0 / self.ppu
        obstacles = np.concatenate(self.obstacles)
        best, best_score = None, -np.inf
        for rank, (dx, dy) in enumerate(self._DIRECTIONS):
            cx, cy = xy[0] + r * dx, xy[1] + r * dy
            score = float(np.min(np.hypot(obstacles[:, 0] - cx, obstacles[:, 1] - cy))) if obstacles.size else r
            if not (x0 + pad <= cx <= x1 - pad and y0 + pad <= cy <= y1 - pad):
                score -= 10 * r  # outside the axes
            score -= 0.02 * r * rank  # prefer above, then below, then the diagonals
            if score > best_score:
                best, best_score = (dx, dy), score
        dx, dy = best
        self.obstacles.append(np.array([[xy[0] + r * dx, xy[1] + r * dy]]))
        self.ax.annotate(
            text,
            xy=xy,
            xytext=(radius * dx, radius * dy),
            textcoords="offset points",
            ha="center",
            va="center",
            fontsize=size,
            color=color,
            fontweight=weight,
            bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8),
            zorder=7,
        )


class _Panel(NamedTuple):
    """What one curve panel draws, computed before any drawing (for common limits)."""

    x: np.ndarray  # dense abscissae of the curve (m)
    y: np.ndarray
    teeth: tuple  # (base, tips) of the drawn teeth
    envelope: np.ndarray  # tips of the dense comb
    inflections: np.ndarray
    extrema: np.ndarray
    knots: np.ndarray

    def extent(self, curve: TransitionCurve) -> np.ndarray:
        return np.concatenate([np.column_stack([self.x, self.y]), self.envelope, curve.control_points])


def _panel_data(curve: TransitionCurve, scale: float) -> _Panel:
    delta = curve.delta
    x = _dense_x(curve, 600)
    teeth_x = np.unique(np.concatenate([np.linspace(0.0, delta, 73), curve.breakpoints]))
    return _Panel(
        x=x,
        y=np.asarray(curve.y(x)),
        teeth=curve.comb(teeth_x, scale=scale),
        envelope=curve.comb(x, scale=scale)[1],
        inflections=curve.inflections(),
        extrema=np.array([e.x for e in curve.curvature_extrema()]),
        knots=curve.breakpoints[1:-1],
    )


def _limits(panels, curves):
    pts = np.concatenate([p.extent(c) for p, c in zip(panels, curves)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = np.maximum(hi - lo, 1e-9 * max(abs(hi).max(), 1.0))
    mx, my = 0.04 * span[0], 0.10 * span[1]
    return (lo[0] - mx, hi[0] + mx), (lo[1] - my, hi[1] + my)


def _comb_note(scale: float, longest: float) -> str:
    """``'curvature comb: 100 m ↔ |R| = 441 m'``: what a tooth length means.

    The tooth named is the largest round length (1, 2 or 5 × 10^k m) not
    longer than the longest tooth drawn.
    """
    if scale <= 0 or longest <= 0:
        return "curvature comb (κ = 0)"
    exponent = math.floor(math.log10(longest))
    tooth = max(m * 10.0**exponent for m in (1, 2, 5) if m * 10.0**exponent <= longest * (1 + 1e-12))
    return f"curvature comb: {tooth:g} m ↔ |R| = {scale / tooth:,.0f} m"


def _curve_panel(ax, curve, data: _Panel, color, limits, points_per_unit, scale, longest, LineCollection) -> None:
    from matplotlib.transforms import offset_copy

    base, tips = data.teeth
    # Curvature comb: teeth and the envelope through their tips (Farin 2016).
    teeth = LineCollection(np.stack([base, tips], axis=1), colors=color, linewidths=0.6, alpha=0.45, zorder=1)
    teeth.set_gid("comb-teeth")
    teeth.set_label(_comb_note(scale, longest))
    ax.add_collection(teeth)
    ax.plot(data.envelope[:, 0], data.envelope[:, 1], color=color, lw=0.9, alpha=0.8, zorder=2,
            gid="comb-envelope", label="_comb envelope")

    ax.plot(data.x, data.y, color=color, lw=2.2, zorder=4, gid="curve", label=curve_label(curve))

    # Control polygon and control points: exactly curve.control_points.
    points = curve.control_points
    ax.plot(points[:, 0], points[:, 1], color=_POLYGON, lw=1.0, ls=(0, (4, 2)), marker="o", ms=5.5,
            mfc="white", mec=_POLYGON, mew=1.3, zorder=5, gid="control-polygon",
            label="control polygon" if curve.form == "bezier" else "de Boor polygon")

    if data.knots.size:
        ax.plot(data.knots, curve.y(data.knots), ls="none", marker="D", ms=11, mfc="none", mec=color, mew=1.6,
                zorder=6.5, gid="knots", label="internal knots")
    if data.inflections.size:
        ax.plot(data.inflections, curve.y(data.inflections), ls="none", marker="o", ms=7.5, mfc="black",
                mec="white", zorder=6, gid="inflection", label="inflection point I")
    if data.extrema.size:
        ax.plot(data.extrema, curve.y(data.extrema), ls="none", marker="s", ms=7, mfc="black", mec="white",
                zorder=6, gid="curvature-extremum", label="curvature extremum E")

    # Labels, placed away from the curve, the polygon, the comb outline and each other.
    polygon = np.column_stack([np.interp(np.linspace(0, len(points) - 1, 40 * len(points)),
                                         np.arange(len(points)), points[:, i]) for i in (0, 1)])
    obstacles = np.concatenate([np.column_stack([data.x, data.y])[::4], data.envelope[::6], polygon])
    labeler = _Labeler(ax, obstacles, limits, points_per_unit)
    for xi in data.inflections:
        labeler.add("I", (xi, float(curve.y(xi))), "black", size=_LABEL_SIZE + 1, weight="bold", radius=13)
    for xe in data.extrema:
        labeler.add("E", (xe, float(curve.y(xe))), "black", size=_LABEL_SIZE + 1, weight="bold", radius=13)
    for k, (px, py) in enumerate(points):
        labeler.add(_point_name(curve, k), (px, py), _POLYGON)

    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_aspect("equal", adjustable="box")
    if curve.form == "bezier":
        subtitle = f"{curve_label(curve)}  (Δ = {curve.delta:g} m)"
    else:
        knots = ", ".join(_fraction(u) for u in curve.paper_knots)
        subtitle = f"{curve_label(curve)}  (t = {{{knots}}})"
    ax.set_title(subtitle, fontsize=_LABEL_SIZE + 0.5)
    ax.set_xlabel("x (m)", fontsize=_LABEL_SIZE)
    ax.set_ylabel("y (m)", fontsize=_LABEL_SIZE)
    ax.tick_params(labelsize=_TICK_SIZE)
    ax.grid(True, color="#dddddd", lw=0.6, zorder=0)
    ax.set_axisbelow(True)
    # Below the panel, clear of the tick labels and the x label whatever the panel's height.
    below = offset_copy(ax.transAxes, fig=ax.figure, y=-38, units="points")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=below, ncols=2,
              fontsize=_NOTE_SIZE, frameon=False, handlelength=2.2, columnspacing=1.5)


def _z_panel(ax, curves: Sequence[TransitionCurve], speed: float, comfort_limit: float) -> None:
    peaks = []
    for i, curve in enumerate(curves):
        color, style = _STYLES[i % len(_STYLES)]
        xm, zm = curve.max_abs_z(speed)
        peaks.append(abs(zm))
        label = f"{curve_label(curve)}: max |z| = {abs(zm):.3f} m/s³ at t = {xm / curve.delta:.3f}"
        for s, x in enumerate(_span_samples(curve, 600)):
            ax.plot(x / curve.delta, curve.z(x, speed), color=color, ls=style, lw=2.0, zorder=4,
                    gid=f"z-{i}-{s}", label=label if s == 0 else f"_{label} span {s}")
        ax.plot([xm / curve.delta], [zm], ls="none", marker="o", ms=7, mfc=color, mec="white", mew=1.2,
                zorder=5, gid=f"z-peak-{i}", label="_peak")

    knot_t = sorted({round(float(u), 12) for c in curves for u in c.interior_knots})
    for j, u in enumerate(knot_t):
        ax.axvline(u, color="#999999", lw=0.8, ls=":", zorder=1, gid="knot-lines",
                   label="internal knots" if j == 0 else "_knot")
    for sign in (1.0, -1.0):
        ax.axhline(sign * comfort_limit, color=_LIMIT, lw=1.3, ls=(0, (7, 2, 1.5, 2)), zorder=3,
                   gid="comfort-limit",
                   label=f"comfort limit ±{comfort_limit:g} m/s³" if sign > 0 else "_comfort limit")
    ax.axhline(0.0, color="black", lw=0.6, zorder=2)

    top = max(max(peaks, default=0.0), comfort_limit) * 1.15
    ax.set_ylim(-top, top)
    for lo, hi in ((comfort_limit, top), (-top, -comfort_limit)):  # beyond the limit: lightly shaded
        ax.axhspan(lo, hi, color=_LIMIT, alpha=0.07, lw=0, zorder=0)
    ax.set_xlim(0.0, 1.0)
    ax.set_title(f"Lateral change of acceleration z(t) at v = {speed:.4g} m/s ({ms_to_kmh(speed):.4g} km/h)",
                 fontsize=_LABEL_SIZE + 0.5)
    ax.set_xlabel("t = x / Δ", fontsize=_LABEL_SIZE)
    ax.set_ylabel("z (m/s³)", fontsize=_LABEL_SIZE)
    ax.tick_params(labelsize=_TICK_SIZE)
    ax.grid(True, color="#dddddd", lw=0.6, zorder=0)
    ax.set_axisbelow(True)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2, fontsize=_NOTE_SIZE + 0.5,
              frameon=False, handlelength=2.6, columnspacing=2.0)


def transition_figure(
    curves: Sequence[TransitionCurve],
    *,
    speed: float,
    comfort_limit: float,
    title: str = "",
    comb_scale: float | None = None,
) -> "Figure":
    r"""Figure of one or more transition curves and their :math:`z(t)`, like the paper's Figs. 5–7.

    Parameters
    ----------
    curves : sequence of TransitionCurve
        Typically the Bézier and the B-spline solution of one case.  Each gets
        a panel in the top row (equal aspect, metres): curve, control polygon
        with points labelled :math:`b_k` (Bézier) or :math:`d_k` (B-spline),
        curvature comb, inflection points *I*, curvature extrema *E* and, for
        B-splines, the internal knots.
    speed : float
        Constant speed v in m/s for :math:`z = v^3\, d\kappa/dl` (Eq. 16).
    comfort_limit : float
        The recommended maximum of |z| in m/s³, drawn as lines at ±limit.
    title : str
        Figure title (none if empty).
    comb_scale : float, optional
        Tooth length per unit curvature in m², common to all panels so the
        combs compare.  Default: the longest tooth of all curves is 1/5 of the
        largest Δ.

    Returns
    -------
    matplotlib.figure.Figure
        ``len(curves) + 1`` axes: the curve panels, then the z panel.
    """
    curves = list(curves) if not isinstance(curves, TransitionCurve) else [curves]
    if not curves:
        raise EasementError("curves is empty; give at least one TransitionCurve")
    for i, c in enumerate(curves):
        if not isinstance(c, TransitionCurve):
            raise EasementError(f"curves[{i}] is a {type(c).__name__}, not a TransitionCurve")
    speed = positive("speed", speed, "m/s")
    comfort_limit = positive("comfort_limit", comfort_limit, "m/s³")
    Figure, LineCollection = require_matplotlib()
    peak = max(_max_curvature(c) for c in curves)
    if comb_scale is None:
        comb_scale = 0.0 if peak == 0 else 0.2 * max(c.delta for c in curves) / peak
    else:
        comb_scale = nonnegative("comb_scale", comb_scale, "m²")

    n = len(curves)
    width = 6.4 * n if n > 1 else 8.0
    panels = [_panel_data(c, comb_scale) for c in curves]
    limits = _limits(panels, curves)
    # Height of the curve row from the data's aspect (equal scales, one extent for all
    # panels so they compare), so that no space is wasted.
    (x0, x1), (y0, y1) = limits
    panel_width = width / n - 1.0
    top = min(max(panel_width * (y1 - y0) / (x1 - x0), 1.6), 7.0) + 1.9
    bottom = 4.2
    height = round(top + bottom + (0.5 if title else 0.1) + 0.25, 1)
    fig = Figure(figsize=(width, height))
    fig.set_layout_engine("constrained", h_pad=0.06, hspace=0.03)
    grid = fig.add_gridspec(2, n, height_ratios=(top, bottom))
    for i, (curve, data) in enumerate(zip(curves, panels)):
        ax = fig.add_subplot(grid[0, i])
        _curve_panel(ax, curve, data, _STYLES[i % len(_STYLES)][0], limits,
                     panel_width * 72.0 / (x1 - x0), comb_scale, comb_scale * peak, LineCollection)
    _z_panel(fig.add_subplot(grid[1, :]), curves, speed, comfort_limit)
    if title:
        fig.suptitle(title, fontsize=_TITLE_SIZE, fontweight="bold")
    return fig


def save(fig: "Figure", path) -> Path:
    """Write ``fig`` to ``path`` atomically; the format follows the suffix (.svg, .png, .pdf).

    PNG is written at :data:`PNG_DPI` dots per inch; dates are left out of the
    SVG and PDF metadata.  Any other suffix is an :class:`EasementError`, and
    nothing is written.  Returns the path.
    """
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in FORMATS:
        raise EasementError(
            f"cannot save a figure as {target.suffix or '(none)'!r} ({str(target)!r}); "
            f"valid suffixes: {', '.join(FORMATS)}"
        )
    fmt = FORMATS[suffix]
    options = {"format": fmt}
    if fmt == "png":
        options["dpi"] = PNG_DPI
    elif fmt == "svg":
        options["metadata"] = {"Date": None}
    elif fmt == "pdf":
        options["metadata"] = {"CreationDate": None, "ModDate": None}
    with atomic_path(target) as tmp:
        try:
            fig.savefig(tmp, **options)
        except EasementError:
            raise
        except (OSError, ValueError, RuntimeError) as exc:
            raise EasementError(f"cannot write figure {str(target)!r}: {exc}") from None
    return target
