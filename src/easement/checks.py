"""The old name of :mod:`easement.validate`, kept importable: ``from easement.checks import finite, positive``.

The validators live in :mod:`easement.validate` (one rule for what a number is, in a
scalar and a column form); this module re-exports them under their old names.

>>> from easement import checks, validate
>>> checks.finite is validate.finite and checks.positive is validate.positive
True
"""

from __future__ import annotations

from .validate import (  # noqa: F401  (re-exported)
    finite,
    finite_column,
    fraction,
    is_number,
    nonnegative,
    nonnegative_column,
    positive,
    positive_column,
    speed,
    whole,
)

__all__ = [
    "finite",
    "positive",
    "nonnegative",
    "fraction",
    "whole",
    "speed",
    "is_number",
    "finite_column",
    "positive_column",
    "nonnegative_column",
]
