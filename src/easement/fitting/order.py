r"""Putting survey points in route order and dropping repeats: pure numpy/scipy.

:func:`route_order` returns the indices that order the points along the route:

* by the ``station`` column when the file gives one (stable sort);
* in the file's order when that order is already a walk along the route: its
  length (the sum of the distances between consecutive points) is at most
  :data:`ORDER_SLACK` times the length of the points' Euclidean minimum
  spanning tree (the shortest network that joins them all, which a route's
  points in order nearly are);
* otherwise along the spanning tree: the tree of the points' 8 nearest
  neighbours (``scipy.sparse.csgraph.minimum_spanning_tree``), its longest
  path (the route's axis, between the two points farthest apart along the
  tree), every point not on it hung on the axis point where its branch meets
  the axis and placed by its projection onto the axis there.  The route starts
  at the end of the axis nearer the file's first point.

This assumes the route does not cross or come back near itself closer than
its point spacing (a loop or a hairpin of that size would join the tree
across it).  :func:`drop_repeats` then removes points within ``tolerance`` of
the one before (repeated measurements of one spot).

>>> import numpy as np
>>> x = np.linspace(0.0, 100.0, 11)
>>> xy = np.column_stack([x, 0.001 * x**2])[[3, 0, 7, 1, 10, 2, 5, 4, 9, 6, 8]]
>>> xy[route_order(xy), 0].tolist()
[0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0]
"""

from __future__ import annotations

import numpy as np

__all__ = ["route_order", "drop_repeats", "ORDER_SLACK", "NEIGHBOURS"]

#: The file's order is kept when its walk is at most this many times the spanning tree's length.
ORDER_SLACK = 1.5
#: Nearest neighbours each point is joined to when the spanning tree is built.
NEIGHBOURS = 8


def _tree(xy: np.ndarray):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components, minimum_spanning_tree
    from scipy.spatial import cKDTree

    n = len(xy)
    k = min(NEIGHBOURS, n - 1)
    tree = cKDTree(xy)
    distance, index = tree.query(xy, k + 1)
    rows = np.repeat(np.arange(n), k)
    graph = coo_matrix((np.maximum(distance[:, 1:].ravel(), 1e-12), (rows, index[:, 1:].ravel())), shape=(n, n))
    count, labels = connected_components(graph, directed=False)
    if count > 1:  # clusters far apart (gaps): join each to the next by its nearest pair
        extra_r, extra_c, extra_w = [], [], []
        for c in range(1, count):
            inside, outside = np.flatnonzero(labels == c), np.flatnonzero(labels != c)
            d, j = cKDTree(xy[outside]).query(xy[inside])
            best = int(np.argmin(d))
            extra_r.append(inside[best]), extra_c.append(outside[j[best]]), extra_w.append(max(d[best], 1e-12))
        graph = coo_matrix((np.concatenate([graph.data, extra_w]), (np.concatenate([graph.row, extra_r]),
                                                                     np.concatenate([graph.col, extra_c]))),
                           shape=(n, n))
    mst = minimum_spanning_tree(graph.tocsr())
    return (mst + mst.T).tocsr()


def _farthest(tree, start: int):
    from scipy.sparse.csgraph import breadth_first_order, dijkstra

    distance, predecessors = dijkstra(tree, directed=False, indices=start, return_predecessors=True)
    return int(np.argmax(np.where(np.isfinite(distance), distance, -1.0))), distance, predecessors


def route_order(xy: np.ndarray, station: np.ndarray | None = None, force: bool = False) -> np.ndarray:
    """Indices that put ``xy`` (n, 2) in route order (see the module's text); ``force``: along the tree always."""
    xy = np.asarray(xy, dtype=float)
    n = len(xy)
    if station is not None:
        return np.argsort(np.asarray(station, dtype=float), kind="stable")
    if n < 3:
        return np.arange(n)
    tree = _tree(xy)
    walk = float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))
    if not force and walk <= ORDER_SLACK * float(tree.sum()) / 2.0:
        return np.arange(n)
    a, _, _ = _farthest(tree, 0)
    b, distance_a, predecessors = _farthest(tree, a)
    axis = [b]
    while axis[-1] != a:
        axis.append(int(predecessors[axis[-1]]))
    axis = np.array(axis[::-1])  # a ... b
    # Every point hangs on the axis point its branch meets: a multi-source search from the axis.
    from scipy.sparse.csgraph import dijkstra

    _, _, sources = dijkstra(tree, directed=False, indices=axis, return_predecessors=True, min_only=True)
    position = np.full(n, -1, dtype=np.intp)
    position[axis] = np.arange(len(axis))
    anchor = position[sources]
    # Place each point by its projection onto the axis direction at its anchor.
    ahead = np.minimum(anchor + 1, len(axis) - 1)
    behind = np.maximum(anchor - 1, 0)
    direction = xy[axis[ahead]] - xy[axis[behind]]
    direction /= np.maximum(np.hypot(*direction.T), 1e-300)[:, None]
    along = np.einsum("ij,ij->i", xy - xy[axis[anchor]], direction)
    step = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy[axis], axis=0).T))])
    key = step[anchor] + np.clip(along, -0.5 * np.diff(step, prepend=0)[anchor] - 1e-9,
                                 0.5 * np.diff(step, append=step[-1])[anchor] + 1e-9)
    order = np.lexsort((along, key))
    if np.hypot(*(xy[order[-1]] - xy[0])) < np.hypot(*(xy[order[0]] - xy[0])):
        order = order[::-1]
    return order


def drop_repeats(xy: np.ndarray, tolerance: float = 1e-3) -> np.ndarray:
    """A boolean mask keeping each point that is more than ``tolerance`` m from the kept one before it."""
    xy = np.asarray(xy, dtype=float)
    keep = np.ones(len(xy), dtype=bool)
    gaps = np.hypot(*np.diff(xy, axis=0).T)
    keep[1:] = gaps > tolerance  # consecutive repeats (the usual case); runs of repeats collapse to their first
    return keep
