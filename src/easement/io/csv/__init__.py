r"""The setting-out CSV, the one home of the format: the table of a placed transition and of a route.

* :mod:`.curve`: :func:`setting_out_rows` and :func:`write_csv`, one
  transition's table (local and map coordinates, curvature, z);
* :mod:`.route`: :func:`alignment_setting_out_rows` and
  :func:`write_alignment_csv`, a route's (station text, elevation and grade
  with a profile, offset points);
* :mod:`.table`: what both share (the point columns of a row, the text of
  each column, the file).

Both tables have the same stations and labels by the same rule — key points,
coinciding ones joined by ``/``, and every whole multiple of the interval off
them (:func:`easement.alignment.stationing.merge_key_points`,
:func:`~easement.alignment.stationing.table_stations`, :data:`COINCIDENT`) —
and one vocabulary: a transition is set out as a route of one element, from
``POB`` to ``POE``.  ``easement.io.setting_out`` is :mod:`.curve` and
``easement.io.alignment_csv`` is :mod:`.route` by their former names.
"""

from __future__ import annotations

from ...alignment.stationing import COINCIDENT
from .curve import COLUMNS, LABELS, setting_out_rows, write_csv
from .route import PROFILE_COLUMNS, alignment_setting_out_rows, offset_columns, write_alignment_csv
from .route import COLUMNS as ROUTE_COLUMNS

__all__ = ["setting_out_rows", "write_csv", "alignment_setting_out_rows", "write_alignment_csv", "offset_columns",
           "COLUMNS", "ROUTE_COLUMNS", "PROFILE_COLUMNS", "LABELS", "COINCIDENT"]
