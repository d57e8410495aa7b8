r"""IFC 4.3, the one home of the format: a placed transition, a route, and transitions read back.

* :mod:`.curve`: :func:`write_ifc` (one transition as an exact horizontal
  alignment), :func:`read_ifc` and :func:`load_ifc` (the transitions easement
  wrote, exact), :func:`horizontal_segments` and :class:`IfcBuilder`, the
  model both writers build on; the module documentation says what the file holds;
* :mod:`.route`: :func:`write_alignment_ifc` (a route's ``IfcAlignment`` with
  its horizontal and vertical layouts), :func:`horizontal_layout`,
  :func:`vertical_layout`;
* :mod:`.read`: :func:`~.read.read_alignments` (every ``IfcAlignment`` of any
  tool's IFC 4.3 file as an element-wise alignment spec, with warnings where
  it approximates or the geometry disagrees), the reader of ``easement
  alignment FILE.ifc``;
* :mod:`.cant`: a route's cant as ``IfcAlignmentCant`` and its
  ``IfcSegmentedReferenceCurve``, and read back (:func:`~.cant.read_cant`);
* :mod:`.model`: what both writers share (their arguments' checks and the
  build-and-write tail).

``easement.io.alignment_ifc`` is :mod:`.route` by its former name.  Everything
needs IfcOpenShell (``pip install 'easement[ifc]'``), imported only when a file
is written or read.
"""

from __future__ import annotations

from .curve import (CURVE_PSET, CURVE_PSET_VERSION, MATCH_TOLERANCE, MAX_SEGMENTS, MODEL_VIEW, PRECISION, SCHEMA,
                    HorizontalSegment, IfcBuilder, horizontal_segments, load_ifc, read_ifc, write_ifc)
from .model import require_ifcopenshell
from .route import (CONTINUITY_CODES, HorizontalLayoutSegment, VerticalLayoutSegment, horizontal_layout,
                    vertical_layout, write_alignment_ifc)

__all__ = ["write_ifc", "read_ifc", "load_ifc", "write_alignment_ifc", "horizontal_layout", "vertical_layout",
           "HorizontalLayoutSegment", "VerticalLayoutSegment", "CONTINUITY_CODES", "CURVE_PSET",
           "CURVE_PSET_VERSION", "MATCH_TOLERANCE", "horizontal_segments", "HorizontalSegment", "IfcBuilder",
           "require_ifcopenshell", "SCHEMA", "MODEL_VIEW", "PRECISION", "MAX_SEGMENTS"]
