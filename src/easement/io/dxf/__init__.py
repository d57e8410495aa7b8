r"""DXF, the one home of the format: a placed transition, a route, and SPLINEs read back.

* :mod:`.curve`: :func:`write_dxf` (one transition as an exact SPLINE, with
  its control polygon, comb and polyline) and :func:`read_dxf` (a SPLINE of
  any DXF file); the module documentation says what the file holds;
* :mod:`.route`: :func:`write_alignment_dxf` (a route's plan, and its profile
  drawing beside it), :data:`PLAN_LAYERS`, :data:`PROFILE_LAYERS`;
* :mod:`.drawing`: what both writers share (the drawing in metres, the exact
  SPLINE, the atomic save, the approximation for CAD programs limited to cubics).

``easement.io.alignment_dxf`` is :mod:`.route` by its former name.  Everything
needs ezdxf (``pip install 'easement[dxf]'``), imported only when a file is
written or read.
"""

from __future__ import annotations

from .curve import INSUNITS, LAYERS, read_dxf, write_dxf
from .drawing import (DXF_VERSION, NOTE_PROPERTIES, XDATA_APPID, add_spline, approximation_note,
                      approximation_options, mark_approximation, new_drawing, require_ezdxf, save_drawing,
                      spline_report, state_approximations)
from .route import (EXAGGERATION_PROPERTY, PLAN_LAYERS, PROFILE_LAYERS, alignment_polyline, arc_angles,
                    plan_drawing, profile_drawing, profile_drawing_path, write_alignment_dxf)

__all__ = ["write_dxf", "read_dxf", "write_alignment_dxf", "require_ezdxf", "new_drawing", "add_spline",
           "save_drawing", "DXF_VERSION", "LAYERS", "INSUNITS", "XDATA_APPID", "NOTE_PROPERTIES",
           "approximation_options", "mark_approximation", "state_approximations", "approximation_note",
           "spline_report", "alignment_polyline", "arc_angles", "plan_drawing", "profile_drawing", "profile_drawing_path",
           "PLAN_LAYERS", "PROFILE_LAYERS", "EXAGGERATION_PROPERTY"]
