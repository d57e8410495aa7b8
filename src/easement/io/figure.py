r"""The figure formats (``.svg``, ``.png``, ``.pdf``, by suffix): one transition, or a checked route.

:func:`write_figure` saves :func:`easement.plot.transition_figure` of a placed
curve; :func:`write_route_figure` saves
:func:`easement.alignment_figure.alignment_figure` of a route with its design
checks.  Both need ``easement[plot]`` (matplotlib), imported only when they run.
"""

from __future__ import annotations

from ..placement import PlacedCurve

__all__ = ["write_figure", "write_route_figure"]


def write_figure(path, placed: PlacedCurve, *, speed: float, comfort_limit: float, title: str | None = None,
                 comb_scale: float | None = None) -> None:
    """The figure of :func:`easement.plot.transition_figure` for ``placed.curve``, saved by suffix.

    ``speed`` in m/s and ``comfort_limit`` in m/s³ for the z panel; ``title``
    defaults to ``"<name>: <form>, degree <n>"``.
    """
    from .. import plot

    curve = placed.curve
    if title is None:
        title = f"{placed.name}: {curve.form}, degree {curve.degree}"
    figure = plot.transition_figure([curve], speed=speed, comfort_limit=comfort_limit, title=title,
                                    comb_scale=comb_scale)
    plot.save(figure, path)


def write_route_figure(path, route, *, checks) -> None:
    """The figure of :func:`easement.alignment_figure.alignment_figure` for ``route`` and its ``checks``, by suffix.

    ``checks`` is the route's :class:`~easement.alignment.checks.DesignCheckReport`
    (:func:`~easement.alignment.checks.check_alignment`): the figure draws its
    speed, limits and violations.
    """
    from .. import plot
    from ..alignment_figure import alignment_figure

    plot.save(alignment_figure(route, checks), path)
