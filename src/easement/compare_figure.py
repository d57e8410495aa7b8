r"""The figure of a spiral beside its polynomial twin: plan offset, curvature and z along the stations.

:func:`comparison_figure` draws a :class:`~easement.twin.Comparison` in three
panels over the spiral's stations s (m): the twin's offset from the spiral
(mm, to the nearest point, positive to the left: :func:`easement.twin.signed_offsets`),
the curvature of both (1/m), and z of both at the design speed (m/s³).
:func:`alignment_comparison_figure` draws every transition of an alignment
(:func:`easement.twin.compare_alignment`) the same way, one row of the three
panels per transition, over the route's stations.  Both draw the samples of
:func:`easement.app.compare.comparison_samples`, which the web page charts too.
matplotlib (``easement[plot]``) is imported only when a figure is made
(:func:`easement.plot.require_matplotlib`); save it with
:func:`easement.plot.save` (atomic, by suffix).
"""

from __future__ import annotations

import numpy as np

from .twin import Comparison

__all__ = ["comparison_figure", "alignment_comparison_figure"]


def _names(comparison: Comparison) -> tuple[str, str]:
    twin = comparison.twin
    return comparison.spiral.family, f"twin (case {twin.case}, {twin.form} degree {twin.curve.degree})"


def _draw(comparison: Comparison, axes, count: int, start_station: float = 0.0, legend: bool = True) -> None:
    """The three panels of ``comparison`` on ``axes`` (offset, curvature, z), stations from ``start_station``."""
    from .app.compare import comparison_samples

    samples = {key: np.asarray(value) for key, value in comparison_samples(comparison, count, start_station).items()}
    plan, kappa, z = axes
    name, twin_name = _names(comparison)
    s = samples["station"]
    plan.plot(s, 1000.0 * samples["offset"], color="C1")
    plan.axhline(0.0, color="0.6", linewidth=0.8)
    plan.set_ylabel("twin's offset (mm)")
    kappa.plot(s, samples["curvature"], color="C0", label=name)
    kappa.plot(s, samples["twin_curvature"], color="C1", linestyle="--", label=twin_name)
    kappa.set_ylabel("curvature (1/m)")
    z.plot(s, samples["z"], color="C0", label=name)
    z.plot(s, samples["twin_z"], color="C1", linestyle="--", label=twin_name)
    z.set_ylabel("z (m/s³)")
    if legend:
        kappa.legend(fontsize=8)
    for ax in axes:
        ax.grid(True, linewidth=0.4, alpha=0.5)


def _distances(comparison: Comparison) -> str:
    return (f"largest lateral distance {comparison.distance * 1000:.2f} mm, end points "
            f"{comparison.end_distance * 1000:.2f} mm apart")


def comparison_figure(comparison: Comparison, count: int = 401):
    """A :class:`matplotlib.figure.Figure` of ``comparison`` sampled at ``count`` stations."""
    from .plot import require_matplotlib

    Figure, _ = require_matplotlib()
    spiral, v = comparison.spiral, comparison.speed
    figure = Figure(figsize=(8.0, 8.0), layout="constrained")
    axes = figure.subplots(3, 1, sharex=True)
    figure.suptitle(f"{spiral.family}, L = {spiral.length:g} m, and its polynomial twin at "
                    f"{v * 3.6:.0f} km/h")
    _draw(comparison, axes, count)
    axes[0].set_title(_distances(comparison), fontsize=9)
    axes[2].set_xlabel("station s from the transition's start (m)")
    return figure


def alignment_comparison_figure(comparisons, name: str = "alignment", count: int = 201):
    """A :class:`matplotlib.figure.Figure` of every transition of an alignment beside its twin.

    ``comparisons`` are :class:`~easement.twin.ElementComparison` values
    (:func:`easement.twin.compare_alignment`): one row per transition, its
    offset, curvature and z in three columns over the route's stations (m),
    each row titled with the element index, family, stations and the largest
    lateral distance; ``count`` stations per transition.  An alignment without
    a family transition is one line of text saying so.
    """
    from .plot import require_matplotlib

    Figure, _ = require_matplotlib()
    rows = max(1, len(comparisons))
    figure = Figure(figsize=(13.0, 0.6 + 2.4 * rows), layout="constrained")
    if not comparisons:
        figure.text(0.5, 0.5, f"{name}: no transition of a family, nothing to compare", ha="center", va="center")
        return figure
    axes = np.atleast_2d(figure.subplots(rows, 3, squeeze=False))
    speed = comparisons[0].comparison.speed
    figure.suptitle(f"{name}: every transition of a family beside its polynomial twin at {speed * 3.6:.0f} km/h")
    for k, c in enumerate(comparisons):
        row = axes[k]
        _draw(c.comparison, row, count, c.start_station, legend=True)
        row[0].set_title(f"element {c.index}: {c.comparison.spiral.family} {c.start_label}-{c.end_label}, "
                         f"{c.start_station:.1f} to {c.end_station:.1f} m", fontsize=9, loc="left")
        row[1].set_title(_distances(c.comparison), fontsize=8)
        for ax in row:
            ax.tick_params(labelsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("station (m)")
    return figure
