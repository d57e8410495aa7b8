"""What a reader hands on: :class:`easement.nurbs.SplineData`, imported here by its former home."""

from __future__ import annotations

from ..nurbs import SplineData

__all__ = ["SplineData"]
